//! Ctrl-C handling without a dependency: the first SIGINT sets a flag that
//! long computations poll (they then stop and return `Cancelled`, having
//! written nothing partial, since every write is atomic); a second SIGINT
//! exits at once.

use std::sync::atomic::{AtomicBool, Ordering};

static CANCELLED: AtomicBool = AtomicBool::new(false);

/// The process-wide cancellation flag.
pub fn flag() -> &'static AtomicBool {
    &CANCELLED
}

#[cfg(unix)]
mod imp {
    use super::*;

    const SIGINT: i32 = 2;

    extern "C" {
        fn signal(signum: i32, handler: extern "C" fn(i32)) -> usize;
        fn _exit(status: i32) -> !;
    }

    extern "C" fn on_sigint(_: i32) {
        // only async-signal-safe work here: an atomic swap, or _exit
        if CANCELLED.swap(true, Ordering::SeqCst) {
            unsafe { _exit(130) }
        }
    }

    pub fn install() {
        // SAFETY: `signal` is the C library's; the handler only performs an
        // atomic operation or `_exit`, both async-signal-safe.
        unsafe {
            signal(SIGINT, on_sigint);
        }
    }
}

#[cfg(not(unix))]
mod imp {
    pub fn install() {}
}

/// Install the SIGINT handler (Unix; a no-op elsewhere, where Ctrl-C simply
/// terminates — still without partial files, only stray temporaries that
/// the next run removes).
pub fn install_handler() {
    imp::install();
}
