//! The flexible rotor and linear rotordynamics from the command line: `init --rotor fe` writes a
//! file that runs, `modes` and `campbell` print, write JSON and figures, and refuse bad input by
//! name.

mod common;
use common::{assert_clean_error, motordyn};

fn stdout(args: &[&str]) -> String {
    let o = motordyn(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn init_rotor_fe_writes_a_file_that_modes_reads_as_the_default_flexible_motor() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("fe.toml");
    std::fs::write(&file, stdout(&["init", "--rotor", "fe"])).unwrap();
    let from_file: serde_json::Value = serde_json::from_str(&stdout(&[
        "modes",
        "--config",
        file.to_str().unwrap(),
        "--json",
    ]))
    .unwrap();
    let from_key: serde_json::Value =
        serde_json::from_str(&stdout(&["modes", "--set", "rotor.model=fe", "--json"])).unwrap();
    assert_eq!(from_file, from_key);
    assert_eq!(from_file["rotor_model"], "fe");
    let modes = from_file["modes"].as_array().unwrap();
    assert!(modes.len() > 4);
    let f: Vec<f64> = modes
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(
        f.windows(2).all(|w| w[0] <= w[1]),
        "sorted by frequency: {f:?}"
    );
    for m in modes {
        assert!(["forward", "backward"].contains(&m["whirl"].as_str().unwrap()));
        assert!(m["log_dec"].as_f64().unwrap() > 0.0);
    }
    // A partial [fe] group takes the rest from the flexible default motor.
    let partial = dir.path().join("partial.toml");
    std::fs::write(
        &partial,
        "[rotor]\nmodel = \"fe\"\n[fe]\ndensity_kg_m3 = 7000.0\n",
    )
    .unwrap();
    let lighter: serde_json::Value = serde_json::from_str(&stdout(&[
        "modes",
        "--config",
        partial.to_str().unwrap(),
        "--json",
    ]))
    .unwrap();
    let first = |v: &serde_json::Value| v["modes"][0]["frequency_hz"].as_f64().unwrap();
    assert!(
        first(&lighter) > first(&from_key),
        "a lighter shaft, a higher first mode"
    );
    // The rigid rotor's two modes.
    let rigid: serde_json::Value = serde_json::from_str(&stdout(&["modes", "--json"])).unwrap();
    assert_eq!(rigid["modes"].as_array().unwrap().len(), 2);
}

#[test]
fn modes_and_campbell_write_their_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("modes");
    stdout(&[
        "modes",
        "--set",
        "rotor.model=fe",
        "--out",
        out.to_str().unwrap(),
    ]);
    for f in [
        "modes.json",
        "mode_shapes.csv",
        "mode_1.svg",
        "mode_1.png",
        "mode_6.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let shapes = std::fs::read_to_string(out.join("mode_shapes.csv")).unwrap();
    assert_eq!(
        shapes.lines().next().unwrap(),
        "mode,frequency_hz,node,z_mm,x_re,x_im,y_re,y_im"
    );
    let out = dir.path().join("campbell");
    let text = stdout(&[
        "campbell",
        "--set",
        "rotor.model=fe",
        "--speeds-rpm",
        "0:12000:200",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(text.contains("crosses mode"), "{text}");
    for f in [
        "campbell.json",
        "campbell.csv",
        "campbell.svg",
        "campbell.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("campbell.json")).unwrap()).unwrap();
    assert_eq!(c["speeds_rpm"].as_array().unwrap().len(), 61);
    // Each critical speed lies where its line meets its branch: 2 f_s meets the first mode
    // (about 163 Hz) near 4900 rpm, 1× near 9800 rpm.
    let critical = c["critical_speeds"].as_array().unwrap();
    assert!(critical.len() >= 2, "{critical:?}");
    for k in critical {
        let rpm = k["speed_rpm"].as_f64().unwrap();
        let order = if k["excitation"] == "1x" {
            1.0
        } else {
            2.0 * c["supply_per_rotor"].as_f64().unwrap()
        };
        assert!((k["frequency_hz"].as_f64().unwrap() - order * rpm / 60.0).abs() < 1e-9);
    }
}

#[test]
fn bad_flexible_input_is_refused_by_name() {
    assert_clean_error(
        &["modes", "--set", "fe.density_kg_m3=-1"],
        &["fe.density_kg_m3", "-1"],
    );
    assert_clean_error(
        &["modes", "--set", "fe.elements=3"],
        &["fe.elements", "file"],
    );
    assert_clean_error(
        &[
            "modes",
            "--set",
            "fe.output_node=99",
            "--set",
            "rotor.model=fe",
        ],
        &["fe.output_node", "99", "[0, 8]"],
    );
    assert_clean_error(
        &["campbell", "--speeds-rpm", "100:50:10"],
        &["100:50:10", "TO must exceed FROM"],
    );
    assert_clean_error(&["campbell", "--speeds-rpm", "0:1e6:1"], &["at most"]);
    assert_clean_error(&["init", "--rotor", "beam"], &["beam", "jeffcott | fe"]);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.toml");
    std::fs::write(
        &file,
        "[rotor]\nmodel = \"fe\"\n[fe]\ndensity_kg_m3 = 7810.0\nyoungs_modulus_gpa = 211.0\n\
         shear_modulus_gpa = 81.2\nbearing_nodes = [0, 2]\ncore_nodes = [1, 2]\noutput_node = 1\n\
         elements = [ { length_mm = 50.0, outer_diameter_mm = 25.0, inner_diameter_mm = 30.0 }, \
         { length_mm = 50.0, outer_diameter_mm = 25.0 } ]\n",
    )
    .unwrap();
    assert_clean_error(
        &["modes", "--config", file.to_str().unwrap()],
        &["fe.elements[0].inner_diameter_mm", "30"],
    );
    // A mistyped element is named by its index.
    let typo = dir.path().join("typo.toml");
    std::fs::write(
        &typo,
        "[rotor]\nmodel = \"fe\"\n[fe]\nelements = [ { length_mm = 25.0, outer_diameter_mm = 25.0 }, \
         { length_mm = \"a\", outer_diameter_mm = 3.0 } ]\n",
    )
    .unwrap();
    assert_clean_error(
        &["modes", "--config", typo.to_str().unwrap()],
        &["typo.toml", "fe.elements[1]", "length_mm"],
    );
    // An [fe] group without rotor.model = "fe" is not silently ignored.
    let file = dir.path().join("forgot.toml");
    let text = stdout(&["init", "--rotor", "fe"]).replace("model = \"fe\"", "model = \"jeffcott\"");
    std::fs::write(&file, text).unwrap();
    assert_clean_error(
        &["run", "--config", file.to_str().unwrap()],
        &["rotor.model", "[fe]"],
    );
}
