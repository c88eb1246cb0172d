//! Envelope analysis for localized bearing faults (docs/model.md §7.6): a band chosen by
//! spectral kurtosis, the squared envelope of the record in that band, its spectrum, and the
//! lines at a fault frequency and its harmonics.
//!
//! The band-pass is an ideal (rectangular) filter applied to the record's FFT, so it is
//! zero-phase; the record is treated as periodic, as by every FFT. The band's bins, shifted to
//! baseband, give the complex envelope z(t) of the band directly (its analytic signal times
//! e^{-2πi f_lo t}), with |z| the Hilbert envelope. The squared envelope |z|² is analysed rather
//! than |z|: its spectrum is band-limited, so a record twice the band's bin count holds it
//! without aliasing, and it is the form Randall & Antoni recommend ("Rolling element bearing
//! diagnostics — a tutorial", MSSP 25, 2011, §3.3).

use num_complex::Complex64;
use realfft::RealFftPlanner;
use rustfft::FftPlanner;
use serde::Serialize;
use std::cell::RefCell;

use crate::analysis::median;

/// A frequency band, Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Band {
    /// Lower edge, Hz.
    pub lo_hz: f64,
    /// Upper edge, Hz.
    pub hi_hz: f64,
}

impl Band {
    /// The envelope band `[analysis]` gives, or `None` for the kurtogram's.
    pub fn given(analysis: &crate::config::AnalysisConfig) -> Option<Band> {
        Some(Band {
            lo_hz: analysis.envelope_band_lo_hz?,
            hi_hz: analysis.envelope_band_hi_hz?,
        })
    }

    /// Its width, Hz.
    pub fn width_hz(&self) -> f64 {
        self.hi_hz - self.lo_hz
    }

    /// Its centre, Hz.
    pub fn centre_hz(&self) -> f64 {
        0.5 * (self.lo_hz + self.hi_hz)
    }

    /// The FFT bins k_lo..=k_hi of a record of `samples` at `sample_rate_hz` that lie inside the
    /// band, without DC and at most the Nyquist bin; `None` when it holds fewer than two.
    pub fn bins(&self, sample_rate_hz: f64, samples: usize) -> Option<(usize, usize)> {
        if !(self.lo_hz.is_finite() && self.hi_hz.is_finite() && self.lo_hz >= 0.0) {
            return None;
        }
        let bin = sample_rate_hz / samples.max(1) as f64;
        let last = samples / 2;
        let lo = ((self.lo_hz / bin).ceil().max(1.0) as usize).min(last);
        let hi = ((self.hi_hz / bin).floor().max(0.0) as usize).min(last);
        (hi > lo).then_some((lo, hi))
    }
}

/// The one-sided FFT of a record, computed once and filtered into any number of bands.
pub struct RecordSpectrum {
    bins: Vec<Complex64>,
    samples: usize,
    sample_rate_hz: f64,
    /// The plans of the bands' transforms: the bands of one kurtogram level share their
    /// lengths, and planning a length costs more than one transform of it.
    planners: RefCell<Planners>,
}

struct Planners {
    complex: FftPlanner<f64>,
    real: RealFftPlanner<f64>,
}

impl Default for Planners {
    fn default() -> Self {
        Planners {
            complex: FftPlanner::new(),
            real: RealFftPlanner::new(),
        }
    }
}

impl Clone for RecordSpectrum {
    fn clone(&self) -> Self {
        RecordSpectrum {
            bins: self.bins.clone(),
            samples: self.samples,
            sample_rate_hz: self.sample_rate_hz,
            planners: RefCell::default(),
        }
    }
}

impl std::fmt::Debug for RecordSpectrum {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RecordSpectrum")
            .field("samples", &self.samples)
            .field("sample_rate_hz", &self.sample_rate_hz)
            .finish_non_exhaustive()
    }
}

impl RecordSpectrum {
    /// The FFT of the mean-removed `signal`, sampled at `sample_rate_hz`.
    pub fn of(signal: &[f64], sample_rate_hz: f64) -> Self {
        let n = signal.len();
        let mean = signal.iter().sum::<f64>() / n.max(1) as f64;
        let mut planners = Planners::default();
        let fft = planners.real.plan_fft_forward(n);
        let mut input: Vec<f64> = signal.iter().map(|v| v - mean).collect();
        let mut bins = fft.make_output_vec();
        if n > 0 {
            fft.process(&mut input, &mut bins)
                .expect("buffers come from the plan");
        }
        RecordSpectrum {
            bins,
            samples: n,
            sample_rate_hz,
            planners: RefCell::new(planners),
        }
    }

    /// The bin spacing 1/T, Hz.
    pub fn bin_hz(&self) -> f64 {
        self.sample_rate_hz / self.samples.max(1) as f64
    }

    /// The Nyquist frequency, Hz.
    pub fn nyquist_hz(&self) -> f64 {
        0.5 * self.sample_rate_hz
    }

    /// Bins k_lo..=k_hi inside `band`, without DC; `None` when the band holds fewer than two.
    fn band_bins(&self, band: Band) -> Option<(usize, usize)> {
        band.bins(self.sample_rate_hz, self.samples)
    }

    /// The complex envelope of the band, sampled at 2m points over the record (m: the band's
    /// bin count): z_l = (2/N) Σ_j X_{k_lo + j} e^{2πi j l / 2m}, so that |z| is the envelope of
    /// the band-passed record at t_l = l T / 2m.
    fn complex_envelope(&self, band: Band) -> Option<Vec<Complex64>> {
        let (lo, hi) = self.band_bins(band)?;
        let m = hi - lo + 1;
        let len = 2 * m;
        let scale = 2.0 / self.samples as f64;
        let mut z = vec![Complex64::new(0.0, 0.0); len];
        for (dst, x) in z.iter_mut().zip(&self.bins[lo..=hi]) {
            *dst = x * scale;
        }
        // A bin at Nyquist of an even record is its own mirror: it carries half the weight.
        if self.samples.is_multiple_of(2) && hi == self.samples / 2 {
            z[m - 1] *= 0.5;
        }
        let fft = self.planners.borrow_mut().complex.plan_fft_inverse(len);
        fft.process(&mut z);
        Some(z)
    }

    /// The spectral kurtosis of the band: ⟨|z|⁴⟩/⟨|z|²⟩² - 2, which is 0 for Gaussian noise, -1
    /// for a steady tone and large for a train of impulses (Antoni, "The spectral kurtosis: a
    /// useful tool for characterising non-stationary signals", MSSP 20, 2006). `None` for a band
    /// without two bins or without energy.
    pub fn kurtosis(&self, band: Band) -> Option<f64> {
        let z = self.complex_envelope(band)?;
        let (m2, m4) = z.iter().fold((0.0, 0.0), |(a, b), c| {
            let p = c.norm_sqr();
            (a + p, b + p * p)
        });
        let n = z.len() as f64;
        let (m2, m4) = (m2 / n, m4 / n);
        (m2 > 0.0).then(|| m4 / (m2 * m2) - 2.0)
    }

    /// The amplitude spectrum of the squared envelope of the band (its mean removed), in the
    /// signal's unit squared, on the record's own bin spacing; `None` for a band without two bins.
    pub fn squared_envelope_spectrum(&self, band: Band) -> Option<EnvelopeSpectrum> {
        let z = self.complex_envelope(band)?;
        let len = z.len();
        let squared: Vec<f64> = z.iter().map(|c| c.norm_sqr()).collect();
        let mean = squared.iter().sum::<f64>() / len as f64;
        let fft = self.planners.borrow_mut().real.plan_fft_forward(len);
        let mut input: Vec<f64> = squared.iter().map(|v| v - mean).collect();
        let mut output = fft.make_output_vec();
        fft.process(&mut input, &mut output)
            .expect("buffers come from the plan");
        let bin = self.bin_hz();
        // |z|² spans bins -(m-1)..=(m-1): the last bin of the 2m-point spectrum is its edge.
        let amplitude: Vec<f64> = output
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let one_sided = if k == 0 || k == len / 2 { 1.0 } else { 2.0 };
                c.norm() * one_sided / len as f64
            })
            .collect();
        Some(EnvelopeSpectrum {
            band,
            frequency_hz: (0..amplitude.len()).map(|k| k as f64 * bin).collect(),
            amplitude,
            mean_squared_envelope: mean,
        })
    }

    /// The kurtogram over a dyadic tree of bands: level k splits [0, f_N] into 2^k equal bands
    /// (k = 0..=`max_level`), each scored by its spectral kurtosis. This is the binary tree of
    /// Antoni's fast kurtogram ("Fast computation of the kurtogram for the detection of transient
    /// faults", MSSP 21, 2007) without its intermediate 1/3 levels, each band filtered exactly by
    /// its FFT bins rather than by the quasi-analytic FIR bank. Bands narrower than
    /// `min_width_hz` are left out: the envelope of a narrower band cannot hold the fault lines
    /// wanted. `None` when no band qualifies.
    pub fn kurtogram(&self, max_level: u32, min_width_hz: f64) -> Option<Kurtogram> {
        let mut levels = Vec::new();
        let mut best: Option<(Band, f64)> = None;
        for (level, tree) in self.band_tree(max_level, min_width_hz) {
            let bands: Vec<(Band, f64)> = tree
                .into_iter()
                .filter_map(|band| self.kurtosis(band).map(|k| (band, k)))
                .collect();
            for &(band, k) in &bands {
                // Ties go to the wider band, found first.
                if best.is_none_or(|(_, b)| k > b) {
                    best = Some((band, k));
                }
            }
            levels.push(KurtogramLevel { level, bands });
        }
        let (band, kurtosis) = best?;
        Some(Kurtogram {
            levels,
            band,
            kurtosis,
        })
    }
}

impl RecordSpectrum {
    /// The dyadic tree of bands: level k (0..=`max_level`, at most 16) splits [0, f_N] into 2^k
    /// equal bands; levels whose bands are narrower than `min_width_hz` are left out.
    pub fn band_tree(&self, max_level: u32, min_width_hz: f64) -> Vec<(u32, Vec<Band>)> {
        let nyquist = self.nyquist_hz();
        (0..=max_level.min(16))
            .map(|level| (level, nyquist / f64::from(1_u32 << level)))
            .take_while(|&(_, width)| width >= min_width_hz)
            .map(|(level, width)| {
                let bands = (0..1_u32 << level)
                    .map(|i| Band {
                        lo_hz: f64::from(i) * width,
                        hi_hz: f64::from(i + 1) * width,
                    })
                    .collect();
                (level, bands)
            })
            .collect()
    }
}

/// One level of a [`Kurtogram`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KurtogramLevel {
    /// k: the level splits [0, f_N] into 2^k bands.
    pub level: u32,
    /// Each band with its spectral kurtosis.
    pub bands: Vec<(Band, f64)>,
}

/// The spectral kurtosis of a tree of bands, and the band that maximises it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Kurtogram {
    /// The levels, widest bands first.
    pub levels: Vec<KurtogramLevel>,
    /// The band of the largest kurtosis.
    pub band: Band,
    /// Its kurtosis.
    pub kurtosis: f64,
}

/// The spectrum of a band's squared envelope.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeSpectrum {
    /// The band the record was filtered to.
    pub band: Band,
    /// Bin frequencies, Hz, from 0.
    pub frequency_hz: Vec<f64>,
    /// Amplitudes, in the signal's unit squared.
    pub amplitude: Vec<f64>,
    /// The mean of the squared envelope, in the signal's unit squared.
    pub mean_squared_envelope: f64,
}

/// A line of the squared-envelope spectrum at a harmonic of a fault frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FaultLine {
    /// h: the line sits at h times the fault frequency.
    pub harmonic: u32,
    /// The largest bin within the search window, Hz.
    pub hz: f64,
    /// Its amplitude, in the signal's unit squared.
    pub amplitude: f64,
    /// 20 log10 of the amplitude over the median of the bins around it (the lines' own
    /// neighbourhoods excluded), dB.
    pub snr_db: f64,
}

impl EnvelopeSpectrum {
    /// The bins around `hz` within ±`half_width_hz`, as an index range.
    fn window(&self, hz: f64, half_width_hz: f64) -> std::ops::Range<usize> {
        let bin = self.frequency_hz.get(1).copied().unwrap_or(1.0);
        let n = self.amplitude.len();
        let lo = ((hz - half_width_hz) / bin).floor().max(1.0) as usize;
        let hi = (((hz + half_width_hz) / bin).ceil() as usize + 1).min(n);
        lo.min(hi)..hi
    }

    /// The largest amplitude within ±`search_hz` (at least one bin) of `hz`; 0 beyond the
    /// spectrum.
    pub fn largest_near(&self, hz: f64, search_hz: f64) -> f64 {
        let bin = self.frequency_hz.get(1).copied().unwrap_or(1.0);
        self.window(hz, search_hz.max(bin))
            .map(|k| self.amplitude[k])
            .fold(0.0, f64::max)
    }

    /// The lines at h × `fault_hz`, h = 1..=`harmonics`, each the largest bin within ±`search_hz`
    /// (at least one bin: rolling elements slip, so a measured line may sit a little off). The
    /// noise level of each is the median of the bins within 20 bins, those within 3 bins of
    /// any harmonic excluded. Lines beyond the spectrum are left out.
    pub fn fault_lines(&self, fault_hz: f64, harmonics: u32, search_hz: f64) -> Vec<FaultLine> {
        let centres: Vec<f64> = (1..=harmonics).map(|h| h as f64 * fault_hz).collect();
        (1..=harmonics)
            .filter_map(|h| self.line_at(h, h as f64 * fault_hz, search_hz, &centres))
            .collect()
    }

    /// The line nearest `hz`: the largest bin within ±`search_hz` (at least one bin), its SNR
    /// against the median of the bins within 20 bins, those within 3 bins of any of `lines`
    /// excluded. `None` beyond the spectrum.
    pub fn line_at(
        &self,
        harmonic: u32,
        hz: f64,
        search_hz: f64,
        lines: &[f64],
    ) -> Option<FaultLine> {
        let bin = self.frequency_hz.get(1).copied().unwrap_or(1.0);
        let search = search_hz.max(bin);
        let last = *self.frequency_hz.last()?;
        if !(hz > 0.0 && hz + search <= last) {
            return None;
        }
        let range = self.window(hz, search);
        let k = range
            .clone()
            .max_by(|&a, &b| self.amplitude[a].total_cmp(&self.amplitude[b]))?;
        let around: Vec<f64> = self
            .window(hz, 20.0 * bin)
            .filter(|&j| {
                let f = self.frequency_hz[j];
                (f - hz).abs() > 3.0 * bin + search
                    && lines.iter().all(|c| (f - c).abs() > 3.0 * bin + search)
            })
            .map(|j| self.amplitude[j])
            .collect();
        let noise = median(around);
        let amplitude = self.amplitude[k];
        Some(FaultLine {
            harmonic,
            hz: self.frequency_hz[k],
            amplitude,
            snr_db: if noise > 0.0 {
                20.0 * (amplitude / noise).log10()
            } else {
                f64::INFINITY
            },
        })
    }
}
