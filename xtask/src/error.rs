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
                known.push(crate::figures_cmd::AUDIT_ID);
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
            XtaskError::Audit(e) => write!(f, "audit: {e}"),
        }
    }
}

impl std::error::Error for XtaskError {}

impl XtaskError {
    /// Process exit code: 2 for usage errors (as clap), 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        match self {
            XtaskError::Usage(e) => e.exit_code(),
            _ => 1,
        }
    }
}
