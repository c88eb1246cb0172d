//! A non-stationary record's analysis, measured or simulated alike (`motordyn analyze
//! --nonstationary`, docs/model.md §11.3): order tracking on the record's `shaft_angle_rad`
//! column or on the angle from its tacho column, and the STFT.

use serde::Serialize;

use crate::analysis::orders::{angle_from_tacho, OrderSettings, OrderTracker, OrderTracking};
use crate::analysis::stft::{Spectrogram, StftBuilder, StftSettings};
use crate::analysis::Quantity;
use crate::config::Config;
use crate::error::{Error, RecordError};
use crate::measured::MeasuredRecord;
use crate::model::bearing::BearingGeometry;
use crate::model::operating::OperatingPoint;

/// Where the shaft angle came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AngleSource {
    /// The record's `shaft_angle_rad` column.
    Column,
    /// The rising crossings of its tacho column.
    Tacho,
}

/// What the analysis found.
#[derive(Debug, Clone, Serialize)]
pub struct NonstationaryAnalysis {
    /// The record's file.
    pub path: String,
    /// Hz.
    pub sample_rate_hz: f64,
    /// The angle's source.
    pub angle_source: AngleSource,
    /// Whether the record has an x and a y column; a missing one is tracked as 0.
    pub axes: [bool; 2],
    /// The orders against speed and the order spectrum.
    pub orders: OrderTracking,
    /// The STFT of x and y.
    pub spectrogram: Spectrogram,
}

/// Track the orders of `record` and take its STFT. The ball pass order and the pull's order come
/// from `config`'s bearing, pole pairs and slip; `revolutions` per block default to 8.
pub fn analyze_nonstationary(
    record: &MeasuredRecord,
    config: &Config,
    revolutions: Option<usize>,
) -> Result<NonstationaryAnalysis, Error> {
    let path = record.path.display().to_string();
    let format = |message: String| RecordError::Format {
        path: path.clone(),
        message,
    };
    if record.quantity != Quantity::Displacement {
        return Err(format(format!(
            "column `{}` is a force: order tracking reads shaft displacements",
            record.column_name
        ))
        .into());
    }
    let (x, y) = (record.x.as_deref(), record.y.as_deref());
    let n = y.or(x).map_or(0, <[f64]>::len);
    let rate = record.sample_rate_hz;
    let times: Vec<f64> = (0..n)
        .map(|i| record.start_time_s + i as f64 / rate)
        .collect();
    let (angle, source) =
        match (&record.shaft_angle_rad, &record.tacho) {
            (Some(a), _) => (a.clone(), AngleSource::Column),
            (None, Some(tacho)) => (
                angle_from_tacho(&times, tacho).ok_or_else(|| {
                    format(
                        "the tacho column gives no shaft angle: it has fewer than three rising \
                         crossings of its mid level, or one interval between them is under 0.6 \
                         or over 1/0.6 times the one before (an extra or a missed pulse, or noise)"
                            .into(),
                    )
                })?,
                AngleSource::Tacho,
            ),
            (None, None) => return Err(format(
                "order tracking needs the shaft angle: a `shaft_angle_rad` column (a simulated \
                 transient's response.csv has one) or a once-per-revolution `tacho…` or \
                 `keyphasor…` column"
                    .into(),
            )
            .into()),
        };
    if angle.len() != n {
        return Err(format(format!(
            "the angle column has {} samples and the signal {n}",
            angle.len()
        ))
        .into());
    }
    if let Some(i) =
        (1..n).find(|&i| angle[i].partial_cmp(&angle[i - 1]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(format(format!(
            "the shaft angle does not increase at sample {i} ({} then {} rad): the shaft must \
             turn one way, faster than zero, and an angle that wraps at 2π must be unwrapped \
             first (numpy.unwrap)",
            angle[i - 1],
            angle[i]
        ))
        .into());
    }
    if let Some(r) = revolutions.filter(|r| !(1..=4096).contains(r)) {
        return Err(crate::error::ConfigError::OutOfRange {
            key: "--revolutions-per-block".into(),
            value: r as f64,
            allowed: "[1, 4096]".into(),
        }
        .into());
    }
    let op = OperatingPoint::from_config(&config.operating.point, config.motor.pole_pairs)?;
    let geometry = BearingGeometry::from_config(&config.bearing)?;
    let per_supply = (1.0 - op.slip) / op.pole_pairs as f64;
    // The speed of each sample from the angle's central difference, for the supply column.
    let speed_hz = |i: usize| {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        (angle[b] - angle[a]) / (times[b] - times[a]) / std::f64::consts::TAU
    };
    let (lowest, highest) = (0..n)
        .map(speed_hz)
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), f| {
            (lo.min(f), hi.max(f))
        });
    let needed = crate::analysis::orders::MIN_SAMPLES_PER_REVOLUTION;
    // (NaN or infinite samples a revolution are no record to track either.)
    if (rate / highest).partial_cmp(&needed) == Some(std::cmp::Ordering::Less)
        || !(rate / highest).is_finite()
    {
        return Err(format(format!(
            "the shaft reaches {:.0} rpm, {:.2} samples a revolution at {} Hz; order tracking \
             needs at least {needed}",
            highest * 60.0,
            rate / highest,
            crate::error::number(rate)
        ))
        .into());
    }
    // A constant speed resolves the pull's order from 2× (as a warm-up does), a changing one
    // takes 8 revolutions (docs/model.md §11.3).
    let pull_order = 2.0 / per_supply;
    let steady = highest <= 1.001 * lowest;
    let mut tracker = OrderTracker::new(OrderSettings::standard(
        geometry.ball_pass_ratio(),
        pull_order,
        revolutions.unwrap_or(if steady {
            OrderSettings::resolving_revolutions(pull_order)
        } else {
            8
        }),
    ));
    let mut stft = StftBuilder::new(
        StftSettings::for_record(rate, n as u64, 5.0 * highest / per_supply),
        rate,
    );
    for i in 0..n {
        let (xi, yi) = (x.map_or(0.0, |x| x[i]), y.map_or(0.0, |y| y[i]));
        tracker.push(times[i], angle[i], speed_hz(i) / per_supply, xi, yi);
        stft.push(times[i], xi, yi);
    }
    let mut orders = tracker.finish();
    // A missing axis is no signal: NaN, written as empty cells and left out of the figures.
    for (axis, present) in [x.is_some(), y.is_some()].into_iter().enumerate() {
        if !present {
            for r in &mut orders.rows {
                for v in &mut r.values {
                    v[axis] = crate::analysis::orders::OrderValue {
                        amplitude: f64::NAN,
                        phase_deg: f64::NAN,
                    };
                }
            }
            orders.spectrum[axis].iter_mut().for_each(|a| *a = f64::NAN);
        }
    }
    let mut spectrogram = stft.finish();
    for (axis, present) in [x.is_some(), y.is_some()].into_iter().enumerate() {
        if !present {
            spectrogram.amplitudes[axis]
                .iter_mut()
                .flatten()
                .for_each(|a| *a = f32::NAN);
        }
    }
    Ok(NonstationaryAnalysis {
        path,
        sample_rate_hz: rate,
        angle_source: source,
        axes: [x.is_some(), y.is_some()],
        orders,
        spectrogram,
    })
}

/// `analyze --nonstationary --out DIR`: `nonstationary.json`, `orders.csv`,
/// `order_spectrum.csv`, and the Bode, polar, order and spectrogram figures.
pub fn write_nonstationary(
    dir: &std::path::Path,
    a: &NonstationaryAnalysis,
) -> Result<Vec<std::path::PathBuf>, Error> {
    let name = std::path::Path::new(&a.path)
        .file_name()
        .map_or_else(|| a.path.clone(), |n| n.to_string_lossy().into_owned());
    let mut written = crate::output::write_orders(dir, &a.orders, &name)?;
    written.extend(crate::output::write_spectrogram(
        dir,
        &a.spectrogram,
        &name,
    )?);
    let json = dir.join("nonstationary.json");
    crate::output::write_json(&json, &report(a))?;
    written.push(json);
    crate::output::remove_stale(dir, &written)?;
    Ok(written)
}

/// The scalars of the analysis, for `--json` and `nonstationary.json`.
pub fn report(a: &NonstationaryAnalysis) -> serde_json::Value {
    let rows = &a.orders.rows;
    serde_json::json!({
        "path": a.path,
        "sample_rate_hz": a.sample_rate_hz,
        "angle_source": a.angle_source,
        "axes": { "x": a.axes[0], "y": a.axes[1] },
        "revolutions_per_block": a.orders.settings.revolutions_per_block,
        "orders": a.orders.settings.orders,
        "blocks": rows.len(),
        "peak_1x": peak_1x(a),
        "speed_rpm": {
            "first": rows.first().map(|r| r.speed_rpm),
            "last": rows.last().map(|r| r.speed_rpm),
        },
        "stft": a.spectrogram.settings,
    })
}

/// Each present axis's largest 1× amplitude (µm) with its speed (rpm) and time (s).
fn peak_1x(a: &NonstationaryAnalysis) -> serde_json::Value {
    let mut peaks = serde_json::Map::new();
    for (axis, name) in [(0, "x"), (1, "y")] {
        if !a.axes[axis] {
            continue;
        }
        if let Some(best) = a.orders.rows.iter().max_by(|p, q| {
            p.values[0][axis]
                .amplitude
                .total_cmp(&q.values[0][axis].amplitude)
        }) {
            peaks.insert(
                name.into(),
                serde_json::json!({
                    "amplitude_um": best.values[0][axis].amplitude * 1e6,
                    "speed_rpm": best.speed_rpm,
                    "t_s": best.t_s,
                }),
            );
        }
    }
    serde_json::Value::Object(peaks)
}
