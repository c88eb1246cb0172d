//! Time integration of the rotor equations (docs/model.md §6): the study's Newmark
//! average-acceleration scheme with Newton-Raphson (`newmark`) and an explicit embedded
//! Runge-Kutta pair of order 8(5,3) with step-size control and dense output (`dop853`).
//! Both integrate the same [`DynamicSystem`]; neither allocates while stepping.

use serde::Serialize;

use crate::config::SolverMethod;
use crate::error::SolverError;

pub(crate) mod dop853;
pub(crate) mod newmark;

pub use dop853::{integrate_first_order, integrate_sampled, Dop853Settings, SampleTimes};
pub use newmark::{initial_state, integrate, NewmarkSettings};

/// An internal force F(q) and its tangent stiffness ∂F/∂q, as the force models return them.
pub type ForceAndStiffness = ([f64; 2], [[f64; 2]; 2]);

/// A two-degree-of-freedom system m q̈ + c q̇ + F_int(q, t) = 0 with isotropic mass and damping.
pub trait DynamicSystem {
    /// Everything that depends on time only, computed once per step (or per stage).
    type Context;
    /// Mass m, kg.
    fn mass(&self) -> f64;
    /// Viscous damping c per direction, N·s/m.
    fn damping(&self) -> f64;
    /// The context at time `t` (s).
    fn context(&self, t: f64) -> Self::Context;
    /// The context at `t0 + dt` from the one at `t0`, for the stages of one step. Systems whose
    /// context is a set of rotations override it to rotate instead of recomputing.
    fn advance_context(&self, _base: &Self::Context, t0: f64, dt: f64) -> Self::Context {
        self.context(t0 + dt)
    }
    /// F_int = (everything but inertia and damping on the left-hand side) and ∂F_int/∂q.
    fn internal_force(&self, q: [f64; 2], ctx: &Self::Context) -> ForceAndStiffness;
    /// F_int alone, for the explicit method that needs no Jacobian.
    fn internal_force_only(&self, q: [f64; 2], ctx: &Self::Context) -> [f64; 2] {
        self.internal_force(q, ctx).0
    }
    /// The first point within (0, h) after `t` at which the force law is predicted to lose
    /// smoothness (a ball entering or leaving contact), from the state and its acceleration at
    /// `t`; `None` if there is none or the system is smooth.
    fn next_kink(
        &self,
        _q: [f64; 2],
        _v: [f64; 2],
        _a: [f64; 2],
        _ctx: &Self::Context,
        _h: f64,
    ) -> Option<Kink> {
        None
    }
    /// The longest step the explicit method may take from `t`, s: a short feature of the force
    /// law in time (a ball crossing a defect) that its stages could step over otherwise.
    fn step_limit(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    /// Called on every accepted step (e.g. the rub check); never inside a Newton trial or a stage.
    fn check_accepted(&self, _t: f64, _state: &State) -> Result<(), SolverError> {
        Ok(())
    }
}

/// A first-order system y' = f(t, y) of at most `N` components, the form the explicit method
/// integrates: the rigid rotor's (q, v) through [`DynamicSystem`], or the reduced coordinates of
/// the flexible rotor and their rates (docs/model.md §10.3).
pub trait FirstOrderSystem<const N: usize> {
    /// Everything that depends on time only.
    type Context;
    /// The context at time `t` (s).
    fn context(&self, t: f64) -> Self::Context;
    /// The context at `t0 + dt` from the one at `t0`.
    fn advance_context(&self, base: &Self::Context, t0: f64, dt: f64) -> Self::Context;
    /// f(t, y); components beyond the system's own are zero.
    fn rhs(&self, ctx: &Self::Context, y: &[f64; N]) -> [f64; N];
    /// The next predicted kink of the force law within (0, h) from the state `y` with rates `f`.
    fn next_kink(
        &self,
        _y: &[f64; N],
        _f: &[f64; N],
        _ctx: &Self::Context,
        _h: f64,
    ) -> Option<Kink> {
        None
    }
    /// The largest displacement in `y`, m, that a kink's size is judged against.
    fn displacement_scale(&self, y: &[f64; N]) -> f64;
    /// The longest step from `t`, s.
    fn step_limit(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    /// The check of every accepted step (the rub check), with the state `y` and its rates `f`.
    fn check_accepted(&self, t: f64, y: &[f64; N], f: &[f64; N]) -> Result<(), SolverError>;
    /// The state as an error reports it.
    fn snapshot(&self, y: &[f64; N]) -> crate::error::StateSnapshot;
}

/// A predicted kink of the force law: a term that grows as (t - t_e)^(3/2) from `after_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kink {
    /// t_e - t, s.
    pub after_s: f64,
    /// The displacement that term alone makes over the step of size h, (F/m) h², m: the scale of
    /// the error it can cause, which decides whether the step is worth cutting.
    pub displacement_m: f64,
}

/// The state of the rotor centre at one time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct State {
    /// Displacement (x, y), m.
    pub q: [f64; 2],
    /// Velocity, m/s.
    pub v: [f64; 2],
    /// Acceleration, m/s².
    pub a: [f64; 2],
}

/// What a user debugging a slow or diverging run needs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolverStats {
    /// The integrator used.
    pub method: SolverMethod,
    /// Accepted steps.
    pub steps: u64,
    /// Steps the error control rejected (always 0 for Newmark).
    pub rejected_steps: u64,
    /// Accepted steps that ended just past a ball's predicted contact change (DOP853).
    pub contact_cuts: u64,
    /// Evaluations of the force model: with its Jacobian for Newmark, without for DOP853.
    pub force_evaluations: u64,
    /// Smallest accepted step, s.
    pub min_step_s: f64,
    /// Largest accepted step, s.
    pub max_step_s: f64,
    /// The time covered by accepted steps, s.
    pub integrated_s: f64,
    /// Residual and Jacobian evaluations (Newmark).
    pub newton_iterations: u64,
    /// Most Newton iterations in one step (Newmark).
    pub newton_iterations_max: u32,
    /// Largest |R| (N) at the last evaluated iterate of any step, i.e. before its final
    /// increment of size < tolerance was applied (Newmark).
    pub worst_residual_n: f64,
}

impl SolverStats {
    /// All counts zero, for a run with `method`.
    pub fn new(method: SolverMethod) -> Self {
        SolverStats {
            method,
            steps: 0,
            rejected_steps: 0,
            contact_cuts: 0,
            force_evaluations: 0,
            min_step_s: 0.0,
            max_step_s: 0.0,
            integrated_s: 0.0,
            newton_iterations: 0,
            newton_iterations_max: 0,
            worst_residual_n: 0.0,
        }
    }

    /// Count one accepted step of size `h`.
    pub(crate) fn accept(&mut self, h: f64) {
        if self.steps == 0 {
            self.min_step_s = h;
            self.max_step_s = h;
        } else {
            self.min_step_s = self.min_step_s.min(h);
            self.max_step_s = self.max_step_s.max(h);
        }
        self.steps += 1;
        self.integrated_s += h;
    }

    /// Mean accepted step, s (the exact step when it is fixed).
    pub fn mean_step_s(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else if self.min_step_s == self.max_step_s {
            self.min_step_s // a fixed step, exactly (the sum drifts by round-off)
        } else {
            self.integrated_s / self.steps as f64
        }
    }

    /// Newton iterations per accepted step (Newmark).
    pub fn newton_iterations_mean(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.newton_iterations as f64 / self.steps as f64
        }
    }
}
