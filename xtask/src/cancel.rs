//! Ctrl-C and SIGTERM handling without a dependency: the first SIGINT or
//! SIGTERM (what `timeout` and CI send) sets the process-wide
//! [`analysis::interrupt_flag`] and records the signal. Every loop polls
//! it and every integration step looks at it, so the longest single run
//! stops at its next step (it then returns `Cancelled`, or ends as an
//! `Interrupted` escape that the atomic output refuses to write: nothing
//! partial or computed after the signal reaches a file); a second signal
//! exits at once. The process then exits with 128 + the signal number
//! (130 after SIGINT, 143 after SIGTERM), whatever the run returned.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

use analysis::Control;

static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// SIGINT's number.
pub const SIGINT: i32 = 2;
/// SIGTERM's number.
pub const SIGTERM: i32 = 15;

/// The process-wide cancellation flag: [`analysis::interrupt_flag`].
pub fn flag() -> &'static AtomicBool {
    analysis::interrupt_flag()
}

/// The [`Control`] of a computation that only polls [`flag`] (no progress
/// callback).
pub fn control() -> Control<'static> {
    Control {
        cancel: Some(flag()),
        on_progress: None,
    }
}

/// The first signal that cancelled the run, if any.
pub fn signal() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// Record `signum` as received (what the handler does): sets the flag and,
/// for the first signal, remembers it. Returns whether the flag was already
/// set.
pub fn note_signal(signum: i32) -> bool {
    let _ = SIGNAL.compare_exchange(0, signum, Ordering::SeqCst, Ordering::SeqCst);
    flag().swap(true, Ordering::SeqCst)
}

/// The exit code a cancelled process must end with: 128 + the signal
/// (130 after SIGINT, 143 after SIGTERM); `None` if no signal arrived.
pub fn exit_code() -> Option<i32> {
    signal().map(|s| 128 + s)
}

#[cfg(unix)]
mod imp {
    use super::*;

    extern "C" {
        fn signal(signum: i32, handler: extern "C" fn(i32)) -> usize;
        fn _exit(status: i32) -> !;
    }

    extern "C" fn on_signal(signum: i32) {
        // only async-signal-safe work here: atomic operations, or _exit
        if note_signal(signum) {
            unsafe { _exit(128 + signum) }
        }
    }

    pub fn install() {
        // SAFETY: `signal` is the C library's; the handler only performs
        // atomic operations or `_exit`, all async-signal-safe.
        unsafe {
            signal(SIGINT, on_signal);
            signal(SIGTERM, on_signal);
        }
    }
}

#[cfg(not(unix))]
mod imp {
    pub fn install() {}
}

/// Install the SIGINT and SIGTERM handler (Unix; a no-op elsewhere, where
/// Ctrl-C simply terminates — still without partial files, only stray
/// temporaries that the next run removes).
pub fn install_handler() {
    imp::install();
    // a computation stopped mid-way may end in a panic of code that
    // assumed it would finish (an `expect` on a result the interrupt
    // emptied): after a signal that is the stop, not a bug, and exits as
    // the stop does
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| match exit_code() {
        Some(code) => {
            eprintln!("cancelled: nothing partial was written");
            std::process::exit(code)
        }
        None => default(info),
    }));
}
