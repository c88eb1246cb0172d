//! `motordyn diagnose` on records the model writes, and its refusals.

mod common;
use common::{assert_fails_with, motordyn};

fn record(dir: &std::path::Path, kind: &str) -> std::path::PathBuf {
    record_with(dir, kind, &["--set", "fault.width_mm=0.356"])
}

/// A run at 1196 rpm, factory-balanced, of 16,384 samples, with the defect `kind` and `extra`
/// arguments: its response.csv.
fn record_with(dir: &std::path::Path, kind: &str, extra: &[&str]) -> std::path::PathBuf {
    let out = dir.join(kind);
    let mut args = vec![
        "run",
        "--speed-rpm",
        "1196",
        "--set",
        "rotor.unbalance_eccentricity_um=10",
        "--set",
        "solver.samples=16384",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let kind_set = format!("fault.kind={kind}");
    args.extend(["--set", kind_set.as_str()]);
    let o = motordyn(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out.join("response.csv")
}

#[test]
fn diagnose_names_an_inner_race_defect_and_a_healthy_bearing() {
    let dir = tempfile::tempdir().unwrap();
    for (kind, expected) in [("inner_race", "inner_race"), ("none", "healthy")] {
        let csv = record(dir.path(), kind);
        let out = dir.path().join(format!("{kind}-diagnosis"));
        let o = motordyn(&[
            "diagnose",
            csv.to_str().unwrap(),
            "--speed-rpm",
            "1196",
            "--set",
            "rotor.unbalance_eccentricity_um=10",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let verdicts = json["verdicts"].as_array().unwrap();
        assert_eq!(verdicts.len(), 4);
        assert_eq!(verdicts[0]["kind"], expected, "{kind}: {verdicts:?}");
        // Ranked: most likely first.
        let scores: Vec<f64> = verdicts
            .iter()
            .map(|v| v["score"].as_f64().unwrap())
            .collect();
        assert!(scores.windows(2).all(|w| w[0] >= w[1]), "{scores:?}");
        assert!(json["against_baseline"].as_bool().unwrap());
        for file in [
            "diagnosis.json",
            "envelope_spectrum.csv",
            "kurtogram.csv",
            "envelope_spectrum.svg",
            "envelope_spectrum.png",
            "kurtogram.svg",
            "kurtogram.png",
        ] {
            assert!(out.join(file).is_file(), "{kind}: {file}");
        }
    }
}

#[test]
fn diagnose_refuses_a_band_that_is_not_one() {
    let dir = tempfile::tempdir().unwrap();
    let csv = record(dir.path(), "none");
    let csv = csv.to_str().unwrap();
    for band in ["800", "800:200", "a:b", "-5:100"] {
        assert_fails_with(
            2,
            &["diagnose", csv, "--speed-rpm", "1196", "--band-hz", band],
            &["--band-hz"],
        );
    }
    // Beyond the Nyquist frequency of the 2049 Hz record.
    assert_fails_with(
        2,
        &[
            "diagnose",
            csv,
            "--speed-rpm",
            "1196",
            "--band-hz",
            "500:2000",
        ],
        &["envelope_band_hi_hz", "Nyquist"],
    );
}

#[test]
fn diagnose_takes_back_the_band_a_run_reports_and_refuses_one_too_narrow() {
    let dir = tempfile::tempdir().unwrap();
    let csv = record(dir.path(), "inner_race");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(csv.parent().unwrap().join("summary.json")).unwrap())
            .unwrap();
    // The kurtogram's band of the run ends on the Nyquist frequency; the record's time column,
    // written to ten digits, puts the rate a hair off 2049 Hz.
    let band = &summary["envelope"]["band"];
    let given = format!("{}:{}", band["lo_hz"], band["hi_hz"]);
    let csv = csv.to_str().unwrap();
    let o = motordyn(&[
        "diagnose",
        csv,
        "--speed-rpm",
        "1196",
        "--band-hz",
        &given,
        "--no-baseline",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(json["envelope"]["band_source"], "given");
    // A band's envelope spectrum reaches its width; §7.7 asks for 1.1 × the largest fundamental
    // plus its sideband, here BPFI + f_r with BPFI = (N f_r / 2)(1 + D/d_m) of the 6205.
    let f_r = 1196.0 / 60.0;
    let needed = 1.1 * (4.5 * f_r * (1.0 + 7.938 / 38.5) + f_r);
    let narrow = format!("700:{}", 700.0 + 0.9 * needed);
    assert_fails_with(
        2,
        &["diagnose", csv, "--speed-rpm", "1196", "--band-hz", &narrow],
        &["analysis.envelope_band_lo_hz", &format!("{needed:.1} Hz")],
    );
}

#[test]
fn a_given_band_leaves_no_earlier_kurtogram_behind() {
    let dir = tempfile::tempdir().unwrap();
    let csv = record(dir.path(), "none");
    let out = dir.path().join("d");
    let (csv, out_s) = (csv.to_str().unwrap(), out.to_str().unwrap());
    let base = ["diagnose", csv, "--speed-rpm", "1196", "--out", out_s];
    assert!(motordyn(&base).status.success());
    assert!(out.join("kurtogram.csv").is_file());
    let mut given = base.to_vec();
    given.extend(["--band-hz", "300:1000"]);
    let o = motordyn(&given);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in ["kurtogram.csv", "kurtogram.svg", "kurtogram.png"] {
        assert!(
            !out.join(name).exists(),
            "{name} is left from the earlier call"
        );
    }
    assert!(out.join("envelope_spectrum.csv").is_file());
}

#[test]
fn diagnose_reads_a_short_accelerometer_rate_record_of_the_force() {
    // 16,384 samples at 12 kHz (1.4 s): too short to resolve the pull's sidebands 2 s f_s
    // apart at 1196 rpm, which the diagnosis does not need.
    let dir = tempfile::tempdir().unwrap();
    let csv = record_with(
        dir.path(),
        "outer_race",
        &[
            "--set",
            "solver.sample_rate_hz=12000",
            "--set",
            "fault.position_deg=-90",
            "--set",
            "fault.width_mm=0.178",
        ],
    );
    let o = motordyn(&[
        "diagnose",
        csv.to_str().unwrap(),
        "--column",
        "fby",
        "--speed-rpm",
        "1196",
        "--set",
        "rotor.unbalance_eccentricity_um=10",
        "--set",
        "solver.sample_rate_hz=12000",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(json["verdicts"][0]["kind"], "outer_race", "{json}");
}

#[test]
fn diagnose_reads_the_force_on_the_bearing_and_analyze_refuses_it() {
    let dir = tempfile::tempdir().unwrap();
    let csv = record(dir.path(), "inner_race");
    let out = dir.path().join("force-diagnosis");
    let o = motordyn(&[
        "diagnose",
        csv.to_str().unwrap(),
        "--column",
        "fby_n",
        "--speed-rpm",
        "1196",
        "--set",
        "rotor.unbalance_eccentricity_um=10",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(json["signal"], "force");
    assert_eq!(json["verdicts"][0]["kind"], "inner_race", "{json}");
    // Every line of the evidence is in N², none in µm².
    for lines in [
        &json["evidence"][0]["lines"],
        &json["envelope"]["faults"][1]["sidebands"],
    ] {
        let first = &lines[0];
        assert!(first["amplitude_n2"].as_f64().is_some(), "{first}");
        assert!(first.get("amplitude_um2").is_none(), "{first}");
    }
    let spectrum = std::fs::read_to_string(out.join("envelope_spectrum.csv")).unwrap();
    assert!(spectrum.starts_with("f_hz,envelope_n2\n"), "{spectrum:.40}");
    assert_fails_with(
        2,
        &[
            "analyze",
            csv.to_str().unwrap(),
            "--column",
            "fby_n",
            "--speed-rpm",
            "1196",
        ],
        &["`fby_n`", "force", "diagnose"],
    );
}
