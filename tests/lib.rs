//! Helpers for the end-to-end tests (which live beside this file).

use std::path::PathBuf;

/// A fresh, empty directory for one test, under cargo's per-target temp
/// directory (or the system one), removed first if a previous run left it.
pub fn scratch_dir(name: &str) -> PathBuf {
    let base = option_env!("CARGO_TARGET_TMPDIR")
        .map(PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let dir = base.join(format!("e2e-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

/// Run `cargo xtask <args>` in-process.
pub fn xtask(args: &[&str]) -> Result<xtask::Report, xtask::XtaskError> {
    let mut argv = vec!["xtask"];
    argv.extend_from_slice(args);
    xtask::run(argv)
}
