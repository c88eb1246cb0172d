//! Property tests over the whole input space (`scripts/fuzz.sh N` runs them for N cases):
//! - one key of the key table set to a random value (inside its range, at a bound, just outside,
//!   non-finite, the wrong type) on a short record: never a panic, never a non-finite reported
//!   figure, every refusal names its key, and every solve failure gives the time;
//! - random states and times given to the force models: finite forces, the Jacobian against
//!   central differences, and the Jacobian-free path equal to the full one;
//! - random mutations of a valid CSV or MATLAB record given to `analyze`: never a panic, never
//!   a non-finite reading, and every refusal names the file.

mod common;

use motordyn::config::numeric_keys;
use motordyn::convergence::reported_scalars;
use motordyn::solve::DynamicSystem;
use motordyn::{ConfigBuilder, Error, Model};
use proptest::prelude::*;
use std::path::Path;

fn cases(default: u32) -> u32 {
    std::env::var("MOTORDYN_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Keys whose in-range values would make a run long: held to a short record's values.
fn short_record_value(key: &str, value: f64) -> f64 {
    match key {
        "solver.samples" => value.min(2048.0),
        "solver.transient_s" => value.min(0.1),
        "solver.substeps" => value.min(400.0),
        _ => value,
    }
}

/// The value text for category `c` of a key with range (lo, hi) and uniform draw `u`.
fn value_text(key: &str, lo: f64, hi: f64, integer: bool, c: u8, u: f64) -> String {
    let inside = if lo > 0.0 && hi / lo > 1e3 {
        (lo.ln() + u * (hi.ln() - lo.ln())).exp() // log-uniform over wide ranges
    } else {
        lo + u * (hi - lo)
    };
    let number = |v: f64| {
        let v = short_record_value(key, v);
        if integer {
            format!("{}", v.round() as i64)
        } else {
            format!("{v:e}")
        }
    };
    match c {
        0..=2 => number(inside),
        3 => number(lo),
        4 => number(hi),
        5 => number(lo - 1e-3 * lo.abs().max(1.0)),
        6 => number(hi + 1e-3 * hi.abs().max(1.0)),
        7 => ["nan", "inf", "-inf"][(u * 2.99) as usize].into(),
        _ => "\"text\"".into(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(300), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn any_single_key_value_runs_or_is_refused_by_name(index in 0usize..1000, c in 0u8..9, u in 0.0f64..1.0) {
        let keys: Vec<_> = numeric_keys().collect();
        let (key, lo, hi, _, _) = keys[index % keys.len()];
        let default = ConfigBuilder::new().build().unwrap();
        let table: toml::Table = toml::from_str(&default.to_toml_string()).unwrap();
        let (group, name) = key.split_once('.').unwrap();
        let integer = matches!(table.get(group).and_then(|g| g.get(name)), Some(toml::Value::Integer(_)));
        let text = value_text(key, lo, hi, integer, c, u);
        let outcome = std::panic::catch_unwind(|| -> Result<motordyn::RunResult, Error> {
            let config = ConfigBuilder::new()
                .with_set("solver.samples=256")?
                .with_set("solver.transient_s=0.02")?
                .with_set(&format!("{key}={text}"))?
                .build()?;
            motordyn::run(&config)
        });
        let outcome = outcome.map_err(|_| TestCaseError::fail(format!("{key} = {text} panicked")))?;
        match outcome {
            Ok(result) => {
                for s in reported_scalars(&result.summary) {
                    prop_assert!(s.value.is_finite(), "{key} = {text}: {} = {}", s.name, s.value);
                }
            }
            Err(Error::Solver(e)) => {
                let m = e.to_string();
                prop_assert!(m.contains("t = ") || m.contains("did not converge"), "{key} = {text}: {m}");
            }
            Err(e) => {
                let m = e.to_string();
                // A refusal names the key, or (for a consistency rule) the keys involved.
                prop_assert!(m.contains(name), "{key} = {text}: the refusal does not name it: {m}");
            }
        }
    }

    #[test]
    fn force_models_are_finite_and_their_jacobians_match_differences(
        r in 0.0f64..0.85, angle in 0.0f64..std::f64::consts::TAU, t in 0.0f64..20.0, case in 0usize..4
    ) {
        let config = ConfigBuilder::new()
            .with_set(&format!("operating.case=\"{}\"", motordyn::Case::ALL[case].name()))
            .unwrap()
            .build()
            .unwrap();
        let model = Model::prepare(&config).unwrap();
        let sys = &model.system;
        let gap = config.motor.air_gap_mm * 1e-3;
        let q = [r * gap * angle.cos(), r * gap * angle.sin()];
        let ctx = sys.context(t);
        let (f, jac) = sys.internal_force(q, &ctx);
        prop_assert!(f.iter().chain(jac.iter().flatten()).all(|v| v.is_finite()));
        prop_assert_eq!(sys.internal_force_only(q, &ctx), f);
        let h = 1e-11;
        let numeric_jacobian = motordyn::reference::central_difference_jacobian(
            |q| sys.internal_force(q, &ctx).0,
            q,
            h,
        );
        for axis in 0..2 {
            for row in 0..2 {
                let numeric = numeric_jacobian[row][axis];
                let scale = jac[row][axis].abs().max(1e3);
                // A ball entering or leaving contact within ±h has a kink: allow its share.
                prop_assert!(
                    (numeric - jac[row][axis]).abs() <= 1e-4 * scale + 2e-3 * jac[row][row].abs(),
                    "∂F{row}/∂q{axis} at q = {q:?}, t = {t}: analytic {} vs central {numeric}",
                    jac[row][axis]
                );
            }
        }
    }
}

/// A valid record: 3,000 samples at 2,049 Hz of fr and 2 f_s lines in y and x, µm.
fn valid_columns() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    use motordyn::reference::{rig_frequencies_hz, synthetic_um, Tone};
    let (f_r, f_s) = rig_frequencies_hz(1196.0);
    let t: Vec<f64> = (0..3000).map(|i| i as f64 / 2049.0).collect();
    let line = |a: f64, b: f64, t: f64| {
        let two_fs = Tone {
            hz: 2.0 * f_s,
            amplitude_um: b,
            phase_rad: 0.0,
        };
        synthetic_um(&[Tone::sine(f_r, a), two_fs], t)
    };
    let y = t.iter().map(|&t| line(5.0, 1.0, t)).collect();
    let x = t.iter().map(|&t| line(3.0, 0.5, t)).collect();
    (t, y, x)
}

fn valid_csv() -> Vec<u8> {
    let (t, y, x) = valid_columns();
    let mut text = String::from("t_s,y_um,x_um\n");
    for i in 0..t.len() {
        text.push_str(&format!("{:.9},{:.6},{:.6}\n", t[i], y[i], x[i]));
    }
    text.into_bytes()
}

/// Bytes a mutation inserts: the record's own alphabet, separators, and a byte that is not UTF-8.
const ALPHABET: &[u8] = b"0123456789.-+eE,;\t \n\"nainfxyt_s\xff";
/// Cells that parsers get wrong.
const CELLS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "",
    "abc",
    "0x10",
    "1,5",
    "--1",
    "1e",
    "99999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999e300",
];

/// Apply mutation `kind` at relative position `u` (and `v`) to `bytes`.
fn mutate(bytes: &mut Vec<u8>, kind: u8, u: f64, v: f64, w: u64) {
    let at = |x: f64, len: usize| ((x * len as f64) as usize).min(len);
    let len = bytes.len();
    match kind {
        0 => {
            // delete a range
            let (a, b) = (at(u, len), at(u, len) + at(v * 0.01, len));
            bytes.drain(a..b.min(len));
        }
        1 => {
            // insert a few bytes of the alphabet
            let a = at(u, len);
            for k in 0..(1 + w % 8) {
                let c = ALPHABET[((w / 8 + k * 7) % ALPHABET.len() as u64) as usize];
                bytes.insert(a, c);
            }
        }
        2 => {
            // replace the cell around a position
            let a = at(u, len);
            let start = bytes[..a]
                .iter()
                .rposition(|&c| c == b',' || c == b'\n')
                .map_or(0, |p| p + 1);
            let end = bytes[a..]
                .iter()
                .position(|&c| c == b',' || c == b'\n')
                .map_or(len, |p| a + p);
            let cell = CELLS[(w % CELLS.len() as u64) as usize];
            bytes.splice(start..end.max(start), cell.bytes());
        }
        3 => bytes.truncate(at(u, len)),
        4 => {
            // duplicate a line (a repeated time) or move one (time going back)
            let lines: Vec<Vec<u8>> = bytes.split(|&c| c == b'\n').map(<[u8]>::to_vec).collect();
            let (i, j) = (at(u, lines.len() - 1), at(v, lines.len() - 1));
            let mut lines = lines;
            let line = lines[i].clone();
            if w.is_multiple_of(2) {
                lines.insert(j, line);
            } else {
                lines.swap(i, j);
            }
            *bytes = lines.join(&b'\n');
        }
        5 => {
            // another header
            let headers: [&[u8]; 7] = [
                b"t,y",
                b"y_mm",
                b"time;y;x",
                b"",
                b"t_s,y_um,x_um,extra",
                b"t_ms,y (m),x",
                b"a,b,c",
            ];
            let end = bytes.iter().position(|&c| c == b'\n').unwrap_or(len);
            bytes.splice(0..end, headers[(w % 7) as usize].iter().copied());
        }
        _ => {
            // flip a byte
            if len > 0 {
                let a = at(u, len - 1);
                bytes[a] ^= 1 << (w % 8);
            }
        }
    }
}

/// Load and analyse a (damaged) record the way `analyze` does. A refusal must name the file;
/// a reading must be finite.
fn analyze_holds_its_promises(path: &Path) -> Result<(), TestCaseError> {
    use motordyn::measured::compare::analyze;
    use motordyn::measured::{load, Sidecar};
    let flags = Sidecar {
        speed_rpm: Some(1196.0),
        ..Sidecar::default()
    };
    let name = path.display().to_string();
    let record = match load(path, &flags) {
        Ok(r) => r,
        Err(e) => {
            let message = e.to_string();
            prop_assert!(
                message.contains(&name) || message.contains("unit `"),
                "refusal without the file: {message}"
            );
            return Ok(());
        }
    };
    match analyze(&record, &motordyn::Config::default(), None) {
        Ok(a) => {
            prop_assert!(a.speed_rpm.is_finite() && a.noise_floor_um.is_finite());
            for (c, floor) in a.components_with_floors() {
                for v in [Some(c.hz), c.y_um, c.x_um, Some(floor.noise_floor_um)]
                    .into_iter()
                    .flatten()
                {
                    prop_assert!(v.is_finite(), "{}: {v}", c.name);
                }
            }
        }
        Err(e) => {
            let message = e.to_string();
            prop_assert!(!message.is_empty());
            prop_assert!(
                message.contains(&name) || message.contains('`'),
                "unnamed refusal: {message}"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(200), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn a_damaged_csv_record_is_read_or_refused_by_name(
        mutations in proptest::collection::vec((0u8..7, 0.0f64..1.0, 0.0f64..1.0, any::<u64>()), 1..5)
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("record.csv");
        let mut bytes = valid_csv();
        for (kind, u, v, w) in mutations {
            mutate(&mut bytes, kind, u, v, w);
        }
        std::fs::write(&path, &bytes).unwrap();
        analyze_holds_its_promises(&path)?;
    }

    #[test]
    fn a_damaged_mat_record_is_read_or_refused_by_name(
        mutations in proptest::collection::vec((prop_oneof![Just(0u8), Just(1), Just(3), Just(6)], 0.0f64..1.0, 0.0f64..1.0, any::<u64>()), 1..5)
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("record.mat");
        let (t, y, x) = valid_columns();
        common::write_mat(&path, &[("t", &t), ("y_um", &y), ("x_um", &x)]);
        let mut bytes = std::fs::read(&path).unwrap();
        for (kind, u, v, w) in mutations {
            mutate(&mut bytes, kind, u, v, w);
        }
        std::fs::write(&path, &bytes).unwrap();
        analyze_holds_its_promises(&path)?;
    }
}
