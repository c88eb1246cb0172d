//! Transients (docs/model.md §11): a run-up or coast-down on the inverter's frequency ramp, and a
//! cold-start warm-up whose thermal network is integrated beside the dynamics, the clearance and
//! the air gap following its temperatures. The record streams to a caller's sink as it is made,
//! with order tracking and the STFT running on it, so that memory stays bounded for an hour of
//! record.
//!
//! The multirate scheme (§11.2): the thermal network advances on steps of `thermal_step_s`, with
//! the bearing load of the previous step's dynamics; over each step the dynamics run on the
//! geometry of the network's state at the step's middle.

use serde::Serialize;
use std::time::Instant;

use crate::analysis::orders::{OrderSettings, OrderTracker, OrderTracking};
use crate::analysis::stft::{Spectrogram, StftBuilder, StftSettings};
use crate::config::{check_derived, Config, FaultKind, OperatingSpec, RotorModel, SolverMethod};
use crate::error::{ConfigError, Error};
use crate::model::magnetic::MagneticPull;
use crate::model::operating::OperatingPoint;
use crate::model::profile::{SpeedSchedule, SupplyProfile};
use crate::model::rotor::{RotorSystem, Support};
use crate::model::thermal::{expansion, Expansion, TemperatureRises, ThermalNetwork};
use crate::model::transient::{GeometryRamp, TransientRotor};
use crate::run::{Integrator, Model};
use crate::solve::{integrate_sampled, SampleTimes, SolverStats};

/// What a transient does with the temperatures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "mode")]
pub enum ThermalCoupling {
    /// The thermal state of the configuration, held (a run-up is over long before the motor
    /// warms).
    Held,
    /// The thermal network from a cold start (every node at T_ref), on steps of `step_s`.
    Network {
        /// The thermal step, s.
        step_s: f64,
    },
}

/// Which transient, for the names of the outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TransientKind {
    /// The speed follows the supply ramp up.
    Runup,
    /// The speed follows the supply ramp down.
    CoastDown,
    /// The supply profile's own course (a table).
    Profile,
    /// A constant speed while the motor warms.
    Warmup,
}

/// A transient to simulate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientSpec {
    /// Which one.
    pub kind: TransientKind,
    /// f_s(t) over the record, which spans [0, its last time].
    pub profile: SupplyProfile,
    /// Held temperatures or the network.
    pub thermal: ThermalCoupling,
    /// Whether the rotor's dynamics are integrated; without them the network runs at the
    /// static bearing load P0 (§2.3) and there is no record.
    pub dynamics: bool,
    /// Whole revolutions per order-tracking block; `None`: 8 for a changing speed, and for a
    /// constant one enough to resolve the pull's 2 f_s from 2× (§11.3).
    pub revolutions_per_block: Option<usize>,
}

/// The default thermal step of a warm-up, s (the duration, when shorter).
pub const DEFAULT_THERMAL_STEP_S: f64 = 10.0;

/// The shortest thermal step, s, and so the shortest warm-up: a day of warm-up is then at most
/// 864,000 rows.
pub const MIN_THERMAL_STEP_S: f64 = 0.1;

/// The highest speed, rpm (that of `operating.speed_rpm`).
const MAX_SPEED_RPM: f64 = 100_000.0;

impl TransientSpec {
    /// A VFD ramp from `from_hz` to `to_hz` over `duration_s`, or back down with `coast_down`,
    /// at held temperatures.
    pub fn runup(
        from_hz: f64,
        to_hz: f64,
        duration_s: f64,
        coast_down: bool,
    ) -> Result<Self, ConfigError> {
        if from_hz.partial_cmp(&to_hz) != Some(std::cmp::Ordering::Less) {
            return Err(ConfigError::Inconsistent {
                keys: "--from-hz, --to-hz (transient.from_hz, transient.to_hz)".into(),
                message: format!(
                    "from {} Hz to {} Hz: a ramp runs from a lower to a higher supply \
                     frequency (--coast-down runs it back down); a constant speed is `motordyn \
                     run` or `motordyn warmup`",
                    crate::error::number(from_hz),
                    crate::error::number(to_hz)
                ),
            });
        }
        let (a, b, kind) = if coast_down {
            (to_hz, from_hz, TransientKind::CoastDown)
        } else {
            (from_hz, to_hz, TransientKind::Runup)
        };
        Ok(TransientSpec {
            kind,
            profile: SupplyProfile::ramp(a, b, duration_s, "runup")?,
            thermal: ThermalCoupling::Held,
            dynamics: true,
            revolutions_per_block: None,
        })
    }

    /// A cold-start warm-up of `duration_s` at the supply frequency `supply_hz`, with the
    /// thermal network on steps of `thermal_step_s`.
    pub fn warmup(
        supply_hz: f64,
        duration_s: f64,
        thermal_step_s: f64,
    ) -> Result<Self, ConfigError> {
        let longest = duration_s.max(MIN_THERMAL_STEP_S);
        if !(MIN_THERMAL_STEP_S..=longest).contains(&thermal_step_s) {
            return Err(ConfigError::OutOfRange {
                key: "--thermal-step-s (transient.thermal_step_s)".into(),
                value: thermal_step_s,
                allowed: format!(
                    "[{MIN_THERMAL_STEP_S}, {}] s (at most the duration)",
                    crate::error::number(longest)
                ),
            });
        }
        Ok(TransientSpec {
            kind: TransientKind::Warmup,
            profile: SupplyProfile::constant(supply_hz, duration_s, "warmup (--duration-s)")?,
            thermal: ThermalCoupling::Network {
                step_s: thermal_step_s,
            },
            dynamics: true,
            revolutions_per_block: None,
        })
    }
}

/// The longest transient, s (a day).
pub const MAX_DURATION_S: f64 = 86_400.0;

fn check_duration(key: &str, d: f64) -> Result<f64, ConfigError> {
    if d > 0.0 && d <= MAX_DURATION_S {
        Ok(d)
    } else {
        Err(ConfigError::OutOfRange {
            key: key.into(),
            value: d,
            allowed: "(0, 86400] s".into(),
        })
    }
}

fn check_blocks(spec: &mut TransientSpec, given: Option<usize>) -> Result<(), ConfigError> {
    if let Some(r) = given {
        if !(1..=4096).contains(&r) {
            return Err(ConfigError::OutOfRange {
                key: "transient.revolutions_per_block".into(),
                value: r as f64,
                allowed: "[1, 4096]".into(),
            });
        }
        spec.revolutions_per_block = Some(r);
    }
    Ok(())
}

impl TransientSpec {
    /// The run-up of `config`'s `[transient]` group with the command line's values over it: a
    /// ramp `from_hz` → `to_hz` (default 10 → 45 Hz) over `duration_s` (default 60 s), or the
    /// group's table when no ramp value is given anywhere; `coast_down` runs it backwards.
    pub fn runup_from(
        config: &Config,
        from_hz: Option<f64>,
        to_hz: Option<f64>,
        duration_s: Option<f64>,
        coast_down: bool,
    ) -> Result<Self, ConfigError> {
        let t = config.transient.clone().unwrap_or_default();
        let ramp_given = from_hz.is_some() || to_hz.is_some() || duration_s.is_some();
        let mut spec = match (&t.times_s, &t.supply_hz) {
            (None, None) => None,
            (Some(times), Some(freqs)) if !ramp_given => {
                if t.from_hz.is_some() || t.to_hz.is_some() || t.duration_s.is_some() {
                    return Err(ConfigError::Inconsistent {
                        keys: "transient.times_s, transient.supply_hz, transient.from_hz, \
                               transient.to_hz, transient.duration_s"
                            .into(),
                        message: "give a table (times_s, supply_hz) or a ramp (from_hz, to_hz, \
                                  duration_s), not both"
                            .into(),
                    });
                }
                let (times, freqs) = if coast_down {
                    let end = *times.last().unwrap_or(&0.0);
                    (
                        times.iter().rev().map(|x| end - x).collect(),
                        freqs.iter().rev().copied().collect(),
                    )
                } else {
                    (times.clone(), freqs.clone())
                };
                let profile =
                    SupplyProfile::table(times, freqs, "transient.times_s, transient.supply_hz")?;
                check_duration("transient.times_s (its last time)", profile.duration_s())?;
                Some(TransientSpec {
                    kind: TransientKind::Profile,
                    profile,
                    thermal: ThermalCoupling::Held,
                    dynamics: true,
                    revolutions_per_block: None,
                })
            }
            (Some(_), Some(_)) => {
                let given: Vec<&str> = [
                    ("--from-hz", from_hz.is_some()),
                    ("--to-hz", to_hz.is_some()),
                    ("--duration-s", duration_s.is_some()),
                ]
                .into_iter()
                .filter_map(|(f, g)| g.then_some(f))
                .collect();
                return Err(ConfigError::Inconsistent {
                    keys: format!("{}, transient.times_s", given.join(", ")),
                    message: "the configuration's [transient] table is the profile; a ramp's \
                              flags would replace it: give the table or the ramp, not both"
                        .into(),
                });
            }
            _ => {
                return Err(ConfigError::Inconsistent {
                    keys: "transient.times_s, transient.supply_hz".into(),
                    message: "a table needs both times_s and supply_hz".into(),
                })
            }
        };
        if spec.is_none() {
            let duration = check_duration(
                "--duration-s (transient.duration_s)",
                duration_s.or(t.duration_s).unwrap_or(60.0),
            )?;
            spec = Some(Self::runup(
                from_hz.or(t.from_hz).unwrap_or(10.0),
                to_hz.or(t.to_hz).unwrap_or(45.0),
                duration,
                coast_down,
            )?);
        }
        let mut spec = spec.expect("set above");
        check_blocks(&mut spec, t.revolutions_per_block)?;
        // The warm-up's key, checked here too: a file is refused for it whichever command reads
        // it.
        if let Some(step) = t
            .thermal_step_s
            .filter(|s| s.is_nan() || *s < MIN_THERMAL_STEP_S)
        {
            return Err(ConfigError::OutOfRange {
                key: "transient.thermal_step_s".into(),
                value: step,
                allowed: format!("[{MIN_THERMAL_STEP_S}, ∞) s"),
            });
        }
        Ok(spec)
    }

    /// The cold-start warm-up of `config` at its operating point over `duration_s` (default
    /// 3600 s) on thermal steps of `thermal_step_s` (default 10 s), the command line's values over
    /// the `[transient]` group's; without `dynamics`, the network alone at the static load.
    pub fn warmup_from(
        config: &Config,
        duration_s: Option<f64>,
        thermal_step_s: Option<f64>,
        dynamics: bool,
    ) -> Result<Self, ConfigError> {
        let t = config.transient.clone().unwrap_or_default();
        if t.from_hz.is_some() || t.to_hz.is_some() || t.times_s.is_some() || t.supply_hz.is_some()
        {
            return Err(ConfigError::Inconsistent {
                keys: "transient.from_hz, transient.to_hz, transient.times_s, transient.supply_hz"
                    .into(),
                message: "a warm-up runs at the configuration's operating point (--speed-rpm, \
                          --supply-hz); these keys give a run-up's profile"
                    .into(),
            });
        }
        let op = OperatingPoint::from_config(&config.operating.point, config.motor.pole_pairs)?;
        let duration = check_duration(
            "--duration-s (transient.duration_s)",
            duration_s.or(t.duration_s).unwrap_or(3600.0),
        )?;
        if duration < MIN_THERMAL_STEP_S {
            return Err(ConfigError::OutOfRange {
                key: "--duration-s (transient.duration_s) of a warm-up".into(),
                value: duration,
                allowed: format!("[{MIN_THERMAL_STEP_S}, 86400] s (one thermal step or more)"),
            });
        }
        let mut spec = Self::warmup(
            op.supply_hz,
            duration,
            thermal_step_s
                .or(t.thermal_step_s)
                .unwrap_or(DEFAULT_THERMAL_STEP_S.min(duration)),
        )?;
        spec.dynamics = dynamics;
        check_blocks(&mut spec, t.revolutions_per_block)?;
        Ok(spec)
    }
}

/// One sample of a transient's record, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TransientSample {
    /// Time from the start of the profile, s.
    pub t_s: f64,
    /// Rotor speed, rpm.
    pub speed_rpm: f64,
    /// Supply frequency, Hz.
    pub supply_hz: f64,
    /// The integrated shaft angle θ_r, rad.
    pub shaft_angle_rad: f64,
    /// Displacement (x, y), m.
    pub q: [f64; 2],
    /// F_b, N.
    pub bearing: [f64; 2],
    /// F_u, N.
    pub ump: [f64; 2],
}

impl TransientSample {
    /// The row of `response.csv`, in the order of its columns
    /// (`TRANSIENT_RESPONSE_COLUMNS` of the output module): displacements in µm, forces in N.
    pub fn response_row(&self) -> [f64; 10] {
        [
            self.t_s,
            self.speed_rpm,
            self.supply_hz,
            self.shaft_angle_rad,
            self.q[0] * 1e6,
            self.q[1] * 1e6,
            self.bearing[0],
            self.bearing[1],
            self.ump[0],
            self.ump[1],
        ]
    }
}

/// One step of the warm-up's network (`thermal.csv`), at its end.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThermalRow {
    /// s.
    pub t_s: f64,
    /// rpm.
    pub speed_rpm: f64,
    /// Ball (bearing) temperature, °C.
    pub bearing_temperature_c: f64,
    /// Core temperature, °C.
    pub core_temperature_c: f64,
    /// Winding temperature, °C.
    pub winding_temperature_c: f64,
    /// γ0, µm.
    pub clearance_per_side_um: f64,
    /// δ0, mm.
    pub air_gap_mm: f64,
    /// H of one bearing, W.
    pub friction_heat_w: f64,
    /// The radial load per bearing the step's heat used, N.
    pub bearing_load_n: f64,
    /// The tracked orders' amplitudes in the last block completed by the step's end, x then y,
    /// µm (empty without dynamics, or before the first block).
    pub lines_um: Vec<[f64; 2]>,
}

impl ThermalRow {
    /// The row of `thermal.csv` for `orders` tracked orders (docs/model.md §11.4): NaN for a
    /// line before the first tracking block.
    pub fn csv_row(&self, orders: usize) -> Vec<f64> {
        let mut row = vec![
            self.t_s,
            self.bearing_temperature_c,
            self.core_temperature_c,
            self.clearance_per_side_um,
            self.air_gap_mm,
            self.friction_heat_w,
        ];
        for i in 0..orders {
            row.extend(self.lines_um.get(i).copied().unwrap_or([f64::NAN; 2]));
        }
        row.extend([
            self.speed_rpm,
            self.winding_temperature_c,
            self.bearing_load_n,
        ]);
        row
    }
}

/// The last state of a transient.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FinalState {
    /// s.
    pub t_s: f64,
    /// rpm.
    pub speed_rpm: f64,
    /// µm, at the last sample (`None` without the dynamics).
    pub x_um: Option<f64>,
    /// µm.
    pub y_um: Option<f64>,
    /// °C.
    pub bearing_temperature_c: f64,
    /// °C.
    pub core_temperature_c: f64,
    /// °C; the configuration's core temperature when the temperatures are held.
    pub winding_temperature_c: f64,
    /// µm.
    pub clearance_per_side_um: f64,
    /// mm.
    pub air_gap_mm: f64,
}

/// The 1× peaks of x and y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisPeaks {
    /// Of x.
    pub x: Peak,
    /// Of y.
    pub y: Peak,
}

/// The largest 1× amplitude of the tracked record and where it is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// µm.
    pub amplitude_um: f64,
    /// rpm.
    pub speed_rpm: f64,
    /// s.
    pub t_s: f64,
}

/// The scalars of a transient (`--json`, `transient.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientSummary {
    /// Which transient.
    pub kind: TransientKind,
    /// The study case.
    pub case: String,
    /// s.
    pub duration_s: f64,
    /// Hz.
    pub sample_rate_hz: f64,
    /// Samples of the record (0 without dynamics).
    pub samples: u64,
    /// rpm at t = 0.
    pub start_speed_rpm: f64,
    /// rpm at the end.
    pub end_speed_rpm: f64,
    /// The slip held through the transient.
    pub slip: f64,
    /// Held or the network with its step.
    pub thermal: ThermalCoupling,
    /// The shaft's unbalance eccentricity, µm.
    pub unbalance_eccentricity_um: f64,
    /// The end.
    pub final_state: FinalState,
    /// The largest 1× amplitude in x and in y (`None` without dynamics or blocks).
    pub peak_1x: Option<AxisPeaks>,
    /// Whole revolutions per tracking block.
    pub revolutions_per_block: usize,
    /// Tracking blocks.
    pub order_blocks: usize,
    /// The integrator's statistics over the whole record.
    pub solver: SolverStats,
    /// Wall time, s.
    pub elapsed_s: f64,
}

/// A finished transient: its summary, the tracked orders, the thermal steps and the
/// spectrogram. The record itself went to the sink.
#[derive(Debug, Clone, Serialize)]
pub struct TransientResult {
    /// The scalars.
    pub summary: TransientSummary,
    /// 1×, 2× and f_vc against time and speed, and the order spectrum.
    pub orders: OrderTracking,
    /// One row per thermal step (empty when the temperatures are held).
    pub thermal: Vec<ThermalRow>,
    /// The STFT of x and y.
    pub spectrogram: Spectrogram,
}

/// A cold start: both temperatures prescribed at T_ref.
fn cold(config: &Config) -> Result<Config, ConfigError> {
    let mut c = config.clone();
    c.set_temperature(c.thermal.reference_temperature_c)?;
    Ok(c)
}

/// The rotor system of `model` at the network's rises: the clearance γ0 and the air gap δ0 of
/// §2.4, and the pull at that gap; with the expanded geometry.
fn rotor_at(model: &Model, rises: &TemperatureRises) -> Result<(RotorSystem, Expansion), Error> {
    let c = &model.config;
    let e = expansion(
        model.geometry.ball_diameter,
        c.bearing.radial_clearance_um * 1e-6,
        c.bearing.ball_expansion_per_k,
        rises.bearing_k,
        c.motor.rotor_radius_mm * 1e-3,
        c.motor.air_gap_mm * 1e-3,
        c.motor.core_expansion_per_k,
        rises.core_k,
    );
    let reference = c.thermal.reference_temperature_c;
    if e.air_gap <= 0.0 {
        return Err(ConfigError::Inconsistent {
            keys: "motor.air_gap_mm, motor.core_expansion_per_k, thermal.core_loss_w".into(),
            message: format!(
                "the air gap closes to {:.4} mm at the warm-up's core temperature {:.2} °C: the \
                 rotor touches the stator",
                e.air_gap * 1e3,
                reference + rises.core_k
            ),
        }
        .into());
    }
    check_derived(
        "bearing.radial_clearance_um",
        2.0 * e.clearance_per_side * 1e6,
        &format!(
            "G_r at the warm-up's ball temperature {:.2} °C",
            reference + rises.bearing_k
        ),
    )?;
    let mut system = model.system.clone();
    if let Support::Nbb(b) = &mut system.support {
        b.clearance = e.clearance_per_side;
    }
    if system.ump.is_some() {
        system.ump = Some(MagneticPull::for_motor(
            &c.motor,
            model.operating.supply_hz * std::f64::consts::TAU,
            e.rotor_radius,
            e.air_gap,
        ));
    }
    system.air_gap = e.air_gap;
    Ok((system, e))
}

/// Refuse what a transient does not model, naming the key.
fn check_supported(config: &Config) -> Result<(), ConfigError> {
    let refuse = |key: &str, value: &str, why: &str| ConfigError::Inconsistent {
        keys: key.into(),
        message: format!("{key} = {value}: {why}"),
    };
    if config.rotor.model == RotorModel::Fe {
        return Err(refuse(
            "rotor.model",
            "\"fe\"",
            "transients run on the rigid rotor (jeffcott) only",
        ));
    }
    if config.solver.method == SolverMethod::Newmark {
        return Err(refuse(
            "solver.method",
            "\"newmark\"",
            "transients are integrated by dop853 only",
        ));
    }
    if config.fault.kind != FaultKind::None {
        return Err(refuse(
            "fault.kind",
            &format!("\"{}\"", config.fault.kind),
            "transients run on healthy bearings only",
        ));
    }
    Ok(())
}

/// Simulate the transient `spec` of the motor `config`, handing every sample of the record to
/// `sink` in time order (a sink error stops the run and is returned).
pub fn simulate(
    config: &Config,
    spec: &TransientSpec,
    sink: &mut dyn FnMut(&TransientSample) -> Result<(), Error>,
) -> Result<TransientResult, Error> {
    let started = Instant::now();
    config.validate()?;
    check_supported(config)?;
    let op = OperatingPoint::from_config(&config.operating.point, config.motor.pole_pairs)?;
    let f0 = spec.profile.frequency(0.0).0;
    let mut start = match spec.thermal {
        ThermalCoupling::Held => config.clone(),
        ThermalCoupling::Network { .. } => cold(config)?,
    };
    start.set_operating(OperatingSpec::Supply {
        supply_frequency_hz: f0,
        slip: Some(op.slip),
    })?;
    // The model's own step budget is of its stationary record, which the transient never makes:
    // out of the way, so that only the transient's own check below applies.
    start.solver.samples = 64;
    start.solver.max_steps = 1_000_000_000_000;
    let model = Model::prepare(&start)?;
    let Integrator::Dop853(mut settings) = model.integrator else {
        unreachable!("newmark is refused above")
    };
    settings.max_steps = config.solver.max_steps;
    let schedule = SpeedSchedule {
        profile: spec.profile.clone(),
        slip: op.slip,
        pole_pairs: op.pole_pairs,
        cage_ratio: model.geometry.cage_ratio(),
    };
    // The step cap and the velocity tolerance at the profile's fastest supply frequency.
    let highest_hz = spec.profile.supply_hz.iter().copied().fold(0.0, f64::max);
    let fastest = (2.0 * highest_hz)
        .max(highest_hz * schedule.rotor_per_supply() * model.geometry.ball_pass_ratio());
    settings.max_step = settings.max_step.min(0.125 / fastest);
    settings.atol_velocity = settings
        .atol_velocity
        .max(settings.atol_displacement * std::f64::consts::TAU * fastest);

    let rate = config.solver.sample_rate_hz;
    let duration = spec.profile.duration_s();
    let fastest_rpm = 60.0 * highest_hz * schedule.rotor_per_supply();
    if fastest_rpm > MAX_SPEED_RPM {
        return Err(ConfigError::Inconsistent {
            keys: "--to-hz, transient.supply_hz".into(),
            message: format!(
                "the profile reaches {fastest_rpm:.0} rpm at {} Hz, above operating.speed_rpm's \
                 limit of 100000 rpm",
                crate::error::number(highest_hz)
            ),
        }
        .into());
    }
    // The order tracking's cubic resampling and the ball pass order want this many samples a
    // revolution at the highest speed (docs/model.md §11.3).
    let per_revolution = rate / (fastest_rpm / 60.0);
    let needed = crate::analysis::orders::MIN_SAMPLES_PER_REVOLUTION;
    if spec.dynamics && per_revolution < needed {
        return Err(ConfigError::Inconsistent {
            keys: "solver.sample_rate_hz".into(),
            message: format!(
                "{} Hz gives {per_revolution:.2} samples a revolution at the profile's highest \
                 speed, {fastest_rpm:.0} rpm; order tracking needs at least {needed}: raise \
                 solver.sample_rate_hz to {:.0} Hz or more",
                crate::error::number(rate),
                (needed * fastest_rpm / 60.0).ceil()
            ),
        }
        .into());
    }
    let samples = if spec.dynamics {
        (duration * rate).floor() as u64 + 1
    } else {
        0
    };
    if samples > 0 {
        let fewest = ((duration + config.solver.transient_s) / settings.max_step).ceil();
        if fewest > settings.max_steps as f64 {
            return Err(ConfigError::StepBudget {
                estimated_steps: format!("at least {fewest}"),
                max_steps: settings.max_steps,
                hint: format!(
                    "steps of at most {:.3e} s cover the {duration} s transient and the {} s \
                     of solver.transient_s that settles it: raise solver.max_steps, or shorten \
                     the transient or solver.transient_s",
                    settings.max_step,
                    crate::error::number(config.solver.transient_s)
                ),
            }
            .into());
        }
    }
    let fvc_order = model.geometry.ball_pass_ratio();
    let pull_order = 2.0 / schedule.rotor_per_supply();
    let steady = spec.profile.supply_hz.iter().all(|&f| f == f0);
    let revolutions = spec.revolutions_per_block.unwrap_or(if steady {
        OrderSettings::resolving_revolutions(pull_order)
    } else {
        8
    });
    let mut tracker =
        OrderTracker::new(OrderSettings::standard(fvc_order, pull_order, revolutions));
    let mut stft = StftBuilder::new(
        StftSettings::for_record(rate, samples, 5.0 * highest_hz),
        rate,
    );
    let network = ThermalNetwork::from_config(config, &model.geometry);
    let static_load = model.thermal.radial_load_per_bearing_n;
    let bearings = config.bearing.count as f64;

    // Thermal steps: the whole record at once when the temperatures are held.
    let step = match spec.thermal {
        ThermalCoupling::Held => duration,
        ThermalCoupling::Network { step_s } => step_s,
    };
    let steps = (duration / step - 1e-9).ceil().max(1.0) as usize;
    let mut rises = TemperatureRises::default();
    let mut rows = Vec::new();
    let mut stats = SolverStats::new(SolverMethod::Dop853);
    let mut q = model.equilibrium.position;
    let mut v = [0.0; 2];
    let mut t_state = -config.solver.transient_s;
    let mut next_sample = 0u64;
    let mut load = static_load;
    let mut sink_error: Option<Error> = None;
    let speed_at = |t: f64| schedule.speed_rpm(t);
    let mut last_geometry = model.thermal.expansion;
    for k in 0..steps {
        let (t0, t1) = (k as f64 * step, ((k + 1) as f64 * step).min(duration));
        let held = spec.thermal == ThermalCoupling::Held;
        let (mid, end) = if held {
            (rises, rises)
        } else {
            (
                network.advance(rises, t0, 0.5 * (t1 - t0), speed_at, load)?,
                network.advance(rises, t0, t1 - t0, speed_at, load)?,
            )
        };
        // The pull at the step's middle geometry; the clearance moving linearly from the
        // step's start to its end, so that the bearing sees no jump between steps.
        let (system, ends) = if held {
            (model.system.clone(), None)
        } else {
            (
                rotor_at(&model, &mid)?.0,
                Some([rotor_at(&model, &rises)?, rotor_at(&model, &end)?]),
            )
        };
        let ramp = ends.as_ref().map(|[a, b]| GeometryRamp {
            t0,
            t1,
            clearance: [a.1.clearance_per_side, b.1.clearance_per_side],
            pulls: a.0.ump.as_ref().zip(b.0.ump.as_ref()).map(|(a, b)| [a, b]),
        });
        let last = k + 1 == steps;
        let count = if !spec.dynamics {
            0
        } else if last {
            samples - next_sample
        } else {
            // The samples with t < t1.
            ((t1 * rate).ceil() as u64).min(samples) - next_sample
        };
        let (mut load_sum, mut load_count) = (0.0, 0u64);
        if count > 0 {
            let dynamics = TransientRotor {
                rotor: &system,
                schedule: &schedule,
                ramp,
            };
            let times = SampleTimes {
                start: next_sample as f64 / rate,
                rate,
                count,
            };
            let end_state = integrate_sampled(
                &dynamics,
                q,
                v,
                t_state,
                &times,
                &settings,
                &mut stats,
                |_, t, qs, _, ctx| {
                    let (fb, fu) = dynamics.forces(qs, ctx);
                    let (supply_hz, _) = schedule.profile.frequency(t);
                    let angle = schedule.shaft_angle(t);
                    load_sum += fb[0].hypot(fb[1]);
                    load_count += 1;
                    tracker.push(t, angle, supply_hz, qs[0], qs[1]);
                    stft.push(t, qs[0], qs[1]);
                    if sink_error.is_none() {
                        let sample = TransientSample {
                            t_s: t,
                            speed_rpm: 60.0 * supply_hz * schedule.rotor_per_supply(),
                            supply_hz,
                            shaft_angle_rad: angle,
                            q: qs,
                            bearing: fb,
                            ump: fu,
                        };
                        if let Err(e) = sink(&sample) {
                            sink_error = Some(e);
                        }
                    }
                },
            )
            .map_err(Error::from)?;
            if let Some(e) = sink_error.take() {
                return Err(e);
            }
            q = end_state.q;
            v = end_state.v;
            t_state = times.time(count - 1);
            next_sample += count;
        }
        let step_load = if load_count > 0 {
            load_sum / load_count as f64 / bearings
        } else {
            static_load
        };
        if !held {
            let (_, geometry) = rotor_at(&model, &end)?;
            let lines_um = tracker.rows().last().map_or(Vec::new(), |b| {
                b.values
                    .iter()
                    .map(|v| [v[0].amplitude * 1e6, v[1].amplitude * 1e6])
                    .collect()
            });
            let reference = config.thermal.reference_temperature_c;
            rows.push(ThermalRow {
                t_s: t1,
                speed_rpm: speed_at(t1),
                bearing_temperature_c: reference + end.bearing_k,
                core_temperature_c: reference + end.core_k,
                winding_temperature_c: reference + end.winding_k,
                clearance_per_side_um: geometry.clearance_per_side * 1e6,
                air_gap_mm: geometry.air_gap * 1e3,
                friction_heat_w: network.friction_heat_w(end.bearing_k, speed_at(t1), load),
                bearing_load_n: load,
                lines_um,
            });
            last_geometry = geometry;
        }
        // The next step's heat uses this step's load.
        if spec.dynamics {
            load = step_load;
        }
        rises = end;
    }
    let orders = tracker.finish();
    let peak_1x = (!orders.rows.is_empty()).then(|| {
        let [x, y]: [Peak; 2] = std::array::from_fn(|axis| {
            let best = orders
                .rows
                .iter()
                .max_by(|a, b| {
                    a.values[0][axis]
                        .amplitude
                        .total_cmp(&b.values[0][axis].amplitude)
                })
                .expect("rows");
            Peak {
                amplitude_um: best.values[0][axis].amplitude * 1e6,
                speed_rpm: best.speed_rpm,
                t_s: best.t_s,
            }
        });
        AxisPeaks { x, y }
    });
    let thermal_state = &model.thermal;
    let held = spec.thermal == ThermalCoupling::Held;
    // The last sample's time: the record's end, or the profile's without the dynamics.
    let t_last = if samples > 0 {
        (samples - 1) as f64 / rate
    } else {
        duration
    };
    let final_state = FinalState {
        t_s: t_last,
        speed_rpm: speed_at(t_last),
        x_um: (samples > 0).then_some(q[0] * 1e6),
        y_um: (samples > 0).then_some(q[1] * 1e6),
        bearing_temperature_c: if held {
            thermal_state.bearing_temperature_c
        } else {
            config.thermal.reference_temperature_c + rises.bearing_k
        },
        core_temperature_c: if held {
            thermal_state.core_temperature_c
        } else {
            config.thermal.reference_temperature_c + rises.core_k
        },
        winding_temperature_c: if held {
            thermal_state
                .winding_temperature_c
                .unwrap_or(thermal_state.core_temperature_c)
        } else {
            config.thermal.reference_temperature_c + rises.winding_k
        },
        clearance_per_side_um: last_geometry.clearance_per_side * 1e6,
        air_gap_mm: last_geometry.air_gap * 1e3,
    };
    Ok(TransientResult {
        summary: TransientSummary {
            kind: spec.kind,
            case: config.operating.case.to_string(),
            duration_s: duration,
            sample_rate_hz: rate,
            samples,
            start_speed_rpm: speed_at(0.0),
            end_speed_rpm: speed_at(duration),
            slip: op.slip,
            thermal: spec.thermal,
            unbalance_eccentricity_um: config.rotor.unbalance_eccentricity_um,
            final_state,
            peak_1x,
            revolutions_per_block: orders.settings.revolutions_per_block,
            order_blocks: orders.rows.len(),
            solver: stats,
            elapsed_s: started.elapsed().as_secs_f64(),
        },
        orders,
        thermal: rows,
        spectrogram: stft.finish(),
    })
}
