//! Errors of the xtask, each naming the file, option or value at fault.

use std::path::PathBuf;

/// Why a command failed.
#[derive(Debug)]
pub enum XtaskError {
    /// Bad command line (clap's message, with usage).
    Usage(clap::Error),
    /// The parameter file does not exist or cannot be read.
    ParamsFile {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The parameter file is invalid.
    Params {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the field.
        error: model::ParamsError,
    },
    /// The claims ledger cannot be read.
    LedgerFile {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The claims ledger is invalid.
    Ledger {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        error: figures::ledger::LedgerError,
    },
    /// `--only` named an id that is not in the registry.
    UnknownFigure {
        /// The id.
        id: String,
    },
    /// `--variant` named an unknown variant.
    UnknownVariant(String),
    /// `--threads 0` or a thread pool that could not start.
    Threads(String),
    /// A figure failed.
    Figure {
        /// Registry id.
        id: String,
        /// Variant, or `all`.
        variant: String,
        /// The cause.
        error: figures::FigureError,
    },
    /// Writing the manifest failed.
    Manifest(figures::FigureError),
    /// The audit failed.
    Audit(figures::FigureError),
    /// The claims ledger does not cover the audit's evaluators (or the
    /// reverse): found before any work.
    LedgerCoverage {
        /// The file.
        path: PathBuf,
        /// The coverage error.
        error: figures::FigureError,
    },
    /// The output directory cannot be used (a file, under a file, not
    /// writable).
    OutDir {
        /// The directory.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Another run holds the output directory.
    Locked {
        /// The directory.
        dir: PathBuf,
        /// The pid in the lock file, if readable.
        pid: Option<u32>,
        /// The lock file.
        lock: PathBuf,
    },
    /// The inputs exceed a cost budget ([`figures::budget::check`]).
    Budget(figures::FigureError),
    /// `--check` was combined with options that change the run (named).
    CheckConflict(String),
    /// The scratch directory of `--check` could not be prepared or read.
    Scratch {
        /// The directory.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A bad option of `plane` or `merge` (named).
    PlaneInput {
        /// The option, e.g. `--x`.
        option: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A plane file that cannot be read or is not one.
    PlaneFile {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The run would exceed its command's work or memory bound
    /// ([`crate::contract`]): found before any work.
    Contract {
        /// The command, e.g. `plane`.
        command: &'static str,
        /// The estimate, the bound and how to lower the request.
        message: String,
    },
    /// A plane file that is not one, or has a bad line: the reader's
    /// message, naming the file and the line.
    PlaneFormat(String),
    /// A set of shards that does not merge (missing, duplicated, mismatched).
    Merge(analysis::ShardError),
    /// `--check`: the committed artifacts are not what the code produces.
    Stale {
        /// Every difference, in path order.
        findings: Vec<crate::compare::Finding>,
        /// Where the regenerated tree is.
        scratch: PathBuf,
    },
}

impl std::fmt::Display for XtaskError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            XtaskError::Usage(e) => write!(f, "{e}"),
            XtaskError::ParamsFile { path, source } => {
                write!(f, "parameter file {}: {source}", path.display())
            }
            XtaskError::Params { path, error } => {
                write!(f, "parameter file {}: {error}", path.display())
            }
            XtaskError::LedgerFile { path, source } => {
                write!(f, "claims ledger {}: {source}", path.display())
            }
            XtaskError::Ledger { path, error } => {
                write!(f, "claims ledger {}: {error}", path.display())
            }
            XtaskError::UnknownFigure { id } => {
                let mut known: Vec<&str> = figures::FIGURES.iter().map(|f| f.id).collect();
                known.push(crate::cli::AUDIT_ID);
                write!(
                    f,
                    "--only: unknown id `{id}`; known ids: {}",
                    known.join(", ")
                )
            }
            XtaskError::UnknownVariant(msg) => write!(f, "--variant: {msg}"),
            XtaskError::Threads(msg) => write!(f, "--threads: {msg}"),
            XtaskError::Figure { id, variant, error } => write!(f, "{id} ({variant}): {error}"),
            XtaskError::Manifest(e) => write!(f, "manifest: {e}"),
            // the figures crate's audit errors already say `audit:`
            XtaskError::Audit(e @ figures::FigureError::Audit { .. }) => write!(f, "{e}"),
            XtaskError::Audit(e) => write!(f, "audit: {e}"),
            XtaskError::LedgerCoverage { path, error } => {
                write!(f, "claims ledger {}: {error}", path.display())
            }
            XtaskError::OutDir { path, message } => {
                write!(f, "--out {}: {message}", path.display())
            }
            XtaskError::Locked { dir, pid, lock } => {
                let by = pid.map_or("another run".to_string(), |p| format!("pid {p}"));
                write!(
                    f,
                    "output directory {} is in use by {by} (lock file {}); wait for that \
                     run to end, or remove the lock file if no such run exists",
                    dir.display(),
                    lock.display()
                )
            }
            XtaskError::Budget(e) => write!(f, "{e}"),
            XtaskError::PlaneInput { option, message } => write!(f, "{option}: {message}"),
            XtaskError::PlaneFile { path, message } => {
                write!(f, "plane file {}: {message}", path.display())
            }
            XtaskError::PlaneFormat(message) => write!(f, "plane file {message}"),
            XtaskError::Merge(e) => write!(f, "merge: {e}"),
            XtaskError::Contract { command, message } => write!(f, "{command}: {message}"),
            XtaskError::CheckConflict(opts) => write!(
                f,
                "--check regenerates exactly what a plain `cargo xtask figures` writes; \
                 it cannot be combined with {opts}"
            ),
            XtaskError::Scratch { path, source } => {
                write!(f, "--check scratch directory {}: {source}", path.display())
            }
            XtaskError::Stale { findings, scratch } => {
                writeln!(
                    f,
                    "stale: {} difference(s) between the committed artifacts and what the \
                     committed code produces:",
                    findings.len()
                )?;
                for x in findings {
                    writeln!(f, "  - {x}")?;
                }
                write!(
                    f,
                    "(regenerated files: {}; to fix: commit your changes, run \
                     `cargo xtask figures`, commit its outputs)",
                    scratch.display()
                )
            }
        }
    }
}

impl std::error::Error for XtaskError {}

impl XtaskError {
    /// A bad option value ([`XtaskError::PlaneInput`]): `option` and what
    /// is wrong with it.
    pub fn input(option: &'static str, message: impl std::fmt::Display) -> XtaskError {
        XtaskError::PlaneInput {
            option,
            message: message.to_string(),
        }
    }

    /// A failed computation or write of artifact `id` for `variant`
    /// ([`XtaskError::Figure`]).
    pub fn figure(id: &str, variant: &str, error: impl Into<figures::FigureError>) -> XtaskError {
        XtaskError::Figure {
            id: id.into(),
            variant: variant.into(),
            error: error.into(),
        }
    }

    /// Process exit code: 2 for usage errors (as clap), 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        match self {
            XtaskError::Usage(e) => e.exit_code(),
            XtaskError::CheckConflict(_)
            | XtaskError::PlaneInput { .. }
            | XtaskError::Contract { .. } => 2,
            _ => 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_audit_error_says_audit_once() {
        let e = XtaskError::Audit(figures::FigureError::Audit {
            what: "equilibrium table".into(),
            message: "no root".into(),
        });
        assert_eq!(e.to_string(), "audit: equilibrium table: no root");
        let e = XtaskError::Audit(figures::FigureError::Cancelled);
        assert_eq!(e.to_string(), "audit: cancelled");
    }
}
