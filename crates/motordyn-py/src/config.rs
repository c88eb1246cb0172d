//! [`NativeConfig`]: a [`Config`] set and read key by key from Python, and the conversions
//! between Python values and the TOML values the configuration's keys take.

use motordyn::config::OperatingOverride;
use motordyn::{Case, Config, ConfigBuilder, ConfigError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};
use toml::Value;

use crate::errors::IntoPyResult;

/// A validated-on-use motordyn configuration (`Config` in the package).
#[pyclass(module = "motordyn._core", name = "NativeConfig")]
#[derive(Clone)]
pub struct NativeConfig(pub Config);

#[pymethods]
impl NativeConfig {
    /// The embedded default motor.
    #[new]
    fn new() -> Self {
        NativeConfig(Config::default())
    }

    /// A TOML document (every key optional) over the defaults, validated; `origin` names it in
    /// errors.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str, origin: &str) -> PyResult<Self> {
        ConfigBuilder::new()
            .with_toml_str(text, origin)
            .and_then(ConfigBuilder::build)
            .map(NativeConfig)
            .or_raise(py)
    }

    /// Set `key` (`group.key`) to `value` with the checks a file's value gets.
    fn set(&mut self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let value = toml_value(key, value).or_raise(py)?;
        self.0.set(key, value).or_raise(py)
    }

    /// The value of `key`, `None` when it is unset.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        match self.0.get(key).or_raise(py)? {
            Some(v) => to_python(py, &v),
            None => Ok(py.None().into_bound(py)),
        }
    }

    /// Check every value against its range and the rules that join keys.
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        self.0.validate().or_raise(py)
    }

    /// Every resolved key as TOML.
    fn to_toml(&self) -> String {
        self.0.to_toml_string()
    }

    /// Every resolved key as `{group: {key: value}}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value = Value::try_from(&self.0)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        to_python(py, &value)
    }

    /// An independent copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.0 == other.0
    }
}

/// A Python value as the TOML value of `key`: a bool, an int (anything with `__index__`), a
/// float (anything else with `__float__`) or a str.
pub fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> Result<Value, ConfigError> {
    let wrong = |expected: &str| ConfigError::WrongType {
        key: key.into(),
        value: v
            .repr()
            .map(|r| r.to_string())
            .unwrap_or_else(|_| "?".into()),
        expected: expected.into(),
    };
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(Value::Boolean(b.is_true()));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Value::String(s.to_string()));
    }
    if v.is_instance_of::<PyFloat>() {
        return v
            .extract::<f64>()
            .map(Value::Float)
            .map_err(|_| wrong("a number"));
    }
    if v.is_instance_of::<PyInt>() || v.hasattr("__index__").unwrap_or(false) {
        return v
            .extract::<i64>()
            .map(Value::Integer)
            .map_err(|_| wrong("an integer that fits in 64 bits"));
    }
    if v.hasattr("__float__").unwrap_or(false) {
        return v
            .extract::<f64>()
            .map(Value::Float)
            .map_err(|_| wrong("a number"));
    }
    Err(wrong("a number, a string or a boolean"))
}

/// A TOML value as the Python value it reads as.
pub fn to_python<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        Value::Float(f) => PyFloat::new(py, *f).into_any(),
        Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Table(table) => {
            let dict = PyDict::new(py);
            for (k, item) in table {
                dict.set_item(k, to_python(py, item)?)?;
            }
            dict.into_any()
        }
    })
}

/// What a run or a sweep takes from Python besides the operating point: a configuration (or the
/// default) and `group.key` assignments.
pub struct Layers<'a, 'py> {
    /// The base configuration; `None` is the embedded default.
    pub config: Option<&'a Config>,
    /// `set={...}`: assignments as `--set` makes them.
    pub set: &'a [(String, Bound<'py, PyAny>)],
}

impl Layers<'_, '_> {
    /// The builder `motordyn run --config FILE --set ...` starts from: the configuration as a
    /// file (every key, so that a later operating point replaces its operating keys as it
    /// replaces a file's), then each assignment.
    pub fn builder(&self) -> Result<ConfigBuilder, ConfigError> {
        let mut b = ConfigBuilder::new();
        if let Some(c) = self.config {
            b = b.with_toml_str(&c.to_toml_string(), "the Config")?;
        }
        for (key, value) in self.set {
            b = b.with_value(key, toml_value(key, value)?)?;
        }
        Ok(b)
    }
}

/// A study case by its name.
pub fn parse_case(name: &str) -> Result<Case, ConfigError> {
    name.parse().map_err(|message| ConfigError::Invalid {
        key: "operating.case".into(),
        value: name.into(),
        message,
    })
}

/// The operating point a run gives, as `--speed-rpm`, `--supply-hz` and `--slip` give it.
pub fn operating(
    speed_rpm: Option<f64>,
    supply_hz: Option<f64>,
    slip: Option<f64>,
) -> OperatingOverride {
    OperatingOverride {
        speed_rpm,
        supply_frequency_hz: supply_hz,
        slip,
    }
}
