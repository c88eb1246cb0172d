//! The bearing diagnosis (docs/model.md §7.7): on synthetic impulse trains of known rate, on
//! simulated faulty and healthy records, and the integrator's step limit at a defect (§6).

use motordyn::analysis::diagnosis::{diagnose, Condition};
use motordyn::analysis::summary::FaultFrequencies;
use motordyn::analysis::Axis;
use motordyn::config::FaultKind;
use motordyn::model::bearing::{BearingGeometry, Defect};
use motordyn::Config;
use std::f64::consts::PI;

const RATE: f64 = 8192.0;

/// Fault frequencies of a bearing at f_r = 25 Hz with the 6205's ratios.
fn faults() -> (FaultFrequencies, f64) {
    let r = BearingGeometry::from_config(&Config::default().bearing)
        .unwrap()
        .fault_ratios();
    let f_r = 25.0;
    (
        FaultFrequencies {
            bpfo_hz: r.bpfo * f_r,
            bpfi_hz: r.bpfi * f_r,
            bsf_hz: r.bsf * f_r,
            ftf_hz: r.ftf * f_r,
        },
        f_r,
    )
}

/// Impacts at `rate_hz` ringing a 2 kHz resonance (decay 1.5 ms), plus a 25 Hz tone and white
/// noise of std `noise`: the textbook bearing-fault signal (Randall & Antoni 2011, §2).
fn impulse_train(rate_hz: f64, noise: f64, seed: u64) -> Vec<f64> {
    let mut rng = fastrand::Rng::with_seed(seed);
    let n = 1 << 15;
    let mut s: Vec<f64> = (0..n)
        .map(|i| 0.5 * (2.0 * PI * 25.0 * i as f64 / RATE).sin())
        .collect();
    if rate_hz > 0.0 {
        let mut t_k = 0.01;
        while t_k < n as f64 / RATE {
            for (i, v) in s.iter_mut().enumerate() {
                let dt = i as f64 / RATE - t_k;
                if (0.0..0.02).contains(&dt) {
                    *v += (-dt / 1.5e-3).exp() * (2.0 * PI * 2000.0 * dt).sin();
                }
            }
            t_k += 1.0 / rate_hz;
        }
    }
    for v in s.iter_mut() {
        let (u1, u2) = (rng.f64().max(1e-300), rng.f64());
        *v += noise * (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos();
    }
    s
}

#[test]
fn an_impulse_train_is_named_by_its_rate_and_noise_is_healthy() {
    let (f, f_r) = faults();
    for (rate, expected) in [
        (f.bpfo_hz, Condition::OuterRace),
        (f.bpfi_hz, Condition::InnerRace),
        (2.0 * f.bsf_hz, Condition::Ball),
        (0.0, Condition::Healthy),
    ] {
        for seed in 0..3 {
            let s = impulse_train(rate, 0.2, seed);
            let d = diagnose(&s, None, RATE, Axis::Y, &f, f_r, None).unwrap();
            assert_eq!(
                d.most_likely(),
                expected,
                "impacts at {rate} Hz, seed {seed}: {:?}",
                d.verdicts
            );
            // The kurtogram finds the resonance the impacts ring.
            if rate > 0.0 {
                let band = d.envelope.band;
                assert!(
                    band.lo_hz <= 2000.0 && 2000.0 <= band.hi_hz,
                    "{rate} Hz: {band:?}"
                );
            }
        }
    }
}

#[test]
fn a_given_band_without_the_resonance_sees_nothing() {
    let (f, f_r) = faults();
    let s = impulse_train(f.bpfi_hz, 0.2, 1);
    let band = motordyn::analysis::envelope::Band {
        lo_hz: 3000.0,
        hi_hz: 4000.0,
    };
    let d = diagnose(&s, None, RATE, Axis::Y, &f, f_r, Some(band)).unwrap();
    assert_eq!(d.most_likely(), Condition::Healthy, "{:?}", d.verdicts);
    assert_eq!(d.envelope.band, band);
}

fn record(kind: FaultKind, rpm: f64) -> (Vec<f64>, motordyn::run::RunResult) {
    let mut c = Config::default();
    c.set("fault.kind", kind.name()).unwrap();
    c.set("fault.width_mm", 0.356).unwrap();
    // The outer-race defect in the load zone: gravity pulls to -90°.
    if kind == FaultKind::OuterRace {
        c.set("fault.position_deg", -90.0).unwrap();
    }
    c.set("operating.speed_rpm", rpm).unwrap();
    c.set("rotor.unbalance_eccentricity_um", 10.0).unwrap();
    c.set("solver.samples", 16384).unwrap();
    let r = motordyn::run(&c).unwrap();
    (r.record.y.clone(), r)
}

#[test]
fn simulated_defects_are_told_apart_against_the_healthy_model() {
    let (healthy, h) = record(FaultKind::None, 1196.0);
    let op = &h.summary.operating_point;
    for kind in [
        FaultKind::OuterRace,
        FaultKind::InnerRace,
        FaultKind::Ball,
        FaultKind::None,
    ] {
        let (y, _) = record(kind, 1196.0);
        let d = diagnose(
            &y,
            Some(&healthy),
            2049.0,
            Axis::Y,
            &op.faults,
            op.rotor_hz,
            None,
        )
        .unwrap();
        assert_eq!(
            d.most_likely(),
            Condition::from(kind),
            "{kind:?}: {:?}",
            d.verdicts
        );
    }
}

#[test]
fn the_step_limit_never_steps_over_a_ball_entering_the_defect() {
    let g = BearingGeometry::from_config(&Config::default().bearing).unwrap();
    let omega = 2695.0 / 60.0 * 2.0 * PI;
    let cage = omega * g.cage_ratio();
    let balls = g.balls as usize;
    for kind in [FaultKind::OuterRace, FaultKind::InnerRace, FaultKind::Ball] {
        let mut c = Config::default();
        c.set("fault.kind", kind.name()).unwrap();
        c.set("fault.width_mm", 0.356).unwrap();
        let d = Defect::new(&c.fault, &g, omega, cage, 0.0).unwrap();
        let dt = 1e-7;
        let mut shortest = f64::INFINITY;
        let mut t = 0.0;
        while t < 0.05 {
            let limit = d.step_limit(t, balls);
            assert!(limit > 0.0);
            shortest = shortest.min(limit);
            // Sampled finely: a ball off the defect at t stays off it before t + limit, unless
            // the limit is the short one that resolves a crossing.
            if d.ball_drop(t, balls).is_none() {
                let mut s = t;
                let mut entered = None;
                while s < t + limit {
                    if d.ball_drop(s, balls).is_some() {
                        entered = Some(s);
                        break;
                    }
                    s += dt;
                }
                if let Some(e) = entered {
                    assert!(
                        limit <= 1.01 * shortest_crossing(&d) && e - t <= limit,
                        "{kind:?} at {t}: entry at {e}, limit {limit}"
                    );
                }
            }
            t += 3.3e-5;
        }
        assert!(shortest < 1e-4, "{kind:?}: {shortest}");
    }
}

/// A quarter of the defect's crossing time, s.
fn shortest_crossing(d: &Defect) -> f64 {
    let radius = match d.site {
        motordyn::model::bearing::DefectSite::Outer => d.race_radii[1],
        motordyn::model::bearing::DefectSite::Inner => d.race_radii[0],
        motordyn::model::bearing::DefectSite::Ball => d.ball_radius,
    };
    0.5 * d.half_width / radius / d.angular_speed.abs()
}

#[test]
fn a_faulty_record_converges_in_the_tolerance() {
    // Tightening rtol tenfold changes y's peak-to-peak and the BPFI envelope line by < 0.2 %.
    let mut figures = Vec::new();
    for rtol in [1e-8, 1e-9] {
        let mut c = Config::default();
        c.set("fault.kind", "inner_race").unwrap();
        c.set("fault.width_mm", 0.356).unwrap();
        c.set("rotor.unbalance_eccentricity_um", 10.0).unwrap();
        c.set("solver.samples", 8192).unwrap();
        c.set("solver.rtol", rtol).unwrap();
        let r = motordyn::run(&c).unwrap();
        let op = &r.summary.operating_point;
        let d = diagnose(
            &r.record.y,
            None,
            2049.0,
            Axis::Y,
            &op.faults,
            op.rotor_hz,
            None,
        )
        .unwrap();
        let line = d.evidence[1].lines[0]
            .amplitude_um2
            .expect("a displacement's line");
        figures.push((r.analysis.response.y.unwrap().pp_um, line));
    }
    let change = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(change(figures[0].0, figures[1].0) < 2e-3, "{figures:?}");
    assert!(change(figures[0].1, figures[1].1) < 2e-3, "{figures:?}");
}

/// A record's forces on the bearing as the text of a CSV with the columns `t_s`, `fbx_<unit>`,
/// `fby_<unit>`, each force multiplied by `per_n`.
fn force_csv(r: &motordyn::run::RunResult, unit: &str, per_n: f64) -> Vec<u8> {
    let mut text = format!("t_s,fbx_{unit},fby_{unit}\n");
    for i in 0..r.record.t.len() {
        text.push_str(&format!(
            "{},{},{}\n",
            r.record.t[i],
            r.record.bearing_x[i] * per_n,
            r.record.bearing_y[i] * per_n
        ));
    }
    text.into_bytes()
}

fn sidecar(column: &str) -> motordyn::measured::Sidecar {
    motordyn::measured::Sidecar {
        speed_rpm: Some(2695.0),
        column: Some(column.into()),
        ..Default::default()
    }
}

/// At 2695 rpm a small defect's lines in the shaft's displacement are often within the
/// varying compliance's (docs/model.md §7.7); the force on the bearing, sampled at 12 kHz,
/// carries each impact. Read
/// from a CSV through `diagnose`'s own path, against a judging model that differs from the
/// record's rotor (10 µm against 11 µm unbalance, 10 µm against 11 µm play).
#[test]
fn the_force_on_the_bearing_names_each_defect_at_the_highest_speed() {
    use motordyn::measured::diagnose::{diagnose_record, DiagnoseOptions};
    let base = motordyn::ConfigBuilder::new()
        .with_set("rotor.unbalance_eccentricity_um=10")
        .unwrap()
        .with_set("solver.sample_rate_hz=12000")
        .unwrap();
    for kind in [
        FaultKind::None,
        FaultKind::OuterRace,
        FaultKind::InnerRace,
        FaultKind::Ball,
    ] {
        let mut c = Config::default();
        c.set("fault.kind", kind.name()).unwrap();
        c.set("fault.width_mm", 0.3).unwrap();
        if kind == FaultKind::OuterRace {
            c.set("fault.position_deg", -80.0).unwrap();
        }
        c.set("operating.speed_rpm", 2695.0).unwrap();
        c.set("rotor.unbalance_eccentricity_um", 11.0).unwrap();
        c.set("bearing.radial_clearance_um", 11.0).unwrap();
        c.set("solver.samples", 16384).unwrap();
        c.set("solver.sample_rate_hz", 12000.0).unwrap();
        let r = motordyn::run(&c).unwrap();
        let path = std::path::Path::new("force.csv");
        let record =
            motordyn::measured::parse(path, &force_csv(&r, "n", 1.0), &sidecar("fby_n")).unwrap();
        assert_eq!(record.quantity, motordyn::analysis::Quantity::Force);
        let d = diagnose_record(&record, &base, &DiagnoseOptions::default()).unwrap();
        assert_eq!(d.signal, motordyn::analysis::Quantity::Force);
        assert_eq!(
            d.diagnosis.most_likely(),
            Condition::from(kind),
            "{kind:?}: {:?}",
            d.diagnosis.verdicts
        );
    }
}

/// A force column is read in N from its unit, pairs fbx with fby, and is refused by the
/// displacement analysis, whose lines would be in N where it says µm.
#[test]
fn a_force_column_reads_in_newtons_and_only_the_diagnosis_takes_it() {
    let mut c = Config::default();
    c.set("solver.samples", 4096).unwrap();
    let r = motordyn::run(&c).unwrap();
    let path = std::path::Path::new("force.csv");
    let record =
        motordyn::measured::parse(path, &force_csv(&r, "kn", 1e-3), &sidecar("fby")).unwrap();
    let y = record.y.as_ref().unwrap();
    let x = record.x.as_ref().expect("fbx_kn pairs with fby_kn");
    for (got, want) in y.iter().zip(&r.record.bearing_y).take(100) {
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{got} {want}"
        );
    }
    assert!((x[7] - r.record.bearing_x[7]).abs() <= 1e-9 * r.record.bearing_x[7].abs().max(1.0));
    let horizontal =
        motordyn::measured::parse(path, &force_csv(&r, "kn", 1e-3), &sidecar("fbx_kn")).unwrap();
    assert_eq!(horizontal.analysed_axis(), Axis::X);
    let e = motordyn::measured::compare::analyze(&record, &c, None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`fby_kn`") && e.contains("force") && e.contains("diagnose"),
        "{e}"
    );
    // A force whose name gives no axis (the pull fuy, or fx), and a unit flag that contradicts
    // the name, are refused rather than guessed.
    let text = |header: &str| format!("t_s,{header}\n0,1.5\n0.001,2.5\n0.002,1.0\n").into_bytes();
    for (header, column, unit, names) in [
        ("fuy_n", "fuy_n", None, ["`fuy_n`", "fby"]),
        ("fx_n", "fx_n", None, ["`fx_n`", "fbx"]),
        ("fby_n", "fby_n", Some("um"), ["`fby_n`", "unit = um"]),
        ("y_um", "y", Some("mm"), ["`y_um`", "unit = mm"]),
    ] {
        let meta = motordyn::measured::Sidecar {
            unit: unit.map(String::from),
            ..sidecar(column)
        };
        let e = motordyn::measured::parse(path, &text(header), &meta)
            .unwrap_err()
            .to_string();
        assert!(names.iter().all(|n| e.contains(n)), "{header}: {e}");
    }
}

#[path = "support/held_out.rs"]
mod held_out;

/// The accuracy the diagnosis reaches on a held-out set (docs/model.md §7.7): the force on the
/// bearing at 12 kHz of a factory-balanced rotor, at the study's speeds, 64 records over the
/// four conditions. At least 95 % are right, and no healthy bearing is called faulty.
#[test]
fn diagnose_is_right_on_a_held_out_set_of_a_balanced_rotor() {
    let c = held_out::confusion(held_out::FORCE_12_KHZ, 10.0).unwrap();
    let (right, all) = c.right();
    assert_eq!(all, 64);
    assert!(right * 100 >= 95 * all, "{right}/{all}: {:?}", c.table);
    assert_eq!(
        c.table[0][0], 16,
        "healthy records called faulty: {:?}",
        c.table
    );
}
