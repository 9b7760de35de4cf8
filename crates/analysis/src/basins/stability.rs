//! Basin stability: the share of a set of initial states (a random sample
//! of a box, or a grid) that reaches each attractor, escapes, or is left
//! undecided, with a confidence interval for each share.
//!
//! # Method
//! Monte-Carlo basin stability (Menck, Heitzig, Marwan & Kurths 2013, *How
//! basin stability complements the linear-stability paradigm*, Nature
//! Physics 9, 89): every state of a [`StateBox`](crate::StateBox) is an
//! independent uniform draw, followed exactly as a basin map's point is
//! (discovery, capture by recurrence on occupancy cells, the late merge:
//! the [module docs of `map`](mod@crate::basins::map)); the share `k/n` of
//! the draws reaching an attractor estimates its basin's share of the box's
//! volume, a binomial proportion with a 95 % Wilson interval. The grid of a
//! [`Slice`](crate::Slice) gives the same computation with the slice's
//! points in place of the draws.
//!
//! Discovery may start from `extra` states (the attractors of a
//! neighbouring parameter value: [`global_continuation`](crate::global_continuation)),
//! run before the set's own seeds, so an attractor whose basin the seeds
//! miss is still found.

use crate::base::control::Control;
use crate::base::error::AnalysisError;
use crate::basins::attractor::{Attractor, BASIN_LANES, BasinLabel, BasinPoint};
use crate::basins::capture::{BasinOutcome, Finished, discover};
use crate::basins::initial_states::InitialStates;
use crate::basins::measures::{BasinFractions, basin_fractions};
use crate::basins::options::BasinOptions;
use crate::integrate::ensemble::lanes::LaneSystem;
use crate::sweeps::shard::Shard;
use crate::system::traits::OdeSystem;

/// The outcome of every initial state of a set and the share of each.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinStability<const N: usize> {
    /// The section period used.
    pub period: f64,
    /// RK4 steps per period.
    pub steps_per_period: u64,
    /// The attractors found (those of the extra seeds first, then the
    /// discovered ones, then the late ones).
    pub attractors: Vec<Attractor<N>>,
    /// Each state's outcome, in index order.
    pub points: Vec<BasinPoint>,
    /// The share of each attractor, the escapes and the undecided states,
    /// with 95 % Wilson intervals (they sum to 1).
    pub fractions: BasinFractions,
}

impl<const N: usize> BasinStability<N> {
    /// The label of every state, in index order.
    pub fn labels(&self) -> Vec<BasinLabel> {
        self.points.iter().map(|p| p.label()).collect()
    }
}

fn stability_of<const N: usize>(f: Finished<N>) -> BasinStability<N> {
    let labels: Vec<BasinLabel> = f.points.iter().map(|p| p.label()).collect();
    let fractions = basin_fractions(&labels, f.attractors.len())
        .expect("a validated set has states and labels of its own attractors");
    BasinStability {
        period: f.period,
        steps_per_period: f.steps_per_period,
        attractors: f.attractors,
        points: f.points,
        fractions,
    }
}

/// The basin stability of `states` (see the [module docs](self)),
/// discovery starting from the states `extra` (none: `&[]`).
/// Deterministic: the same for any thread count.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options or states (an empty
/// or non-finite box, a sample of 0 or beyond
/// [`MAX_SAMPLES`](crate::MAX_SAMPLES)), or a system without a period when
/// `opts.period` is `None`; [`AnalysisError::Cancelled`].
pub fn basin_stability<S, P, const N: usize>(
    sys: &S,
    states: &P,
    extra: &[[f64; N]],
    opts: &BasinOptions,
    ctl: &Control<'_>,
) -> Result<BasinStability<N>, AnalysisError>
where
    S: OdeSystem<N> + Sync + ?Sized,
    P: InitialStates<N> + ?Sized,
{
    let d = discover(sys, states, extra, opts, ctl)?;
    let outcomes = d.capture(states, opts, 0..states.len(), ctl)?;
    Ok(stability_of(d.finish(states, opts, outcomes)))
}

/// [`basin_stability`] with the capture pass on [`BASIN_LANES`] SIMD
/// lanes of `lanes` (every lane `sys`), as
/// [`basins_lanes`](crate::basins_lanes): the same result bit for bit.
///
/// # Errors
/// As [`basin_stability`].
pub fn basin_stability_lanes<S, LS, P, const N: usize>(
    sys: &S,
    lanes: &LS,
    states: &P,
    extra: &[[f64; N]],
    opts: &BasinOptions,
    ctl: &Control<'_>,
) -> Result<BasinStability<N>, AnalysisError>
where
    S: OdeSystem<N> + Sync + ?Sized,
    LS: LaneSystem<N, BASIN_LANES> + Sync + ?Sized,
    P: InitialStates<N> + ?Sized,
{
    let d = discover(sys, states, extra, opts, ctl)?;
    let outcomes = d.capture_lanes(lanes, states, opts, 0..states.len(), ctl)?;
    Ok(stability_of(d.finish(states, opts, outcomes)))
}

/// The seeds a value passes on to the next (step 1 of
/// [`global_continuation`](crate::global_continuation)): the last section point of each attractor discovery found
/// (`discovered`), in id order.
pub fn continuation_seeds<const N: usize>(attractors: &[Attractor<N>]) -> Vec<[f64; N]> {
    attractors
        .iter()
        .filter(|a| a.discovered)
        .filter_map(|a| a.sample.last().copied())
        .collect()
}

/// One shard's part of a [`basin_stability`]: the outcomes of its states
/// and the seeds the value passes on to the next one of a
/// [`global_continuation`](crate::global_continuation).
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityShard<const N: usize> {
    /// One outcome per state of the shard's range, in index order.
    pub outcomes: Vec<BasinOutcome<N>>,
    /// The [`continuation_seeds`] of the
    /// discovered attractors: the same for every shard (discovery does not
    /// depend on the shard), so each shard can go on to the next value
    /// alone.
    pub seeds: Vec<[f64; N]>,
}

/// Shard `shard` of [`basin_stability`]: discovery (the same for every
/// shard) and the capture of the states [`Shard::range`] of
/// `0..states.len()`. Concatenated in shard order, the outcomes of every
/// shard give [`finish_basin_stability`] the result of
/// [`basin_stability`], bit for bit.
///
/// # Errors
/// As [`basin_stability`].
pub fn basin_stability_shard<S, P, const N: usize>(
    sys: &S,
    states: &P,
    extra: &[[f64; N]],
    opts: &BasinOptions,
    shard: Shard,
    ctl: &Control<'_>,
) -> Result<StabilityShard<N>, AnalysisError>
where
    S: OdeSystem<N> + Sync + ?Sized,
    P: InitialStates<N> + ?Sized,
{
    let d = discover(sys, states, extra, opts, ctl)?;
    let seeds = continuation_seeds(&d.registry.attractors);
    let outcomes = d.capture(states, opts, shard.range(states.len()), ctl)?;
    Ok(StabilityShard { outcomes, seeds })
}

/// [`basin_stability_shard`] with the capture pass on [`BASIN_LANES`]
/// SIMD lanes of `lanes` (every lane `sys`): the same outcomes bit for bit.
///
/// # Errors
/// As [`basin_stability`].
pub fn basin_stability_shard_lanes<S, LS, P, const N: usize>(
    sys: &S,
    lanes: &LS,
    states: &P,
    extra: &[[f64; N]],
    opts: &BasinOptions,
    shard: Shard,
    ctl: &Control<'_>,
) -> Result<StabilityShard<N>, AnalysisError>
where
    S: OdeSystem<N> + Sync + ?Sized,
    LS: LaneSystem<N, BASIN_LANES> + Sync + ?Sized,
    P: InitialStates<N> + ?Sized,
{
    let d = discover(sys, states, extra, opts, ctl)?;
    let seeds = continuation_seeds(&d.registry.attractors);
    let outcomes = d.capture_lanes(lanes, states, opts, shard.range(states.len()), ctl)?;
    Ok(StabilityShard { outcomes, seeds })
}

/// The result from the outcomes of every state (the shards of
/// [`basin_stability_shard`] concatenated in order).
///
/// # Errors
/// As [`basin_stability`]; [`AnalysisError::InvalidOption`] naming
/// `outcomes` if their number is not the set's, or a captured id is not a
/// discovered attractor's.
pub fn finish_basin_stability<S, P, const N: usize>(
    sys: &S,
    states: &P,
    extra: &[[f64; N]],
    opts: &BasinOptions,
    outcomes: Vec<BasinOutcome<N>>,
    ctl: &Control<'_>,
) -> Result<BasinStability<N>, AnalysisError>
where
    S: OdeSystem<N> + Sync + ?Sized,
    P: InitialStates<N> + ?Sized,
{
    let d = discover(sys, states, extra, opts, ctl)?;
    crate::basins::map::check_outcomes(&d, states.len(), &outcomes)?;
    Ok(stability_of(d.finish(states, opts, outcomes)))
}
