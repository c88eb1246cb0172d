//! Lyapunov exponents (docs/model.md §12) against published and exact values: the Lorenz
//! system's largest exponent 0.9056 and its exact sum -(σ + 1 + β), and a linear damped rotor's
//! exponents, the real part -c/(2m) of its eigenvalues.

use motordyn::dynamics::{lyapunov_exponents, LyapunovSettings, Variational};
use motordyn::run::Integrator;
use motordyn::solve::Dop853Settings;
use motordyn::{Case, Config, Model};

/// Lorenz (1963) at σ = 10, ρ = 28, β = 8/3.
struct Lorenz;

impl Variational<3> for Lorenz {
    type Context = ();
    fn context(&self, _t: f64) {}
    fn rhs(&self, _: &(), y: &[f64; 3]) -> [f64; 3] {
        let (s, r, b) = (10.0, 28.0, 8.0 / 3.0);
        [
            s * (y[1] - y[0]),
            y[0] * (r - y[2]) - y[1],
            y[0] * y[1] - b * y[2],
        ]
    }
    fn jacobian(&self, _: &(), y: &[f64; 3]) -> [[f64; 3]; 3] {
        let (s, r, b) = (10.0, 28.0, 8.0 / 3.0);
        [[-s, s, 0.0], [r - y[2], -1.0, -y[0]], [y[1], y[0], -b]]
    }
}

/// λ1 = 0.9056 (Sprott, *Chaos and Time-Series Analysis*, 2003, Table A.1; Wolf et al. 1985
/// give 0.9057 for ln-based exponents) within 2 %, and λ1 + λ2 + λ3 = tr J = -(σ + 1 + β)
/// exactly, within 0.5 %.
#[test]
fn the_lorenz_systems_exponents() {
    let settings = Dop853Settings {
        rtol: 1e-10,
        atol_displacement: 1e-10,
        atol_velocity: 1e-10,
        max_step: 0.01,
        max_steps: 100_000_000,
    };
    let spectrum = lyapunov_exponents::<_, 3, 3, 12>(
        &Lorenz,
        [1.0, 1.0, 20.0],
        0.0,
        &[1e-10; 3],
        &settings,
        &LyapunovSettings {
            transient_s: 20.0,
            duration_s: 1000.0,
            interval_s: 0.5,
            atol_tangent: 1e-10,
        },
    )
    .unwrap();
    let l = &spectrum.lyapunov_per_s;
    assert!((l[0] / 0.9056 - 1.0).abs() < 0.02, "{l:?}");
    assert!(l[1].abs() < 0.02, "{l:?}");
    let sum: f64 = l.iter().sum();
    assert!(
        (sum / -(10.0 + 1.0 + 8.0 / 3.0) - 1.0).abs() < 5e-3,
        "{sum}"
    );
    // One estimate per interval after the transient, already within 5 % at half the run.
    assert_eq!(spectrum.history.len(), 2000);
    let (t_half, half) = &spectrum.history[999];
    assert!((t_half - 520.0).abs() < 1e-9, "{t_half}");
    assert!((half[0] / 0.9056 - 1.0).abs() < 0.05, "{half:?}");
}

/// On linear springs, without the pull, the rotor is linear: all four exponents are the real
/// part -c/(2m) of its eigenvalues (an underdamped isotropic rotor), within 1 %.
#[test]
fn a_linear_damped_rotors_exponents_are_minus_c_over_2m() {
    let mut config = Config::default();
    config.set_case(Case::Linear);
    let model = Model::prepare(&config).unwrap();
    let Integrator::Dop853(settings) = model.integrator else {
        panic!("dop853 by default")
    };
    let rotor = motordyn::dynamics::RigidVariational {
        system: &model.system,
    };
    let q = model.equilibrium.position;
    let atol = [
        settings.atol_displacement,
        settings.atol_displacement,
        settings.atol_velocity,
        settings.atol_velocity,
    ];
    let spectrum = lyapunov_exponents::<_, 4, 4, 20>(
        &rotor,
        [q[0], q[1], 0.0, 0.0],
        0.0,
        &atol,
        &settings,
        &LyapunovSettings {
            transient_s: 0.1,
            duration_s: 2.0,
            interval_s: 0.01,
            atol_tangent: 1e-9,
        },
    )
    .unwrap();
    let want = -config.rotor.damping_ns_per_m / (2.0 * config.rotor.mass_kg);
    for l in &spectrum.lyapunov_per_s {
        assert!(
            (l / want - 1.0).abs() < 0.01,
            "{:?} vs {want}",
            spectrum.lyapunov_per_s
        );
    }
}
