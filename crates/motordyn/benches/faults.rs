//! The wall time of a 1,000-record fault dataset on 2 threads, written once into a temporary
//! folder: `cargo bench --bench faults`.
//!
//! The grid: the four kinds with the three CWRU widths (10 cells per operating point: one
//! healthy, nine faulty), five speeds (597, 1196, 1795, 2394 and 2695 rpm), four slips (0.0033,
//! 0.01, 0.02, 0.04) and five prescribed temperatures (25-45 °C): 10 × 5 × 4 × 5 = 1,000
//! records of 16,384 samples, 131 MB of signals.

use motordyn::config::FaultKind;
use motordyn::sweep::faults::{run_faults, FaultGrid, CWRU_WIDTHS_MM};
use motordyn::sweep::SweepOptions;
use motordyn::ConfigBuilder;
use std::time::Instant;

fn main() {
    let grid = FaultGrid {
        kinds: FaultKind::ALL.to_vec(),
        widths_mm: CWRU_WIDTHS_MM.to_vec(),
        speeds_rpm: vec![597.0, 1196.0, 1795.0, 2394.0, 2695.0],
        slips: vec![0.0033, 0.01, 0.02, 0.04],
        temperatures_c: Some(vec![25.0, 30.0, 35.0, 40.0, 45.0]),
        ..FaultGrid::default()
    };
    assert_eq!(grid.records().len(), 1000);
    let dir = tempfile::tempdir().expect("temporary folder");
    let options = SweepOptions {
        threads: 2,
        ..SweepOptions::default()
    };
    let started = Instant::now();
    let outcome = run_faults(
        &ConfigBuilder::new(),
        &grid,
        &dir.path().join("faults"),
        &options,
    )
    .expect("the dataset");
    let wall = started.elapsed().as_secs_f64();
    let bytes = std::fs::metadata(&outcome.dataset).map_or(0, |m| m.len());
    println!(
        "fault dataset, 2 threads: {} records ({} failed) of {} samples in {wall:.1} s \
         ({:.1} ms/record); dataset.npz {:.1} MB",
        outcome.records,
        outcome.failed,
        outcome.samples,
        1e3 * wall / 1000.0,
        bytes as f64 / 1e6
    );
}
