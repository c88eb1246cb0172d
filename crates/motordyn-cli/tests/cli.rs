//! The command line as a new user meets it: bad input gives a named error and a non-zero exit
//! code (never a panic), and the documented commands produce the documented outputs.

mod common;
use common::{assert_clean_error, assert_fails_with, motordyn};
use std::path::Path;
use std::process::Output;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const SHORT: &str = "solver.samples=2049";

#[test]
fn bad_input_gives_a_clear_error() {
    assert_clean_error(
        &["run", "--set", "rotor.mass_kgs=5"],
        &["rotor.mass_kgs", "mass_kg"],
    );
    assert_clean_error(
        &["run", "--set", "rotor.mass_kg=-5"],
        &["rotor.mass_kg", "-5", "(0, 10000]"],
    );
    assert_clean_error(
        &["run", "--set", "motor.air_gap_mm=nan"],
        &["motor.air_gap_mm", "NaN"],
    );
    assert_clean_error(
        &["run", "--set", "bearing.ball_diameter_mm=40"],
        &["bearing.ball_diameter_mm", "40", "38.5"],
    );
    assert_clean_error(
        &[
            "run",
            "--set",
            "motor.air_gap_mm=0.01",
            "--temperature-c",
            "100",
        ],
        &["motor.air_gap_mm", "closes"],
    );
    assert_clean_error(
        &["run", "--set", "rotor.mass_kg=\"heavy\"", "--set", SHORT],
        &["rotor.mass_kg", "number"],
    );
    assert_clean_error(
        &["run", "--set", "motor.ump_model=\"exactt\""],
        &["ump_model", "exact"],
    );
    assert_fails_with(
        1,
        &["run", "--config", "/nonexistent/motor.toml"],
        &["/nonexistent/motor.toml"],
    );
    assert_clean_error(
        &["run", "--speed-rpm", "1300", "--supply-hz", "20"],
        &["slip"],
    );
    // A sweep none of whose points is valid is refused up front, and makes no folder.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    assert_clean_error(
        &[
            "sweep",
            "speed",
            "--speeds-rpm",
            "nan",
            "--out",
            out.to_str().unwrap(),
        ],
        &["operating.speed_rpm", "NaN"],
    );
    assert!(!out.exists(), "a refused sweep made {}", out.display());
    // An operating --set that a speed flag or a sweep's points would replace is refused, not
    // dropped.
    assert_clean_error(
        &[
            "run",
            "--set",
            "operating.supply_frequency_hz=30",
            "--speed-rpm",
            "1000",
        ],
        &["operating.supply_frequency_hz", "operating point"],
    );
    assert_clean_error(
        &["sweep", "speed", "--set", "operating.speed_rpm=900"],
        &["operating.speed_rpm", "operating point"],
    );
    assert_clean_error(&["bearing", "--load-n", "-3"], &["--load-n"]);
    assert_clean_error(
        &["bearing", "--load-n", "1e300"],
        &["--load-n", "1e300", "(0, 1e8]"],
    );
    // Degenerate but in range: refused up front, the number printed readably.
    assert_clean_error(
        &["run", "--set", "bearing.ball_diameter_mm=5e-324"],
        &["bearing.ball_diameter_mm", "= 5e-324", "Hertz constant"],
    );
    // A long value is echoed cut to a readable length.
    let long = format!("rotor.mass_kg=\"{}\"", "x".repeat(5000));
    let o = motordyn(&["run", "--set", &long]);
    let err = stderr(&o);
    assert!(
        err.contains("rotor.mass_kg") && err.len() < 600,
        "{} bytes: {err}",
        err.len()
    );
    assert_clean_error(
        &["run", "--set", "solver.method=\"rk4\""],
        &["solver.method", "dop853", "newmark"],
    );
    assert_clean_error(
        &["run", "--set", "solver.rtol=0"],
        &["solver.rtol", "[1e-13, 0.01]"],
    );
}

#[test]
fn negative_numbers_after_a_space_reach_the_range_check() {
    assert_clean_error(&["run", "--speed-rpm", "-inf"], &["operating.speed_rpm"]);
    assert_clean_error(
        &["run", "--speed-rpm", "-1196"],
        &["operating.speed_rpm", "-1196"],
    );
    // The value reaches the command (which then fails on the missing file), not clap's
    // "unexpected argument '-2'".
    let o = motordyn(&["analyze", "/nonexistent.csv", "--sample-rate-hz", "-2049"]);
    let err = stderr(&o);
    assert!(!err.contains("unexpected argument"), "{err}");
    assert_eq!(o.status.code(), Some(1), "{err}");
}

#[test]
fn conformity_just_inside_its_bound_solves_or_names_the_key() {
    for value in ["0.50000001", "0.5000000000001"] {
        let o = motordyn(&[
            "bearing",
            "--json",
            "--set",
            &format!("bearing.inner_conformity={value}"),
        ]);
        let err = stderr(&o);
        assert!(
            o.status.success()
                || (o.status.code() == Some(2) && err.contains("bearing.inner_conformity")),
            "{value}: {err}"
        );
        assert!(
            !err.contains("NoBracketing") && !err.contains("panicked"),
            "{err}"
        );
    }
}

/// A record too short to separate the named lines (31 ms: fr, 2fr and fvc - fr are 12-31 Hz
/// apart) gives ill-determined amplitudes, and `run` says so; a record of one second does not.
#[test]
fn a_record_too_short_to_separate_the_lines_is_flagged() {
    let short = ["solver.samples=64", "solver.transient_s=0"];
    let o = motordyn(&["run", "--set", short[0], "--set", short[1]]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("barely separable"), "{}", stderr(&o));
    let o = motordyn(&["run", "--set", SHORT]);
    assert!(!stderr(&o).contains("barely separable"), "{}", stderr(&o));
}

#[test]
fn a_run_over_the_step_cap_is_refused_before_it_starts() {
    // A bare word for a string key is that string, even when it reads as a number.
    let o = motordyn(&["bearing", "--set", "bearing.designation=6205"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Large counts may be written as floats, as `init` writes them, and up to the range's top.
    let o = motordyn(&["run", "--set", "solver.max_steps=1e12", "--set", SHORT]);
    assert!(o.status.success(), "{}", stderr(&o));
    // 4e10 Newmark steps: refused at once, with the count and the key to raise.
    assert_clean_error(
        &[
            "run",
            "--set",
            "solver.method=\"newmark\"",
            "--set",
            "solver.sample_rate_hz=1e6",
            "--set",
            "solver.substeps=10000",
        ],
        &["solver.max_steps", "50000000", "needs 20399990000 steps"],
    );
    // DOP853 knows only a lower bound ahead (its largest step); a cap below it is refused too,
    // and a cap it reaches while running stops it with the time.
    assert_clean_error(
        &["run", "--set", "solver.max_steps=1000"],
        &["solver.max_steps", "at least"],
    );
    assert_fails_with(
        4,
        &["run", "--set", "solver.max_steps=50000"],
        &["solver.max_steps", "t = "],
    );
}

#[test]
fn convergence_checks_a_point_and_says_so() {
    let o = motordyn(&[
        "convergence",
        "--cases",
        "ump-only",
        "--speeds-rpm",
        "1196",
        "--set",
        "solver.samples=4096",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{text}{}", stderr(&o));
    assert!(text.contains("1 of 1 points converged"), "{text}");
    assert!(text.contains("response.y_pp_um"), "{text}");
    // Newmark at its coarsest accepted step is far from converged: exit code 3, and the point says so.
    let o = motordyn(&[
        "convergence",
        "--cases",
        "coupled",
        "--speeds-rpm",
        "1196",
        "--set",
        "solver.samples=4096",
        "--set",
        "solver.method=\"newmark\"",
        "--set",
        "solver.substeps=6",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(3), "{text}{}", stderr(&o));
    assert!(text.contains("NOT CONVERGED"), "{text}");
}

#[test]
fn a_rub_stops_with_time_and_state_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = motordyn(&[
        "run",
        "--set",
        "motor.max_eccentricity_ratio=0.021",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(4), "{err}");
    for what in ["rub", "t = ", "x = ", "y = ", "max_eccentricity_ratio"] {
        assert!(err.contains(what), "rub error lacks `{what}`: {err}");
    }
    assert!(
        !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
        "a failed run left files"
    );
}

#[test]
fn run_json_prints_the_summary_contract() {
    let o = motordyn(&["run", "--temperature-c", "45", "--json", "--set", SHORT]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let keys = [
        (
            "operating_point",
            &[
                "speed_rpm",
                "rotor_hz",
                "supply_hz",
                "cage_hz",
                "ball_pass_hz",
            ][..],
        ),
        (
            "thermal",
            &[
                "bearing_temperature_c",
                "core_temperature_c",
                "clearance_per_side_um",
                "air_gap_mm",
            ],
        ),
        (
            "bearing",
            &[
                "contact_stiffness_n_per_m1_5",
                "stiffness_x_n_per_m",
                "stiffness_y_n_per_m",
                "linear_stiffness_n_per_m",
                "gravity_sag_um",
            ],
        ),
        ("ump", &["stiffness_n_per_m", "active"]),
        ("static", &["x_um", "y_um"]),
        (
            "response",
            &[
                "x_mean_um",
                "y_mean_um",
                "x_pp_um",
                "y_pp_um",
                "y_max_abs_um",
            ],
        ),
        (
            "forces",
            &[
                "bearing_y_max_n",
                "ump_y_max_n",
                "bearing_y_amplitude_n",
                "ump_y_amplitude_n",
            ],
        ),
        (
            "solver",
            &[
                "time_step_s",
                "steps",
                "newton_iterations_mean",
                "newton_iterations_max",
            ],
        ),
    ];
    for (group, names) in keys {
        for k in names {
            assert!(!v[group][k].is_null(), "summary lacks {group}.{k}");
        }
    }
    assert_eq!(v["thermal"]["bearing_temperature_c"], 45.0);
    for name in [
        "fr", "2fr", "2fs", "2fs-fr", "3fr-2fs", "fc", "fvc", "fvc-fr", "fvc+fr", "2fvc",
    ] {
        for k in ["hz", "x_um", "y_um"] {
            assert!(
                v["components"][name][k].is_number(),
                "components.{name}.{k}"
            );
        }
    }
}

#[test]
fn run_out_writes_every_file_whole() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("nbb");
    let o = motordyn(&[
        "run",
        "--case",
        "nbb-only",
        "--speed-rpm",
        "2695",
        "--out",
        out.to_str().unwrap(),
        "--set",
        SHORT,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let read =
        |f: &str| std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
    let response = read("response.csv");
    assert!(response.starts_with("t_s,x_um,y_um,fbx_n,fby_n,fux_n,fuy_n\n"));
    assert_eq!(response.lines().count(), 2050);
    assert!(read("spectrum.csv").starts_with("f_hz,x_um,y_um\n"));
    let summary: serde_json::Value = serde_json::from_str(&read("summary.json")).unwrap();
    assert_eq!(summary["case"], "nbb-only");
    assert_eq!(summary["ump"]["active"], false);
    assert!((summary["operating_point"]["speed_rpm"].as_f64().unwrap() - 2695.0).abs() < 1e-9);
    for svg in ["time_y.svg", "orbit.svg", "spectrum.svg"] {
        let text = read(svg);
        assert!(
            text.contains("<svg") && text.trim_end().ends_with("</svg>"),
            "{svg}"
        );
        assert!(text.contains("(µm)"), "{svg} axis lacks its unit");
    }
    assert!(
        read("spectrum.svg").contains("fvc"),
        "named components are marked"
    );
    // Nothing but the outputs: the temporary files were renamed.
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), 6);
}

#[test]
fn init_prints_a_config_that_runs() {
    let o = motordyn(&["init"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("mass_kg = 5.0") && text.contains("# "));
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("my-motor.toml");
    std::fs::write(&file, text).unwrap();
    let o = motordyn(&[
        "run",
        "--config",
        file.to_str().unwrap(),
        "--set",
        "bearing.radial_clearance_um=20",
        "--set",
        SHORT,
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["thermal"]["clearance_per_side_um"], 10.0);
}

#[test]
fn bearing_calculator() {
    let o = motordyn(&["bearing", "--load-n", "250", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let k = v["contact_stiffness_n_per_m1_5"].as_f64().unwrap();
    assert!((k / 9.30e9 - 1.0).abs() < 0.01);
    assert!((v["ball_pass_ratio"].as_f64().unwrap() - 3.5722).abs() < 1e-4);
    // Between the table's 100 N and 500 N rows at G_r = 10 µm.
    let d = v["deflection_um"].as_f64().unwrap();
    assert!(d > 8.77 && d < 14.65, "{d}");
    assert!(v["stiffness_n_per_m"].as_f64().unwrap() > 0.0);
}

#[test]
fn help_explains_every_flag() {
    let o = motordyn(&["run", "--help"]);
    let text = String::from_utf8(o.stdout).unwrap();
    for flag in [
        "--config",
        "--set",
        "--case",
        "--speed-rpm",
        "--supply-hz",
        "--slip",
        "--temperature-c",
        "--out",
        "--json",
        "--window",
    ] {
        assert!(text.contains(flag), "run --help lacks {flag}");
    }
    assert!(Path::new(env!("CARGO_BIN_EXE_motordyn")).exists());
    assert!(motordyn(&["--help"]).status.success());
}

#[test]
fn a_write_error_on_stdout_is_an_error_but_a_closed_pipe_is_not() {
    if !Path::new("/dev/full").exists() {
        return; // not a Linux machine: nothing to write into
    }
    for args in [
        &["init"][..],
        &["run", "--json", "--set", SHORT],
        &["bearing", "--json"],
        &["run", "--set", SHORT],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_motordyn"))
            .args(args)
            .stdout(full)
            .output()
            .unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("cannot write to stdout"), "{args:?}: {err}");
    }
    // A reader that stops early (`| head -1`) is not a failure.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_motordyn"))
        .arg("init")
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let status = child.wait().unwrap();
    assert!(status.success(), "{status:?}");
}

#[test]
fn an_out_folder_that_is_a_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("taken");
    std::fs::write(&file, "not a folder").unwrap();
    let record = dir.path().join("rec");
    let o = motordyn(&[
        "run",
        "--set",
        "solver.samples=8192",
        "--out",
        record.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = record.join("response.csv");
    for command in ["analyze", "compare"] {
        let o = motordyn(&[
            command,
            csv.to_str().unwrap(),
            "--speed-rpm",
            "1196",
            "--out",
            file.join("sub").to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{command}: {err}");
        assert!(
            err.contains(&format!("{} is a file, not a folder", file.display())),
            "{command}: {err}"
        );
    }
    // Refused before the work: with a step cap of 1 the work itself would fail first (exit 4,
    // or failed points), so the folder's error shows that the check came before it.
    let sub = file.join("sub");
    for args in [
        vec![
            "run",
            "--set",
            "solver.max_steps=1",
            "--out",
            sub.to_str().unwrap(),
        ],
        vec![
            "study",
            "--set",
            "solver.max_steps=1",
            "--out",
            file.to_str().unwrap(),
        ],
    ] {
        let o = motordyn(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("is a file, not a folder"), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
}

#[test]
fn settings_that_cannot_give_a_right_answer_are_refused_up_front() {
    // A Newmark step that does not resolve the bearing mode.
    assert_clean_error(
        &[
            "run",
            "--set",
            "solver.method=\"newmark\"",
            "--set",
            "solver.substeps=5",
        ],
        &["solver.substeps", "bearing mode", "6 or more"],
    );
    // More worker threads than any machine has.
    assert_clean_error(
        &["sweep", "speed", "--threads", "100000000000"],
        &["--threads", "0..=1024"],
    );
    // A convergence check whose finer run would leave the tolerance's range.
    assert_clean_error(
        &[
            "convergence",
            "--speeds-rpm",
            "1196",
            "--cases",
            "coupled",
            "--set",
            "solver.rtol=1e-13",
        ],
        &["solver.rtol", "1e-14", "[1e-13, 0.01]"],
    );
}
