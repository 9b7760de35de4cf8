//! A runner that follows a period-doubling cascade (period 1, 2, 4, … up
//! to a bound) by checked branch switching at every doubling, and reports
//! its parameter values and Feigenbaum ratios.
//!
//! # Method
//! [`period_doubling_cascade`] continues the first branch to its first
//! period doubling ([`crate::periodic::continuation`](mod@crate::periodic::continuation)
//! with `stop_at`), switches onto the doubled branch
//! ([`switch_branch`], which accepts a daughter only if it collapses onto
//! its parent with the square-root law), continues that to its doubling,
//! and so on; [`period_doubling_cascade_from`] does the same from a
//! doubling already located. Every branch of a cascade is therefore born
//! from the one before it, verifiably, and a switch that finds no such
//! daughter ends the cascade. The `n`-th doubling is at `p_n`; `δ_n =
//! (p_n − p_{n−1}) / (p_{n+1} − p_n)` tends to Feigenbaum's `δ = 4.6692…`
//! (Feigenbaum 1978). After two doublings the largest parameter distance
//! of a daughter from its flip and the largest step are scaled to the last
//! interval (`dp = |p_n − p_{n−1}| / 20`, `ds_max ≤ |p_n − p_{n−1}| / 4`),
//! so the shrinking intervals are resolved.

use crate::base::control::Control;
use crate::base::error::{AnalysisError, require_positive};
use crate::base::sweep::Direction;
use crate::periodic::bifurcation_points::{BifurcationKind, BifurcationPoint};
use crate::periodic::branch_switch::{Collapse, SwitchError, switch_branch};
use crate::periodic::continuation::branch::{Branch, StopReason};
use crate::periodic::continuation::continue_orbit::{Start, continue_from, continue_orbit_with};
use crate::periodic::continuation::options::ContinuationOptions;
use crate::periodic::periodic_orbit::PeriodicOrbitError;
use crate::system::traits::Jacobian;

/// Options of [`period_doubling_cascade`].
///
/// # Options
/// * `continuation` — the continuation of every branch (its `orbit.period`
///   and `orbit.winding` are those of the first branch, doubled at each
///   switch; `stop_at` is set to period doubling). Default [`ContinuationOptions::default`].
/// * `max_period` — the longest period followed: the cascade stops after
///   the doubling of the branch of period `max_period / 2`. Default `64`.
/// * `switch_dp` — the largest distance in the parameter of the first two
///   daughters from their flip ([`switch_branch`]'s `max_dp`), relative to
///   `max(1, |p*|)`. Default `1e-3`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadeOptions {
    /// Continuation of each branch.
    pub continuation: ContinuationOptions,
    /// Longest period followed.
    pub max_period: usize,
    /// Relative offset of the first switches.
    pub switch_dp: f64,
}

impl Default for CascadeOptions {
    fn default() -> Self {
        Self {
            continuation: ContinuationOptions::default(),
            max_period: 64,
            switch_dp: 1e-3,
        }
    }
}

impl CascadeOptions {
    /// Check every option.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad option.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.continuation.validate()?;
        if self.max_period < 2 * self.continuation.orbit.period {
            return Err(AnalysisError::invalid(
                "max_period",
                self.max_period,
                ">= 2 × the period of the first branch",
            ));
        }
        require_positive("switch_dp", self.switch_dp)
    }
}

/// Why a cascade stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum CascadeStop<const N: usize> {
    /// The branch of period `max_period / 2` doubled.
    MaxPeriod,
    /// The branch of this period ended without a period doubling (its
    /// [`Branch::stop`] says why).
    NoDoubling {
        /// The period of that branch.
        period: usize,
    },
    /// No doubled orbit born at a doubling was found, or its branch could
    /// not be started.
    SwitchFailed {
        /// The period of the orbit that doubled.
        period: usize,
        /// Why.
        error: SwitchError<N>,
    },
}

/// A followed period-doubling cascade.
#[derive(Debug, Clone, PartialEq)]
pub struct Cascade<const N: usize> {
    /// The doublings in order: period `k → 2k` at `p_n`.
    pub doublings: Vec<BifurcationPoint<N>>,
    /// For each switch, the check that the daughter branch is born at the
    /// doubling before it: `branches[b]` is born at `doublings[i]` with
    /// `collapses[i]` (`b = i + 1` when the cascade starts with its first
    /// branch, `b = i` when it starts from a doubling).
    pub collapses: Vec<Collapse>,
    /// `δ_n = (p_n − p_{n−1}) / (p_{n+1} − p_n)`, one per three
    /// consecutive doublings.
    pub feigenbaum: Vec<f64>,
    /// Every branch continued, in order (periods `k, 2k, 4k, …`).
    pub branches: Vec<Branch<N>>,
    /// Why it stopped.
    pub stop: CascadeStop<N>,
}

/// Follow the period-doubling cascade of the family `make(p)` from the
/// orbit near `guess` at `p0` (see the module docs).
///
/// # Errors
/// [`PeriodicOrbitError::Analysis`] for bad options; any failure of the
/// first branch's start ([`continue_orbit`](crate::continue_orbit)). Later failures end the
/// cascade with a [`CascadeStop`].
pub fn period_doubling_cascade<F, S, const N: usize>(
    make: F,
    p0: f64,
    guess: [f64; N],
    opts: &CascadeOptions,
) -> Result<Cascade<N>, PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    period_doubling_cascade_with(make, p0, guess, opts, &Control::default())
}

/// [`period_doubling_cascade`] under a [`Control`] (polled and ticked by
/// every continuation step, as in
/// [`continue_orbit_with`]).
///
/// # Errors
/// As [`period_doubling_cascade`], and [`PeriodicOrbitError::Analysis`]
/// with [`AnalysisError::Cancelled`] once the flag is set.
pub fn period_doubling_cascade_with<F, S, const N: usize>(
    make: F,
    p0: f64,
    guess: [f64; N],
    opts: &CascadeOptions,
    ctl: &Control<'_>,
) -> Result<Cascade<N>, PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    opts.validate()?;
    let mut c = opts.continuation;
    c.stop_at = Some(BifurcationKind::PeriodDoubling);
    let first = continue_orbit_with(&make, p0, guess, &c, ctl)?;
    let period = first.period;
    let found = matches!(
        first.stop,
        StopReason::Bifurcation(BifurcationKind::PeriodDoubling)
    );
    let bif = first.bifurcations.last().cloned().filter(|_| found);
    let heading = heading_of(&first, bif.as_ref());
    let mut cas = Cascade {
        doublings: Vec::new(),
        collapses: Vec::new(),
        feigenbaum: Vec::new(),
        branches: vec![first],
        stop: CascadeStop::NoDoubling { period },
    };
    if let Some(bif) = bif {
        cas.doublings.push(bif);
        grow(&make, &mut cas, c, heading, opts, ctl)?;
    }
    cas.feigenbaum = ratios(&cas.doublings);
    Ok(cas)
}

/// The cascade from the period doubling `pd`, located on a branch that
/// went on past it in `heading`: the doubled branch born there, its
/// doubling, and so on (see the module docs). The returned cascade starts
/// with `pd`; its first branch is the daughter.
///
/// # Errors
/// [`PeriodicOrbitError::Analysis`] for bad options, a `pd` that is not a
/// period doubling, or cancellation. Other failures end the cascade with a
/// [`CascadeStop`].
pub fn period_doubling_cascade_from<F, S, const N: usize>(
    make: F,
    pd: &BifurcationPoint<N>,
    heading: Direction,
    opts: &CascadeOptions,
    ctl: &Control<'_>,
) -> Result<Cascade<N>, PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    opts.validate()?;
    if pd.kind != BifurcationKind::PeriodDoubling {
        return Err(AnalysisError::invalid("bifurcation", pd.kind, "a period doubling").into());
    }
    let mut c = opts.continuation;
    c.stop_at = Some(BifurcationKind::PeriodDoubling);
    c.orbit.period = pd.orbit.period;
    c.orbit.winding = pd.orbit.winding;
    let mut cas = Cascade {
        doublings: vec![pd.clone()],
        collapses: Vec::new(),
        feigenbaum: Vec::new(),
        branches: Vec::new(),
        stop: CascadeStop::MaxPeriod,
    };
    grow(&make, &mut cas, c, heading, opts, ctl)?;
    cas.feigenbaum = ratios(&cas.doublings);
    Ok(cas)
}

/// The direction a branch went on in past its last point `bif`.
fn heading_of<const N: usize>(b: &Branch<N>, bif: Option<&BifurcationPoint<N>>) -> Direction {
    match (b.points.last(), bif) {
        (Some(pt), Some(bif)) if pt.p < bif.p => Direction::Backward,
        _ => Direction::Forward,
    }
}

/// `δ_n` over consecutive triples of doublings.
fn ratios<const N: usize>(d: &[BifurcationPoint<N>]) -> Vec<f64> {
    d.windows(3)
        .map(|w| (w[1].p - w[0].p) / (w[2].p - w[1].p))
        .collect()
}

/// From the last doubling of `cas`: switch, continue, repeat.
fn grow<F, S, const N: usize>(
    make: &F,
    cas: &mut Cascade<N>,
    mut c: ContinuationOptions,
    mut heading: Direction,
    opts: &CascadeOptions,
    ctl: &Control<'_>,
) -> Result<(), PeriodicOrbitError<N>>
where
    F: Fn(f64) -> S,
    S: Jacobian<N>,
{
    loop {
        let Some(bif) = cas.doublings.last().cloned() else {
            return Ok(());
        };
        let period = bif.orbit.period;
        if 2 * period >= opts.max_period {
            cas.stop = CascadeStop::MaxPeriod;
            return Ok(());
        }
        let n = cas.doublings.len();
        let interval = (n >= 2).then(|| (bif.p - cas.doublings[n - 2].p).abs());
        let dp = match interval {
            Some(w) if w > 0.0 => {
                c.ds_max = c.ds_max.min(w / 4.0);
                c.ds = c.ds.min(c.ds_max);
                c.ds_min = c.ds_min.min(c.ds / 100.0);
                w / 20.0
            }
            _ => opts.switch_dp * bif.p.abs().max(1.0),
        };
        c.direction = heading;
        let switched = match switch_branch(make, &bif, dp, &c) {
            Ok(s) => s,
            Err(SwitchError::Analysis(e)) if e.is_cancelled() => return Err(e.into()),
            Err(error) => {
                cas.stop = CascadeStop::SwitchFailed { period, error };
                return Ok(());
            }
        };
        ctl.check().map_err(AnalysisError::from)?;
        c.orbit.period = 2 * period;
        c.orbit.winding = switched.orbit.winding;
        c.direction = if switched.p >= bif.p {
            Direction::Forward
        } else {
            Direction::Backward
        };
        let start = Start::Points(switched.orbit.points.clone());
        let branch = match continue_from(make, switched.p, start, &c, ctl) {
            Ok(b) => b,
            Err(PeriodicOrbitError::Analysis(e)) if e.is_cancelled() => return Err(e.into()),
            Err(e) => {
                cas.stop = CascadeStop::SwitchFailed {
                    period,
                    error: SwitchError::NotFound(e),
                };
                return Ok(());
            }
        };
        cas.collapses.push(switched.collapse);
        let found = matches!(
            branch.stop,
            StopReason::Bifurcation(BifurcationKind::PeriodDoubling)
        );
        let next = branch.bifurcations.last().cloned().filter(|_| found);
        heading = heading_of(&branch, next.as_ref());
        cas.branches.push(branch);
        match next {
            Some(b) => cas.doublings.push(b),
            None => {
                cas.stop = CascadeStop::NoDoubling { period: 2 * period };
                return Ok(());
            }
        }
    }
}
