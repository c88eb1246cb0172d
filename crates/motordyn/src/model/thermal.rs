//! Thermal model (docs/model.md §2): the rotor's two-node network, bearing friction heat (Walther
//! viscosity, Palmgren torques, spin and gyroscopic moments), the bearing heat balance, and the
//! thermal expansion of the balls and the rotor core.

use roots::{find_root_brent, SimpleConvergency};
use serde::Serialize;
use std::f64::consts::PI;

use crate::config::{check_derived, Config, ThermalMode};
use crate::error::{ConfigError, Error, SolverError};
use crate::model::bearing::BearingGeometry;

/// Steady temperature rises (K) of the rotor windings and core (§2.1):
/// P_w = θ_w/R_w + (θ_w - θ_fe)/R_ic, P_fe = θ_fe/R_fe + (θ_fe - θ_w)/R_ic, in closed form.
pub fn rotor_network(p_w: f64, p_fe: f64, r_w: f64, r_fe: f64, r_ic: f64) -> (f64, f64) {
    let sum = r_w + r_fe + r_ic;
    let theta_w = (p_w * r_w * (r_fe + r_ic) + p_fe * r_w * r_fe) / sum;
    let theta_fe = (p_fe * r_fe * (r_w + r_ic) + p_w * r_w * r_fe) / sum;
    (theta_w, theta_fe)
}

/// Walther / ASTM D341 viscosity-temperature law: log10 log10(ν + 0.7) = A - B log10(T_K).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct Walther {
    /// Constant A.
    pub a: f64,
    /// Slope B, per decade of absolute temperature.
    pub b: f64,
}

impl Walther {
    /// Fit through ν40 and ν100 (cSt).
    pub(crate) fn fit(nu40_cst: f64, nu100_cst: f64) -> Self {
        let w = |nu: f64| (nu + 0.7).log10().log10();
        let (t40, t100) = (313.15_f64.log10(), 373.15_f64.log10());
        let b = (w(nu40_cst) - w(nu100_cst)) / (t100 - t40);
        Walther {
            a: w(nu40_cst) + b * t40,
            b,
        }
    }

    /// ν at `t_c` °C, cSt.
    pub(crate) fn viscosity_cst(&self, t_c: f64) -> f64 {
        10f64.powf(10f64.powf(self.a - self.b * (t_c + 273.15).log10())) - 0.7
    }
}

/// Palmgren viscous friction torque (N·mm; ν cSt, n rpm, d_m mm), after Palmgren, *Ball and
/// Roller Bearing Engineering* (3rd ed., 1959), as given by Harris & Kotzalas (2006, friction ch.):
/// M_v = 1e-7 f0 (ν n)^(2/3) d_m³ for ν n ≥ 2000, else 160e-7 f0 d_m³.
pub(crate) fn viscous_torque_nmm(
    f0: f64,
    nu_cst: f64,
    speed_rpm: f64,
    pitch_diameter_mm: f64,
) -> f64 {
    let dm3 = pitch_diameter_mm.powi(3);
    let nu_n = nu_cst * speed_rpm;
    if nu_n >= 2000.0 {
        1e-7 * f0 * nu_n.powf(2.0 / 3.0) * dm3
    } else {
        160e-7 * f0 * dm3
    }
}

/// Palmgren load torque (N·mm): M_l = f1 P1 d_m with f1 = 0.0007 (P0/C0)^0.5 (deep groove).
pub(crate) fn load_torque_nmm(
    radial_load_n: f64,
    static_rating_n: f64,
    pitch_diameter_mm: f64,
) -> f64 {
    0.0007 * (radial_load_n / static_rating_n).sqrt() * radial_load_n * pitch_diameter_mm
}

/// Everything the bearing heat balance needs, SI unless the name says otherwise.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BearingHeatInputs {
    /// Rotor speed n, in rpm.
    pub speed_rpm: f64,
    /// Viscosity law of the base oil (§2.2).
    pub lubricant: Walther,
    /// Palmgren lubrication factor f0.
    pub f0: f64,
    /// Pitch diameter d_m, in mm.
    pub pitch_diameter_mm: f64,
    /// Ball diameter D_b0 at the reference temperature, m.
    pub ball_diameter: f64,
    /// Balls per bearing N.
    pub balls: u32,
    /// ω_R/ω_r.
    pub ball_spin_ratio: f64,
    /// P0 = P1, radial load per bearing, N.
    pub radial_load_n: f64,
    /// Static load rating C0, N.
    pub static_rating_n: f64,
    /// Σ M_s ω_s, W: zero for a radially loaded deep-groove bearing (ω_s = 0).
    pub spin_heat_w: f64,
    /// Housing (end shield) diameter D_h, m.
    pub housing_diameter: f64,
    /// Housing width B_h, m.
    pub housing_width: f64,
    /// Bore diameter d, m.
    pub bore_diameter: f64,
    /// Thermal conductivity of air k_air, W/(m·K).
    pub air_conductivity: f64,
    /// Kinematic viscosity of air ν_air, m²/s.
    pub air_kinematic_viscosity: f64,
    /// Reference (ambient) temperature T_ref, °C.
    pub reference_temperature_c: f64,
}

/// The solved bearing heat balance of one bearing (§2.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BearingHeat {
    /// Bearing temperature rise ΔT_b above T_ref, K.
    pub temperature_rise_k: f64,
    /// Friction heat H generated, W.
    pub heat_w: f64,
    /// Heat removed through the housing and the balls at ΔT_b, W (equal to `heat_w` at the root).
    pub heat_removed_w: f64,
    /// Viscous torque M_v, in N·mm.
    pub viscous_torque_nmm: f64,
    /// Load torque M_l, in N·mm.
    pub load_torque_nmm: f64,
    /// Base-oil viscosity at the bearing temperature, in cSt.
    pub viscosity_cst: f64,
    /// Housing film coefficient h_o, W/(m²·K).
    pub housing_film_w_m2k: f64,
    /// Ball film coefficient h_a, W/(m²·K).
    pub ball_film_w_m2k: f64,
    /// Function evaluations of the root finder.
    pub iterations: u32,
}

impl BearingHeatInputs {
    /// The inputs of one bearing of `config` at `speed_rpm` under the radial load `radial_load_n`
    /// (N), with no spin heat (§2.2).
    pub(crate) fn of(
        config: &Config,
        geometry: &BearingGeometry,
        speed_rpm: f64,
        radial_load_n: f64,
    ) -> Self {
        let b = &config.bearing;
        BearingHeatInputs {
            speed_rpm,
            lubricant: Walther::fit(config.lubricant.nu40_cst, config.lubricant.nu100_cst),
            f0: config.lubricant.f0,
            pitch_diameter_mm: b.pitch_diameter_mm,
            ball_diameter: geometry.ball_diameter,
            balls: b.balls,
            ball_spin_ratio: geometry.ball_spin_ratio(),
            radial_load_n,
            static_rating_n: b.static_rating_n,
            spin_heat_w: 0.0,
            housing_diameter: b.housing_diameter_mm * 1e-3,
            housing_width: b.housing_width_mm * 1e-3,
            bore_diameter: b.bore_diameter_mm * 1e-3,
            air_conductivity: config.air.conductivity_w_mk,
            air_kinematic_viscosity: config.air.kinematic_viscosity_m2_s,
            reference_temperature_c: config.thermal.reference_temperature_c,
        }
    }

    fn rotor_angular_speed(&self) -> f64 {
        2.0 * PI * self.speed_rpm / 60.0
    }

    /// Housing area A_h = 2(π/4)(D_h² - d²) + π D_h B_h, m².
    pub(crate) fn housing_area(&self) -> f64 {
        let (dh, d) = (self.housing_diameter, self.bore_diameter);
        2.0 * PI / 4.0 * (dh * dh - d * d) + PI * dh * self.housing_width
    }

    /// Ball surface A_b = N π D_b0², m².
    pub(crate) fn ball_area(&self) -> f64 {
        self.balls as f64 * PI * self.ball_diameter * self.ball_diameter
    }

    /// Ball film coefficient (W/(m²·K)) h_a = Nu k_air / D_b0, Nu = 0.37 Re^0.6, Re = u D_b0/ν_air, u = ω_R D_b0/2 (Jeng & Huang 2000).
    pub(crate) fn ball_film_coefficient(&self) -> f64 {
        let u = self.ball_spin_ratio * self.rotor_angular_speed() * self.ball_diameter / 2.0;
        let re = u * self.ball_diameter / self.air_kinematic_viscosity;
        0.37 * re.powf(0.6) * self.air_conductivity / self.ball_diameter
    }

    /// Housing film coefficient (W/(m²·K)) at the rise `rise_k` (K), h_o = 1.32 (ΔT/D_h)^(1/4): laminar free convection from a horizontal cylinder.
    pub(crate) fn housing_film_coefficient(&self, rise_k: f64) -> f64 {
        1.32 * (rise_k.max(0.0) / self.housing_diameter).powf(0.25)
    }

    /// Friction heat at the temperature rise `rise_k` (K): (M_v + M_l) ω_r + Σ M_s ω_s, W; also
    /// M_v and M_l (N·mm) and the viscosity (cSt), in that order (§2.2).
    pub(crate) fn heat_generated(&self, rise_k: f64) -> (f64, f64, f64, f64) {
        let nu = self
            .lubricant
            .viscosity_cst(self.reference_temperature_c + rise_k);
        let m_v = viscous_torque_nmm(self.f0, nu, self.speed_rpm, self.pitch_diameter_mm);
        let m_l = load_torque_nmm(
            self.radial_load_n,
            self.static_rating_n,
            self.pitch_diameter_mm,
        );
        let heat = (m_v + m_l) * 1e-3 * self.rotor_angular_speed() + self.spin_heat_w;
        (heat, m_v, m_l, nu)
    }

    /// Heat removed at the temperature rise `rise_k` (K): (h_o A_h + h_a A_b) ΔT, W (§2.3).
    pub(crate) fn heat_removed(&self, rise_k: f64) -> f64 {
        (self.housing_film_coefficient(rise_k) * self.housing_area()
            + self.ball_film_coefficient() * self.ball_area())
            * rise_k
    }

    /// Solve g(ΔT) = H(ΔT) - removal(ΔT) = 0 with Brent's bracketed method to 1e-6 K or better.
    pub(crate) fn solve(&self) -> Result<BearingHeat, SolverError> {
        let g = |dt: f64| self.heat_generated(dt).0 - self.heat_removed(dt);
        let fail = |detail: String| SolverError::Static {
            what: "bearing heat balance (§2.3)".into(),
            detail,
        };
        // g(0) = H(0) > 0; the removal grows as ΔT^1.25 while the heat falls with viscosity.
        let mut hi = 1.0;
        while g(hi) > 0.0 {
            hi *= 2.0;
            if hi > 1e4 {
                return Err(fail(
                    "no temperature rise below 10,000 K balances the friction heat".into(),
                ));
            }
        }
        let mut calls = 0u32;
        let mut conv = SimpleConvergency {
            eps: 1e-9,
            max_iter: 200,
        };
        let rise = find_root_brent(
            0.0,
            hi,
            |dt| {
                calls += 1;
                g(dt)
            },
            &mut conv,
        )
        .map_err(|e| fail(format!("{e:?} within [0, {hi}] K")))?;
        let (heat, m_v, m_l, nu) = self.heat_generated(rise);
        Ok(BearingHeat {
            temperature_rise_k: rise,
            heat_w: heat,
            heat_removed_w: self.heat_removed(rise),
            viscous_torque_nmm: m_v,
            load_torque_nmm: m_l,
            viscosity_cst: nu,
            housing_film_w_m2k: self.housing_film_coefficient(rise),
            ball_film_w_m2k: self.ball_film_coefficient(),
            iterations: calls,
        })
    }
}

/// Spinning moment of one ball contact, N·m: M_s = (3/8) μ Q a E(κ) (§2.2), with the ball load
/// Q in N and the semi-major axis a in m.
pub(crate) fn spin_moment(
    friction_coefficient: f64,
    ball_load_n: f64,
    semi_major_axis: f64,
    elliptic_e: f64,
) -> f64 {
    3.0 / 8.0 * friction_coefficient * ball_load_n * semi_major_axis * elliptic_e
}

/// Gyroscopic moment of one ball, N·m: M_g = J ω_R ω_m sin β with J = ρ π D⁵/60 (§2.2); density
/// in kg/m³, diameter in m, spin and orbital speeds in rad/s, attitude β in rad.
pub(crate) fn gyroscopic_moment(
    density: f64,
    ball_diameter: f64,
    spin_speed: f64,
    orbit_speed: f64,
    attitude: f64,
) -> f64 {
    density * PI * ball_diameter.powi(5) / 60.0 * spin_speed * orbit_speed * attitude.sin()
}

/// Thermal expansion (§2.4): only the balls and the rotor core grow; rings, housing and stator hold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Expansion {
    /// D_b = D_b0 (1 + α_b ΔT_b), m.
    pub ball_diameter: f64,
    /// γ0 = G_r/2 - α_b D_b0 ΔT_b, m.
    pub clearance_per_side: f64,
    /// R_r = R_r0 (1 + α_r ΔT_fe), m.
    pub rotor_radius: f64,
    /// δ0 = δ00 - α_r R_r0 ΔT_fe, m (may be ≤ 0: the caller must reject it).
    pub air_gap: f64,
}

/// The expanded geometry of §2.4. Lengths in m (`radial_clearance` is G_r, the total play),
/// coefficients in 1/K, rises above T_ref in K.
#[allow(clippy::too_many_arguments)]
pub fn expansion(
    ball_diameter0: f64,
    radial_clearance: f64,
    ball_expansion_per_k: f64,
    bearing_rise_k: f64,
    rotor_radius0: f64,
    air_gap0: f64,
    core_expansion_per_k: f64,
    core_rise_k: f64,
) -> Expansion {
    let ball_growth = ball_expansion_per_k * ball_diameter0 * bearing_rise_k;
    let core_growth = core_expansion_per_k * rotor_radius0 * core_rise_k;
    Expansion {
        ball_diameter: ball_diameter0 + ball_growth,
        clearance_per_side: radial_clearance / 2.0 - ball_growth,
        rotor_radius: rotor_radius0 + core_growth,
        air_gap: air_gap0 - core_growth,
    }
}

/// Temperature rises above T_ref of the warm-up's network (docs/model.md §11.2), K.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct TemperatureRises {
    /// θ_w, the winding (cage).
    pub winding_k: f64,
    /// θ_fe, the core.
    pub core_k: f64,
    /// ΔT_b, each bearing with its housing.
    pub bearing_k: f64,
}

/// The rotor network of §2.1 and the bearing balance of §2.3 with heat capacities
/// (docs/model.md §11.2): C_w θ̇_w = P_w - θ_w/R_w - (θ_w - θ_fe)/R_ic, C_fe θ̇_fe = P_fe -
/// θ_fe/R_fe - (θ_fe - θ_w)/R_ic, (C_b + C_h) ΔṪ_b = H(ΔT_b, n, P) - (h_o A_h + h_a A_b) ΔT_b.
/// Its steady state is that of `thermal.mode = "computed"`.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalNetwork {
    /// P_w, W.
    pub winding_loss_w: f64,
    /// P_fe, W.
    pub core_loss_w: f64,
    /// R_w, R_fe, R_ic, K/W.
    pub resistances_k_per_w: [f64; 3],
    /// C_w, C_fe and C_b + C_h (one bearing with its housing), J/K.
    pub capacities_j_per_k: [f64; 3],
    /// The bearing heat balance's inputs; its speed and load are those of the moment.
    pub(crate) bearing: BearingHeatInputs,
}

/// The longest step of the network's RK4 integration, s: under a hundredth of the default
/// motor's fastest time constant (the winding's, C_w/(1/R_w + 1/R_ic) = 72 s); shorter for a
/// faster network, at most a fifth of its fastest time constant (RK4 is stable to 2.8 of them).
const NETWORK_STEP_S: f64 = 0.5;

/// The most RK4 steps one thermal step may take (an hour of 10 s steps then takes at most
/// about a minute).
const MAX_NETWORK_STEPS: f64 = 1e5;

impl ThermalNetwork {
    /// The network of `config`.
    pub fn from_config(config: &Config, geometry: &BearingGeometry) -> Self {
        let t = &config.thermal;
        ThermalNetwork {
            winding_loss_w: t.winding_loss_w,
            core_loss_w: t.core_loss_w,
            resistances_k_per_w: [
                t.r_winding_k_per_w,
                t.r_core_k_per_w,
                t.r_winding_core_k_per_w,
            ],
            capacities_j_per_k: [
                t.winding_heat_capacity_j_per_k,
                t.core_heat_capacity_j_per_k,
                t.bearing_heat_capacity_j_per_k + t.housing_heat_capacity_j_per_k,
            ],
            bearing: BearingHeatInputs::of(config, geometry, 0.0, 0.0),
        }
    }

    /// The friction heat H of one bearing at the rise `bearing_k` (K), the speed `speed_rpm`
    /// and the radial load `load_n` (N), W (§2.2).
    pub fn friction_heat_w(&self, bearing_k: f64, speed_rpm: f64, load_n: f64) -> f64 {
        let mut b = self.bearing.clone();
        b.speed_rpm = speed_rpm;
        b.radial_load_n = load_n;
        b.heat_generated(bearing_k).0
    }

    /// dθ/dt of each node, K/s.
    pub fn rates(&self, r: &TemperatureRises, speed_rpm: f64, load_n: f64) -> [f64; 3] {
        let [r_w, r_fe, r_ic] = self.resistances_k_per_w;
        let [c_w, c_fe, c_b] = self.capacities_j_per_k;
        let exchange = (r.winding_k - r.core_k) / r_ic;
        let mut b = self.bearing.clone();
        b.speed_rpm = speed_rpm;
        b.radial_load_n = load_n;
        let bearing = b.heat_generated(r.bearing_k).0 - b.heat_removed(r.bearing_k);
        [
            (self.winding_loss_w - r.winding_k / r_w - exchange) / c_w,
            (self.core_loss_w - r.core_k / r_fe + exchange) / c_fe,
            bearing / c_b,
        ]
    }

    /// The network's fastest time constant at `r`, s: of the winding and the core with their
    /// resistances, and of the bearing with the slope of its heat balance.
    fn fastest_time_constant(&self, r: &TemperatureRises, speed_rpm: f64, load_n: f64) -> f64 {
        let [r_w, r_fe, r_ic] = self.resistances_k_per_w;
        let [c_w, c_fe, _] = self.capacities_j_per_k;
        let delta = 1e-3 + 1e-6 * r.bearing_k.abs();
        let rate =
            |b: f64| self.rates(&TemperatureRises { bearing_k: b, ..*r }, speed_rpm, load_n)[2];
        let slope = ((rate(r.bearing_k) - rate(r.bearing_k + delta)) / delta).abs();
        let bearing = if slope > 0.0 {
            1.0 / slope
        } else {
            f64::INFINITY
        };
        (c_w / (1.0 / r_w + 1.0 / r_ic))
            .min(c_fe / (1.0 / r_fe + 1.0 / r_ic))
            .min(bearing)
    }

    /// The rises after `dt` (s) from `r` at `t0`, by classical RK4 on steps of at most 0.5 s
    /// and a fifth of the network's fastest time constant, with the speed `speed_rpm(t)` and the
    /// constant load `load_n`; an error when the network needs more than 10⁷ steps or leaves
    /// finite values.
    pub fn advance(
        &self,
        r: TemperatureRises,
        t0: f64,
        dt: f64,
        speed_rpm: impl Fn(f64) -> f64,
        load_n: f64,
    ) -> Result<TemperatureRises, SolverError> {
        let tau = self.fastest_time_constant(&r, speed_rpm(t0), load_n);
        let longest = NETWORK_STEP_S.min(0.2 * tau);
        let fail = |detail: String| SolverError::Static {
            what: "the warm-up's thermal network (§11.2)".into(),
            detail,
        };
        let steps = (dt / longest).ceil().max(1.0);
        if steps.is_nan() || steps > MAX_NETWORK_STEPS {
            return Err(fail(format!(
                "its fastest time constant is {tau:.3e} s, which needs {steps:.3e} RK4 steps to \
                 advance {dt} s (at most 1e5): raise the heat capacities \
                 (thermal.*_heat_capacity_j_per_k) or the thermal resistances"
            )));
        }
        let steps = steps as usize;
        let h = dt / steps as f64;
        let add = |r: &TemperatureRises, k: &[f64; 3], s: f64| TemperatureRises {
            winding_k: r.winding_k + s * k[0],
            core_k: r.core_k + s * k[1],
            bearing_k: r.bearing_k + s * k[2],
        };
        let mut r = r;
        for i in 0..steps {
            let t = t0 + i as f64 * h;
            let k1 = self.rates(&r, speed_rpm(t), load_n);
            let k2 = self.rates(&add(&r, &k1, 0.5 * h), speed_rpm(t + 0.5 * h), load_n);
            let k3 = self.rates(&add(&r, &k2, 0.5 * h), speed_rpm(t + 0.5 * h), load_n);
            let k4 = self.rates(&add(&r, &k3, h), speed_rpm(t + h), load_n);
            let k = std::array::from_fn(|j| (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]) / 6.0);
            r = add(&r, &k, h);
        }
        if [r.winding_k, r.core_k, r.bearing_k]
            .iter()
            .any(|v| !v.is_finite())
        {
            return Err(fail(format!(
                "the temperatures left finite values between t = {t0} s and {} s",
                t0 + dt
            )));
        }
        Ok(r)
    }
}

/// The thermal state of one run (§2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThermalState {
    /// Prescribed or computed temperatures (`thermal.mode`).
    pub mode: ThermalMode,
    /// Ball temperature, °C.
    pub bearing_temperature_c: f64,
    /// Rotor core temperature, °C.
    pub core_temperature_c: f64,
    /// Cage winding temperature, °C; computed mode only.
    pub winding_temperature_c: Option<f64>,
    /// The geometry at these temperatures (§2.4).
    pub expansion: Expansion,
    /// P0 per bearing at the reference-geometry static equilibrium, N.
    pub radial_load_per_bearing_n: f64,
    /// The bearing heat balance (§2.3); computed mode only.
    pub bearing_heat: Option<BearingHeat>,
    /// Spin moment M_s of the most-loaded ball at its inner contact, N·m (its heat Σ M_s ω_s = 0: ω_s = 0 for α ≈ 0).
    pub spin_moment_nm: f64,
    /// Gyroscopic moment M_g of one ball, N·m (β = 0 for a radially loaded deep-groove bearing).
    pub gyroscopic_moment_nm: f64,
}

impl ThermalState {
    /// Temperatures (prescribed, or computed from the network and the bearing heat balance) and the
    /// expansions they cause. `radial_load` is P0 per bearing and `max_ball_load` the most-loaded
    /// ball's load, both at the reference-geometry static equilibrium (§2.3).
    pub(crate) fn resolve(
        config: &Config,
        geometry: &BearingGeometry,
        speed_rpm: f64,
        reference_loads: impl FnOnce() -> Result<(f64, f64), Error>,
    ) -> Result<Self, Error> {
        let (t, b) = (&config.thermal, &config.bearing);
        let motor = &config.motor;
        // The core first: the air gap depends on it alone, and a closed gap needs no further solve.
        let (core_rise, winding_temperature_c) = match t.mode {
            ThermalMode::Prescribed => (t.core_temperature_c - t.reference_temperature_c, None),
            ThermalMode::Computed => {
                let (theta_w, theta_fe) = rotor_network(
                    t.winding_loss_w,
                    t.core_loss_w,
                    t.r_winding_k_per_w,
                    t.r_core_k_per_w,
                    t.r_winding_core_k_per_w,
                );
                let core = t.reference_temperature_c + theta_fe;
                check_derived("thermal.core_temperature_c", core, "computed")?;
                (theta_fe, Some(t.reference_temperature_c + theta_w))
            }
        };
        let air_gap = motor.air_gap_mm * 1e-3
            - motor.core_expansion_per_k * motor.rotor_radius_mm * 1e-3 * core_rise;
        if air_gap <= 0.0 {
            return Err(ConfigError::Inconsistent {
                keys: "motor.air_gap_mm, motor.core_expansion_per_k, core temperature".into(),
                message: format!(
                    "the air gap {} mm closes to {} mm at a core temperature of {:.2} °C: \
                     the rotor touches the stator",
                    crate::error::number(motor.air_gap_mm),
                    crate::error::fixed(air_gap * 1e3, 4),
                    t.reference_temperature_c + core_rise
                ),
            }
            .into());
        }
        let (radial_load, max_ball_load) = reference_loads()?;
        let (bearing_rise, bearing_heat) = match t.mode {
            ThermalMode::Prescribed => (t.bearing_temperature_c - t.reference_temperature_c, None),
            ThermalMode::Computed => {
                let heat =
                    BearingHeatInputs::of(config, geometry, speed_rpm, radial_load).solve()?;
                let bearing = t.reference_temperature_c + heat.temperature_rise_k;
                check_derived("thermal.bearing_temperature_c", bearing, "computed")?;
                (heat.temperature_rise_k, Some(heat))
            }
        };
        let expansion = expansion(
            geometry.ball_diameter,
            b.radial_clearance_um * 1e-6,
            b.ball_expansion_per_k,
            bearing_rise,
            motor.rotor_radius_mm * 1e-3,
            motor.air_gap_mm * 1e-3,
            motor.core_expansion_per_k,
            core_rise,
        );
        // The hot clearance within the key's own range (a preload beyond it is no bearing the
        // model was built for).
        check_derived(
            "bearing.radial_clearance_um",
            2.0 * expansion.clearance_per_side * 1e6,
            &format!(
                "G_r at the ball temperature {:.2} °C",
                t.reference_temperature_c + bearing_rise
            ),
        )?;
        let rotor_speed = 2.0 * PI * speed_rpm / 60.0;
        Ok(ThermalState {
            mode: t.mode,
            bearing_temperature_c: t.reference_temperature_c + bearing_rise,
            core_temperature_c: t.reference_temperature_c + core_rise,
            winding_temperature_c,
            expansion,
            radial_load_per_bearing_n: radial_load,
            bearing_heat,
            spin_moment_nm: spin_moment(
                b.friction_coefficient,
                max_ball_load,
                geometry.inner.semi_major_axis(max_ball_load),
                geometry.inner.elliptic_e,
            ),
            gyroscopic_moment_nm: gyroscopic_moment(
                b.ball_density_kg_m3,
                geometry.ball_diameter,
                geometry.ball_spin_ratio() * rotor_speed,
                geometry.cage_ratio() * rotor_speed,
                0.0,
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walther_fit_passes_through_both_points() {
        let w = Walther::fit(110.0, 11.0);
        assert!((w.viscosity_cst(40.0) - 110.0).abs() < 1e-9);
        assert!((w.viscosity_cst(100.0) - 11.0).abs() < 1e-9);
        let mid = w.viscosity_cst(70.0);
        assert!(mid < 110.0 && mid > 11.0);
    }

    #[test]
    fn palmgren_branches() {
        // ν n = 2000 is the switch: the two branches meet there (2000^(2/3) = 158.7 ≈ 160).
        let hi = viscous_torque_nmm(1.0, 100.0, 20.0, 38.5);
        let lo = viscous_torque_nmm(1.0, 100.0, 19.99, 38.5);
        assert!((hi - 1e-7 * 2000f64.powf(2.0 / 3.0) * 38.5f64.powi(3)).abs() < 1e-12);
        assert!((lo - 160e-7 * 38.5f64.powi(3)).abs() < 1e-12);
        assert!((hi / lo - 1.0).abs() < 0.01);
    }
}
