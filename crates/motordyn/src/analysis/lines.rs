//! Line identification (docs/model.md §7): every spectral peak up to the analysis band, named as
//! the simplest integer combination a·fr + b·fs + c·fvc + d·fc, then fitted jointly with the
//! named set so that it no longer leaks into the named lines.
//!
//! - **Peaks** come from a 4-term Blackman-Harris spectrum (sidelobes −92 dB), so that the
//!   leakage of a large line never reads as a line of its own. A peak counts when it exceeds
//!   max(1e-4 µm, 1e-3 × the largest line, 5 × the local noise floor), the floor being the median
//!   amplitude over ±64 bins. Peaks within 2 bins of a named line belong to it.
//! - **Names.** The coefficients are bounded (|a| ≤ 6, |b| ≤ 8, |c| ≤ 3, |d| ≤ 3) and the
//!   simplest combination within half a bin of the peak wins: the smallest |a|+|b|+|c|+|d| (at
//!   most 6), then the fewest base frequencies, then the nearest. The name lists the positive
//!   terms first, each group in the order fvc, fs, fr, fc: `4fs`, `fvc-2fs`, `3fr`, `fvc+2fs`.
//!   The ten named lines of §7 keep their names and are never identified again.
//!
//! Every line, named or identified, simulated or measured, is reported as one [`Line`]; a peak no
//! combination names as a [`Peak`].

use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::analysis::{
    joint_fit_many, median, named_frequencies, Axis, ComponentFit, FitStatus, JointFit,
    NamedFrequency,
};

/// The base frequencies lines are combinations of, Hz, and the pole pairs that decide which
/// named lines exist (§7.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LineBasis {
    /// Rotor frequency f_r.
    pub rotor_hz: f64,
    /// Supply frequency f_s.
    pub supply_hz: f64,
    /// Ball-pass frequency f_vc.
    pub ball_pass_hz: f64,
    /// Cage frequency f_c.
    pub cage_hz: f64,
    /// Pole pairs p (the pull's sidebands 2fs-fr and 3fr-2fs are named for p = 1 only).
    pub pole_pairs: u32,
}

impl LineBasis {
    /// The named lines of §7.1 on this basis, in list order.
    pub fn named(&self) -> Vec<NamedFrequency> {
        named_frequencies(
            self.rotor_hz,
            self.supply_hz,
            self.cage_hz,
            self.ball_pass_hz,
            self.pole_pairs,
        )
    }
}

/// One spectral line of a record: a named component of the joint fit (§7.1), an identified line
/// beyond the named set (§7.2), simulated or measured. Amplitudes are in µm and phases are cosine
/// phases in degrees (the angle of the phasor X of Re(X e^{i2πft}), t the absolute time); an axis
/// the record does not have, or a line the record cannot resolve, has none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// The line's name: `fr`, `2fs`, … for a named one, the combination's for an identified one
    /// (`4fs`, `fvc-2fs`).
    pub name: String,
    /// Frequency, in Hz.
    pub hz: f64,
    /// The integer coefficients (a, b, c, d) of an identified line; `None` for a named one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub combination: Option<Combination>,
    /// Amplitude in x, in µm.
    pub x_um: Option<f64>,
    /// Amplitude in y, in µm.
    pub y_um: Option<f64>,
    /// Cosine phase in x, in degrees.
    pub x_phase_deg: Option<f64>,
    /// Cosine phase in y, in degrees.
    pub y_phase_deg: Option<f64>,
    /// The name whose column this one shares, when the two are too close to resolve (it then
    /// repeats that line's amplitudes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub merged_into: Option<String>,
    /// Why the line cannot be resolved, when it cannot.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub excluded: Option<String>,
}

impl Line {
    /// The line of one fitted column: `phasors` one per signal of `axes` (in metres), `None`
    /// when the line is excluded.
    fn of_phasors(
        name: String,
        hz: f64,
        combination: Option<Combination>,
        phasors: Option<&[Complex64]>,
        axes: &[Axis],
    ) -> Self {
        let on = |axis: Axis| {
            let i = axes.iter().position(|&a| a == axis)?;
            phasors.map(|p| p[i])
        };
        let (x, y) = (on(Axis::X), on(Axis::Y));
        Line {
            name,
            hz,
            combination,
            x_um: x.map(|p| p.norm() * 1e6),
            y_um: y.map(|p| p.norm() * 1e6),
            x_phase_deg: x.map(|p| p.arg().to_degrees()),
            y_phase_deg: y.map(|p| p.arg().to_degrees()),
            merged_into: None,
            excluded: None,
        }
    }

    /// The line of a named component of the joint fit, its signals those of `axes`.
    pub(crate) fn of_component(c: &ComponentFit, axes: &[Axis]) -> Self {
        Line {
            merged_into: match c.status {
                FitStatus::MergedInto(n) => Some(n.to_string()),
                _ => None,
            },
            excluded: match &c.status {
                FitStatus::Excluded(why) => Some(why.clone()),
                _ => None,
            },
            ..Line::of_phasors(c.name.to_string(), c.hz, None, c.phasors.as_deref(), axes)
        }
    }

    /// Amplitude on `axis`, in µm.
    pub fn amplitude_um(&self, axis: Axis) -> Option<f64> {
        match axis {
            Axis::X => self.x_um,
            Axis::Y => self.y_um,
        }
    }

    /// Cosine phase on `axis`, in degrees.
    pub fn phase_deg(&self, axis: Axis) -> Option<f64> {
        match axis {
            Axis::X => self.x_phase_deg,
            Axis::Y => self.y_phase_deg,
        }
    }

    /// Whether the line has a column of its own in the fit: neither merged into an earlier name
    /// nor excluded.
    pub fn is_fitted(&self) -> bool {
        self.merged_into.is_none() && self.excluded.is_none()
    }
}

/// A spectral peak above the threshold that no combination names (§7.2): its frequency and its
/// Blackman-Harris spectrum amplitudes, in µm; `None` for an axis the record does not have.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Peak {
    /// Peak frequency, in Hz, refined between bins by a parabola through the log amplitudes.
    pub hz: f64,
    /// Spectral amplitude in x, in µm.
    pub x_um: Option<f64>,
    /// Spectral amplitude in y, in µm.
    pub y_um: Option<f64>,
}

impl Peak {
    /// Spectral amplitude on `axis`, in µm.
    pub fn amplitude_um(&self, axis: Axis) -> Option<f64> {
        match axis {
            Axis::X => self.x_um,
            Axis::Y => self.y_um,
        }
    }
}

/// a·fr + b·fs + c·fvc + d·fc.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Combination {
    /// a, the multiple of f_r.
    pub fr: i32,
    /// b, the multiple of f_s.
    pub fs: i32,
    /// c, the multiple of f_vc.
    pub fvc: i32,
    /// d, the multiple of f_c.
    pub fc: i32,
}

impl Combination {
    /// The combination's frequency on the basis `b`, Hz.
    pub fn hz(&self, b: &LineBasis) -> f64 {
        self.fr as f64 * b.rotor_hz
            + self.fs as f64 * b.supply_hz
            + self.fvc as f64 * b.ball_pass_hz
            + self.fc as f64 * b.cage_hz
    }

    /// |a| + |b| + |c| + |d|.
    pub fn order(&self) -> i32 {
        self.fr.abs() + self.fs.abs() + self.fvc.abs() + self.fc.abs()
    }

    fn bases(&self) -> usize {
        [self.fr, self.fs, self.fvc, self.fc]
            .iter()
            .filter(|&&c| c != 0)
            .count()
    }

    /// The documented spelling: positive terms first, each group in the order fvc, fs, fr, fc.
    pub fn name(&self) -> String {
        let terms = [
            (self.fvc, "fvc"),
            (self.fs, "fs"),
            (self.fr, "fr"),
            (self.fc, "fc"),
        ];
        let mut out = String::new();
        for positive in [true, false] {
            for &(c, base) in terms
                .iter()
                .filter(|(c, _)| *c != 0 && (*c > 0) == positive)
            {
                if !out.is_empty() || c < 0 {
                    out.push(if c > 0 { '+' } else { '-' });
                }
                if c.abs() != 1 {
                    out.push_str(&c.abs().to_string());
                }
                out.push_str(base);
            }
        }
        out
    }
}

/// The largest |a|+|b|+|c|+|d| a name may have.
pub(crate) const MAX_ORDER: i32 = 6;
/// How far, in bins, a peak may sit from the combination it is named after.
pub(crate) const MATCH_BINS: f64 = 0.5;
/// Peaks this close to a named line (in bins) are that line.
pub(crate) const NAMED_GUARD_BINS: f64 = 2.0;
/// The absolute floor of the peak threshold, µm.
pub(crate) const FLOOR_UM: f64 = 1e-4;

/// A spectral peak as found: its frequency (interpolated between bins) and its amplitude per
/// signal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct SpectralPeak {
    /// Frequency, Hz, refined between bins by a parabola through the log amplitudes.
    pub hz: f64,
    /// Blackman-Harris amplitude at the peak's bin, per signal, in the signals' unit.
    pub amplitudes: Vec<f64>,
}

impl SpectralPeak {
    /// The reported peak, its signals those of `axes` (in metres).
    fn reported(&self, axes: &[Axis]) -> Peak {
        let on = |axis: Axis| {
            let i = axes.iter().position(|&a| a == axis)?;
            Some(self.amplitudes[i] * 1e6)
        };
        Peak {
            hz: self.hz,
            x_um: on(Axis::X),
            y_um: on(Axis::Y),
        }
    }
}

/// A peak with its name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct IdentifiedPeak {
    /// The combination's name, e.g. `fvc-2fs`.
    pub name: String,
    /// The integer coefficients.
    pub combination: Combination,
    /// The combination's frequency, which the joint fit uses.
    pub hz: f64,
    /// The peak's own frequency, Hz.
    pub peak_hz: f64,
    /// (peak − combination)/bin.
    pub offset_bins: f64,
}

/// The peaks beyond the named set: identified, and not.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub(crate) struct LineSearch {
    /// Peaks named by a combination, largest first.
    pub identified: Vec<IdentifiedPeak>,
    /// Peaks that no combination names.
    pub unidentified: Vec<SpectralPeak>,
}

/// 4-term Blackman-Harris window (Harris 1978, Proc. IEEE 66(1), table 1: −92 dB sidelobes):
/// its weight at sample i of n; its coherent gain is a₀.
const BLACKMAN_HARRIS: [f64; 4] = [0.35875, 0.48829, 0.14128, 0.01168];

fn blackman_harris(i: usize, n: usize) -> f64 {
    let a = BLACKMAN_HARRIS;
    let x = 2.0 * PI * i as f64 / n as f64;
    a[0] - a[1] * x.cos() + a[2] * (2.0 * x).cos() - a[3] * (3.0 * x).cos()
}

/// The peaks of `signals` (equal lengths, in metres) in (2 bins, `max_hz`], away from the named
/// lines, above the threshold of the module's documentation (its relative part taken from the
/// largest line of the spectrum).
pub(crate) fn find_peaks(
    signals: &[&[f64]],
    sample_rate: f64,
    max_hz: f64,
    named: &[NamedFrequency],
) -> Vec<SpectralPeak> {
    let n = signals.first().map_or(0, |s| s.len());
    if n < 16 {
        return Vec::new();
    }
    let spectrum = crate::analysis::windowed_spectrum(
        signals,
        sample_rate,
        |i| blackman_harris(i, n),
        BLACKMAN_HARRIS[0],
        max_hz,
    );
    let bin = sample_rate / n as f64;
    let bins = spectrum.frequency_hz.len();
    // The combined amplitude over the signals finds peaks that show in either.
    let combined: Vec<f64> = (0..bins)
        .map(|k| {
            spectrum
                .amplitudes
                .iter()
                .map(|a| a[k] * a[k])
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    let largest = combined.iter().skip(3).fold(0.0_f64, |m, &a| m.max(a));
    let mut peaks = Vec::new();
    for k in 3..bins.saturating_sub(1) {
        let a = combined[k];
        if !(a > combined[k - 1] && a >= combined[k + 1]) {
            continue;
        }
        let (lo, hi) = (k.saturating_sub(64).max(1), (k + 65).min(bins));
        let floor = median(combined[lo..hi].to_vec());
        let threshold = (FLOOR_UM * 1e-6).max(1e-3 * largest).max(5.0 * floor);
        if a <= threshold {
            continue;
        }
        // Parabola through the log amplitudes of the three bins: the peak between bins.
        let (l, c, r) = (
            combined[k - 1].max(1e-300).ln(),
            a.ln(),
            combined[k + 1].max(1e-300).ln(),
        );
        let curvature = l - 2.0 * c + r;
        let shift = if curvature < 0.0 {
            (0.5 * (l - r) / curvature).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        let hz = (k as f64 + shift) * bin;
        if named
            .iter()
            .any(|nf| (nf.hz - hz).abs() <= NAMED_GUARD_BINS * bin)
        {
            continue;
        }
        peaks.push(SpectralPeak {
            hz,
            amplitudes: spectrum.amplitudes.iter().map(|s| s[k]).collect(),
        });
    }
    peaks
}

/// Name each peak as the simplest combination within [`MATCH_BINS`] of it; a combination that
/// is a named line, or that names an earlier (larger) peak, is not taken again.
pub(crate) fn identify(
    peaks: &[SpectralPeak],
    basis: &LineBasis,
    bin_hz: f64,
    named: &[NamedFrequency],
) -> LineSearch {
    let mut candidates: Vec<Combination> = Vec::new();
    for fvc in -3..=3 {
        for fc in -3..=3 {
            for fs in -8..=8 {
                for fr in -6..=6 {
                    let c = Combination { fr, fs, fvc, fc };
                    if c.order() >= 1 && c.order() <= MAX_ORDER && c.hz(basis) > 0.0 {
                        candidates.push(c);
                    }
                }
            }
        }
    }
    candidates.retain(|c| {
        let hz = c.hz(basis);
        !named
            .iter()
            .any(|nf| (nf.hz - hz).abs() < 1e-9 * hz.max(1.0))
    });
    candidates.sort_by_key(|c| (c.order(), c.bases()));
    let mut order: Vec<usize> = (0..peaks.len()).collect();
    let size = |p: &SpectralPeak| p.amplitudes.iter().map(|a| a * a).sum::<f64>();
    order.sort_by(|&i, &j| size(&peaks[j]).total_cmp(&size(&peaks[i])));
    let mut search = LineSearch::default();
    for i in order {
        let peak = &peaks[i];
        let mut best: Option<(Combination, f64)> = None;
        for c in &candidates {
            if let Some((b, _)) = best {
                if (c.order(), c.bases()) > (b.order(), b.bases()) {
                    break; // the candidates are sorted: nothing simpler follows
                }
            }
            let offset = (peak.hz - c.hz(basis)) / bin_hz;
            let taken = search.identified.iter().any(|l| l.combination == *c);
            if offset.abs() <= MATCH_BINS
                && !taken
                && best.is_none_or(|(_, o)| offset.abs() < o.abs())
            {
                best = Some((*c, offset));
            }
        }
        match best {
            Some((combination, offset_bins)) => search.identified.push(IdentifiedPeak {
                name: combination.name(),
                combination,
                hz: combination.hz(basis),
                peak_hz: peak.hz,
                offset_bins,
            }),
            None => search.unidentified.push(peak.clone()),
        }
    }
    search.identified.sort_by(|a, b| a.hz.total_cmp(&b.hz));
    search.unidentified.sort_by(|a, b| a.hz.total_cmp(&b.hz));
    search
}

/// The joint fit of the named lines and the identified ones.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LineFit {
    /// The fit, its components the named set only.
    pub fit: JointFit,
    /// The identified lines that the fit resolved, by frequency.
    pub lines: Vec<Line>,
    /// Peaks that no combination names, by frequency.
    pub unidentified: Vec<Peak>,
}

/// Find and name the peaks of `signals` (those of `axes`, in metres) up to `max_hz`, then fit
/// them jointly with the named set.
pub(crate) fn fit_with_lines(
    signals: &[&[f64]],
    axes: &[Axis],
    sample_rate: f64,
    start_time: f64,
    basis: &LineBasis,
    max_hz: f64,
) -> LineFit {
    let named = basis.named();
    let n = signals.first().map_or(0, |s| s.len());
    let bin = sample_rate / n.max(1) as f64;
    let peaks = find_peaks(signals, sample_rate, max_hz, &named);
    let search = identify(&peaks, basis, bin, &named);
    let mut all = named.clone();
    all.extend(search.identified.iter().map(|l| NamedFrequency {
        name: "identified",
        hz: l.hz,
    }));
    let mut fit = joint_fit_many(signals, sample_rate, start_time, &all);
    let extra = fit.components.split_off(named.len());
    let lines = search
        .identified
        .into_iter()
        .zip(extra)
        .filter_map(|(line, c)| match (c.status, c.phasors) {
            (FitStatus::Fitted, Some(phasors)) => Some(Line::of_phasors(
                line.name,
                line.hz,
                Some(line.combination),
                Some(&phasors),
                axes,
            )),
            _ => None, // beyond the band, or the same column as another line
        })
        .collect();
    LineFit {
        fit,
        lines,
        unidentified: search
            .unidentified
            .iter()
            .map(|p| p.reported(axes))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_grammar() {
        let c = |fr, fs, fvc, fc| Combination { fr, fs, fvc, fc }.name();
        assert_eq!(c(0, 4, 0, 0), "4fs");
        assert_eq!(c(0, -2, 1, 0), "fvc-2fs");
        assert_eq!(c(3, 0, 0, 0), "3fr");
        assert_eq!(c(0, 2, 1, 0), "fvc+2fs");
        // The spellings of §7's named lines.
        assert_eq!(c(-1, 0, 1, 0), "fvc-fr");
        assert_eq!(c(1, 0, 1, 0), "fvc+fr");
        assert_eq!(c(-1, 2, 0, 0), "2fs-fr");
        assert_eq!(c(3, -2, 0, 0), "3fr-2fs");
        assert_eq!(c(0, 0, 2, 0), "2fvc");
        assert_eq!(c(0, 0, 0, 1), "fc");
        assert_eq!(c(-2, 0, 0, 3), "3fc-2fr");
    }
}
