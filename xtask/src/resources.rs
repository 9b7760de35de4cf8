//! What a run used, reported on request: with `XTASK_PEAK_RSS=file` in the
//! environment, the process writes its peak resident set size (Linux's
//! `VmHWM`, in kB) and its wall time into `file` as it ends, whatever the
//! command's outcome; what the test `bounds::every_command_stays_inside_its_memory_bound`
//! reads to measure each command against its memory bound
//! ([`crate::contract`]).

use std::sync::OnceLock;
use std::time::Instant;

/// The environment variable naming the report file.
pub const ENV: &str = "XTASK_PEAK_RSS";

static START: OnceLock<Instant> = OnceLock::new();

/// Note the start of the run (the wall time counts from here).
pub fn start() {
    let _ = START.set(Instant::now());
}

/// This process's peak resident set size in bytes, where the system says
/// (`/proc/self/status`, Linux); `None` elsewhere.
pub fn peak_rss_bytes() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Write the report if [`ENV`] names a file (`{"peak_rss_bytes": …,
/// "seconds": …, "bound_bytes": …, "bound_steps": …}`, the bounds
/// the contract accepted, 0 if it checked none); nothing otherwise, and
/// nothing if it cannot be written (the report must not change the run's
/// outcome).
pub fn report() {
    let Some(path) = std::env::var_os(ENV) else {
        return;
    };
    let seconds = START.get().map_or(0.0, |t| t.elapsed().as_secs_f64());
    let rss = peak_rss_bytes().unwrap_or(0.0);
    let (steps, bytes) = crate::contract::checked().map_or((0.0, 0.0), |c| (c.steps, c.bytes));
    let text = format!(
        "{{\"peak_rss_bytes\": {rss}, \"seconds\": {seconds:.3}, \"bound_bytes\": {bytes}, \
         \"bound_steps\": {steps}}}\n"
    );
    let _ = std::fs::write(path, text);
}
