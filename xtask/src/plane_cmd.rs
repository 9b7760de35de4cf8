//! `cargo xtask plane --x f:0:1:400 --y omega:0.5:2:400 [--variant v]
//! [--shard K/N] [--out file] [--quick] [--threads N] [--params file.json]`:
//! one two-parameter plane (or shard `K` of `N` of it) as a plane file
//! (the format of [`figures::planes`]: a `#` header naming the variant, the
//! axes, the settings, the inputs, the git revision, the shard and its
//! points, then one row per point). Parse ([`crate::cli::PlaneArgs`]) →
//! validate and plan ([`plan`]: every input is checked before anything is
//! integrated) → run ([`execute`]).
//!
//! The points of shard `K/N` are [`analysis::Shard::range`] of the
//! `n_x · n_y` points in index order; each point's result depends only on
//! its inputs, so `cargo xtask merge` of any sharding gives the bytes of
//! the unsharded run.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::Instant;

use analysis::{Axis, Control, PlaneGrid, Shard};
use figures::planes::{for_each_point, settings_text, validate_axes, validate_axis, PlaneHeader};
use figures::Quality;
use model::{Inputs, Variant};

use crate::cancel;
use crate::cli::PlaneArgs;
use crate::contract;
use crate::error::XtaskError;
use crate::inputs::{check_budget, load_params, one_variant, quality, shard, thread_pool, windows};
use crate::manifest::{manifest_name, workspace_revision, Entry};
use crate::outfile::OutFile;

/// What a plane run did.
#[derive(Debug, Clone)]
pub struct PlaneReport {
    /// The file written.
    pub out: PathBuf,
    /// Its manifest ([`crate::manifest::manifest_name`]): settings, wall
    /// time, threads.
    pub manifest: PathBuf,
    /// Its shard.
    pub shard: Shard,
    /// Points computed.
    pub points: usize,
    /// Wall time (s).
    pub seconds: f64,
}

/// A validated plane run, before any work.
#[derive(Debug)]
pub struct PlanePlan {
    inputs: Inputs,
    variant: Variant,
    grid: PlaneGrid,
    shard: Shard,
    quality: Quality,
    settings: figures::settings::planes::Settings,
    out: OutFile,
    pool: rayon::ThreadPool,
}

/// Parse and validate everything; decide the output file.
///
/// # Errors
/// [`XtaskError::PlaneInput`] naming the option (`--x`, `--y`, `--shard`,
/// `--out`), parameter-file, variant and thread errors as `figures`.
pub fn plan(args: &PlaneArgs) -> Result<PlanePlan, XtaskError> {
    let x = Axis::parse(&args.x).map_err(|e| XtaskError::input("--x", e))?;
    let y = Axis::parse(&args.y).map_err(|e| XtaskError::input("--y", e))?;
    for (axis, flag) in [(&x, "--x"), (&y, "--y")] {
        if axis.n > contract::MAX_AXIS_VALUES {
            return Err(XtaskError::input(
                flag,
                format!(
                    "{axis}: {} values, at most {} per axis",
                    axis.n,
                    contract::MAX_AXIS_VALUES
                ),
            ));
        }
    }
    let shard = shard(args.shard.as_deref())?.unwrap_or(Shard::WHOLE);
    let inputs = load_params(args.run.params.as_deref())?;
    let variant = one_variant(&args.variant)?;
    let grid = PlaneGrid { x, y };
    validate_axis(&inputs.params, &grid.x).map_err(|e| XtaskError::input("--x", e))?;
    validate_axis(&inputs.params, &grid.y).map_err(|e| XtaskError::input("--y", e))?;
    validate_axes(&inputs.params, &grid).map_err(|e| XtaskError::input("--y", e))?;
    let quality = quality(args.quick);
    // the cost rules of `figures` (a forcing period within the recording
    // window, the 0-1 samples per point) for every forcing frequency the
    // plane runs: the axis's values, or the parameter file's ω
    let mut omega_axis = false;
    for (axis, flag) in [(&grid.x, "--x"), (&grid.y, "--y")] {
        if axis.name == "omega" {
            omega_axis = true;
            for w in axis.values() {
                let mut at = inputs;
                at.params.omega = w;
                figures::budget::check(&at, quality, &["planes"], &format!("{flag} {axis}"))
                    .map_err(XtaskError::Budget)?;
            }
        }
    }
    if !omega_axis {
        check_budget(&inputs, quality, &["planes"], args.run.params.as_deref())?;
    }
    if shard.count > grid.len() {
        return Err(XtaskError::input(
            "--shard",
            format!(
                "{shard}: more shards than the plane's {} points",
                grid.len()
            ),
        ));
    }
    let stem = format!("{}_{}_{}", variant.name(), grid.x.name, grid.y.name);
    let tag = Some(shard).filter(|s| !s.is_whole());
    let out = OutFile::given_or(args.out.as_deref(), "planes", &stem, tag);
    out.check()?;
    let settings = windows(figures::settings::planes::settings(quality), &args.windows)?;
    cost(&inputs, &grid, shard, &settings, args.run.threads)?;
    let pool = thread_pool(args.run.threads)?;
    Ok(PlanePlan {
        inputs,
        variant,
        grid,
        shard,
        quality,
        settings,
        out,
        pool,
    })
}

/// Check the plane's points against the command's contract
/// ([`crate::contract`]): each point's steps at the longest forcing period
/// of the plane, its 0-1 samples at the shortest; the points are streamed
/// (memory for the `threads × LANES` points in flight, not per plane).
///
/// # Errors
/// [`XtaskError::Contract`].
pub fn cost(
    inputs: &Inputs,
    grid: &PlaneGrid,
    shard: Shard,
    settings: &figures::settings::planes::Settings,
    threads: Option<usize>,
) -> Result<(), XtaskError> {
    let (t_min, t_max) = contract::forcing_periods(&[&grid.x, &grid.y], inputs.params.omega);
    let w = contract::PointWindows::of(settings);
    contract::check_resolved("plane", t_min, settings.dt, "the plane's largest ω")?;
    contract::check_zero_one("plane", &w, t_min)?;
    let points = shard.range(grid.len()).len() as f64;
    // the points in flight: a lane group of each worker
    let threads = threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let block = (threads * analysis::LANES).min(grid.len()) as f64;
    let steps = points * w.steps_at(t_max).max(w.steps_at(t_min));
    let bytes = block * (w.bytes_at(t_min) + 256.0);
    contract::check(
        "plane",
        &format!(
            "the plane of {} × {} points{}",
            grid.x.n,
            grid.y.n,
            shard_text(shard)
        ),
        contract::Cost::new(steps, bytes),
        "split it with --shard K/N (each shard is bounded alone), or ask for fewer points or \
         shorter windows (--transient, --record, --max-record) or a larger --dt",
    )
}

/// ` (shard K/N)`, or nothing for the whole.
fn shard_text(shard: Shard) -> String {
    if shard.is_whole() {
        String::new()
    } else {
        format!(" (shard {shard})")
    }
}

/// The header of a plane run of `plan` (the git revision of the workspace).
fn header(plan: &PlanePlan) -> PlaneHeader {
    let opts = figures::settings::planes::certify(&plan.settings);
    PlaneHeader {
        variant: plan.variant.name().to_string(),
        x: plan.grid.x.to_string(),
        y: plan.grid.y.to_string(),
        settings: settings_text(plan.quality.name(), &opts),
        inputs: serde_json::to_string(&plan.inputs).expect("inputs serialise"),
        git_revision: workspace_revision(),
    }
}

/// Compute the plan's points and write the file (atomically: a stopped run
/// leaves no partial file).
///
/// # Errors
/// Computation errors, cancellation, file errors naming the file.
pub fn execute(plan: &PlanePlan) -> Result<PlaneReport, XtaskError> {
    let start = Instant::now();
    let opts = figures::settings::planes::certify(&plan.settings);
    let range = plan.shard.range(plan.grid.len());
    let head = header(plan);
    let name = plan.out.name("plane.csv");
    let failed = |e| XtaskError::figure("plane", plan.variant.name(), e);
    let progress = figures::Progress::stderr();
    let bar = progress.bar(range.len() as u64, &format!("plane {name}"));
    let tick = || bar.inc(1);
    let ctl = Control {
        cancel: Some(cancel::flag()),
        on_progress: Some(&tick),
    };
    let load = load_average();
    plan.out
        .write_streamed("plane.csv", |w| {
            let io = |e| plan.out.io_error(e);
            w.write_all(head.text(plan.shard, &range).as_bytes())
                .map_err(io)?;
            let mut write_error = None;
            let mut rows = figures::csv::row_writer(&mut *w);
            plan.pool.install(|| {
                for_each_point(
                    &plan.inputs,
                    plan.variant,
                    &plan.grid,
                    range.clone(),
                    &opts,
                    &ctl,
                    |p| match rows.write_record(figures::planes::row_fields(&plan.grid, &p)) {
                        Ok(()) => ControlFlow::Continue(()),
                        Err(e) => {
                            write_error = Some(e.into());
                            ControlFlow::Break(())
                        }
                    },
                )
            })?;
            match write_error.or_else(|| rows.flush().err()) {
                Some(e) => Err(io(e)),
                None => Ok(()),
            }
        })
        .map_err(failed)?;
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let manifest = manifest_name(&name);
    let entry = manifest_entry(plan, &head, &name, &range, seconds, load);
    let json = serde_json::to_string_pretty(&entry).expect("an entry serialises") + "\n";
    figures::Output::new(plan.out.dir())
        .write_record(&manifest, json.as_bytes())
        .map_err(failed)?;
    Ok(PlaneReport {
        out: plan.out.path().to_path_buf(),
        manifest: plan.out.dir().join(manifest),
        shard: plan.shard,
        points: range.len(),
        seconds,
    })
}

/// The 1-minute load average (`/proc/loadavg`), where there is one.
fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// The manifest entry of a plane run, in the format of `figures/manifest.json`:
/// what was computed, with what, how long it took (wall time, threads and
/// the load average at the start) and at which revision. A file of its own
/// beside each plane file, so that shards written at the same time into one
/// directory never race on a shared manifest.
fn manifest_entry(
    plan: &PlanePlan,
    head: &PlaneHeader,
    name: &str,
    range: &std::ops::Range<usize>,
    seconds: f64,
    load: Option<f64>,
) -> Entry {
    let mut summary = serde_json::Map::new();
    let mut put = |k: &str, v: serde_json::Value| {
        summary.insert(k.to_string(), v);
    };
    put("x", head.x.clone().into());
    put("y", head.y.clone().into());
    put("shard", plan.shard.to_string().into());
    put("points", format!("{}..{}", range.start, range.end).into());
    put("settings", head.settings.clone().into());
    put("threads", plan.pool.current_num_threads().into());
    put(
        "load_average_at_start",
        load.map_or(serde_json::Value::Null, Into::into),
    );
    put(
        "points_per_second",
        (range.len() as f64 / seconds.max(1e-9)).into(),
    );
    Entry {
        id: "plane".into(),
        variant: plan.variant.name().into(),
        reproduces: "a two-parameter plane of λ1, class, period and escape (not in the paper)"
            .into(),
        files: vec![name.to_string()],
        parameters: serde_json::to_value(plan.inputs).expect("inputs serialise"),
        quality: plan.quality.name().into(),
        seconds,
        git_revision: head.git_revision.clone(),
        summary,
    }
}

/// `cargo xtask plane`: [`plan`], then [`execute`].
///
/// # Errors
/// As [`plan`] and [`execute`].
pub fn run(args: &PlaneArgs) -> Result<PlaneReport, XtaskError> {
    execute(&plan(args)?)
}
