//! The flexible rotor (docs/model.md §10): the finite-element shaft of [`super::shaft`] with its
//! bearings at their own nodes, the pull spread over the core's nodes, the unbalance at its disks
//! and gravity on every mass.

use nalgebra::{DMatrix, DVector};

use crate::config::{FeConfig, RotorConfig};
use crate::error::SolverError;
use crate::model::bearing::ForceAndStiffness;
use crate::model::shaft::{Disk, ShaftElement, ShaftMaterial, ShaftModel};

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
                let before = if n > first { elements[n - 1].length } else { 0.0 };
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

    /// The x, y of `node` in the state vector.
    fn translation(node: usize) -> [usize; 2] {
        [
            ShaftModel::translation(node, 0),
            ShaftModel::translation(node, 1),
        ]
    }

    /// The static equilibrium under gravity `g` (m/s², along −y) with the bearing law `bearing`
    /// (each bearing's force and Jacobian at its node's displacement, m → N) and the time-averaged
    /// pull `pull` of the whole core at a node's displacement, shared by the core weights (§10.3).
    /// Newton from the rigid sag `start_sag` (m), halving steps that do not lower the residual.
    pub fn static_equilibrium(
        &self,
        g: f64,
        start_sag: f64,
        bearing: impl Fn([f64; 2]) -> ForceAndStiffness,
        pull: impl Fn([f64; 2]) -> ForceAndStiffness,
    ) -> Result<DVector<f64>, SolverError> {
        let shaft = &self.shaft;
        let weight = &shaft.mass * shaft.rigid_translation(1) * g;
        let residual = |q: &DVector<f64>| -> (DVector<f64>, DMatrix<f64>) {
            let mut r = &shaft.stiffness * q + &weight;
            let mut j = shaft.stiffness.clone();
            let mut add = |node: usize, scale: f64, (f, k): ForceAndStiffness| {
                let idx = Self::translation(node);
                for a in 0..2 {
                    r[idx[a]] += scale * f[a];
                    for b in 0..2 {
                        j[(idx[a], idx[b])] += scale * k[a][b];
                    }
                }
            };
            for &n in &self.bearing_nodes {
                let idx = Self::translation(n);
                add(n, 1.0, bearing([q[idx[0]], q[idx[1]]]));
            }
            for &(n, w) in &self.core_weights {
                let idx = Self::translation(n);
                add(n, -w, pull([q[idx[0]], q[idx[1]]]));
            }
            (r, j)
        };
        let scale = weight.norm().max(1e-3);
        let mut q = -start_sag * shaft.rigid_translation(1);
        let (mut r, mut j) = residual(&q);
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
                let (rt, jt) = residual(&trial);
                if rt.norm() < r.norm() {
                    (q, r, j) = (trial, rt, jt);
                    break;
                }
                step *= 0.5;
                if step < 1e-6 {
                    return Err(self.static_failure(&q, r.norm()));
                }
            }
        }
        if r.norm() < 1e-6 * scale {
            return Ok(q);
        }
        Err(self.static_failure(&q, r.norm()))
    }

    fn static_failure(&self, q: &DVector<f64>, residual: f64) -> SolverError {
        let [x, y] = Self::translation(self.output_node);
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
        let [x, y] = Self::translation(node);
        [q[x], q[y]]
    }
}
