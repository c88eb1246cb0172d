//! Whole-record checks of the default motor: the ball-pass line in nbb-only, convergence in Δt,
//! and the static equilibrium.

use motordyn::{run, ConfigBuilder, RunResult};

fn default_with(sets: &[&str]) -> RunResult {
    let mut b = ConfigBuilder::new();
    for s in sets {
        b = b.with_set(s).unwrap();
    }
    run(&b.build().unwrap()).unwrap()
}

#[test]
fn nbb_only_without_unbalance_vibrates_at_the_ball_pass_frequency() {
    let r = default_with(&[
        "operating.case=\"nbb-only\"",
        "rotor.unbalance_eccentricity_um=0",
    ]);
    let s = &r.spectrum;
    let y = &s.amplitudes[1];
    let peak = (1..y.len()).max_by(|&a, &b| y[a].total_cmp(&y[b])).unwrap();
    let bin = s.frequency_hz[1];
    let f_vc = 3.5722 * 1196.0 / 60.0;
    assert!(
        (s.frequency_hz[peak] - f_vc).abs() <= bin,
        "largest line at {} Hz, f_vc = {f_vc} Hz",
        s.frequency_hz[peak]
    );
}

#[test]
fn halving_the_time_step_changes_the_answer_by_less_than_half_a_percent() {
    let coarse = default_with(&[]);
    let fine = default_with(&["solver.substeps=50"]);
    let close = |a: f64, b: f64| (a - b).abs() < (0.005 * b.abs()).max(1e-4);
    for name in ["fr", "fvc", "2fs"] {
        let (a, b) = (
            coarse.summary.component(name).unwrap(),
            fine.summary.component(name).unwrap(),
        );
        for (u, v) in [(a.y_um, b.y_um), (a.x_um, b.x_um)] {
            let (u, v) = (u.unwrap(), v.unwrap());
            println!(
                "{name}: {u:.6} µm (25 substeps) vs {v:.6} µm (50): {:.3e} relative",
                (u - v) / v
            );
            assert!(close(u, v), "{name}: {u} µm at 25 substeps vs {v} µm at 50");
        }
    }
    let (a, b) = (
        coarse.summary.response.y_max_abs_um,
        fine.summary.response.y_max_abs_um,
    );
    assert!(close(a, b), "y_max_abs {a} vs {b}");
    assert_eq!(fine.summary.solver.steps, 2 * coarse.summary.solver.steps);
}

#[test]
fn the_default_static_equilibrium_and_record_contract() {
    let r = default_with(&["solver.samples=2049"]);
    let s = &r.summary;
    // MODEL.md §6: q_static ≈ (0.49, -7.14) µm.
    assert!(
        (s.static_position.x_um - 0.49).abs() < 0.01
            && (s.static_position.y_um + 7.14).abs() < 0.01,
        "{:?}",
        s.static_position
    );
    // The first sample at t = transient_s, the n-th at transient_s + n / f_sample.
    assert!((r.record.t[0] - 2.0).abs() < 1e-12);
    assert!((r.record.t[2048] - (2.0 + 2048.0 / 2049.0)).abs() < 1e-12);
    assert_eq!(r.record.t.len(), 2049);
    // Forces balance on average: mean bearing force = mean pull - weight (no mean inertia or damping).
    let n = r.record.t.len() as f64;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / n;
    let imbalance = mean(&r.record.bearing_y) - mean(&r.record.ump_y) + 5.0 * 9.81;
    assert!(imbalance.abs() < 0.05, "mean force imbalance {imbalance} N");
}
