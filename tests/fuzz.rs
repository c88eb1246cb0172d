//! Property tests over the whole input space (`scripts/fuzz.sh N` runs them for N cases):
//! - one key of the key table set to a random value (inside its range, at a bound, just outside,
//!   non-finite, the wrong type) on a short record: never a panic, never a non-finite reported
//!   figure, every refusal names its key, and every solve failure gives the time;
//! - random states and times given to the force models: finite forces, the Jacobian against
//!   central differences, and the Jacobian-free path equal to the full one.

use motordyn::config::numeric_keys;
use motordyn::convergence::reported_scalars;
use motordyn::integrator::DynamicSystem;
use motordyn::{ConfigBuilder, Error, Model};
use proptest::prelude::*;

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
        for axis in 0..2 {
            let (mut up, mut down) = (q, q);
            up[axis] += h;
            down[axis] -= h;
            let (fu, _) = sys.internal_force(up, &ctx);
            let (fd, _) = sys.internal_force(down, &ctx);
            for row in 0..2 {
                let numeric = (fu[row] - fd[row]) / (2.0 * h);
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
