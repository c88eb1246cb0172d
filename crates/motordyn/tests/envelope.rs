//! Envelope analysis (docs/model.md §7.6) against closed forms: the squared envelope of an AM
//! signal, the spectral kurtosis of a tone and of Gaussian noise, and the kurtogram's band and the
//! envelope lines of a synthetic train of decaying resonance bursts.

use motordyn::analysis::envelope::{Band, RecordSpectrum};
use std::f64::consts::PI;

const RATE: f64 = 20_000.0;

/// Standard normal samples by Box-Muller from a seeded generator.
fn gaussian(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = fastrand::Rng::with_seed(seed);
    (0..n)
        .map(|_| {
            let (u, v) = (1.0 - rng.f64(), rng.f64());
            (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
        })
        .collect()
}

#[test]
fn squared_envelope_of_an_am_signal_has_its_closed_form_lines() {
    // x = (1 + m cos ω_m t) cos ω_c t: |z|² = (1 + m cos ω_m t)², whose lines are 2m at f_m and
    // m²/2 at 2 f_m. Both frequencies sit on bins, so the FFT is exact.
    let n = 20_000;
    let (fc, fm, m) = (3000.0, 97.0, 0.4);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / RATE;
            (1.0 + m * (2.0 * PI * fm * t).cos()) * (2.0 * PI * fc * t).cos()
        })
        .collect();
    let spectrum = RecordSpectrum::of(&x, RATE);
    let band = Band {
        lo_hz: 2500.0,
        hi_hz: 3500.0,
    };
    let ses = spectrum.squared_envelope_spectrum(band).unwrap();
    let at = |hz: f64| ses.amplitude[(hz / spectrum.bin_hz()).round() as usize];
    assert!((at(fm) - 2.0 * m).abs() < 1e-9, "{}", at(fm));
    assert!(
        (at(2.0 * fm) - m * m / 2.0).abs() < 1e-9,
        "{}",
        at(2.0 * fm)
    );
    assert!((ses.mean_squared_envelope - (1.0 + m * m / 2.0)).abs() < 1e-9);
    // Nothing else: the largest other bin is round-off.
    let other = ses
        .frequency_hz
        .iter()
        .zip(&ses.amplitude)
        .filter(|(f, _)| (**f - fm).abs() > 0.5 && (**f - 2.0 * fm).abs() > 0.5)
        .map(|(_, a)| *a)
        .fold(0.0, f64::max);
    assert!(other < 1e-9, "{other}");
    // The fault-line reader finds both, far above the floor, and nothing at 3 f_m.
    let lines = ses.fault_lines(fm, 3, 0.0);
    assert_eq!(lines.len(), 3);
    assert!((lines[0].hz - fm).abs() < 1e-9 && lines[0].snr_db > 100.0);
    assert!((lines[1].hz - 2.0 * fm).abs() < 1e-9);
    assert!(lines[2].amplitude < 1e-9);
}

#[test]
fn spectral_kurtosis_of_a_tone_and_of_gaussian_noise() {
    let n = 80_000; // 0.25 Hz bins: the tone sits on one
    let tone: Vec<f64> = (0..n)
        .map(|i| (2.0 * PI * 1000.0 * i as f64 / RATE).cos())
        .collect();
    let band = Band {
        lo_hz: 500.0,
        hi_hz: 1500.0,
    };
    // A steady tone has a constant envelope: ⟨|z|⁴⟩/⟨|z|²⟩² = 1.
    let k_tone = RecordSpectrum::of(&tone, RATE).kurtosis(band).unwrap();
    assert!((k_tone + 1.0).abs() < 1e-9, "{k_tone}");
    // Circular complex Gaussian: ⟨|z|⁴⟩ = 2⟨|z|²⟩², so 0, within the estimate's scatter
    // (about 2/√(samples in the band) ≈ 0.03 here).
    let noise = RecordSpectrum::of(&gaussian(n, 7), RATE);
    for band in [
        band,
        Band {
            lo_hz: 0.0,
            hi_hz: 10_000.0,
        },
    ] {
        let k = noise.kurtosis(band).unwrap();
        assert!(k.abs() < 0.15, "{band:?}: {k}");
    }
}

#[test]
fn kurtogram_finds_the_resonance_of_an_impulse_train_and_its_envelope_lines() {
    // Bursts ringing at 3.2 kHz (decay 600 /s) repeat at 87 Hz, in white noise of 0.3 the
    // bursts' peak: the model of a localized fault exciting a structural resonance.
    let n = 40_000;
    let (f_res, f_fault) = (3200.0, 87.0);
    let noise = gaussian(n, 11);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / RATE;
            let since = t % (1.0 / f_fault);
            (-600.0 * since).exp() * (2.0 * PI * f_res * since).sin() + 0.3 * noise[i]
        })
        .collect();
    let spectrum = RecordSpectrum::of(&x, RATE);
    let kurtogram = spectrum.kurtogram(6, 4.0 * f_fault).unwrap();
    let band = kurtogram.band;
    assert!(
        band.lo_hz <= f_res && f_res <= band.hi_hz,
        "best band {band:?} misses the resonance"
    );
    assert!(kurtogram.kurtosis > 1.0, "{}", kurtogram.kurtosis);
    // Levels 0-4: level 5's bands (312.5 Hz) are narrower than the 348 Hz asked for.
    assert_eq!(kurtogram.levels.len(), 5);
    // The envelope spectrum of that band shows the repetition rate and its harmonics.
    let ses = spectrum.squared_envelope_spectrum(band).unwrap();
    let lines = ses.fault_lines(f_fault, 3, 0.0);
    assert_eq!(lines.len(), 3);
    for line in &lines {
        let expect = line.harmonic as f64 * f_fault;
        assert!((line.hz - expect).abs() <= spectrum.bin_hz(), "{line:?}");
        assert!(line.snr_db > 12.0, "{line:?}");
    }
    // Noise alone shows no line there.
    let quiet = RecordSpectrum::of(&noise, RATE)
        .squared_envelope_spectrum(band)
        .unwrap()
        .fault_lines(f_fault, 1, 0.0);
    assert!(quiet[0].snr_db < 12.0, "{:?}", quiet[0]);
}

#[test]
fn degenerate_bands_give_none_not_a_panic() {
    let x = vec![1.0; 64];
    let s = RecordSpectrum::of(&x, RATE);
    for band in [
        Band {
            lo_hz: 100.0,
            hi_hz: 100.0,
        },
        Band {
            lo_hz: 20_000.0,
            hi_hz: 30_000.0,
        },
        Band {
            lo_hz: f64::NAN,
            hi_hz: 1000.0,
        },
    ] {
        assert!(s.squared_envelope_spectrum(band).is_none(), "{band:?}");
    }
    // A constant record has no energy in any band.
    assert!(s
        .kurtosis(Band {
            lo_hz: 0.0,
            hi_hz: 10_000.0
        })
        .is_none());
    assert!(RecordSpectrum::of(&[], RATE).kurtogram(3, 0.0).is_none());
}

#[test]
fn a_given_band_is_judged_by_the_record_s_own_bins() {
    use motordyn::analysis::record::EnvelopeRequest;
    use motordyn::analysis::summary::FaultFrequencies;
    // A rate a hair below 2049 Hz, as a time column written to ten digits gives it.
    let (rate, n) = (2049.0 * (1.0 - 1e-10), 40_000_usize);
    let bin = rate / n as f64;
    let request = |lo_hz: f64, hi_hz: f64| {
        EnvelopeRequest::new(
            FaultFrequencies::default(),
            20.0,
            Some(Band { lo_hz, hi_hz }),
            rate,
            n,
        )
    };
    // No bin lies between the nominal Nyquist frequency 1024.5 Hz and the record's: a band
    // ending there holds the record's last bin, n/2, and is the band up to its Nyquist frequency.
    let nominal = Band {
        lo_hz: 768.375,
        hi_hz: 1024.5,
    };
    assert_eq!(nominal.bins(rate, n).map(|b| b.1), Some(n / 2));
    assert!(request(nominal.lo_hz, nominal.hi_hz).is_ok());
    // A whole bin past the Nyquist frequency is beyond it.
    let beyond = request(768.375, 0.5 * rate + bin).unwrap_err().to_string();
    assert!(beyond.contains("Nyquist"), "{beyond}");
    // A band narrower than the bins' spacing holds at most one of them, and no envelope.
    let narrow = request(100.0 + 0.25 * bin, 100.0 + 0.75 * bin)
        .unwrap_err()
        .to_string();
    assert!(narrow.contains("analysis.envelope_band_lo_hz"), "{narrow}");
    assert!(request(100.0, 100.0 + 2.0 * bin).is_ok());
}
