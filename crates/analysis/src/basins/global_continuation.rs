//! Global continuation of attractors: the attractors of a system and
//! their basin shares followed across a parameter, each matched to its
//! predecessor, with where it is born and where it dies.
//!
//! # Method
//! The idea of Attractors.jl's `global_continuation` with its
//! recurrences-based finder and seeding from the previous attractors
//! (Datseris, Luiz & Rossi 2023, *Global continuation of attractors*
//! (`AttractorSeedContinueMatch`), Chaos 33, 073151 and arXiv:2304.12786),
//! for forced systems on the stroboscopic map:
//!
//! 1. At each parameter value `p_k`, in order, the caller's `at(p_k, seeds)`
//!    computes the [`BasinStability`] of a fixed set of initial states
//!    (the same draws at every value) with discovery starting from
//!    `seeds`: the last section point of each attractor that discovery
//!    found at `p_{k−1}` ([`continuation_seeds`]; none at `p_0`). An
//!    attractor that persists is then found even when its basin is too
//!    small for the sample's own seeds. The attractors found late (from
//!    one state's own tail) are not seeds: they are found again from the
//!    same states, and leaving them out makes the seeds of `p_k` depend on
//!    discovery alone, so a shard of the states can follow every value
//!    without the others ([`global_continuation_shard`]).
//! 2. The attractors of `p_k` are matched to those of `p_{k−1}` by their
//!    distance ([`attractor_distance`]): for two attractors matched by
//!    occupancy cells (sets that revisit their cells, which a sample
//!    resolves), the symmetric Hausdorff distance
//!    `d(A, B) = max(max_a min_b |a − b|, max_b min_a |a − b|)` (Euclidean)
//!    between their section samples ([`section_distance`]); when either is
//!    matched by features (a chaotic set that does not revisit its cells:
//!    two samples of it differ by about its whole extent, so the Hausdorff
//!    distance cannot tell it from an orbit inside it), the largest
//!    difference of their samples' features (the mean and the standard
//!    deviation of each component, [`features`]), as
//!    Attractors.jl's featurizing continuation groups by features. Pairs are taken
//!    greedily, smallest distance first (ties: lower previous id, then
//!    lower new id), each attractor at most once, while the distance is at
//!    most [`MatchOptions::max_distance`]. A matched attractor keeps its
//!    predecessor's global id; an unmatched one gets the next new id (born
//!    at `p_k`); a predecessor left unmatched dies at `p_k` (last seen at
//!    `p_{k−1}`).
//!
//! **Shards.** [`global_continuation_shard`] follows one shard of the
//! states across every value (discovery in full, the capture of its own
//! states); [`global_continuation`] with `at` finishing each value from
//! the shards' outcomes concatenated in order
//! ([`finish_basin_stability`](crate::finish_basin_stability)) is then the
//! unsharded result, bit for bit.
//!
//! Escapes and undecided states are shares of their own at every value,
//! never an attractor. The result depends only on the values, the options
//! and what `at` returns; with [`basin_stability`](crate::basin_stability)
//! it is the same for any thread count.

use crate::base::control::Control;
use crate::base::error::AnalysisError;
use crate::basins::attractor::Attractor;
use crate::basins::capture::BasinOutcome;
use crate::basins::cells::features;
use crate::basins::stability::{BasinStability, StabilityShard, continuation_seeds};

/// Options of the matching of [`global_continuation`].
///
/// # Options
/// * `max_distance` — the largest section-set distance (state units) at
///   which an attractor is its predecessor. Default `f64::INFINITY`
///   (Attractors.jl's default: always match the closest, so an attractor
///   that moves far in one step is still followed; a finite value makes
///   a jump a death and a birth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatchOptions {
    /// Largest distance of a match.
    pub max_distance: f64,
}

impl Default for MatchOptions {
    fn default() -> Self {
        Self {
            max_distance: f64::INFINITY,
        }
    }
}

/// One parameter value of a [`GlobalContinuation`].
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalValue<const N: usize> {
    /// The parameter value.
    pub value: f64,
    /// The basin stability at it (attractors with their local ids).
    pub stability: BasinStability<N>,
    /// The global id of each local attractor.
    pub ids: Vec<usize>,
    /// Each local attractor's distance to its predecessor (`None`: born
    /// here).
    pub distances: Vec<Option<f64>>,
}

impl<const N: usize> GlobalValue<N> {
    /// The local index of global attractor `id` at this value.
    pub fn local(&self, id: usize) -> Option<usize> {
        self.ids.iter().position(|&g| g == id)
    }
}

/// Where a global attractor lives along the values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lifetime {
    /// Its global id.
    pub id: usize,
    /// Index of the first value it is found at.
    pub born: usize,
    /// Index of the last value it is found at.
    pub last: usize,
}

/// The attractors followed across the values.
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalContinuation<const N: usize> {
    /// Each value, in order.
    pub values: Vec<GlobalValue<N>>,
    /// Each global attractor, by id.
    pub lifetimes: Vec<Lifetime>,
}

fn check_values(values: &[f64]) -> Result<(), AnalysisError> {
    if values.is_empty() {
        return Err(AnalysisError::invalid("values", 0, "at least one value"));
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(AnalysisError::invalid("values", v, "finite"));
    }
    Ok(())
}

/// One shard of a [`global_continuation`]: `at(value, seeds)` is the
/// shard's part at one value ([`basin_stability_shard`](crate::basin_stability_shard)
/// or its lane form), whose seeds start the next value's discovery; each
/// value's outcomes go to `emit(k, outcomes)` as soon as they are
/// computed (so a caller writing them to a file holds one value at a
/// time). `ctl` is polled between values.
///
/// # Errors
/// As [`global_continuation`]; what `emit` returns.
pub fn global_continuation_shard<const N: usize>(
    values: &[f64],
    ctl: &Control<'_>,
    mut at: impl FnMut(f64, &[[f64; N]]) -> Result<StabilityShard<N>, AnalysisError>,
    mut emit: impl FnMut(usize, Vec<BasinOutcome<N>>) -> Result<(), AnalysisError>,
) -> Result<(), AnalysisError> {
    check_values(values)?;
    let mut seeds: Vec<[f64; N]> = Vec::new();
    for (k, &value) in values.iter().enumerate() {
        ctl.check()?;
        let part = at(value, &seeds)?;
        seeds = part.seeds;
        emit(k, part.outcomes)?;
    }
    Ok(())
}

/// The symmetric Hausdorff distance between two sets of section points
/// (Euclidean; infinite when one is empty).
pub fn section_distance<const N: usize>(a: &[[f64; N]], b: &[[f64; N]]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return f64::INFINITY;
    }
    let d2 = |p: &[f64; N], q: &[f64; N]| -> f64 {
        p.iter().zip(q).map(|(x, y)| (x - y) * (x - y)).sum()
    };
    let one_way = |a: &[[f64; N]], b: &[[f64; N]]| {
        a.iter()
            .map(|p| b.iter().map(|q| d2(p, q)).fold(f64::INFINITY, f64::min))
            .fold(0.0, f64::max)
    };
    one_way(a, b).max(one_way(b, a)).sqrt()
}

/// The matching distance of two attractors (step 2 of the [module
/// docs](self)): the Hausdorff distance of their samples when both are
/// matched by cells, else the largest difference of their samples'
/// features.
pub fn attractor_distance<const N: usize>(a: &Attractor<N>, b: &Attractor<N>) -> f64 {
    if a.features.is_none() && b.features.is_none() {
        return section_distance(&a.sample, &b.sample);
    }
    if a.sample.is_empty() || b.sample.is_empty() {
        return f64::INFINITY;
    }
    let (fa, fb) = (features(&a.sample), features(&b.sample));
    fa.iter()
        .zip(&fb)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Match `new` to `previous` (step 2 of the [module docs](self)): for each
/// new attractor, its predecessor's index in `previous` and their
/// distance, or `None`.
pub fn match_attractors<const N: usize>(
    previous: &[Attractor<N>],
    new: &[Attractor<N>],
    opts: &MatchOptions,
) -> Vec<Option<(usize, f64)>> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, a) in previous.iter().enumerate() {
        for (j, b) in new.iter().enumerate() {
            let d = attractor_distance(a, b);
            if d <= opts.max_distance {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut taken = vec![false; previous.len()];
    let mut out = vec![None; new.len()];
    for (d, i, j) in pairs {
        if !taken[i] && out[j].is_none() {
            taken[i] = true;
            out[j] = Some((i, d));
        }
    }
    out
}

/// The attractors of `at(value, seeds)` followed across `values` (see the
/// [module docs](self)). `at` computes the basin stability at one value
/// with discovery starting from `seeds` (e.g. [`basin_stability`](crate::basin_stability)
/// of the system at that value, or its lane form); `ctl` is polled
/// between values.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] naming `values` when there are none or
/// one is not finite, or `max_distance` when it is NaN or negative; what
/// `at` returns; [`AnalysisError::Cancelled`].
pub fn global_continuation<const N: usize>(
    values: &[f64],
    opts: &MatchOptions,
    ctl: &Control<'_>,
    mut at: impl FnMut(f64, &[[f64; N]]) -> Result<BasinStability<N>, AnalysisError>,
) -> Result<GlobalContinuation<N>, AnalysisError> {
    check_values(values)?;
    if opts.max_distance.is_nan() || opts.max_distance < 0.0 {
        return Err(AnalysisError::invalid(
            "max_distance",
            opts.max_distance,
            ">= 0 (infinite allowed)",
        ));
    }
    let mut out: Vec<GlobalValue<N>> = Vec::with_capacity(values.len());
    let mut lifetimes: Vec<Lifetime> = Vec::new();
    for (k, &value) in values.iter().enumerate() {
        ctl.check()?;
        let seeds: Vec<[f64; N]> = out.last().map_or_else(Vec::new, |prev| {
            continuation_seeds(&prev.stability.attractors)
        });
        let stability = at(value, &seeds)?;
        let matches = match out.last() {
            Some(prev) => match_attractors(&prev.stability.attractors, &stability.attractors, opts),
            None => vec![None; stability.attractors.len()],
        };
        let mut ids = Vec::with_capacity(matches.len());
        let mut distances = Vec::with_capacity(matches.len());
        for m in &matches {
            let id = match (m, out.last()) {
                (Some((i, _)), Some(prev)) => prev.ids[*i],
                _ => {
                    lifetimes.push(Lifetime {
                        id: lifetimes.len(),
                        born: k,
                        last: k,
                    });
                    lifetimes.len() - 1
                }
            };
            lifetimes[id].last = k;
            ids.push(id);
            distances.push(m.map(|(_, d)| d));
        }
        out.push(GlobalValue {
            value,
            stability,
            ids,
            distances,
        });
    }
    Ok(GlobalContinuation {
        values: out,
        lifetimes,
    })
}
