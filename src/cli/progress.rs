//! The progress bar of long batch runs: on stderr, only when stderr is a terminal and `--quiet` is not
//! given, and only once the work has run for half a second (short runs print nothing).

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Work that has run this long gets a visible bar.
const SHOW_AFTER: Duration = Duration::from_millis(500);

pub(crate) struct Progress {
    bar: Option<ProgressBar>,
    shown: AtomicBool,
}

impl Progress {
    /// A bar for `total` items (segments and patches), hidden for now.
    pub(crate) fn new(total: usize, quiet: bool) -> Self {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::hidden());
            if let Ok(style) = ProgressStyle::with_template("{prefix} {wide_bar} {pos}/{len} ({eta} left)") {
                bar.set_style(style);
            }
            bar.set_prefix("fairing");
            bar
        });
        Progress { bar, shown: AtomicBool::new(false) }
    }

    /// `k` more items done (from any thread).
    pub(crate) fn inc(&self, k: usize) {
        let Some(bar) = &self.bar else { return };
        bar.inc(k as u64);
        if bar.elapsed() >= SHOW_AFTER && !self.shown.swap(true, Ordering::Relaxed) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    /// Remove the bar (the report follows on stdout).
    pub(crate) fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
