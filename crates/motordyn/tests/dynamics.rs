//! Whole-record checks of the default motor: the ball-pass line in nbb-only and the static
//! equilibrium (convergence in the step is in tests/convergence.rs).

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
    let s = &r.analysis.spectrum;
    let y = r.analysis.spectrum_of(motordyn::analysis::Axis::Y).unwrap();
    let peak = (1..y.len()).max_by(|&a, &b| y[a].total_cmp(&y[b])).unwrap();
    let bin = s.frequency_hz[1];
    let f_vc = 3.5722 * 1196.0 / 60.0;
    assert!(
        (s.frequency_hz[peak] - f_vc).abs() <= bin,
        "largest line at {} Hz, f_vc = {f_vc} Hz",
        s.frequency_hz[peak]
    );
}

/// DOP853 cuts its steps at predicted ball contact changes where balls change contact, and
/// nowhere else: the default record has them, the pull on linear springs none.
#[test]
fn steps_are_cut_at_contact_changes_only_where_balls_change_contact() {
    let short = ["solver.samples=2049", "solver.transient_s=0.5"];
    let cuts = |case: &str| {
        let case = format!("operating.case=\"{case}\"");
        default_with(&[short[0], short[1], &case])
            .stats
            .contact_cuts
    };
    let coupled = cuts("coupled");
    assert!(coupled > 100, "coupled: {coupled} cuts");
    assert_eq!(cuts("ump-only"), 0);
    assert_eq!(cuts("linear"), 0);
}

#[test]
fn the_default_static_equilibrium_and_record_contract() {
    // The factory-balanced rotor: 1 s is not a whole number of revolutions, and the mean of a
    // 400 µm unbalance force over it is not small.
    let r = default_with(&["solver.samples=2049", "rotor.unbalance_eccentricity_um=10"]);
    let s = &r.summary;
    // docs/model.md §6: q_static ≈ (0.49, -7.14) µm.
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
    let rotor = motordyn::Config::default().rotor;
    let weight = rotor.mass_kg * rotor.gravity_m_s2;
    let imbalance = mean(&r.record.bearing_y) - mean(&r.record.ump_y) + weight;
    assert!(imbalance.abs() < 0.05, "mean force imbalance {imbalance} N");
}

/// Off the default point (larger clearances, more bearings, a stiffer contact) the static
/// equilibrium must still be found; its residual is checked with an independent force sum: the
/// Hertz ball loads summed directly and the pull by time-averaged Maxwell-stress quadrature.
#[test]
fn static_equilibrium_balances_forces_away_from_the_default() {
    use motordyn::reference::maxwell_stress_pull;
    use motordyn::Model;
    for sets in [
        &["bearing.radial_clearance_um=25"][..],
        &[
            "bearing.radial_clearance_um=40",
            "operating.case=\"nbb-only\"",
        ],
        &["bearing.count=8"],
        &["bearing.contact_stiffness_n_per_m1_5=5e10"],
        &["bearing.radial_clearance_um=-20"],
    ] {
        let mut b = ConfigBuilder::new();
        for s in sets {
            b = b.with_set(s).unwrap();
        }
        let c = b.build().unwrap();
        let m = Model::prepare(&c).unwrap();
        let q = m.equilibrium.position;
        assert!(m.equilibrium.stable, "{sets:?}");
        let k_n = m.geometry.contact_stiffness;
        let gamma0 = c.bearing.radial_clearance_um * 1e-6 / 2.0;
        let mut f = [0.0, 0.0];
        for j in 0..c.bearing.balls {
            let theta = 2.0 * std::f64::consts::PI * j as f64 / c.bearing.balls as f64;
            let delta = q[0] * theta.cos() + q[1] * theta.sin() - gamma0;
            if delta > 0.0 {
                let load = c.bearing.count as f64 * k_n * delta.powf(1.5);
                f[0] += load * theta.cos();
                f[1] += load * theta.sin();
            }
        }
        if m.system.ump.is_some() {
            let gap = c.motor.air_gap_mm * 1e-3;
            let b0 = match c.motor.magnetisation {
                motordyn::config::Magnetisation::Flux(b0) => b0,
                motordyn::config::Magnetisation::Mmf(_) => unreachable!("these sets give the flux"),
            };
            let mmf = b0 * gap / motordyn::model::magnetic::VACUUM_PERMEABILITY;
            let n = 16;
            for k in 0..n {
                let wt = std::f64::consts::PI * k as f64 / n as f64;
                let u = maxwell_stress_pull(
                    c.motor.rotor_radius_mm * 1e-3,
                    c.motor.core_length_mm * 1e-3,
                    gap,
                    mmf,
                    c.motor.pole_pairs,
                    wt,
                    q,
                    2048,
                );
                f[0] -= u[0] / n as f64;
                f[1] -= u[1] / n as f64;
            }
        }
        f[1] += c.rotor.mass_kg * c.rotor.gravity_m_s2;
        assert!(
            f[0].hypot(f[1]) < 1e-6,
            "{sets:?}: residual {f:?} N at {q:?}"
        );
    }
}

/// A library caller may set any u64: out of range is an error naming the key, never a panic.
#[test]
fn a_huge_step_cap_from_the_library_is_an_error_not_a_panic() {
    let mut c = motordyn::Config::default();
    c.solver.max_steps = u64::MAX;
    let err = run(&c).unwrap_err().to_string();
    assert!(
        err.contains("solver.max_steps") && err.contains("[1, 1e12]"),
        "{err}"
    );
}

/// `RunResult::spectrum` with the Hann window reads the 1× line of the linear case (its only
/// line) at the fitted amplitude: the coherent-gain-corrected peak of a line between bins loses at
/// most the Hann window's scalloping loss, 1.42 dB (Harris 1978, Proc. IEEE 66, table I).
#[test]
fn the_result_gives_its_spectrum_with_another_window() {
    let r = default_with(&["solver.samples=8192", "operating.case=\"linear\""]);
    let fr = r.component("fr").expect("fr is a named component");
    let fitted_y = fr.y_um.expect("fr is resolved") * 1e-6;
    let hann = r.spectrum(motordyn::config::Window::Hann, Some(2.0 * fr.hz));
    let peak = hann
        .frequency_hz
        .iter()
        .zip(&hann.amplitudes[1])
        .filter(|(f, _)| (**f - fr.hz).abs() < 2.0 * r.record.sample_rate_hz / 8192.0)
        .map(|(_, a)| *a)
        .fold(0.0, f64::max);
    let loss = 10f64.powf(-1.42 / 20.0);
    assert!(
        peak <= fitted_y * 1.01 && peak >= fitted_y * loss * 0.99,
        "Hann peak {peak} vs fitted {fitted_y}"
    );
    assert!(hann.frequency_hz.last().copied().unwrap_or(0.0) <= 2.0 * fr.hz);
}

/// Every typed column of a sweep row is a column of sweep.csv, with the row's value: the names
/// the study reads by cannot drift from the file's.
#[test]
fn typed_sweep_columns_are_the_file_columns() {
    use motordyn::sweep::{Column, PointSummary};
    let r = default_with(&["solver.samples=2049", "thermal.mode=\"computed\""]);
    let row = PointSummary::of(&r.summary);
    let columns = row.columns();
    for c in Column::ALL {
        let (_, value) = columns
            .iter()
            .find(|(name, _)| name == c.name())
            .unwrap_or_else(|| panic!("{} is not a column", c.name()));
        assert_eq!(value.as_f64(), c.of(&row), "{}", c.name());
        assert!(c.of(&row).is_some(), "{} has no value", c.name());
    }
}
