//! The step engine both ensembles share: the lanes' step grid, phase
//! clock, escapes and frozen lanes, and the RK4 stages on whole lane arrays.

use crate::base::error::{AnalysisError, require_finite};
use crate::base::lane_ops;
use crate::integrate::ensemble::clock::{LaneClock, Phase};
use crate::integrate::ensemble::lanes::{LaneSystem, Lanes, lane, per_lane, set_lane, to_lanes};
use crate::integrate::ensemble::options::EnsembleOptions;
use crate::integrate::escape::{EscapeBound, describe};
use crate::integrate::outcome::{Escape, Outcome};
use crate::integrate::rk4::PHASE_RESYNC_STEPS;

#[inline(always)]
pub(crate) fn axpy_lanes<const N: usize, const L: usize>(
    x: &Lanes<N, L>,
    a: &[f64; L],
    k: &Lanes<N, L>,
) -> Lanes<N, L> {
    let mut out = [[0.0; L]; N];
    for i in 0..N {
        out[i] = lane_ops::mul_add(a, &k[i], &x[i]);
    }
    out
}

/// What a frozen lane's entries hold: the last state of its escape, or
/// zeros if that is not finite.
pub(crate) fn kept<const N: usize>(e: &Escape<N>) -> [f64; N] {
    if e.last_state.iter().all(|c| c.is_finite()) {
        e.last_state
    } else {
        [0.0; N]
    }
}

/// What changes at every step: the states, the step count and the phases.
/// Copied into locals for a run of steps, so that it stays in registers.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hot<const N: usize, const L: usize> {
    pub(crate) x: Lanes<N, L>,
    pub(crate) n: u64,
    /// `n as f64`, counted in floating point (exact below 2^53) to save a
    /// conversion per step.
    pub(crate) nf: f64,
    /// `(sin ω_l t_n, cos ω_l t_n)` (unused without a clock).
    pub(crate) phase: Phase<L>,
}

/// The step grid `t_l + n h` of every lane, its phase clock, and the lane
/// bookkeeping of escapes: the part both engines share.
#[derive(Debug, Clone)]
pub(crate) struct LaneCore<const N: usize, const L: usize> {
    pub(crate) t0: [f64; L],
    pub(crate) h: f64,
    pub(crate) h2: f64,
    /// The steps `h`, `h/2` and `h/6` of every lane: those of the grid for
    /// an active lane, zeros for a frozen one, which so stays where it was
    /// frozen (`x + 0·k = x`) without a select in the step loop.
    pub(crate) steps: [[f64; L]; 3],
    pub(crate) clock: Option<LaneClock<L>>,
    pub(crate) bound: EscapeBound,
    /// `max_norm²` for an active lane, `+∞` for a frozen one.
    pub(crate) m2: [f64; L],
    pub(crate) hot: Hot<N, L>,
    pub(crate) escapes: [Option<Escape<N>>; L],
    /// `true` for a lane still integrating.
    pub(crate) active: [bool; L],
    pub(crate) n_active: usize,
}

/// Stage times `(t, t + h/2, t + h)` and stage states of one step.
pub(crate) type Stages<const N: usize, const L: usize> = ([[f64; L]; 3], [Lanes<N, L>; 4]);

impl<const N: usize, const L: usize> LaneCore<N, L> {
    pub(crate) fn new(
        omega: Option<[f64; L]>,
        t0: [f64; L],
        x0: &[[f64; N]; L],
        opts: &EnsembleOptions,
    ) -> Result<Self, AnalysisError> {
        opts.validate()?;
        for t in &t0 {
            require_finite("t0", *t)?;
        }
        let h = opts.dt;
        let clock = omega.map(|w| LaneClock::new(w, h));
        let phase = clock.map_or(([0.0; L], [0.0; L]), |c| c.exact(0, &t0, h));
        let m2 = opts.escape.max_norm * opts.escape.max_norm;
        let mut core = Self {
            t0,
            h,
            h2: 0.5 * h,
            steps: [[h; L], [0.5 * h; L], [h / 6.0; L]],
            clock,
            bound: opts.escape,
            m2: [m2; L],
            hot: Hot {
                x: to_lanes(x0),
                n: 0,
                nf: 0.0,
                phase,
            },
            escapes: [None; L],
            active: [true; L],
            n_active: L,
        };
        for (l, x) in x0.iter().enumerate() {
            if let Some(e) = opts.escape.check_initial(t0[l], x) {
                core.freeze_lane(l, e);
            }
        }
        Ok(core)
    }

    /// One RK4 step of every lane's state from `hot` (frozen lanes
    /// included; the caller discards them): the new states, the stage
    /// times and states. Advances `hot.n` and `hot.phase` (by the
    /// rotation: [`resync`](Self::resync) after the step), not `hot.x`.
    #[inline(always)]
    pub(crate) fn rk4<S: LaneSystem<N, L> + ?Sized, const CLOCK: bool>(
        &self,
        s: &S,
        hot: &mut Hot<N, L>,
    ) -> (Lanes<N, L>, Stages<N, L>) {
        let nf = hot.nf;
        let (h, h2) = (self.h, self.h2);
        let [hl, h2l, h6l] = &self.steps;
        let times = || {
            let t: [f64; L] = per_lane(|l| self.t0[l] + nf * h);
            let tm: [f64; L] = per_lane(|l| t[l] + h2);
            let te: [f64; L] = per_lane(|l| t[l] + h);
            (t, tm, te)
        };
        let x = hot.x;
        let (f1, f2, f3, f4, x2, x3, x4, t, tm, te);
        match self.clock.as_ref().filter(|_| CLOCK) {
            Some(c) => {
                (t, tm, te) = times();
                let p0 = hot.phase;
                let p1 = c.rotate(&p0);
                let p2 = c.rotate(&p1);
                f1 = s.rhs_at_phase_lanes(&t, &p0.0, &p0.1, &x);
                x2 = axpy_lanes(&x, h2l, &f1);
                f2 = s.rhs_at_phase_lanes(&tm, &p1.0, &p1.1, &x2);
                x3 = axpy_lanes(&x, h2l, &f2);
                f3 = s.rhs_at_phase_lanes(&tm, &p1.0, &p1.1, &x3);
                x4 = axpy_lanes(&x, hl, &f3);
                f4 = s.rhs_at_phase_lanes(&te, &p2.0, &p2.1, &x4);
                hot.phase = p2;
            }
            None => {
                (t, tm, te) = times();
                f1 = s.rhs_lanes(&t, &x);
                x2 = axpy_lanes(&x, h2l, &f1);
                f2 = s.rhs_lanes(&tm, &x2);
                x3 = axpy_lanes(&x, h2l, &f2);
                f3 = s.rhs_lanes(&tm, &x3);
                x4 = axpy_lanes(&x, hl, &f3);
                f4 = s.rhs_lanes(&te, &x4);
            }
        }
        hot.n += 1;
        hot.nf += 1.0;
        // `combine` of rk4.rs, lane by lane
        let two = [2.0; L];
        let mut new = [[0.0; L]; N];
        for i in 0..N {
            let early = lane_ops::mul_add(&two, &lane_ops::add(&f2[i], &f3[i]), &f1[i]);
            new[i] = lane_ops::mul_add(h6l, &f4[i], &lane_ops::mul_add(h6l, &early, &x[i]));
        }
        (new, ([t, tm, te], [x, x2, x3, x4]))
    }

    /// Whether an active lane of `x` is out of bounds: the comparison of
    /// [`EscapeBound::check`] (`norm_sq` of vector.rs, the same sum in the
    /// same order), on all lanes at once; `true` too once the process-wide
    /// [`interrupt_flag`](crate::interrupt_flag) is set (the escape check
    /// then stops every active lane with `Interrupted`).
    #[inline(always)]
    pub(crate) fn outside(&self, x: &Lanes<N, L>) -> bool {
        let mut n2 = [-0.0; L];
        for xi in x {
            n2 = lane_ops::add(&n2, &lane_ops::mul(xi, xi));
        }
        let mut out = crate::base::control::interrupted();
        for (n2, m2) in n2.iter().zip(&self.m2) {
            #[allow(clippy::neg_cmp_op_on_partial_ord)] // a NaN norm counts as outside
            let o = !(*n2 <= *m2);
            out |= o;
        }
        out
    }

    /// One step of the states in `hot`: new states (frozen lanes kept),
    /// then the escape check; returns the states before and whether a lane
    /// went out of bounds (the caller then calls [`freeze`](Self::freeze)).
    #[inline(always)]
    pub(crate) fn step<S: LaneSystem<N, L> + ?Sized, const CLOCK: bool>(
        &self,
        s: &S,
        hot: &mut Hot<N, L>,
    ) -> (Stages<N, L>, bool) {
        let (new, stages) = self.rk4::<S, CLOCK>(s, hot);
        hot.x = new;
        let out = self.outside(&hot.x);
        (stages, out)
    }

    /// The phases of `hot` afresh from `sin_cos` when its step count is a
    /// multiple of [`PHASE_RESYNC_STEPS`] (as [`Rk4Stepper`] does), after a
    /// step.
    #[inline(always)]
    pub(crate) fn resync(&self, hot: &mut Hot<N, L>) {
        if let Some(c) = &self.clock {
            if hot.n % PHASE_RESYNC_STEPS == 0 {
                hot.phase = c.exact(hot.n, &self.t0, self.h);
            }
        }
    }

    /// Steps the step loops run without looking, from step count `n` with
    /// `left` to go: up to the next [`resync`](Self::resync) of the phases
    /// (at least 1) for a system with a clock.
    #[inline(always)]
    pub(crate) fn chunk<const CLOCK: bool>(left: u64, n: u64) -> u64 {
        if CLOCK {
            left.min(PHASE_RESYNC_STEPS - n % PHASE_RESYNC_STEPS)
        } else {
            left
        }
    }

    /// The states one step before `self.hot`, stepped again from `from`
    /// (taken at or before that step, with no lane frozen since): the step
    /// loops then need not keep the states before each step for the rare
    /// escape. Every active lane's arithmetic is its own, so its states
    /// come out bit for bit as they went the first time.
    #[cold]
    #[inline(never)]
    pub(crate) fn states_before<S: LaneSystem<N, L> + ?Sized>(
        &self,
        s: &S,
        from: &Hot<N, L>,
    ) -> Lanes<N, L> {
        let mut hot = *from;
        let target = self.hot.n - 1;
        debug_assert!(hot.n <= target);
        while hot.n < target {
            hot.x = if self.clock.is_some() {
                self.rk4::<S, true>(s, &mut hot).0
            } else {
                self.rk4::<S, false>(s, &mut hot).0
            };
            self.resync(&mut hot);
        }
        hot.x
    }

    /// Describe and freeze every active lane out of bounds, exactly as
    /// [`EscapeBound::step`] describes a scalar escape (`self.hot` stands
    /// after the step, `old` holds the states before).
    #[cold]
    #[inline(never)]
    pub(crate) fn freeze<S: LaneSystem<N, L> + ?Sized>(&mut self, s: &S, from: &Hot<N, L>) {
        let n = self.hot.n;
        let mut old = None;
        for l in 0..L {
            if !self.active[l] {
                // a frozen lane whose field is not finite where it stands
                // (so that `x + 0·k` is not `x`) waits at the origin
                if (0..N).any(|i| !self.hot.x[i][l].is_finite()) {
                    set_lane(&mut self.hot.x, l, &[0.0; N]);
                }
                continue;
            }
            let now = lane(&self.hot.x, l);
            if let Some(reason) = self.bound.check(&now) {
                let old = old.get_or_insert_with(|| self.states_before(s, from));
                let t = self.t0[l] + n as f64 * self.h;
                let t_prev = self.t0[l] + n.saturating_sub(1) as f64 * self.h;
                let e = describe(reason, (t, now), (t_prev, lane(old, l)), None);
                self.freeze_lane(l, e);
            }
        }
    }

    /// Lane `l` stops with `e`. Its entries hold `e.last_state` from now on
    /// (zeros if that is not finite, so that the lane's discarded
    /// arithmetic stays finite and its norm inside the bound).
    pub(crate) fn freeze_lane(&mut self, l: usize, e: Escape<N>) {
        set_lane(&mut self.hot.x, l, &kept(&e));
        self.escapes[l] = Some(e);
        self.active[l] = false;
        self.m2[l] = f64::INFINITY;
        for st in &mut self.steps {
            st[l] = 0.0;
        }
        self.n_active -= 1;
    }

    /// Put every frozen lane of `hot.x` back where it was frozen, at the
    /// end of a run: stepping by zero keeps a finite lane where it is up
    /// to the sign of a zero, and one whose field is not finite there
    /// waits at the origin ([`freeze`](Self::freeze)).
    #[cold]
    pub(crate) fn restore_frozen(&mut self) {
        for l in 0..L {
            if let Some(e) = &self.escapes[l] {
                let keep = kept(e);
                set_lane(&mut self.hot.x, l, &keep);
            }
        }
    }

    pub(crate) fn outcome(&self, l: usize) -> Outcome<N> {
        match self.escapes[l] {
            Some(e) => Outcome::Escaped(e),
            None => Outcome::Completed,
        }
    }

    pub(crate) fn t(&self, l: usize) -> f64 {
        match self.escapes[l] {
            Some(e) => e.last_t,
            None => self.t0[l] + self.hot.n as f64 * self.h,
        }
    }

    pub(crate) fn state(&self, l: usize) -> [f64; N] {
        match self.escapes[l] {
            Some(e) => e.last_state,
            None => lane(&self.hot.x, l),
        }
    }
}

/// `run` of both engines: the step loop compiled with the phase clock or
/// without it, so that the loop does not test for it at every step.
macro_rules! run_by_clock {
    ($engine:ident, $steps:ident) => {
        if $engine.core.clock.is_some() {
            $engine.run_with::<true>($steps)
        } else {
            $engine.run_with::<false>($steps)
        }
    };
}

macro_rules! lane_accessors {
    () => {
        /// Steps taken by the ensemble (a frozen lane stopped earlier).
        #[inline]
        pub fn steps(&self) -> u64 {
            self.core.hot.n
        }

        /// The step size.
        pub fn h(&self) -> f64 {
            self.core.h
        }

        /// The lane system.
        pub fn system(&self) -> &S {
            &self.sys
        }

        /// All working states as a structure of arrays (`states()[i][l]`:
        /// component `i` of lane `l`). A frozen lane's entries hold the
        /// `last_state` of its [`Escape`] (zeros if that is not finite);
        /// [`lane_state`](Self::lane_state) gives the escape's state itself.
        #[inline]
        pub fn states(&self) -> &Lanes<N, L> {
            &self.core.hot.x
        }

        /// The state of lane `l` (`None` if `l >= L`); for a frozen lane,
        /// the `last_state` of its [`Escape`].
        pub fn lane_state(&self, l: usize) -> Option<[f64; N]> {
            (l < L).then(|| self.core.state(l))
        }

        /// The time of lane `l`: `t0_l + n h`, or for a frozen lane the
        /// time of its last state (`None` if `l >= L`).
        pub fn lane_t(&self, l: usize) -> Option<f64> {
            (l < L).then(|| self.core.t(l))
        }

        /// How each lane stands: [`Outcome::Completed`] while it
        /// integrates, [`Outcome::Escaped`] once frozen.
        pub fn outcomes(&self) -> [Outcome<N>; L] {
            std::array::from_fn(|l| self.core.outcome(l))
        }

        /// The escape of lane `l`, if it escaped (`None` also if `l >= L`).
        pub fn escape(&self, l: usize) -> Option<&Escape<N>> {
            self.core.escapes.get(l).and_then(Option::as_ref)
        }

        /// Lanes still integrating.
        pub fn active(&self) -> usize {
            self.core.n_active
        }
    };
}

pub(crate) use lane_accessors;
pub(crate) use run_by_clock;
