//! The one output file of `plane`, `basins` and `merge`: `--out` as given
//! (relative to the caller's working directory) or a default under the
//! workspace's `target/`, checked before any work (not a directory, in a
//! directory that can be written), and written atomically (a stopped run
//! leaves no partial file).

use std::io::Write;
use std::path::{Path, PathBuf};

use analysis::Shard;
use figures::{FigureError, Output};

use crate::error::XtaskError;
use crate::lock::check_writable;
use crate::paths;

/// A command's output file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutFile {
    path: PathBuf,
}

impl OutFile {
    /// `--out` as given on the command line.
    pub fn given(out: &Path) -> OutFile {
        OutFile {
            path: paths::from_cli(out),
        }
    }

    /// `--out` as given, or by default `target/<dir>/<stem>[_K-of-N].csv`
    /// in the workspace, tagged with `shard` if there is one.
    pub fn given_or(out: Option<&Path>, dir: &str, stem: &str, shard: Option<Shard>) -> OutFile {
        match out {
            Some(p) => OutFile::given(p),
            None => {
                let tag = shard.map_or(String::new(), |s| format!("_{}-of-{}", s.index, s.count));
                OutFile {
                    path: paths::workspace_root()
                        .join("target")
                        .join(dir)
                        .join(format!("{stem}{tag}.csv")),
                }
            }
        }
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Its directory (`.` if it has none).
    pub fn dir(&self) -> PathBuf {
        self.path
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
    }

    /// Its file name, or `fallback` if it has none.
    pub fn name(&self, fallback: &str) -> String {
        self.path
            .file_name()
            .map_or_else(|| fallback.into(), |n| n.to_string_lossy().into_owned())
    }

    /// [`check_not_dir`](OutFile::check_not_dir), then
    /// [`check_dir_writable`](OutFile::check_dir_writable).
    ///
    /// # Errors
    /// As both.
    pub fn check(&self) -> Result<(), XtaskError> {
        self.check_not_dir()?;
        self.check_dir_writable()
    }

    /// Refuse an existing directory.
    ///
    /// # Errors
    /// [`XtaskError::PlaneInput`] naming `--out`.
    pub fn check_not_dir(&self) -> Result<(), XtaskError> {
        if self.path.is_dir() {
            return Err(XtaskError::input(
                "--out",
                format!("{} is a directory, not a file", self.path.display()),
            ));
        }
        Ok(())
    }

    /// Check, writing nothing, that the file's directory can be written
    /// ([`check_writable`]).
    ///
    /// # Errors
    /// [`XtaskError::OutDir`].
    pub fn check_dir_writable(&self) -> Result<(), XtaskError> {
        check_writable(&self.dir())
    }

    /// Write the file atomically through a buffered writer that `fill`
    /// writes to; an I/O error names the file ([`OutFile::io_error`]).
    ///
    /// # Errors
    /// `fill`'s error, or the file's.
    pub fn write_streamed(
        &self,
        fallback: &str,
        fill: impl FnOnce(&mut (dyn Write + Send)) -> Result<(), FigureError>,
    ) -> Result<(), FigureError> {
        let io = |e| self.io_error(e);
        Output::new(self.dir()).write_with(&self.name(fallback), |tmp| {
            let file = std::fs::File::create(tmp).map_err(io)?;
            let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
            fill(&mut w)?;
            w.flush().map_err(io)
        })?;
        Ok(())
    }

    /// An I/O error while writing this file, naming it.
    pub fn io_error(&self, source: std::io::Error) -> FigureError {
        FigureError::Io {
            path: self.path.clone(),
            source,
        }
    }
}
