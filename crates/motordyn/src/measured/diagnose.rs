//! The bearing diagnosis of a record (docs/model.md §7.7): its envelope analysis at the fault
//! frequencies of the configured bearing at the record's running speed, measured against the
//! healthy model's record at the same operating point unless asked not to.

use serde::Serialize;
use std::path::{Path, PathBuf};

use crate::analysis::diagnosis::{diagnose, diagnose_with_envelope, Diagnosis};
use crate::analysis::{Axis, Quantity};
use crate::config::{Config, ConfigBuilder, FaultKind};
use crate::error::{number, Error, RecordError};
use crate::measured::compare::{analyze_signal, simulate_like, RecordAnalysis};
use crate::measured::files::write_envelope;
use crate::measured::MeasuredRecord;
use crate::model::bearing::BearingGeometry;
use crate::model::bearing::FaultFrequencies;
use crate::output::{create_dir, write_json};

/// How to diagnose a record.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DiagnoseOptions {
    /// Leave out the healthy model's record: each line counts by its SNR alone.
    pub without_baseline: bool,
    /// The line spacing the record must resolve, Hz (as `analyze`); `None` asks for none: the
    /// diagnosis reads the envelope's lines, not the pull's sidebands 2 s f_s from f_r that
    /// `analyze` resolves by default.
    pub resolution_hz: Option<f64>,
}

/// A record's diagnosis with what it was made at.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordDiagnosis {
    /// The running speed, rpm.
    pub speed_rpm: f64,
    /// The rotor frequency f_r, Hz.
    pub rotor_hz: f64,
    /// What the diagnosed column measures: the shaft's displacement, or the force on a bearing.
    pub signal: Quantity,
    /// The fault frequencies of the configured bearing at f_r (§3.1), Hz.
    #[serde(flatten)]
    pub faults: FaultFrequencies,
    /// The verdicts and their evidence.
    #[serde(flatten)]
    pub diagnosis: Diagnosis,
}

/// Diagnose `record`, a shaft displacement or the force on a bearing (the housing's signal),
/// with the bearing of `base` (its `[fault]` group is ignored: the healthy model is the
/// baseline, on the record's axis and quantity), in the envelope band of its `[analysis]`
/// group if given.
pub fn diagnose_record(
    record: &MeasuredRecord,
    base: &ConfigBuilder,
    options: &DiagnoseOptions,
) -> Result<RecordDiagnosis, Error> {
    let config: Config = base.clone().build()?;
    let analysis = analyze_signal(record, &config, Some(options.resolution_hz.unwrap_or(0.0)))?;
    diagnose_analysed(record, base, &analysis, options)
}

/// [`diagnose_record`] on the record's analysis `analysis` (of
/// [`crate::measured::compare::analyze`] with `base`'s configuration), when the caller has it
/// already.
pub fn diagnose_analysed(
    record: &MeasuredRecord,
    base: &ConfigBuilder,
    analysis: &RecordAnalysis,
    options: &DiagnoseOptions,
) -> Result<RecordDiagnosis, Error> {
    let config: Config = base.clone().build()?;
    let path = || record.path.display().to_string();
    let ratios = BearingGeometry::from_config(&config.bearing)?.fault_ratios();
    let f_r = analysis.rotor_hz;
    let faults = FaultFrequencies::of(&ratios, f_r);
    let band = crate::analysis::envelope::Band::given(&config.analysis);
    // The envelope spectrum of a band reaches its width: a narrower band than every site's
    // fundamental and sideband need would leave a site unread, and call it healthy.
    let needed_hz = crate::analysis::diagnosis::min_band_hz(&faults, f_r);
    if let Some(b) = band.filter(|b| b.width_hz() < needed_hz) {
        return Err(Error::Analysis {
            message: format!(
                "{}: the envelope band {}-{} Hz (analysis.envelope_band_lo_hz, \
                 analysis.envelope_band_hi_hz) is {} Hz wide, and its envelope spectrum reaches \
                 no further; at {:.1} rpm the fault frequencies with their sidebands need a band \
                 at least {:.1} Hz wide",
                path(),
                number(b.lo_hz),
                number(b.hi_hz),
                number(b.width_hz()),
                analysis.speed_rpm,
                needed_hz
            ),
        });
    }
    let signal = record.analysed().ok_or_else(|| RecordError::Format {
        path: path(),
        message: format!("the record holds no {} column", analysis.axis),
    })?;
    let baseline = if options.without_baseline {
        None
    } else {
        let healthy = base
            .clone()
            .with_value("fault.kind", FaultKind::None.name())?;
        let run = simulate_like(&healthy, record, analysis)?;
        Some(match (record.quantity, analysis.axis) {
            (Quantity::Displacement, Axis::X) => run.record.x,
            (Quantity::Displacement, Axis::Y) => run.record.y,
            (Quantity::Force, Axis::X) => run.record.bearing_x,
            (Quantity::Force, Axis::Y) => run.record.bearing_y,
        })
    };
    let no_band = || Error::Analysis {
        message: format!(
            "{}: no band of the record holds the fault frequencies (the widest needs {:.1} Hz, \
             the Nyquist frequency is {:.1} Hz)",
            path(),
            crate::analysis::diagnosis::min_band_hz(&faults, f_r),
            0.5 * record.sample_rate_hz
        ),
    };
    // The analysis made the envelope of the same signal at the same faults and band already.
    let diagnosis = match analysis.analysis.envelope.clone() {
        Some(envelope) if envelope.axis == analysis.axis => diagnose_with_envelope(
            signal,
            envelope,
            baseline.as_deref(),
            record.sample_rate_hz,
            &faults,
            f_r,
            band,
        ),
        _ => diagnose(
            signal,
            baseline.as_deref(),
            record.sample_rate_hz,
            analysis.axis,
            &faults,
            f_r,
            band,
        )
        .ok_or_else(no_band)?,
    };
    let diagnosis = match record.quantity {
        Quantity::Force => diagnosis.of_force(),
        Quantity::Displacement => diagnosis,
    };
    Ok(RecordDiagnosis {
        speed_rpm: analysis.speed_rpm,
        rotor_hz: f_r,
        signal: record.quantity,
        faults,
        diagnosis,
    })
}

/// `diagnose --out DIR`: `diagnosis.json` and the envelope's files of
/// [`crate::measured::files::write_envelope`].
pub fn write_diagnosis(dir: &Path, d: &RecordDiagnosis) -> Result<Vec<PathBuf>, Error> {
    create_dir(dir)?;
    let json = dir.join("diagnosis.json");
    write_json(&json, d)?;
    let mut written = vec![json];
    written.extend(write_envelope(
        dir,
        &d.diagnosis.envelope,
        d.signal,
        d.speed_rpm,
    )?);
    Ok(written)
}
