//! Feedback on long loads: a progress bar on stderr, drawn only when stderr is a terminal and
//! the work has already run for about a second, so quick loads and redirected output stay
//! quiet.
//!
//! A loader makes one [`Progress`] per file with the total it will count to (bytes read or
//! parsed) and calls [`Progress::set`] as it goes; `set` takes `&self` and is cheap (an
//! atomic store and, at most once a frame, a redraw), so the threads of a parallel parse
//! can share one. The bar disappears when the value is dropped. A command that works through
//! a list of steps (scenes, combinations, frames) makes one with [`Progress::steps`] and
//! calls [`Progress::step`] after each.

use std::io::IsTerminal;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long work runs before its bar appears.
const DELAY: Duration = Duration::from_secs(1);

/// What a [`Progress`] counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Unit {
    Bytes,
    Steps,
}

/// The progress of one long piece of work (see the module documentation).
pub(crate) struct Progress {
    label: String,
    total: u64,
    /// What is counted: bytes of a file, or steps of a command.
    unit: Unit,
    start: Instant,
    done: AtomicU64,
    /// Whether a bar may be drawn at all (stderr is a terminal).
    enabled: bool,
    bar: OnceLock<ProgressBar>,
    finished: AtomicBool,
}

impl Progress {
    /// Progress over `total` bytes of `label` (a file name).
    pub(crate) fn bytes(label: impl Into<String>, total: u64) -> Self {
        Progress {
            label: label.into(),
            total,
            unit: Unit::Bytes,
            start: Instant::now(),
            done: AtomicU64::new(0),
            enabled: std::io::stderr().is_terminal(),
            bar: OnceLock::new(),
            finished: AtomicBool::new(false),
        }
    }

    /// Progress over `total` steps of a command (`label` says what: "accuracy: GL against
    /// the reference"); [`Progress::step`] counts one.
    pub(crate) fn steps(label: impl Into<String>, total: u64) -> Self {
        let mut p = Self::bytes(label, total);
        p.unit = Unit::Steps;
        p
    }

    /// Records one more step done.
    pub(crate) fn step(&self) {
        self.add(1);
    }

    /// Progress that never draws (tests, and callers that report in their own way).
    pub(crate) fn hidden() -> Self {
        let mut p = Self::bytes("", 0);
        p.enabled = false;
        p
    }

    /// Records that `done` of the total is done (the largest value given so far counts).
    pub(crate) fn set(&self, done: u64) {
        let done = self.done.fetch_max(done, Ordering::Relaxed).max(done);
        if !self.enabled || self.finished.load(Ordering::Relaxed) {
            return;
        }
        if let Some(bar) = self.bar.get() {
            bar.set_position(done);
        } else if self.start.elapsed() >= DELAY {
            let bar = self.bar.get_or_init(|| self.make_bar());
            bar.set_position(done);
        }
    }

    /// Adds `n` to the amount done (for parallel workers that each count their own share).
    pub(crate) fn add(&self, n: u64) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        self.set(done);
    }

    /// How much has been recorded as done.
    #[cfg(test)]
    pub(crate) fn done(&self) -> u64 {
        self.done.load(Ordering::Relaxed)
    }

    /// Whether a bar has been drawn (never when stderr is not a terminal).
    #[cfg(test)]
    pub(crate) fn shown(&self) -> bool {
        self.bar.get().is_some()
    }

    fn make_bar(&self) -> ProgressBar {
        let bar =
            ProgressBar::with_draw_target(Some(self.total), ProgressDrawTarget::stderr_with_hz(10));
        let (template, message) = match self.unit {
            Unit::Bytes => (
                "{msg} [{bar:30}] {bytes}/{total_bytes} ({bytes_per_sec}, {eta} left)",
                format!("loading {}", self.label),
            ),
            Unit::Steps => (
                "{msg} [{bar:30}] {pos}/{len} ({elapsed} so far, {eta} left)",
                self.label.clone(),
            ),
        };
        let style = ProgressStyle::with_template(template)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        bar.set_style(style);
        bar.set_message(message);
        bar
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finished.store(true, Ordering::Relaxed);
        if let Some(bar) = self.bar.get() {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hidden_progress_counts_but_never_draws() {
        let p = Progress::hidden();
        p.set(10);
        p.add(5);
        p.set(3); // an older value from another worker does not move it back
        assert_eq!(p.done(), 15);
        assert!(!p.shown());
    }

    #[test]
    fn steps_count_one_at_a_time_and_draw_after_the_delay() {
        let mut p = Progress::steps("accuracy", 3);
        p.enabled = true;
        p.step();
        assert_eq!(p.done(), 1);
        assert!(!p.shown(), "a bar appeared before a second had passed");
        p.start -= DELAY;
        p.step();
        assert_eq!(p.done(), 2);
        assert!(p.shown(), "no bar after the delay on a terminal");
        assert_eq!(p.bar.get().and_then(ProgressBar::length), Some(3));
        assert_eq!(p.bar.get().map(ProgressBar::position), Some(2));
    }

    #[test]
    fn no_bar_before_the_delay() {
        let mut p = Progress::bytes("x", 100);
        p.enabled = true;
        p.set(50);
        assert!(!p.shown(), "a bar appeared before a second had passed");
        p.start -= DELAY;
        p.set(60);
        assert!(p.shown(), "no bar after the delay on a terminal");
    }
}
