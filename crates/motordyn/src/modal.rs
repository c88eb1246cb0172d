//! Linear rotordynamics (docs/model.md §10.5): the rotor linearised about its static equilibrium,
//! M q̈ + (C + Ω G) q̇ + K q = 0, its damped modes at a speed, and the Campbell diagram with its
//! critical speeds and stability threshold. It works for the rigid rotor (2 DOF, where the
//! results are the closed forms) and for the finite-element rotor.
//!
//! The bearings are linearised from the cage-averaged Hertz law at their static load and current
//! clearance (§5), or are the linear springs of the ump-only and linear cases, or of
//! `bearing.linear_stiffness_n_per_m` when it is set. The pull enters as the Jacobian of its
//! time-averaged force, a negative stiffness.

use nalgebra::{Cholesky, DMatrix, DVector, Schur, SymmetricEigen};
use num_complex::Complex64;
use serde::Serialize;

use crate::error::{Error, SolverError};
use crate::model::bearing::ForceAndStiffness;
use crate::model::bearing::{isotropic, radial_tangential};
use crate::model::flexible::{FlexibleRotor, NodeSupport};
use crate::model::rotor::Support;
use crate::run::Model;

/// Coordinates of one node in the linear system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NodeCoordinates {
    /// Index of x in q.
    pub x: usize,
    /// Index of y in q.
    pub y: usize,
    /// Axial position, m.
    pub position_m: f64,
}

/// M q̈ + (C + Ω G) q̇ + K q = 0 about the static equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// M.
    pub mass: DMatrix<f64>,
    /// C (bearing damping).
    pub damping: DMatrix<f64>,
    /// G per unit spin.
    pub gyroscopic: DMatrix<f64>,
    /// K: shaft, linearised bearings, minus the pull's Jacobian.
    pub stiffness: DMatrix<f64>,
    /// The nodes whose translations make the mode shapes.
    pub nodes: Vec<NodeCoordinates>,
}

/// The direction of a mode's whirl, relative to the spin (from +x toward +y).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Whirl {
    /// With the spin.
    Forward,
    /// Against the spin.
    Backward,
    /// Neither: the orbits are straight lines (|whirl index| < 1e-6), as on anisotropic bearings
    /// at rest.
    Planar,
}

impl Whirl {
    /// "forward" or "backward".
    pub fn name(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
            Whirl::Planar => "planar",
        }
    }
}

/// One damped mode λ = −ζ ω_n + i ω_d.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Damped natural frequency ω_d / 2π, Hz.
    pub frequency_hz: f64,
    /// Undamped natural frequency |λ| / 2π, Hz.
    pub undamped_frequency_hz: f64,
    /// ζ = −Re λ / |λ|; negative when the mode grows.
    pub damping_ratio: f64,
    /// Logarithmic decrement δ = −2π Re λ / Im λ.
    pub log_dec: f64,
    /// Forward, backward or planar whirl.
    pub whirl: Whirl,
    /// (|F|² − |B|²)/(|F|² + |B|²) of the shape's forward and backward circular parts: +1 a
    /// circular forward whirl, −1 backward, 0 a straight line.
    pub whirl_index: f64,
    /// The mode shape, x̂ and ŷ of each node, scaled so that the largest translation is 1 with
    /// phase 0 (x(t) = Re(x̂ e^{λt})).
    #[serde(skip)]
    pub shape: Vec<[Complex64; 2]>,
}

/// The modes at one spin and the real eigenvalues.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModeSet {
    /// The oscillating modes, lowest frequency first.
    pub modes: Vec<Mode>,
    /// Growth rates of real positive eigenvalues (divergence), 1/s, largest first.
    pub divergent_rates_per_s: Vec<f64>,
    /// Decay rates of real negative eigenvalues (overdamped), 1/s, ascending.
    pub overdamped_rates_per_s: Vec<f64>,
}

/// The modes at one speed, as `motordyn modes` writes them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesReport {
    /// The speed, rpm.
    pub speed_rpm: f64,
    /// The rotor model, "jeffcott" or "fe".
    pub rotor_model: &'static str,
    /// The modes, lowest frequency first; zero-frequency and overdamped ones are left out.
    pub modes: Vec<Mode>,
    /// Eigenvalues with a positive real part, non-oscillating (a divergence, such as the pull
    /// outweighing the bearings), 1/s.
    pub divergent_rates_per_s: Vec<f64>,
    /// Real negative eigenvalues (overdamped motions), their decay rates, 1/s.
    pub overdamped_rates_per_s: Vec<f64>,
    /// The node positions of the shapes, m.
    #[serde(skip)]
    pub node_positions_m: Vec<f64>,
}

impl LinearSystem {
    /// The rotor of `model`, linearised about its static equilibrium (§10.5).
    pub fn of_model(model: &Model) -> Result<Self, Error> {
        let system = &model.system;
        let linear_given = model.config.bearing.linear_stiffness_n_per_m.is_some();
        match &model.flexible {
            None => {
                let q = model.equilibrium.position;
                let ctx = crate::solve::DynamicSystem::context(system, 0.0);
                let k_b = match &system.support {
                    Support::Nbb(b) if !linear_given => {
                        let reaction = system.bearing_force(q, &ctx).0;
                        let load = reaction[0].hypot(reaction[1]);
                        let springs = b.equivalent_springs(load)?;
                        let n = if load > 0.0 {
                            [reaction[0] / load, reaction[1] / load]
                        } else {
                            [0.0, 1.0]
                        };
                        radial_tangential(springs.stiffness_y, springs.stiffness_x, n)
                    }
                    _ => isotropic(model.linear_stiffness),
                };
                let j_u = system.mean_pull(q).1;
                let stiffness = DMatrix::from_fn(2, 2, |a, b| k_b[a][b] - j_u[a][b]);
                Ok(LinearSystem {
                    mass: DMatrix::identity(2, 2) * system.mass,
                    damping: DMatrix::identity(2, 2) * system.damping,
                    gyroscopic: DMatrix::zeros(2, 2),
                    stiffness,
                    nodes: vec![NodeCoordinates {
                        x: 0,
                        y: 1,
                        position_m: 0.0,
                    }],
                })
            }
            Some(flexible) => {
                let rotor = &flexible.rotor;
                let bearings = rotor.bearing_nodes.len();
                let support = match &system.support {
                    Support::Nbb(_) if !linear_given => {
                        NodeSupport::per_bearing(&system.support, bearings)
                    }
                    _ => NodeSupport::Linear(model.linear_stiffness / bearings as f64),
                };
                let law = |q: [f64; 2]| support.averaged(q);
                let q = rotor.static_equilibrium(
                    system.gravity,
                    model.springs.gravity_sag,
                    law,
                    |q| system.mean_pull(q),
                )?;
                Ok(Self::of_flexible(rotor, &q, law, |q| system.mean_pull(q)))
            }
        }
    }

    /// The flexible rotor linearised at `q`: the shaft, each bearing's Jacobian of `bearing`
    /// at its node, minus the core weights times the Jacobian of `pull`.
    pub fn of_flexible(
        rotor: &FlexibleRotor,
        q: &DVector<f64>,
        bearing: impl Fn([f64; 2]) -> ForceAndStiffness,
        pull: impl Fn([f64; 2]) -> ForceAndStiffness,
    ) -> Self {
        let shaft = &rotor.shaft;
        let n = shaft.dof();
        let mut stiffness = shaft.stiffness.clone();
        let mut damping = DMatrix::zeros(n, n);
        let index = crate::model::shaft::ShaftModel::translation;
        for &b in &rotor.bearing_nodes {
            let idx = index(b);
            let k = bearing(rotor.displacement(q, b)).1;
            for i in 0..2 {
                damping[(idx[i], idx[i])] += rotor.bearing_damping;
                for j in 0..2 {
                    stiffness[(idx[i], idx[j])] += k[i][j];
                }
            }
        }
        for &(c, w) in &rotor.core_weights {
            let idx = index(c);
            let k = pull(rotor.displacement(q, c)).1;
            for i in 0..2 {
                for j in 0..2 {
                    stiffness[(idx[i], idx[j])] -= w * k[i][j];
                }
            }
        }
        LinearSystem {
            mass: shaft.mass.clone(),
            damping,
            gyroscopic: shaft.gyroscopic.clone(),
            stiffness,
            nodes: (0..shaft.nodes)
                .map(|node| {
                    let [x, y] = index(node);
                    NodeCoordinates {
                        x,
                        y,
                        position_m: shaft.positions[node],
                    }
                })
                .collect(),
        }
    }

    /// The lowest `limit` damped modes at the spin `spin` (rad/s), lowest frequency first, with
    /// their shapes, and the real (non-oscillating) eigenvalues.
    pub fn modes(&self, spin: f64, limit: usize) -> Result<ModeSet, SolverError> {
        let n = self.mass.nrows();
        let fail = |detail: String| SolverError::Static {
            what: "the eigenvalues of the linearised rotor (§10.5)".into(),
            detail,
        };
        let chol = Cholesky::new(self.mass.clone())
            .ok_or_else(|| fail("the mass matrix is not positive definite".into()))?;
        let l = chol.l();
        // Mass-normalised coordinates p = Lᵀ q: p̈ + D̃ ṗ + K̃ p = 0, D̃ = L⁻¹(C + ΩG)L⁻ᵀ,
        // K̃ = L⁻¹ K L⁻ᵀ.
        let whiten = |a: &DMatrix<f64>| -> Option<DMatrix<f64>> {
            let y = l.solve_lower_triangular(&a.transpose())?;
            l.solve_lower_triangular(&y.transpose())
        };
        let k = whiten(&self.stiffness).ok_or_else(|| fail("singular mass matrix".into()))?;
        let d = whiten(&(&self.damping + &self.gyroscopic * spin))
            .ok_or_else(|| fail("singular mass matrix".into()))?;
        let eigen = SymmetricEigen::new((&k + k.transpose()) * 0.5);
        let mu = &eigen.eigenvalues;
        let mu_max = mu.iter().map(|m| m.abs()).fold(0.0, f64::max);
        // A rigid-body mode's μ is round-off, about ε μ_max; a real mode's is far above that even
        // when the shaft's own modes lie 10⁶ times higher than the rotor's.
        let zero = 1e-13 * mu_max;
        let singular = mu.iter().any(|m| m.abs() <= zero);
        let mu_min = mu
            .iter()
            .map(|m| m.abs())
            .filter(|&m| m > zero)
            .fold(f64::INFINITY, f64::min);
        // A free shaft (K̃ singular): the state matrix [[0, ω₀I], [−K̃/ω₀, −D̃]], whose rigid-body
        // zeros come out as tiny ±iε pairs, below 1e-4 of the lowest elastic frequency scale.
        // Otherwise its inverse [[−K̃⁻¹D̃, −ω₀K̃⁻¹], [I/ω₀, 0]], whose largest eigenvalues 1/λ are
        // the lowest modes: accurate however far above them the shaft's own modes lie.
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        if singular {
            let omega0 = (k.trace().abs() / n as f64).sqrt().max(1.0);
            for i in 0..n {
                a[(i, n + i)] = omega0;
                for j in 0..n {
                    a[(n + i, j)] = -k[(i, j)] / omega0;
                    a[(n + i, n + j)] = -d[(i, j)];
                }
            }
        } else {
            let v = &eigen.eigenvectors;
            let k_inv = v * DMatrix::from_diagonal(&mu.map(|m| 1.0 / m)) * v.transpose();
            let omega0 = mu_min.sqrt().max(1e-300);
            let kd = &k_inv * &d;
            for i in 0..n {
                a[(n + i, i)] = 1.0 / omega0;
                for j in 0..n {
                    a[(i, j)] = -kd[(i, j)];
                    a[(i, n + j)] = -omega0 * k_inv[(i, j)];
                }
            }
        }
        let lt = l.transpose().map(|v| Complex64::new(v, 0.0));
        let schur = Schur::try_new(a, f64::EPSILON, 100 * 2 * n)
            .ok_or_else(|| fail("the Schur iteration did not converge".into()))?;
        let eigenvalues: Vec<Complex64> = schur
            .complex_eigenvalues()
            .iter()
            .filter_map(|&e| {
                let lambda = if singular { e } else { e.inv() };
                (lambda.re.is_finite() && lambda.im.is_finite()).then_some(lambda)
            })
            .collect();
        let tiny_zero = 1e-4 * mu_min.sqrt();
        let mut set = ModeSet::default();
        let mut oscillating = Vec::new();
        for &lambda in &eigenvalues {
            let size = lambda.norm();
            if singular && size <= tiny_zero {
                continue; // a rigid-body mode
            }
            if lambda.im.abs() <= 1e-9 * size {
                if lambda.re > 0.0 {
                    set.divergent_rates_per_s.push(lambda.re);
                } else {
                    set.overdamped_rates_per_s.push(-lambda.re);
                }
                continue;
            }
            if lambda.im > 0.0 {
                oscillating.push(lambda); // its conjugate is the same mode
            }
        }
        oscillating.sort_by(|a, b| a.im.total_cmp(&b.im));
        oscillating.truncate(limit);
        let mut shapes: Vec<Vec<[Complex64; 2]>> = Vec::with_capacity(oscillating.len());
        let mut previous: Option<DVector<Complex64>> = None;
        for (m, &lambda) in oscillating.iter().enumerate() {
            let paired = m > 0 && degenerate(oscillating[m - 1], lambda);
            let (shape, p) = self.shape(&k, &d, &lt, lambda, previous.as_ref().filter(|_| paired));
            shapes.push(shape);
            previous = Some(p);
        }
        let shapes = split_degenerate(&oscillating, shapes);
        let tau = std::f64::consts::TAU;
        for (lambda, shape) in oscillating.into_iter().zip(shapes) {
            let index = whirl_index(&shape);
            // Round-off leaves an undamped mode with |ζ| of order 1e-17.
            let re = if lambda.re.abs() <= 1e-12 * lambda.norm() {
                0.0
            } else {
                lambda.re
            };
            set.modes.push(Mode {
                frequency_hz: lambda.im / tau,
                undamped_frequency_hz: lambda.norm() / tau,
                damping_ratio: -re / lambda.norm(),
                log_dec: -tau * re / lambda.im,
                whirl: if index.abs() < PLANAR {
                    Whirl::Planar
                } else if index > 0.0 {
                    Whirl::Forward
                } else {
                    Whirl::Backward
                },
                whirl_index: index,
                shape,
            });
        }
        set.divergent_rates_per_s.sort_by(|a, b| b.total_cmp(a));
        set.overdamped_rates_per_s.sort_by(f64::total_cmp);
        Ok(set)
    }

    /// The shape of the mode λ by inverse iteration on (λ² I + λ D̃ + K̃) p = 0, then q = L⁻ᵀ p
    /// with `lt` = Lᵀ.
    fn shape(
        &self,
        k: &DMatrix<f64>,
        d: &DMatrix<f64>,
        lt: &DMatrix<Complex64>,
        lambda: Complex64,
        other: Option<&DVector<Complex64>>,
    ) -> (Vec<[Complex64; 2]>, DVector<Complex64>) {
        let n = k.nrows();
        // A shift a hair off λ keeps the factorisation regular; two iterations converge.
        let shift = lambda * Complex64::new(1.0, 1e-12);
        let q = DMatrix::from_fn(n, n, |i, j| {
            let eye = if i == j {
                shift * shift
            } else {
                Complex64::new(0.0, 0.0)
            };
            eye + shift * d[(i, j)] + k[(i, j)]
        });
        let lu = q.lu();
        // The second of a pair at one frequency starts elsewhere and is kept orthogonal to the
        // first, so that the two span their eigenspace.
        let mut p = DVector::from_fn(n, |i, _| match other {
            None => Complex64::new(1.0, 0.0),
            Some(_) => Complex64::from_polar(1.0, 1.0 + i as f64),
        });
        for _ in 0..2 {
            let Some(mut next) = lu.solve(&p) else { break };
            if let Some(first) = other {
                let overlap = first.dotc(&next) / first.dotc(first);
                next -= first * overlap;
            }
            let norm = next.norm();
            if !(norm.is_finite() && norm > 0.0) {
                break;
            }
            p = next / Complex64::new(norm, 0.0);
        }
        let whitened = p.clone();
        let u = lt.solve_upper_triangular(&p).unwrap_or(p);
        (
            normalised(self.nodes.iter().map(|c| [u[c.x], u[c.y]]).collect()),
            whitened,
        )
    }
}

/// Below this |whirl index| a mode's orbits are straight lines: it whirls neither way.
const PLANAR: f64 = 1e-6;

/// The whirl index of a shape, in [−1, 1]: (|F|² − |B|²)/(|F|² + |B|²) over the nodes, with
/// F = (x̂ + iŷ)/2 and B = (x̂ − iŷ)/2 its forward and backward circular parts (x̂ = 1, ŷ = −i is
/// x = cos ωt, y = sin ωt, with the spin: +1).
fn whirl_index(shape: &[[Complex64; 2]]) -> f64 {
    let i = Complex64::new(0.0, 1.0);
    let (mut f, mut b) = (0.0, 0.0);
    for &[x, y] in shape {
        f += ((x + i * y) * 0.5).norm_sqr();
        b += ((x - i * y) * 0.5).norm_sqr();
    }
    if f + b > 0.0 {
        (f - b) / (f + b)
    } else {
        0.0
    }
}

/// A pair of modes at one frequency (an axisymmetric rotor at rest, or the rigid rotor on
/// isotropic bearings) has any combination of its two shapes for shape: take the most forward
/// combination and the one orthogonal to it, the most backward.
fn split_degenerate(
    lambdas: &[Complex64],
    mut shapes: Vec<Vec<[Complex64; 2]>>,
) -> Vec<Vec<[Complex64; 2]>> {
    let i = Complex64::new(0.0, 1.0);
    let mut m = 0;
    while m + 1 < lambdas.len() {
        if !degenerate(lambdas[m], lambdas[m + 1]) {
            m += 1;
            continue;
        }
        // The backward parts B₁, B₂; the combination α s₁ + β s₂ with the least ‖αB₁ + βB₂‖ is
        // the Gram matrix's eigenvector of its smaller eigenvalue.
        let backward = |s: &[[Complex64; 2]]| -> Vec<Complex64> {
            s.iter().map(|&[x, y]| (x - i * y) * 0.5).collect()
        };
        let (b1, b2) = (backward(&shapes[m]), backward(&shapes[m + 1]));
        let dot = |u: &[Complex64], v: &[Complex64]| -> Complex64 {
            u.iter().zip(v).map(|(a, b)| a.conj() * b).sum()
        };
        let (g11, g22, g12) = (dot(&b1, &b1).re, dot(&b2, &b2).re, dot(&b1, &b2));
        let small = 0.5 * (g11 + g22) - ((0.5 * (g11 - g22)).powi(2) + g12.norm_sqr()).sqrt();
        // (G − small I)(α, β) = 0: (α, β) ∝ (g12, small − g11), or a unit vector when G is
        // diagonal.
        let (alpha, beta) = if g12.norm() > 1e-300 {
            (g12, Complex64::new(small - g11, 0.0))
        } else if g11 <= g22 {
            (Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.0))
        } else {
            (Complex64::new(0.0, 0.0), Complex64::new(1.0, 0.0))
        };
        let norm = (alpha.norm_sqr() + beta.norm_sqr()).sqrt();
        let (alpha, beta) = (alpha / norm, beta / norm);
        let combine = |a: Complex64, b: Complex64| -> Vec<[Complex64; 2]> {
            shapes[m]
                .iter()
                .zip(&shapes[m + 1])
                .map(|(p, q)| [a * p[0] + b * q[0], a * p[1] + b * q[1]])
                .collect()
        };
        let forward = normalised(combine(alpha, beta));
        let back = normalised(combine(-beta.conj(), alpha.conj()));
        shapes[m] = forward;
        shapes[m + 1] = back;
        m += 2;
    }
    shapes
}

/// Two eigenvalues equal to round-off: one frequency with a two-dimensional eigenspace.
fn degenerate(a: Complex64, b: Complex64) -> bool {
    (a - b).norm() <= 1e-8 * a.norm()
}

/// The shape scaled so that its largest translation is 1 with phase 0.
fn normalised(mut shape: Vec<[Complex64; 2]>) -> Vec<[Complex64; 2]> {
    let largest = shape
        .iter()
        .flatten()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or(Complex64::new(1.0, 0.0));
    if largest.norm() > 0.0 {
        // conj(a)/|a|² takes the largest to 1.
        let scale = largest.conj() / largest.norm_sqr();
        for v in shape.iter_mut().flatten() {
            *v *= scale;
        }
    }
    shape
}

/// One critical speed: where an excitation's frequency crosses a mode's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalSpeed {
    /// The excitation, "1x" (the unbalance) or "2fs" (the pull).
    pub excitation: &'static str,
    /// The mode's number at the crossing, from 1 (lowest frequency first).
    pub mode: usize,
    /// The mode's whirl there.
    pub whirl: Whirl,
    /// The speed, rpm (linear between the grid's speeds).
    pub speed_rpm: f64,
    /// The frequency there, Hz.
    pub frequency_hz: f64,
}

/// One mode's branch of the Campbell diagram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampbellBranch {
    /// The mode's number, from 1 (lowest frequency first at each speed).
    pub mode: usize,
    /// Damped natural frequency at each speed, Hz.
    pub frequency_hz: Vec<f64>,
    /// Damping ratio at each speed.
    pub damping_ratio: Vec<f64>,
    /// Whirl at each speed.
    pub whirl: Vec<Whirl>,
}

/// The Campbell diagram (`motordyn campbell`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Campbell {
    /// The rotor model, "jeffcott" or "fe".
    pub rotor_model: &'static str,
    /// The speeds, rpm.
    pub speeds_rpm: Vec<f64>,
    /// f_s / f_r at the configured slip: the pull's 2 f_s line is 2 f_s/f_r × the speed.
    pub supply_per_rotor: f64,
    /// The lowest modes, one branch each.
    pub branches: Vec<CampbellBranch>,
    /// Where 1× and 2 f_s cross the branches.
    pub critical_speeds: Vec<CriticalSpeed>,
    /// The lowest speed at which a mode's damping ratio is negative, or a divergent eigenvalue
    /// appears (linear between the grid's speeds), rpm; `None` when stable on the whole grid.
    pub instability_speed_rpm: Option<f64>,
}

impl LinearSystem {
    /// The Campbell diagram over `speeds_rpm` (ascending) for the lowest `modes` modes, the
    /// pull's line at `supply_per_rotor` × 2 the rotor frequency.
    pub fn campbell(
        &self,
        speeds_rpm: &[f64],
        modes: usize,
        supply_per_rotor: f64,
        rotor_model: &'static str,
    ) -> Result<Campbell, SolverError> {
        let mut branches: Vec<CampbellBranch> = (1..=modes)
            .map(|mode| CampbellBranch {
                mode,
                frequency_hz: Vec::new(),
                damping_ratio: Vec::new(),
                whirl: Vec::new(),
            })
            .collect();
        // The least stable margin at each speed: min ζ, or −1 with a divergent eigenvalue.
        let mut margin = Vec::new();
        for &rpm in speeds_rpm {
            let set = self.modes(rpm * std::f64::consts::TAU / 60.0, modes)?;
            let found = &set.modes;
            let least = found
                .iter()
                .map(|m| m.damping_ratio)
                .fold(f64::INFINITY, f64::min);
            margin.push(if set.divergent_rates_per_s.is_empty() {
                least
            } else {
                -1.0
            });
            for (b, branch) in branches.iter_mut().enumerate() {
                let m = found.get(b);
                branch
                    .frequency_hz
                    .push(m.map_or(f64::NAN, |m| m.frequency_hz));
                branch
                    .damping_ratio
                    .push(m.map_or(f64::NAN, |m| m.damping_ratio));
                branch.whirl.push(m.map_or(Whirl::Forward, |m| m.whirl));
            }
        }
        branches.retain(|b| b.frequency_hz.iter().any(|f| f.is_finite()));
        let mut critical_speeds = Vec::new();
        let lines: [(&'static str, f64); 2] = [("1x", 1.0), ("2fs", 2.0 * supply_per_rotor)];
        for (excitation, order) in lines {
            for branch in &branches {
                for i in 1..speeds_rpm.len() {
                    let gap = |j: usize| branch.frequency_hz[j] - order * speeds_rpm[j] / 60.0;
                    let (g0, g1) = (gap(i - 1), gap(i));
                    if !(g0.is_finite() && g1.is_finite()) || (g0 >= 0.0) == (g1 >= 0.0) {
                        continue;
                    }
                    let s = g0 / (g0 - g1);
                    let rpm = speeds_rpm[i - 1] + s * (speeds_rpm[i] - speeds_rpm[i - 1]);
                    critical_speeds.push(CriticalSpeed {
                        excitation,
                        mode: branch.mode,
                        whirl: branch.whirl[if s < 0.5 { i - 1 } else { i }],
                        speed_rpm: rpm,
                        frequency_hz: order * rpm / 60.0,
                    });
                }
            }
        }
        critical_speeds.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
        let instability_speed_rpm = margin.iter().position(|&z| z < 0.0).map(|i| {
            if i == 0 {
                speeds_rpm[0]
            } else {
                let (z0, z1) = (margin[i - 1], margin[i]);
                let s = if z0.is_finite() && z1.is_finite() && z0 != z1 {
                    z0 / (z0 - z1)
                } else {
                    1.0
                };
                speeds_rpm[i - 1] + s * (speeds_rpm[i] - speeds_rpm[i - 1])
            }
        });
        Ok(Campbell {
            rotor_model,
            speeds_rpm: speeds_rpm.to_vec(),
            supply_per_rotor,
            branches,
            critical_speeds,
            instability_speed_rpm,
        })
    }
}

/// The lowest `limit` modes of `model` at its configured speed.
pub fn modes(model: &Model, limit: usize) -> Result<ModesReport, Error> {
    let system = LinearSystem::of_model(model)?;
    let set = system.modes(model.operating.rotor_angular_speed(), limit)?;
    Ok(ModesReport {
        speed_rpm: model.operating.speed_rpm,
        rotor_model: model.config.rotor.model.name(),
        modes: set.modes,
        divergent_rates_per_s: set.divergent_rates_per_s,
        overdamped_rates_per_s: set.overdamped_rates_per_s,
        node_positions_m: system.nodes.iter().map(|n| n.position_m).collect(),
    })
}

/// The Campbell diagram of `model` over `speeds_rpm` for its lowest `modes` modes: the rotor
/// linearised once at its configured operating point, only the spin varied.
pub fn campbell(model: &Model, speeds_rpm: &[f64], modes: usize) -> Result<Campbell, Error> {
    let system = LinearSystem::of_model(model)?;
    let op = &model.operating;
    let ratio = if op.rotor_hz > 0.0 {
        op.supply_hz / op.rotor_hz
    } else {
        f64::from(op.pole_pairs)
    };
    Ok(system.campbell(speeds_rpm, modes, ratio, model.config.rotor.model.name())?)
}
