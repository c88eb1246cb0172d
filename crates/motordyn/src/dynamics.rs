//! Lyapunov exponents (docs/model.md §12): the variational equations φ' = J(t, y) φ integrated
//! beside the state y' = f(t, y) by the same DOP853, with the analytic Jacobians of the force
//! models, and Benettin's renormalisation (Benettin, Galgani, Giorgilli & Strelcyn, Meccanica 15,
//! 1980): every interval the tangent vectors are orthonormalised (modified Gram-Schmidt, the QR
//! factorisation), and the logarithms of the diagonal of R summed. λ_k = Σ ln R_kk / T.

use serde::Serialize;

use crate::error::{SolverError, StateSnapshot};
use crate::solve::{integrate_first_order, Dop853Settings, DynamicSystem, FirstOrderSystem};
use crate::solve::{SampleTimes, SolverStats};

/// A first-order system y' = f(t, y) of `D` components with its Jacobian ∂f/∂y.
pub trait Variational<const D: usize> {
    /// Everything that depends on time only.
    type Context;
    /// The context at `t`.
    fn context(&self, t: f64) -> Self::Context;
    /// The context at `t0 + dt` from the one at `t0`.
    fn advance_context(&self, _base: &Self::Context, t0: f64, dt: f64) -> Self::Context {
        self.context(t0 + dt)
    }
    /// f(t, y).
    fn rhs(&self, ctx: &Self::Context, y: &[f64; D]) -> [f64; D];
    /// ∂f/∂y at (t, y), row by row.
    fn jacobian(&self, ctx: &Self::Context, y: &[f64; D]) -> [[f64; D]; D];
}

/// The rigid rotor's (q, v) with J = [[0, I], [-K/m, -(c/m) I]], K = ∂F_int/∂q of the force
/// models (docs/model.md §5).
#[derive(Debug, Clone, Copy)]
pub struct RigidVariational<'a, S: DynamicSystem> {
    /// The rotor.
    pub system: &'a S,
}

impl<S: DynamicSystem> Variational<4> for RigidVariational<'_, S> {
    type Context = S::Context;

    fn context(&self, t: f64) -> S::Context {
        self.system.context(t)
    }

    fn advance_context(&self, base: &S::Context, t0: f64, dt: f64) -> S::Context {
        self.system.advance_context(base, t0, dt)
    }

    fn rhs(&self, ctx: &S::Context, y: &[f64; 4]) -> [f64; 4] {
        let (m, c) = (self.system.mass(), self.system.damping());
        let f = self.system.internal_force_only([y[0], y[1]], ctx);
        [y[2], y[3], -(c * y[2] + f[0]) / m, -(c * y[3] + f[1]) / m]
    }

    fn jacobian(&self, ctx: &S::Context, y: &[f64; 4]) -> [[f64; 4]; 4] {
        let (m, c) = (self.system.mass(), self.system.damping());
        let (_, k) = self.system.internal_force([y[0], y[1]], ctx);
        [
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [-k[0][0] / m, -k[0][1] / m, -c / m, 0.0],
            [-k[1][0] / m, -k[1][1] / m, 0.0, -c / m],
        ]
    }
}

/// The state and `K` tangent vectors as one first-order system of `N` = D (1 + K) components:
/// y first, then φ_1, …, φ_K.
struct Tangent<'a, V, const D: usize, const K: usize> {
    system: &'a V,
}

impl<V: Variational<D>, const D: usize, const K: usize, const N: usize> FirstOrderSystem<N>
    for Tangent<'_, V, D, K>
{
    type Context = V::Context;

    fn context(&self, t: f64) -> V::Context {
        self.system.context(t)
    }

    fn advance_context(&self, base: &V::Context, t0: f64, dt: f64) -> V::Context {
        self.system.advance_context(base, t0, dt)
    }

    fn rhs(&self, ctx: &V::Context, z: &[f64; N]) -> [f64; N] {
        let y: [f64; D] = std::array::from_fn(|i| z[i]);
        let f = self.system.rhs(ctx, &y);
        let j = self.system.jacobian(ctx, &y);
        let mut out = [0.0; N];
        out[..D].copy_from_slice(&f);
        for k in 0..K {
            let phi = &z[D * (k + 1)..D * (k + 2)];
            for (i, row) in j.iter().enumerate() {
                out[D * (k + 1) + i] = row.iter().zip(phi).map(|(a, b)| a * b).sum();
            }
        }
        out
    }

    fn displacement_scale(&self, z: &[f64; N]) -> f64 {
        z[..D].iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    fn check_accepted(&self, _t: f64, _z: &[f64; N], _f: &[f64; N]) -> Result<(), SolverError> {
        Ok(())
    }

    fn snapshot(&self, z: &[f64; N]) -> StateSnapshot {
        let at = |i: usize| z.get(i).copied().unwrap_or(0.0);
        StateSnapshot::new([at(0), at(1)], [at(2), at(3)])
    }
}

/// The exponents and how they converged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LyapunovSpectrum {
    /// λ_1 ≥ … ≥ λ_K, 1/s.
    pub lyapunov_per_s: Vec<f64>,
    /// (t, the estimates at t) after each renormalisation interval, s and 1/s.
    pub history: Vec<(f64, Vec<f64>)>,
    /// The integrator's statistics.
    pub stats: SolverStats,
}

/// How long and how finely.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovSettings {
    /// Integrated before the exponents are summed (the state settles; the tangent vectors align),
    /// s.
    pub transient_s: f64,
    /// Summed over, s.
    pub duration_s: f64,
    /// Between renormalisations, s.
    pub interval_s: f64,
    /// Absolute tolerance of the tangent vectors' components (they are unit vectors after each
    /// renormalisation).
    pub atol_tangent: f64,
}

/// Orthonormalise the `K` vectors in `z[D..]` by modified Gram-Schmidt; returns ln R_kk.
fn renormalise<const D: usize, const K: usize, const N: usize>(z: &mut [f64; N]) -> [f64; K] {
    let mut logs = [0.0; K];
    for k in 0..K {
        for j in 0..k {
            let dot: f64 = (0..D)
                .map(|i| z[D * (j + 1) + i] * z[D * (k + 1) + i])
                .sum();
            for i in 0..D {
                z[D * (k + 1) + i] -= dot * z[D * (j + 1) + i];
            }
        }
        let norm = (0..D)
            .map(|i| z[D * (k + 1) + i].powi(2))
            .sum::<f64>()
            .sqrt();
        logs[k] = norm.ln();
        for i in 0..D {
            z[D * (k + 1) + i] /= norm;
        }
    }
    logs
}

/// The `K` largest Lyapunov exponents of `system` from `y0` at `t0`, with `atol` on the state
/// and `settings`' rtol and caps. `N` must be D (1 + K).
pub fn lyapunov_exponents<V, const D: usize, const K: usize, const N: usize>(
    system: &V,
    y0: [f64; D],
    t0: f64,
    atol: &[f64; D],
    dop853: &Dop853Settings,
    settings: &LyapunovSettings,
) -> Result<LyapunovSpectrum, SolverError>
where
    V: Variational<D>,
{
    assert!(
        N == D * (1 + K) && K <= D,
        "N = D (1 + K) components, K ≤ D"
    );
    let tangent = Tangent::<V, D, K> { system };
    let mut z = [0.0; N];
    z[..D].copy_from_slice(&y0);
    for k in 0..K {
        z[D * (k + 1) + k] = 1.0;
    }
    let tolerance: [f64; N] = std::array::from_fn(|i| {
        if i < D {
            atol[i]
        } else {
            settings.atol_tangent
        }
    });
    let mut stats = SolverStats::new(crate::config::SolverMethod::Dop853);
    let intervals_before = (settings.transient_s / settings.interval_s).ceil() as u64;
    let intervals = (settings.duration_s / settings.interval_s).ceil().max(1.0) as u64;
    let mut sums = [0.0; K];
    let mut history = Vec::with_capacity(intervals as usize);
    let mut t = t0;
    for n in 0..intervals_before + intervals {
        // A product, never an accumulated sum.
        let end = SampleTimes {
            start: t0 + (n + 1) as f64 * settings.interval_s,
            rate: 1.0,
            count: 1,
        };
        let (next, _) = integrate_first_order(
            &tangent,
            z,
            t,
            &end,
            &tolerance,
            dop853,
            &mut stats,
            |_, _, _, _| {},
        )?;
        z = next;
        t = end.start;
        let logs = renormalise::<D, K, N>(&mut z);
        if n >= intervals_before {
            for k in 0..K {
                sums[k] += logs[k];
            }
            let elapsed = (n + 1 - intervals_before) as f64 * settings.interval_s;
            history.push((t, sums.iter().map(|s| s / elapsed).collect()));
        }
    }
    let total = intervals as f64 * settings.interval_s;
    Ok(LyapunovSpectrum {
        lyapunov_per_s: sums.iter().map(|s| s / total).collect(),
        history,
        stats,
    })
}
