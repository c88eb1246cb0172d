//! The bearing calculator ([`bearing`], `motordyn bearing`) and the analysis of measured records
//! ([`analyze_file`] and [`analyze_samples`], `motordyn analyze`, and with `diagnose`,
//! `motordyn diagnose`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use motordyn::analysis::Axis;
use motordyn::error::RecordError;
use motordyn::measured::compare::RecordAnalysis;
use motordyn::measured::files::AnalysisReport;
use motordyn::measured::Sidecar;
use motordyn::model::bearing::BearingReport;
use motordyn::{Config, ConfigError};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::config::NativeConfig;
use crate::errors::{guarded, Failure, IntoPyResult};

/// The configuration a call uses: the given one, validated as `--config` is, or the default.
fn config_or_default(config: Option<PyRef<'_, NativeConfig>>) -> Result<Config, ConfigError> {
    match config {
        Some(c) => {
            c.0.validate()?;
            Ok(c.0.clone())
        }
        None => Ok(Config::default()),
    }
}

/// The bearing calculator: the Hertz constant, the kinematic ratios, and the static deflection
/// and stiffness under `load_n` on one bearing (default m g / n_brg), as the JSON of
/// `motordyn bearing --json`.
#[pyfunction]
#[pyo3(signature = (config=None, load_n=None))]
pub fn bearing(
    py: Python<'_>,
    config: Option<PyRef<'_, NativeConfig>>,
    load_n: Option<f64>,
) -> PyResult<String> {
    let config = config_or_default(config).or_raise(py)?;
    py.detach(move || {
        guarded(|| {
            let report = BearingReport::of(&config, load_n)?;
            serde_json::to_string(&report).map_err(|e| Failure::Internal(e.to_string()))
        })
    })
    .or_raise(py)
}

/// An analysed record.
#[pyclass(module = "motordyn._core", name = "NativeAnalysis", frozen)]
pub struct NativeAnalysis {
    analysis: RecordAnalysis,
    report_json: String,
    /// The diagnosis as `motordyn diagnose --json`, when asked for.
    diagnosis_json: Option<String>,
}

impl NativeAnalysis {
    fn of(analysis: RecordAnalysis, diagnosis_json: Option<String>) -> Result<Self, Failure> {
        let report_json = serde_json::to_string(&AnalysisReport::of(&analysis))
            .map_err(|e| Failure::Internal(e.to_string()))?;
        Ok(NativeAnalysis {
            analysis,
            report_json,
            diagnosis_json,
        })
    }
}

#[pymethods]
impl NativeAnalysis {
    /// The analysis as `analysis.json` (and `motordyn analyze --json`), compact.
    fn report_json(&self) -> &str {
        &self.report_json
    }

    /// The diagnosis as `motordyn diagnose --json`, compact, when the call asked for it.
    fn diagnosis_json(&self) -> Option<&str> {
        self.diagnosis_json.as_deref()
    }

    /// The amplitude spectrum: f in Hz, the analysed column in µm, and x in µm when the record
    /// has x (else `None`).
    #[allow(clippy::type_complexity)]
    fn spectrum<'py>(
        &self,
        py: Python<'py>,
    ) -> (
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Option<Bound<'py, PyArray1<f64>>>,
    ) {
        let a = &self.analysis;
        let um = |v: &[f64]| PyArray1::from_vec(py, v.iter().map(|a| a * 1e6).collect());
        // x beside a vertical analysed column.
        let paired_x = match a.axis {
            Axis::Y => a.analysis.spectrum_of(Axis::X),
            Axis::X => None,
        };
        (
            PyArray1::from_slice(py, &a.analysis.spectrum.frequency_hz),
            um(a.analysed_spectrum()),
            paired_x.map(um),
        )
    }
}

/// The analysis of a loaded record, as `motordyn analyze` makes it; with `diagnose`, also its
/// diagnosis as `motordyn diagnose` makes it, against the healthy model when `diagnose` is
/// true.
fn analysed(
    record: &motordyn::measured::MeasuredRecord,
    config: &Config,
    resolution_hz: Option<f64>,
    diagnose: Option<bool>,
) -> Result<NativeAnalysis, Failure> {
    use motordyn::measured::diagnose::{diagnose_analysed, DiagnoseOptions};
    // A diagnosis reads a bearing force too; only the speed and the envelope come of it then.
    let analysis = if diagnose.is_some() {
        // As `diagnose_record`: no resolution asked for unless given.
        let resolution_hz = Some(resolution_hz.unwrap_or(0.0));
        motordyn::measured::compare::analyze_signal(record, config, resolution_hz)?
    } else {
        motordyn::measured::compare::analyze(record, config, resolution_hz)?
    };
    let diagnosis_json = match diagnose {
        Some(baseline) => {
            let base = motordyn::ConfigBuilder::new()
                .with_toml_str(&config.to_toml_string(), "the Config")?;
            let options = DiagnoseOptions {
                without_baseline: !baseline,
                resolution_hz,
            };
            let d = diagnose_analysed(record, &base, &analysis, &options)?;
            Some(serde_json::to_string(&d).map_err(|e| Failure::Internal(e.to_string()))?)
        }
        None => None,
    };
    NativeAnalysis::of(analysis, diagnosis_json)
}

/// The sidecar fields a call gives, overriding the record's own sidecar as the flags do.
fn flags(
    sample_rate_hz: Option<f64>,
    speed_rpm: Option<f64>,
    supply_hz: Option<f64>,
    column: Option<String>,
    unit: Option<String>,
) -> Sidecar {
    Sidecar {
        speed_rpm,
        supply_frequency_hz: supply_hz,
        temperature_c: None,
        sample_rate_hz,
        column,
        unit,
    }
}

/// `motordyn analyze FILE` with its flags: the record (CSV/TSV or MATLAB .mat, with its sidecar
/// FILE.toml) analysed as a simulated one.
#[pyfunction]
#[pyo3(signature = (path, config=None, sample_rate_hz=None, speed_rpm=None, supply_hz=None, column=None, unit=None, resolution_hz=None, diagnose=None))]
#[allow(clippy::too_many_arguments)]
pub fn analyze_file(
    py: Python<'_>,
    path: PathBuf,
    config: Option<PyRef<'_, NativeConfig>>,
    sample_rate_hz: Option<f64>,
    speed_rpm: Option<f64>,
    supply_hz: Option<f64>,
    column: Option<String>,
    unit: Option<String>,
    resolution_hz: Option<f64>,
    diagnose: Option<bool>,
) -> PyResult<NativeAnalysis> {
    let config = config_or_default(config).or_raise(py)?;
    let flags = flags(sample_rate_hz, speed_rpm, supply_hz, column, unit);
    py.detach(move || {
        guarded(|| {
            let record = motordyn::measured::load(&path, &flags)?;
            analysed(&record, &config, resolution_hz, diagnose)
        })
    })
    .or_raise(py)
}

/// The name samples given as arrays go by in messages.
const SAMPLES: &str = "<array>";

/// Samples as the text of a record with the header `y[,x]`: each number in its shortest
/// round-trip form, so that the record reads back to the bit.
fn record_text(y: &[f64], x: Option<&[f64]>) -> Vec<u8> {
    let mut text = String::with_capacity(24 * y.len() * if x.is_some() { 2 } else { 1 });
    text.push_str(if x.is_some() { "y,x\n" } else { "y\n" });
    for (i, v) in y.iter().enumerate() {
        let _ = write!(text, "{v}");
        if let Some(x) = x {
            let _ = write!(text, ",{}", x[i]);
        }
        text.push('\n');
    }
    text.into_bytes()
}

/// `motordyn analyze` on samples given as arrays: `y` (and `x`) in `unit`, at `sample_rate_hz`.
/// They go through the record reader's checks (finite, varying, below a metre, equally long) and
/// then the same analysis as a file.
#[pyfunction]
#[pyo3(signature = (y, x=None, unit="um", config=None, sample_rate_hz=None, speed_rpm=None, supply_hz=None, resolution_hz=None, diagnose=None))]
#[allow(clippy::too_many_arguments)]
pub fn analyze_samples(
    py: Python<'_>,
    y: PyReadonlyArray1<'_, f64>,
    x: Option<PyReadonlyArray1<'_, f64>>,
    unit: &str,
    config: Option<PyRef<'_, NativeConfig>>,
    sample_rate_hz: Option<f64>,
    speed_rpm: Option<f64>,
    supply_hz: Option<f64>,
    resolution_hz: Option<f64>,
    diagnose: Option<bool>,
) -> PyResult<NativeAnalysis> {
    let config = config_or_default(config).or_raise(py)?;
    let y: Vec<f64> = y.as_array().iter().copied().collect();
    let x: Option<Vec<f64>> = x.map(|x| x.as_array().iter().copied().collect());
    let flags = flags(
        sample_rate_hz,
        speed_rpm,
        supply_hz,
        None,
        Some(unit.into()),
    );
    py.detach(move || {
        guarded(|| {
            if let Some(x) = &x {
                if x.len() != y.len() {
                    return Err(RecordError::Format {
                        path: SAMPLES.into(),
                        message: format!(
                            "x has {} samples and y {}: the columns must be equally long",
                            x.len(),
                            y.len()
                        ),
                    }
                    .into());
                }
            }
            let bytes = record_text(&y, x.as_deref());
            let record = motordyn::measured::parse(Path::new(SAMPLES), &bytes, &flags)?;
            analysed(&record, &config, resolution_hz, diagnose)
        })
    })
    .or_raise(py)
}
