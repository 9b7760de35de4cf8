//! `cargo xtask stability [--variant v] [--sweep name:min:max:count]
//! [--half-width h | h0,h1,h2,h3] [--slice] [--samples N |
//! --target-half-width h] [--seed S] [--shard K/N] [--out file]
//! [--threads N] [--params file.json]`: the attractors of one variant
//! continued in one parameter with their basin shares
//! ([`figures::compute::stability::Sweep`]: Monte-Carlo basin stability of
//! the same draws at every value, seeded by the previous value's
//! attractors, matched across values), in a 4-D box around the origin or
//! on its (θ0, q0) slice, with the basin maps' options
//! ([`figures::settings::basin_options`]). Its defaults are the
//! `stability` figure's, so the unsharded run at the defaults computes the
//! figure's box panel. Parse ([`crate::cli::StabilityArgs`]) → validate
//! and plan ([`plan`]: every input is checked before anything is
//! integrated) → run ([`execute`]).
//!
//! Without `--shard` it writes the result file, with `--shard K/N` a shard
//! file ([`crate::stability_file`]): the outcomes of draws
//! [`analysis::Shard::range`] at every value. A shard follows every value
//! alone (the seeds of the next value come from discovery, which every
//! shard runs in full), and `cargo xtask merge` finishes each value from
//! the shards' outcomes: the bytes of the unsharded run.
//!
//! # Bounds
//! At most [`MAX_VALUES`] values, [`MAX_SAMPLES`] draws per value and
//! [`MAX_STATES`] draws over all values ([`crate::stability_file`]). A run holds one value's outcomes
//! at a time (a shard writes each value as it is done); the merge holds
//! every shard's outcomes: a draw no attractor captures keeps its last 200
//! section points (6.4 kB), so the merge's worst case, every draw of
//! every value uncaptured, is 6.4 kB × [`MAX_STATES`] = 12.8 GB, inside
//! this machine's 24 GiB; the printed equations' draws are nearly all
//! captured or escape (their shard files are 10–40 bytes a draw).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use analysis::{Axis, Shard, StateBox};
use figures::compute::stability::Sweep;
use figures::FigureError;
use model::{Inputs, Variant, ESCAPE_RADIUS};

use crate::cancel;
use crate::cli::StabilityArgs;
use crate::error::XtaskError;
use crate::inputs::{load_params, one_variant, shard, thread_pool};
use crate::outfile::OutFile;
use crate::stability_file::{
    header, result_text, write_shard_head, write_value, MAX_SAMPLES, MAX_STATES, MAX_VALUES,
};

/// What a stability run did.
#[derive(Debug, Clone)]
pub struct StabilityReport {
    /// The file written.
    pub out: PathBuf,
    /// Its shard (`None`: the whole run).
    pub shard: Option<Shard>,
    /// Values of the sweep.
    pub values: usize,
    /// Draws per value computed (the shard's).
    pub draws: usize,
    /// Global attractors found (the whole run only).
    pub attractors: Option<usize>,
    /// Wall time (s).
    pub seconds: f64,
}

/// A validated stability run, before any work.
#[derive(Debug)]
pub struct StabilityPlan {
    inputs: Inputs,
    variant: Variant,
    sweep: Axis,
    states: StateBox<4>,
    slice: bool,
    shard: Option<Shard>,
    out: OutFile,
    pool: rayon::ThreadPool,
    progress: bool,
}

/// `--half-width`: one value for every component or four.
fn half_widths(text: &str) -> Result<[f64; 4], XtaskError> {
    let bad = |why: String| XtaskError::input("--half-width", format!("{text:?}: {why}"));
    let parts: Vec<&str> = text.split(',').collect();
    let nums = parts
        .iter()
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .map_err(|_| bad(format!("{p:?} is not a number")))
        })
        .collect::<Result<Vec<f64>, _>>()?;
    let h: [f64; 4] = match nums[..] {
        [h] => [h; 4],
        [a, b, c, d] => [a, b, c, d],
        _ => return Err(bad("one half-width, or four separated by commas".into())),
    };
    for (c, v) in h.iter().enumerate() {
        if !v.is_finite() || *v < 0.0 {
            return Err(bad(format!("component {c} is {v}: finite and >= 0")));
        }
        if *v >= ESCAPE_RADIUS {
            return Err(bad(format!(
                "component {c} is {v}: below the escape radius {ESCAPE_RADIUS} (a draw \
                 beyond it has escaped before it starts)"
            )));
        }
    }
    if h.iter().all(|v| *v == 0.0) {
        return Err(bad("every half-width is 0: the box is one point".into()));
    }
    Ok(h)
}

/// Parse and validate everything; decide the output file.
///
/// # Errors
/// [`XtaskError::PlaneInput`] naming the option (`--sweep`,
/// `--half-width`, `--samples`, `--target-half-width`, `--shard`,
/// `--out`), parameter-file, variant and thread errors as `figures`.
pub fn plan(args: &StabilityArgs) -> Result<StabilityPlan, XtaskError> {
    let shard = shard(args.shard.as_deref())?;
    let inputs = load_params(args.run.params.as_deref())?;
    let variant = one_variant(&args.variant)?;
    let fig = figures::settings::stability::settings(figures::Quality::Publication, variant);
    let sweep = match &args.sweep {
        Some(t) => Axis::parse(t).map_err(|e| XtaskError::input("--sweep", e))?,
        None => Axis::new("f", fig.f_min, fig.f_max, fig.f_count).expect("the figure's sweep"),
    };
    if sweep.n > MAX_VALUES {
        return Err(XtaskError::input(
            "--sweep",
            format!("{} values: at most {MAX_VALUES}", sweep.n),
        ));
    }
    // every value is one the model takes (a frequency > 0, a damping >= 0, …)
    figures::compute::planes::validate_axis(&inputs.params, &sweep)
        .map_err(|e| XtaskError::input("--sweep", e))?;
    let half = match &args.half_width {
        Some(t) => half_widths(t)?,
        None => fig.half_width,
    };
    let samples = match (args.samples, args.target_half_width) {
        (Some(n), _) => {
            if n == 0 || n > MAX_SAMPLES {
                return Err(XtaskError::input(
                    "--samples",
                    format!("{n}: between 1 and {MAX_SAMPLES}"),
                ));
            }
            n
        }
        (None, Some(h)) => StateBox::<4>::samples_for_half_width(h)
            .ok()
            .filter(|n| *n <= MAX_SAMPLES)
            .ok_or_else(|| {
                XtaskError::input(
                    "--target-half-width",
                    format!(
                        "{h}: in (0, 0.5), needing at most {MAX_SAMPLES} draws (0.001 or wider)"
                    ),
                )
            })?,
        (None, None) => fig.samples,
    };
    if samples.saturating_mul(sweep.n) > MAX_STATES {
        return Err(XtaskError::input(
            "--samples",
            format!(
                "{samples} draws × {} values = {}: at most {MAX_STATES} draws in all (the \
                 merge holds them; fewer values or draws, or several runs over parts of the sweep)",
                sweep.n,
                samples * sweep.n
            ),
        ));
    }
    if let Some(s) = shard {
        if s.count > samples {
            return Err(XtaskError::input(
                "--shard",
                format!("{s}: more shards than the {samples} draws"),
            ));
        }
    }
    let sampled = if args.slice {
        figures::compute::stability::Sampled::Slice
    } else {
        figures::compute::stability::Sampled::Box4
    };
    let settings = figures::settings::stability::Settings {
        samples,
        seed: args.seed,
        half_width: half,
        ..fig
    };
    let states = figures::compute::stability::states(&inputs, &settings, sampled);
    analysis::InitialStates::validate(&states).map_err(|e| XtaskError::input("--half-width", e))?;
    figures::settings::basin_options(variant)
        .validate()
        .map_err(|e| XtaskError::input("--variant", e))?;
    // a run holds one value's draws (of its shard) at a time; the steps
    // are every value's, at the longest forcing period of the sweep
    let (t_min, t) = crate::contract::forcing_periods(&[&sweep], inputs.params.omega);
    let draws = shard.map_or(samples, |s| s.range(samples).len()) as f64;
    let opts = figures::settings::basin_options(variant);
    let source = crate::inputs::params_source(args.run.params.as_deref());
    let at = if sweep.name == "omega" {
        format!(
            "ω up to {} (--sweep)",
            figures::budget::as_written(sweep.min.abs().max(sweep.max.abs()))
        )
    } else {
        crate::contract::at_omega(inputs.params.omega, &source)
    };
    crate::contract::check_resolved("stability", t_min, opts.dt, &at)?;
    crate::contract::check(
        "stability",
        &format!("{} values × {draws} draws at {at}", sweep.n),
        crate::contract::Cost::new(
            crate::contract::basin_steps(&opts, t, draws * sweep.n as f64, sweep.n as f64),
            draws * crate::contract::BYTES_PER_DRAW,
        ),
        "split the draws with --shard K/N, or fewer values or --samples",
    )?;
    let stem = format!("{}_{}", variant.name(), sampled.name());
    let out = OutFile::given_or(args.out.as_deref(), "stability", &stem, shard);
    out.check()?;
    let pool = thread_pool(args.run.threads)?;
    Ok(StabilityPlan {
        inputs,
        variant,
        sweep,
        states,
        slice: args.slice,
        shard,
        out,
        pool,
        progress: std::io::stderr().is_terminal(),
    })
}

/// Compute the plan's run or shard and write the file (atomically: a
/// stopped run leaves no partial file).
///
/// # Errors
/// Computation errors, cancellation, file errors naming the file.
pub fn execute(plan: &StabilityPlan) -> Result<StabilityReport, XtaskError> {
    let start = Instant::now();
    let head = header(
        plan.variant,
        &plan.sweep,
        &plan.states,
        plan.slice,
        &plan.inputs,
    );
    let sweep = Sweep {
        inputs: &plan.inputs,
        variant: plan.variant,
        field: &plan.sweep.name,
        states: plan.states,
    };
    let values = plan.sweep.values();
    let ctl = cancel::control();
    let failed = |e: FigureError| XtaskError::figure("stability", plan.variant.name(), e);
    let n = values.len();
    let say = |k: usize| {
        if plan.progress {
            eprint!("\r  stability: value {} of {n}", k + 1);
            if k + 1 == n {
                eprintln!();
            }
        }
    };
    let (draws, attractors) = match plan.shard {
        None => {
            let done = std::sync::atomic::AtomicUsize::new(0);
            let tick = || say(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed));
            let g = plan
                .pool
                .install(|| sweep.run(&values, &ctl, &tick))
                .map_err(failed)?;
            let text = result_text(&head, &g);
            plan.out
                .write_streamed("stability.csv", |w| {
                    w.write_all(text.as_bytes())
                        .map_err(|e| plan.out.io_error(e))
                })
                .map_err(failed)?;
            (plan.states.samples, Some(g.lifetimes.len()))
        }
        Some(shard) => {
            let range = shard.range(plan.states.samples);
            plan.out
                .write_streamed("stability.csv", |w| {
                    let io = |e| plan.out.io_error(e);
                    write_shard_head(w, &head, shard, &range).map_err(io)?;
                    plan.pool.install(|| {
                        sweep.shard(&values, shard, &ctl, |k, o| {
                            say(k);
                            write_value(w, k, values[k], &o).map_err(io)
                        })
                    })
                })
                .map_err(failed)?;
            (range.len(), None)
        }
    };
    Ok(StabilityReport {
        out: plan.out.path().to_path_buf(),
        shard: plan.shard,
        values: n,
        draws,
        attractors,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// `cargo xtask stability`: [`plan`], then [`execute`].
///
/// # Errors
/// As [`plan`] and [`execute`].
pub fn run(args: &StabilityArgs) -> Result<StabilityReport, XtaskError> {
    execute(&plan(args)?)
}
