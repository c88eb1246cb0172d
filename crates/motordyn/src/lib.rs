#![warn(missing_docs)]

//! motordyn: magnetic-solid-thermal coupled rotordynamics of an induction motor rotor on two
//! deep-groove ball bearings.
//!
//! The rotor is a rigid two-degree-of-freedom Jeffcott rotor carried by discrete-ball Hertzian
//! bearings (NBB) and pulled by the unbalanced magnetic pull (UMP) of its eccentric air gap, with
//! mass unbalance and gravity. A thermal model sets the clearance and the air gap from the ball
//! and core temperatures. One run resolves the operating point and the thermal state, finds the
//! static equilibrium, integrates the equations of motion (DOP853 or Newmark), and analyses the
//! sampled record: named spectral lines by a joint least-squares fit, further lines identified as
//! combinations of the base frequencies, the spectrum, the orbit and the forces. Measured records
//! go through the same analysis, so they can be compared with the model and used to calibrate it.
//! The physics is written down in the repository's model document, docs/model.md; each module
//! cites its section. Inside the library every quantity is SI (m, N, s, rad; temperatures in °C);
//! names ending in `_um`, `_mm`, `_hz`, `_rpm`, `_c` carry their unit.
//!
//! # Main types and entry points
//!
//! - [`Config`]: the complete, validated input (docs/model.md §8, §9.1); `Config::default()` is
//!   the embedded default motor.
//! - [`ConfigBuilder`]: layers a TOML file, `group.key=value` overrides, the operating point, the
//!   case and prescribed temperatures over the defaults, and builds a [`Config`].
//! - [`Case`]: the study case, coupled, ump-only, nbb-only or linear (§5).
//! - [`run()`]: simulates and analyses one operating point and returns a [`RunResult`]: the
//!   [`Summary`], the sampled [`run::Record`], its [`analysis::record::Analysis`] (the joint fit,
//!   the identified lines, the spectrum) and the integrator statistics.
//! - [`analysis::record::analyze_record`]: the one analysis of a displacement record, simulated or
//!   measured, from its signals by axis (x, y or both, always in that order); every spectral line
//!   it reports is an [`analysis::lines::Line`].
//! - [`Model`]: everything [`run()`] prepares before the integration ([`Model::prepare`]), and
//!   the integration and analysis themselves ([`Model::simulate`]), for callers that inspect or
//!   time the pieces.
//! - [`Summary`]: every scalar of a run, serialised as `summary.json` (§9.2).
//! - [`sweep::run_sweep`]: many operating points in parallel, persisted point by point so that a
//!   sweep resumes, shards and merges; [`sweep::speed_points`] and [`sweep::temperature_points`]
//!   make the usual grids.
//! - [`sweep::faults::run_faults`]: a labelled dataset for fault detectors, records of fault
//!   kind × width × speed × slip × temperature with seeded measurement noise, as NumPy `.npz`
//!   and `labels.csv`, sharded and resumable like every sweep.
//! - [`study::run_study`]: the source study (speeds, temperatures, heated core or bearing,
//!   computed thermal state) with its figures, tables, findings and `index.html`.
//! - [`measured::load`]: reads a measured record (CSV/TSV or MATLAB .mat, with its sidecar
//!   `FILE.toml`) into SI units.
//! - [`measured::compare::analyze`]: analyses a measured record as a simulated one is analysed;
//!   [`measured::compare::simulate_like`] and [`measured::compare::compare_components`] set the
//!   model beside it.
//! - [`measured::calibrate::calibrate`]: fits model parameters to the line amplitudes of measured
//!   records.
//! - [`convergence`]: the step-size convergence check and sensitivity test of §6.6
//!   ([`convergence::check_point`], [`convergence::check_grid`]).
//! - [`progress::Progress`]: the observer a long job reports its progress to; the library prints
//!   nothing itself.
//! - Errors: [`Error`] is what every entry point returns; it wraps [`ConfigError`] (bad input),
//!   [`SolverError`] (a failed solve, with its time and state) and [`error::RecordError`] (a bad
//!   measured record). [`error::Error::kind`] tells which exit code a failure maps to (§9.4).
//!
//! # Modules
//!
//! Following the data from input to report, lower layers first:
//!
//! - [`config`]: the input, its defaults, ranges and validation (§8, §9.1).
//! - [`solve`]: the integrators, Newmark and DOP853, on a generic two-degree-of-freedom system
//!   (§6).
//! - [`model`]: the physics, each a pure function of state and configuration: the operating
//!   point (§1), the thermal state (§2), Hertz contact and the ball bearing (§3), the magnetic pull
//!   (§4) and the rotor's equations of motion (§5).
//! - [`analysis`]: the joint fit of the named lines, line identification, the spectrum and the
//!   summary types (§7).
//! - [`mod@run`]: one operating point, from configuration to analysed record.
//! - [`output`] and `plot`: the files of one run (`summary.json`, `response.csv`,
//!   `spectrum.csv`) and its SVG plots (§9.2).
//! - [`measured`]: measured records, their analysis, their comparison with the model, and
//!   calibration.
//! - [`sweep`] and [`convergence`]: many points in parallel, and the convergence check over them.
//! - [`study`]: the source study, its findings and its report.
//! - [`mod@reference`]: closed forms and worked examples, independent of the model code, used by the
//!   tests and the benchmarks.
//! - [`error`] and [`progress`]: the error types and the progress observer, used throughout.
//!
//! # Example
//!
//! ```no_run
//! let config = motordyn::Config::default();           // the embedded default motor
//! let result = motordyn::run(&config).unwrap();
//! println!("fr amplitude in y: {:?} µm", result.summary.component("fr").unwrap().y_um);
//! ```

pub mod error;
pub mod progress;

pub mod analysis;
pub mod config;
pub mod convergence;
pub mod dynamics;
pub mod measured;
pub mod modal;
pub mod model;
pub mod output;
pub mod plot;
pub mod reference;
pub mod run;
pub mod solve;
pub mod study;
pub mod sweep;
pub mod transient;

pub use analysis::summary::Summary;
pub use config::{Case, Config, ConfigBuilder};
pub use error::{ConfigError, Error, SolverError};
pub use run::{run, Model, RunResult};
