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
//! numbers, which the compiler turns into packed AVX2/FMA instructions
//! under the workspace's `x86-64-v3` target (stable Rust, no SIMD crate, no
//! `std::simd`). A system says how to evaluate its right-hand side on all
//! lanes at once through [`LaneSystem`] (and its tangent map through
//! [`LaneJacobian`]); [`PerLane`] gives both to an array of any scalar
//! [`OdeSystem`]s, lane by lane (slow but correct).
//!
//! **Each lane is bit for bit the scalar integration.** The arithmetic is
//! that of [`Rk4Stepper`](crate::Rk4Stepper) (state) and of the one-vector
//! tangent stepper behind [`classified_orbit`](crate::classified_orbit)
//! (state and vector), in the same order with the same fused
//! multiply-adds ([`mul_add`]): times `t0 + n h` per lane; for a system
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
//! cannot be skipped) and then discarded.
//!
//! # Design and cost
//! A lane array (`[[f64; L]; N]`) that LLVM vectorises was chosen over a
//! SIMD crate: it needs no dependency, works for any `L`, and reproduces
//! the scalar arithmetic exactly because each lane *is* the scalar
//! expression. Measured with `cargo bench -p fuel-slosh-model --bench
//! ensemble` on the paper's model (2-core x86-64-v3 machine shared with
//! other builds, ns per trajectory-step, escape check included):
//!
//! | engine | scalar | L = 4 | L = 8 |
//! |---|---|---|---|
//! | state ([`Ensemble`]) | 21 | 5.4 | 3.2 |
//! | state + 1 vector ([`EnsembleTangent`]) | 41 | 8.6 | 6.1 |
//!
//! An RK4 step is one long dependency chain (each stage needs the last),
//! so the scalar step is bound by latency, not by arithmetic. With `L = 4`
//! every component is one 256-bit register and the chain is as long as the
//! scalar one, so the gain is about the lane count; with `L = 8` each
//! component is two independent registers whose chains interleave and fill
//! the FMA pipelines, which is why `L = 8` wins. Beyond that the lanes no
//! longer fit the 16 vector registers.

use crate::error::{require_finite, require_positive, AnalysisError};
use crate::escape::{describe, Escape, EscapeBound, Outcome};
use crate::rk4::{Grid, PHASE_RESYNC_STEPS};
use crate::stepper::Stepper;
use crate::system::{Jacobian, OdeSystem};
use crate::tangent::VectorStepper;
use crate::vector::mul_add;

/// `L` states of dimension `N` as a structure of arrays: `x[i][l]` is
/// component `i` of lane `l`.
pub type Lanes<const N: usize, const L: usize> = [[f64; L]; N];

/// An `N`-dimensional ODE evaluated on `L` lanes at once, each lane with
/// its own parameters: the capability [`Ensemble`] needs.
///
/// Implement it for a system whose parameters are lane arrays, writing
/// each lane's arithmetic exactly as the scalar
/// [`OdeSystem::rhs_at_phase`] does (same order, same [`mul_add`]s), so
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

/// `(sin ω_l t, cos ω_l t)` of every lane at the stage times of the current
/// step: the lane form of the scalar phase clock of
/// [`Rk4Stepper`](crate::Rk4Stepper), with the same arithmetic.
#[derive(Debug, Clone, Copy)]
struct LaneClock<const L: usize> {
    omega: [f64; L],
    /// `cos ω_l h/2`
    ch: [f64; L],
    /// `sin ω_l h/2`
    sh: [f64; L],
    /// `sin ω_l t_n`
    s: [f64; L],
    /// `cos ω_l t_n`
    c: [f64; L],
}

type Phase<const L: usize> = ([f64; L], [f64; L]);

impl<const L: usize> LaneClock<L> {
    fn new(omega: [f64; L], t0: &[f64; L], h: f64) -> Self {
        let mut k = Self {
            omega,
            ch: [0.0; L],
            sh: [0.0; L],
            s: [0.0; L],
            c: [0.0; L],
        };
        #[allow(clippy::needless_range_loop)] // four arrays indexed by lane
        for l in 0..L {
            (k.sh[l], k.ch[l]) = (0.5 * omega[l] * h).sin_cos();
            (k.s[l], k.c[l]) = (omega[l] * t0[l]).sin_cos();
        }
        k
    }

    #[inline(always)]
    fn rotate(&self, p: &Phase<L>) -> Phase<L> {
        let (s, c) = p;
        (
            std::array::from_fn(|l| s[l] * self.ch[l] + c[l] * self.sh[l]),
            std::array::from_fn(|l| c[l] * self.ch[l] - s[l] * self.sh[l]),
        )
    }

    /// Phases at the start, middle and end of the current step.
    #[inline(always)]
    fn stages(&self) -> [Phase<L>; 3] {
        let now = (self.s, self.c);
        let mid = self.rotate(&now);
        let end = self.rotate(&mid);
        [now, mid, end]
    }

    #[inline(always)]
    fn advance(&mut self, end: Phase<L>, n_next: u64, t0: &[f64; L], h: f64) {
        if n_next % PHASE_RESYNC_STEPS == 0 {
            self.resync(n_next, t0, h);
        } else {
            (self.s, self.c) = end;
        }
    }

    #[cold]
    #[inline(never)]
    fn resync(&mut self, n_next: u64, t0: &[f64; L], h: f64) {
        #[allow(clippy::needless_range_loop)] // four arrays indexed by lane
        for l in 0..L {
            let t_next = t0[l] + n_next as f64 * h;
            (self.s[l], self.c[l]) = (self.omega[l] * t_next).sin_cos();
        }
    }
}

#[inline(always)]
fn axpy_lanes<const N: usize, const L: usize>(
    x: &Lanes<N, L>,
    a: f64,
    k: &Lanes<N, L>,
) -> Lanes<N, L> {
    std::array::from_fn(|i| std::array::from_fn(|l| mul_add(a, k[i][l], x[i][l])))
}

/// The step grid `t_l + n h` of every lane, its phase clock, and the lane
/// bookkeeping of escapes: the part both engines share.
#[derive(Debug, Clone)]
struct LaneCore<const N: usize, const L: usize> {
    t0: [f64; L],
    h: f64,
    h2: f64,
    h6: f64,
    n: u64,
    clock: Option<LaneClock<L>>,
    bound: EscapeBound,
    /// `max_norm²`
    m2: f64,
    x: Lanes<N, L>,
    escapes: [Option<Escape<N>>; L],
    any_frozen: bool,
    /// `true` for a lane still integrating.
    active: [bool; L],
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
        let escapes: [Option<Escape<N>>; L] =
            std::array::from_fn(|l| opts.escape.check_initial(t0[l], &x0[l]));
        let mut x = to_lanes(x0);
        for (l, e) in escapes.iter().enumerate() {
            if let Some(e) = e {
                set_lane(&mut x, l, &e.last_state);
            }
        }
        Ok(Self {
            t0,
            h,
            h2: 0.5 * h,
            h6: h / 6.0,
            n: 0,
            clock: omega.map(|w| LaneClock::new(w, &t0, h)),
            bound: opts.escape,
            m2: opts.escape.max_norm * opts.escape.max_norm,
            x,
            any_frozen: escapes.iter().any(Option::is_some),
            active: std::array::from_fn(|l| escapes[l].is_none()),
            escapes,
        })
    }

    /// One RK4 step of every lane's state (frozen lanes included; the
    /// caller discards them): the new states, the stage times and states.
    #[inline(always)]
    fn rk4<S: LaneSystem<N, L> + ?Sized>(&mut self, s: &S) -> (Lanes<N, L>, Stages<N, L>) {
        let nf = self.n as f64;
        let (h, h2, h6) = (self.h, self.h2, self.h6);
        let t: [f64; L] = std::array::from_fn(|l| self.t0[l] + nf * h);
        let tm: [f64; L] = std::array::from_fn(|l| t[l] + h2);
        let te: [f64; L] = std::array::from_fn(|l| t[l] + h);
        let x = self.x;
        let (f1, f2, f3, f4, x2, x3, x4);
        match self.clock {
            Some(ref mut c) => {
                let [p0, p1, p2] = c.stages();
                f1 = s.rhs_at_phase_lanes(&t, &p0.0, &p0.1, &x);
                x2 = axpy_lanes(&x, h2, &f1);
                f2 = s.rhs_at_phase_lanes(&tm, &p1.0, &p1.1, &x2);
                x3 = axpy_lanes(&x, h2, &f2);
                f3 = s.rhs_at_phase_lanes(&tm, &p1.0, &p1.1, &x3);
                x4 = axpy_lanes(&x, h, &f3);
                f4 = s.rhs_at_phase_lanes(&te, &p2.0, &p2.1, &x4);
                c.advance(p2, self.n + 1, &self.t0, h);
            }
            None => {
                f1 = s.rhs_lanes(&t, &x);
                x2 = axpy_lanes(&x, h2, &f1);
                f2 = s.rhs_lanes(&tm, &x2);
                x3 = axpy_lanes(&x, h2, &f2);
                f3 = s.rhs_lanes(&tm, &x3);
                x4 = axpy_lanes(&x, h, &f3);
                f4 = s.rhs_lanes(&te, &x4);
            }
        }
        self.n += 1;
        // `combine` of rk4.rs, lane by lane
        let new = std::array::from_fn(|i| {
            std::array::from_fn(|l| {
                let early = mul_add(2.0, f2[i][l] + f3[i][l], f1[i][l]);
                mul_add(h6, f4[i][l], mul_add(h6, early, x[i][l]))
            })
        });
        (new, ([t, tm, te], [x, x2, x3, x4]))
    }

    /// Keep the frozen lanes of `new` at their values in `old`.
    #[inline(always)]
    fn keep_frozen(&self, new: &mut Lanes<N, L>, old: &Lanes<N, L>) {
        if self.any_frozen {
            for i in 0..N {
                for l in 0..L {
                    if !self.active[l] {
                        new[i][l] = old[i][l];
                    }
                }
            }
        }
    }

    /// Store the new states (frozen lanes kept), then check every active
    /// lane against the bound; returns whether a lane escaped at this step.
    #[inline(always)]
    fn accept(&mut self, mut new: Lanes<N, L>, old: &Lanes<N, L>) -> bool {
        self.keep_frozen(&mut new, old);
        self.x = new;
        // `norm_sq` of vector.rs (the same sum in the same order) per lane
        let n2: [f64; L] = std::array::from_fn(|l| {
            let mut s = -0.0;
            for xi in &self.x {
                s += xi[l] * xi[l];
            }
            s
        });
        let mut out = false;
        for (n2, active) in n2.iter().zip(&self.active) {
            #[allow(clippy::neg_cmp_op_on_partial_ord)] // a NaN norm counts as outside
            let outside = !(*n2 <= self.m2);
            out |= outside & active;
        }
        if out {
            self.freeze(old);
        }
        out
    }

    /// Describe and freeze every active lane out of bounds, exactly as
    /// [`EscapeBound::step`] describes a scalar escape.
    #[cold]
    #[inline(never)]
    fn freeze(&mut self, old: &Lanes<N, L>) {
        for l in 0..L {
            if !self.active[l] {
                continue;
            }
            let now = lane(&self.x, l);
            if let Some(reason) = self.bound.check(&now) {
                let t = self.t0[l] + self.n as f64 * self.h;
                let t_prev = self.t0[l] + self.n.saturating_sub(1) as f64 * self.h;
                let e = describe(reason, (t, now), (t_prev, lane(old, l)), None);
                set_lane(&mut self.x, l, &e.last_state);
                self.escapes[l] = Some(e);
                self.active[l] = false;
                self.any_frozen = true;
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
            None => self.t0[l] + self.n as f64 * self.h,
        }
    }
}

macro_rules! lane_accessors {
    () => {
        /// Steps taken by the ensemble (a frozen lane stopped earlier).
        #[inline]
        pub fn steps(&self) -> u64 {
            self.core.n
        }

        /// The step size.
        pub fn h(&self) -> f64 {
            self.core.h
        }

        /// The lane system.
        pub fn system(&self) -> &S {
            &self.sys
        }

        /// All states as a structure of arrays (`states()[i][l]`: component
        /// `i` of lane `l`); a frozen lane holds the `last_state` of its
        /// [`Escape`].
        #[inline]
        pub fn states(&self) -> &Lanes<N, L> {
            &self.core.x
        }

        /// The state of lane `l` (`None` if `l >= L`); a frozen lane holds
        /// the `last_state` of its [`Escape`].
        pub fn lane_state(&self, l: usize) -> Option<[f64; N]> {
            (l < L).then(|| lane(&self.core.x, l))
        }

        /// The time of lane `l`: `t0_l + n h`, or for a frozen lane the
        /// time of its last finite state (`None` if `l >= L`).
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
            self.core.active.iter().filter(|a| **a).count()
        }
    };
}

/// `L` trajectories of a [`LaneSystem`] advanced together by fixed-step
/// RK4, each lane bit for bit an [`Rk4Stepper`](crate::Rk4Stepper) run
/// checked by [`EscapeBound::step`] (see the [module docs](mod@crate::ensemble)).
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
    #[inline(always)]
    pub fn step(&mut self) -> bool {
        let old = self.core.x;
        let (new, _) = self.core.rk4(&self.sys);
        self.core.accept(new, &old)
    }

    /// `steps` steps ([`step`](Ensemble::step)), stopping early once every
    /// lane has escaped.
    pub fn run(&mut self, steps: u64) {
        for _ in 0..steps {
            if self.step() && self.active() == 0 {
                return;
            }
        }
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
    renorm: u64,
    since: u64,
    growth: Growth<L>,
}

/// The sums of `ln` growth factors of every lane.
#[derive(Debug, Clone, Copy)]
struct Growth<const L: usize> {
    logs: [f64; L],
    /// Steps covered by `logs`.
    steps: [u64; L],
    /// A growth factor was zero or not finite.
    broken: [bool; L],
}

impl<const L: usize> Growth<L> {
    fn new() -> Self {
        Self {
            logs: [0.0; L],
            steps: [0; L],
            broken: [false; L],
        }
    }

    /// Fold in the growth factor `r` of lane `l` over `since` steps.
    #[inline]
    fn add(&mut self, l: usize, r: f64, since: u64) {
        self.broken[l] |= !(r > 0.0 && r.is_finite());
        self.logs[l] += r.ln();
        self.steps[l] += since;
    }

    fn lambda1(&self, l: usize, h: f64) -> Option<f64> {
        (!self.broken[l] && self.steps[l] > 0).then(|| self.logs[l] / (self.steps[l] as f64 * h))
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
        if let Some(bad) = v0.iter().flatten().find(|c| !c.is_finite()) {
            return Err(AnalysisError::invalid("v0", bad, "finite components"));
        }
        Ok(Self {
            sys,
            core,
            v: to_lanes(&v0),
            renorm: opts.renorm_steps(),
            since: 0,
            growth: Growth::new(),
        })
    }

    /// One RK4 step of the state and the vector of every active lane, the
    /// escape check of every lane, and, every
    /// [`EnsembleOptions::renorm_steps`] steps, the renormalisation of the
    /// vectors; returns `true` if a lane escaped at this step.
    #[inline(always)]
    pub fn step(&mut self) -> bool {
        let old = self.core.x;
        let (new, (ts, xs)) = self.core.rk4(&self.sys);
        let (h, h2, h6) = (self.core.h, self.core.h2, self.core.h6);
        let s = &self.sys;
        let v = self.v;
        // the tangent step of `VectorStepper`, lane by lane
        let a1 = s.tangent_lanes(&ts[0], &xs[0], &v);
        let a2 = s.tangent_lanes(&ts[1], &xs[1], &axpy_lanes(&v, h2, &a1));
        let a3 = s.tangent_lanes(&ts[1], &xs[2], &axpy_lanes(&v, h2, &a2));
        let a4 = s.tangent_lanes(&ts[2], &xs[3], &axpy_lanes(&v, h, &a3));
        let mut vn: Lanes<N, L> = std::array::from_fn(|i| {
            std::array::from_fn(|l| {
                let acc = mul_add(2.0, a2[i][l] + a3[i][l], a1[i][l]) + a4[i][l];
                mul_add(h6, acc, v[i][l])
            })
        });
        self.core.keep_frozen(&mut vn, &v);
        self.v = vn;
        let escaped = self.core.accept(new, &old);
        self.since += 1;
        if self.since == self.renorm {
            self.renormalise();
        }
        escaped
    }

    /// `steps` steps ([`step`](EnsembleTangent::step)), stopping early once
    /// every lane has escaped.
    pub fn run(&mut self, steps: u64) {
        for _ in 0..steps {
            if self.step() && self.active() == 0 {
                return;
            }
        }
    }

    /// Normalise the vector of every active lane now and fold the log of
    /// its length before into [`log_growth`](EnsembleTangent::log_growth);
    /// the next scheduled renormalisation comes
    /// [`EnsembleOptions::renorm_steps`] steps later. Returns the lengths
    /// (0 for frozen lanes).
    pub fn renormalise(&mut self) -> [f64; L] {
        let mut r = [0.0; L];
        for (l, rl) in r.iter_mut().enumerate() {
            if !self.core.active[l] {
                continue;
            }
            // `VectorStepper::renormalise`, lane by lane
            let mut n2 = -0.0;
            for vi in &self.v {
                n2 += vi[l] * vi[l];
            }
            let n = f64::sqrt(n2);
            if n > 0.0 && n.is_finite() {
                let inv = 1.0 / n;
                for vi in self.v.iter_mut() {
                    vi[l] *= inv;
                }
            }
            self.growth.add(l, n, self.since);
            *rl = n;
        }
        self.since = 0;
        r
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
        self.growth.logs
    }

    /// Per lane, `λ1 = log_growth / (steps renormalised × h)`: `None` before
    /// the first renormalisation, or if a growth factor was zero or not
    /// finite.
    pub fn lambda1(&self) -> [Option<f64>; L] {
        std::array::from_fn(|l| self.growth.lambda1(l, self.core.h))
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
        if let Some(bad) = v0.iter().find(|c| !c.is_finite()) {
            return Err(AnalysisError::invalid("v0", bad, "finite components"));
        }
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
        self.growth.add(0, r, self.since);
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
        self.growth.logs[0]
    }

    /// `λ1` as [`EnsembleTangent::lambda1`] computes it.
    pub fn lambda1(&self) -> Option<f64> {
        self.growth.lambda1(0, self.h)
    }

}
