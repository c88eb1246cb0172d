//! Progress of a long job (a sweep's points, a calibration's simulations), reported to an
//! observer that the caller supplies: the library prints nothing itself. The command line shows a
//! progress bar through it; a notebook or another program can log or ignore it, and can ask a
//! sweep to stop ([`Progress::cancelled`]).

use std::fmt;
use std::sync::Arc;

/// An observer of a job's progress. Its methods are called from worker threads, so it is `Sync`;
/// every method has an empty default.
pub trait Progress: Send + Sync {
    /// The job starts with `total` units of work (`None`: not known up front), `done` of them
    /// already finished (resumed).
    fn start(&self, total: Option<u64>, done: u64) {
        let _ = (total, done);
    }
    /// Work on the unit named `label` begins.
    fn working_on(&self, label: &str) {
        let _ = label;
    }
    /// `units` more units are finished.
    fn advance(&self, units: u64) {
        let _ = units;
    }
    /// The job is over (finished or failed).
    fn finish(&self) {}
    /// Whether the caller asks the job to stop. A sweep asks before each point: once this is
    /// true it starts no further point, lets the running ones finish (their files are kept, so
    /// resuming continues from them) and returns `Error::Cancelled`. A notebook sets it on
    /// Ctrl-C. The default never asks.
    fn cancelled(&self) -> bool {
        false
    }
}

/// The observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}

/// A shared observer, as options structs hold it: cloned with the options, and shown by
/// `Debug` without its contents.
#[derive(Clone)]
pub struct Observer(pub Arc<dyn Progress>);

impl Observer {
    /// Wrap `progress`.
    pub fn new(progress: impl Progress + 'static) -> Self {
        Observer(Arc::new(progress))
    }
}

impl Default for Observer {
    fn default() -> Self {
        Observer::new(Silent)
    }
}

impl fmt::Debug for Observer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Observer")
    }
}

impl std::ops::Deref for Observer {
    type Target = dyn Progress;
    fn deref(&self) -> &Self::Target {
        &*self.0
    }
}
