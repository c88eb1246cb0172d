//! [`sweep`]: `motordyn sweep speed` and `motordyn sweep temperature`, run by the library on its
//! own threads while the calling thread waits without the GIL. Between waits it reports the
//! progress to a Python callback and checks for Ctrl-C; either one stopping the sweep sets the
//! library's cancellation flag ([`motordyn::progress::Progress::cancelled`]), waits for the
//! running points to finish, and raises.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use motordyn::progress::{Observer, Progress};
use motordyn::sweep::{
    inclusive_range, run_sweep, speed_points, temperature_points, Heated, SpeedList, SweepOptions,
    SweepOutcome, SweepPoint,
};
use motordyn::{Case, ConfigError};
use pyo3::prelude::*;

use crate::config::{parse_case, Layers, NativeConfig};
use crate::errors::{guarded, Failure, IntoPyResult};

/// How often the waiting thread wakes to report progress and check for Ctrl-C.
const POLL: Duration = Duration::from_millis(50);

/// What the sweep's threads tell the waiting one, and what it tells them.
#[derive(Default)]
struct Watch {
    total: AtomicU64,
    done: AtomicU64,
    cancel: AtomicBool,
}

/// The sweep's progress observer: counts, and asks to stop once [`Watch::cancel`] is set.
struct Watcher(Arc<Watch>);

impl Progress for Watcher {
    fn start(&self, total: Option<u64>, done: u64) {
        self.0.total.store(total.unwrap_or(0), Ordering::SeqCst);
        self.0.done.store(done, Ordering::SeqCst);
    }
    fn advance(&self, units: u64) {
        self.0.done.fetch_add(units, Ordering::SeqCst);
    }
    fn cancelled(&self) -> bool {
        self.0.cancel.load(Ordering::SeqCst)
    }
}

/// An argument that is not one of its choices.
fn choice(key: &str, value: &str, allowed: &str) -> ConfigError {
    ConfigError::Invalid {
        key: key.into(),
        value: value.into(),
        message: format!("allowed: {allowed}"),
    }
}

/// The sweep's points, as the command line's `sweep speed` and `sweep temperature` make them.
fn points(
    kind: &str,
    cases: &[Case],
    speeds_rpm: Option<Vec<f64>>,
    supply_hz: Option<Vec<f64>>,
    temperatures_c: Option<Vec<f64>>,
    which: &str,
) -> Result<Vec<SweepPoint>, ConfigError> {
    let points = match kind {
        "speed" => {
            if temperatures_c.is_some() {
                return Err(ConfigError::Inconsistent {
                    keys: "temperatures_c".into(),
                    message: "a speed sweep takes no temperatures: use kind=\"temperature\"".into(),
                });
            }
            let speeds = match (speeds_rpm, supply_hz) {
                (Some(_), Some(_)) => {
                    return Err(ConfigError::Inconsistent {
                        keys: "speeds_rpm, supply_hz".into(),
                        message: "give the speeds or the supply frequencies, not both".into(),
                    })
                }
                (Some(n), None) => SpeedList::from_rpm(&n),
                (None, Some(f)) => SpeedList::from_supply(&f),
                (None, None) => SpeedList::study_table(),
            };
            speed_points(&speeds, cases)
        }
        "temperature" => {
            if supply_hz.is_some() {
                return Err(ConfigError::Inconsistent {
                    keys: "supply_hz".into(),
                    message: "a temperature sweep runs at given speeds: use speeds_rpm".into(),
                });
            }
            let heated = match which {
                "both" => Heated::Both,
                "bearing" => Heated::Bearing,
                "core" => Heated::Core,
                other => return Err(choice("which", other, "both | bearing | core")),
            };
            let temperatures = match temperatures_c {
                Some(t) => t,
                // The command line's default, --from-c 30 --to-c 50 --step-c 2.
                None => {
                    inclusive_range(30.0, 50.0, 2.0).map_err(|message| ConfigError::Invalid {
                        key: "temperatures_c".into(),
                        value: "30:50:2".into(),
                        message,
                    })?
                }
            };
            let speeds = SpeedList::from_rpm(&speeds_rpm.unwrap_or_else(|| vec![1196.0]));
            temperature_points(&temperatures, heated, &speeds, cases)
        }
        other => return Err(choice("kind", other, "speed | temperature")),
    };
    if points.is_empty() {
        return Err(ConfigError::Invalid {
            key: "cases, speeds_rpm, supply_hz, temperatures_c".into(),
            value: "[]".into(),
            message: "the sweep has no points: give at least one case and one speed (and \
                      temperature)"
                .into(),
        });
    }
    Ok(points)
}

/// Run a sweep into `out` (`points/`, `sweep.csv`, `sweep.json`) as `motordyn sweep KIND` runs
/// it. Returns (points, failed points, resumed points, wall time in s). `progress(done, total)`
/// is called from the calling thread whenever the count changes; an exception from it, or
/// Ctrl-C, stops the sweep and is raised once the running points have finished.
#[pyfunction]
#[pyo3(signature = (kind, out, config=None, set=Vec::new(), cases=None, speeds_rpm=None, supply_hz=None, temperatures_c=None, which="both", threads=0, resume=false, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    kind: &str,
    out: PathBuf,
    config: Option<PyRef<'_, NativeConfig>>,
    set: Vec<(String, Bound<'_, PyAny>)>,
    cases: Option<Vec<String>>,
    speeds_rpm: Option<Vec<f64>>,
    supply_hz: Option<Vec<f64>>,
    temperatures_c: Option<Vec<f64>>,
    which: &str,
    threads: usize,
    resume: bool,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(usize, usize, usize, f64)> {
    let cases: Vec<Case> = match cases {
        Some(names) => names
            .iter()
            .map(|c| parse_case(c))
            .collect::<Result<_, _>>()
            .or_raise(py)?,
        None => vec![Case::UmpOnly, Case::NbbOnly, Case::Coupled],
    };
    let points = points(kind, &cases, speeds_rpm, supply_hz, temperatures_c, which).or_raise(py)?;
    let base = Layers {
        config: config.as_deref().map(|c| &c.0),
        set: &set,
    }
    .builder()
    .or_raise(py)?;
    drop(config);
    let watch = Arc::new(Watch::default());
    let options = SweepOptions {
        threads,
        resume,
        progress: Observer::new(Watcher(watch.clone())),
        ..SweepOptions::default()
    };
    type Slot = (Mutex<Option<Result<SweepOutcome, Failure>>>, Condvar);
    let slot: Arc<Slot> = Arc::new((Mutex::new(None), Condvar::new()));
    let worker = {
        let slot = slot.clone();
        std::thread::Builder::new()
            .name("motordyn-sweep".into())
            .spawn(move || {
                let r = guarded(|| Ok(run_sweep(&base, &points, &out, &options)?));
                let (result, done) = &*slot;
                *result.lock().unwrap_or_else(|p| p.into_inner()) = Some(r);
                done.notify_all();
            })
            .map_err(|e| {
                pyo3::exceptions::PyRuntimeError::new_err(format!(
                    "cannot start the sweep's thread: {e}"
                ))
            })?
    };
    let counts = || {
        (
            watch.done.load(Ordering::SeqCst),
            watch.total.load(Ordering::SeqCst),
        )
    };
    let mut reported = None;
    let mut report = |now: (u64, u64)| -> PyResult<()> {
        match &progress {
            Some(callback) if reported != Some(now) && now.1 > 0 => {
                reported = Some(now);
                callback.call1(now).map(drop)
            }
            _ => Ok(()),
        }
    };
    let mut stopped: Option<PyErr> = None;
    let outcome = loop {
        let finished = py.detach(|| {
            let (result, done) = &*slot;
            let guard = result.lock().unwrap_or_else(|p| p.into_inner());
            let (mut guard, _) = done
                .wait_timeout_while(guard, POLL, |r| r.is_none())
                .unwrap_or_else(|p| p.into_inner());
            guard.take()
        });
        if let Some(outcome) = finished {
            break outcome;
        }
        if stopped.is_none() {
            if let Err(e) = py.check_signals().and_then(|()| report(counts())) {
                watch.cancel.store(true, Ordering::SeqCst);
                stopped = Some(e);
            }
        }
    };
    py.detach(|| worker.join())
        .map_err(|_| Failure::Internal("the sweep's thread panicked".into()))
        .or_raise(py)?;
    if let Some(e) = stopped {
        return Err(e);
    }
    let outcome = outcome.or_raise(py)?;
    report(counts())?;
    Ok((
        outcome.records.len(),
        outcome.failed,
        outcome.resumed,
        outcome.wall_s,
    ))
}
