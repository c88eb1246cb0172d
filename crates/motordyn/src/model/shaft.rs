//! The finite-element shaft of the flexible rotor (docs/model.md §10): Timoshenko beam elements
//! with shear deformation, rotary inertia and gyroscopic coupling (Nelson & McVaugh 1976, in the
//! form of Friswell, Penny, Garvey & Lees, Dynamics of Rotating Machines, 2010, §5.4), rigid
//! disks at nodes, and the assembly of the free shaft's matrices.
//!
//! Each node carries four coordinates, in this order: x, y, θx, θy. θx is the rotation of the
//! cross-section in the x–z plane, positive where x grows with z (∂x/∂z for a slender beam), and
//! θy the same in the y–z plane. With both rotations signed as slopes, the two bending planes have
//! the same element matrices, and the spin Ω (from +x toward +y) couples them through
//! Ω G q̇ with G skew-symmetric: a disk adds +I_p Ω θ̇y to the θx equation and −I_p Ω θ̇x to the
//! θy equation (docs/model.md §10.1).

use nalgebra::{DMatrix, DVector};

/// Coordinates per node.
pub const NODE_DOF: usize = 4;

/// One shaft element between nodes i and i + 1, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftElement {
    /// Length L, m.
    pub length: f64,
    /// Outer diameter, m.
    pub outer_diameter: f64,
    /// Inner diameter (bore), m; 0 for a solid shaft.
    pub inner_diameter: f64,
}

/// The shaft's material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftMaterial {
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
}

impl ShaftMaterial {
    /// Poisson's ratio ν = E / (2G) − 1.
    pub fn poisson_ratio(&self) -> f64 {
        self.youngs_modulus / (2.0 * self.shear_modulus) - 1.0
    }
}

/// A rigid disk at a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disk {
    /// The node it sits at.
    pub node: usize,
    /// Mass, kg.
    pub mass: f64,
    /// Polar moment of inertia I_p, kg·m².
    pub polar_inertia: f64,
    /// Diametral moment of inertia I_d, kg·m².
    pub diametral_inertia: f64,
}

impl ShaftElement {
    /// Cross-section area A, m².
    pub fn area(&self) -> f64 {
        std::f64::consts::PI / 4.0 * (self.outer_diameter.powi(2) - self.inner_diameter.powi(2))
    }

    /// Second moment of area I about a diameter, m⁴.
    pub fn second_moment(&self) -> f64 {
        std::f64::consts::PI / 64.0 * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4))
    }

    /// The shear coefficient κ of a hollow circular section with m = d_i/d_o (Hutchinson 2001,
    /// J. Appl. Mech. 68, as given by Friswell et al. 2010, Table 5.1):
    /// κ = 6(1+ν)²(1+m²)² / ((7+12ν+4ν²)(1+m²)² + 4(5+6ν+2ν²)m²).
    pub fn shear_coefficient(&self, nu: f64) -> f64 {
        let m2 = (self.inner_diameter / self.outer_diameter).powi(2);
        let s = (1.0 + m2) * (1.0 + m2);
        6.0 * (1.0 + nu) * (1.0 + nu) * s
            / ((7.0 + 12.0 * nu + 4.0 * nu * nu) * s + 4.0 * (5.0 + 6.0 * nu + 2.0 * nu * nu) * m2)
    }

    /// Φ = 12 E I / (κ G A L²), the ratio of shear to bending flexibility.
    pub fn shear_ratio(&self, material: &ShaftMaterial) -> f64 {
        let kappa = self.shear_coefficient(material.poisson_ratio());
        12.0 * material.youngs_modulus * self.second_moment()
            / (kappa * material.shear_modulus * self.area() * self.length * self.length)
    }

    /// Mass ρ A L, kg.
    pub fn mass(&self, material: &ShaftMaterial) -> f64 {
        material.density * self.area() * self.length
    }

    /// The stiffness matrix of one bending plane, coordinates (w₁, θ₁, w₂, θ₂)
    /// (Friswell et al. 2010, eq. 5.87).
    pub fn stiffness(&self, material: &ShaftMaterial) -> [[f64; 4]; 4] {
        let (l, phi) = (self.length, self.shear_ratio(material));
        let k = material.youngs_modulus * self.second_moment() / ((1.0 + phi) * l.powi(3));
        let (a, b, c) = (6.0 * l, (4.0 + phi) * l * l, (2.0 - phi) * l * l);
        scale(
            k,
            [
                [12.0, a, -12.0, a],
                [a, b, -a, c],
                [-12.0, -a, 12.0, -a],
                [a, c, -a, b],
            ],
        )
    }

    /// The translational mass matrix of one bending plane (Friswell et al. 2010, eq. 5.89).
    pub fn translational_mass(&self, material: &ShaftMaterial) -> [[f64; 4]; 4] {
        let (l, p) = (self.length, self.shear_ratio(material));
        let m1 = 312.0 + 588.0 * p + 280.0 * p * p;
        let m2 = (44.0 + 77.0 * p + 35.0 * p * p) * l;
        let m3 = 108.0 + 252.0 * p + 140.0 * p * p;
        let m4 = -(26.0 + 63.0 * p + 35.0 * p * p) * l;
        let m5 = (8.0 + 14.0 * p + 7.0 * p * p) * l * l;
        let m6 = -(6.0 + 14.0 * p + 7.0 * p * p) * l * l;
        scale(
            self.mass(material) / (840.0 * (1.0 + p) * (1.0 + p)),
            [
                [m1, m2, m3, m4],
                [m2, m5, -m4, m6],
                [m3, -m4, m1, -m2],
                [m4, m6, -m2, m5],
            ],
        )
    }

    /// The rotary-inertia matrix of one bending plane, with ρ I per length
    /// (Friswell et al. 2010, eq. 5.90). The gyroscopic coupling is the same matrix with the
    /// polar ρ I_p = 2 ρ I (eq. 5.91).
    pub fn rotary_inertia(&self, material: &ShaftMaterial) -> [[f64; 4]; 4] {
        let (l, p) = (self.length, self.shear_ratio(material));
        let a = (3.0 - 15.0 * p) * l;
        let b = (4.0 + 5.0 * p + 10.0 * p * p) * l * l;
        let c = (-1.0 - 5.0 * p + 5.0 * p * p) * l * l;
        scale(
            material.density * self.second_moment() / (30.0 * (1.0 + p) * (1.0 + p) * l),
            [
                [36.0, a, -36.0, a],
                [a, b, -a, c],
                [-36.0, -a, 36.0, -a],
                [a, c, -a, b],
            ],
        )
    }
}

fn scale(k: f64, m: [[f64; 4]; 4]) -> [[f64; 4]; 4] {
    m.map(|row| row.map(|v| k * v))
}

/// The free shaft with its disks: the matrices of M q̈ + Ω G q̇ + K q = F, with
/// q = (x₀, y₀, θx₀, θy₀, x₁, …) (docs/model.md §10.1).
#[derive(Debug, Clone, PartialEq)]
pub struct ShaftModel {
    /// Number of nodes (elements + 1).
    pub nodes: usize,
    /// Node positions along the axis from node 0, m.
    pub positions: Vec<f64>,
    /// Mass matrix M, kg and kg·m².
    pub mass: DMatrix<f64>,
    /// Stiffness matrix K of the shaft alone, N/m and N·m/rad.
    pub stiffness: DMatrix<f64>,
    /// Gyroscopic matrix G per unit spin, kg·m² (skew-symmetric).
    pub gyroscopic: DMatrix<f64>,
    /// Total mass, kg.
    pub total_mass: f64,
}

impl ShaftModel {
    /// Assemble the shaft of `elements` (node i to i + 1) of `material` and its `disks`.
    pub fn assemble(elements: &[ShaftElement], material: &ShaftMaterial, disks: &[Disk]) -> Self {
        let nodes = elements.len() + 1;
        let n = NODE_DOF * nodes;
        let (mut mass, mut stiffness, mut gyroscopic) = (
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
        );
        let mut positions = vec![0.0];
        let mut total_mass = 0.0;
        for (e, element) in elements.iter().enumerate() {
            positions.push(positions[e] + element.length);
            total_mass += element.mass(material);
            let k = element.stiffness(material);
            let m = element.translational_mass(material);
            let r = element.rotary_inertia(material);
            // The local coordinates (w₁, θ₁, w₂, θ₂) of each plane in the global vector.
            let base = NODE_DOF * e;
            let x_plane = [base, base + 2, base + 4, base + 6];
            let y_plane = [base + 1, base + 3, base + 5, base + 7];
            for a in 0..4 {
                for b in 0..4 {
                    for plane in [x_plane, y_plane] {
                        stiffness[(plane[a], plane[b])] += k[a][b];
                        mass[(plane[a], plane[b])] += m[a][b] + r[a][b];
                    }
                    gyroscopic[(x_plane[a], y_plane[b])] += 2.0 * r[a][b];
                    gyroscopic[(y_plane[a], x_plane[b])] -= 2.0 * r[a][b];
                }
            }
        }
        for d in disks {
            let base = NODE_DOF * d.node;
            mass[(base, base)] += d.mass;
            mass[(base + 1, base + 1)] += d.mass;
            mass[(base + 2, base + 2)] += d.diametral_inertia;
            mass[(base + 3, base + 3)] += d.diametral_inertia;
            gyroscopic[(base + 2, base + 3)] += d.polar_inertia;
            gyroscopic[(base + 3, base + 2)] -= d.polar_inertia;
            total_mass += d.mass;
        }
        ShaftModel {
            nodes,
            positions,
            mass,
            stiffness,
            gyroscopic,
            total_mass,
        }
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        NODE_DOF * self.nodes
    }

    /// The indices of node `node`'s x and y in q.
    pub fn translation(node: usize) -> [usize; 2] {
        [NODE_DOF * node, NODE_DOF * node + 1]
    }

    /// The rigid translation of every node by one metre along `axis` (0 = x, 1 = y): M times it
    /// is the load of a unit acceleration, so gravity is −g M of the y translation.
    pub fn rigid_translation(&self, axis: usize) -> DVector<f64> {
        DVector::from_fn(
            self.dof(),
            |i, _| {
                if i % NODE_DOF == axis {
                    1.0
                } else {
                    0.0
                }
            },
        )
    }
}
