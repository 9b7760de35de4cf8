//! The passes of a basin map: the section map, the discovery of attractors
//! from seed points, and the capture of every point by recurrence.

use crate::basins::attractor::{Attractor, BASIN_LANES, BasinPoint, Cell, UndecidedReason};
use crate::basins::cells::{cell_of, features, neighbours, recurrent};
use crate::basins::initial_states::InitialStates;
use crate::basins::options::BasinOptions;
use crate::basins::registry::Registry;
use std::collections::{HashMap, HashSet};

use crate::base::control::Control;
use crate::base::error::{AnalysisError, require_positive};
use crate::base::sweep::sweep;
use crate::integrate::ensemble::lanes::LaneSystem;
use crate::integrate::ensemble::options::EnsembleOptions;
use crate::integrate::ensemble::state::Ensemble;
use crate::integrate::escape::EscapeBound;
use crate::integrate::rk4::Rk4Stepper;
use crate::integrate::stepper::Stepper;
use crate::system::traits::OdeSystem;

/// The section map: `steps` RK4 steps from `(t, x)`.
pub(crate) struct Strobe<'s, S: ?Sized> {
    pub(crate) sys: &'s S,
    pub(crate) h: f64,
    pub(crate) steps: u64,
    pub(crate) escape: EscapeBound,
}

impl<S: ?Sized> Strobe<'_, S> {
    /// Follow `x0` from `t0` for at most `periods`, calling `visit(k, x)` at
    /// each section point `k = 1, 2, …`; `visit` returns `Some(done)` to
    /// stop. The state of the stepper is the orbit diagrams' (one stepper
    /// for the whole run).
    pub(crate) fn follow<const N: usize, T>(
        &self,
        t0: f64,
        x0: [f64; N],
        periods: u64,
        mut visit: impl FnMut(u64, f64, &[f64; N]) -> Option<T>,
    ) -> Result<Option<T>, f64>
    where
        S: OdeSystem<N>,
    {
        if self.escape.check(&x0).is_some() {
            return Err(t0);
        }
        let mut st = Rk4Stepper::new(self.sys, t0, x0, self.h);
        for k in 1..=periods {
            for _ in 0..self.steps {
                if let Err(e) = self.escape.step(&mut st) {
                    return Err(e.t);
                }
            }
            if let Some(done) = visit(k, st.t(), st.state()) {
                return Ok(Some(done));
            }
        }
        Ok(None)
    }
}

/// The last `n` section points of a run (a ring kept in order).
pub(crate) struct Tail<const N: usize> {
    pub(crate) n: usize,
    pub(crate) buf: Vec<[f64; N]>,
    pub(crate) next: usize,
}

impl<const N: usize> Tail<N> {
    pub(crate) fn new(n: u64) -> Self {
        Self {
            n: n as usize,
            buf: Vec::with_capacity(n as usize),
            next: 0,
        }
    }
    pub(crate) fn push(&mut self, x: [f64; N]) {
        if self.buf.len() < self.n {
            self.buf.push(x);
        } else {
            self.buf[self.next] = x;
        }
        self.next = (self.next + 1) % self.n;
    }
    pub(crate) fn into_ordered(mut self) -> Vec<[f64; N]> {
        if self.buf.len() == self.n {
            self.buf.rotate_left(self.next);
        }
        self.buf
    }
}

/// What the capture pass gave one point: the input of the final pass
/// ([`finish_basins`](crate::finish_basins)), and what a shard ([`basin_shard`](crate::basin_shard)) holds.
#[derive(Debug, Clone, PartialEq)]
pub enum BasinOutcome<const N: usize> {
    /// Captured by a discovered attractor at `t` (the streak's start).
    Captured {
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
    /// Not captured, its tail recurrent: its last `record_periods`
    /// section points, to be merged by cells (joining a known attractor or
    /// founding a late one).
    Free {
        /// The section points, in order.
        tail: Vec<[f64; N]>,
    },
    /// Not captured, not recurrent, with [`FeatureMatching`](crate::FeatureMatching) on: its
    /// feature vector ([`features`] of its tail), to be matched to a
    /// discovered feature attractor (or undecided).
    Featured {
        /// Means then standard deviations of the components.
        features: Vec<f64>,
    },
    /// Not captured, not recurrent, feature matching off: undecided
    /// ([`UndecidedReason::NotRecurrent`]).
    Undecided,
}

/// The attractors of the discovery pass and the cell lookup built from
/// them: the same for every shard.
pub(crate) struct Discovery<'s, S: ?Sized, const N: usize> {
    pub(crate) strobe: Strobe<'s, S>,
    pub(crate) period: f64,
    pub(crate) registry: Registry<N>,
    pub(crate) lookup: HashMap<Cell<N>, Option<usize>>,
}

/// Step 1: the attractors of the seeds. The states `extra` (e.g. the
/// attractors of a neighbouring parameter value, started at `points.t0()`)
/// are run first, then round 0 of `points`' seeds, then finer rounds while
/// every seed escapes; the samples are merged in that order.
pub(crate) fn discover<'s, S, P, const N: usize>(
    sys: &'s S,
    points: &P,
    extra: &[[f64; N]],
    opts: &BasinOptions,
    ctl: &Control<'_>,
) -> Result<Discovery<'s, S, N>, AnalysisError>
where
    S: OdeSystem<N> + Sync + ?Sized,
    P: InitialStates<N> + ?Sized,
{
    opts.validate()?;
    points.validate()?;
    if let Some(bad) = extra.iter().flatten().find(|v| !v.is_finite()) {
        return Err(AnalysisError::invalid("extra seeds", bad, "finite"));
    }
    let period = match opts.period.or_else(|| sys.forcing_period()) {
        Some(t) => {
            require_positive("forcing_period", t)?;
            t
        }
        None => {
            return Err(AnalysisError::invalid(
                "period",
                "None",
                "a section period (the system has no forcing period)",
            ));
        }
    };
    let steps = ((period / opts.dt * (1.0 - 1e-12)).ceil() as u64).max(1);
    let strobe = Strobe {
        sys,
        h: period / steps as f64,
        steps,
        escape: opts.escape,
    };
    let quiet = Control {
        cancel: ctl.cancel,
        on_progress: None,
    };
    let t0 = points.t0();
    let run = |seeds: &[[f64; N]]| {
        sweep(
            seeds,
            |_, x0| {
                let mut tail = Tail::new(opts.record_periods);
                let skip = opts.discovery_periods - opts.record_periods;
                match strobe.follow(t0, x0, opts.discovery_periods, |k, _, x| {
                    if k > skip {
                        tail.push(*x);
                    }
                    None::<()>
                }) {
                    Ok(_) => Some((x0, tail.into_ordered())),
                    Err(_) => None,
                }
            },
            &quiet,
        )
    };
    // the extra seeds, then round 0 of the seeds, then (while every seed
    // escapes) finer rounds, each running only the seeds not run before
    let mut done: HashSet<usize> = HashSet::new();
    let mut found = run(extra)?;
    for round in 0..=opts.discovery_rounds {
        let (seeds, all) = points.seeds(opts.seeds_per_axis, round);
        let seeds: Vec<[f64; N]> = seeds
            .into_iter()
            .filter(|k| done.insert(*k))
            .map(|k| points.state(k))
            .collect();
        found.extend(run(&seeds)?);
        if found.iter().any(Option::is_some) || all {
            break;
        }
    }
    let mut registry = Registry::new(opts.features);
    for (x0, points) in found.into_iter().flatten() {
        registry.merge_sample(points, x0, opts.cell, true);
    }
    // the cells of each attractor and their neighbours (a point converging
    // onto a cell face alternates between two cells); a cell next to two
    // attractors captures for neither
    let mut lookup: HashMap<Cell<N>, Option<usize>> = HashMap::new();
    for a in registry.attractors.iter().filter(|a| a.features.is_none()) {
        for c in &a.cells {
            for n in neighbours(c) {
                lookup
                    .entry(n)
                    .and_modify(|e| {
                        if *e != Some(a.id) {
                            *e = None;
                        }
                    })
                    .or_insert(Some(a.id));
            }
        }
    }
    Ok(Discovery {
        strobe,
        period,
        registry,
        lookup,
    })
}

impl<S: OdeSystem<N> + Sync + ?Sized, const N: usize> Discovery<'_, S, N> {
    /// Step 2 for the points `range` of the slice.
    pub(crate) fn capture<P: InitialStates<N> + ?Sized>(
        &self,
        points: &P,
        opts: &BasinOptions,
        range: std::ops::Range<usize>,
        ctl: &Control<'_>,
    ) -> Result<Vec<BasinOutcome<N>>, AnalysisError> {
        let indices: Vec<usize> = range.collect();
        sweep(
            &indices,
            |_, index| {
                let (t0, x0) = (points.t0(), points.state(index));
                let mut tail = Tail::new(opts.record_periods);
                let mut streak: Option<(usize, u64, f64)> = None; // id, length, start
                let mut t_prev = t0;
                let r = self.strobe.follow(t0, x0, opts.max_periods, |_, t, x| {
                    tail.push(*x);
                    let id = self.lookup.get(&cell_of(x, opts.cell)).copied().flatten();
                    streak = match (id, streak) {
                        (Some(id), Some((s, n, t_start))) if s == id => Some((id, n + 1, t_start)),
                        (Some(id), _) => Some((id, 1, t_prev)),
                        (None, _) => None,
                    };
                    t_prev = t;
                    match streak {
                        Some((id, n, t)) if n >= opts.capture => Some((id, t)),
                        _ => None,
                    }
                });
                match r {
                    Ok(Some((id, t))) => BasinOutcome::Captured { id, t },
                    Ok(None) => uncaptured(tail, opts),
                    Err(t) => BasinOutcome::Escaped { t },
                }
            },
            ctl,
        )
        .map_err(AnalysisError::from)
    }

    /// Step 2 for the points `range`, [`BASIN_LANES`] at a time on an
    /// [`Ensemble`] of `lanes` (every lane the system `self.strobe.sys`):
    /// each lane does what [`capture`](Self::capture) does for its point,
    /// bit for bit. A finished lane (captured or escaped) is left running
    /// until its group ends; the ensemble has no per-lane restart (its
    /// lanes share one step count, which fixes their times and phases).
    #[allow(clippy::needless_range_loop)] // five lane arrays indexed by lane
    pub(crate) fn capture_lanes<LS, P>(
        &self,
        lanes: &LS,
        points: &P,
        opts: &BasinOptions,
        range: std::ops::Range<usize>,
        ctl: &Control<'_>,
    ) -> Result<Vec<BasinOutcome<N>>, AnalysisError>
    where
        LS: LaneSystem<N, BASIN_LANES> + Sync + ?Sized,
        P: InitialStates<N> + ?Sized,
    {
        const L: usize = BASIN_LANES;
        let t0 = points.t0();
        let starts: Vec<usize> = range.clone().step_by(L).collect();
        let end = range.end;
        let eo = EnsembleOptions {
            dt: self.strobe.h,
            escape: self.strobe.escape,
            ..EnsembleOptions::default()
        };
        let groups = sweep(
            &starts,
            |_, start| {
                let k = (end - start).min(L);
                // a short group's spare lanes repeat its first point
                let x0: [[f64; N]; L] =
                    std::array::from_fn(|l| points.state(start + if l < k { l } else { 0 }));
                let mut e =
                    Ensemble::new(lanes, [t0; L], x0, &eo).expect("options validated by discover");
                let mut tails: [Tail<N>; L] =
                    std::array::from_fn(|_| Tail::new(opts.record_periods));
                let mut streaks: [Option<(usize, u64, f64)>; L] = [None; L];
                let mut t_prev = [t0; L];
                let mut done: [Option<BasinOutcome<N>>; L] = std::array::from_fn(|_| None);
                let mut open = k;
                for l in 0..k {
                    if let Some(esc) = e.escape(l) {
                        done[l] = Some(BasinOutcome::Escaped { t: esc.t });
                        open -= 1;
                    }
                }
                let mut period = 0;
                while open > 0 && period < opts.max_periods {
                    period += 1;
                    e.run(self.strobe.steps);
                    for l in 0..k {
                        if done[l].is_some() {
                            continue;
                        }
                        if let Some(esc) = e.escape(l) {
                            done[l] = Some(BasinOutcome::Escaped { t: esc.t });
                            open -= 1;
                            continue;
                        }
                        let t = e.lane_t(l).expect("a lane");
                        let x = e.lane_state(l).expect("a lane");
                        tails[l].push(x);
                        let id = self.lookup.get(&cell_of(&x, opts.cell)).copied().flatten();
                        streaks[l] = match (id, streaks[l]) {
                            (Some(id), Some((s, n, t_start))) if s == id => {
                                Some((id, n + 1, t_start))
                            }
                            (Some(id), _) => Some((id, 1, t_prev[l])),
                            (None, _) => None,
                        };
                        t_prev[l] = t;
                        if let Some((id, n, t)) = streaks[l] {
                            if n >= opts.capture {
                                done[l] = Some(BasinOutcome::Captured { id, t });
                                open -= 1;
                            }
                        }
                    }
                }
                for _ in 1..k {
                    ctl.tick();
                }
                done.into_iter()
                    .zip(tails)
                    .take(k)
                    .map(|(d, tail)| d.unwrap_or_else(|| uncaptured(tail, opts)))
                    .collect::<Vec<_>>()
            },
            ctl,
        )?;
        Ok(groups.into_iter().flatten().collect())
    }

    /// Step 3: the late points, in grid order: recurrent tails merged by
    /// cells, feature vectors matched to the discovered feature
    /// attractors, the rest undecided.
    pub(crate) fn finish<P: InitialStates<N> + ?Sized>(
        mut self,
        states: &P,
        opts: &BasinOptions,
        outcomes: Vec<BasinOutcome<N>>,
    ) -> Finished<N> {
        let t_end = states.t0() + opts.max_periods as f64 * self.period;
        let undecided = |reason| BasinPoint::Undecided { t: t_end, reason };
        let mut points = Vec::with_capacity(outcomes.len());
        for (index, o) in outcomes.into_iter().enumerate() {
            let x0 = states.state(index);
            points.push(match o {
                BasinOutcome::Captured { id, t } => BasinPoint::Attractor { id, t },
                BasinOutcome::Escaped { t } => BasinPoint::Escaped { t },
                BasinOutcome::Free { tail } => BasinPoint::Attractor {
                    id: self.registry.merge_cells(tail, x0, opts.cell, false),
                    t: t_end,
                },
                BasinOutcome::Featured { features } => {
                    match self.registry.find_features(&features) {
                        Some(id) => BasinPoint::Attractor { id, t: t_end },
                        None => undecided(UndecidedReason::NoFeatureMatch),
                    }
                }
                BasinOutcome::Undecided => undecided(UndecidedReason::NotRecurrent),
            });
        }
        Finished {
            period: self.period,
            steps_per_period: self.strobe.steps,
            attractors: self.registry.attractors,
            points,
        }
    }
}

/// What the passes give any set of initial states: the attractors and
/// each state's outcome (a [`BasinMap`](crate::BasinMap) without its slice).
pub(crate) struct Finished<const N: usize> {
    pub(crate) period: f64,
    pub(crate) steps_per_period: u64,
    pub(crate) attractors: Vec<Attractor<N>>,
    pub(crate) points: Vec<BasinPoint>,
}

/// The outcome of a point not captured in `max_periods`: its tail if it is
/// recurrent ([`recurrent`]: a certificate that it is on an attractor);
/// else its features if feature matching is on; else undecided.
pub(crate) fn uncaptured<const N: usize>(tail: Tail<N>, opts: &BasinOptions) -> BasinOutcome<N> {
    let tail = tail.into_ordered();
    if recurrent(&tail, opts.cell) {
        BasinOutcome::Free { tail }
    } else if opts.features.is_some() {
        BasinOutcome::Featured {
            features: features(&tail),
        }
    } else {
        BasinOutcome::Undecided
    }
}
