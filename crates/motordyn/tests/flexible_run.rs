//! The flexible rotor's nonlinear runs (docs/model.md §10.2-§10.3): a very stiff shaft is the
//! Jeffcott rotor on every reported scalar, more fixed-interface modes change nothing, the
//! static sag between the journals and the core is the beam's closed form, and the records at
//! the bearings are written.

use motordyn::convergence::compare;
use motordyn::reference::UniformBeam;
use motordyn::{ConfigBuilder, Model};

fn config(sets: &[&str]) -> motordyn::Config {
    let mut b = ConfigBuilder::new();
    for s in sets {
        b = b.with_set(s).unwrap();
    }
    b.build().unwrap()
}

fn worst(value: &motordyn::Summary, reference: &motordyn::Summary, bound: f64) -> (String, f64) {
    compare(value, reference, bound)
        .into_iter()
        .map(|c| (c.name.clone(), c.ratio()))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
}

#[test]
fn a_very_stiff_shaft_is_the_jeffcott_rotor_on_every_reported_scalar() {
    // The shaft 3000 times stiffer than steel; a factory-balanced rotor (e_u = 10 µm), whose
    // record is not sensitive to its initial state.
    let balanced = "rotor.unbalance_eccentricity_um=10";
    let rigid = motordyn::run(&config(&[balanced])).unwrap();
    let stiff = motordyn::run(&config(&[
        balanced,
        "rotor.model=\"fe\"",
        "fe.youngs_modulus_gpa=633000",
        "fe.shear_modulus_gpa=243600",
    ]))
    .unwrap();
    let (name, ratio) = worst(&stiff.summary, &rigid.summary, 0.005);
    assert!(ratio < 1.0, "{name} differs by {ratio} × max(0.5 %, floor)");
}

#[test]
fn two_more_fixed_interface_modes_change_no_reported_scalar() {
    let base = ["rotor.unbalance_eccentricity_um=10", "rotor.model=\"fe\""];
    let chosen = Model::prepare(&config(&base)).unwrap();
    let kept = chosen.flexible.as_ref().unwrap().reduced.modes;
    let more = format!("fe.modes={}", kept + 2);
    let refined = Model::prepare(&config(&[base[0], base[1], &more])).unwrap();
    assert_eq!(refined.flexible.as_ref().unwrap().reduced.modes, kept + 2);
    let (a, b) = (chosen.simulate().unwrap(), refined.simulate().unwrap());
    let (name, ratio) = worst(&b.summary, &a.summary, 0.002);
    assert!(
        ratio < 1.0,
        "{name}: {ratio} × max(0.2 %, floor) with {kept} + 2 modes"
    );
}

#[test]
fn static_sag_between_journals_and_core_is_the_beams_closed_form() {
    // A uniform Ø30 mm shaft of 230 mm, bearings at its ends, a 3.8 kg disk at mid-span; no
    // pull. The core's sag relative to the journals is that of a simply supported Timoshenko
    // beam under the central disk and its own weight.
    let file = r#"
        [rotor]
        model = "fe"
        [operating]
        case = "nbb-only"
        [fe]
        density_kg_m3 = 7810.0
        youngs_modulus_gpa = 211.0
        shear_modulus_gpa = 81.2
        bearing_nodes = [0, 10]
        core_nodes = [4, 6]
        output_node = 5
        elements = [
          { length_mm = 23.0, outer_diameter_mm = 30.0 }, { length_mm = 23.0, outer_diameter_mm = 30.0 },
          { length_mm = 23.0, outer_diameter_mm = 30.0 }, { length_mm = 23.0, outer_diameter_mm = 30.0 },
          { length_mm = 23.0, outer_diameter_mm = 30.0 }, { length_mm = 23.0, outer_diameter_mm = 30.0 },
          { length_mm = 23.0, outer_diameter_mm = 30.0 }, { length_mm = 23.0, outer_diameter_mm = 30.0 },
          { length_mm = 23.0, outer_diameter_mm = 30.0 }, { length_mm = 23.0, outer_diameter_mm = 30.0 },
        ]
        disks = [ { node = 5, mass_kg = 3.8, polar_inertia_kg_m2 = 0.0, diametral_inertia_kg_m2 = 0.0 } ]
    "#;
    let c = ConfigBuilder::new()
        .with_toml_str(file, "test")
        .unwrap()
        .build()
        .unwrap();
    let model = Model::prepare(&c).unwrap();
    let fm = model.flexible.as_ref().unwrap();
    let at = |node: usize| {
        let [_, y] = fm.reduced.rows(node);
        y.iter().zip(&fm.start).map(|(a, b)| a * b).sum::<f64>()
    };
    let sag = 0.5 * (at(0) + at(10)) - at(5);
    let (d, l, g) = (0.03_f64, 0.23, 9.81);
    let nu: f64 = 211.0 / (2.0 * 81.2) - 1.0;
    let beam = UniformBeam {
        length: l,
        youngs_modulus: 211e9,
        shear_modulus: 81.2e9,
        shear_coefficient: 6.0 * (1.0 + nu).powi(2) / (7.0 + 12.0 * nu + 4.0 * nu * nu),
        density: 7810.0,
        area: std::f64::consts::PI * d * d / 4.0,
        second_moment: std::f64::consts::PI * d.powi(4) / 64.0,
    };
    let ei = beam.youngs_modulus * beam.second_moment;
    let kga = beam.shear_coefficient * beam.shear_modulus * beam.area;
    let w = beam.density * beam.area * g; // N/m
    let p = 3.8 * g;
    // Central load P and uniform load w on a simply supported beam, bending and shear.
    let exact =
        p / beam.central_stiffness() + 5.0 * w * l.powi(4) / (384.0 * ei) + w * l * l / (8.0 * kga);
    assert!(
        (sag / exact - 1.0).abs() < 0.01,
        "sag {} µm against {} µm",
        sag * 1e6,
        exact * 1e6
    );
}

#[test]
fn the_flexible_record_has_the_bearing_journals_and_refuses_newmark() {
    let c = config(&[
        "rotor.model=\"fe\"",
        "solver.samples=2048",
        "solver.transient_s=0.2",
    ]);
    let result = motordyn::run(&c).unwrap();
    let r = &result.record;
    assert_eq!(r.nodes.len(), 2);
    for n in &r.nodes {
        assert_eq!(n.x.len(), r.t.len());
        // The journals move less than the core between them.
        let pp = |v: &[f64]| {
            v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
        };
        assert!(
            pp(&n.y) < pp(&r.y),
            "{} moves {} against the core's {}",
            n.name,
            pp(&n.y),
            pp(&r.y)
        );
    }
    let dir = tempfile::tempdir().unwrap();
    motordyn::output::write_run(dir.path(), &result).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("response.csv")).unwrap();
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .ends_with("x_bearing0_um,y_bearing0_um,x_bearing1_um,y_bearing1_um"));
    let err = ConfigBuilder::new()
        .with_set("rotor.model=\"fe\"")
        .unwrap()
        .with_set("solver.method=\"newmark\"")
        .unwrap()
        .build()
        .unwrap_err();
    assert!(err.to_string().contains("solver.method"), "{err}");
}
