//! Ensemble stepping: `L` independent trajectories of an `N`-dimensional
//! system (different parameter values, initial states or start times)
//! advanced together by fixed-step RK4 in SIMD lanes, state only
//! ([`Ensemble`]) or state plus one tangent vector for the largest
//! Lyapunov exponent ([`EnsembleTangent`]).
//!
//! # Method
//! The state of all lanes is a structure of arrays, [`Lanes<N, L>`] =
//! `[[f64; L]; N]`: row `i` holds component `i` of every trajectory, so
//! every operation of an RK4 stage is the same operation on `L` adjacent
//! numbers. The step loops do that arithmetic with [`lane_ops`] (one call
//! per operation on whole lane arrays: 256-bit AVX2/FMA instructions four
//! lanes at a time under the workspace's `x86-64-v3` target, plain loops
//! elsewhere; stable Rust, no SIMD crate, the `unsafe` confined to that
//! module). A system says how to evaluate its right-hand side on all
//! lanes at once through [`LaneSystem`] (and its tangent map through
//! [`LaneJacobian`]), best written with [`lane_ops`] too; [`PerLane`]
//! gives both to an array of any scalar [`OdeSystem`]s, lane by lane (slow
//! but correct).
//!
//! **Each lane is bit for bit the scalar integration.** The arithmetic is
//! that of [`Rk4Stepper`] (state) and of the one-vector
//! tangent stepper behind [`classified_orbit`](crate::classified_orbit)
//! (state and vector), in the same order with the same fused
//! multiply-adds ([`mul_add`](crate::mul_add)): times `t0 + n h` per lane; for a system
//! with the `sin`/`cos` fast path, `(sin ωt, cos ωt)` per lane advanced by
//! the same rotation through `ωh/2` and re-synchronised with `sin_cos` at
//! the same step counts ([`PHASE_RESYNC_STEPS`]). So a result never depends
//! on how trajectories were packed into lanes (tested bitwise against the
//! scalar steppers for thousands of steps; [`ScalarTangent`] is the scalar
//! reference of [`EnsembleTangent`]).
//!
//! **Escapes are per lane.** After every step the norms of all lanes are
//! compared with the bound at once; a lane out of bounds is described
//! exactly as [`EscapeBound::step`] would describe it for the scalar
//! stepper (time, reason, last finite state) and frozen there, while the
//! other lanes go on. A frozen lane's numbers are still computed (lanes
//! cannot be skipped) and then discarded: its step sizes become zero, so
//! it stands where it was frozen (`x + 0·k = x`) with no select in the step
//! loop, and at the end of every run its entries are put back exactly
//! (a zero's sign, or a field that is not finite there, could move them
//! inside the run). Nor does the loop keep each step's starting states for
//! the rare escape: an escape leaves the loop for a cold path that
//! freezes the lane and runs the remaining steps, and since
//! [`EscapeBound::step`]'s description of an escape needs the states
//! before it, that path steps once more from the start of the run to get
//! them (every lane's arithmetic is its own, so they come out bit for bit
//! as they went). The loops run from one re-synchronisation of the phases
//! to the next without testing for it at every step.
//!
//! # Design and cost
//! Lane arrays with explicit packed operations ([`lane_ops`]) were chosen
//! over a SIMD crate: no dependency, any `L` and any target (the plain
//! loops), and each lane's arithmetic stays *the scalar expression* written
//! operation by operation, which is what keeps the bitwise identity (every
//! packed operation is correctly rounded, so it is the scalar operation).
//! Before, the same arithmetic was plain per-lane loops ([`per_lane`],
//! [`per_component`]) left to LLVM's vectoriser: it packed part of it into
//! 128-bit halves and shuffled and spilled the rest, and `L = 8` (two
//! registers per component) was no faster than `L = 4`. Three details
//! matter (each measured): the step loops keep the lanes in locals between
//! steps (the escape path writes them back); nothing in them holds on to
//! the states before a step or selects frozen lanes (see above: a frozen
//! lane steps by zero, an escape steps again for the states before it),
//! which at `L = 8` frees eight registers; and `run` is never inlined, so
//! its code is much the same in every binary (the criterion binary once
//! inlined an `L = 8` loop into a 19 ns one).
//!
//! Cost on the paper's model (`double-well`, every lane its own F), in ns
//! per trajectory-step with the escape check of every step, and for the
//! tangent a renormalisation every 0.1 time units (10 steps, the default
//! of [`classified_orbit`](crate::classified_orbit)), on this project's
//! 2-core machine (AMD EPYC, Zen 3, 2.45 GHz nominal, about 3.2 GHz with
//! one core busy; shared with other work): the minimum over five runs of
//! the minimum of 40 repetitions of `cargo run --release -p
//! fuel-slosh-model --example lane_timing`. The criterion samples of
//! `cargo bench -p fuel-slosh-model --bench ensemble` have their median a
//! few per cent above these; their mean moves with the machine's other
//! load, by up to a third.
//!
//! | engine | scalar | L = 4, loops | L = 8, loops | L = 4, [`lane_ops`] | L = 8, [`lane_ops`] | L = 8, frozen lanes step by zero | L = 8, escapes and re-synchronisations out of the loop |
//! |---|---|---|---|---|---|---|---|
//! | state ([`Ensemble`]) | 25.9 | 6.24 | 6.27 | 6.63 | 4.97 | 4.65 | **4.57** |
//! | state + 1 vector ([`EnsembleTangent`]) | 37.7 | 14.0 | 13.1 | 10.7 | 10.3 | 9.55 | **9.43** |
//!
//! (Each column is an A/B run against the one before it, interleaved on
//! the same machine; the machine's floor itself moves by a few per cent
//! from one hour to the next.)
//!
//! **Use `L = 8`** ([`LANES`](crate::sweeps::plane::LANES)): two independent
//! register chains per operation, which an RK4 step (one long dependency
//! chain) needs to fill the two FMA pipes. At `L = 4` the state step is
//! latency-bound (about one scalar step for four trajectories). About
//! 0.5 ns of the tangent step is the `ln` of the growth factors, a library
//! call per lane and renormalisation that does not vectorise (batched out
//! of the loop, 16 at a time). The scalar tangent is the
//! one-vector stepper; the 4-vector `TangentStepper` of the spectrum costs
//! about 40 ns.

use crate::base::error::{require_finite, require_positive, AnalysisError};
use crate::base::lane_ops;
use crate::integrate::escape::{describe, EscapeBound};
use crate::integrate::outcome::{Escape, Outcome};
use crate::integrate::rk4::{Grid, Rk4Stepper, PHASE_RESYNC_STEPS};
use crate::integrate::stepper::Stepper;
use crate::integrate::tangent::VectorStepper;
use crate::system::traits::{Jacobian, OdeSystem};

/// `L` states of dimension `N` as a structure of arrays: `x[i][l]` is
/// component `i` of lane `l`.
pub type Lanes<const N: usize, const L: usize> = [[f64; L]; N];

/// `[f(0), …, f(L − 1)]`: one operation on every lane, for writing
/// [`LaneSystem`]s where [`lane_ops`] has no packed form (a library call
/// per lane, a branch). A plain loop, always inlined, left to the
/// vectoriser (nested `std::array::from_fn` calls were left out of line in
/// the step loop, which cost a third of a step); arithmetic is faster in
/// [`lane_ops`].
#[inline(always)]
pub fn per_lane<const L: usize>(f: impl Fn(usize) -> f64) -> [f64; L] {
    let mut out = [0.0; L];
    for (l, o) in out.iter_mut().enumerate() {
        *o = f(l);
    }
    out
}

/// `out[i][l] = f(i, l)` for every component `i` and lane `l`, as
/// [`per_lane`].
#[inline(always)]
pub fn per_component<const N: usize, const L: usize>(
    f: impl Fn(usize, usize) -> f64,
) -> Lanes<N, L> {
    let mut out = [[0.0; L]; N];
    for (i, row) in out.iter_mut().enumerate() {
        for (l, o) in row.iter_mut().enumerate() {
            *o = f(i, l);
        }
    }
    out
}

/// An `N`-dimensional ODE evaluated on `L` lanes at once, each lane with
/// its own parameters: the capability [`Ensemble`] needs.
///
/// Implement it for a system whose parameters are lane arrays, writing
/// each lane's arithmetic exactly as the scalar
/// [`OdeSystem::rhs_at_phase`] does (same order, same [`mul_add`](crate::mul_add)s; [`lane_ops`] has the packed operations), so
/// that lanes are bit for bit scalar runs. [`PerLane`] implements it for
/// any array of scalar systems.
pub trait LaneSystem<const N: usize, const L: usize> {
    /// `f(t_l, x_l)` for every lane `l`.
    fn rhs_lanes(&self, t: &[f64; L], x: &Lanes<N, L>) -> Lanes<N, L>;

    /// `Some(ω_l)` if every lane's `f` depends on time only through
    /// `sin(ω_l t)` and `cos(ω_l t)` (the lane form of
    /// [`OdeSystem::sin_cos_omega`]). A lane of a scalar system without
    /// the fast path may report any `ω` (e.g. 0) as long as
    /// [`rhs_at_phase_lanes`](LaneSystem::rhs_at_phase_lanes) ignores its
    /// phase. Default `None`.
    #[inline]
    fn sin_cos_omega_lanes(&self) -> Option<[f64; L]> {
        None
    }

    /// `f(t_l, x_l)` given `sin_l = sin ω_l t_l`, `cos_l = cos ω_l t_l`.
    /// Default: ignores the phases and calls
    /// [`rhs_lanes`](LaneSystem::rhs_lanes).
    #[inline]
    fn rhs_at_phase_lanes(
        &self,
        t: &[f64; L],
        sin: &[f64; L],
        cos: &[f64; L],
        x: &Lanes<N, L>,
    ) -> Lanes<N, L> {
        let _ = (sin, cos);
        self.rhs_lanes(t, x)
    }
}

/// The tangent map `J(t_l, x_l) v_l` on every lane: the capability
/// [`EnsembleTangent`] needs, bit for bit the scalar
/// [`Jacobian::tangent`] on each lane.
pub trait LaneJacobian<const N: usize, const L: usize>: LaneSystem<N, L> {
    /// `J(t_l, x_l) v_l` for every lane `l`.
    fn tangent_lanes(&self, t: &[f64; L], x: &Lanes<N, L>, v: &Lanes<N, L>) -> Lanes<N, L>;
}

/// Any `L` scalar systems as a [`LaneSystem`] (and [`LaneJacobian`]),
/// evaluated lane by lane through [`OdeSystem`] and [`Jacobian`]: correct
/// for every system (bit for bit its scalar runs), but without the speed
/// of a hand-written lane implementation.
///
/// Lanes may mix systems with and without the `sin`/`cos` fast path: a
/// lane without it is evaluated by [`OdeSystem::rhs`], as the scalar
/// stepper would.
#[derive(Debug, Clone)]
pub struct PerLane<S, const L: usize>(pub [S; L]);

#[inline(always)]
fn lane<const N: usize, const L: usize>(x: &Lanes<N, L>, l: usize) -> [f64; N] {
    std::array::from_fn(|i| x[i][l])
}

#[inline(always)]
fn set_lane<const N: usize, const L: usize>(x: &mut Lanes<N, L>, l: usize, v: &[f64; N]) {
    for i in 0..N {
        x[i][l] = v[i];
    }
}

/// Structure of arrays from `L` states.
pub fn to_lanes<const N: usize, const L: usize>(states: &[[f64; N]; L]) -> Lanes<N, L> {
    std::array::from_fn(|i| std::array::from_fn(|l| states[l][i]))
}

/// `L` states from a structure of arrays.
pub fn from_lanes<const N: usize, const L: usize>(x: &Lanes<N, L>) -> [[f64; N]; L] {
    std::array::from_fn(|l| lane(x, l))
}

impl<S: OdeSystem<N>, const N: usize, const L: usize> LaneSystem<N, L> for PerLane<S, L> {
    fn rhs_lanes(&self, t: &[f64; L], x: &Lanes<N, L>) -> Lanes<N, L> {
        let mut out = [[0.0; L]; N];
        for (l, s) in self.0.iter().enumerate() {
            set_lane(&mut out, l, &s.rhs(t[l], &lane(x, l)));
        }
        out
    }

    fn sin_cos_omega_lanes(&self) -> Option<[f64; L]> {
        let w: [Option<f64>; L] = std::array::from_fn(|l| self.0[l].sin_cos_omega());
        w.iter()
            .any(Option::is_some)
            .then(|| std::array::from_fn(|l| w[l].unwrap_or(0.0)))
    }

    fn rhs_at_phase_lanes(
        &self,
        t: &[f64; L],
        sin: &[f64; L],
        cos: &[f64; L],
        x: &Lanes<N, L>,
    ) -> Lanes<N, L> {
        let mut out = [[0.0; L]; N];
        for (l, s) in self.0.iter().enumerate() {
            let xl = lane(x, l);
            let f = match s.sin_cos_omega() {
                Some(_) => s.rhs_at_phase(t[l], (sin[l], cos[l]), &xl),
                None => s.rhs(t[l], &xl),
            };
            set_lane(&mut out, l, &f);
        }
        out
    }
}

impl<S: Jacobian<N>, const N: usize, const L: usize> LaneJacobian<N, L> for PerLane<S, L> {
    fn tangent_lanes(&self, t: &[f64; L], x: &Lanes<N, L>, v: &Lanes<N, L>) -> Lanes<N, L> {
        let mut out = [[0.0; L]; N];
        for (l, s) in self.0.iter().enumerate() {
            set_lane(&mut out, l, &s.tangent(t[l], &lane(x, l), &lane(v, l)));
        }
        out
    }
}

impl<S: LaneSystem<N, L> + ?Sized, const N: usize, const L: usize> LaneSystem<N, L> for &S {
    #[inline(always)]
    fn rhs_lanes(&self, t: &[f64; L], x: &Lanes<N, L>) -> Lanes<N, L> {
        (**self).rhs_lanes(t, x)
    }
    #[inline(always)]
    fn sin_cos_omega_lanes(&self) -> Option<[f64; L]> {
        (**self).sin_cos_omega_lanes()
    }
    #[inline(always)]
    fn rhs_at_phase_lanes(
        &self,
        t: &[f64; L],
        sin: &[f64; L],
        cos: &[f64; L],
        x: &Lanes<N, L>,
    ) -> Lanes<N, L> {
        (**self).rhs_at_phase_lanes(t, sin, cos, x)
    }
}

impl<S: LaneJacobian<N, L> + ?Sized, const N: usize, const L: usize> LaneJacobian<N, L> for &S {
    #[inline(always)]
    fn tangent_lanes(&self, t: &[f64; L], x: &Lanes<N, L>, v: &Lanes<N, L>) -> Lanes<N, L> {
        (**self).tangent_lanes(t, x, v)
    }
}

/// The error for the first non-finite component of the tangent vectors.
fn require_finite_vectors<'a>(mut v0: impl Iterator<Item = &'a f64>) -> Result<(), AnalysisError> {
    match v0.find(|c| !c.is_finite()) {
        Some(bad) => Err(AnalysisError::invalid("v0", bad, "finite components")),
        None => Ok(()),
    }
}

/// Options of [`Ensemble`] and [`EnsembleTangent`].
///
/// # Options
/// * `dt` — step size, the same for every lane. Default `0.01`.
/// * `escape` — the escape bound, checked on every lane after every step.
///   Default [`EscapeBound::default`].
/// * `renorm_interval` — time between renormalisations of the tangent
///   vector ([`EnsembleTangent`] only), rounded to a whole number (≥ 1) of
///   steps as [`classified_orbit`](crate::classified_orbit) rounds its
///   `reorth_interval`. Default `0.1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnsembleOptions {
    /// Step size.
    pub dt: f64,
    /// When a lane counts as escaped.
    pub escape: EscapeBound,
    /// Time between renormalisations of the tangent vector.
    pub renorm_interval: f64,
}

impl Default for EnsembleOptions {
    fn default() -> Self {
        Self {
            dt: 0.01,
            escape: EscapeBound::default(),
            renorm_interval: 0.1,
        }
    }
}

impl EnsembleOptions {
    /// Check the options.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first option that is not
    /// finite and positive (`dt`, `escape.max_norm`, `renorm_interval`).
    pub fn validate(&self) -> Result<(), AnalysisError> {
        require_positive("dt", self.dt)?;
        require_positive("escape.max_norm", self.escape.max_norm)?;
        require_positive("renorm_interval", self.renorm_interval)
    }

    /// Steps between renormalisations: `round(renorm_interval / dt)`, at
    /// least 1.
    pub fn renorm_steps(&self) -> u64 {
        ((self.renorm_interval / self.dt).round() as u64).max(1)
    }
}

/// The constants of the lane form of the scalar phase clock of
/// [`Rk4Stepper`]: `ω_l` and the rotation through
/// `ω_l h/2`, with the same arithmetic.
#[derive(Debug, Clone, Copy)]
struct LaneClock<const L: usize> {
    omega: [f64; L],
    /// `cos ω_l h/2`
    ch: [f64; L],
    /// `sin ω_l h/2`
    sh: [f64; L],
}

/// `(sin ω_l t, cos ω_l t)` of every lane.
type Phase<const L: usize> = ([f64; L], [f64; L]);

impl<const L: usize> LaneClock<L> {
    fn new(omega: [f64; L], h: f64) -> Self {
        let mut k = Self {
            omega,
            ch: [0.0; L],
            sh: [0.0; L],
        };
        for (l, w) in omega.iter().enumerate() {
            (k.sh[l], k.ch[l]) = (0.5 * w * h).sin_cos();
        }
        k
    }

    #[inline(always)]
    fn rotate(&self, p: &Phase<L>) -> Phase<L> {
        let (s, c) = p;
        (
            lane_ops::add(&lane_ops::mul(s, &self.ch), &lane_ops::mul(c, &self.sh)),
            lane_ops::sub(&lane_ops::mul(c, &self.ch), &lane_ops::mul(s, &self.sh)),
        )
    }

    /// `sin_cos(ω_l t_l)` at `t_l = t0_l + n h` (the start, and every
    /// re-synchronisation).
    #[cold]
    #[inline(never)]
    fn exact(&self, n: u64, t0: &[f64; L], h: f64) -> Phase<L> {
        let mut p = ([0.0; L], [0.0; L]);
        #[allow(clippy::needless_range_loop)] // four arrays indexed by lane
        for l in 0..L {
            let t = t0[l] + n as f64 * h;
            (p.0[l], p.1[l]) = (self.omega[l] * t).sin_cos();
        }
        p
    }
}

#[inline(always)]
fn axpy_lanes<const N: usize, const L: usize>(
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
fn kept<const N: usize>(e: &Escape<N>) -> [f64; N] {
    if e.last_state.iter().all(|c| c.is_finite()) {
        e.last_state
    } else {
        [0.0; N]
    }
}

/// What changes at every step: the states, the step count and the phases.
/// Copied into locals for a run of steps, so that it stays in registers.
#[derive(Debug, Clone, Copy)]
struct Hot<const N: usize, const L: usize> {
    x: Lanes<N, L>,
    n: u64,
    /// `n as f64`, counted in floating point (exact below 2^53) to save a
    /// conversion per step.
    nf: f64,
    /// `(sin ω_l t_n, cos ω_l t_n)` (unused without a clock).
    phase: Phase<L>,
}

/// The step grid `t_l + n h` of every lane, its phase clock, and the lane
/// bookkeeping of escapes: the part both engines share.
#[derive(Debug, Clone)]
struct LaneCore<const N: usize, const L: usize> {
    t0: [f64; L],
    h: f64,
    h2: f64,
    /// The steps `h`, `h/2` and `h/6` of every lane: those of the grid for
    /// an active lane, zeros for a frozen one, which so stays where it was
    /// frozen (`x + 0·k = x`) without a select in the step loop.
    steps: [[f64; L]; 3],
    clock: Option<LaneClock<L>>,
    bound: EscapeBound,
    /// `max_norm²` for an active lane, `+∞` for a frozen one.
    m2: [f64; L],
    hot: Hot<N, L>,
    escapes: [Option<Escape<N>>; L],
    /// `true` for a lane still integrating.
    active: [bool; L],
    n_active: usize,
}

/// Stage times `(t, t + h/2, t + h)` and stage states of one step.
type Stages<const N: usize, const L: usize> = ([[f64; L]; 3], [Lanes<N, L>; 4]);

impl<const N: usize, const L: usize> LaneCore<N, L> {
    fn new(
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
    fn rk4<S: LaneSystem<N, L> + ?Sized, const CLOCK: bool>(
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
    /// same order), on all lanes at once.
    #[inline(always)]
    fn outside(&self, x: &Lanes<N, L>) -> bool {
        let mut n2 = [-0.0; L];
        for xi in x {
            n2 = lane_ops::add(&n2, &lane_ops::mul(xi, xi));
        }
        let mut out = false;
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
    fn step<S: LaneSystem<N, L> + ?Sized, const CLOCK: bool>(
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
    fn resync(&self, hot: &mut Hot<N, L>) {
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
    fn chunk<const CLOCK: bool>(left: u64, n: u64) -> u64 {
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
    fn states_before<S: LaneSystem<N, L> + ?Sized>(&self, s: &S, from: &Hot<N, L>) -> Lanes<N, L> {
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
    fn freeze<S: LaneSystem<N, L> + ?Sized>(&mut self, s: &S, from: &Hot<N, L>) {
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
    fn freeze_lane(&mut self, l: usize, e: Escape<N>) {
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
    fn restore_frozen(&mut self) {
        for l in 0..L {
            if let Some(e) = &self.escapes[l] {
                let keep = kept(e);
                set_lane(&mut self.hot.x, l, &keep);
            }
        }
    }

    fn outcome(&self, l: usize) -> Outcome<N> {
        match self.escapes[l] {
            Some(e) => Outcome::Escaped(e),
            None => Outcome::Completed,
        }
    }

    fn t(&self, l: usize) -> f64 {
        match self.escapes[l] {
            Some(e) => e.last_t,
            None => self.t0[l] + self.hot.n as f64 * self.h,
        }
    }

    fn state(&self, l: usize) -> [f64; N] {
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

/// `L` trajectories of a [`LaneSystem`] advanced together by fixed-step
/// RK4, each lane bit for bit an [`Rk4Stepper`] run
/// checked by [`EscapeBound::step`] (see the [module docs](mod@crate::integrate::ensemble)).
///
/// Lane `l` starts at `(t0[l], x0[l])`; all lanes share the step `dt`.
/// A lane that escapes is frozen with its [`Escape`]; the others go on.
///
/// ```
/// use analysis::{Ensemble, EnsembleOptions, OdeSystem, PerLane};
///
/// struct Decay(f64);
/// impl OdeSystem<1> for Decay {
///     fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] { [-self.0 * x[0]] }
/// }
/// let lanes = PerLane([Decay(1.0), Decay(2.0), Decay(-100.0), Decay(0.5)]);
/// let opts = EnsembleOptions { escape: analysis::EscapeBound::new(1e3), ..Default::default() };
/// let mut e = Ensemble::new(lanes, [0.0; 4], [[1.0]; 4], &opts).unwrap();
/// e.run(100);
/// assert_eq!(e.active(), 3); // the growing lane escaped, the others went on
/// assert!((e.lane_state(0).unwrap()[0] - (-1.0f64).exp()).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct Ensemble<S, const N: usize, const L: usize> {
    sys: S,
    core: LaneCore<N, L>,
}

impl<S: LaneSystem<N, L>, const N: usize, const L: usize> Ensemble<S, N, L> {
    /// Lane `l` at `(t0[l], x0[l])`, step `opts.dt`. A lane whose initial
    /// state is already out of bounds starts frozen (its escape as
    /// [`EscapeBound::check_initial`] describes it).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for bad options
    /// ([`EnsembleOptions::validate`]) or a non-finite `t0`.
    pub fn new(
        sys: S,
        t0: [f64; L],
        x0: [[f64; N]; L],
        opts: &EnsembleOptions,
    ) -> Result<Self, AnalysisError> {
        let core = LaneCore::new(sys.sin_cos_omega_lanes(), t0, &x0, opts)?;
        Ok(Self { sys, core })
    }

    /// One RK4 step of every active lane, then the escape check of every
    /// lane; returns `true` if a lane escaped at this step.
    pub fn step(&mut self) -> bool {
        self.run(1) > 0
    }

    /// `steps` steps ([`step`](Ensemble::step) after step, the states kept
    /// in registers in between), stopping early once every lane has
    /// escaped. Returns how many lanes escaped.
    #[inline(never)]
    pub fn run(&mut self, steps: u64) -> usize {
        run_by_clock!(self, steps)
    }

    #[inline(always)]
    fn run_with<const CLOCK: bool>(&mut self, steps: u64) -> usize {
        let before = self.core.n_active;
        let mut hot = self.core.hot;
        let mut left = steps;
        while left > 0 {
            let m = LaneCore::<N, L>::chunk::<CLOCK>(left, hot.n);
            for i in 0..m {
                let (_, out) = self.core.step::<S, CLOCK>(&self.sys, &mut hot);
                if out {
                    self.core.resync(&mut hot);
                    self.escaped(hot, left - i - 1);
                    return before - self.core.n_active;
                }
            }
            left -= m;
            self.core.resync(&mut hot);
        }
        self.core.hot = hot;
        if self.core.n_active < L {
            self.core.restore_frozen();
        }
        before - self.core.n_active
    }

    /// A lane went out of bounds at the step that left `hot`: freeze it,
    /// then run the `left` steps that remain. Out of the step loop, so
    /// that the loop keeps nothing for it: `self.core.hot` still holds the
    /// start of the run, from which [`LaneCore::freeze`] steps again.
    #[cold]
    #[inline(never)]
    fn escaped(&mut self, hot: Hot<N, L>, left: u64) {
        let from = self.core.hot;
        self.core.hot = hot;
        self.core.freeze(&self.sys, &from);
        if self.core.n_active > 0 && left > 0 {
            self.run(left);
        } else if self.core.n_active < L {
            self.core.restore_frozen();
        }
    }

    /// Go on from here with tangent vector `v0[l]` in lane `l`, on the
    /// same step grid and phase clock, so that every lane's state goes on
    /// bit for bit as this ensemble's would (the lane form of the hand-off
    /// from [`Rk4Stepper`] to the one-vector stepper in
    /// [`classified_orbit`](crate::classified_orbit): a transient without
    /// tangent, then λ1; [`ScalarTangent::from_rk4`] is its scalar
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

    lane_accessors!();
}

/// `L` trajectories of a [`LaneJacobian`] system, each with one tangent
/// vector, advanced together by fixed-step RK4: the largest Lyapunov
/// exponent of every lane at once. Each lane is bit for bit the
/// [`ScalarTangent`] run of the same inputs (the one-vector stepper of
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
const PENDING: usize = 16;

/// The sums of `ln` growth factors of every lane.
#[derive(Debug, Clone, Copy)]
struct Growth<const L: usize> {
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
    fn new() -> Self {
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
    fn push(&mut self, r: [f64; L], active: &[bool; L], since: u64) {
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
    fn folded(&self) -> ([f64; L], [bool; L]) {
        let (mut logs, mut broken) = (self.logs, self.broken);
        for r in &self.pending[..self.n_pending] {
            for l in 0..L {
                broken[l] |= !(r[l] > 0.0 && r[l].is_finite());
                logs[l] += r[l].ln();
            }
        }
        (logs, broken)
    }

    fn lambda1(&self, h: f64) -> [Option<f64>; L] {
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

/// The scalar counterpart of one [`EnsembleTangent`] lane: the state and
/// one tangent vector advanced by RK4 (the stepper of
/// [`classified_orbit`](crate::classified_orbit)), checked by
/// [`EscapeBound::step`], renormalised on the same schedule. The reference
/// the lanes are tested against, and the engine for a single trajectory.
#[derive(Debug, Clone)]
pub struct ScalarTangent<S, const N: usize> {
    st: VectorStepper<S, N>,
    bound: EscapeBound,
    escape: Option<Escape<N>>,
    h: f64,
    renorm: u64,
    since: u64,
    growth: Growth<1>,
}

impl<S: Jacobian<N>, const N: usize> ScalarTangent<S, N> {
    /// Start at `(t0, x0)` with tangent vector `v0`, step `opts.dt`.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] for bad options
    /// ([`EnsembleOptions::validate`]), a non-finite `t0` or a non-finite
    /// component of `v0`.
    pub fn new(
        sys: S,
        t0: f64,
        x0: [f64; N],
        v0: [f64; N],
        opts: &EnsembleOptions,
    ) -> Result<Self, AnalysisError> {
        opts.validate()?;
        require_finite("t0", t0)?;
        require_finite_vectors(v0.iter())?;
        let grid = Grid::new(sys.sin_cos_omega(), t0, opts.dt);
        Ok(Self {
            escape: opts.escape.check_initial(t0, &x0),
            st: VectorStepper::on_grid(sys, grid, x0, v0),
            bound: opts.escape,
            h: opts.dt,
            renorm: opts.renorm_steps(),
            since: 0,
            growth: Growth::new(),
        })
    }

    /// Go on from an [`Rk4Stepper`] with tangent vector `v0`, on its step
    /// grid and phase clock: the hand-off of
    /// [`classified_orbit`](crate::classified_orbit) (the state goes on
    /// bit for bit as the stepper's would), and the scalar counterpart of
    /// [`Ensemble::with_tangent`]. A state already out of `escape` is an
    /// escape at the stepper's time.
    ///
    /// # Options
    /// * `escape` — the escape bound of the steps from here.
    /// * `renorm_interval` — as [`EnsembleOptions::renorm_interval`].
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] if the stepper's `dt`, the bound or
    /// `renorm_interval` is not finite and positive, or a component of `v0`
    /// is not finite.
    pub fn from_rk4(
        st: Rk4Stepper<S, N>,
        v0: [f64; N],
        escape: EscapeBound,
        renorm_interval: f64,
    ) -> Result<Self, AnalysisError> {
        let opts = EnsembleOptions {
            dt: st.h(),
            escape,
            renorm_interval,
        };
        opts.validate()?;
        require_finite_vectors(v0.iter())?;
        let first = escape.check_initial(st.t(), st.state());
        let (sys, grid, x) = st.into_parts();
        Ok(Self {
            escape: first,
            st: VectorStepper::on_grid(sys, grid, x, v0),
            bound: escape,
            h: opts.dt,
            renorm: opts.renorm_steps(),
            since: 0,
            growth: Growth::new(),
        })
    }

    /// One step (nothing once escaped); returns `true` if it escaped at
    /// this step.
    pub fn step(&mut self) -> bool {
        if self.escape.is_some() {
            return false;
        }
        if let Err(e) = self.bound.step(&mut self.st) {
            self.escape = Some(e);
            return true;
        }
        self.since += 1;
        if self.since == self.renorm {
            self.renormalise();
        }
        false
    }

    /// Normalise the vector now; returns its length before.
    pub fn renormalise(&mut self) -> f64 {
        let r = self.st.renormalise();
        self.growth.push([r], &[true], self.since);
        self.since = 0;
        r
    }

    /// The state (the last finite one after an escape).
    pub fn state(&self) -> [f64; N] {
        match self.escape {
            Some(e) => e.last_state,
            None => *self.st.state(),
        }
    }

    /// The tangent vector.
    pub fn vector(&self) -> [f64; N] {
        self.st.v
    }

    /// The escape, if any.
    pub fn escape(&self) -> Option<&Escape<N>> {
        self.escape.as_ref()
    }

    /// The sum of `ln` growth factors.
    pub fn log_growth(&self) -> f64 {
        self.growth.folded().0[0]
    }

    /// `λ1` as [`EnsembleTangent::lambda1`] computes it.
    pub fn lambda1(&self) -> Option<f64> {
        self.growth.lambda1(self.h)[0]
    }
}
