//! Two-parameter planes: over a grid of `(p_x, p_y)`, per point the largest
//! Lyapunov exponent λ1 with its batch-means error, the attractor class and
//! period by the [`ClassRule`](crate::ClassRule) of [`classify`](mod@crate::classify), and
//! the escape time where the run escapes.
//!
//! # Method
//! Each point is one run of the forced system `make(p_x, p_y)` from
//! `(t0, x0)` on the step grid of [`orbit_grid`] (`h = T/⌈T/dt⌉`, whole
//! periods), with the windows and indicators of
//! [`classified_orbit`](crate::classified_orbit): a transient by RK4
//! without tangent, then one tangent vector started from the seeded random
//! unit vector `align` time units before the recording window,
//! renormalised every `reorth_interval`; over the window the section at
//! every period (its period by [`detect_period`]), `samples_per_period`
//! samples per period of one component for the 0-1 test (computed only
//! when the section has no period), and λ1 with σ from `batches` batch
//! means. The evidence goes through `opts.rule`, so the class of a point
//! is what [`classified_orbit`](crate::classified_orbit) would say:
//! state, section, period, return distance, samples and K are bit for bit
//! its values, and λ1 and σ differ only by the order of the sum of the
//! same logarithms (a few ulps; tested).
//!
//! **Lanes.** The points run [`LANES`]-at-a-time on an [`Ensemble`] /
//! [`EnsembleTangent`](crate::EnsembleTangent), whose every lane is bit for bit the scalar
//! stepper: the points of a block are packed into groups of `L` that share
//! the step grid (the forcing period fixes `h`, so put a parameter that
//! changes ω on the y axis: the lanes run along x), and a group with fewer
//! than `L` points is padded with copies of its first point (computed,
//! then discarded). Everything read from a lane is read from that lane
//! alone, so **a point's result depends only on its inputs**, never on how
//! points were packed into lanes, which points share its block, the thread
//! count, or the shard it was computed in (tested bitwise).
//!
//! **Streaming.** [`plane_for_each`] hands the points of a range to a sink
//! in index order, a block at a time, so that a plane of any size runs in
//! bounded memory; [`plane_points`] collects them.
//!
//! **Order.** Index `i = iy · n_x + ix` ([`PlaneGrid::index`]): rows of
//! constant `p_y`, `p_x` increasing along a row, rows by increasing `p_y`.

use std::ops::{ControlFlow, Range};

use rayon::prelude::*;

use crate::base::control::{Cancelled, Control};
use crate::base::error::{require_finite, require_finite_state, AnalysisError};
use crate::base::random::random_orthonormal;
use crate::classify::classified_orbit::ClassifyOptions;
use crate::classify::rule::{AttractorClass, Evidence};
use crate::integrate::ensemble::lanes::LaneJacobian;
use crate::integrate::ensemble::options::EnsembleOptions;
use crate::integrate::ensemble::state::Ensemble;
use crate::orbits::grid::{orbit_grid, OrbitGrid};
use crate::orbits::period::detect_period;
use crate::spectrum::statistics::mean_and_error;
use crate::spectrum::zero_one::statistic::zero_one_test;
use crate::system::traits::Jacobian;

/// The lane count the planes are meant to run at (see
/// [`ensemble`](mod@crate::integrate::ensemble): `L = 8`, two 256-bit registers per
/// component, is the fastest under x86-64-v3).
pub const LANES: usize = 8;

/// Points per block of [`plane_for_each`]: computed in parallel, then
/// handed to the sink in order.
pub const BLOCK: usize = 1024;

/// One axis of a plane: `n` values of the parameter `name` from `min` to
/// `max`, as [`linspace`](crate::linspace) spaces them.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The parameter's name (the caller's: e.g. a parameter file's key).
    pub name: String,
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values, at least 1.
    pub n: usize,
}

impl Axis {
    /// An axis, checked: a non-empty name without `:`, finite `min` and
    /// `max`, `n ≥ 1`, `min < max` (or `min = max` with `n = 1`).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad part.
    pub fn new(name: &str, min: f64, max: f64, n: usize) -> Result<Axis, AnalysisError> {
        if name.is_empty() || name.contains(':') || name.trim() != name {
            return Err(AnalysisError::invalid(
                "axis.name",
                format!("`{name}`"),
                "a non-empty name without `:` or surrounding spaces",
            ));
        }
        require_finite("axis.min", min)?;
        require_finite("axis.max", max)?;
        if n == 0 {
            return Err(AnalysisError::invalid("axis.n", 0, ">= 1"));
        }
        if !(min < max || (min == max && n == 1)) {
            return Err(AnalysisError::invalid(
                "axis.max",
                max,
                "> axis.min (or equal to it with n = 1)",
            ));
        }
        Ok(Axis {
            name: name.to_string(),
            min,
            max,
            n,
        })
    }

    /// Parse `name:min:max:n` (e.g. `f:0:1:400`).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] (option `axis`) for text not of that
    /// form, or the errors of [`Axis::new`].
    pub fn parse(text: &str) -> Result<Axis, AnalysisError> {
        let bad = || {
            AnalysisError::invalid(
                "axis",
                format!("`{text}`"),
                "name:min:max:n, e.g. f:0:1:400",
            )
        };
        let parts: Vec<&str> = text.split(':').collect();
        let [name, min, max, n] = parts[..] else {
            return Err(bad());
        };
        let num = |s: &str| s.trim().parse::<f64>().map_err(|_| bad());
        let n = n.trim().parse::<usize>().map_err(|_| bad())?;
        Axis::new(name.trim(), num(min)?, num(max)?, n)
    }

    /// Value `i` (`i < n`): `min + (max − min) i/(n − 1)`, exactly `max`
    /// at the end, as [`linspace`](crate::linspace).
    pub fn value(&self, i: usize) -> f64 {
        if self.n == 1 || i == 0 {
            self.min
        } else if i == self.n - 1 {
            self.max
        } else {
            self.min + (self.max - self.min) * i as f64 / (self.n - 1) as f64
        }
    }

    /// Every value.
    pub fn values(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.value(i)).collect()
    }

    /// The spacing of the values (0 for one value).
    pub fn step(&self) -> f64 {
        if self.n > 1 {
            (self.max - self.min) / (self.n - 1) as f64
        } else {
            0.0
        }
    }
}

impl std::fmt::Display for Axis {
    /// `name:min:max:n`, numbers in their shortest exact form (the text
    /// [`Axis::parse`] reads back to the same axis).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{:?}:{:?}:{}", self.name, self.min, self.max, self.n)
    }
}

/// The grid of a plane: `x.n × y.n` points.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneGrid {
    /// The x axis (along a row).
    pub x: Axis,
    /// The y axis (one row per value).
    pub y: Axis,
}

impl PlaneGrid {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.n * self.y.n
    }

    /// Whether it has no points (never, for checked axes).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of point `(ix, iy)`: `iy · n_x + ix`.
    pub fn index(&self, ix: usize, iy: usize) -> usize {
        iy * self.x.n + ix
    }

    /// `(ix, iy)` of index `i`.
    pub fn coords(&self, i: usize) -> (usize, usize) {
        (i % self.x.n, i / self.x.n)
    }

    /// `(p_x, p_y)` of index `i`.
    pub fn values(&self, i: usize) -> (f64, f64) {
        let (ix, iy) = self.coords(i);
        (self.x.value(ix), self.y.value(iy))
    }
}

/// What one point of a plane shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanePoint {
    /// Its index ([`PlaneGrid::index`]).
    pub index: usize,
    /// `p_x`.
    pub x: f64,
    /// `p_y`.
    pub y: f64,
    /// The evidence over the window (escape time, λ1, σ, K, period, return
    /// distance).
    pub evidence: Evidence,
    /// The evidence with the window halved (λ1 and σ from the first half
    /// of the batches, K from the first half of the samples), as
    /// [`ClassifiedOrbit::halved_evidence`](crate::ClassifiedOrbit::halved_evidence).
    pub halved: Evidence,
    /// The class by the options' rule.
    pub class: AttractorClass,
}

impl PlanePoint {
    /// λ1, if the run did not escape and the vector did not break down.
    pub fn lambda1(&self) -> Option<f64> {
        self.evidence.lambda1
    }

    /// The error of λ1.
    pub fn sigma(&self) -> Option<f64> {
        self.evidence.sigma
    }

    /// The period, for a periodic class.
    pub fn period(&self) -> Option<usize> {
        self.class.period()
    }

    /// The escape time, for an escaped run.
    pub fn escape_time(&self) -> Option<f64> {
        self.evidence.escape_time
    }
}

/// Check everything a plane needs before any integration: the options, `t0`
/// and `x0`, and that the system of every point of `range` is forced (a
/// section needs a period).
///
/// # Errors
/// [`AnalysisError::InvalidOption`] naming the option, or
/// `forcing_period` for a point without one (or a range past the grid's
/// end, option `range`).
pub fn validate_plane<S, F, const N: usize>(
    grid: &PlaneGrid,
    range: &Range<usize>,
    make: &F,
    t0: f64,
    x0: &[f64; N],
    opts: &ClassifyOptions,
) -> Result<(), AnalysisError>
where
    S: Jacobian<N>,
    F: Fn(f64, f64) -> S,
{
    opts.validate(N)?;
    require_finite("t0", t0)?;
    require_finite_state(x0)?;
    if range.end > grid.len() || range.start > range.end {
        return Err(AnalysisError::invalid(
            "range",
            format!("{}..{}", range.start, range.end),
            "inside 0..the number of points",
        ));
    }
    for i in range.clone() {
        let (px, py) = grid.values(i);
        point_grid(&make(px, py), opts)?;
    }
    Ok(())
}

fn point_grid<S: Jacobian<N>, const N: usize>(
    sys: &S,
    opts: &ClassifyOptions,
) -> Result<OrbitGrid, AnalysisError> {
    let g = orbit_grid(sys, &opts.orbit)?;
    if g.steps_per_period.is_none() {
        return Err(AnalysisError::invalid(
            "forcing_period",
            "none",
            "a forced system (a plane classifies on the stroboscopic section)",
        ));
    }
    Ok(g)
}

/// The points of `range` of the plane `grid`, computed as the
/// [module docs](mod@crate::sweeps::plane) say and handed to `sink` in index order
/// (a block of [`BLOCK`] at a time, each block in parallel on the current
/// rayon pool). `make(p_x, p_y)` is a point's system; `lanes` puts `L` of
/// them on SIMD lanes (e.g. a model's lane type, or
/// [`PerLane`](crate::PerLane) for any system). The sink stops the run by
/// returning [`ControlFlow::Break`].
///
/// # Errors
/// As [`validate_plane`] (checked for the whole range before anything is
/// integrated), and [`AnalysisError::Cancelled`] once `ctl`'s flag is set
/// (the points handed over so far are complete; progress ticks once per
/// point).
#[allow(clippy::too_many_arguments)]
pub fn plane_for_each<S, LS, F, G, const N: usize, const L: usize>(
    grid: &PlaneGrid,
    range: Range<usize>,
    make: F,
    lanes: G,
    t0: f64,
    x0: [f64; N],
    opts: &ClassifyOptions,
    ctl: &Control<'_>,
    mut sink: impl FnMut(PlanePoint) -> ControlFlow<()>,
) -> Result<(), AnalysisError>
where
    S: Jacobian<N>,
    LS: LaneJacobian<N, L>,
    F: Fn(f64, f64) -> S + Sync,
    G: Fn([S; L]) -> LS + Sync,
{
    validate_plane(grid, &range, &make, t0, &x0, opts)?;
    let mut start = range.start;
    while start < range.end {
        let end = (start + BLOCK).min(range.end);
        // groups of up to L consecutive points sharing a step grid
        let mut groups: Vec<(Vec<usize>, OrbitGrid)> = Vec::new();
        for i in start..end {
            let (px, py) = grid.values(i);
            let g = point_grid(&make(px, py), opts)?;
            match groups.last_mut() {
                Some((members, last)) if members.len() < L && *last == g => members.push(i),
                _ => groups.push((vec![i], g)),
            }
        }
        let results: Vec<Option<Vec<PlanePoint>>> = groups
            .par_iter()
            .map(|(members, g)| {
                if ctl.cancelled() {
                    return None;
                }
                let systems: [S; L] = std::array::from_fn(|l| {
                    let (px, py) = grid.values(members[l.min(members.len() - 1)]);
                    make(px, py)
                });
                let r = run_group::<LS, N, L>(lanes(systems), *g, t0, x0, opts);
                let points = members
                    .iter()
                    .zip(r)
                    .map(|(&i, (evidence, halved))| {
                        ctl.tick();
                        let (x, y) = grid.values(i);
                        PlanePoint {
                            index: i,
                            x,
                            y,
                            evidence,
                            halved,
                            class: opts.rule.classify(&evidence),
                        }
                    })
                    .collect();
                Some(points)
            })
            .collect();
        for group in results {
            let Some(points) = group else {
                return Err(AnalysisError::Cancelled(Cancelled));
            };
            for p in points {
                if sink(p).is_break() {
                    return Ok(());
                }
            }
        }
        start = end;
    }
    Ok(())
}

/// [`plane_for_each`] collected: the points of `range` in index order.
///
/// # Errors
/// As [`plane_for_each`].
#[allow(clippy::too_many_arguments)]
pub fn plane_points<S, LS, F, G, const N: usize, const L: usize>(
    grid: &PlaneGrid,
    range: Range<usize>,
    make: F,
    lanes: G,
    t0: f64,
    x0: [f64; N],
    opts: &ClassifyOptions,
    ctl: &Control<'_>,
) -> Result<Vec<PlanePoint>, AnalysisError>
where
    S: Jacobian<N>,
    LS: LaneJacobian<N, L>,
    F: Fn(f64, f64) -> S + Sync,
    G: Fn([S; L]) -> LS + Sync,
{
    let mut out = Vec::with_capacity(range.len());
    plane_for_each::<S, LS, F, G, N, L>(grid, range, make, lanes, t0, x0, opts, ctl, |p| {
        out.push(p);
        ControlFlow::Continue(())
    })?;
    Ok(out)
}

/// One group of `L` lanes on the common grid `g`: the evidence (whole
/// window, halved window) of every lane, each from its own lane only.
fn run_group<LS: LaneJacobian<N, L>, const N: usize, const L: usize>(
    sys: LS,
    g: OrbitGrid,
    t0: f64,
    x0: [f64; N],
    opts: &ClassifyOptions,
) -> [(Evidence, Evidence); L] {
    let h = g.h;
    let m = g.steps_per_period.expect("a forced grid");
    let window = g.record_time();
    let eo = EnsembleOptions {
        dt: h,
        escape: opts.orbit.escape,
        renorm_interval: opts.reorth_interval,
    };
    let reorth = eo.renorm_steps();
    let align = ((opts.align / h).round() as u64).min(g.transient_steps);
    // options and inputs were validated: these cannot fail
    let mut e = Ensemble::new(sys, [t0; L], [x0; L], &eo).expect("validated options");
    e.run(g.transient_steps - align);
    let basis = random_orthonormal::<N>(opts.seed);
    let v0: [f64; N] = std::array::from_fn(|i| basis[i][0]);
    let mut et = e
        .with_tangent([v0; L], opts.reorth_interval)
        .expect("validated options");
    et.run(align);
    et.renormalise();
    // a breakdown while aligning counts, as in `classified_orbit`
    let broke_align: [bool; L] = {
        let l1 = et.lambda1();
        std::array::from_fn(|l| align > 0 && et.escape(l).is_none() && l1[l].is_none())
    };
    et.reset_growth();

    let record = g.record_steps;
    let batches = opts.batches as u64;
    // the step of the last renormalisation of each batch (the batch of a
    // renormalisation at step d is ⌊(d − 1) B / record⌋, as in
    // `classified_orbit`)
    let mut ends: Vec<u64> = Vec::with_capacity(opts.batches);
    let mut last_batch = u64::MAX;
    let mut d = reorth.min(record);
    loop {
        let b = ((d - 1) * batches) / record;
        if b == last_batch {
            *ends.last_mut().expect("a batch") = d;
        } else {
            ends.push(d);
            last_batch = b;
        }
        if d == record {
            break;
        }
        d = (d + reorth).min(record);
    }
    let spacing = (m / opts.samples_per_period).max(1);
    let c = opts.zero_one_component;

    let mut sections: [Vec<[f64; N]>; L] = std::array::from_fn(|l| {
        let mut s = Vec::with_capacity((record / m) as usize + 1);
        if let Some(x) = et.lane_state(l) {
            s.push(x);
        }
        s
    });
    let mut samples: [Vec<f64>; L] =
        std::array::from_fn(|_| Vec::with_capacity((record / spacing) as usize + 1));
    let mut means: [Vec<f64>; L] = std::array::from_fn(|_| Vec::with_capacity(opts.batches));
    let (mut prev_log, mut prev_end) = ([0.0; L], 0u64);
    let (mut next_sec, mut next_smp, mut bi) = (m, spacing, 0usize);
    let mut done = 0u64;
    while done < record && et.active() > 0 {
        let next = next_sec.min(next_smp).min(ends[bi]).min(record);
        et.run(next - done);
        done = next;
        if done == record && record % reorth != 0 {
            et.renormalise();
        }
        if done == next_sec {
            for (l, s) in sections.iter_mut().enumerate() {
                if et.escape(l).is_none() {
                    s.push(et.lane_state(l).expect("a lane"));
                }
            }
            next_sec += m;
        }
        if done == next_smp {
            let x = et.states();
            for (l, s) in samples.iter_mut().enumerate() {
                s.push(x[c][l]);
            }
            next_smp += spacing;
        }
        if done == ends[bi] {
            let lg = et.log_growth();
            let n = (done - prev_end) as f64 * h;
            for (l, mb) in means.iter_mut().enumerate() {
                mb.push((lg[l] - prev_log[l]) / n);
            }
            prev_log = lg;
            prev_end = done;
            bi = (bi + 1).min(ends.len() - 1);
        }
    }
    let total = et.log_growth();
    let l1 = et.lambda1();
    std::array::from_fn(|l| {
        if let Some(esc) = et.escape(l) {
            let ev = Evidence {
                window,
                escape_time: Some(esc.t),
                lambda1: None,
                sigma: None,
                k: None,
                period: None,
                return_distance: None,
                forced: true,
                stationary: false,
            };
            return (
                ev,
                Evidence {
                    window: window / 2.0,
                    ..ev
                },
            );
        }
        let broke = broke_align[l] || l1[l].is_none();
        let (period, return_distance) =
            detect_period(&sections[l], opts.orbit.max_period, opts.orbit.period_tol);
        let k_of = |s: &[f64]| {
            period
                .is_none()
                .then(|| zero_one_test(s, &opts.zero_one).ok().map(|z| z.k))
                .flatten()
        };
        let s = &samples[l];
        let (k, k_half) = (k_of(s), k_of(&s[..s.len() / 2]));
        let b = &means[l];
        let (lambda1, sigma) = if broke {
            (None, None)
        } else {
            (Some(total[l] / window), Some(mean_and_error(b).1))
        };
        let ev = Evidence {
            window,
            escape_time: None,
            lambda1,
            sigma,
            k,
            period,
            return_distance,
            forced: true,
            stationary: false,
        };
        let half = &b[..(b.len() / 2).max(1)];
        let (hv, hs) = mean_and_error(half);
        let halved = Evidence {
            window: if lambda1.is_some() {
                window * half.len() as f64 / b.len() as f64
            } else {
                window / 2.0
            },
            lambda1: lambda1.map(|_| hv),
            sigma: sigma.map(|_| hs),
            k: k_half,
            ..ev
        };
        (ev, halved)
    })
}
