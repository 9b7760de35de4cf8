//! `cargo xtask curves --x f:0:1 --y omega:0.5:2 [--variant v] [--out dir]
//! [--quick] [--threads N] [--params file.json]`: the bifurcation curves of
//! any two parameter fields. The one-parameter branches of `--x` are
//! continued over its range at the parameter file's value of `--y` (Table 1
//! by default), seeded as the `branches` figure seeds a panel (from the
//! initial condition after the transient and from the equilibria, at the
//! range's second grid value); each located fold, period doubling and
//! Neimark–Sacker point is then continued in both parameters over the box
//! ([`figures::compute::curves::compute_plane`]), with its codimension-two
//! points. Parse ([`crate::cli::CurvesArgs`]) → validate and plan ([`plan`]:
//! every input is checked before anything is integrated) → run
//! ([`execute`]).
//!
//! Files, in `--out` (default `target/curves/`), each written atomically:
//! `<variant>_<x>_<y>.png` (the curves over the box),
//! `<variant>_<x>_<y>.csv` (every curve point),
//! `<variant>_<x>_<y>_codim2.csv` (every codimension-two point with its
//! error bound) and `<variant>_<x>_<y>.manifest.json`.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use analysis::{Axis, PlaneGrid};
use figures::compute::curves::compute_plane;
use figures::compute::planes::PlaneSpec;
use figures::planes::write_curves_page;
use figures::{Output, Quality};
use model::{Inputs, Variant};

use crate::cancel;
use crate::cli::CurvesArgs;
use crate::error::XtaskError;
use crate::inputs::{load_params, one_variant, quality, thread_pool};
use crate::lock::check_writable;
use crate::manifest::{manifest_name, workspace_revision, Entry};

/// What a curves run did.
#[derive(Debug, Clone)]
pub struct CurvesReport {
    /// The files written, the manifest last.
    pub files: Vec<PathBuf>,
    /// Curves continued.
    pub curves: usize,
    /// Codimension-two points on them.
    pub codim2: usize,
    /// Wall time (s).
    pub seconds: f64,
}

/// A validated curves run, before any work.
#[derive(Debug)]
pub struct CurvesPlan {
    inputs: Inputs,
    variant: Variant,
    spec: PlaneSpec,
    quality: Quality,
    dir: PathBuf,
    stem: String,
    pool: rayon::ThreadPool,
}

/// `name:min:max` of `--x` or `--y`, parsed as a plane axis of two values
/// (its ends), so that the field and both ends are checked as `plane`
/// checks them.
fn parse_range(option: &'static str, text: &str) -> Result<Axis, XtaskError> {
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(XtaskError::input(
            option,
            format!("{text:?}: expected name:min:max, e.g. f:0:1"),
        ));
    }
    let number = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|_| XtaskError::input(option, format!("{text:?}: {t:?} is not a number")))
    };
    if number(parts[1])? >= number(parts[2])? {
        return Err(XtaskError::input(
            option,
            format!("{text:?}: min must be below max"),
        ));
    }
    Axis::parse(&format!("{text}:2"))
        .map_err(|e| XtaskError::input(option, format!("{text:?}: {e}")))
}

/// Parse and validate everything; decide the output files.
///
/// # Errors
/// [`XtaskError::PlaneInput`] naming the option (`--x`, `--y`, `--out`),
/// parameter-file, budget, variant and thread errors as `figures`.
pub fn plan(args: &CurvesArgs) -> Result<CurvesPlan, XtaskError> {
    let x = parse_range("--x", &args.x)?;
    let y = parse_range("--y", &args.y)?;
    let inputs = load_params(args.run.params.as_deref())?;
    let variant = one_variant(&args.variant)?;
    let grid = PlaneGrid { x, y };
    for (axis, option) in [(&grid.x, "--x"), (&grid.y, "--y")] {
        figures::planes::validate_axis(&inputs.params, axis)
            .map_err(|e| XtaskError::input(option, e))?;
    }
    if grid.x.name == grid.y.name {
        return Err(XtaskError::input(
            "--y",
            format!("{:?}: the same parameter as --x", args.y),
        ));
    }
    let field = |a: &Axis, option| {
        figures::compute::planes::axis_field(&a.name).map_err(|e| XtaskError::input(option, e))
    };
    let (fx, fy) = (field(&grid.x, "--x")?, field(&grid.y, "--y")?);
    let fixed = (fy.get)(&inputs);
    if !(grid.y.min..=grid.y.max).contains(&fixed) {
        return Err(XtaskError::input(
            "--y",
            format!(
                "{}: the curves start at {}'s {} = {}, outside [{}, {}]",
                args.y,
                crate::inputs::params_source(args.run.params.as_deref()),
                fy.name,
                figures::budget::as_written(fixed),
                grid.y.min,
                grid.y.max
            ),
        ));
    }
    let quality = quality(args.quick);
    // the cost rule of the branches (a forcing period within Figure 8's
    // recording window) at every forcing frequency the run meets
    let mut at = inputs;
    for (axis, option, text) in [(&grid.x, "--x", &args.x), (&grid.y, "--y", &args.y)] {
        if axis.name == "omega" {
            for w in [axis.min, axis.max] {
                at.params.omega = w;
                figures::budget::check(&at, quality, &["branches"], &format!("{option} {text}"))
                    .map_err(XtaskError::Budget)?;
            }
        }
    }
    figures::budget::check(&inputs, quality, &["branches"], "the parameter file")
        .map_err(XtaskError::Budget)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| crate::paths::workspace_root().join("target").join("curves"));
    // an existing file, or a directory that cannot be made or written
    check_writable(&dir)?;
    let stem = format!("{}_{}_{}", variant.name(), fx.name, fy.name);
    let id: &'static str = Box::leak(format!("{}_{}", fx.name, fy.name).into_boxed_str());
    let spec = PlaneSpec {
        id,
        x: (fx.name, grid.x.min, grid.x.max),
        y: (fy.name, grid.y.min, grid.y.max),
        along_x: "",
        along_y: "",
    };
    let pool = thread_pool(args.run.threads)?;
    Ok(CurvesPlan {
        inputs,
        variant,
        spec,
        quality,
        dir,
        stem,
        pool,
    })
}

/// The caption of the page.
fn caption(plan: &CurvesPlan, fixed: f64, starts: usize) -> Vec<String> {
    let (xs, _) = figures::plot::symbol_unit(plan.spec.x.0);
    let (ys, _) = figures::plot::symbol_unit(plan.spec.y.0);
    vec![
        figures::plot::variant_line(plan.variant),
        figures::plot::params_caption(&plan.inputs.params),
        format!(
            "the located folds, period doublings and Neimark–Sacker points of the {xs} branches at \
             {ys} = {fixed} ({starts} curve(s) and direction(s)), followed in ({xs}, {ys}) by \
             minimally augmented systems ({} settings)",
            plan.quality.name()
        ),
    ]
}

/// Continue the branches and the curves of `plan` and write the files.
///
/// # Errors
/// Computation errors, cancellation, file errors naming the file.
pub fn execute(plan: &CurvesPlan) -> Result<CurvesReport, XtaskError> {
    let start = Instant::now();
    let failed = |e| XtaskError::figure("curves", plan.variant.name(), e);
    let s = figures::settings::curves::settings(plan.quality);
    let cancel: &AtomicBool = cancel::flag();
    let x0 = plan.inputs.initial.to_array();
    let (xs, _) = figures::plot::symbol_unit(plan.spec.x.0);
    eprintln!("curves: continuing the {xs} branches, then their located points in two parameters");
    let (panel, curves) = plan
        .pool
        .install(|| {
            let panel = figures::compute::branches::compute_panel_over(
                plan.inputs.params,
                x0,
                plan.variant,
                plan.spec.x.0,
                (plan.spec.x.1, plan.spec.x.2),
                &s.branches,
                &[],
                cancel,
            )?;
            let curves = compute_plane(
                plan.inputs.params,
                plan.variant,
                &s,
                plan.spec,
                &panel,
                cancel,
            )?;
            Ok((panel, curves))
        })
        .map_err(failed)?;
    let out = Output::new(&plan.dir);
    let caption = caption(plan, curves.fixed, curves.curves.len());
    let mut files = write_curves_page(&out, &plan.stem, caption, &curves).map_err(failed)?;
    let seconds = start.elapsed().as_secs_f64();
    let codim2: usize = curves.curves.iter().map(|c| c.curve.codim2.len()).sum();
    let mut summary = serde_json::Map::new();
    let mut put = |k: &str, v: serde_json::Value| {
        summary.insert(k.to_string(), v);
    };
    put(
        "x",
        format!("{}:{}:{}", plan.spec.x.0, plan.spec.x.1, plan.spec.x.2).into(),
    );
    put(
        "y",
        format!("{}:{}:{}", plan.spec.y.0, plan.spec.y.1, plan.spec.y.2).into(),
    );
    put("fixed", curves.fixed.into());
    put("located", panel.detected.len().into());
    put("curves", curves.curves.len().into());
    put("codim2", codim2.into());
    put("failures", curves.failures.clone().into());
    put("skipped", curves.skipped.clone().into());
    put("threads", plan.pool.current_num_threads().into());
    let entry = Entry {
        id: "curves".into(),
        variant: plan.variant.name().into(),
        reproduces: "bifurcation curves in two parameters (not in the paper)".into(),
        files: files.clone(),
        parameters: serde_json::to_value(plan.inputs).expect("inputs serialise"),
        quality: plan.quality.name().into(),
        seconds,
        git_revision: workspace_revision(),
        summary,
    };
    let json = serde_json::to_string_pretty(&entry).expect("an entry serialises") + "\n";
    files.push(
        out.write(
            &manifest_name(&format!("{}.csv", plan.stem)),
            json.as_bytes(),
        )
        .map_err(failed)?,
    );
    Ok(CurvesReport {
        files: files.iter().map(|f| plan.dir.join(f)).collect(),
        curves: curves.curves.len(),
        codim2,
        seconds,
    })
}

/// `cargo xtask curves`: [`plan`], then [`execute`].
///
/// # Errors
/// As [`plan`] and [`execute`].
pub fn run(args: &CurvesArgs) -> Result<CurvesReport, XtaskError> {
    execute(&plan(args)?)
}
