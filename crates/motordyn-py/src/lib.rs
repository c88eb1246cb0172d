//! `motordyn._core`, the native module of the `motordyn` Python package. It is private: the
//! package's Python modules (python/motordyn/) wrap it in the public API, with its docstrings,
//! its pandas and matplotlib helpers and its exception classes.
//!
//! Every entry point calls the library the way the command line does, so that a run, a sweep, the
//! bearing calculator and an analysis give the command line's numbers to the bit:
//!
//! - `config.rs`, `NativeConfig`: a [`motordyn::Config`], set and read key by key.
//! - `run.rs`, `run`: one operating point, layered as `motordyn run` layers its flags
//!   (`--config`, `--set`, the operating point, `--temperature-c`, `--case`), integrated with the
//!   GIL released; `NativeRun` holds the result and hands out numpy arrays.
//! - `sweep.rs`, `sweep`: `motordyn sweep speed|temperature`, in parallel in Rust, with the GIL
//!   released; Ctrl-C stops it through the library's cancellation hook.
//! - `measured.rs`, `bearing`, `analyze_file` and `analyze_samples`:
//!   `motordyn bearing` and `motordyn analyze`.
//! - `transient.rs`, `transient`: `motordyn runup` and `motordyn warmup`, with the GIL
//!   released; `NativeTransient` holds the tracked orders, the thermal steps and the record.
//!
//! Errors become the package's exceptions (`errors.rs`): `ConfigError` names the key, the value and
//! the allowed range, `SolveError` the time and the state. A panic is caught at the boundary and
//! raised as `InternalError`; it never unwinds into Python.

use pyo3::prelude::*;

mod config;
mod errors;
mod measured;
mod run;
mod sweep;
mod transient;

/// The native core of the motordyn package; use the `motordyn` package, not this module.
#[pymodule(name = "_core")]
mod core {
    #[pymodule_export]
    use crate::config::NativeConfig;
    #[pymodule_export]
    use crate::measured::{analyze_file, analyze_samples, bearing, NativeAnalysis};
    #[pymodule_export]
    use crate::run::{run, runs_in_progress, time_library_run, NativeRun};
    #[pymodule_export]
    use crate::sweep::{fault_dataset, sweep};
    #[pymodule_export]
    use crate::transient::{transient, NativeTransient};

    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
