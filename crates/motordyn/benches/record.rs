//! One default coupled record (2 s transient + 40,000 samples at 2049 Hz) with the default
//! integrator (DOP853) and with Newmark at its default step, each with and without its analysis;
//! one force evaluation with and without the Jacobian; and, printed first, the force evaluations
//! per default record at 1196 and 2695 rpm; a record with each kind of bearing defect; and the
//! reference cases of the tests, whole runs.
//! `cargo bench --bench record`.

use divan::{black_box, Bencher};
use motordyn::config::{FaultKind, SolverMethod};
use motordyn::solve::DynamicSystem;
use motordyn::{Config, ConfigBuilder, Model};

fn model(method: SolverMethod, speed_rpm: f64) -> Model {
    let mut config = ConfigBuilder::new()
        .with_set(&format!("operating.speed_rpm={speed_rpm}"))
        .expect("a speed")
        .build()
        .expect("the default motor");
    config.solver.method = method;
    Model::prepare(&config).expect("default motor prepares")
}

fn main() {
    for method in [SolverMethod::Dop853, SolverMethod::Newmark] {
        for speed in [1196.0, 2695.0] {
            let (_, stats) = model(method, speed).integrate_record().expect("record");
            println!(
                "{method} at {speed} rpm: {} accepted and {} rejected steps, {} force evaluations, \
                 mean step {:.3e} s",
                stats.steps,
                stats.rejected_steps,
                stats.force_evaluations,
                stats.mean_step_s()
            );
        }
    }
    let (_, stats) = flexible_model().integrate_record().expect("record");
    println!(
        "flexible rotor (fe) at 1196 rpm: {} accepted and {} rejected steps, {} force \
         evaluations, mean step {:.3e} s",
        stats.steps,
        stats.rejected_steps,
        stats.force_evaluations,
        stats.mean_step_s()
    );
    divan::main();
}

#[divan::bench(args = [SolverMethod::Dop853, SolverMethod::Newmark], sample_count = 10, sample_size = 1)]
fn record_integration(bencher: Bencher, method: SolverMethod) {
    let model = model(method, 1196.0);
    bencher.bench(|| model.integrate_record().expect("record"));
}

#[divan::bench(args = [SolverMethod::Dop853, SolverMethod::Newmark], sample_count = 10, sample_size = 1)]
fn record_with_analysis(bencher: Bencher, method: SolverMethod) {
    let model = model(method, 1196.0);
    bencher.bench(|| model.simulate().expect("record"));
}

/// The flexible default motor (`rotor.model = "fe"`, docs/model.md §10): one record, its
/// integration alone and with the analysis.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn flexible_record_integration(bencher: Bencher) {
    let model = flexible_model();
    bencher.bench(|| model.integrate_record().expect("record"));
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn flexible_record_with_analysis(bencher: Bencher) {
    let model = flexible_model();
    bencher.bench(|| model.simulate().expect("record"));
}

/// The Campbell diagram of the flexible default motor over 61 speeds (0-6000 rpm), 8 modes.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn flexible_campbell_61_speeds(bencher: Bencher) {
    let model = flexible_model();
    let speeds: Vec<f64> = (0..61).map(|i| 100.0 * f64::from(i)).collect();
    bencher.bench(|| motordyn::modal::campbell(&model, &speeds, 8).expect("campbell"));
}

fn flexible_model() -> Model {
    let config = ConfigBuilder::new()
        .with_set("rotor.model=\"fe\"")
        .expect("the flexible rotor")
        .build()
        .expect("the flexible default motor");
    Model::prepare(&config).expect("it prepares")
}

/// One record (DOP853, 1196 rpm, the default motor) with a 0.356 mm defect of each kind (the
/// outer race's in the load zone) against the healthy bearing: the cost of resolving the impacts.
#[divan::bench(args = [FaultKind::None, FaultKind::OuterRace, FaultKind::InnerRace, FaultKind::Ball], sample_count = 10, sample_size = 1)]
fn faulty_record_integration(bencher: Bencher, kind: FaultKind) {
    let mut config = Config::default();
    config.set("fault.kind", kind.name()).expect("a kind");
    config.set("fault.width_mm", 0.356).expect("a width");
    config.set("fault.position_deg", -90.0).expect("a position");
    let model = Model::prepare(&config).expect("the faulty motor prepares");
    bencher.bench(|| model.integrate_record().expect("record"));
}

#[divan::bench]
fn force_and_jacobian(bencher: Bencher) {
    let model = Model::prepare(&Config::default()).expect("default motor");
    let sys = &model.system;
    let ctx = sys.context(0.0123);
    let q = model.equilibrium.position;
    bencher.bench(|| sys.internal_force(black_box(q), black_box(&ctx)));
}

#[divan::bench]
fn force_without_jacobian(bencher: Bencher) {
    let model = Model::prepare(&Config::default()).expect("default motor");
    let sys = &model.system;
    let ctx = sys.context(0.0123);
    let q = model.equilibrium.position;
    bencher.bench(|| sys.internal_force_only(black_box(q), black_box(&ctx)));
}

/// The time-dependent context at a late time (large phase arguments), as Newmark and each
/// DOP853 step compute it.
#[divan::bench]
fn step_context(bencher: Bencher) {
    let model = Model::prepare(&Config::default()).expect("default motor");
    bencher.bench(|| model.system.context(black_box(15.0123)));
}

/// A stage's context, rotated from the step's (what DOP853 computes per stage).
#[divan::bench]
fn stage_context(bencher: Bencher) {
    let model = Model::prepare(&Config::default()).expect("default motor");
    let base = model.system.context(15.0123);
    bencher.bench(|| {
        model
            .system
            .advance_context(black_box(&base), 15.0123, black_box(1.3e-4))
    });
}

/// The analysis of one default record at 1196 and 2695 rpm: the joint fit of the named set alone
/// (by QR) against line identification with the joint fit of every line (what `simulate` runs).
#[divan::bench(args = [1196.0, 2695.0], sample_count = 10, sample_size = 1)]
fn analysis_named_only(bencher: Bencher, speed_rpm: f64) {
    let model = model(SolverMethod::Dop853, speed_rpm);
    let (record, _) = model.integrate_record().expect("record");
    let rate = model.config.solver.sample_rate_hz;
    bencher.bench(|| {
        motordyn::analysis::joint_fit(
            &[&record.x, &record.y],
            rate,
            record.t[0],
            &model.named_frequencies(),
        )
    });
}

#[divan::bench(args = [1196.0, 2695.0], sample_count = 10, sample_size = 1)]
fn analysis_with_lines(bencher: Bencher, speed_rpm: f64) {
    let model = model(SolverMethod::Dop853, speed_rpm);
    let (record, _) = model.integrate_record().expect("record");
    let rate = model.config.solver.sample_rate_hz;
    let signals = motordyn::analysis::record::Displacements::new(
        Some(&record.x),
        Some(&record.y),
        rate,
        record.t[0],
    )
    .expect("a record of x and y");
    let max_hz = 5.0 * model.operating.supply_hz;
    let settings = motordyn::analysis::record::AnalysisSettings {
        window: motordyn::config::Window::Rectangular,
        spectrum_max_hz: max_hz,
        lines_max_hz: max_hz,
        // As a run analyses its record: with the envelope at the fault frequencies.
        envelope: Some(
            motordyn::analysis::record::EnvelopeRequest::new(
                model.fault_frequencies(),
                model.operating.rotor_hz,
                None,
                rate,
                signals.samples(),
            )
            .expect("the kurtogram's band"),
        ),
    };
    bencher.bench(|| {
        motordyn::analysis::record::analyze_record(&signals, &model.line_basis(), &settings)
    });
}

/// The envelope analysis alone of one default record (y at 1196 rpm): the kurtogram, the band's
/// squared-envelope spectrum and the lines at the fault frequencies.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn envelope_analysis(bencher: Bencher) {
    let model = model(SolverMethod::Dop853, 1196.0);
    let (record, _) = model.integrate_record().expect("record");
    let faults = model.fault_frequencies();
    bencher.bench(|| {
        motordyn::analysis::diagnosis::envelope_analysis(
            &record.y,
            model.config.solver.sample_rate_hz,
            motordyn::analysis::Axis::Y,
            &faults,
            model.operating.rotor_hz,
            None,
        )
    });
}

/// The reference cases of the tests (the linear Jeffcott rotor at three speeds), each one whole
/// run, analysis included.
#[divan::bench(args = [0, 1, 2], sample_count = 10, sample_size = 1)]
fn reference_linear_jeffcott(bencher: Bencher, index: usize) {
    let case = &motordyn::reference::linear_jeffcott_cases()[index];
    bencher.bench(|| motordyn::run(black_box(&case.config)).expect("the reference case runs"));
}

/// The exact pull with its Jacobian at the reference points of the tests (three pole-pair
/// counts, eccentricities up to 0.56 of the gap): ns per evaluation, averaged over the 36 points.
#[divan::bench]
fn reference_maxwell_pull(bencher: Bencher) {
    let points: Vec<_> = motordyn::reference::maxwell_pull_cases()
        .into_iter()
        .map(|case| {
            let pull = Model::prepare(&case.config)
                .expect("the reference case prepares")
                .magnetic;
            match case.expected {
                motordyn::reference::Expected::MaxwellPull { q_m, time_s, .. } => {
                    (pull, q_m, pull.pulsation(time_s))
                }
                _ => unreachable!("maxwell_pull_cases gives pull cases"),
            }
        })
        .collect();
    bencher.bench(|| {
        points
            .iter()
            .map(|(pull, q, w)| pull.force_and_stiffness(black_box(*q), *w).0[0])
            .sum::<f64>()
    });
}
