//! The rigid rotor at a time-varying speed (docs/model.md §11.1): the equations of §5 with the
//! unbalance, the cage and the pull's pulsation on the phases of a [`SpeedSchedule`], and the
//! unbalance's tangential force m e_u α_r of the angular acceleration.

use num_complex::Complex64;
use std::f64::consts::TAU;

use crate::error::SolverError;
use crate::model::magnetic::MagneticPull;
use crate::model::profile::SpeedSchedule;
use crate::model::rotor::{rotation, RotorSystem, StepContext, Support};
use crate::solve::{DynamicSystem, ForceAndStiffness, Kink, State};

/// A [`RotorSystem`] whose speed follows `schedule`.
#[derive(Debug, Clone, Copy)]
pub struct TransientRotor<'a> {
    /// The force models and the rotor, at the thermal state of the moment.
    pub rotor: &'a RotorSystem,
    /// f_s(t), the slip and the cage ratio.
    pub schedule: &'a SpeedSchedule,
    /// The geometry moving linearly over a warm-up's thermal step; `None`: the rotor's own.
    pub ramp: Option<GeometryRamp<'a>>,
}

/// The bearing clearance and the pull over one thermal step [`t0`, `t1`] (docs/model.md §11.2):
/// γ0 linear in time between its values at the ends, and the pull the same blend of the pulls
/// at the ends' air gaps, so that the dynamics see no jump from one step to the next. Held
/// outside the step.
#[derive(Debug, Clone, Copy)]
pub struct GeometryRamp<'a> {
    /// s.
    pub t0: f64,
    /// s.
    pub t1: f64,
    /// γ0 at t0 and at t1, m.
    pub clearance: [f64; 2],
    /// The pull at t0's and t1's geometry, when the case has a pull.
    pub pulls: Option<[&'a MagneticPull; 2]>,
}

impl GeometryRamp<'_> {
    /// The weight of the end at `t`, in [0, 1].
    fn weight(&self, t: f64) -> f64 {
        ((t - self.t0) / (self.t1 - self.t0)).clamp(0.0, 1.0)
    }
}

/// The context of one instant: the rotor's, and the cage speed the contact prediction needs.
#[derive(Debug, Clone, Copy)]
pub struct TransientContext {
    /// The phasors and the external force.
    pub step: StepContext,
    /// ω_c, rad/s.
    pub cage_speed: f64,
    /// e^{iθ_r}.
    shaft: Complex64,
    /// e^{iθ_c}.
    cage: Complex64,
    /// The ramp's weight of its end, in [0, 1] (0 without a ramp).
    weight: f64,
}

impl TransientRotor<'_> {
    /// The context from the phasors at `t`: e^{i(θ_r + φ_u)}, e^{iθ_r}, e^{iθ_c}, e^{2iθ_s}.
    fn assemble(
        &self,
        t: f64,
        unbalance: Complex64,
        shaft: Complex64,
        cage: Complex64,
        pulsation: Complex64,
    ) -> TransientContext {
        let (f, slope) = self.schedule.profile.frequency(t);
        let k = TAU * self.schedule.rotor_per_supply();
        let r = self.rotor;
        let dynamic_offset = if r.dynamic_eccentricity == 0.0 {
            Complex64::new(0.0, 0.0)
        } else {
            shaft * Complex64::from_polar(r.dynamic_eccentricity, r.dynamic_eccentricity_angle)
        };
        let cage_direction = match &r.support {
            Support::Nbb(_) => [cage.re, cage.im],
            Support::Linear { .. } => [1.0, 0.0],
        };
        let pulsation = if r.ump.is_some() {
            pulsation
        } else {
            Complex64::new(1.0, 0.0)
        };
        TransientContext {
            step: r.context_at_speed(
                unbalance,
                dynamic_offset,
                cage_direction,
                pulsation,
                k * f,
                k * slope,
            ),
            cage_speed: self.schedule.cage_ratio * k * f,
            shaft,
            cage,
            weight: self.ramp.map_or(0.0, |g| g.weight(t)),
        }
    }

    /// F_b and F_u at `q` (m), N, and their Jacobians when `STIFFNESS`, at the geometry of the
    /// moment.
    #[inline]
    fn evaluate<const STIFFNESS: bool>(
        &self,
        q: [f64; 2],
        ctx: &TransientContext,
    ) -> (ForceAndStiffness, ForceAndStiffness) {
        let Some(g) = &self.ramp else {
            let r = self.rotor;
            return if STIFFNESS {
                (r.bearing_force(q, &ctx.step), r.ump_force(q, &ctx.step))
            } else {
                let fb = match &r.support {
                    Support::Nbb(b) => b.force(q, ctx.step.cage),
                    Support::Linear { stiffness: k } => [k * q[0], k * q[1]],
                };
                (
                    (fb, [[0.0; 2]; 2]),
                    (r.ump_force(q, &ctx.step).0, [[0.0; 2]; 2]),
                )
            };
        };
        let w = ctx.weight;
        let blend = |a: ForceAndStiffness, b: ForceAndStiffness| -> ForceAndStiffness {
            (
                std::array::from_fn(|i| (1.0 - w) * a.0[i] + w * b.0[i]),
                std::array::from_fn(|i| {
                    std::array::from_fn(|j| (1.0 - w) * a.1[i][j] + w * b.1[i][j])
                }),
            )
        };
        let bearing = match &self.rotor.support {
            Support::Nbb(b) => {
                let clearance = (1.0 - w) * g.clearance[0] + w * g.clearance[1];
                if STIFFNESS {
                    b.force_and_stiffness_at(q, ctx.step.cage, clearance)
                } else {
                    (b.force_at(q, ctx.step.cage, clearance), [[0.0; 2]; 2])
                }
            }
            Support::Linear { stiffness: k } => ([k * q[0], k * q[1]], [[*k, 0.0], [0.0, *k]]),
        };
        let pull = match g.pulls {
            Some([a, b]) => {
                let at = [q[0] + ctx.step.gap_offset[0], q[1] + ctx.step.gap_offset[1]];
                let p = ctx.step.pulsation;
                if STIFFNESS {
                    blend(a.force_and_stiffness(at, p), b.force_and_stiffness(at, p))
                } else {
                    blend(
                        (a.force(at, p), [[0.0; 2]; 2]),
                        (b.force(at, p), [[0.0; 2]; 2]),
                    )
                }
            }
            None => ([0.0; 2], [[0.0; 2]; 2]),
        };
        (bearing, pull)
    }

    /// F_b and F_u at `q` (m), N, at the geometry of the moment.
    pub fn forces(&self, q: [f64; 2], ctx: &TransientContext) -> ([f64; 2], [f64; 2]) {
        let (b, u) = self.evaluate::<false>(q, ctx);
        (b.0, u.0)
    }
}

impl DynamicSystem for TransientRotor<'_> {
    type Context = TransientContext;

    fn mass(&self) -> f64 {
        self.rotor.mass
    }

    fn damping(&self) -> f64 {
        self.rotor.damping
    }

    fn context(&self, t: f64) -> TransientContext {
        let p = self.schedule.phases(t);
        let shaft = Complex64::from_polar(1.0, p.shaft);
        self.assemble(
            t,
            Complex64::from_polar(1.0, p.shaft + self.rotor.unbalance_phase),
            shaft,
            Complex64::from_polar(1.0, p.cage),
            Complex64::from_polar(1.0, 2.0 * p.supply),
        )
    }

    /// The phasors of `base` turned by the exact phase increments over `dt`.
    #[inline]
    fn advance_context(&self, base: &TransientContext, t0: f64, dt: f64) -> TransientContext {
        let supply = TAU * self.schedule.profile.cycles_between(t0, dt);
        let shaft_turn = supply * self.schedule.rotor_per_supply();
        let shaft = rotation(shaft_turn);
        let b = &base.step;
        self.assemble(
            t0 + dt,
            b.unbalance * shaft,
            base.shaft * shaft,
            base.cage * rotation(self.schedule.cage_ratio * shaft_turn),
            b.pulsation * rotation(2.0 * supply),
        )
    }

    /// F_int = F_b - F_u - F_ext.
    #[inline]
    fn internal_force(&self, q: [f64; 2], ctx: &TransientContext) -> ForceAndStiffness {
        let ((fb, kb), (fu, ku)) = self.evaluate::<true>(q, ctx);
        let e = ctx.step.external;
        (
            [fb[0] - fu[0] - e[0], fb[1] - fu[1] - e[1]],
            std::array::from_fn(|i| std::array::from_fn(|j| kb[i][j] - ku[i][j])),
        )
    }

    #[inline]
    fn internal_force_only(&self, q: [f64; 2], ctx: &TransientContext) -> [f64; 2] {
        let (fb, fu) = self.forces(q, ctx);
        let e = ctx.step.external;
        [fb[0] - fu[0] - e[0], fb[1] - fu[1] - e[1]]
    }

    fn next_kink(
        &self,
        q: [f64; 2],
        v: [f64; 2],
        a: [f64; 2],
        ctx: &TransientContext,
        h: f64,
    ) -> Option<Kink> {
        self.rotor
            .kink_at(q, v, a, ctx.step.cage, ctx.cage_speed, h)
    }

    fn check_accepted(&self, t: f64, state: &State) -> Result<(), SolverError> {
        self.rotor.check_rub(t, self.schedule.shaft_angle(t), state)
    }
}
