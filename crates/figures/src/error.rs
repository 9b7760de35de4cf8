//! Errors of figure generation: each names the file or input it is about.

use std::path::PathBuf;

/// Why a figure or table could not be produced.
#[derive(Debug)]
pub enum FigureError {
    /// Reading or writing a file failed.
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The plotting backend failed.
    Plot {
        /// The file being drawn.
        path: PathBuf,
        /// plotters' message.
        message: String,
    },
    /// An analysis routine rejected its options (a bug in a figure module's
    /// settings, reported rather than panicking).
    Analysis(analysis::AnalysisError),
    /// A parameter value derived by a figure (e.g. a sweep point) is invalid.
    Params(model::ParamsError),
    /// The claims ledger lacks or misstates a claim a table needs.
    Ledger(crate::ledger::LedgerError),
    /// The audit's evaluators and the ledger's claims do not match.
    Coverage {
        /// Claims nothing evaluates.
        claims_without_evaluator: Vec<String>,
        /// Evaluators whose claim is missing.
        evaluators_without_claim: Vec<String>,
    },
    /// A computation of the audit failed (an analysis routine rejected its
    /// input); `what` names the computation.
    Audit {
        /// The computation, e.g. `Lyapunov spectra`.
        what: String,
        /// Why it failed.
        message: String,
    },
    /// The inputs would make a run exceed a budget (steps or points kept):
    /// refused before any work ([`crate::budget::check`]).
    Budget(Box<BudgetExceeded>),
    /// The run was cancelled (Ctrl-C); nothing partial was written.
    Cancelled,
}

/// What [`FigureError::Budget`] reports.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BudgetExceeded {
    /// The parameter responsible, as in a parameter file (`omega`).
    pub parameter: String,
    /// Its value, as text.
    pub value: String,
    /// Where it comes from (the parameter file, or `Table 1`).
    pub source: String,
    /// What it would cost, e.g. `a Figure 8 value would need 2.1e6 RK4 steps`.
    pub estimate: String,
    /// The budget, e.g. `at most 4×`.
    pub budget: String,
}

impl std::fmt::Display for FigureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FigureError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            FigureError::Plot { path, message } => {
                write!(f, "{}: drawing failed: {message}", path.display())
            }
            FigureError::Analysis(e) => write!(f, "analysis: {e}"),
            FigureError::Params(e) => write!(f, "parameters: {e}"),
            FigureError::Ledger(e) => write!(f, "paper/claims.json: {e}"),
            FigureError::Coverage {
                claims_without_evaluator,
                evaluators_without_claim,
            } => write!(
                f,
                "audit coverage: claims without evaluator [{}]; evaluators without claim [{}]",
                claims_without_evaluator.join(", "),
                evaluators_without_claim.join(", ")
            ),
            FigureError::Audit { what, message } => write!(f, "audit: {what}: {message}"),
            FigureError::Budget(b) => write!(
                f,
                "{} = {} in {}: {} ({})",
                b.parameter, b.value, b.source, b.estimate, b.budget
            ),
            FigureError::Cancelled => write!(f, "cancelled"),
        }
    }
}

impl std::error::Error for FigureError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            FigureError::Io { source, .. } => Some(source),
            FigureError::Analysis(e) => Some(e),
            FigureError::Params(e) => Some(e),
            FigureError::Ledger(e) => Some(e),
            _ => None,
        }
    }
}

impl From<analysis::Cancelled> for FigureError {
    fn from(_: analysis::Cancelled) -> Self {
        FigureError::Cancelled
    }
}

impl From<analysis::AnalysisError> for FigureError {
    /// A cancellation stays a cancellation (the one the xtask reports as
    /// such); any other analysis error is wrapped.
    fn from(e: analysis::AnalysisError) -> Self {
        if e.is_cancelled() {
            return FigureError::Cancelled;
        }
        FigureError::Analysis(e)
    }
}

impl From<crate::ledger::LedgerError> for FigureError {
    fn from(e: crate::ledger::LedgerError) -> Self {
        FigureError::Ledger(e)
    }
}

impl From<model::ParamsError> for FigureError {
    fn from(e: model::ParamsError) -> Self {
        FigureError::Params(e)
    }
}
