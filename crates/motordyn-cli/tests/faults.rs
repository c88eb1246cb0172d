//! `motordyn sweep faults`: the dataset holds the grid's records with their labels, read back
//! by a .npy reader of its own; it is the same whatever the threads, the shards and a resume;
//! its noise is the seed's, of the asked deviation, and nothing without it; bad input names
//! its flag.

mod common;
use common::{assert_clean_error, assert_fails_with, motordyn};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

/// Four short records, one of each kind: 1196 rpm, slip 0.02, 0.178 mm.
const TINY: [&str; 8] = [
    "--speeds-rpm",
    "1196",
    "--slips",
    "0.02",
    "--widths-mm",
    "0.178",
    "--samples",
    "4096",
];

/// `motordyn sweep faults ARGS… --out OUT`, which must succeed; its stderr.
fn faults(args: &[&str], out: &Path) -> String {
    let mut a = vec!["sweep", "faults"];
    a.extend(args);
    a.extend(["--out", out.to_str().unwrap()]);
    let o = motordyn(&a);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{a:?}: {err}");
    err
}

/// An array of dataset.npz.
#[derive(Debug, Clone, PartialEq)]
enum Array {
    F32(Vec<f32>),
    F64(Vec<f64>),
    I8(Vec<i8>),
    I64(Vec<i64>),
    U64(Vec<u64>),
    Text(Vec<String>),
}

/// dataset.npz: every array by name, with its shape.
struct Dataset(BTreeMap<String, (Vec<u64>, Array)>);

impl Dataset {
    fn load(dir: &Path) -> Self {
        let file = std::fs::File::open(dir.join("dataset.npz")).unwrap();
        let mut zip = zip::ZipArchive::new(file).unwrap();
        let mut arrays = BTreeMap::new();
        for i in 0..zip.len() {
            let mut entry = zip.by_index(i).unwrap();
            // Stored, so that np.load reads it at disk speed.
            assert_eq!(entry.compression(), zip::CompressionMethod::Stored);
            let name = entry
                .name()
                .unwrap()
                .strip_suffix(".npy")
                .unwrap()
                .to_string();
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
            let shape = npy.shape().to_vec();
            let npyz::DType::Plain(t) = npy.dtype() else {
                panic!("{name}: not a plain dtype")
            };
            let array = match t.to_string().as_str() {
                "<f4" => Array::F32(npy.into_vec().unwrap()),
                "<f8" => Array::F64(npy.into_vec().unwrap()),
                "|i1" => Array::I8(npy.into_vec().unwrap()),
                "<i8" => Array::I64(npy.into_vec().unwrap()),
                "<u8" => Array::U64(npy.into_vec().unwrap()),
                "<U10" => Array::Text(npy.into_vec().unwrap()),
                other => panic!("{name}: dtype {other}"),
            };
            arrays.insert(name, (shape, array));
        }
        Dataset(arrays)
    }

    fn get(&self, name: &str) -> &(Vec<u64>, Array) {
        self.0
            .get(name)
            .unwrap_or_else(|| panic!("no array {name}"))
    }

    fn f64s(&self, name: &str) -> &[f64] {
        match &self.get(name).1 {
            Array::F64(v) => v,
            other => panic!("{name}: {other:?}"),
        }
    }

    fn i64s(&self, name: &str) -> &[i64] {
        match &self.get(name).1 {
            Array::I64(v) => v,
            other => panic!("{name}: {other:?}"),
        }
    }

    fn texts(&self, name: &str) -> &[String] {
        match &self.get(name).1 {
            Array::Text(v) => v,
            other => panic!("{name}: {other:?}"),
        }
    }

    /// The float32 array `name` (`signals_um`, `forces_n`) and its shape [records, 2, samples].
    fn channels(&self, name: &str) -> (&[u64], &[f32]) {
        let (shape, array) = self.get(name);
        match array {
            Array::F32(v) => (shape, v),
            other => panic!("{name}: {other:?}"),
        }
    }

    /// `signals_um` and its shape [records, 2, samples].
    fn signals(&self) -> (&[u64], &[f32]) {
        self.channels("signals_um")
    }

    /// Axis `axis` (0 x, 1 y) of record `r` in the array `name`.
    fn channel(&self, name: &str, r: usize, axis: usize) -> &[f32] {
        let (shape, v) = self.channels(name);
        let n = shape[2] as usize;
        &v[(2 * r + axis) * n..(2 * r + axis + 1) * n]
    }

    /// Axis `axis` (0 x, 1 y) of record `r`'s displacement.
    fn signal(&self, r: usize, axis: usize) -> &[f32] {
        self.channel("signals_um", r, axis)
    }
}

/// labels.csv: its header and rows.
fn labels(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(dir.join("labels.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn a_small_grid_gives_its_records_and_their_labels() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let err = faults(
        &[
            "--kinds",
            "none,outer_race,ball",
            "--widths-mm",
            "0.178,0.356",
            "--speeds-rpm",
            "1196,2394",
            "--slips",
            "0.0033",
            "--healthy-repeats",
            "2",
            "--samples",
            "4096",
        ],
        &out,
    );
    // Healthy: 2 speeds × 2 repeats; outer race and ball: 2 widths × 2 speeds each.
    assert!(err.contains("12 records of 4096 samples"), "{err}");
    let d = Dataset::load(&out);
    let (shape, values) = d.signals();
    assert_eq!(shape, [12, 2, 4096]);
    assert!(values.iter().all(|v| v.is_finite()));
    assert_eq!(
        d.texts("kind_names"),
        ["none", "outer_race", "inner_race", "ball"]
    );
    let kinds = d.texts("kind");
    let codes = match &d.get("kind_code").1 {
        Array::I8(c) => c.clone(),
        other => panic!("{other:?}"),
    };
    for (k, c) in kinds.iter().zip(&codes) {
        assert_eq!(&d.texts("kind_names")[*c as usize], k);
    }
    let expected_kinds: Vec<&str> = [["none"; 4], ["outer_race"; 4], ["ball"; 4]].concat();
    assert_eq!(kinds, expected_kinds);
    assert_eq!(d.i64s("record_index"), (0..12).collect::<Vec<i64>>());
    assert_eq!(d.i64s("repeat")[..4], [0, 1, 0, 1]);
    assert_eq!(
        d.f64s("width_mm"),
        [0.0, 0.0, 0.0, 0.0, 0.178, 0.178, 0.356, 0.356, 0.178, 0.178, 0.356, 0.356]
    );
    assert_eq!(d.f64s("speed_rpm")[..4], [1196.0, 1196.0, 2394.0, 2394.0]);
    assert_eq!(d.f64s("speed_rpm")[4..6], [1196.0, 2394.0]);
    assert_eq!(d.f64s("position_deg")[4], -90.0);
    assert_eq!(d.f64s("position_deg")[8], 0.0);
    assert!(d.f64s("slip").iter().all(|&s| s == 0.0033));
    // The supply follows from speed and slip (§1, p = 1), and the fault lines from the
    // bearing calculator's ratios.
    let bearing = motordyn(&["bearing", "--json"]);
    let report: serde_json::Value = serde_json::from_slice(&bearing.stdout).unwrap();
    for i in 0..12 {
        let fr = d.f64s("speed_rpm")[i] / 60.0;
        assert!((d.f64s("rotor_hz")[i] / fr - 1.0).abs() < 1e-12);
        assert!((d.f64s("supply_hz")[i] * (1.0 - 0.0033) / fr - 1.0).abs() < 1e-12);
        for (column, ratio) in [("bpfo_hz", "bpfo"), ("bpfi_hz", "bpfi"), ("bsf_hz", "bsf")] {
            let r = report["fault_ratios"][ratio].as_f64().unwrap();
            assert!(
                (d.f64s(column)[i] / (r * fr) - 1.0).abs() < 1e-9,
                "{column} of record {i}"
            );
        }
    }
    // A defect drops the ball by its geometric limit, below the 50 µm depth: wider, deeper.
    let drop = d.f64s("drop_um");
    assert!(drop[..4].iter().all(|&v| v == 0.0));
    assert!(
        0.0 < drop[4] && drop[4] < drop[6] && drop[6] < 50.0,
        "{drop:?}"
    );
    assert_eq!(d.f64s("depth_um")[4], 50.0);
    for (name, value) in [
        ("sample_rate_hz", 2049.0),
        ("noise_um", 0.05),
        ("noise_n", 1.0),
    ] {
        assert_eq!(d.get(name), &(vec![], Array::F64(vec![value])));
    }
    assert_eq!(d.get("seed"), &(vec![], Array::U64(vec![0])));
    // labels.csv: the same columns and values, row by row.
    let (header, rows) = labels(&out);
    assert_eq!(rows.len(), 12);
    for (c, name) in header.iter().enumerate() {
        for (i, row) in rows.iter().enumerate() {
            let cell = &row[c];
            match &d.get(name).1 {
                Array::F64(v) => assert_eq!(cell.parse::<f64>().unwrap(), v[i], "{name} {i}"),
                Array::I64(v) => assert_eq!(cell.parse::<i64>().unwrap(), v[i], "{name} {i}"),
                Array::I8(v) => assert_eq!(cell.parse::<i8>().unwrap(), v[i], "{name} {i}"),
                Array::Text(v) => assert_eq!(cell, &v[i], "{name} {i}"),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
    assert!(!out.join("failed.csv").exists());
}

#[test]
fn threads_shards_and_resume_give_the_same_dataset() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    faults(&[&TINY[..], &["--threads", "1"]].concat(), &d("one"));
    faults(&[&TINY[..], &["--threads", "2"]].concat(), &d("two"));
    let bytes = |p: &Path| std::fs::read(p.join("dataset.npz")).unwrap();
    let whole = bytes(&d("one"));
    assert_eq!(Dataset::load(&d("one")).signals().0, [4, 2, 4096]);
    assert!(whole == bytes(&d("two")), "1 and 2 threads differ");
    // Two shards, merged: the same file.
    for (shard, name) in [("0/2", "a"), ("1/2", "b")] {
        faults(&[&TINY[..], &["--shard", shard]].concat(), &d(name));
        assert_eq!(Dataset::load(&d(name)).signals().0, [2, 2, 4096]);
    }
    let merge = |inputs: &[&str], out: &str| {
        let mut a = vec!["sweep".to_string(), "merge".to_string()];
        a.extend(inputs.iter().map(|n| d(n).to_str().unwrap().to_string()));
        a.extend(["--out".to_string(), d(out).to_str().unwrap().to_string()]);
        motordyn(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    // A record lost from shard b is named with its folder and shard.
    let lost = d("b").join("records").join("000003.rec");
    let kept = std::fs::read(&lost).unwrap();
    std::fs::remove_file(&lost).unwrap();
    let o = merge(&["a", "b"], "m");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("(shard 1/2): 1 of 2 records missing (3); rerun its sweep with resume"),
        "{err}"
    );
    assert!(!d("m").join("dataset.npz").exists());
    std::fs::write(&lost, kept).unwrap();
    let o = merge(&["a", "b"], "m");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(whole == bytes(&d("m")), "merged shards differ from one run");
    assert_eq!(
        std::fs::read(d("m").join("labels.csv")).unwrap(),
        std::fs::read(d("one").join("labels.csv")).unwrap()
    );
    // A speed sweep's folder is not merged with a dataset's.
    let o = motordyn(&[
        "sweep",
        "speed",
        "--speeds-rpm",
        "1196",
        "--cases",
        "coupled",
        "--set",
        "solver.samples=256",
        "--out",
        d("speed").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = merge(&["a", "speed"], "m2");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("a sweep's folder, not a fault dataset's"),
        "{err}"
    );
    // Nor is a dataset written into a sweep's folder.
    let speed = d("speed");
    let mut a = vec!["sweep", "faults"];
    a.extend(TINY);
    a.extend(["--out", speed.to_str().unwrap()]);
    assert_fails_with(1, &a, &["holds a sweep"]);

    // Resume: records deleted, one truncated, the dataset files gone.
    let records = d("one").join("records");
    std::fs::remove_file(records.join("000000.rec")).unwrap();
    std::fs::remove_file(records.join("000002.rec")).unwrap();
    let cut = records.join("000003.rec");
    let b = std::fs::read(&cut).unwrap();
    std::fs::write(&cut, &b[..b.len() / 2]).unwrap();
    std::fs::remove_file(d("one").join("dataset.npz")).unwrap();
    let err = faults(&[&TINY[..], &["--resume"]].concat(), &d("one"));
    assert!(err.contains("4 records (1 resumed)"), "{err}");
    assert!(whole == bytes(&d("one")), "the resumed dataset differs");
    // A resume with another seed is another dataset.
    let one = d("one");
    let mut a = vec!["sweep", "faults"];
    a.extend(TINY);
    a.extend(["--seed", "1", "--resume", "--out", one.to_str().unwrap()]);
    assert_fails_with(
        1,
        &a,
        &["holds another dataset", "what differs: the grid's seed)"],
    );
}

#[test]
fn the_noise_is_the_seeds_and_of_the_asked_deviation() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n);
    let grid = [
        "--kinds",
        "outer_race",
        "--widths-mm",
        "0.356",
        "--speeds-rpm",
        "1795",
        "--slips",
        "0.0033",
        "--samples",
        "4096",
    ];
    faults(
        &[&grid[..], &["--noise-um", "0", "--noise-n", "0"]].concat(),
        &d("clean"),
    );
    faults(
        &[&grid[..], &["--noise-um", "1", "--noise-n", "2"]].concat(),
        &d("noisy"),
    );
    faults(
        &[&grid[..], &["--noise-um", "1", "--seed", "1"]].concat(),
        &d("other"),
    );
    let (clean, noisy, other) = (
        Dataset::load(&d("clean")),
        Dataset::load(&d("noisy")),
        Dataset::load(&d("other")),
    );
    let noise = |d: &Dataset, axis: usize| -> Vec<f64> {
        d.signal(0, axis)
            .iter()
            .zip(clean.signal(0, axis))
            .map(|(a, b)| f64::from(*a) - f64::from(*b))
            .collect()
    };
    let (x, y) = (noise(&noisy, 0), noise(&noisy, 1));
    let both: Vec<f64> = x.iter().chain(&y).copied().collect();
    let n = both.len() as f64;
    let mean = both.iter().sum::<f64>() / n;
    let std = (both.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    // 8,192 draws: the sample deviation's relative standard error is 1/√(2n) = 0.8 %, the
    // mean's 0.011 µm.
    assert!((std - 1.0).abs() < 0.03, "noise std {std} µm, asked 1 µm");
    assert!(mean.abs() < 0.045, "noise mean {mean} µm");
    // x and y draw apart: uncorrelated within 4 standard errors (1/√4096).
    let corr = x.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>() / (x.len() as f64 * std * std);
    assert!(corr.abs() < 0.0625, "x-y noise correlation {corr}");
    // The forces' noise, of its own deviation.
    let f: Vec<f64> = (0..2)
        .flat_map(|axis| {
            noisy
                .channel("forces_n", 0, axis)
                .iter()
                .zip(clean.channel("forces_n", 0, axis))
                .map(|(a, b)| f64::from(*a) - f64::from(*b))
        })
        .collect();
    let f_std = (f.iter().map(|v| v * v).sum::<f64>() / f.len() as f64).sqrt();
    assert!(
        (f_std - 2.0).abs() < 0.06,
        "force noise std {f_std} N, asked 2 N"
    );
    // Another seed, another noise on the same record.
    let o = noise(&other, 0);
    let differ = x.iter().zip(&o).filter(|(a, b)| a != b).count();
    assert!(
        differ > 4000,
        "only {differ} of 4096 samples differ between seeds"
    );
}

#[test]
fn without_noise_a_record_is_the_simulated_one() {
    use motordyn::Config;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    faults(
        &[
            "--kinds",
            "outer_race,inner_race",
            "--widths-mm",
            "0.356",
            "--speeds-rpm",
            "2096",
            "--slips",
            "0.04",
            "--temperatures-c",
            "35",
            "--position-jitter-deg",
            "30",
            "--cage-angle-jitter-deg",
            "10",
            "--noise-um",
            "0",
            "--noise-n",
            "0",
            "--samples",
            "4096",
        ],
        &out,
    );
    let d = Dataset::load(&out);
    let positions = d.f64s("position_deg");
    let cage = d.f64s("cage_angle_deg");
    assert!(
        (positions[0] + 90.0).abs() <= 30.0 && positions[0] != -90.0,
        "{positions:?}"
    );
    assert!(
        positions[1].abs() <= 30.0 && positions[1] != 0.0,
        "{positions:?}"
    );
    assert!(
        cage.iter().all(|c| c.abs() <= 10.0 && *c != 0.0),
        "{cage:?}"
    );
    assert_ne!(cage[0], cage[1]);
    for (r, kind) in ["outer_race", "inner_race"].into_iter().enumerate() {
        // The record's configuration, key by key from its labels.
        let mut config = Config::default();
        config.set("operating.speed_rpm", 2096.0).unwrap();
        config.set("operating.slip", 0.04).unwrap();
        config.set("thermal.bearing_temperature_c", 35.0).unwrap();
        config.set("thermal.core_temperature_c", 35.0).unwrap();
        config.set("fault.kind", kind).unwrap();
        config.set("fault.width_mm", 0.356).unwrap();
        config.set("fault.position_deg", positions[r]).unwrap();
        config
            .set("bearing.initial_cage_angle_deg", cage[r])
            .unwrap();
        config.set("solver.samples", 4096).unwrap();
        let result = motordyn::run(&config).unwrap();
        for (axis, simulated) in [&result.record.x, &result.record.y].into_iter().enumerate() {
            let stored = d.signal(r, axis);
            assert_eq!(stored.len(), simulated.len());
            let differ = stored
                .iter()
                .zip(simulated)
                .filter(|(s, m)| s.to_bits() != ((**m * 1e6) as f32).to_bits())
                .count();
            assert_eq!(differ, 0, "{kind}, axis {axis}: {differ} samples differ");
        }
        let forces = [&result.record.bearing_x, &result.record.bearing_y];
        for (axis, simulated) in forces.into_iter().enumerate() {
            let stored = d.channel("forces_n", r, axis);
            assert_eq!(stored.len(), simulated.len());
            let differ = stored
                .iter()
                .zip(simulated)
                .filter(|(s, m)| s.to_bits() != (**m as f32).to_bits())
                .count();
            assert_eq!(differ, 0, "{kind}, force axis {axis}: {differ} differ");
        }
        assert_eq!(
            d.f64s("supply_hz")[r],
            result.summary.operating_point.supply_hz
        );
        assert_eq!(d.f64s("bearing_temperature_c")[r], 35.0);
    }
}

#[test]
fn failed_records_are_listed_and_left_out() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    // At 2695 rpm a tight rub limit stops the record; 597 rpm stays inside it.
    let o = motordyn(&[
        "sweep",
        "faults",
        "--kinds",
        "none",
        "--speeds-rpm",
        "597,2695",
        "--slips",
        "0.0033",
        "--samples",
        "2049",
        "--set",
        "motor.max_eccentricity_ratio=0.0235",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("1 of 2 records failed"), "{err}");
    let d = Dataset::load(&out);
    assert_eq!(d.signals().0, [1, 2, 2049]);
    assert_eq!(d.f64s("speed_rpm"), [597.0]);
    let failed = std::fs::read_to_string(out.join("failed.csv")).unwrap();
    let lines: Vec<&str> = failed.lines().collect();
    assert_eq!(lines.len(), 2, "{failed}");
    assert!(lines[1].starts_with("1,none,,2695,0.0033,,0,") && lines[1].contains("rub"));
}

#[test]
fn bad_input_names_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let with = |extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = ["sweep", "faults"].iter().map(|s| s.to_string()).collect();
        // The grid's lists take the extra values too; the record length is the default's.
        a.extend(TINY[..6].iter().map(|s| s.to_string()));
        a.extend(extra.iter().map(|s| s.to_string()));
        a.extend(["--out".into(), out.to_str().unwrap().into()]);
        a
    };
    for (extra, names) in [
        (
            &["--kinds", "none,spall"][..],
            &["--kinds", "spall", "outer_race"][..],
        ),
        (&["--kinds", "ball,ball"], &["--kinds ball", "given twice"]),
        (
            &["--widths-mm", "-0.1"],
            &["--widths-mm -0.1", "[0.01, 50]"],
        ),
        (
            &["--widths-mm", "9"],
            &["--widths-mm 9", "narrower than the ball diameter"],
        ),
        (&["--depth-um", "-1"], &["--depth-um -1", "[0, 5000]"]),
        (
            &["--speeds-rpm", "0"],
            &["--speeds-rpm 0", "(0, 100000] rpm"],
        ),
        (&["--slips", "1.2"], &["--slips 1.2", "[0, 1)"]),
        (
            &["--temperatures-c", "300"],
            &["--temperatures-c 300", "[-60, 250]"],
        ),
        (&["--samples", "10"], &["--samples 10", "[64, 1e7]"]),
        (&["--samples", "-5"], &["--samples", "-5"]),
        (&["--seed", "-1"], &["--seed", "-1"]),
        (&["--noise-um", "-1"], &["--noise-um -1", "[0, 10000]"]),
        (&["--noise-n", "-2"], &["--noise-n -2", "[0, 1e6] N"]),
        (
            &["--noise-um", "nan"],
            &["--noise-um NaN", "not a finite number"],
        ),
        (&["--repeats", "0"], &["--repeats 0", "[1, 1000000]"]),
        (&["--healthy-repeats", "0"], &["--healthy-repeats 0"]),
        (
            &["--position-jitter-deg", "200"],
            &["--position-jitter-deg 200", "[0, 180]"],
        ),
        (
            &["--outer-race-position-deg", "400"],
            &["--outer-race-position-deg 400"],
        ),
        (&["--shard", "3/2"], &["--shard", "3/2"]),
        (&["--threads", "5000"], &["--threads", "5000"]),
        // The grid gives the fault and the record length: an assigned one is not dropped.
        (
            &["--set", "fault.kind=\"ball\""],
            &["fault.kind", "fault dataset"],
        ),
        (
            &["--set", "solver.samples=1000"],
            &["solver.samples", "fault dataset"],
        ),
        (&["--set", "operating.slip=0.01"], &["operating.slip"]),
        (
            &["--set", "operating.case=\"ump-only\""],
            &["operating.case", "nbb-only"],
        ),
    ] {
        let args = with(extra);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_clean_error(&args, names);
    }
    assert!(!out.exists(), "bad input made the output folder");
}
