//! The files of `analyze`, `compare` and `calibrate` (docs/model.md §9): JSON from serde structs
//! and CSV through `crate::output::csv_table`, each file written whole or not at all.

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use std::path::{Path, PathBuf};

use crate::analysis::diagnosis::EnvelopeAnalysis;
use crate::analysis::lines::{Line, Peak};
use crate::analysis::{Axis, Quantity};
use crate::config::ConfigBuilder;
use crate::error::Error;
use crate::measured::calibrate::{calibrated_config, Calibration, ResidualRow};
use crate::measured::compare::{overlay_plots, ComponentComparison, NoiseFloor, RecordAnalysis};
use crate::measured::MeasuredRecord;
use crate::output::{create_dir, write_atomic, write_csv, write_json};
use crate::plot::envelope::{envelope_spectrum_svg, kurtogram_svg};
use crate::run::RunResult;

/// The simulated amplitudes beside a measured line, on the axes the record has, µm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimulatedAmplitudes {
    /// Simulated y amplitude, µm, when the record has y.
    pub y_um: Option<f64>,
    /// Simulated x amplitude, µm, when the record has x.
    pub x_um: Option<f64>,
}

/// One line of `analysis.json` and `compare.json`: a named line (keyed by its name, with its
/// noise floor, and in `compare.json` the model's amplitudes), an identified line (with its
/// name) or an unidentified peak, with its amplitudes on the axes the record has: a horizontal
/// analysed column gives `x_um` only.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportLine {
    /// The identified line's name (named lines are keyed by theirs, peaks have none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The line's frequency, Hz.
    pub hz: f64,
    /// Measured y amplitude, µm (null for a record without y).
    pub y_um: Option<f64>,
    /// Measured x amplitude, µm, when the record has x.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_um: Option<f64>,
    /// Median spectrum amplitude near a named line, µm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_floor_um: Option<f64>,
    /// Whether a named line's amplitude exceeds three times its local noise floor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub above_noise: Option<bool>,
    /// The line this name merged into, when two names share a frequency.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub merged_into: Option<String>,
    /// The model's amplitudes (`compare` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simulated: Option<SimulatedAmplitudes>,
    /// (simulated − measured) / measured, %, (`compare` only; null when not comparable).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deviation_pct: Option<Option<f64>>,
}

impl ReportLine {
    /// The amplitudes (y, x) on the axes the record has.
    fn amplitudes(on: impl Fn(Axis) -> Option<f64>) -> (Option<f64>, Option<f64>) {
        (on(Axis::Y), on(Axis::X))
    }

    fn named(line: &Line, floor: &NoiseFloor) -> Self {
        let (y_um, x_um) = Self::amplitudes(|a| line.amplitude_um(a));
        ReportLine {
            name: None,
            hz: line.hz,
            y_um,
            x_um,
            noise_floor_um: Some(floor.noise_floor_um),
            above_noise: Some(floor.above_noise),
            merged_into: line.merged_into.clone(),
            simulated: None,
            deviation_pct: None,
        }
    }

    fn identified(line: &Line) -> Self {
        let (y_um, x_um) = Self::amplitudes(|a| line.amplitude_um(a));
        ReportLine {
            name: Some(line.name.clone()),
            y_um,
            x_um,
            ..Self::peak_at(line.hz)
        }
    }

    fn peak(peak: &Peak) -> Self {
        let (y_um, x_um) = Self::amplitudes(|a| peak.amplitude_um(a));
        ReportLine {
            y_um,
            x_um,
            ..Self::peak_at(peak.hz)
        }
    }

    fn peak_at(hz: f64) -> Self {
        ReportLine {
            name: None,
            hz,
            y_um: None,
            x_um: None,
            noise_floor_um: None,
            above_noise: None,
            merged_into: None,
            simulated: None,
            deviation_pct: None,
        }
    }
}

/// A JSON object from (key, value) pairs, in their order.
#[derive(Debug, Clone, PartialEq)]
pub struct Keyed<K, V>(pub Vec<(K, V)>);

impl<K: Serialize, V: Serialize> Serialize for Keyed<K, V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (key, value) in &self.0 {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}

/// The named lines, keyed by name in the analysis' order.
pub type Components = Keyed<String, ReportLine>;

/// `analysis.json` and `analyze --json`; with the simulated amplitudes, `compare.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisReport<'a> {
    /// The running speed found in the record, rpm.
    pub speed_rpm: f64,
    /// The speed the record's metadata gives, rpm.
    pub nominal_speed_rpm: f64,
    /// Rotor frequency, Hz.
    pub rotor_hz: f64,
    /// Supply frequency, Hz.
    pub supply_hz: f64,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Samples analysed.
    pub samples: usize,
    /// The axis of the analysed column, which the model's same axis is compared with.
    pub axis: Axis,
    /// The sensor's quantisation step, µm, when the values sit on a grid.
    pub quantization_um: Option<f64>,
    /// Median amplitude of the analysed column's spectrum up to 5 f_s, µm.
    pub noise_floor_um: f64,
    /// What limits this record's analysis.
    pub warnings: &'a [String],
    /// The named lines.
    pub components: Components,
    /// The identified lines beyond the named set.
    pub lines: Vec<ReportLine>,
    /// Peaks that no combination names.
    pub unidentified: Vec<ReportLine>,
    /// The envelope analysis at the configured bearing's fault frequencies (§7.6).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub envelope: Option<&'a EnvelopeAnalysis>,
}

impl<'a> AnalysisReport<'a> {
    /// The report of a measured record's analysis.
    pub fn of(a: &'a RecordAnalysis) -> Self {
        let axis = a.axis;
        AnalysisReport {
            speed_rpm: a.speed_rpm,
            nominal_speed_rpm: a.nominal_speed_rpm,
            rotor_hz: a.rotor_hz,
            supply_hz: a.supply_hz,
            sample_rate_hz: a.sample_rate_hz,
            samples: a.samples,
            axis,
            quantization_um: a.quantization_um,
            noise_floor_um: a.noise_floor_um,
            warnings: &a.warnings,
            components: Keyed(
                a.components_with_floors()
                    .map(|(c, floor)| (c.name.clone(), ReportLine::named(c, floor)))
                    .collect(),
            ),
            lines: a.lines().iter().map(ReportLine::identified).collect(),
            unidentified: a.unidentified().iter().map(ReportLine::peak).collect(),
            envelope: a.analysis.envelope.as_ref(),
        }
    }

    /// The report with the model's amplitudes beside each compared line.
    pub fn compared(a: &'a RecordAnalysis, rows: &[ComponentComparison]) -> Self {
        let mut report = Self::of(a);
        for r in rows {
            if let Some((_, e)) = report.components.0.iter_mut().find(|(n, _)| *n == r.name) {
                // By axis: the analysed one, and x beside a vertical one.
                e.simulated = Some(match a.axis {
                    Axis::Y => SimulatedAmplitudes {
                        y_um: r.simulated_um,
                        x_um: r.simulated_x_um,
                    },
                    Axis::X => SimulatedAmplitudes {
                        y_um: None,
                        x_um: r.simulated_um,
                    },
                });
                e.deviation_pct = Some(r.deviation_pct);
            }
        }
        report
    }
}

/// `analyze --out DIR`: `analysis.json` and `spectrum.csv` (f_hz, and the analysed column's
/// amplitude, `y_um` or `x_um` by its axis), and the envelope's files of [`write_envelope`].
pub fn write_analysis(dir: &Path, a: &RecordAnalysis) -> Result<Vec<PathBuf>, Error> {
    create_dir(dir)?;
    let (json, spectrum) = (dir.join("analysis.json"), dir.join("spectrum.csv"));
    write_json(&json, &AnalysisReport::of(a))?;
    let column = format!("{}_um", a.axis);
    write_csv(
        &spectrum,
        &["f_hz", column.as_str()],
        a.analysis
            .spectrum
            .frequency_hz
            .iter()
            .zip(a.analysed_spectrum())
            .map(|(f, y)| [format!("{f:.9e}"), format!("{:.9e}", y * 1e6)]),
    )?;
    let mut written = vec![json, spectrum];
    if let Some(e) = &a.analysis.envelope {
        written.extend(write_envelope(dir, e, Quantity::Displacement, a.speed_rpm)?);
    }
    Ok(written)
}

/// `envelope_spectrum.csv` (f_hz, envelope_um2, or envelope_n2 for a force), `kurtogram.csv`
/// (level, lo_hz, hi_hz, kurtosis) when the kurtogram chose the band, and the figures
/// `envelope_spectrum.svg`, `kurtogram.svg` with their PNGs, for a record of `quantity` at
/// `speed_rpm`.
pub fn write_envelope(
    dir: &Path,
    e: &EnvelopeAnalysis,
    quantity: Quantity,
    speed_rpm: f64,
) -> Result<Vec<PathBuf>, Error> {
    let spectrum = dir.join("envelope_spectrum.csv");
    let (unit, per_si) = quantity.squared_unit();
    write_csv(
        &spectrum,
        &["f_hz", &format!("envelope_{unit}")],
        e.spectrum
            .frequency_hz
            .iter()
            .zip(&e.spectrum.amplitude)
            .map(|(f, a)| [format!("{f:.9e}"), format!("{:.9e}", a * per_si)]),
    )?;
    let mut written = vec![spectrum];
    let title = format!(
        "Squared-envelope spectrum, {} {} in {:.0}-{:.0} Hz, {:.0} rpm",
        quantity.name(),
        e.axis,
        e.band.lo_hz,
        e.band.hi_hz,
        speed_rpm
    );
    let mut figures = vec![(
        "envelope_spectrum",
        envelope_spectrum_svg(e, quantity, &title).map_err(|x| Error::output(dir, x))?,
    )];
    if e.kurtogram.is_none() {
        // A given band has no kurtogram: an earlier call's must not pass for this one's.
        for name in ["kurtogram.csv", "kurtogram.svg", "kurtogram.png"] {
            let path = dir.join(name);
            if path.is_file() {
                std::fs::remove_file(&path).map_err(|x| Error::output(&path, x))?;
            }
        }
    }
    if let Some(k) = &e.kurtogram {
        let table = dir.join("kurtogram.csv");
        write_csv(
            &table,
            &["level", "lo_hz", "hi_hz", "kurtosis"],
            k.levels.iter().flat_map(|l| {
                l.bands.iter().map(move |(b, v)| {
                    [
                        l.level.to_string(),
                        format!("{:.6}", b.lo_hz),
                        format!("{:.6}", b.hi_hz),
                        format!("{v:.6e}"),
                    ]
                })
            }),
        )?;
        written.push(table);
        let title = format!(
            "Kurtogram of {}: the band of the largest spectral kurtosis",
            e.axis
        );
        figures.push((
            "kurtogram",
            kurtogram_svg(k, &title).map_err(|x| Error::output(dir, x))?,
        ));
    }
    for (name, svg) in figures {
        let png = crate::plot::png(&svg).map_err(|x| Error::output(dir, x))?;
        for (ext, bytes) in [("svg", svg.as_bytes()), ("png", png.as_slice())] {
            let path = dir.join(format!("{name}.{ext}"));
            write_atomic(&path, bytes)?;
            written.push(path);
        }
    }
    Ok(written)
}

/// `compare --out DIR`: `compare.json`, `compare.csv` and the overlay plots.
pub fn write_comparison(
    dir: &Path,
    record: &MeasuredRecord,
    measured: &RecordAnalysis,
    simulated: &RunResult,
    rows: &[ComponentComparison],
) -> Result<Vec<PathBuf>, Error> {
    create_dir(dir)?;
    let (json, csv) = (dir.join("compare.json"), dir.join("compare.csv"));
    write_json(&json, &AnalysisReport::compared(measured, rows))?;
    let f = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
    let (measured_column, simulated_column) = (
        format!("measured_{}_um", measured.axis),
        format!("simulated_{}_um", measured.axis),
    );
    write_csv(
        &csv,
        &[
            "component",
            "hz",
            measured_column.as_str(),
            simulated_column.as_str(),
            "deviation_pct",
            "above_noise",
        ],
        rows.iter().map(|r| {
            [
                r.name.clone(),
                format!("{:.6}", r.hz),
                f(r.measured_um),
                f(r.simulated_um),
                f(r.deviation_pct),
                r.above_noise.to_string(),
            ]
        }),
    )?;
    let mut written = vec![json, csv];
    let plots = overlay_plots(record, measured, simulated).map_err(|e| Error::output(dir, e))?;
    for (name, svg) in plots {
        let path = dir.join(name);
        write_atomic(&path, svg.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

/// One fitted parameter in `calibrate.json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FittedValue {
    /// The fitted value, in the key's unit.
    pub value: f64,
    /// Its standard error from the Jacobian at the optimum.
    pub std_error: f64,
    /// Where the fit started.
    pub initial: f64,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

/// The fitted parameters, keyed by the configuration key.
pub type Fitted = Keyed<String, FittedValue>;

/// `calibrate.json` and `calibrate --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibrationReport<'a> {
    /// The fitted parameters.
    pub fitted: Fitted,
    /// RMS of the log-amplitude residuals at the start.
    pub residual_before: f64,
    /// RMS of the log-amplitude residuals at the optimum.
    pub residual_after: f64,
    /// Levenberg-Marquardt iterations.
    pub iterations: usize,
    /// Simulations run.
    pub simulations: usize,
    /// Why the optimiser stopped.
    pub termination: &'a str,
    /// Wall time of the calibration, s.
    pub wall_s: f64,
    /// Every fitted line before and after.
    pub residuals: &'a [ResidualRow],
}

impl<'a> CalibrationReport<'a> {
    /// The report of a calibration.
    pub fn of(c: &'a Calibration) -> Self {
        CalibrationReport {
            fitted: Keyed(
                c.parameters
                    .iter()
                    .zip(&c.values)
                    .zip(&c.std_errors)
                    .map(|((p, &value), &std_error)| {
                        (
                            p.key.clone(),
                            FittedValue {
                                value,
                                std_error,
                                initial: p.initial,
                                lower: p.lower,
                                upper: p.upper,
                            },
                        )
                    })
                    .collect(),
            ),
            residual_before: c.residual_before,
            residual_after: c.residual_after,
            iterations: c.iterations,
            simulations: c.simulations,
            termination: &c.termination,
            wall_s: c.wall_s,
            residuals: &c.rows,
        }
    }
}

/// `calibrate --out DIR`: `calibrate.json`, `calibrated.toml` (the base configuration with the
/// fitted values) and `residuals.csv`.
pub fn write_calibration(
    dir: &Path,
    base: &ConfigBuilder,
    c: &Calibration,
) -> Result<Vec<PathBuf>, Error> {
    let calibrated = calibrated_config(base, c)?;
    create_dir(dir)?;
    let (json, toml, csv) = (
        dir.join("calibrate.json"),
        dir.join("calibrated.toml"),
        dir.join("residuals.csv"),
    );
    write_json(&json, &CalibrationReport::of(c))?;
    write_atomic(&toml, calibrated.as_bytes())?;
    write_csv(
        &csv,
        &[
            "record",
            "component",
            "axis",
            "measured_um",
            "before_um",
            "after_um",
        ],
        c.rows.iter().map(|r| {
            [
                r.record.clone(),
                r.component.clone(),
                r.axis.to_string(),
                format!("{:.6}", r.measured_um),
                format!("{:.6}", r.before_um),
                format!("{:.6}", r.after_um),
            ]
        }),
    )?;
    Ok(vec![json, toml, csv])
}
