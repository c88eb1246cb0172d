//! Static and dynamic air-gap eccentricity (docs/model.md §4.6): the pull at an offset gap
//! against direct quadrature of the Maxwell stress and the closed form of its mean, a whole run
//! against the static balance and the harmonic balance of the linear pull, the lines a dynamic
//! offset puts into the spectrum, the Jacobian against central differences, the rub check on the
//! gap's eccentricity, and the keys' validation and round trip.

use std::f64::consts::PI;

use motordyn::config::{Magnetisation, SolverMethod};
use motordyn::model::magnetic::VACUUM_PERMEABILITY;
use motordyn::reference::{
    central_difference_jacobian, maxwell_stress_pull, truncated_permeance_pull,
};
use motordyn::solve::{DynamicSystem, ForceAndStiffness, State};
use motordyn::{Config, ConfigBuilder, ConfigError, Error, Model, SolverError};
use num_complex::Complex64;

fn config(sets: &[&str]) -> Config {
    let mut b = ConfigBuilder::new();
    for s in sets {
        b = b.with_set(s).unwrap();
    }
    b.build().unwrap()
}

/// R_r, L, δ0 (m) and B0 (T) of a configuration at T_ref, where nothing is expanded.
fn geometry(c: &Config) -> (f64, f64, f64, f64) {
    let b0 = match c.motor.magnetisation {
        Magnetisation::Flux(b0) => b0,
        Magnetisation::Mmf(_) => panic!("these tests hold the flux"),
    };
    (
        c.motor.rotor_radius_mm * 1e-3,
        c.motor.core_length_mm * 1e-3,
        c.motor.air_gap_mm * 1e-3,
        b0,
    )
}

/// K_B = π R_r L B0² / (4 μ0), N (§4.2).
fn force_scale(c: &Config) -> f64 {
    let (r, l, _, b0) = geometry(c);
    PI * r * l * b0 * b0 / (4.0 * VACUUM_PERMEABILITY)
}

/// b_k(ε) = 2ρᵏ(1 + k√(1-ε²))/(1-ε²)^{3/2}, ρ = (1 - √(1-ε²))/ε (§4.3).
fn b(k: i32, eps: f64) -> f64 {
    let s = (1.0 - eps * eps).sqrt();
    let rho = (1.0 - s) / eps;
    2.0 * rho.powi(k) * (1.0 + k as f64 * s) / (s * s * s)
}

fn rel(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1]) / b[0].hypot(b[1])
}

fn polar(magnitude: f64, angle_deg: f64) -> [f64; 2] {
    let a = angle_deg.to_radians();
    [magnitude * a.cos(), magnitude * a.sin()]
}

/// Single-sided complex amplitudes (2/N) X_k of a record: x = Re(A e^{iωt}) gives A e^{iωt₀} at
/// ω's bin.
fn spectrum(signal: &[f64]) -> Vec<Complex64> {
    let n = signal.len();
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut input = signal.to_vec();
    let mut output = fft.make_output_vec();
    fft.process(&mut input, &mut output).unwrap();
    output.iter().map(|c| c * (2.0 / n as f64)).collect()
}

#[test]
fn a_static_offset_pulls_as_the_maxwell_stress_and_its_mean_is_k_b_b1() {
    for (eps, angle_deg) in [(0.05, 0.0), (0.3, 130.0), (0.6, -75.0)] {
        let c = config(&[
            "operating.case=\"ump-only\"",
            "bearing.linear_stiffness_n_per_m=1e10",
            "operating.supply_frequency_hz=20",
            &format!("motor.static_eccentricity_um={}", eps * 350.0),
            &format!("motor.static_eccentricity_angle_deg={angle_deg}"),
        ]);
        let (radius, length, gap, b0) = geometry(&c);
        assert_eq!(gap, 0.35e-3);
        let model = Model::prepare(&c).unwrap();
        let sys = &model.system;
        let omega = 2.0 * PI * 20.0;
        // The time mean over one period π/ω of the pulsation, at q = 0.
        let n = 64;
        let mut mean = [0.0; 2];
        for k in 0..n {
            let t = PI / omega * k as f64 / n as f64;
            let f = sys.ump_force([0.0, 0.0], &sys.context(t)).0;
            mean[0] += f[0] / n as f64;
            mean[1] += f[1] / n as f64;
        }
        let expected = polar(force_scale(&c) * b(1, eps), angle_deg);
        assert!(
            rel(mean, expected) < 1e-10,
            "ε = {eps}: {mean:?} vs {expected:?}"
        );
        assert!(rel(sys.mean_pull([0.0, 0.0]).0, expected) < 1e-12);
        // The pull at the journal q is that of a rotor displaced to q + e_s e^{iθ_s}.
        let offset = polar(eps * gap, angle_deg);
        let mmf = b0 * gap / VACUUM_PERMEABILITY;
        for (q, t) in [
            ([0.0, 0.0], 0.0),
            ([0.0, 0.0], 0.0037),
            ([3e-6, -5e-6], 0.0191),
        ] {
            let e = [q[0] + offset[0], q[1] + offset[1]];
            let quadrature = maxwell_stress_pull(radius, length, gap, mmf, 1, omega * t, e, 4096);
            let pull = sys.ump_force(q, &sys.context(t)).0;
            assert!(
                rel(pull, quadrature) < 1e-8,
                "ε = {eps}, q = {q:?}, t = {t}: {pull:?} vs {quadrature:?}"
            );
        }
    }
}

#[test]
fn every_pull_model_acts_on_the_gap_eccentricity() {
    let sets = |model: &str| {
        config(&[
            &format!("motor.ump_model=\"{model}\""),
            "operating.supply_frequency_hz=20",
            "motor.static_eccentricity_um=70",
            "motor.static_eccentricity_angle_deg=200",
            "motor.dynamic_eccentricity_um=40",
            "motor.dynamic_eccentricity_angle_deg=-30",
            "rotor.unbalance_phase_deg=15",
        ])
    };
    let omega = 2.0 * PI * 20.0;
    for (model, expected_gap) in [("guo4", true), ("linear", true), ("off", false)] {
        let c = sets(model);
        let (radius, length, gap, b0) = geometry(&c);
        let mmf = b0 * gap / VACUUM_PERMEABILITY;
        let k_m = 2.0 * force_scale(&c) / gap;
        let prepared = Model::prepare(&c).unwrap();
        let sys = &prepared.system;
        let omega_r = 2.0 * PI * prepared.operating.rotor_hz;
        for (q, t) in [
            ([0.0, 0.0], 0.0),
            ([4e-6, 2e-6], 0.013),
            ([-1e-6, -7e-6], 0.31),
        ] {
            // e = q + e_s e^{iθ_s} + e_d e^{i(ω_r t + θ_d)}, the core offset on the shaft clock.
            let s = polar(70e-6, 200.0);
            let d = polar(40e-6, (omega_r * t).to_degrees() - 30.0);
            let e = [q[0] + s[0] + d[0], q[1] + s[1] + d[1]];
            let pull = sys.ump_force(q, &sys.context(t)).0;
            let expected = match model {
                "guo4" => truncated_permeance_pull(radius, length, gap, mmf, 1, omega * t, e, 4096),
                // F_u = k_m [1 + ½ cos 2ωt, ½ sin 2ωt; ½ sin 2ωt, 1 - ½ cos 2ωt] e (§4.3).
                "linear" => {
                    let (s2, c2) = (2.0 * omega * t).sin_cos();
                    [
                        k_m * ((1.0 + 0.5 * c2) * e[0] + 0.5 * s2 * e[1]),
                        k_m * (0.5 * s2 * e[0] + (1.0 - 0.5 * c2) * e[1]),
                    ]
                }
                _ => [0.0, 0.0],
            };
            if expected_gap {
                assert!(
                    rel(pull, expected) < 1e-9,
                    "{model}, t = {t}: {pull:?} vs {expected:?}"
                );
            } else {
                assert_eq!(pull, expected, "{model}");
            }
        }
    }
}

/// The ump-only case on stiff springs with a static offset: the static state and the record's
/// mean are the balance k_b q = F̄_u(q + e_s e^{iθ_s}) - m g ŷ, solved here by fixed-point
/// iteration on the closed form K_B b_1(ε).
#[test]
fn the_mean_position_is_the_static_balance_with_the_offset() {
    let k_b = 1e10;
    let c = config(&[
        "operating.case=\"ump-only\"",
        &format!("bearing.linear_stiffness_n_per_m={k_b}"),
        "operating.supply_frequency_hz=20",
        "rotor.unbalance_eccentricity_um=0",
        "motor.static_eccentricity_um=140",
        "motor.static_eccentricity_angle_deg=60",
        "solver.sample_rate_hz=2048",
        "solver.samples=2048",
        "solver.transient_s=0.5",
    ]);
    let (_, _, gap, _) = geometry(&c);
    let offset = polar(140e-6, 60.0);
    let weight = c.rotor.mass_kg * c.rotor.gravity_m_s2;
    let k = force_scale(&c);
    let mut q = [0.0_f64; 2];
    for _ in 0..200 {
        let e = [q[0] + offset[0], q[1] + offset[1]];
        let pull = k * b(1, e[0].hypot(e[1]) / gap);
        let gamma = e[1].atan2(e[0]);
        q = [
            pull * gamma.cos() / k_b,
            (pull * gamma.sin() - weight) / k_b,
        ];
    }
    let result = motordyn::run(&c).unwrap();
    let s = &result.summary;
    let at_rest = [s.static_position.x_um * 1e-6, s.static_position.y_um * 1e-6];
    assert!(rel(at_rest, q) < 1e-8, "{at_rest:?} vs {q:?}");
    // The record holds 40 whole periods of the 2 f_s pulsation. Its response, of order
    // F_pulsation/k_b, rectifies to a mean of order k_m/k_b of that: a few 1e-4 of q here.
    let mean = [s.response.x_mean_um * 1e-6, s.response.y_mean_um * 1e-6];
    assert!(rel(mean, q) < 1e-3, "{mean:?} vs {q:?}");
    // The offset's pull, not the weight, sets the position.
    let sag_multiples = q[0].hypot(q[1]) / (weight / k_b);
    assert!(sag_multiples > 5.0, "{sag_multiples}");
}

/// A dynamic offset e_d = 0.1 δ0 on the ump-only rotor: lines at f_r and at its sidebands
/// 2 f_s - f_r and 3 f_r - 2 f_s, far above those of the same run without it. A slip of 5 % at
/// 20 Hz puts them at 19, 21 and 17 Hz, on bins of the 2 s record, so no line leaks.
#[test]
fn a_dynamic_offset_puts_lines_at_fr_and_its_slip_sidebands() {
    let base = [
        "operating.case=\"ump-only\"",
        "operating.supply_frequency_hz=20",
        "operating.slip=0.05",
        "rotor.unbalance_eccentricity_um=1",
        "solver.sample_rate_hz=2048",
        "solver.samples=4096",
        "solver.transient_s=1",
    ];
    let run = |dynamic_um: f64| {
        let mut sets: Vec<String> = base.iter().map(|s| s.to_string()).collect();
        sets.push(format!("motor.dynamic_eccentricity_um={dynamic_um}"));
        sets.push("motor.dynamic_eccentricity_angle_deg=30".into());
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let r = motordyn::run(&config(&sets)).unwrap();
        (spectrum(&r.record.x), spectrum(&r.record.y))
    };
    let (with_x, with_y) = run(35.0);
    let (without_x, without_y) = run(0.0);
    let (f_s, f_r) = (20.0_f64, 20.0 * (1.0 - 0.05));
    let bin_hz = 2048.0 / 4096.0;
    for (name, hz) in [
        ("fr", f_r),
        ("2fs-fr", 2.0 * f_s - f_r),
        ("3fr-2fs", 3.0 * f_r - 2.0 * f_s),
    ] {
        let k = (hz / bin_hz).round() as usize;
        for (axis, with, without) in [("x", &with_x, &without_x), ("y", &with_y, &without_y)] {
            let line = with[k].norm();
            assert!(line > 1e-10, "{name} in {axis}: {line} m");
            assert!(
                line > 100.0 * without[k].norm(),
                "{name} in {axis}: {line} m with the offset, {} m without",
                without[k].norm()
            );
            let beside = with[k - 1].norm().max(with[k + 1].norm());
            assert!(
                line > 10.0 * beside,
                "{name} in {axis}: {line} beside {beside}"
            );
        }
    }
}

/// With the `linear` pull on linear springs the equations are linear, and their steady state is
/// the harmonic balance of the forward whirls at ω_r and Ω = 2ω - ω_r:
/// A(ω_r) X = k_m D + U + ½ k_m Ȳ and A(Ω) Y = ½ k_m (X̄ + D̄), with A(w) = k_b - k_m - m w² + i c w,
/// D = e_d e^{iθ_d} and U = m e_u ω_r² e^{iφ_u}. Both integrators must give it, which pins the
/// dynamic offset's amplitude and its phase against the unbalance's.
#[test]
fn the_linear_pull_on_a_dynamic_offset_is_the_harmonic_balance() {
    let (k_b, e_d, theta_d, e_u, phi_u) = (5e7, 30e-6, 75.0_f64, 20e-6, -20.0_f64);
    for method in [SolverMethod::Dop853, SolverMethod::Newmark] {
        let c = config(&[
            "operating.case=\"ump-only\"",
            "motor.ump_model=\"linear\"",
            &format!("bearing.linear_stiffness_n_per_m={k_b}"),
            "operating.supply_frequency_hz=20",
            "operating.slip=0.05",
            &format!("rotor.unbalance_eccentricity_um={}", e_u * 1e6),
            &format!("rotor.unbalance_phase_deg={phi_u}"),
            &format!("motor.dynamic_eccentricity_um={}", e_d * 1e6),
            &format!("motor.dynamic_eccentricity_angle_deg={theta_d}"),
            &format!("solver.method=\"{}\"", method.name()),
            "solver.sample_rate_hz=2048",
            "solver.samples=4096",
            "solver.transient_s=1",
        ]);
        let (_, _, gap, _) = geometry(&c);
        let (m, damping) = (c.rotor.mass_kg, c.rotor.damping_ns_per_m);
        let k_m = 2.0 * force_scale(&c) / gap;
        let (omega, omega_r) = (2.0 * PI * 20.0, 2.0 * PI * 19.0);
        let big_omega = 2.0 * omega - omega_r;
        let a = |w: f64| Complex64::new(k_b - k_m - m * w * w, damping * w);
        let d = Complex64::from_polar(e_d, theta_d.to_radians());
        let u = Complex64::from_polar(m * e_u * omega_r * omega_r, phi_u.to_radians());
        let kappa = 0.25 * k_m * k_m / a(big_omega).conj();
        let x = (d * k_m + u + kappa * d) / (a(omega_r) - kappa);
        let y = (x + d).conj() * (0.5 * k_m) / a(big_omega);

        let r = motordyn::run(&c).unwrap();
        let t0 = r.record.t[0];
        let (sx, sy) = (spectrum(&r.record.x), spectrum(&r.record.y));
        for (name, w, amplitude) in [("fr", omega_r, x), ("2fs-fr", big_omega, y)] {
            let k = (w / (2.0 * PI) / 0.5).round() as usize;
            // x = Re(A e^{iwt}), y = Im(A e^{iwt}) = Re(-i A e^{iwt}).
            let at_start = amplitude * Complex64::from_polar(1.0, w * t0);
            for (axis, got, want) in [
                ("x", sx[k], at_start),
                ("y", sy[k], at_start * Complex64::new(0.0, -1.0)),
            ] {
                assert!(
                    (got - want).norm() < 1e-5 * want.norm(),
                    "{method:?} {name} in {axis}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn the_jacobians_match_central_differences_with_offsets() {
    for model in ["exact", "guo4", "linear"] {
        let c = config(&[
            &format!("motor.ump_model=\"{model}\""),
            "motor.static_eccentricity_um=60",
            "motor.static_eccentricity_angle_deg=40",
            "motor.dynamic_eccentricity_um=45",
            "motor.dynamic_eccentricity_angle_deg=-110",
        ]);
        let (_, _, gap, _) = geometry(&c);
        let model_run = Model::prepare(&c).unwrap();
        let sys = &model_run.system;
        let k_m = 2.0 * force_scale(&c) / gap;
        let h = 1e-7 * gap;
        for (q, t) in [
            ([0.0, 0.0], 0.0),
            ([20e-6, -35e-6], 0.0041),
            ([-60e-6, 10e-6], 0.777),
        ] {
            let ctx = sys.context(t);
            for what in ["pull", "mean pull"] {
                let eval = |q: [f64; 2]| -> ForceAndStiffness {
                    if what == "pull" {
                        sys.ump_force(q, &ctx)
                    } else {
                        sys.mean_pull(q)
                    }
                };
                let analytic = eval(q).1;
                let numeric = central_difference_jacobian(|q| eval(q).0, q, h);
                let scale = analytic.iter().flatten().fold(k_m, |s, v| s.max(v.abs()));
                for row in 0..2 {
                    for axis in 0..2 {
                        assert!(
                            (analytic[row][axis] - numeric[row][axis]).abs() < 1e-6 * scale,
                            "{model} {what} at q = {q:?}, t = {t}: J[{row}][{axis}] {} vs {}",
                            analytic[row][axis],
                            numeric[row][axis]
                        );
                    }
                }
            }
            // The explicit integrator's force path is the implicit one's without the Jacobian.
            assert_eq!(
                sys.internal_force_only(q, &ctx),
                sys.internal_force(q, &ctx).0
            );
        }
    }
}

/// The dynamic offset turns on the unbalance's clock: the stage contexts rotated from a step's
/// start give the offset e_d e^{i(ω_r t + θ_d)} that the context at t gives afresh, and its ratio to
/// the unbalance phasor e^{i(ω_r t + φ_u)} stays e_d e^{i(θ_d - φ_u)}.
#[test]
fn the_dynamic_offset_turns_with_the_unbalance() {
    let c = config(&[
        "motor.dynamic_eccentricity_um=25",
        "motor.dynamic_eccentricity_angle_deg=100",
        "motor.static_eccentricity_um=10",
        "motor.static_eccentricity_angle_deg=-45",
        "rotor.unbalance_phase_deg=-35",
    ]);
    let model = Model::prepare(&c).unwrap();
    let sys = &model.system;
    let omega_r = 2.0 * PI * 1196.0 / 60.0;
    let ratio = Complex64::from_polar(25e-6, (100.0_f64 - -35.0).to_radians());
    let s = polar(10e-6, -45.0);
    for t0 in [0.0, 0.0123, 1.7, 19.3] {
        let base = sys.context(t0);
        for dt in [0.0, 1e-5, 3e-4] {
            let t = t0 + dt;
            let d = Complex64::from_polar(25e-6, omega_r * t + 100.0_f64.to_radians());
            for (how, ctx) in [
                ("fresh", sys.context(t)),
                ("rotated", sys.advance_context(&base, t0, dt)),
            ] {
                assert!(
                    (ctx.dynamic_offset - d).norm() < 1e-9 * 25e-6,
                    "{how} t = {t}"
                );
                assert!(
                    (ctx.dynamic_offset / ctx.unbalance - ratio).norm() < 1e-9 * 25e-6,
                    "{how} t = {t}"
                );
                let gap_offset = [s[0] + d.re, s[1] + d.im];
                assert!(rel(ctx.gap_offset, gap_offset) < 1e-9, "{how} t = {t}");
            }
        }
    }
}

/// The mean pull of the static state, averaged over the dynamic offset's turn, is the time
/// average of the pull: at f_s = 20 Hz and 5 % slip, f_r = 19 Hz and 2 f_s = 40 Hz share the
/// period 1 s, over which the pulsating terms average out.
#[test]
fn the_mean_pull_with_a_dynamic_offset_is_the_time_average_of_the_pull() {
    let c = config(&[
        "operating.supply_frequency_hz=20",
        "operating.slip=0.05",
        "motor.static_eccentricity_um=90",
        "motor.static_eccentricity_angle_deg=-120",
        "motor.dynamic_eccentricity_um=110",
        "motor.dynamic_eccentricity_angle_deg=20",
    ]);
    let model = Model::prepare(&c).unwrap();
    let sys = &model.system;
    for q in [[0.0, 0.0], [5e-6, -8e-6]] {
        let n = 4096;
        let mut mean = [0.0; 2];
        for k in 0..n {
            let f = sys.ump_force(q, &sys.context(k as f64 / n as f64)).0;
            mean[0] += f[0] / n as f64;
            mean[1] += f[1] / n as f64;
        }
        let quadrature = sys.mean_pull(q).0;
        assert!(
            rel(quadrature, mean) < 1e-9,
            "q = {q:?}: {quadrature:?} vs {mean:?}"
        );
        // And the closed form K_B b_1(ε) toward the gap's narrowest, averaged over the turn on
        // many angles.
        let (_, _, gap, _) = geometry(&c);
        let pull_at = |e: [f64; 2]| {
            polar(
                force_scale(&c) * b(1, e[0].hypot(e[1]) / gap),
                e[1].atan2(e[0]).to_degrees(),
            )
        };
        let s = polar(90e-6, -120.0);
        let a = [q[0] + s[0], q[1] + s[1]];
        let angles = 720;
        let mut closed = [0.0; 2];
        for j in 0..angles {
            let d = polar(110e-6, 360.0 * j as f64 / angles as f64);
            let f = pull_at([a[0] + d[0], a[1] + d[1]]);
            closed[0] += f[0] / angles as f64;
            closed[1] += f[1] / angles as f64;
        }
        assert!(
            rel(quadrature, closed) < 1e-10,
            "q = {q:?}: {quadrature:?} vs {closed:?}"
        );
        // The dynamic offset does not average out of a nonlinear pull: it differs from the pull
        // at the static offset alone by a term of order ε_d².
        let shift = rel(quadrature, pull_at(a));
        assert!(shift > 1e-3, "q = {q:?}: {shift}");
    }
}

/// A static offset below the gravity sag's side leaves the rotor at rest inside the rub limit, and
/// the unbalance whirl takes the gap past it: the run stops with the rub, whose ratio is that of
/// the gap's eccentricity, not of the journal's displacement. Without the pull (nbb-only, and
/// `off` for the bearing load P0 of §2.3) the offset changes nothing but the gap, so the run
/// without it tells where the rotor goes.
#[test]
fn a_static_offset_near_the_limit_rubs_with_the_total_eccentricity() {
    for method in ["dop853", "newmark"] {
        let base = [
            "operating.case=\"nbb-only\"".to_string(),
            "motor.ump_model=\"off\"".into(),
            format!("solver.method=\"{method}\""),
            "solver.samples=1024".into(),
            "solver.transient_s=0.2".into(),
        ];
        let with = |extra: &[String]| {
            let sets: Vec<&str> = base.iter().chain(extra).map(String::as_str).collect();
            config(&sets)
        };
        let free = motordyn::run(&with(&[])).unwrap();
        let y_rest = free.summary.static_position.y_um;
        let y_low = free.record.y.iter().fold(f64::INFINITY, |m, &y| m.min(y)) * 1e6;
        assert!(y_rest < 0.0 && y_low < y_rest - 0.1, "{y_rest} {y_low}");
        // Toward -y, so that the sag adds to the offset: at rest the gap's eccentricity lies
        // (y_rest - y_low)/2 below the limit, at the record's lowest point as far above it.
        let limit_um = 0.9 * 350.0;
        let e_s = limit_um + 0.5 * (y_rest + y_low);
        let c = with(&[
            format!("motor.static_eccentricity_um={e_s}"),
            "motor.static_eccentricity_angle_deg=-90".into(),
        ]);
        let err = motordyn::run(&c).unwrap_err();
        let Error::Solver(SolverError::Rub {
            time_s,
            eccentricity_ratio,
            angle_deg,
            state,
            ..
        }) = &err
        else {
            panic!("{method}: not a rub: {err}");
        };
        assert!(
            *eccentricity_ratio >= 0.9 && *eccentricity_ratio < 0.9 + 1e-3,
            "{method}: {err}"
        );
        assert!((angle_deg + 90.0).abs() < 3.0, "{method}: {err}");
        // The journal itself is a few µm from the centre: far from 0.9 of the gap.
        assert!(state.x_um.hypot(state.y_um) < 50.0, "{method}: {err}");
        assert!(*time_s <= *free.record.t.last().unwrap(), "{method}: {err}");
        let message = err.to_string();
        assert!(
            message.contains("|q + e_s + e_d|/δ0 = 0.900"),
            "{method}: {message}"
        );
    }
}

/// The rub check on a step turns with the dynamic offset: it fails exactly where
/// |q + e_d e^{i(ω_r t + θ_d)}| ≥ ε_max δ0, and reports that ratio and direction.
#[test]
fn the_rub_check_turns_with_the_dynamic_offset() {
    let c = config(&[
        "operating.case=\"nbb-only\"",
        "motor.max_eccentricity_ratio=0.5",
        "motor.dynamic_eccentricity_um=150",
        "motor.dynamic_eccentricity_angle_deg=40",
        "rotor.unbalance_phase_deg=10",
    ]);
    let model = Model::prepare(&c).unwrap();
    let sys = &model.system;
    let (omega_r, gap, limit) = (2.0 * PI * 1196.0 / 60.0, 350e-6, 0.5 * 350e-6);
    let q = polar(40e-6, -60.0);
    let state = State {
        q,
        v: [1e-4, -2e-4],
        a: [0.0, 0.0],
    };
    let (mut rubs, mut clear) = (0, 0);
    for k in 0..97 {
        let t = 0.37 + k as f64 / 97.0 / (omega_r / (2.0 * PI));
        let d = polar(150e-6, (omega_r * t).to_degrees() + 40.0);
        let e = [q[0] + d[0], q[1] + d[1]];
        let ratio = e[0].hypot(e[1]) / gap;
        if (ratio * gap - limit).abs() < 1e-3 * limit {
            continue;
        }
        match sys.check_accepted(t, &state) {
            Err(SolverError::Rub {
                eccentricity_ratio,
                angle_deg,
                ..
            }) => {
                assert!(ratio * gap > limit, "t = {t}: ratio {ratio}");
                assert!((eccentricity_ratio - ratio).abs() < 1e-9, "t = {t}");
                assert!((angle_deg - e[1].atan2(e[0]).to_degrees()).abs() < 1e-6);
                rubs += 1;
            }
            Err(other) => panic!("t = {t}: {other}"),
            Ok(()) => {
                assert!(ratio * gap < limit, "t = {t}: ratio {ratio}");
                clear += 1;
            }
        }
    }
    assert!(rubs > 10 && clear > 10, "{rubs} rubs, {clear} clear");
}

#[test]
fn offsets_at_or_past_the_rub_limit_are_refused_by_name() {
    let refused = |text: &str| {
        let e = Config::from_toml_str(text).unwrap_err();
        assert!(matches!(e, ConfigError::Inconsistent { .. }), "{text}: {e}");
        e.to_string()
    };
    // 0.9 × 350 µm = 315 µm.
    let m = refused("[motor]\nstatic_eccentricity_um = 315.0\n");
    assert!(
        m.contains("motor.static_eccentricity_um") && m.contains("315"),
        "{m}"
    );
    let m = refused("[motor]\nstatic_eccentricity_um = 200.0\ndynamic_eccentricity_um = 115.0\n");
    assert!(m.contains("motor.dynamic_eccentricity_um"), "{m}");
    Config::from_toml_str(
        "[motor]\nstatic_eccentricity_um = 200.0\ndynamic_eccentricity_um = 114.0\n",
    )
    .unwrap();
    let m = refused("[motor]\nmax_eccentricity_ratio = 0.5\ndynamic_eccentricity_um = 180.0\n");
    assert!(m.contains("motor.max_eccentricity_ratio"), "{m}");
    // A narrower gap brings the limit down to the offset.
    refused("[motor]\nair_gap_mm = 0.2\nstatic_eccentricity_um = 190.0\n");
    // Out of the key's range, or no number.
    for (text, key) in [
        (
            "[motor]\ndynamic_eccentricity_um = -1.0\n",
            "motor.dynamic_eccentricity_um",
        ),
        (
            "[motor]\nstatic_eccentricity_angle_deg = 400.0\n",
            "motor.static_eccentricity_angle_deg",
        ),
        (
            "[motor]\nstatic_eccentricity_um = nan\n",
            "motor.static_eccentricity_um",
        ),
    ] {
        let e = Config::from_toml_str(text).unwrap_err().to_string();
        assert!(e.contains(key), "{text}: {e}");
    }
    let e = Config::from_toml_str("[motor]\ndynamic_eccentricity_um = -1.0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("[0, 50000]"), "{e}");
    // Set one by one, the rule holds when the configuration is validated or run.
    let mut c = Config::default();
    c.set("motor.static_eccentricity_um", 400.0).unwrap();
    assert!(c.validate().is_err());
    let e = motordyn::run(&c).unwrap_err();
    assert!(
        matches!(e, Error::Config(ConfigError::Inconsistent { .. })),
        "{e}"
    );
    let e = ConfigBuilder::new()
        .with_set("motor.dynamic_eccentricity_um=320")
        .unwrap()
        .build()
        .unwrap_err();
    assert!(
        e.to_string().contains("motor.dynamic_eccentricity_um"),
        "{e}"
    );
}

#[test]
fn the_eccentricity_keys_round_trip_and_are_left_out_at_their_defaults() {
    let keys = [
        ("motor.static_eccentricity_um", 42.5),
        ("motor.static_eccentricity_angle_deg", -90.0),
        ("motor.dynamic_eccentricity_um", 17.25),
        ("motor.dynamic_eccentricity_angle_deg", 135.0),
    ];
    let mut c = Config::default();
    for (k, v) in keys {
        c.set(k, v).unwrap();
    }
    let text = c.to_toml_string();
    let back = Config::from_toml_str(&text).unwrap();
    assert_eq!(back, c);
    let table: toml::Table = text.parse().unwrap();
    for (k, v) in keys {
        let name = k.strip_prefix("motor.").unwrap();
        assert_eq!(table["motor"][name].as_float(), Some(v), "{k}");
        assert_eq!(back.get(k).unwrap().and_then(|v| v.as_float()), Some(v));
    }
    // At their defaults the four are left out, so every other file stays as it was; an angle
    // set alone writes all four and reads back.
    let default: toml::Table = Config::default().to_toml_string().parse().unwrap();
    for (k, _) in keys {
        let name = k.strip_prefix("motor.").unwrap();
        assert!(default["motor"].get(name).is_none(), "{k}");
        assert_eq!(
            Config::default().get(k).unwrap(),
            Some(toml::Value::Float(0.0))
        );
    }
    let mut angle = Config::default();
    angle
        .set("motor.dynamic_eccentricity_angle_deg", 45.0)
        .unwrap();
    let text = angle.to_toml_string();
    let table: toml::Table = text.parse().unwrap();
    assert_eq!(
        table["motor"]["static_eccentricity_um"].as_float(),
        Some(0.0)
    );
    assert_eq!(Config::from_toml_str(&text).unwrap(), angle);
    // `init` shows each with its unit and range.
    let init = motordyn::config::init_text();
    for (k, _) in keys {
        let name = k.strip_prefix("motor.").unwrap();
        assert!(init.contains(&format!("{name} = 0.0")), "{k}");
    }
    assert!(init.contains("in µm; range [0, 50000]"), "{init}");
}

/// Offsets of zero leave the run as it was, whatever their angles.
#[test]
fn zero_offsets_at_any_angle_change_nothing() {
    let short = ["solver.samples=512", "solver.transient_s=0.05"];
    let plain = motordyn::run(&config(&short)).unwrap();
    let mut sets = short.to_vec();
    sets.extend([
        "motor.static_eccentricity_angle_deg=77",
        "motor.dynamic_eccentricity_angle_deg=-150",
    ]);
    let angled = motordyn::run(&config(&sets)).unwrap();
    assert_eq!(angled.record, plain.record);
    assert_eq!(
        angled.summary.static_position,
        plain.summary.static_position
    );
}
