//! `cargo xtask basins [--variant v] [--f F] [--n N] [--shard K/N]
//! [--out file] [--threads N] [--params file.json]`: the basin map of one
//! variant on the (θ0, q0) slice of the `basins` artifact
//! ([`figures::basins::slice`]: θ0, q0 ∈ [−1.5, 1.5] on `N × N` points,
//! φ0, ψ0 as stated, forcing phase 0), with the artifact's options
//! ([`figures::settings::basin_options`]), at Table 1 or the parameter
//! file, the forcing amplitude optionally set by `--f`. Parse
//! ([`crate::cli::BasinsArgs`]) → validate and plan ([`plan`]: every input
//! is checked before anything is integrated) → run ([`execute`]).
//!
//! Without `--shard` it writes the map file, with `--shard K/N` a shard
//! file ([`crate::basin_file`]). A basin point is not independent of the
//! others (attractors found late are numbered in grid order), so a shard
//! holds what the capture pass gave each point and `cargo xtask merge`
//! finishes the map ([`analysis::finish_basins`]): the bytes of the
//! unsharded run.

use std::path::PathBuf;
use std::time::Instant;

use analysis::{basin_shard_lanes, Shard};
use figures::FigureError;
use model::{FuelSlosh, FuelSloshLanes, Inputs, Variant};

use crate::basin_file::{map_text, settings_text, write_shard, BasinHeader, MAX_N};
use crate::cancel;
use crate::cli::BasinsArgs;
use crate::error::XtaskError;
use crate::inputs::{load_params, one_variant, shard, thread_pool};
use crate::manifest::workspace_revision;
use crate::outfile::OutFile;

/// What a basins run did.
#[derive(Debug, Clone)]
pub struct BasinsReport {
    /// The file written.
    pub out: PathBuf,
    /// Its shard (`None`: the whole map).
    pub shard: Option<Shard>,
    /// Points computed.
    pub points: usize,
    /// Attractors found (the whole map only).
    pub attractors: Option<usize>,
    /// Wall time (s).
    pub seconds: f64,
}

/// A validated basins run, before any work.
#[derive(Debug)]
pub struct BasinsPlan {
    inputs: Inputs,
    variant: Variant,
    n: usize,
    shard: Option<Shard>,
    out: OutFile,
    pool: rayon::ThreadPool,
}

/// Parse and validate everything; decide the output file.
///
/// # Errors
/// [`XtaskError::PlaneInput`] naming the option (`--f`, `--n`, `--shard`,
/// `--out`), parameter-file, variant and thread errors as `figures`.
pub fn plan(args: &BasinsArgs) -> Result<BasinsPlan, XtaskError> {
    let shard = shard(args.shard.as_deref())?;
    let mut inputs = load_params(args.run.params.as_deref())?;
    let variant = one_variant(&args.variant)?;
    if let Some(f) = args.f {
        if !f.is_finite() {
            return Err(XtaskError::input(
                "--f",
                format!("{f}: a finite amplitude (rad/s²)"),
            ));
        }
        inputs.params.f = f;
        inputs.validate().map_err(|e| XtaskError::input("--f", e))?;
    }
    if args.n < 2 || args.n > MAX_N {
        return Err(XtaskError::input(
            "--n",
            format!("{}: between 2 and {MAX_N} points per axis", args.n),
        ));
    }
    let points = args.n * args.n;
    figures::settings::basin_options(variant)
        .validate()
        .map_err(|e| XtaskError::input("--variant", e))?;
    figures::basins::slice(&inputs, args.n)
        .validate()
        .map_err(|e| XtaskError::input("--n", e))?;
    if let Some(s) = shard {
        if s.count > points {
            return Err(XtaskError::input(
                "--shard",
                format!("{s}: more shards than the map's {points} points"),
            ));
        }
    }
    let opts = figures::settings::basin_options(variant);
    let t = std::f64::consts::TAU / inputs.params.omega.abs();
    let runs = shard.map_or(points, |s| s.range(points).len()) as f64;
    let at = crate::contract::at_omega(
        inputs.params.omega,
        &crate::inputs::params_source(args.run.params.as_deref()),
    );
    crate::contract::check_resolved("basins", t, opts.dt, &at)?;
    // a shard holds its own outcomes; the whole map holds every point's
    crate::contract::check(
        "basins",
        &format!(
            "the map of {} × {} points{} at {at}",
            args.n,
            args.n,
            shard.map_or(String::new(), |s| format!(" (shard {s})"))
        ),
        crate::contract::Cost::new(
            crate::contract::basin_steps(&opts, t, runs, 1.0),
            runs * crate::contract::BYTES_PER_DRAW,
        ),
        "split it with --shard K/N, or a coarser --n, or a larger ω",
    )?;
    let stem = format!("{}_{}", variant.name(), args.n);
    let out = OutFile::given_or(args.out.as_deref(), "basins", &stem, shard);
    out.check()?;
    let pool = thread_pool(args.run.threads)?;
    Ok(BasinsPlan {
        inputs,
        variant,
        n: args.n,
        shard,
        out,
        pool,
    })
}

fn header(plan: &BasinsPlan) -> BasinHeader {
    BasinHeader {
        variant: plan.variant.name().to_string(),
        n: plan.n,
        settings: settings_text(plan.variant),
        inputs: serde_json::to_string(&plan.inputs).expect("inputs serialise"),
        git_revision: workspace_revision(),
    }
}

/// Compute the plan's map or shard and write the file (atomically: a
/// stopped run leaves no partial file).
///
/// # Errors
/// Computation errors, cancellation, file errors naming the file.
pub fn execute(plan: &BasinsPlan) -> Result<BasinsReport, XtaskError> {
    let start = Instant::now();
    let head = header(plan);
    let sys = FuelSlosh::new(&plan.inputs.params, plan.variant);
    let slice = figures::basins::slice(&plan.inputs, plan.n);
    let opts = figures::settings::basin_options(plan.variant);
    let ctl = cancel::control();
    let failed = |e: FigureError| XtaskError::figure("basins", plan.variant.name(), e);
    let (points, attractors) = match plan.shard {
        None => {
            let map = plan
                .pool
                .install(|| figures::basins::lane_basins(&sys, &slice, &opts, &ctl))
                .map_err(|e| failed(e.into()))?;
            let text = map_text(&head, &map);
            plan.out
                .write_streamed("basins.csv", |w| {
                    w.write_all(text.as_bytes())
                        .map_err(|e| plan.out.io_error(e))
                })
                .map_err(failed)?;
            (map.points.len(), Some(map.attractors.len()))
        }
        Some(shard) => {
            let outcomes = plan
                .pool
                .install(|| {
                    let lanes = FuelSloshLanes::new([sys; analysis::BASIN_LANES]);
                    basin_shard_lanes(&sys, &lanes, &slice, &opts, shard, &ctl)
                })
                .map_err(|e| failed(e.into()))?;
            let range = shard.range(slice.len());
            plan.out
                .write_streamed("basins.csv", |w| {
                    write_shard(w, &head, shard, &range, &outcomes)
                        .map_err(|e| plan.out.io_error(e))
                })
                .map_err(failed)?;
            (outcomes.len(), None)
        }
    };
    Ok(BasinsReport {
        out: plan.out.path().to_path_buf(),
        shard: plan.shard,
        points,
        attractors,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// `cargo xtask basins`: [`plan`], then [`execute`].
///
/// # Errors
/// As [`plan`] and [`execute`].
pub fn run(args: &BasinsArgs) -> Result<BasinsReport, XtaskError> {
    execute(&plan(args)?)
}
