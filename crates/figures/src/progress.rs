//! Progress bars for long computations: [`Progress`] (stderr, hidden when
//! stderr is not a terminal) and [`Progress::run`], which draws one bar
//! over a computation that polls a cancel flag.

use std::sync::atomic::AtomicBool;

use analysis::Control;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Progress reporting for long computations (stderr, hidden when stderr is
/// not a terminal).
#[derive(Debug, Clone)]
pub struct Progress {
    multi: MultiProgress,
}

impl Progress {
    /// Progress bars on stderr (drawn only on a terminal).
    pub fn stderr() -> Self {
        Self {
            multi: MultiProgress::with_draw_target(ProgressDrawTarget::stderr()),
        }
    }

    /// No output at all.
    pub fn hidden() -> Self {
        Self {
            multi: MultiProgress::with_draw_target(ProgressDrawTarget::hidden()),
        }
    }

    /// A bar of `len` units labelled `label`.
    pub fn bar(&self, len: u64, label: &str) -> ProgressBar {
        let style = ProgressStyle::with_template(
            "{prefix:>14} [{bar:30}] {pos}/{len} {msg} ({elapsed}, eta {eta})",
        )
        .map(|s| s.progress_chars("=> "))
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        let pb = self.multi.add(ProgressBar::new(len));
        pb.set_style(style);
        pb.set_prefix(label.to_string());
        pb
    }

    /// `f` under a bar of `len` units labelled `label`: the [`Control`] it
    /// is handed polls `cancel` and advances the bar by one per progress
    /// tick; the bar is cleared when `f` returns.
    pub fn run<R>(
        &self,
        len: u64,
        label: &str,
        cancel: &AtomicBool,
        f: impl FnOnce(&Control<'_>) -> R,
    ) -> R {
        let bar = self.bar(len, label);
        let tick = || bar.inc(1);
        let ctl = Control {
            cancel: Some(cancel),
            on_progress: Some(&tick),
        };
        let r = f(&ctl);
        bar.finish_and_clear();
        r
    }

    /// The underlying indicatif handle.
    pub fn multi(&self) -> &MultiProgress {
        &self.multi
    }

    /// Print a line without breaking the bars (plain stderr when hidden).
    pub fn println(&self, line: &str) {
        if self.multi.is_hidden() {
            eprintln!("{line}");
        } else {
            let _ = self.multi.println(line);
        }
    }
}
