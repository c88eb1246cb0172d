//! Localized bearing defects (docs/model.md §3.6): the drop's geometry against an independent
//! construction, the passes at the fault frequencies of §3.1, the force and its Jacobian, and
//! the envelope lines of simulated faulty records.

use motordyn::analysis::envelope::RecordSpectrum;
use motordyn::config::{FaultConfig, FaultKind};
use motordyn::model::bearing::{BallDrop, BearingGeometry, Defect, NbbBearing};
use motordyn::reference::central_difference_jacobian;
use motordyn::Config;
use std::f64::consts::PI;

fn fault(kind: FaultKind, width_mm: f64, depth_um: f64, position_deg: f64) -> FaultConfig {
    let mut c = Config::default();
    c.set("fault.kind", kind.name()).unwrap();
    c.set("fault.width_mm", width_mm).unwrap();
    c.set("fault.depth_um", depth_um).unwrap();
    c.set("fault.position_deg", position_deg).unwrap();
    c.fault
}

/// The default 6205 at 1196 rpm: (geometry, ω_r, ω_c).
fn bearing() -> (BearingGeometry, f64, f64) {
    let g = BearingGeometry::from_config(&Config::default().bearing).unwrap();
    let omega = 1196.0 / 60.0 * 2.0 * PI;
    let cage = omega * g.cage_ratio();
    (g, omega, cage)
}

#[test]
fn geometric_limit_matches_the_two_circle_construction() {
    // A ball of radius r resting on both edges of a defect of half-width c on a race of radius
    // R. Inner (convex) race: the ball centre sits at R cos β + √(r² - R² sin² β) from the race
    // centre, R sin β = c, against R + r at rest. Outer (concave): at R cos β - √(r² - c²),
    // against R - r.
    let (g, omega, cage) = bearing();
    let r = g.ball_diameter / 2.0;
    for width_mm in [0.2, 1.0, 3.0] {
        let c = width_mm * 1e-3 / 2.0;
        for kind in [FaultKind::InnerRace, FaultKind::OuterRace] {
            let d = Defect::new(&fault(kind, width_mm, 1e3, 0.0), &g, omega, cage, 0.0).unwrap();
            let (race, construction) = if kind == FaultKind::InnerRace {
                let big_r = g.pitch_diameter / 2.0 - r;
                let beta = (c / big_r).asin();
                let centre = big_r * beta.cos() + (r * r - c * c).sqrt();
                (big_r, big_r + r - centre)
            } else {
                let big_r = g.pitch_diameter / 2.0 + r;
                let beta = (c / big_r).asin();
                let centre = big_r * beta.cos() - (r * r - c * c).sqrt();
                (big_r, centre - (big_r - r))
            };
            let limit = d.geometric_limit();
            assert!(
                (limit / construction - 1.0).abs() < 1e-9,
                "{kind:?} {width_mm} mm on R = {race}: {limit} vs {construction}"
            );
        }
    }
}

/// Entries of a ball onto the defect over `seconds`, sampled every `dt`, and the largest drop.
fn passes(d: &Defect, balls: usize, seconds: f64, dt: f64) -> (usize, f64) {
    let (mut entries, mut was_on, mut deepest) = (0, false, 0.0_f64);
    for i in 0..(seconds / dt) as usize {
        let on = d.ball_drop(i as f64 * dt, balls);
        if on.is_some() && !was_on {
            entries += 1;
        }
        was_on = on.is_some();
        deepest = deepest.max(on.map_or(0.0, |b| b.drop));
    }
    (entries, deepest)
}

#[test]
fn balls_cross_each_defect_at_its_fault_frequency() {
    // Passes per second: N (f_c - 0) for a fixed outer race, N (f_r - f_c) for the inner race,
    // 2 × (spin relative to the cage) for a ball: BPFO, BPFI and 2 BSF of §3.1.
    let (g, omega, cage) = bearing();
    let f_r = omega / (2.0 * PI);
    let ratios = g.fault_ratios();
    let balls = g.balls as usize;
    let seconds = 2.0;
    for (kind, per_second) in [
        (FaultKind::OuterRace, ratios.bpfo * f_r),
        (FaultKind::InnerRace, ratios.bpfi * f_r),
        (FaultKind::Ball, 2.0 * ratios.bsf * f_r),
    ] {
        let d = Defect::new(&fault(kind, 1.0, 3.0, 10.0), &g, omega, cage, 0.3).unwrap();
        let (entries, deepest) = passes(&d, balls, seconds, 2e-6);
        let expected = per_second * seconds;
        assert!(
            (entries as f64 - expected).abs() <= 1.0,
            "{kind:?}: {entries} passes in {seconds} s, expected {expected:.1}"
        );
        // The 1 mm defect allows some 26-32 µm: the 3 µm depth caps it.
        assert!((deepest - 3e-6).abs() < 1e-12, "{kind:?}: {deepest}");
    }
}

#[test]
fn drop_is_zero_with_zero_slope_at_the_edges_and_deepest_in_the_middle() {
    let (g, omega, cage) = bearing();
    // Deep enough that the curvature limits it: the drop follows the ball across.
    let d = Defect::new(
        &fault(FaultKind::OuterRace, 1.0, 1e3, 0.0),
        &g,
        omega,
        cage,
        0.0,
    )
    .unwrap();
    // The defect is at angle 0 in space; ball 1 is on it at t = 0 and moves at ω_c.
    let race_radius = g.pitch_diameter / 2.0 + g.ball_diameter / 2.0;
    let crossing = 1e-3 / (race_radius * cage);
    let at = |t: f64| d.ball_drop(t, g.balls as usize).map_or(0.0, |b| b.drop);
    assert!((at(0.0) - d.geometric_limit()).abs() < 1e-15);
    assert_eq!(at(0.5001 * crossing), 0.0);
    assert_eq!(at(-0.5001 * crossing), 0.0);
    // Near an edge the drop grows as the square of the distance past it.
    let (a, b) = (at(0.49 * crossing), at(0.48 * crossing));
    assert!(a > 0.0 && (b / a - 4.0).abs() < 0.01, "{a} {b}");
}

#[test]
fn defect_force_and_its_jacobian() {
    // Two bearings of 9 balls, ball 1 on the defect of one of them.
    let (k_n, clearance) = (9.3e9, 2e-6);
    let b = NbbBearing::new(2, 9, k_n, clearance, 100.0, 0.0);
    let cage = [1.0, 0.0];
    let q = [9e-6, 1e-6];
    for drop in [1e-6, 5e-6, 20e-6] {
        let on = Some(BallDrop { ball: 0, drop });
        // By hand: ball 1 lies along +x, so its approach is q_x - γ0.
        let delta = q[0] - clearance;
        let healthy = b.force(q, cage);
        let with = b.force_with(q, cage, on);
        let expected_change = k_n * ((delta - drop).max(0.0).powf(1.5) - delta.powf(1.5));
        assert!(
            (with[0] - healthy[0] - expected_change).abs() < 1e-9 * healthy[0].abs(),
            "drop {drop}: {} vs {expected_change}",
            with[0] - healthy[0]
        );
        assert!((with[1] - healthy[1]).abs() < 1e-9 * healthy[0].abs());
        // The analytic Jacobian against central differences.
        let analytic = b.force_and_stiffness_with(q, cage, on).1;
        let numeric = central_difference_jacobian(|p| b.force_with(p, cage, on), q, 1e-11);
        for row in 0..2 {
            for col in 0..2 {
                let scale = analytic[0][0].abs();
                assert!(
                    (analytic[row][col] - numeric[row][col]).abs() < 1e-5 * scale,
                    "drop {drop}, [{row}][{col}]: {} vs {}",
                    analytic[row][col],
                    numeric[row][col]
                );
            }
        }
    }
}

/// The squared-envelope line of the simulated y record at the harmonics of `fault_hz`, in
/// the band the kurtogram picks: (amplitudes, bin offsets from the target).
fn envelope_lines(config: &Config, ratio: f64) -> (Vec<f64>, Vec<f64>) {
    let r = motordyn::run(config).unwrap();
    let f_r = r.summary.operating_point.rotor_hz;
    let g = BearingGeometry::from_config(&config.bearing)
        .unwrap()
        .fault_ratios();
    let spectrum = RecordSpectrum::of(&r.record.y, r.record.sample_rate_hz);
    // Bands wide enough to hold 3 BPFI and its f_r sidebands.
    let kurtogram = spectrum
        .kurtogram(5, 3.0 * g.bpfi * f_r + 2.0 * f_r)
        .unwrap();
    let ses = spectrum.squared_envelope_spectrum(kurtogram.band).unwrap();
    let lines = ses.fault_lines(ratio * f_r, 3, 0.0);
    (
        lines.iter().map(|l| l.amplitude).collect(),
        lines
            .iter()
            .map(|l| (l.hz - l.harmonic as f64 * ratio * f_r) / spectrum.bin_hz())
            .collect(),
    )
}

fn short_record(kind: FaultKind, width_mm: f64, depth_um: f64, position_deg: f64) -> Config {
    let mut c = Config {
        fault: fault(kind, width_mm, depth_um, position_deg),
        ..Config::default()
    };
    c.set("rotor.unbalance_eccentricity_um", 10.0).unwrap();
    c.set("solver.samples", 16384).unwrap();
    c
}

#[test]
fn each_defect_shows_its_own_line_in_the_envelope_spectrum() {
    let g = BearingGeometry::from_config(&Config::default().bearing)
        .unwrap()
        .fault_ratios();
    // The outer-race defect in the load zone (gravity pulls to -90°).
    for (kind, position, ratio) in [
        (FaultKind::OuterRace, -90.0, g.bpfo),
        (FaultKind::InnerRace, 0.0, g.bpfi),
        (FaultKind::Ball, 0.0, 2.0 * g.bsf),
    ] {
        let (faulty, offsets) = envelope_lines(&short_record(kind, 1.0, 20.0, position), ratio);
        let (healthy, _) = envelope_lines(&short_record(FaultKind::None, 1.0, 20.0, 0.0), ratio);
        for h in 0..3 {
            assert!(
                offsets[h].abs() <= 1.0,
                "{kind:?} harmonic {}: {offsets:?}",
                h + 1
            );
            // Twentyfold the healthy bearing's level there (BPFO is also the healthy
            // ball-pass line of the varying compliance, §3.1).
            assert!(
                faulty[h] > 20.0 * healthy[h],
                "{kind:?} harmonic {}: {} against healthy {}",
                h + 1,
                faulty[h],
                healthy[h]
            );
        }
    }
}

#[test]
fn envelope_line_grows_with_depth_up_to_the_geometric_limit() {
    // A 0.2 mm defect lets the ball drop about 1.05 µm: below that the line grows with the
    // depth, above it the depth no longer matters.
    let g = BearingGeometry::from_config(&Config::default().bearing).unwrap();
    let (_, omega, cage) = bearing();
    let limit = Defect::new(
        &fault(FaultKind::OuterRace, 0.2, 1e3, -90.0),
        &g,
        omega,
        cage,
        0.0,
    )
    .unwrap()
    .geometric_limit();
    assert!((1.0e-6..1.1e-6).contains(&limit), "{limit}");
    let line = |depth_um: f64| {
        envelope_lines(
            &short_record(FaultKind::OuterRace, 0.2, depth_um, -90.0),
            g.fault_ratios().bpfo,
        )
        .0[0]
    };
    let growing: Vec<f64> = [0.25, 0.5, 1.0].into_iter().map(line).collect();
    assert!(
        growing[0] < growing[1] && growing[1] < growing[2],
        "{growing:?}"
    );
    assert_eq!(line(2.0), line(4.0));
}

#[test]
fn an_inner_race_defect_shows_rotor_sidebands_around_its_lines() {
    // The defect turns through the load zone once a turn: its impacts are modulated at f_r, so
    // BPFI's lines carry sidebands at ± f_r that the healthy bearing lacks.
    let faulty = motordyn::run(&short_record(FaultKind::InnerRace, 0.356, 50.0, 0.0)).unwrap();
    let healthy = motordyn::run(&short_record(FaultKind::None, 0.356, 50.0, 0.0)).unwrap();
    let op = &faulty.summary.operating_point;
    let (f_r, bpfi) = (op.rotor_hz, op.faults.bpfi_hz);
    let spectrum = |r: &motordyn::run::RunResult, band| {
        RecordSpectrum::of(&r.record.y, r.record.sample_rate_hz)
            .squared_envelope_spectrum(band)
            .unwrap()
    };
    let band = RecordSpectrum::of(&faulty.record.y, faulty.record.sample_rate_hz)
        .kurtogram(5, 1.1 * (bpfi + f_r))
        .unwrap()
        .band;
    let (with, without) = (spectrum(&faulty, band), spectrum(&healthy, band));
    let lines = [bpfi, bpfi - f_r, bpfi + f_r];
    for hz in [bpfi - f_r, bpfi + f_r] {
        let side = with.line_at(1, hz, 0.0, &lines).unwrap();
        assert!(
            (side.hz - hz).abs() <= with.frequency_hz[1],
            "a sideband at {} Hz, not {hz}",
            side.hz
        );
        assert!(side.snr_db >= 10.0, "{hz} Hz: {} dB", side.snr_db);
        assert!(
            side.amplitude > 10.0 * without.largest_near(hz, 0.0),
            "{hz} Hz: {} against healthy {}",
            side.amplitude,
            without.largest_near(hz, 0.0)
        );
    }
}

#[test]
fn the_summary_names_the_simulated_defect_and_its_drop() {
    let (g, _, _) = bearing();
    let r = g.ball_diameter / 2.0;
    // The outer race's two-circle construction of the geometric limit, as above.
    let c = 0.533e-3 / 2.0;
    let big_r = g.pitch_diameter / 2.0 + r;
    let limit_um = (big_r * (c / big_r).asin().cos() - (r * r - c * c).sqrt() - (big_r - r)) * 1e6;
    for (depth_um, drop_um) in [(50.0, limit_um), (2.0, 2.0)] {
        let mut config = short_record(FaultKind::OuterRace, 0.533, depth_um, -80.0);
        config.set("solver.samples", 2048).unwrap();
        let summary = motordyn::run(&config).unwrap().summary;
        let d = summary.bearing.defect.clone().expect("the defect is named");
        assert_eq!(d.kind, FaultKind::OuterRace);
        assert_eq!(
            (d.width_mm, d.depth_um, d.position_deg),
            (0.533, depth_um, -80.0)
        );
        assert!(
            (d.drop_um / drop_um - 1.0).abs() < 1e-9,
            "{} vs {drop_um}",
            d.drop_um
        );
        let json = serde_json::to_value(&summary).unwrap();
        assert_eq!(json["bearing"]["defect"]["kind"], "outer_race");
    }
    let mut healthy = Config::default();
    healthy.set("solver.samples", 2048).unwrap();
    let json = serde_json::to_value(motordyn::run(&healthy).unwrap().summary).unwrap();
    assert!(
        json["bearing"].get("defect").is_none(),
        "{}",
        json["bearing"]
    );
}
