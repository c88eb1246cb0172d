//! A finished run as a library user holds it: spectra with any bound, and records edited by
//! hand, which give errors rather than panics or hangs.

use motordyn::config::Window;
use motordyn::plot::PlotError;
use motordyn::{run, Config, RunResult};

fn short_run() -> RunResult {
    let mut c = Config::default();
    c.set("solver.samples", 2048).unwrap();
    c.set("solver.transient_s", 0.2).unwrap();
    run(&c).unwrap()
}

#[test]
fn spectrum_bounds_stay_within_nyquist() {
    let r = short_run();
    let nyquist = 0.5 * r.record.sample_rate_hz;
    let default = r.spectrum(Window::Rectangular, None);
    let top = |s: &motordyn::analysis::Spectrum| *s.frequency_hz.last().unwrap();
    // 5 f_s by default, to the bin.
    let bin = r.record.sample_rate_hz / r.record.t.len() as f64;
    assert!((top(&default) - 5.0 * r.summary.operating_point.supply_hz).abs() <= bin);
    for bound in [f64::INFINITY, 1e12] {
        let s = r.spectrum(Window::Hann, Some(bound));
        assert!((top(&s) - nyquist).abs() <= bin, "{bound}: {}", top(&s));
    }
    for bound in [f64::NAN, -1.0] {
        assert_eq!(
            r.spectrum(Window::Rectangular, Some(bound)),
            default,
            "{bound}"
        );
    }
}

#[test]
fn edited_records_give_errors_not_panics() {
    let fresh = short_run();
    let dir = tempfile::tempdir().unwrap();
    let mut infinite = fresh.clone();
    infinite.record.x[10] = f64::INFINITY;
    let mut empty = fresh.clone();
    empty.record = Default::default();
    let mut short = fresh.clone();
    short.record.x.truncate(5);
    for (what, r) in [
        ("infinite", &infinite),
        ("empty", &empty),
        ("short", &short),
    ] {
        assert!(
            matches!(r.orbit_svg(), Err(PlotError::Data(_))),
            "{what}: orbit"
        );
        assert!(
            matches!(r.time_history_svg(), Err(PlotError::Data(_))),
            "{what}: time history"
        );
        let out = dir.path().join(what);
        let e = r.write_to(&out).unwrap_err().to_string();
        assert!(e.contains("record"), "{what}: {e}");
        assert!(!out.exists(), "{what}: nothing is written");
    }
    // The untouched result draws and writes.
    assert!(fresh.orbit_svg().is_ok());
    assert!(fresh.write_to(&dir.path().join("fresh")).is_ok());
}
