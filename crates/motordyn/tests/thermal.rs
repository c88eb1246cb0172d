//! The thermal model (docs/model.md §2): the rotor network example, the bearing heat balance at its
//! fixed point, the spec's computed-mode figures, and the expansions of §2.4.

use motordyn::model::thermal::rotor_network;
use motordyn::reference::{rotor_network_case, Expected};
use motordyn::{ConfigBuilder, Model};

#[test]
fn rotor_network_worked_example() {
    let case = rotor_network_case();
    let Expected::RotorNetwork {
        winding_rise_k,
        core_rise_k,
        tol_k,
    } = case.expected
    else {
        panic!("{}: not a rotor-network case", case.name);
    };
    let t = &case.config.thermal;
    let (p_w, p_fe) = (t.winding_loss_w, t.core_loss_w);
    let (r_w, r_fe, r_ic) = (
        t.r_winding_k_per_w,
        t.r_core_k_per_w,
        t.r_winding_core_k_per_w,
    );
    let (w, fe) = rotor_network(p_w, p_fe, r_w, r_fe, r_ic);
    assert!(
        (w - winding_rise_k).abs() < tol_k && (fe - core_rise_k).abs() < tol_k,
        "{w} {fe}"
    );
    // The closed form satisfies the node balances.
    assert!((p_w - w / r_w - (w - fe) / r_ic).abs() < 1e-12);
    assert!((p_fe - fe / r_fe - (fe - w) / r_ic).abs() < 1e-12);
    // The computed mode of a whole model gives the same rises over the ambient.
    let model = Model::prepare(&case.config).unwrap();
    let th = &model.thermal;
    let ambient = t.reference_temperature_c;
    assert!((th.core_temperature_c - ambient - core_rise_k).abs() < tol_k);
    let winding = th
        .winding_temperature_c
        .expect("computed mode gives the winding");
    assert!((winding - ambient - winding_rise_k).abs() < tol_k);
}

fn computed(speed_rpm: f64) -> Model {
    let c = ConfigBuilder::new()
        .with_set("thermal.mode=computed")
        .unwrap()
        .with_set(&format!("operating.speed_rpm={speed_rpm}"))
        .unwrap()
        .build()
        .unwrap();
    Model::prepare(&c).unwrap()
}

#[test]
fn bearing_heat_balance_closes_at_the_fixed_point() {
    for rpm in [597.0, 1196.0, 2695.0] {
        let m = computed(rpm);
        let h = m.thermal.bearing_heat.unwrap();
        assert!(
            (h.heat_w / h.heat_removed_w - 1.0).abs() < 1e-9,
            "{rpm} rpm: {} W generated, {} W removed",
            h.heat_w,
            h.heat_removed_w
        );
        assert!(h.iterations > 0);
    }
}

#[test]
fn computed_temperatures_match_the_spec_figures() {
    // docs/model.md §2.3: 21.48 K and 6.11 W at 2695 rpm, 0.9 W and about 6 K at 597 rpm. An
    // independent Python solve (scipy brentq, same formulas) gave 5.9286 K and 0.9142 W there.
    let hot = computed(2695.0).thermal.bearing_heat.unwrap();
    assert!(
        (hot.temperature_rise_k - 21.48).abs() < 0.05,
        "{}",
        hot.temperature_rise_k
    );
    assert!((hot.heat_w - 6.11).abs() < 0.01, "{}", hot.heat_w);
    let cool = computed(597.0).thermal.bearing_heat.unwrap();
    assert!(
        (cool.heat_w - 0.91).abs() < 0.02 && (cool.temperature_rise_k - 5.93).abs() < 0.1,
        "{cool:?}"
    );
    // At 597 rpm ν n is far above 2000: the upper Palmgren branch (the lower one is a unit test).
    assert!(cool.viscosity_cst * 597.0 > 2000.0);
}

#[test]
fn computed_core_temperature_and_expansion_follow_section_2_4() {
    let m = computed(1196.0);
    let t = &m.thermal;
    // Default losses 10 W and 8 W: θ_fe = 9 K from the network.
    assert!((t.core_temperature_c - 32.0).abs() < 1e-9);
    // An independent Python solve of the heat balance (scipy brentq) gave ΔT_b = 11.345759 K at
    // 1196 rpm; with §2.4 that is γ0 = 3.874217 µm and D_b = 7.939126 mm. The core at +9 K gives
    // δ0 = 0.346150 mm and R_r = 35.653850 mm (same check).
    let e = t.expansion;
    assert!((t.bearing_temperature_c - 23.0 - 11.345_759).abs() < 1e-5);
    assert!((e.clearance_per_side * 1e6 - 3.874_217).abs() < 1e-5);
    assert!((e.ball_diameter * 1e3 - 7.939_126).abs() < 1e-6);
    assert!((e.air_gap * 1e3 - 0.346_150).abs() < 1e-6);
    assert!((e.rotor_radius * 1e3 - 35.653_850).abs() < 1e-6);
}

#[test]
fn prescribed_temperature_shrinks_clearance_and_gap() {
    let c = ConfigBuilder::new().with_temperature(45.0).build().unwrap();
    let m = Model::prepare(&c).unwrap();
    let e = m.thermal.expansion;
    // γ0 = 5 µm - 12.5e-6 · 7.938 mm · 22 K = 2.817 µm; δ0 = 0.35 mm - 12e-6 · 35.65 mm · 22 K.
    assert!((e.clearance_per_side * 1e6 - 2.817_03).abs() < 1e-4);
    assert!((e.air_gap * 1e3 - 0.340_588_4).abs() < 1e-6);
    // Constant flux: k_m ∝ R_r / δ0.
    let k0 = Model::prepare(&ConfigBuilder::new().build().unwrap())
        .unwrap()
        .magnetic
        .stiffness();
    let ratio = m.magnetic.stiffness() / k0;
    let (r0, gap0) = (c.motor.rotor_radius_mm * 1e-3, c.motor.air_gap_mm * 1e-3);
    assert!((ratio - (e.rotor_radius / r0) * (gap0 / e.air_gap)).abs() < 1e-12);
}
