//! `[fe]`: the flexible rotor's finite-element shaft, its disks and where the bearings, the core
//! and the record sit (docs/model.md §10.1, §10.4). It is read whole from a file (arrays of
//! tables do not fit `--set`); its scalar keys also take `--set fe.KEY=VALUE`.

use serde::{Deserialize, Serialize};

use super::keys::{closed, Range};
use crate::error::{number, ConfigError};

/// `[fe]`: the shaft's material and elements, its disks, and its special nodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeConfig {
    /// Shaft density ρ, kg/m³.
    pub density_kg_m3: f64,
    /// Young's modulus E of the shaft, GPa.
    pub youngs_modulus_gpa: f64,
    /// Shear modulus G of the shaft, GPa; ν = E/(2G) − 1 must lie in [0, 0.5).
    pub shear_modulus_gpa: f64,
    /// The shaft's elements, element i from node i to node i + 1.
    pub elements: Vec<FeElementConfig>,
    /// Rigid disks at nodes.
    #[serde(default)]
    pub disks: Vec<FeDiskConfig>,
    /// The node of each bearing; as many as `bearing.count`.
    pub bearing_nodes: Vec<usize>,
    /// The pull acts on the elements from the first of these nodes to the second.
    pub core_nodes: [usize; 2],
    /// The node whose x, y are the record (the rig's laser looks at the core).
    pub output_node: usize,
    /// Fixed-interface modes the integration keeps; `None`: every one below 5 × the highest
    /// named line (docs/model.md §10.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<usize>,
}

/// One element of `fe.elements`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeElementConfig {
    /// Length, mm.
    pub length_mm: f64,
    /// Outer diameter, mm.
    pub outer_diameter_mm: f64,
    /// Inner diameter (bore), mm; 0 for a solid shaft.
    #[serde(default)]
    pub inner_diameter_mm: f64,
}

/// One disk of `fe.disks`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeDiskConfig {
    /// The node it sits at.
    pub node: usize,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Polar moment of inertia I_p, kg·m².
    pub polar_inertia_kg_m2: f64,
    /// Diametral moment of inertia I_d, kg·m².
    pub diametral_inertia_kg_m2: f64,
    /// Mass eccentricity of this disk's unbalance, µm; when no disk gives one, the rotor's
    /// `rotor.unbalance_eccentricity_um` acts on the whole rotor mass at the core (§10.2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unbalance_eccentricity_um: Option<f64>,
    /// Phase of this disk's unbalance, degrees (0 without `unbalance_eccentricity_um`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unbalance_phase_deg: Option<f64>,
}

/// The most reduced coordinates of the flexible rotor's integration (docs/model.md §10.3).
pub const MAX_REDUCED_DOF: usize = 32;

/// The scalar keys that `--set fe.KEY=VALUE` takes, with their ranges.
pub(crate) const SCALAR_KEYS: [(&str, Range); 5] = [
    ("density_kg_m3", closed(100.0, 1e5)),
    ("youngs_modulus_gpa", closed(1.0, 1e6)),
    ("shear_modulus_gpa", closed(0.1, 1e6)),
    ("output_node", closed(0.0, 1000.0)),
    ("modes", closed(0.0, MAX_REDUCED_DOF as f64)),
];

// With 100 elements `modes` takes about 2 s and a 61-speed Campbell diagram under 2 min; the
// eigenvalue solve grows as the cube of the count.
const ELEMENTS: Range = closed(1.0, 100.0);
// Below 0.1 mm, or with a shaft lighter or softer than these, its own modes lie so far above the
// rotor's that double precision cannot resolve both (docs/model.md §10.5).
const LENGTH_MM: Range = closed(0.1, 1e5);
const DIAMETER_MM: Range = closed(0.1, 1e4);
const MASS_KG: Range = closed(0.0, 1e5);
const INERTIA_KG_M2: Range = closed(0.0, 1e4);
const UNBALANCE_UM: Range = closed(0.0, 1e4);
const PHASE_DEG: Range = closed(-360.0, 360.0);

impl FeConfig {
    /// The flexible default motor (docs/model.md §10.4): a Ø25 mm shaft at the 6205 journals,
    /// Ø30 mm between them, bearings 230 mm apart at nodes 0 and 8, and the Ø71.3 × 80 mm core
    /// at mid-span, as a disk at node 4 that carries what the shaft does not of the 5 kg rotor.
    pub fn default_motor() -> Self {
        let element = |length_mm, outer_diameter_mm| FeElementConfig {
            length_mm,
            outer_diameter_mm,
            inner_diameter_mm: 0.0,
        };
        let elements = vec![
            element(25.0, 25.0),
            element(25.0, 30.0),
            element(25.0, 30.0),
            element(40.0, 30.0),
            element(40.0, 30.0),
            element(25.0, 30.0),
            element(25.0, 30.0),
            element(25.0, 25.0),
        ];
        let (density, rotor_mass) = (7810.0, 5.0);
        let shaft_mass: f64 = elements
            .iter()
            .map(|e| {
                density * std::f64::consts::PI / 4.0
                    * (e.outer_diameter_mm * 1e-3).powi(2)
                    * e.length_mm
                    * 1e-3
            })
            .sum();
        let core_mass = rotor_mass - shaft_mass;
        // The core as a hollow cylinder Ø71.3 / Ø30 × 80 mm of that mass.
        let (r_out, r_in, length) = (0.0713 / 2.0, 0.015, 0.080);
        let squares = r_out * r_out + r_in * r_in;
        FeConfig {
            density_kg_m3: density,
            youngs_modulus_gpa: 211.0,
            shear_modulus_gpa: 81.2,
            elements,
            disks: vec![FeDiskConfig {
                node: 4,
                mass_kg: round6(core_mass),
                polar_inertia_kg_m2: round6(core_mass * squares / 2.0),
                diametral_inertia_kg_m2: round6(
                    core_mass * (3.0 * squares + length * length) / 12.0,
                ),
                unbalance_eccentricity_um: None,
                unbalance_phase_deg: None,
            }],
            bearing_nodes: vec![0, 8],
            core_nodes: [3, 5],
            output_node: 4,
            modes: None,
        }
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.elements.len() + 1
    }

    /// Poisson's ratio ν = E/(2G) − 1.
    pub fn poisson_ratio(&self) -> f64 {
        self.youngs_modulus_gpa / (2.0 * self.shear_modulus_gpa) - 1.0
    }

    /// Every key in its range, every node on the shaft; `bearings` is `bearing.count`.
    pub fn validate(&self, bearings: u32) -> Result<(), ConfigError> {
        for (name, range) in SCALAR_KEYS.iter().take(3) {
            range.check(&format!("fe.{name}"), self.scalar(name))?;
        }
        let nu = self.poisson_ratio();
        if !(0.0..0.5).contains(&nu) {
            return Err(ConfigError::Inconsistent {
                keys: "fe.youngs_modulus_gpa, fe.shear_modulus_gpa".into(),
                message: format!(
                    "they give Poisson's ratio ν = E/(2G) - 1 = {}, outside [0, 0.5)",
                    number(nu)
                ),
            });
        }
        ELEMENTS.check("fe.elements (count)", self.elements.len() as f64)?;
        for (i, e) in self.elements.iter().enumerate() {
            let key = |k: &str| format!("fe.elements[{i}].{k}");
            LENGTH_MM.check(&key("length_mm"), e.length_mm)?;
            DIAMETER_MM.check(&key("outer_diameter_mm"), e.outer_diameter_mm)?;
            closed_below(e.outer_diameter_mm)
                .check(&key("inner_diameter_mm"), e.inner_diameter_mm)?;
        }
        let nodes = self.nodes();
        let node = |key: String, n: usize| -> Result<(), ConfigError> {
            if n < nodes {
                Ok(())
            } else {
                Err(ConfigError::OutOfRange {
                    key,
                    value: n as f64,
                    allowed: format!("[0, {}] (the shaft's nodes)", nodes - 1),
                })
            }
        };
        for (i, d) in self.disks.iter().enumerate() {
            let key = |k: &str| format!("fe.disks[{i}].{k}");
            node(key("node"), d.node)?;
            MASS_KG.check(&key("mass_kg"), d.mass_kg)?;
            INERTIA_KG_M2.check(&key("polar_inertia_kg_m2"), d.polar_inertia_kg_m2)?;
            INERTIA_KG_M2.check(&key("diametral_inertia_kg_m2"), d.diametral_inertia_kg_m2)?;
            if let Some(e) = d.unbalance_eccentricity_um {
                UNBALANCE_UM.check(&key("unbalance_eccentricity_um"), e)?;
            }
            if let Some(p) = d.unbalance_phase_deg {
                PHASE_DEG.check(&key("unbalance_phase_deg"), p)?;
            }
        }
        if self.bearing_nodes.len() != bearings as usize {
            return Err(ConfigError::Inconsistent {
                keys: "fe.bearing_nodes, bearing.count".into(),
                message: format!(
                    "{} bearing nodes for {bearings} bearings: give one node per bearing",
                    self.bearing_nodes.len()
                ),
            });
        }
        for (i, &n) in self.bearing_nodes.iter().enumerate() {
            node(format!("fe.bearing_nodes[{i}]"), n)?;
            if self.bearing_nodes[..i].contains(&n) {
                return Err(ConfigError::Invalid {
                    key: format!("fe.bearing_nodes[{i}]"),
                    value: n.to_string(),
                    message: "two bearings at one node".into(),
                });
            }
        }
        node("fe.core_nodes[0]".into(), self.core_nodes[0])?;
        node("fe.core_nodes[1]".into(), self.core_nodes[1])?;
        if self.core_nodes[0] >= self.core_nodes[1] {
            return Err(ConfigError::Invalid {
                key: "fe.core_nodes".into(),
                value: format!("[{}, {}]", self.core_nodes[0], self.core_nodes[1]),
                message: "the first node must lie before the second: the pull acts on the \
                          elements between them"
                    .into(),
            });
        }
        node("fe.output_node".into(), self.output_node)?;
        if let Some(m) = self.modes {
            SCALAR_KEYS[4].1.check("fe.modes", m as f64)?;
        }
        // The reduced coordinates: each bearing's and the output node's x, y, then the modes.
        let physical = 2
            * (self.bearing_nodes.len()
                + usize::from(!self.bearing_nodes.contains(&self.output_node)));
        if physical + self.modes.unwrap_or(0) > MAX_REDUCED_DOF {
            return Err(ConfigError::Inconsistent {
                keys: "fe.bearing_nodes, fe.modes".into(),
                message: format!(
                    "{physical} physical coordinates and {} modes: the reduced rotor takes at most {MAX_REDUCED_DOF}",
                    self.modes.unwrap_or(0)
                ),
            });
        }
        Ok(())
    }

    /// The scalar key `name` of [`SCALAR_KEYS`].
    fn scalar(&self, name: &str) -> f64 {
        match name {
            "density_kg_m3" => self.density_kg_m3,
            "youngs_modulus_gpa" => self.youngs_modulus_gpa,
            "shear_modulus_gpa" => self.shear_modulus_gpa,
            "modes" => self.modes.map_or(0.0, |m| m as f64),
            _ => self.output_node as f64,
        }
    }
}

/// [0, outer): a bore below the outer diameter.
fn closed_below(outer: f64) -> Range {
    super::keys::closed_open(0.0, outer)
}

fn round6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// The `[fe]` group of `init --rotor fe`: every key of `fe`, commented.
pub(crate) fn init_section(fe: &FeConfig) -> String {
    let f = super::keys::float_text;
    let line = |assignment: String, comment: &str| format!("{assignment:<34} # {comment}\n");
    let mut out = String::from(
        "\n# The flexible default motor (docs/model.md §10.4): element i joins nodes i and i + 1.\n[fe]\n",
    );
    out += &line(
        format!("density_kg_m3 = {}", f(fe.density_kg_m3)),
        "kg/m³, shaft density, [100, 1e5]",
    );
    out += &line(
        format!("youngs_modulus_gpa = {}", f(fe.youngs_modulus_gpa)),
        "GPa, shaft E, [1, 1e6]",
    );
    out += &line(
        format!("shear_modulus_gpa = {}", f(fe.shear_modulus_gpa)),
        "GPa, shaft G, [0.1, 1e6]; ν = E/(2G) - 1 in [0, 0.5)",
    );
    let list = |v: &[usize]| {
        v.iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    };
    out += &line(
        format!("bearing_nodes = [{}]", list(&fe.bearing_nodes)),
        "one node per bearing (bearing.count of them)",
    );
    out += &line(
        format!("core_nodes = [{}]", list(&fe.core_nodes)),
        "the pull acts on the elements between these nodes",
    );
    out += &line(
        format!("output_node = {}", fe.output_node),
        "the node whose x, y are the record",
    );
    out += &line(
        "# modes = 0".into(),
        "fixed-interface modes kept; default: all below 5 × the highest named line",
    );
    out += "elements = [                       # length_mm, outer_diameter_mm, inner_diameter_mm (mm)\n";
    for e in &fe.elements {
        out += &format!(
            "  {{ length_mm = {}, outer_diameter_mm = {}, inner_diameter_mm = {} }},\n",
            f(e.length_mm),
            f(e.outer_diameter_mm),
            f(e.inner_diameter_mm)
        );
    }
    out += "]\n";
    out += "disks = [                          # mass_kg, inertias in kg·m²; optional unbalance_eccentricity_um, unbalance_phase_deg\n";
    for d in &fe.disks {
        out += &format!(
            "  {{ node = {}, mass_kg = {}, polar_inertia_kg_m2 = {}, diametral_inertia_kg_m2 = {} }},\n",
            d.node,
            f(d.mass_kg),
            f(d.polar_inertia_kg_m2),
            f(d.diametral_inertia_kg_m2)
        );
    }
    out += "]\n";
    out
}

/// The flexible default motor's `[fe]` as a TOML table, the base a file's or `--set`'s keys
/// replace one by one.
pub(crate) fn default_table() -> toml::Table {
    match toml::Value::try_from(FeConfig::default_motor()) {
        Ok(toml::Value::Table(t)) => t,
        _ => toml::Table::new(),
    }
}

/// Each element and disk of a `[fe]` table read on its own, so that an error names it
/// (`fe.elements[2]`), with what it expects.
pub(crate) fn check_entries(table: &toml::Table, origin: &str) -> Result<(), ConfigError> {
    fn each<T: serde::de::DeserializeOwned>(
        table: &toml::Table,
        key: &str,
        expects: &str,
        origin: &str,
    ) -> Result<(), ConfigError> {
        let Some(value) = table.get(key) else {
            return Ok(());
        };
        let Some(list) = value.as_array() else {
            return Err(ConfigError::WrongType {
                key: format!("fe.{key}"),
                value: value.to_string(),
                expected: format!("a list of {expects}"),
            });
        };
        for (i, entry) in list.iter().enumerate() {
            T::deserialize(entry.clone()).map_err(|e| ConfigError::Parse {
                origin: format!("{origin} [fe]"),
                message: format!(
                    "fe.{key}[{i}] = {entry}: {}; expected {expects}",
                    e.message().trim_end()
                ),
            })?;
        }
        Ok(())
    }
    each::<FeElementConfig>(
        table,
        "elements",
        "{ length_mm, outer_diameter_mm, inner_diameter_mm } (numbers, mm)",
        origin,
    )?;
    each::<FeDiskConfig>(
        table,
        "disks",
        "{ node (a whole number), mass_kg, polar_inertia_kg_m2, diametral_inertia_kg_m2 [, \
         unbalance_eccentricity_um, unbalance_phase_deg] }",
        origin,
    )
}
