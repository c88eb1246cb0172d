//! The bearing diagnosis of a record (docs/model.md §7.7): its envelope analysis at the fault
//! frequencies of the configured bearing at the record's running speed, measured against the
//! healthy model's record at the same operating point unless asked not to.

use serde::Serialize;
use std::path::{Path, PathBuf};

use crate::analysis::diagnosis::{diagnose, Diagnosis};
use crate::analysis::envelope::Band;
use crate::analysis::summary::FaultFrequencies;
use crate::config::{Config, ConfigBuilder, FaultKind};
use crate::error::{Error, RecordError};
use crate::measured::compare::{analyze, simulate_like};
use crate::measured::MeasuredRecord;
use crate::model::bearing::BearingGeometry;
use crate::output::{create_dir, write_atomic, write_csv, write_json};
use crate::plot::envelope::{envelope_spectrum_svg, kurtogram_svg};

/// How to diagnose a record.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DiagnoseOptions {
    /// The envelope band, or `None` for the kurtogram's tree.
    pub band: Option<Band>,
    /// Leave out the healthy model's record: each line counts by its SNR alone.
    pub without_baseline: bool,
    /// The line spacing the record must resolve, Hz (as `analyze`).
    pub resolution_hz: Option<f64>,
}

/// A record's diagnosis with what it was made at.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordDiagnosis {
    /// The running speed, rpm.
    pub speed_rpm: f64,
    /// The rotor frequency f_r, Hz.
    pub rotor_hz: f64,
    /// The fault frequencies of the configured bearing at f_r (§3.1), Hz.
    #[serde(flatten)]
    pub faults: FaultFrequencies,
    /// The verdicts and their evidence.
    #[serde(flatten)]
    pub diagnosis: Diagnosis,
}

/// Diagnose `record` with the bearing of `base` (its `[fault]` group is ignored: the healthy
/// model is the baseline).
pub fn diagnose_record(
    record: &MeasuredRecord,
    base: &ConfigBuilder,
    options: &DiagnoseOptions,
) -> Result<RecordDiagnosis, Error> {
    let config: Config = base.clone().build()?;
    let path = || record.path.display().to_string();
    if let Some(b) = options.band {
        let nyquist = 0.5 * record.sample_rate_hz;
        if !(b.lo_hz.is_finite() && b.hi_hz.is_finite() && 0.0 <= b.lo_hz && b.lo_hz < b.hi_hz)
            || b.hi_hz > nyquist
        {
            return Err(Error::Analysis {
                message: format!(
                    "--band-hz {}:{} must satisfy 0 ≤ LO < HI ≤ the Nyquist frequency {nyquist} Hz",
                    b.lo_hz, b.hi_hz
                ),
            });
        }
    }
    let analysis = analyze(record, &config, options.resolution_hz)?;
    let ratios = BearingGeometry::from_config(&config.bearing)?.fault_ratios();
    let f_r = analysis.rotor_hz;
    let faults = FaultFrequencies {
        bpfo_hz: ratios.bpfo * f_r,
        bpfi_hz: ratios.bpfi * f_r,
        bsf_hz: ratios.bsf * f_r,
        ftf_hz: ratios.ftf * f_r,
    };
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
        let run = simulate_like(&healthy, record, &analysis)?;
        Some(match analysis.axis {
            crate::analysis::Axis::X => run.record.x,
            crate::analysis::Axis::Y => run.record.y,
        })
    };
    let diagnosis = diagnose(
        signal,
        baseline.as_deref(),
        record.sample_rate_hz,
        analysis.axis,
        &faults,
        f_r,
        options.band,
    )
    .ok_or_else(|| Error::Analysis {
        message: format!(
            "{}: no band of the record holds the fault frequencies (the widest needs {:.1} Hz, \
             the Nyquist frequency is {:.1} Hz)",
            path(),
            crate::analysis::diagnosis::min_band_hz(&faults, f_r),
            0.5 * record.sample_rate_hz
        ),
    })?;
    Ok(RecordDiagnosis {
        speed_rpm: analysis.speed_rpm,
        rotor_hz: f_r,
        faults,
        diagnosis,
    })
}

/// `diagnose --out DIR`: `diagnosis.json`, `envelope_spectrum.csv` (f_hz, envelope_um2),
/// `kurtogram.csv` (level, lo_hz, hi_hz, kurtosis) and the figures `envelope_spectrum.svg`,
/// `kurtogram.svg` with their PNGs.
pub fn write_diagnosis(dir: &Path, d: &RecordDiagnosis) -> Result<Vec<PathBuf>, Error> {
    create_dir(dir)?;
    let e = &d.diagnosis.envelope;
    let json = dir.join("diagnosis.json");
    write_json(&json, d)?;
    let spectrum = dir.join("envelope_spectrum.csv");
    write_csv(
        &spectrum,
        &["f_hz", "envelope_um2"],
        e.spectrum
            .frequency_hz
            .iter()
            .zip(&e.spectrum.amplitude)
            .map(|(f, a)| [format!("{f:.9e}"), format!("{:.9e}", a * 1e12)]),
    )?;
    let mut written = vec![json, spectrum];
    let title = format!(
        "Squared-envelope spectrum, {} in {:.0}-{:.0} Hz, {:.0} rpm",
        e.axis, e.band.lo_hz, e.band.hi_hz, d.speed_rpm
    );
    let mut figures = vec![(
        "envelope_spectrum",
        envelope_spectrum_svg(e, &title).map_err(|x| Error::output(dir, x))?,
    )];
    if let Some(k) = &e.kurtogram {
        let table = dir.join("kurtogram.csv");
        write_csv(
            &table,
            &["level", "lo_hz", "hi_hz", "kurtosis"],
            k.levels.iter().flat_map(|l| {
                l.bands.iter().map(move |(b, v)| {
                    [
                        l.level.to_string(),
                        format!("{:.6}", b.lo_hz),
                        format!("{:.6}", b.hi_hz),
                        format!("{v:.6e}"),
                    ]
                })
            }),
        )?;
        written.push(table);
        let title = format!(
            "Kurtogram of {}: the band of the largest spectral kurtosis",
            e.axis
        );
        figures.push((
            "kurtogram",
            kurtogram_svg(k, &title).map_err(|x| Error::output(dir, x))?,
        ));
    }
    for (name, svg) in figures {
        let png = crate::plot::png(&svg).map_err(|x| Error::output(dir, x))?;
        for (ext, bytes) in [("svg", svg.as_bytes()), ("png", png.as_slice())] {
            let path = dir.join(format!("{name}.{ext}"));
            write_atomic(&path, bytes)?;
            written.push(path);
        }
    }
    Ok(written)
}
