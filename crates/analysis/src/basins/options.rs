//! The options of a basin map ([`BasinOptions`]) and the feature
//! matching of attractors that occupancy cells cannot tell apart.

use crate::base::error::{AnalysisError, require_positive};
use crate::integrate::escape::EscapeBound;

/// Options of [`basins`](crate::basins()).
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
/// * `record_periods` — section points that define an attractor's cells,
///   and the tail of an uncaptured point judged for recurrence (step 3 of
///   the module docs). Default `300`.
/// * `capture` — consecutive section points in one attractor's cells that
///   capture a point. Default `30`.
/// * `max_periods` — the longest a point is followed; a point neither
///   captured nor escaped by then is undecided unless its tail is
///   recurrent. Default `2000`.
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
