//! What a basin map is made of: occupancy cells, the attractors found,
//! what each point reaches, and the map itself ([`BasinMap`]).

use crate::basins::slice::Slice;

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
    /// For an attractor matched by features ([`FeatureMatching`](crate::FeatureMatching)): the
    /// feature vector of the sample that founded it (means, then standard
    /// deviations, of each component); `None` for one matched by cells.
    pub features: Option<Vec<f64>>,
}

/// What one point of the slice reaches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BasinPoint {
    /// Captured by attractor `id`; `t` is when the capturing streak began
    /// (for a point matched after the pass, the end of the run).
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
    /// Neither escaped nor reached a known attractor by `t`, the end of
    /// its run (`t0 + max_periods · T`), and its tail is no attractor of
    /// its own (step 3 of the [module docs](mod@crate::basins::map)):
    /// bounded so far, but not decided.
    Undecided {
        /// The end of the run.
        t: f64,
        /// Why no attractor was given.
        reason: UndecidedReason,
    },
}

/// Why a point of a basin map is [`BasinPoint::Undecided`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum UndecidedReason {
    /// Its tail is not recurrent (step 3 of [`map`](mod@crate::basins::map)): it
    /// does not revisit its cells, or its last half has left its first
    /// half's cells (a slow transient, or a set the cells cannot resolve),
    /// and feature matching is off.
    NotRecurrent,
    /// Its tail is not recurrent and its features are within the tolerance
    /// of no discovered feature attractor.
    NoFeatureMatch,
}

impl UndecidedReason {
    /// A short name (`not-recurrent`, `no-feature-match`), for files.
    pub fn name(self) -> &'static str {
        match self {
            UndecidedReason::NotRecurrent => "not-recurrent",
            UndecidedReason::NoFeatureMatch => "no-feature-match",
        }
    }
}

/// The outcome class of a point, without its time: what the measures of
/// [`crate::basins::measures`] count and compare.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BasinLabel {
    /// Attractor `id`.
    Attractor(usize),
    /// Escaped.
    Escaped,
    /// Undecided (any reason): an outcome of its own, neither safe nor
    /// escaped.
    Undecided,
}

impl BasinLabel {
    /// The attractor id, `None` for an escape or an undecided point.
    pub fn attractor(self) -> Option<usize> {
        match self {
            BasinLabel::Attractor(id) => Some(id),
            BasinLabel::Escaped | BasinLabel::Undecided => None,
        }
    }

    /// Safe: reaches an attractor (an undecided point is not safe, and
    /// not escaped either).
    pub fn is_safe(self) -> bool {
        matches!(self, BasinLabel::Attractor(_))
    }
}

impl BasinPoint {
    /// The label of the point.
    pub fn label(&self) -> BasinLabel {
        match self {
            BasinPoint::Attractor { id, .. } => BasinLabel::Attractor(*id),
            BasinPoint::Escaped { .. } => BasinLabel::Escaped,
            BasinPoint::Undecided { .. } => BasinLabel::Undecided,
        }
    }

    /// The time of the outcome: capture, escape, or the end of the run.
    pub fn time(&self) -> f64 {
        match self {
            BasinPoint::Attractor { t, .. }
            | BasinPoint::Escaped { t }
            | BasinPoint::Undecided { t, .. } => *t,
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

impl<const N: usize> BasinMap<N> {
    /// The label of every point, in slice order.
    pub fn labels(&self) -> Vec<BasinLabel> {
        self.points.iter().map(|p| p.label()).collect()
    }
}

/// The lane count of [`basins_lanes`](crate::basins_lanes) (eight lanes: two 256-bit
/// registers per component, the fastest width of [`Ensemble`](crate::Ensemble); a 100²
/// map of the paper's model took 4.7 s against 6.1 s at four lanes on this
/// project's 2-core machine on 2026-12-17, though a finished lane idles
/// longer in a wider group).
pub const BASIN_LANES: usize = 8;
