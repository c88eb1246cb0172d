//! `motordyn diagnose` on records the model writes, and its refusals.

mod common;
use common::{assert_fails_with, motordyn};

fn record(dir: &std::path::Path, kind: &str) -> std::path::PathBuf {
    let out = dir.join(kind);
    let mut args = vec![
        "run",
        "--speed-rpm",
        "1196",
        "--set",
        "rotor.unbalance_eccentricity_um=10",
        "--set",
        "solver.samples=16384",
        "--set",
        "fault.width_mm=0.356",
        "--out",
        out.to_str().unwrap(),
    ];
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
