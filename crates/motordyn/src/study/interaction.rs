//! The interaction of the pull and the bearing, on the time histories (docs/study.md):
//! coupled − (ump-only + nbb-only − linear). Each single case holds the unbalance response of the
//! linear rotor once, so the sum of the two single cases counts it twice; subtracting the linear
//! case leaves what superposition would predict, and the interaction is what coupling adds.

use rayon::prelude::*;
use serde::Serialize;
use std::sync::Arc;

use super::{StudyData, SweepPart, TEMPERATURE_SPEEDS_RPM};
use crate::analysis::lines::{Line, LineBasis};
use crate::analysis::record::{analyze_record, AnalysisSettings, Displacements};
use crate::config::{Case, Config, ConfigBuilder, Window};
use crate::error::Error;
use crate::sweep::{PointRecord, PointSummary, Trace};

/// The interaction signal at one speed and temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct Interaction {
    /// The study part.
    pub part: SweepPart,
    /// Rotor speed, in rpm.
    pub speed_rpm: f64,
    /// Prescribed temperature of balls and core, in °C (temperature part only).
    pub temperature_c: Option<f64>,
    /// RMS of the interaction in x about its mean, in µm.
    pub rms_x_um: f64,
    /// RMS of the interaction in y about its mean, in µm.
    pub rms_y_um: f64,
    /// Peak-to-peak of the interaction in x, in µm.
    pub pp_x_um: f64,
    /// Peak-to-peak of the interaction in y, in µm.
    pub pp_y_um: f64,
    /// RMS of the coupled response's y about its mean, for scale.
    pub coupled_rms_y_um: f64,
    /// fr amplitude of the interaction in y, in µm.
    pub fr_y_um: f64,
    /// B (2fr and 2fs in quadrature) of the interaction in y, in µm.
    pub band_y_um: f64,
    /// The interaction's five largest lines in y, named and identified.
    pub largest_lines: Vec<Line>,
}

fn rms_about_mean(v: &[f64]) -> f64 {
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt()
}

fn peak_to_peak(v: &[f64]) -> f64 {
    let (lo, hi) = crate::plot::min_max(v.iter().copied());
    hi - lo
}

/// The trace of a point: kept by the sweep, or (for a point resumed from disk) run again.
fn trace(base: &ConfigBuilder, r: &PointRecord) -> Result<Arc<Trace>, Error> {
    if let Some(t) = &r.trace {
        return Ok(t.clone());
    }
    let config = r.point.builder(base).build()?;
    Ok(Arc::new(Trace::of(&crate::run(&config)?.record)))
}

/// The interaction at every speed of the speed part and every point of the temperature part
/// where all four cases ran.
pub(crate) fn interactions(
    base: &ConfigBuilder,
    config: &Config,
    records: &[PointRecord],
) -> Result<Vec<Interaction>, Error> {
    let data = StudyData { records };
    let mut groups: Vec<(SweepPart, f64, Option<f64>)> = super::speeds()
        .into_iter()
        .map(|n| (SweepPart::Speed, n, None))
        .collect();
    for n in TEMPERATURE_SPEEDS_RPM {
        for t in super::temperatures_c() {
            groups.push((SweepPart::Temperature, n, Some(t)));
        }
    }
    let found: Vec<_> = groups
        .into_iter()
        .filter_map(|(part, n, t)| {
            let get = |c| data.get(part, c, n, t);
            Some((
                part,
                n,
                t,
                [
                    get(Case::Coupled)?,
                    get(Case::UmpOnly)?,
                    get(Case::NbbOnly)?,
                    get(Case::Linear)?,
                ],
            ))
        })
        .collect();
    found
        .par_iter()
        .map(|(part, n, t, four)| {
            let traces = four
                .iter()
                .map(|r| trace(base, r))
                .collect::<Result<Vec<_>, _>>()?;
            interaction(
                *part,
                *n,
                *t,
                four[0],
                &traces,
                config.solver.sample_rate_hz,
            )
        })
        .collect()
}

/// The interaction of the four traces [coupled, ump-only, nbb-only, linear] of one point.
fn interaction(
    part: SweepPart,
    speed_rpm: f64,
    temperature_c: Option<f64>,
    coupled: &PointRecord,
    traces: &[Arc<Trace>],
    sample_rate_hz: f64,
) -> Result<Interaction, Error> {
    let n = traces.iter().map(|t| t.x_m.len()).min().unwrap_or(0);
    let combine = |f: fn(&Trace) -> &[f64]| -> Vec<f64> {
        (0..n)
            .map(|i| f(&traces[0])[i] - (f(&traces[1])[i] + f(&traces[2])[i] - f(&traces[3])[i]))
            .collect()
    };
    let x = combine(|t| &t.x_m);
    let y = combine(|t| &t.y_m);
    // A point with a trace ran, so it has its summary; without one every figure is NaN.
    let summary = coupled.summary.as_ref();
    let v = |f: fn(&PointSummary) -> f64| summary.map_or(f64::NAN, f);
    let basis = LineBasis {
        rotor_hz: v(|s| s.operating_point.rotor_hz),
        supply_hz: v(|s| s.operating_point.supply_hz),
        ball_pass_hz: v(|s| s.operating_point.ball_pass_hz),
        cage_hz: v(|s| s.operating_point.cage_hz),
        pole_pairs: summary.map_or(0, |s| s.operating_point.pole_pairs),
    };
    let band = 5.0 * basis.supply_hz;
    let analysis = analyze_record(
        &Displacements::new(
            Some(&x),
            Some(&y),
            sample_rate_hz,
            v(|s| s.solver.first_sample_s),
        )?,
        &basis,
        &AnalysisSettings {
            window: Window::Rectangular,
            spectrum_max_hz: band,
            lines_max_hz: band,
            envelope: None,
        },
    );
    let y_of = |l: &Line| l.y_um.unwrap_or(0.0);
    let mut lines: Vec<Line> = analysis
        .components
        .iter()
        .filter(|c| c.is_fitted())
        .cloned()
        .collect();
    let named_y = |name: &str| lines.iter().find(|l| l.name == name).map_or(0.0, y_of);
    let (fr_y_um, band_y_um) = (named_y("fr"), named_y("2fr").hypot(named_y("2fs")));
    lines.extend(analysis.lines.iter().cloned());
    lines.sort_by(|a, b| y_of(b).total_cmp(&y_of(a)));
    lines.truncate(5);
    let um = |v: f64| 1e6 * v;
    Ok(Interaction {
        part,
        speed_rpm,
        temperature_c,
        rms_x_um: um(rms_about_mean(&x)),
        rms_y_um: um(rms_about_mean(&y)),
        pp_x_um: um(peak_to_peak(&x)),
        pp_y_um: um(peak_to_peak(&y)),
        coupled_rms_y_um: um(rms_about_mean(&traces[0].y_m[..n])),
        fr_y_um,
        band_y_um,
        largest_lines: lines,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_and_peak_to_peak_of_a_sine() {
        // A sine of amplitude 2 over whole periods: rms 2/√2, p-p 4, whatever its offset.
        let v: Vec<f64> = (0..1000)
            .map(|i| 5.0 + 2.0 * (std::f64::consts::TAU * i as f64 / 100.0).sin())
            .collect();
        assert!((rms_about_mean(&v) - 2.0_f64.sqrt()).abs() < 1e-9);
        assert!((peak_to_peak(&v) - 4.0).abs() < 1e-3);
    }
}
