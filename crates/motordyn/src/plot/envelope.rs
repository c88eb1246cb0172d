//! Figures of an envelope analysis (docs/model.md §7.6): the squared-envelope spectrum with the
//! fault frequencies marked, and the kurtogram.

use plotters::prelude::*;

use super::{render, PlotError, PlotResult};
use crate::analysis::diagnosis::{Condition, EnvelopeAnalysis, HARMONICS};
use crate::analysis::envelope::Kurtogram;
use crate::analysis::Quantity;

fn colour(kind: Condition) -> RGBColor {
    match kind {
        Condition::OuterRace => RGBColor(200, 30, 30),
        Condition::InnerRace => RGBColor(30, 130, 30),
        Condition::Ball => RGBColor(150, 60, 200),
        Condition::Healthy => BLACK,
    }
}

/// The squared-envelope spectrum of `e`, a signal of `quantity` (in µm² or N²), up to the
/// highest marked harmonic, each defect site's harmonics marked in its colour.
pub fn envelope_spectrum_svg(e: &EnvelopeAnalysis, quantity: Quantity, title: &str) -> PlotResult {
    let (_, per_si) = quantity.squared_unit();
    let s = &e.spectrum;
    if s.amplitude.iter().any(|a| !a.is_finite()) {
        return Err(PlotError::Data(
            "the envelope spectrum holds a value that is not finite".into(),
        ));
    }
    let highest = e
        .faults
        .iter()
        .map(|f| f.fault_hz * f64::from(HARMONICS))
        .fold(0.0, f64::max);
    let f_max = (1.1 * highest)
        .min(s.frequency_hz.last().copied().unwrap_or(1.0))
        .max(1e-3);
    let points: Vec<(f64, f64)> = s
        .frequency_hz
        .iter()
        .zip(&s.amplitude)
        .skip(1)
        .take_while(|(&f, _)| f <= f_max)
        .map(|(&f, &a)| (f, a * per_si))
        .collect();
    let peak = points.iter().fold(0.0_f64, |m, p| m.max(p.1)).max(1e-18);
    render(|root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..f_max, 0.0..1.15 * peak)?;
        chart
            .configure_mesh()
            .x_desc("frequency f (Hz)")
            .y_desc(format!("squared envelope ({})", quantity.squared_label()))
            .draw()?;
        chart.draw_series(LineSeries::new(points.iter().copied(), &BLUE))?;
        for f in &e.faults {
            let c = colour(f.kind);
            chart
                .draw_series((1..=HARMONICS).map(|h| {
                    let x = f.fault_hz * f64::from(h);
                    PathElement::new(vec![(x, 0.0), (x, 1.1 * peak)], c.mix(0.5))
                }))?
                .label(format!("{} {:.1} Hz", f.kind, f.fault_hz))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}

/// The kurtogram: one row per level, each band coloured by its spectral kurtosis (clipped at
/// 0), the chosen band outlined.
pub fn kurtogram_svg(k: &Kurtogram, title: &str) -> PlotResult {
    let levels = k.levels.len().max(1) as f64;
    let f_max = k
        .levels
        .first()
        .and_then(|l| l.bands.last())
        .map_or(1.0, |(b, _)| b.hi_hz)
        .max(1e-3);
    let top = k
        .levels
        .iter()
        .flat_map(|l| l.bands.iter().map(|b| b.1))
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max)
        .max(1e-9);
    render(|root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..f_max, 0.0..levels)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("frequency f (Hz)")
            .y_desc("level k (2^k bands)")
            .y_labels(k.levels.len().max(2))
            .draw()?;
        for l in &k.levels {
            let y = f64::from(l.level);
            chart.draw_series(l.bands.iter().map(|(b, v)| {
                let share = (v.max(0.0) / top).clamp(0.0, 1.0);
                let c = ViridisRGB::get_color(share);
                Rectangle::new([(b.lo_hz, y), (b.hi_hz, y + 1.0)], c.filled())
            }))?;
        }
        if let Some(l) = k
            .levels
            .iter()
            .find(|l| l.bands.iter().any(|(b, _)| *b == k.band))
        {
            let y = f64::from(l.level);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(k.band.lo_hz, y), (k.band.hi_hz, y + 1.0)],
                RED.stroke_width(3),
            )))?;
        }
        Ok(())
    })
}
