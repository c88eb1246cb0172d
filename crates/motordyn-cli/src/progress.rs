//! The terminal's progress bar: the library reports progress to an observer, and the command line
//! draws it with indicatif on stderr, only when stderr is a terminal.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};
use motordyn::progress::{Observer, Progress};

/// A bar (or a spinner, when the total is not known) drawn by indicatif.
pub struct Bar {
    bar: ProgressBar,
    template_known: &'static str,
    template_unknown: &'static str,
}

impl Bar {
    /// A bar over a sweep's points.
    pub fn points() -> Observer {
        Self::observer(
            "{bar:40} {pos}/{len} points, ETA {eta} — {msg}",
            "{spinner} {pos} points, {elapsed} — {msg}",
        )
    }

    /// A bar over a fault dataset's records.
    pub fn records() -> Observer {
        Self::observer(
            "{bar:40} {pos}/{len} records, ETA {eta} — {msg}",
            "{spinner} {pos} records, {elapsed} — {msg}",
        )
    }

    /// A spinner over a calibration's simulations.
    pub fn simulations() -> Observer {
        Self::observer(
            "{bar:40} {pos}/{len} simulations, ETA {eta} — calibrating",
            "{spinner} {pos} simulations, {elapsed} — calibrating",
        )
    }

    /// A bar over a transient's simulated seconds.
    pub fn seconds() -> Observer {
        Self::observer(
            "{bar:40} {pos}/{len} s simulated, ETA {eta}",
            "{spinner} {pos} s simulated, {elapsed}",
        )
    }

    fn observer(template_known: &'static str, template_unknown: &'static str) -> Observer {
        if !std::io::stderr().is_terminal() {
            return Observer::default();
        }
        Observer::new(Bar {
            bar: ProgressBar::hidden(),
            template_known,
            template_unknown,
        })
    }
}

impl Progress for Bar {
    fn start(&self, total: Option<u64>, done: u64) {
        let template = match total {
            Some(n) => {
                self.bar.set_length(n);
                self.template_known
            }
            None => self.template_unknown,
        };
        self.bar
            .set_style(ProgressStyle::with_template(template).expect("static template"));
        self.bar.set_position(done);
        self.bar
            .set_draw_target(indicatif::ProgressDrawTarget::stderr());
    }
    fn working_on(&self, label: &str) {
        self.bar.set_message(label.to_string());
    }
    fn advance(&self, units: u64) {
        self.bar.inc(units);
    }
    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
