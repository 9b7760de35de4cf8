//! Basins of attraction on a slice of initial states: which attractor each
//! initial state reaches, or when it escapes.
//!
//! A [`Slice`] varies two state components on a grid, the others fixed,
//! all started at `t0` (for a forced system, a stated forcing phase). Every
//! point is followed on the stroboscopic map (the state every period `T`,
//! integrated by RK4 on the orbit diagrams' grid: `⌈T/dt⌉` steps per
//! period) until it is **captured** by a known attractor, escapes, or
//! runs out of time.
//!
//! # Method
//! Recurrence-based mapping on a coarse occupancy grid of the state space
//! (Datseris & Wagemakers 2022, *Effortless estimation of basins of
//! attraction*, Chaos 32, 023104 — the method of Attractors.jl), arranged
//! so that every point's answer depends only on the slice and the options,
//! never on the thread count, the order of work, or the shard:
//!
//! 1. **Discovery.** A fixed sub-grid of seeds (`seeds_per_axis²` points,
//!    evenly spaced, corners included) is run for `discovery_periods`; each
//!    bounded seed's last `record_periods` section points give a set of
//!    occupied cells (cubes of side `cell`). The sets are merged in seed
//!    order. With `near(A, B)` the fraction of `A`'s cells within one cell
//!    (Chebyshev) of `B`'s, and a sample *saturated* when its cells were
//!    visited four times each on average (it covers its support, as a
//!    periodic orbit's does), two samples are one attractor when one is
//!    near the other (≥ ½) and every saturated side is also near the
//!    other: two periodic orbits must cover each other, an unsaturated
//!    piece of a chaotic set joins the set it lies on, and a periodic orbit
//!    inside a chaotic region stays apart from it. `cell` should be coarse
//!    enough that a chaotic attractor's sample revisits its cells. While
//!    every seed escapes, the seed grid is refined up to
//!    `discovery_rounds` times (a small safe basin the coarse grid misses).
//! 2. **Capture.** Every grid point is iterated until `capture`
//!    consecutive section points fall in the cells of one attractor or
//!    their neighbours (a point converging onto a cell face alternates
//!    between two cells; a cell next to two attractors captures for none)
//!    (captured, at the time the streak began), or it escapes
//!    ([`EscapeBound`], with its time), or `max_periods` pass.
//! 3. **Late attractors.** A point still uncaptured keeps the cells of its
//!    last `record_periods` section points; after the pass these sets are
//!    merged, in grid order, into the attractors (new ids after the
//!    discovered ones) by the rule of step 1, and each such point gets the
//!    id of its set.
//! 4. **Features** (only with [`BasinOptions::features`]). A sample that
//!    does not revisit its cells (not saturated: fewer than four visits
//!    per cell on average) is matched by its *feature vector* instead: the
//!    mean and the standard deviation of each state component over its
//!    section points. In discovery (seed order) and among the late points
//!    (grid order) such a sample joins the first feature attractor, lowest
//!    id first, whose founding vector is within
//!    [`FeatureMatching::tolerance`] in every feature, or founds a new
//!    one. Feature attractors capture nothing in step 2 (their cells are
//!    not a support), so their points run to `max_periods`. This is
//!    featurising-and-grouping (Datseris, Rossi & Wagemakers 2023,
//!    *Framework for global stability analysis of dynamical systems*,
//!    Chaos 33, 073151 — Attractors.jl's `AttractorsViaFeaturizing`;
//!    Stender & Hoffmann 2022, *bSTAB*, Nonlinear Dyn. 107, 1451), with
//!    grouping by a stated tolerance in place of their clustering, so the
//!    result is one rule applied in a fixed order.
//!
//! # Sharding
//! Steps 1 and 2 for a point depend only on the slice, the options and
//! the seeds, which every shard runs alike; only step 3 (and 4) orders
//! points. So [`basin_shard`] runs discovery and the capture of shard
//! `K/N`'s points and returns their [`BasinOutcome`]s (an uncaptured
//! point's tail, or its features, included); [`finish_basins`] takes the
//! outcomes of all points, runs discovery again and does the late merge in
//! grid order. Any sharding gives the map of [`basins`] bit for bit.
//!
//! # Limits
//! Occupancy matching needs samples that revisit their cells. A chaotic
//! attractor of high dimension does not: on the fuel-slosh model's
//! two-well reading at Table 1 (4-D state, Kaplan–Yorke dimension ≈ 3.5),
//! a 1000-point sample occupies ~1000 distinct cells even at side 0.2, so
//! without feature matching the set is split into many "attractors" and
//! most points run to `max_periods`. Feature matching groups such samples,
//! but it separates attractors only as far as their means and spreads
//! differ by more than the tolerance, and it costs every such point a full
//! run; two chaotic sets with the same statistics would be taken for one.
//!
//! Each attractor is described by its cells and a sample of its section
//! points; classify it with [`classified_orbit`](crate::classified_orbit)
//! from one of them. See [`crate::basins::measures`] for basin fractions,
//! basin entropy, the uncertainty exponent and integrity measures.

use std::collections::{HashMap, HashSet};

use crate::base::control::Control;
use crate::base::error::{require_finite, require_positive, AnalysisError};
use crate::base::sweep::sweep;
use crate::integrate::ensemble::{Ensemble, EnsembleOptions, LaneSystem};
use crate::integrate::escape::EscapeBound;
use crate::integrate::rk4::Rk4Stepper;
use crate::integrate::stepper::Stepper;
use crate::system::traits::OdeSystem;

/// One axis of a slice: state component `component` from `min` to `max`
/// in `n` evenly spaced values (both ends included; `n = 1` is `min`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceAxis {
    /// Index of the state component.
    pub component: usize,
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values.
    pub n: usize,
}

impl SliceAxis {
    /// Value `i` of the axis.
    pub fn value(&self, i: usize) -> f64 {
        if self.n <= 1 {
            self.min
        } else {
            self.min + (self.max - self.min) * i as f64 / (self.n - 1) as f64
        }
    }

    /// The spacing of the grid (0 for one value).
    pub fn step(&self) -> f64 {
        if self.n <= 1 {
            0.0
        } else {
            (self.max - self.min) / (self.n - 1) as f64
        }
    }
}

/// A slice of initial states: components `x.component` and `y.component`
/// on a grid, the others as in `base`, every state started at `t0`.
/// Points are numbered row by row: point `j · x.n + i` has `x` value `i`
/// and `y` value `j`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slice<const N: usize> {
    /// The fixed components (those of the axes are overwritten).
    pub base: [f64; N],
    /// The horizontal axis.
    pub x: SliceAxis,
    /// The vertical axis.
    pub y: SliceAxis,
    /// Start time (the forcing phase).
    pub t0: f64,
}

impl<const N: usize> Slice<N> {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.n * self.y.n
    }

    /// Whether the slice has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The initial state of point `index`.
    pub fn point(&self, index: usize) -> [f64; N] {
        let (i, j) = (index % self.x.n, index / self.x.n);
        let mut p = self.base;
        p[self.x.component] = self.x.value(i);
        p[self.y.component] = self.y.value(j);
        p
    }

    /// Check the slice (components, point counts, finite bounds) as
    /// [`basins`] does before any work.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the field.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        for (name, a) in [("x", &self.x), ("y", &self.y)] {
            if a.component >= N {
                return Err(AnalysisError::invalid(
                    if name == "x" {
                        "x.component"
                    } else {
                        "y.component"
                    },
                    a.component,
                    "a state component",
                ));
            }
            if a.n == 0 || a.n > 1 << 16 {
                return Err(AnalysisError::invalid(
                    if name == "x" { "x.n" } else { "y.n" },
                    a.n,
                    "between 1 and 65536",
                ));
            }
            require_finite(if name == "x" { "x.min" } else { "y.min" }, a.min)?;
            require_finite(if name == "x" { "x.max" } else { "y.max" }, a.max)?;
        }
        if self.x.component == self.y.component {
            return Err(AnalysisError::invalid(
                "y.component",
                self.y.component,
                "different from x.component",
            ));
        }
        require_finite("t0", self.t0)?;
        crate::base::error::require_finite_state(&self.base)
    }
}

/// Options of [`basins`].
///
/// # Options
/// * `dt` — the RK4 step target; a period is `⌈T/dt⌉` steps. Default `0.01`.
/// * `period` — the section period; `None` (default) takes the system's
///   forcing period (an autonomous system must give one: it is then only
///   the sampling interval).
/// * `escape` — when a trajectory escapes. Default [`EscapeBound::default`].
/// * `cell` — side of the occupancy cells. Default `0.05`.
/// * `seeds_per_axis` — discovery seeds per axis (at least 1). Default `6`.
/// * `discovery_rounds` — when no seed stays bounded for
///   `discovery_periods`, the seed grid is refined and the new seeds run:
///   round `r` has `(seeds_per_axis − 1)·2^r + 1` seeds per axis (at most
///   the axis), at most `discovery_rounds` refinements. A small safe basin
///   that the coarse grid misses is then found before the pass, and its
///   points are captured instead of each running `max_periods` to be
///   merged late. Default `0` (one grid).
/// * `discovery_periods` — length of a discovery run. Default `1500`.
/// * `record_periods` — section points that define an attractor's cells.
///   Default `300`.
/// * `capture` — consecutive section points in one attractor's cells that
///   capture a point. Default `30`.
/// * `max_periods` — the longest a point is followed. Default `2000`.
/// * `features` — match samples that do not revisit their cells (a chaotic
///   set of high dimension) by features instead ([`FeatureMatching`],
///   step 4 of the module docs). Default `None`: cells only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasinOptions {
    /// RK4 step target.
    pub dt: f64,
    /// Section period, or the forcing period.
    pub period: Option<f64>,
    /// Escape bound.
    pub escape: EscapeBound,
    /// Occupancy cell side.
    pub cell: f64,
    /// Discovery seeds per axis.
    pub seeds_per_axis: usize,
    /// Refinements of the seed grid while no seed stays bounded.
    pub discovery_rounds: u32,
    /// Discovery run length (periods).
    pub discovery_periods: u64,
    /// Section points of an attractor.
    pub record_periods: u64,
    /// Consecutive points for capture.
    pub capture: u64,
    /// Longest run of a point (periods).
    pub max_periods: u64,
    /// Feature matching of samples that do not revisit their cells.
    pub features: Option<FeatureMatching>,
}

/// Matching by features of the samples that occupancy cells cannot match
/// (see the module docs, step 4).
///
/// # Options
/// * `tolerance` — two feature vectors are one attractor when every
///   feature differs by at most this (state units). No default: it is a
///   statement about the system's scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeatureMatching {
    /// Largest difference in any feature.
    pub tolerance: f64,
}

impl Default for BasinOptions {
    fn default() -> Self {
        Self {
            dt: 0.01,
            period: None,
            escape: EscapeBound::default(),
            cell: 0.05,
            seeds_per_axis: 6,
            discovery_rounds: 0,
            discovery_periods: 1500,
            record_periods: 300,
            capture: 30,
            max_periods: 2000,
            features: None,
        }
    }
}

impl BasinOptions {
    /// Check every field.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad field.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        require_positive("dt", self.dt)?;
        if let Some(t) = self.period {
            require_positive("period", t)?;
        }
        require_positive("escape.max_norm", self.escape.max_norm)?;
        require_positive("cell", self.cell)?;
        if let Some(m) = self.features {
            require_positive("features.tolerance", m.tolerance)?;
        }
        let at_least = |name: &'static str, v: u64, min: u64, req: &'static str| {
            if v < min {
                Err(AnalysisError::invalid(name, v, req))
            } else {
                Ok(())
            }
        };
        at_least("seeds_per_axis", self.seeds_per_axis as u64, 1, ">= 1")?;
        at_least("record_periods", self.record_periods, 1, ">= 1")?;
        at_least("capture", self.capture, 1, ">= 1")?;
        at_least(
            "discovery_periods",
            self.discovery_periods,
            self.record_periods,
            ">= record_periods",
        )?;
        at_least(
            "max_periods",
            self.max_periods,
            self.record_periods.max(self.capture),
            ">= record_periods and >= capture",
        )?;
        Ok(())
    }
}

/// An occupancy cell: the integer coordinates of a cube of side `cell`.
pub type Cell<const N: usize> = [i64; N];

/// An attractor found on the slice.
#[derive(Debug, Clone, PartialEq)]
pub struct Attractor<const N: usize> {
    /// Its id (index in [`BasinMap::attractors`]).
    pub id: usize,
    /// Its occupied cells, sorted.
    pub cells: Vec<Cell<N>>,
    /// Section points on it (from the run that found it, at most
    /// `record_periods`).
    pub sample: Vec<[f64; N]>,
    /// The initial state of the run that found it.
    pub found_from: [f64; N],
    /// Whether discovery found it (else a point did, late).
    pub discovered: bool,
    /// For an attractor matched by features ([`FeatureMatching`]): the
    /// feature vector of the sample that founded it (means, then standard
    /// deviations, of each component); `None` for one matched by cells.
    pub features: Option<Vec<f64>>,
}

/// What one point of the slice reaches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BasinPoint {
    /// Captured by attractor `id`; `t` is when the capturing streak began
    /// (for a late attractor, the end of the run).
    Attractor {
        /// Attractor id.
        id: usize,
        /// Capture time.
        t: f64,
    },
    /// Escaped at `t`.
    Escaped {
        /// Escape time.
        t: f64,
    },
}

impl BasinPoint {
    /// The label of the point: `Some(id)` for an attractor, `None` for an
    /// escape.
    pub fn label(&self) -> Option<usize> {
        match self {
            BasinPoint::Attractor { id, .. } => Some(*id),
            BasinPoint::Escaped { .. } => None,
        }
    }
}

/// The basins of a slice.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinMap<const N: usize> {
    /// The slice.
    pub slice: Slice<N>,
    /// The section period used.
    pub period: f64,
    /// RK4 steps per period.
    pub steps_per_period: u64,
    /// The attractors, discovered ones first.
    pub attractors: Vec<Attractor<N>>,
    /// Each point's outcome, in slice order.
    pub points: Vec<BasinPoint>,
}

/// The section map: `steps` RK4 steps from `(t, x)`.
struct Strobe<'s, S: ?Sized> {
    sys: &'s S,
    h: f64,
    steps: u64,
    escape: EscapeBound,
}

impl<S: ?Sized> Strobe<'_, S> {
    /// Follow `x0` from `t0` for at most `periods`, calling `visit(k, x)` at
    /// each section point `k = 1, 2, …`; `visit` returns `Some(done)` to
    /// stop. The state of the stepper is the orbit diagrams' (one stepper
    /// for the whole run).
    fn follow<const N: usize, T>(
        &self,
        t0: f64,
        x0: [f64; N],
        periods: u64,
        mut visit: impl FnMut(u64, f64, &[f64; N]) -> Option<T>,
    ) -> Result<Option<T>, f64>
    where
        S: OdeSystem<N>,
    {
        if self.escape.check(&x0).is_some() {
            return Err(t0);
        }
        let mut st = Rk4Stepper::new(self.sys, t0, x0, self.h);
        for k in 1..=periods {
            for _ in 0..self.steps {
                if let Err(e) = self.escape.step(&mut st) {
                    return Err(e.t);
                }
            }
            if let Some(done) = visit(k, st.t(), st.state()) {
                return Ok(Some(done));
            }
        }
        Ok(None)
    }
}

fn cell_of<const N: usize>(x: &[f64; N], side: f64) -> Cell<N> {
    std::array::from_fn(|i| (x[i] / side).floor() as i64)
}

/// The `3^N` cells within one cell (Chebyshev) of `c`, `c` included.
fn neighbours<const N: usize>(c: &Cell<N>) -> impl Iterator<Item = Cell<N>> + '_ {
    (0..3usize.pow(N as u32)).map(move |code| {
        let mut r = code;
        std::array::from_fn(|i| {
            let d = (r % 3) as i64 - 1;
            r /= 3;
            c[i] + d
        })
    })
}

/// The fraction of `a`'s cells that have a cell of `b` within one cell.
fn near_fraction<const N: usize>(a: &[Cell<N>], b: &HashSet<Cell<N>>) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    let near = a
        .iter()
        .filter(|c| neighbours(c).any(|n| b.contains(&n)))
        .count();
    near as f64 / a.len() as f64
}

fn cells_of<const N: usize>(points: &[[f64; N]], side: f64) -> Vec<Cell<N>> {
    let mut cells: Vec<Cell<N>> = points.iter().map(|p| cell_of(p, side)).collect();
    cells.sort_unstable();
    cells.dedup();
    cells
}

/// A set of cells with the number of section points that filled it.
struct CellSet<const N: usize> {
    cells: Vec<Cell<N>>,
    set: HashSet<Cell<N>>,
    points: usize,
}

impl<const N: usize> CellSet<N> {
    fn new(cells: Vec<Cell<N>>, points: usize) -> Self {
        let set = cells.iter().copied().collect();
        Self { cells, set, points }
    }

    /// Saturated: on average every cell was visited at least
    /// [`SATURATION`] times, so the sample covers its support (a periodic
    /// orbit's few cells); an unsaturated sample (a chaotic set seen for a
    /// while) may be a part of a larger set.
    fn saturated(&self) -> bool {
        self.cells.len() * SATURATION <= self.points
    }
}

/// Visits per cell above which a sample covers its support.
const SATURATION: usize = 4;

/// The rule of step 1 for samples `a` and `b`: with `near(A, B)` the
/// fraction of `A`'s cells within one cell of `B`'s, they are one
/// attractor when `near(a, b) ≥ ½` or `near(b, a) ≥ ½`, and each side that
/// is saturated is also near the other (`near(a, b) ≥ ½` unless `b` is
/// unsaturated, and the other way round). Two saturated samples must
/// cover each other (two periodic orbits stay apart); an unsaturated
/// sample joins a set it lies on (parts of one chaotic set), but a
/// periodic orbit inside a chaotic region does not join it.
fn same_attractor<const N: usize>(a: &CellSet<N>, b: &CellSet<N>) -> bool {
    let ab = near_fraction(&a.cells, &b.set) >= 0.5;
    let ba = near_fraction(&b.cells, &a.set) >= 0.5;
    match (ab, ba) {
        (true, true) => true,
        // `a` lies on `b`, which does not cover `a`: a piece of it
        (true, false) => !a.saturated(),
        (false, true) => !b.saturated(),
        (false, false) => false,
    }
}

/// The attractors found so far, with an index from cells to attractors.
struct Registry<const N: usize> {
    attractors: Vec<Attractor<N>>,
    sets: Vec<CellSet<N>>,
    owners: HashMap<Cell<N>, Vec<usize>>,
    matching: Option<FeatureMatching>,
}

impl<const N: usize> Registry<N> {
    fn new(matching: Option<FeatureMatching>) -> Self {
        Self {
            attractors: Vec::new(),
            sets: Vec::new(),
            owners: HashMap::new(),
            matching,
        }
    }

    /// A discovery sample: by features if matching is on and it is not
    /// recurrent, else by cells.
    fn merge_sample(
        &mut self,
        points: Vec<[f64; N]>,
        x0: [f64; N],
        side: f64,
        discovered: bool,
    ) -> usize {
        if self.matching.is_some() && !recurrent(&points, side) {
            let f = features(&points);
            self.merge_features(f, points, x0, side, discovered)
        } else {
            self.merge_cells(points, x0, side, discovered)
        }
    }

    /// Group a feature vector with the first feature attractor (lowest id)
    /// within the tolerance in every feature, or start a new one.
    fn merge_features(
        &mut self,
        f: Vec<f64>,
        points: Vec<[f64; N]>,
        x0: [f64; N],
        side: f64,
        discovered: bool,
    ) -> usize {
        let tol = self.matching.map_or(0.0, |m| m.tolerance);
        if let Some(a) = self.attractors.iter().find(|a| {
            a.features.as_ref().is_some_and(|g| {
                g.len() == f.len() && g.iter().zip(&f).all(|(a, b)| (a - b).abs() <= tol)
            })
        }) {
            return a.id;
        }
        let id = self.attractors.len();
        self.attractors.push(Attractor {
            id,
            cells: cells_of(&points, side),
            sample: points,
            found_from: x0,
            discovered,
            features: Some(f),
        });
        self.sets.push(CellSet::new(Vec::new(), 0));
        id
    }

    /// Merge a sample (section points, from `x0`) by the rule of step 1
    /// ([`same_attractor`]);
    /// returns its id. Only attractors with a cell near the sample's are
    /// compared, lowest id first.
    fn merge_cells(
        &mut self,
        points: Vec<[f64; N]>,
        x0: [f64; N],
        side: f64,
        discovered: bool,
    ) -> usize {
        let sample = CellSet::new(cells_of(&points, side), points.len());
        let mut candidates: Vec<usize> = sample
            .cells
            .iter()
            .flat_map(neighbours)
            .filter_map(|n| self.owners.get(&n))
            .flatten()
            .copied()
            .collect();
        candidates.sort_unstable();
        candidates.dedup();
        let id = match candidates
            .into_iter()
            .find(|&id| same_attractor(&self.sets[id], &sample))
        {
            Some(id) => {
                let set = &mut self.sets[id];
                for c in &sample.cells {
                    if set.set.insert(*c) {
                        set.cells.push(*c);
                        self.owners.entry(*c).or_default().push(id);
                    }
                }
                set.cells.sort_unstable();
                set.points += sample.points;
                self.attractors[id].cells = set.cells.clone();
                return id;
            }
            None => self.attractors.len(),
        };
        for c in &sample.cells {
            self.owners.entry(*c).or_default().push(id);
        }
        self.attractors.push(Attractor {
            id,
            cells: sample.cells.clone(),
            sample: points,
            found_from: x0,
            discovered,
            features: None,
        });
        self.sets.push(sample);
        id
    }
}

/// The last `n` section points of a run (a ring kept in order).
struct Tail<const N: usize> {
    n: usize,
    buf: Vec<[f64; N]>,
    next: usize,
}

impl<const N: usize> Tail<N> {
    fn new(n: u64) -> Self {
        Self {
            n: n as usize,
            buf: Vec::with_capacity(n as usize),
            next: 0,
        }
    }
    fn push(&mut self, x: [f64; N]) {
        if self.buf.len() < self.n {
            self.buf.push(x);
        } else {
            self.buf[self.next] = x;
        }
        self.next = (self.next + 1) % self.n;
    }
    fn into_ordered(mut self) -> Vec<[f64; N]> {
        if self.buf.len() == self.n {
            self.buf.rotate_left(self.next);
        }
        self.buf
    }
}

/// The means, then the standard deviations, of each component over
/// `points` (the feature vector of [`FeatureMatching`]).
pub fn features<const N: usize>(points: &[[f64; N]]) -> Vec<f64> {
    let n = points.len().max(1) as f64;
    let mean: [f64; N] = std::array::from_fn(|i| points.iter().map(|p| p[i]).sum::<f64>() / n);
    let spread =
        (0..N).map(|i| (points.iter().map(|p| (p[i] - mean[i]).powi(2)).sum::<f64>() / n).sqrt());
    mean.iter().copied().chain(spread).collect()
}

/// What the capture pass gave one point: the input of the final pass
/// ([`finish_basins`]), and what a shard ([`basin_shard`]) holds.
#[derive(Debug, Clone, PartialEq)]
pub enum BasinOutcome<const N: usize> {
    /// Captured by a discovered attractor at `t` (the streak's start).
    Captured {
        /// Attractor id.
        id: usize,
        /// Capture time.
        t: f64,
    },
    /// Escaped at `t`.
    Escaped {
        /// Escape time.
        t: f64,
    },
    /// Not captured: its last `record_periods` section points, to be
    /// merged by cells.
    Free {
        /// The section points, in order.
        tail: Vec<[f64; N]>,
    },
    /// Not captured, not recurrent, with [`FeatureMatching`] on: its
    /// feature vector ([`features`] of its tail) and last section point.
    Featured {
        /// Means then standard deviations of the components.
        features: Vec<f64>,
        /// The last section point.
        last: [f64; N],
    },
}

/// The attractors of the discovery pass and the cell lookup built from
/// them: the same for every shard.
struct Discovery<'s, S: ?Sized, const N: usize> {
    strobe: Strobe<'s, S>,
    period: f64,
    registry: Registry<N>,
    lookup: HashMap<Cell<N>, Option<usize>>,
}

fn discover<'s, S: OdeSystem<N> + Sync + ?Sized, const N: usize>(
    sys: &'s S,
    slice: &Slice<N>,
    opts: &BasinOptions,
    ctl: &Control<'_>,
) -> Result<Discovery<'s, S, N>, AnalysisError> {
    opts.validate()?;
    slice.validate()?;
    let period = match opts.period.or_else(|| sys.forcing_period()) {
        Some(t) => {
            require_positive("forcing_period", t)?;
            t
        }
        None => {
            return Err(AnalysisError::invalid(
                "period",
                "None",
                "a section period (the system has no forcing period)",
            ))
        }
    };
    let steps = ((period / opts.dt * (1.0 - 1e-12)).ceil() as u64).max(1);
    let strobe = Strobe {
        sys,
        h: period / steps as f64,
        steps,
        escape: opts.escape,
    };
    let pick = |a: &SliceAxis, s: usize| -> Vec<usize> {
        let s = s.min(a.n);
        let mut v: Vec<usize> = (0..s)
            .map(|k| {
                if s == 1 {
                    0
                } else {
                    (k * (a.n - 1) + (s - 1) / 2) / (s - 1)
                }
            })
            .collect();
        v.dedup();
        v
    };
    let quiet = Control {
        cancel: ctl.cancel,
        on_progress: None,
    };
    let run = |seeds: &[usize]| {
        sweep(
            seeds,
            |_, index| {
                let x0 = slice.point(index);
                let mut tail = Tail::new(opts.record_periods);
                let skip = opts.discovery_periods - opts.record_periods;
                match strobe.follow(slice.t0, x0, opts.discovery_periods, |k, _, x| {
                    if k > skip {
                        tail.push(*x);
                    }
                    None::<()>
                }) {
                    Ok(_) => Some((x0, tail.into_ordered())),
                    Err(_) => None,
                }
            },
            &quiet,
        )
    };
    // round 0 the seed grid, then (while every seed escapes) finer grids,
    // each running only the seeds not run before, in grid order
    let mut done: HashSet<usize> = HashSet::new();
    let mut found = Vec::new();
    for round in 0..=opts.discovery_rounds {
        let per_axis = match round {
            0 => opts.seeds_per_axis,
            r => (opts.seeds_per_axis.max(2) - 1)
                .saturating_mul(1usize << r.min(32))
                .saturating_add(1),
        };
        let (sx, sy) = (pick(&slice.x, per_axis), pick(&slice.y, per_axis));
        let seeds: Vec<usize> = sy
            .iter()
            .flat_map(|&j| sx.iter().map(move |&i| j * slice.x.n + i))
            .filter(|k| done.insert(*k))
            .collect();
        found = run(&seeds)?;
        if found.iter().any(Option::is_some) || (sx.len() == slice.x.n && sy.len() == slice.y.n) {
            break;
        }
    }
    let mut registry = Registry::new(opts.features);
    for (x0, points) in found.into_iter().flatten() {
        registry.merge_sample(points, x0, opts.cell, true);
    }
    // the cells of each attractor and their neighbours (a point converging
    // onto a cell face alternates between two cells); a cell next to two
    // attractors captures for neither
    let mut lookup: HashMap<Cell<N>, Option<usize>> = HashMap::new();
    for a in registry.attractors.iter().filter(|a| a.features.is_none()) {
        for c in &a.cells {
            for n in neighbours(c) {
                lookup
                    .entry(n)
                    .and_modify(|e| {
                        if *e != Some(a.id) {
                            *e = None;
                        }
                    })
                    .or_insert(Some(a.id));
            }
        }
    }
    Ok(Discovery {
        strobe,
        period,
        registry,
        lookup,
    })
}

impl<S: OdeSystem<N> + Sync + ?Sized, const N: usize> Discovery<'_, S, N> {
    /// Step 2 for the points `range` of the slice.
    fn capture(
        &self,
        slice: &Slice<N>,
        opts: &BasinOptions,
        range: std::ops::Range<usize>,
        ctl: &Control<'_>,
    ) -> Result<Vec<BasinOutcome<N>>, AnalysisError> {
        let indices: Vec<usize> = range.collect();
        sweep(
            &indices,
            |_, index| {
                let x0 = slice.point(index);
                let mut tail = Tail::new(opts.record_periods);
                let mut streak: Option<(usize, u64, f64)> = None; // id, length, start
                let mut t_prev = slice.t0;
                let r = self
                    .strobe
                    .follow(slice.t0, x0, opts.max_periods, |_, t, x| {
                        tail.push(*x);
                        let id = self.lookup.get(&cell_of(x, opts.cell)).copied().flatten();
                        streak = match (id, streak) {
                            (Some(id), Some((s, n, t_start))) if s == id => {
                                Some((id, n + 1, t_start))
                            }
                            (Some(id), _) => Some((id, 1, t_prev)),
                            (None, _) => None,
                        };
                        t_prev = t;
                        match streak {
                            Some((id, n, t)) if n >= opts.capture => Some((id, t)),
                            _ => None,
                        }
                    });
                match r {
                    Ok(Some((id, t))) => BasinOutcome::Captured { id, t },
                    Ok(None) => uncaptured(tail, opts),
                    Err(t) => BasinOutcome::Escaped { t },
                }
            },
            ctl,
        )
        .map_err(AnalysisError::from)
    }

    /// Step 2 for the points `range`, [`BASIN_LANES`] at a time on an
    /// [`Ensemble`] of `lanes` (every lane the system `self.strobe.sys`):
    /// each lane does what [`capture`](Self::capture) does for its point,
    /// bit for bit. A finished lane (captured or escaped) is left running
    /// until its group ends; the ensemble has no per-lane restart (its
    /// lanes share one step count, which fixes their times and phases).
    #[allow(clippy::needless_range_loop)] // five lane arrays indexed by lane
    fn capture_lanes<LS: LaneSystem<N, BASIN_LANES> + Sync + ?Sized>(
        &self,
        lanes: &LS,
        slice: &Slice<N>,
        opts: &BasinOptions,
        range: std::ops::Range<usize>,
        ctl: &Control<'_>,
    ) -> Result<Vec<BasinOutcome<N>>, AnalysisError> {
        const L: usize = BASIN_LANES;
        let starts: Vec<usize> = range.clone().step_by(L).collect();
        let end = range.end;
        let eo = EnsembleOptions {
            dt: self.strobe.h,
            escape: self.strobe.escape,
            ..EnsembleOptions::default()
        };
        let groups = sweep(
            &starts,
            |_, start| {
                let k = (end - start).min(L);
                // a short group's spare lanes repeat its first point
                let x0: [[f64; N]; L] =
                    std::array::from_fn(|l| slice.point(start + if l < k { l } else { 0 }));
                let mut e = Ensemble::new(lanes, [slice.t0; L], x0, &eo)
                    .expect("options validated by discover");
                let mut tails: [Tail<N>; L] =
                    std::array::from_fn(|_| Tail::new(opts.record_periods));
                let mut streaks: [Option<(usize, u64, f64)>; L] = [None; L];
                let mut t_prev = [slice.t0; L];
                let mut done: [Option<BasinOutcome<N>>; L] = std::array::from_fn(|_| None);
                let mut open = k;
                for l in 0..k {
                    if let Some(esc) = e.escape(l) {
                        done[l] = Some(BasinOutcome::Escaped { t: esc.t });
                        open -= 1;
                    }
                }
                let mut period = 0;
                while open > 0 && period < opts.max_periods {
                    period += 1;
                    e.run(self.strobe.steps);
                    for l in 0..k {
                        if done[l].is_some() {
                            continue;
                        }
                        if let Some(esc) = e.escape(l) {
                            done[l] = Some(BasinOutcome::Escaped { t: esc.t });
                            open -= 1;
                            continue;
                        }
                        let t = e.lane_t(l).expect("a lane");
                        let x = e.lane_state(l).expect("a lane");
                        tails[l].push(x);
                        let id = self.lookup.get(&cell_of(&x, opts.cell)).copied().flatten();
                        streaks[l] = match (id, streaks[l]) {
                            (Some(id), Some((s, n, t_start))) if s == id => {
                                Some((id, n + 1, t_start))
                            }
                            (Some(id), _) => Some((id, 1, t_prev[l])),
                            (None, _) => None,
                        };
                        t_prev[l] = t;
                        if let Some((id, n, t)) = streaks[l] {
                            if n >= opts.capture {
                                done[l] = Some(BasinOutcome::Captured { id, t });
                                open -= 1;
                            }
                        }
                    }
                }
                for _ in 1..k {
                    ctl.tick();
                }
                done.into_iter()
                    .zip(tails)
                    .take(k)
                    .map(|(d, tail)| d.unwrap_or_else(|| uncaptured(tail, opts)))
                    .collect::<Vec<_>>()
            },
            ctl,
        )?;
        Ok(groups.into_iter().flatten().collect())
    }

    /// Step 3: the late attractors, in grid order.
    fn finish(
        mut self,
        slice: &Slice<N>,
        opts: &BasinOptions,
        outcomes: Vec<BasinOutcome<N>>,
    ) -> BasinMap<N> {
        let t_end = slice.t0 + opts.max_periods as f64 * self.period;
        let mut points = Vec::with_capacity(outcomes.len());
        for (index, o) in outcomes.into_iter().enumerate() {
            let x0 = slice.point(index);
            points.push(match o {
                BasinOutcome::Captured { id, t } => BasinPoint::Attractor { id, t },
                BasinOutcome::Escaped { t } => BasinPoint::Escaped { t },
                BasinOutcome::Free { tail } => BasinPoint::Attractor {
                    id: self.registry.merge_cells(tail, x0, opts.cell, false),
                    t: t_end,
                },
                BasinOutcome::Featured { features, last } => BasinPoint::Attractor {
                    id: self
                        .registry
                        .merge_features(features, vec![last], x0, opts.cell, false),
                    t: t_end,
                },
            });
        }
        BasinMap {
            slice: *slice,
            period: self.period,
            steps_per_period: self.strobe.steps,
            attractors: self.registry.attractors,
            points,
        }
    }
}

/// The outcome of a point not captured in `max_periods`: its tail, or its
/// features if it is not recurrent and feature matching is on.
fn uncaptured<const N: usize>(tail: Tail<N>, opts: &BasinOptions) -> BasinOutcome<N> {
    let tail = tail.into_ordered();
    if opts.features.is_some() && !recurrent(&tail, opts.cell) {
        BasinOutcome::Featured {
            features: features(&tail),
            last: *tail.last().expect("max_periods >= record_periods >= 1"),
        }
    } else {
        BasinOutcome::Free { tail }
    }
}

/// Whether a sample revisits its cells: saturated in the sense of step 1.
fn recurrent<const N: usize>(points: &[[f64; N]], side: f64) -> bool {
    cells_of(points, side).len() * SATURATION <= points.len()
}

/// The basins of `slice` (see the [module docs](mod@crate::basins::map) for the
/// method). Deterministic: the same for any thread count, and the same as
/// [`finish_basins`] of the [`basin_shard`]s of any sharding.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options or slice, or a system
/// without a period when `opts.period` is `None`;
/// [`AnalysisError::Cancelled`].
pub fn basins<S: OdeSystem<N> + Sync + ?Sized, const N: usize>(
    sys: &S,
    slice: &Slice<N>,
    opts: &BasinOptions,
    ctl: &Control<'_>,
) -> Result<BasinMap<N>, AnalysisError> {
    let d = discover(sys, slice, opts, ctl)?;
    let outcomes = d.capture(slice, opts, 0..slice.len(), ctl)?;
    Ok(d.finish(slice, opts, outcomes))
}

/// Shard `shard` of the basins of `slice`: the discovery pass (the same
/// for every shard: its seeds are spread over the whole slice) and the
/// capture pass of the points [`Shard::range`](crate::Shard::range) of
/// `0..slice.len()`. Concatenated in shard order, the outcomes of
/// `1/N … N/N` give [`finish_basins`] the map of [`basins`], bit for bit.
///
/// # Errors
/// As [`basins`].
pub fn basin_shard<S: OdeSystem<N> + Sync + ?Sized, const N: usize>(
    sys: &S,
    slice: &Slice<N>,
    opts: &BasinOptions,
    shard: crate::sweeps::shard::Shard,
    ctl: &Control<'_>,
) -> Result<Vec<BasinOutcome<N>>, AnalysisError> {
    let d = discover(sys, slice, opts, ctl)?;
    d.capture(slice, opts, shard.range(slice.len()), ctl)
}

/// The map from the outcomes of every point of `slice` (the shards of
/// [`basin_shard`] concatenated in order): the discovery pass is run again
/// (a few seeds: cheap), then the late attractors are merged in grid
/// order, as [`basins`] does.
///
/// # Errors
/// As [`basins`]; [`AnalysisError::InvalidOption`] naming `outcomes` if
/// their number is not the slice's, or a captured id is not a discovered
/// attractor's.
pub fn finish_basins<S: OdeSystem<N> + Sync + ?Sized, const N: usize>(
    sys: &S,
    slice: &Slice<N>,
    opts: &BasinOptions,
    outcomes: Vec<BasinOutcome<N>>,
    ctl: &Control<'_>,
) -> Result<BasinMap<N>, AnalysisError> {
    let d = discover(sys, slice, opts, ctl)?;
    if outcomes.len() != slice.len() {
        return Err(AnalysisError::invalid(
            "outcomes",
            outcomes.len(),
            "one per point of the slice",
        ));
    }
    let known = d.registry.attractors.len();
    if let Some(id) = outcomes.iter().find_map(|o| match o {
        BasinOutcome::Captured { id, .. } if *id >= known => Some(*id),
        _ => None,
    }) {
        return Err(AnalysisError::invalid(
            "outcomes",
            id,
            "a captured id among the discovered attractors (a shard of other options?)",
        ));
    }
    Ok(d.finish(slice, opts, outcomes))
}

/// The lane count of [`basins_lanes`] (eight lanes: two 256-bit
/// registers per component, the fastest width of [`Ensemble`]; a 100²
/// map of the paper's model took 4.7 s here against 6.1 s at four lanes,
/// though a finished lane idles longer in a wider group).
pub const BASIN_LANES: usize = 8;

/// [`basins`] with the capture pass on SIMD lanes: the points run
/// [`BASIN_LANES`] at a time on an [`Ensemble`] of `lanes`, which must be
/// `sys` on every lane (e.g. a model's lane type built from [`BASIN_LANES`]
/// copies of `sys`). Every lane is bit for bit the scalar integration, so the map is
/// that of [`basins`], bit for bit (for any thread count); discovery and
/// the late merge are the scalar ones.
///
/// # Errors
/// As [`basins`].
pub fn basins_lanes<S, LS, const N: usize>(
    sys: &S,
    lanes: &LS,
    slice: &Slice<N>,
    opts: &BasinOptions,
    ctl: &Control<'_>,
) -> Result<BasinMap<N>, AnalysisError>
where
    S: OdeSystem<N> + Sync + ?Sized,
    LS: LaneSystem<N, BASIN_LANES> + Sync + ?Sized,
{
    let d = discover(sys, slice, opts, ctl)?;
    let outcomes = d.capture_lanes(lanes, slice, opts, 0..slice.len(), ctl)?;
    Ok(d.finish(slice, opts, outcomes))
}

/// [`basin_shard`] with the capture pass on lanes, as [`basins_lanes`]:
/// the outcomes are those of [`basin_shard`], bit for bit, so shards of
/// either kind may be mixed in [`finish_basins`].
///
/// # Errors
/// As [`basins`].
pub fn basin_shard_lanes<S, LS, const N: usize>(
    sys: &S,
    lanes: &LS,
    slice: &Slice<N>,
    opts: &BasinOptions,
    shard: crate::sweeps::shard::Shard,
    ctl: &Control<'_>,
) -> Result<Vec<BasinOutcome<N>>, AnalysisError>
where
    S: OdeSystem<N> + Sync + ?Sized,
    LS: LaneSystem<N, BASIN_LANES> + Sync + ?Sized,
{
    let d = discover(sys, slice, opts, ctl)?;
    d.capture_lanes(lanes, slice, opts, shard.range(slice.len()), ctl)
}
