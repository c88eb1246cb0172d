//! Equations of motion of the rigid Jeffcott rotor and the study cases (docs/model.md §5):
//! m q̈ + c q̇ = F_u - F_b + m e_u ω_r² (cos, sin)(ω_r t + φ_u) - m g ŷ,
//! and its static equilibrium (§6). The bearings see the journal displacement q, the pull and the
//! rub check the gap's eccentricity q + e_s e^{iθ_s} + e_d e^{i(ω_r t + θ_d)} (§4.6).

use num_complex::Complex64;

use crate::error::{SolverError, StateSnapshot};
use crate::model::bearing::{BallDrop, ForceAndStiffness, NbbBearing};
use crate::model::magnetic::MagneticPull;
use crate::solve::{
    initial_state, integrate, DynamicSystem, Kink, NewmarkSettings, SolverStats, State,
};
use serde::Serialize;

/// What carries the rotor.
#[derive(Debug, Clone, PartialEq)]
pub enum Support {
    /// The discrete-ball Hertz law (NBB).
    Nbb(NbbBearing),
    /// Linear isotropic springs about the bearing centre, all bearings together, N/m.
    Linear {
        /// k_b, N/m.
        stiffness: f64,
    },
}

/// The rotor's equations of motion at one operating point and thermal state (docs/model.md §5).
#[derive(Debug, Clone, PartialEq)]
pub struct RotorSystem {
    /// Rotor mass m, kg.
    pub mass: f64,
    /// Viscous damping c per direction, N·s/m.
    pub damping: f64,
    /// Gravitational acceleration g, m/s² (acting along -y).
    pub gravity: f64,
    /// e_u, m.
    pub unbalance_eccentricity: f64,
    /// φ_u, rad.
    pub unbalance_phase: f64,
    /// ω_r, rad/s.
    pub rotor_angular_speed: f64,
    /// Bearings: discrete-ball NBB or linear springs, by study case.
    pub support: Support,
    /// `None` when the pull is off (nbb-only, linear, or `ump_model = "off"`).
    pub ump: Option<MagneticPull>,
    /// δ0, m: rub geometry, checked in every case.
    pub air_gap: f64,
    /// Rub limit ε_max on the gap's eccentricity ratio (§4.4).
    pub max_eccentricity_ratio: f64,
    /// e_s (cos θ_s, sin θ_s), m: the journal axis's offset from the stator bore centre, fixed in
    /// space (§4.6).
    pub static_eccentricity: [f64; 2],
    /// e_d, m: the rotor core's offset from the journal axis, turning with the shaft (§4.6).
    pub dynamic_eccentricity: f64,
    /// θ_d, rad: the core offset points along ω_r t + θ_d, on the unbalance's shaft clock.
    pub dynamic_eccentricity_angle: f64,
}

/// Shaft angles at which the mean pull is averaged over one turn of the dynamic offset (§4.6):
/// the trapezoidal rule converges geometrically on this periodic, analytic integrand.
const MEAN_PULL_ANGLES: usize = 32;

/// Everything that depends on time only.
#[derive(Debug, Clone, Copy)]
pub struct StepContext {
    /// The ball on a bearing defect and its extra clearance, if any (§3.6).
    pub drop: Option<BallDrop>,
    /// (cos ω_c t, sin ω_c t).
    pub cage: [f64; 2],
    /// e^{2iωt}.
    pub pulsation: Complex64,
    /// e^{i(ω_r t + φ_u)}.
    pub unbalance: Complex64,
    /// e_d e^{i(ω_r t + θ_d)}, m: the dynamic offset (§4.6).
    pub dynamic_offset: Complex64,
    /// The gap's eccentricity beyond the journal displacement, e_s e^{iθ_s} + e_d e^{i(ω_r t + θ_d)},
    /// m: the pull acts on q + gap_offset (§4.6).
    pub gap_offset: [f64; 2],
    /// Unbalance plus gravity, N.
    pub external: [f64; 2],
}

const ZERO: ForceAndStiffness = ([0.0; 2], [[0.0; 2]; 2]);

/// e^{iθ}. The stage angles of an adaptive step are below 0.8 rad, where the Taylor series to
/// θ¹⁷ is exact to round-off (remainder θ¹⁸/18! < 3e-18) and costs a third of libm's `sin_cos`,
/// which profiling showed to be a fifth of a run. Larger angles go to libm.
#[inline(always)]
pub(crate) fn rotation(theta: f64) -> Complex64 {
    if theta.abs() > 0.8 {
        let (s, c) = theta.sin_cos();
        return Complex64::new(c, s);
    }
    let t2 = theta * theta;
    // Horner in θ² on the Taylor coefficients (-1)ⁿ/(2n)! and (-1)ⁿ/(2n+1)!, one multiply-add per
    // term. Below 0.3 rad six terms leave a remainder under 0.3¹⁴/14! < 1e-18.
    const COS: [f64; 9] = [
        1.0,
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
    ];
    const SIN: [f64; 9] = [
        1.0,
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5_040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    // A fixed number of terms per branch, so that each Horner loop unrolls.
    #[inline(always)]
    fn horner<const TERMS: usize>(t2: f64, k: &[f64; 9]) -> f64 {
        let mut v = k[TERMS];
        for n in (0..TERMS).rev() {
            v = v * t2 + k[n];
        }
        v
    }
    // Below 0.1 rad five terms leave a remainder under 0.1¹²/12! < 3e-21.
    let (c, s) = if t2 < 0.01 {
        (horner::<5>(t2, &COS), horner::<5>(t2, &SIN))
    } else if t2 < 0.09 {
        (horner::<6>(t2, &COS), horner::<6>(t2, &SIN))
    } else {
        (horner::<8>(t2, &COS), horner::<8>(t2, &SIN))
    };
    Complex64::new(c, theta * s)
}

impl RotorSystem {
    /// θ_r(t) = ω_r t, rad: the one shaft angle that phases the unbalance, the dynamic offset and
    /// the rub check.
    #[inline]
    pub fn shaft_angle(&self, t: f64) -> f64 {
        self.rotor_angular_speed * t
    }

    /// e_d e^{i(θ_r + θ_d)}, m, at the shaft angle `shaft_angle`; zero without a dynamic offset.
    pub(crate) fn dynamic_offset_at(&self, shaft_angle: f64) -> Complex64 {
        if self.dynamic_eccentricity == 0.0 {
            return Complex64::new(0.0, 0.0);
        }
        Complex64::from_polar(
            self.dynamic_eccentricity,
            shaft_angle + self.dynamic_eccentricity_angle,
        )
    }

    /// The context of the unbalance phasor e^{i(ω_r t + φ_u)}, the dynamic offset, the cage
    /// rotation and e^{2iωt}.
    #[inline]
    fn context_from(
        &self,
        t: f64,
        unbalance: Complex64,
        dynamic_offset: Complex64,
        cage: [f64; 2],
        pulsation: Complex64,
    ) -> StepContext {
        let mut ctx = self.context_at_speed(
            unbalance,
            dynamic_offset,
            cage,
            pulsation,
            self.rotor_angular_speed,
            0.0,
        );
        ctx.drop = match &self.support {
            Support::Nbb(b) => b.ball_drop(t),
            Support::Linear { .. } => None,
        };
        ctx
    }

    /// The context at a time-varying speed (docs/model.md §11.1): the unbalance force
    /// m e_u (ω_r² (cos ψ, sin ψ) + α_r (sin ψ, -cos ψ)) at ψ = θ_r + φ_u, from the phasor
    /// `unbalance` = e^{iψ}, the shaft speed ω_r (rad/s) and its rate α_r (rad/s²); no defect.
    pub(crate) fn context_at_speed(
        &self,
        unbalance: Complex64,
        dynamic_offset: Complex64,
        cage: [f64; 2],
        pulsation: Complex64,
        shaft_speed: f64,
        shaft_acceleration: f64,
    ) -> StepContext {
        let me = self.mass * self.unbalance_eccentricity;
        let (w2, alpha) = (me * shaft_speed * shaft_speed, me * shaft_acceleration);
        StepContext {
            drop: None,
            cage,
            pulsation,
            unbalance,
            dynamic_offset,
            gap_offset: [
                self.static_eccentricity[0] + dynamic_offset.re,
                self.static_eccentricity[1] + dynamic_offset.im,
            ],
            external: [
                w2 * unbalance.re + alpha * unbalance.im,
                w2 * unbalance.im - alpha * unbalance.re - self.mass * self.gravity,
            ],
        }
    }

    /// The predicted next contact change within (0, h) as a [`Kink`], with the cage turning at
    /// `cage_speed` (rad/s); `None` on linear springs.
    #[allow(clippy::too_many_arguments)] // the state, its context and the step
    pub(crate) fn kink_at(
        &self,
        q: [f64; 2],
        v: [f64; 2],
        a: [f64; 2],
        cage: [f64; 2],
        cage_speed: f64,
        h: f64,
    ) -> Option<Kink> {
        match &self.support {
            // F = n K_n (δ̇ (t - t_e))^(3/2): over the step it moves the rotor by about
            // (n K_n / m) δ̇^(3/2) h^(7/2).
            Support::Nbb(b) => {
                b.next_contact_change_at(q, v, a, cage, cage_speed, h)
                    .map(|(tau, rate)| Kink {
                        after_s: tau,
                        displacement_m: b.count * b.contact_stiffness / self.mass
                            * (rate * rate.sqrt())
                            * (h * h * h * h.sqrt()),
                    })
            }
            Support::Linear { .. } => None,
        }
    }

    /// The rub check (§4.4, §4.6) on the gap's eccentricity q + e_s e^{iθ_s} + e_d e^{i(θ_r + θ_d)}
    /// at the shaft angle `shaft_angle`.
    pub(crate) fn check_rub(
        &self,
        t: f64,
        shaft_angle: f64,
        state: &State,
    ) -> Result<(), SolverError> {
        let d = self.dynamic_offset_at(shaft_angle);
        let e = [
            state.q[0] + self.static_eccentricity[0] + d.re,
            state.q[1] + self.static_eccentricity[1] + d.im,
        ];
        self.check_gap(t, e, state)
    }

    /// F_b, what the rotor at `q` (m) applies to the bearings (N), and ∂F_b/∂q (N/m).
    pub(crate) fn bearing_force(&self, q: [f64; 2], ctx: &StepContext) -> ForceAndStiffness {
        match &self.support {
            Support::Nbb(b) => b.force_and_stiffness_with(q, ctx.cage, ctx.drop),
            Support::Linear { stiffness: k } => ([k * q[0], k * q[1]], [[*k, 0.0], [0.0, *k]]),
        }
    }

    /// F_u, the magnetic pull on the rotor at the journal displacement `q` (m), in N, and
    /// ∂F_u/∂q (N/m); zero when the pull is off. It acts on the gap's eccentricity
    /// q + `ctx.gap_offset`, whose derivative by q is the identity (§4.6).
    pub fn ump_force(&self, q: [f64; 2], ctx: &StepContext) -> ForceAndStiffness {
        self.ump.as_ref().map_or(ZERO, |u| {
            u.force_and_stiffness(
                [q[0] + ctx.gap_offset[0], q[1] + ctx.gap_offset[1]],
                ctx.pulsation,
            )
        })
    }

    /// The time-averaged pull F̄_u at the journal displacement `q` (m) and its Jacobian
    /// (§4.4, §4.6): the h₁ term at q + e_s e^{iθ_s}, averaged over one turn of the dynamic
    /// offset when there is one; zero when the pull is off.
    pub fn mean_pull(&self, q: [f64; 2]) -> ForceAndStiffness {
        let Some(u) = self.ump.as_ref() else {
            return ZERO;
        };
        let a = [
            q[0] + self.static_eccentricity[0],
            q[1] + self.static_eccentricity[1],
        ];
        if self.dynamic_eccentricity == 0.0 {
            return u.mean_force_and_stiffness(a);
        }
        let turn = Complex64::from_polar(1.0, std::f64::consts::TAU / MEAN_PULL_ANGLES as f64);
        let mut offset = Complex64::new(self.dynamic_eccentricity, 0.0);
        let (mut f, mut k) = ZERO;
        let weight = 1.0 / MEAN_PULL_ANGLES as f64;
        for _ in 0..MEAN_PULL_ANGLES {
            let (fi, ki) = u.mean_force_and_stiffness([a[0] + offset.re, a[1] + offset.im]);
            for i in 0..2 {
                f[i] += weight * fi[i];
                for j in 0..2 {
                    k[i][j] += weight * ki[i][j];
                }
            }
            offset *= turn;
        }
        (f, k)
    }

    /// R(q) = F_b(q, 0) - F̄_u(q) + m g ŷ and ∂R/∂q: the static residual with the balls at their
    /// t = 0 angles and the time-averaged pull (§6).
    fn static_residual(&self, q: [f64; 2], ctx: &StepContext) -> ForceAndStiffness {
        let (fb, kb) = self.bearing_force(q, ctx);
        let (fu, ku) = self.mean_pull(q);
        (
            [fb[0] - fu[0], fb[1] - fu[1] + self.mass * self.gravity],
            [
                [kb[0][0] - ku[0][0], kb[0][1] - ku[0][1]],
                [kb[1][0] - ku[1][0], kb[1][1] - ku[1][1]],
            ],
        )
    }

    /// Static equilibrium (§6): R(q) = 0. Dynamic relaxation first: the damped rotor settles
    /// under these static forces, which finds the stable equilibrium even where Newton alone
    /// stalls (one ball in contact plus the pull's negative stiffness makes ∂R/∂q singular or
    /// indefinite). Then Newton polishes it to round-off.
    pub(crate) fn static_equilibrium(&self) -> Result<StaticEquilibrium, SolverError> {
        let ctx = self.context(0.0);
        let weight = self.mass * self.gravity;
        let norm = |r: [f64; 2]| r[0].hypot(r[1]);
        let scale = weight.max(1e-3);
        let fail = |detail: String| SolverError::Static {
            what: "static equilibrium (§6)".into(),
            detail,
        };
        let finish = |q: [f64; 2], iterations: u32| {
            let (r, j) = self.static_residual(q, &ctx);
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            StaticEquilibrium {
                position: q,
                residual_n: norm(r),
                stable: det > 0.0 && j[0][0] + j[1][1] > 0.0,
                iterations,
            }
        };
        if norm(self.static_residual([0.0, 0.0], &ctx).0) <= 1e-12 * scale {
            return Ok(finish([0.0, 0.0], 0));
        }
        // A stiffness scale for the relaxation: the support at the gravity-sag estimate.
        let (guess, stiffness) = match &self.support {
            Support::Nbb(b) => {
                let reach = (scale / (b.count * b.contact_stiffness)).powf(2.0 / 3.0);
                let k = 1.5 * b.count * b.contact_stiffness * reach.sqrt();
                let sag = (b.clearance.max(0.0) + reach)
                    .min(0.5 * self.max_eccentricity_ratio * self.air_gap);
                ([0.0, -sag], k)
            }
            Support::Linear { stiffness } => ([0.0, -weight / stiffness], *stiffness),
        };
        let omega = (stiffness / self.mass).sqrt();
        let relaxation = Relaxation {
            system: self,
            ctx,
            damping: 2.0 * self.mass * omega,
        };
        let settings = NewmarkSettings {
            time_step: 0.2 / omega,
            tolerance: 1e-15,
            max_iterations: 100,
        };
        let mut state = initial_state(&relaxation, guess, [0.0, 0.0], 0.0);
        let mut stats = SolverStats::new(crate::config::SolverMethod::Newmark);
        let mut iterations = 0;
        for chunk in 0..400u64 {
            let settled = integrate(
                &relaxation,
                state,
                chunk * 250,
                250,
                &settings,
                &mut stats,
                |_, _, _, _| {},
            );
            state = match settled {
                Ok(s) => s,
                Err(SolverError::Rub {
                    state: at,
                    eccentricity_ratio,
                    ..
                }) => {
                    return Err(fail(format!(
                        "the rotor settles against the stator (at x = {} µm, y = {} µm the gap's \
                         eccentricity ratio {} passes {} of the {} µm air gap): the bearings \
                         cannot hold the rotor there",
                        crate::error::fixed(at.x_um, 2),
                        crate::error::fixed(at.y_um, 2),
                        crate::error::fixed(eccentricity_ratio, 4),
                        self.max_eccentricity_ratio,
                        crate::error::fixed(self.air_gap * 1e6, 2)
                    )))
                }
                Err(e) => return Err(fail(format!("the relaxation toward it failed: {e}"))),
            };
            iterations += 250;
            if norm(self.static_residual(state.q, &ctx).0) < 1e-6 * scale {
                break;
            }
        }
        // Newton polish, keeping the best iterate.
        let mut q = state.q;
        for _ in 0..50 {
            let (r, j) = self.static_residual(q, &ctx);
            if norm(r) < 1e-11 * scale {
                break;
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let dq = [
                (r[0] * j[1][1] - r[1] * j[0][1]) / det,
                (r[1] * j[0][0] - r[0] * j[1][0]) / det,
            ];
            let trial = [q[0] - dq[0], q[1] - dq[1]];
            let improved = norm(self.static_residual(trial, &ctx).0) < norm(r); // false on NaN too
            if !improved {
                break;
            }
            q = trial;
            iterations += 1;
        }
        let result = finish(q, iterations);
        if result.residual_n > 1e-6 * scale {
            return Err(fail(format!(
                "the residual is still {:.3e} N at x = {:.4} µm, y = {:.4} µm",
                result.residual_n,
                q[0] * 1e6,
                q[1] * 1e6
            )));
        }
        Ok(result)
    }
}

/// The solved static equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StaticEquilibrium {
    /// q_static, m.
    pub position: [f64; 2],
    /// |R| left, N.
    pub residual_n: f64,
    /// Whether ∂R/∂q is positive definite there (false e.g. at the centre of a clearance with no
    /// load, or where the pull outweighs the bearings).
    pub stable: bool,
    /// Relaxation steps plus Newton steps.
    pub iterations: u32,
}

/// The rotor under its static forces with critical-scale damping: the dynamics of dynamic
/// relaxation (Underwood 1983), integrated by the same Newmark scheme.
struct Relaxation<'a> {
    system: &'a RotorSystem,
    ctx: StepContext,
    damping: f64,
}

impl DynamicSystem for Relaxation<'_> {
    type Context = ();
    fn mass(&self) -> f64 {
        self.system.mass
    }
    fn damping(&self) -> f64 {
        self.damping
    }
    fn context(&self, _t: f64) {}
    fn internal_force(&self, q: [f64; 2], _: &()) -> ForceAndStiffness {
        self.system.static_residual(q, &self.ctx)
    }
    /// The rub check at rest: the gap's narrowest over a turn of the dynamic offset,
    /// |q + e_s e^{iθ_s}| + e_d (§4.6).
    fn check_accepted(&self, t: f64, state: &State) -> Result<(), SolverError> {
        let s = self.system;
        let e = [
            state.q[0] + s.static_eccentricity[0],
            state.q[1] + s.static_eccentricity[1],
        ];
        let magnitude = e[0].hypot(e[1]);
        let narrowest = if magnitude > 0.0 {
            let reach = (magnitude + s.dynamic_eccentricity) / magnitude;
            [e[0] * reach, e[1] * reach]
        } else {
            [s.dynamic_eccentricity, 0.0]
        };
        s.check_gap(t, narrowest, state)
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
        let one = Complex64::new(1.0, 0.0);
        let shaft = self.shaft_angle(t);
        self.context_from(
            t,
            Complex64::from_polar(1.0, shaft + self.unbalance_phase),
            self.dynamic_offset_at(shaft),
            match &self.support {
                Support::Nbb(b) => b.cage_direction(t),
                Support::Linear { .. } => [1.0, 0.0],
            },
            self.ump.as_ref().map_or(one, |u| u.pulsation(t)),
        )
    }

    /// Rotate the phasors of `base` by their angles over `dt`: the stage angles of one step are
    /// small, so this costs less than fresh `sin_cos` of large arguments. The unbalance and the
    /// dynamic offset turn by the same shaft rotation.
    #[inline]
    fn advance_context(&self, base: &StepContext, t0: f64, dt: f64) -> StepContext {
        // The shaft's turn ω_r dt over the stage.
        let shaft = rotation(self.rotor_angular_speed * dt);
        let unbalance = base.unbalance * shaft;
        let dynamic_offset = if self.dynamic_eccentricity == 0.0 {
            base.dynamic_offset
        } else {
            base.dynamic_offset * shaft
        };
        let cage = match &self.support {
            Support::Nbb(b) => {
                let r = rotation(b.cage_angular_speed * dt);
                let [c0, s0] = base.cage;
                [c0 * r.re - s0 * r.im, s0 * r.re + c0 * r.im]
            }
            Support::Linear { .. } => base.cage,
        };
        let pulsation = match &self.ump {
            Some(u) => base.pulsation * rotation(2.0 * u.supply_angular_speed * dt),
            None => base.pulsation,
        };
        self.context_from(t0 + dt, unbalance, dynamic_offset, cage, pulsation)
    }

    fn step_limit(&self, t: f64) -> f64 {
        match &self.support {
            Support::Nbb(b) => b
                .defect
                .as_ref()
                .map_or(f64::INFINITY, |d| d.step_limit(t, b.balls())),
            Support::Linear { .. } => f64::INFINITY,
        }
    }

    #[inline]
    fn internal_force_only(&self, q: [f64; 2], ctx: &StepContext) -> [f64; 2] {
        let fb = match &self.support {
            Support::Nbb(b) => b.force_with(q, ctx.cage, ctx.drop),
            Support::Linear { stiffness: k } => [k * q[0], k * q[1]],
        };
        let fu = self.ump.as_ref().map_or([0.0; 2], |u| {
            u.force(
                [q[0] + ctx.gap_offset[0], q[1] + ctx.gap_offset[1]],
                ctx.pulsation,
            )
        });
        [
            fb[0] - fu[0] - ctx.external[0],
            fb[1] - fu[1] - ctx.external[1],
        ]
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

    fn next_kink(
        &self,
        q: [f64; 2],
        v: [f64; 2],
        a: [f64; 2],
        ctx: &StepContext,
        h: f64,
    ) -> Option<Kink> {
        let cage_speed = match &self.support {
            Support::Nbb(b) => b.cage_angular_speed,
            Support::Linear { .. } => return None,
        };
        self.kink_at(q, v, a, ctx.cage, cage_speed, h)
    }

    /// The rub check on the gap's eccentricity q + e_s e^{iθ_s} + e_d e^{i(θ_r(t) + θ_d)}
    /// (§4.4, §4.6).
    fn check_accepted(&self, t: f64, state: &State) -> Result<(), SolverError> {
        self.check_rub(t, self.shaft_angle(t), state)
    }
}

impl RotorSystem {
    /// A rub error when the gap's eccentricity `e` (m) reaches ε_max δ0.
    pub(crate) fn check_gap(&self, t: f64, e: [f64; 2], state: &State) -> Result<(), SolverError> {
        let limit = self.max_eccentricity_ratio * self.air_gap;
        let e_sq = e[0] * e[0] + e[1] * e[1];
        if e_sq >= limit * limit {
            return Err(SolverError::Rub {
                time_s: t,
                eccentricity_ratio: e_sq.sqrt() / self.air_gap,
                limit: self.max_eccentricity_ratio,
                angle_deg: e[1].atan2(e[0]).to_degrees(),
                state: StateSnapshot::new(state.q, state.v),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::rotation;

    #[test]
    fn small_angle_rotation_matches_libm_to_round_off() {
        for i in -1000..=1000 {
            let theta = 0.9 * i as f64 / 1000.0;
            let r = rotation(theta);
            let (s, c) = theta.sin_cos();
            assert!(
                (r.re - c).abs() < 2e-16 && (r.im - s).abs() < 2e-16,
                "θ = {theta}"
            );
        }
    }
}
