//! The explicit embedded Runge-Kutta pair of order 8(5,3) of Dormand and Prince, "DOP853"
//! (Hairer, Nørsett & Wanner, Solving Ordinary Differential Equations I, 2nd ed., §II.10, and
//! their published dop853.f), with its 7th-order dense output (docs/model.md §6).
//!
//! Written here rather than taken from a crate: `ode_solvers` 0.6 has a wrong node (c₁₂ = 0
//! instead of 1) that breaks time-dependent systems, and neither it nor `differential-equations`
//! offers per-component tolerances together with dense output computed only on the steps that
//! hold a sample (README, "Integrators", has the measured comparison). The rotor is written as the
//! first-order system y = (q, v), y' = (v, -(c v + F_int(q, t))/m).
//!
//! Samples come from the dense output at exactly their times; steps are never shortened onto
//! them. The stepping loop works on fixed-size arrays and allocates nothing.

use serde::Serialize;

use super::{DynamicSystem, FirstOrderSystem, Kink, SolverStats, State};
use crate::error::{SolverError, StateSnapshot};

/// Tolerances and caps of the adaptive method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Dop853Settings {
    /// Relative tolerance on every state component.
    pub rtol: f64,
    /// Absolute tolerance on the displacements, m.
    pub atol_displacement: f64,
    /// Absolute tolerance on the velocities, m/s.
    pub atol_velocity: f64,
    /// Largest step, s.
    pub max_step: f64,
    /// Accepted plus rejected steps before the run is an error.
    pub max_steps: u64,
}

/// Sample times t_n = start + n / rate, n = 0 … count - 1 (docs/model.md §6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleTimes {
    /// Time of the first sample, s.
    pub start: f64,
    /// Sample rate, Hz.
    pub rate: f64,
    /// Number of samples.
    pub count: u64,
}

impl SampleTimes {
    /// Time of sample `n` (from 0), s: a product, never an accumulated sum.
    pub fn time(&self, n: u64) -> f64 {
        self.start + n as f64 / self.rate
    }
}

// Hairer's coefficients (dop853.f; the same values as scipy's dop853_coefficients.py): the nodes
// C, the stages A (rows 12-15: the new point, then the three extra dense-output stages), the
// 5th- and 3rd-order error weights E5 and E3, and the dense-output rows D.
const C: [f64; 16] = [
    0.0,
    0.05260015195876773,
    0.0789002279381516,
    0.1183503419072274,
    0.2816496580927726,
    0.3333333333333333,
    0.25,
    0.3076923076923077,
    0.6512820512820513,
    0.6,
    0.8571428571428571,
    1.0,
    1.0,
    0.1,
    0.2,
    0.7777777777777778,
];
const A: [[f64; 16]; 16] = [
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        0.05260015195876773,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.0197250569845379,
        0.0591751709536137,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.02958758547680685,
        0.0,
        0.08876275643042054,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.2413651341592667,
        0.0,
        -0.8845494793282861,
        0.924834003261792,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037037037037037035,
        0.0,
        0.0,
        0.17082860872947386,
        0.12546768756682242,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037109375,
        0.0,
        0.0,
        0.17025221101954405,
        0.06021653898045596,
        -0.017578125,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03709200011850479,
        0.0,
        0.0,
        0.17038392571223998,
        0.10726203044637328,
        -0.015319437748624402,
        0.008273789163814023,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.6241109587160757,
        0.0,
        0.0,
        -3.3608926294469414,
        -0.868219346841726,
        27.59209969944671,
        20.154067550477894,
        -43.48988418106996,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.47766253643826434,
        0.0,
        0.0,
        -2.4881146199716677,
        -0.590290826836843,
        21.230051448181193,
        15.279233632882423,
        -33.28821096898486,
        -0.020331201708508627,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.9371424300859873,
        0.0,
        0.0,
        5.186372428844064,
        1.0914373489967295,
        -8.149787010746927,
        -18.52006565999696,
        22.739487099350505,
        2.4936055526796523,
        -3.0467644718982196,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.273310147516538,
        0.0,
        0.0,
        -10.53449546673725,
        -2.0008720582248625,
        -17.9589318631188,
        27.94888452941996,
        -2.8589982771350235,
        -8.87285693353063,
        12.360567175794303,
        0.6433927460157636,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.054293734116568765,
        0.0,
        0.0,
        0.0,
        0.0,
        4.450312892752409,
        1.8915178993145003,
        -5.801203960010585,
        0.3111643669578199,
        -0.1521609496625161,
        0.20136540080403034,
        0.04471061572777259,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.056167502283047954,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.25350021021662483,
        -0.2462390374708025,
        -0.12419142326381637,
        0.15329179827876568,
        0.00820105229563469,
        0.007567897660545699,
        -0.008298,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03183464816350214,
        0.0,
        0.0,
        0.0,
        0.0,
        0.028300909672366776,
        0.053541988307438566,
        -0.05492374857139099,
        0.0,
        0.0,
        -0.00010834732869724932,
        0.0003825710908356584,
        -0.00034046500868740456,
        0.1413124436746325,
        0.0,
        0.0,
    ],
    [
        -0.42889630158379194,
        0.0,
        0.0,
        0.0,
        0.0,
        -4.697621415361164,
        7.683421196062599,
        4.06898981839711,
        0.3567271874552811,
        0.0,
        0.0,
        0.0,
        -0.0013990241651590145,
        2.9475147891527724,
        -9.15095847217987,
        0.0,
    ],
];
const E5: [f64; 12] = [
    0.01312004499419488,
    0.0,
    0.0,
    0.0,
    0.0,
    -1.2251564463762044,
    -0.4957589496572502,
    1.6643771824549864,
    -0.35032884874997366,
    0.3341791187130175,
    0.08192320648511571,
    -0.022355307863886294,
];
const E3: [f64; 12] = [
    -0.18980075407240762,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450312892752409,
    1.8915178993145003,
    -5.801203960010585,
    -0.4226823213237919,
    -0.1521609496625161,
    0.20136540080403034,
    0.02265179219836082,
];
const D: [[f64; 16]; 4] = [
    [
        -8.428938276109013,
        0.0,
        0.0,
        0.0,
        0.0,
        0.5667149535193777,
        -3.0689499459498917,
        2.38466765651207,
        2.117034582445028,
        -0.871391583777973,
        2.2404374302607883,
        0.6315787787694688,
        -0.08899033645133331,
        18.148505520854727,
        -9.194632392478356,
        -4.436036387594894,
    ],
    [
        10.427508642579134,
        0.0,
        0.0,
        0.0,
        0.0,
        242.28349177525817,
        165.20045171727028,
        -374.5467547226902,
        -22.113666853125306,
        7.733432668472264,
        -30.674084731089398,
        -9.332130526430229,
        15.697238121770845,
        -31.139403219565178,
        -9.35292435884448,
        35.81684148639408,
    ],
    [
        19.985053242002433,
        0.0,
        0.0,
        0.0,
        0.0,
        -387.0373087493518,
        -189.17813819516758,
        527.8081592054236,
        -11.57390253995963,
        6.8812326946963,
        -1.0006050966910838,
        0.7777137798053443,
        -2.778205752353508,
        -60.19669523126412,
        84.32040550667716,
        11.99229113618279,
    ],
    [
        -25.69393346270375,
        0.0,
        0.0,
        0.0,
        0.0,
        -154.18974869023643,
        -231.5293791760455,
        357.6391179106141,
        93.40532418362432,
        -37.45832313645163,
        104.0996495089623,
        29.8402934266605,
        -43.53345659001114,
        96.32455395918828,
        -39.17726167561544,
        -149.72683625798564,
    ],
];

/// Step-size control of dop853.f: safety factor, bounds on the step ratio, error exponent 1/8.
const SAFETY: f64 = 0.9;
const MAX_SHRINK: f64 = 1.0 / 0.333;
const MAX_GROWTH: f64 = 6.0;
/// A kink predicted at θ = τ/h in this window, whose (t - t_e)^(3/2) term moves the rotor by
/// more than KINK_SIZE displacement tolerances over the step, cuts the step to KINK_OVERSHOOT · τ
/// and the next one to at most KINK_NEXT_STEP · h. An uncut step's error estimate is about 1e-3
/// to 1e-2 of that size: on the default record 11 % of the uncut steps with a kink below 100
/// tolerances are rejected, 47 % of those at 100-1000 and over 80 % above. The window, overshoot
/// and cap were chosen by the force evaluations of the default record.
const KINK_WINDOW: (f64, f64) = (0.01, 0.95);
const KINK_SIZE: f64 = 100.0;
const KINK_OVERSHOOT: f64 = 1.02;
const KINK_NEXT_STEP: f64 = 0.3;
// A cut step is shorter than the step it replaces.
const _: () = assert!(KINK_OVERSHOOT * KINK_WINDOW.1 < 1.0);

type Vector = [f64; 4];

/// The rigid rotor's (q, v) as the first-order system y = (q, v), y' = (v, -(c v + F_int)/m).
struct Rigid<'a, S: DynamicSystem> {
    system: &'a S,
    damping: f64,
    inv_mass: f64,
}

impl<S: DynamicSystem> FirstOrderSystem<4> for Rigid<'_, S> {
    type Context = S::Context;

    fn context(&self, t: f64) -> S::Context {
        self.system.context(t)
    }

    #[inline(always)]
    fn advance_context(&self, base: &S::Context, t0: f64, dt: f64) -> S::Context {
        self.system.advance_context(base, t0, dt)
    }

    #[inline(always)]
    fn rhs(&self, ctx: &S::Context, y: &Vector) -> Vector {
        let f = self.system.internal_force_only([y[0], y[1]], ctx);
        let c = self.damping;
        [
            y[2],
            y[3],
            -(c * y[2] + f[0]) * self.inv_mass,
            -(c * y[3] + f[1]) * self.inv_mass,
        ]
    }

    fn next_kink(&self, y: &Vector, f: &Vector, ctx: &S::Context, h: f64) -> Option<Kink> {
        self.system
            .next_kink([y[0], y[1]], [y[2], y[3]], [f[2], f[3]], ctx, h)
    }

    fn displacement_scale(&self, y: &Vector) -> f64 {
        y[0].abs().max(y[1].abs())
    }

    fn step_limit(&self, t: f64) -> f64 {
        self.system.step_limit(t)
    }

    fn check_accepted(&self, t: f64, y: &Vector, f: &Vector) -> Result<(), SolverError> {
        self.system.check_accepted(t, &state_of(y, f))
    }

    fn snapshot(&self, y: &Vector) -> StateSnapshot {
        StateSnapshot::new([y[0], y[1]], [y[2], y[3]])
    }
}

fn state_of(y: &Vector, f: &Vector) -> State {
    State {
        q: [y[0], y[1]],
        v: [y[2], y[3]],
        a: [f[2], f[3]],
    }
}

/// y + h Σ_j a_j k_j over the first `n` stages.
#[inline(always)]
fn combine<const N: usize>(
    y: &[f64; N],
    h: f64,
    a: &[f64; 16],
    k: &[[f64; N]; 16],
    n: usize,
) -> [f64; N] {
    // Two partial sums per component halve the chain of dependent multiply-adds.
    let (mut even, mut odd) = ([0.0; N], [0.0; N]);
    let mut j = 0;
    while j + 1 < n {
        for i in 0..N {
            even[i] += a[j] * k[j][i];
            odd[i] += a[j + 1] * k[j + 1][i];
        }
        j += 2;
    }
    if j < n {
        for i in 0..N {
            even[i] += a[j] * k[j][i];
        }
    }
    std::array::from_fn(|i| y[i] + h * (even[i] + odd[i]))
}

/// Integrate from (q0, v0) at `t0` to the last sample time, handing each sample
/// `sample(n, t_n, q, v, context at t_n)` from the dense output. Returns the state at the last
/// sample.
#[allow(clippy::too_many_arguments)] // each one distinct: the system, its start, the record, the settings
pub fn integrate_sampled<S, F>(
    system: &S,
    q0: [f64; 2],
    v0: [f64; 2],
    t0: f64,
    samples: &SampleTimes,
    settings: &Dop853Settings,
    stats: &mut SolverStats,
    mut sample: F,
) -> Result<State, SolverError>
where
    S: DynamicSystem,
    F: FnMut(u64, f64, [f64; 2], [f64; 2], &S::Context),
{
    let rigid = Rigid {
        system,
        damping: system.damping(),
        inv_mass: 1.0 / system.mass(),
    };
    let atol = [
        settings.atol_displacement,
        settings.atol_displacement,
        settings.atol_velocity,
        settings.atol_velocity,
    ];
    let (y, f) = integrate_first_order(
        &rigid,
        [q0[0], q0[1], v0[0], v0[1]],
        t0,
        samples,
        &atol,
        settings,
        stats,
        |n, t, y: &Vector, ctx: &S::Context| sample(n, t, [y[0], y[1]], [y[2], y[3]], ctx),
    )?;
    Ok(state_of(&y, &f))
}

/// Integrate the first-order `system` from `y0` at `t0` to the last sample time with the
/// per-component absolute tolerances `atol` and `settings`' rtol, largest step and step cap,
/// handing each sample `sample(n, t_n, y, context at t_n)` from the dense output. Returns the
/// state and its rates at the last sample.
#[allow(clippy::too_many_arguments)] // each one distinct: the system, its start, the record, the settings
pub fn integrate_first_order<const N: usize, S, F>(
    system: &S,
    y0: [f64; N],
    t0: f64,
    samples: &SampleTimes,
    atol: &[f64; N],
    settings: &Dop853Settings,
    stats: &mut SolverStats,
    mut sample: F,
) -> Result<([f64; N], [f64; N]), SolverError>
where
    S: FirstOrderSystem<N>,
    F: FnMut(u64, f64, &[f64; N], &S::Context),
{
    let rhs = |ctx: &S::Context, y: &[f64; N]| system.rhs(ctx, y);
    let rtol = settings.rtol;

    let mut t = t0;
    let mut y = y0;
    let mut k = [[0.0; N]; 16];
    // The context at the step's start: carried from step to step by `advance_context` (a few
    // rotations instead of fresh `sin_cos` of large arguments), and recomputed from t every
    // REANCHOR steps so that round-off cannot accumulate.
    const REANCHOR: u64 = 64;
    let mut base = system.context(t);
    k[0] = rhs(&base, &y);
    stats.force_evaluations += 1;
    let mut next = 0u64;
    while next < samples.count && samples.time(next) <= t {
        sample(next, samples.time(next), &y, &base);
        next += 1;
    }
    if next == samples.count {
        return Ok((y, k[0]));
    }
    let t_end = samples.time(samples.count - 1);

    let mut h = initial_step(system, &rhs, t, &y, &k[0], atol, rtol, settings.max_step);
    stats.force_evaluations += 1;
    let mut previous_rejected = false;
    loop {
        if stats.steps + stats.rejected_steps >= settings.max_steps {
            return Err(SolverError::TooManySteps {
                time_s: t,
                max_steps: settings.max_steps,
                state: system.snapshot(&y),
            });
        }
        h = h.min(system.step_limit(t));
        let last = t + 1.01 * h >= t_end;
        if last {
            h = t_end - t;
        }
        // A ball that enters or leaves contact inside a step puts a (t - t_e)^(3/2) kink in the
        // force, where the 8th-order error estimate fails: such steps are mostly rejected, often
        // several times. When the system predicts a kink well inside the step, large enough
        // to spoil it, the step ends just past it instead (stepping onto a discontinuity,
        // Hairer, Nørsett & Wanner I §II.6), and the step after it, which starts next to the
        // kink, is capped. The error control still accepts or rejects every step.
        let mut cap = f64::INFINITY;
        let mut cut = false;
        if !last {
            if let Some(kink) = system.next_kink(&y, &k[0], &base, h) {
                let tau = kink.after_s;
                if tau > KINK_WINDOW.0 * h
                    && tau < KINK_WINDOW.1 * h
                    && kink.displacement_m
                        > KINK_SIZE * (atol[0] + rtol * system.displacement_scale(&y))
                {
                    cap = KINK_NEXT_STEP * h;
                    h = KINK_OVERSHOOT * tau;
                    cut = true;
                }
            }
        }
        if h.is_nan() || h <= 16.0 * f64::EPSILON * t.abs().max(1e-3) {
            return Err(SolverError::StepSizeUnderflow {
                time_s: t,
                step_s: h,
                state: system.snapshot(&y),
            });
        }
        for s in 1..12 {
            let ys = combine(&y, h, &A[s], &k, s);
            k[s] = rhs(&system.advance_context(&base, t, C[s] * h), &ys);
        }
        stats.force_evaluations += 11;
        let y_new = combine(&y, h, &A[12], &k, 12);

        // Error estimate of dop853.f: the 5th-order estimate, corrected by the 3rd-order one.
        let (mut err5, mut err3) = (0.0, 0.0);
        for i in 0..N {
            let scale = atol[i] + rtol * y[i].abs().max(y_new[i].abs());
            let (mut e5, mut e3) = (0.0, 0.0);
            for j in 0..12 {
                e5 += E5[j] * k[j][i];
                e3 += E3[j] * k[j][i];
            }
            err5 += (e5 / scale) * (e5 / scale);
            err3 += (e3 / scale) * (e3 / scale);
        }
        let denominator = if err5 + 0.01 * err3 > 0.0 {
            err5 + 0.01 * err3
        } else {
            1.0
        };
        let err = h * err5 / (4.0 * denominator).sqrt();
        if !err.is_finite() || y_new.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::Diverged {
                time_s: t,
                state: system.snapshot(&y),
            });
        }
        let growth = err.sqrt().sqrt().sqrt(); // err^(1/8), cheaper than powf
        if err <= 1.0 {
            let t_new = if last { t_end } else { t + h };
            let end = system.advance_context(&base, t, h);
            k[12] = rhs(&end, &y_new);
            stats.force_evaluations += 1;
            let holds_sample = next < samples.count && samples.time(next) <= t_new;
            let failure = system.check_accepted(t_new, &y_new, &k[12]).err();
            let coefficients = if holds_sample || failure.is_some() {
                // Dense output: three more stages, then the coefficients of the 7th-degree
                // interpolant in θ = (t_n - t)/h.
                for s in 13..16 {
                    let ys = combine(&y, h, &A[s], &k, s);
                    k[s] = rhs(&system.advance_context(&base, t, C[s] * h), &ys);
                }
                stats.force_evaluations += 3;
                dense_coefficients(&k, &y, &y_new, h)
            } else {
                [[0.0; N]; 7]
            };
            if let Some(at_end) = failure {
                // The check failed somewhere in the step: bisect the dense output for the first
                // time it fails, so that the error gives the crossing, not the step's end.
                let state_at = |theta: f64| {
                    let yt = interpolate(&coefficients, &y, theta);
                    let ft: [f64; N] =
                        std::array::from_fn(|i| k[0][i] + theta * (k[12][i] - k[0][i]));
                    (yt, ft)
                };
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    let (yt, ft) = state_at(mid);
                    if system.check_accepted(t + mid * h, &yt, &ft).is_ok() {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let (yt, ft) = state_at(hi);
                return Err(system
                    .check_accepted(t + hi * h, &yt, &ft)
                    .err()
                    .unwrap_or(at_end));
            }
            stats.accept(h);
            stats.contact_cuts += u64::from(cut);
            while holds_sample && next < samples.count && samples.time(next) <= t_new {
                let ts = samples.time(next);
                let out = interpolate(&coefficients, &y, (ts - t) / h);
                let at = system.advance_context(&base, t, ts - t);
                sample(next, ts, &out, &at);
                next += 1;
            }
            k[0] = k[12];
            y = y_new;
            t = t_new;
            base = if stats.steps.is_multiple_of(REANCHOR) {
                system.context(t)
            } else {
                end
            };
            if next == samples.count {
                return Ok((y, k[0]));
            }
            let mut h_new = h / (growth / SAFETY).clamp(1.0 / MAX_GROWTH, MAX_SHRINK);
            if previous_rejected {
                h_new = h_new.min(h);
            }
            h_new = h_new.min(cap);
            h = h_new.min(settings.max_step);
            previous_rejected = false;
        } else {
            stats.rejected_steps += 1;
            h /= MAX_SHRINK.min(growth / SAFETY);
            previous_rejected = true;
        }
    }
}

/// The coefficients of the 7th-degree dense output of one step from its 16 stages (dop853.f's
/// CONTD8 data): y(θ) = y + θ(c0 + (1-θ)(c1 + θ(c2 + (1-θ)(c3 + θ(c4 + (1-θ)(c5 + θ c6)))))).
fn dense_coefficients<const N: usize>(
    k: &[[f64; N]; 16],
    y: &[f64; N],
    y_new: &[f64; N],
    h: f64,
) -> [[f64; N]; 7] {
    let mut coefficients = [[0.0; N]; 7];
    for i in 0..N {
        let dy = y_new[i] - y[i];
        let slope_old = h * k[0][i] - dy;
        coefficients[0][i] = dy;
        coefficients[1][i] = slope_old;
        coefficients[2][i] = dy - h * k[12][i] - slope_old;
        for (r, d) in D.iter().enumerate() {
            let mut sum = 0.0;
            for j in 0..16 {
                sum += d[j] * k[j][i];
            }
            coefficients[3 + r][i] = h * sum;
        }
    }
    coefficients
}

/// The dense output at θ ∈ [0, 1] of the step from `y`.
fn interpolate<const N: usize>(c: &[[f64; N]; 7], y: &[f64; N], theta: f64) -> [f64; N] {
    let theta1 = 1.0 - theta;
    std::array::from_fn(|i| {
        y[i] + theta
            * (c[0][i]
                + theta1
                    * (c[1][i]
                        + theta
                            * (c[2][i]
                                + theta1
                                    * (c[3][i]
                                        + theta
                                            * (c[4][i] + theta1 * (c[5][i] + theta * c[6][i]))))))
    })
}

/// The starting step of dop853.f (HINIT): a first guess from ‖y‖/‖f‖, then one explicit Euler
/// step to estimate the second derivative, so that h⁸ ‖y''‖ ≈ 0.01.
#[allow(clippy::too_many_arguments)]
fn initial_step<const N: usize, S: FirstOrderSystem<N>>(
    system: &S,
    rhs: &impl Fn(&S::Context, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    atol: &[f64; N],
    rtol: f64,
    max_step: f64,
) -> f64 {
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..N {
        let sk = atol[i] + rtol * y[i].abs();
        dnf += (f0[i] / sk) * (f0[i] / sk);
        dny += (y[i] / sk) * (y[i] / sk);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(max_step);
    let y1: [f64; N] = std::array::from_fn(|i| y[i] + h * f0[i]);
    let f1 = rhs(&system.context(t + h), &y1);
    let mut der2: f64 = 0.0;
    for i in 0..N {
        let sk = atol[i] + rtol * y[i].abs();
        der2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let der12 = (der2.sqrt() / h).max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    (100.0 * h).min(h1).min(max_step)
}
