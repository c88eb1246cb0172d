//! The unbalanced magnetic pull (docs/model.md §4) against direct quadrature of the Maxwell stress,
//! the truncated and linearised forms against the exact one, and every Jacobian against
//! central finite differences.

use std::sync::LazyLock;

use motordyn::config::{Magnetisation, UmpModelKind};
use motordyn::model::magnetic::MagneticPull;
use motordyn::reference::{
    central_difference_jacobian, maxwell_pull_cases, maxwell_stress_pull, truncated_permeance_pull,
    Expected,
};
use motordyn::{Config, Model};

// The default motor's rotor radius, core length and air gap (m) and air-gap flux density (T).
static R: LazyLock<f64> = LazyLock::new(|| Config::default().motor.rotor_radius_mm * 1e-3);
static L: LazyLock<f64> = LazyLock::new(|| Config::default().motor.core_length_mm * 1e-3);
static GAP: LazyLock<f64> = LazyLock::new(|| Config::default().motor.air_gap_mm * 1e-3);
static B0: LazyLock<f64> = LazyLock::new(|| match Config::default().motor.magnetisation {
    Magnetisation::Flux(b0) => b0,
    Magnetisation::Mmf(_) => unreachable!("the default motor gives its flux density"),
});
const OMEGA: f64 = 2.0 * std::f64::consts::PI * 20.0;

fn pull(model: UmpModelKind, p: u32) -> MagneticPull {
    MagneticPull::new(
        model,
        p,
        *R,
        *L,
        *GAP,
        MagneticPull::mmf_for_flux(*B0, *GAP),
        OMEGA,
    )
}

fn rel(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1]) / b[0].hypot(b[1])
}

#[test]
fn exact_form_equals_maxwell_stress_quadrature() {
    let cases = maxwell_pull_cases();
    assert_eq!(cases.len(), 36);
    for case in cases {
        let Expected::MaxwellPull {
            q_m,
            time_s,
            force_n,
        } = case.expected
        else {
            panic!("{}: not a pull case", case.name);
        };
        // The model's own pull, built from the configuration as a run builds it.
        let model = Model::prepare(&case.config).unwrap();
        let ump = &model.magnetic;
        let closed = ump.force_and_stiffness(q_m, ump.pulsation(time_s)).0;
        assert!(
            rel(closed, force_n) < 1e-8,
            "{}: {closed:?} vs {force_n:?}",
            case.name
        );
    }
}

#[test]
fn mean_pull_is_the_time_average_of_the_quadrature() {
    let ump = pull(UmpModelKind::Exact, 1);
    let mmf = MagneticPull::mmf_for_flux(*B0, *GAP);
    let q = [0.2 * *GAP, -0.35 * *GAP];
    let n = 64; // ωt over one pulsation period π: the 2ωt harmonics average out exactly
    let mut avg = [0.0, 0.0];
    for k in 0..n {
        let f = maxwell_stress_pull(
            *R,
            *L,
            *GAP,
            mmf,
            1,
            std::f64::consts::PI * k as f64 / n as f64,
            q,
            4096,
        );
        avg[0] += f[0] / n as f64;
        avg[1] += f[1] / n as f64;
    }
    assert!(rel(ump.mean_force_and_stiffness(q).0, avg) < 1e-10);
}

#[test]
fn guo4_truncation_error_grows_with_eccentricity() {
    // The time-averaged pull (the c₁ term): guo4 drops ρ⁷ + ρ⁹ + … against ρ, i.e. ≈ ρ⁶.
    let exact = pull(UmpModelKind::Exact, 1);
    let guo = pull(UmpModelKind::Guo4, 1);
    let diff = |eps: f64| {
        let q = [eps * *GAP * 0.6, eps * *GAP * 0.8];
        rel(
            guo.mean_force_and_stiffness(q).0,
            exact.mean_force_and_stiffness(q).0,
        )
    };
    assert!(diff(0.3) < 1e-4, "ε = 0.3: {}", diff(0.3));
    assert!(diff(0.56) > 1e-4, "ε = 0.56: {}", diff(0.56));
}

#[test]
fn guo4_equals_quadrature_of_the_truncated_permeance() {
    // Every term (c₁, c₃, c₅ and the pulsation) against an independent quadrature.
    let mmf = MagneticPull::mmf_for_flux(*B0, *GAP);
    for p in [1, 2, 3] {
        let guo = pull(UmpModelKind::Guo4, p);
        for eps in [0.05, 0.3, 0.56, 0.8] {
            for (gamma, t) in [(0.4, 0.0), (-2.0, 0.007), (1.3, 0.031)] {
                let q = [eps * *GAP * f64::cos(gamma), eps * *GAP * f64::sin(gamma)];
                let closed = guo.force_and_stiffness(q, guo.pulsation(t)).0;
                let quad = truncated_permeance_pull(*R, *L, *GAP, mmf, p, OMEGA * t, q, 4096);
                assert!(
                    rel(closed, quad) < 1e-10,
                    "p={p} ε={eps}: {closed:?} vs {quad:?}"
                );
            }
        }
    }
}

#[test]
fn constant_mmf_gives_k_m_inversely_proportional_to_the_gap_cubed() {
    // K_B = π R L μ0 F_j²/(4 δ0²) with F_j held: k_m = 2 K_B/δ0 ∝ 1/δ0³ (§4).
    let f = 153.2;
    let a = MagneticPull::new(UmpModelKind::Exact, 1, *R, *L, *GAP, f, OMEGA);
    let b = MagneticPull::new(UmpModelKind::Exact, 1, *R, *L, 0.8 * *GAP, f, OMEGA);
    assert!((b.stiffness() / a.stiffness() - 0.8f64.powi(-3)).abs() < 1e-12);
    // With the flux held instead (F_j = B0 δ0/μ0), k_m ∝ 1/δ0.
    let c = pull(UmpModelKind::Exact, 1);
    let d = MagneticPull::new(
        UmpModelKind::Exact,
        1,
        *R,
        *L,
        0.8 * *GAP,
        MagneticPull::mmf_for_flux(*B0, 0.8 * *GAP),
        OMEGA,
    );
    assert!((d.stiffness() / c.stiffness() - 1.0 / 0.8).abs() < 1e-12);
}

#[test]
fn linear_stiffness_is_the_derivative_of_the_exact_form_at_zero() {
    let exact = pull(UmpModelKind::Exact, 1);
    let linear = pull(UmpModelKind::Linear, 1);
    let k_m = std::f64::consts::PI * *R * *L * *B0 * *B0
        / (2.0 * motordyn::model::magnetic::VACUUM_PERMEABILITY * *GAP);
    assert!((exact.stiffness() / k_m - 1.0).abs() < 1e-12);
    let h = 1e-9 * *GAP;
    for t in [0.0, 0.0031, 0.011] {
        let e = exact.pulsation(t);
        let numeric_jacobian =
            central_difference_jacobian(|q| exact.force_and_stiffness(q, e).0, [0.0, 0.0], h);
        let lin = linear.force_and_stiffness([0.0, 0.0], e).1;
        for axis in 0..2 {
            for row in 0..2 {
                let numeric = numeric_jacobian[row][axis];
                assert!(
                    (numeric - lin[row][axis]).abs() < 1e-6 * k_m,
                    "t={t} ∂F{row}/∂q{axis}: {numeric} vs {}",
                    lin[row][axis]
                );
            }
        }
    }
    // The ε → 0 limit evaluates without 0/0.
    let (f, j) = exact.force_and_stiffness([0.0, 0.0], exact.pulsation(0.0));
    assert!(f == [0.0, 0.0] && j.iter().flatten().all(|v| v.is_finite()));
}

#[test]
fn jacobians_match_central_differences() {
    let mut rng = fastrand::Rng::with_seed(7);
    for model in [
        UmpModelKind::Exact,
        UmpModelKind::Guo4,
        UmpModelKind::Linear,
    ] {
        for p in [1, 2, 3] {
            let ump = pull(model, p);
            for trial in 0..40 {
                let eps = if trial == 0 { 1e-9 } else { 0.85 * rng.f64() };
                let gamma = 2.0 * std::f64::consts::PI * rng.f64();
                let q = [eps * *GAP * gamma.cos(), eps * *GAP * gamma.sin()];
                let e = ump.pulsation(rng.f64() * 0.1);
                for mean in [false, true] {
                    let eval = |q: [f64; 2]| {
                        if mean {
                            ump.mean_force_and_stiffness(q)
                        } else {
                            ump.force_and_stiffness(q, e)
                        }
                    };
                    let jac = eval(q).1;
                    let scale = jac
                        .iter()
                        .flatten()
                        .fold(ump.stiffness(), |m, v| m.max(v.abs()));
                    let h = 1e-7 * *GAP;
                    let numeric_jacobian = central_difference_jacobian(|q| eval(q).0, q, h);
                    for axis in 0..2 {
                        for row in 0..2 {
                            let numeric = numeric_jacobian[row][axis];
                            assert!(
                                (numeric - jac[row][axis]).abs() < 1e-6 * scale,
                                "{model:?} p={p} ε={eps:.3} mean={mean}: J[{row}][{axis}] {} vs {numeric}",
                                jac[row][axis]
                            );
                        }
                    }
                }
            }
        }
    }
}
