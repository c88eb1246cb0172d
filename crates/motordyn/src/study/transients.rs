//! The study's transients (docs/model.md §11): the rig's VFD run-up over its speed range, and a
//! cold-start warm-up at the default speed, with their figures, a table of their figures, and
//! their tracked orders and thermal steps as CSV in `transients/`.

use std::path::Path;

use crate::config::Config;
use crate::error::Error;
use crate::plot::transient as plots;
use crate::study::{Figure, Table};
use crate::transient::{simulate, TransientResult, TransientSpec};

/// The rig's inverter range, Hz, and the run-up's duration, s.
const RUNUP: (f64, f64, f64) = (10.0, 45.0, 60.0);

/// The two transients, run side by side on the sweep's threads.
pub(crate) struct Transients {
    runup: TransientResult,
    warmup: TransientResult,
}

impl Transients {
    /// Simulate both for `config` (the study's motor at its operating point) on `threads`.
    pub(crate) fn run(config: &Config, threads: usize) -> Result<Self, Error> {
        let runup = TransientSpec::runup(RUNUP.0, RUNUP.1, RUNUP.2, false)?;
        let warmup = TransientSpec::warmup_from(config, None, None, true)?;
        let quiet = |spec: &TransientSpec| simulate(config, spec, &mut |_| Ok(()));
        let (a, b) = crate::sweep::thread_pool(threads.min(2))?
            .install(|| rayon::join(|| quiet(&runup), || quiet(&warmup)));
        Ok(Transients {
            runup: a?,
            warmup: b?,
        })
    }

    /// The figures: the run-up's Bode and polar plots of 1×, its tracked orders and its
    /// spectrogram of y, and the warm-up's course.
    pub(crate) fn figures(&self) -> Result<Vec<Figure>, crate::plot::PlotError> {
        let up = &self.runup;
        let title = format!("run-up {}-{} Hz in {} s", RUNUP.0, RUNUP.1, RUNUP.2);
        let names = self.warmup.orders.names();
        let warm_title = format!(
            "cold-start warm-up at {:.0} rpm",
            self.warmup.summary.start_speed_rpm
        );
        let figure = |name: &str, caption: &str, svg: String| Figure {
            name: name.into(),
            title: caption.into(),
            svg,
        };
        Ok(vec![
            figure(
                "runup_bode_1x",
                "Run-up: 1× amplitude and phase against speed",
                plots::bode_svg(&up.orders, &title)?,
            ),
            figure(
                "runup_polar_1x",
                "Run-up: 1× polar plot",
                plots::polar_svg(&up.orders, &title)?,
            ),
            figure(
                "runup_orders",
                "Run-up: 1×, 2× and f_vc against speed",
                plots::orders_svg(&up.orders, &title)?,
            ),
            figure(
                "runup_spectrogram_y",
                "Run-up: spectrogram of y",
                plots::spectrogram_svg(&up.spectrogram, 1, &title)?,
            ),
            figure(
                "warmup",
                "Warm-up: temperatures, clearance, air gap and the tracked lines",
                plots::warmup_svg(&self.warmup.thermal, &names, &warm_title)?,
            ),
        ])
    }

    /// The rows of the transients' table.
    fn rows(&self) -> Vec<Vec<String>> {
        let mut rows = Vec::new();
        let mut row = |what: &str, value: String, unit: &str| {
            rows.push(vec![what.to_string(), value, unit.to_string()]);
        };
        let up = &self.runup.summary;
        row(
            "run-up speed",
            format!("{:.1} → {:.1}", up.start_speed_rpm, up.end_speed_rpm),
            "rpm",
        );
        if let Some(crate::transient::AxisPeaks { x, y }) = up.peak_1x {
            row(
                "run-up 1× peak, x",
                format!("{:.4} at {:.0} rpm", x.amplitude_um, x.speed_rpm),
                "µm",
            );
            row(
                "run-up 1× peak, y",
                format!("{:.4} at {:.0} rpm", y.amplitude_um, y.speed_rpm),
                "µm",
            );
        }
        let rows_w = &self.warmup.thermal;
        if let (Some(first), Some(last)) = (rows_w.first(), rows_w.last()) {
            let w = &self.warmup.summary;
            row("warm-up speed", format!("{:.1}", w.start_speed_rpm), "rpm");
            row("warm-up duration", format!("{:.0}", w.duration_s), "s");
            for (what, a, b, unit, digits) in [
                (
                    "bearing temperature",
                    first.bearing_temperature_c,
                    last.bearing_temperature_c,
                    "°C",
                    3,
                ),
                (
                    "core temperature",
                    first.core_temperature_c,
                    last.core_temperature_c,
                    "°C",
                    3,
                ),
                (
                    "winding temperature",
                    first.winding_temperature_c,
                    last.winding_temperature_c,
                    "°C",
                    3,
                ),
                (
                    "clearance per side",
                    first.clearance_per_side_um,
                    last.clearance_per_side_um,
                    "µm",
                    4,
                ),
                ("air gap", first.air_gap_mm, last.air_gap_mm, "mm", 5),
                (
                    "friction heat per bearing",
                    first.friction_heat_w,
                    last.friction_heat_w,
                    "W",
                    4,
                ),
            ] {
                row(
                    &format!("warm-up {what}, first step → end"),
                    format!("{a:.digits$} → {b:.digits$}"),
                    unit,
                );
            }
            // The tracked lines from the first row that has them to the end.
            if let Some(start) = rows_w.iter().find(|r| !r.lines_um.is_empty()) {
                let names = ["1×", "2×", "f_vc"];
                for (i, name) in names.iter().enumerate() {
                    if let (Some(a), Some(b)) = (start.lines_um.get(i), last.lines_um.get(i)) {
                        row(
                            &format!("warm-up {name} y, t = {:.0} s → end", start.t_s),
                            format!("{:.4} → {:.4}", a[1], b[1]),
                            "µm",
                        );
                    }
                }
            }
        }
        rows
    }

    /// `transients/runup_orders.csv`, `runup_order_spectrum.csv` and the warm-up's
    /// `warmup_orders.csv`, `warmup_thermal.csv` under `out`.
    pub(crate) fn write(&self, out: &Path) -> Result<(), Error> {
        let dir = out.join("transients");
        for (prefix, result) in [("runup_", &self.runup), ("warmup_", &self.warmup)] {
            crate::output::write_orders_csv(&dir, prefix, &result.orders)?;
            if !result.thermal.is_empty() {
                crate::output::write_thermal_csv(&dir, prefix, result)?;
            }
        }
        Ok(())
    }
}

/// The table of the transients' figures, or of why they failed.
pub(crate) fn table(transients: &Result<Transients, Error>) -> Table {
    let rows = match transients {
        Ok(t) => t.rows(),
        Err(e) => vec![vec![
            "the transients failed".into(),
            e.to_string(),
            String::new(),
        ]],
    };
    Table {
        name: "transients".into(),
        title: "Transients: the run-up's 1× peak and the warm-up's drift".into(),
        header: vec!["quantity".into(), "value".into(), "unit".into()],
        rows,
    }
}
