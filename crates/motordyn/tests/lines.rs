//! Line identification against synthetic records whose lines are known: the names, the fitted
//! amplitudes, and no lines where there are none.

use motordyn::analysis::lines::LineBasis;
use motordyn::analysis::record::{analyze_record, Analysis, AnalysisSettings, Displacements};
use motordyn::config::Window;
use std::f64::consts::TAU;

const RATE: f64 = 2049.0;

fn basis() -> LineBasis {
    let rotor_hz = 1196.0 / 60.0;
    LineBasis {
        rotor_hz,
        supply_hz: rotor_hz / (1.0 - 0.0033),
        ball_pass_hz: 3.5722 * rotor_hz,
        cage_hz: 0.3969 * rotor_hz,
        pole_pairs: 1,
    }
}

/// y and x (metres) of the given lines (hz, amplitude µm, phase rad), x at 0.6 of y, plus
/// uniform noise of `noise_um`.
fn record(lines: &[(f64, f64, f64)], noise_um: f64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = fastrand::Rng::with_seed(7);
    let n = 40_000;
    let signal = |scale: f64, rng: &mut fastrand::Rng| -> Vec<f64> {
        (0..n)
            .map(|k| {
                let t = 2.0 + k as f64 / RATE;
                let s: f64 = lines
                    .iter()
                    .map(|&(f, a, p)| a * (TAU * f * t + p).cos())
                    .sum();
                (scale * s + noise_um * (rng.f64() - 0.5)) * 1e-6
            })
            .collect()
    };
    let y = signal(1.0, &mut rng);
    let x = signal(0.6, &mut rng);
    (x, y)
}

/// The analysis of x and y, sampled from t = 2 s, with lines up to `max_hz`.
fn analyse(x: &[f64], y: &[f64], b: &LineBasis, max_hz: f64) -> Analysis {
    let signals = Displacements::new(Some(x), Some(y), RATE, 2.0).unwrap();
    analyze_record(
        &signals,
        b,
        &AnalysisSettings {
            window: Window::Rectangular,
            spectrum_max_hz: max_hz,
            lines_max_hz: max_hz,
        },
    )
}

#[test]
fn lines_beyond_the_named_set_are_named_and_fitted() {
    let b = basis();
    let (fr, fs, fvc) = (b.rotor_hz, b.supply_hz, b.ball_pass_hz);
    let truth = [
        (fr, 5.0, 0.3),
        (2.0 * fs, 1.0, 1.1),
        (4.0 * fs, 1.6, -0.4),
        (6.0 * fs, 0.3, 2.0),
        (fvc - 2.0 * fs, 0.2, 0.7),
        (fvc, 0.05, -1.2),
    ];
    let (x, y) = record(&truth, 0.002);
    let fit = analyse(&x, &y, &b, 150.0);
    let names: Vec<&str> = fit.lines.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["fvc-2fs", "4fs", "6fs"], "{:?}", fit.unidentified);
    assert!(fit.unidentified.is_empty(), "{:?}", fit.unidentified);
    let expected = [("fvc-2fs", 0.2, 0.7), ("4fs", 1.6, -0.4), ("6fs", 0.3, 2.0)];
    for (line, (name, amplitude, phase)) in fit.lines.iter().zip(expected) {
        assert_eq!(line.name, name);
        let (y, x) = (line.y_um.unwrap(), line.x_um.unwrap());
        assert!((y / amplitude - 1.0).abs() < 2e-3, "{name}: y {y} µm");
        assert!(
            (x / (0.6 * amplitude) - 1.0).abs() < 2e-3,
            "{name}: x {x} µm"
        );
        // The phase is the cosine phase in absolute time, the same in x and y.
        for phase_deg in [line.y_phase_deg.unwrap(), line.x_phase_deg.unwrap()] {
            let got = phase_deg.to_radians();
            let d = (got - phase + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI;
            assert!(d.abs() < 2e-3, "{name}: phase {got} rad, not {phase}");
        }
        assert!(line.combination.is_some() && line.is_fitted(), "{line:?}");
    }
    // The named lines keep their amplitudes, the small fvc included.
    for (name, amplitude) in [("fr", 5.0), ("2fs", 1.0), ("fvc", 0.05)] {
        let y = fit.component(name).unwrap().y_um.unwrap();
        assert!((y / amplitude - 1.0).abs() < 5e-3, "{name}: {y} µm");
    }
}

#[test]
fn a_record_of_named_lines_has_no_other_lines() {
    let b = basis();
    let truth = [(b.rotor_hz, 5.0, 0.3), (2.0 * b.supply_hz, 1.0, 1.1)];
    let (x, y) = record(&truth, 0.0);
    let fit = analyse(&x, &y, &b, 100.0);
    assert!(fit.lines.is_empty(), "{:?}", fit.lines);
    assert!(fit.unidentified.is_empty(), "{:?}", fit.unidentified);
}

#[test]
fn a_line_no_combination_names_is_unidentified() {
    let b = basis();
    // 1/3 of fr is no integer combination of the bases within half a bin.
    let odd = b.rotor_hz / 3.0 + 0.011;
    let truth = [(b.rotor_hz, 5.0, 0.3), (odd, 0.5, 0.0)];
    let (x, y) = record(&truth, 0.0);
    let fit = analyse(&x, &y, &b, 100.0);
    assert!(fit.lines.is_empty(), "{:?}", fit.lines);
    assert_eq!(fit.unidentified.len(), 1, "{:?}", fit.unidentified);
    let peak = &fit.unidentified[0];
    assert!(
        (peak.hz - odd).abs() < 0.2 * RATE / 40_000.0,
        "{} Hz",
        peak.hz
    );
    // Blackman-Harris scalloping is at most 0.83 dB.
    assert!((peak.y_um.unwrap() / 0.5 - 1.0).abs() < 0.1, "{peak:?}");
}
