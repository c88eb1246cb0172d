//! The study the model comes from: case 1, the eight speeds at room temperature; case 2, 30-50 °C
//! at 1196, 1795 and 2394 rpm; both for `ump-only`, `nbb-only` and `coupled`. One parallel sweep
//! runs every point, then the figures, the tables and `index.html` are written.

use std::path::Path;
use std::time::Instant;

use crate::config::{Case, ConfigBuilder};
use crate::error::Error;
use crate::output::write_atomic;
use crate::plots::study::{panels_svg, time_and_spectrum_svg, waterfall_svg, Panel, Series};
use crate::report;
use crate::sweep::{
    inclusive_range, run_sweep, speed_points, temperature_points, Heated, PointRecord, SpeedList,
    SweepOptions, SweepOutcome, SPEED_TABLE,
};

/// Speeds of the temperature part (case 2).
pub const TEMPERATURE_SPEEDS_RPM: [f64; 3] = [1196.0, 1795.0, 2394.0];
/// The study's three cases.
pub const CASES: [Case; 3] = [Case::UmpOnly, Case::NbbOnly, Case::Coupled];
/// Temperatures of case 2, °C.
pub fn temperatures_c() -> Vec<f64> {
    inclusive_range(30.0, 50.0, 2.0).expect("a valid fixed range")
}

/// Every point of the study: the speed part, then the temperature part.
pub fn study_points() -> Vec<crate::sweep::SweepPoint> {
    let mut points = speed_points(&SpeedList::study_table(), &CASES);
    let speeds = SpeedList::from_rpm(&TEMPERATURE_SPEEDS_RPM);
    let offset = points.len();
    points.extend(
        temperature_points(&temperatures_c(), Heated::Both, &speeds, &CASES)
            .into_iter()
            .map(|mut p| {
                p.index += offset;
                p
            }),
    );
    points
}

/// One figure of the report.
#[derive(Debug, Clone)]
pub struct Figure {
    pub name: String,
    pub title: String,
    pub svg: String,
}

/// One table of the report.
#[derive(Debug, Clone)]
pub struct Table {
    pub name: String,
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub fn csv(&self) -> Result<Vec<u8>, csv::Error> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&self.header)?;
        for r in &self.rows {
            w.write_record(r)?;
        }
        w.into_inner().map_err(|e| e.into_error().into())
    }
}

/// What a study run produced.
#[derive(Debug, Clone)]
pub struct StudyOutcome {
    pub points: usize,
    pub failed: usize,
    /// The whole study, sweep and report, s.
    pub wall_s: f64,
    /// The sweep alone, s.
    pub sweep_s: f64,
}

/// Run the study into `out`: `sweep.csv`, `figures/*.svg`, `tables/*.csv` and `index.html`.
pub fn run_study(
    base: &ConfigBuilder,
    out: &Path,
    options: &SweepOptions,
) -> Result<StudyOutcome, Error> {
    let started = Instant::now();
    let config = base.clone().build()?;
    let options = SweepOptions {
        plot_data: true,
        ..options.clone()
    };
    let sweep = run_sweep(base, &study_points(), out, &options)?;
    let figures = figures(&sweep.records).map_err(|e| Error::Output {
        path: out.display().to_string(),
        message: e.to_string(),
    })?;
    crate::output::create_dir(&out.join("figures"))?;
    crate::output::create_dir(&out.join("tables"))?;
    for f in &figures {
        write_atomic(
            &out.join("figures").join(format!("{}.svg", f.name)),
            f.svg.as_bytes(),
        )?;
    }
    let mut tables = tables(&sweep.records);
    tables.push(solver_table(&sweep));
    for t in &tables {
        let path = out.join("tables").join(format!("{}.csv", t.name));
        let bytes = t.csv().map_err(|e| Error::Output {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        write_atomic(&path, &bytes)?;
    }
    let html = report::index_html(&config, &sweep, &figures, &tables);
    write_atomic(&out.join("index.html"), html.as_bytes())?;
    Ok(StudyOutcome {
        points: sweep.records.len(),
        failed: sweep.failed,
        wall_s: started.elapsed().as_secs_f64(),
        sweep_s: sweep.wall_s,
    })
}

fn find<'a>(
    records: &'a [PointRecord],
    part: &str,
    case: Case,
    speed_rpm: f64,
    temperature_c: Option<f64>,
) -> Option<&'a PointRecord> {
    records.iter().find(|r| {
        let p = &r.point;
        p.part == part
            && p.case == case
            && p.speed_rpm == Some(speed_rpm)
            && p.bearing_temperature_c == temperature_c
    })
}

fn speeds() -> Vec<f64> {
    SPEED_TABLE.iter().map(|(_, n)| *n).collect()
}

/// A curve of `column` over the speed part for one case.
fn over_speed(records: &[PointRecord], case: Case, column: &str) -> Series {
    Series {
        case,
        label: case.name().into(),
        points: speeds()
            .into_iter()
            .filter_map(|n| Some((n, find(records, "speed", case, n, None)?.value(column)?)))
            .collect(),
    }
}

/// A curve of `column` over the temperature part at one speed for one case.
fn over_temperature(records: &[PointRecord], case: Case, speed: f64, column: &str) -> Series {
    Series {
        case,
        label: case.name().into(),
        points: temperatures_c()
            .into_iter()
            .filter_map(|t| {
                Some((
                    t,
                    find(records, "temperature", case, speed, Some(t))?.value(column)?,
                ))
            })
            .collect(),
    }
}

fn orbit(record: Option<&PointRecord>, case: Case) -> Option<Series> {
    let plot = record?.plot.as_ref()?;
    Some(Series {
        case,
        label: case.name().into(),
        points: plot
            .orbit_x_um
            .iter()
            .copied()
            .zip(plot.orbit_y_um.iter().copied())
            .collect(),
    })
}

fn panel(title: impl Into<String>, x_desc: &str, y_desc: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_desc: x_desc.into(),
        y_desc: y_desc.into(),
        series,
        orbit: false,
        markers: true,
    }
}

fn orbit_panel(title: impl Into<String>, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_desc: "x (µm)".into(),
        y_desc: "y (µm)".into(),
        series,
        orbit: true,
        markers: false,
    }
}

type PlotError = Box<dyn std::error::Error>;

/// The study's eight figures (figure 1 and the waterfall once per speed or case).
pub fn figures(records: &[PointRecord]) -> Result<Vec<Figure>, PlotError> {
    let mut out = Vec::new();
    let mut push = |name: String, title: String, svg: String| out.push(Figure { name, title, svg });
    for n in speeds() {
        if let Some(plot) =
            find(records, "speed", Case::Coupled, n, None).and_then(|r| r.plot.as_ref())
        {
            let title = format!("Figure 1 — coupled case at {n} rpm: y over the first second and its spectrum to 5 f_s");
            push(
                format!("fig1_time_spectrum_{n}rpm"),
                title.clone(),
                time_and_spectrum_svg(&title, plot)?,
            );
        }
    }
    let speed_axis = "speed (rpm)";
    let title = "Figure 2 — amplitudes of fr and fvc in y versus speed";
    let panels = [
        panel(
            "fr",
            speed_axis,
            "fr amplitude in y (µm)",
            CASES
                .iter()
                .map(|&c| over_speed(records, c, "fr_y_um"))
                .collect(),
        ),
        panel(
            "fvc",
            speed_axis,
            "fvc amplitude in y (µm)",
            CASES
                .iter()
                .map(|&c| over_speed(records, c, "fvc_y_um"))
                .collect(),
        ),
    ];
    push(
        "fig2_amplitudes_vs_speed".into(),
        title.into(),
        panels_svg(title, &panels, 2, (620, 440))?,
    );

    let title = "Figure 3 — orbits at every speed, the three cases overlaid";
    let panels: Vec<Panel> = speeds()
        .into_iter()
        .map(|n| {
            orbit_panel(
                format!("{n} rpm"),
                CASES
                    .iter()
                    .filter_map(|&c| orbit(find(records, "speed", c, n, None), c))
                    .collect(),
            )
        })
        .collect();
    push(
        "fig3_orbits_vs_speed".into(),
        title.into(),
        panels_svg(title, &panels, 4, (380, 360))?,
    );

    let title = "Figure 4 — maximum |y| versus speed";
    let panels = [panel(
        "max |y|",
        speed_axis,
        "max |y| (µm)",
        CASES
            .iter()
            .map(|&c| over_speed(records, c, "y_max_abs_um"))
            .collect(),
    )];
    push(
        "fig4_ymax_vs_speed".into(),
        title.into(),
        panels_svg(title, &panels, 1, (800, 480))?,
    );

    let title = "Figure 5 — maximum bearing force and magnetic pull in y versus speed";
    let panels = [
        panel(
            "bearing force",
            speed_axis,
            "max |F_by| (N)",
            CASES
                .iter()
                .map(|&c| over_speed(records, c, "bearing_y_max_n"))
                .collect(),
        ),
        panel(
            "magnetic pull",
            speed_axis,
            "max |F_uy| (N)",
            CASES
                .iter()
                .map(|&c| over_speed(records, c, "ump_y_max_n"))
                .collect(),
        ),
    ];
    push(
        "fig5_forces_vs_speed".into(),
        title.into(),
        panels_svg(title, &panels, 2, (620, 440))?,
    );

    let f_max = 5.0 * SPEED_TABLE.iter().map(|(f, _)| *f).fold(0.0, f64::max);
    for case in CASES {
        let spectra: Vec<(f64, &crate::sweep::PlotData)> = speeds()
            .into_iter()
            .filter_map(|n| Some((n, find(records, "speed", case, n, None)?.plot.as_ref()?)))
            .collect();
        let title = format!("Figure 6 — waterfall of the y spectrum over speed, {case} case");
        push(
            format!("fig6_waterfall_{case}"),
            title.clone(),
            waterfall_svg(&title, case, &spectra, f_max)?,
        );
    }

    let temp_axis = "temperature (°C)";
    let title = "Figure 7 — amplitudes of fr (top) and fvc (bottom) in y versus temperature";
    let mut panels = Vec::new();
    for (column, what) in [("fr_y_um", "fr"), ("fvc_y_um", "fvc")] {
        for n in TEMPERATURE_SPEEDS_RPM {
            let series = CASES
                .iter()
                .map(|&c| over_temperature(records, c, n, column))
                .collect();
            panels.push(panel(
                format!("{what} at {n} rpm"),
                temp_axis,
                &format!("{what} amplitude in y (µm)"),
                series,
            ));
        }
    }
    push(
        "fig7_amplitudes_vs_temperature".into(),
        title.into(),
        panels_svg(title, &panels, 3, (440, 380))?,
    );

    let title = "Figure 8a — orbits at 30, 40 and 50 °C (rows) and 1196, 1795, 2394 rpm (columns)";
    let mut panels = Vec::new();
    for t in [30.0, 40.0, 50.0] {
        for n in TEMPERATURE_SPEEDS_RPM {
            let series = CASES
                .iter()
                .filter_map(|&c| orbit(find(records, "temperature", c, n, Some(t)), c))
                .collect();
            panels.push(orbit_panel(format!("{n} rpm, {t} °C"), series));
        }
    }
    push(
        "fig8a_orbits_vs_temperature".into(),
        title.into(),
        panels_svg(title, &panels, 3, (400, 370))?,
    );
    let title = "Figure 8b — maximum |y| versus temperature";
    let panels: Vec<Panel> = TEMPERATURE_SPEEDS_RPM
        .iter()
        .map(|&n| {
            panel(
                format!("{n} rpm"),
                temp_axis,
                "max |y| (µm)",
                CASES
                    .iter()
                    .map(|&c| over_temperature(records, c, n, "y_max_abs_um"))
                    .collect(),
            )
        })
        .collect();
    push(
        "fig8b_ymax_vs_temperature".into(),
        title.into(),
        panels_svg(title, &panels, 3, (440, 380))?,
    );
    Ok(out)
}

fn fmt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), |v| format!("{v:.5}"))
}

/// A_coupled / (A_ump-only + A_nbb-only).
fn superposition_ratio(c: Option<f64>, u: Option<f64>, n: Option<f64>) -> Option<f64> {
    let (c, u, n) = (c?, u?, n?);
    (u + n > 0.0).then(|| c / (u + n))
}

/// The study's tables.
pub fn tables(records: &[PointRecord]) -> Vec<Table> {
    let per_case = |what: &str| {
        CASES
            .iter()
            .map(|c| format!("{c} {what}"))
            .collect::<Vec<_>>()
    };
    let mut header = vec!["speed_rpm".to_string()];
    header.extend(per_case("fr_y_um"));
    header.extend(per_case("fvc_y_um"));
    let rows = speeds()
        .into_iter()
        .map(|n| {
            let mut row = vec![format!("{n}")];
            for column in ["fr_y_um", "fvc_y_um"] {
                row.extend(CASES.iter().map(|&c| {
                    fmt(find(records, "speed", c, n, None).and_then(|r| r.value(column)))
                }));
            }
            row
        })
        .collect();
    let speed_amplitudes = Table {
        name: "amplitudes_vs_speed".into(),
        title: "fr and fvc amplitudes in y versus speed (room temperature)".into(),
        header,
        rows,
    };

    let temperature_rows = |columns: &[&str]| {
        let mut rows = Vec::new();
        for n in TEMPERATURE_SPEEDS_RPM {
            for t in temperatures_c() {
                let mut row = vec![format!("{n}"), format!("{t}")];
                for column in columns {
                    row.extend(CASES.iter().map(|&c| {
                        fmt(find(records, "temperature", c, n, Some(t))
                            .and_then(|r| r.value(column)))
                    }));
                }
                rows.push(row);
            }
        }
        rows
    };
    let mut header = vec!["speed_rpm".to_string(), "temperature_c".to_string()];
    header.extend(per_case("fr_y_um"));
    header.extend(per_case("fvc_y_um"));
    let temperature_amplitudes = Table {
        name: "amplitudes_vs_temperature".into(),
        title: "fr and fvc amplitudes in y versus temperature".into(),
        header,
        rows: temperature_rows(&["fr_y_um", "fvc_y_um"]),
    };
    let mut header = vec!["speed_rpm".to_string(), "temperature_c".to_string()];
    header.extend(per_case("y_max_abs_um"));
    let ymax = Table {
        name: "ymax_vs_temperature".into(),
        title: "maximum Y amplitude (max |y|) versus temperature".into(),
        header,
        rows: temperature_rows(&["y_max_abs_um"]),
    };

    let mut rows = Vec::new();
    let mut add = |part: &str, n: f64, t: Option<f64>| {
        let get =
            |c: Case, column: &str| find(records, part, c, n, t).and_then(|r| r.value(column));
        let temperature = t.or_else(|| get(Case::Coupled, "bearing_temperature_c"));
        let mut row = vec![part.to_string(), format!("{n}"), fmt(temperature)];
        for column in ["fr_y_um", "fvc_y_um", "y_pp_um"] {
            let ratio = superposition_ratio(
                get(Case::Coupled, column),
                get(Case::UmpOnly, column),
                get(Case::NbbOnly, column),
            );
            row.push(fmt(ratio));
        }
        rows.push(row);
    };
    for n in speeds() {
        add("speed", n, None);
    }
    for n in TEMPERATURE_SPEEDS_RPM {
        for t in temperatures_c() {
            add("temperature", n, Some(t));
        }
    }
    let superposition = Table {
        name: "superposition_ratio".into(),
        title: "A_coupled / (A_ump-only + A_nbb-only): 1 would mean that coupling is superposition"
            .into(),
        header: [
            "part",
            "speed_rpm",
            "temperature_c",
            "fr_ratio",
            "fvc_ratio",
            "y_pp_ratio",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    };
    vec![
        speed_amplitudes,
        temperature_amplitudes,
        ymax,
        superposition,
    ]
}

/// Per-point solver statistics for the report.
pub fn solver_table(sweep: &SweepOutcome) -> Table {
    Table {
        name: "solver".into(),
        title: "solver statistics per point".into(),
        header: [
            "index",
            "part",
            "case",
            "speed_rpm",
            "temperature_c",
            "steps",
            "rejected",
            "evaluations",
            "newton_mean",
            "newton_max",
            "wall_s",
            "error",
        ]
        .map(String::from)
        .to_vec(),
        rows: sweep
            .records
            .iter()
            .map(|r| {
                let p = &r.point;
                let v = |c: &str| r.value(c).map_or_else(String::new, |v| format!("{v}"));
                vec![
                    p.index.to_string(),
                    p.part.clone(),
                    p.case.to_string(),
                    p.speed_rpm.map_or_else(String::new, |n| n.to_string()),
                    p.bearing_temperature_c
                        .or(r.value("bearing_temperature_c"))
                        .map_or_else(String::new, |t| t.to_string()),
                    v("steps"),
                    v("rejected_steps"),
                    v("force_evaluations"),
                    r.value("newton_iterations_mean")
                        .map_or_else(String::new, |v| format!("{v:.3}")),
                    v("newton_iterations_max"),
                    r.value("wall_s")
                        .map_or_else(String::new, |v| format!("{v:.3}")),
                    r.error.clone().unwrap_or_default(),
                ]
            })
            .collect(),
    }
}
