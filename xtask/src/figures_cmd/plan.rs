//! Validate every input of `figures` and decide what to run, computing
//! nothing and touching no output.

use std::path::PathBuf;

use figures::{FigureSpec, Quality, Scope, FIGURES};
use model::{Inputs, Variant};

use crate::cli::{FiguresArgs, AUDIT_ID};
use crate::error::XtaskError;
use crate::inputs::{check_budget, ledger_for, load_params, parse_variants, quality, thread_pool};
use crate::lock::check_writable;
use crate::paths;

/// A validated run of `figures`: everything is known, nothing computed.
pub struct Plan {
    /// Parameters and initial condition.
    pub params: Inputs,
    /// The claims ledger.
    pub ledger: figures::ledger::Ledger,
    /// Selected variants.
    pub variants: Vec<Variant>,
    /// Registry entries to run, with their variant (`None`: all variants).
    pub tasks: Vec<(&'static FigureSpec, Option<Variant>)>,
    /// Whether the audit runs after the registry.
    pub audit: bool,
    /// Resolution.
    pub quality: Quality,
    /// Where figures, tables and `manifest.json` go.
    pub out_dir: PathBuf,
    /// Where `AUDIT.md` and `audit.json` go.
    pub audit_dir: PathBuf,
    /// The worker pool.
    pub pool: rayon::ThreadPool,
}

/// Validate every input of `figures` and decide what to run, computing
/// nothing and touching no output.
///
/// # Errors
/// Output directory, ledger, parameter file, `--only`, `--variant`,
/// `--threads` and budget errors, in that order.
pub fn plan(args: &FiguresArgs) -> Result<Plan, XtaskError> {
    let out_dir = paths::given_or(args.out.as_deref(), paths::figures_dir);
    // the audit goes to paper/ for the committed outputs, beside the
    // figures for any other --out (so test runs never touch paper/)
    let audit_dir = if args.out.is_some() {
        out_dir.clone()
    } else {
        paths::paper_dir()
    };
    plan_in(args, out_dir, audit_dir)
}

/// [`plan`] with the output directories decided by the caller.
///
/// Checks, in order and before anything is computed: the output
/// directories can be written, the ledger is valid (and covers the audit
/// if it runs), the parameter file is valid, the ids, variants and threads,
/// and the cost budget. The first error found is the one returned.
///
/// # Errors
/// As [`plan`].
pub fn plan_in(
    args: &FiguresArgs,
    out_dir: PathBuf,
    audit_dir: PathBuf,
) -> Result<Plan, XtaskError> {
    let only: Vec<&str> = args.only.iter().map(|o| o.trim()).collect();
    let selected = |id: &str| only.is_empty() || only.contains(&id);
    let audit = selected(AUDIT_ID);

    check_writable(&out_dir)?;
    if audit && audit_dir != out_dir {
        check_writable(&audit_dir)?;
    }
    let ledger = ledger_for(audit)?;
    let params = load_params(args.params.as_deref())?;
    let variants = parse_variants(&args.variants)?;
    for id in &only {
        if figures::figure(id).is_none() && *id != AUDIT_ID {
            return Err(XtaskError::UnknownFigure { id: id.to_string() });
        }
    }
    let pool = thread_pool(args.threads)?;

    let quality = quality(args.quick);
    let mut tasks = Vec::new();
    let mut ids: Vec<&str> = Vec::new();
    for spec in FIGURES.iter().filter(|f| selected(f.id)) {
        ids.push(spec.id);
        match spec.scope {
            Scope::PerVariant => tasks.extend(variants.iter().map(|v| (spec, Some(*v)))),
            Scope::AllVariants => tasks.push((spec, None)),
        }
    }
    if audit {
        ids.push(AUDIT_ID);
    }
    check_budget(&params, quality, &ids, args.params.as_deref())?;
    Ok(Plan {
        params,
        ledger,
        variants,
        tasks,
        audit,
        quality,
        out_dir,
        audit_dir,
        pool,
    })
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::cli::{Cli, Command};

    /// `figures --quick` with `extra`, parsed as the command line is.
    pub fn args(extra: &[&str]) -> FiguresArgs {
        use clap::Parser;
        let mut argv = vec!["xtask", "figures", "--quick"];
        argv.extend_from_slice(extra);
        match Cli::try_parse_from(argv).unwrap().command {
            Command::Figures(a) => a,
            Command::Audit(_)
            | Command::Plane(_)
            | Command::Basins(_)
            | Command::Stability(_)
            | Command::Merge(_)
            | Command::Classify(_)
            | Command::Curves(_) => unreachable!(),
        }
    }

    /// A scratch path (not created) for test `name`.
    pub fn scratch(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("xtask-plan-{name}-{}", std::process::id()))
    }

    #[test]
    fn only_and_variant_trim_and_variants_are_deduplicated_in_order() {
        let out = scratch("trim");
        let dir = out.to_str().unwrap();
        let p = plan(&args(&[
            "--out",
            dir,
            "--only",
            " fig4, tables",
            "--variant",
            "double-well, printed,double-well,printed",
        ]))
        .unwrap();
        assert_eq!(p.variants, vec![Variant::DoubleWell, Variant::Printed]);
        let tasks: Vec<(&str, Option<Variant>)> = p.tasks.iter().map(|(s, v)| (s.id, *v)).collect();
        assert_eq!(
            tasks,
            vec![
                ("tables", None),
                ("fig4", Some(Variant::DoubleWell)),
                ("fig4", Some(Variant::Printed)),
            ]
        );
        assert!(!p.audit);
        assert!(!out.exists(), "planning writes nothing");
    }

    #[test]
    fn an_out_that_is_a_file_fails_in_the_plan_before_the_params() {
        let d = scratch("outfile");
        std::fs::create_dir_all(&d).unwrap();
        let file = d.join("not-a-dir");
        std::fs::write(&file, "x").unwrap();
        // a bad parameter file too: the output directory is checked first
        let bad = d.join("bad.json");
        std::fs::write(&bad, "{").unwrap();
        for out in [file.clone(), file.join("sub")] {
            let e = plan(&args(&[
                "--out",
                out.to_str().unwrap(),
                "--params",
                bad.to_str().unwrap(),
            ]))
            .err()
            .expect("refused");
            let msg = e.to_string();
            assert!(
                matches!(e, XtaskError::OutDir { .. }) && msg.contains("not-a-dir"),
                "{msg}"
            );
        }
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
        std::fs::remove_dir_all(d).unwrap();
    }
}
