//! Helpers for the end-to-end tests (which live beside this file).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh, empty directory for one test, removed when dropped.
///
/// It lives under cargo's per-target temp directory (or the system one) and
/// its name carries the process id and a per-process counter, so two test
/// runs at once (or two tests with one name) never share a directory.
#[derive(Debug)]
pub struct Scratch {
    dir: PathBuf,
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.dir
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.dir
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// A [`Scratch`] directory named after `name`.
pub fn scratch_dir(name: &str) -> Scratch {
    let base = option_env!("CARGO_TARGET_TMPDIR")
        .map(PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = base.join(format!("e2e-{name}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    Scratch { dir }
}

/// The workspace root (the parent of this package's directory).
pub fn workspace_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent().unwrap_or(here).to_path_buf()
}

/// Run `cargo xtask <args>` in-process.
pub fn xtask(args: &[&str]) -> Result<xtask::Report, xtask::XtaskError> {
    let mut argv = vec!["xtask"];
    argv.extend_from_slice(args);
    xtask::run(argv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scratch_dirs_are_unique_and_removed() {
        let a = scratch_dir("same");
        let b = scratch_dir("same");
        assert_ne!(&*a, &*b);
        assert!(a
            .to_string_lossy()
            .contains(&std::process::id().to_string()));
        let path = a.to_path_buf();
        drop(a);
        assert!(!path.exists());
    }
}
