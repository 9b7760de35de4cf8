//! Carry out a [`Plan`]: run its registry entries and the audit, keeping
//! `manifest.json` true to the files present after every artifact (and
//! after any stop: a failed or cancelled task's unlisted files are
//! removed).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use figures::{Job, Output, Progress};
use model::Variant;

use super::plan::Plan;
use crate::audit_step::{write_audit, write_audit_evidence, AuditInputs};
use crate::cancel;
use crate::cli::{AUDIT_EVIDENCE_ID, AUDIT_ID};
use crate::error::XtaskError;
use crate::lock::{OutLock, LOCK_NAME};
use crate::manifest::{workspace_revision, Entry, Manifest};
use crate::paths;

/// What a run did.
#[derive(Debug, Clone)]
pub struct FiguresReport {
    /// The output directory.
    pub out: PathBuf,
    /// The manifest as written.
    pub manifest: Manifest,
    /// Entries produced by this run (a subset of the manifest's).
    pub produced: Vec<Entry>,
}

/// Carry out a [`Plan`]: lock the output directories, run its registry
/// entries, then the audit, updating `manifest.json` (merged with the
/// entries already in `out_dir`) atomically after each artifact, so that
/// after an interruption it lists exactly the artifacts present.
///
/// # Errors
/// Another run holding an output directory; the first figure that fails,
/// naming it; the audit; the manifest.
pub fn execute(plan: &Plan) -> Result<FiguresReport, XtaskError> {
    let Plan {
        params,
        ledger,
        variants,
        tasks,
        audit,
        quality,
        out_dir,
        audit_dir,
        pool,
    } = plan;
    let (params, quality) = (*params, *quality);
    // held until this function returns, on every path
    let _lock = OutLock::acquire(out_dir)?;
    let _audit_lock = if *audit && audit_dir != out_dir {
        Some(OutLock::acquire(audit_dir)?)
    } else {
        None
    };
    let out = Output::new(out_dir);
    out.remove_stale_temporaries();
    if *audit && audit_dir != out_dir {
        Output::new(audit_dir).remove_stale_temporaries();
    }
    let revision = workspace_revision();
    let progress = Progress::stderr();
    let cancel: &AtomicBool = cancel::flag();
    let parameters = serde_json::to_value(params).expect("params serialise");

    let manifest_path = paths::manifest(out_dir);
    let mut manifest = std::fs::read_to_string(&manifest_path)
        .ok()
        .and_then(|t| Manifest::parse(&t))
        .unwrap_or_default();
    manifest.generated_by = "cargo xtask figures".into();

    // what this run is to write, listed as not written until it is (the
    // manifest then says what a stop left out, whatever stopped it)
    manifest.not_written = tasks
        .iter()
        .map(|(spec, v)| key(spec.id, &variant_name(*v)))
        .chain(
            audit
                .then(|| [AUDIT_EVIDENCE_ID, AUDIT_ID].map(|id| key(id, "all")))
                .into_iter()
                .flatten(),
        )
        .collect();
    write_manifest(&out, &manifest)?;

    let evidence = figures::EvidenceStore::new();
    let overall = progress.bar(tasks.len() as u64, "figures");
    let mut produced = Vec::new();
    // before an artifact writes: its old entry goes (no entry claims a file
    // this run may be replacing)
    let begin = |manifest: &mut Manifest, id: &str, variant: &str| -> Result<(), XtaskError> {
        manifest.forget(id, variant);
        write_manifest(&out, manifest)
    };
    // print one artifact's line, enter it in the manifest and write the
    // manifest (atomically) at once
    let mut record = |manifest: &mut Manifest,
                      id: &str,
                      variant: String,
                      reproduces: &str,
                      files: Vec<String>,
                      seconds: f64,
                      summary: serde_json::Map<String, serde_json::Value>|
     -> Result<(), XtaskError> {
        progress.println(&format!(
            "{id:>8} {variant:<16} {} files, {seconds:.2} s",
            files.len()
        ));
        let entry = Entry {
            id: id.into(),
            variant,
            reproduces: reproduces.into(),
            files,
            parameters: parameters.clone(),
            quality: quality.name().into(),
            seconds: (seconds * 1000.0).round() / 1000.0,
            git_revision: revision.clone(),
            summary,
        };
        manifest
            .not_written
            .retain(|k| *k != key(id, &entry.variant));
        manifest.upsert(entry.clone());
        write_manifest(&out, manifest)?;
        produced.push(entry);
        Ok(())
    };
    let result = pool.install(|| -> Result<(), XtaskError> {
        for (spec, variant) in tasks {
            let variant_name = variant_name(*variant);
            if cancel.load(std::sync::atomic::Ordering::SeqCst) {
                return Err(XtaskError::figure(
                    spec.id,
                    &variant_name,
                    figures::FigureError::Cancelled,
                ));
            }
            overall.set_message(format!("{} {variant_name}", spec.id));
            let job = Job {
                params: params.params,
                initial: params.initial,
                variant: variant.unwrap_or_default(),
                variants,
                quality,
                out: &out,
                progress: &progress,
                ledger,
                cancel,
                evidence: &evidence,
            };
            begin(&mut manifest, spec.id, &variant_name)?;
            let before = present_files(out_dir);
            let start = Instant::now();
            let made = match (spec.run)(&job) {
                Ok(made) => made,
                Err(error) => {
                    remove_unlisted(out_dir, &before, &produced_manifest(out_dir));
                    return Err(XtaskError::figure(spec.id, &variant_name, error));
                }
            };
            let seconds = start.elapsed().as_secs_f64();
            record(
                &mut manifest,
                spec.id,
                variant_name,
                spec.reproduces,
                made.files,
                seconds,
                made.summary,
            )?;
            overall.inc(1);
        }
        if *audit {
            if cancel.load(std::sync::atomic::Ordering::SeqCst) {
                return Err(XtaskError::Audit(figures::FigureError::Cancelled));
            }
            overall.set_message("audit evidence");
            // the figure variants of this run have their figures (and CSVs)
            // beside the audit; the others get evidence files
            let with_figures: Vec<Variant> = variants.to_vec();
            begin(&mut manifest, AUDIT_EVIDENCE_ID, "all")?;
            let before = present_files(out_dir);
            let inputs = AuditInputs {
                params,
                ledger,
                quality,
                out: audit_dir,
                progress: &progress,
                evidence: &evidence,
            };
            let e = write_audit_evidence(&inputs, &with_figures)
                .inspect_err(|_| remove_unlisted(out_dir, &before, &produced_manifest(out_dir)))?;
            record(
                &mut manifest,
                AUDIT_EVIDENCE_ID,
                "all".into(),
                "The audit's evidence: what its claims read and no figure of the run computed",
                e.files.iter().map(|f| relative(out_dir, f)).collect(),
                e.seconds,
                serde_json::Map::new(),
            )?;
            if cancel.load(std::sync::atomic::Ordering::SeqCst) {
                return Err(XtaskError::Audit(figures::FigureError::Cancelled));
            }
            overall.set_message("audit");
            begin(&mut manifest, AUDIT_ID, "all")?;
            let before = present_files(out_dir);
            let r = write_audit(&inputs)
                .inspect_err(|_| remove_unlisted(out_dir, &before, &produced_manifest(out_dir)))?;
            let (best, n) = r.audit.most_consistent();
            let mut summary = serde_json::Map::new();
            summary.insert("most_consistent_variant".into(), best.name().into());
            summary.insert("reproduced_by_most_consistent".into(), n.into());
            record(
                &mut manifest,
                AUDIT_ID,
                "all".into(),
                "Audit: every claim of paper/claims.json under every variant",
                r.files.iter().map(|f| relative(out_dir, f)).collect(),
                r.seconds,
                summary,
            )?;
        }
        Ok(())
    });
    overall.finish_and_clear();
    result?;
    manifest.sort();
    Ok(FiguresReport {
        out: out_dir.clone(),
        manifest,
        produced,
    })
}

/// `id/variant`, as [`Manifest::not_written`] names an artifact.
fn key(id: &str, variant: &str) -> String {
    format!("{id}/{variant}")
}

/// A task's variant as the manifest names it (`all` for none).
fn variant_name(v: Option<Variant>) -> String {
    v.map_or("all".to_string(), |v| v.name().to_string())
}

/// Write `manifest` (sorted) into `out` atomically; a record of what was
/// written, so it passes the interrupt gate ([`Output::write_record`]).
fn write_manifest(out: &Output, manifest: &Manifest) -> Result<(), XtaskError> {
    let mut m = manifest.clone();
    m.sort();
    out.write_record("manifest.json", m.to_json().as_bytes())
        .map(drop)
        .map_err(XtaskError::Manifest)
}

/// The manifest as last written into `out_dir` (empty if none).
fn produced_manifest(out_dir: &Path) -> Manifest {
    std::fs::read_to_string(paths::manifest(out_dir))
        .ok()
        .and_then(|t| Manifest::parse(&t))
        .unwrap_or_default()
}

/// `to` relative to the directory `from` (with `..` where needed).
fn relative(from: &Path, to: &Path) -> String {
    let (f, t): (Vec<_>, Vec<_>) = (from.components().collect(), to.components().collect());
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    let mut parts: Vec<String> = vec!["..".to_string(); f.len() - common];
    parts.extend(
        t[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    parts.join("/")
}

/// Files under `root` (relative, `/`-separated) that a run may have
/// produced: everything but temporaries, the lock and the manifest.
fn present_files(root: &Path) -> BTreeSet<String> {
    fn walk(dir: &Path, rel: &str, out: &mut BTreeSet<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let r = if rel.is_empty() {
                name.clone()
            } else {
                format!("{rel}/{name}")
            };
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                walk(&e.path(), &r, out);
            } else if !name.starts_with(figures::TEMP_PREFIX)
                && name != LOCK_NAME
                && r != "manifest.json"
            {
                out.insert(r);
            }
        }
    }
    let mut out = BTreeSet::new();
    walk(root, "", &mut out);
    out
}

/// After a task failed (or was cancelled) part-way: remove the files it
/// created under `root` that the manifest does not list, so the manifest
/// keeps describing exactly the artifacts present.
fn remove_unlisted(root: &Path, before: &BTreeSet<String>, manifest: &Manifest) {
    for f in present_files(root).difference(before) {
        if !manifest.artifacts.iter().any(|e| e.files.contains(f)) {
            let _ = std::fs::remove_file(root.join(f));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::plan::plan;
    use super::super::plan::tests::{args, scratch};
    use super::*;
    use model::Inputs;

    #[test]
    fn an_only_run_leaves_the_other_entries_byte_identical() {
        let d = scratch("only-kept");
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        // numbers whose text the default float parser moved by one ulp
        let hard = [
            0.182_321_667_574_483_98,
            0.051_000_000_000_000_004,
            2.2e-308,
        ];
        let entry = |id: &str, variant: &str| Entry {
            id: id.into(),
            variant: variant.into(),
            reproduces: String::new(),
            files: vec![],
            parameters: serde_json::to_value(Inputs::PAPER).unwrap(),
            quality: "publication".into(),
            seconds: 0.182_321_667_574_483_98,
            git_revision: "unknown".into(),
            summary: hard
                .iter()
                .enumerate()
                .map(|(i, v)| (format!("v{i}"), (*v).into()))
                .collect(),
        };
        let mut kept = Manifest::default();
        kept.upsert(entry("fig7", "printed"));
        kept.upsert(entry(AUDIT_ID, "all"));
        let old = kept.to_json();
        std::fs::write(paths::manifest(&d), &old).unwrap();
        let p = plan(&args(&["--out", d.to_str().unwrap(), "--only", "tables"])).unwrap();
        execute(&p).unwrap();
        let new = std::fs::read_to_string(paths::manifest(&d)).unwrap();
        // `tables` sorts first; everything from the first kept entry on is
        // the old text, byte for byte
        let kept_text = &old[old.find("    {\n      \"id\": \"fig7\"").unwrap()..];
        assert!(new.contains("\"id\": \"tables\""), "{new}");
        assert!(new.ends_with(kept_text), "old:\n{old}\nnew:\n{new}");
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn unlisted_files_of_a_failed_task_are_removed_and_listed_ones_kept() {
        let d = scratch("unlisted");
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("printed")).unwrap();
        std::fs::write(d.join("user.txt"), "mine").unwrap();
        let before = present_files(&d);
        std::fs::write(d.join("printed/fig5.png"), "half a figure").unwrap();
        std::fs::write(d.join("printed/fig4.png"), "listed").unwrap();
        let mut m = Manifest::default();
        m.upsert(Entry {
            id: "fig4".into(),
            variant: "printed".into(),
            reproduces: String::new(),
            files: vec!["printed/fig4.png".into()],
            parameters: serde_json::Value::Null,
            quality: "quick".into(),
            seconds: 0.0,
            git_revision: "unknown".into(),
            summary: serde_json::Map::new(),
        });
        remove_unlisted(&d, &before, &m);
        assert!(d.join("user.txt").exists() && d.join("printed/fig4.png").exists());
        assert!(!d.join("printed/fig5.png").exists());
        std::fs::remove_dir_all(d).unwrap();
    }
}
