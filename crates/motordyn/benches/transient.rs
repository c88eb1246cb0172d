//! Transients (docs/model.md §11): a 60 s run-up (10 → 45 Hz) against a 60 s stationary record
//! of the default motor at 1196 and at 2695 rpm, and the default 3600 s warm-up with its
//! dynamics, and without. Each transient includes its order tracking and STFT; the record goes
//! to a sink that drops it. `cargo bench --bench transient`.

use divan::Bencher;
use motordyn::transient::{simulate, TransientSpec};
use motordyn::{Config, ConfigBuilder, Model};

fn main() {
    let spec = TransientSpec::runup(10.0, 45.0, 60.0, false).expect("a ramp");
    let r = simulate(&Config::default(), &spec, &mut |_| Ok(())).expect("run-up");
    let s = &r.summary.solver;
    println!(
        "60 s run-up: {} accepted and {} rejected steps, {} force evaluations",
        s.steps, s.rejected_steps, s.force_evaluations
    );
    divan::main();
}

/// 60 s of record after the 2 s transient: 122,941 samples at 2049 Hz.
fn stationary_60s(speed_rpm: f64) -> Model {
    let config = ConfigBuilder::new()
        .with_set(&format!("operating.speed_rpm={speed_rpm}"))
        .and_then(|b| b.with_set("solver.samples=122941"))
        .expect("keys")
        .build()
        .expect("the default motor");
    Model::prepare(&config).expect("prepares")
}

#[divan::bench(args = [1196.0, 2695.0], sample_count = 5, sample_size = 1)]
fn stationary_60s_record(bencher: Bencher, speed_rpm: f64) {
    let model = stationary_60s(speed_rpm);
    bencher.bench(|| model.integrate_record().expect("record"));
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn runup_60s(bencher: Bencher) {
    let config = Config::default();
    let spec = TransientSpec::runup(10.0, 45.0, 60.0, false).expect("a ramp");
    bencher.bench(|| simulate(&config, &spec, &mut |_| Ok(())).expect("run-up"));
}

#[divan::bench(sample_count = 1, sample_size = 1)]
fn warmup_3600s(bencher: Bencher) {
    let config = Config::default();
    let spec = TransientSpec::warmup_from(&config, None, None, true).expect("a warm-up");
    bencher.bench(|| simulate(&config, &spec, &mut |_| Ok(())).expect("warm-up"));
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn warmup_3600s_without_dynamics(bencher: Bencher) {
    let config = Config::default();
    let spec = TransientSpec::warmup_from(&config, None, None, false).expect("a warm-up");
    bencher.bench(|| simulate(&config, &spec, &mut |_| Ok(())).expect("warm-up"));
}
