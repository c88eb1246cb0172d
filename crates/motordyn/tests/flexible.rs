//! The finite-element shaft and linear rotordynamics (docs/model.md §10) against closed forms:
//! uniform Euler-Bernoulli beams pinned and free, with the convergence order in the element
//! count; the Timoshenko frequency equation of a thick pinned beam; the Jeffcott limit of a
//! massless shaft with a central disk, with and without the linear pull; the whirl of an
//! overhung disk on a cantilever; and the rigid rotor's 2-DOF modes through the configuration.

use std::f64::consts::TAU;

use motordyn::config::RotorModel;
use motordyn::modal::{LinearSystem, NodeCoordinates, Whirl};
use motordyn::model::shaft::{Disk, ShaftElement, ShaftMaterial, ShaftModel};
use motordyn::reference::{overhung_disk_whirl, UniformBeam};
use motordyn::{ConfigBuilder, Model};
use nalgebra::DMatrix;

const STEEL: ShaftMaterial = ShaftMaterial {
    density: 7810.0,
    youngs_modulus: 211e9,
    shear_modulus: 81.2e9,
};

fn uniform(elements: usize, length: f64, diameter: f64) -> Vec<ShaftElement> {
    vec![
        ShaftElement {
            length: length / elements as f64,
            outer_diameter: diameter,
            inner_diameter: 0.0,
        };
        elements
    ]
}

fn beam(length: f64, diameter: f64, material: &ShaftMaterial) -> UniformBeam {
    let nu = material.youngs_modulus / (2.0 * material.shear_modulus) - 1.0;
    UniformBeam {
        length,
        youngs_modulus: material.youngs_modulus,
        shear_modulus: material.shear_modulus,
        // Hutchinson's κ of a solid circle, written out here rather than taken from the code.
        shear_coefficient: 6.0 * (1.0 + nu).powi(2) / (7.0 + 12.0 * nu + 4.0 * nu * nu),
        density: material.density,
        area: std::f64::consts::PI * diameter * diameter / 4.0,
        second_moment: std::f64::consts::PI * diameter.powi(4) / 64.0,
    }
}

/// The shaft as a linear system, undamped, with stiff springs `supports` (node, coordinate
/// offset 0-3, stiffness) added.
fn system(shaft: &ShaftModel, supports: &[(usize, usize, f64)]) -> LinearSystem {
    let n = shaft.dof();
    let mut stiffness = shaft.stiffness.clone();
    for &(node, offset, k) in supports {
        let i = 4 * node + offset;
        stiffness[(i, i)] += k;
    }
    LinearSystem {
        mass: shaft.mass.clone(),
        damping: DMatrix::zeros(n, n),
        gyroscopic: shaft.gyroscopic.clone(),
        stiffness,
        nodes: (0..shaft.nodes)
            .map(|i| NodeCoordinates {
                x: 4 * i,
                y: 4 * i + 1,
                position_m: shaft.positions[i],
            })
            .collect(),
    }
}

/// The distinct natural frequencies, rad/s, ascending: each bending frequency of an
/// axisymmetric shaft at rest appears twice, once per plane.
fn distinct_frequencies(s: &LinearSystem, spin: f64) -> Vec<f64> {
    let modes = s.modes(spin, 1000).unwrap().modes;
    let mut out: Vec<f64> = Vec::new();
    for m in modes {
        let w = m.frequency_hz * TAU;
        if out.last().is_none_or(|&last| (w - last).abs() > 1e-6 * w) {
            out.push(w);
        }
    }
    out
}

fn pinned(elements: usize, length: f64, diameter: f64) -> Vec<f64> {
    let shaft = ShaftModel::assemble(&uniform(elements, length, diameter), &STEEL, &[]);
    let stiff = 1e6 * STEEL.youngs_modulus * diameter.powi(4) / length.powi(3);
    let ends = [0, elements];
    let supports: Vec<_> = ends
        .iter()
        .flat_map(|&n| [(n, 0, stiff), (n, 1, stiff)])
        .collect();
    distinct_frequencies(&system(&shaft, &supports), 0.0)
}

#[test]
fn slender_pinned_beam_matches_euler_bernoulli_and_converges_at_fourth_order() {
    // L/d = 100: shear and rotary inertia move mode n by about 1.2e-4 n².
    let (length, diameter) = (1.0, 0.01);
    let reference = beam(length, diameter, &STEEL);
    let fine = pinned(40, length, diameter);
    for n in 1..=4 {
        let exact = reference.timoshenko_pinned_frequency(n);
        let got = fine[n as usize - 1];
        assert!(
            (got / exact - 1.0).abs() < 1e-4,
            "mode {n}: {got} against {exact}"
        );
        if n <= 2 {
            // Where shear and rotary inertia move it by < 0.05 %: Euler-Bernoulli within 0.1 %.
            let eb = reference.pinned_frequency(n);
            assert!(
                (got / eb - 1.0).abs() < 1e-3,
                "mode {n}: {got} rad/s against Euler-Bernoulli {eb}"
            );
        }
    }
    // The third mode's error falls as h⁴ (cubic Hermite elements): order from 4 → 8 → 16.
    let exact = reference.timoshenko_pinned_frequency(3);
    let errors: Vec<f64> = [4, 8, 16]
        .iter()
        .map(|&e| pinned(e, length, diameter)[2] / exact - 1.0)
        .collect();
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(
            (3.5..4.5).contains(&order),
            "observed order {order} (errors {errors:?})"
        );
    }
}

#[test]
fn free_free_beam_matches_beta_l_and_leaves_out_the_rigid_body_modes() {
    // L/d = 250: shear and rotary inertia move the fourth mode by about 4e-4.
    let (length, diameter) = (1.0, 0.004);
    let shaft = ShaftModel::assemble(&uniform(40, length, diameter), &STEEL, &[]);
    let found = distinct_frequencies(&system(&shaft, &[]), 0.0);
    let reference = beam(length, diameter, &STEEL);
    for n in 1..=4 {
        let exact = reference.free_free_frequency(n);
        assert!(
            (found[n - 1] / exact - 1.0).abs() < 1e-3,
            "free-free mode {n}: {} against {exact} (found {:?})",
            found[n - 1],
            &found[..5]
        );
    }
}

#[test]
fn thick_pinned_beam_matches_the_timoshenko_frequency_equation() {
    // L/d = 5: shear and rotary inertia lower the first mode by about 7 % from Euler-Bernoulli.
    let (length, diameter) = (0.25, 0.05);
    let reference = beam(length, diameter, &STEEL);
    let found = pinned(40, length, diameter);
    for n in 1..=3 {
        let exact = reference.timoshenko_pinned_frequency(n);
        assert!(
            (found[n as usize - 1] / exact - 1.0).abs() < 1e-3,
            "mode {n}: {} against Timoshenko {exact}",
            found[n as usize - 1]
        );
    }
    let drop = 1.0 - found[0] / reference.pinned_frequency(1);
    assert!(
        drop > 0.03,
        "shear and rotary inertia lower mode 1 by {drop}"
    );
}

#[test]
fn massless_shaft_with_a_central_disk_is_the_jeffcott_rotor() {
    // A shaft of 1 g under a 10 kg disk: its mass moves the frequency by about 3e-5.
    let material = ShaftMaterial {
        density: 7.81,
        ..STEEL
    };
    let (length, diameter, mass) = (0.4, 0.02, 10.0);
    let shaft = ShaftModel::assemble(
        &uniform(8, length, diameter),
        &material,
        &[Disk {
            node: 4,
            mass,
            polar_inertia: 0.0,
            diametral_inertia: 0.0,
        }],
    );
    let reference = beam(length, diameter, &STEEL);
    let k = reference.central_stiffness();
    let stiff = 1e5 * k;
    let supports = [(0, 0, stiff), (0, 1, stiff), (8, 0, stiff), (8, 1, stiff)];
    let found = distinct_frequencies(&system(&shaft, &supports), 0.0);
    let exact = (k / mass).sqrt();
    assert!(
        (found[0] / exact - 1.0).abs() < 1e-4,
        "{} against {exact}",
        found[0]
    );
    // A linear pull k_m at the disk: √((k − k_m)/m).
    let k_m = 0.3 * k;
    let mut pulled = system(&shaft, &supports);
    for axis in 0..2 {
        pulled.stiffness[(16 + axis, 16 + axis)] -= k_m;
    }
    let found = distinct_frequencies(&pulled, 0.0);
    let exact = ((k - k_m) / mass).sqrt();
    assert!(
        (found[0] / exact - 1.0).abs() < 1e-4,
        "{} against {exact}",
        found[0]
    );
}

#[test]
fn overhung_disk_whirls_forward_and_backward_as_the_closed_form() {
    // A shaft of 0.2 g under an 8 kg disk (lighter still, and the modes of the shaft's own
    // rotary inertia would be too far above the disk's for double precision).
    let material = ShaftMaterial {
        density: 0.781,
        ..STEEL
    };
    let (length, diameter) = (0.3, 0.03);
    let (mass, polar, diametral) = (8.0, 0.1, 0.06);
    let shaft = ShaftModel::assemble(
        &uniform(6, length, diameter),
        &material,
        &[Disk {
            node: 6,
            mass,
            polar_inertia: polar,
            diametral_inertia: diametral,
        }],
    );
    let reference = beam(length, diameter, &STEEL);
    let tip = reference.cantilever_tip_stiffness();
    // The clamp removes node 0's four coordinates (a penalty spring on the tiny rotary mass
    // there would put a mode far beyond double precision's reach of the disk's).
    let free = system(&shaft, &[]);
    let keep = |m: &DMatrix<f64>| m.clone().remove_rows(0, 4).remove_columns(0, 4);
    let s = LinearSystem {
        mass: keep(&free.mass),
        damping: keep(&free.damping),
        gyroscopic: keep(&free.gyroscopic),
        stiffness: keep(&free.stiffness),
        nodes: free.nodes[1..]
            .iter()
            .map(|c| NodeCoordinates {
                x: c.x - 4,
                y: c.y - 4,
                position_m: c.position_m,
            })
            .collect(),
    };
    for spin_rpm in [0.0, 3000.0, 12000.0] {
        let spin = spin_rpm * TAU / 60.0;
        let modes = s.modes(spin, 1000).unwrap().modes;
        for forward in [true, false] {
            let exact = overhung_disk_whirl(tip, mass, diametral, polar, spin, forward);
            let whirl = if forward {
                Whirl::Forward
            } else {
                Whirl::Backward
            };
            let found: Vec<f64> = modes
                .iter()
                .filter(|m| spin == 0.0 || m.whirl == whirl)
                .map(|m| m.frequency_hz * TAU)
                .collect();
            for w in &exact {
                let nearest = found
                    .iter()
                    .copied()
                    .min_by(|a, b| (a - w).abs().total_cmp(&(b - w).abs()))
                    .unwrap();
                assert!(
                    (nearest / w - 1.0).abs() < 1e-4,
                    "{spin_rpm} rpm, forward {forward}: {nearest} against {w} (found {found:?})"
                );
            }
        }
        if spin > 0.0 {
            // The gyroscopic moment stiffens forward whirl: it lies above the rest frequency.
            let rest = overhung_disk_whirl(tip, mass, diametral, polar, 0.0, true);
            let forward = overhung_disk_whirl(tip, mass, diametral, polar, spin, true);
            assert!(forward[1] > rest[1]);
        }
    }
}

fn model(sets: &[&str]) -> Model {
    let mut b = ConfigBuilder::new();
    for s in sets {
        b = b.with_set(s).unwrap();
    }
    Model::prepare(&b.build().unwrap()).unwrap()
}

#[test]
fn rigid_rotor_modes_are_the_two_dof_closed_form() {
    let (k, c, m): (f64, f64, f64) = (4e7, 400.0, 5.0);
    let linear = model(&[
        "operating.case=\"linear\"",
        &format!("bearing.linear_stiffness_n_per_m={k}"),
    ]);
    let report = motordyn::modal::modes(&linear, 20).unwrap();
    assert_eq!(report.modes.len(), 2, "{report:?}");
    // Isotropic bearings: one frequency, one forward and one backward circular whirl.
    let whirls: Vec<Whirl> = report.modes.iter().map(|m| m.whirl).collect();
    assert!(
        whirls.contains(&Whirl::Forward) && whirls.contains(&Whirl::Backward),
        "{whirls:?}"
    );
    for m in &report.modes {
        assert!((m.whirl_index.abs() - 1.0).abs() < 1e-6, "{m:?}");
    }
    let zeta = c / (2.0 * (k * m).sqrt());
    let damped = (k / m).sqrt() * (1.0 - zeta * zeta).sqrt() / TAU;
    for mode in &report.modes {
        assert!((mode.frequency_hz / damped - 1.0).abs() < 1e-9, "{mode:?}");
        assert!((mode.damping_ratio / zeta - 1.0).abs() < 1e-6, "{mode:?}");
        let log_dec = TAU * zeta / (1.0 - zeta * zeta).sqrt();
        assert!((mode.log_dec / log_dec - 1.0).abs() < 1e-6, "{mode:?}");
    }
    // With the linear pull (ump-only): √((k − k_m)/m).
    let pulled = model(&[
        "operating.case=\"ump-only\"",
        "motor.ump_model=\"linear\"",
        &format!("bearing.linear_stiffness_n_per_m={k}"),
    ]);
    let k_m = pulled.magnetic.stiffness();
    let report = motordyn::modal::modes(&pulled, 20).unwrap();
    let undamped = ((k - k_m) / m).sqrt() / TAU;
    for mode in &report.modes {
        assert!(
            (mode.undamped_frequency_hz / undamped - 1.0).abs() < 1e-9,
            "{mode:?} against {undamped} Hz"
        );
    }
    // Campbell: a speed-independent mode is crossed by 1× at 60 f rpm.
    let campbell =
        motordyn::modal::campbell(&linear, &[0.0, 10_000.0, 20_000.0, 30_000.0], 2).unwrap();
    let crossing = campbell
        .critical_speeds
        .iter()
        .find(|c| c.excitation == "1x")
        .unwrap();
    assert!(
        (crossing.speed_rpm / (60.0 * damped) - 1.0).abs() < 1e-9,
        "{crossing:?}"
    );
    assert_eq!(campbell.instability_speed_rpm, None);
    // Undamped: every ζ is zero, none negative, so no instability either.
    let undamped = model(&[
        "operating.case=\"linear\"",
        &format!("bearing.linear_stiffness_n_per_m={k}"),
        "rotor.damping_ns_per_m=0",
    ]);
    let campbell = motordyn::modal::campbell(&undamped, &[0.0, 3000.0, 6000.0], 2).unwrap();
    assert_eq!(campbell.instability_speed_rpm, None, "{campbell:?}");
}

#[test]
fn the_flexible_default_motor_has_five_kilograms_and_lower_modes_than_the_rigid_one() {
    let rigid = model(&[]);
    let flexible = model(&["rotor.model=\"fe\""]);
    assert_eq!(flexible.config.rotor.model, RotorModel::Fe);
    let fe = &flexible.flexible.as_ref().unwrap().rotor;
    assert!(
        (fe.shaft.total_mass - 5.0).abs() < 1e-5,
        "{}",
        fe.shaft.total_mass
    );
    let lowest = |m: &Model| motordyn::modal::modes(m, 20).unwrap().modes[0].frequency_hz;
    let (r, f) = (lowest(&rigid), lowest(&flexible));
    assert!(
        f < r,
        "the bending shaft lowers the first mode: {f} Hz against {r} Hz"
    );
}
