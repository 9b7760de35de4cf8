//! `cargo xtask figures --check`: are the committed artifacts what the
//! committed code produces?
//!
//! The check plans exactly the run of a plain `cargo xtask figures`
//! (publication resolution, default variants, every id, the audit), runs it
//! into a scratch directory laid out like the workspace (`figures/`,
//! `paper/`), and compares the two trees ([`crate::compare`]).

use std::path::{Path, PathBuf};

use crate::cli::{FiguresArgs, DEFAULT_VARIANTS};
use crate::compare::compare;
use crate::error::XtaskError;
use crate::figures_cmd::{self, Plan};
use crate::paths;

/// A successful check.
#[derive(Debug, Clone)]
pub struct CheckReport {
    /// Files compared.
    pub compared: usize,
    /// Where the regenerated tree is (kept for inspection).
    pub scratch: PathBuf,
}

/// `--check` runs exactly a plain `cargo xtask figures`; options that
/// change what is produced or where it goes make no sense with it.
///
/// # Errors
/// [`XtaskError::CheckConflict`] naming the options given.
pub fn validate(args: &FiguresArgs) -> Result<(), XtaskError> {
    let mut given = Vec::new();
    if args.quick {
        given.push("--quick");
    }
    if !args.only.is_empty() {
        given.push("--only");
    }
    if args.variants.join(",") != DEFAULT_VARIANTS {
        given.push("--variant");
    }
    if args.out.is_some() {
        given.push("--out");
    }
    if args.params.is_some() {
        given.push("--params");
    }
    if given.is_empty() {
        Ok(())
    } else {
        Err(XtaskError::CheckConflict(given.join(", ")))
    }
}

/// The plan of the check: a plain `cargo xtask figures` with its figures
/// and audit redirected to `scratch/figures` and `scratch/paper`.
///
/// # Errors
/// As [`figures_cmd::plan`].
pub fn plan(args: &FiguresArgs, scratch: &Path) -> Result<Plan, XtaskError> {
    validate(args)?;
    figures_cmd::plan_in(
        &FiguresArgs::publication(args.threads),
        scratch.join("figures"),
        scratch.join("paper"),
    )
}

/// Run `figures --check`: validate, plan, regenerate into
/// [`paths::check_scratch`], compare with the workspace.
///
/// # Errors
/// Input errors before anything is computed; figure errors; and
/// [`XtaskError::Stale`] listing every finding.
pub fn run(args: &FiguresArgs) -> Result<CheckReport, XtaskError> {
    let scratch = paths::check_scratch();
    let plan = plan(args, &scratch)?;
    let io = |source| XtaskError::Scratch {
        path: scratch.clone(),
        source,
    };
    if scratch.exists() {
        std::fs::remove_dir_all(&scratch).map_err(io)?;
    }
    std::fs::create_dir_all(&scratch).map_err(io)?;
    figures_cmd::execute(&plan)?;
    let (compared, findings) = compare(&paths::workspace_root(), &scratch).map_err(io)?;
    if findings.is_empty() {
        Ok(CheckReport { compared, scratch })
    } else {
        Err(XtaskError::Stale { findings, scratch })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_rejects_options_that_change_the_run() {
        let ok = FiguresArgs::publication(Some(2));
        validate(&ok).unwrap();
        let mut a = ok.clone();
        a.quick = true;
        a.out = Some("x".into());
        let e = validate(&a).unwrap_err();
        assert!(e.to_string().contains("--quick, --out"), "{e}");
        assert_eq!(e.exit_code(), 2);
        let mut a = ok.clone();
        a.variants = vec!["printed".into()];
        assert!(validate(&a).unwrap_err().to_string().contains("--variant"));
    }

    #[test]
    fn the_check_plans_exactly_a_plain_run_redirected() {
        let scratch = Path::new("/nonexistent/scratch");
        let check = plan(&FiguresArgs::publication(Some(1)), scratch).unwrap();
        let plain = figures_cmd::plan(&FiguresArgs::publication(Some(1))).unwrap();
        let ids = |p: &figures_cmd::Plan| -> Vec<(String, Option<model::Variant>)> {
            p.tasks
                .iter()
                .map(|(s, v)| (s.id.to_string(), *v))
                .collect()
        };
        assert_eq!(ids(&check), ids(&plain));
        for f in figures::FIGURES {
            assert!(ids(&check).iter().any(|(id, _)| id == f.id), "{}", f.id);
        }
        assert!(check.audit && plain.audit);
        assert_eq!(check.quality, figures::Quality::Publication);
        assert_eq!(check.quality, plain.quality);
        assert_eq!(check.variants, plain.variants);
        assert_eq!(check.params, plain.params);
        assert_eq!(plain.out_dir, paths::figures_dir());
        assert_eq!(plain.audit_dir, paths::paper_dir());
        assert_eq!(check.out_dir, scratch.join("figures"));
        assert_eq!(check.audit_dir, scratch.join("paper"));
        assert!(!scratch.exists(), "planning writes nothing");
    }
}
