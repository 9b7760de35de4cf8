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
//! every period (its period by [`detect_period`](crate::detect_period)), `samples_per_period`
//! samples per period of one component for the 0-1 test (computed only
//! when the section has no period), and λ1 with σ from `batches` batch
//! means. The evidence goes through `opts.rule`, so the class of a point
//! is what [`classified_orbit`](crate::classified_orbit) would say:
//! state, section, period, return distance, samples and K are bit for bit
//! its values, and λ1 and σ differ only by the order of the sum of the
//! same logarithms (a few ulps; tested).
//!
//! **Lanes.** The points run [`LANES`]-at-a-time on an [`Ensemble`](crate::Ensemble) /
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
//! **Streaming.** [`Plane::for_each`] hands the points of a range to a sink
//! in index order, a block at a time, so that a plane of any size runs in
//! bounded memory; [`Plane::points`] collects them.
//!
//! # Example
//! The forced Duffing oscillator `x'' + 0.2 x' + x + x³ = F cos(ω t)` on a
//! small (F, ω) plane: weak forcing far from resonance gives a period-1
//! orbit, a sink.
//!
//! ```
//! use analysis::{
//!     AttractorClass, Axis, Control, Jacobian, OdeSystem, Plane, PlaneGrid, PlaneOptions,
//! };
//!
//! struct Duffing { f: f64, w: f64 }
//! impl OdeSystem<2> for Duffing {
//!     fn rhs(&self, t: f64, x: &[f64; 2]) -> [f64; 2] {
//!         [x[1], -0.2 * x[1] - x[0] - x[0].powi(3) + self.f * (self.w * t).cos()]
//!     }
//!     fn forcing_period(&self) -> Option<f64> { Some(std::f64::consts::TAU / self.w) }
//! }
//! impl Jacobian<2> for Duffing {
//!     fn jacobian(&self, _t: f64, x: &[f64; 2]) -> [[f64; 2]; 2] {
//!         [[0.0, 1.0], [-1.0 - 3.0 * x[0] * x[0], -0.2]]
//!     }
//! }
//!
//! let grid = PlaneGrid {
//!     x: Axis::new("F", 0.01, 0.02, 2).unwrap(),
//!     y: Axis::new("omega", 2.5, 3.0, 2).unwrap(),
//! };
//! let mut opts = PlaneOptions::<2>::default();
//! opts.certify.classify.orbit.transient = 100.0;
//! opts.certify.classify.orbit.record = 50.0;
//! // the scalar systems on lanes by `PerLane`, eight at a time
//! let plane = Plane::new(&grid, |f, w| Duffing { f, w });
//! let points = plane.points(0..grid.len(), &opts, &Control::default()).unwrap();
//! assert_eq!(points.len(), 4);
//! for p in &points {
//!     assert_eq!(p.class, AttractorClass::Periodic { period: 1 });
//!     assert_eq!(p.class_period(), Some(1));
//! }
//! ```
//!
//! **Order.** Index `i = iy · n_x + ix` ([`PlaneGrid::index`]): rows of
//! constant `p_y`, `p_x` increasing along a row, rows by increasing `p_y`.

use std::ops::{ControlFlow, Range};

use rayon::prelude::*;

use crate::base::control::{Cancelled, Control};
use crate::base::error::{AnalysisError, require_finite, require_finite_state};
use crate::certify::certified_class::CertifiedClass;
use crate::certify::certified_orbit::{RunRecord, certify_record, round_options};
use crate::certify::decide::Facts;
use crate::certify::options::CertifyOptions;
use crate::classify::classified_orbit::ClassifyOptions;
use crate::classify::rule::{AttractorClass, Evidence};
use crate::integrate::ensemble::lanes::{LaneJacobian, PerLane};
use crate::orbits::grid::{OrbitGrid, orbit_grid};
use crate::sweeps::plane_grid::PlaneGrid;
use crate::sweeps::plane_group::{LaneRun, run_group};
use crate::system::traits::Jacobian;

/// The lane count the planes are meant to run at (see
/// [`ensemble`](mod@crate::integrate::ensemble): `L = 8`, two 256-bit registers per
/// component, is the fastest under x86-64-v3).
pub const LANES: usize = 8;

/// Points per block of [`Plane::for_each`]: computed in parallel, then
/// handed to the sink in order.
pub const BLOCK: usize = 1024;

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
    /// The certified class as an [`AttractorClass`]
    /// ([`CertifiedClass::attractor_class`]).
    pub class: AttractorClass,
    /// The certified class with its certificate.
    pub certified: CertifiedClass,
    /// What certification established: the class is
    /// [`decide`](crate::decide)`(&evidence, &facts, &rule)`, and another rule
    /// (or `halved`) re-reads it without integrating.
    pub facts: Facts,
    /// `c / T` of the last round's window: the smallest |λ1| it resolves.
    pub resolution: f64,
    /// Rounds run (the window doubled each round; 1 without
    /// `max_record`).
    pub rounds: usize,
    /// Time integrated over all rounds, transients included.
    pub integrated: f64,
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

    /// The period of the class, for a periodic class (the section may
    /// return with a period, [`Evidence::return_period`], while the class is
    /// not periodic: λ1 must agree).
    pub fn class_period(&self) -> Option<usize> {
        self.class.period()
    }

    /// The escape time, for an escaped run.
    pub fn escape_time(&self) -> Option<f64> {
        self.evidence.escape_time
    }
}

/// What every point of a plane starts from and how it is classified.
///
/// # Options
/// * `t0` — the start time of every run. Default `0`.
/// * `x0` — the initial state of every run. Default the origin.
/// * `certify` — the step, the first round's windows, the indicators, the
///   class rule, the certificates' options and the longest window
///   (`max_record`) of every point. Default [`CertifyOptions::default`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneOptions<const N: usize> {
    /// Start time of every run.
    pub t0: f64,
    /// Initial state of every run.
    pub x0: [f64; N],
    /// How every run is integrated, measured and certified.
    pub certify: CertifyOptions,
}

impl<const N: usize> Default for PlaneOptions<N> {
    fn default() -> Self {
        Self {
            t0: 0.0,
            x0: [0.0; N],
            certify: CertifyOptions::default(),
        }
    }
}

/// A two-parameter plane: its grid, the system of a point,
/// `make(p_x, p_y)`, and how `L` of those systems are put on SIMD lanes.
///
/// [`Plane::new`] takes any scalar systems and runs them lane by lane
/// through [`PerLane`] at the default [`LANES`]; [`Plane::with_lanes`]
/// swaps in a system's own lane type (e.g. a model's, with every parameter
/// a lane array) and lane count. The results are the same bits either way
/// (see the [module docs](self)).
#[derive(Debug, Clone, Copy)]
pub struct Plane<'g, F, G, const L: usize> {
    grid: &'g PlaneGrid,
    make: F,
    lanes: G,
}

impl<'g, S, F> Plane<'g, F, fn([S; LANES]) -> PerLane<S, LANES>, LANES>
where
    F: Fn(f64, f64) -> S,
{
    /// The plane of `make` over `grid`, its systems on [`PerLane`] lanes,
    /// [`LANES`] at a time.
    pub fn new(grid: &'g PlaneGrid, make: F) -> Self {
        Plane {
            grid,
            make,
            lanes: PerLane,
        }
    }
}

impl<'g, F, G, const L: usize> Plane<'g, F, G, L> {
    /// The same plane with its systems put on lanes by `lanes`, `L2` at a
    /// time (`L2` follows from the type of `lanes`' argument, `[S; L2]`).
    pub fn with_lanes<S, LS, G2, const L2: usize>(self, lanes: G2) -> Plane<'g, F, G2, L2>
    where
        F: Fn(f64, f64) -> S,
        G2: Fn([S; L2]) -> LS,
    {
        Plane {
            grid: self.grid,
            make: self.make,
            lanes,
        }
    }

    /// The grid.
    pub fn grid(&self) -> &PlaneGrid {
        self.grid
    }

    /// Check everything the points of `range` need before any
    /// integration: the options, `t0` and `x0`, and that the system of
    /// every point is forced (a section needs a period).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the option, or
    /// `forcing_period` for a point without one (or a range past the grid's
    /// end, option `range`).
    pub fn validate<S, const N: usize>(
        &self,
        range: &Range<usize>,
        opts: &PlaneOptions<N>,
    ) -> Result<(), AnalysisError>
    where
        S: Jacobian<N>,
        F: Fn(f64, f64) -> S,
    {
        opts.certify.validate(N)?;
        require_finite("t0", opts.t0)?;
        require_finite_state(&opts.x0)?;
        if range.end > self.grid.len() || range.start > range.end {
            return Err(AnalysisError::invalid(
                "range",
                format!("{}..{}", range.start, range.end),
                "inside 0..the number of points",
            ));
        }
        for i in range.clone() {
            let (px, py) = self.grid.values(i);
            point_grid(&(self.make)(px, py), &opts.certify.classify)?;
        }
        Ok(())
    }

    /// The points of `range`, computed as the [module docs](self) say and
    /// handed to `sink` in index order (a block of [`BLOCK`] at a time,
    /// each block in parallel on the current rayon pool). The sink stops
    /// the run by returning [`ControlFlow::Break`].
    ///
    /// # Errors
    /// As [`validate`](Self::validate) (checked for the whole range before
    /// anything is integrated), and [`AnalysisError::Cancelled`] once
    /// `ctl`'s flag is set (the points handed over so far are complete;
    /// progress ticks once per point).
    pub fn for_each<S, LS, const N: usize>(
        &self,
        range: Range<usize>,
        opts: &PlaneOptions<N>,
        ctl: &Control<'_>,
        mut sink: impl FnMut(PlanePoint) -> ControlFlow<()>,
    ) -> Result<(), AnalysisError>
    where
        S: Jacobian<N>,
        LS: LaneJacobian<N, L>,
        F: Fn(f64, f64) -> S + Sync,
        G: Fn([S; L]) -> LS + Sync,
    {
        self.validate(&range, opts)?;
        let mut start = range.start;
        while start < range.end {
            let end = (start + BLOCK).min(range.end);
            for p in self.block(start..end, opts, ctl)? {
                if sink(p).is_break() {
                    return Ok(());
                }
            }
            start = end;
        }
        Ok(())
    }

    /// The points of one block, in index order: round after round, the
    /// undecided points of the last round packed onto lanes again (see the
    /// [module docs](self)).
    fn block<S, LS, const N: usize>(
        &self,
        range: Range<usize>,
        opts: &PlaneOptions<N>,
        ctl: &Control<'_>,
    ) -> Result<Vec<PlanePoint>, AnalysisError>
    where
        S: Jacobian<N>,
        LS: LaneJacobian<N, L>,
        F: Fn(f64, f64) -> S + Sync,
        G: Fn([S; L]) -> LS + Sync,
    {
        let (grid, make) = (self.grid, &self.make);
        let mut first = opts.certify.classify;
        first.keep_section = true;
        let longest = opts.certify.max_record.unwrap_or(first.orbit.record);
        let mut done: Vec<Option<PlanePoint>> = vec![None; range.len()];
        // (index, start time, start state, time integrated so far)
        let mut pending: Vec<(usize, f64, [f64; N], f64)> =
            range.clone().map(|i| (i, opts.t0, opts.x0, 0.0)).collect();
        for round in 1.. {
            // groups of up to L consecutive pending points sharing a step
            // grid (and so this round's options and start time)
            let mut groups: Vec<(Vec<usize>, OrbitGrid, ClassifyOptions)> = Vec::new();
            for (j, &(i, ..)) in pending.iter().enumerate() {
                let (px, py) = grid.values(i);
                let sys = make(px, py);
                let Some(o) = round_options(&first, round, sys.forcing_period(), longest) else {
                    unreachable!("a point is pending only while its run may grow")
                };
                let g = point_grid(&sys, &o)?;
                match groups.last_mut() {
                    Some((members, last, _)) if members.len() < L && *last == g => members.push(j),
                    _ => groups.push((vec![j], g, o)),
                }
            }
            let results: Vec<Option<Vec<Finished<N>>>> = groups
                .par_iter()
                .map(|(members, g, o)| {
                    if ctl.cancelled() {
                        return None;
                    }
                    let at = |l: usize| pending[members[l.min(members.len() - 1)]];
                    let systems: [S; L] = std::array::from_fn(|l| {
                        let (px, py) = grid.values(at(l).0);
                        make(px, py)
                    });
                    let runs = run_group::<LS, N, L>(
                        (self.lanes)(systems),
                        *g,
                        std::array::from_fn(|l| at(l).1),
                        std::array::from_fn(|l| at(l).2),
                        o,
                    );
                    let span = g.run_time();
                    let mut out = Vec::with_capacity(members.len());
                    for (&j, run) in members.iter().zip(runs) {
                        let (i, t, _, integrated) = pending[j];
                        let (px, py) = grid.values(i);
                        let record = RunRecord {
                            t0: t,
                            t_end: t + span,
                            end: run.end,
                            section: &run.section,
                            evidence: &run.evidence,
                            h: g.h,
                        };
                        let certified = certify_record(&make(px, py), &record, &opts.certify, o)
                            .map(|(class, facts, _)| (class, facts));
                        out.push(Finished {
                            pending: j,
                            run,
                            certified,
                            t_end: t + span,
                            integrated: integrated + span,
                            resolution: o.rule.resolution / g.record_time(),
                        });
                    }
                    Some(out)
                })
                .collect();
            // whether an undecided point of this round may go on
            let may_grow = round_options(&first, round + 1, None, longest).is_some();
            let mut next = Vec::new();
            for group in results {
                let Some(finished) = group else {
                    return Err(AnalysisError::Cancelled(Cancelled));
                };
                for f in finished {
                    let (certified, facts) = f.certified?;
                    let (i, ..) = pending[f.pending];
                    let (px, py) = grid.values(i);
                    let grows = may_grow && matches!(certified, CertifiedClass::Undecided(_));
                    if grows {
                        next.push((i, f.t_end, f.run.end, f.integrated));
                        continue;
                    }
                    ctl.tick();
                    done[i - range.start] = Some(PlanePoint {
                        index: i,
                        x: px,
                        y: py,
                        evidence: f.run.evidence,
                        halved: f.run.halved,
                        class: certified.attractor_class(),
                        certified,
                        facts,
                        resolution: f.resolution,
                        rounds: round,
                        integrated: f.integrated,
                    });
                }
            }
            if next.is_empty() {
                break;
            }
            pending = next;
        }
        Ok(done
            .into_iter()
            .map(|p| p.expect("every point finished"))
            .collect())
    }

    /// [`for_each`](Self::for_each) collected: the points of `range` in
    /// index order.
    ///
    /// # Errors
    /// As [`for_each`](Self::for_each).
    pub fn points<S, LS, const N: usize>(
        &self,
        range: Range<usize>,
        opts: &PlaneOptions<N>,
        ctl: &Control<'_>,
    ) -> Result<Vec<PlanePoint>, AnalysisError>
    where
        S: Jacobian<N>,
        LS: LaneJacobian<N, L>,
        F: Fn(f64, f64) -> S + Sync,
        G: Fn([S; L]) -> LS + Sync,
    {
        let mut out = Vec::with_capacity(range.len());
        self.for_each(range, opts, ctl, |p| {
            out.push(p);
            ControlFlow::Continue(())
        })?;
        Ok(out)
    }
}

/// One point's run of one round, certified.
struct Finished<const N: usize> {
    /// Its place in the round's pending list.
    pending: usize,
    run: LaneRun<N>,
    certified: Result<(CertifiedClass, Facts), AnalysisError>,
    t_end: f64,
    integrated: f64,
    resolution: f64,
}

/// The step grid of one point's system, which must be forced.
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
