//! The audit's two steps, of `cargo xtask audit` and at the end of `cargo
//! xtask figures` alike: its evidence (the data the claims read that no
//! figure of the run kept, computed and written as evidence files), then
//! its judging (every claim of the ledger evaluated on that data, and
//! `AUDIT.md`, `audit.json`, one page per claim (`claims/<id>.md`) and the
//! picture written).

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

/// What both steps of the audit read: the inputs, the ledger, the
/// resolution, the output directory, the progress bars and the run's
/// evidence store.
#[derive(Debug, Clone, Copy)]
pub struct AuditInputs<'a> {
    /// Parameters and the initial condition.
    pub params: Inputs,
    /// The claims.
    pub ledger: &'a Ledger,
    /// Quick or publication.
    pub quality: Quality,
    /// The audit's output directory.
    pub out: &'a Path,
    /// Progress bars.
    pub progress: &'a Progress,
    /// The data the run's figures kept, and the audit's own.
    pub evidence: &'a EvidenceStore,
}

impl AuditInputs<'_> {
    /// The audit's context on these inputs.
    fn context(&self) -> Context<'_> {
        Context::new(
            self.params,
            self.ledger,
            self.quality,
            self.progress,
            cancel::flag(),
            self.evidence,
        )
    }
}

/// What the evidence step wrote.
#[derive(Debug, Clone)]
pub struct EvidenceReport {
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Wall time.
    pub seconds: f64,
}

/// Compute what the audit reads and no figure of the run kept
/// ([`audit::gather`]: into `evidence`), and write the evidence files:
/// `evidence/planes_half_step.csv`, for every variant not in
/// `with_figures` `evidence/<variant>/`, and for a variant read a second
/// time from its attractor point `evidence/<variant>-on-attractor/`.
///
/// # Errors
/// Cancellation and file errors.
pub fn write_audit_evidence(
    inputs: &AuditInputs<'_>,
    with_figures: &[Variant],
) -> Result<EvidenceReport, XtaskError> {
    let start = Instant::now();
    audit::gather(&inputs.context()).map_err(XtaskError::Audit)?;
    let (o, evidence) = (Output::new(inputs.out), inputs.evidence);
    let mut files = Vec::new();
    if let Some(csv) = evidence.planes_half_step_csv() {
        let rel = format!("{}/planes_half_step.csv", figures::evidence::EVIDENCE_DIR);
        let written = o.write(&rel, csv.as_bytes()).map_err(XtaskError::Audit)?;
        files.push(o.path(&written));
    }
    for v in Variant::ALL {
        if !with_figures.contains(&v) {
            for f in
                figures::evidence::write_evidence(&o, v, evidence).map_err(XtaskError::Audit)?
            {
                files.push(o.path(&f));
            }
        }
        // the second reading's sweeps, where there is one
        let reading = evidence.on_attractor_of(v);
        if reading.sweeps.of(v).get().is_some() && reading.diagrams.of(v).get().is_some() {
            let dir = figures::evidence::on_attractor_dir(v);
            for f in figures::evidence::write_evidence_in(&o, &dir, v, reading)
                .map_err(XtaskError::Audit)?
            {
                files.push(o.path(&f));
            }
        }
    }
    Ok(EvidenceReport {
        files,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// Evaluate (reading the figures' data kept in `evidence`, computing what
/// is not kept: run [`write_audit_evidence`] first so that only judging
/// is left) and write `AUDIT.md`, `audit.json`, a page per claim, the
/// picture and `evidence/fig7_vs_fig8.csv` into `out`.
///
/// # Errors
/// Evaluation and file errors.
pub fn write_audit(inputs: &AuditInputs<'_>) -> Result<AuditReport, XtaskError> {
    let start = Instant::now();
    let ctx = inputs.context();
    let a = audit::run(&ctx).map_err(XtaskError::Audit)?;
    let o = Output::new(inputs.out);
    let md = audit::to_markdown(&a);
    let json = serde_json::to_string_pretty(&audit::to_json(&a)).expect("json") + "\n";
    let rel = format!("{}/fig7_vs_fig8.csv", figures::evidence::EVIDENCE_DIR);
    let off = audit::disagreements_csv(&ctx).map_err(XtaskError::Audit)?;
    let off = o.path(&o.write(&rel, off.as_bytes()).map_err(XtaskError::Audit)?);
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
    files.push(off);
    Ok(AuditReport {
        audit: a,
        files,
        seconds: start.elapsed().as_secs_f64(),
    })
}
