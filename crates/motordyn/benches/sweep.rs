//! Sweep and study wall times: the whole study at 2 threads (rigid, and with the flexible rotor), the speed-up from 1 to 2
//! threads, and the growth from 24 to 96 points. `cargo bench --bench sweep`.

use motordyn::study::{run_study, CASES};
use motordyn::sweep::{inclusive_range, run_sweep, speed_points, SpeedList, SweepOptions};
use motordyn::ConfigBuilder;
use std::time::Instant;

/// The fastest of `repeats` runs (this 2-core VM shares its host: the minimum is the least noisy).
fn timed(what: &str, points: usize, repeats: usize, mut f: impl FnMut()) -> f64 {
    let s = (0..repeats)
        .map(|_| {
            let started = Instant::now();
            f();
            started.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    println!(
        "{what:<52} {points:>4} points {s:>7.2} s {:>7.1} ms/point (best of {repeats})",
        1e3 * s / points as f64
    );
    s
}

fn main() {
    let base = ConfigBuilder::new();
    let dir = tempfile::tempdir().expect("temporary folder");
    let quiet = |threads| SweepOptions {
        threads,
        ..SweepOptions::default()
    };
    let table = speed_points(&SpeedList::study_table(), &CASES);
    timed("warm-up (not counted), 2 threads", table.len(), 1, || {
        run_sweep(&base, &table, &dir.path().join("w"), &quiet(2)).expect("sweep");
    });
    let t1 = timed("speed sweep, 1 thread", table.len(), 3, || {
        run_sweep(&base, &table, &dir.path().join("a"), &quiet(1)).expect("sweep");
    });
    let t2 = timed("speed sweep, 2 threads", table.len(), 3, || {
        run_sweep(&base, &table, &dir.path().join("b"), &quiet(2)).expect("sweep");
    });
    println!("speed-up 1 -> 2 threads: {:.2}x", t1 / t2);
    let fine = speed_points(
        &SpeedList::from_rpm(&inclusive_range(597.0, 2695.0, 2098.0 / 31.0).unwrap()),
        &CASES,
    );
    let t96 = timed("fine speed sweep, 2 threads", fine.len(), 3, || {
        run_sweep(&base, &fine, &dir.path().join("c"), &quiet(2)).expect("sweep");
    });
    println!(
        "96 / 24 points: {:.2}x the time for {:.1}x the points",
        t96 / t2,
        fine.len() as f64 / table.len() as f64
    );
    let options = SweepOptions {
        threads: 2,
        ..SweepOptions::default()
    };
    timed(
        "motordyn study (sweep, findings, figures, PNGs, report), 2 threads",
        motordyn::study::study_points().len(),
        2,
        || {
            run_study(&base, &dir.path().join("study"), &options).expect("study");
        },
    );
    let flexible = ConfigBuilder::new()
        .with_set("rotor.model=\"fe\"")
        .expect("the flexible rotor");
    timed(
        "motordyn study of the flexible default motor (rotor.model = \"fe\"), 2 threads",
        motordyn::study::study_points().len(),
        1,
        || {
            run_study(&flexible, &dir.path().join("fe-study"), &options).expect("study");
        },
    );
}
