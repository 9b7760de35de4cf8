//! Atomic file output under a root directory chosen by the caller.
//!
//! Every file is written to a temporary sibling (`.tmp-<pid>-<n>-<name>`,
//! same extension) and renamed into place, so an interrupted run never
//! leaves a truncated figure, table or data file: a reader sees the old
//! file or the new one.
//!
//! **The interrupt gate.** Once the process-wide
//! [`analysis::interrupt_flag`] is set (Ctrl-C, SIGTERM), every
//! integration in progress ends at its next step as an `Interrupted`
//! escape, so what is computed after it means nothing: no file is renamed
//! into place after the flag is set ([`FigureError::Cancelled`], the
//! temporary removed). The flag is read after the file is filled, so a
//! file that is renamed was computed entirely before it. Only a record of
//! what was written (a manifest) passes the gate
//! ([`Output::write_record`]).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::FigureError;

/// Prefix of temporary files; anything starting with it is garbage from an
/// interrupted run and may be deleted ([`Output::remove_stale_temporaries`]).
pub const TEMP_PREFIX: &str = ".tmp-";

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Where generated files go. Figure modules name files relative to the
/// root (`"printed/fig4.png"`); the root itself is decided by the xtask.
#[derive(Debug, Clone)]
pub struct Output {
    root: PathBuf,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> FigureError + '_ {
    move |source| FigureError::Io {
        path: path.to_path_buf(),
        source,
    }
}

impl Output {
    /// Output under `root` (created on first write).
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into() }
    }

    /// The root directory.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Absolute path of a relative name.
    pub fn path(&self, rel: &str) -> PathBuf {
        self.root.join(rel)
    }

    /// Write `bytes` to `rel` atomically. Returns `rel` for the manifest.
    ///
    /// # Errors
    /// [`FigureError::Io`] naming the file.
    pub fn write(&self, rel: &str, bytes: &[u8]) -> Result<String, FigureError> {
        self.write_with(rel, |tmp| std::fs::write(tmp, bytes).map_err(io_err(tmp)))
    }

    /// Let `fill` create the file at a temporary path (same directory, same
    /// extension), then rename it to `rel`. On error the temporary is
    /// removed and the destination is untouched.
    ///
    /// # Errors
    /// Whatever `fill` returns, or [`FigureError::Io`] naming the file.
    pub fn write_with(
        &self,
        rel: &str,
        fill: impl FnOnce(&Path) -> Result<(), FigureError>,
    ) -> Result<String, FigureError> {
        self.commit(rel, fill, true)
    }

    /// Write a record of what was written (a manifest) to `rel`
    /// atomically, even after the process-wide interrupt (see the module
    /// docs): never for a result.
    ///
    /// # Errors
    /// [`FigureError::Io`] naming the file.
    pub fn write_record(&self, rel: &str, bytes: &[u8]) -> Result<String, FigureError> {
        self.commit(
            rel,
            |tmp| std::fs::write(tmp, bytes).map_err(io_err(tmp)),
            false,
        )
    }

    fn commit(
        &self,
        rel: &str,
        fill: impl FnOnce(&Path) -> Result<(), FigureError>,
        gated: bool,
    ) -> Result<String, FigureError> {
        let dest = self.path(rel);
        let dir = dest.parent().unwrap_or(&self.root).to_path_buf();
        std::fs::create_dir_all(&dir).map_err(io_err(&dir))?;
        let name = dest
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!("{TEMP_PREFIX}{}-{n}-{name}", std::process::id()));
        let result = fill(&tmp).and_then(|()| {
            // read after the fill: a file renamed was computed before it
            if gated && analysis::interrupt_flag().load(Ordering::SeqCst) {
                return Err(FigureError::Cancelled);
            }
            std::fs::rename(&tmp, &dest).map_err(io_err(&dest))
        });
        if result.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        result.map(|()| rel.to_string())
    }

    /// Write `lines` to `rel` atomically, each followed by a newline,
    /// streamed through a buffer (for data files of millions of rows).
    /// Returns `rel`.
    ///
    /// # Errors
    /// [`FigureError::Io`] naming the file.
    pub fn write_lines<L: std::fmt::Display>(
        &self,
        rel: &str,
        lines: impl IntoIterator<Item = L>,
    ) -> Result<String, FigureError> {
        let dest = self.path(rel);
        self.write_with(rel, |tmp| {
            let file = std::fs::File::create(tmp).map_err(io_err(&dest))?;
            let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
            for line in lines {
                writeln!(w, "{line}").map_err(io_err(&dest))?;
            }
            w.flush().map_err(io_err(&dest))
        })
    }

    /// Delete temporaries left by interrupted runs anywhere under the root.
    /// Returns how many were removed.
    pub fn remove_stale_temporaries(&self) -> usize {
        fn walk(dir: &Path, n: &mut usize) {
            let Ok(entries) = std::fs::read_dir(dir) else {
                return;
            };
            for e in entries.flatten() {
                let p = e.path();
                if p.is_dir() {
                    walk(&p, n);
                } else if e.file_name().to_string_lossy().starts_with(TEMP_PREFIX)
                    && std::fs::remove_file(&p).is_ok()
                {
                    *n += 1;
                }
            }
        }
        let mut n = 0;
        walk(&self.root, &mut n);
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("figures-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let root = scratch("fail");
        let out = Output::new(&root);
        out.write("a/b.txt", b"old").unwrap();
        let r = out.write_with("a/b.txt", |tmp| {
            std::fs::write(tmp, b"half").unwrap();
            Err(FigureError::Cancelled)
        });
        assert!(matches!(r, Err(FigureError::Cancelled)));
        assert_eq!(std::fs::read(root.join("a/b.txt")).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(root.join("a")).unwrap().count(), 1);
        std::fs::remove_dir_all(root).unwrap();
    }

    #[test]
    fn stale_temporaries_are_removed() {
        let root = scratch("stale");
        let out = Output::new(&root);
        out.write("x/keep.csv", b"1").unwrap();
        std::fs::write(root.join("x/.tmp-1-2-fig.png"), b"junk").unwrap();
        assert_eq!(out.remove_stale_temporaries(), 1);
        assert!(root.join("x/keep.csv").exists());
        std::fs::remove_dir_all(root).unwrap();
    }
}
