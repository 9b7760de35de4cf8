//! `cargo xtask figures`: regenerate every figure and table.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use figures::{Job, Output, Progress, Quality, Scope, FIGURES};
use model::{Inputs, Variant};

use crate::error::XtaskError;
use crate::manifest::{git_revision, Entry, Manifest};
use crate::paths;

/// The variants a plain `cargo xtask figures` draws (the committed set).
pub const DEFAULT_VARIANTS: &str = "printed,double-well";

/// [`DEFAULT_VARIANTS`] as variants.
pub fn default_variants() -> Vec<Variant> {
    DEFAULT_VARIANTS
        .split(',')
        .filter_map(|n| Variant::ALL.iter().copied().find(|v| v.name() == n))
        .collect()
}

/// Options of `cargo xtask figures`.
#[derive(Debug, Clone, clap::Args)]
pub struct FiguresArgs {
    /// Regenerate everything at publication resolution into a scratch
    /// directory and compare with the committed figures/ and audit; fail
    /// naming every file that differs.
    #[arg(long, conflicts_with_all = ["quick", "only", "variants", "out", "params"])]
    pub check: bool,
    /// Low resolution (seconds in total); what the tests run.
    #[arg(long)]
    pub quick: bool,
    /// Only these ids (comma-separated), e.g. `fig4,tables`.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Model variants (comma-separated): printed, hardening, double-well, double-well-eq2.
    #[arg(
        long = "variant",
        value_delimiter = ',',
        default_value = DEFAULT_VARIANTS
    )]
    pub variants: Vec<String>,
    /// Output directory [default: the workspace's figures/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// A JSON file of parameters overriding Table 1 (partial: only the keys it names).
    #[arg(long)]
    pub params: Option<PathBuf>,
}

impl FiguresArgs {
    /// The arguments of a plain `cargo xtask figures` (what the committed
    /// outputs are made with), with `threads` workers.
    pub fn publication(threads: Option<usize>) -> Self {
        FiguresArgs {
            check: false,
            quick: false,
            only: Vec::new(),
            variants: DEFAULT_VARIANTS.split(',').map(String::from).collect(),
            out: None,
            threads,
            params: None,
        }
    }
}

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

/// Load a partial parameter file on top of Table 1.
///
/// # Errors
/// [`XtaskError::ParamsFile`] if it cannot be read, [`XtaskError::Params`]
/// (naming the file and the field) if it is invalid.
pub fn load_params(path: Option<&std::path::Path>) -> Result<Inputs, XtaskError> {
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

/// The `--only` id of the audit, which `figures` runs after the registry.
pub const AUDIT_ID: &str = "audit";

/// A rayon pool of `threads` workers (all cores if `None`).
///
/// # Errors
/// [`XtaskError::Threads`] for 0 or a pool that cannot start.
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, XtaskError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(XtaskError::Threads("must be at least 1".into()));
        }
        pool = pool.num_threads(n);
    }
    pool.build().map_err(|e| XtaskError::Threads(e.to_string()))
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

/// Load and validate the claims ledger (`paper/claims.json`).
///
/// # Errors
/// [`XtaskError::LedgerFile`] or [`XtaskError::Ledger`], naming the file.
pub fn load_ledger() -> Result<figures::ledger::Ledger, XtaskError> {
    let path = paths::claims();
    let text = std::fs::read_to_string(&path).map_err(|source| XtaskError::LedgerFile {
        path: path.clone(),
        source,
    })?;
    figures::ledger::Ledger::parse(&text).map_err(|error| XtaskError::Ledger { path, error })
}

/// A validated run of `figures`: everything is known, nothing computed.
pub struct Plan {
    /// Parameters and initial condition.
    pub params: Inputs,
    /// The claims ledger.
    pub ledger: figures::ledger::Ledger,
    /// Selected variants.
    pub variants: Vec<Variant>,
    /// Registry entries to run, with their variant (`None`: all variants).
    pub tasks: Vec<(&'static figures::FigureSpec, Option<Variant>)>,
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
/// Parameter file, ledger, `--only`, `--variant` and `--threads` errors.
pub fn plan(args: &FiguresArgs) -> Result<Plan, XtaskError> {
    let params = load_params(args.params.as_deref())?;
    let ledger = load_ledger()?;
    let variants: Vec<Variant> = args
        .variants
        .iter()
        .map(|v| Variant::from_name(v.trim()))
        .collect::<Result<_, _>>()
        .map_err(XtaskError::UnknownVariant)?;
    for id in &args.only {
        if figures::figure(id).is_none() && id != AUDIT_ID {
            return Err(XtaskError::UnknownFigure { id: id.clone() });
        }
    }
    let pool = thread_pool(args.threads)?;

    let out_dir = args
        .out
        .as_deref()
        .map(paths::from_cli)
        .unwrap_or_else(paths::figures_dir);
    // the audit goes to paper/ for the committed outputs, beside the
    // figures for any other --out (so test runs never touch paper/)
    let audit_dir = if args.out.is_some() {
        out_dir.clone()
    } else {
        paths::paper_dir()
    };
    let quality = if args.quick {
        Quality::Quick
    } else {
        Quality::Publication
    };
    let selected = |id: &str| args.only.is_empty() || args.only.iter().any(|o| o == id);
    let mut tasks = Vec::new();
    for spec in FIGURES.iter().filter(|f| selected(f.id)) {
        match spec.scope {
            Scope::PerVariant => tasks.extend(variants.iter().map(|v| (spec, Some(*v)))),
            Scope::AllVariants => tasks.push((spec, None)),
        }
    }
    Ok(Plan {
        params,
        ledger,
        variants,
        tasks,
        audit: selected(AUDIT_ID),
        quality,
        out_dir,
        audit_dir,
        pool,
    })
}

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

/// Carry out a [`Plan`]: run its registry entries, then the audit, and
/// write `manifest.json` (merged with the entries already in `out_dir`).
///
/// # Errors
/// The first figure that fails, naming it; the audit; the manifest.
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
    let out = Output::new(out_dir);
    out.remove_stale_temporaries();
    let revision = git_revision(&paths::workspace_root());
    let progress = Progress::stderr();
    let cancel: &AtomicBool = crate::cancel::flag();
    let parameters = serde_json::to_value(params).expect("params serialise");

    let manifest_path = paths::manifest(out_dir);
    let mut manifest = std::fs::read_to_string(&manifest_path)
        .ok()
        .and_then(|t| Manifest::parse(&t))
        .unwrap_or_default();
    manifest.generated_by = "cargo xtask figures".into();

    let evidence = figures::EvidenceStore::new();
    let overall = progress.bar(tasks.len() as u64, "figures");
    let mut produced = Vec::new();
    // print one artifact's line and enter it in the manifest
    let mut record = |id: &str,
                      variant: String,
                      reproduces: &str,
                      files: Vec<String>,
                      seconds: f64,
                      summary: serde_json::Map<String, serde_json::Value>| {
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
        manifest.upsert(entry.clone());
        produced.push(entry);
    };
    let result = pool.install(|| -> Result<(), XtaskError> {
        for (spec, variant) in tasks {
            let variant_name = variant.map_or("all".to_string(), |v| v.name().to_string());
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
            let start = Instant::now();
            let made = (spec.run)(&job).map_err(|error| XtaskError::Figure {
                id: spec.id.into(),
                variant: variant_name.clone(),
                error,
            })?;
            let seconds = start.elapsed().as_secs_f64();
            record(
                spec.id,
                variant_name,
                spec.reproduces,
                made.files,
                seconds,
                made.summary,
            );
            overall.inc(1);
        }
        if *audit {
            overall.set_message("audit");
            // the figure variants of this run have their figures (and CSVs)
            // beside the audit; the others get evidence files
            let with_figures: Vec<Variant> = variants.to_vec();
            let r = crate::audit_cmd::write_audit(
                params,
                ledger,
                quality,
                audit_dir,
                &progress,
                &evidence,
                &with_figures,
            )?;
            let (best, n) = r.audit.most_consistent();
            let mut summary = serde_json::Map::new();
            summary.insert("most_consistent_variant".into(), best.name().into());
            summary.insert("reproduced_by_most_consistent".into(), n.into());
            record(
                AUDIT_ID,
                "all".into(),
                "Audit: every claim of paper/claims.json under every variant",
                r.files.iter().map(|f| relative(out_dir, f)).collect(),
                r.seconds,
                summary,
            );
        }
        Ok(())
    });
    overall.finish_and_clear();
    // The manifest records whatever was produced, even if a later figure failed.
    manifest.sort();
    out.write("manifest.json", manifest.to_json().as_bytes())
        .map_err(XtaskError::Manifest)?;
    result?;
    Ok(FiguresReport {
        out: out_dir.clone(),
        manifest,
        produced,
    })
}
