//! The study's tables (tables/*.csv and the report).

use super::interaction::Interaction;
use super::orbit::measure;
use super::{
    all_lines_y, speeds, temperatures_c, tracked_lines, Quantity, StudyData, SweepPart, Table,
    ALL_CASES, MECHANISM_SPEED_RPM, TEMPERATURE_SPEEDS_RPM,
};
use crate::analysis::summary::SolverSummary;
use crate::config::Case;
use crate::sweep::Column;
use crate::sweep::{PointRecord, SweepOutcome};

/// A number for a table: five decimals, or four significant digits below 0.01.
pub(super) fn fmt(v: Option<f64>) -> String {
    match v {
        None => "—".into(),
        Some(v) if v != 0.0 && v.abs() < 0.01 => format!("{v:.3e}"),
        Some(v) => format!("{v:.5}"),
    }
}

/// The quantities of the line tables: every tracked line, with B after 2fs.
pub(super) fn line_quantities(tracked: &[String]) -> Vec<(String, Quantity)> {
    let mut out = Vec::new();
    for name in tracked {
        out.push((format!("{name}_y_um"), Quantity::LineY(name.clone())));
        if name == "2fs" {
            out.push(("B_y_um".into(), Quantity::BandY));
        }
    }
    out
}

fn owned(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// The study's tables, without the solver's.
pub(crate) fn tables(data: &StudyData, interactions: &[Interaction]) -> Vec<Table> {
    let tracked = tracked_lines(data.records);
    let quantities = line_quantities(&tracked);
    // "—" for a point that failed; empty for a line the point's spectrum does not hold.
    let values = |r: Option<&PointRecord>| -> Vec<String> {
        quantities
            .iter()
            .map(|(_, q)| match r {
                None => fmt(None),
                Some(r) => q.of(r).map_or_else(String::new, |v| fmt(Some(v))),
            })
            .collect()
    };
    let mut header = owned(&["case", "speed_rpm"]);
    header.extend(quantities.iter().map(|(n, _)| n.clone()));
    let mut rows = Vec::new();
    for case in ALL_CASES {
        for n in speeds() {
            let mut row = vec![case.to_string(), format!("{n}")];
            row.extend(values(data.get(SweepPart::Speed, case, n, None)));
            rows.push(row);
        }
    }
    let lines_vs_speed = Table {
        name: "lines_vs_speed".into(),
        title: "Tracked lines in y versus speed (prescribed temperatures): fr, 2fr, 2fs, B, the \
                varying-compliance lines and every line that reaches 10 % of its point's largest \
                (empty: no such line above the line search's threshold at that point)"
            .into(),
        header,
        rows,
    };

    let mut header = owned(&["case", "speed_rpm", "temperature_c"]);
    header.extend(quantities.iter().map(|(n, _)| n.clone()));
    let mut rows = Vec::new();
    for case in ALL_CASES {
        for n in TEMPERATURE_SPEEDS_RPM {
            for t in temperatures_c() {
                let mut row = vec![case.to_string(), format!("{n}"), format!("{t}")];
                row.extend(values(data.get(SweepPart::Temperature, case, n, Some(t))));
                rows.push(row);
            }
        }
    }
    let lines_vs_temperature = Table {
        name: "lines_vs_temperature".into(),
        title: "Tracked lines in y versus temperature (bearing and core at the same temperature)"
            .into(),
        header,
        rows,
    };

    vec![
        lines_vs_speed,
        lines_vs_temperature,
        line_frequencies(data, &tracked),
        ymax_vs_temperature(data),
        interaction_table(interactions),
        source_comparison(data),
        computed_thermal(data),
        heating_mechanism(data),
        orbit_shapes(data),
    ]
}

/// Each tracked line's frequency at each speed (from whichever case holds it there).
fn line_frequencies(data: &StudyData, tracked: &[String]) -> Table {
    let mut header = owned(&["speed_rpm"]);
    header.extend(tracked.iter().map(|n| format!("{n}_hz")));
    let rows = speeds()
        .into_iter()
        .map(|n| {
            let mut row = vec![format!("{n}")];
            let records: Vec<&PointRecord> = ALL_CASES
                .iter()
                .filter_map(|&c| data.get(SweepPart::Speed, c, n, None))
                .collect();
            for name in tracked {
                let named = records.iter().find_map(|r| {
                    let op = &r.summary.as_ref()?.operating_point;
                    crate::analysis::named_frequencies(
                        op.rotor_hz,
                        op.supply_hz,
                        op.cage_hz,
                        op.ball_pass_hz,
                        op.pole_pairs,
                    )
                    .into_iter()
                    .find(|f| f.name == name)
                    .map(|f| f.hz)
                });
                // An identified line: its combination (from any point that holds it) at this
                // speed's base frequencies.
                let identified = || {
                    let combination = data.records.iter().find_map(|r| {
                        r.plot
                            .as_ref()?
                            .identified
                            .iter()
                            .find(|l| &l.name == name)?
                            .combination
                    })?;
                    let r = records.first()?;
                    let basis = crate::analysis::lines::LineBasis {
                        rotor_hz: r.value(Column::RotorHz)?,
                        supply_hz: r.value(Column::SupplyHz)?,
                        ball_pass_hz: r.value(Column::BallPassHz)?,
                        cage_hz: r.value(Column::CageHz)?,
                        pole_pairs: r.summary.as_ref()?.operating_point.pole_pairs,
                    };
                    Some(combination.hz(&basis))
                };
                row.push(fmt(named.or_else(identified)));
            }
            row
        })
        .collect();
    Table {
        name: "line_frequencies".into(),
        title: "Frequency of each tracked line at each speed, Hz".into(),
        header,
        rows,
    }
}

fn ymax_vs_temperature(data: &StudyData) -> Table {
    let mut header = owned(&["speed_rpm", "temperature_c"]);
    header.extend(ALL_CASES.iter().map(|c| format!("{c} y_max_abs_um")));
    let q = Quantity::Column(Column::YMaxAbsUm);
    let mut rows = Vec::new();
    for n in TEMPERATURE_SPEEDS_RPM {
        for t in temperatures_c() {
            let mut row = vec![format!("{n}"), format!("{t}")];
            row.extend(ALL_CASES.iter().map(|&c| {
                fmt(data
                    .get(SweepPart::Temperature, c, n, Some(t))
                    .and_then(|r| q.of(r)))
            }));
            rows.push(row);
        }
    }
    Table {
        name: "ymax_vs_temperature".into(),
        title: "Maximum Y amplitude (max |y|) versus temperature".into(),
        header,
        rows,
    }
}

fn interaction_table(interactions: &[Interaction]) -> Table {
    Table {
        name: "interaction".into(),
        title: "Interaction signal coupled − (ump-only + nbb-only − linear): what coupling adds \
                to superposition"
            .into(),
        header: owned(&[
            "part",
            "speed_rpm",
            "temperature_c",
            "rms_y_um",
            "pp_y_um",
            "rms_x_um",
            "pp_x_um",
            "coupled_rms_y_um",
            "fr_y_um",
            "B_y_um",
            "largest_lines_y_um",
        ]),
        rows: interactions
            .iter()
            .map(|i| {
                let lines = i
                    .largest_lines
                    .iter()
                    .map(|l| format!("{} {}", l.name, fmt(Some(l.y_um.unwrap_or(0.0)))))
                    .collect::<Vec<_>>()
                    .join("; ");
                vec![
                    i.part.name().to_string(),
                    format!("{}", i.speed_rpm),
                    i.temperature_c.map_or_else(String::new, |t| format!("{t}")),
                    fmt(Some(i.rms_y_um)),
                    fmt(Some(i.pp_y_um)),
                    fmt(Some(i.rms_x_um)),
                    fmt(Some(i.pp_x_um)),
                    fmt(Some(i.coupled_rms_y_um)),
                    fmt(Some(i.fr_y_um)),
                    fmt(Some(i.band_y_um)),
                    lines,
                ]
            })
            .collect(),
    }
}

/// The source study's own comparison: coupled max |y| against ump-only + nbb-only.
fn source_comparison(data: &StudyData) -> Table {
    let mut rows = Vec::new();
    let mut add = |part: SweepPart, n: f64, t: Option<f64>| {
        let y = |c: Case| {
            data.get(part, c, n, t)
                .and_then(|r| r.value(Column::YMaxAbsUm))
        };
        let (c, u, b) = (y(Case::Coupled), y(Case::UmpOnly), y(Case::NbbOnly));
        let sum = u.zip(b).map(|(u, b)| u + b);
        rows.push(vec![
            part.name().to_string(),
            format!("{n}"),
            t.map_or_else(String::new, |t| format!("{t}")),
            fmt(c),
            fmt(u),
            fmt(b),
            fmt(sum),
            fmt(c.zip(sum).map(|(c, s)| c - s)),
        ]);
    };
    for n in speeds() {
        add(SweepPart::Speed, n, None);
    }
    for n in TEMPERATURE_SPEEDS_RPM {
        for t in temperatures_c() {
            add(SweepPart::Temperature, n, Some(t));
        }
    }
    Table {
        name: "source_comparison".into(),
        title: "The source study's comparison: coupled max |y| against ump-only + nbb-only max |y|"
            .into(),
        header: owned(&[
            "part",
            "speed_rpm",
            "temperature_c",
            "coupled_y_max_abs_um",
            "ump-only_y_max_abs_um",
            "nbb-only_y_max_abs_um",
            "sum_of_single_cases_um",
            "coupled_minus_sum_um",
        ]),
        rows,
    }
}

/// The columns of the computed-thermal table and figure.
pub(super) const THERMAL_COLUMNS: [Column; 7] = [
    Column::BearingTemperatureC,
    Column::CoreTemperatureC,
    Column::BearingHeatW,
    Column::ClearancePerSideUm,
    Column::AirGapMm,
    Column::FrYUm,
    Column::YMaxAbsUm,
];

fn computed_thermal(data: &StudyData) -> Table {
    let mut header = owned(&["speed_rpm"]);
    header.extend(THERMAL_COLUMNS.iter().map(|c| c.name().to_string()));
    Table {
        name: "computed_thermal_vs_speed".into(),
        title: "Computed thermal state versus speed (coupled case, thermal.mode = \"computed\")"
            .into(),
        header,
        rows: speeds()
            .into_iter()
            .map(|n| {
                let r = data.get(SweepPart::ComputedThermal, Case::Coupled, n, None);
                let mut row = vec![format!("{n}")];
                row.extend(
                    THERMAL_COLUMNS
                        .iter()
                        .map(|&c| fmt(r.and_then(|r| r.value(c)))),
                );
                row
            })
            .collect(),
    }
}

/// The three heating parts at the mechanism speed: which temperature drives fr and max |y|.
pub(super) const MECHANISM_PARTS: [(SweepPart, &str); 3] = [
    (SweepPart::Temperature, "both"),
    (SweepPart::CoreHeated, "core"),
    (SweepPart::BearingHeated, "bearing"),
];

fn heating_mechanism(data: &StudyData) -> Table {
    let mut header = owned(&["temperature_c"]);
    for (_, which) in MECHANISM_PARTS {
        header.push(format!("{which}: fr_y_um"));
        header.push(format!("{which}: y_max_abs_um"));
    }
    Table {
        name: "heating_mechanism".into(),
        title: format!(
            "Coupled case at {MECHANISM_SPEED_RPM} rpm: bearing and core heated together, the \
             core alone, the bearing alone"
        ),
        header,
        rows: temperatures_c()
            .into_iter()
            .map(|t| {
                let mut row = vec![format!("{t}")];
                for (part, _) in MECHANISM_PARTS {
                    let r = data.get(part, Case::Coupled, MECHANISM_SPEED_RPM, Some(t));
                    row.push(fmt(r.and_then(|r| r.value(Column::FrYUm))));
                    row.push(fmt(r.and_then(|r| r.value(Column::YMaxAbsUm))));
                }
                row
            })
            .collect(),
    }
}

fn orbit_shapes(data: &StudyData) -> Table {
    let mut rows = Vec::new();
    for r in data.records {
        let Some(plot) = &r.plot else { continue };
        let Some(m) = measure(&plot.orbit_x_um, &plot.orbit_y_um) else {
            continue;
        };
        let p = &r.point;
        let largest = all_lines_y(r)
            .first()
            .map_or_else(String::new, |l| l.0.clone());
        rows.push(vec![
            p.part.name().to_string(),
            p.case.to_string(),
            p.speed_rpm.map_or_else(String::new, |n| format!("{n}")),
            p.bearing_temperature_c
                .or(p.core_temperature_c)
                .map_or_else(String::new, |t| format!("{t}")),
            serde_json::to_value(m.shape)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default(),
            format!("{:.3}", m.axis_ratio),
            format!("{:.3}", m.coverage),
            format!("{:.3}", m.hole),
            fmt(Some(m.rms_radius_um)),
            largest,
        ]);
    }
    Table {
        name: "orbit_shapes".into(),
        title: "Orbit shape of every point (last 2,048 samples): circle, ring, crescent or filled"
            .into(),
        header: owned(&[
            "part",
            "case",
            "speed_rpm",
            "temperature_c",
            "shape",
            "axis_ratio",
            "coverage",
            "hole",
            "rms_radius_um",
            "largest_line",
        ]),
        rows,
    }
}

/// Per-point solver statistics for the report.
pub(crate) fn solver_table(sweep: &SweepOutcome) -> Table {
    Table {
        name: "solver".into(),
        title: "Solver statistics per point".into(),
        header: owned(&[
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
        ]),
        rows: sweep
            .records
            .iter()
            .map(|r| {
                let p = &r.point;
                let solver = r.summary.as_ref().map(|s| &s.solver);
                let count = |f: fn(&SolverSummary) -> u64| {
                    solver.map_or_else(String::new, |s| f(s).to_string())
                };
                vec![
                    p.index.to_string(),
                    p.part.name().to_string(),
                    p.case.to_string(),
                    p.speed_rpm.map_or_else(String::new, |n| n.to_string()),
                    p.bearing_temperature_c
                        .or(r.value(Column::BearingTemperatureC))
                        .map_or_else(String::new, |t| t.to_string()),
                    count(|s| s.steps),
                    count(|s| s.rejected_steps),
                    count(|s| s.force_evaluations),
                    r.value(Column::NewtonIterationsMean)
                        .map_or_else(String::new, |v| format!("{v:.3}")),
                    count(|s| u64::from(s.newton_iterations_max)),
                    r.value(Column::WallS)
                        .map_or_else(String::new, |v| format!("{v:.3}")),
                    r.error.clone().unwrap_or_default(),
                ]
            })
            .collect(),
    }
}
