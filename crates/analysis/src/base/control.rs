//! Cancel and progress for any long computation: one [`Control`] is
//! accepted by sweeps, orbit diagrams and long single runs (a 50 000-unit
//! Lyapunov spectrum), and one [`Cancelled`] type says that it stopped.

use std::sync::atomic::{AtomicBool, Ordering};

/// A computation was cancelled through its [`Control`] before it finished;
/// nothing of it is returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

impl std::fmt::Display for Cancelled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("cancelled")
    }
}

impl std::error::Error for Cancelled {}

/// Cancellation and progress for a long computation.
///
/// # Options
/// * `cancel` — polled between units of work (sweep values, batches of a
///   spectrum); once it reads `true` the computation returns
///   [`Cancelled`] (or [`AnalysisError::Cancelled`](crate::AnalysisError)).
///   Default `None`.
/// * `on_progress` — called once per finished unit of work, from any
///   thread. Default `None`.
#[derive(Clone, Copy, Default)]
pub struct Control<'a> {
    /// Set to request cancellation.
    pub cancel: Option<&'a AtomicBool>,
    /// Called once per finished unit of work.
    pub on_progress: Option<&'a (dyn Fn() + Sync)>,
}

impl std::fmt::Debug for Control<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Control")
            .field("cancel", &self.cancel.map(|c| c.load(Ordering::Relaxed)))
            .field("on_progress", &self.on_progress.is_some())
            .finish()
    }
}

impl Control<'_> {
    /// True once cancellation was requested.
    #[inline]
    pub fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// `Err(Cancelled)` once cancellation was requested.
    ///
    /// # Errors
    /// As described.
    #[inline]
    pub fn check(&self) -> Result<(), Cancelled> {
        if self.cancelled() {
            Err(Cancelled)
        } else {
            Ok(())
        }
    }

    /// Report one finished unit of work.
    #[inline]
    pub fn tick(&self) {
        if let Some(p) = self.on_progress {
            p();
        }
    }
}
