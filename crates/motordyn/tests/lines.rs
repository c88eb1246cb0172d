//! Line identification against synthetic records whose lines are known: the names, the fitted
//! amplitudes, and no lines where there are none; and the one analysis of a record by axis, for
//! records of x and y, of y alone and of x alone.

use motordyn::analysis::lines::LineBasis;
use motordyn::analysis::record::{analyze_record, Analysis, AnalysisSettings, Displacements};
use motordyn::analysis::Axis;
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
            envelope: None,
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

/// The analysis of the signals given, on the basis `b`, up to 100 Hz.
fn analyse_axes(x: Option<&[f64]>, y: Option<&[f64]>, b: &LineBasis) -> Analysis {
    let signals = Displacements::new(x, y, RATE, 2.0).unwrap();
    analyze_record(
        &signals,
        b,
        &AnalysisSettings {
            window: Window::Rectangular,
            spectrum_max_hz: 100.0,
            lines_max_hz: 100.0,
            envelope: None,
        },
    )
}

#[test]
fn a_record_of_one_axis_reports_its_lines_on_that_axis() {
    let b = basis();
    // Only named lines: the fit's model holds the record exactly.
    let truth = [(b.rotor_hz, 5.0, 0.3), (2.0 * b.supply_hz, 1.0, 1.1)];
    let (x, y) = record(&truth, 0.0);
    let both = analyse_axes(Some(&x[..]), Some(&y[..]), &b);
    let y_only = analyse_axes(None, Some(&y[..]), &b);
    let x_only = analyse_axes(Some(&x[..]), None, &b);
    assert_eq!(both.axes, [Axis::X, Axis::Y]);
    assert_eq!(y_only.axes, [Axis::Y]);
    assert_eq!(x_only.axes, [Axis::X]);
    for (name, amplitude, phase) in [("fr", 5.0, 0.3), ("2fs", 1.0, 1.1)] {
        // y carries the lines at their amplitude, x at 0.6 of it, with the same phase.
        for (a, axis, scale) in [(&y_only, Axis::Y, 1.0), (&x_only, Axis::X, 0.6)] {
            let c = a.component(name).unwrap();
            let got = c.amplitude_um(axis).unwrap();
            assert!(
                (got / (scale * amplitude) - 1.0).abs() < 1e-6,
                "{name} {axis}: {got} µm"
            );
            let d = c.phase_deg(axis).unwrap().to_radians() - phase;
            assert!(d.abs() < 1e-6, "{name} {axis}: phase off by {d} rad");
            // The absent axis has nothing.
            let other = if axis == Axis::X { Axis::Y } else { Axis::X };
            assert!(c.amplitude_um(other).is_none() && c.phase_deg(other).is_none());
            // A line of one axis reads as that axis of the record of both.
            let pair = both.component(name).unwrap().amplitude_um(axis).unwrap();
            assert!(
                (got / pair - 1.0).abs() < 1e-12,
                "{name} {axis}: {got} vs {pair}"
            );
        }
    }
    // Response, residual and spectrum exist for the record's axes only.
    assert!(y_only.response.x.is_none() && x_only.response.y.is_none());
    assert!(y_only.quality.residual_rms_um.x.is_none());
    assert!(y_only.spectrum_of(Axis::X).is_none() && x_only.spectrum_of(Axis::Y).is_none());
    assert_eq!(
        y_only.spectrum_of(Axis::Y).unwrap(),
        both.spectrum_of(Axis::Y).unwrap()
    );
    // y's mean is 0 and its peak-to-peak twice the sum of the amplitudes (the lines line up
    // somewhere in 20 s only approximately, so within a few per cent).
    let r = y_only.response.y.unwrap();
    assert!(r.mean_um.abs() < 0.01, "mean {} µm", r.mean_um);
    assert!((r.pp_um / 12.0 - 1.0).abs() < 0.05, "p-p {} µm", r.pp_um);
}

#[test]
fn signals_that_cannot_be_analysed_are_refused() {
    let v = &[0.0; 64][..];
    let short = &[0.0; 63][..];
    let refused = |x: Option<&[f64]>, y: Option<&[f64]>, rate: f64, t0: f64, words: &[&str]| {
        let e = Displacements::new(x, y, rate, t0).unwrap_err();
        assert_eq!(e.kind(), motordyn::error::ErrorKind::BadInput, "{e}");
        let text = e.to_string();
        for w in words {
            assert!(text.contains(w), "{text} lacks {w}");
        }
    };
    refused(None, None, RATE, 0.0, &["neither x nor y"]);
    refused(
        Some(v),
        Some(short),
        RATE,
        0.0,
        &["64", "63", "equally long"],
    );
    refused(Some(&v[..1]), None, RATE, 0.0, &["1 samples", "at least 2"]);
    refused(None, Some(v), 0.0, 0.0, &["sample rate", "0 Hz"]);
    refused(None, Some(v), f64::NAN, 0.0, &["sample rate", "NaN"]);
    refused(None, Some(v), RATE, f64::INFINITY, &["first sample", "inf"]);
    let ok = Displacements::new(None, Some(v), RATE, 0.0).unwrap();
    assert_eq!((ok.axes(), ok.samples()), (vec![Axis::Y], 64));
}
