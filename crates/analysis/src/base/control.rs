//! Cancel and progress for any long computation: one [`Control`] is
//! accepted by sweeps, orbit diagrams and long single runs (a 50 000-unit
//! Lyapunov spectrum), and one [`Cancelled`] type says that it stopped.
//!
//! Beside it, one process-wide [`interrupt_flag`]: what a command-line
//! front end sets on Ctrl-C or SIGTERM. Every integration step of this
//! crate looks at it (through [`EscapeBound`](crate::EscapeBound), the one
//! place every integration passes), so that a single long run — one
//! Lyapunov spectrum, one orbit of 10⁹ steps, one Newton step — stops at
//! its next step, not at its end; every [`Control`] reads it as a
//! cancellation too. A run stopped this way ends as an escape with reason
//! [`EscapeReason::Interrupted`](crate::EscapeReason::Interrupted): its
//! result means nothing, and a front end that raised the flag must not
//! write it (the `figures` crate's atomic output refuses to).

use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// The process-wide interrupt: once set (a signal handler may set it:
/// an atomic store is async-signal-safe), every integration in progress
/// stops at its next step with [`EscapeReason::Interrupted`](crate::EscapeReason::Interrupted)
/// and every [`Control`] reads as cancelled. It is never cleared: a
/// process that raised it is ending.
pub fn interrupt_flag() -> &'static AtomicBool {
    &INTERRUPT
}

/// True once the process-wide [`interrupt_flag`] was set.
#[inline(always)]
pub fn interrupted() -> bool {
    INTERRUPT.load(Ordering::Relaxed)
}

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
///   spectrum), as is the process-wide [`interrupt_flag`]; once either
///   reads `true` the computation returns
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
    /// True once cancellation was requested, through `cancel` or the
    /// process-wide [`interrupt_flag`].
    #[inline]
    pub fn cancelled(&self) -> bool {
        interrupted() || self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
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
