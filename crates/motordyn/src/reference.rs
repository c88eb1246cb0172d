//! Reference problems with independent answers (closed forms, direct quadrature, published worked
//! examples), shared by the tests and the benchmarks. Nothing here calls the model code.

use num_complex::Complex64;
use std::f64::consts::PI;

use crate::config::Config;
use crate::model::magnetic::VACUUM_PERMEABILITY;

/// Steady unbalance response of the linear Jeffcott rotor (docs/model.md §5):
/// m q̈ + c q̇ + k q = m e ω² (cos, sin)(ω t + φ). Returns the complex amplitudes (X_x, X_y) such that
/// x(t) = Re(X_x e^{iωt}), y(t) = Re(X_y e^{iωt}); |X| = m e ω² / |k - mω² + icω|.
pub fn jeffcott_response(
    mass: f64,
    damping: f64,
    stiffness: f64,
    eccentricity: f64,
    omega: f64,
    phase: f64,
) -> (Complex64, Complex64) {
    let receptance = Complex64::new(stiffness - mass * omega * omega, damping * omega).inv();
    let force = mass * eccentricity * omega * omega;
    let fx = Complex64::from_polar(force, phase);
    let fy = Complex64::from_polar(force, phase - PI / 2.0);
    (fx * receptance, fy * receptance)
}

/// R L ∮ B²/(2μ0) (cos α, sin α) dα with B = Λ(α) F_j cos(ωt - pα), by the trapezoidal rule on
/// `points` gap angles (spectrally accurate for this periodic integrand).
fn maxwell_stress_quadrature(
    rotor_radius: f64,
    core_length: f64,
    mmf: f64,
    pole_pairs: u32,
    omega_t: f64,
    points: usize,
    permeance: impl Fn(f64) -> f64,
) -> [f64; 2] {
    let h = 2.0 * PI / points as f64;
    let (mut fx, mut fy) = (0.0, 0.0);
    for i in 0..points {
        let alpha = i as f64 * h;
        let b = permeance(alpha) * mmf * (omega_t - pole_pairs as f64 * alpha).cos();
        let stress = b * b / (2.0 * VACUUM_PERMEABILITY);
        fx += stress * alpha.cos();
        fy += stress * alpha.sin();
    }
    [
        rotor_radius * core_length * fx * h,
        rotor_radius * core_length * fy * h,
    ]
}

/// The UMP by direct quadrature of the Maxwell stress (docs/model.md §4) with the exact permeance
/// Λ = μ0 / (δ0 - x cos α - y sin α).
#[allow(clippy::too_many_arguments)]
pub fn maxwell_stress_pull(
    rotor_radius: f64,
    core_length: f64,
    air_gap: f64,
    mmf: f64,
    pole_pairs: u32,
    omega_t: f64,
    q: [f64; 2],
    points: usize,
) -> [f64; 2] {
    maxwell_stress_quadrature(
        rotor_radius,
        core_length,
        mmf,
        pole_pairs,
        omega_t,
        points,
        |alpha| VACUUM_PERMEABILITY / (air_gap - q[0] * alpha.cos() - q[1] * alpha.sin()),
    )
}

/// The pull by quadrature of the Maxwell stress with the permeance series cut after Λ3 (the
/// `guo4` form of docs/model.md §4): Λ = Λ0 + Σ_{n=1..3} Λn cos n(α - γ), Λ0 = μ0/(δ0 s),
/// Λn = 2μ0 ρⁿ/(δ0 s), s = √(1-ε²), ρ = (1 - s)/ε.
#[allow(clippy::too_many_arguments)]
pub fn truncated_permeance_pull(
    rotor_radius: f64,
    core_length: f64,
    air_gap: f64,
    mmf: f64,
    pole_pairs: u32,
    omega_t: f64,
    q: [f64; 2],
    points: usize,
) -> [f64; 2] {
    let eps = q[0].hypot(q[1]) / air_gap;
    let gamma = q[1].atan2(q[0]);
    let s = (1.0 - eps * eps).sqrt();
    let rho = (1.0 - s) / eps;
    let lambda0 = VACUUM_PERMEABILITY / (air_gap * s);
    maxwell_stress_quadrature(
        rotor_radius,
        core_length,
        mmf,
        pole_pairs,
        omega_t,
        points,
        |alpha| {
            let harmonics: f64 = (1..=3)
                .map(|n| 2.0 * rho.powi(n) * (n as f64 * (alpha - gamma)).cos())
                .sum();
            lambda0 * (1.0 + harmonics)
        },
    )
}

/// Stribeck's approximation of the maximum ball deflection (Harris), µm:
/// δ = 4.36e-4 Q_max^(2/3) / D^(1/3) mm with Q_max = 4.37 F / Z (N, mm).
pub fn stribeck_deflection_um(load_n: f64, balls: u32, ball_diameter_mm: f64) -> f64 {
    let q_max = 4.37 * load_n / balls as f64;
    4.36e-4 * q_max.powf(2.0 / 3.0) / ball_diameter_mm.cbrt() * 1e3
}

/// Undamped linear free vibration from rest at q0: q(t) = q0 cos(ω_n t), energy ½ k |q0|².
pub fn free_vibration(q0: [f64; 2], natural_frequency: f64, t: f64) -> [f64; 2] {
    let c = (natural_frequency * t).cos();
    [q0[0] * c, q0[1] * c]
}

/// m q̈ + k q = m a cos(Ω t) from rest at q0, one axis: the exact solution
/// q(t) = (q0 - Q) cos ω_n t + Q cos Ω t, Q = a/(ω_n² - Ω²), ω_n = √(k/m) ≠ Ω.
pub fn forced_vibration(q0: f64, natural_frequency: f64, accel: f64, forcing: f64, t: f64) -> f64 {
    let amplitude = accel / (natural_frequency.powi(2) - forcing.powi(2));
    (q0 - amplitude) * (natural_frequency * t).cos() + amplitude * (forcing * t).cos()
}

/// The Jacobian ∂F_row/∂q_axis of `force` at `q` by central differences of step `h` (error
/// O(h²) for a smooth force); every analytic Jacobian of the force models is tested against it.
pub fn central_difference_jacobian(
    force: impl Fn([f64; 2]) -> [f64; 2],
    q: [f64; 2],
    h: f64,
) -> [[f64; 2]; 2] {
    let mut jacobian = [[0.0; 2]; 2];
    for axis in 0..2 {
        let (mut up, mut down) = (q, q);
        up[axis] += h;
        down[axis] -= h;
        let (fu, fd) = (force(up), force(down));
        for row in 0..2 {
            jacobian[row][axis] = (fu[row] - fd[row]) / (2.0 * h);
        }
    }
    jacobian
}

/// One line of a synthetic record: a cos(2π f t + φ), amplitude in µm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tone {
    /// Frequency, Hz.
    pub hz: f64,
    /// Amplitude, µm.
    pub amplitude_um: f64,
    /// Cosine phase, rad.
    pub phase_rad: f64,
}

impl Tone {
    /// a sin(2π f t): a tone with phase −π/2.
    pub fn sine(hz: f64, amplitude_um: f64) -> Self {
        Tone {
            hz,
            amplitude_um,
            phase_rad: -PI / 2.0,
        }
    }
}

/// The synthetic signal Σ a cos(2π f t + φ) of `tones` at time `t`, µm: the one generator of
/// the records that the tests and benchmarks of measured-record analysis feed in.
pub fn synthetic_um(tones: &[Tone], t: f64) -> f64 {
    tones
        .iter()
        .map(|k| k.amplitude_um * (2.0 * PI * k.hz * t + k.phase_rad).cos())
        .sum()
}

/// Rotor and supply frequency (Hz) of the rig's 2-pole motor at `speed_rpm` with the no-load
/// slip 0.0033 (docs/model.md §1, §8): the lines a synthetic rig record carries.
pub fn rig_frequencies_hz(speed_rpm: f64) -> (f64, f64) {
    let rotor_hz = speed_rpm / 60.0;
    (rotor_hz, rotor_hz / (1.0 - 0.0033))
}

/// A reference problem: a configuration, and what an independent derivation says its run gives.
/// The tests check the model against [`ReferenceCase::expected`]; the benchmarks time the same
/// configurations.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceCase {
    /// A short name for messages.
    pub name: String,
    /// The configuration to run.
    pub config: Config,
    /// What its run must give.
    pub expected: Expected,
}

/// What a reference case must give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Expected {
    /// The steady unbalance response of a linear rotor ([`jeffcott_response`]): the complex
    /// amplitudes of x and y at f_r, m, and the static sag m g / k, m (negative: y is up).
    SteadyUnbalance {
        /// X_x, m: x(t) = Re(X_x e^{iω_r t}).
        x_m: Complex64,
        /// X_y, m.
        y_m: Complex64,
        /// Mean of y, m.
        sag_m: f64,
    },
    /// The Hertz contact constant K_n of the configuration's bearing geometry (docs/model.md §3).
    ContactStiffness {
        /// K_n, N/m^1.5.
        n_per_m1_5: f64,
        /// Allowed relative deviation (the worked value's rounding).
        rel_tol: f64,
    },
    /// The static radial deflection of one bearing of the configuration's geometry and
    /// clearance, one ball on the load line (docs/model.md §3 worked table).
    StaticDeflection {
        /// Radial load on the bearing, N.
        load_n: f64,
        /// Deflection of the ring, µm.
        deflection_um: f64,
        /// Allowed relative deviation (the table's rounding).
        rel_tol: f64,
    },
    /// The steady temperature rises of the rotor network for the configuration's losses and
    /// resistances (docs/model.md §2.1 worked example): computed-mode temperatures minus ambient.
    RotorNetwork {
        /// Winding rise θ_w, K.
        winding_rise_k: f64,
        /// Core rise θ_fe, K.
        core_rise_k: f64,
        /// Allowed deviation (the example's rounding), K.
        tol_k: f64,
    },
    /// The pull on the rotor displaced to `q_m` at time `time_s`, by direct quadrature of the
    /// Maxwell stress with the exact permeance ([`maxwell_stress_pull`]).
    MaxwellPull {
        /// Rotor displacement (x, y), m.
        q_m: [f64; 2],
        /// Time, s (the pulsation's phase 2 ω_s t).
        time_s: f64,
        /// Force (x, y) on the rotor, N.
        force_n: [f64; 2],
    },
}

fn with_values(mut config: Config, values: &[(&str, f64)]) -> Config {
    for (key, value) in values {
        config.set(key, *value).expect("a valid reference value");
    }
    config
}

/// The 6205's Hertz constant from its geometry, with the default conformities (0.52) and with an
/// outer conformity of 0.53 (docs/model.md §3: 9.30e9 and 8.69e9 N/m^1.5, Harris & Kotzalas'
/// elliptic-contact formulas evaluated independently).
pub fn hertz_constant_cases() -> Vec<ReferenceCase> {
    [(0.52, 9.30e9), (0.53, 8.69e9)]
        .into_iter()
        .map(|(outer_conformity, n_per_m1_5)| ReferenceCase {
            name: format!("6205 Hertz constant, f_o = {outer_conformity}"),
            config: with_values(
                Config::default(),
                &[("bearing.outer_conformity", outer_conformity)],
            ),
            expected: Expected::ContactStiffness {
                n_per_m1_5,
                rel_tol: 0.01,
            },
        })
        .collect()
}

/// Static radial deflection of one 6205 (K_n = 9.30e9 N/m^1.5, one ball on the load line) at
/// G_r = 0, 10 and 20 µm under 100, 500 and 1000 N, from the worked table of docs/model.md §3.
pub fn static_deflection_cases() -> Vec<ReferenceCase> {
    const TABLE: [(f64, [(f64, f64); 3]); 3] = [
        (0.0, [(100.0, 3.02), (500.0, 8.82), (1000.0, 14.00)]),
        (10.0, [(100.0, 8.77), (500.0, 14.65), (1000.0, 19.88)]),
        (20.0, [(100.0, 14.38), (500.0, 20.37), (1000.0, 25.62)]),
    ];
    TABLE
        .into_iter()
        .flat_map(|(clearance_um, rows)| {
            rows.into_iter()
                .map(move |(load_n, deflection_um)| ReferenceCase {
                    name: format!("6205 deflection, G_r = {clearance_um} µm, F = {load_n} N"),
                    config: with_values(
                        Config::default(),
                        &[("bearing.radial_clearance_um", clearance_um)],
                    ),
                    expected: Expected::StaticDeflection {
                        load_n,
                        deflection_um,
                        rel_tol: 0.01,
                    },
                })
        })
        .collect()
}

/// The rotor network of docs/model.md §2.1, worked: P_w = 20 W, P_fe = 15 W, R_w = 1.2,
/// R_fe = 0.9, R_ic = 0.3 K/W give θ_w = 18.75 K and θ_fe = 17.44 K (hand solution of the two
/// node balances).
pub fn rotor_network_case() -> ReferenceCase {
    let mut config = with_values(
        Config::default(),
        &[
            ("thermal.winding_loss_w", 20.0),
            ("thermal.core_loss_w", 15.0),
            ("thermal.r_winding_k_per_w", 1.2),
            ("thermal.r_core_k_per_w", 0.9),
            ("thermal.r_winding_core_k_per_w", 0.3),
        ],
    );
    config
        .set("thermal.mode", "computed")
        .expect("a valid reference value");
    ReferenceCase {
        name: "rotor network worked example".into(),
        config,
        expected: Expected::RotorNetwork {
            winding_rise_k: 18.75,
            core_rise_k: 17.44,
            tol_k: 0.005,
        },
    }
}

/// The pull of the default motor (exact permeance) with p = 1, 2, 3 at f_s = 20 Hz, at
/// eccentricities 0.01-0.56 of the gap in several directions and times, against direct
/// quadrature of the Maxwell stress on 4096 gap angles (docs/model.md §4). The geometry is read
/// at the reference temperature, where the thermal state leaves it unexpanded.
pub fn maxwell_pull_cases() -> Vec<ReferenceCase> {
    let supply_hz = 20.0;
    let mut cases = Vec::new();
    for pole_pairs in [1_u32, 2, 3] {
        let mut config = Config::default();
        config
            .set("motor.pole_pairs", i64::from(pole_pairs))
            .expect("a valid reference value");
        config
            .set_operating(crate::config::OperatingSpec::Supply {
                supply_frequency_hz: supply_hz,
                slip: None,
            })
            .expect("a valid reference operating point");
        let m = &config.motor;
        let (radius, length, gap) = (
            m.rotor_radius_mm * 1e-3,
            m.core_length_mm * 1e-3,
            m.air_gap_mm * 1e-3,
        );
        let mmf = match m.magnetisation {
            crate::config::Magnetisation::Flux(b0) => b0 * gap / VACUUM_PERMEABILITY,
            crate::config::Magnetisation::Mmf(f) => f,
        };
        for eps in [0.01, 0.1, 0.3, 0.56] {
            for (direction, time_s) in [(0.3, 0.0), (2.1, 0.0123), (-1.2, 0.04)] {
                let q_m = [
                    eps * gap * f64::cos(direction),
                    eps * gap * f64::sin(direction),
                ];
                let omega_t = 2.0 * PI * supply_hz * time_s;
                let force_n =
                    maxwell_stress_pull(radius, length, gap, mmf, pole_pairs, omega_t, q_m, 4096);
                cases.push(ReferenceCase {
                    name: format!("Maxwell pull, p = {pole_pairs}, ε = {eps}, γ = {direction}"),
                    config: config.clone(),
                    expected: Expected::MaxwellPull {
                        q_m,
                        time_s,
                        force_n,
                    },
                });
            }
        }
    }
    cases
}

/// The `linear` case with a soft support (k = 2e6 N/m, ω_n = 6040 rpm) at 1196, 3000 and
/// 5860 rpm, the last near resonance, with e_u = 10 µm at 30°, against the closed-form Jeffcott
/// steady state (docs/model.md §5).
pub fn linear_jeffcott_cases() -> Vec<ReferenceCase> {
    let stiffness = 2.0e6;
    let (e_u, phase_deg) = (10e-6, 30.0_f64);
    [1196.0, 3000.0, 5860.0]
        .into_iter()
        .map(|speed_rpm| {
            let mut config = Config::default();
            for (key, value) in [
                ("operating.speed_rpm", speed_rpm),
                ("bearing.linear_stiffness_n_per_m", stiffness),
                ("rotor.unbalance_phase_deg", phase_deg),
                ("rotor.unbalance_eccentricity_um", e_u * 1e6),
            ] {
                config.set(key, value).expect("a valid reference value");
            }
            config
                .set("solver.samples", 8192)
                .expect("a valid reference value");
            config.set_case(crate::config::Case::Linear);
            let r = &config.rotor;
            let omega = speed_rpm / 60.0 * 2.0 * PI;
            let (x_m, y_m) = jeffcott_response(
                r.mass_kg,
                r.damping_ns_per_m,
                stiffness,
                e_u,
                omega,
                phase_deg.to_radians(),
            );
            let sag_m = -r.mass_kg * r.gravity_m_s2 / stiffness;
            ReferenceCase {
                name: format!("linear Jeffcott at {speed_rpm} rpm"),
                config,
                expected: Expected::SteadyUnbalance { x_m, y_m, sag_m },
            }
        })
        .collect()
}

/// A uniform beam's section and material, SI: for the closed forms of beam vibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformBeam {
    /// Length L, m.
    pub length: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Shear coefficient κ.
    pub shear_coefficient: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Area A, m².
    pub area: f64,
    /// Second moment of area I, m⁴.
    pub second_moment: f64,
}

/// β_n L of the free-free Euler-Bernoulli beam, the roots of cos βL cosh βL = 1 (Blevins,
/// Formulas for Natural Frequency and Mode Shape, 1979, Table 8-1).
pub const FREE_FREE_BETA_L: [f64; 4] =
    [4.730_040_745, 7.853_204_624, 10.995_607_838, 14.137_165_491];

impl UniformBeam {
    /// √(EI/ρA), m²/s.
    fn wave_constant(&self) -> f64 {
        (self.youngs_modulus * self.second_moment / (self.density * self.area)).sqrt()
    }

    /// The n-th pinned-pinned Euler-Bernoulli natural frequency (nπ/L)² √(EI/ρA), rad/s.
    pub fn pinned_frequency(&self, n: u32) -> f64 {
        (f64::from(n) * PI / self.length).powi(2) * self.wave_constant()
    }

    /// The n-th free-free Euler-Bernoulli natural frequency (β_n L / L)² √(EI/ρA), rad/s
    /// (n from 1, at most 4).
    pub fn free_free_frequency(&self, n: usize) -> f64 {
        (FREE_FREE_BETA_L[n - 1] / self.length).powi(2) * self.wave_constant()
    }

    /// The n-th pinned-pinned Timoshenko bending frequency, rad/s: with w = W sin kz,
    /// ψ = Ψ cos kz, k = nπ/L, the lower root in ω² of
    /// (ρ²AI/(κGA)) ω⁴ − (ρA + ρI k² + ρA EI k²/(κGA)) ω² + EI k⁴ = 0
    /// (Timoshenko 1921; Han, Benaroya & Wei 1999, J. Sound Vib. 225, 935-988).
    pub fn timoshenko_pinned_frequency(&self, n: u32) -> f64 {
        let k = f64::from(n) * PI / self.length;
        let (ra, ri) = (self.density * self.area, self.density * self.second_moment);
        let kga = self.shear_coefficient * self.shear_modulus * self.area;
        let ei = self.youngs_modulus * self.second_moment;
        let a = ra * ri / kga;
        let b = ra + ri * k * k + ra * ei * k * k / kga;
        let c = ei * k.powi(4);
        // The lower root, written to avoid cancellation: 2c / (b + √(b² − 4ac)).
        (2.0 * c / (b + (b * b - 4.0 * a * c).sqrt())).sqrt()
    }

    /// The stiffness of the simply supported beam to a central load, bending and shear:
    /// 1 / (L³/(48 EI) + L/(4 κ G A)), N/m (Timoshenko & Gere, Mechanics of Materials).
    pub fn central_stiffness(&self) -> f64 {
        let l = self.length;
        1.0 / (l.powi(3) / (48.0 * self.youngs_modulus * self.second_moment)
            + l / (4.0 * self.shear_coefficient * self.shear_modulus * self.area))
    }

    /// The tip stiffness of the massless cantilever, coordinates (w, θ): the inverse of the
    /// flexibility [[L³/3EI + L/κGA, L²/2EI], [L²/2EI, L/EI]] (bending and shear).
    pub fn cantilever_tip_stiffness(&self) -> [[f64; 2]; 2] {
        let l = self.length;
        let ei = self.youngs_modulus * self.second_moment;
        let kga = self.shear_coefficient * self.shear_modulus * self.area;
        let f = [
            [l.powi(3) / (3.0 * ei) + l / kga, l * l / (2.0 * ei)],
            [l * l / (2.0 * ei), l / ei],
        ];
        let det = f[0][0] * f[1][1] - f[0][1] * f[1][0];
        [
            [f[1][1] / det, -f[0][1] / det],
            [-f[1][0] / det, f[0][0] / det],
        ]
    }
}

/// The whirl frequencies (rad/s, ascending) of a rigid disk (mass m, diametral I_d, polar I_p)
/// at the tip of a massless cantilever of tip stiffness `k`, spinning at Ω: the positive roots ω
/// of (k₁₁ − m ω²)(k₂₂ − I_d ω² ± I_p Ω ω) − k₁₂² = 0, + for forward whirl and − for backward
/// (Lalanne & Ferraris, Rotordynamics Prediction in Engineering, 2nd ed. 1998, §2.3; Genta,
/// Dynamics of Rotating Systems, 2005, §4.6). Found by bisection on a fine grid.
pub fn overhung_disk_whirl(
    k: [[f64; 2]; 2],
    mass: f64,
    diametral_inertia: f64,
    polar_inertia: f64,
    spin: f64,
    forward: bool,
) -> Vec<f64> {
    let sign = if forward { 1.0 } else { -1.0 };
    let det = |w: f64| {
        (k[0][0] - mass * w * w)
            * (k[1][1] - diametral_inertia * w * w + sign * polar_inertia * spin * w)
            - k[0][1] * k[1][0]
    };
    // Above ω_max every term is dominated by m I_d ω⁴ > 0: no root beyond it.
    let top = 10.0 * ((k[0][0] / mass).sqrt() + (k[1][1] / diametral_inertia).sqrt())
        + polar_inertia * spin / diametral_inertia;
    let steps = 200_000;
    let mut roots = Vec::new();
    let mut previous = (0.0, det(0.0));
    for i in 1..=steps {
        let w = top * f64::from(i) / f64::from(steps);
        let d = det(w);
        if d.signum() != previous.1.signum() {
            let (mut lo, mut hi) = (previous.0, w);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if det(mid).signum() == det(lo).signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        previous = (w, d);
    }
    roots
}
