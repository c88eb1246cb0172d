//! The flexible rotor (docs/model.md §10): the finite-element shaft of [`super::shaft`] with its
//! bearings at their own nodes, the pull spread over the core's nodes, the unbalance at its disks
//! and gravity on every mass.

use nalgebra::{DMatrix, DVector};

use crate::config::{FeConfig, RotorConfig};
use crate::error::{SolverError, StateSnapshot};
use crate::model::bearing::{ForceAndStiffness, NbbBearing};
use crate::model::rotor::{RotorSystem, StepContext, Support};
use crate::model::shaft::{Disk, ShaftElement, ShaftMaterial, ShaftModel};
use crate::solve::{DynamicSystem, FirstOrderSystem, Kink, State};

/// An unbalance at a node: m e (kg·m) at the phase φ (rad) of e^{i(ω_r t + φ)}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeUnbalance {
    /// The node.
    pub node: usize,
    /// m e, kg·m.
    pub mass_eccentricity: f64,
    /// φ, rad.
    pub phase: f64,
}

/// The flexible rotor's structure, independent of the operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexibleRotor {
    /// The free shaft with its disks.
    pub shaft: ShaftModel,
    /// The node of each bearing.
    pub bearing_nodes: Vec<usize>,
    /// The core's nodes and their share of the pull, by the length of core shaft next to each
    /// (the shares sum to one, §10.2).
    pub core_weights: Vec<(usize, f64)>,
    /// The node of the record.
    pub output_node: usize,
    /// The unbalances (§10.2).
    pub unbalance: Vec<NodeUnbalance>,
    /// Viscous damping at each bearing, per direction, N·s/m: `rotor.damping_ns_per_m` shared
    /// by the bearings (§10.2).
    pub bearing_damping: f64,
}

impl FlexibleRotor {
    /// The rotor of `fe`, with `rotor`'s damping and, when no disk has its own, its unbalance.
    pub fn from_config(fe: &FeConfig, rotor: &RotorConfig) -> Self {
        let material = ShaftMaterial {
            density: fe.density_kg_m3,
            youngs_modulus: fe.youngs_modulus_gpa * 1e9,
            shear_modulus: fe.shear_modulus_gpa * 1e9,
        };
        let elements: Vec<ShaftElement> = fe
            .elements
            .iter()
            .map(|e| ShaftElement {
                length: e.length_mm * 1e-3,
                outer_diameter: e.outer_diameter_mm * 1e-3,
                inner_diameter: e.inner_diameter_mm * 1e-3,
            })
            .collect();
        let disks: Vec<Disk> = fe
            .disks
            .iter()
            .map(|d| Disk {
                node: d.node,
                mass: d.mass_kg,
                polar_inertia: d.polar_inertia_kg_m2,
                diametral_inertia: d.diametral_inertia_kg_m2,
            })
            .collect();
        let shaft = ShaftModel::assemble(&elements, &material, &disks);
        let [first, last] = fe.core_nodes;
        let core_length: f64 = elements[first..last].iter().map(|e| e.length).sum();
        let core_weights: Vec<(usize, f64)> = (first..=last)
            .map(|n| {
                let before = if n > first {
                    elements[n - 1].length
                } else {
                    0.0
                };
                let after = if n < last { elements[n].length } else { 0.0 };
                (n, 0.5 * (before + after) / core_length)
            })
            .collect();
        let own: Vec<NodeUnbalance> = fe
            .disks
            .iter()
            .filter_map(|d| {
                d.unbalance_eccentricity_um.map(|e| NodeUnbalance {
                    node: d.node,
                    mass_eccentricity: d.mass_kg * e * 1e-6,
                    phase: d.unbalance_phase_deg.unwrap_or(0.0).to_radians(),
                })
            })
            .collect();
        let unbalance = if own.is_empty() {
            // The rotor's unbalance, m e_u with m the whole rotor, at the core.
            let me = shaft.total_mass * rotor.unbalance_eccentricity_um * 1e-6;
            core_weights
                .iter()
                .map(|&(node, w)| NodeUnbalance {
                    node,
                    mass_eccentricity: w * me,
                    phase: rotor.unbalance_phase_deg.to_radians(),
                })
                .collect()
        } else {
            own
        };
        FlexibleRotor {
            bearing_damping: rotor.damping_ns_per_m / fe.bearing_nodes.len() as f64,
            shaft,
            bearing_nodes: fe.bearing_nodes.clone(),
            core_weights,
            output_node: fe.output_node,
            unbalance,
        }
    }

    /// The static equilibrium of the full model under gravity `g` (m/s², along −y) with the
    /// bearing law `bearing` (each bearing's force and Jacobian at its node's displacement,
    /// m → N) and the time-averaged pull `pull` of the whole core at a node's displacement,
    /// shared by the core weights (§10.3). Newton from the rigid sag `start_sag` (m).
    pub fn static_equilibrium(
        &self,
        g: f64,
        start_sag: f64,
        bearing: impl Fn([f64; 2]) -> ForceAndStiffness,
        pull: impl Fn([f64; 2]) -> ForceAndStiffness,
    ) -> Result<DVector<f64>, SolverError> {
        let shaft = &self.shaft;
        let n = shaft.dof();
        let unit = |i: usize| DVector::from_fn(n, |j, _| if j == i { 1.0 } else { 0.0 });
        let rows = |node: usize| {
            let [x, y] = ShaftModel::translation(node);
            [unit(x), unit(y)]
        };
        let problem = StaticProblem {
            stiffness: &shaft.stiffness,
            weight: &shaft.mass * shaft.rigid_translation(1) * g,
            bearings: self.bearing_nodes.iter().map(|&b| rows(b)).collect(),
            core: self
                .core_weights
                .iter()
                .map(|&(c, w)| (rows(c), w))
                .collect(),
        };
        problem
            .solve(-start_sag * shaft.rigid_translation(1), bearing, pull)
            .map_err(|(q, r)| self.static_failure(&q, r))
    }

    fn static_failure(&self, q: &DVector<f64>, residual: f64) -> SolverError {
        let [x, y] = ShaftModel::translation(self.output_node);
        SolverError::Static {
            what: "static equilibrium of the flexible rotor (§10.3)".into(),
            detail: format!(
                "the residual is still {residual:.3e} N with the output node at x = {:.4} µm, \
                 y = {:.4} µm",
                q[x] * 1e6,
                q[y] * 1e6
            ),
        }
    }

    /// x, y of `node` in `q`, m.
    pub fn displacement(&self, q: &DVector<f64>, node: usize) -> [f64; 2] {
        let [x, y] = ShaftModel::translation(node);
        [q[x], q[y]]
    }
}

/// K q + W + Σ_b Rᵀ_b F_b(R_b q) − Σ_c w_c Rᵀ_c F_u(R_c q) = 0: a static balance in any
/// coordinates, each node's displacement R q given by its rows R (x, y).
struct StaticProblem<'a> {
    stiffness: &'a DMatrix<f64>,
    /// The weight, N (the load of gravity, moved to the left-hand side).
    weight: DVector<f64>,
    bearings: Vec<[DVector<f64>; 2]>,
    core: Vec<([DVector<f64>; 2], f64)>,
}

impl StaticProblem<'_> {
    fn residual(
        &self,
        q: &DVector<f64>,
        bearing: &impl Fn([f64; 2]) -> ForceAndStiffness,
        pull: &impl Fn([f64; 2]) -> ForceAndStiffness,
    ) -> (DVector<f64>, DMatrix<f64>) {
        let mut r = self.stiffness * q + &self.weight;
        let mut j = self.stiffness.clone();
        let mut add =
            |rows: &[DVector<f64>; 2], scale: f64, law: &dyn Fn([f64; 2]) -> ForceAndStiffness| {
                let (f, k) = law([rows[0].dot(q), rows[1].dot(q)]);
                for a in 0..2 {
                    r.axpy(scale * f[a], &rows[a], 1.0);
                    for b in 0..2 {
                        j.ger(scale * k[a][b], &rows[a], &rows[b], 1.0);
                    }
                }
            };
        for rows in &self.bearings {
            add(rows, 1.0, bearing);
        }
        for (rows, w) in &self.core {
            add(rows, -w, pull);
        }
        (r, j)
    }

    /// Newton from `q`, halving steps that do not lower the residual; on failure the last
    /// iterate and its residual norm.
    fn solve(
        &self,
        mut q: DVector<f64>,
        bearing: impl Fn([f64; 2]) -> ForceAndStiffness,
        pull: impl Fn([f64; 2]) -> ForceAndStiffness,
    ) -> Result<DVector<f64>, (DVector<f64>, f64)> {
        let scale = self.weight.norm().max(1e-3);
        let (mut r, mut j) = self.residual(&q, &bearing, &pull);
        for _ in 0..100 {
            if r.norm() < 1e-10 * scale {
                return Ok(q);
            }
            let Some(dq) = j.clone().lu().solve(&r) else {
                break;
            };
            let mut step = 1.0;
            loop {
                let trial = &q - step * &dq;
                let (rt, jt) = self.residual(&trial, &bearing, &pull);
                if rt.norm() < r.norm() {
                    (q, r, j) = (trial, rt, jt);
                    break;
                }
                step *= 0.5;
                if step < 1e-6 {
                    let norm = r.norm();
                    return if norm < 1e-6 * scale {
                        Ok(q)
                    } else {
                        Err((q, norm))
                    };
                }
            }
        }
        let norm = r.norm();
        if norm < 1e-6 * scale {
            Ok(q)
        } else {
            Err((q, norm))
        }
    }
}

/// The Craig-Bampton reduction of the flexible rotor (docs/model.md §10.3; Craig & Bampton 1968,
/// AIAA J. 6): the translations of the bearing nodes and of the output node stay physical, the
/// rest of the shaft follows their static shapes plus the lowest fixed-interface modes.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedRotor {
    /// The nodes whose x, y are the first reduced coordinates, in order: the bearings', then
    /// the output node's.
    pub boundary_nodes: Vec<usize>,
    /// How many of the boundary nodes are bearings'.
    pub bearing_count: usize,
    /// The fixed-interface modes kept.
    pub modes: usize,
    /// q_full = T q_r.
    pub transform: DMatrix<f64>,
    /// Tᵀ M T.
    pub mass: DMatrix<f64>,
    /// Tᵀ K T (the shaft alone).
    pub stiffness: DMatrix<f64>,
    /// Tᵀ G T per unit spin.
    pub gyroscopic: DMatrix<f64>,
    /// The fixed-interface frequencies, Hz, ascending: every one, kept or not.
    pub interface_frequencies_hz: Vec<f64>,
}

impl FlexibleRotor {
    /// The nodes kept physical: the bearings', then the output node (unless it is a bearing's).
    pub fn boundary_nodes(&self) -> Vec<usize> {
        let mut nodes = self.bearing_nodes.clone();
        if !nodes.contains(&self.output_node) {
            nodes.push(self.output_node);
        }
        nodes
    }

    /// The Craig-Bampton model with the lowest `modes(frequencies)` fixed-interface modes, the
    /// count chosen from all their frequencies (Hz, ascending), each scaled so its largest
    /// translation is 1 (its coordinate is then in metres).
    pub fn reduce(&self, modes: impl FnOnce(&[f64]) -> usize) -> Result<ReducedRotor, SolverError> {
        let shaft = &self.shaft;
        let n = shaft.dof();
        let boundary_nodes = self.boundary_nodes();
        let boundary: Vec<usize> = boundary_nodes
            .iter()
            .flat_map(|&b| ShaftModel::translation(b))
            .collect();
        let interior: Vec<usize> = (0..n).filter(|i| !boundary.contains(i)).collect();
        let fail = |detail: String| SolverError::Static {
            what: "the Craig-Bampton reduction of the flexible rotor (§10.3)".into(),
            detail,
        };
        let pick = |m: &DMatrix<f64>, rows: &[usize], cols: &[usize]| {
            DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
        };
        let k_ii = pick(&shaft.stiffness, &interior, &interior);
        let k_ib = pick(&shaft.stiffness, &interior, &boundary);
        let m_ii = pick(&shaft.mass, &interior, &interior);
        // Constraint modes Ψ = −K_II⁻¹ K_IB: the shaft's static shape under unit boundary moves.
        let psi =
            -k_ii.clone().lu().solve(&k_ib).ok_or_else(|| {
                fail("the shaft is not held by its bearing and output nodes".into())
            })?;
        // Fixed-interface modes: K_II φ = ω² M_II φ, through M_II = L Lᵀ.
        let chol = nalgebra::Cholesky::new(m_ii)
            .ok_or_else(|| fail("the interior mass matrix is not positive definite".into()))?;
        let l = chol.l();
        let whitened = l
            .solve_lower_triangular(
                &l.solve_lower_triangular(&k_ii)
                    .ok_or_else(|| fail("singular mass".into()))?
                    .transpose(),
            )
            .ok_or_else(|| fail("singular mass".into()))?;
        let eigen = nalgebra::SymmetricEigen::new((&whitened + whitened.transpose()) * 0.5);
        let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        let interface_frequencies_hz: Vec<f64> = order
            .iter()
            .map(|&i| eigen.eigenvalues[i].max(0.0).sqrt() / std::f64::consts::TAU)
            .collect();
        let modes = modes(&interface_frequencies_hz).min(interior.len());
        let lt = l.transpose();
        let (nb, nr) = (boundary.len(), boundary.len() + modes);
        let mut transform = DMatrix::zeros(n, nr);
        for (j, &b) in boundary.iter().enumerate() {
            transform[(b, j)] = 1.0;
            for (i, &r) in interior.iter().enumerate() {
                transform[(r, j)] = psi[(i, j)];
            }
        }
        for (m, &which) in order.iter().take(modes).enumerate() {
            let phi = lt
                .solve_upper_triangular(&eigen.eigenvectors.column(which).into_owned())
                .ok_or_else(|| fail("singular mass".into()))?;
            // Scale so that the largest translation is 1.
            let largest = interior
                .iter()
                .enumerate()
                .filter(|(_, &r)| r % crate::model::shaft::NODE_DOF < 2)
                .map(|(i, _)| phi[i])
                .max_by(|a, b| a.abs().total_cmp(&b.abs()))
                .filter(|v| *v != 0.0)
                .unwrap_or(1.0);
            for (i, &r) in interior.iter().enumerate() {
                transform[(r, nb + m)] = phi[i] / largest;
            }
        }
        let project = |a: &DMatrix<f64>| transform.transpose() * a * &transform;
        Ok(ReducedRotor {
            mass: project(&shaft.mass),
            stiffness: project(&shaft.stiffness),
            gyroscopic: project(&shaft.gyroscopic),
            bearing_count: self.bearing_nodes.len(),
            boundary_nodes,
            modes,
            transform,
            interface_frequencies_hz,
        })
    }
}

impl ReducedRotor {
    /// The rows of T that give `node`'s x and y from the reduced coordinates.
    pub fn rows(&self, node: usize) -> [DVector<f64>; 2] {
        let [x, y] = ShaftModel::translation(node);
        [
            self.transform.row(x).transpose(),
            self.transform.row(y).transpose(),
        ]
    }

    /// The highest natural frequency, rad/s, of the reduced rotor at rest on isotropic bearings
    /// of `bearing_stiffness` (N/m) each: the fastest rate its coordinates can oscillate at.
    pub fn highest_angular_frequency(&self, bearing_stiffness: f64) -> f64 {
        let mut k = self.stiffness.clone();
        for b in 0..self.bearing_count {
            for axis in 0..2 {
                k[(2 * b + axis, 2 * b + axis)] += bearing_stiffness;
            }
        }
        let Some(chol) = nalgebra::Cholesky::new(self.mass.clone()) else {
            return 0.0;
        };
        let l = chol.l();
        let Some(whitened) = l
            .solve_lower_triangular(&k)
            .and_then(|y| l.solve_lower_triangular(&y.transpose()))
        else {
            return 0.0;
        };
        nalgebra::SymmetricEigen::new((&whitened + whitened.transpose()) * 0.5)
            .eigenvalues
            .iter()
            .fold(0.0_f64, |m, &v| m.max(v))
            .sqrt()
    }

    /// Number of reduced coordinates.
    pub fn dof(&self) -> usize {
        self.transform.ncols()
    }

    /// The reduced static equilibrium under gravity `g`, from `start` (reduced coordinates), with
    /// the laws of [`FlexibleRotor::static_equilibrium`].
    pub fn static_equilibrium(
        &self,
        rotor: &FlexibleRotor,
        g: f64,
        start: DVector<f64>,
        bearing: impl Fn([f64; 2]) -> ForceAndStiffness,
        pull: impl Fn([f64; 2]) -> ForceAndStiffness,
    ) -> Result<DVector<f64>, SolverError> {
        let weight =
            self.transform.transpose() * (&rotor.shaft.mass * rotor.shaft.rigid_translation(1) * g);
        let problem = StaticProblem {
            stiffness: &self.stiffness,
            weight,
            bearings: rotor.bearing_nodes.iter().map(|&b| self.rows(b)).collect(),
            core: rotor
                .core_weights
                .iter()
                .map(|&(c, w)| (self.rows(c), w))
                .collect(),
        };
        problem
            .solve(start, bearing, pull)
            .map_err(|(q, r)| rotor.static_failure(&(&self.transform * q), r))
    }
}

/// How the bearings of the flexible rotor carry it: each bearing's own law at its node.
#[derive(Debug, Clone, PartialEq)]
pub enum NodeSupport {
    /// The discrete-ball law of one bearing (§3), `count` = 1.
    Nbb(NbbBearing),
    /// A linear isotropic spring per bearing, N/m.
    Linear(f64),
}

impl NodeSupport {
    /// The support of one bearing from the rigid rotor's support of all `bearings` together.
    pub fn per_bearing(support: &Support, bearings: usize) -> Self {
        match support {
            Support::Nbb(b) => {
                let mut single = b.clone();
                single.count = 1.0;
                NodeSupport::Nbb(single)
            }
            Support::Linear { stiffness } => NodeSupport::Linear(stiffness / bearings as f64),
        }
    }

    /// The cage-averaged force and stiffness at the journal displacement `q` (§5), for the
    /// static equilibrium and the linearised rotor.
    pub fn averaged(&self, q: [f64; 2]) -> ForceAndStiffness {
        match self {
            NodeSupport::Nbb(b) => b.averaged_force_and_stiffness(q),
            NodeSupport::Linear(k) => ([k * q[0], k * q[1]], crate::model::bearing::isotropic(*k)),
        }
    }

    /// The force and stiffness of the bearing at the journal displacement `q` with the cage at
    /// `cage` (§3).
    pub fn force_and_stiffness(&self, q: [f64; 2], cage: [f64; 2]) -> ForceAndStiffness {
        match self {
            NodeSupport::Nbb(b) => b.force_and_stiffness_with(q, cage, None),
            NodeSupport::Linear(k) => ([k * q[0], k * q[1]], crate::model::bearing::isotropic(*k)),
        }
    }

    /// The force of the bearing at the journal displacement `q` with the cage at `cage`, N.
    #[inline]
    pub fn force(&self, q: [f64; 2], cage: [f64; 2]) -> [f64; 2] {
        match self {
            NodeSupport::Nbb(b) => b.force_with(q, cage, None),
            NodeSupport::Linear(k) => [k * q[0], k * q[1]],
        }
    }
}

/// The reduced flexible rotor as the first-order system y = (q_r, v_r) that DOP853 integrates:
/// M_r q̈_r + (C_r + Ω G_r) q̇_r + K_r q_r = F_r(q_r, t), with every matrix product by M_r⁻¹
/// formed once (docs/model.md §10.3). The time-dependent phases are the rigid rotor's.
#[derive(Debug, Clone)]
pub struct FlexibleSystem<'a> {
    /// The rigid rotor at the same operating point: its phases, pull and rub limit.
    pub rigid: &'a RotorSystem,
    /// Reduced coordinates n.
    n: usize,
    /// M⁻¹K, row-major.
    minv_k: Vec<f64>,
    /// M⁻¹(C + ΩG), row-major.
    minv_d: Vec<f64>,
    /// M⁻¹ Tᵀ of the weight, m/s² (constant).
    gravity: Vec<f64>,
    /// M⁻¹ Tᵀ of the unbalance: the parts along Re and Im of e^{i(ω_r t + φ_u)}.
    unbalance: [Vec<f64>; 2],
    /// Each bearing: the reduced index of its x (y follows), its law, and M⁻¹'s columns there.
    bearings: Vec<(usize, [Vec<f64>; 2])>,
    /// The law of each bearing.
    support: NodeSupport,
    /// The core nodes.
    core: Vec<CoreNode>,
    /// The output node's rows of T.
    output: [Vec<f64>; 2],
    /// The bearing's share of the rotor mass, kg: the scale of a contact kink.
    mass_per_bearing: f64,
}

impl<'a> FlexibleSystem<'a> {
    /// The reduced rotor `reduced` of `rotor` at the rigid system's operating point.
    pub fn new(
        rotor: &FlexibleRotor,
        reduced: &ReducedRotor,
        rigid: &'a RotorSystem,
    ) -> Result<Self, SolverError> {
        let n = reduced.dof();
        let mut damping = DMatrix::zeros(n, n);
        for b in 0..rotor.bearing_nodes.len() {
            for axis in 0..2 {
                damping[(2 * b + axis, 2 * b + axis)] += rotor.bearing_damping;
            }
        }
        let lu = reduced.mass.clone().lu();
        let fail = || SolverError::Static {
            what: "the reduced mass matrix of the flexible rotor (§10.3)".into(),
            detail: "it is singular".into(),
        };
        let minv = lu.try_inverse().ok_or_else(fail)?;
        let flat = |m: &DMatrix<f64>| -> Vec<f64> {
            (0..n)
                .flat_map(|i| (0..n).map(move |j| m[(i, j)]))
                .collect()
        };
        let minv_k = flat(&(&minv * &reduced.stiffness));
        let minv_d = flat(&(&minv * (&damping + &reduced.gyroscopic * rigid.rotor_angular_speed)));
        let tt = reduced.transform.transpose();
        let weight = &tt * (&rotor.shaft.mass * rotor.shaft.rigid_translation(1));
        let gravity = (-(&minv * weight) * rigid.gravity).as_slice().to_vec();
        // F_x + i F_y = m e ω² e^{i(ω t + φ_n)} = m e ω² z e^{i(φ_n − φ_u)}, z = e^{i(ω t + φ_u)}.
        let (mut along_re, mut along_im) = (DVector::zeros(n), DVector::zeros(n));
        let omega2 = rigid.rotor_angular_speed * rigid.rotor_angular_speed;
        for u in &rotor.unbalance {
            let [rx, ry] = reduced.rows(u.node);
            let (s, c) = (u.phase - rigid.unbalance_phase).sin_cos();
            let f = u.mass_eccentricity * omega2;
            // F_x = f (z.re c − z.im s), F_y = f (z.im c + z.re s).
            along_re += (&rx * c + &ry * s) * f;
            along_im += (&ry * c - &rx * s) * f;
        }
        let column = |i: usize| minv.column(i).iter().copied().collect::<Vec<f64>>();
        let bearings = (0..rotor.bearing_nodes.len())
            .map(|b| (2 * b, [column(2 * b), column(2 * b + 1)]))
            .collect();
        let core = rotor
            .core_weights
            .iter()
            .map(|&(node, weight)| {
                let [rx, ry] = reduced.rows(node);
                CoreNode {
                    accelerations: [
                        (&minv * &rx * weight).as_slice().to_vec(),
                        (&minv * &ry * weight).as_slice().to_vec(),
                    ],
                    rows: [rx.as_slice().to_vec(), ry.as_slice().to_vec()],
                    weight,
                }
            })
            .collect();
        let [ox, oy] = reduced.rows(rotor.output_node);
        Ok(FlexibleSystem {
            rigid,
            n,
            minv_k,
            minv_d,
            gravity,
            unbalance: [
                (&minv * along_re).as_slice().to_vec(),
                (&minv * along_im).as_slice().to_vec(),
            ],
            bearings,
            support: NodeSupport::per_bearing(&rigid.support, rotor.bearing_nodes.len()),
            core,
            output: [ox.as_slice().to_vec(), oy.as_slice().to_vec()],
            mass_per_bearing: rotor.shaft.total_mass / rotor.bearing_nodes.len() as f64,
        })
    }

    /// Reduced coordinates.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// The output node's x, y from the reduced coordinates `q`, m.
    pub fn output(&self, q: &[f64]) -> [f64; 2] {
        [dot(&self.output[0], q), dot(&self.output[1], q)]
    }

    /// Each bearing's journal displacement, m.
    pub fn bearing_displacement(&self, q: &[f64], bearing: usize) -> [f64; 2] {
        let i = self.bearings[bearing].0;
        [q[i], q[i + 1]]
    }

    /// Number of bearings.
    pub fn bearings(&self) -> usize {
        self.bearings.len()
    }

    /// What the rotor applies to all bearings together, and the pull on the whole core, N.
    pub fn forces(&self, q: &[f64], ctx: &StepContext) -> ([f64; 2], [f64; 2]) {
        let mut fb = [0.0; 2];
        for b in 0..self.bearings.len() {
            let f = self
                .support
                .force(self.bearing_displacement(q, b), ctx.cage);
            fb = [fb[0] + f[0], fb[1] + f[1]];
        }
        let mut fu = [0.0; 2];
        for c in &self.core {
            let f = self.pull(c, q, ctx);
            fu = [fu[0] + c.weight * f[0], fu[1] + c.weight * f[1]];
        }
        (fb, fu)
    }

    /// The whole core's pull at the core node `c`'s eccentricity, N (zero without a pull).
    #[inline]
    fn pull(&self, c: &CoreNode, q: &[f64], ctx: &StepContext) -> [f64; 2] {
        self.rigid.ump.as_ref().map_or([0.0; 2], |u| {
            u.force(
                [
                    dot(&c.rows[0], q) + ctx.gap_offset[0],
                    dot(&c.rows[1], q) + ctx.gap_offset[1],
                ],
                ctx.pulsation,
            )
        })
    }
}

/// A core node of the reduced rotor.
#[derive(Debug, Clone)]
struct CoreNode {
    /// Its rows of T: x, y from the reduced coordinates.
    rows: [Vec<f64>; 2],
    /// M⁻¹ Tᵀ w_c for a force along x and along y.
    accelerations: [Vec<f64>; 2],
    /// Its share of the pull.
    weight: f64,
}

impl<const N: usize> FirstOrderSystem<N> for FlexibleSystem<'_> {
    type Context = StepContext;

    fn context(&self, t: f64) -> StepContext {
        DynamicSystem::context(self.rigid, t)
    }

    #[inline]
    fn advance_context(&self, base: &StepContext, t0: f64, dt: f64) -> StepContext {
        self.rigid.advance_context(base, t0, dt)
    }

    fn rhs(&self, ctx: &StepContext, y: &[f64; N]) -> [f64; N] {
        let n = self.n;
        let (q, v) = (&y[..n], &y[n..2 * n]);
        let mut f = [0.0; N];
        f[..n].copy_from_slice(v);
        let acc = &mut f[n..2 * n];
        let z = ctx.unbalance;
        for (i, a) in acc.iter_mut().enumerate() {
            let (k, d) = (
                &self.minv_k[i * n..(i + 1) * n],
                &self.minv_d[i * n..(i + 1) * n],
            );
            *a = self.gravity[i] + self.unbalance[0][i] * z.re + self.unbalance[1][i] * z.im
                - dot(k, q)
                - dot(d, v);
        }
        for (i, columns) in &self.bearings {
            let fb = self.support.force([q[*i], q[i + 1]], ctx.cage);
            for (a, (cx, cy)) in acc.iter_mut().zip(columns[0].iter().zip(&columns[1])) {
                *a -= fb[0] * cx + fb[1] * cy;
            }
        }
        if self.rigid.ump.is_some() {
            for c in &self.core {
                let fu = self.pull(c, q, ctx);
                let [cx, cy] = &c.accelerations;
                for (a, (x, y)) in acc.iter_mut().zip(cx.iter().zip(cy)) {
                    *a += fu[0] * x + fu[1] * y;
                }
            }
        }
        f
    }

    fn next_kink(&self, y: &[f64; N], f: &[f64; N], ctx: &StepContext, h: f64) -> Option<Kink> {
        let NodeSupport::Nbb(bearing) = &self.support else {
            return None;
        };
        let n = self.n;
        let mut first: Option<(f64, f64)> = None;
        for (i, _) in &self.bearings {
            let i = *i;
            let found = bearing.next_contact_change(
                [y[i], y[i + 1]],
                [y[n + i], y[n + i + 1]],
                [f[n + i], f[n + i + 1]],
                ctx.cage,
                h,
            );
            if let Some((tau, rate)) = found {
                if first.is_none_or(|(t, _)| tau < t) {
                    first = Some((tau, rate));
                }
            }
        }
        // As for the rigid rotor (§6.3), with the bearing's share of the mass.
        first.map(|(tau, rate)| Kink {
            after_s: tau,
            displacement_m: bearing.contact_stiffness / self.mass_per_bearing
                * (rate * rate.sqrt())
                * (h * h * h * h.sqrt()),
        })
    }

    fn displacement_scale(&self, y: &[f64; N]) -> f64 {
        self.bearings
            .iter()
            .map(|(i, _)| y[*i].abs().max(y[i + 1].abs()))
            .fold(0.0, f64::max)
    }

    /// The rub check at every core node: the gap's eccentricity there (§4.4, §4.6).
    fn check_accepted(&self, t: f64, y: &[f64; N], f: &[f64; N]) -> Result<(), SolverError> {
        let n = self.n;
        let d = self.rigid.dynamic_offset_at(self.rigid.shaft_angle(t));
        for c in &self.core {
            let e = [
                dot(&c.rows[0], &y[..n]) + self.rigid.static_eccentricity[0] + d.re,
                dot(&c.rows[1], &y[..n]) + self.rigid.static_eccentricity[1] + d.im,
            ];
            let state = State {
                q: self.output(&y[..n]),
                v: self.output(&y[n..2 * n]),
                a: self.output(&f[n..2 * n]),
            };
            self.rigid.check_gap(t, e, &state)?;
        }
        Ok(())
    }

    fn snapshot(&self, y: &[f64; N]) -> StateSnapshot {
        let n = self.n;
        StateSnapshot::new(self.output(&y[..n]), self.output(&y[n..2 * n]))
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
