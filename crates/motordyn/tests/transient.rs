//! Transients (docs/model.md §11) against independent references: the steady speed sweep in the
//! quasi-static limit, an RK4 integration of the linear rotor through its resonance, the thermal
//! network's closed-form exponentials and a direct quadrature, the steady computed thermal state,
//! a synthetic chirp of known orders, and the warm-up's coupling error in its thermal step.

use std::f64::consts::TAU;

use motordyn::analysis::orders::{angle_from_tacho, OrderSettings, OrderTracker};
use motordyn::config::{OperatingSpec, ThermalMode};
use motordyn::model::bearing::BearingGeometry;
use motordyn::model::thermal::{TemperatureRises, ThermalNetwork};
use motordyn::transient::{simulate, TransientResult, TransientSpec};
use motordyn::{Case, Config};

fn quiet(config: &Config, spec: &TransientSpec) -> TransientResult {
    simulate(config, spec, &mut |_| Ok(())).expect("the transient runs")
}

/// A slow ramp (10 → 45 Hz over 600 s) tracks the same 1× as the steady runs at the study's
/// speeds, within 1 %: with blocks that just resolve the pull's lines from 1× and 2×.
#[test]
fn a_slow_ramp_gives_the_steady_sweeps_1x() {
    let config = Config::default();
    let slip = 0.0033;
    let mut spec = TransientSpec::runup(10.0, 45.0, 600.0, false).unwrap();
    spec.revolutions_per_block = Some(OrderSettings::resolving_revolutions(2.0 / (1.0 - slip)));
    let ramp = quiet(&config, &spec);
    let rows = &ramp.orders.rows;
    for supply_hz in [15.0, 20.0, 25.0, 30.0, 35.0, 40.0] {
        let mut c = config.clone();
        c.set_operating(OperatingSpec::Supply {
            supply_frequency_hz: supply_hz,
            slip: Some(slip),
        })
        .unwrap();
        let steady = motordyn::run(&c).unwrap();
        let fr = steady.component("fr").unwrap();
        let rpm = 60.0 * supply_hz * (1.0 - slip);
        let i = rows.iter().position(|r| r.speed_rpm > rpm).unwrap();
        let (a, b) = (&rows[i - 1], &rows[i]);
        let w = (rpm - a.speed_rpm) / (b.speed_rpm - a.speed_rpm);
        for (axis, want) in [(0, fr.x_um.unwrap()), (1, fr.y_um.unwrap())] {
            let got =
                1e6 * ((1.0 - w) * a.values[0][axis].amplitude + w * b.values[0][axis].amplitude);
            assert!(
                (got / want - 1.0).abs() < 0.01,
                "{supply_hz} Hz, axis {axis}: ramp {got:.4} µm, steady {want:.4} µm"
            );
        }
    }
}

/// The linear rotor m q̈ + c q̇ + k q = m e_u (ω² (cos ψ, sin ψ) + α (sin ψ, -cos ψ)) with the
/// exact shaft angle ψ(t), by classical RK4 at 1/24 of the sample interval from rest at
/// t = -2 s; returns x at the sample times from 0 to `duration`.
fn rk4_linear(
    m: f64,
    c: f64,
    k: f64,
    e_u: f64,
    ramp: (f64, f64, f64),
    rotor_per_supply: f64,
    rate: f64,
) -> Vec<[f64; 2]> {
    let (fa, fb, duration) = ramp;
    let slope = (fb - fa) / duration;
    // Shaft angle, speed and acceleration.
    let shaft = |t: f64| -> (f64, f64, f64) {
        let (cycles, f, df) = if t < 0.0 {
            (fa * t, fa, 0.0)
        } else if t <= duration {
            (fa * t + 0.5 * slope * t * t, fa + slope * t, slope)
        } else {
            (
                fa * duration + 0.5 * slope * duration * duration + fb * (t - duration),
                fb,
                0.0,
            )
        };
        (
            TAU * rotor_per_supply * cycles,
            TAU * rotor_per_supply * f,
            TAU * rotor_per_supply * df,
        )
    };
    let rhs = |t: f64, s: [f64; 4]| -> [f64; 4] {
        let (psi, w, alpha) = shaft(t);
        let (sn, cs) = psi.sin_cos();
        let fx = m * e_u * (w * w * cs + alpha * sn);
        let fy = m * e_u * (w * w * sn - alpha * cs);
        [
            s[2],
            s[3],
            (fx - c * s[2] - k * s[0]) / m,
            (fy - c * s[3] - k * s[1]) / m,
        ]
    };
    let sub = 24u64;
    let h = 1.0 / (rate * sub as f64);
    let start = (2.0 * rate) as u64 * sub;
    let samples = (duration * rate).floor() as u64 + 1;
    let mut s = [0.0; 4];
    let mut out = Vec::with_capacity(samples as usize);
    let add = |s: [f64; 4], k: [f64; 4], a: f64| std::array::from_fn(|i| s[i] + a * k[i]);
    for n in 0..start + (samples - 1) * sub + 1 {
        let t = (n as f64 - start as f64) * h;
        if n >= start && (n - start).is_multiple_of(sub) {
            out.push([s[0], s[1]]);
        }
        let k1 = rhs(t, s);
        let k2 = rhs(t + 0.5 * h, add(s, k1, 0.5 * h));
        let k3 = rhs(t + 0.5 * h, add(s, k2, 0.5 * h));
        let k4 = rhs(t + h, add(s, k3, h));
        s = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    out
}

/// The largest |x| of a record and its sample index.
fn peak(x: &[f64]) -> (f64, usize) {
    x.iter().enumerate().fold(
        (0.0, 0),
        |(m, i), (j, v)| if v.abs() > m { (v.abs(), j) } else { (m, i) },
    )
}

/// A linear rotor run up through its 25 Hz resonance matches RK4 sample by sample; a faster ramp
/// peaks later and lower (Lewis 1932), both above the steady peak at ω_n/√(1 - 2ζ²).
#[test]
fn a_linear_run_up_through_resonance_matches_rk4_and_its_peak_shifts_with_ramp_rate() {
    let (m, c, e_u) = (5.0, 40.0, 1e-6);
    let f_n = 25.0;
    let k = m * (TAU * f_n).powi(2);
    let mut config = Config::default();
    config.set_case(Case::Linear);
    for (key, v) in [
        ("bearing.linear_stiffness_n_per_m", k),
        ("rotor.damping_ns_per_m", c),
        ("rotor.unbalance_eccentricity_um", e_u * 1e6),
        ("rotor.gravity_m_s2", 0.0),
        ("rotor.unbalance_phase_deg", 0.0),
    ] {
        config.set(key, v).unwrap();
    }
    let slip = 0.0033;
    let zeta = c / (2.0 * (k * m).sqrt());
    let steady_peak_rpm = 60.0 * f_n / (1.0 - 2.0 * zeta * zeta).sqrt();
    let mut peaks = Vec::new();
    for duration in [10.0, 40.0] {
        let spec = TransientSpec::runup(10.0, 40.0, duration, false).unwrap();
        let mut xs = Vec::new();
        let mut speeds = Vec::new();
        simulate(&config, &spec, &mut |s| {
            xs.push(s.q[0]);
            speeds.push(s.speed_rpm);
            Ok(())
        })
        .unwrap();
        let reference = rk4_linear(
            m,
            c,
            k,
            e_u,
            (10.0, 40.0, duration),
            1.0 - slip,
            config.solver.sample_rate_hz,
        );
        assert_eq!(xs.len(), reference.len());
        let (ref_peak, ref_at) = peak(&reference.iter().map(|r| r[0]).collect::<Vec<_>>());
        let worst = xs
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b[0]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-4 * ref_peak,
            "ramp {duration} s: |Δx| up to {worst:e} m"
        );
        let (got_peak, got_at) = peak(&xs);
        assert!(
            (got_peak / ref_peak - 1.0).abs() < 1e-3,
            "{got_peak} vs {ref_peak}"
        );
        assert!(got_at.abs_diff(ref_at) <= 1, "{got_at} vs {ref_at}");
        peaks.push((got_peak, speeds[got_at]));
    }
    let (fast, slow) = (peaks[0], peaks[1]);
    assert!(fast.1 > slow.1, "peak speeds {} and {} rpm", fast.1, slow.1);
    assert!(
        slow.1 > steady_peak_rpm,
        "{} rpm vs {steady_peak_rpm}",
        slow.1
    );
    assert!(
        fast.0 < slow.0,
        "peak amplitudes {} and {} m",
        fast.0,
        slow.0
    );
    // Below the steady peak amplitude e_u/(2ζ√(1-ζ²)) of the unbalance response.
    let steady = e_u / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
    assert!(slow.0 < steady, "{} vs {steady}", slow.0);
}

/// With the dynamics frozen, the winding and the core follow the two-node RC network's closed
/// form, the bearing the quadrature t(θ) = ∫ dθ/θ̇(θ) of its own balance, and after a day all
/// three equal the steady `thermal.mode = "computed"` state within 0.05 K.
#[test]
fn a_frozen_warm_up_follows_the_rc_network_and_ends_at_the_computed_state() {
    let config = Config::default();
    let mut spec = TransientSpec::warmup_from(&config, Some(86_400.0), Some(60.0), false).unwrap();
    spec.dynamics = false;
    let warm = quiet(&config, &spec);
    let t = &config.thermal;
    let (cw, cfe) = (
        t.winding_heat_capacity_j_per_k,
        t.core_heat_capacity_j_per_k,
    );
    let (rw, rfe, ric) = (
        t.r_winding_k_per_w,
        t.r_core_k_per_w,
        t.r_winding_core_k_per_w,
    );
    // θ' = A θ + b.
    let a = [
        [-(1.0 / rw + 1.0 / ric) / cw, 1.0 / (ric * cw)],
        [1.0 / (ric * cfe), -(1.0 / rfe + 1.0 / ric) / cfe],
    ];
    let b = [t.winding_loss_w / cw, t.core_loss_w / cfe];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let inf = [
        -(a[1][1] * b[0] - a[0][1] * b[1]) / det,
        -(a[0][0] * b[1] - a[1][0] * b[0]) / det,
    ];
    let (tr, disc) = (
        a[0][0] + a[1][1],
        ((a[0][0] - a[1][1]).powi(2) + 4.0 * a[0][1] * a[1][0]).sqrt(),
    );
    let (l1, l2) = (0.5 * (tr + disc), 0.5 * (tr - disc));
    // e^{At} = (e^{λ1 t}(A - λ2 I) - e^{λ2 t}(A - λ1 I))/(λ1 - λ2), applied to θ0 - θ∞ = -θ∞.
    let closed = |time: f64| -> [f64; 2] {
        let (e1, e2) = ((l1 * time).exp(), (l2 * time).exp());
        let m = |i: usize, j: usize| {
            let id = if i == j { 1.0 } else { 0.0 };
            (e1 * (a[i][j] - l2 * id) - e2 * (a[i][j] - l1 * id)) / (l1 - l2)
        };
        [
            inf[0] - (m(0, 0) * inf[0] + m(0, 1) * inf[1]),
            inf[1] - (m(1, 0) * inf[0] + m(1, 1) * inf[1]),
        ]
    };
    let reference = config.thermal.reference_temperature_c;
    let geometry = BearingGeometry::from_config(&config.bearing).unwrap();
    let network = ThermalNetwork::from_config(&config, &geometry);
    let row0 = &warm.thermal[0];
    let rate = |theta: f64| {
        network.rates(
            &TemperatureRises {
                winding_k: 0.0,
                core_k: 0.0,
                bearing_k: theta,
            },
            row0.speed_rpm,
            row0.bearing_load_n,
        )[2]
    };
    let final_bearing = warm.thermal.last().unwrap().bearing_temperature_c - reference;
    let quadrature = gauss_quad::GaussLegendre::new(40.try_into().unwrap());
    for row in &warm.thermal {
        let [w, core] = closed(row.t_s);
        assert!(
            (row.winding_temperature_c - reference - w).abs() < 1e-6,
            "{row:?} vs {w}"
        );
        assert!(
            (row.core_temperature_c - reference - core).abs() < 1e-6,
            "{row:?} vs {core}"
        );
        let rise = row.bearing_temperature_c - reference;
        if rise < 0.9 * final_bearing {
            // t(θ) in pieces, for the 1/θ̇ that grows toward the steady state.
            let pieces = 20;
            let time: f64 = (0..pieces)
                .map(|p| {
                    let (lo, hi) = (
                        rise * p as f64 / pieces as f64,
                        rise * (p + 1) as f64 / pieces as f64,
                    );
                    quadrature.integrate(lo, hi, |th| 1.0 / rate(th))
                })
                .sum();
            assert!(
                (time / row.t_s - 1.0).abs() < 1e-4,
                "t = {} s: quadrature {time} s",
                row.t_s
            );
        }
    }
    let mut computed = config.clone();
    computed.thermal.mode = ThermalMode::Computed;
    let steady = motordyn::Model::prepare(&computed).unwrap().thermal;
    let last = warm.summary.final_state;
    for (got, want) in [
        (last.bearing_temperature_c, steady.bearing_temperature_c),
        (last.core_temperature_c, steady.core_temperature_c),
        (
            last.winding_temperature_c,
            steady.winding_temperature_c.unwrap(),
        ),
    ] {
        assert!(
            (got - want).abs() < 0.05,
            "{got} °C vs the computed {want} °C"
        );
    }
}

/// A synthetic chirp x = Σ A_k cos(o_k θ + φ_k), θ from 5 to 35 rev/s over 30 s: every block
/// recovers each order's amplitude within 0.5 % and phase within 0.5°; through a tacho the
/// amplitudes too.
#[test]
fn a_chirp_of_known_orders_is_recovered() {
    let fvc = 3.58;
    let lines: [(f64, [f64; 2], [f64; 2]); 4] = [
        (1.0, [3.0, 1.2], [0.3, -1.1]),
        (2.0, [1.5, 0.7], [-1.0, 2.5]),
        (fvc, [0.4, 0.25], [2.0, 0.4]),
        (3.0, [0.2, 0.1], [0.0, 1.0]),
    ];
    let rate = 2049.0;
    let theta = |t: f64| TAU * (5.0 * t + 0.5 * t * t);
    let signal = |th: f64, axis: usize| -> f64 {
        lines
            .iter()
            .map(|(o, a, p)| a[axis] * (o * th + p[axis]).cos())
            .sum()
    };
    let n = (30.0 * rate) as usize;
    let times: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
    let tacho: Vec<f64> = times.iter().map(|&t| theta(t).cos()).collect();
    let tacho_angle = angle_from_tacho(&times, &tacho).unwrap();
    for (angles, check_phase) in [
        (times.iter().map(|&t| theta(t)).collect::<Vec<_>>(), true),
        (tacho_angle, false),
    ] {
        let mut tracker = OrderTracker::new(OrderSettings::standard(fvc, 2.0066, 8));
        for (i, &t) in times.iter().enumerate() {
            let th = theta(t);
            tracker.push(t, angles[i], 10.0, signal(th, 0), signal(th, 1));
        }
        let tracking = tracker.finish();
        assert!(tracking.rows.len() > 50);
        for row in &tracking.rows {
            for (k, (_, a, p)) in lines.iter().take(3).enumerate() {
                for axis in 0..2 {
                    let v = row.values[k][axis];
                    assert!(
                        (v.amplitude / a[axis] - 1.0).abs() < 5e-3,
                        "t = {}: order {k} axis {axis}: {} vs {}",
                        row.t_s,
                        v.amplitude,
                        a[axis]
                    );
                    if check_phase {
                        let d = (v.phase_deg.to_radians() - p[axis]).rem_euclid(TAU);
                        let d = d.min(TAU - d).to_degrees();
                        assert!(
                            d < 0.5,
                            "t = {}: order {k} axis {axis}: phase off by {d}°",
                            row.t_s
                        );
                    }
                }
            }
            // The block's mean speed against the chirp's at the block's middle.
            let want = 60.0 * (5.0 + row.t_s);
            assert!(
                (row.speed_rpm / want - 1.0).abs() < 2e-3,
                "{} vs {want}",
                row.speed_rpm
            );
        }
    }
}

/// Every figure of thermal.csv and orders.csv changes by less than 0.2 % when the thermal step
/// is halved, over a 300 s warm-up: for the balanced motor (e_u = 10 µm) every one, and for the
/// 400 µm rig every one but the small f_vc line, which changes as much when only the
/// integrator's tolerance is tightened (the record's own sensitivity, docs §6.6).
#[test]
fn halving_the_thermal_step_changes_no_reported_figure_by_0_2_percent() {
    for (e_u, skip_fvc) in [(10.0, false), (400.0, true)] {
        let mut config = Config::default();
        config.set("rotor.unbalance_eccentricity_um", e_u).unwrap();
        let run = |step: f64| {
            quiet(
                &config,
                &TransientSpec::warmup_from(&config, Some(300.0), Some(step), true).unwrap(),
            )
        };
        let (coarse, fine) = (run(10.0), run(5.0));
        let reference = config.thermal.reference_temperature_c;
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        for a in &coarse.thermal {
            let b = fine
                .thermal
                .iter()
                .find(|r| (r.t_s - a.t_s).abs() < 1e-9)
                .unwrap();
            for (name, x, y) in [
                (
                    "bearing rise",
                    a.bearing_temperature_c - reference,
                    b.bearing_temperature_c - reference,
                ),
                (
                    "core rise",
                    a.core_temperature_c - reference,
                    b.core_temperature_c - reference,
                ),
                (
                    "clearance",
                    a.clearance_per_side_um,
                    b.clearance_per_side_um,
                ),
                ("air gap", a.air_gap_mm, b.air_gap_mm),
                ("friction heat", a.friction_heat_w, b.friction_heat_w),
            ] {
                assert!(
                    rel(x, y) < 2e-3,
                    "e_u {e_u}, t = {}: {name} {x} vs {y}",
                    a.t_s
                );
            }
        }
        assert_eq!(coarse.orders.rows.len(), fine.orders.rows.len());
        for (a, b) in coarse.orders.rows.iter().zip(&fine.orders.rows) {
            assert!((a.t_s - b.t_s).abs() < 1e-6);
            let orders = if skip_fvc { 2 } else { 3 };
            for k in 0..orders {
                for axis in 0..2 {
                    let (x, y) = (a.values[k][axis].amplitude, b.values[k][axis].amplitude);
                    assert!(
                        rel(x, y) < 2e-3,
                        "e_u {e_u}, t = {}: order {k} axis {axis}: {x} vs {y}",
                        a.t_s
                    );
                }
            }
        }
    }
}
