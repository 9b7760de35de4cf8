//! The audit step, of `cargo xtask audit` and at the end of `cargo xtask
//! figures` alike: evaluate every claim of the ledger (reading the data the
//! run's figures kept, computing what none did) and write `AUDIT.md`,
//! `audit.json`, one page per claim (`claims/<id>.md`) and the evidence
//! files.

use std::path::{Path, PathBuf};
use std::time::Instant;

use figures::audit::{self, Audit, Context};
use figures::ledger::Ledger;
use figures::{EvidenceStore, Output, Progress, Quality};
use model::{Inputs, Variant};

use crate::cancel;
use crate::error::XtaskError;

/// What an audit run did.
#[derive(Debug, Clone)]
pub struct AuditReport {
    /// The audit.
    pub audit: Audit,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Wall time.
    pub seconds: f64,
}

/// Evaluate (reading the figures' data kept in `evidence`, computing what
/// no figure of the run did) and write `AUDIT.md`, `audit.json` and, for
/// every variant not in `with_figures`, its evidence files
/// (`evidence/<variant>/`) into `out`.
///
/// # Errors
/// Evaluation and file errors.
pub fn write_audit(
    params: Inputs,
    ledger: &Ledger,
    quality: Quality,
    out: &Path,
    progress: &Progress,
    evidence: &EvidenceStore,
    with_figures: &[Variant],
) -> Result<AuditReport, XtaskError> {
    let start = Instant::now();
    let ctx = Context::new(params, ledger, quality, progress, cancel::flag(), evidence);
    let a = audit::run(&ctx).map_err(XtaskError::Audit)?;
    let o = Output::new(out);
    let md = audit::to_markdown(&a);
    let json = serde_json::to_string_pretty(&audit::to_json(&a)).expect("json") + "\n";
    let mut evidence_files = Vec::new();
    // one file of the evidence directory, written and listed
    let mut evidence_file = |name: &str, text: &str| -> Result<(), XtaskError> {
        let rel = format!("{}/{name}", figures::evidence::EVIDENCE_DIR);
        let written = o.write(&rel, text.as_bytes()).map_err(XtaskError::Audit)?;
        evidence_files.push(o.path(&written));
        Ok(())
    };
    evidence_file(
        "fig7_vs_fig8.csv",
        &audit::disagreements_csv(&ctx).map_err(XtaskError::Audit)?,
    )?;
    if let Some(csv) = evidence.planes_half_step_csv() {
        evidence_file("planes_half_step.csv", &csv)?;
    }
    for v in Variant::ALL {
        if !with_figures.contains(&v) {
            for f in
                figures::evidence::write_evidence(&o, v, evidence).map_err(XtaskError::Audit)?
            {
                evidence_files.push(o.path(&f));
            }
        }
    }
    let mut files = vec![
        o.path(
            &o.write("AUDIT.md", md.as_bytes())
                .map_err(XtaskError::Audit)?,
        ),
        o.path(
            &o.write("audit.json", json.as_bytes())
                .map_err(XtaskError::Audit)?,
        ),
    ];
    for f in audit::write_picture(&o, &a).map_err(XtaskError::Audit)? {
        files.push(o.path(&f));
    }
    for r in &a.results {
        let page = audit::claim_page(r);
        files.push(
            o.path(
                &o.write(&audit::claim_page_name(&r.claim.id), page.as_bytes())
                    .map_err(XtaskError::Audit)?,
            ),
        );
    }
    files.extend(evidence_files);
    Ok(AuditReport {
        audit: a,
        files,
        seconds: start.elapsed().as_secs_f64(),
    })
}
