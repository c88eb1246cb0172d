//! A speed sweep of the nbb-only and coupled cases on two threads, from the library: the points,
//! their rows, and the 1× response of each.
//!
//! `cargo run --release --example sweep_speeds [OUT_DIR]` (default: a temporary folder)

use motordyn::config::Case;
use motordyn::sweep::{run_sweep, speed_points, Column, SpeedList, SweepOptions};
use motordyn::{ConfigBuilder, Error};

fn main() -> Result<(), Error> {
    let temporary = tempfile::tempdir().map_err(|e| Error::output(&std::env::temp_dir(), e))?;
    let out = std::env::args()
        .nth(1)
        .map_or_else(|| temporary.path().to_path_buf(), Into::into);
    // Short records keep the example quick; a study uses the default 40,000 samples.
    let base = ConfigBuilder::new().with_set("solver.samples=4098")?;
    let points = speed_points(
        &SpeedList::from_rpm(&[897.0, 1497.0, 2096.0]),
        &[Case::NbbOnly, Case::Coupled],
    );
    let options = SweepOptions {
        threads: 2,
        ..SweepOptions::default()
    };
    let outcome = run_sweep(&base, &points, &out, &options)?;
    println!(
        "{} points in {:.2} s, {} failed → {}",
        outcome.records.len(),
        outcome.wall_s,
        outcome.failed,
        out.join("sweep.csv").display()
    );
    for r in &outcome.records {
        println!(
            "  {:<24} fr_y {:>8.4} µm",
            r.point.label(),
            r.value(Column::FrYUm).unwrap_or(f64::NAN)
        );
    }
    Ok(())
}
