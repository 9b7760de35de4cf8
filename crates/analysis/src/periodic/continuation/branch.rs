//! What a continuation returns: the points of a branch, its located
//! bifurcations and why it stopped.

use crate::integrate::outcome::Escape;
use crate::periodic::bifurcation_points::{BifurcationKind, BifurcationPoint};
use crate::periodic::periodic_orbit::PeriodicOrbit;

/// One point of a continued branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint<const N: usize> {
    /// The parameter.
    pub p: f64,
    /// The orbit there: section points, multipliers, stability, Liouville
    /// check.
    pub orbit: PeriodicOrbit<N>,
}

/// Why a continuation stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason<const N: usize> {
    /// The branch left the parameter range; the last point is at this end.
    RangeEnd {
        /// `p_min` or `p_max`.
        p: f64,
    },
    /// The corrector's trajectory escaped at the smallest step.
    Escaped(Escape<N>),
    /// The corrector failed at the smallest step (no convergence, or a
    /// singular bordered Jacobian), or the system made for a parameter
    /// value was rejected.
    NewtonFailed {
        /// The parameter of the last point of the branch.
        p: f64,
        /// The corrector's last residual (NaN if none).
        residual: f64,
    },
    /// `max_steps` were taken.
    StepLimit,
    /// The bifurcation asked for by `stop_at` was located (it is the last
    /// of [`Branch::bifurcations`]).
    Bifurcation(BifurcationKind),
}

impl<const N: usize> std::fmt::Display for StopReason<N> {
    /// Why the branch stopped, in words: `reached the range end p =
    /// 0.86685`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::base::error::shown;
        match self {
            Self::RangeEnd { p } => write!(f, "reached the range end p = {}", shown(*p)),
            Self::Escaped(e) => write!(
                f,
                "escaped: the corrector's trajectory left the bound at t = {}",
                shown(e.t)
            ),
            Self::NewtonFailed { p, residual } if residual.is_finite() => write!(
                f,
                "stopped where the corrector failed, after p = {} (residual {})",
                shown(*p),
                shown(*residual)
            ),
            Self::NewtonFailed { p, .. } => write!(
                f,
                "stopped where the corrector failed, after p = {}",
                shown(*p)
            ),
            Self::StepLimit => f.write_str("took its largest number of steps"),
            Self::Bifurcation(k) => write!(f, "located the {k} it was asked for"),
        }
    }
}

/// A continued branch of period-`k` orbits.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch<const N: usize> {
    /// `k`.
    pub period: usize,
    /// The points, in the order of the continuation.
    pub points: Vec<BranchPoint<N>>,
    /// The located bifurcation points, in the order of the continuation.
    pub bifurcations: Vec<BifurcationPoint<N>>,
    /// Why the continuation stopped.
    pub stop: StopReason<N>,
}
