//! Benchmarks of issue 2: one default coupled record (2 s transient + 40,000 samples at 25
//! substeps, about 1.1 M steps), the same with its analysis, and one force-plus-Jacobian
//! evaluation. `cargo bench --bench record`; items/s of the record benches are steps per second.

use divan::{black_box, Bencher};
use motordyn::integrator::DynamicSystem;
use motordyn::{Config, Model};

fn main() {
    divan::main();
}

fn default_model() -> Model {
    Model::prepare(&Config::default()).expect("default motor prepares")
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn coupled_record_integration(bencher: Bencher) {
    let model = default_model();
    bencher.bench(|| model.integrate_record().expect("record"));
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn coupled_record_with_analysis(bencher: Bencher) {
    let model = default_model();
    bencher.bench(|| model.simulate().expect("record"));
}

#[divan::bench]
fn force_and_jacobian(bencher: Bencher) {
    let model = default_model();
    let sys = &model.system;
    let ctx = sys.context(0.0123);
    let q = model.equilibrium.position;
    bencher.bench(|| sys.internal_force(black_box(q), black_box(&ctx)));
}

#[divan::bench]
fn step_context(bencher: Bencher) {
    let model = default_model();
    bencher.bench(|| model.system.context(black_box(0.0123)));
}

#[divan::bench]
fn force_only(bencher: Bencher) {
    let model = default_model();
    let sys = &model.system;
    let ctx = sys.context(0.0123);
    let q = model.equilibrium.position;
    bencher.bench(|| sys.internal_force_only(black_box(q), black_box(&ctx)));
}

#[divan::bench]
fn step_context_late(bencher: Bencher) {
    let model = default_model();
    bencher.bench(|| model.system.context(black_box(15.0123)));
}
