//! The key table (docs/model.md §8, §9.1): every key with its default, allowed range, unit and
//! doc, and how it reads and writes [`Config`]. The range checks, `--set` parsing and the file
//! `motordyn init` prints all come from [`KEYS`].

use toml::Value;

use super::{
    Case, Config, FaultKind, Magnetisation, RotorModel, SolverMethod, ThermalMode, UmpModelKind,
    Window,
};
use crate::error::{number, ConfigError};

/// An allowed interval; each end open or closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Range {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Whether `lo` itself is allowed.
    pub lo_closed: bool,
    /// Whether `hi` itself is allowed.
    pub hi_closed: bool,
}

const fn range(lo: f64, hi: f64, lo_closed: bool, hi_closed: bool) -> Range {
    Range {
        lo,
        hi,
        lo_closed,
        hi_closed,
    }
}
pub(crate) const fn closed(lo: f64, hi: f64) -> Range {
    range(lo, hi, true, true)
}
pub(crate) const fn open(lo: f64, hi: f64) -> Range {
    range(lo, hi, false, false)
}
pub(crate) const fn open_closed(lo: f64, hi: f64) -> Range {
    range(lo, hi, false, true)
}
pub(crate) const fn closed_open(lo: f64, hi: f64) -> Range {
    range(lo, hi, true, false)
}

impl Range {
    /// Whether `v` lies inside (NaN never does).
    pub(crate) fn contains(&self, v: f64) -> bool {
        let above = if self.lo_closed {
            v >= self.lo
        } else {
            v > self.lo
        };
        let below = if self.hi_closed {
            v <= self.hi
        } else {
            v < self.hi
        };
        above && below
    }

    /// Finite and inside, or an error naming `key`, the value and the range.
    pub(crate) fn check(&self, key: &str, value: f64) -> Result<(), ConfigError> {
        if !value.is_finite() {
            return Err(ConfigError::NotFinite {
                key: key.into(),
                value,
            });
        }
        if !self.contains(value) {
            return Err(ConfigError::OutOfRange {
                key: key.into(),
                value,
                allowed: self.to_string(),
            });
        }
        Ok(())
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}{}, {}{}",
            if self.lo_closed { '[' } else { '(' },
            number(self.lo),
            number(self.hi),
            if self.hi_closed { ']' } else { ')' }
        )
    }
}

/// A key's default value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Initial {
    /// A number.
    Number(f64),
    /// A count.
    Whole(u64),
    /// A string.
    Text(&'static str),
    /// The index into the key's choices.
    Choice(usize),
    /// No default: the key is unset; `init` shows `example`, commented out.
    Unset {
        /// The value `init` shows in the commented-out line.
        example: f64,
    },
}

/// The three keys of §1, which together give one [`super::OperatingSpec`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum OperatingKey {
    /// `operating.speed_rpm`.
    Speed,
    /// `operating.supply_frequency_hz`.
    Supply,
    /// `operating.slip`.
    Slip,
}

/// How a key reads and writes its field of [`Config`].
#[derive(Debug, Clone, Copy)]
pub(crate) enum Field {
    /// A number that always has a value.
    Number {
        /// Reads the field.
        get: fn(&Config) -> f64,
        /// Writes the field.
        put: fn(&mut Config, f64),
    },
    /// A number that may be unset.
    Maybe {
        /// Reads the field; `None` when unset.
        get: fn(&Config) -> Option<f64>,
        /// Sets the field to the value.
        put: fn(&mut Config, f64),
    },
    /// A count held in an integer type of maximum `max`.
    Whole {
        /// Reads the count, widened to `u64`.
        get: fn(&Config) -> u64,
        /// Writes the count, which must be at most `max`.
        put: fn(&mut Config, u64),
        /// The largest value of the field's integer type.
        max: u64,
    },
    /// A string.
    Text {
        /// Reads the string.
        get: fn(&Config) -> &str,
        /// Writes the string.
        put: fn(&mut Config, String),
    },
    /// One of `names`; `put` takes the index of the name.
    Choice {
        /// The allowed names, in the order of the choice type's `ALL`.
        names: &'static [&'static str],
        /// The name of the current choice.
        get: fn(&Config) -> &'static str,
        /// Sets the choice of that index into `names`.
        put: fn(&mut Config, usize),
    },
    /// Speed, supply frequency or slip: written through the rules of §1.
    Operating(OperatingKey),
}

/// One key of the configuration file.
#[derive(Debug, Clone, Copy)]
pub(crate) struct KeySpec {
    /// `group.key`, as in the file and in `--set`.
    pub path: &'static str,
    /// The default value, or [`Initial::Unset`] for none.
    pub initial: Initial,
    /// The allowed interval of a numeric key; `None` for a string or a name.
    pub range: Option<Range>,
    /// Empty for a plain number or a name.
    pub unit: &'static str,
    /// What the key means: the start of its comment in the file `init` prints.
    pub doc: &'static str,
    /// How the key reads and writes its field of [`Config`].
    pub field: Field,
}

macro_rules! path {
    ($g:ident . $k:ident) => {
        concat!(stringify!($g), ".", stringify!($k))
    };
}

macro_rules! number {
    ($g:ident . $k:ident = $d:expr, $r:expr, $unit:literal, $doc:literal) => {
        KeySpec {
            path: path!($g.$k),
            initial: Initial::Number($d),
            range: Some($r),
            unit: $unit,
            doc: $doc,
            field: Field::Number {
                get: |c| c.$g.$k,
                put: |c, v| c.$g.$k = v,
            },
        }
    };
}

macro_rules! maybe {
    ($g:ident . $k:ident, example $e:expr, $r:expr, $unit:literal, $doc:literal) => {
        KeySpec {
            path: path!($g.$k),
            initial: Initial::Unset { example: $e },
            range: Some($r),
            unit: $unit,
            doc: $doc,
            field: Field::Maybe {
                get: |c| c.$g.$k,
                put: |c, v| c.$g.$k = Some(v),
            },
        }
    };
}

macro_rules! whole {
    ($g:ident . $k:ident : $t:ty = $d:expr, $r:expr, $doc:literal) => {
        KeySpec {
            path: path!($g.$k),
            initial: Initial::Whole($d),
            range: Some($r),
            unit: "",
            doc: $doc,
            field: Field::Whole {
                get: |c| c.$g.$k as u64,
                put: |c, v| c.$g.$k = v as $t,
                max: <$t>::MAX as u64,
            },
        }
    };
}

macro_rules! choice {
    ($g:ident . $k:ident = $t:ident :: $d:ident, $doc:literal) => {
        KeySpec {
            path: path!($g.$k),
            initial: Initial::Choice($t::$d as usize),
            range: None,
            unit: "",
            doc: $doc,
            field: Field::Choice {
                names: &$t::NAMES,
                get: |c| c.$g.$k.name(),
                put: |c, i| c.$g.$k = $t::ALL[i],
            },
        }
    };
}

macro_rules! operating {
    ($k:ident, $which:ident, $initial:expr, $r:expr, $unit:literal, $doc:literal) => {
        KeySpec {
            path: path!(operating.$k),
            initial: $initial,
            range: Some($r),
            unit: $unit,
            doc: $doc,
            field: Field::Operating(OperatingKey::$which),
        }
    };
}

/// Every key, in the order of the file. Names, defaults and ranges are a public contract (§9).
pub(crate) const KEYS: &[KeySpec] = &[
    number!(rotor.mass_kg = 5.0, open_closed(0.0, 1e4), "kg", "whole rotor (core, cage, shaft, fan); the rigid rotor's only: the flexible rotor's mass is its [fe] shaft's and disks'"),
    number!(rotor.damping_ns_per_m = 400.0, closed(0.0, 1e7), "N·s/m", "viscous damping per direction"),
    number!(rotor.unbalance_eccentricity_um = 400.0, closed(0.0, 1e4), "µm", "mass eccentricity e_u (the rig's: m e_u ω_r² reaches m g between 1200 and 1800 rpm; 10 is a factory balance)"),
    number!(rotor.unbalance_phase_deg = 0.0, closed(-360.0, 360.0), "degrees", "unbalance phase φ_u"),
    number!(rotor.gravity_m_s2 = 9.81, closed(0.0, 100.0), "m/s²", "gravitational acceleration (acts in -y)"),
    choice!(rotor.model = RotorModel::Jeffcott, "jeffcott (rigid, 2 DOF) or fe (a finite-element shaft: the [fe] group, or the flexible default motor of `motordyn init --rotor fe`; docs/model.md §10)"),
    KeySpec {
        path: "bearing.designation",
        initial: Initial::Text("6205"),
        range: None,
        unit: "",
        doc: "label only; the geometry below defines the bearing",
        field: Field::Text {
            get: |c| &c.bearing.designation,
            put: |c, v| c.bearing.designation = v,
        },
    },
    whole!(bearing.count: u32 = 2, closed(1.0, 8.0), "n_brg identical bearings; the rigid rotor's all see the same displacement, the flexible rotor's sit at fe.bearing_nodes"),
    whole!(bearing.balls: u32 = 9, closed(3.0, 64.0), "balls per bearing N"),
    number!(bearing.ball_diameter_mm = 7.938, open_closed(0.0, 200.0), "mm", "D_b0 at the reference temperature, below pitch_diameter_mm"),
    number!(bearing.pitch_diameter_mm = 38.5, open_closed(0.0, 2000.0), "mm", "d_m"),
    number!(bearing.radial_clearance_um = 10.0, closed(-50.0, 500.0), "µm", "ISO 5753 G_r (total play) at T_ref; negative = preload"),
    number!(bearing.contact_angle_deg = 0.0, closed(0.0, 40.0), "degrees", "α; enters kinematics and curvature only"),
    number!(bearing.inner_conformity = 0.52, open_closed(0.5, 0.6), "", "f_i = inner groove radius / D_b"),
    number!(bearing.outer_conformity = 0.52, open_closed(0.5, 0.6), "", "f_o = outer groove radius / D_b"),
    number!(bearing.youngs_modulus_gpa = 208.0, open_closed(1.0, 1000.0), "GPa", "ball and ring steel"),
    number!(bearing.poisson_ratio = 0.3, closed_open(0.0, 0.5), "", "Poisson's ratio of ball and ring steel"),
    number!(bearing.ball_density_kg_m3 = 7850.0, open_closed(0.0, 3e4), "kg/m³", "for the gyroscopic moment"),
    number!(bearing.ball_expansion_per_k = 12.5e-6, closed(0.0, 1e-4), "1/K", "α_b"),
    number!(bearing.static_rating_n = 7850.0, open_closed(0.0, 1e8), "N", "C0"),
    number!(bearing.bore_diameter_mm = 25.0, open_closed(0.0, 5000.0), "mm", "d (housing heat-transfer area), below housing_diameter_mm"),
    number!(bearing.friction_coefficient = 0.1, closed(0.0, 1.0), "", "μ for the spin moment"),
    number!(bearing.initial_cage_angle_deg = 0.0, closed(-360.0, 360.0), "degrees", "θ0 of ball 1 at t = 0"),
    number!(bearing.housing_diameter_mm = 100.0, open_closed(0.0, 5000.0), "mm", "D_h of the end shield"),
    number!(bearing.housing_width_mm = 30.0, open_closed(0.0, 1000.0), "mm", "B_h of the end shield"),
    maybe!(bearing.contact_stiffness_n_per_m1_5, example 9.3e9, open_closed(0.0, 1e13), "N/m^1.5", "overrides the Hertz constant K_n from geometry"),
    maybe!(bearing.linear_stiffness_n_per_m, example 5.26e7, open_closed(0.0, 1e12), "N/m", "overrides k_b of the ump-only and linear cases (all bearings)"),
    number!(lubricant.f0 = 1.0, open_closed(0.0, 10.0), "", "Palmgren viscous factor: grease 1 (0.7-2), oil bath 2, oil jet 4"),
    number!(lubricant.nu40_cst = 110.0, open_closed(0.3, 1e5), "cSt", "base-oil kinematic viscosity at 40 °C (Walther's law needs ν > 0.3)"),
    number!(lubricant.nu100_cst = 11.0, open_closed(0.3, 1e5), "cSt", "base-oil kinematic viscosity at 100 °C, below nu40_cst"),
    whole!(motor.pole_pairs: u32 = 1, closed(1.0, 12.0), "p"),
    number!(motor.rotor_radius_mm = 35.65, open_closed(0.0, 2000.0), "mm", "R_r0 at T_ref"),
    number!(motor.core_length_mm = 80.0, open_closed(0.0, 5000.0), "mm", "L"),
    number!(motor.air_gap_mm = 0.35, open_closed(0.0, 50.0), "mm", "mean air gap δ00 at T_ref"),
    // §4.2: the flux and the MMF are one choice, [`Magnetisation`].
    KeySpec {
        path: "motor.airgap_flux_density_t",
        initial: Initial::Number(0.55),
        range: Some(open_closed(0.0, 3.0)),
        unit: "T",
        doc: "B0, held constant (V/f), the default when mmf_a is not given; or set mmf_a instead (not both)",
        field: Field::Maybe {
            get: |c| match c.motor.magnetisation {
                Magnetisation::Flux(b0) => Some(b0),
                Magnetisation::Mmf(_) => None,
            },
            put: |c, v| c.motor.magnetisation = Magnetisation::Flux(v),
        },
    },
    KeySpec {
        path: "motor.mmf_a",
        initial: Initial::Unset { example: 153.2 },
        range: Some(open_closed(0.0, 1e6)),
        unit: "A",
        doc: "holds the MMF amplitude F_j constant instead of B0 (then leave out airgap_flux_density_t)",
        field: Field::Maybe {
            get: |c| match c.motor.magnetisation {
                Magnetisation::Mmf(f) => Some(f),
                Magnetisation::Flux(_) => None,
            },
            put: |c, v| c.motor.magnetisation = Magnetisation::Mmf(v),
        },
    },
    number!(motor.max_eccentricity_ratio = 0.9, open(0.0, 1.0), "", "rub limit on the gap's ε = |q + e_s + e_d|/δ0 (docs/model.md §4.4, §4.6)"),
    number!(motor.core_expansion_per_k = 12e-6, closed(0.0, 1e-4), "1/K", "α_r"),
    choice!(motor.ump_model = UmpModelKind::Exact, "magnetic pull model (docs/model.md §4.3)"),
    // §4.6: the sum of the two offsets is held below max_eccentricity_ratio · air_gap_mm.
    number!(motor.static_eccentricity_um = 0.0, closed(0.0, 5e4), "µm", "static air-gap eccentricity e_s: the journal axis's offset from the bore centre, fixed in space (docs/model.md §4.6)"),
    number!(motor.static_eccentricity_angle_deg = 0.0, closed(-360.0, 360.0), "degrees", "θ_s: the gap is narrowest toward it (0 = +x, 90 = top)"),
    number!(motor.dynamic_eccentricity_um = 0.0, closed(0.0, 5e4), "µm", "dynamic air-gap eccentricity e_d: the core's offset from the journal axis, turning with the shaft; e_s + e_d below max_eccentricity_ratio · air_gap_mm"),
    number!(motor.dynamic_eccentricity_angle_deg = 0.0, closed(-360.0, 360.0), "degrees", "θ_d on the shaft: the offset points along ω_r t + θ_d, the unbalance along ω_r t + φ_u"),
    choice!(thermal.mode = ThermalMode::Prescribed, "temperatures as given below, or computed from the losses"),
    number!(thermal.reference_temperature_c = 23.0, closed(-60.0, 200.0), "°C", "T_ref = ambient; geometry is given at T_ref"),
    number!(thermal.bearing_temperature_c = 23.0, closed(-60.0, 250.0), "°C", "prescribed mode: ball temperature"),
    number!(thermal.core_temperature_c = 23.0, closed(-60.0, 250.0), "°C", "prescribed mode: rotor core temperature"),
    number!(thermal.winding_loss_w = 10.0, closed(0.0, 1e6), "W", "computed mode: rotor winding (cage) loss P_w"),
    number!(thermal.core_loss_w = 8.0, closed(0.0, 1e6), "W", "computed mode: rotor iron loss P_fe"),
    number!(thermal.r_winding_k_per_w = 1.2, open_closed(0.0, 1e3), "K/W", "R_w, windings to air"),
    number!(thermal.r_core_k_per_w = 0.9, open_closed(0.0, 1e3), "K/W", "R_fe, core to air"),
    number!(thermal.r_winding_core_k_per_w = 0.3, open_closed(0.0, 1e3), "K/W", "R_ic, windings to core"),
    number!(thermal.winding_heat_capacity_j_per_k = 300.0, open_closed(0.0, 1e8), "J/K", "warm-up: C_w of the cage (≈ 0.33 kg of aluminium, c = 903 J/(kg·K)), docs/model.md §11.2"),
    number!(thermal.core_heat_capacity_j_per_k = 900.0, open_closed(0.0, 1e8), "J/K", "warm-up: C_fe of the core (≈ 2.0 kg of lamination steel, c = 447 J/(kg·K))"),
    number!(thermal.bearing_heat_capacity_j_per_k = 55.0, open_closed(0.0, 1e8), "J/K", "warm-up: one bearing (a 6205 is 0.11 kg of AISI 52100, c = 475 J/(kg·K))"),
    number!(thermal.housing_heat_capacity_j_per_k = 570.0, open_closed(0.0, 1e8), "J/K", "warm-up: one end shield (the D_h × B_h cast-iron annulus round the bearing, 1.24 kg, c = 460 J/(kg·K))"),
    number!(air.conductivity_w_mk = 0.0263, open_closed(0.0, 1.0), "W/(m·K)", "k_air"),
    number!(air.kinematic_viscosity_m2_s = 1.57e-5, open_closed(0.0, 1e-2), "m²/s", "ν_air"),
    operating!(speed_rpm, Speed, Initial::Number(super::DEFAULT_SPEED_RPM), open_closed(0.0, 1e5), "rpm", "rotor speed, the default when supply_frequency_hz is not given either; or supply_frequency_hz (+ slip), docs/model.md §1"),
    operating!(supply_frequency_hz, Supply, Initial::Unset { example: 20.0 }, open_closed(0.0, 5000.0), "Hz", "inverter supply frequency f_s"),
    operating!(slip, Slip, Initial::Unset { example: 0.0033 }, closed_open(0.0, 1.0), "", "default 0.0033 (no-load); an error if both of the above are given"),
    choice!(operating.case = Case::Coupled, "study case (docs/model.md §5)"),
    choice!(solver.method = SolverMethod::Dop853, "time integrator: dop853 (adaptive Dormand-Prince 8(5,3)) or newmark (fixed step, the study's)"),
    number!(solver.sample_rate_hz = 2049.0, open_closed(0.0, 1e7), "Hz", "output sample rate (the rig's laser sensor)"),
    whole!(solver.samples: u64 = 40000, closed(64.0, 1e7), "samples kept after the transient"),
    number!(solver.transient_s = 2.0, closed(0.0, 1e4), "s", "discarded transient"),
    whole!(solver.substeps: u32 = 200, closed(1.0, 1e4), "newmark: time steps per sample; Δt = 1/(sample_rate_hz · substeps)"),
    number!(solver.newton_tolerance_m = 1e-12, open_closed(0.0, 1e-3), "m", "newmark: Newton convergence on the displacement increment"),
    whole!(solver.max_newton_iterations: u32 = 50, closed(1.0, 1000.0), "newmark: per step, before the step is an error"),
    number!(solver.rtol = 1e-8, closed(1e-13, 1e-2), "", "dop853: relative tolerance per step on every state component"),
    // Above 0.01 µm the kinks of the ball contacts slip through the error control: at 0.1 µm the
    // bearing force maximum of the default record is a third too high.
    number!(solver.atol_um = 1e-6, closed(1e-12, 0.01), "µm", "dop853: absolute displacement tolerance; velocity tolerance = atol_um · max(√(k_b/m), 2π f_fastest)"),
    whole!(solver.max_steps: u64 = 50_000_000, closed(1.0, 1e12), "accepted plus rejected steps before a run is refused (newmark: checked up front)"),
    choice!(analysis.window = Window::Rectangular, "amplitude-spectrum window (hann: coherent-gain corrected)"),
    maybe!(analysis.spectrum_max_hz, example 100.0, open_closed(0.0, 1e7), "Hz", "spectrum.csv and plot upper frequency; default 5 f_s"),
    maybe!(analysis.envelope_band_lo_hz, example 500.0, closed(0.0, 1e7), "Hz", "envelope band's lower edge (with envelope_band_hi_hz); default: chosen by spectral kurtosis"),
    maybe!(analysis.envelope_band_hi_hz, example 1000.0, open_closed(0.0, 1e7), "Hz", "envelope band's upper edge, at most the Nyquist frequency"),
    choice!(fault.kind = FaultKind::None, "localized bearing defect (docs/model.md §3.6)"),
    number!(fault.width_mm = 1.0, closed(0.01, 50.0), "mm", "along the rolling direction; below the ball diameter and the balls' spacing (narrower, a ball drops by nanometres)"),
    number!(fault.depth_um = 50.0, closed(0.0, 5000.0), "µm", "the ball drops at most as far as its curvature allows in the width"),
    number!(fault.position_deg = 0.0, closed(-360.0, 360.0), "degrees", "outer race: angle in space (0 = +x, 90 = top; gravity loads the balls at -90, and a defect outside the load zone is hardly struck); inner race: on the shaft at t = 0; ball: spin angle of ball 1's defect at t = 0 (0 faces the outer race)"),
    whole!(fault.bearing_index: u32 = 0, closed(0.0, 7.0), "the bearing with the defect, from 0, below bearing.count"),
];

/// The head of the file `motordyn init` prints.
const HEADER: &str = "\
# motordyn configuration: the embedded default motor (docs/model.md §8).
# A 2-pole, frame-90 class induction motor rotor on two 6205 deep-groove ball bearings,
# driven by a V/f inverter. Every key is optional: a missing key takes the value shown here.
# Units are in the key names; SI is used inside. Temperatures are in °C.
# `motordyn init > my-motor.toml` writes this file; `--set group.key=value` overrides one key.
";

/// The commented default file: every key with its default, unit, range and doc; the keys
/// without a default are commented out. It loads back to the default [`Config`].
pub fn init_text() -> String {
    let mut out = String::from(HEADER);
    let mut group = "";
    for k in KEYS {
        if k.group() != group {
            group = k.group();
            out.push_str(&format!("\n[{group}]\n"));
        }
        let assignment = format!("{} = {}", k.name(), k.initial_text());
        // The default speed and flux density are not given ones (§1, §4.2): a file `init` wrote
        // still takes a supply frequency alone as the operating point, and an MMF alone.
        let implied = matches!(
            k.path,
            "operating.speed_rpm" | "motor.airgap_flux_density_t"
        );
        let line = match k.initial {
            Initial::Unset { .. } => format!("# {assignment}"),
            _ if implied => format!("# {assignment}"),
            _ => assignment,
        };
        out.push_str(&format!("{line:<34} # {}\n", k.comment()));
    }
    out.push_str(TRANSIENT_SECTION);
    out
}

/// `[transient]`, commented out: every key is optional (docs/model.md §11).
const TRANSIENT_SECTION: &str = "
# [transient]                      # motordyn runup and warmup (docs/model.md §11); every key optional
# from_hz = 10.0                   # Hz: the run-up ramp's first supply frequency
# to_hz = 45.0                     # Hz: its last, above from_hz
# duration_s = 60.0                # s: the ramp's (a warm-up's default: 3600)
# times_s = [0.0, 30.0, 60.0]      # s: a piecewise-linear profile instead of the ramp, from 0
# supply_hz = [10.0, 45.0, 45.0]   # Hz: the supply frequency at each time, in (0, 5000]
# thermal_step_s = 10.0            # s: the warm-up's thermal step, at least 0.1
# revolutions_per_block = 8        # order tracking: whole revolutions a block, 1-4096
";

/// A float as TOML writes it back exactly: shortest digits, always with a point or exponent.
pub(crate) fn float_text(v: f64) -> String {
    let s = number(v);
    if s.contains(['.', 'e']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// An error naming an unknown `group` with the known groups.
pub(crate) fn check_group(group: &str, origin: &str) -> Result<(), ConfigError> {
    if KEYS.iter().any(|k| k.group() == group) {
        return Ok(());
    }
    let mut groups: Vec<&str> = KEYS.iter().map(KeySpec::group).collect();
    groups.push("fe");
    groups.push("transient");
    groups.sort_unstable();
    groups.dedup();
    Err(ConfigError::UnknownKey {
        key: group.into(),
        origin: origin.into(),
        known: groups.join(", "),
        suggestion: closest(group, groups.iter().copied()),
    })
}

/// The candidate most like `given` (Jaro-Winkler similarity at least 0.8), if any.
fn closest<'a>(given: &str, candidates: impl Iterator<Item = &'a str>) -> Option<String> {
    candidates
        .map(|c| (strsim::jaro_winkler(given, c), c))
        .filter(|(score, _)| *score >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c.to_string())
}

/// The key `path`, or an error naming it with the known keys of its group (or the groups).
pub fn key(path: &str, origin: &str) -> Result<&'static KeySpec, ConfigError> {
    if let Some(k) = KEYS.iter().find(|k| k.path == path) {
        return Ok(k);
    }
    let (group, name) = path.split_once('.').unwrap_or((path, ""));
    check_group(group, origin)?;
    let in_group = || KEYS.iter().filter(move |k| k.group() == group);
    // The keys with a default in alphabetical order, then those unset by default.
    let mut names: Vec<&str> = in_group()
        .filter(|k| !matches!(k.initial, Initial::Unset { .. }))
        .map(KeySpec::name)
        .collect();
    names.sort_unstable();
    names.extend(
        in_group()
            .filter(|k| matches!(k.initial, Initial::Unset { .. }))
            .map(KeySpec::name),
    );
    Err(ConfigError::UnknownKey {
        key: format!("{group}.{name}"),
        origin: origin.into(),
        // A name like one of its own group's, else a whole path like another group's key.
        suggestion: closest(name, in_group().map(KeySpec::name))
            .map(|n| format!("{group}.{n}"))
            .or_else(|| {
                closest(
                    path,
                    KEYS.iter()
                        .map(|k| k.path)
                        .filter(|p| !p.starts_with(group)),
                )
            }),
        known: names.join(", "),
    })
}

impl KeySpec {
    /// The group: the part of `path` before the dot.
    pub(crate) fn group(&self) -> &'static str {
        self.path.split_once('.').map_or(self.path, |(g, _)| g)
    }

    /// The name within the group: the part of `path` after the dot.
    pub(crate) fn name(&self) -> &'static str {
        self.path.split_once('.').map_or(self.path, |(_, k)| k)
    }

    /// Whether the value is a string (a bare word in `--set` is then that string).
    pub(crate) fn is_text(&self) -> bool {
        matches!(self.field, Field::Text { .. } | Field::Choice { .. })
    }

    fn initial_text(&self) -> String {
        match (self.initial, self.field) {
            (Initial::Number(v) | Initial::Unset { example: v }, _) => float_text(v),
            (Initial::Whole(n), _) => n.to_string(),
            (Initial::Text(s), _) => Value::String(s.into()).to_string(),
            (Initial::Choice(i), Field::Choice { names, .. }) => {
                Value::String(names.get(i).copied().unwrap_or_default().into()).to_string()
            }
            (Initial::Choice(_), _) => String::new(),
        }
    }

    fn comment(&self) -> String {
        let mut c = self.doc.to_string();
        if let Field::Choice { names, .. } = self.field {
            c.push_str(": ");
            c.push_str(&names.join(" | "));
        }
        if !self.unit.is_empty() {
            c.push_str("; in ");
            c.push_str(self.unit);
        }
        if let Some(r) = self.range {
            c.push_str(&format!("; range {r}"));
        }
        c
    }

    fn wrong_type(&self, value: &Value, expected: &str) -> ConfigError {
        ConfigError::WrongType {
            key: self.path.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// The value in the key's TOML type, or a type error: an integer is accepted for a number,
    /// and a whole number written as a float (`max_steps = 1e8`, as `init` writes large counts)
    /// for a count. Ranges are checked when the value is applied to a [`Config`].
    pub(crate) fn coerce(&self, value: Value) -> Result<Value, ConfigError> {
        match self.field {
            Field::Number { .. } | Field::Maybe { .. } | Field::Operating(_) => match value {
                Value::Float(_) | Value::Integer(_) => Ok(value),
                _ => Err(self.wrong_type(&value, "a number")),
            },
            Field::Whole { max, .. } => {
                let value = match value {
                    Value::Float(f) if f.fract() == 0.0 && f.abs() < 9.0e15 => {
                        Value::Integer(f as i64)
                    }
                    // A number out of the count's range says so, with the range, whether or not
                    // it is whole; NaN and infinities say that they are no number.
                    Value::Float(f) => {
                        if let Some(r) = self.range {
                            r.check(self.path, f)?;
                        }
                        Value::Float(f)
                    }
                    v => v,
                };
                match value {
                    Value::Integer(i) if i < 0 || i as u64 > max => {
                        if let Some(r) = self.range {
                            r.check(self.path, i as f64)?;
                        }
                        Err(self.wrong_type(&value, "a whole number in [0, 4294967295]"))
                    }
                    Value::Integer(_) => Ok(value),
                    _ => Err(self.wrong_type(&value, "a whole number")),
                }
            }
            Field::Text { .. } | Field::Choice { .. } => match value {
                Value::String(_) => Ok(value),
                _ => Err(self.wrong_type(&value, "a quoted string")),
            },
        }
    }

    /// Check `value` as a file's value for this key (type, range, name) and write it.
    pub(super) fn apply(&self, c: &mut Config, value: Value) -> Result<(), ConfigError> {
        let value = self.coerce(value)?;
        let number = match value {
            Value::Float(f) => Some(f),
            Value::Integer(i) => Some(i as f64),
            _ => None,
        };
        if let (Some(r), Some(v)) = (self.range, number) {
            r.check(self.path, v)?;
        }
        match (self.field, number, value) {
            (Field::Number { put, .. } | Field::Maybe { put, .. }, Some(v), _) => put(c, v),
            (Field::Whole { put, .. }, _, Value::Integer(i)) => put(c, i as u64),
            (Field::Operating(which), Some(v), _) => c.set_operating_key(which, v)?,
            (Field::Text { put, .. }, _, Value::String(s)) => put(c, s),
            (Field::Choice { names, put, .. }, _, Value::String(s)) => {
                match names.iter().position(|n| *n == s) {
                    Some(i) => put(c, i),
                    None => {
                        return Err(ConfigError::Invalid {
                            key: self.path.into(),
                            value: Value::String(s.clone()).to_string(),
                            message: format!("unknown variant `{s}`, expected {}", one_of(names)),
                        })
                    }
                }
            }
            (_, _, value) => return Err(self.wrong_type(&value, "a value of the documented type")),
        }
        Ok(())
    }

    /// Write the default (unset keys stay as they are).
    pub(super) fn put_initial(&self, c: &mut Config) {
        match (self.initial, self.field) {
            (Initial::Number(v), Field::Number { put, .. } | Field::Maybe { put, .. }) => put(c, v),
            (Initial::Number(v), Field::Operating(which)) => {
                // Only the speed has a default, and a speed alone is always valid.
                let _ = c.set_operating_key(which, v);
            }
            (Initial::Whole(n), Field::Whole { put, .. }) => put(c, n),
            (Initial::Text(s), Field::Text { put, .. }) => put(c, s.into()),
            (Initial::Choice(i), Field::Choice { put, .. }) => put(c, i),
            _ => {}
        }
    }

    /// The value of the key in `c`, as a TOML value; `None` for an unset key.
    pub(crate) fn get(&self, c: &Config) -> Option<Value> {
        match self.field {
            Field::Number { get, .. } => Some(Value::Float(get(c))),
            Field::Maybe { get, .. } => get(c).map(Value::Float),
            Field::Whole { get, .. } => {
                Some(Value::Integer(i64::try_from(get(c)).unwrap_or(i64::MAX)))
            }
            Field::Text { get, .. } => Some(Value::String(get(c).into())),
            Field::Choice { get, .. } => Some(Value::String(get(c).into())),
            Field::Operating(which) => c.operating.point.key(which).map(Value::Float),
        }
    }

    /// The numeric value for the range check (counts as numbers); `None` for text or unset.
    pub(super) fn number(&self, c: &Config) -> Option<f64> {
        match self.field {
            Field::Whole { get, .. } => Some(get(c) as f64),
            _ => match self.get(c)? {
                Value::Float(f) => Some(f),
                _ => None,
            },
        }
    }
}

/// serde's wording for the allowed names: "`a` or `b`", "one of `a`, `b`, `c`".
fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.len() {
        2 => format!("{} or {}", quoted[0], quoted[1]),
        1 => quoted[0].clone(),
        _ => format!("one of {}", quoted.join(", ")),
    }
}
