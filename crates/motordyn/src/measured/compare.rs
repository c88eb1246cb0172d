//! Analysis of measured records exactly as simulated ones are analysed (docs/model.md §7): the
//! running speed is estimated from the analysed column, then the record's displacements by axis
//! go through [`crate::analysis::record::analyze_record`] at that speed, and each named line gets
//! its local noise floor. Then their comparison with the model at the same operating point, record
//! length and sample rate.

use serde::Serialize;

use crate::analysis::lines::{Line, LineBasis, Peak};
use crate::analysis::record::{
    analyze_record, Analysis, AnalysisSettings, Displacements, EnvelopeRequest,
};
use crate::analysis::{
    amplitude_spectrum, joint_fit_normal, median, Axis, FitStatus, JointFit, Quantity, QuickFit,
};
use crate::config::{Config, ConfigBuilder, OperatingOverride, OperatingSpec};
use crate::error::{number, Error, Setting};
use crate::measured::{quantization_step, MeasuredRecord, RecordError};
use crate::model::bearing::BearingGeometry;
use crate::model::bearing::FaultFrequencies;
use crate::model::operating::OperatingPoint;
use crate::run::RunResult;

/// Half-width of the speed search around the nominal rotor frequency.
pub(crate) const SPEED_SEARCH: f64 = 0.03;

/// How a named line of a record stands against the spectrum around it: what a measured record
/// reports beside the line itself.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoiseFloor {
    /// The line's name, as in [`RecordAnalysis::components`].
    pub name: String,
    /// Median spectrum amplitude of the analysed column near the line, away from every named
    /// line, µm.
    pub noise_floor_um: f64,
    /// Whether the analysed column's amplitude exceeds three times the local noise floor.
    pub above_noise: bool,
}

/// A record analysed as in §7.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordAnalysis {
    /// The speed the record's metadata gives, in rpm.
    pub nominal_speed_rpm: f64,
    /// The running speed: the largest peak of the analysed column within ±3 % of the nominal
    /// f_r, refined.
    pub speed_rpm: f64,
    /// The running rotor frequency f_r, Hz.
    pub rotor_hz: f64,
    /// The supply frequency f_s at that speed (the given one, else from the nominal slip), Hz.
    pub supply_hz: f64,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Samples in the record.
    pub samples: usize,
    /// The sensor's quantisation step, when the values sit on a grid, µm.
    pub quantization_um: Option<f64>,
    /// Median amplitude of the analysed column's spectrum up to 5 f_s, µm.
    pub noise_floor_um: f64,
    /// The axis of the analysed column, which the model's same axis is compared with: `x` for a
    /// horizontal column (`--column x`), else `y`.
    pub axis: Axis,
    /// The record's analysis at the running speed, as a simulated record's (§7): its named
    /// lines, identified lines and unidentified peaks, by axis; its spectrum reaches beyond the
    /// highest named line (to 1.1 × max(2 fvc, 5 f_s) + 1 Hz).
    pub analysis: Analysis,
    /// The local noise floor of each named line, in the order of the analysis' components.
    pub noise_floors: Vec<NoiseFloor>,
    /// What limits this record's analysis (e.g. lines beyond the Nyquist frequency).
    pub warnings: Vec<String>,
}

impl RecordAnalysis {
    /// The named lines of §7.1, in list order.
    pub fn components(&self) -> &[Line] {
        &self.analysis.components
    }

    /// The identified lines beyond the named set (§7.2), by frequency.
    pub fn lines(&self) -> &[Line] {
        &self.analysis.lines
    }

    /// Peaks above the threshold that no combination names.
    pub fn unidentified(&self) -> &[Peak] {
        &self.analysis.unidentified
    }

    /// The named line of that name.
    pub fn component(&self, name: &str) -> Option<&Line> {
        self.analysis.component(name)
    }

    /// The noise floor of the named line of that name.
    pub fn noise_floor(&self, name: &str) -> Option<&NoiseFloor> {
        self.noise_floors.iter().find(|f| f.name == name)
    }

    /// Each named line with its noise floor, in list order.
    pub fn components_with_floors(&self) -> impl Iterator<Item = (&Line, &NoiseFloor)> {
        self.analysis.components.iter().zip(&self.noise_floors)
    }

    /// The amplitude spectrum of the analysed column, in metres.
    pub fn analysed_spectrum(&self) -> &[f64] {
        self.analysis.spectrum_of(self.axis).unwrap_or_default()
    }
}

/// The frequency of the largest line of one signal's spectrum (bins `frequency_hz`, amplitudes
/// `amps`) within ±3 % of `nominal_hz` (to the bin; the joint fit refines it). `None` when no
/// line in the band stands above three times its median level.
pub(crate) fn largest_peak_hz(frequency_hz: &[f64], amps: &[f64], nominal_hz: f64) -> Option<f64> {
    let (lo, hi) = (
        nominal_hz * (1.0 - SPEED_SEARCH),
        nominal_hz * (1.0 + SPEED_SEARCH),
    );
    let band: Vec<usize> = (0..amps.len())
        .filter(|&k| frequency_hz[k] >= lo && frequency_hz[k] <= hi)
        .collect();
    let k = *band.iter().max_by(|&&a, &&b| amps[a].total_cmp(&amps[b]))?;
    // The level a line must stand above: the median over the band, or over ±16 bins when the
    // band holds fewer (a short record's band is a few bins, all of them the line's own).
    let bin = frequency_hz.get(1).copied().unwrap_or(1.0);
    let centre = (nominal_hz / bin).round() as usize;
    let level = if band.len() >= 33 {
        median(band.iter().map(|&i| amps[i]).collect())
    } else {
        let (from, to) = (
            centre.saturating_sub(16).max(1),
            (centre + 17).min(amps.len()),
        );
        median(amps[from..to].to_vec())
    };
    (amps[k] > 3.0 * level).then(|| frequency_hz[k])
}

/// The minimum of a unimodal `f` on [a, b] by golden-section search, to `tolerance`.
fn golden_minimum(mut a: f64, mut b: f64, tolerance: f64, f: impl Fn(f64) -> f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > tolerance {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

/// The nominal operating point of a record: its speed and/or supply frequency (§1's rules).
pub(crate) fn nominal_operating_point(
    record: &MeasuredRecord,
    config: &Config,
) -> Result<OperatingPoint, Error> {
    let m = &record.meta;
    if m.speed_rpm.is_none() && m.supply_frequency_hz.is_none() {
        return Err(RecordError::NeedsSetting {
            path: record.path.display().to_string(),
            message:
                "the running speed is unknown: give speed_rpm (or supply_frequency_hz) in the \
                      sidecar FILE.toml or with the record"
                    .into(),
            setting: Setting::Speed,
        }
        .into());
    }
    let op = OperatingSpec::from_keys(m.speed_rpm, m.supply_frequency_hz, None)?;
    Ok(OperatingPoint::from_config(&op, config.motor.pole_pairs)?)
}

/// Analyse a displacement record: the mean-removed spectrum, the running speed, and the named
/// lines by the joint fit. `resolution_hz` is the line spacing the record must resolve
/// (1/(4T) ≤ it). A record of bearing forces is refused: its lines are not displacements
/// (`diagnose` reads it).
pub fn analyze(
    record: &MeasuredRecord,
    config: &Config,
    resolution_hz: Option<f64>,
) -> Result<RecordAnalysis, Error> {
    if record.quantity != Quantity::Displacement {
        return Err(RecordError::Format {
            path: record.path.display().to_string(),
            message: format!(
                "column `{}` is a {}: analyze, compare and calibrate read shaft \
                 displacements (m, mm, um); diagnose reads bearing forces too",
                crate::error::echo(&record.column_name),
                record.quantity.name()
            ),
        }
        .into());
    }
    analyze_signal(record, config, resolution_hz)
}

/// [`analyze`] on a record of either quantity: the lines of a force record are in N where
/// the analysis says m. For the diagnosis, which reads only the speed and the envelope.
pub fn analyze_signal(
    record: &MeasuredRecord,
    config: &Config,
    resolution_hz: Option<f64>,
) -> Result<RecordAnalysis, Error> {
    let nominal = nominal_operating_point(record, config)?;
    let rate = record.sample_rate_hz;
    let p = || record.path.display().to_string();
    let axis = record.analysed_axis();
    let analysed = record.analysed().ok_or_else(|| RecordError::Format {
        path: p(),
        message: format!("the record holds no {axis} column, the axis of the analysed one"),
    })?;
    let n = analysed.len();
    let record_s = n as f64 / rate;
    let min_samples = 64;
    if n < min_samples {
        return Err(RecordError::TooShort {
            path: p(),
            message: format!("{n} samples; at least {min_samples} are needed"),
        }
        .into());
    }
    if let Some(r) = resolution_hz.filter(|r| !(r.is_finite() && *r >= 0.0)) {
        return Err(RecordError::NeedsSetting {
            path: p(),
            message: format!(
                "resolution_hz = {} must be a finite frequency ≥ 0 Hz",
                number(r)
            ),
            setting: Setting::Resolution,
        }
        .into());
    }
    // The UMP sidebands sit 2 s f_s from fr: resolving them is the default requirement.
    let wanted = resolution_hz.unwrap_or(if nominal.pole_pairs == 1 {
        2.0 * nominal.slip * nominal.supply_hz
    } else {
        0.0
    });
    if wanted > 0.0 && 1.0 / (4.0 * record_s) > wanted {
        return Err(RecordError::TooShort {
            path: p(),
            message: format!(
                "a {} s record resolves lines 1/(4T) = {} Hz apart, not the {} Hz {}; it needs at \
                 least {} samples at {} Hz{}",
                number(record_s),
                number(1.0 / (4.0 * record_s)),
                number(wanted),
                if resolution_hz.is_some() {
                    "given by resolution_hz"
                } else {
                    "requested (fr against its UMP sidebands)"
                },
                number((rate / (4.0 * wanted)).ceil()),
                number(rate),
                if resolution_hz.is_some() {
                    ""
                } else {
                    ", or give a coarser resolution_hz"
                }
            ),
        }
        .into());
    }
    let geometry = BearingGeometry::from_config(&config.bearing)?;
    let max_hz = 5.0 * nominal.supply_hz;
    let displacements = Displacements::new(
        record.x.as_deref(),
        record.y.as_deref(),
        rate,
        record.start_time_s,
    )?;
    // x before y, as every analysis takes them.
    let signals = displacements.signals();
    // To beyond the highest named line (2 fvc, with the speed's ±3 %) and 5 f_s, so that every
    // named line has its noise floor around it; not to Nyquist, which for a long fast record
    // would hold as many bins as samples.
    let spectrum_hz = (1.1 * (2.0 * nominal.rotor_hz * geometry.ball_pass_ratio()).max(max_hz)
        + 1.0)
        .min(rate / 2.0);
    // The speed is read off the analysed column's spectrum.
    let search = amplitude_spectrum(&[analysed], rate, config.analysis.window, spectrum_hz);
    let (search_hz, search_amps) = (&search.frequency_hz, &search.amplitudes[0]);
    let supply_of = |rotor_hz: f64| match record.meta.supply_frequency_hz {
        Some(f) => f,
        None => nominal.pole_pairs as f64 * rotor_hz / (1.0 - nominal.slip),
    };
    // The bases of the lines, and the named lines, at a rotor frequency.
    let basis_at = |rotor_hz: f64| LineBasis {
        rotor_hz,
        supply_hz: supply_of(rotor_hz),
        ball_pass_hz: rotor_hz * geometry.ball_pass_ratio(),
        cage_hz: rotor_hz * geometry.cage_ratio(),
        pole_pairs: nominal.pole_pairs,
    };
    let names_at = |rotor_hz: f64| basis_at(rotor_hz).named();
    // The peak gives f_r to the bin, or it may be one of the UMP sidebands 2 s f_s beside fr.
    // The joint fit of all named lines separates them: its residual over f_r has shallow local
    // minima a bin apart, so it is scanned at a tenth of a bin over ±1 bin around each reading of
    // the peak (as fr, as 2fs-fr, as 3fr-2fs), and the best point is refined by golden section.
    let Some(peak_hz) = largest_peak_hz(search_hz, search_amps, nominal.rotor_hz) else {
        return Err(RecordError::Format {
            path: p(),
            message: format!(
                "no line stands out within ±3 % of the nominal f_r = {:.4} Hz ({:.1} rpm): check the speed, \
                 the sample rate and the time unit",
                nominal.rotor_hz, nominal.speed_rpm
            ),
        }
        .into());
    };
    let bin = rate / n as f64;
    // A peak on the band's edge with more amplitude just outside is likely the skirt of a line
    // outside the band: the nominal speed is off by more than the search allows.
    let edge = {
        let k = (peak_hz / bin).round() as usize;
        let amps = search_amps;
        let outside = |j: usize| {
            let f = j as f64 * bin;
            f < nominal.rotor_hz * (1.0 - SPEED_SEARCH)
                || f > nominal.rotor_hz * (1.0 + SPEED_SEARCH)
        };
        [k.saturating_sub(1), k + 1]
            .into_iter()
            .any(|j| j < amps.len() && outside(j) && amps[j] > amps[k])
            .then(|| {
                format!(
                    "the largest line within ±3 % of the nominal f_r = {:.4} Hz sits on the band's edge, \
                     below a larger line just outside it: the nominal speed ({:.1} rpm) may be off by more \
                     than 3 %; check speed_rpm or supply_frequency_hz",
                    nominal.rotor_hz, nominal.speed_rpm
                )
            })
    };
    let quick = |f: f64| joint_fit_normal(&signals, rate, record.start_time_s, &names_at(f));
    let residual = |f: f64| quick(f).map_or(f64::INFINITY, |q| q.mean_square_residual);
    let band = (
        nominal.rotor_hz * (1.0 - SPEED_SEARCH),
        nominal.rotor_hz * (1.0 + SPEED_SEARCH),
    );
    // Each line's frequency is affine in f_r: solve line(f_r) = peak for each reading.
    let readings_of_peak: Vec<(&str, f64)> = ["fr", "2fs-fr", "3fr-2fs"]
        .iter()
        .filter_map(|name| {
            let at = |f: f64| {
                names_at(f)
                    .into_iter()
                    .find(|l| l.name == *name)
                    .map(|l| l.hz)
            };
            let (a, b) = (at(peak_hz)?, at(peak_hz * (1.0 + 1e-6))?);
            let slope = (b - a) / (peak_hz * 1e-6);
            (slope > 0.0).then(|| (*name, peak_hz + (peak_hz - a) / slope))
        })
        .filter(|(_, f)| *f >= band.0 && *f <= band.1)
        .collect();
    let step = bin / 10.0;
    // The best point of each reading's scan.
    // A sideband reading says the peak is the pull's modulation of fr by 2 f_s, so it stands
    // only where both of its carriers, fr and 2fs, are there too (each at least a tenth of the
    // sideband, when the sideband is larger than fr). Otherwise a lone line (a pure unbalance, say) would be explained as a
    // sideband of a shifted speed. The best point of each reading's scan is judged with the fit
    // the scan already made there.
    // This is judged at every speed scanned, whatever reading the scan started from: when a
    // bin is wider than 2 s f_s, the scan around the fr reading reaches speeds where a sideband
    // sits on the peak. Merged sidebands are no distinct reading; a 2fs merged into 2fr is
    // carried by 2fr.
    let supported = |f: f64, fit: &QuickFit| {
        let names = names_at(f);
        let amplitude = |line: &str| {
            names
                .iter()
                .position(|l| l.name == line)
                .and_then(|i| fit.amplitudes[i])
        };
        let fr = amplitude("fr").unwrap_or(0.0);
        let two_fs = amplitude("2fs").or(amplitude("2fr")).unwrap_or(0.0);
        // A sideband larger than fr claims the peak: it needs both carriers.
        ["2fs-fr", "3fr-2fs"].into_iter().all(|side| {
            amplitude(side).is_none_or(|a| a <= fr || (fr >= 0.1 * a && two_fs >= 0.1 * a))
        })
    };
    let candidates: Vec<(&str, f64, f64)> = readings_of_peak
        .iter()
        .filter_map(|&(name, c)| {
            (-10..=10)
                .filter_map(|i| {
                    let f = c + i as f64 * step;
                    quick(f).map(|q| (f, q))
                })
                .filter(|(f, q)| supported(*f, q))
                .min_by(|a, b| {
                    a.1.mean_square_residual
                        .total_cmp(&b.1.mean_square_residual)
                })
                .map(|(f, q)| (name, f, q.mean_square_residual))
        })
        .collect();
    let choice = candidates
        .iter()
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .copied();
    let mut ambiguity = None;
    if let Some((name, _, best)) = choice {
        if let Some((other, f, r)) = candidates
            .iter()
            .filter(|(n, _, _)| *n != name)
            .find(|(_, _, r)| *r <= 1.02 * best + 1e-30)
        {
            ambiguity = Some(format!(
                "the largest line near f_r fits about as well read as {other} ({:.3} rpm, residual {:.3e}) \
                 as read as {name}: the speed is ambiguous; give the record's speed_rpm or supply_frequency_hz",
                f * 60.0,
                r.sqrt()
            ));
        }
    }
    let grid_best = choice.map_or(peak_hz, |(_, f, _)| f);
    let rotor_hz = golden_minimum(
        (grid_best - step).max(band.0),
        (grid_best + step).min(band.1),
        1e-7 * grid_best,
        residual,
    );
    if rotor_hz >= 0.5 * rate {
        return Err(RecordError::Format {
            path: p(),
            message: format!("f_r = {rotor_hz:.3} Hz is above the record's Nyquist frequency {:.3} Hz: check the sample rate and the time unit", 0.5 * rate),
        }
        .into());
    }
    let supply_hz = supply_of(rotor_hz);
    let analysis = analyze_record(
        &displacements,
        &basis_at(rotor_hz),
        &AnalysisSettings {
            window: config.analysis.window,
            spectrum_max_hz: spectrum_hz,
            lines_max_hz: max_hz,
            envelope: Some(EnvelopeRequest::new(
                FaultFrequencies::of(
                    &BearingGeometry::from_config(&config.bearing)?.fault_ratios(),
                    rotor_hz,
                ),
                rotor_hz,
                crate::analysis::envelope::Band::given(&config.analysis),
                rate,
                displacements.samples(),
            )?),
        },
    );
    let noise_floors = noise_floors(&analysis, axis);
    let spectrum = analysis.spectrum_of(axis).unwrap_or_default();
    let in_band: Vec<f64> = analysis
        .spectrum
        .frequency_hz
        .iter()
        .zip(spectrum)
        .skip(1)
        .filter(|(f, _)| **f <= max_hz)
        .map(|(_, a)| a * 1e6)
        .collect();
    Ok(RecordAnalysis {
        nominal_speed_rpm: nominal.speed_rpm,
        speed_rpm: rotor_hz * 60.0,
        rotor_hz,
        supply_hz,
        sample_rate_hz: rate,
        samples: n,
        quantization_um: quantization_step(analysed).map(|q| q * 1e6),
        noise_floor_um: median(in_band),
        warnings: warnings(&analysis.fit, rate, supply_hz)
            .into_iter()
            .chain(ambiguity)
            .chain(edge)
            .collect(),
        noise_floors,
        axis,
        analysis,
    })
}

fn warnings(fit: &JointFit, rate: f64, supply_hz: f64) -> Vec<String> {
    let mut w = Vec::new();
    let excluded: Vec<&str> = fit
        .components
        .iter()
        .filter(|c| matches!(c.status, FitStatus::Excluded(_)))
        .map(|c| c.name)
        .collect();
    if !excluded.is_empty() {
        w.push(format!(
            "not resolvable in this record (beyond {:.2} Hz, the Nyquist frequency, or at DC): {}",
            0.5 * rate,
            excluded.join(", ")
        ));
    }
    if 0.5 * rate < 5.0 * supply_hz {
        w.push(format!(
            "the Nyquist frequency {:.2} Hz is below 5 f_s = {:.2} Hz: lines above it alias into the band unless the rig filtered them",
            0.5 * rate,
            5.0 * supply_hz
        ));
    }
    if fit.condition_number > crate::analysis::BARELY_SEPARABLE_CONDITION {
        w.push(format!(
            "the named lines are barely separable in this record (fit condition number {:.0})",
            fit.condition_number
        ));
    }
    w
}

/// The local noise floor of each named line: the median of the spectrum of the analysed column,
/// on `axis`, within 20 bins (at least 1 Hz) of the line and more than 3 bins from every named
/// line.
fn noise_floors(analysis: &Analysis, axis: Axis) -> Vec<NoiseFloor> {
    let frequency_hz = &analysis.spectrum.frequency_hz;
    let spectrum = analysis.spectrum_of(axis).unwrap_or_default();
    let bin = frequency_hz.get(1).copied().unwrap_or(1.0);
    let lines: Vec<f64> = analysis.components.iter().map(|c| c.hz).collect();
    analysis
        .components
        .iter()
        .map(|c| {
            let near: Vec<f64> = frequency_hz
                .iter()
                .zip(spectrum)
                .filter(|(fk, _)| {
                    (**fk - c.hz).abs() <= (20.0 * bin).max(1.0)
                        && lines.iter().all(|l| (**fk - l).abs() > 3.0 * bin)
                })
                .map(|(_, a)| a * 1e6)
                .collect();
            let noise_floor_um = median(near);
            NoiseFloor {
                name: c.name.clone(),
                noise_floor_um,
                above_noise: noise_floor_um > 0.0
                    && c.amplitude_um(axis)
                        .is_some_and(|a| a > 3.0 * noise_floor_um),
            }
        })
        .collect()
}

/// The model at the record's operating point, length and sample rate.
pub fn simulate_like(
    base: &ConfigBuilder,
    record: &MeasuredRecord,
    analysis: &RecordAnalysis,
) -> Result<RunResult, Error> {
    let mut b = base
        .clone()
        .with_operating(&OperatingOverride {
            speed_rpm: Some(analysis.speed_rpm),
            supply_frequency_hz: record.meta.supply_frequency_hz,
            slip: None,
        })
        .with_record_length(record.sample_rate_hz, record.samples() as u64)?;
    if let Some(t) = record.meta.temperature_c {
        b = b.with_temperature(t);
    }
    crate::run(&b.build()?)
}

/// One line of a comparison: the analysed column against the model's same axis, and a vertical
/// record's paired x against the model's x.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComponentComparison {
    /// The line's name.
    pub name: String,
    /// Its frequency at the record's running speed, Hz.
    pub hz: f64,
    /// Measured amplitude of the analysed column, on the axis [`RecordAnalysis::axis`], in µm.
    pub measured_um: Option<f64>,
    /// Simulated amplitude on the same axis, in µm.
    pub simulated_um: Option<f64>,
    /// (simulated - measured) / measured, in percent.
    pub deviation_pct: Option<f64>,
    /// Measured amplitude of x, in µm, when the record has x beside a vertical analysed column.
    pub measured_x_um: Option<f64>,
    /// Simulated amplitude of x, in µm, when the record has x beside a vertical analysed column.
    pub simulated_x_um: Option<f64>,
    /// Whether the measured amplitude exceeds three times its local noise floor.
    pub above_noise: bool,
}

/// Measured against simulated, line by line.
pub fn compare_components(
    measured: &RecordAnalysis,
    simulated: &RunResult,
) -> Vec<ComponentComparison> {
    let axis = measured.axis;
    measured
        .components_with_floors()
        .map(|(m, floor)| {
            let s = simulated.summary.component(&m.name);
            // The analysed column against the model's same axis.
            let (meas, sim) = (m.amplitude_um(axis), s.and_then(|s| s.amplitude_um(axis)));
            // x beside a vertical analysed column.
            let paired_x = if axis == Axis::Y { m.x_um } else { None };
            ComponentComparison {
                name: m.name.clone(),
                hz: m.hz,
                measured_um: meas,
                simulated_um: sim,
                deviation_pct: match (meas, sim) {
                    (Some(a), Some(b)) if a > 0.0 => Some(100.0 * (b - a) / a),
                    _ => None,
                },
                measured_x_um: paired_x,
                simulated_x_um: paired_x.and(s.and_then(|s| s.x_um)),
                above_noise: floor.above_noise,
            }
        })
        .collect()
}

/// Overlay plots: the spectra of the analysed column and of the model's same axis, the first half
/// second of each, and the orbits where the record has both x and y.
pub(crate) fn overlay_plots(
    record: &MeasuredRecord,
    measured: &RecordAnalysis,
    simulated: &RunResult,
) -> Result<Vec<(String, String)>, crate::plot::PlotError> {
    use crate::config::Case;
    use crate::plot::panels::{panels_svg, Panel, Series};
    let series = |label: &str, case: Case, points: Vec<(f64, f64)>| Series {
        case,
        label: label.into(),
        points,
    };
    let axis = measured.axis;
    let sim = &simulated.analysis;
    // Both to the simulated spectrum's range, 5 f_s.
    let max_hz = sim.spectrum.frequency_hz.last().copied().unwrap_or(0.0);
    let sim_spectrum: Vec<(f64, f64)> = sim
        .spectrum
        .frequency_hz
        .iter()
        .zip(sim.spectrum_of(axis).unwrap_or_default())
        .filter(|(f, _)| **f <= max_hz)
        .map(|(f, a)| (*f, a * 1e6))
        .collect();
    let meas_spectrum = measured
        .analysis
        .spectrum
        .frequency_hz
        .iter()
        .zip(measured.analysed_spectrum())
        .filter(|(f, _)| **f <= max_hz)
        .map(|(f, a)| (*f, a * 1e6))
        .collect();
    let mut out = Vec::new();
    let spectra = Panel {
        title: format!("amplitude spectra of {axis}"),
        x_desc: "frequency f (Hz)".into(),
        y_desc: "amplitude (µm)".into(),
        series: vec![
            series("measured", Case::Coupled, meas_spectrum),
            series("simulated", Case::NbbOnly, sim_spectrum),
        ],
        orbit: false,
        markers: false,
    };
    out.push((
        "spectra.svg".to_string(),
        panels_svg("Measured and simulated spectra", &[spectra], 1, (1000, 520))?,
    ));
    let analysed = record.analysed().unwrap_or_default();
    let window = ((0.5 * record.sample_rate_hz) as usize).min(analysed.len());
    let rate = record.sample_rate_hz;
    let r = &simulated.record;
    let model = match axis {
        Axis::X => &r.x,
        Axis::Y => &r.y,
    };
    let time = Panel {
        title: format!("the first 0.5 s of {axis}, each from its own start"),
        x_desc: "time from the record's start (s)".into(),
        y_desc: format!("{axis} (µm)"),
        series: vec![
            series(
                "measured",
                Case::Coupled,
                (0..window)
                    .map(|i| (i as f64 / rate, analysed[i] * 1e6))
                    .collect(),
            ),
            series(
                "simulated",
                Case::NbbOnly,
                (0..window.min(model.len()))
                    .map(|i| (i as f64 / rate, model[i] * 1e6))
                    .collect(),
            ),
        ],
        orbit: false,
        markers: false,
    };
    out.push((
        "time.svg".to_string(),
        panels_svg(
            "Measured and simulated time histories",
            &[time],
            1,
            (1000, 520),
        )?,
    ));
    if let (Some(x), Some(y)) = (&record.x, &record.y) {
        let tail = x.len().saturating_sub(2048);
        let sim_tail = r.x.len().saturating_sub(2048);
        let orbit = Panel {
            title: "orbits, the last 2,048 samples".into(),
            x_desc: "x (µm)".into(),
            y_desc: "y (µm)".into(),
            series: vec![
                series(
                    "measured",
                    Case::Coupled,
                    (tail..x.len()).map(|i| (x[i] * 1e6, y[i] * 1e6)).collect(),
                ),
                series(
                    "simulated",
                    Case::NbbOnly,
                    (sim_tail..r.x.len())
                        .map(|i| (r.x[i] * 1e6, r.y[i] * 1e6))
                        .collect(),
                ),
            ],
            orbit: true,
            markers: false,
        };
        out.push((
            "orbit.svg".to_string(),
            panels_svg("Measured and simulated orbits", &[orbit], 1, (800, 700))?,
        ));
    }
    Ok(out)
}
