//! Two-parameter planes: where chaos lives, where the periodic windows are
//! and where the model escapes, over (F, ω) and (Kc, ωs), every other
//! parameter as given (Table 1 by default). Not a figure of the paper: the
//! planes hold the slices of Figures 7 and 8 (drawn on them) and judge the
//! claim that chaos persists across the parameter ranges
//! ([`crate::audit`], `fig7.robust`).
//!
//! Each point is one run of [`analysis::Plane::for_each`] (ensemble lanes,
//! Figure 8's classification: λ1 ± σ, the 0-1 test, the section period,
//! the class rule) from the stated initial condition, at the resolution of
//! [`crate::settings::planes`].
//!
//! Files (per variant): `planes.png` (per plane, λ1 on a diverging scale
//! centred on zero with escapes in their own colour, and the class map with
//! periodic regions by period; the Table 1 point and the Figure 7 and 8
//! slices drawn on both), `planes.csv` (one row per plane: counts and
//! chaotic fraction and area per class; committed) and
//! `planes_<plane>_points.csv` (every point, in the format of
//! [`COLUMNS`]; regenerated, git-ignored).
//!
//! The same module holds the format of the plane files of `cargo xtask
//! plane` (a `#` header, [`PlaneHeader`], then the rows of [`COLUMNS`]), so
//! that the figure's point data and the command's files are one format.

use std::io::Write;
use std::ops::{ControlFlow, Range};

use analysis::{
    AttractorClass, Axis, ClassifyOptions, Control, Plane, PlaneGrid, PlaneOptions, PlanePoint,
    WindowUnit, LANES,
};
use model::{FieldKind, FuelSlosh, FuelSloshLanes, Inputs, Params, Variant};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use crate::artifact::Artifact;
use crate::csv::Csv;
use crate::error::FigureError;
use crate::job::{Job, Quality};
use crate::plot::{self, Axes, DrawResult, Frame, Layout, Panels, ESCAPE_COLOR, FONT, PALETTE};
use crate::settings::planes::{classify, settings, Settings};
use crate::text::{num, sig};

/// One plane: its id and the two parameters (JSON names) with their
/// ranges, and the figure slices that lie on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneSpec {
    /// File id, e.g. `f_omega`.
    pub id: &'static str,
    /// x parameter and range.
    pub x: (&'static str, f64, f64),
    /// y parameter and range (the lanes run along x: a parameter that
    /// changes the forcing period belongs on y).
    pub y: (&'static str, f64, f64),
    /// Slices at constant y (label): along x through the given point.
    pub along_x: &'static str,
    /// Slices at constant x (label): along y through the given point.
    pub along_y: &'static str,
}

/// The planes: (F, ω) over the ranges of Figures 7a/8a and 8b, and
/// (Kc, ωs) over those of Figures 7c/8c and 7d.
pub const PLANES: [PlaneSpec; 2] = [
    PlaneSpec {
        id: "f_omega",
        x: ("f", 0.0, 1.0),
        y: ("omega", 0.5, 2.0),
        along_x: "Fig. 7a, 8a",
        along_y: "Fig. 8b",
    },
    PlaneSpec {
        id: "kc_omegas",
        x: ("k_c", 0.0, 1.5),
        y: ("omega_s", 0.5, 3.0),
        along_x: "Fig. 7c, 8c",
        along_y: "Fig. 7d",
    },
];

/// One computed plane.
#[derive(Debug, Clone)]
pub struct PlaneData {
    /// Which plane.
    pub spec: PlaneSpec,
    /// Its grid.
    pub grid: PlaneGrid,
    /// Every point, in index order.
    pub points: Vec<PlanePoint>,
}

/// Counts of the classes on a plane, with the chaotic fraction and area.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassCounts {
    /// Points.
    pub points: usize,
    /// Chaotic points.
    pub chaotic: usize,
    /// Periodic points.
    pub periodic: usize,
    /// Quasi-periodic points.
    pub quasi_periodic: usize,
    /// Undecided points.
    pub undecided: usize,
    /// Escaped points.
    pub escaped: usize,
    /// `chaotic / points`.
    pub chaotic_fraction: f64,
    /// The chaotic fraction times the plane's area (x unit × y unit).
    pub chaotic_area: f64,
}

impl ClassCounts {
    /// Count `classes` on a plane of area `area`.
    pub fn of(classes: impl IntoIterator<Item = AttractorClass>, area: f64) -> Self {
        let mut c = ClassCounts {
            points: 0,
            chaotic: 0,
            periodic: 0,
            quasi_periodic: 0,
            undecided: 0,
            escaped: 0,
            chaotic_fraction: 0.0,
            chaotic_area: 0.0,
        };
        for k in classes {
            c.points += 1;
            match k {
                AttractorClass::Chaotic => c.chaotic += 1,
                AttractorClass::Periodic { .. } | AttractorClass::Stationary => c.periodic += 1,
                AttractorClass::QuasiPeriodic => c.quasi_periodic += 1,
                AttractorClass::Undecided(_) => c.undecided += 1,
                AttractorClass::Escaped => c.escaped += 1,
            }
        }
        if c.points > 0 {
            c.chaotic_fraction = c.chaotic as f64 / c.points as f64;
        }
        c.chaotic_area = c.chaotic_fraction * area;
        c
    }
}

impl PlaneData {
    /// The area of the plane (x unit × y unit).
    pub fn area(&self) -> f64 {
        (self.grid.x.max - self.grid.x.min) * (self.grid.y.max - self.grid.y.min)
    }

    /// The class counts.
    pub fn counts(&self) -> ClassCounts {
        ClassCounts::of(self.points.iter().map(|p| p.class), self.area())
    }

    /// The point nearest `(x, y)`.
    pub fn nearest(&self, x: f64, y: f64) -> Option<&PlanePoint> {
        let idx = |a: &Axis, v: f64| {
            let s = a.step();
            if s > 0.0 {
                (((v - a.min) / s).round().max(0.0) as usize).min(a.n - 1)
            } else {
                0
            }
        };
        let (ix, iy) = (idx(&self.grid.x, x), idx(&self.grid.y, y));
        self.points.get(self.grid.index(ix, iy))
    }
}

/// The parameter field of an axis name (a parameter of Table 1: the
/// initial condition is not an axis).
///
/// # Errors
/// [`FigureError::Params`] with [`model::ParamsError::UnknownField`], or
/// [`FigureError::Analysis`] for a field of the initial condition.
pub fn axis_field(name: &str) -> Result<&'static model::Field, FigureError> {
    match model::field(name) {
        Some(f) if f.kind == FieldKind::Parameter => Ok(f),
        Some(_) => Err(analysis::AnalysisError::invalid(
            "axis.name",
            name,
            "a parameter of Table 1 (the initial condition is not a plane axis)",
        )
        .into()),
        None => Err(FigureError::Params(model::ParamsError::UnknownField {
            field: name.to_string(),
        })),
    }
}

/// Check one axis on `params`: a parameter of Table 1, every value valid
/// (e.g. a frequency > 0).
///
/// # Errors
/// [`FigureError::Params`] naming the field and value.
pub fn validate_axis(params: &Params, a: &Axis) -> Result<(), FigureError> {
    axis_field(&a.name)?;
    for v in a.values() {
        params.with(&a.name, v)?;
    }
    Ok(())
}

/// Check a plane's axes on `params` before any work: each as
/// [`validate_axis`], and two different parameters.
///
/// # Errors
/// As [`validate_axis`]; [`FigureError::Analysis`] (option `axis.y`) for
/// the same parameter on both axes.
pub fn validate_axes(params: &Params, grid: &PlaneGrid) -> Result<(), FigureError> {
    validate_axis(params, &grid.x)?;
    validate_axis(params, &grid.y)?;
    if grid.x.name == grid.y.name {
        return Err(analysis::AnalysisError::invalid(
            "axis.y",
            &grid.y.name,
            "a parameter other than the x axis's",
        )
        .into());
    }
    Ok(())
}

/// The points of `range` of the plane `grid` for `inputs` and `variant`,
/// handed to `sink` in index order (see [`analysis::Plane::for_each`]; the
/// model on [`LANES`] lanes).
///
/// # Errors
/// As [`validate_axes`] and [`analysis::Plane::for_each`].
#[allow(clippy::too_many_arguments)]
pub fn for_each_point(
    inputs: &Inputs,
    variant: Variant,
    grid: &PlaneGrid,
    range: Range<usize>,
    opts: &ClassifyOptions,
    ctl: &Control<'_>,
    sink: impl FnMut(PlanePoint) -> ControlFlow<()>,
) -> Result<(), FigureError> {
    validate_axes(&inputs.params, grid)?;
    let (fx, fy) = (axis_field(&grid.x.name)?, axis_field(&grid.y.name)?);
    let base = *inputs;
    let make = move |x: f64, y: f64| {
        let mut q = base;
        (fx.set)(&mut q, x);
        (fy.set)(&mut q, y);
        FuelSlosh::new(&q.params, variant)
    };
    let start = PlaneOptions {
        t0: 0.0,
        x0: inputs.initial.to_array(),
        classify: *opts,
    };
    Plane::new(grid, make)
        .with_lanes(FuelSloshLanes::<LANES>::new)
        .for_each(range, &start, ctl, sink)?;
    Ok(())
}

/// The grid of `spec` at resolution `s`.
///
/// # Errors
/// [`FigureError::Analysis`] for a bad resolution.
pub fn grid_of(spec: &PlaneSpec, s: &Settings) -> Result<PlaneGrid, FigureError> {
    Ok(PlaneGrid {
        x: Axis::new(spec.x.0, spec.x.1, spec.x.2, s.nx)?,
        y: Axis::new(spec.y.0, spec.y.1, spec.y.2, s.ny)?,
    })
}

/// Both planes of `variant` at resolution `s`, on the current rayon pool.
/// The audit reads these same planes.
///
/// # Errors
/// Invalid axis values for these parameters, or cancellation.
pub fn compute(
    inputs: &Inputs,
    variant: Variant,
    s: &Settings,
    progress: &crate::job::Progress,
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<Vec<PlaneData>, FigureError> {
    let grids: Vec<PlaneGrid> = PLANES
        .iter()
        .map(|spec| grid_of(spec, s))
        .collect::<Result<_, _>>()?;
    for g in &grids {
        validate_axes(&inputs.params, g)?;
    }
    let total: usize = grids.iter().map(PlaneGrid::len).sum();
    let bar = progress.bar(total as u64, &format!("planes {}", variant.name()));
    let tick = || bar.inc(1);
    let ctl = Control {
        cancel: Some(cancel),
        on_progress: Some(&tick),
    };
    let opts = classify(s);
    let mut out = Vec::new();
    for (spec, grid) in PLANES.iter().zip(grids) {
        let mut points = Vec::with_capacity(grid.len());
        for_each_point(inputs, variant, &grid, 0..grid.len(), &opts, &ctl, |p| {
            points.push(p);
            ControlFlow::Continue(())
        })?;
        out.push(PlaneData {
            spec: *spec,
            grid,
            points,
        });
    }
    bar.finish_and_clear();
    Ok(out)
}

// ---------------------------------------------------------------- format

/// First line of a plane file.
pub const FORMAT: &str = "# fuel-slosh plane v1";

/// The columns of a point row (empty cells for absent values): index,
/// `(ix, iy)`, `(x, y)`, class, period, why undecided, λ1, σ, K, return
/// distance, escape time, and λ1, σ, K of the halved window.
pub const COLUMNS: &str = "index,ix,iy,x,y,class,period,undecided,lambda1,sigma,k,\
                           return_distance,escape_time,lambda1_half,sigma_half,k_half";

/// A value as its shortest exact text (`{:?}` of `f64`), or empty.
fn cell(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:?}"))
}

/// The row of a point (no newline).
pub fn row(grid: &PlaneGrid, p: &PlanePoint) -> String {
    let (ix, iy) = grid.coords(p.index);
    let e = &p.evidence;
    let undecided = match p.class {
        AttractorClass::Undecided(u) => u.name(),
        _ => "",
    };
    format!(
        "{},{ix},{iy},{:?},{:?},{},{},{undecided},{},{},{},{},{},{},{},{}",
        p.index,
        p.x,
        p.y,
        p.class.name(),
        p.class.period().map_or(String::new(), |n| n.to_string()),
        cell(e.lambda1),
        cell(e.sigma),
        cell(e.k),
        cell(e.return_distance),
        cell(e.escape_time),
        cell(p.halved.lambda1),
        cell(p.halved.sigma),
        cell(p.halved.k),
    )
}

/// The settings of a plane run as one line of text (every option that
/// changes a point's result).
pub fn settings_text(quality: &str, o: &ClassifyOptions) -> String {
    format!(
        "quality={quality} dt={:?} windows={} transient={:?} record={:?} align={:?} reorth={:?} \
         batches={} seed={} samples_per_period={} component={} period_tol={:?} max_period={} \
         escape={:?} sigma_factor={:?} resolution={:?} k_chaos={:?} zero_one={:?}",
        o.orbit.dt,
        o.orbit.windows.name(),
        o.orbit.transient,
        o.orbit.record,
        o.align,
        o.reorth_interval,
        o.batches,
        o.seed,
        o.samples_per_period,
        o.zero_one_component,
        o.orbit.period_tol,
        o.orbit.max_period,
        o.orbit.escape.max_norm,
        o.rule.sigma_factor,
        o.rule.resolution,
        o.rule.k_chaos,
        o.zero_one,
    )
}

/// What every shard of one plane shares: the header of a plane file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlaneHeader {
    /// Variant name.
    pub variant: String,
    /// x axis (`name:min:max:n`).
    pub x: String,
    /// y axis.
    pub y: String,
    /// [`settings_text`].
    pub settings: String,
    /// The parameters and initial condition (one-line JSON).
    pub inputs: String,
    /// The code's git revision.
    pub git_revision: String,
}

/// The keys of a header, in file order (then `shard` and `points`).
const KEYS: [&str; 6] = ["variant", "x", "y", "settings", "inputs", "git_revision"];

impl PlaneHeader {
    fn fields(&self) -> [&str; 6] {
        [
            &self.variant,
            &self.x,
            &self.y,
            &self.settings,
            &self.inputs,
            &self.git_revision,
        ]
    }

    /// The header lines of a file holding shard `shard` (points `range`),
    /// ending with the column line.
    pub fn text(&self, shard: analysis::Shard, range: &Range<usize>) -> String {
        let mut s = format!("{FORMAT}\n");
        for (k, v) in KEYS.iter().zip(self.fields()) {
            s += &format!("# {k}: {v}\n");
        }
        s += &format!(
            "# shard: {shard}\n# points: {}..{}\n{COLUMNS}\n",
            range.start, range.end
        );
        s
    }

    /// What differs from `other` (the first differing key, both values),
    /// or `None`.
    pub fn difference(&self, other: &PlaneHeader) -> Option<String> {
        KEYS.iter()
            .zip(self.fields().iter().zip(other.fields()))
            .find(|(_, (a, b))| *a != b)
            .map(|(k, (a, b))| format!("its {k} is `{b}`, not `{a}`"))
    }

    /// The grid the header's axes describe.
    ///
    /// # Errors
    /// A message for an axis that does not parse.
    pub fn grid(&self) -> Result<PlaneGrid, String> {
        let axis = |t: &str| Axis::parse(t).map_err(|e| e.to_string());
        Ok(PlaneGrid {
            x: axis(&self.x)?,
            y: axis(&self.y)?,
        })
    }
}

/// A plane file read back: its header, shard, range and point rows (as
/// text, each checked to carry its index).
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneFile {
    /// The header.
    pub header: PlaneHeader,
    /// The shard.
    pub shard: analysis::Shard,
    /// The points it covers.
    pub range: Range<usize>,
    /// The point rows, without newlines.
    pub rows: Vec<String>,
}

/// Parse a plane file.
///
/// # Errors
/// A message naming the line that is wrong.
pub fn parse_file(text: &str) -> Result<PlaneFile, String> {
    let mut lines = text.lines();
    if lines.next() != Some(FORMAT) {
        return Err(format!(
            "not a plane file: its first line is not `{FORMAT}`"
        ));
    }
    let mut value = |key: &str| -> Result<String, String> {
        let line = lines.next().unwrap_or("");
        line.strip_prefix(&format!("# {key}: "))
            .map(str::to_string)
            .ok_or_else(|| format!("expected the header line `# {key}: …`, found `{line}`"))
    };
    let mut f = [(); 6].map(|_| String::new());
    for (slot, k) in f.iter_mut().zip(KEYS) {
        *slot = value(k)?;
    }
    let shard = analysis::Shard::parse(&value("shard")?).map_err(|e| e.to_string())?;
    let points = value("points")?;
    let range = points
        .split_once("..")
        .and_then(|(a, b)| Some(a.parse::<usize>().ok()?..b.parse::<usize>().ok()?))
        .ok_or_else(|| format!("`# points: {points}`: expected a..b"))?;
    let [variant, x, y, settings, inputs, git_revision] = f;
    let header = PlaneHeader {
        variant,
        x,
        y,
        settings,
        inputs,
        git_revision,
    };
    match lines.next() {
        Some(COLUMNS) => {}
        other => {
            return Err(format!(
                "expected the column line, found `{}`",
                other.unwrap_or("")
            ))
        }
    }
    let mut rows = Vec::with_capacity(range.len());
    for (j, line) in lines.enumerate() {
        let want = range.start + j;
        let index = line.split(',').next().and_then(|s| s.parse::<usize>().ok());
        if index != Some(want) {
            return Err(format!(
                "data row {} is not point {want}: `{}`",
                j + 1,
                line.chars().take(40).collect::<String>()
            ));
        }
        rows.push(line.to_string());
    }
    Ok(PlaneFile {
        header,
        shard,
        range,
        rows,
    })
}

// ---------------------------------------------------------------- figure

/// The planes of a variant (id `planes`).
pub struct Planes;

/// One plane in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlaneSummary {
    /// Plane id.
    pub plane: &'static str,
    /// `x:min:max:n`.
    pub x: String,
    /// `y:min:max:n`.
    pub y: String,
    /// Class counts.
    #[serde(flatten)]
    pub counts: ClassCounts,
}

/// The manifest facts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// `rk4 h=…` and the windows.
    pub integrator: String,
    /// Per plane.
    pub planes: Vec<PlaneSummary>,
}

impl Artifact for Planes {
    const REPRODUCES: &'static str =
        "λ1, class, period and escape over the (F, ω) and (Kc, ωs) planes (not in the paper)";
    type Settings = Settings;
    type Data = Vec<PlaneData>;
    type Summary = Summary;

    fn settings(quality: Quality) -> Settings {
        settings(quality)
    }

    fn compute(job: &Job<'_>, s: &Settings) -> Result<Vec<PlaneData>, FigureError> {
        let data = compute(&job.inputs(), job.variant, s, job.progress, job.cancel)?;
        job.evidence.keep_planes(job.variant, &data);
        Ok(data)
    }

    fn render(
        job: &Job<'_>,
        s: &Settings,
        data: &Vec<PlaneData>,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let mut files = Vec::new();
        let mut rows = Vec::new();
        for d in data {
            files.push(write_points(job, d)?);
            rows.push(PlaneSummary {
                plane: d.spec.id,
                x: d.grid.x.to_string(),
                y: d.grid.y.to_string(),
                counts: d.counts(),
            });
        }
        files.push(crate::artifact::variant_csv(
            job,
            "planes.csv",
            &summary_csv(data),
        )?);
        let o = classify(s);
        let unit = match s.windows {
            WindowUnit::Time => "s",
            WindowUnit::Periods => "forcing periods",
        };
        let caption = vec![
            plot::variant_line(job.variant),
            plot::params_caption(&job.params),
            format!(
                "{};  classical RK4, h = T/⌈T/{}⌉; transient {} {unit}, window {} {unit}; {} × {} points per plane",
                plot::initial_caption(&job.initial.to_array()),
                o.orbit.dt,
                num(s.transient, 4),
                num(s.record, 4),
                s.nx,
                s.ny
            ),
            format!(
                "class by λ1 ± σ (10 batches), the 0-1 test and the section period: {}",
                o.rule.describe()
            ),
        ];
        let drawing = plot::Figure::new(
            &LAYOUT,
            caption,
            Drawn {
                data,
                params: job.params,
            },
        );
        files.push(plot::render_png(
            job.out,
            &job.variant_file("planes.png"),
            &drawing,
        )?);
        Ok((
            files,
            Summary {
                integrator: match s.windows {
                    WindowUnit::Time => format!(
                        "rk4 dt={} transient={} record={}",
                        o.orbit.dt, s.transient, s.record
                    ),
                    WindowUnit::Periods => format!(
                        "rk4 dt={} transient={} record={} (forcing periods)",
                        o.orbit.dt, s.transient, s.record
                    ),
                },
                planes: rows,
            },
        ))
    }
}

/// `planes.csv`: one row per plane — its axes, the class counts, the
/// chaotic fraction and area, and `period:count` for every period found.
pub fn summary_csv(data: &[PlaneData]) -> String {
    let mut csv = Csv::new(&[
        "plane",
        "x",
        "y",
        "points",
        "chaotic",
        "periodic",
        "quasi_periodic",
        "undecided",
        "escaped",
        "chaotic_fraction",
        "chaotic_area",
        "periods",
    ]);
    for d in data {
        let c = d.counts();
        csv.row_cells(&[
            d.spec.id.to_string(),
            d.grid.x.to_string(),
            d.grid.y.to_string(),
            c.points.to_string(),
            c.chaotic.to_string(),
            c.periodic.to_string(),
            c.quasi_periodic.to_string(),
            c.undecided.to_string(),
            c.escaped.to_string(),
            format!("{:?}", c.chaotic_fraction),
            format!("{:?}", c.chaotic_area),
            period_counts(d),
        ]);
    }
    csv.into_string()
}

/// `period:count` for every period found, by period.
fn period_counts(d: &PlaneData) -> String {
    let mut m = std::collections::BTreeMap::new();
    for p in &d.points {
        if let Some(n) = p.class_period() {
            *m.entry(n).or_insert(0usize) += 1;
        }
    }
    m.iter()
        .map(|(n, c)| format!("{n}:{c}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `planes_<id>_points.csv`, streamed.
fn write_points(job: &Job<'_>, d: &PlaneData) -> Result<String, FigureError> {
    let rel = job.variant_file(&format!("planes_{}_points.csv", d.spec.id));
    let dest = job.out.path(&rel);
    job.out.write_with(&rel, |tmp| {
        let io = |source| FigureError::Io {
            path: dest.clone(),
            source,
        };
        let file = std::fs::File::create(tmp).map_err(io)?;
        let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
        writeln!(w, "{COLUMNS}").map_err(io)?;
        for p in &d.points {
            writeln!(w, "{}", row(&d.grid, p)).map_err(io)?;
        }
        w.flush().map_err(io)
    })
}

/// Title, size and panel grid: one row per plane, λ1 left, classes right.
const LAYOUT: Layout = Layout::new(
    "Two-parameter planes: largest Lyapunov exponent λ1 and attractor class",
    (2000, 1900),
    (2, 2),
);

/// The frame of the panels.
const FRAME: Frame = Frame::new(10, Some(20), (48, 72), 240, (15, 17));

/// Width of the colour bar / legend strip right of each panel (px).
const KEY_WIDTH: u32 = 190;

/// Colour of λ1 on a diverging scale (green below zero, white at zero,
/// purple above), `scale` the |λ1| of full colour.
fn lambda_color(l: f64, scale: f64) -> RGBColor {
    let t = (l / scale).clamp(-1.0, 1.0);
    let (end, s) = if t < 0.0 {
        ((27.0, 120.0, 55.0), -t)
    } else {
        ((118.0, 42.0, 131.0), t)
    };
    let mix = |a: f64| (255.0 + (a - 255.0) * s).round() as u8;
    RGBColor(mix(end.0), mix(end.1), mix(end.2))
}

/// Colour of a point without an exponent that did not escape.
const NO_EXPONENT: RGBColor = RGBColor(150, 150, 150);

/// Colours of the periods 1, 2, 3, 4, 5–8, 9+ in the class map.
const PERIOD_COLORS: [(&str, RGBColor); 6] = [
    ("period 1", PALETTE[0]),
    ("period 2", PALETTE[1]),
    ("period 3", PALETTE[2]),
    ("period 4", RGBColor(230, 171, 2)),
    ("period 5–8", PALETTE[4]),
    ("period ≥ 9", RGBColor(140, 86, 75)),
];

const CHAOTIC: RGBColor = RGBColor(120, 0, 160);
const QUASI: RGBColor = RGBColor(102, 194, 165);
const UNDECIDED: RGBColor = RGBColor(205, 205, 205);

fn class_color(c: &AttractorClass) -> RGBColor {
    match c {
        AttractorClass::Periodic { period } => {
            let i = match period {
                1..=4 => period - 1,
                5..=8 => 4,
                _ => 5,
            };
            PERIOD_COLORS[i].1
        }
        AttractorClass::Stationary => PERIOD_COLORS[0].1,
        AttractorClass::Chaotic => CHAOTIC,
        AttractorClass::QuasiPeriodic => QUASI,
        AttractorClass::Undecided(_) => UNDECIDED,
        AttractorClass::Escaped => ESCAPE_COLOR,
    }
}

struct Drawn<'a> {
    data: &'a [PlaneData],
    params: Params,
}

impl Panels for Drawn<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        for (k, d) in self.data.iter().enumerate() {
            draw_plane(d, &self.params, k, false, &areas[2 * k])?;
            draw_plane(d, &self.params, k, true, &areas[2 * k + 1])?;
        }
        Ok(())
    }
}

fn symbol_unit(name: &str) -> (&'static str, &'static str) {
    model::field(name).map_or(("?", ""), |f| (f.symbol, f.unit))
}

fn draw_plane<DB: DrawingBackend>(
    d: &PlaneData,
    params: &Params,
    k: usize,
    classes: bool,
    area: &DrawingArea<DB, Shift>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (xs, xu) = symbol_unit(&d.grid.x.name);
    let (ys, yu) = symbol_unit(&d.grid.y.name);
    let letter = (b'a' + 2 * k as u8 + classes as u8) as char;
    let c = d.counts();
    let (head, body) = area.split_vertically(50);
    let what = if classes { "attractor class" } else { "λ1" };
    head.draw(&Text::new(
        format!("({letter}) {what} over ({xs}, {ys})"),
        (16, 4),
        (FONT, 20).into_font(),
    ))?;
    head.draw(&Text::new(
        format!(
            "chaotic {:.1} % (area {} {xu}·{yu}), periodic {}, quasi-periodic {}, undecided {}, escaped {} of {} points",
            100.0 * c.chaotic_fraction,
            sig(c.chaotic_area, 3),
            c.periodic,
            c.quasi_periodic,
            c.undecided,
            c.escaped,
            c.points
        ),
        (16, 28),
        (FONT, 14).into_font(),
    ))?;
    let (w, _) = body.dim_in_pixel();
    let (plot_area, key) = body.split_horizontally(w.saturating_sub(KEY_WIDTH));
    let (gx, gy) = (&d.grid.x, &d.grid.y);
    let (dx, dy) = (gx.step().max(1e-12) / 2.0, gy.step().max(1e-12) / 2.0);
    let axes = Axes::new(
        (gx.min - dx, gx.max + dx),
        (gy.min - dy, gy.max + dy),
        format!("{xs} ({xu})"),
        format!("{ys} ({yu})"),
    );
    let mut chart = plot::chart(&plot_area, &FRAME, &axes)?;
    let scale = d
        .points
        .iter()
        .filter_map(PlanePoint::lambda1)
        .fold(0.0f64, |m, l| m.max(l.abs()))
        .max(1e-3);
    chart.draw_series(d.points.iter().map(|p| {
        let color = if classes {
            class_color(&p.class)
        } else if p.escape_time().is_some() {
            ESCAPE_COLOR
        } else {
            p.lambda1().map_or(NO_EXPONENT, |l| lambda_color(l, scale))
        };
        Rectangle::new([(p.x - dx, p.y - dy), (p.x + dx, p.y + dy)], color.filled())
    }))?;
    // the slices of Figures 7 and 8 and the Table 1 point
    let get = |name: &str| {
        let i = Inputs {
            params: *params,
            initial: model::InitialState::PAPER,
        };
        model::field(name).map_or(0.0, |f| (f.get)(&i))
    };
    let (px, py) = (get(&d.grid.x.name), get(&d.grid.y.name));
    let line = BLACK.stroke_width(2);
    if (gy.min..=gy.max).contains(&py) {
        chart.draw_series(DashedLineSeries::new(
            vec![(gx.min, py), (gx.max, py)],
            8,
            5,
            line,
        ))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at((gx.min, py))
                + Rectangle::new([(4, -22), (104, -4)], WHITE.mix(0.85).filled())
                + Text::new(d.spec.along_x, (7, -20), (FONT, 14).into_font()),
        ))?;
    }
    if (gx.min..=gx.max).contains(&px) {
        chart.draw_series(DashedLineSeries::new(
            vec![(px, gy.min), (px, gy.max)],
            8,
            5,
            line,
        ))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at((px, gy.max))
                + Rectangle::new([(4, 4), (74, 22)], WHITE.mix(0.85).filled())
                + Text::new(d.spec.along_y, (7, 6), (FONT, 14).into_font()),
        ))?;
    }
    chart.draw_series(std::iter::once(
        EmptyElement::at((px, py))
            + Circle::new((0, 0), 8, WHITE.filled())
            + Circle::new((0, 0), 8, BLACK.stroke_width(2))
            + Cross::new((0, 0), 5, BLACK.stroke_width(2))
            + Text::new("Table 1", (10, 6), (FONT, 15).into_font()),
    ))?;
    if classes {
        draw_class_key(&key)
    } else {
        draw_colour_bar(&key, scale)
    }
}

/// The colour bar of λ1 (with the escape and no-exponent swatches below).
fn draw_colour_bar<DB: DrawingBackend>(key: &DrawingArea<DB, Shift>, scale: f64) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (_, h) = key.dim_in_pixel();
    let (bar, swatches) = key.split_vertically(h.saturating_sub(80));
    let mut chart = ChartBuilder::on(&bar)
        .margin(10)
        .margin_right(90)
        .y_label_area_size(0)
        .right_y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, -scale..scale)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_label_formatter(&|v| crate::text::tick(*v))
        .y_desc("λ1 (1/s)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .draw()?;
    let n = 120;
    chart.draw_series((0..n).map(|i| {
        let a = -scale + 2.0 * scale * i as f64 / n as f64;
        let b = -scale + 2.0 * scale * (i + 1) as f64 / n as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            lambda_color((a + b) / 2.0, scale).filled(),
        )
    }))?;
    for (i, (name, color)) in [("escaped", ESCAPE_COLOR), ("no exponent", NO_EXPONENT)]
        .iter()
        .enumerate()
    {
        let y = 10 + 24 * i as i32;
        swatches.draw(&Rectangle::new([(12, y), (30, y + 16)], color.filled()))?;
        swatches.draw(&Text::new(*name, (36, y + 1), (FONT, 14).into_font()))?;
    }
    Ok(())
}

/// The key of the class map.
fn draw_class_key<DB: DrawingBackend>(key: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut entries: Vec<(&str, RGBColor)> = vec![("chaotic", CHAOTIC), ("quasi-periodic", QUASI)];
    entries.extend(PERIOD_COLORS.iter().copied());
    entries.extend([("undecided", UNDECIDED), ("escaped", ESCAPE_COLOR)]);
    for (i, (name, color)) in entries.iter().enumerate() {
        let y = 20 + 26 * i as i32;
        key.draw(&Rectangle::new([(12, y), (30, y + 16)], color.filled()))?;
        key.draw(&Text::new(*name, (36, y + 1), (FONT, 14).into_font()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::job::Scratch;

    #[test]
    fn the_quick_planes_write_their_files_and_keep_their_data() {
        let scratch = Scratch::new("planes");
        let produced = scratch.run::<Planes>(Variant::DoubleWell).unwrap();
        assert_eq!(
            produced.files,
            [
                "double-well/planes_f_omega_points.csv",
                "double-well/planes_kc_omegas_points.csv",
                "double-well/planes.csv",
                "double-well/planes.png",
            ]
        );
        let s = settings(Quality::Quick);
        let points = scratch.read("double-well/planes_f_omega_points.csv");
        assert!(points.starts_with(&format!("{COLUMNS}\n0,0,0,0.0,0.5,")));
        assert_eq!(points.lines().count(), 1 + s.nx * s.ny);
        assert!(!points.contains("NaN") && !points.contains("inf"));
        let summary = scratch.read("double-well/planes.csv");
        assert!(summary.starts_with("plane,x,y,points,chaotic,"));
        assert!(summary.contains("\nf_omega,f:0.0:1.0:6,omega:0.5:2.0:6,36,"));
        let kept = scratch
            .evidence
            .planes_or(Variant::DoubleWell, || panic!("the figure kept its planes"))
            .unwrap();
        assert_eq!(kept.len(), 2);
        assert_eq!(kept[0].points.len(), s.nx * s.ny);
        let planes = produced.summary["planes"].as_array().unwrap();
        assert_eq!(planes[0]["points"], 36);
        // the Table 1 point of the (F, ω) plane is the nearest grid point
        let p = kept[0].nearest(0.4, 1.1).unwrap();
        assert_eq!((p.x, p.y), (0.4, 1.1));
    }

    #[test]
    fn the_diverging_scale_is_white_at_zero_and_saturates() {
        assert_eq!(lambda_color(0.0, 1.0), RGBColor(255, 255, 255));
        assert_eq!(lambda_color(5.0, 1.0), RGBColor(118, 42, 131));
        assert_eq!(lambda_color(-5.0, 1.0), RGBColor(27, 120, 55));
    }

    #[test]
    fn a_header_round_trips_and_names_what_differs() {
        let h = PlaneHeader {
            variant: "printed".into(),
            x: "f:0.0:1.0:3".into(),
            y: "omega:0.5:2.0:2".into(),
            settings: "quality=quick".into(),
            inputs: "{}".into(),
            git_revision: "abc".into(),
        };
        let text = h.text(analysis::Shard::WHOLE, &(0..0));
        let f = parse_file(&text).unwrap();
        assert_eq!(f.header, h);
        let other = PlaneHeader {
            git_revision: "def".into(),
            ..h.clone()
        };
        assert_eq!(
            h.difference(&other).unwrap(),
            "its git_revision is `def`, not `abc`"
        );
        assert!(parse_file("nonsense")
            .unwrap_err()
            .contains("not a plane file"));
    }
}
