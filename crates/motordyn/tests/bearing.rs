//! The ball bearing (docs/model.md §3, §5): the Hertz constant of the 6205, the static deflection table
//! and Stribeck's approximation, the tangent stiffness against finite differences, and the
//! equivalent springs against a direct average over discrete cage angles.

use motordyn::model::bearing::{static_deflection, BearingGeometry, NbbBearing};
use motordyn::reference::{
    hertz_constant_cases, static_deflection_cases, stribeck_deflection_um, Expected,
};
use motordyn::Config;
use std::f64::consts::PI;

#[test]
fn hertz_constant_of_the_6205() {
    let cases = hertz_constant_cases();
    assert_eq!(cases.len(), 2);
    for case in cases {
        let Expected::ContactStiffness {
            n_per_m1_5,
            rel_tol,
        } = case.expected
        else {
            panic!("{}: not a contact-stiffness case", case.name);
        };
        let k = BearingGeometry::from_config(&case.config.bearing)
            .unwrap()
            .contact_stiffness;
        assert!(
            (k / n_per_m1_5 - 1.0).abs() < rel_tol,
            "{}: K_n = {k:e}, expected {n_per_m1_5:e}",
            case.name
        );
    }
}

#[test]
fn static_deflection_table_and_stribeck() {
    let cases = static_deflection_cases();
    assert_eq!(cases.len(), 9);
    for case in cases {
        let Expected::StaticDeflection {
            load_n: load,
            deflection_um: expect_um,
            rel_tol,
        } = case.expected
        else {
            panic!("{}: not a deflection case", case.name);
        };
        let b = &case.config.bearing;
        let geometry = BearingGeometry::from_config(b).unwrap();
        let (balls, k_n) = (b.balls, geometry.contact_stiffness);
        let clearance = b.radial_clearance_um * 1e-6 / 2.0;
        let d = static_deflection(balls, k_n, clearance, load).unwrap();
        let got = d.deflection_m * 1e6;
        assert!(
            (got / expect_um - 1.0).abs() < rel_tol,
            "{}: {got} µm vs {expect_um}",
            case.name
        );
        // dF/dδ against a central difference of the load-deflection curve.
        let h = 1e-10;
        let f = |dd: f64| {
            NbbBearing::new(1, balls, k_n, clearance, 0.0, 0.0)
                .force_and_stiffness([dd, 0.0], [1.0, 0.0])
                .0[0]
        };
        let numeric = (f(d.deflection_m + h) - f(d.deflection_m - h)) / (2.0 * h);
        assert!((numeric / d.stiffness_n_per_m - 1.0).abs() < 1e-5);
        if clearance == 0.0 {
            let stribeck = stribeck_deflection_um(load, balls, b.ball_diameter_mm);
            let below = 1.0 - stribeck / got;
            assert!(
                (0.03..0.04).contains(&below),
                "Stribeck lies {:.2} % below at {load} N",
                below * 100.0
            );
        }
    }
}

#[test]
fn tangent_stiffness_matches_central_differences_near_contact_changes() {
    let clearance = 5e-6;
    let bearing = NbbBearing::new(2, 9, 9.3e9, clearance, 250.0, 0.1);
    let mut rng = fastrand::Rng::with_seed(11);
    for trial in 0..300 {
        let cage = bearing.cage_direction(rng.f64());
        let angle = 2.0 * PI * rng.f64();
        let dir = [angle.cos(), angle.sin()];
        let mut q = [
            dir[0] * (5e-6 + 1e-5 * rng.f64()),
            dir[1] * (5e-6 + 1e-5 * rng.f64()),
        ];
        let h = if trial % 3 == 0 {
            // Put the deepest ball at δ = ±1 nm: just in or just out of contact.
            let (mut best, mut depth) = ([1.0, 0.0], f64::NEG_INFINITY);
            for j in 0..9 {
                let a = 2.0 * PI * j as f64 / 9.0 + 0.1;
                let u = [
                    cage[0] * a.cos() - cage[1] * a.sin(),
                    cage[1] * a.cos() + cage[0] * a.sin(),
                ];
                let d = q[0] * u[0] + q[1] * u[1];
                if d > depth {
                    (best, depth) = (u, d);
                }
            }
            let shift = clearance + if trial % 2 == 0 { 1e-9 } else { -1e-9 } - depth;
            q = [q[0] + shift * best[0], q[1] + shift * best[1]];
            1e-12
        } else {
            1e-10
        };
        let (_, jac) = bearing.force_and_stiffness(q, cage);
        let scale = jac.iter().flatten().fold(1e4, |m: f64, v| m.max(v.abs()));
        let numeric_jacobian = motordyn::reference::central_difference_jacobian(
            |q| bearing.force_and_stiffness(q, cage).0,
            q,
            h,
        );
        for axis in 0..2 {
            for row in 0..2 {
                let numeric = numeric_jacobian[row][axis];
                assert!(
                    (numeric - jac[row][axis]).abs() < 1e-5 * scale,
                    "trial {trial}: J[{row}][{axis}] {} vs {numeric}",
                    jac[row][axis]
                );
            }
        }
    }
}

/// Independent of the quadrature: average the discrete-ball law over M cage angles of one ball
/// passage (the trapezoidal rule on a periodic function), find the sag by bisection, and average
/// the discrete tangent stiffness there.
#[test]
fn equivalent_springs_match_the_discrete_cage_average() {
    let c = Config::default();
    let k_n = BearingGeometry::from_config(&c.bearing)
        .unwrap()
        .contact_stiffness;
    let bearing = NbbBearing::new(2, 9, k_n, 5e-6, 0.0, 0.0);
    let load = c.rotor.mass_kg * c.rotor.gravity_m_s2;
    let springs = bearing.equivalent_springs(load).unwrap();
    assert!(
        (springs.gravity_sag * 1e6 / 6.72 - 1.0).abs() < 0.005,
        "e_s = {} µm",
        springs.gravity_sag * 1e6
    );
    assert!(
        (springs.stiffness_y / 5.26e7 - 1.0).abs() < 0.005,
        "k_y = {:e}",
        springs.stiffness_y
    );
    assert!(
        (springs.stiffness_x / 7.30e6 - 1.0).abs() < 0.005,
        "k_x = {:e}",
        springs.stiffness_x
    );

    let m = 4000;
    let cages: Vec<[f64; 2]> = (0..m)
        .map(|i| {
            let a = 2.0 * PI / 9.0 * i as f64 / m as f64;
            [a.cos(), a.sin()]
        })
        .collect();
    let average = |e: f64| {
        let (mut f, mut kx, mut ky) = (0.0, 0.0, 0.0);
        for &cage in &cages {
            let (force, jac) = bearing.force_and_stiffness([0.0, -e], cage);
            f -= force[1];
            kx += jac[0][0];
            ky += jac[1][1];
        }
        (f / m as f64, kx / m as f64, ky / m as f64)
    };
    let (mut lo, mut hi) = (5e-6, 2e-5);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if average(mid).0 < load {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let sag = 0.5 * (lo + hi);
    let (_, kx, ky) = average(sag);
    assert!(
        (sag / springs.gravity_sag - 1.0).abs() < 1e-5,
        "sag {sag:e} vs {:e}",
        springs.gravity_sag
    );
    assert!(
        (ky / springs.stiffness_y - 1.0).abs() < 1e-4,
        "k_y {ky:e} vs {:e}",
        springs.stiffness_y
    );
    assert!(
        (kx / springs.stiffness_x - 1.0).abs() < 1e-4,
        "k_x {kx:e} vs {:e}",
        springs.stiffness_x
    );
}

#[test]
fn ball_pass_ratio_of_the_6205() {
    let g = BearingGeometry::from_config(&Config::default().bearing).unwrap();
    // f_vc/f_r = (N/2)(1 - D/d_m) = 4.5 (1 - 7.938/38.5).
    assert!((g.ball_pass_ratio() - 3.5722).abs() < 1e-4);
}

#[test]
fn fault_frequencies_of_the_cwru_drive_end_bearing() {
    // The Case Western Reserve drive-end 6205: 9 balls of 7.94 mm on a 39.04 mm pitch, 0°. The
    // published ratios to f_r (its bearing data page) are 3.5848, 5.4152, 2.3568 and 0.3983.
    let mut c = Config::default();
    c.set("bearing.ball_diameter_mm", 7.94).unwrap();
    c.set("bearing.pitch_diameter_mm", 39.04).unwrap();
    let f = BearingGeometry::from_config(&c.bearing)
        .unwrap()
        .fault_ratios();
    for (name, got, published) in [
        ("BPFO", f.bpfo, 3.5848),
        ("BPFI", f.bpfi, 5.4152),
        ("BSF", f.bsf, 2.3568),
        ("FTF", f.ftf, 0.3983),
    ] {
        assert!(
            (got - published).abs() < 1e-4,
            "{name}: {got} vs {published}"
        );
    }
    // BPFO and FTF are the model's ball-pass and cage ratios (§3.1).
    let g = BearingGeometry::from_config(&c.bearing).unwrap();
    assert!((f.bpfo - g.ball_pass_ratio()).abs() < 1e-15);
    assert!((f.ftf - g.cage_ratio()).abs() < 1e-15);
    // BPFO + BPFI = N, the passes of both races.
    assert!((f.bpfo + f.bpfi - 9.0).abs() < 1e-12);
}
