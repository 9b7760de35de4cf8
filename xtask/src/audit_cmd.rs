//! `cargo xtask audit`: evaluate every claim of the paper and write
//! `paper/AUDIT.md` and `paper/audit.json`. Parse
//! ([`crate::cli::AuditArgs`]) → validate (every input before any work) →
//! run ([`crate::audit_step`]).

use figures::{EvidenceStore, Output, Progress};

use crate::audit_step::{write_audit, write_audit_evidence, AuditInputs, AuditReport};
use crate::cli::{default_variants, AuditArgs, AUDIT_ID};
use crate::error::XtaskError;
use crate::inputs::{check_budget, ledger_for, load_params, quality, thread_pool};
use crate::lock::{check_writable, OutLock};
use crate::paths;

/// Run `audit`.
///
/// # Errors
/// Input errors before anything is computed, in this order: the output
/// directory, the ledger (and its coverage), the parameter file, threads,
/// the cost budget; then another run holding the directory; then
/// evaluation and file errors.
pub fn run(args: &AuditArgs) -> Result<AuditReport, XtaskError> {
    let out = paths::given_or(args.out.as_deref(), paths::paper_dir);
    check_writable(&out)?;
    let ledger = ledger_for(true)?;
    let params = load_params(args.params.as_deref())?;
    let pool = thread_pool(args.threads)?;
    let quality = quality(args.quick);
    check_budget(&params, quality, &[AUDIT_ID], args.params.as_deref())?;
    let _lock = OutLock::acquire(&out)?;
    Output::new(&out).remove_stale_temporaries();
    let progress = Progress::stderr();
    let evidence = EvidenceStore::new();
    let committed = default_variants();
    pool.install(|| {
        let inputs = AuditInputs {
            params,
            ledger: &ledger,
            quality,
            out: &out,
            progress: &progress,
            evidence: &evidence,
        };
        let e = write_audit_evidence(&inputs, &committed)?;
        let mut r = write_audit(&inputs)?;
        r.files.extend(e.files);
        r.seconds += e.seconds;
        Ok(r)
    })
}
