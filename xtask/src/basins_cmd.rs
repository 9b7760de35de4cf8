//! `cargo xtask basins [--variant v] [--f F] [--n N] [--shard K/N]
//! [--out file] [--threads N] [--params file.json]`: the basin map of one
//! variant on the (θ0, q0) slice of the `basins` artifact
//! ([`figures::basins::slice`]: θ0, q0 ∈ [−1.5, 1.5] on `N × N` points,
//! φ0, ψ0 as stated, forcing phase 0), with the artifact's options
//! ([`figures::settings::basin_options`]), at Table 1 or the parameter
//! file, the forcing amplitude optionally set by `--f`. Parse → validate →
//! plan → run: every input is checked before anything is integrated.
//!
//! Without `--shard` it writes the **map file**: a `#` header (variant,
//! points per axis, settings, inputs, git revision, shard `1/1`, points),
//! one `# attractor …` line per attractor, then `theta0,q0,attractor,time`
//! per point in grid order (`x` fastest; attractor `-1` for an escape; time
//! the escape or capture time). Numbers are written in Rust's shortest
//! round-trip form.
//!
//! With `--shard K/N` it writes a **shard file**: the same header (shard
//! `K/N`, its points [`analysis::Shard::range`] of the `N²` points), then
//! one [`BasinOutcome`] per point: `c,id,t` (captured), `e,t` (escaped),
//! `f,v…` (not captured: the tail's section points, four components each),
//! `g,v…` (matched by features: the eight features, then the last section
//! point). A basin point is not independent of the others (attractors
//! found late are numbered in grid order), so a shard holds what the
//! capture pass gave each point and `cargo xtask merge` finishes the map
//! ([`analysis::finish_basins`]): the bytes of the unsharded run.

use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::time::Instant;

use analysis::{
    basin_shard_lanes, finish_basins, BasinMap, BasinOutcome, BasinPoint, Control, Shard,
};
use analysis::{merge_with, ShardPart};
use figures::{FigureError, Output};
use model::{FuelSlosh, FuelSloshLanes, Inputs, Variant};

use crate::error::XtaskError;
use crate::figures_cmd::{load_params, parse_variants, thread_pool};
use crate::merge_cmd::{MergeArgs, MergeReport};
use crate::paths;

/// First line of a map file.
pub const MAP_FORMAT: &str = "# fuel-slosh basins v1";
/// First line of a shard file.
pub const SHARD_FORMAT: &str = "# fuel-slosh basin shard v1";
/// The column line of a map file.
const MAP_COLUMNS: &str = "theta0,q0,attractor,time";
/// The column line of a shard file.
const SHARD_COLUMNS: &str = "outcome";

/// The most points per axis (`N² = 10⁶` points): the map, and the merge of
/// its shards, hold every point's outcome, and a point no attractor
/// captured keeps its last `record_periods` section points for the late
/// merge (9.6 kB each). Measured: 1000 × 1000 of `printed` at Table 1 peaks
/// at 91 MB; 200 × 200 at F = 0.6 (where every bounded point is matched
/// late) at 15 MB, about 250 MB at 1000 × 1000, inside the 300 MB bound.
pub const MAX_N: usize = 1000;

/// Options of `cargo xtask basins`.
#[derive(Debug, Clone, clap::Args)]
pub struct BasinsArgs {
    /// The model variant: printed, hardening, double-well, double-well-eq2.
    #[arg(long, default_value = "printed")]
    pub variant: String,
    /// The forcing amplitude F (rad/s²) [default: Table 1's or the parameter file's].
    #[arg(long)]
    pub f: Option<f64>,
    /// Points per axis of the slice.
    #[arg(long, default_value_t = 200)]
    pub n: usize,
    /// Compute only shard K of N (1-based), e.g. `3/8`: a shard file for `cargo xtask merge`.
    #[arg(long)]
    pub shard: Option<String>,
    /// The file to write [default: target/basins/VARIANT_N[_K-of-N].csv].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// A JSON file of parameters overriding Table 1 (partial).
    #[arg(long)]
    pub params: Option<PathBuf>,
}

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

/// Everything the shards of one map must agree on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BasinHeader {
    /// Variant name.
    pub variant: String,
    /// Points per axis.
    pub n: usize,
    /// The basin options (their `Debug` text).
    pub settings: String,
    /// The parameters (F included) and initial condition, one-line JSON.
    pub inputs: String,
    /// The code's git revision.
    pub git_revision: String,
}

const KEYS: [&str; 5] = ["variant", "n", "settings", "inputs", "git_revision"];

impl BasinHeader {
    fn fields(&self) -> [String; 5] {
        [
            self.variant.clone(),
            self.n.to_string(),
            self.settings.clone(),
            self.inputs.clone(),
            self.git_revision.clone(),
        ]
    }

    /// The header lines of a file of `format` holding shard `shard`
    /// (points `range`).
    fn text(&self, format: &str, shard: Shard, range: &Range<usize>) -> String {
        let mut s = format!("{format}\n");
        for (k, v) in KEYS.iter().zip(self.fields()) {
            s += &format!("# {k}: {v}\n");
        }
        s += &format!(
            "# shard: {shard}\n# points: {}..{}\n",
            range.start, range.end
        );
        s
    }

    /// What differs from `other` (the first differing key, both values),
    /// or `None`.
    pub fn difference(&self, other: &BasinHeader) -> Option<String> {
        KEYS.iter()
            .zip(self.fields().iter().zip(other.fields()))
            .find(|(_, (a, b))| **a != *b)
            .map(|(k, (a, b))| format!("its {k} is `{b}`, not `{a}`"))
    }
}

/// The settings text of a variant's basin options.
fn settings_text(variant: Variant) -> String {
    format!("{:?}", figures::settings::basin_options(variant))
}

/// A validated basins run, before any work.
#[derive(Debug)]
pub struct BasinsPlan {
    inputs: Inputs,
    variant: Variant,
    n: usize,
    shard: Option<Shard>,
    out: PathBuf,
    pool: rayon::ThreadPool,
}

fn bad(option: &'static str, message: impl std::fmt::Display) -> XtaskError {
    XtaskError::PlaneInput {
        option,
        message: message.to_string(),
    }
}

/// Parse and validate everything; decide the output file.
///
/// # Errors
/// [`XtaskError::PlaneInput`] naming the option (`--f`, `--n`, `--shard`,
/// `--out`), parameter-file, variant and thread errors as `figures`.
pub fn plan(args: &BasinsArgs) -> Result<BasinsPlan, XtaskError> {
    let shard = match &args.shard {
        Some(s) => Some(Shard::parse(s).map_err(|e| bad("--shard", e))?),
        None => None,
    };
    let mut inputs = load_params(args.params.as_deref())?;
    let variant = match parse_variants(std::slice::from_ref(&args.variant))?[..] {
        [v] => v,
        _ => return Err(bad("--variant", "exactly one variant")),
    };
    if let Some(f) = args.f {
        if !f.is_finite() {
            return Err(bad("--f", format!("{f}: a finite amplitude (rad/s²)")));
        }
        inputs.params.f = f;
        inputs.validate().map_err(|e| bad("--f", e))?;
    }
    if args.n < 2 || args.n > MAX_N {
        return Err(bad(
            "--n",
            format!("{}: between 2 and {MAX_N} points per axis", args.n),
        ));
    }
    let points = args.n * args.n;
    figures::settings::basin_options(variant)
        .validate()
        .map_err(|e| bad("--variant", e))?;
    figures::basins::slice(&inputs, args.n)
        .validate()
        .map_err(|e| bad("--n", e))?;
    if let Some(s) = shard {
        if s.count > points {
            return Err(bad(
                "--shard",
                format!("{s}: more shards than the map's {points} points"),
            ));
        }
    }
    let out = match &args.out {
        Some(p) => paths::from_cli(p),
        None => {
            let tag = shard.map_or(String::new(), |s| format!("_{}-of-{}", s.index, s.count));
            paths::workspace_root().join("target/basins").join(format!(
                "{}_{}{tag}.csv",
                variant.name(),
                args.n
            ))
        }
    };
    if out.is_dir() {
        return Err(bad(
            "--out",
            format!("{} is a directory, not a file", out.display()),
        ));
    }
    let parent = out
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    crate::lock::check_writable(&parent)?;
    let pool = thread_pool(args.threads)?;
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
        git_revision: crate::manifest::git_revision(&paths::workspace_root()),
    }
}

/// The whole map file of `map` under `head`.
pub fn map_text(head: &BasinHeader, map: &BasinMap<4>) -> String {
    let n = map.points.len();
    let mut s = head.text(MAP_FORMAT, Shard::WHOLE, &(0..n));
    s += &format!("# attractors: {}\n", map.attractors.len());
    for a in &map.attractors {
        let p = a.sample.last().copied().unwrap_or([f64::NAN; 4]);
        s += &format!(
            "# attractor {}: {}, {} cells, {}, last section point {} {} {} {}\n",
            a.id,
            if a.discovered { "discovered" } else { "late" },
            a.cells.len(),
            if a.features.is_some() {
                "matched by features"
            } else {
                "matched by cells"
            },
            p[0],
            p[1],
            p[2],
            p[3]
        );
    }
    s += MAP_COLUMNS;
    s.push('\n');
    for (k, p) in map.points.iter().enumerate() {
        let x = map.slice.point(k);
        let (id, t) = match p {
            BasinPoint::Attractor { id, t } => (*id as i64, *t),
            BasinPoint::Escaped { t } => (-1, *t),
        };
        s += &format!("{},{},{id},{t}\n", x[0], x[1]);
    }
    s
}

fn values(v: &[f64]) -> String {
    v.iter().map(|x| format!(",{x}")).collect()
}

/// One shard row.
fn outcome_row(o: &BasinOutcome<4>) -> String {
    match o {
        BasinOutcome::Captured { id, t } => format!("c,{id},{t}"),
        BasinOutcome::Escaped { t } => format!("e,{t}"),
        BasinOutcome::Free { tail } => {
            let flat: Vec<f64> = tail.iter().flatten().copied().collect();
            format!("f{}", values(&flat))
        }
        BasinOutcome::Featured { features, last } => {
            format!("g{}{}", values(features), values(last))
        }
    }
}

/// Parse one shard row.
fn parse_outcome(line: &str) -> Result<BasinOutcome<4>, String> {
    let mut parts = line.split(',');
    let kind = parts.next().unwrap_or("");
    let nums: Vec<f64> = parts
        .map(|p| {
            p.parse::<f64>()
                .map_err(|_| format!("`{p}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let point = |c: &[f64]| -> [f64; 4] { [c[0], c[1], c[2], c[3]] };
    match (kind, nums.len()) {
        ("c", 2) => {
            let id = nums[0];
            if id < 0.0 || id.fract() != 0.0 || id > u32::MAX as f64 {
                return Err(format!("`{id}` is not an attractor id"));
            }
            Ok(BasinOutcome::Captured {
                id: id as usize,
                t: nums[1],
            })
        }
        ("e", 1) => Ok(BasinOutcome::Escaped { t: nums[0] }),
        ("f", k) if k > 0 && k % 4 == 0 => Ok(BasinOutcome::Free {
            tail: nums.chunks(4).map(point).collect(),
        }),
        ("g", 12) => Ok(BasinOutcome::Featured {
            features: nums[..8].to_vec(),
            last: point(&nums[8..]),
        }),
        _ => Err(
            "expected `c,id,t`, `e,t`, `f,` and section points of four values, or `g,` and 12 values"
                .to_string(),
        ),
    }
}

/// A shard file read back.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardFile {
    /// The header.
    pub header: BasinHeader,
    /// The shard.
    pub shard: Shard,
    /// The points it covers.
    pub range: Range<usize>,
    /// One outcome per point.
    pub outcomes: Vec<BasinOutcome<4>>,
}

/// Parse a shard file.
///
/// # Errors
/// A message naming the line that is wrong.
pub fn parse_shard(text: &str) -> Result<ShardFile, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, SHARD_FORMAT)) => {}
        Some((_, MAP_FORMAT)) => return Err(
            "a whole basin map, not a shard (write shards with `cargo xtask basins --shard K/N`)"
                .into(),
        ),
        _ => {
            return Err(format!(
                "not a basin shard file: its first line is not `{SHARD_FORMAT}`"
            ))
        }
    }
    let mut value = |key: &str| -> Result<String, String> {
        let (k, line) = lines.next().unwrap_or((0, ""));
        line.strip_prefix(&format!("# {key}: "))
            .map(str::to_string)
            .ok_or_else(|| format!("line {}: expected `# {key}: …`, found `{line}`", k + 1))
    };
    let variant = value("variant")?;
    let n_text = value("n")?;
    let n = n_text
        .parse::<usize>()
        .map_err(|_| format!("`# n: {n_text}`: expected a whole number"))?;
    let settings = value("settings")?;
    let inputs = value("inputs")?;
    let git_revision = value("git_revision")?;
    let shard = Shard::parse(&value("shard")?).map_err(|e| e.to_string())?;
    let points = value("points")?;
    let range = points
        .split_once("..")
        .and_then(|(a, b)| Some(a.parse::<usize>().ok()?..b.parse::<usize>().ok()?))
        .ok_or_else(|| format!("`# points: {points}`: expected a..b"))?;
    match lines.next() {
        Some((_, SHARD_COLUMNS)) => {}
        other => {
            return Err(format!(
                "expected the column line `{SHARD_COLUMNS}`, found `{}`",
                other.map_or("", |(_, l)| l)
            ))
        }
    }
    let outcomes = lines
        .map(|(k, l)| parse_outcome(l).map_err(|e| format!("line {}: {e}", k + 1)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ShardFile {
        header: BasinHeader {
            variant,
            n,
            settings,
            inputs,
            git_revision,
        },
        shard,
        range,
        outcomes,
    })
}

fn write_file(
    out: &Path,
    variant: Variant,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), XtaskError> {
    let name = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "basins.csv".into());
    let dir = out
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    Output::new(&dir)
        .write_with(&name, |tmp| {
            let io = |source| FigureError::Io {
                path: out.to_path_buf(),
                source,
            };
            let file = std::fs::File::create(tmp).map_err(io)?;
            let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
            fill(&mut w).map_err(io)?;
            w.flush().map_err(io)
        })
        .map_err(|error| XtaskError::Figure {
            id: "basins".into(),
            variant: variant.name().into(),
            error,
        })?;
    Ok(())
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
    let ctl = Control {
        cancel: Some(crate::cancel::flag()),
        on_progress: None,
    };
    let figure_err = |e: analysis::AnalysisError| XtaskError::Figure {
        id: "basins".into(),
        variant: plan.variant.name().into(),
        error: e.into(),
    };
    let (points, attractors) = match plan.shard {
        None => {
            let map = plan
                .pool
                .install(|| figures::basins::lane_basins(&sys, &slice, &opts, &ctl))
                .map_err(figure_err)?;
            let text = map_text(&head, &map);
            write_file(&plan.out, plan.variant, |w| w.write_all(text.as_bytes()))?;
            (map.points.len(), Some(map.attractors.len()))
        }
        Some(shard) => {
            let outcomes = plan
                .pool
                .install(|| {
                    let lanes = FuelSloshLanes::new([sys; analysis::BASIN_LANES]);
                    basin_shard_lanes(&sys, &lanes, &slice, &opts, shard, &ctl)
                })
                .map_err(figure_err)?;
            let range = shard.range(slice.len());
            write_file(&plan.out, plan.variant, |w| {
                w.write_all(head.text(SHARD_FORMAT, shard, &range).as_bytes())?;
                writeln!(w, "{SHARD_COLUMNS}")?;
                for o in &outcomes {
                    writeln!(w, "{}", outcome_row(o))?;
                }
                Ok(())
            })?;
            (outcomes.len(), None)
        }
    };
    Ok(BasinsReport {
        out: plan.out.clone(),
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

/// Whether `text` is a basin shard or map file (the merge's dispatch).
pub fn is_basin_file(text: &str) -> bool {
    matches!(text.lines().next(), Some(SHARD_FORMAT | MAP_FORMAT))
}

fn file_error(path: &Path, message: String) -> XtaskError {
    XtaskError::PlaneInput {
        option: "merge",
        message: format!("basin shard file {}: {message}", path.display()),
    }
}

/// `cargo xtask merge` of basin shard files: read and check every shard
/// (the set as [`analysis::merge_with`]: same header, same `N`, each
/// shard once, none missing, each with its points), check that this build
/// has the shards' revision and settings (the merge runs discovery again),
/// finish the map ([`finish_basins`]) and write the map file: the bytes of
/// the unsharded run.
///
/// # Errors
/// A file that cannot be read or is not a shard file (named), a bad set
/// ([`XtaskError::Merge`], naming the files), shards of another revision
/// or settings than this build's, computation and file errors.
pub fn merge(args: &MergeArgs, out: &Path) -> Result<MergeReport, XtaskError> {
    let mut parts: Vec<ShardPart<BasinHeader, BasinOutcome<4>>> = Vec::new();
    for f in &args.files {
        let path = paths::from_cli(f);
        let text = std::fs::read_to_string(&path).map_err(|e| file_error(f, e.to_string()))?;
        let sf = parse_shard(&text).map_err(|e| file_error(f, e))?;
        parts.push(ShardPart {
            label: f.display().to_string(),
            header: sf.header,
            shard: sf.shard,
            range: sf.range,
            points: sf.outcomes,
        });
    }
    let shards = parts.len();
    let first = parts
        .first()
        .map(|p| (p.label.clone(), p.header.n))
        .ok_or(XtaskError::Merge(analysis::ShardError::NoParts))?;
    let (label, n) = first;
    let points = n
        .checked_mul(n)
        .filter(|_| (2..=MAX_N).contains(&n))
        .ok_or_else(|| {
            file_error(
                Path::new(&label),
                format!("`# n: {n}`: between 2 and {MAX_N}"),
            )
        })?;
    let (head, outcomes) =
        merge_with(parts, points, BasinHeader::difference).map_err(XtaskError::Merge)?;
    // this build must be the shards' (discovery runs again)
    let variant = Variant::from_name(&head.variant)
        .map_err(|e| file_error(Path::new(&label), format!("`# variant`: {e}")))?;
    let here = crate::manifest::git_revision(&paths::workspace_root());
    if head.git_revision != here {
        return Err(file_error(
            Path::new(&label),
            format!(
                "the shards were written at revision {}, this build is {here}: merge them with the \
                 code that wrote them (the merge runs the discovery pass again)",
                head.git_revision
            ),
        ));
    }
    let settings = settings_text(variant);
    if head.settings != settings {
        return Err(file_error(
            Path::new(&label),
            format!(
                "its settings `{}` are not this build's `{settings}` for {}",
                head.settings, head.variant
            ),
        ));
    }
    let inputs = Inputs::from_json(&head.inputs)
        .map_err(|e| file_error(Path::new(&label), format!("`# inputs`: {e}")))?;
    if serde_json::to_string(&inputs).expect("inputs serialise") != head.inputs {
        return Err(file_error(
            Path::new(&label),
            "`# inputs` do not read back to the same values".into(),
        ));
    }
    let sys = FuelSlosh::new(&inputs.params, variant);
    let slice = figures::basins::slice(&inputs, n);
    let opts = figures::settings::basin_options(variant);
    let ctl = Control {
        cancel: Some(crate::cancel::flag()),
        on_progress: None,
    };
    crate::lock::check_writable(out.parent().unwrap_or(Path::new(".")))?;
    let map =
        finish_basins(&sys, &slice, &opts, outcomes, &ctl).map_err(|e| XtaskError::Figure {
            id: "basins".into(),
            variant: variant.name().into(),
            error: e.into(),
        })?;
    let text = map_text(&head, &map);
    write_file(out, variant, |w| w.write_all(text.as_bytes()))?;
    Ok(MergeReport {
        out: out.to_path_buf(),
        shards,
        points,
        manifest: Err("basin maps keep no manifest".into()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_outcome_reads_back_bit_for_bit() {
        let outcomes = [
            BasinOutcome::Captured {
                id: 3,
                t: 0.1 + 0.2,
            },
            BasinOutcome::Escaped { t: 1e-300 },
            BasinOutcome::Free {
                tail: vec![[1.0 / 3.0, -0.0, 5e-324, 1e300], [2.0, -1.5, 0.7, f64::MAX]],
            },
            BasinOutcome::Featured {
                features: (0..8).map(|k| (k as f64).sqrt() / 7.0).collect(),
                last: [-1.0 / 3.0, 0.25, 1e-17, -2.5],
            },
        ];
        for o in &outcomes {
            let back = parse_outcome(&outcome_row(o)).unwrap();
            assert_eq!(format!("{back:?}"), format!("{o:?}"));
            assert_eq!(&back, o);
        }
        for bad in [
            "", "c,1", "c,-1,2", "c,1.5,2", "e", "f,1,2,3", "g,1", "x,1", "e,a",
        ] {
            assert!(parse_outcome(bad).is_err(), "{bad}");
        }
    }
}
