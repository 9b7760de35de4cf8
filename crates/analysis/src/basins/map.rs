//! Basins of attraction on a slice of initial states: which attractor each
//! initial state reaches, or when it escapes, or that its run ended
//! undecided.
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
//!    ([`EscapeBound`](crate::EscapeBound), with its time), or `max_periods` pass.
//! 3. **Late points: an attractor only with a certificate.** A point still
//!    uncaptured is judged by its *tail*, its last `record_periods`
//!    section points. The tail is **recurrent** when it revisits its cells
//!    (saturated, as in step 1: four visits per cell on average) *and* has
//!    settled (its last half lies on its first: at least ½ of the cells of
//!    its last half are within one cell of those of its first half, the ½
//!    of step 1). A recurrent tail is evidence of an attractor: after the
//!    pass these tails are merged, in grid order, by the rule of step 1,
//!    joining a known attractor or founding a *late* one (new ids after
//!    the discovered ones), and each such point gets the id of its set. A
//!    tail that is not recurrent (a slow transient, still winding in or
//!    drifting; or a set too fine for the cells) founds nothing: the point
//!    is [`BasinPoint::Undecided`](crate::BasinPoint::Undecided) at the end of its run,
//!    `t0 + max_periods · T` ([`UndecidedReason::NotRecurrent`](crate::UndecidedReason::NotRecurrent)), an outcome
//!    of its own, neither an attractor's nor an escape. Every attractor
//!    comes from discovery or from a recurrent tail, so a slow transient
//!    reports *undecided*, not an extra attractor; a longer `max_periods`
//!    decides more points.
//! 4. **Features** (only with [`BasinOptions::features`]). A sample that
//!    is not recurrent is matched by its *feature vector* instead: the
//!    mean and the standard deviation of each state component over its
//!    section points. In discovery (seed order) such a sample joins the
//!    first feature attractor, lowest id first, whose founding vector is
//!    within [`FeatureMatching::tolerance`](crate::FeatureMatching::tolerance)
//!    in every feature, or founds a new one. A late point's tail that is
//!    not recurrent joins the first discovered feature attractor within
//!    the tolerance in the same way, but founds none: with no match it is
//!    undecided ([`UndecidedReason::NoFeatureMatch`](crate::UndecidedReason::NoFeatureMatch)).
//!    Feature attractors capture nothing in step 2 (their cells are not a
//!    support), so their points run to `max_periods`. This is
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
//! point's recurrent tail, or its features, or that it is undecided);
//! [`finish_basins`] takes the outcomes of all points, runs discovery
//! again and does the late merge in grid order. Any sharding gives the map of [`basins`] bit for bit.
//!
//! # Limits
//! Occupancy matching needs samples that revisit their cells. A chaotic
//! attractor of high dimension does not: on the fuel-slosh model's
//! two-well reading at Table 1 (4-D state, Kaplan–Yorke dimension ≈ 3.5),
//! a 1000-point sample occupies ~1000 distinct cells even at side 0.2, so
//! without feature matching its seeds' samples are so many "attractors"
//! and most points run to `max_periods` and end undecided. Feature
//! matching groups such samples, but it separates attractors only as far
//! as their means and spreads differ by more than the tolerance, and it
//! costs every such point a full run; two chaotic sets with the same
//! statistics would be taken for one.
//!
//! Each attractor is described by its cells and a sample of its section
//! points; classify it with [`classified_orbit`](crate::classified_orbit)
//! from one of them. See [`crate::basins::measures`] for basin fractions,
//! basin entropy, the uncertainty exponent and integrity measures.

use crate::basins::attractor::{BASIN_LANES, BasinMap};
use crate::basins::capture::{BasinOutcome, Finished, discover};
use crate::basins::options::BasinOptions;
use crate::basins::slice::Slice;

use crate::base::control::Control;
use crate::base::error::AnalysisError;
use crate::integrate::ensemble::lanes::LaneSystem;
use crate::system::traits::OdeSystem;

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
    let d = discover(sys, slice, &[], opts, ctl)?;
    let outcomes = d.capture(slice, opts, 0..slice.len(), ctl)?;
    Ok(map_of(slice, d.finish(slice, opts, outcomes)))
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
    let d = discover(sys, slice, &[], opts, ctl)?;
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
    let d = discover(sys, slice, &[], opts, ctl)?;
    check_outcomes(&d, slice.len(), &outcomes)?;
    Ok(map_of(slice, d.finish(slice, opts, outcomes)))
}

/// [`basins`] with the capture pass on SIMD lanes: the points run
/// [`BASIN_LANES`] at a time on an [`Ensemble`](crate::Ensemble) of `lanes`, which must be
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
    let d = discover(sys, slice, &[], opts, ctl)?;
    let outcomes = d.capture_lanes(lanes, slice, opts, 0..slice.len(), ctl)?;
    Ok(map_of(slice, d.finish(slice, opts, outcomes)))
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
    let d = discover(sys, slice, &[], opts, ctl)?;
    d.capture_lanes(lanes, slice, opts, shard.range(slice.len()), ctl)
}

fn map_of<const N: usize>(slice: &Slice<N>, f: Finished<N>) -> BasinMap<N> {
    BasinMap {
        slice: *slice,
        period: f.period,
        steps_per_period: f.steps_per_period,
        attractors: f.attractors,
        points: f.points,
    }
}

/// The outcomes of a finish: one per state, every captured id discovered.
pub(crate) fn check_outcomes<S: ?Sized, const N: usize>(
    d: &crate::basins::capture::Discovery<'_, S, N>,
    len: usize,
    outcomes: &[BasinOutcome<N>],
) -> Result<(), AnalysisError> {
    if outcomes.len() != len {
        return Err(AnalysisError::invalid(
            "outcomes",
            outcomes.len(),
            "one per initial state",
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
    Ok(())
}
