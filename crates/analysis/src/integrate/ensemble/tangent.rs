//! [`EnsembleTangent`]: `L` states and one tangent vector each, for λ1.

use crate::base::error::AnalysisError;
use crate::base::lane_ops;
use crate::integrate::ensemble::engine::{Hot, LaneCore, axpy_lanes, lane_accessors, run_by_clock};
use crate::integrate::ensemble::lanes::{LaneJacobian, LaneSystem, Lanes, per_lane, to_lanes};
use crate::integrate::ensemble::options::EnsembleOptions;
use crate::integrate::ensemble::state::Ensemble;
use crate::integrate::outcome::{Escape, Outcome};

/// The error for the first non-finite component of the tangent vectors.
pub(crate) fn require_finite_vectors<'a>(
    mut v0: impl Iterator<Item = &'a f64>,
) -> Result<(), AnalysisError> {
    match v0.find(|c| !c.is_finite()) {
        Some(bad) => Err(AnalysisError::invalid("v0", bad, "finite components")),
        None => Ok(()),
    }
}

impl<S: LaneSystem<N, L>, const N: usize, const L: usize> Ensemble<S, N, L> {
    /// Go on from here with tangent vector `v0[l]` in lane `l`, on the
    /// same step grid and phase clock, so that every lane's state goes on
    /// bit for bit as this ensemble's would (the lane form of the hand-off
    /// from [`Rk4Stepper`](crate::Rk4Stepper) to the one-vector stepper in
    /// [`classified_orbit`](crate::classified_orbit): a transient without
    /// tangent, then λ1; [`ScalarTangent::from_rk4`](crate::ScalarTangent::from_rk4) is its scalar
    /// counterpart). Frozen lanes stay frozen; the growth starts at zero.
    ///
    /// # Options
    /// * `renorm_interval` — time between renormalisations of the vectors,
    ///   as [`EnsembleOptions::renorm_interval`] (rounded to whole steps of
    ///   this ensemble).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] if `renorm_interval` is not finite
    /// and positive or a component of `v0` is not finite.
    pub fn with_tangent(
        self,
        v0: [[f64; N]; L],
        renorm_interval: f64,
    ) -> Result<EnsembleTangent<S, N, L>, AnalysisError>
    where
        S: LaneJacobian<N, L>,
    {
        let opts = EnsembleOptions {
            dt: self.core.h,
            escape: self.core.bound,
            renorm_interval,
        };
        opts.validate()?;
        require_finite_vectors(v0.iter().flatten())?;
        Ok(EnsembleTangent {
            sys: self.sys,
            core: self.core,
            v: to_lanes(&v0),
            frozen_v: to_lanes(&v0),
            renorm: opts.renorm_steps(),
            since: 0,
            growth: Growth::new(),
        })
    }
}

/// `L` trajectories of a [`LaneJacobian`] system, each with one tangent
/// vector, advanced together by fixed-step RK4: the largest Lyapunov
/// exponent of every lane at once. Each lane is bit for bit the
/// [`ScalarTangent`](crate::ScalarTangent) run of the same inputs (the one-vector stepper of
/// [`classified_orbit`](crate::classified_orbit)).
///
/// # Method
/// One RK4 step of the state (as [`Ensemble`]) and one RK4 step of the
/// tangent vector along the four stage states; every
/// [`EnsembleOptions::renorm_steps`] steps the vector of every active lane
/// is normalised and the logarithm of its length before is added to the
/// lane's [`log_growth`](EnsembleTangent::log_growth). A frozen lane keeps
/// its sum and its vector from its escape on.
#[derive(Debug, Clone)]
pub struct EnsembleTangent<S, const N: usize, const L: usize> {
    sys: S,
    core: LaneCore<N, L>,
    v: Lanes<N, L>,
    /// The vector of each frozen lane as it was frozen (what
    /// [`vectors`](Self::vectors) shows for it).
    frozen_v: Lanes<N, L>,
    renorm: u64,
    since: u64,
    growth: Growth<L>,
}

/// Growth factors held back before their logarithms are taken: the `ln`
/// calls are out-of-line library calls, and batching them keeps them (and
/// the register spills around them) out of the step loop. The sums are the
/// same, in the same order, bit for bit.
pub(crate) const PENDING: usize = 16;

/// The sums of `ln` growth factors of every lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Growth<const L: usize> {
    logs: [f64; L],
    /// Steps covered by `logs` and `pending`.
    steps: [u64; L],
    /// A growth factor was zero or not finite.
    broken: [bool; L],
    /// Growth factors not yet in `logs`, oldest first (`1` for a frozen
    /// lane: `ln 1 = 0` leaves its sum as it is).
    pending: [[f64; L]; PENDING],
    n_pending: usize,
}

impl<const L: usize> Growth<L> {
    pub(crate) fn new() -> Self {
        Self {
            logs: [0.0; L],
            steps: [0; L],
            broken: [false; L],
            pending: [[1.0; L]; PENDING],
            n_pending: 0,
        }
    }

    /// Fold in the growth factors `r` over `since` steps (`r = 1` for a
    /// lane not `active`).
    #[inline(always)]
    pub(crate) fn push(&mut self, r: [f64; L], active: &[bool; L], since: u64) {
        self.pending[self.n_pending] = r;
        for (s, a) in self.steps.iter_mut().zip(active) {
            if *a {
                *s += since;
            }
        }
        self.n_pending += 1;
        if self.n_pending == PENDING {
            self.flush();
        }
    }

    /// `logs += ln r` for every pending factor, in order.
    #[cold]
    #[inline(never)]
    fn flush(&mut self) {
        let (logs, broken) = self.folded();
        self.logs = logs;
        self.broken = broken;
        self.n_pending = 0;
    }

    /// `logs` and `broken` with the pending factors folded in.
    pub(crate) fn folded(&self) -> ([f64; L], [bool; L]) {
        let (mut logs, mut broken) = (self.logs, self.broken);
        for r in &self.pending[..self.n_pending] {
            for l in 0..L {
                broken[l] |= !(r[l] > 0.0 && r[l].is_finite());
                logs[l] += r[l].ln();
            }
        }
        (logs, broken)
    }

    pub(crate) fn lambda1(&self, h: f64) -> [Option<f64>; L] {
        let (logs, broken) = self.folded();
        std::array::from_fn(|l| {
            (!broken[l] && self.steps[l] > 0).then(|| logs[l] / (self.steps[l] as f64 * h))
        })
    }
}

impl<S: LaneJacobian<N, L>, const N: usize, const L: usize> EnsembleTangent<S, N, L> {
    /// Lane `l` at `(t0[l], x0[l])` with tangent vector `v0[l]` (taken as
    /// given: pass unit vectors), step `opts.dt`. A lane whose initial
    /// state is already out of bounds starts frozen.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for bad options
    /// ([`EnsembleOptions::validate`]), a non-finite `t0` or a non-finite
    /// component of `v0` (option `v0`).
    pub fn new(
        sys: S,
        t0: [f64; L],
        x0: [[f64; N]; L],
        v0: [[f64; N]; L],
        opts: &EnsembleOptions,
    ) -> Result<Self, AnalysisError> {
        let core = LaneCore::new(sys.sin_cos_omega_lanes(), t0, &x0, opts)?;
        require_finite_vectors(v0.iter().flatten())?;
        Ok(Self {
            sys,
            core,
            v: to_lanes(&v0),
            frozen_v: to_lanes(&v0),
            renorm: opts.renorm_steps(),
            since: 0,
            growth: Growth::new(),
        })
    }

    /// One RK4 step of the state and the vector of every active lane, the
    /// escape check of every lane, and, every
    /// [`EnsembleOptions::renorm_steps`] steps, the renormalisation of the
    /// vectors; returns `true` if a lane escaped at this step.
    pub fn step(&mut self) -> bool {
        self.run(1) > 0
    }

    /// `steps` steps ([`step`](EnsembleTangent::step) after step, states
    /// and vectors kept in registers in between), stopping early once every
    /// lane has escaped. Returns how many lanes escaped.
    #[inline(never)]
    pub fn run(&mut self, steps: u64) -> usize {
        run_by_clock!(self, steps)
    }

    #[inline(always)]
    fn run_with<const CLOCK: bool>(&mut self, steps: u64) -> usize {
        let before = self.core.n_active;
        let mut hot = self.core.hot;
        let mut v = self.v;
        let [hl, h2l, h6l] = self.core.steps;
        let mut left = steps;
        while left > 0 {
            let m = LaneCore::<N, L>::chunk::<CLOCK>(left, hot.n);
            for i in 0..m {
                let ((ts, xs), out) = self.core.step::<S, CLOCK>(&self.sys, &mut hot);
                // the tangent step of `VectorStepper`, lane by lane; a lane
                // frozen before this step steps by zero (its vector
                // stays), one escaping at it is stepped, as the scalar
                // stepper's vector is
                let s = &self.sys;
                let a1 = s.tangent_lanes(&ts[0], &xs[0], &v);
                let a2 = s.tangent_lanes(&ts[1], &xs[1], &axpy_lanes(&v, &h2l, &a1));
                let a3 = s.tangent_lanes(&ts[1], &xs[2], &axpy_lanes(&v, &h2l, &a2));
                let a4 = s.tangent_lanes(&ts[2], &xs[3], &axpy_lanes(&v, &hl, &a3));
                let two = [2.0; L];
                let mut vn: Lanes<N, L> = [[0.0; L]; N];
                for i in 0..N {
                    let early = lane_ops::mul_add(&two, &lane_ops::add(&a2[i], &a3[i]), &a1[i]);
                    vn[i] = lane_ops::mul_add(&h6l, &lane_ops::add(&early, &a4[i]), &v[i]);
                }
                v = vn;
                if out {
                    self.core.resync(&mut hot);
                    self.v = v;
                    self.escaped(hot, left - i - 1);
                    return before - self.core.n_active;
                }
                self.since += 1;
                if self.since == self.renorm {
                    self.renormalise_lanes(&mut v);
                }
            }
            left -= m;
            self.core.resync(&mut hot);
        }
        self.core.hot = hot;
        self.v = v;
        if self.core.n_active < L {
            self.restore_frozen();
        }
        before - self.core.n_active
    }

    /// A lane went out of bounds at the step that left `hot` (and
    /// `self.v`): freeze it, keep its vector, renormalise if due, then run
    /// the `left` steps that remain (as [`Ensemble`]'s escape path).
    #[cold]
    #[inline(never)]
    fn escaped(&mut self, hot: Hot<N, L>, left: u64) {
        let from = self.core.hot;
        self.core.hot = hot;
        let was = self.core.active;
        self.core.freeze(&self.sys, &from);
        // the vectors of the lanes frozen now, as they end
        for l in (0..L).filter(|&l| was[l] && !self.core.active[l]) {
            for (kept, vi) in self.frozen_v.iter_mut().zip(&self.v) {
                kept[l] = vi[l];
            }
        }
        self.since += 1;
        if self.since == self.renorm {
            let mut v = self.v;
            self.renormalise_lanes(&mut v);
            self.v = v;
        }
        if self.core.n_active > 0 && left > 0 {
            self.run(left);
        } else if self.core.n_active < L {
            self.restore_frozen();
        }
    }

    /// Frozen lanes back where they were frozen, their vectors too (see
    /// [`LaneCore::restore_frozen`]).
    #[cold]
    fn restore_frozen(&mut self) {
        self.core.restore_frozen();
        for l in (0..L).filter(|&l| !self.core.active[l]) {
            for (vi, kept) in self.v.iter_mut().zip(&self.frozen_v) {
                vi[l] = kept[l];
            }
        }
    }

    /// Normalise the vector of every active lane now and fold the log of
    /// its length before into [`log_growth`](EnsembleTangent::log_growth);
    /// the next scheduled renormalisation comes
    /// [`EnsembleOptions::renorm_steps`] steps later. Returns the lengths
    /// (0 for frozen lanes).
    pub fn renormalise(&mut self) -> [f64; L] {
        let mut v = self.v;
        let r = self.renormalise_lanes(&mut v);
        self.v = v;
        r
    }

    #[inline(always)]
    fn renormalise_lanes(&mut self, v: &mut Lanes<N, L>) -> [f64; L] {
        // `VectorStepper::renormalise`, lane by lane
        let mut n2 = [-0.0; L];
        for vi in v.iter() {
            n2 = lane_ops::add(&n2, &lane_ops::mul(vi, vi));
        }
        let n: [f64; L] = per_lane(|l| f64::sqrt(n2[l]));
        let scale: [f64; L] = per_lane(|l| {
            if self.core.active[l] && n[l] > 0.0 && n[l].is_finite() {
                1.0 / n[l]
            } else {
                1.0
            }
        });
        // `c *= inv`; `c * 1.0` is `c` exactly
        for vi in v.iter_mut() {
            *vi = lane_ops::mul(vi, &scale);
        }
        let active = &self.core.active;
        self.growth.push(
            per_lane(|l| if active[l] { n[l] } else { 1.0 }),
            active,
            self.since,
        );
        self.since = 0;
        per_lane(|l| if active[l] { n[l] } else { 0.0 })
    }

    /// Forget the growth accumulated so far (e.g. at the end of a
    /// transient): sums and step counts back to zero.
    pub fn reset_growth(&mut self) {
        self.growth = Growth::new();
    }

    /// The tangent vectors (`vectors()[i][l]`: component `i` of lane `l`).
    pub fn vectors(&self) -> &Lanes<N, L> {
        &self.v
    }

    /// Per lane, the sum of `ln` growth factors since the start (or
    /// [`reset_growth`](EnsembleTangent::reset_growth)).
    pub fn log_growth(&self) -> [f64; L] {
        self.growth.folded().0
    }

    /// Per lane, `λ1 = log_growth / (steps renormalised × h)`: `None` before
    /// the first renormalisation, or if a growth factor was zero or not
    /// finite.
    pub fn lambda1(&self) -> [Option<f64>; L] {
        self.growth.lambda1(self.core.h)
    }

    lane_accessors!();
}
