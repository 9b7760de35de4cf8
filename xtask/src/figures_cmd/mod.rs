//! `cargo xtask figures`: regenerate every figure and table, then the
//! audit. Parse ([`crate::cli::FiguresArgs`]) → validate and plan
//! ([`plan`]: every input checked, nothing computed) → run ([`execute`]:
//! the registry on a pool of `--threads`, the manifest rewritten after
//! every artifact).
//!
//! May use the layers below it (inputs, lock, manifest, the audit step);
//! `figures --check` ([`crate::check`]) is built on [`plan_in`] and
//! [`execute`].

mod execute;
mod plan;

pub use execute::{execute, FiguresReport};
pub use plan::{plan, plan_in, Plan};

use crate::cli::FiguresArgs;
use crate::error::XtaskError;

/// Run `figures`: [`plan`], then [`execute`].
///
/// All inputs (parameter file, ids, variants, threads) are validated before
/// anything is computed or written.
///
/// # Errors
/// Input errors as above; the first figure that fails, naming it.
pub fn run(args: &FiguresArgs) -> Result<FiguresReport, XtaskError> {
    execute(&plan(args)?)
}
