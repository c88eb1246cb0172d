//! Measured records on synthetic "measurements": the simulator at known parameters,
//! with white noise, a DC offset, another sample rate, a speed 0.2 % off nominal and sensor
//! quantisation added. The analysis must recover the lines within the statistical tolerance of
//! the added noise; calibration must recover e_u and G_r; bad records are clear errors.

mod common;
use common::{assert_clean_error, motordyn, write_mat, write_mat_arrays};
use motordyn::analysis::Axis;
use motordyn::measured::compare::analyze;
use motordyn::measured::{load, Sidecar};
use motordyn::{run, Config, ConfigBuilder, RunResult};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The factory-balanced rotor (e_u = 10 µm, the default before the rig's 400 µm), whose lines
/// these synthetic records were designed around, with `sets` over it.
fn simulate(sets: &[String]) -> RunResult {
    let mut b = ConfigBuilder::new().with_set(OLD_MOTOR).unwrap();
    for s in sets {
        b = b.with_set(s).unwrap();
    }
    run(&b.build().unwrap()).unwrap()
}

const OLD_MOTOR: &str = "rotor.unbalance_eccentricity_um=10";

/// Gaussian noise by Box-Muller from a seeded generator.
fn gaussian(rng: &mut fastrand::Rng) -> f64 {
    let (u, v) = (rng.f64().max(1e-300), rng.f64());
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

struct Distortion {
    noise_um: f64,
    offset_um: f64,
    quantum_um: Option<f64>,
}

/// Write a "measured" CSV (t_s, y_um, x_um) of `result` with noise, offset and quantisation, and
/// its sidecar. Returns the path.
fn write_record(
    dir: &Path,
    name: &str,
    result: &RunResult,
    d: &Distortion,
    sidecar: &str,
    seed: u64,
) -> PathBuf {
    let mut rng = fastrand::Rng::with_seed(seed);
    let mut text = String::from("t_s,y_um,x_um\n");
    let r = &result.record;
    let mut sensor = |v: f64| {
        let v = v * 1e6 + d.offset_um + d.noise_um * gaussian(&mut rng);
        d.quantum_um.map_or(v, |q| (v / q).round() * q)
    };
    for i in 0..r.t.len() {
        let (y, x) = (sensor(r.y[i]), sensor(r.x[i]));
        text.push_str(&format!("{:.10},{y:.6},{x:.6}\n", r.t[i]));
    }
    let path = dir.join(format!("{name}.csv"));
    std::fs::write(&path, text).unwrap();
    std::fs::write(dir.join(format!("{name}.toml")), sidecar).unwrap();
    path
}

/// |measured - true| ≤ 5 σ √(2/N) + 0.2 % (σ² = noise² + q²/12: the fit's standard error of an
/// amplitude in white noise, five times, plus the leakage of lines outside the named set).
fn tolerance_um(d: &Distortion, n: usize, truth_um: f64) -> f64 {
    let sigma = (d.noise_um.powi(2) + d.quantum_um.map_or(0.0, |q| q * q / 12.0)).sqrt();
    5.0 * sigma * (2.0 / n as f64).sqrt() + 2e-3 * truth_um
}

fn check_recovery(truth: &RunResult, path: &Path, d: &Distortion, true_speed_rpm: f64) {
    let record = load(path, &Sidecar::default()).unwrap();
    let a = analyze(&record, &Config::default(), None).unwrap();
    assert!(
        (a.speed_rpm / true_speed_rpm - 1.0).abs() < 1e-4,
        "speed {} vs {true_speed_rpm}",
        a.speed_rpm
    );
    let n = record.samples();
    for name in ["fr", "2fs", "fvc", "2fr"] {
        let t = truth.summary.component(name).unwrap();
        let m = a.component(name).unwrap();
        for (got, want, axis) in [
            (m.y_um.unwrap(), t.y_um.unwrap(), "y"),
            (m.x_um.unwrap(), t.x_um.unwrap(), "x"),
        ] {
            let tol = tolerance_um(d, n, want);
            assert!(
                (got - want).abs() < tol,
                "{name} {axis}: {got} µm vs {want} µm (tolerance {tol})"
            );
        }
    }
    if let Some(q) = d.quantum_um {
        let got = a.quantization_um.expect("quantisation detected");
        assert!((got / q - 1.0).abs() < 1e-6, "quantisation {got} vs {q}");
    }
}

#[test]
fn analyze_recovers_lines_through_noise_offset_rate_speed_and_a_coarse_dithered_sensor() {
    // Large unbalance, lines of several µm: the rig's 1 µm resolution, dithered by 0.6 µm noise,
    // at 2500 Hz, running 0.2 % above the nominal 1196 rpm.
    let speed = 1196.0 * 1.002;
    let truth = simulate(&[
        "rotor.unbalance_eccentricity_um=400".into(),
        format!("operating.speed_rpm={speed}"),
        "solver.sample_rate_hz=2500.0".into(),
        "solver.samples=20000".into(),
    ]);
    let dir = tempfile::tempdir().unwrap();
    let d = Distortion {
        noise_um: 0.6,
        offset_um: 37.5,
        quantum_um: Some(1.0),
    };
    let path = write_record(dir.path(), "coarse", &truth, &d, "speed_rpm = 1196.0\n", 1);
    check_recovery(&truth, &path, &d, speed);
}

#[test]
fn analyze_recovers_sub_micron_lines_on_a_fine_sensor() {
    // The default motor: sub-µm lines, a 0.01 µm sensor with 0.004 µm noise.
    let truth = simulate(&["operating.speed_rpm=1795.0".into()]);
    let dir = tempfile::tempdir().unwrap();
    let d = Distortion {
        noise_um: 0.004,
        offset_um: -3.0,
        quantum_um: Some(0.01),
    };
    let path = write_record(dir.path(), "fine", &truth, &d, "speed_rpm = 1795.0\n", 2);
    check_recovery(&truth, &path, &d, 1795.0);
}

#[test]
fn coarse_steps_without_dither_distort_sub_micron_lines() {
    // The rig's 1 µm steps on sub-µm lines with little noise: a staircase, not the lines.
    let truth = simulate(&[
        "operating.speed_rpm=1795.0".into(),
        "solver.samples=8192".into(),
    ]);
    let dir = tempfile::tempdir().unwrap();
    let d = Distortion {
        noise_um: 0.01,
        offset_um: 0.3,
        quantum_um: Some(1.0),
    };
    let path = write_record(dir.path(), "stair", &truth, &d, "speed_rpm = 1795.0\n", 3);
    let a = analyze(
        &load(&path, &Sidecar::default()).unwrap(),
        &Config::default(),
        None,
    )
    .unwrap();
    let want = truth.summary.component("fvc").unwrap().y_um.unwrap();
    let got = a.component("fvc").unwrap().y_um.unwrap();
    assert!(
        (got - want).abs()
            > tolerance_um(
                &Distortion {
                    quantum_um: None,
                    ..d
                },
                8192,
                want
            ),
        "{got} vs {want}"
    );
}

#[test]
fn a_mat_file_reads_like_its_csv() {
    let truth = simulate(&["solver.samples=8192".into()]);
    let dir = tempfile::tempdir().unwrap();
    let t = &truth.record.t;
    let y: Vec<f64> = truth.record.y.iter().map(|v| v * 1e3).collect();
    let path = dir.path().join("rig.mat");
    write_mat(&path, &[("t", t), ("y_mm", &y)]);
    std::fs::write(dir.path().join("rig.toml"), "speed_rpm = 1196.0\n").unwrap();
    let record = load(&path, &Sidecar::default()).unwrap();
    assert!((record.sample_rate_hz - 2049.0).abs() < 1e-6 && record.x.is_none());
    let a = analyze(&record, &Config::default(), None).unwrap();
    let want = truth.summary.component("2fs").unwrap().y_um.unwrap();
    let got = a.component("2fs").unwrap().y_um.unwrap();
    assert!((got / want - 1.0).abs() < 1e-3, "{got} vs {want}");
}

#[test]
fn bad_records_give_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let rows: String = (0..4096)
        .map(|i| format!("{},{}\n", i as f64 / 2049.0, (i as f64 * 0.06).sin()))
        .collect();
    let empty = file("empty.csv", "");
    assert_clean_error(&["analyze", &empty, "--speed-rpm", "1196"], &["empty"]);
    let nan = file("nan.csv", &format!("t_s,y_um\n{rows}1.999,nan\n"));
    assert_clean_error(
        &["analyze", &nan, "--speed-rpm", "1196"],
        &["row 4098", "y_um", "nan"],
    );
    let back = file(
        "back.csv",
        &format!("t_s,y_um\n0.0,1\n0.1,2\n0.05,3\n{rows}"),
    );
    assert_clean_error(
        &["analyze", &back, "--speed-rpm", "1196"],
        &["not increasing", "row 4"],
    );
    let good = file("good.csv", &format!("t_s,y_um\n{rows}"));
    // Calibration bounds must lie within the key's range.
    assert_clean_error(
        &[
            "calibrate",
            &good,
            "--fit",
            "rotor.damping_ns_per_m",
            "--bounds",
            "rotor.damping_ns_per_m=-10:1e9",
        ],
        &["the bounds of rotor.damping_ns_per_m", "-10", "[0, 1e7]"],
    );
    // A NaN rate is refused even though the time column gives one.
    assert_clean_error(
        &[
            "analyze",
            &good,
            "--speed-rpm",
            "1196",
            "--sample-rate-hz",
            "nan",
        ],
        &["--sample-rate-hz", "NaN"],
    );
    assert_clean_error(
        &["analyze", &good, "--speed-rpm", "1196", "--column", "z"],
        &["column `z` not found", "t_s, y_um"],
    );
    // 2 s f_s = 0.133 Hz needs 1/(4 · 0.133) = 1.9 s; this record is 2 s long but asks for 0.05 Hz.
    assert_clean_error(
        &[
            "analyze",
            &good,
            "--speed-rpm",
            "1196",
            "--resolution-hz",
            "0.05",
        ],
        &["resolves", "0.05"],
    );
    let short = file(
        "short.csv",
        &format!(
            "t_s,y_um\n{}",
            rows.lines().take(2000).collect::<Vec<_>>().join("\n")
        ),
    );
    assert_clean_error(
        &["analyze", &short, "--speed-rpm", "1196"],
        &["resolves", "samples"],
    );
    let bare = file("bare.csv", &rows.replace(',', "\t"));
    assert_clean_error(
        &["analyze", &bare, "--speed-rpm", "1196", "--unit", "inch"],
        &["unit `inch`", "mm"],
    );
    assert_clean_error(
        &["analyze", &bare, "--speed-rpm", "1196"],
        &["unit is unknown"],
    );
    assert_clean_error(&["analyze", &good], &["running speed is unknown"]);
    assert_clean_error(
        &[
            "analyze",
            &good,
            "--speed-rpm",
            "1196",
            "--sample-rate-hz",
            "1000",
        ],
        &["time column gives", "1000"],
    );
    assert_clean_error(
        &[
            "analyze",
            &good,
            "--speed-rpm",
            "1196",
            "--column",
            "t_s",
            "--unit",
            "um",
        ],
        &["`t_s` is the time column"],
    );
    let metres: String = rows.lines().map(|l| format!("{l}e6\n")).collect();
    let big = file("big.csv", &format!("t_s,y_m\n{metres}"));
    assert_clean_error(
        &["analyze", &big, "--speed-rpm", "1196"],
        &["not a shaft displacement"],
    );
    let flat: String = (0..4096)
        .map(|i| format!("{},0\n", i as f64 / 2049.0))
        .collect();
    let zeros = file("zeros.csv", &format!("t_s,y_um\n{flat}"));
    assert_clean_error(
        &["analyze", &zeros, "--speed-rpm", "1196"],
        &["does not vary"],
    );
    // A 7 Hz sine: nothing near f_r = 19.9 Hz.
    let seven: String = (0..4096)
        .map(|i| {
            format!(
                "{},{}\n",
                i as f64 / 2049.0,
                (2.0 * std::f64::consts::PI * 7.0 * i as f64 / 2049.0).sin()
            )
        })
        .collect();
    let off = file("off.csv", &format!("t_s,y_um\n{seven}"));
    assert_clean_error(
        &["analyze", &off, "--speed-rpm", "1196"],
        &["no line stands out within ±3 %"],
    );
    // The headerless TSV with a unit analyses.
    let o = motordyn(&[
        "analyze",
        &bare,
        "--speed-rpm",
        "1196",
        "--unit",
        "um",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Without a header the columns are t y [x]: a horizontal `--column x` is the one
    // displacement column of `t v`, and a `t y x` record cannot say which of its two it means.
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let flags = Sidecar {
        speed_rpm: Some(1196.0),
        column: Some("x".into()),
        unit: Some("um".into()),
        ..Sidecar::default()
    };
    let record = load(Path::new(&bare), &flags).unwrap();
    assert!(record.y.is_none() && record.x.is_some(), "{record:?}");
    let a = analyze(&record, &Config::default(), None).unwrap();
    assert_eq!(a.axis, Axis::X);
    let fr = a.component("fr").unwrap();
    // The same column read as x reads the same fr as read as y.
    assert_eq!(
        fr.x_um.unwrap(),
        v["components"]["fr"]["y_um"].as_f64().unwrap()
    );
    assert!(fr.y_um.is_none());
    let pairs: String = rows
        .lines()
        .map(|l| format!("{l},{}\n", l.split(',').nth(1).unwrap()))
        .collect();
    let three = file("three.csv", &pairs);
    assert_clean_error(
        &[
            "analyze",
            &three,
            "--speed-rpm",
            "1196",
            "--unit",
            "um",
            "--column",
            "x",
        ],
        &["three.csv", "without a header has 2", "give a header"],
    );
}

#[test]
fn json_contracts_of_analyze_and_compare() {
    let truth = simulate(&["solver.samples=8192".into()]);
    let dir = tempfile::tempdir().unwrap();
    let d = Distortion {
        noise_um: 0.001,
        offset_um: 0.0,
        quantum_um: None,
    };
    let path = write_record(
        dir.path(),
        "rec",
        &truth,
        &d,
        "speed_rpm = 1196.0\ntemperature_c = 23.0\n",
        4,
    );
    let p = path.to_str().unwrap();
    let o = motordyn(&["analyze", p, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [
        "speed_rpm",
        "rotor_hz",
        "sample_rate_hz",
        "samples",
        "noise_floor_um",
    ] {
        assert!(v[k].is_number(), "analyze lacks {k}");
    }
    for k in ["hz", "y_um", "x_um"] {
        assert!(v["components"]["fr"][k].is_number(), "components.fr.{k}");
    }
    let out = dir.path().join("cmp");
    let o = motordyn(&[
        "compare",
        p,
        "--json",
        "--set",
        OLD_MOTOR,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // The record is the model at this very point: every line above noise deviates < 1 %.
    for (name, c) in v["components"].as_object().unwrap() {
        assert!(c["simulated"]["y_um"].is_number(), "{name}");
        if c["above_noise"] == true {
            let dev = c["deviation_pct"].as_f64().unwrap();
            assert!(dev.abs() < 1.0, "{name}: {dev} %");
        }
    }
    for f in [
        "compare.json",
        "compare.csv",
        "spectra.svg",
        "time.svg",
        "orbit.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
}

#[test]
fn calibrate_recovers_unbalance_and_clearance_from_three_speeds() {
    let (e_u, g_r) = (60.0, 14.0);
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for (i, speed) in [897.0, 1196.0, 1795.0].into_iter().enumerate() {
        let truth = simulate(&[
            format!("rotor.unbalance_eccentricity_um={e_u}"),
            format!("bearing.radial_clearance_um={g_r}"),
            format!("operating.speed_rpm={speed}"),
            "solver.samples=8192".into(),
        ]);
        let d = Distortion {
            noise_um: 0.002,
            offset_um: 1.0,
            quantum_um: None,
        };
        files.push(write_record(
            dir.path(),
            &format!("r{i}"),
            &truth,
            &d,
            &format!("speed_rpm = {speed}\n"),
            10 + i as u64,
        ));
    }
    let out = dir.path().join("cal");
    let mut args = vec!["calibrate".to_string()];
    args.extend(files.iter().map(|f| f.to_str().unwrap().to_string()));
    args.extend(
        [
            "--fit",
            "rotor.unbalance_eccentricity_um,bearing.radial_clearance_um",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ]
        .map(String::from),
    );
    let o = Command::new(env!("CARGO_BIN_EXE_motordyn"))
        .args(&args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let fitted = |k: &str| v["fitted"][k]["value"].as_f64().unwrap();
    let (fe, fg) = (
        fitted("rotor.unbalance_eccentricity_um"),
        fitted("bearing.radial_clearance_um"),
    );
    assert!(
        (fe / e_u - 1.0).abs() < 0.05,
        "e_u {fe} vs {e_u}: {}",
        serde_json::to_string(&v).unwrap()
    );
    assert!((fg / g_r - 1.0).abs() < 0.05, "G_r {fg} vs {g_r}");
    assert!(v["residual_after"].as_f64().unwrap() < v["residual_before"].as_f64().unwrap());
    assert!(v["fitted"]["bearing.radial_clearance_um"]["std_error"].is_number());
    assert!(v["iterations"].as_u64().unwrap() > 0);
    let toml = std::fs::read_to_string(out.join("calibrated.toml")).unwrap();
    let c = Config::from_toml_str(&toml).unwrap();
    assert!((c.rotor.unbalance_eccentricity_um - fe).abs() < 1e-9);
}

/// A pure sine at f_r (and optionally a 2 f_s line) as a CSV record with its sidecar.
fn sine_record(dir: &Path, n: usize, with_2fs_um: f64, column_x: bool) -> PathBuf {
    sine_record_at(dir, n, 2049.0, with_2fs_um, column_x)
}

fn sine_record_at(dir: &Path, n: usize, rate: f64, with_2fs_um: f64, column_x: bool) -> PathBuf {
    use motordyn::reference::{rig_frequencies_hz, synthetic_um, Tone};
    let (f_r, f_s) = rig_frequencies_hz(1196.0);
    let tones = [
        Tone::sine(f_r, 5.0),
        Tone {
            hz: 2.0 * f_s,
            amplitude_um: with_2fs_um,
            phase_rad: 0.3,
        },
    ];
    let mut text = String::from(if column_x { "t_s,x_um\n" } else { "t_s,y_um\n" });
    for i in 0..n {
        let t = i as f64 / rate;
        let v = synthetic_um(&tones, t);
        text.push_str(&format!("{t:.10},{v:.9}\n"));
    }
    let name = format!("sine-{n}-{rate}-{with_2fs_um}-{column_x}");
    let path = dir.join(format!("{name}.csv"));
    std::fs::write(&path, text).unwrap();
    let column = if column_x { "column = \"x\"\n" } else { "" };
    std::fs::write(
        dir.join(format!("{name}.toml")),
        format!("speed_rpm = 1196.0\n{column}"),
    )
    .unwrap();
    path
}

#[test]
fn a_lone_line_is_read_as_fr_not_as_a_sideband_of_another_speed() {
    let dir = tempfile::tempdir().unwrap();
    // Lengths and rates whose bin is wider than 2 s f_s (4,096-12,000 samples at 2,049 Hz; 8 s
    // at 1-51.2 kHz) once read a sideband of a shifted speed, or found no line at all.
    for (n, rate, two_fs, x) in [
        (4096, 2049.0, 0.0, false),
        (6000, 2049.0, 0.0, false),
        (8192, 2049.0, 0.0, false),
        (12000, 2049.0, 0.0, false),
        (16384, 2049.0, 0.0, false),
        (40000, 2049.0, 0.0, false),
        (40000, 2049.0, 0.0, true),
        (40000, 2049.0, 1.0, false),
        (8000, 1000.0, 0.0, false),
        (80000, 10000.0, 0.0, false),
        (409600, 51200.0, 0.0, false),
    ] {
        let path = sine_record_at(dir.path(), n, rate, two_fs, x);
        let record = load(&path, &Sidecar::default()).unwrap();
        let a = analyze(&record, &Config::default(), None).unwrap();
        let fr = a.component("fr").unwrap();
        // The chosen column is the one analysed, on its own axis.
        let (axis, other) = if x {
            (Axis::X, Axis::Y)
        } else {
            (Axis::Y, Axis::X)
        };
        assert_eq!(a.axis, axis);
        assert!(fr.amplitude_um(other).is_none(), "{fr:?}");
        let amp = fr.amplitude_um(axis).unwrap();
        println!(
            "{n} samples, 2fs {two_fs} µm, x {x}: {:.4} rpm, fr {amp:.6} µm, warnings {:?}",
            a.speed_rpm, a.warnings
        );
        assert!(
            (a.speed_rpm - 1196.0).abs() < 0.01,
            "{n}: read {} rpm",
            a.speed_rpm
        );
        assert!(a.warnings.is_empty(), "{:?}", a.warnings);
        assert!((amp / 5.0 - 1.0).abs() < 1e-3, "{n}: fr {amp} µm");
    }
}

#[test]
fn compare_reads_a_lone_line_as_fr() {
    let dir = tempfile::tempdir().unwrap();
    let path = sine_record(dir.path(), 40000, 0.0, false);
    let o = motordyn(&["compare", path.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let text = v.to_string();
    let speed = v
        .pointer("/speed_rpm")
        .and_then(serde_json::Value::as_f64)
        .unwrap_or_else(|| panic!("no measured speed in {text}"));
    assert!((speed - 1196.0).abs() < 0.01, "compare read {speed} rpm");
}

/// The analysis warns with `text`.
fn assert_warns(a: &motordyn::measured::compare::RecordAnalysis, text: &str) {
    assert!(
        a.warnings.iter().any(|w| w.contains(text)),
        "{:.4} rpm, {:?}",
        a.speed_rpm,
        a.warnings
    );
}

#[test]
fn a_record_two_speeds_explain_equally_well_is_flagged() {
    // Two equal lines 2 s f_s apart, each with its 2 f_s: read at the lower one, the upper is
    // its 2fs-fr sideband; read at the upper one, the lower is its 3fr-2fs. Broadband noise
    // far above the one leftover 2 f_s line makes the two residuals equal to within 2 %.
    let dir = tempfile::tempdir().unwrap();
    let slip = 0.0033;
    let f = 1196.0 / 60.0;
    let delta = 2.0 * f / (1.0 - slip) - 2.0 * f;
    let two_fs = |fr: f64| 2.0 * fr / (1.0 - slip);
    let lines = [
        (f, 5.0),
        (f + delta, 5.0),
        (two_fs(f), 1.0),
        (two_fs(f + delta), 1.0),
    ];
    let mut rng = fastrand::Rng::with_seed(3);
    let mut text = String::from("t_s,y_um\n");
    for i in 0..40_000 {
        let t = i as f64 / 2049.0;
        let v: f64 = lines
            .iter()
            .enumerate()
            .map(|(k, (hz, a))| a * (2.0 * std::f64::consts::PI * hz * t + k as f64).cos())
            .sum::<f64>()
            + 10.0 * (rng.f64() - 0.5);
        text.push_str(&format!("{t:.10},{v:.9}\n"));
    }
    let path = dir.path().join("twin.csv");
    std::fs::write(&path, text).unwrap();
    std::fs::write(dir.path().join("twin.toml"), "speed_rpm = 1196.0\n").unwrap();
    let record = load(&path, &Sidecar::default()).unwrap();
    let a = analyze(&record, &Config::default(), None).unwrap();
    assert_warns(&a, "the speed is ambiguous");
}

#[test]
fn a_mat_array_whose_dimensions_do_not_match_its_values_is_refused() {
    // Found by the damaged-record property: one flipped bit makes a 3000 × 1 array's column
    // count 2^29 + 1 over its 3000 values.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.mat");
    let y: Vec<f64> = (0..3000).map(|i| (i as f64 * 0.1).sin()).collect();
    write_mat(&path, &[("y_um", &y)]);
    let mut bytes = std::fs::read(&path).unwrap();
    // 128-byte header, the matrix tag, the array flags (16) and the dimensions' tag (8): then
    // rows and columns, little-endian.
    let columns_at = 128 + 8 + 16 + 8 + 4;
    assert_eq!(bytes[columns_at..columns_at + 4], 1i32.to_le_bytes());
    bytes[columns_at + 3] ^= 0x20;
    std::fs::write(&path, bytes).unwrap();
    let sidecar = Sidecar {
        sample_rate_hz: Some(2049.0),
        speed_rpm: Some(1196.0),
        ..Sidecar::default()
    };
    let err = load(&path, &sidecar).unwrap_err().to_string();
    assert!(
        err.contains("bad.mat") && err.contains("3000×536870913") && err.contains("3000 values"),
        "{err}"
    );
}

#[test]
fn a_nominal_speed_more_than_3_percent_off_is_flagged() {
    // The line at 1196 rpm lies just outside ±3 % of 1160 rpm: its skirt is the band's largest.
    let dir = tempfile::tempdir().unwrap();
    let path = sine_record(dir.path(), 40000, 0.0, false);
    let flags = Sidecar {
        speed_rpm: Some(1160.0),
        ..Sidecar::default()
    };
    let record = load(&path, &flags).unwrap();
    let a = analyze(&record, &Config::default(), None).unwrap();
    assert_warns(&a, "band's edge");
}

#[test]
fn compare_of_the_x_column_is_against_the_model_x() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let o = motordyn(&["run", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = out.join("response.csv");
    let o = motordyn(&[
        "compare",
        csv.to_str().unwrap(),
        "--speed-rpm",
        "1196",
        "--column",
        "x",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["axis"], "x");
    // The model's own record: measured and simulated x agree.
    let fr = &v["components"]["fr"];
    let deviation = fr["deviation_pct"].as_f64().unwrap();
    assert!(deviation.abs() < 0.1, "fr x deviates {deviation} %");
    // The report gives the column as x, with no y.
    assert!(fr["x_um"].is_number() && fr["y_um"].is_null(), "{fr}");
    assert!(fr["simulated"]["x_um"].is_number(), "{fr}");
    assert!(fr["simulated"]["y_um"].is_null(), "{fr}");
    // In the library the column sits on the x axis, the model's x beside it.
    let flags = Sidecar {
        speed_rpm: Some(1196.0),
        column: Some("x".into()),
        ..Sidecar::default()
    };
    let record = load(&csv, &flags).unwrap();
    assert!(record.y.is_none(), "a horizontal column is x alone");
    let a = analyze(&record, &Config::default(), None).unwrap();
    let measured = a.component("fr").unwrap();
    assert_eq!(measured.x_um, fr["x_um"].as_f64());
    assert!(measured.y_um.is_none());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let model_x = summary["components"]["fr"]["x_um"].as_f64().unwrap();
    assert!(
        (measured.x_um.unwrap() / model_x - 1.0).abs() < 1e-3,
        "fr x {:?} µm vs the run's {model_x} µm",
        measured.x_um
    );
}

#[test]
fn errors_name_the_file_line_past_comments_blank_lines_and_a_bom() {
    let dir = tempfile::tempdir().unwrap();
    let check = |name: &str, text: &str, says: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let flags = Sidecar {
            speed_rpm: Some(1196.0),
            ..Sidecar::default()
        };
        let err = load(&path, &flags).map(|_| ()).unwrap_err().to_string();
        assert!(err.contains(says), "{name}: {err}");
    };
    let rows = "0,1\n0.001,2\n0.002,3\n";
    check(
        "a.csv",
        &format!("# c1\n# c2\nt_s,y_um\n{rows}0.003,abc\n"),
        "row 7, column `y_um`",
    );
    check(
        "b.csv",
        &format!("# c1\n# c2\nt_s,y_um\n{rows}0.0005,4\n"),
        "not increasing at row 7",
    );
    check(
        "c.csv",
        "t_s,y_um\n0,1\n0.001,2\n\n# note\n0.002,3\n0.003,4,5\n",
        "row 7 has 3 fields",
    );
    // A BOM before a comment, an indented comment, and lines of blanks read as comments do.
    for (name, head) in [
        ("d.csv", "\u{feff}# rig A\n"),
        ("e.csv", "  # rig A\n"),
        ("f.csv", "   \n"),
    ] {
        check(
            name,
            &format!("{head}t_s,y_um\n{rows} \n0.003,abc\n"),
            "row 7, column `y_um`",
        );
    }
}

/// A short record's time (s) and two displacement columns (µm) at 2,049 Hz.
fn short_columns() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..4096).map(|i| i as f64 / 2049.0).collect();
    let y = t.iter().map(|t| 5.0 * (125.2 * t).sin()).collect();
    let x = t.iter().map(|t| 3.0 * (125.2 * t).cos()).collect();
    (t, y, x)
}

#[test]
fn a_column_or_array_named_twice_or_a_complex_array_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let (t, y, x) = short_columns();
    let error = |path: &Path| load(path, &Sidecar::default()).unwrap_err().to_string();
    let sidecar = |path: &Path| std::fs::write(path.with_extension("toml"), "speed_rpm = 1196.0\n");
    // A header naming a column twice, also in another spelling.
    for (file, header, says) in [
        (
            "twice.csv",
            "t_s,y_um,y_um",
            "columns 2 (`y_um`) and 3 (`y_um`) have the same name",
        ),
        (
            "spelt.csv",
            "t_s,y (um),Y_um",
            "columns 2 (`y (um)`) and 3 (`Y_um`) have the same name",
        ),
    ] {
        let path = dir.path().join(file);
        let mut text = format!("{header}\n");
        for i in 0..t.len() {
            text.push_str(&format!("{},{},{}\n", t[i], y[i], x[i]));
        }
        std::fs::write(&path, text).unwrap();
        sidecar(&path).unwrap();
        let err = error(&path);
        assert!(err.contains(file) && err.contains(says), "{err}");
        assert_clean_error(&["analyze", path.to_str().unwrap()], &[file, says]);
    }
    // Two columns that are each the asked column with a unit.
    let path = dir.path().join("units.csv");
    let mut text = String::from("t_s,y_um,y_mm\n");
    for i in 0..t.len() {
        text.push_str(&format!("{},{},{}\n", t[i], y[i], y[i] * 1e-3));
    }
    std::fs::write(&path, text).unwrap();
    let err = error(&path);
    assert!(
        err.contains("units.csv") && err.contains("`y` could be `y_um` or `y_mm`"),
        "{err}"
    );
    // Two arrays of one name, and a matrix column named like another array.
    let path = dir.path().join("twice.mat");
    write_mat(&path, &[("t", &t), ("y_um", &y), ("y_um", &x)]);
    let err = error(&path);
    assert!(
        err.contains("twice.mat") && err.contains("two arrays are named `y_um`"),
        "{err}"
    );
    let path = dir.path().join("matrix.mat");
    let both: Vec<f64> = y.iter().chain(&x).copied().collect();
    let n = t.len() as i32;
    write_mat_arrays(
        &path,
        &[
            ("t", [n, 1], &t, None),
            ("y", [n, 2], &both, None),
            ("y_1", [n, 1], &x, None),
        ],
    );
    let err = error(&path);
    assert!(
        err.contains("matrix.mat") && err.contains("`y_1` and `y_1` name the same column"),
        "{err}"
    );
    // A complex array: its imaginary part is not dropped.
    let path = dir.path().join("complex.mat");
    write_mat_arrays(
        &path,
        &[("t", [n, 1], &t, None), ("y_um", [n, 1], &y, Some(&x))],
    );
    sidecar(&path).unwrap();
    let err = error(&path);
    assert!(
        err.contains("complex.mat") && err.contains("array `y_um` is complex"),
        "{err}"
    );
    assert_clean_error(
        &["analyze", path.to_str().unwrap()],
        &["complex.mat", "`y_um` is complex"],
    );
    // The same arrays, real, read.
    write_mat_arrays(
        &path,
        &[("t", [n, 1], &t, None), ("y_um", [n, 1], &y, None)],
    );
    assert!(load(&path, &Sidecar::default()).is_ok());
}

#[test]
fn a_mat_file_that_does_not_parse_or_holds_an_empty_array_is_told_in_words() {
    let dir = tempfile::tempdir().unwrap();
    let (t, y, _) = short_columns();
    let error = |path: &Path| load(path, &Sidecar::default()).unwrap_err().to_string();
    let debug_text = ["ParseError", "Failure", "Error {", "code:"];
    let valid = dir.path().join("valid.mat");
    write_mat(&valid, &[("t", &t), ("y_um", &y)]);
    let bytes = std::fs::read(&valid).unwrap();
    // A damaged array-flags tag (its type, miUINT32, made miINT64), a text file, a short file.
    let mut damaged = bytes.clone();
    damaged[128 + 8] = 12;
    let mut text = b"t_s,y_um\n".to_vec();
    for i in 0..100 {
        text.extend(format!("{},{}\n", t[i], y[i]).bytes());
    }
    for (file, contents, says) in [
        (
            "damaged.mat",
            damaged,
            "a MATLAB v5 file with a damaged data element",
        ),
        (
            "text.mat",
            text,
            "not a MATLAB v5 file: its header has no byte-order mark",
        ),
        (
            "short.mat",
            bytes[..60].to_vec(),
            "not a MATLAB v5 file: 60 bytes",
        ),
    ] {
        let path = dir.path().join(file);
        std::fs::write(&path, contents).unwrap();
        let err = error(&path);
        assert!(err.contains(file) && err.contains(says), "{err}");
        for d in debug_text {
            assert!(!err.contains(d), "Debug text in {err}");
        }
    }
    // A 0×0 array, as MATLAB saves `[]`.
    let n = t.len() as i32;
    for (file, arrays, empty) in [
        (
            "no-time.mat",
            [("t", [0, 0], &[][..], None), ("y_um", [n, 1], &y[..], None)],
            "t",
        ),
        (
            "no-y.mat",
            [("t", [n, 1], &t[..], None), ("y_um", [0, 0], &[][..], None)],
            "y_um",
        ),
    ] {
        let path = dir.path().join(file);
        write_mat_arrays(&path, &arrays);
        let err = error(&path);
        assert!(
            err.contains(file) && err.contains(&format!("column `{empty}` is empty")),
            "{err}"
        );
        assert!(!err.contains("one sample"), "{err}");
    }
}

#[test]
fn calibrate_refuses_too_few_lines_above_the_noise_as_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    // One line, fr, above the noise.
    let path = sine_record(dir.path(), 8192, 0.0, false);
    let out = dir.path().join("cal");
    let (record, out_arg) = (path.to_str().unwrap(), out.to_str().unwrap());
    assert_clean_error(
        &[
            "calibrate",
            record,
            "--fit",
            "rotor.unbalance_eccentricity_um,rotor.damping_ns_per_m",
            "--out",
            out_arg,
        ],
        &[
            "only 1 line stands above the noise floor",
            "too few to fit 2 parameters",
        ],
    );
}

#[test]
fn calibrate_json_says_in_words_why_the_fit_stopped() {
    let dir = tempfile::tempdir().unwrap();
    let path = sine_record(dir.path(), 8192, 0.0, false);
    let out = dir.path().join("cal");
    let (record, out_arg) = (path.to_str().unwrap(), out.to_str().unwrap());
    let o = motordyn(&[
        "calibrate",
        record,
        "--fit",
        "rotor.unbalance_eccentricity_um",
        "--json",
        "--out",
        out_arg,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let printed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("calibrate.json")).unwrap())
            .unwrap();
    for v in [printed, written] {
        let termination = v["termination"].as_str().unwrap();
        assert!(
            termination.starts_with("converged") || termination.starts_with("stopped: "),
            "{termination}"
        );
        assert!(
            !termination.contains(['{', '}']),
            "Debug text: {termination}"
        );
    }
}
