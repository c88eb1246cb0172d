//! The study's figures: quantities versus speed or temperature per case, orbits, time histories
//! with spectra, and waterfalls. The three cases differ in colour, line style and marker.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{min_max, padded, render_sized, DrawResult, PlotResult};
use crate::config::Case;
use crate::sweep::PlotData;

/// Colour of a case; with [`draw_case_line`] also its dash pattern and marker.
pub fn case_color(case: Case) -> RGBColor {
    match case {
        Case::Coupled => RGBColor(20, 20, 20),
        Case::UmpOnly => RGBColor(31, 100, 200),
        Case::NbbOnly => RGBColor(210, 60, 40),
        Case::Linear => RGBColor(40, 150, 60),
    }
}

/// One curve of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    /// The case whose colour, dash pattern and marker the curve takes.
    pub case: Case,
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// A panel of curves.
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub series: Vec<Series>,
    /// Equal x and y scales (orbits).
    pub orbit: bool,
    /// Mark every point with the case's marker.
    pub markers: bool,
}

fn draw_case_line<DB: DrawingBackend>(
    chart: &mut ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    s: &Series,
    markers: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let color = case_color(s.case);
    let style = color.stroke_width(2);
    let pts = s.points.clone();
    let anno = match s.case {
        Case::Coupled | Case::Linear => chart.draw_series(LineSeries::new(pts.clone(), style))?,
        Case::UmpOnly => chart.draw_series(DashedLineSeries::new(pts.clone(), 9, 5, style))?,
        Case::NbbOnly => chart.draw_series(DashedLineSeries::new(pts.clone(), 3, 4, style))?,
    };
    anno.label(s.label.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2)));
    if markers {
        match s.case {
            Case::Coupled | Case::Linear => {
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
            }
            Case::UmpOnly => {
                chart.draw_series(
                    pts.iter()
                        .map(|&p| TriangleMarker::new(p, 4, color.filled())),
                )?;
            }
            Case::NbbOnly => {
                chart.draw_series(pts.iter().map(|&p| Cross::new(p, 4, color.stroke_width(2))))?;
            }
        }
    }
    Ok(())
}

fn draw_panel(area: &DrawingArea<SVGBackend, Shift>, panel: &Panel) -> DrawResult {
    let all = || panel.series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = min_max(all().map(|p| p.0));
    let (y0, y1) = min_max(all().map(|p| p.1));
    if !(x0.is_finite() && y0.is_finite()) {
        area.draw(&Text::new(
            format!("{}: no data", panel.title),
            (20, 20),
            ("sans-serif", 14),
        ))?;
        return Ok(());
    }
    let ((x0, x1), (y0, y1)) = if panel.orbit {
        let half = 0.55 * (x1 - x0).max(y1 - y0).max(1e-6);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        ((cx - half, cx + half), (cy - half, cy + half))
    } else {
        (padded(x0, x1), padded(y0.min(0.0), y1))
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_desc.as_str())
        .y_desc(panel.y_desc.as_str())
        .x_labels(6)
        .y_labels(6)
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    for s in &panel.series {
        draw_case_line(&mut chart, s, panel.markers)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .border_style(BLACK.mix(0.5))
        .background_style(WHITE.mix(0.85))
        .label_font(("sans-serif", 12))
        .draw()?;
    Ok(())
}

/// Panels in a grid of `cols` columns.
pub fn panels_svg(
    title: &str,
    panels: &[Panel],
    cols: usize,
    panel_size: (u32, u32),
) -> PlotResult {
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let size = (panel_size.0 * cols as u32, panel_size.1 * rows as u32 + 40);
    render_sized(size, |root| {
        let (top, body) = root.split_vertically(40);
        top.draw(&Text::new(title.to_string(), (12, 10), ("sans-serif", 20)))?;
        for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        Ok(())
    })
}

/// Figure 1 for one point: y over the first second above its spectrum to 5 f_s, lines marked.
pub fn time_and_spectrum_svg(title: &str, plot: &PlotData) -> PlotResult {
    render_sized((1000, 760), |root| {
        let (top, rest) = root.split_vertically(40);
        top.draw(&Text::new(title.to_string(), (12, 10), ("sans-serif", 20)))?;
        let (upper, lower) = rest.split_vertically(350);
        let (t0, t1) = min_max(plot.time_s.iter().copied());
        let (y0, y1) = min_max(plot.y_um.iter().copied());
        let (y0, y1) = padded(y0, y1);
        let mut chart = ChartBuilder::on(&upper)
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1.max(t0 + 1e-6), y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("time t (s)")
            .y_desc("y (µm)")
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        chart.draw_series(LineSeries::new(
            plot.time_s.iter().copied().zip(plot.y_um.iter().copied()),
            &BLUE,
        ))?;
        let f_max = plot.spectrum_hz.last().copied().unwrap_or(1.0).max(1e-3);
        let peak = plot
            .spectrum_y_um
            .iter()
            .skip(1)
            .fold(1e-9_f64, |m, &a| m.max(a));
        let mut chart = ChartBuilder::on(&lower)
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..f_max, 0.0..1.2 * peak)?;
        chart
            .configure_mesh()
            .x_desc("frequency f (Hz)")
            .y_desc("amplitude of y (µm)")
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        chart.draw_series(LineSeries::new(
            plot.spectrum_hz
                .iter()
                .copied()
                .zip(plot.spectrum_y_um.iter().copied()),
            &BLUE,
        ))?;
        let mut lines: Vec<&(String, f64)> =
            plot.lines.iter().filter(|(_, f)| *f < f_max).collect();
        lines.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (mut row, mut last) = (0usize, f64::NEG_INFINITY);
        for (name, f) in lines {
            row = if f - last < 0.04 * f_max { row + 1 } else { 0 };
            last = *f;
            let at = (1.15 - 0.06 * row as f64) * peak;
            chart.draw_series(DashedLineSeries::new(
                vec![(*f, 0.0), (*f, at - 0.02 * peak)],
                4,
                4,
                BLACK.mix(0.35).stroke_width(1),
            ))?;
            chart.draw_series(std::iter::once(Text::new(
                name.clone(),
                (*f, at),
                ("sans-serif", 12),
            )))?;
        }
        Ok(())
    })
}

/// A waterfall: the spectra of a speed sweep stacked by speed, each offset to its speed.
pub fn waterfall_svg(
    title: &str,
    case: Case,
    spectra: &[(f64, &PlotData)],
    f_max: f64,
) -> PlotResult {
    let peak = spectra
        .iter()
        .flat_map(|(_, p)| {
            p.spectrum_hz
                .iter()
                .zip(&p.spectrum_y_um)
                .filter(|(f, _)| **f > 0.5 && **f <= f_max)
                .map(|(_, a)| *a)
        })
        .fold(1e-9_f64, f64::max);
    let speeds: Vec<f64> = spectra.iter().map(|(n, _)| *n).collect();
    let spacing = speeds
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(f64::INFINITY, f64::min);
    let spacing = if spacing.is_finite() && spacing > 0.0 {
        spacing
    } else {
        300.0
    };
    let scale = 1.6 * spacing / peak;
    let (lo, hi) = min_max(speeds.iter().copied());
    render_sized((1000, 700), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..f_max, (lo - 0.3 * spacing)..(hi + 1.9 * spacing))?;
        chart
            .configure_mesh()
            .x_desc("frequency f (Hz)")
            .y_desc(format!(
                "speed (rpm); each trace: amplitude of y, {:.3} µm per 100 rpm",
                100.0 / scale
            ))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        let color = case_color(case);
        // Back (fast) traces first, so each nearer trace hides what lies behind it.
        for (speed, p) in spectra.iter().rev() {
            let trace = p
                .spectrum_hz
                .iter()
                .zip(&p.spectrum_y_um)
                .filter(|(f, _)| **f <= f_max)
                .map(|(f, a)| (*f, speed + scale * a));
            chart.draw_series(
                AreaSeries::new(trace.clone(), *speed, WHITE.mix(0.9))
                    .border_style(color.stroke_width(1)),
            )?;
        }
        Ok(())
    })
}
