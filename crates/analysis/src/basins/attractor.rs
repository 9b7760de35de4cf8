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

impl<const N: usize> BasinMap<N> {
    /// The label of every point (`None` for an escape), in slice order.
    pub fn labels(&self) -> Vec<Option<usize>> {
        self.points.iter().map(|p| p.label()).collect()
    }
}

/// The lane count of [`basins_lanes`](crate::basins_lanes) (eight lanes: two 256-bit
/// registers per component, the fastest width of [`Ensemble`](crate::Ensemble); a 100²
/// map of the paper's model took 4.7 s against 6.1 s at four lanes on this
/// project's 2-core machine on 2026-12-17, though a finished lane idles
/// longer in a wider group).
pub const BASIN_LANES: usize = 8;
