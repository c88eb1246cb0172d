//! Envelope analysis of a displacement record at its fault frequencies, and the diagnosis of
//! its bearing from it (docs/model.md §7.6, §7.7): the band of the largest spectral kurtosis
//! (or a given one), the squared-envelope spectrum there, the lines at each fault frequency
//! and its harmonics, and a ranked verdict over the healthy bearing and the three defect sites.

use serde::{Deserialize, Serialize};

use crate::analysis::envelope::{Band, EnvelopeSpectrum, FaultLine, Kurtogram, RecordSpectrum};
use crate::analysis::Axis;
use crate::config::FaultKind;
use crate::model::bearing::FaultFrequencies;

/// Harmonics of each fault frequency that are read.
pub const HARMONICS: u32 = 3;
/// Deepest kurtogram level: 2⁶ = 64 bands at most.
pub const KURTOGRAM_LEVELS: u32 = 6;
/// A harmonic at or above this SNR counts as seen, dB.
pub const SEEN_SNR_DB: f64 = 10.0;
/// How far a line must stand over the healthy model's before its excess counts, dB: the model
/// is not the machine, and a tenth off in unbalance or a micrometre in play moves its lines by
/// up to some 20 dB.
pub const BASELINE_MARGIN_DB: f64 = 10.0;
/// A fault is reported when its score reaches this.
pub const FAULT_SCORE: f64 = 0.5;

/// The state of a bearing that a diagnosis tells apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Condition {
    /// No localized defect.
    Healthy,
    /// A defect on the outer race.
    OuterRace,
    /// A defect on the inner race.
    InnerRace,
    /// A defect on a ball.
    Ball,
}

impl Condition {
    /// Every condition, the healthy one first.
    pub const ALL: [Condition; 4] = [
        Condition::Healthy,
        Condition::OuterRace,
        Condition::InnerRace,
        Condition::Ball,
    ];
    /// The three defect sites.
    pub const FAULTS: [Condition; 3] =
        [Condition::OuterRace, Condition::InnerRace, Condition::Ball];

    /// The condition's name, as in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Healthy => "healthy",
            Condition::OuterRace => "outer_race",
            Condition::InnerRace => "inner_race",
            Condition::Ball => "ball",
        }
    }
}

impl From<FaultKind> for Condition {
    fn from(kind: FaultKind) -> Self {
        match kind {
            FaultKind::None => Condition::Healthy,
            FaultKind::OuterRace => Condition::OuterRace,
            FaultKind::InnerRace => Condition::InnerRace,
            FaultKind::Ball => Condition::Ball,
        }
    }
}

impl std::fmt::Display for Condition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The frequencies a defect's impacts repeat at and are modulated by, in Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultSignature {
    /// The impact rate: BPFO, BPFI, or 2 BSF for a ball (it strikes both races each turn).
    pub fault_hz: f64,
    /// The modulation that puts sidebands around each harmonic: f_r for the inner race (the
    /// defect turns through the load zone), FTF for a ball (it turns with the cage); none for
    /// the outer race, fixed in the load zone.
    pub sideband_hz: Option<f64>,
}

impl FaultSignature {
    /// The signature of `condition` (a defect site) at `rotor_hz` with `faults`; `None` for the
    /// healthy bearing.
    pub fn of(condition: Condition, faults: &FaultFrequencies, rotor_hz: f64) -> Option<Self> {
        let (fault_hz, sideband_hz) = match condition {
            Condition::Healthy => return None,
            Condition::OuterRace => (faults.bpfo_hz, None),
            Condition::InnerRace => (faults.bpfi_hz, Some(rotor_hz)),
            Condition::Ball => (2.0 * faults.bsf_hz, Some(faults.ftf_hz)),
        };
        Some(FaultSignature {
            fault_hz,
            sideband_hz,
        })
    }
}

/// What the envelope spectrum shows at one defect site's frequencies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultEvidence {
    /// The defect site.
    pub kind: Condition,
    /// Its impact rate, Hz.
    pub fault_hz: f64,
    /// The band whose envelope it was read in.
    pub band: Band,
    /// The lines at its harmonics 1..=[`HARMONICS`] that the envelope spectrum reaches.
    pub lines: Vec<EvidenceLine>,
    /// The sidebands h × fault ± the modulation at each of those harmonics (inner race and
    /// ball), lower then upper.
    pub sidebands: Vec<EvidenceLine>,
    /// The score in [0, 1]: the harmonics' strength (their SNR, or their excess over the
    /// healthy model where smaller), weighted 1, 1/2, 1/3, each counting in full at 20 dB and
    /// nothing at 0 dB, nine tenths of it, plus a tenth for the share of sidebands seen (inner
    /// race and ball); 0 unless the fundamental is seen ([`SEEN_SNR_DB`]).
    pub score: f64,
}

/// One line of the envelope spectrum as evidence: of a displacement in µm², or of a force in
/// N² once [`EvidenceLine::of_force`] has said so.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EvidenceLine {
    /// The harmonic h of the fault frequency it belongs to.
    pub harmonic: u32,
    /// Where it was found, Hz.
    pub hz: f64,
    /// Its amplitude, µm², for a displacement.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude_um2: Option<f64>,
    /// Its amplitude, N², for a force on the bearing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude_n2: Option<f64>,
    /// Its SNR over the local median, dB.
    pub snr_db: f64,
    /// Its excess over the healthy model's line in the same band, dB, when a diagnosis has the
    /// model's record to compare with.
    pub above_baseline_db: Option<f64>,
}

impl EvidenceLine {
    fn of(line: FaultLine) -> Self {
        EvidenceLine {
            harmonic: line.harmonic,
            hz: line.hz,
            amplitude_um2: Some(line.amplitude * 1e12),
            amplitude_n2: None,
            snr_db: line.snr_db,
            above_baseline_db: None,
        }
    }

    /// The line of a force's envelope, whose squared SI unit is N² where the line took m².
    pub fn of_force(self) -> Self {
        EvidenceLine {
            amplitude_um2: None,
            amplitude_n2: self.amplitude_um2.map(|a| a * 1e-12).or(self.amplitude_n2),
            ..self
        }
    }

    /// The line's strength: its SNR, or its excess over the healthy model when that is smaller.
    fn strength_db(&self) -> f64 {
        self.above_baseline_db
            .map_or(self.snr_db, |b| (b - BASELINE_MARGIN_DB).min(self.snr_db))
    }

    fn seen(&self) -> bool {
        self.strength_db() >= SEEN_SNR_DB
    }
}

/// How the envelope's band was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BandSource {
    /// The band of the largest spectral kurtosis (the kurtogram).
    Kurtogram,
    /// Given by the user.
    Given,
}

/// The envelope analysis of one signal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeAnalysis {
    /// The signal's axis.
    pub axis: Axis,
    /// The band the envelope is taken in.
    pub band: Band,
    /// How it was chosen.
    pub band_source: BandSource,
    /// The band's spectral kurtosis.
    pub kurtosis: f64,
    /// The kurtogram, when it chose the band.
    #[serde(skip)]
    pub kurtogram: Option<Kurtogram>,
    /// The squared-envelope spectrum, in m².
    #[serde(skip)]
    pub spectrum: EnvelopeSpectrum,
    /// The evidence of each defect site, in the order of [`Condition::FAULTS`].
    pub faults: Vec<FaultEvidence>,
}

/// The narrowest band whose envelope holds every site's fundamental and its upper sideband,
/// with a tenth to spare, Hz.
pub fn min_band_hz(faults: &FaultFrequencies, rotor_hz: f64) -> f64 {
    Condition::FAULTS
        .iter()
        .filter_map(|&c| FaultSignature::of(c, faults, rotor_hz))
        .map(|s| s.fault_hz + s.sideband_hz.unwrap_or(0.0))
        .fold(0.0, f64::max)
        * 1.1
}

/// The envelope analysis of `signal` (m or N, at `sample_rate_hz`, on `axis`) at the fault
/// frequencies `faults` of the rotor frequency `rotor_hz`, in `band` or, when `None`, in the
/// band of the largest spectral kurtosis no narrower than [`min_band_hz`]. `None` when the band
/// holds fewer than two bins, or no band is wide enough.
pub fn envelope_analysis(
    signal: &[f64],
    sample_rate_hz: f64,
    axis: Axis,
    faults: &FaultFrequencies,
    rotor_hz: f64,
    band: Option<Band>,
) -> Option<EnvelopeAnalysis> {
    envelope_of(
        &RecordSpectrum::of(signal, sample_rate_hz),
        axis,
        faults,
        rotor_hz,
        band,
    )
}

fn envelope_of(
    record: &RecordSpectrum,
    axis: Axis,
    faults: &FaultFrequencies,
    rotor_hz: f64,
    band: Option<Band>,
) -> Option<EnvelopeAnalysis> {
    let (band, band_source, kurtogram) = match band {
        Some(b) => (b, BandSource::Given, None),
        None => {
            let k = record.kurtogram(KURTOGRAM_LEVELS, min_band_hz(faults, rotor_hz))?;
            (k.band, BandSource::Kurtogram, Some(k))
        }
    };
    let kurtosis = record.kurtosis(band)?;
    let spectrum = record.squared_envelope_spectrum(band)?;
    let faults = Condition::FAULTS
        .iter()
        .filter_map(|&kind| {
            let s = FaultSignature::of(kind, faults, rotor_hz)?;
            Some(evidence(&spectrum, None, kind, s, record.bin_hz()))
        })
        .collect();
    Some(EnvelopeAnalysis {
        axis,
        band,
        band_source,
        kurtosis,
        kurtogram,
        spectrum,
        faults,
    })
}

fn evidence(
    spectrum: &EnvelopeSpectrum,
    baseline: Option<&EnvelopeSpectrum>,
    kind: Condition,
    s: FaultSignature,
    search_hz: f64,
) -> FaultEvidence {
    let harmonics: Vec<f64> = (1..=HARMONICS).map(|h| h as f64 * s.fault_hz).collect();
    let mut known = harmonics.clone();
    if let Some(m) = s.sideband_hz {
        known.extend(harmonics.iter().flat_map(|&f| [f - m, f + m]));
    }
    let lines: Vec<EvidenceLine> = (1..=HARMONICS)
        .filter_map(|h| spectrum.line_at(h, h as f64 * s.fault_hz, search_hz, &known))
        .map(|l| {
            let mut line = EvidenceLine::of(l);
            line.above_baseline_db = baseline.map(|b| {
                let healthy = b.largest_near(l.hz, search_hz);
                if healthy > 0.0 {
                    20.0 * (l.amplitude / healthy).log10()
                } else {
                    f64::INFINITY
                }
            });
            line
        })
        .collect();
    let sidebands: Vec<EvidenceLine> = s.sideband_hz.map_or_else(Vec::new, |m| {
        (1..=HARMONICS)
            .flat_map(|h| {
                let f = h as f64 * s.fault_hz;
                [f - m, f + m].map(|hz| spectrum.line_at(h, hz, search_hz, &known))
            })
            .flatten()
            .map(EvidenceLine::of)
            .collect()
    });
    let score = score(&lines, &sidebands);
    FaultEvidence {
        kind,
        fault_hz: s.fault_hz,
        band: spectrum.band,
        lines,
        sidebands,
        score,
    }
}

fn score(lines: &[EvidenceLine], sidebands: &[EvidenceLine]) -> f64 {
    if !lines.first().is_some_and(EvidenceLine::seen) {
        return 0.0;
    }
    let weights = [1.0, 0.5, 1.0 / 3.0];
    let total: f64 = weights.iter().sum();
    let harmonics: f64 = lines
        .iter()
        .zip(weights)
        .map(|(l, w)| w * (l.strength_db() / 20.0).clamp(0.0, 1.0))
        .sum::<f64>()
        / total;
    let side = if sidebands.is_empty() {
        0.0
    } else {
        sidebands.iter().filter(|l| l.seen()).count() as f64 / sidebands.len() as f64
    };
    (0.9 * harmonics + 0.1 * side).min(1.0)
}

/// A ranked statement about one condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// The condition.
    pub kind: Condition,
    /// Its score in [0, 1]: a defect site's [`FaultEvidence::score`]; for the healthy bearing,
    /// 1 minus the largest of them.
    pub score: f64,
    /// What the score rests on, in words.
    pub evidence: String,
}

/// The ranked verdicts on one record, most likely first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    /// Every condition, the most likely first.
    pub verdicts: Vec<Verdict>,
    /// The evidence of each defect site, each in its own best band, in the order of
    /// [`Condition::FAULTS`].
    pub evidence: Vec<FaultEvidence>,
    /// Whether the evidence was measured against the healthy model's record.
    pub against_baseline: bool,
    /// The envelope analysis in the kurtogram's band (or the given one), for the report.
    pub envelope: EnvelopeAnalysis,
}

/// Diagnose the bearing from `signal` (a displacement in m or a bearing force in N, at
/// `sample_rate_hz`, on `axis`) with the fault frequencies `faults` at `rotor_hz`. Each defect
/// site's evidence is read in `band`, or else in the band of the kurtogram's tree where it
/// scores highest (a targeted band, after Smith et al., "Optimal demodulation-band selection
/// for envelope-based diagnostics", MSSP 134, 2019).
/// With `baseline`, the healthy model's record at the same operating point, a line also counts
/// only by its excess over the model's line: the varying compliance of a healthy bearing puts
/// lines at BPFO that are no fault (§3.1). A site is named when its score reaches
/// [`FAULT_SCORE`]; else the bearing is called healthy. `None` when no band holds two bins.
pub fn diagnose(
    signal: &[f64],
    baseline: Option<&[f64]>,
    sample_rate_hz: f64,
    axis: Axis,
    faults: &FaultFrequencies,
    rotor_hz: f64,
    band: Option<Band>,
) -> Option<Diagnosis> {
    let record = RecordSpectrum::of(signal, sample_rate_hz);
    let envelope = envelope_of(&record, axis, faults, rotor_hz, band)?;
    Some(diagnose_spectrum(
        &record, envelope, baseline, faults, rotor_hz, band,
    ))
}

/// [`diagnose`] with the record's envelope analysis `envelope` already made (as the record
/// analysis makes it, on the same signal, faults and band).
#[allow(clippy::too_many_arguments)]
pub fn diagnose_with_envelope(
    signal: &[f64],
    envelope: EnvelopeAnalysis,
    baseline: Option<&[f64]>,
    sample_rate_hz: f64,
    faults: &FaultFrequencies,
    rotor_hz: f64,
    band: Option<Band>,
) -> Diagnosis {
    let record = RecordSpectrum::of(signal, sample_rate_hz);
    diagnose_spectrum(&record, envelope, baseline, faults, rotor_hz, band)
}

fn diagnose_spectrum(
    record: &RecordSpectrum,
    envelope: EnvelopeAnalysis,
    baseline: Option<&[f64]>,
    faults: &FaultFrequencies,
    rotor_hz: f64,
    band: Option<Band>,
) -> Diagnosis {
    let sample_rate_hz = 2.0 * record.nyquist_hz();
    let healthy = baseline.map(|b| RecordSpectrum::of(b, sample_rate_hz));
    let bands: Vec<Band> = match band {
        Some(b) => vec![b],
        None => search_bands(record.nyquist_hz(), min_band_hz(faults, rotor_hz)),
    };
    let mut best: Vec<Option<FaultEvidence>> = vec![None; Condition::FAULTS.len()];
    for b in bands {
        let Some(spectrum) = record.squared_envelope_spectrum(b) else {
            continue;
        };
        let base = healthy
            .as_ref()
            .and_then(|h| h.squared_envelope_spectrum(b));
        if healthy.is_some() && base.is_none() {
            continue;
        }
        for (slot, &kind) in best.iter_mut().zip(&Condition::FAULTS) {
            let Some(s) = FaultSignature::of(kind, faults, rotor_hz) else {
                continue;
            };
            let e = evidence(&spectrum, base.as_ref(), kind, s, record.bin_hz());
            // Ties go to the wider band, met first.
            if slot.as_ref().is_none_or(|b| e.score > b.score) {
                *slot = Some(e);
            }
        }
    }
    let evidence: Vec<FaultEvidence> = best.into_iter().flatten().collect();
    let mut verdicts: Vec<Verdict> = evidence
        .iter()
        .map(|e| Verdict {
            kind: e.kind,
            score: e.score,
            evidence: describe(e),
        })
        .collect();
    let strongest = evidence.iter().map(|e| e.score).fold(0.0, f64::max);
    verdicts.push(Verdict {
        kind: Condition::Healthy,
        // Below the threshold the healthy bearing outranks every site; above it, none.
        score: if strongest < FAULT_SCORE {
            1.0 - strongest
        } else {
            (1.0 - strongest).min(strongest - f64::EPSILON)
        },
        evidence: if strongest < FAULT_SCORE {
            format!(
                "no fault frequency stands out of the envelope spectrum (the strongest scores \
                 {strongest:.2}, below {FAULT_SCORE})"
            )
        } else {
            format!("a fault frequency scores {strongest:.2}, at least {FAULT_SCORE}")
        },
    });
    verdicts.sort_by(|a, b| b.score.total_cmp(&a.score));
    Diagnosis {
        verdicts,
        evidence,
        against_baseline: baseline.is_some(),
        envelope,
    }
}

/// The bands a site is searched in: widths f_N/2^k and 2 f_N/(3·2^k) down to `min_width_hz`,
/// each at centres half a width apart, so that a resonance between two bands of the dyadic
/// tree still falls in one (the 1/3 levels are those of Antoni's fast kurtogram, 2007).
pub fn search_bands(nyquist_hz: f64, min_width_hz: f64) -> Vec<Band> {
    let mut widths: Vec<f64> = (0..=KURTOGRAM_LEVELS)
        .flat_map(|k| {
            let w = nyquist_hz / f64::from(1_u32 << k);
            [w, w / 1.5]
        })
        .filter(|&w| w >= min_width_hz && w > 0.0)
        .collect();
    widths.sort_by(|a, b| b.total_cmp(a));
    let mut bands = Vec::new();
    for w in widths {
        let step = 0.5 * w;
        let mut lo = 0.0;
        while lo + w <= nyquist_hz * (1.0 + 1e-12) {
            bands.push(Band {
                lo_hz: lo,
                hi_hz: (lo + w).min(nyquist_hz),
            });
            lo += step;
        }
    }
    bands
}

impl Diagnosis {
    /// The diagnosis of a force's envelope: every line of its evidence and of its envelope
    /// analysis in N² ([`EvidenceLine::of_force`]).
    pub fn of_force(mut self) -> Self {
        let Diagnosis {
            evidence, envelope, ..
        } = &mut self;
        for site in evidence.iter_mut().chain(envelope.faults.iter_mut()) {
            for line in site.lines.iter_mut().chain(site.sidebands.iter_mut()) {
                *line = line.of_force();
            }
        }
        self
    }

    /// The most likely condition.
    pub fn most_likely(&self) -> Condition {
        self.verdicts[0].kind
    }
}

fn describe(e: &FaultEvidence) -> String {
    let lines: Vec<String> = e
        .lines
        .iter()
        .map(|l| match l.above_baseline_db {
            Some(b) => format!(
                "{}× at {:.2} Hz SNR {:.1} dB, {:.1} dB over the healthy model",
                l.harmonic, l.hz, l.snr_db, b
            ),
            None => format!("{}× at {:.2} Hz SNR {:.1} dB", l.harmonic, l.hz, l.snr_db),
        })
        .collect();
    let seen = e.lines.iter().filter(|l| l.seen()).count();
    let mut s = format!(
        "{} of {} harmonics of {:.2} Hz seen (≥ {SEEN_SNR_DB} dB) in {:.0}-{:.0} Hz: {}",
        seen,
        e.lines.len(),
        e.fault_hz,
        e.band.lo_hz,
        e.band.hi_hz,
        lines.join(", ")
    );
    if !e.sidebands.is_empty() {
        let side = e.sidebands.iter().filter(|l| l.seen()).count();
        s.push_str(&format!("; {side} of {} sidebands seen", e.sidebands.len()));
    }
    s
}
