//! The sweep engine: points equal `motordyn run` at the same point bit for bit, do not depend on
//! the thread count, survive a kill and resume, keep failing points, and shard and merge.

mod common;
use common::motordyn;
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn rows(dir: &Path) -> Vec<serde_json::Map<String, Value>> {
    let text = std::fs::read_to_string(dir.join("sweep.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Rows without the wall time, which is the one column that differs from run to run.
fn numbers(dir: &Path) -> Vec<serde_json::Map<String, Value>> {
    rows(dir)
        .into_iter()
        .map(|mut r| {
            r.remove("wall_s");
            r
        })
        .collect()
}

/// Assert two tables equal, naming the first differing cell.
fn assert_same(
    a: &[serde_json::Map<String, Value>],
    b: &[serde_json::Map<String, Value>],
    what: &str,
) {
    assert_eq!(a.len(), b.len(), "{what}: row counts differ");
    for (i, (ra, rb)) in a.iter().zip(b).enumerate() {
        for (k, va) in ra {
            assert_eq!(Some(va), rb.get(k), "{what}: row {i}, column {k}");
        }
        assert_eq!(ra.len(), rb.len(), "{what}: row {i} has other columns");
    }
}

const SHORT: [&str; 2] = ["--set", "solver.samples=2049"];

/// `motordyn sweep merge INPUTS… --out OUT`.
fn merge(inputs: &[&Path], out: &Path) -> std::process::Output {
    let mut args = vec!["sweep", "merge"];
    args.extend(inputs.iter().map(|p| p.to_str().unwrap()));
    args.extend(["--out", out.to_str().unwrap()]);
    motordyn(&args)
}

#[test]
fn a_point_equals_motordyn_run_and_threads_do_not_matter() {
    let dir = tempfile::tempdir().unwrap();
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    let mut args = vec![
        "sweep",
        "speed",
        "--speeds-rpm",
        "1196,2695",
        "--cases",
        "coupled,nbb-only",
    ];
    args.extend(SHORT);
    let run = |out: &Path, threads: &str| {
        let mut a = args.clone();
        a.extend(["--threads", threads, "--out", out.to_str().unwrap()]);
        let o = motordyn(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run(&one, "1");
    run(&two, "2");
    assert_same(&numbers(&one), &numbers(&two), "1 and 2 threads");
    assert_eq!(rows(&one).len(), 4);
    // The 2695 rpm coupled point against `motordyn run` with the same flags.
    let o = motordyn(&[
        "run",
        "--speed-rpm",
        "2695",
        "--supply-hz",
        "45",
        "--case",
        "coupled",
        "--json",
        SHORT[0],
        SHORT[1],
    ]);
    assert!(o.status.success());
    let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
    let row = rows(&one)
        .into_iter()
        .find(|r| r["case"] == "coupled" && r["speed_rpm"] == 2695.0)
        .unwrap();
    for (column, value) in [
        ("fr_y_um", &summary["components"]["fr"]["y_um"]),
        ("fvc_x_um", &summary["components"]["fvc"]["x_um"]),
        ("y_max_abs_um", &summary["response"]["y_max_abs_um"]),
        ("bearing_y_max_n", &summary["forces"]["bearing_y_max_n"]),
        ("static_x_um", &summary["static"]["x_um"]),
        ("steps", &summary["solver"]["steps"]),
        ("supply_hz", &summary["operating_point"]["supply_hz"]),
    ] {
        assert_eq!(&row[column], value, "{column}");
    }
}

#[test]
fn a_killed_sweep_resumes_to_the_same_files() {
    let dir = tempfile::tempdir().unwrap();
    let (killed, whole) = (dir.path().join("killed"), dir.path().join("whole"));
    let base = [
        "sweep",
        "speed",
        "--cases",
        "ump-only,nbb-only,coupled",
        "--set",
        "solver.samples=16384",
        // Newmark's fixed 200 substeps make each point slow enough (0.1-0.4 s) for the kills
        // to land while points remain; DOP853 finishes a short ump-only point in milliseconds.
        "--set",
        "solver.method=\"newmark\"",
    ];
    let with_out = |out: &Path, extra: &[&str]| {
        let mut a: Vec<String> = base.iter().map(|s| s.to_string()).collect();
        a.extend(extra.iter().map(|s| s.to_string()));
        a.extend(["--out".to_string(), out.to_str().unwrap().to_string()]);
        a
    };
    let finished = |out: &Path| {
        std::fs::read_dir(out.join("points")).map_or(0, |d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "json"))
            })
            .count()
        })
    };
    // Kill twice: SIGTERM (what a scheduler sends), then SIGKILL, each after at least two more
    // points are on disk. Not SIGINT: a test run started in the background inherits SIGINT
    // ignored, and the sweep would then finish.
    for signal in ["-TERM", "-KILL"] {
        let before = finished(&killed);
        let resume: &[&str] = if before > 0 {
            &["--threads", "1", "--resume"]
        } else {
            &["--threads", "1"]
        };
        let mut child = Command::new(env!("CARGO_BIN_EXE_motordyn"))
            .args(with_out(&killed, resume))
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let started = Instant::now();
        while finished(&killed) < before + 2 {
            assert!(started.elapsed() < Duration::from_secs(60), "no progress");
            std::thread::sleep(Duration::from_millis(5));
        }
        Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        let status = child.wait().unwrap();
        assert!(!status.success(), "the sweep finished before it was killed");
    }
    let partial = finished(&killed);
    assert!(
        (4..24).contains(&partial),
        "{partial} points before the final resume"
    );
    let o = Command::new(env!("CARGO_BIN_EXE_motordyn"))
        .args(with_out(&killed, &["--resume"]))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains(&format!("({} resumed)", partial)),
        "finished points were run again: {err}"
    );
    let o = Command::new(env!("CARGO_BIN_EXE_motordyn"))
        .args(with_out(&whole, &[]))
        .output()
        .unwrap();
    assert!(o.status.success());
    assert_same(
        &numbers(&killed),
        &numbers(&whole),
        "killed and resumed against whole",
    );
    let strip = |p: &Path| {
        let text = std::fs::read_to_string(p.join("sweep.csv")).unwrap();
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let wall = header.iter().position(|c| *c == "wall_s").unwrap();
        text.lines()
            .map(|l| {
                l.split(',')
                    .enumerate()
                    .filter(|(i, _)| *i != wall)
                    .map(|(_, v)| v)
                    .collect::<Vec<_>>()
                    .join(",")
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&killed), strip(&whole), "sweep.csv differs");
    let leftovers = std::fs::read_dir(killed.join("points")).unwrap().count();
    assert_eq!(
        leftovers, 24,
        "temporary files of the killed runs are left in points/"
    );
}

#[test]
fn failing_points_are_kept_and_the_status_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    // At 2695 rpm a tight rub limit stops the coupled point; 597 rpm stays inside it.
    let o = motordyn(&[
        "sweep",
        "speed",
        "--speeds-rpm",
        "597,2695",
        "--cases",
        "coupled",
        "--set",
        "motor.max_eccentricity_ratio=0.0235",
        SHORT[0],
        SHORT[1],
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let r = rows(&out);
    assert_eq!(r.len(), 2);
    assert_eq!(r[0]["error"], "");
    assert!(
        r[1]["error"].as_str().unwrap().contains("rub"),
        "{:?}",
        r[1]["error"]
    );
}

#[test]
fn shards_merge_into_the_whole_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    let common = [
        "sweep",
        "temperature",
        "--from-c",
        "30",
        "--to-c",
        "40",
        "--step-c",
        "5",
        "--cases",
        "coupled,ump-only",
        SHORT[0],
        SHORT[1],
    ];
    for (shard, out) in [("0/2", "a"), ("1/2", "b")] {
        let mut a = common.to_vec();
        let o_path = d(out);
        a.extend(["--shard", shard, "--out", o_path.to_str().unwrap()]);
        let o = motordyn(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(rows(&o_path).len(), 3);
    }
    // One shard alone is incomplete: a read-side error (exit 1) that writes nothing, and says
    // which shard's points are missing.
    let o = merge(&[&d("a")], &d("half"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("3 of 6 points are in none of the folders")
            && err.contains("3 points of shard 1/2, whose folder was not given (1, 3, 5)"),
        "{err}"
    );
    // A point file lost from shard b: named with its folder and shard.
    let lost = d("b").join("points").join("00003.json");
    let kept = std::fs::read(&lost).unwrap();
    std::fs::remove_file(&lost).unwrap();
    let o = merge(&[&d("a"), &d("b")], &d("half"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("(shard 1/2): 1 of 3 points missing (3); rerun its sweep with resume")
            && err.contains("hint: on the command line, resume is --resume"),
        "{err}"
    );
    std::fs::write(&lost, kept).unwrap();
    // A log file caught by the folders' glob is refused by name.
    let log = d("part-9.out");
    std::fs::write(&log, "slurm log").unwrap();
    let o = merge(&[&d("a"), &log], &d("half"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("part-9.out: not a sweep folder"), "{err}");
    assert!(
        !d("half").exists(),
        "a failed merge wrote {}",
        d("half").display()
    );
    let o = motordyn(&[
        "sweep",
        "merge",
        "/nonexistent",
        "--out",
        d("x").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot read /nonexistent: no such folder"),
        "{err}"
    );
    let o = merge(&[&d("a"), &d("b")], &d("m"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // A point file copied over another is caught, naming both points.
    let swapped = d("b").join("points").join("00003.json");
    let kept = std::fs::read(&swapped).unwrap();
    std::fs::copy(d("b").join("points").join("00001.json"), &swapped).unwrap();
    let o = merge(&[&d("a"), &d("b")], &d("m2"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("holds point 1") && err.contains("not point 3"),
        "{err}"
    );
    std::fs::write(&swapped, kept).unwrap();
    // A point file of the same point from a sweep of another configuration is caught too.
    let mut other = common.to_vec();
    let c = d("c");
    other.extend([
        "--set",
        "bearing.radial_clearance_um=20",
        "--shard",
        "1/2",
        "--out",
        c.to_str().unwrap(),
    ]);
    assert!(motordyn(&other).status.success());
    let kept = std::fs::read(&swapped).unwrap();
    std::fs::copy(c.join("points").join("00003.json"), &swapped).unwrap();
    let o = merge(&[&d("a"), &d("b")], &d("m2"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("was run with another configuration"), "{err}");
    std::fs::write(&swapped, kept).unwrap();
    // Neither a folder of other files nor one of the inputs is merged into.
    let foreign = d("mine");
    std::fs::create_dir_all(foreign.join("points")).unwrap();
    std::fs::write(foreign.join("points").join("data.txt"), "precious").unwrap();
    for (out, says) in [
        (foreign.clone(), "holds files but no sweep"),
        (d("a"), "is also an input"),
    ] {
        let o = merge(&[&d("a"), &d("b")], &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(says), "{err}");
    }
    assert_eq!(
        std::fs::read_to_string(foreign.join("points").join("data.txt")).unwrap(),
        "precious"
    );
    // Merging again over a finished merge replaces it.
    let o = merge(&[&d("a"), &d("b")], &d("m"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // A rerun of one array task with the wrong N is told the folder's shard.
    let mut a = common.to_vec();
    let b = d("b");
    a.extend(["--shard", "1/4", "--resume", "--out", b.to_str().unwrap()]);
    let o = motordyn(&a);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("this folder was started as shard 1/2; resume it as shard 1/2")
            && err.contains("shard is --shard I/N")
            && err.contains("MOTORDYN_SHARDS=2"),
        "{err}"
    );
    let mut a = common.to_vec();
    let whole = d("w");
    a.extend(["--out", whole.to_str().unwrap()]);
    assert!(motordyn(&a).status.success());
    assert_same(
        &numbers(&d("m")),
        &numbers(&whole),
        "merged shards against whole",
    );
    let t: Vec<f64> = rows(&whole)
        .iter()
        .map(|r| r["core_temperature_c"].as_f64().unwrap())
        .collect();
    assert_eq!(t, [30.0, 35.0, 40.0, 30.0, 35.0, 40.0]);
}

/// Run the study on 2 threads with one `--set` into a temporary folder.
fn study_with(set: &str) -> (tempfile::TempDir, motordyn::study::StudyOutcome) {
    let dir = tempfile::tempdir().unwrap();
    let base = motordyn::ConfigBuilder::new().with_set(set).unwrap();
    let options = motordyn::sweep::SweepOptions {
        threads: 2,
        ..motordyn::sweep::SweepOptions::default()
    };
    let outcome = motordyn::study::run_study(&base, dir.path(), &options).unwrap();
    (dir, outcome)
}

#[test]
fn the_study_writes_every_figure_table_and_finding() {
    let (dir, outcome) = study_with("solver.samples=2049");
    // 8 speeds × 4 cases, 3 speeds × 11 temperatures × 4 cases, the core and the bearing heated
    // alone (11 each, coupled), and 8 computed-thermal speeds.
    assert_eq!((outcome.points, outcome.failed), (32 + 132 + 22 + 8, 0));
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    let figures: Vec<String> = std::fs::read_dir(dir.path().join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let svgs = figures.iter().filter(|f| f.ends_with(".svg")).count();
    // Figure 1 per speed, figures 2-5, two waterfalls per case, 7, 8a, 8b, 9, 10 and 11, and
    // the run-up's Bode, polar, orders and spectrogram and the warm-up's course.
    assert_eq!(svgs, 8 + 4 + 6 + 3 + 3 + 5, "{figures:?}");
    for f in figures.iter().filter(|f| f.ends_with(".svg")) {
        let png = dir.path().join("figures").join(f.replace(".svg", ".png"));
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{f} has a PNG beside it");
    }
    assert_eq!(html.matches("<figure").count(), svgs);
    assert_eq!(
        html.matches("<svg").count(),
        svgs,
        "every figure is inlined"
    );
    assert!(
        !html.contains("src=\"http") && !html.contains("<script"),
        "the page is self-contained"
    );
    for t in [
        "lines_vs_speed",
        "lines_vs_temperature",
        "line_frequencies",
        "ymax_vs_temperature",
        "interaction",
        "source_comparison",
        "heating_mechanism",
        "orbit_shapes",
        "solver",
    ] {
        let csv =
            std::fs::read_to_string(dir.path().join("tables").join(format!("{t}.csv"))).unwrap();
        assert!(csv.lines().count() > 8, "{t}");
        assert!(!csv.contains('—'), "{t} has missing cells");
    }
    let thermal =
        std::fs::read_to_string(dir.path().join("tables/computed_thermal_vs_speed.csv")).unwrap();
    assert_eq!(thermal.lines().count(), 9);
    assert!(!thermal.contains('—'), "{thermal}");
    // The B column is 2fr and 2fs in quadrature, row by row (this record of 1 s cannot tell 2fs
    // from 2fr below 1795 rpm, where 2fs is merged into 2fr and B is 2fr).
    let lines = std::fs::read_to_string(dir.path().join("tables/lines_vs_speed.csv")).unwrap();
    let mut rows = lines.lines().map(|l| l.split(',').collect::<Vec<_>>());
    let header = rows.next().unwrap();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (a, b, band) = (col("2fr_y_um"), col("2fs_y_um"), col("B_y_um"));
    for r in rows {
        let v = |i: usize| r[i].parse::<f64>().unwrap();
        // A merged 2fs has no cell of its own.
        let expected = if r[b].is_empty() {
            v(a)
        } else {
            v(a).hypot(v(b))
        };
        assert!((expected - v(band)).abs() <= 1e-4 * v(band) + 1e-5, "{r:?}");
    }
    // Every statement has a verdict; those the model can check have their numbers.
    let findings: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("findings.json")).unwrap())
            .unwrap();
    let findings = findings.as_array().unwrap();
    assert_eq!(findings.len(), 21);
    for (i, f) in findings.iter().enumerate() {
        assert_eq!(f["number"], i + 1);
        let verdict = f["verdict"].as_str().unwrap();
        let checks = f["checks"].as_array().unwrap();
        if i == 20 {
            assert_eq!(verdict, "cannot_be_checked");
            continue;
        }
        assert!(!checks.is_empty(), "statement {}", i + 1);
        // The documented rule: every check everywhere → holds; every check at less than half
        // its points → does not hold; partly otherwise; amplitudes below the noise floor → not
        // checked.
        let score = |c: &serde_json::Value| c["score"].as_f64().unwrap();
        for c in checks {
            assert!((0.0..=1.0).contains(&score(c)));
            assert_eq!(c["passed"] == true, score(c) == 1.0);
        }
        let expected = if checks.iter().any(|c| c["below_noise"] == true) {
            "cannot_be_checked"
        } else if checks.iter().all(|c| c["passed"] == true) {
            "holds"
        } else if checks.iter().all(|c| score(c) < 0.5) {
            "does_not_hold"
        } else {
            "partly"
        };
        assert_eq!(verdict, expected, "statement {}", i + 1);
        assert!(checks.iter().all(|c| c["numbers"]
            .as_str()
            .unwrap()
            .chars()
            .any(|c| c.is_ascii_digit())));
        for fig in f["figures"].as_array().unwrap() {
            let name = format!("{}.svg", fig.as_str().unwrap());
            assert!(figures.contains(&name), "statement {} names {name}", i + 1);
        }
    }
    let md = std::fs::read_to_string(dir.path().join("findings.md")).unwrap();
    assert_eq!(md.matches("\n## ").count(), 21);
    // Each case appears in every per-case figure's legend, and points have hover readouts.
    let fig2 = std::fs::read_to_string(dir.path().join("figures/fig2_lines_vs_speed.svg")).unwrap();
    for case in ["linear", "ump-only", "nbb-only", "coupled"] {
        assert!(fig2.contains(case), "{case} is not in figure 2");
    }
    assert!(fig2.contains("<title>coupled: speed (rpm) = 1196"));
    for f in [
        "fig1_time_spectrum_1196rpm",
        "fig3_orbits_vs_speed",
        "fig6a_waterfall_coupled",
        "fig6b_campbell_coupled",
        "fig9_interaction",
    ] {
        let svg = std::fs::read_to_string(dir.path().join(format!("figures/{f}.svg"))).unwrap();
        assert!(
            svg.matches("<title>").count() > 20,
            "{f} has hover readouts"
        );
    }
}

fn speed_sweep(out: &Path, extra: &[&str]) -> std::process::Output {
    speed_sweep_at("597,1196", out, extra)
}

/// A short ump-only speed sweep at `speeds` (rpm, comma-separated) into `out`.
fn speed_sweep_at(speeds: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut a = vec![
        "sweep",
        "speed",
        "--speeds-rpm",
        speeds,
        "--cases",
        "ump-only",
        SHORT[0],
        SHORT[1],
        "--out",
        out.to_str().unwrap(),
    ];
    a.extend(extra);
    motordyn(&a)
}

#[test]
fn a_second_sweep_into_a_busy_folder_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    std::fs::create_dir_all(&out).unwrap();
    // Another sweep holds the folder's lock (here: this test).
    let lock = std::fs::File::create(out.join(".motordyn-sweep.lock")).unwrap();
    lock.try_lock().unwrap();
    let o = speed_sweep(&out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("another sweep or merge is writing into this folder"),
        "{err}"
    );
    assert!(!out.join("sweep-manifest.json").exists());
    drop(lock);
    assert!(speed_sweep(&out, &[]).status.success());
}

#[test]
fn a_sweep_with_a_nan_speed_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let run = |extra: &[&str]| speed_sweep_at("1196,nan", &out, extra);
    // The NaN point fails (exit 3, its error in the table); the resume continues the same sweep.
    assert_eq!(run(&[]).status.code(), Some(3));
    let o = run(&["--resume"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("2 points (1 resumed)"), "{err}");
    assert!(
        rows(&out)[1]["error"]
            .as_str()
            .unwrap()
            .contains("`operating.speed_rpm` = NaN"),
        "{:?}",
        rows(&out)[1]
    );
    // And it merges: the same sweep, its failed point kept.
    let merged = dir.path().join("m");
    let o = merge(&[&out], &merged);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert_eq!(rows(&merged).len(), 2);
}

#[test]
fn resume_takes_only_points_of_the_same_configuration() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let other = ["--set", "bearing.radial_clearance_um=20"];
    assert!(speed_sweep(&a, &[]).status.success());
    assert!(speed_sweep(&b, &other).status.success());
    // What a race between two sweeps left before the lock: b's manifest over a's points.
    std::fs::copy(b.join("sweep-manifest.json"), a.join("sweep-manifest.json")).unwrap();
    let mut args = other.to_vec();
    args.push("--resume");
    let o = speed_sweep(&a, &args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("2 points in"),
        "a's points were taken for b's: {err}"
    );
    assert_same(&numbers(&a), &numbers(&b), "resumed over another config");
    // And the same configuration resumes all of them.
    let o = speed_sweep(&a, &args);
    assert!(String::from_utf8_lossy(&o.stderr).contains("(2 resumed)"));
}

#[test]
fn an_io_failure_stops_the_sweep_and_is_not_stored_as_the_point_result() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    assert!(speed_sweep(&out, &[]).status.success());
    // A folder where point 0's record file must go: its write fails (even for root).
    std::fs::create_dir_all(out.join("records").join("00000-ump-only.csv")).unwrap();
    let o = speed_sweep(&out, &["--keep-records", "--threads", "1"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("00000-ump-only.csv"), "{err}");
    assert!(!out.join("points").join("00000.json").exists());
    // Once the obstacle is gone, --resume runs the point instead of keeping a stored failure.
    std::fs::remove_dir_all(out.join("records").join("00000-ump-only.csv")).unwrap();
    let o = speed_sweep(&out, &["--keep-records", "--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(rows(&out).iter().all(|r| r["error"] == ""));
}

#[test]
fn a_study_whose_points_fail_checks_nothing_and_names_no_missing_figure() {
    // Every point stops at its first step.
    let (dir, outcome) = study_with("solver.max_steps=1");
    assert_eq!(outcome.failed, outcome.points);
    let findings: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("findings.json")).unwrap())
            .unwrap();
    for f in findings.as_array().unwrap() {
        assert_eq!(f["verdict"], "cannot_be_checked", "{f}");
        for fig in f["figures"].as_array().unwrap() {
            let path = dir
                .path()
                .join(format!("figures/{}.svg", fig.as_str().unwrap()));
            assert!(path.is_file(), "{path:?}");
        }
    }
}

/// Two short ump-only points, for the library's sweep.
fn two_points() -> (motordyn::ConfigBuilder, Vec<motordyn::sweep::SweepPoint>) {
    use motordyn::sweep::{speed_points, SpeedList};
    let base = motordyn::ConfigBuilder::new()
        .with_set("solver.samples=2049")
        .unwrap();
    let points = speed_points(
        &SpeedList::from_rpm(&[597.0, 1196.0]),
        &[motordyn::Case::UmpOnly],
    );
    (base, points)
}

#[test]
fn a_shard_that_is_none_is_refused_before_a_folder_is_made() {
    use motordyn::error::{ErrorKind, Setting};
    use motordyn::sweep::{run_sweep, SweepOptions};
    let dir = tempfile::tempdir().unwrap();
    let (base, points) = two_points();
    for (i, n) in [(0, 0), (5, 2), (2, 2), (3, 0)] {
        let out = dir.path().join(format!("s-{i}-{n}"));
        let options = SweepOptions {
            shard: Some((i, n)),
            ..SweepOptions::default()
        };
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_sweep(&base, &points, &out, &options)
        }));
        let err = outcome
            .unwrap_or_else(|_| panic!("shard {i}/{n} panicked"))
            .expect_err("an invalid shard is refused");
        assert!(
            matches!(err, motordyn::Error::Shard { index, count } if (index, count) == (i, n)),
            "{err}"
        );
        assert!(
            err.to_string().contains(&format!("shard = {i}/{n}")),
            "{err}"
        );
        assert_eq!(err.kind(), ErrorKind::BadInput);
        assert_eq!(err.settings(), [Setting::Shard]);
        assert!(!out.exists(), "shard {i}/{n} made {out:?}");
    }
}

#[test]
fn more_threads_than_a_sweep_takes_are_refused_before_a_folder_is_made() {
    use motordyn::error::ErrorKind;
    use motordyn::sweep::{run_sweep, SweepOptions, MAX_THREADS};
    let dir = tempfile::tempdir().unwrap();
    let (base, points) = two_points();
    let out = dir.path().join("s");
    for threads in [MAX_THREADS + 1, 1_000_000] {
        let options = SweepOptions {
            threads,
            ..SweepOptions::default()
        };
        let err = run_sweep(&base, &points, &out, &options).expect_err("refused");
        assert!(
            matches!(err, motordyn::Error::TooManyThreads { threads: t, max: 1024 } if t == threads),
            "{err}"
        );
        assert!(err.to_string().contains(&threads.to_string()), "{err}");
        assert_eq!(err.kind(), ErrorKind::BadInput);
        assert!(!out.exists());
    }
    // The cap itself is taken.
    let capped = SweepOptions {
        threads: MAX_THREADS,
        ..SweepOptions::default()
    };
    assert!(capped.check().is_ok());
}

#[test]
fn a_merge_of_a_manifest_naming_no_shard_is_refused_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let part = dir.path().join("part");
    let o = speed_sweep(&part, &["--shard", "0/2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let manifest = part.join("sweep-manifest.json");
    let mut m: Value = serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap()).unwrap();
    m["shard"] = serde_json::json!([0, 0]);
    std::fs::write(&manifest, m.to_string()).unwrap();
    let o = merge(&[&part], &dir.path().join("m"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("sweep-manifest.json") && err.contains("shard 0/0"),
        "{err}"
    );
}

#[test]
fn a_new_sweep_in_a_sweep_folder_leaves_nothing_of_the_earlier_one() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let o = speed_sweep(&out, &["--keep-records"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("records").join("00001-ump-only.csv").is_file());
    // What a study there wrote, and files of the user's.
    let write = |name: &str| {
        let path = out.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, name).unwrap();
    };
    let earlier = [
        "index.html",
        "findings.json",
        "findings.md",
        "figures/lines_vs_speed.svg",
        "figures/lines_vs_speed.png",
        "figures/.tmpAbC123",
        "tables/lines.csv",
    ];
    let users = ["notes.txt", "records/notes.txt", "figures/notes.txt"];
    for name in earlier.iter().chain(&users) {
        write(name);
    }
    // The new sweep (one point) stops at its first point: a folder where its record must go.
    let obstacle = out.join("records").join("00000-ump-only.csv");
    std::fs::remove_file(&obstacle).unwrap();
    std::fs::create_dir(&obstacle).unwrap();
    let o = speed_sweep_at("1196", &out, &["--keep-records", "--threads", "1"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    for gone in earlier.iter().chain(&[
        "sweep.csv",
        "sweep.json",
        "tables",
        "points/00001.json",
        "records/00001-ump-only.csv",
    ]) {
        assert!(
            !out.join(gone).exists(),
            "{gone} of the earlier sweep is left"
        );
    }
    for kept in users {
        assert_eq!(std::fs::read_to_string(out.join(kept)).unwrap(), kept);
    }
    assert!(obstacle.is_dir(), "a folder the sweep did not make is kept");
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep-manifest.json")).unwrap())
            .unwrap();
    assert_eq!(manifest["points"].as_array().unwrap().len(), 1);
    // A merge into the folder replaces its sweep too: no record or report of the earlier one.
    std::fs::remove_dir(&obstacle).unwrap();
    write("records/00001-ump-only.csv");
    write("index.html");
    let whole = dir.path().join("w");
    assert!(speed_sweep(&whole, &[]).status.success());
    let o = merge(&[&whole], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!out.join("records").join("00001-ump-only.csv").exists());
    assert!(!out.join("index.html").exists());
    assert_eq!(rows(&out).len(), 2);
    for kept in users {
        assert_eq!(std::fs::read_to_string(out.join(kept)).unwrap(), kept);
    }
}

#[test]
fn a_resume_of_another_shard_or_sweep_is_a_typed_error_without_script_hints() {
    use motordyn::sweep::{run_sweep, SweepOptions};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("part");
    let (base, points) = two_points();
    let shard = |shard| SweepOptions {
        shard,
        resume: true,
        ..SweepOptions::default()
    };
    run_sweep(&base, &points, &out, &shard(Some((1, 2)))).unwrap();
    let script_words = ["slurm", "MOTORDYN_", "scripts/", "--"];
    for (asked, says) in [
        (Some((1, 4)), "resume it as shard 1/2, not as shard 1/4"),
        (None, "resume it as shard 1/2, not as the whole sweep"),
    ] {
        let err = run_sweep(&base, &points, &out, &shard(asked)).unwrap_err();
        assert!(
            matches!(
                &err,
                motordyn::Error::ShardMismatch { started: (1, 2), asked: a, .. } if *a == asked
            ),
            "{err}"
        );
        let text = err.to_string();
        assert!(text.contains(says) && text.contains("N = 2"), "{text}");
        for word in script_words {
            assert!(!text.contains(word), "{text}");
        }
    }
    let err = run_sweep(&base, &points[..1], &out, &shard(Some((1, 2)))).unwrap_err();
    assert!(matches!(err, motordyn::Error::OtherSweep { .. }), "{err}");
    let text = err.to_string();
    assert!(text.contains("holds a different sweep"), "{text}");
    for word in script_words {
        assert!(!text.contains(word), "{text}");
    }
}

#[test]
fn a_case_that_cannot_hold_the_defect_is_refused_before_the_sweep_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let args = |cases: &'static str| {
        vec![
            "sweep".to_string(),
            "speed".into(),
            "--speeds-rpm".into(),
            "597,1196".into(),
            "--cases".into(),
            cases.into(),
            "--set".into(),
            "fault.kind=\"ball\"".into(),
            "--set".into(),
            "solver.samples=1024".into(),
            "--out".into(),
            out.to_str().unwrap().into(),
        ]
    };
    // The ump-only case has linear springs for balls: every one of its points is refused.
    let refused = args("ump-only,coupled");
    let refused: Vec<&str> = refused.iter().map(String::as_str).collect();
    common::assert_fails_with(2, &refused, &["fault.kind", "operating.case", "ump-only"]);
    assert!(!out.exists(), "a refused sweep makes no folder");
    let ran = args("nbb-only,coupled");
    let ran: Vec<&str> = ran.iter().map(String::as_str).collect();
    let o = motordyn(&ran);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
