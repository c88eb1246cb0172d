//! Figures of linear rotordynamics (docs/model.md §10.5): a mode's shape along the shaft (or its
//! orbit for the rigid rotor), and the Campbell diagram with the 1× and 2 f_s lines.

use plotters::prelude::*;

use super::{padded, render, PlotError, PlotResult};
use crate::modal::{Campbell, ModesReport, Whirl};

const FORWARD: RGBColor = RGBColor(30, 80, 200);
const BACKWARD: RGBColor = RGBColor(200, 40, 40);

const PLANAR: RGBColor = RGBColor(110, 110, 110);

fn whirl_colour(w: Whirl) -> RGBColor {
    match w {
        Whirl::Forward => FORWARD,
        Whirl::Backward => BACKWARD,
        Whirl::Planar => PLANAR,
    }
}

/// Mode `index` of `report`: Re and |·| of x̂ and ŷ along the shaft, or the orbit x = Re(x̂ e^{iθ}),
/// y = Re(ŷ e^{iθ}) of the one node of the rigid rotor.
pub fn mode_shape_svg(report: &ModesReport, index: usize) -> PlotResult {
    let mode = report
        .modes
        .get(index)
        .ok_or_else(|| PlotError::Data(format!("there is no mode {}", index + 1)))?;
    let title = format!(
        "Mode {}: {:.2} Hz, ζ = {:.4}, {} whirl — {} rotor, {:.0} rpm",
        index + 1,
        mode.frequency_hz,
        mode.damping_ratio,
        mode.whirl.name(),
        report.rotor_model,
        report.speed_rpm
    );
    if mode
        .shape
        .iter()
        .flatten()
        .any(|v| !v.re.is_finite() || !v.im.is_finite())
    {
        return Err(PlotError::Data("the mode shape is not finite".into()));
    }
    if mode.shape.len() == 1 {
        let [x, y] = mode.shape[0];
        let orbit: Vec<(f64, f64)> = (0..=120)
            .map(|i| {
                let theta = std::f64::consts::TAU * f64::from(i) / 120.0;
                let turn = num_complex::Complex64::from_polar(1.0, theta);
                ((x * turn).re, (y * turn).re)
            })
            .collect();
        return render(|root| {
            let mut chart = ChartBuilder::on(root)
                .caption(&title, ("sans-serif", 18))
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(-1.2..1.2, -1.2..1.2)?;
            chart
                .configure_mesh()
                .x_desc("x (normalised)")
                .y_desc("y (normalised)")
                .draw()?;
            chart.draw_series(LineSeries::new(
                orbit,
                whirl_colour(mode.whirl).stroke_width(2),
            ))?;
            Ok(())
        });
    }
    let z: Vec<f64> = report.node_positions_m.iter().map(|p| p * 1e3).collect();
    let (z0, z1) = (z[0], *z.last().unwrap_or(&1.0));
    let curves: [(&str, RGBColor, Vec<f64>); 4] = [
        (
            "Re x̂",
            FORWARD,
            mode.shape.iter().map(|s| s[0].re).collect(),
        ),
        (
            "Re ŷ",
            BACKWARD,
            mode.shape.iter().map(|s| s[1].re).collect(),
        ),
        (
            "|x̂|",
            RGBColor(120, 160, 240),
            mode.shape.iter().map(|s| s[0].norm()).collect(),
        ),
        (
            "|ŷ|",
            RGBColor(240, 150, 150),
            mode.shape.iter().map(|s| s[1].norm()).collect(),
        ),
    ];
    render(|root| {
        let mut chart = ChartBuilder::on(root)
            .caption(&title, ("sans-serif", 18))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(padded(z0, z1).0..padded(z0, z1).1, -1.15..1.15)?;
        chart
            .configure_mesh()
            .x_desc("axial position z (mm)")
            .y_desc("displacement (normalised)")
            .draw()?;
        for (label, colour, values) in curves {
            chart
                .draw_series(LineSeries::new(
                    z.iter().copied().zip(values),
                    colour.stroke_width(2),
                ))?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}

/// The Campbell diagram: each branch's frequency against speed, coloured by its whirl, with the
/// 1× and 2 f_s lines and the critical speeds marked.
pub fn campbell_svg(c: &Campbell) -> PlotResult {
    let (&lo, &hi) = match (c.speeds_rpm.first(), c.speeds_rpm.last()) {
        (Some(lo), Some(hi)) if hi > lo => (lo, hi),
        _ => {
            return Err(PlotError::Data(
                "the Campbell diagram needs two speeds".into(),
            ))
        }
    };
    let top = c
        .branches
        .iter()
        .flat_map(|b| b.frequency_hz.iter().copied())
        .filter(|f| f.is_finite())
        .fold(1.0, f64::max)
        * 1.1;
    let title = format!("Campbell diagram — {} rotor", c.rotor_model);
    render(|root| {
        let mut chart = ChartBuilder::on(root)
            .caption(&title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(lo..hi, 0.0..top)?;
        chart
            .configure_mesh()
            .x_desc("speed (rpm)")
            .y_desc("damped natural frequency (Hz)")
            .draw()?;
        for b in &c.branches {
            for (i, w) in c.speeds_rpm.windows(2).enumerate() {
                let (f0, f1) = (b.frequency_hz[i], b.frequency_hz[i + 1]);
                if f0.is_finite() && f1.is_finite() {
                    chart.draw_series(LineSeries::new(
                        [(w[0], f0), (w[1], f1)],
                        whirl_colour(b.whirl[i]).stroke_width(2),
                    ))?;
                }
            }
        }
        for (label, order, colour) in [
            ("1×", 1.0, BLACK),
            ("2 f_s", 2.0 * c.supply_per_rotor, RGBColor(120, 120, 120)),
        ] {
            chart
                .draw_series(LineSeries::new(
                    [(lo, order * lo / 60.0), (hi, order * hi / 60.0)],
                    colour,
                ))?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour));
        }
        for (label, colour) in [
            ("forward", FORWARD),
            ("backward", BACKWARD),
            ("planar", PLANAR),
        ] {
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2))
                });
        }
        chart.draw_series(
            c.critical_speeds
                .iter()
                .map(|k| Circle::new((k.speed_rpm, k.frequency_hz), 5, BLACK.stroke_width(2))),
        )?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}
