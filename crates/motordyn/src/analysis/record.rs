//! The analysis of one displacement record (docs/model.md §7), simulated or measured alike: the
//! joint fit of the named lines and of the identified ones (§7.1, §7.2), the peaks no combination
//! names, the response statistics (§7.4), the fit's quality and the amplitude spectrum (§7.3).
//! Signals are given by axis, and every per-signal list of the result takes them in the order
//! x, y.

use serde::Serialize;

use crate::analysis::diagnosis::{envelope_analysis, EnvelopeAnalysis};
use crate::analysis::envelope::Band;
use crate::analysis::lines::{fit_with_lines, Line, LineBasis, LineFit, Peak};
use crate::analysis::{amplitude_spectrum, Axis, JointFit, PerAxis, SignalStats, Spectrum};
use crate::config::Window;
use crate::error::{number, Error};
use crate::model::bearing::FaultFrequencies;

/// Fewest samples a record must hold to be analysed.
pub const MIN_SAMPLES: usize = 2;

/// The displacement signals of one record by axis, in metres, sampled together at a constant
/// rate: x, y or both.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Displacements<'a> {
    x: Option<&'a [f64]>,
    y: Option<&'a [f64]>,
    sample_rate_hz: f64,
    start_time_s: f64,
}

impl<'a> Displacements<'a> {
    /// The signals `x` and `y` (either may be absent, not both; equally long, at least
    /// [`MIN_SAMPLES`]), sampled at `sample_rate_hz` (positive) from `start_time_s` (finite).
    pub fn new(
        x: Option<&'a [f64]>,
        y: Option<&'a [f64]>,
        sample_rate_hz: f64,
        start_time_s: f64,
    ) -> Result<Self, Error> {
        let refuse = |message: String| Err(Error::Analysis { message });
        let n = match (x, y) {
            (None, None) => return refuse("neither x nor y is given".into()),
            (Some(x), Some(y)) if x.len() != y.len() => {
                return refuse(format!(
                    "x has {} samples and y {}: the signals must be equally long",
                    x.len(),
                    y.len()
                ))
            }
            (Some(s), _) | (None, Some(s)) => s.len(),
        };
        if n < MIN_SAMPLES {
            return refuse(format!("{n} samples; at least {MIN_SAMPLES} are needed"));
        }
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return refuse(format!(
                "the sample rate {} Hz must be positive and finite",
                number(sample_rate_hz)
            ));
        }
        if !start_time_s.is_finite() {
            return refuse(format!(
                "the first sample's time {} s must be finite",
                number(start_time_s)
            ));
        }
        Ok(Displacements {
            x,
            y,
            sample_rate_hz,
            start_time_s,
        })
    }

    /// The signal of `axis`, if the record has it.
    pub fn get(&self, axis: Axis) -> Option<&'a [f64]> {
        match axis {
            Axis::X => self.x,
            Axis::Y => self.y,
        }
    }

    /// The axes the record has, x before y.
    pub fn axes(&self) -> Vec<Axis> {
        Axis::BOTH
            .into_iter()
            .filter(|&a| self.get(a).is_some())
            .collect()
    }

    /// The signals the record has, in the order of [`Displacements::axes`].
    pub fn signals(&self) -> Vec<&'a [f64]> {
        [self.x, self.y].into_iter().flatten().collect()
    }

    /// Samples per signal.
    pub fn samples(&self) -> usize {
        self.x.or(self.y).map_or(0, <[f64]>::len)
    }

    /// The sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Time of the first sample, s.
    pub fn start_time_s(&self) -> f64 {
        self.start_time_s
    }
}

/// What the analysis reports beyond the fit: the spectrum's window and band, and the band of the
/// line search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AnalysisSettings {
    /// The window of the amplitude spectrum (§7.3).
    pub window: Window,
    /// The amplitude spectrum's upper frequency, Hz.
    pub spectrum_max_hz: f64,
    /// The upper frequency of the peaks that are identified and fitted (§7.2), Hz.
    pub lines_max_hz: f64,
    /// The envelope analysis at the bearing's fault frequencies (§7.6), if wanted.
    pub envelope: Option<EnvelopeRequest>,
}

/// What the envelope analysis of a record needs: the fault frequencies at its rotor frequency,
/// and the band (`None`: the kurtogram's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnvelopeRequest {
    /// The fault frequencies, Hz.
    pub faults: FaultFrequencies,
    /// The rotor frequency f_r, Hz.
    pub rotor_hz: f64,
    /// The given band, or `None`.
    pub band: Option<Band>,
}

impl EnvelopeRequest {
    /// The request for `faults` at `rotor_hz` in `band`, for a record of `samples` at
    /// `sample_rate_hz`: a given band must hold at least two of the record's bins and end at
    /// its Nyquist frequency at most. An edge less than half a bin past the Nyquist frequency
    /// selects the same bins as one on it, so it passes: a measured record's rate comes from
    /// its time column, whose rounding moves its Nyquist frequency by a hair.
    pub fn new(
        faults: FaultFrequencies,
        rotor_hz: f64,
        band: Option<Band>,
        sample_rate_hz: f64,
        samples: usize,
    ) -> Result<Self, Error> {
        if let Some(b) = band {
            let keys = "analysis.envelope_band_lo_hz, analysis.envelope_band_hi_hz";
            let nyquist_hz = 0.5 * sample_rate_hz;
            let bin_hz = sample_rate_hz / samples.max(1) as f64;
            if b.hi_hz > nyquist_hz + 0.5 * bin_hz {
                return Err(Error::Analysis {
                    message: format!(
                        "the envelope band {}-{} Hz ({keys}) reaches beyond the Nyquist \
                         frequency {} Hz of the record",
                        number(b.lo_hz),
                        number(b.hi_hz),
                        number(nyquist_hz)
                    ),
                });
            }
            if b.bins(sample_rate_hz, samples).is_none() {
                return Err(Error::Analysis {
                    message: format!(
                        "the envelope band {}-{} Hz ({keys}) holds fewer than two of the \
                         record's bins, {} Hz apart: widen it",
                        number(b.lo_hz),
                        number(b.hi_hz),
                        number(bin_hz)
                    ),
                });
            }
        }
        Ok(EnvelopeRequest {
            faults,
            rotor_hz,
            band,
        })
    }
}

/// Statistics of one absolute displacement signal, static offset included (§7.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResponseStatistics {
    /// Mean, in µm.
    pub mean_um: f64,
    /// Peak-to-peak, in µm.
    pub pp_um: f64,
    /// Largest magnitude, in µm.
    pub max_abs_um: f64,
}

impl ResponseStatistics {
    fn of(signal: &[f64]) -> Self {
        let s = SignalStats::of(signal);
        ResponseStatistics {
            mean_um: s.mean * 1e6,
            pp_um: s.peak_to_peak() * 1e6,
            max_abs_um: s.max_abs() * 1e6,
        }
    }
}

/// Quality of the joint fit (§7.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FitQuality {
    /// Condition number σ_max/σ_min of the design (above
    /// [`crate::analysis::BARELY_SEPARABLE_CONDITION`] the named lines are ill-determined).
    pub condition_number: f64,
    /// RMS of what the fit leaves, per axis, in µm.
    pub residual_rms_um: PerAxis<f64>,
}

/// The analysis of one record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    /// The record's axes, x before y: the order of the per-signal lists of `fit` and `spectrum`.
    pub axes: Vec<Axis>,
    /// The joint fit, its components the named set (phasors in metres).
    pub fit: JointFit,
    /// The named lines of §7.1, in list order.
    pub components: Vec<Line>,
    /// The identified lines beyond the named set (§7.2), by frequency.
    pub lines: Vec<Line>,
    /// Peaks above the threshold that no combination names, by frequency.
    pub unidentified: Vec<Peak>,
    /// Mean, peak-to-peak and largest magnitude per axis.
    pub response: PerAxis<ResponseStatistics>,
    /// Condition number and residual of the fit.
    pub quality: FitQuality,
    /// The amplitude spectrum (§7.3), in metres, one amplitude list per axis of `axes`.
    pub spectrum: Spectrum,
    /// The envelope analysis of y (x when the record has no y) at the fault frequencies, when
    /// asked for and the band holds two bins.
    pub envelope: Option<EnvelopeAnalysis>,
}

impl Analysis {
    /// The spectrum's amplitudes of `axis`, in metres, if the record has it.
    pub fn spectrum_of(&self, axis: Axis) -> Option<&[f64]> {
        let i = self.axes.iter().position(|&a| a == axis)?;
        self.spectrum.amplitudes.get(i).map(Vec::as_slice)
    }

    /// The named line of that name.
    pub fn component(&self, name: &str) -> Option<&Line> {
        self.components.iter().find(|c| c.name == name)
    }

    /// The identified line of that name.
    pub fn line(&self, name: &str) -> Option<&Line> {
        self.lines.iter().find(|l| l.name == name)
    }
}

/// Analyse a record (§7): find, name and fit its lines on `basis` up to
/// `settings.lines_max_hz` jointly with the named set, take its response statistics, and its
/// amplitude spectrum up to `settings.spectrum_max_hz`.
pub fn analyze_record(
    signals: &Displacements<'_>,
    basis: &LineBasis,
    settings: &AnalysisSettings,
) -> Analysis {
    let axes = signals.axes();
    let list = signals.signals();
    let rate = signals.sample_rate_hz();
    let LineFit {
        fit,
        lines,
        unidentified,
    } = fit_with_lines(
        &list,
        &axes,
        rate,
        signals.start_time_s(),
        basis,
        settings.lines_max_hz,
    );
    let spectrum = amplitude_spectrum(&list, rate, settings.window, settings.spectrum_max_hz);
    let components = fit
        .components
        .iter()
        .map(|c| Line::of_component(c, &axes))
        .collect();
    let envelope = settings.envelope.and_then(|r| {
        let axis = *axes.last()?;
        let signal = signals.get(axis)?;
        envelope_analysis(signal, rate, axis, &r.faults, r.rotor_hz, r.band)
    });
    let quality = FitQuality {
        condition_number: fit.condition_number,
        residual_rms_um: PerAxis::from_axes(&axes, fit.residual_rms.iter().map(|r| r * 1e6)),
    };
    Analysis {
        response: PerAxis::from_axes(&axes, list.iter().map(|s| ResponseStatistics::of(s))),
        axes,
        fit,
        components,
        lines,
        unidentified,
        quality,
        spectrum,
        envelope,
    }
}
