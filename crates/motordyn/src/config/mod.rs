//! Input configuration (docs/model.md §8-§9): TOML groups whose keys carry their unit.
//!
//! Every key is a row of one table, `KEYS`: its default, range, unit and doc, and how it reads
//! and writes [`Config`]. The rules that join keys are types: [`OperatingSpec`] (§1) and
//! [`Magnetisation`] (§4.2). A user file and `--set` overrides are layered over the defaults by
//! [`ConfigBuilder`]; every change of a key goes through [`Config::set`].

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use toml::{Table, Value};

use crate::error::{number, ConfigError};

mod fe;
mod keys;
mod transient;
pub use fe::{FeConfig, FeDiskConfig, FeElementConfig, MAX_REDUCED_DOF};
pub use keys::init_text;
pub(crate) use keys::{KeySpec, OperatingKey, Range, KEYS};
pub use transient::TransientConfig;

/// The whole input: one field per TOML group (docs/model.md §8, §9.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// `[rotor]`: mass, damping, unbalance and gravity.
    pub rotor: RotorConfig,
    /// `[bearing]`: geometry, material and housing of the ball bearings.
    pub bearing: BearingConfig,
    /// `[lubricant]`: the lubricant of the bearing friction torque.
    pub lubricant: LubricantConfig,
    /// `[motor]`: the motor's rotor, air gap and magnetic pull.
    pub motor: MotorConfig,
    /// `[thermal]`: temperatures, rotor losses and thermal resistances.
    pub thermal: ThermalConfig,
    /// `[air]`: the air that cools the balls.
    pub air: AirConfig,
    /// `[operating]`: the operating point and the study case.
    pub operating: OperatingConfig,
    /// `[solver]`: the time integrator and the record.
    pub solver: SolverConfig,
    /// `[analysis]`: the amplitude spectrum.
    pub analysis: AnalysisConfig,
    /// `[fault]`: a localized defect in one bearing; left out of the file while every key has
    /// its default.
    #[serde(default = "healthy", skip_serializing_if = "FaultConfig::is_default")]
    pub fault: FaultConfig,
    /// `[fe]`: the finite-element shaft of `rotor.model = "fe"`; `None` takes the flexible
    /// default motor (docs/model.md §10.4).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fe: Option<FeConfig>,
    /// `[transient]`: the profile of a run-up and the settings of a warm-up (docs/model.md §11);
    /// `None` when the file has none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transient: Option<TransientConfig>,
}

fn healthy() -> FaultConfig {
    Config::default().fault
}

/// `[rotor]`: the rigid two-degree-of-freedom rotor (docs/model.md §0, §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorConfig {
    /// Rotor mass m, kg: the whole rotor (core, cage, shaft, fan).
    pub mass_kg: f64,
    /// Viscous damping c per direction, N·s/m (docs/model.md §5).
    pub damping_ns_per_m: f64,
    /// Mass eccentricity e_u of the unbalance, µm (docs/model.md §5, §8).
    pub unbalance_eccentricity_um: f64,
    /// Unbalance phase φ_u, degrees (docs/model.md §5).
    pub unbalance_phase_deg: f64,
    /// Gravitational acceleration g, m/s², acting in -y (docs/model.md §0).
    pub gravity_m_s2: f64,
    /// The rotor's model: rigid (Jeffcott) or a finite-element shaft (docs/model.md §10).
    pub model: RotorModel,
}

/// `rotor.model`: how the rotor bends (docs/model.md §5, §10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotorModel {
    /// A rigid rotor with two degrees of freedom, the study's (the default).
    Jeffcott,
    /// A Timoshenko finite-element shaft with disks, its bearings at their own nodes.
    Fe,
}

impl RotorModel {
    /// Every model, in the order of declaration.
    pub const ALL: [RotorModel; 2] = [RotorModel::Jeffcott, RotorModel::Fe];
    /// The names in the file, in the order of [`RotorModel::ALL`].
    pub(crate) const NAMES: [&'static str; 2] = ["jeffcott", "fe"];

    /// The model's name in the file.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// `[bearing]`: the n_brg identical deep-groove ball bearings and their housing
/// (docs/model.md §2.2-§3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingConfig {
    /// Designation, a label only: the geometry below defines the bearing.
    pub designation: String,
    /// Number n_brg of identical bearings, all seeing the same displacement (docs/model.md §3.2).
    pub count: u32,
    /// Number of balls N per bearing (docs/model.md §3.1).
    pub balls: u32,
    /// Ball diameter D_b0 at T_ref, mm; below the pitch diameter (docs/model.md §3.1).
    pub ball_diameter_mm: f64,
    /// Pitch diameter d_m, mm (docs/model.md §3.1).
    pub pitch_diameter_mm: f64,
    /// Radial internal clearance G_r of ISO 5753 (total play) at T_ref, µm; negative is a preload
    /// (docs/model.md §2.4).
    pub radial_clearance_um: f64,
    /// Contact angle α, degrees; enters the kinematics and the curvature sums only
    /// (docs/model.md §3.1, §3.3).
    pub contact_angle_deg: f64,
    /// Inner-groove conformity f_i = groove radius / D_b0, without unit (docs/model.md §3.3).
    pub inner_conformity: f64,
    /// Outer-groove conformity f_o = groove radius / D_b0, without unit (docs/model.md §3.3).
    pub outer_conformity: f64,
    /// Young's modulus E of the ball and ring steel, GPa (docs/model.md §3.3).
    pub youngs_modulus_gpa: f64,
    /// Poisson's ratio ν of the ball and ring steel, without unit (docs/model.md §3.3).
    pub poisson_ratio: f64,
    /// Ball density ρ_b, kg/m³, for the gyroscopic moment (docs/model.md §2.2).
    pub ball_density_kg_m3: f64,
    /// Thermal expansion coefficient α_b of the balls, 1/K (docs/model.md §2.4).
    pub ball_expansion_per_k: f64,
    /// Static load rating C0, N, for the load torque (docs/model.md §2.2).
    pub static_rating_n: f64,
    /// Bore diameter d, mm: the inner edge of the housing's cooling area; below the housing
    /// diameter (docs/model.md §2.3).
    pub bore_diameter_mm: f64,
    /// Friction coefficient μ of the spin moment, without unit (docs/model.md §2.2).
    pub friction_coefficient: f64,
    /// Angle θ0 of ball 1 at t = 0, degrees (docs/model.md §3.1).
    pub initial_cage_angle_deg: f64,
    /// Outer diameter D_h of the housing (end shield), mm (docs/model.md §2.3).
    pub housing_diameter_mm: f64,
    /// Width B_h of the housing (end shield), mm (docs/model.md §2.3).
    pub housing_width_mm: f64,
    /// Hertz contact constant K_n, N/m^1.5, overriding the one from geometry; `None` computes it
    /// (docs/model.md §3.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_stiffness_n_per_m1_5: Option<f64>,
    /// Linear stiffness k_b of all bearings together in the ump-only and linear cases, N/m; `None`
    /// takes the equivalent stiffness k_y (docs/model.md §5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear_stiffness_n_per_m: Option<f64>,
}

/// `[lubricant]`: the bearing lubricant of the friction torque (docs/model.md §2.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LubricantConfig {
    /// Palmgren lubrication factor f0, without unit: grease 1, oil bath 2, oil jet 4.
    pub f0: f64,
    /// Base-oil kinematic viscosity ν40 at 40 °C, cSt.
    pub nu40_cst: f64,
    /// Base-oil kinematic viscosity ν100 at 100 °C, cSt; below ν40.
    pub nu100_cst: f64,
}

/// The magnetic pull model, `motor.ump_model` (docs/model.md §4.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UmpModelKind {
    /// The closed form of the exact permeance, valid for any p (the default).
    Exact,
    /// The study's truncation: the permeance series cut after Λ3.
    Guo4,
    /// The pull linear in the displacement, stiffness k_m; for p = 1 with its 2ωt pulsation.
    Linear,
    /// No pull, in any case.
    Off,
}

impl UmpModelKind {
    /// Every model, in the order of declaration.
    pub const ALL: [UmpModelKind; 4] = [
        UmpModelKind::Exact,
        UmpModelKind::Guo4,
        UmpModelKind::Linear,
        UmpModelKind::Off,
    ];
    /// The names in the file, in the order of [`UmpModelKind::ALL`].
    pub(crate) const NAMES: [&'static str; 4] = ["exact", "guo4", "linear", "off"];

    /// The model's name in the file.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// `[motor]`: the motor's rotor, air gap and magnetic pull (docs/model.md §2.4, §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MotorFile", into = "MotorFile")]
pub struct MotorConfig {
    /// Number of pole pairs p (docs/model.md §1).
    pub pole_pairs: u32,
    /// Rotor radius R_r0 at T_ref, mm (docs/model.md §2.4, §4.2).
    pub rotor_radius_mm: f64,
    /// Core length L, mm (docs/model.md §4.2).
    pub core_length_mm: f64,
    /// Mean air gap δ00 at T_ref, mm (docs/model.md §2.4).
    pub air_gap_mm: f64,
    /// `airgap_flux_density_t` or `mmf_a` in the file.
    pub magnetisation: Magnetisation,
    /// Rub limit ε_max on the gap's eccentricity ratio ε = e/δ0, the journal displacement plus
    /// the static and dynamic offsets, without unit (docs/model.md §4.4, §4.6).
    pub max_eccentricity_ratio: f64,
    /// Thermal expansion coefficient α_r of the rotor core, 1/K (docs/model.md §2.4).
    pub core_expansion_per_k: f64,
    /// The magnetic pull model (docs/model.md §4.3).
    pub ump_model: UmpModelKind,
    /// Static eccentricity e_s, µm: the offset of the journal axis from the stator bore centre,
    /// fixed in space; at q = 0 the gap is narrowest toward its angle (docs/model.md §4.6).
    pub static_eccentricity_um: f64,
    /// Angle θ_s of the static offset, degrees from +x toward +y (docs/model.md §4.6).
    pub static_eccentricity_angle_deg: f64,
    /// Dynamic eccentricity e_d, µm: the offset of the rotor core from the journal axis, turning
    /// with the shaft (docs/model.md §4.6).
    pub dynamic_eccentricity_um: f64,
    /// Angle θ_d of the dynamic offset on the shaft, degrees: it points along θ_r(t) + θ_d, as
    /// the unbalance points along θ_r(t) + φ_u (docs/model.md §4.6).
    pub dynamic_eccentricity_angle_deg: f64,
}

impl MotorConfig {
    /// Whether the four eccentricity keys have their defaults; the file then leaves them out,
    /// as it leaves out a `[fault]` group at its defaults.
    pub fn eccentricity_is_default(&self) -> bool {
        let d = Config::default().motor;
        [
            self.static_eccentricity_um,
            self.static_eccentricity_angle_deg,
            self.dynamic_eccentricity_um,
            self.dynamic_eccentricity_angle_deg,
        ] == [
            d.static_eccentricity_um,
            d.static_eccentricity_angle_deg,
            d.dynamic_eccentricity_um,
            d.dynamic_eccentricity_angle_deg,
        ]
    }
}

/// What the supply holds constant (docs/model.md §4.2): one of the two, never both.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Magnetisation {
    /// The air-gap flux density B0, T (`motor.airgap_flux_density_t`; V/f control).
    Flux(f64),
    /// The MMF amplitude F_j, A (`motor.mmf_a`).
    Mmf(f64),
}

/// `[motor]` as written in the file.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotorFile {
    pole_pairs: u32,
    rotor_radius_mm: f64,
    core_length_mm: f64,
    air_gap_mm: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    airgap_flux_density_t: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mmf_a: Option<f64>,
    max_eccentricity_ratio: f64,
    core_expansion_per_k: f64,
    ump_model: UmpModelKind,
    // The eccentricity keys, written all four or none (none while all have their defaults).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    static_eccentricity_um: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    static_eccentricity_angle_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dynamic_eccentricity_um: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dynamic_eccentricity_angle_deg: Option<f64>,
}

impl TryFrom<MotorFile> for MotorConfig {
    type Error = ConfigError;
    fn try_from(m: MotorFile) -> Result<Self, ConfigError> {
        let magnetisation = match (m.airgap_flux_density_t, m.mmf_a) {
            (Some(b0), None) => Magnetisation::Flux(b0),
            (None, Some(f)) => Magnetisation::Mmf(f),
            _ => return Err(flux_or_mmf()),
        };
        let concentric = Config::default().motor;
        Ok(MotorConfig {
            pole_pairs: m.pole_pairs,
            rotor_radius_mm: m.rotor_radius_mm,
            core_length_mm: m.core_length_mm,
            air_gap_mm: m.air_gap_mm,
            magnetisation,
            max_eccentricity_ratio: m.max_eccentricity_ratio,
            core_expansion_per_k: m.core_expansion_per_k,
            ump_model: m.ump_model,
            static_eccentricity_um: m
                .static_eccentricity_um
                .unwrap_or(concentric.static_eccentricity_um),
            static_eccentricity_angle_deg: m
                .static_eccentricity_angle_deg
                .unwrap_or(concentric.static_eccentricity_angle_deg),
            dynamic_eccentricity_um: m
                .dynamic_eccentricity_um
                .unwrap_or(concentric.dynamic_eccentricity_um),
            dynamic_eccentricity_angle_deg: m
                .dynamic_eccentricity_angle_deg
                .unwrap_or(concentric.dynamic_eccentricity_angle_deg),
        })
    }
}

impl From<MotorConfig> for MotorFile {
    fn from(m: MotorConfig) -> Self {
        let (flux, mmf) = match m.magnetisation {
            Magnetisation::Flux(b0) => (Some(b0), None),
            Magnetisation::Mmf(f) => (None, Some(f)),
        };
        let written = (!m.eccentricity_is_default()).then_some(());
        MotorFile {
            pole_pairs: m.pole_pairs,
            rotor_radius_mm: m.rotor_radius_mm,
            core_length_mm: m.core_length_mm,
            air_gap_mm: m.air_gap_mm,
            airgap_flux_density_t: flux,
            mmf_a: mmf,
            max_eccentricity_ratio: m.max_eccentricity_ratio,
            core_expansion_per_k: m.core_expansion_per_k,
            ump_model: m.ump_model,
            static_eccentricity_um: written.map(|_| m.static_eccentricity_um),
            static_eccentricity_angle_deg: written.map(|_| m.static_eccentricity_angle_deg),
            dynamic_eccentricity_um: written.map(|_| m.dynamic_eccentricity_um),
            dynamic_eccentricity_angle_deg: written.map(|_| m.dynamic_eccentricity_angle_deg),
        }
    }
}

fn flux_or_mmf() -> ConfigError {
    ConfigError::Inconsistent {
        keys: "motor.airgap_flux_density_t, motor.mmf_a".into(),
        message: "set exactly one: the flux density (constant flux) or the MMF (constant MMF)"
            .into(),
    }
}

/// How the ball and core temperatures are found, `thermal.mode` (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ThermalMode {
    /// Given by `bearing_temperature_c` and `core_temperature_c` (the default).
    Prescribed,
    /// The steady state that the losses, the speed and the cooling give.
    Computed,
}

impl ThermalMode {
    /// Every mode, in the order of declaration.
    pub const ALL: [ThermalMode; 2] = [ThermalMode::Prescribed, ThermalMode::Computed];
    /// The names in the file, in the order of [`ThermalMode::ALL`].
    pub(crate) const NAMES: [&'static str; 2] = ["prescribed", "computed"];

    /// The mode's name in the file.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// `[thermal]`: temperatures, rotor losses and thermal resistances (docs/model.md §2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalConfig {
    /// Prescribed or computed temperatures.
    pub mode: ThermalMode,
    /// Reference temperature T_ref, °C: the ambient air, at which the geometry is given
    /// (docs/model.md §0).
    pub reference_temperature_c: f64,
    /// Ball temperature in prescribed mode, °C.
    pub bearing_temperature_c: f64,
    /// Rotor core temperature in prescribed mode, °C.
    pub core_temperature_c: f64,
    /// Rotor winding (cage) loss P_w in computed mode, W (docs/model.md §2.1).
    pub winding_loss_w: f64,
    /// Rotor iron loss P_fe in computed mode, W (docs/model.md §2.1).
    pub core_loss_w: f64,
    /// Thermal resistance R_w from the winding to the air, K/W (docs/model.md §2.1).
    pub r_winding_k_per_w: f64,
    /// Thermal resistance R_fe from the core to the air, K/W (docs/model.md §2.1).
    pub r_core_k_per_w: f64,
    /// Thermal resistance R_ic from the winding to the core, K/W (docs/model.md §2.1).
    pub r_winding_core_k_per_w: f64,
    /// Heat capacity C_w of the winding (cage), J/K: the warm-up's (docs/model.md §11.2).
    pub winding_heat_capacity_j_per_k: f64,
    /// Heat capacity C_fe of the core, J/K.
    pub core_heat_capacity_j_per_k: f64,
    /// Heat capacity of one bearing, J/K.
    pub bearing_heat_capacity_j_per_k: f64,
    /// Heat capacity of one bearing's housing (end shield), J/K.
    pub housing_heat_capacity_j_per_k: f64,
}

/// `[air]`: the air inside the bearing, which cools the balls in computed mode
/// (docs/model.md §2.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AirConfig {
    /// Thermal conductivity k_air, W/(m·K).
    pub conductivity_w_mk: f64,
    /// Kinematic viscosity ν_air, m²/s.
    pub kinematic_viscosity_m2_s: f64,
}

/// The study cases of docs/model.md §5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Case {
    /// Ball bearings (NBB) and the magnetic pull (the default).
    Coupled,
    /// Linear isotropic springs k_b and the magnetic pull.
    UmpOnly,
    /// Ball bearings (NBB) without the pull.
    NbbOnly,
    /// Linear springs without the pull: the validation case, whose steady state is known exactly.
    Linear,
}

impl Case {
    /// Every case, in the order of declaration.
    pub const ALL: [Case; 4] = [Case::Coupled, Case::UmpOnly, Case::NbbOnly, Case::Linear];
    /// The names in the file, in the order of [`Case::ALL`].
    pub(crate) const NAMES: [&'static str; 4] = ["coupled", "ump-only", "nbb-only", "linear"];

    /// The case's name in the file and on the command line.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// Whether the rotor is carried by the discrete-ball (NBB) law rather than linear springs.
    pub(crate) fn has_nbb(self) -> bool {
        matches!(self, Case::Coupled | Case::NbbOnly)
    }

    /// Whether the magnetic pull acts.
    pub(crate) fn has_ump(self) -> bool {
        matches!(self, Case::Coupled | Case::UmpOnly)
    }
}

impl std::str::FromStr for Case {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Case::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| {
                format!("unknown case `{s}`; allowed: coupled | ump-only | nbb-only | linear")
            })
    }
}

impl std::fmt::Display for Case {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// `[operating]`: the operating point and the study case (docs/model.md §1, §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "OperatingFile", into = "OperatingFile")]
pub struct OperatingConfig {
    /// `speed_rpm`, `supply_frequency_hz` and `slip` in the file.
    pub point: OperatingSpec,
    /// The study case (docs/model.md §5).
    pub case: Case,
}

/// Which of the operating keys are given: exactly one rule of docs/model.md §1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OperatingSpec {
    /// The speed; the supply frequency follows from the slip (default 0.0033).
    Speed {
        /// Rotor speed, rpm.
        speed_rpm: f64,
        /// Slip, without unit; `None` takes [`DEFAULT_SLIP`].
        slip: Option<f64>,
    },
    /// The supply frequency; the speed follows from the slip (default 0.0033).
    Supply {
        /// Supply frequency f_s, Hz.
        supply_frequency_hz: f64,
        /// Slip, without unit; `None` takes [`DEFAULT_SLIP`].
        slip: Option<f64>,
    },
    /// Both; the slip follows from them.
    SpeedAndSupply {
        /// Rotor speed, rpm.
        speed_rpm: f64,
        /// Supply frequency f_s, Hz.
        supply_frequency_hz: f64,
    },
}

/// Speed used when neither speed nor supply frequency is given (§1).
pub const DEFAULT_SPEED_RPM: f64 = 1196.0;
/// No-load slip used when only one of speed and supply frequency is given (§1).
pub const DEFAULT_SLIP: f64 = 0.0033;

impl OperatingSpec {
    /// The rule that the given keys select (§1): the default speed when neither speed nor
    /// supply frequency is given; a slip beside both is an error.
    pub(crate) fn from_keys(
        speed_rpm: Option<f64>,
        supply_frequency_hz: Option<f64>,
        slip: Option<f64>,
    ) -> Result<Self, ConfigError> {
        Ok(match (speed_rpm, supply_frequency_hz) {
            (Some(_), Some(_)) if slip.is_some() => {
                return Err(ConfigError::Inconsistent {
                    keys: "operating.speed_rpm, operating.supply_frequency_hz, operating.slip"
                        .into(),
                    message: "with both speed and supply frequency the slip follows from them; \
                              remove slip"
                        .into(),
                })
            }
            (Some(n), Some(fs)) => OperatingSpec::SpeedAndSupply {
                speed_rpm: n,
                supply_frequency_hz: fs,
            },
            (None, Some(fs)) => OperatingSpec::Supply {
                supply_frequency_hz: fs,
                slip,
            },
            (n, None) => OperatingSpec::Speed {
                speed_rpm: n.unwrap_or(DEFAULT_SPEED_RPM),
                slip,
            },
        })
    }

    /// The given speed, rpm.
    pub fn speed_rpm(&self) -> Option<f64> {
        self.key(OperatingKey::Speed)
    }

    /// The given supply frequency, Hz.
    pub fn supply_frequency_hz(&self) -> Option<f64> {
        self.key(OperatingKey::Supply)
    }

    /// The given slip.
    pub fn slip(&self) -> Option<f64> {
        self.key(OperatingKey::Slip)
    }

    fn keys(&self) -> (Option<f64>, Option<f64>, Option<f64>) {
        match *self {
            OperatingSpec::Speed { speed_rpm, slip } => (Some(speed_rpm), None, slip),
            OperatingSpec::Supply {
                supply_frequency_hz,
                slip,
            } => (None, Some(supply_frequency_hz), slip),
            OperatingSpec::SpeedAndSupply {
                speed_rpm,
                supply_frequency_hz,
            } => (Some(speed_rpm), Some(supply_frequency_hz), None),
        }
    }

    pub(crate) fn key(&self, which: OperatingKey) -> Option<f64> {
        let (n, f, s) = self.keys();
        match which {
            OperatingKey::Speed => n,
            OperatingKey::Supply => f,
            OperatingKey::Slip => s,
        }
    }
}

/// `[operating]` as written in the file.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OperatingFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    speed_rpm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    supply_frequency_hz: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    slip: Option<f64>,
    case: Case,
}

impl TryFrom<OperatingFile> for OperatingConfig {
    type Error = ConfigError;
    fn try_from(o: OperatingFile) -> Result<Self, ConfigError> {
        Ok(OperatingConfig {
            point: OperatingSpec::from_keys(o.speed_rpm, o.supply_frequency_hz, o.slip)?,
            case: o.case,
        })
    }
}

impl From<OperatingConfig> for OperatingFile {
    fn from(o: OperatingConfig) -> Self {
        let (speed_rpm, supply_frequency_hz, slip) = o.point.keys();
        OperatingFile {
            speed_rpm,
            supply_frequency_hz,
            slip,
            case: o.case,
        }
    }
}

/// `[solver]`: the time integrator and the record (docs/model.md §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverConfig {
    /// The integrator: DOP853 (adaptive) or Newmark (fixed step).
    pub method: SolverMethod,
    /// Output sample rate, Hz (docs/model.md §6.4).
    pub sample_rate_hz: f64,
    /// Number of samples kept after the transient (docs/model.md §6.4).
    pub samples: u64,
    /// Transient discarded before the first sample, s (docs/model.md §6.4).
    pub transient_s: f64,
    /// Newmark: time steps per sample; Δt = 1/(sample_rate_hz · substeps) (docs/model.md §6.2).
    pub substeps: u32,
    /// Newmark: Newton convergence bound on the displacement increment |Δq|, m
    /// (docs/model.md §6.2).
    pub newton_tolerance_m: f64,
    /// Newmark: Newton iterations per step before the step is an error (docs/model.md §6.2).
    pub max_newton_iterations: u32,
    /// DOP853: relative tolerance on every state component, without unit (docs/model.md §6.3).
    pub rtol: f64,
    /// DOP853: absolute displacement tolerance, µm; the velocity tolerance follows from it
    /// (docs/model.md §6.3).
    pub atol_um: f64,
    /// Cap on accepted plus rejected steps (docs/model.md §6.5).
    pub max_steps: u64,
}

/// The time integrator (docs/model.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverMethod {
    /// Newmark average acceleration with Newton-Raphson, fixed step (the study's method).
    Newmark,
    /// Dormand-Prince 8(5,3), adaptive step, dense output at the sample times.
    Dop853,
}

impl SolverMethod {
    /// Every method, in the order of declaration.
    pub const ALL: [SolverMethod; 2] = [SolverMethod::Newmark, SolverMethod::Dop853];
    /// The names in the file, in the order of [`SolverMethod::ALL`].
    pub(crate) const NAMES: [&'static str; 2] = ["newmark", "dop853"];

    /// The method's name in the file.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

impl std::fmt::Display for SolverMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The window of the amplitude spectrum, `analysis.window` (docs/model.md §7.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// No window (the default).
    Rectangular,
    /// The Hann window, its amplitudes divided by its coherent gain ½.
    Hann,
}

impl Window {
    /// Every window, in the order of declaration.
    pub const ALL: [Window; 2] = [Window::Rectangular, Window::Hann];
    /// The names in the file, in the order of [`Window::ALL`].
    pub(crate) const NAMES: [&'static str; 2] = ["rectangular", "hann"];

    /// The window's name in the file.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// `[analysis]`: the amplitude spectrum (docs/model.md §7.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisConfig {
    /// The spectrum's window.
    pub window: Window,
    /// Upper frequency of the spectrum (`spectrum.csv`, its plot) and of the search for further
    /// lines, Hz; `None` takes 5 f_s (docs/model.md §7.2, §7.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum_max_hz: Option<f64>,
    /// The envelope band's lower edge, Hz; with `envelope_band_hi_hz`, the band of the envelope
    /// analysis, else the kurtogram's (docs/model.md §7.6). [`Config::validate`] makes sure both
    /// edges or neither are given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope_band_lo_hz: Option<f64>,
    /// The envelope band's upper edge, Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope_band_hi_hz: Option<f64>,
}

/// `[fault]`: a localized defect in one of the bearings (docs/model.md §3.6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultConfig {
    /// Where the defect sits, or none.
    pub kind: FaultKind,
    /// Width along the rolling direction, mm.
    pub width_mm: f64,
    /// Depth, µm; the ball drops at most as far as its curvature allows in the width.
    pub depth_um: f64,
    /// The defect's angle, degrees: in space for the outer race (0 along +x, 90 at the top), on
    /// the shaft at t = 0 for the inner race, and the defect's spin angle on ball 1 at t = 0 for
    /// a ball (0: facing the outer race).
    pub position_deg: f64,
    /// Which of the `bearing.count` bearings has it, from 0.
    pub bearing_index: u32,
}

impl FaultConfig {
    /// Whether there is no defect.
    pub fn is_healthy(&self) -> bool {
        self.kind == FaultKind::None
    }

    /// Whether every key has its default (a healthy bearing, nothing set for a later fault).
    pub fn is_default(&self) -> bool {
        *self == healthy()
    }
}

/// The site of a localized bearing defect, `fault.kind` (docs/model.md §3.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// A healthy bearing (the default).
    None,
    /// A defect on the outer race, fixed in space.
    OuterRace,
    /// A defect on the inner race, turning with the shaft.
    InnerRace,
    /// A defect on one ball, turning with its spin.
    Ball,
}

impl FaultKind {
    /// Every kind, in the order of declaration.
    pub const ALL: [FaultKind; 4] = [
        FaultKind::None,
        FaultKind::OuterRace,
        FaultKind::InnerRace,
        FaultKind::Ball,
    ];
    /// The names in the file, in the order of [`FaultKind::ALL`].
    pub(crate) const NAMES: [&'static str; 4] = ["none", "outer_race", "inner_race", "ball"];

    /// The kind's name in the file.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

impl std::fmt::Display for FaultKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The operating-point flags of `run`, which replace all three operating keys of the file (§1).
#[derive(Debug, Clone, Default)]
pub struct OperatingOverride {
    /// `--speed-rpm`: the rotor speed, rpm.
    pub speed_rpm: Option<f64>,
    /// `--supply-hz`: the supply frequency, Hz.
    pub supply_frequency_hz: Option<f64>,
    /// `--slip`: the slip, without unit.
    pub slip: Option<f64>,
}

impl Default for Config {
    /// The defaults of `KEYS` (docs/model.md §8).
    fn default() -> Self {
        let mut c = Config::blank();
        for k in KEYS {
            k.put_initial(&mut c);
        }
        c
    }
}

impl Config {
    /// Placeholders, each overwritten by its key's default in [`Config::default`].
    fn blank() -> Config {
        Config {
            rotor: RotorConfig {
                mass_kg: 0.0,
                damping_ns_per_m: 0.0,
                unbalance_eccentricity_um: 0.0,
                unbalance_phase_deg: 0.0,
                gravity_m_s2: 0.0,
                model: RotorModel::Jeffcott,
            },
            bearing: BearingConfig {
                designation: String::new(),
                count: 0,
                balls: 0,
                ball_diameter_mm: 0.0,
                pitch_diameter_mm: 0.0,
                radial_clearance_um: 0.0,
                contact_angle_deg: 0.0,
                inner_conformity: 0.0,
                outer_conformity: 0.0,
                youngs_modulus_gpa: 0.0,
                poisson_ratio: 0.0,
                ball_density_kg_m3: 0.0,
                ball_expansion_per_k: 0.0,
                static_rating_n: 0.0,
                bore_diameter_mm: 0.0,
                friction_coefficient: 0.0,
                initial_cage_angle_deg: 0.0,
                housing_diameter_mm: 0.0,
                housing_width_mm: 0.0,
                contact_stiffness_n_per_m1_5: None,
                linear_stiffness_n_per_m: None,
            },
            lubricant: LubricantConfig {
                f0: 0.0,
                nu40_cst: 0.0,
                nu100_cst: 0.0,
            },
            motor: MotorConfig {
                pole_pairs: 0,
                rotor_radius_mm: 0.0,
                core_length_mm: 0.0,
                air_gap_mm: 0.0,
                magnetisation: Magnetisation::Flux(0.0),
                max_eccentricity_ratio: 0.0,
                core_expansion_per_k: 0.0,
                ump_model: UmpModelKind::Exact,
                static_eccentricity_um: 0.0,
                static_eccentricity_angle_deg: 0.0,
                dynamic_eccentricity_um: 0.0,
                dynamic_eccentricity_angle_deg: 0.0,
            },
            thermal: ThermalConfig {
                mode: ThermalMode::Prescribed,
                reference_temperature_c: 0.0,
                bearing_temperature_c: 0.0,
                core_temperature_c: 0.0,
                winding_loss_w: 0.0,
                core_loss_w: 0.0,
                r_winding_k_per_w: 0.0,
                r_core_k_per_w: 0.0,
                r_winding_core_k_per_w: 0.0,
                winding_heat_capacity_j_per_k: 0.0,
                core_heat_capacity_j_per_k: 0.0,
                bearing_heat_capacity_j_per_k: 0.0,
                housing_heat_capacity_j_per_k: 0.0,
            },
            air: AirConfig {
                conductivity_w_mk: 0.0,
                kinematic_viscosity_m2_s: 0.0,
            },
            operating: OperatingConfig {
                point: OperatingSpec::Speed {
                    speed_rpm: 0.0,
                    slip: None,
                },
                case: Case::Coupled,
            },
            solver: SolverConfig {
                method: SolverMethod::Dop853,
                sample_rate_hz: 0.0,
                samples: 0,
                transient_s: 0.0,
                substeps: 0,
                newton_tolerance_m: 0.0,
                max_newton_iterations: 0,
                rtol: 0.0,
                atol_um: 0.0,
                max_steps: 0,
            },
            analysis: AnalysisConfig {
                window: Window::Rectangular,
                spectrum_max_hz: None,
                envelope_band_lo_hz: None,
                envelope_band_hi_hz: None,
            },
            fault: FaultConfig {
                kind: FaultKind::None,
                width_mm: 0.0,
                depth_um: 0.0,
                position_deg: 0.0,
                bearing_index: 0,
            },
            fe: None,
            transient: None,
        }
    }

    /// The finite-element shaft when `rotor.model = "fe"`: `[fe]`, or the flexible default
    /// motor when the file has none; `None` for the rigid rotor.
    pub fn fe_shaft(&self) -> Option<std::borrow::Cow<'_, FeConfig>> {
        match self.rotor.model {
            RotorModel::Jeffcott => None,
            RotorModel::Fe => Some(match &self.fe {
                Some(fe) => std::borrow::Cow::Borrowed(fe),
                None => std::borrow::Cow::Owned(FeConfig::default_motor()),
            }),
        }
    }

    /// Parse a complete or partial TOML document over the defaults and validate it.
    pub fn from_toml_str(text: &str) -> Result<Config, ConfigError> {
        ConfigBuilder::new()
            .with_toml_str(text, "<string>")?
            .build()
    }

    /// Serialise to TOML (every resolved key).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("config serialises")
    }

    /// Set the key `group.key` to `value`, with the checks a file's value gets: the key must
    /// exist, the value must have its type (an integer serves for a number, a whole float for a
    /// count) and lie in its range; a name must be one of the key's choices. `value` is any
    /// [`toml::Value`] or what converts into one (`f64`, `i64`, `&str`, ...).
    ///
    /// The operating keys act as in a file (§1): a speed replaces a supply frequency given alone
    /// and the other way round, keeping the slip; with both given (as by
    /// [`Config::set_operating`]) each replaces its own value, and a slip beside both is an
    /// error; setting
    /// `motor.mmf_a` or `motor.airgap_flux_density_t` switches the [`Magnetisation`]. Checks that
    /// join several keys (ball below pitch diameter, ...) are [`Config::validate`]'s.
    pub fn set(&mut self, key: &str, value: impl Into<Value>) -> Result<(), ConfigError> {
        keys::key(key, "set")?.apply(self, value.into())
    }

    /// The value of `group.key`, `None` for a key that is unset (an error for an unknown key).
    pub fn get(&self, key: &str) -> Result<Option<Value>, ConfigError> {
        Ok(keys::key(key, "get")?.get(self))
    }

    /// The operating point (what `--speed-rpm`, `--supply-hz` and `--slip` give), its values
    /// range-checked.
    pub fn set_operating(&mut self, point: OperatingSpec) -> Result<(), ConfigError> {
        for (key, value) in [
            ("operating.speed_rpm", point.speed_rpm()),
            ("operating.supply_frequency_hz", point.supply_frequency_hz()),
            ("operating.slip", point.slip()),
        ] {
            if let (Some(v), Some(r)) = (value, range_of(key)) {
                r.check(key, v)?;
            }
        }
        self.operating.point = point;
        Ok(())
    }

    /// `operating.case`.
    pub fn set_case(&mut self, case: Case) {
        self.operating.case = case;
    }

    /// Prescribe `t_c` (°C) for both the bearing balls and the rotor core.
    /// On an error nothing is changed.
    pub fn set_temperature(&mut self, t_c: f64) -> Result<(), ConfigError> {
        let mut next = self.clone();
        next.thermal.mode = ThermalMode::Prescribed;
        next.set("thermal.bearing_temperature_c", t_c)?;
        next.set("thermal.core_temperature_c", t_c)?;
        *self = next;
        Ok(())
    }

    /// The mass unbalance: eccentricity e_u (µm) and phase φ_u (degrees).
    /// On an error nothing is changed.
    pub fn set_unbalance(
        &mut self,
        eccentricity_um: f64,
        phase_deg: f64,
    ) -> Result<(), ConfigError> {
        let mut next = self.clone();
        next.set("rotor.unbalance_eccentricity_um", eccentricity_um)?;
        next.set("rotor.unbalance_phase_deg", phase_deg)?;
        *self = next;
        Ok(())
    }

    /// Replace one operating key and apply §1 to the result, as a file giving that key does: a
    /// speed replaces a supply frequency given alone and the other way round (the slip is
    /// kept); with both given ([`OperatingSpec::SpeedAndSupply`]) each replaces its own value, and
    /// a slip beside both is an error.
    fn set_operating_key(&mut self, which: OperatingKey, value: f64) -> Result<(), ConfigError> {
        use OperatingSpec::{Speed, SpeedAndSupply, Supply};
        let p = self.operating.point;
        let (n, f, s) = match (which, p) {
            (
                OperatingKey::Speed,
                SpeedAndSupply {
                    supply_frequency_hz,
                    ..
                },
            ) => (Some(value), Some(supply_frequency_hz), None),
            (OperatingKey::Speed, Speed { slip, .. } | Supply { slip, .. }) => {
                (Some(value), None, slip)
            }
            (OperatingKey::Supply, SpeedAndSupply { speed_rpm, .. }) => {
                (Some(speed_rpm), Some(value), None)
            }
            (OperatingKey::Supply, Speed { slip, .. } | Supply { slip, .. }) => {
                (None, Some(value), slip)
            }
            (OperatingKey::Slip, _) => (p.speed_rpm(), p.supply_frequency_hz(), Some(value)),
        };
        self.operating.point = OperatingSpec::from_keys(n, f, s)?;
        Ok(())
    }

    /// Check every value against its physical range and the consistency rules (§9).
    pub fn validate(&self) -> Result<(), ConfigError> {
        for k in KEYS {
            if let (Some(r), Some(v)) = (k.range, k.number(self)) {
                r.check(k.path, v)?;
            }
        }
        let inconsistent = |keys: &str, message: String| {
            Err(ConfigError::Inconsistent {
                keys: keys.into(),
                message,
            })
        };
        let b = &self.bearing;
        if b.ball_diameter_mm >= b.pitch_diameter_mm {
            return inconsistent(
                "bearing.ball_diameter_mm, bearing.pitch_diameter_mm",
                format!(
                    "ball diameter {} mm must be smaller than the pitch diameter {} mm",
                    number(b.ball_diameter_mm),
                    number(b.pitch_diameter_mm)
                ),
            );
        }
        if b.bore_diameter_mm >= b.housing_diameter_mm {
            return inconsistent(
                "bearing.bore_diameter_mm, bearing.housing_diameter_mm",
                format!(
                    "bore {} mm must be smaller than the housing diameter {} mm",
                    number(b.bore_diameter_mm),
                    number(b.housing_diameter_mm)
                ),
            );
        }
        let l = &self.lubricant;
        if l.nu100_cst >= l.nu40_cst {
            return inconsistent(
                "lubricant.nu40_cst, lubricant.nu100_cst",
                format!(
                    "the viscosity at 100 °C ({} cSt) must be below that at 40 °C ({} cSt)",
                    number(l.nu100_cst),
                    number(l.nu40_cst)
                ),
            );
        }
        let a = &self.analysis;
        const BAND: &str = "analysis.envelope_band_lo_hz, analysis.envelope_band_hi_hz";
        match (a.envelope_band_lo_hz, a.envelope_band_hi_hz) {
            (Some(lo), Some(hi)) if lo >= hi => {
                return inconsistent(
                    BAND,
                    format!(
                        "the envelope band {}-{} Hz must have its lower edge below its upper one",
                        number(lo),
                        number(hi)
                    ),
                )
            }
            (Some(_), None) | (None, Some(_)) => {
                return inconsistent(
                    BAND,
                    "give both edges of the envelope band, or neither".into(),
                )
            }
            _ => {}
        }
        // §4.6: the offsets alone must leave the cold gap open by the rub limit; the thermal
        // gap and the journal's displacement are judged by the rub check as the rotor runs.
        let m = &self.motor;
        let offset_um = m.static_eccentricity_um + m.dynamic_eccentricity_um;
        let limit_um = m.max_eccentricity_ratio * m.air_gap_mm * 1e3;
        if offset_um >= limit_um {
            return inconsistent(
                "motor.static_eccentricity_um, motor.dynamic_eccentricity_um, \
                 motor.max_eccentricity_ratio, motor.air_gap_mm",
                format!(
                    "the static and dynamic eccentricities add up to {} µm, which reaches the rub \
                     limit {} of the {} mm air gap ({} µm): the offsets must stay below it",
                    number(offset_um),
                    number(m.max_eccentricity_ratio),
                    number(m.air_gap_mm),
                    number(limit_um)
                ),
            );
        }
        let f = &self.fault;
        if !f.is_healthy() {
            let case = self.operating.case;
            if !case.has_nbb() {
                return inconsistent(
                    "fault.kind, operating.case",
                    format!(
                        "{} acts through the balls, and the {case} case has linear springs \
                         in their place: run the coupled or nbb-only case",
                        match f.kind {
                            FaultKind::OuterRace => "an outer-race defect",
                            FaultKind::InnerRace => "an inner-race defect",
                            _ => "a ball defect",
                        }
                    ),
                );
            }
            if f.bearing_index >= b.count {
                return inconsistent(
                    "fault.bearing_index, bearing.count",
                    format!(
                        "bearing {} does not exist: the bearings are numbered 0 to {}",
                        f.bearing_index,
                        b.count - 1
                    ),
                );
            }
            // §3.6: one ball at a time crosses a race defect, and the ball spans the defect.
            let (d, dm) = (b.ball_diameter_mm, b.pitch_diameter_mm);
            let spacing = std::f64::consts::PI * (dm - d) / b.balls as f64;
            let by_ball = "fault.width_mm, bearing.ball_diameter_mm";
            let (limit, what, keys) = match f.kind {
                FaultKind::Ball => (d, format!("the ball diameter {} mm", number(d)), by_ball),
                _ if spacing < d => (
                    spacing,
                    format!(
                        "the balls' spacing on the inner race {} mm",
                        number(spacing)
                    ),
                    "fault.width_mm, bearing.pitch_diameter_mm, bearing.ball_diameter_mm, \
                     bearing.balls",
                ),
                _ => (d, format!("the ball diameter {} mm", number(d)), by_ball),
            };
            if f.width_mm >= limit {
                return inconsistent(
                    keys,
                    format!(
                        "a defect {} mm wide must be narrower than {what}",
                        number(f.width_mm)
                    ),
                );
            }
        }
        match (self.rotor.model, &self.fe) {
            (RotorModel::Jeffcott, Some(_)) => return inconsistent(
                "fe, rotor.model",
                "an [fe] shaft is given but rotor.model is \"jeffcott\": set rotor.model = \"fe\" \
                     to use it, or leave [fe] out"
                    .into(),
            ),
            (RotorModel::Fe, fe) => {
                let shaft = fe.clone().unwrap_or_else(FeConfig::default_motor);
                shaft.validate(b.count)?;
                if self.fault.kind != FaultKind::None {
                    return inconsistent(
                        "fault.kind, rotor.model",
                        "bearing defects are modelled on the rigid rotor only".into(),
                    );
                }
                if self.solver.method == SolverMethod::Newmark {
                    return inconsistent(
                        "solver.method, rotor.model",
                        "the flexible rotor is integrated by dop853 only: set solver.method = \"dop853\"".into(),
                    );
                }
            }
            (RotorModel::Jeffcott, None) => {}
        }
        Ok(())
    }
}

/// [`init_text`] for the rotor `model`: with `fe`, `rotor.model = "fe"` and the flexible default
/// motor's `[fe]` group (docs/model.md §10.4).
pub fn init_text_for(model: RotorModel) -> String {
    let text = init_text();
    match model {
        RotorModel::Jeffcott => text,
        RotorModel::Fe => {
            let rigid = format!("model = \"{}\"", RotorModel::Jeffcott.name());
            let flexible = format!("{:<width$}", "model = \"fe\"", width = rigid.len());
            text.replacen(&rigid, &flexible, 1) + &fe::init_section(&FeConfig::default_motor())
        }
    }
}

/// Every numeric key with its allowed interval: (key, low, high, low included, high included).
pub fn numeric_keys() -> impl Iterator<Item = (&'static str, f64, f64, bool, bool)> {
    KEYS.iter().filter_map(|k| {
        k.range
            .map(|r| (k.path, r.lo, r.hi, r.lo_closed, r.hi_closed))
    })
}

fn range_of(key: &str) -> Option<Range> {
    KEYS.iter().find(|k| k.path == key).and_then(|k| k.range)
}

/// Check a derived quantity (e.g. the supply frequency that speed and slip give, or a computed
/// temperature) against the range of the key it stands for.
pub(crate) fn check_derived(key: &str, value: f64, how: &str) -> Result<(), ConfigError> {
    match range_of(key) {
        Some(r) => r.check(&format!("{key} ({how})"), value),
        None => Ok(()),
    }
}

/// Check `value` against the range of the numeric key `key` (labelled `what` in the error, e.g.
/// a calibration bound); a key without a range passes.
pub fn check_key_range(key: &str, what: &str, value: f64) -> Result<(), ConfigError> {
    match range_of(key) {
        Some(r) => r.check(what, value),
        None => Ok(()),
    }
}

/// Builds a [`Config`] from layers: the embedded defaults, an optional file, `--set` overrides and
/// command-line flags, in that order. A later layer replaces a key of an earlier one; the rules
/// of §1 and §4.2 look at the keys the layers give together.
#[derive(Debug, Clone, Default)]
pub struct ConfigBuilder {
    /// The given keys (indices into [`KEYS`]) with values of the right type.
    user: BTreeMap<usize, Value>,
    /// The keys given one by one ([`ConfigBuilder::with_set`], [`ConfigBuilder::with_value`]),
    /// not by a file: an operating point given later must not drop them without a word.
    assigned: std::collections::BTreeSet<usize>,
    /// An assigned key that a whole operating point or thermal state replaced, and what
    /// replaced it: `build` refuses.
    replaced_assignment: Option<(&'static str, &'static str)>,
    /// `[fe]` as given, over the flexible default motor's, with `--set fe.KEY` overrides merged
    /// in; read at `build`.
    fe: Option<Table>,
    /// `[transient]` as given, checked at once.
    transient: Option<TransientConfig>,
    /// Where `[fe]` came from, for its errors.
    fe_origin: String,
}

/// What a whole operating point replaces (the refusal of [`ConfigBuilder::build`]).
const OPERATING_REPLACES: &str = "the operating point was given as a whole (a speed or supply \
     frequency of the run or of a sweep's point), which replaces operating.speed_rpm, \
     supply_frequency_hz and slip; give the operating point in one place";

/// What a prescribed temperature or a thermal mode replaces.
const THERMAL_REPLACES: &str = "a temperature or thermal mode was given as a whole (of the run \
     or of a sweep's point), which replaces it; give the thermal state in one place";

fn index(path: &str) -> Option<usize> {
    KEYS.iter().position(|k| k.path == path)
}

impl ConfigBuilder {
    /// The embedded defaults, with no key given.
    pub fn new() -> Self {
        Self::default()
    }

    /// Layer a TOML document (a user's file) over the defaults.
    pub fn with_toml_str(mut self, text: &str, source: &str) -> Result<Self, ConfigError> {
        let table: Table = text
            .parse()
            .map_err(|e: toml::de::Error| ConfigError::Parse {
                origin: source.into(),
                message: e.to_string(),
            })?;
        let mut layer = Vec::new();
        for (group, value) in table {
            if group == "fe" {
                let Value::Table(entries) = value else {
                    return Err(ConfigError::Parse {
                        origin: source.into(),
                        message: "`fe` must be a table ([fe])".into(),
                    });
                };
                // Each key given replaces the flexible default motor's (or an earlier layer's).
                let mut table = self.fe.take().unwrap_or_else(fe::default_table);
                table.extend(entries);
                self.fe = Some(table);
                self.fe_origin = source.into();
                continue;
            }
            if group == "transient" {
                let parsed =
                    TransientConfig::deserialize(value).map_err(|e| ConfigError::Parse {
                        origin: format!("{source} [transient]"),
                        message: format!(
                            "{}; the keys are {} (numbers; times_s and supply_hz are arrays, \
                         revolutions_per_block a whole number)",
                            e.to_string().trim_end(),
                            transient::KEYS.join(", ")
                        ),
                    })?;
                self.transient = Some(parsed);
                continue;
            }
            keys::check_group(&group, source)?;
            let Value::Table(entries) = value else {
                return Err(ConfigError::Parse {
                    origin: source.into(),
                    message: format!("`{group}` must be a table ([{group}])"),
                });
            };
            for (name, value) in entries {
                let k = keys::key(&format!("{group}.{name}"), source)?;
                layer.push((k, value));
            }
        }
        for (k, value) in layer {
            self = self.with_checked(k, value)?;
        }
        Ok(self)
    }

    /// Layer a TOML file over the defaults.
    pub fn with_file(self, path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        self.with_toml_str(&text, &path.display().to_string())
    }

    /// Apply one `group.key=value` override. The value is read as a TOML value (number, boolean,
    /// quoted or bare string); a bare word for a string key is that string, even when it reads
    /// as a number (`bearing.designation=6205`).
    pub fn with_set(self, assignment: &str) -> Result<Self, ConfigError> {
        let bad = |reason: &str| ConfigError::BadOverride {
            text: assignment.into(),
            reason: reason.into(),
        };
        let (path, raw) = assignment
            .split_once('=')
            .ok_or_else(|| bad("expected group.key=value"))?;
        let (group, name) = path
            .trim()
            .split_once('.')
            .ok_or_else(|| bad("expected group.key=value"))?;
        let raw = raw.trim();
        if group.trim() == "fe" {
            return self.with_fe_scalar(name.trim(), raw, assignment);
        }
        if group.trim() == "transient" {
            return self.with_transient_key(name.trim(), raw, assignment);
        }
        let k = keys::key(&format!("{}.{}", group.trim(), name.trim()), assignment)?;
        let mut builder = self;
        builder.assigned.extend(index(k.path));
        let value = format!("v = {raw}")
            .parse::<Table>()
            .ok()
            .and_then(|mut t| t.remove("v"))
            .filter(|v| !k.is_text() || v.is_str())
            .unwrap_or_else(|| Value::String(raw.to_string()));
        builder.with_checked(k, value)
    }

    /// `--set transient.NAME=RAW`: one key of `[transient]` (an array as `[0, 10, 20]`), over
    /// the file's group.
    fn with_transient_key(
        mut self,
        name: &str,
        raw: &str,
        assignment: &str,
    ) -> Result<Self, ConfigError> {
        let mut table = match Value::try_from(self.transient.take().unwrap_or_default()) {
            Ok(Value::Table(t)) => t,
            _ => Table::new(),
        };
        let value = format!("v = {raw}")
            .parse::<Table>()
            .ok()
            .and_then(|mut t| t.remove("v"))
            .ok_or_else(|| ConfigError::BadOverride {
                text: assignment.into(),
                reason: "the value is no TOML number or array".into(),
            })?;
        table.insert(name.into(), value);
        let parsed =
            TransientConfig::deserialize(Value::Table(table)).map_err(|e| ConfigError::Parse {
                origin: assignment.into(),
                message: format!(
                    "{}; the keys of [transient] are {}",
                    e.to_string().trim_end(),
                    transient::KEYS.join(", ")
                ),
            })?;
        self.transient = Some(parsed);
        Ok(self)
    }

    /// `--set fe.NAME=RAW`: one scalar key of `[fe]`, over the file's `[fe]` or the flexible
    /// default motor's.
    fn with_fe_scalar(
        mut self,
        name: &str,
        raw: &str,
        assignment: &str,
    ) -> Result<Self, ConfigError> {
        let Some((_, range)) = fe::SCALAR_KEYS.iter().find(|(k, _)| *k == name) else {
            return Err(ConfigError::UnknownKey {
                key: format!("fe.{name}"),
                origin: assignment.into(),
                known: fe::SCALAR_KEYS.map(|(k, _)| k).join(", ")
                    + " (elements, disks and the node lists go in a file's [fe] group)",
                suggestion: None,
            });
        };
        let key = format!("fe.{name}");
        let value: f64 = raw.parse().map_err(|_| ConfigError::WrongType {
            key: key.clone(),
            value: raw.into(),
            expected: "a number".into(),
        })?;
        range.check(&key, value)?;
        let value = if name == "output_node" || name == "modes" {
            if value.fract() != 0.0 {
                return Err(ConfigError::WrongType {
                    key,
                    value: raw.into(),
                    expected: "a whole number".into(),
                });
            }
            Value::Integer(value as i64)
        } else {
            Value::Float(value)
        };
        let mut table = self.fe.take().unwrap_or_else(fe::default_table);
        table.insert(name.into(), value);
        self.fe = Some(table);
        if self.fe_origin.is_empty() {
            self.fe_origin = assignment.into();
        }
        Ok(self)
    }

    /// Give the key `group.key` a value (the typed form of [`ConfigBuilder::with_set`]); the
    /// value is checked as [`Config::set`] checks it, its range when the config is built.
    pub fn with_value(self, key: &str, value: impl Into<Value>) -> Result<Self, ConfigError> {
        let k = keys::key(key, "set")?;
        let mut builder = self;
        builder.assigned.extend(index(k.path));
        builder.with_checked(k, value.into())
    }

    /// Record `samples` at `sample_rate_hz` (`solver.sample_rate_hz`, `solver.samples`), checked
    /// like any other value.
    pub fn with_record_length(
        self,
        sample_rate_hz: f64,
        samples: u64,
    ) -> Result<Self, ConfigError> {
        let samples = i64::try_from(samples).map_err(|_| ConfigError::BadOverride {
            text: format!("solver.samples={samples}"),
            reason: "too many samples".into(),
        })?;
        self.with_value("solver.sample_rate_hz", sample_rate_hz)?
            .with_value("solver.samples", samples)
    }

    fn with_checked(mut self, k: &'static KeySpec, value: Value) -> Result<Self, ConfigError> {
        let value = k.coerce(value)?;
        if let Some(i) = index(k.path) {
            self.user.insert(i, value);
        }
        Ok(self)
    }

    /// A value of the right type for an internal key.
    fn put(&mut self, path: &str, value: Value) {
        debug_assert!(index(path).is_some(), "{path} is a key");
        if let Some(i) = index(path) {
            self.user.insert(i, value);
        }
    }

    fn has(&self, path: &str) -> bool {
        index(path).is_some_and(|i| self.user.contains_key(&i))
    }

    /// `--speed-rpm`, `--supply-hz`, `--slip`: replace the operating keys when a speed or a
    /// supply frequency is given (docs/model.md §1); a speed or a supply frequency alone, without
    /// a slip, keeps the configured slip.
    /// A speed, supply frequency or slip assigned one by one is not dropped: `build` refuses
    /// it (the file's keys are replaced as documented).
    pub fn with_operating(mut self, op: &OperatingOverride) -> Self {
        if op.speed_rpm.is_some() || op.supply_frequency_hz.is_some() {
            // A speed or a supply frequency alone keeps the configured slip (§1).
            let keeps_slip =
                op.slip.is_none() && (op.speed_rpm.is_some() != op.supply_frequency_hz.is_some());
            let replaced: &[&str] = if keeps_slip {
                &["operating.speed_rpm", "operating.supply_frequency_hz"]
            } else {
                &[
                    "operating.speed_rpm",
                    "operating.supply_frequency_hz",
                    "operating.slip",
                ]
            };
            for &k in replaced {
                if let Some(i) = index(k) {
                    if self.assigned.remove(&i) {
                        self.replaced_assignment
                            .get_or_insert((KEYS[i].path, OPERATING_REPLACES));
                    }
                    self.user.remove(&i);
                }
            }
        }
        for (k, v) in [
            ("operating.speed_rpm", op.speed_rpm),
            ("operating.supply_frequency_hz", op.supply_frequency_hz),
            ("operating.slip", op.slip),
        ] {
            if let Some(v) = v {
                self.put(k, Value::Float(v));
            }
        }
        self
    }

    /// `--temperature-c T`: prescribe T for both the bearing balls and the rotor core.
    pub fn with_temperature(self, t_c: f64) -> Self {
        self.with_prescribed(Some(t_c), Some(t_c))
    }

    /// Prescribe the ball and/or the core temperature (°C), leaving the other as configured. A
    /// temperature or mode assigned one by one ([`ConfigBuilder::with_set`]) that this replaces
    /// with another value is not dropped: `build` refuses it.
    pub fn with_prescribed(mut self, bearing_c: Option<f64>, core_c: Option<f64>) -> Self {
        self = self.with_thermal_mode(ThermalMode::Prescribed);
        if let Some(t) = bearing_c {
            self.replace(
                "thermal.bearing_temperature_c",
                Value::Float(t),
                THERMAL_REPLACES,
            );
        }
        if let Some(t) = core_c {
            self.replace(
                "thermal.core_temperature_c",
                Value::Float(t),
                THERMAL_REPLACES,
            );
        }
        self
    }

    /// `thermal.mode`; an assigned other mode is refused by `build`, as by
    /// [`ConfigBuilder::with_prescribed`].
    pub fn with_thermal_mode(mut self, mode: ThermalMode) -> Self {
        self.replace(
            "thermal.mode",
            Value::String(mode.name().into()),
            THERMAL_REPLACES,
        );
        self
    }

    /// Give `key` a value that replaces the file's, as an axis of a sweep does. A value
    /// assigned one by one ([`ConfigBuilder::with_set`]) that this changes is not dropped:
    /// `build` refuses it, naming `by`, what replaced it.
    pub fn with_replaced(
        mut self,
        key: &str,
        value: impl Into<Value>,
        by: &'static str,
    ) -> Result<Self, ConfigError> {
        let k = keys::key(key, "set")?;
        let value = k.coerce(value.into())?;
        self.replace(k.path, value, by);
        Ok(self)
    }

    /// Put `value`, noting an assigned key it changes (`build` refuses that, naming `by`).
    fn replace(&mut self, path: &str, value: Value, by: &'static str) {
        if let Some(i) = index(path) {
            let number = |v: &Value| v.as_float().or(v.as_integer().map(|n| n as f64));
            let same = self.user.get(&i).is_some_and(|old| {
                old == &value || (number(old).is_some() && number(old) == number(&value))
            });
            if self.assigned.contains(&i) && !same {
                self.replaced_assignment.get_or_insert((KEYS[i].path, by));
            }
            self.user.insert(i, value);
        }
    }

    /// `--case`.
    pub fn with_case(mut self, case: Case) -> Self {
        self.put("operating.case", Value::String(case.name().into()));
        self
    }

    /// The defaults with every given key set through [`Config::set`]'s checks, then validated.
    pub fn build(self) -> Result<Config, ConfigError> {
        if let Some((key, by)) = self.replaced_assignment {
            return Err(ConfigError::Inconsistent {
                keys: key.into(),
                message: format!("it was set, then {by}"),
            });
        }
        // §4.2: the MMF replaces the flux; giving both is an error.
        if self.has("motor.mmf_a") && self.has("motor.airgap_flux_density_t") {
            return Err(flux_or_mmf());
        }
        let mut config = Config::default();
        // §1: speed and supply frequency given together fix the slip; each is set again below,
        // with its range check, replacing its own value.
        if self.has("operating.speed_rpm") && self.has("operating.supply_frequency_hz") {
            config.operating.point = OperatingSpec::SpeedAndSupply {
                speed_rpm: DEFAULT_SPEED_RPM,
                supply_frequency_hz: DEFAULT_SPEED_RPM / 60.0,
            };
        }
        for (i, value) in self.user {
            KEYS[i].apply(&mut config, value)?;
        }
        if let Some(table) = self.fe {
            fe::check_entries(&table, &self.fe_origin)?;
            config.fe = Some(FeConfig::deserialize(Value::Table(table)).map_err(|e| {
                ConfigError::Parse {
                    origin: format!("{} [fe]", self.fe_origin),
                    message: format!(
                        "{}; each element is {{ length_mm, outer_diameter_mm, inner_diameter_mm }} \
                         in mm, each disk {{ node, mass_kg, polar_inertia_kg_m2, \
                         diametral_inertia_kg_m2 }}, nodes are whole numbers from 0, core_nodes \
                         holds two of them (`motordyn init --rotor fe` prints a full group)",
                        e.to_string().trim_end()
                    ),
                }
            })?);
        }
        config.transient = self.transient;
        config.validate()?;
        Ok(config)
    }
}

#[cfg(test)]
mod tests {
    use super::keys::Initial;
    use super::*;

    #[test]
    fn embedded_default_is_the_section_8_motor() {
        let c = Config::default();
        assert_eq!(c.rotor.mass_kg, 5.0);
        assert_eq!(c.bearing.balls, 9);
        assert_eq!(c.motor.magnetisation, Magnetisation::Flux(0.55));
        assert_eq!(
            c.operating.point,
            OperatingSpec::Speed {
                speed_rpm: 1196.0,
                slip: None
            }
        );
        assert_eq!(c.solver.samples, 40000);
        c.validate().unwrap();
    }

    #[test]
    fn every_key_is_written_by_its_default() {
        // A blank field left by the defaults would show as a difference here.
        // The defaults leave `[fault]` out, so a fault is set to write that group too; a key set
        // while the bearing is healthy is written.
        let mut later = Config::default();
        later.set("fault.depth_um", 2.0).unwrap();
        assert_eq!(
            Config::from_toml_str(&later.to_toml_string()).unwrap(),
            later
        );
        // The four eccentricity keys of `[motor]` are left out in the same way: one angle set
        // writes all four.
        let mut faulty = Config::default();
        faulty.set("fault.kind", "ball").unwrap();
        faulty
            .set("motor.static_eccentricity_angle_deg", 30.0)
            .unwrap();
        let eccentricity = |k: &KeySpec| {
            k.path.starts_with("motor.static_eccentricity")
                || k.path.starts_with("motor.dynamic_eccentricity")
        };
        let healthy: Table = Config::default().to_toml_string().parse().unwrap();
        assert!(healthy.get("fault").is_none());
        let table: Table = faulty.to_toml_string().parse().unwrap();
        for k in KEYS {
            let value = table.get(k.group()).and_then(|g| g.get(k.name()));
            assert_eq!(value.cloned(), k.get(&faulty), "{}", k.path);
            if eccentricity(k) {
                let motor = healthy.get("motor").unwrap();
                assert!(motor.get(k.name()).is_none(), "{}", k.path);
            } else if k.group() != "fault" {
                let same = healthy.get(k.group()).and_then(|g| g.get(k.name()));
                assert_eq!(same, value, "{}", k.path);
            }
            match k.initial {
                Initial::Unset { .. } => assert!(value.is_none(), "{}", k.path),
                _ => assert!(value.is_some(), "{}", k.path),
            }
        }
        // And the file reads back to the same configuration.
        assert_eq!(
            Config::from_toml_str(&faulty.to_toml_string()).unwrap(),
            faulty
        );
    }

    #[test]
    fn names_are_those_of_the_file() {
        fn serde_names<T: Serialize>(all: &[T]) -> Vec<String> {
            all.iter()
                .map(|v| Value::try_from(v).unwrap().as_str().unwrap().to_string())
                .collect()
        }
        assert_eq!(serde_names(&Case::ALL), Case::NAMES);
        assert_eq!(serde_names(&UmpModelKind::ALL), UmpModelKind::NAMES);
        assert_eq!(serde_names(&ThermalMode::ALL), ThermalMode::NAMES);
        assert_eq!(serde_names(&SolverMethod::ALL), SolverMethod::NAMES);
        assert_eq!(serde_names(&Window::ALL), Window::NAMES);
    }

    #[test]
    fn init_text_round_trips_to_the_defaults() {
        let init = init_text();
        assert_eq!(Config::from_toml_str(&init).unwrap(), Config::default());
        // Every commented optional key of the init text parses once uncommented (mmf_a replaces
        // the flux, so it is left out; slip needs no supply frequency beside the speed).
        let uncommented: String = init
            .lines()
            .map(|l| match l.strip_prefix("# ") {
                Some(rest)
                    if KEYS.iter().any(|k| {
                        matches!(k.initial, Initial::Unset { .. })
                            && rest.starts_with(&format!("{} ", k.name()))
                    }) && !rest.starts_with("mmf_a")
                        && !rest.starts_with("supply_frequency_hz") =>
                {
                    rest.to_string()
                }
                _ => l.to_string(),
            })
            .collect::<Vec<_>>()
            .join("\n");
        let c = Config::from_toml_str(&uncommented).unwrap();
        assert_eq!(c.bearing.contact_stiffness_n_per_m1_5, Some(9.3e9));
        assert_eq!(c.operating.point.slip(), Some(0.0033));
        assert_eq!(c.analysis.spectrum_max_hz, Some(100.0));
        let again = Config::from_toml_str(&Config::default().to_toml_string()).unwrap();
        assert_eq!(again, Config::default());
    }

    #[test]
    fn init_documents_default_unit_and_range() {
        let init = init_text();
        assert!(init.contains("mass_kg = 5.0"), "{init}");
        assert!(init.contains("in kg; range (0, 10000]"), "{init}");
        assert!(init.contains("# mmf_a = 153.2"), "{init}");
        assert!(init.contains("exact | guo4 | linear | off"), "{init}");
        assert!(init.contains(&format!("default {DEFAULT_SLIP} ")), "{init}");
        assert!(
            init.contains(&format!("speed_rpm = {DEFAULT_SPEED_RPM:?}")),
            "{init}"
        );
        for k in KEYS {
            assert!(init.contains(&format!("{} = ", k.name())), "{}", k.path);
        }
    }

    #[test]
    fn supply_frequency_in_a_file_drops_the_default_speed() {
        let c = Config::from_toml_str("[operating]\nsupply_frequency_hz = 30.0\n").unwrap();
        assert_eq!(
            c.operating.point,
            OperatingSpec::Supply {
                supply_frequency_hz: 30.0,
                slip: None
            }
        );
    }

    #[test]
    fn set_overrides_a_key() {
        let c = ConfigBuilder::new()
            .with_set("bearing.radial_clearance_um=20")
            .unwrap()
            .build()
            .unwrap();
        assert_eq!(c.bearing.radial_clearance_um, 20.0);
        let c = ConfigBuilder::new()
            .with_set("motor.ump_model=guo4")
            .unwrap()
            .build()
            .unwrap();
        assert_eq!(c.motor.ump_model, UmpModelKind::Guo4);
    }

    #[test]
    fn config_set_checks_like_a_file() {
        let mut c = Config::default();
        c.set("solver.samples", 4096).unwrap();
        c.set("solver.max_steps", 1e8).unwrap();
        c.set("motor.ump_model", "linear").unwrap();
        assert_eq!(
            (c.solver.samples, c.solver.max_steps, c.motor.ump_model),
            (4096, 100_000_000, UmpModelKind::Linear)
        );
        let e = c.set("rotor.mass_kg", -1.0).unwrap_err().to_string();
        assert!(
            e.contains("rotor.mass_kg") && e.contains("(0, 10000]"),
            "{e}"
        );
        let e = c.set("rotor.mass_kgs", 1.0).unwrap_err().to_string();
        assert!(e.contains("did you mean `rotor.mass_kg`?"), "{e}");
        let e = c.set("bearng.balls", 9).unwrap_err().to_string();
        assert!(e.contains("did you mean `bearing`?"), "{e}");
        // Nothing close, no guess.
        let e = c.set("rotor.zzzz", 1.0).unwrap_err().to_string();
        assert!(!e.contains("did you mean"), "{e}");
        let e = c.set("bearing.balls", 9.5).unwrap_err().to_string();
        assert!(e.contains("whole number"), "{e}");
        c.set("motor.mmf_a", 150.0).unwrap();
        assert_eq!(c.motor.magnetisation, Magnetisation::Mmf(150.0));
        assert_eq!(c.get("motor.airgap_flux_density_t").unwrap(), None);
        // §1 as in a file: a supply frequency replaces the default speed, keeping the slip; a
        // file giving it alone means the same.
        c.set("operating.slip", 0.01).unwrap();
        c.set("operating.supply_frequency_hz", 20.0).unwrap();
        let supply = OperatingSpec::Supply {
            supply_frequency_hz: 20.0,
            slip: Some(0.01),
        };
        assert_eq!(c.operating.point, supply);
        let file = Config::from_toml_str("[operating]\nsupply_frequency_hz = 20.0\nslip = 0.01\n");
        assert_eq!(file.unwrap().operating.point, supply);
        // A speed replaces it back; with both given each replaces its own value, and a slip
        // beside them is an error.
        c.set("operating.speed_rpm", 900.0).unwrap();
        assert_eq!(
            c.operating.point,
            OperatingSpec::Speed {
                speed_rpm: 900.0,
                slip: Some(0.01)
            }
        );
        let both = OperatingSpec::SpeedAndSupply {
            speed_rpm: 1196.0,
            supply_frequency_hz: 20.0,
        };
        c.set_operating(both).unwrap();
        c.set("operating.supply_frequency_hz", 25.0).unwrap();
        assert_eq!(
            c.operating.point,
            OperatingSpec::SpeedAndSupply {
                speed_rpm: 1196.0,
                supply_frequency_hz: 25.0
            }
        );
        assert!(c.set("operating.slip", 0.01).is_err());
        // A file with both keys, and both keys set one by one, give both.
        let b = ConfigBuilder::new()
            .with_set("operating.supply_frequency_hz=20")
            .unwrap()
            .with_set("operating.speed_rpm=1196")
            .unwrap()
            .build()
            .unwrap();
        assert_eq!(b.operating.point, both);
        // `init`'s file gives no speed: a supply frequency alone is still the operating point.
        let init = ConfigBuilder::new()
            .with_toml_str(&init_text(), "init.toml")
            .unwrap()
            .with_set("operating.supply_frequency_hz=40")
            .unwrap()
            .build()
            .unwrap();
        assert_eq!(
            init.operating.point,
            OperatingSpec::Supply {
                supply_frequency_hz: 40.0,
                slip: None
            }
        );
    }

    #[test]
    fn operating_flags_replace_the_file_keys() {
        let c = ConfigBuilder::new()
            .with_toml_str("[operating]\nspeed_rpm = 600.0\nslip = 0.01\n", "f")
            .unwrap()
            .with_operating(&OperatingOverride {
                supply_frequency_hz: Some(40.0),
                ..Default::default()
            })
            .build()
            .unwrap();
        // The supply frequency replaces the speed; alone, it keeps the file's slip.
        assert_eq!(
            c.operating.point,
            OperatingSpec::Supply {
                supply_frequency_hz: 40.0,
                slip: Some(0.01)
            }
        );
        // Speed and supply together replace the slip.
        let both = ConfigBuilder::new()
            .with_toml_str("[operating]\nspeed_rpm = 600.0\nslip = 0.01\n", "f")
            .unwrap()
            .with_operating(&OperatingOverride {
                speed_rpm: Some(1196.0),
                supply_frequency_hz: Some(20.0),
                slip: None,
            })
            .build()
            .unwrap();
        assert!(matches!(
            both.operating.point,
            OperatingSpec::SpeedAndSupply { .. }
        ));
    }

    /// A whole operating point replaces a file's speed, supply and slip, but refuses one that
    /// was assigned on its own instead of dropping it.
    #[test]
    fn an_operating_point_refuses_to_drop_an_assigned_operating_key() {
        let whole = OperatingOverride {
            speed_rpm: Some(1000.0),
            supply_frequency_hz: None,
            slip: Some(0.01),
        };
        let err = ConfigBuilder::new()
            .with_set("operating.slip=0.05")
            .unwrap()
            .with_operating(&whole)
            .build()
            .unwrap_err();
        assert!(err.to_string().contains("operating.slip"), "{err}");
        let from_file = ConfigBuilder::new()
            .with_toml_str("[operating]\nslip = 0.05\n", "file.toml")
            .unwrap()
            .with_operating(&whole)
            .build()
            .unwrap();
        assert_eq!(
            from_file.operating.point,
            OperatingSpec::Speed {
                speed_rpm: 1000.0,
                slip: Some(0.01)
            }
        );
        // A speed alone keeps an assigned slip: nothing is dropped.
        let kept = ConfigBuilder::new()
            .with_set("operating.slip=0.05")
            .unwrap()
            .with_operating(&OperatingOverride {
                slip: None,
                ..whole
            })
            .build()
            .unwrap();
        assert_eq!(kept.operating.point.slip(), Some(0.05));
    }

    /// A prescribed temperature of the run or a sweep's point refuses to drop a temperature or
    /// mode assigned on its own; the same value, or one from a file, is no conflict.
    #[test]
    fn a_prescribed_temperature_refuses_to_drop_an_assigned_thermal_key() {
        for set in ["thermal.bearing_temperature_c=30", "thermal.mode=computed"] {
            let err = ConfigBuilder::new()
                .with_set(set)
                .unwrap()
                .with_temperature(40.0)
                .build()
                .unwrap_err();
            let key = set.split('=').next().unwrap();
            assert!(err.to_string().contains(key), "{set}: {err}");
        }
        let same = ConfigBuilder::new()
            .with_set("thermal.bearing_temperature_c=40")
            .unwrap()
            .with_temperature(40.0)
            .build()
            .unwrap();
        assert_eq!(same.thermal.bearing_temperature_c, 40.0);
        let file = ConfigBuilder::new()
            .with_toml_str("[thermal]\nmode = \"computed\"\n", "f.toml")
            .unwrap()
            .with_temperature(40.0)
            .build()
            .unwrap();
        assert_eq!(file.thermal.mode, ThermalMode::Prescribed);
    }

    #[test]
    fn slip_with_speed_and_supply_is_an_error() {
        let e = Config::from_toml_str(
            "[operating]\nspeed_rpm = 1196.0\nsupply_frequency_hz = 20.0\nslip = 0.0\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("remove slip"), "{e}");
    }

    #[test]
    fn mmf_replaces_flux_and_both_is_an_error() {
        let c = Config::from_toml_str("[motor]\nmmf_a = 153.2\n").unwrap();
        assert_eq!(c.motor.magnetisation, Magnetisation::Mmf(153.2));
        let e = Config::from_toml_str("[motor]\nmmf_a = 153.2\nairgap_flux_density_t = 0.5\n")
            .unwrap_err();
        assert!(e.to_string().contains("mmf_a"), "{e}");
    }

    #[test]
    fn unknown_key_is_named() {
        let e = Config::from_toml_str("[rotor]\nmass_kgs = 5.0\n").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("rotor.mass_kgs") && msg.contains("mass_kg"),
            "{msg}"
        );
        let e = Config::from_toml_str("[rotr]\nmass_kg = 5.0\n").unwrap_err();
        assert!(e.to_string().contains("rotr"), "{e}");
    }

    #[test]
    fn out_of_range_names_key_value_and_range() {
        let e = Config::from_toml_str("[rotor]\nmass_kg = -1.0\n").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("rotor.mass_kg") && msg.contains("-1") && msg.contains("(0, 10000]"),
            "{msg}"
        );
    }

    #[test]
    fn nan_is_rejected_by_name() {
        let e = Config::from_toml_str("[motor]\nair_gap_mm = nan\n").unwrap_err();
        assert!(
            matches!(e, ConfigError::NotFinite { ref key, .. } if key == "motor.air_gap_mm"),
            "{e}"
        );
    }

    #[test]
    fn wrong_type_quotes_the_key() {
        let e = Config::from_toml_str("[rotor]\nmass_kg = \"heavy\"\n").unwrap_err();
        assert!(
            matches!(e, ConfigError::WrongType { ref key, .. } if key == "rotor.mass_kg"),
            "{e}"
        );
        let e = Config::from_toml_str("[bearing]\nballs = 9.5\n").unwrap_err();
        assert!(
            e.to_string().contains("bearing.balls") && e.to_string().contains("whole number"),
            "{e}"
        );
    }

    #[test]
    fn ball_larger_than_pitch_is_inconsistent() {
        let e = Config::from_toml_str("[bearing]\nball_diameter_mm = 40.0\n").unwrap_err();
        assert!(matches!(e, ConfigError::Inconsistent { .. }), "{e}");
        assert!(e.to_string().contains("ball_diameter_mm"), "{e}");
    }
}
