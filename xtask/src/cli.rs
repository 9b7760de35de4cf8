//! The command line: [`Cli`] and one options struct per command, parsed
//! by clap. Nothing here validates beyond clap's own rules (types,
//! conflicts, requirements); each command checks the values before any
//! work.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use model::Variant;

/// `cargo xtask`.
#[derive(Debug, Parser)]
#[command(
    name = "cargo xtask",
    about = "Regenerate the reproduction's figures, tables and audit"
)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Regenerate every figure, its data and the tables, then the audit.
    #[command(after_help = help::HELP_FIXED)]
    Figures(FiguresArgs),
    /// Evaluate every claim of the paper: paper/AUDIT.md and paper/audit.json.
    #[command(after_help = help::HELP_FIXED)]
    Audit(AuditArgs),
    /// One two-parameter plane of λ1, class, period and escape (or one shard of it).
    #[command(after_help = help::HELP_PLANE)]
    Plane(PlaneArgs),
    /// Fold, period-doubling and Neimark–Sacker curves in any two parameters, with their codimension-two points.
    #[command(after_help = help::HELP_FIXED)]
    Curves(CurvesArgs),
    /// The basin map of one variant on the (θ0, q0) slice (or one shard of it).
    #[command(after_help = help::HELP_BASINS)]
    Basins(BasinsArgs),
    /// Attractors continued in a parameter with their basin shares (Monte-Carlo basin stability in a 4-D box or on the (θ0, q0) slice), or one shard of the draws.
    #[command(after_help = help::HELP_STABILITY)]
    Stability(StabilityArgs),
    /// Assemble the shards of a plane, a basin map or a stability run into the file of the unsharded run.
    #[command(after_help = help::HELP_MERGE)]
    Merge(MergeArgs),
    /// One parameter set's certified class (periodic, chaotic, quasi-periodic, undecided) with its certificate.
    #[command(after_help = help::HELP_CLASSIFY)]
    Classify(ClassifyArgs),
}

/// The variants a plain `cargo xtask figures` draws (the committed set).
pub const DEFAULT_VARIANTS: &str = "printed,double-well";

/// [`DEFAULT_VARIANTS`] as variants.
pub fn default_variants() -> Vec<Variant> {
    DEFAULT_VARIANTS
        .split(',')
        .filter_map(|n| Variant::ALL.iter().copied().find(|v| v.name() == n))
        .collect()
}

/// The `--only` id of the audit, which `figures` runs after the registry
/// (and the id of its manifest entry).
pub const AUDIT_ID: &str = "audit";

/// The manifest entry of the audit's evidence, computed just before it
/// judges whenever the audit runs (not an `--only` id of its own): what
/// the claims read and no figure of the run computed, so that the audit's
/// own entry measures judging.
pub const AUDIT_EVIDENCE_ID: &str = "audit_evidence";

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

/// Options of `cargo xtask audit`.
#[derive(Debug, Clone, clap::Args)]
pub struct AuditArgs {
    /// Low resolution for the statistical claims (seconds); what the tests run.
    #[arg(long)]
    pub quick: bool,
    /// Output directory [default: the workspace's paper/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// A JSON file of parameters overriding Table 1.
    #[arg(long)]
    pub params: Option<PathBuf>,
}

/// Options of `cargo xtask plane`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlaneArgs {
    /// The x axis, `name:min:max:n` (a parameter file's key), e.g. `f:0:1:400`.
    #[arg(long)]
    pub x: String,
    /// The y axis, e.g. `omega:0.5:2:400` (put a parameter that changes ω here:
    /// the SIMD lanes run along x).
    #[arg(long)]
    pub y: String,
    /// The model variant: printed, hardening, double-well, double-well-eq2.
    #[arg(long, default_value = "printed")]
    pub variant: String,
    /// Compute only shard K of N (1-based), e.g. `3/8`.
    #[arg(long)]
    pub shard: Option<String>,
    /// The plane file to write [default: target/planes/VARIANT_X_Y[_K-of-N].csv, X and Y the axis names].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The quick settings of the `planes` figure (short windows).
    #[arg(long)]
    pub quick: bool,
    /// The windows and the step of every point.
    #[command(flatten)]
    pub windows: WindowArgs,
    /// Threads and parameters.
    #[command(flatten)]
    pub run: RunArgs,
}

/// Options of `cargo xtask curves`.
#[derive(Debug, Clone, clap::Args)]
pub struct CurvesArgs {
    /// The first parameter and its range, `name:min:max` (a parameter
    /// file's key), e.g. `f:0:1`: the branches are continued in it, at the
    /// parameter file's value of the second, and their located points
    /// start the curves.
    #[arg(long)]
    pub x: String,
    /// The second parameter and its range, e.g. `omega:0.5:2`; its value in
    /// the parameter file (Table 1 by default) must lie inside.
    #[arg(long)]
    pub y: String,
    /// The model variant.
    #[arg(long, default_value = "printed")]
    pub variant: String,
    /// Output directory [default: the workspace's target/curves/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Low resolution: period-1 starts, 2 of them, steps ≤ 0.05 in the
    /// plane, 60 per curve and direction (seconds).
    #[arg(long)]
    pub quick: bool,
    /// Threads and parameter file.
    #[command(flatten)]
    pub run: RunArgs,
}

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
    /// Threads and parameters.
    #[command(flatten)]
    pub run: RunArgs,
}

/// Options of `cargo xtask stability`.
#[derive(Debug, Clone, clap::Args)]
pub struct StabilityArgs {
    /// The model variant: printed, hardening, double-well, double-well-eq2.
    #[arg(long, default_value = "printed")]
    pub variant: String,
    /// The parameter swept and its values, `name:min:max:count` (a
    /// parameter file's key), e.g. `f:0:1:101` [default: the `stability`
    /// figure's: f from 0 to 1, 41 values (21 for the two-well readings)].
    #[arg(long)]
    pub sweep: Option<String>,
    /// The box of initial states around the origin: one half-width for
    /// θ0, q0, φ0, ψ0 (rad, rad/s), or four separated by commas, e.g.
    /// `1.5` or `1.5,1.5,0.5,0.5` [default: 1.5].
    #[arg(long)]
    pub half_width: Option<String>,
    /// Draw on the (θ0, q0) slice of the box, φ0 and ψ0 as stated (the
    /// basin maps' slice), instead of the 4-D box.
    #[arg(long)]
    pub slice: bool,
    /// Draws per value (the same draws at every value) [default: the
    /// figure's, 1500; 300 for the two-well readings].
    #[arg(long, conflicts_with = "target_half_width")]
    pub samples: Option<usize>,
    /// Instead of `--samples`: the 95 % half-width every share must meet
    /// (the draws for p = ½), e.g. `0.01` (9600 draws).
    #[arg(long)]
    pub target_half_width: Option<f64>,
    /// The seed of the draws.
    #[arg(long, default_value_t = 2013)]
    pub seed: u64,
    /// Compute only shard K of N (1-based) of the draws, e.g. `3/8`: a shard file for `cargo xtask merge`.
    #[arg(long)]
    pub shard: Option<String>,
    /// The file to write [default: target/stability/VARIANT_STATES[_K-of-N].csv].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Threads and parameters.
    #[command(flatten)]
    pub run: RunArgs,
}

/// The windows and the step of a plane's points (`plane`, `classify`).
#[derive(Debug, Clone, clap::Args)]
pub struct WindowArgs {
    /// The transient of every point in seconds, rounded up to whole forcing
    /// periods [default: the `planes` figure's, 300 s; quick 40 s].
    #[arg(long)]
    pub transient: Option<f64>,
    /// The recording window (λ1 average, section, 0-1 samples) in seconds,
    /// rounded up to whole forcing periods [default: the `planes` figure's,
    /// 300 s; quick 60 s].
    #[arg(long)]
    pub record: Option<f64>,
    /// Count `--transient` and `--record` in forcing periods (whole numbers)
    /// instead of seconds: the same number of periods at every ω of the
    /// plane, e.g. `--periods --transient 200 --record 500`.
    #[arg(long, requires_all = ["transient", "record"])]
    pub periods: bool,
    /// The largest RK4 step; the step used is T/⌈T/dt⌉ for the forcing
    /// period T [default: Figure 8's, 0.01].
    #[arg(long)]
    pub dt: Option<f64>,
    /// While a point's class is undecided, go on from its end state with
    /// the window doubled, up to this window (the unit of `--record`),
    /// e.g. `--periods --transient 200 --record 125 --max-record 500`
    /// [default: `none`, one window, as the `planes` figure].
    #[arg(long)]
    pub max_record: Option<MaxRecord>,
}

/// `--max-record`: a window, or `none`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxRecord(pub Option<f64>);

impl std::str::FromStr for MaxRecord {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s == "none" {
            return Ok(MaxRecord(None));
        }
        s.parse::<f64>()
            .map(|v| MaxRecord(Some(v)))
            .map_err(|_| format!("{s:?}: not a number or `none`"))
    }
}

/// The last options of `plane` and `basins`: the worker threads and the
/// parameter file of the one computation they run.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// A JSON file of parameters overriding Table 1 (partial).
    #[arg(long)]
    pub params: Option<PathBuf>,
}

/// Options of `cargo xtask classify`.
#[derive(Debug, Clone, clap::Args)]
pub struct ClassifyArgs {
    /// The model variant: printed, hardening, double-well, double-well-eq2.
    #[arg(long, default_value = "printed")]
    pub variant: String,
    /// A JSON file of parameters overriding Table 1 (partial).
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// One parameter or initial value, `name=value` (a parameter file's
    /// key), e.g. `--set f=0.5 --set omega=1.3`; after `--params`.
    #[arg(long)]
    pub set: Vec<String>,
    /// The windows and the step.
    #[command(flatten)]
    pub windows: WindowArgs,
}

/// Options of `cargo xtask merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// The shard files, in any order.
    #[arg(required = true, num_args = 1..)]
    pub files: Vec<PathBuf>,
    /// The merged plane file.
    #[arg(long)]
    pub out: PathBuf,
}

/// What each command's `--help` ends with: what it accepts and the bounds
/// of [`crate::contract`] (a test there checks the numbers against the
/// constants the code compares with).
pub mod help {
    /// The contract every command's `--help` ends with ([`crate::contract`];
    /// measured figures in `docs/contracts.md`).
    macro_rules! common {
        () => {
            "Contract: every input is checked before any work; a run is \
    refused if its worst case passes 1e12 RK4 steps (about 28 h at 1e7 steps/s) or 8 GiB, \
    or a forcing period holds fewer than 8 steps. Ctrl-C or SIGTERM stops any run within a \
    second (exit 130 / 143), writing nothing partial. See docs/contracts.md."
        };
    }

    /// The contract shared by every command, as `--help` states it.
    pub const HELP_COMMON: &str = common!();

    pub const HELP_PLANE: &str = concat!(
        "Accepts: axes of 1 to 100000 values; windows finite and \
    positive; --dt in (0, 1]; at most 20000 0-1 samples a point (4 per recorded period). \
    Bounds: steps ≤ points × (2 × windows in periods + 15616 certificate periods) × steps \
    per period; memory ≤ 64 MiB + threads × 8 points × 3 kB a sample. Past a bound: --shard K/N, \
    fewer points, shorter windows.",
        "\n\n",
        common!()
    );

    /// `classify`'s contract.
    pub const HELP_CLASSIFY: &str = concat!(
        "Accepts: what `plane` accepts for one point. Bounds: one \
    plane point's steps; memory ≤ 64 MiB + 3 kB a 0-1 sample (measured 29 MB at 20000).",
        "\n\n",
        common!()
    );

    /// `basins`' contract.
    pub const HELP_BASINS: &str = concat!(
        "Accepts: --n from 2 to 1000. Bounds: steps ≤ points × \
    max_periods × steps per period + the discovery; memory ≤ 64 MiB + 6.5 kB a point (measured \
    84 MB at 1000 × 1000, printed). Past a bound: --shard K/N, a coarser --n.",
        "\n\n",
        common!()
    );

    /// `stability`'s contract.
    pub const HELP_STABILITY: &str = concat!(
        "Accepts: at most 1000 values, 10^6 draws a value, 2·10^6 \
    in all. Bounds: steps ≤ values × draws × max_periods × steps per period; memory ≤ 64 MiB + \
    6.5 kB a draw of one value. Past a bound: --shard K/N, fewer values or draws.",
        "\n\n",
        common!()
    );

    /// `merge`'s contract.
    pub const HELP_MERGE: &str = concat!(
        "Accepts: shard files of one run, readable, no directory; \
    their sizes sum to at most 2.7 GiB (held three times over, inside 8 GiB). No integration.",
        "\n\n",
        common!()
    );

    /// `figures`, `audit` and `curves`: fixed resolutions.
    pub const HELP_FIXED: &str = concat!(
        "Accepts: a parameter file whose ω keeps the forcing period \
    within the windows (figures::budget). Work and memory are fixed by the resolution: \
    publication run 3 min 34 s on 2 cores; peak memory in docs/contracts.md.",
        "\n\n",
        common!()
    );
}
