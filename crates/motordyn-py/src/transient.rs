//! Run-ups and warm-ups: [`transient`] builds the configuration and the transient as
//! `motordyn runup` and `motordyn warmup` do with the same flags, and simulates with the GIL
//! released; [`NativeTransient`] hands out the tracked orders, the thermal steps and, when kept,
//! the record, as numpy arrays named like the columns of the command line's CSV files.

use motordyn::transient::{simulate, TransientResult, TransientSpec};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::config::{operating, parse_case, Layers, NativeConfig};
use crate::errors::{guarded, Failure, IntoPyResult};

/// A finished transient.
#[pyclass(module = "motordyn._core", name = "NativeTransient", frozen)]
pub struct NativeTransient {
    result: TransientResult,
    summary_json: String,
    /// The record's columns of `response.csv`, when kept.
    record: Option<Vec<(String, Vec<f64>)>>,
}

/// The columns named `header` of `rows`, each row in the header's order.
fn transpose(header: Vec<String>, rows: impl Iterator<Item = Vec<f64>>) -> Vec<(String, Vec<f64>)> {
    let mut out: Vec<(String, Vec<f64>)> = header.into_iter().map(|h| (h, Vec::new())).collect();
    for row in rows {
        for (column, v) in out.iter_mut().zip(row) {
            column.1.push(v);
        }
    }
    out
}

/// `{name: array}` of `columns`.
fn columns<'py>(py: Python<'py>, columns: Vec<(String, Vec<f64>)>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, values) in columns {
        d.set_item(name, PyArray1::from_vec(py, values))?;
    }
    Ok(d)
}

#[pymethods]
impl NativeTransient {
    /// The summary, serialised as `transient.json`'s `summary` (compact).
    fn summary_json(&self) -> &str {
        &self.summary_json
    }

    /// The tracked orders, one array per column of `orders.csv` (amplitudes in µm).
    fn orders<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.result.orders;
        let header = motordyn::output::orders_header(t);
        columns(py, transpose(header, t.rows.iter().map(|r| r.csv_row())))
    }

    /// The warm-up's thermal steps, one array per column of `thermal.csv` (NaN for a line
    /// before the first tracking block); empty for held temperatures.
    fn thermal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let names = self.result.orders.names();
        let header = motordyn::output::thermal_header(&names);
        let rows = self.result.thermal.iter().map(|r| r.csv_row(names.len()));
        columns(py, transpose(header, rows))
    }

    /// The record, one array per column of `response.csv`; `None` unless it was kept.
    fn record<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.record.clone().map(|c| columns(py, c)).transpose()
    }
}

/// Simulate a run-up (`kind` "runup") or a warm-up ("warmup") as the command line does with the
/// same flags; keep the record in memory when `keep_record`.
#[pyfunction]
#[pyo3(signature = (kind, config=None, set=Vec::new(), case=None, speed_rpm=None, supply_hz=None, from_hz=None, to_hz=None, duration_s=None, coast_down=false, thermal_step_s=None, dynamics=true, keep_record=false))]
#[allow(clippy::too_many_arguments)]
pub fn transient(
    py: Python<'_>,
    kind: &str,
    config: Option<PyRef<'_, NativeConfig>>,
    set: Vec<(String, Bound<'_, PyAny>)>,
    case: Option<&str>,
    speed_rpm: Option<f64>,
    supply_hz: Option<f64>,
    from_hz: Option<f64>,
    to_hz: Option<f64>,
    duration_s: Option<f64>,
    coast_down: bool,
    thermal_step_s: Option<f64>,
    dynamics: bool,
    keep_record: bool,
) -> PyResult<NativeTransient> {
    let layers = Layers {
        config: config.as_deref().map(|c| &c.0),
        set: &set,
    };
    let (built, spec) = (|| {
        let mut b = layers.builder()?;
        if kind == "warmup" {
            b = b.with_operating(&operating(speed_rpm, supply_hz, None));
        }
        if let Some(c) = case {
            b = b.with_case(parse_case(c)?);
        }
        let config = b.build()?;
        let spec = match kind {
            "runup" => TransientSpec::runup_from(&config, from_hz, to_hz, duration_s, coast_down)?,
            _ => TransientSpec::warmup_from(&config, duration_s, thermal_step_s, dynamics)?,
        };
        Ok::<_, motordyn::ConfigError>((config, spec))
    })()
    .or_raise(py)?;
    drop(config);
    py.detach(move || {
        guarded(|| {
            let mut record: Option<Vec<Vec<f64>>> = keep_record.then(|| vec![Vec::new(); 10]);
            let result = simulate(&built, &spec, &mut |s| {
                if let Some(r) = record.as_mut() {
                    for (column, v) in r.iter_mut().zip(s.response_row()) {
                        column.push(v);
                    }
                }
                Ok(())
            })?;
            let summary_json = serde_json::to_string(&result.summary)
                .map_err(|e| Failure::Internal(format!("the summary does not serialise: {e}")))?;
            Ok(NativeTransient {
                result,
                summary_json,
                record: record.map(|r| {
                    motordyn::output::TRANSIENT_RESPONSE_COLUMNS
                        .iter()
                        .map(|c| c.to_string())
                        .zip(r)
                        .collect()
                }),
            })
        })
    })
    .or_raise(py)
}
