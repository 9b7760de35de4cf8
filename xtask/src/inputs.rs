//! The inputs several commands share, each read and checked before any
//! work, each error naming the file, option or value at fault: the
//! parameter file, the claims ledger (and the audit's coverage of it), the
//! variants, a shard, the resolution, the worker threads and the cost
//! budget.

use std::path::Path;

use analysis::Shard;
use figures::ledger::Ledger;
use figures::Quality;
use model::{Inputs, Variant};

use crate::cli::WindowArgs;
use crate::error::XtaskError;
use crate::paths;

/// Load a partial parameter file on top of Table 1.
///
/// # Errors
/// [`XtaskError::ParamsFile`] if it cannot be read, [`XtaskError::Params`]
/// (naming the file and the field) if it is invalid.
pub fn load_params(path: Option<&Path>) -> Result<Inputs, XtaskError> {
    let Some(path) = path else {
        return Ok(Inputs::PAPER);
    };
    let path = paths::from_cli(path);
    let text = std::fs::read_to_string(&path).map_err(|source| XtaskError::ParamsFile {
        path: path.clone(),
        source,
    })?;
    Inputs::from_json(&text).map_err(|error| XtaskError::Params { path, error })
}

/// The resolution `--quick` asks for.
pub fn quality(quick: bool) -> Quality {
    if quick {
        Quality::Quick
    } else {
        Quality::Publication
    }
}

/// The largest `--threads` accepted: four workers per available core
/// (more only adds contention; 100000 would spin for minutes starting).
pub fn max_threads() -> usize {
    4 * std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}

/// A rayon pool of `threads` workers (all cores if `None`).
///
/// # Errors
/// [`XtaskError::Threads`] for 0, more than [`max_threads`], or a pool that
/// cannot start.
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, XtaskError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        check_threads(n)?;
        pool = pool.num_threads(n);
    }
    pool.build().map_err(|e| XtaskError::Threads(e.to_string()))
}

/// Check a `--threads` value against `1..=`[`max_threads`].
///
/// # Errors
/// [`XtaskError::Threads`] naming the value and the bound.
pub fn check_threads(n: usize) -> Result<(), XtaskError> {
    let max = max_threads();
    if n == 0 {
        return Err(XtaskError::Threads("must be at least 1".into()));
    }
    if n > max {
        return Err(XtaskError::Threads(format!(
            "{n} is more than {max} (at most 4 per available core)"
        )));
    }
    Ok(())
}

/// `--variant` names, trimmed, without repeats (first occurrence kept).
///
/// # Errors
/// [`XtaskError::UnknownVariant`].
pub fn parse_variants(names: &[String]) -> Result<Vec<Variant>, XtaskError> {
    let mut variants = Vec::new();
    for name in names {
        let v = Variant::from_name(name.trim()).map_err(XtaskError::UnknownVariant)?;
        if !variants.contains(&v) {
            variants.push(v);
        }
    }
    Ok(variants)
}

/// The one variant of a `--variant` that takes exactly one.
///
/// # Errors
/// As [`parse_variants`].
pub fn one_variant(name: &str) -> Result<Variant, XtaskError> {
    match parse_variants(&[name.to_string()])?[..] {
        [v] => Ok(v),
        _ => Err(XtaskError::input("--variant", "exactly one variant")),
    }
}

/// The `--shard K/N` of a command, if given.
///
/// # Errors
/// [`XtaskError::PlaneInput`] naming `--shard`.
pub fn shard(text: Option<&str>) -> Result<Option<Shard>, XtaskError> {
    text.map(|s| Shard::parse(s).map_err(|e| XtaskError::input("--shard", e)))
        .transpose()
}

/// How the parameter source is named in budget messages: the file as given,
/// or `Table 1`.
pub fn params_source(params: Option<&Path>) -> String {
    params.map_or_else(|| "Table 1".to_string(), |p| p.display().to_string())
}

/// Run [`figures::budget::check`] for `ids`.
///
/// # Errors
/// [`XtaskError::Budget`] with the budget's message.
pub fn check_budget(
    inputs: &Inputs,
    quality: Quality,
    ids: &[&str],
    params: Option<&Path>,
) -> Result<(), XtaskError> {
    figures::budget::check(inputs, quality, ids, &params_source(params)).map_err(XtaskError::Budget)
}

/// Load and validate the claims ledger (`paper/claims.json`).
///
/// # Errors
/// [`XtaskError::LedgerFile`] or [`XtaskError::Ledger`], naming the file.
pub fn load_ledger() -> Result<Ledger, XtaskError> {
    load_ledger_from(&paths::claims())
}

/// [`load_ledger`], and if the audit runs, [`check_ledger_coverage`].
///
/// # Errors
/// As both.
pub fn ledger_for(audit: bool) -> Result<Ledger, XtaskError> {
    let path = paths::claims();
    let ledger = load_ledger_from(&path)?;
    if audit {
        check_ledger_coverage(&path, &ledger)?;
    }
    Ok(ledger)
}

/// [`load_ledger`] from `path`.
///
/// # Errors
/// As [`load_ledger`].
pub fn load_ledger_from(path: &Path) -> Result<Ledger, XtaskError> {
    let path = path.to_path_buf();
    let text = std::fs::read_to_string(&path).map_err(|source| XtaskError::LedgerFile {
        path: path.clone(),
        source,
    })?;
    Ledger::parse(&text).map_err(|error| XtaskError::Ledger { path, error })
}

/// Check that the audit can evaluate `ledger` (read from `path`): every
/// claim has an evaluator and every evaluator a claim.
///
/// # Errors
/// [`XtaskError::LedgerCoverage`], naming the file and the ids.
pub fn check_ledger_coverage(path: &Path, ledger: &Ledger) -> Result<(), XtaskError> {
    let cov = figures::audit::coverage(ledger);
    if cov.is_complete() {
        Ok(())
    } else {
        Err(XtaskError::LedgerCoverage {
            path: path.to_path_buf(),
            error: figures::FigureError::Coverage {
                claims_without_evaluator: cov.claims_without_evaluator,
                evaluators_without_claim: cov.evaluators_without_claim,
            },
        })
    }
}

/// The planes' `settings` with the windows and step of `w` (`plane`,
/// `classify`), checked by the orbit options' own rule (finite, positive,
/// whole periods with `--periods`) and named by their flags.
///
/// # Errors
/// [`XtaskError::PlaneInput`] naming `--transient`, `--record` or `--dt`
/// and the value.
pub fn windows(
    mut settings: figures::settings::planes::Settings,
    w: &WindowArgs,
) -> Result<figures::settings::planes::Settings, XtaskError> {
    if w.periods {
        settings.windows = analysis::WindowUnit::Periods;
    }
    if let Some(t) = w.transient {
        settings.transient = t;
    }
    if let Some(r) = w.record {
        settings.record = r;
    }
    if let Some(dt) = w.dt {
        // the CLI's own bound: a step past 1 s is no plane anyone means
        if dt > 1.0 {
            return Err(XtaskError::input(
                "--dt",
                format!("{dt}: not a step in (0, 1] s"),
            ));
        }
        settings.dt = dt;
    }
    if let Some(m) = w.max_record {
        settings.max_record = m.0;
    }
    // the windows' and the step's rule is the orbit options' own (finite,
    // positive, whole periods with `--periods`), named by its flag
    figures::settings::planes::certify(&settings)
        .validate(4)
        .map_err(|e| match e {
            analysis::AnalysisError::InvalidOption {
                option,
                value,
                requirement,
            } => {
                let flag = match option {
                    "transient" => "--transient",
                    "record" => "--record",
                    "dt" => "--dt",
                    "max_record" => "--max-record",
                    _ => "--quick",
                };
                XtaskError::input(flag, format!("{value}: must be {requirement}"))
            }
            other => XtaskError::input("--transient", other),
        })?;
    Ok(settings)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::AUDIT_ID;

    fn scratch(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("xtask-inputs-{name}-{}", std::process::id()))
    }

    #[test]
    fn threads_are_bounded_naming_value_and_bound() {
        let msg = check_threads(100_000).unwrap_err().to_string();
        let max = max_threads().to_string();
        assert!(
            msg.contains("--threads") && msg.contains("100000") && msg.contains(&max),
            "{msg}"
        );
        assert!(check_threads(0).is_err());
        check_threads(1).unwrap();
        check_threads(max_threads()).unwrap();
        assert!(check_threads(max_threads() + 1).is_err());
    }

    #[test]
    fn a_ledger_the_audit_cannot_cover_is_refused_naming_the_claim() {
        let text = std::fs::read_to_string(paths::claims()).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        let claims = v["claims"].as_array_mut().unwrap();
        claims[0]["id"] = "no.such.claim".into();
        let ledger = Ledger::parse(&v.to_string()).unwrap();
        let msg = check_ledger_coverage(Path::new("claims.json"), &ledger)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("claims.json") && msg.contains("no.such.claim"),
            "{msg}"
        );
        check_ledger_coverage(&paths::claims(), &load_ledger().unwrap()).unwrap();
        // a file that does not parse names the file
        let d = scratch("ledger");
        std::fs::create_dir_all(&d).unwrap();
        let bad = d.join("claims.json");
        std::fs::write(&bad, "{\"claims\": [").unwrap();
        let msg = load_ledger_from(&bad).err().unwrap().to_string();
        assert!(msg.contains("claims.json"), "{msg}");
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn budget_errors_print_the_budget_message_and_name_the_source() {
        let e = XtaskError::Budget(figures::FigureError::Budget(Box::new(
            figures::BudgetExceeded {
                parameter: "omega".into(),
                value: "1e-9".into(),
                source: "p.json".into(),
                estimate: "6e11 steps".into(),
                budget: "at most 1e9".into(),
            },
        )));
        assert_eq!(
            e.to_string(),
            "omega = 1e-9 in p.json: 6e11 steps (at most 1e9)"
        );
        assert_eq!(params_source(None), "Table 1");
        assert_eq!(params_source(Some(Path::new("dir/p.json"))), "dir/p.json");
        check_budget(&Inputs::PAPER, Quality::Quick, &["fig4", AUDIT_ID], None).unwrap();
    }
}
