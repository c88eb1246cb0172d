//! Equations of motion of the rigid Jeffcott rotor and the study cases (MODEL.md §5):
//! m q̈ + c q̇ = F_u - F_b + m e_u ω_r² (cos, sin)(ω_r t + φ_u) - m g ŷ,
//! and its static equilibrium (§6).

use num_complex::Complex64;

use crate::bearing::{ForceAndStiffness, NbbBearing};
use crate::error::{SolverError, StateSnapshot};
use crate::integrator::{DynamicSystem, State};
use crate::magnetic::MagneticPull;

/// What carries the rotor.
#[derive(Debug, Clone, PartialEq)]
pub enum Support {
    /// The discrete-ball Hertz law (NBB).
    Nbb(NbbBearing),
    /// Linear isotropic springs about the bearing centre, all bearings together, N/m.
    Linear { stiffness: f64 },
}

#[derive(Debug, Clone, PartialEq)]
pub struct RotorSystem {
    pub mass: f64,
    pub damping: f64,
    pub gravity: f64,
    /// e_u, m.
    pub unbalance_eccentricity: f64,
    /// φ_u, rad.
    pub unbalance_phase: f64,
    /// ω_r, rad/s.
    pub rotor_angular_speed: f64,
    pub support: Support,
    /// `None` when the pull is off (nbb-only, linear, or `ump_model = "off"`).
    pub ump: Option<MagneticPull>,
    /// δ0, m: rub geometry, checked in every case.
    pub air_gap: f64,
    pub max_eccentricity_ratio: f64,
}

/// Everything that depends on time only.
#[derive(Debug, Clone, Copy)]
pub struct StepContext {
    /// (cos ω_c t, sin ω_c t).
    pub cage: [f64; 2],
    /// e^{2iωt}.
    pub pulsation: Complex64,
    /// Unbalance plus gravity, N.
    pub external: [f64; 2],
}

const ZERO: ForceAndStiffness = ([0.0; 2], [[0.0; 2]; 2]);

impl RotorSystem {
    pub fn bearing_force(&self, q: [f64; 2], ctx: &StepContext) -> ForceAndStiffness {
        match &self.support {
            Support::Nbb(b) => b.force_and_stiffness(q, ctx.cage),
            Support::Linear { stiffness: k } => ([k * q[0], k * q[1]], [[*k, 0.0], [0.0, *k]]),
        }
    }

    pub fn ump_force(&self, q: [f64; 2], ctx: &StepContext) -> ForceAndStiffness {
        self.ump
            .as_ref()
            .map_or(ZERO, |u| u.force_and_stiffness(q, ctx.pulsation))
    }

    /// Static equilibrium (§6): F_b(q, 0) - F̄_u(q) + m g ŷ = 0, balls at their t = 0 angles and the
    /// time-averaged pull. Damped Newton from the gravity-sag estimate.
    pub fn static_equilibrium(&self) -> Result<[f64; 2], SolverError> {
        let ctx = self.context(0.0);
        let weight = self.mass * self.gravity;
        let residual = |q: [f64; 2]| {
            let (fb, kb) = self.bearing_force(q, &ctx);
            let (fu, ku) = self
                .ump
                .as_ref()
                .map_or(ZERO, |u| u.mean_force_and_stiffness(q));
            let r = [fb[0] - fu[0], fb[1] - fu[1] + weight];
            let j = [
                [kb[0][0] - ku[0][0], kb[0][1] - ku[0][1]],
                [kb[1][0] - ku[1][0], kb[1][1] - ku[1][1]],
            ];
            (r, j)
        };
        let norm = |r: [f64; 2]| r[0].hypot(r[1]);
        let scale = weight.max(1e-3);
        if norm(residual([0.0, 0.0]).0) <= 1e-12 * scale {
            return Ok([0.0, 0.0]);
        }
        let mut q = match &self.support {
            Support::Nbb(b) => {
                let reach = (weight.max(1e-3) / (b.count * b.contact_stiffness)).powf(2.0 / 3.0);
                [0.0, -(b.clearance.max(0.0) + reach)]
            }
            Support::Linear { stiffness } => [0.0, -weight / stiffness],
        };
        let fail = |detail: String| SolverError::Static {
            what: "static equilibrium (§6)".into(),
            detail,
        };
        let (mut r, mut j) = residual(q);
        for _ in 0..200 {
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det == 0.0 || !det.is_finite() {
                return Err(fail(format!(
                    "singular stiffness at x = {:.4} µm, y = {:.4} µm (no ball in contact?)",
                    q[0] * 1e6,
                    q[1] * 1e6
                )));
            }
            let dq = [
                (r[0] * j[1][1] - r[1] * j[0][1]) / det,
                (r[1] * j[0][0] - r[0] * j[1][0]) / det,
            ];
            // Backtrack until the residual falls: the bearing law has kinks where balls engage.
            let mut lambda = 1.0;
            let base = norm(r);
            let (mut trial, mut next) = (q, (r, j));
            for _ in 0..40 {
                trial = [q[0] - lambda * dq[0], q[1] - lambda * dq[1]];
                next = residual(trial);
                if norm(next.0) < base {
                    break;
                }
                lambda *= 0.5;
            }
            q = trial;
            (r, j) = next;
            if lambda * dq[0].hypot(dq[1]) < 1e-16 || norm(r) < 1e-10 * scale {
                return Ok(q);
            }
        }
        Err(fail(format!(
            "no convergence in 200 Newton steps; residual {:.3e} N at x = {:.4} µm, y = {:.4} µm",
            norm(r),
            q[0] * 1e6,
            q[1] * 1e6
        )))
    }
}

impl DynamicSystem for RotorSystem {
    type Context = StepContext;

    fn mass(&self) -> f64 {
        self.mass
    }

    fn damping(&self) -> f64 {
        self.damping
    }

    #[inline]
    fn context(&self, t: f64) -> StepContext {
        let (s, c) = (self.rotor_angular_speed * t + self.unbalance_phase).sin_cos();
        let amplitude = self.mass
            * self.unbalance_eccentricity
            * self.rotor_angular_speed
            * self.rotor_angular_speed;
        StepContext {
            cage: match &self.support {
                Support::Nbb(b) => b.cage_direction(t),
                Support::Linear { .. } => [1.0, 0.0],
            },
            pulsation: self
                .ump
                .as_ref()
                .map_or(Complex64::new(1.0, 0.0), |u| u.pulsation(t)),
            external: [amplitude * c, amplitude * s - self.mass * self.gravity],
        }
    }

    /// F_int = F_b - F_u - F_ext.
    #[inline]
    fn internal_force(&self, q: [f64; 2], ctx: &StepContext) -> ForceAndStiffness {
        let (fb, kb) = self.bearing_force(q, ctx);
        let (fu, ku) = self.ump_force(q, ctx);
        (
            [
                fb[0] - fu[0] - ctx.external[0],
                fb[1] - fu[1] - ctx.external[1],
            ],
            [
                [kb[0][0] - ku[0][0], kb[0][1] - ku[0][1]],
                [kb[1][0] - ku[1][0], kb[1][1] - ku[1][1]],
            ],
        )
    }

    fn check_accepted(&self, t: f64, state: &State) -> Result<(), SolverError> {
        let limit = self.max_eccentricity_ratio * self.air_gap;
        let e_sq = state.q[0] * state.q[0] + state.q[1] * state.q[1];
        if e_sq >= limit * limit {
            let ratio = e_sq.sqrt() / self.air_gap;
            return Err(SolverError::Rub {
                time_s: t,
                eccentricity_ratio: ratio,
                limit: self.max_eccentricity_ratio,
                angle_deg: state.q[1].atan2(state.q[0]).to_degrees(),
                state: StateSnapshot::new(state.q, state.v),
            });
        }
        Ok(())
    }
}
