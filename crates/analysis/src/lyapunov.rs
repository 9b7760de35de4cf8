//! The Lyapunov spectrum of an ODE: the long-run exponential rates at which
//! a trajectory's tangent space stretches and contracts.
//!
//! For `ẋ = f(t, x)` with Jacobian `J = ∂f/∂x`, a tangent vector obeys the
//! variational equation `v̇ = J(t, x(t)) v`. The exponents
//! `λ1 ≥ λ2 ≥ … ≥ λn` are the growth rates of `k`-dimensional volumes in
//! tangent space: `λ1 + … + λk = lim (1/T) ln vol_k(T)`. Their sum over all
//! `n` equals the time average of the divergence `∇·f = tr J` (Liouville's
//! formula), which [`lyapunov_spectrum`] reports as an accuracy check.
//!
//! # Method
//! Benettin, Galgani, Giorgilli & Strelcyn (1980), *Meccanica* 15, 9–30;
//! the continuous-time QR form of Geist, Parlitz & Lauterborn (1990),
//! *Prog. Theor. Phys.* 83, 875. The state and `k` tangent vectors are
//! integrated together with classical RK4 (step `dt`), the tangent vectors
//! through the system's tangent map [`OdeSystem::tangent`] (`J v` without
//! forming `J` when the system provides it). Every `Δt` (a whole number of
//! steps) the vectors are re-orthonormalised by a QR factorisation
//! `V = Q R` (modified Gram–Schmidt on stack arrays, [`crate::qr`]) and
//! replaced by `Q`; then
//!
//! ```text
//! λ_j = (1 / (M Δt)) Σ_{m=1..M} ln R_jj(m)
//! ```
//!
//! over the `M` intervals of the averaging window. During the transient the
//! vectors are re-orthonormalised but nothing is accumulated, so both the
//! state (onto the attractor) and the basis (onto the Oseledets directions)
//! settle before averaging starts. Products of consecutive `R_jj` are
//! accumulated and their logarithm taken only when they leave
//! `[1e-100, 1e100]` (and at batch and history boundaries), which removes
//! most `ln` calls from the loop without changing the result beyond
//! rounding.
//!
//! Because the RK4 tangent propagator is exactly the derivative of the RK4
//! map, the exponents are those of the discrete RK4 flow: for a linear
//! system `ẋ = A x` they are `ln|R(h a_i)| / h` with `R(z) = 1 + z + z²/2 +
//! z³/6 + z⁴/24` and `a_i` the eigenvalues of `A` — `a_i + O(h⁴ a_i⁵)`.
//!
//! # Uncertainty: batch means
//! The averaging window is split into `batches` consecutive batches of equal
//! length; `uncertainty[j]` is the standard error of the mean over batches,
//! `s_j / √B` with `s_j` the sample standard deviation of the `B` batch
//! estimates. This assumes batches long compared with the correlation time
//! of the local stretching rates (for chaotic attractors a few hundred
//! characteristic times per batch suffices); it does not capture the
//! systematic `O(1/T)` bias of a finite window, nor the dependence on the
//! initial condition if several attractors coexist.
//!
//! # Forced systems and the exponent "λ ≈ 0"
//! An autonomous flow with a bounded, non-stationary trajectory has one
//! exponent exactly zero (the direction of the flow, `v = f(x)`). A
//! *forced* `n`-dimensional system `ẋ = f(t, x)` has no such guarantee:
//! its `n` exponents (computed by [`lyapunov_spectrum`]) are those of the
//! stroboscopic map, and none need be zero. Its **autonomous extension**,
//! `(ẋ, ṡ) = (f(s, x), 1)` with the forcing phase `s` as an extra state,
//! has `n + 1` exponents: the `n` above and one exactly zero (the `s`
//! direction). [`lyapunov_spectrum_extended`] computes that spectrum, with
//! tangent map `(v, w) ↦ (J v + w ∂f/∂t, 0)` using
//! [`OdeSystem::time_derivative`].
//!
//! So a statement like "the second exponent is approximately zero, as
//! expected for a forced system where one exponent corresponds to the phase
//! of the drive" can only refer to the `n + 1` exponents of the extended
//! system; for the `n` exponents of the forced system itself a zero is a
//! coincidence (or a sign of quasi-periodicity), not an expectation. Both
//! spectra have the same sum, `⟨∇·f⟩`, since the phase direction adds zero
//! to the trace.
//!
//! Starting the extended system from the identity basis would put the phase
//! direction last and keep it there, so the exact zero would be placed in
//! the last slot by construction whatever its true rank. The default
//! [`InitialBasis::Random`] (a seeded random orthonormal basis) lets
//! Gram–Schmidt order every exponent, the zero included, by its rate.
//!
//! # Ordering
//! Exponents are returned in Gram–Schmidt order, which is decreasing once
//! the basis has converged; they are not re-sorted (so that history,
//! uncertainty and batches stay aligned with them).

use crate::error::{require_finite, require_positive, AnalysisError};
use crate::escape::{Escape, EscapeBound, Outcome};
use crate::qr::{orthonormalise_columns, qr_mgs};
use crate::rk4::{combine, PhaseClock};
use crate::system::OdeSystem;
use crate::vector::{axpy, mul_add};

/// The tangent basis the computation starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InitialBasis {
    /// The first `k` unit vectors `e_1 … e_k`.
    Identity,
    /// The first `k` columns of a random orthonormal matrix: Gaussian
    /// entries from a SplitMix64 generator seeded with `seed`, then QR.
    /// Deterministic for a given seed on every platform.
    Random {
        /// Generator seed.
        seed: u64,
    },
}

impl Default for InitialBasis {
    fn default() -> Self {
        InitialBasis::Random { seed: 1 }
    }
}

/// Options of [`lyapunov_spectrum`] and [`lyapunov_spectrum_extended`].
///
/// # Options
/// * `dt` — RK4 step. Default `0.01`.
/// * `reorth_interval` — `Δt`, time between re-orthonormalisations, rounded
///   to a whole number (≥ 1) of steps. Default `0.1` (10 steps). It must be
///   short enough that `exp((λ1 − λk) Δt)` stays moderate (the vectors'
///   condition number), and `exp(|λ| Δt)` far from overflow.
/// * `transient` — time integrated (and re-orthonormalised) before
///   averaging starts; rounded to whole intervals. Default `100`.
/// * `averaging` — length of the averaging window, rounded up so that each
///   batch holds the same whole number of intervals. Default `1000`.
/// * `k` — number of exponents (the `k` largest), `None` for all. Default
///   `None`.
/// * `basis` — initial tangent basis. Default
///   `InitialBasis::Random { seed: 1 }`.
/// * `batches` — number of batches for the batch-means uncertainty (≥ 2).
///   Default `10`.
/// * `history_points` — how many running estimates to keep, evenly spaced
///   over the averaging window (0 for none). Default `100`.
/// * `escape` — when the trajectory counts as escaped. Default
///   [`EscapeBound::default`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovOptions {
    /// RK4 step.
    pub dt: f64,
    /// Time between re-orthonormalisations (`Δt`).
    pub reorth_interval: f64,
    /// Transient before averaging.
    pub transient: f64,
    /// Averaging window.
    pub averaging: f64,
    /// Number of exponents, `None` for all.
    pub k: Option<usize>,
    /// Initial tangent basis.
    pub basis: InitialBasis,
    /// Batches for the uncertainty.
    pub batches: usize,
    /// Running estimates kept.
    pub history_points: usize,
    /// Escape bound.
    pub escape: EscapeBound,
}

impl Default for LyapunovOptions {
    fn default() -> Self {
        Self {
            dt: 0.01,
            reorth_interval: 0.1,
            transient: 100.0,
            averaging: 1000.0,
            k: None,
            basis: InitialBasis::default(),
            batches: 10,
            history_points: 100,
            escape: EscapeBound::default(),
        }
    }
}

/// One running estimate: the exponents averaged from the start of the
/// averaging window to time `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryPoint {
    /// Absolute time (the averaging window starts at
    /// `t0 + transient_time`).
    pub t: f64,
    /// Running estimates, in the order of [`LyapunovSpectrum::exponents`].
    pub exponents: Vec<f64>,
}

/// A converged Lyapunov spectrum and what is needed to judge it.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovSpectrum<const N: usize> {
    /// The exponents, in Gram–Schmidt order (decreasing once converged).
    pub exponents: Vec<f64>,
    /// Standard error of each exponent from batch means.
    pub uncertainty: Vec<f64>,
    /// The estimate of each batch: `batch_means[b][j]`.
    pub batch_means: Vec<Vec<f64>>,
    /// Time average of `∇·f = tr J` over the averaging window (sampled at
    /// the start of every re-orthonormalisation interval).
    pub divergence: f64,
    /// `Σ λ − ⟨∇·f⟩`: should be near zero; `None` unless all exponents were
    /// computed.
    pub sum_minus_divergence: Option<f64>,
    /// Running estimates over the averaging window.
    pub history: Vec<HistoryPoint>,
    /// Length of the transient actually integrated.
    pub transient_time: f64,
    /// Length of the averaging window actually integrated.
    pub averaging_time: f64,
    /// The re-orthonormalisation interval actually used (whole steps).
    pub interval: f64,
    /// Time at the end of the run.
    pub end_time: f64,
    /// State at the end of the run (useful to continue along a branch).
    pub end_state: [f64; N],
}

/// How a spectrum computation ended.
#[derive(Debug, Clone, PartialEq)]
pub enum LyapunovOutcome<const N: usize> {
    /// The run finished: the spectrum.
    Completed(LyapunovSpectrum<N>),
    /// The trajectory left the escape bound (or became non-finite) at
    /// `escape.t`; no exponents exist for it.
    Escaped(Escape<N>),
    /// The state stayed bounded but the tangent vectors overflowed,
    /// underflowed or became linearly dependent between two
    /// re-orthonormalisations (first seen at `t`): shorten
    /// `reorth_interval`.
    TangentBreakdown {
        /// When it was detected.
        t: f64,
    },
}

impl<const N: usize> LyapunovOutcome<N> {
    /// The spectrum, if the run completed.
    pub fn spectrum(&self) -> Option<&LyapunovSpectrum<N>> {
        match self {
            LyapunovOutcome::Completed(s) => Some(s),
            _ => None,
        }
    }

    /// The escape, if the trajectory escaped.
    pub fn escape(&self) -> Option<&Escape<N>> {
        match self {
            LyapunovOutcome::Escaped(e) => Some(e),
            _ => None,
        }
    }

    /// As an integration [`Outcome`] (a tangent breakdown counts as
    /// completed: the trajectory itself did not escape).
    pub fn trajectory_outcome(&self) -> Outcome<N> {
        match self {
            LyapunovOutcome::Escaped(e) => Outcome::Escaped(*e),
            _ => Outcome::Completed,
        }
    }
}

/// The state of a system and `k ≤ M` tangent vectors, advanced together by
/// fixed-step RK4: the engine of [`lyapunov_spectrum`], public for
/// benchmarks and for users who want their own averaging.
///
/// `M` is the tangent-space dimension: `M = N` for the system itself,
/// `M = N + 1` for its autonomous extension (the last tangent component is
/// the forcing phase, constant between re-orthonormalisations; see the
/// module docs). Any other `M` is a compile-time error.
///
/// The vectors are stored as the columns of an `M × M` row-major matrix
/// (`vectors()[i][j]` = component `i` of vector `j`), so each RK4 stage is
/// lane-wise arithmetic on rows; only columns `0..k` are active.
#[derive(Debug, Clone)]
pub struct TangentStepper<S, const N: usize, const M: usize> {
    sys: S,
    t0: f64,
    h: f64,
    h2: f64,
    h6: f64,
    n: u64,
    x: [f64; N],
    v: [[f64; M]; M],
    k: usize,
    clock: Option<PhaseClock>,
}

impl<S: OdeSystem<N>, const N: usize, const M: usize> TangentStepper<S, N, M> {
    const EXTENDED: bool = {
        assert!(
            M == N || M == N + 1,
            "TangentStepper: M must be N (the system) or N + 1 (its autonomous extension)"
        );
        M == N + 1
    };

    /// Start at `(t0, x0)` with step `h`, tangent vectors the first `k`
    /// columns of `basis` (`k` is clamped to `1..=M`). Nothing is validated
    /// here: see [`lyapunov_spectrum`].
    pub fn new(sys: S, t0: f64, x0: [f64; N], h: f64, basis: [[f64; M]; M], k: usize) -> Self {
        let _ = Self::EXTENDED;
        let k = k.clamp(1, M);
        let mut v = [[0.0; M]; M];
        for (vi, bi) in v.iter_mut().zip(&basis) {
            vi[..k].copy_from_slice(&bi[..k]);
        }
        let clock = sys.harmonic_forcing().map(|w| PhaseClock::new(w, t0, h));
        Self {
            sys,
            t0,
            h,
            h2: 0.5 * h,
            h6: h / 6.0,
            n: 0,
            x: x0,
            v,
            k,
            clock,
        }
    }

    /// Current time `t0 + n h`.
    #[inline]
    pub fn t(&self) -> f64 {
        self.t0 + self.n as f64 * self.h
    }

    /// Current state.
    #[inline]
    pub fn state(&self) -> &[f64; N] {
        &self.x
    }

    /// Current tangent vectors (columns `0..k`).
    #[inline]
    pub fn vectors(&self) -> &[[f64; M]; M] {
        &self.v
    }

    /// Number of active tangent vectors.
    pub fn k(&self) -> usize {
        self.k
    }

    /// Steps taken.
    #[inline]
    pub fn steps(&self) -> u64 {
        self.n
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.sys
    }

    /// The tangent map applied to every column of `v` at `(t, x)`: lane-wise
    /// code (row `i` holds component `i` of every vector). Inactive columns
    /// are zero and stay zero.
    #[inline(always)]
    fn tangent_stage(&self, t: f64, x: &[f64; N], v: &[[f64; M]; M]) -> [[f64; M]; M] {
        let s = &self.sys;
        let dfdt = if Self::EXTENDED {
            s.time_derivative(t, x)
        } else {
            [0.0; N]
        };
        let mut a = [[0.0; M]; M];
        for j in 0..M {
            let vj: [f64; N] = std::array::from_fn(|i| v[i][j]);
            let tj = s.tangent(t, x, &vj);
            if Self::EXTENDED {
                let w = v[M - 1][j];
                for i in 0..N {
                    a[i][j] = mul_add(w, dfdt[i], tj[i]);
                }
            } else {
                for i in 0..N {
                    a[i][j] = tj[i];
                }
            }
        }
        a
    }

    /// One RK4 step of the state; returns the stage times and states.
    #[inline(always)]
    fn state_step(&mut self) -> ([f64; 4], [[f64; N]; 4]) {
        let t = self.t();
        let (h, h2, h6) = (self.h, self.h2, self.h6);
        let x = self.x;
        let s = &self.sys;
        let (f1, f2, f3, f4, x2, x3, x4);
        match self.clock {
            Some(ref mut c) => {
                let [p0, p1, p2] = c.stages();
                f1 = s.rhs_at_phase(t, p0, &x);
                x2 = axpy(&x, h2, &f1);
                f2 = s.rhs_at_phase(t + h2, p1, &x2);
                x3 = axpy(&x, h2, &f2);
                f3 = s.rhs_at_phase(t + h2, p1, &x3);
                x4 = axpy(&x, h, &f3);
                f4 = s.rhs_at_phase(t + h, p2, &x4);
                c.advance(p2, self.n + 1, self.t0 + (self.n + 1) as f64 * h);
            }
            None => {
                f1 = s.rhs(t, &x);
                x2 = axpy(&x, h2, &f1);
                f2 = s.rhs(t + h2, &x2);
                x3 = axpy(&x, h2, &f2);
                f3 = s.rhs(t + h2, &x3);
                x4 = axpy(&x, h, &f3);
                f4 = s.rhs(t + h, &x4);
            }
        }
        self.x = combine(&x, h6, &f1, &f2, &f3, &f4);
        self.n += 1;
        ([t, t + h2, t + h2, t + h], [x, x2, x3, x4])
    }

    /// One RK4 step of the tangent vectors along the given stage states.
    /// The slopes are accumulated as they are computed (throughput, not
    /// latency, bounds this part), so only three `M × M` blocks are live.
    #[inline(always)]
    fn tangent_step(&mut self, ts: &[f64; 4], xs: &[[f64; N]; 4]) {
        let (h, h2, h6) = (self.h, self.h2, self.h6);
        let v = self.v;
        let rows = |v: &[[f64; M]; M], c: f64, a: &[[f64; M]; M]| -> [[f64; M]; M] {
            std::array::from_fn(|i| axpy(&v[i], c, &a[i]))
        };
        let a1 = self.tangent_stage(ts[0], &xs[0], &v);
        let a2 = self.tangent_stage(ts[1], &xs[1], &rows(&v, h2, &a1));
        let mut acc = rows(&a1, 2.0, &a2);
        let a3 = self.tangent_stage(ts[2], &xs[2], &rows(&v, h2, &a2));
        acc = rows(&acc, 2.0, &a3);
        let a4 = self.tangent_stage(ts[3], &xs[3], &rows(&v, h, &a3));
        acc = rows(&acc, 1.0, &a4);
        self.v = rows(&v, h6, &acc);
    }

    /// Take one RK4 step of the state and the tangent vectors.
    #[inline(always)]
    pub fn step(&mut self) {
        let (ts, xs) = self.state_step();
        self.tangent_step(&ts, &xs);
    }

    /// Re-orthonormalise the tangent vectors (modified Gram–Schmidt);
    /// returns the diagonal of `R` (growth factors; entries `k..M` are 0).
    ///
    /// Components below `1e-150` in magnitude are then set to zero. A unit
    /// vector carries no information at that level, but such components
    /// arise — and decay on into subnormal numbers, whose arithmetic is
    /// ~100× slower — whenever a Gram–Schmidt vector converges into an
    /// invariant subspace (e.g. the leading vectors of a chaotic autonomous
    /// extension, whose phase components decay like `exp(−λ2 t)`).
    #[inline(always)]
    pub fn reorthonormalise(&mut self) -> [f64; M] {
        let r = if self.k == M {
            orthonormalise_columns(&mut self.v, M)
        } else {
            orthonormalise_columns(&mut self.v, self.k)
        };
        for row in self.v.iter_mut() {
            for c in row.iter_mut() {
                if c.abs() < 1e-150 {
                    *c = 0.0;
                }
            }
        }
        r
    }

    /// `steps` RK4 steps, checking the escape bound after each, then a
    /// re-orthonormalisation: one interval of the Benettin algorithm.
    /// Returns the diagonal of `R`.
    ///
    /// # Errors
    /// The escape, if the state left the bound; the stepper then stands at
    /// the offending step.
    #[inline]
    pub fn run_interval(
        &mut self,
        steps: u64,
        escape: &EscapeBound,
    ) -> Result<[f64; M], Escape<N>> {
        for _ in 0..steps {
            let (t_prev, x_prev) = (self.t(), self.x);
            self.step();
            if let Some(reason) = escape.check(&self.x) {
                let (last_t, last_state) = match reason {
                    crate::EscapeReason::NonFinite => (t_prev, x_prev),
                    _ => (self.t(), self.x),
                };
                return Err(Escape {
                    t: self.t(),
                    last_t,
                    last_state,
                    reason,
                });
            }
        }
        Ok(self.reorthonormalise())
    }
}

/// A deterministic, platform-independent random orthonormal `M × M`
/// matrix (columns), or the identity.
fn initial_basis<const M: usize>(basis: InitialBasis) -> [[f64; M]; M] {
    let identity = std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))));
    let InitialBasis::Random { seed } = basis else {
        return identity;
    };
    // SplitMix64 (Steele, Lea & Flood 2014) and Box–Muller.
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let mut uniform = || ((next() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let mut a = [[0.0; M]; M];
    for row in a.iter_mut() {
        for v in row.iter_mut() {
            let (u1, u2) = (uniform(), uniform());
            // cos of an angle in [0, 2π): only + − × / and sqrt/ln/cos, whose
            // results are correctly rounded or near enough that the basis is
            // orthonormal to rounding on every platform; exact bitwise
            // equality across platforms is not needed.
            *v = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        }
    }
    qr_mgs(&a).map_or(identity, |(q, _)| q)
}

fn validate(opts: &LyapunovOptions, m: usize, t0: f64) -> Result<usize, AnalysisError> {
    require_positive("dt", opts.dt)?;
    require_positive("reorth_interval", opts.reorth_interval)?;
    require_positive("averaging", opts.averaging)?;
    require_positive("escape.max_norm", opts.escape.max_norm)?;
    require_finite("transient", opts.transient)?;
    require_finite("t0", t0)?;
    if opts.transient < 0.0 {
        return Err(AnalysisError::InvalidOption {
            option: "transient",
            value: opts.transient,
            requirement: ">= 0",
        });
    }
    if opts.batches < 2 {
        return Err(AnalysisError::InvalidOption {
            option: "batches",
            value: opts.batches as f64,
            requirement: ">= 2 (the uncertainty needs a spread)",
        });
    }
    let k = opts.k.unwrap_or(m);
    if k == 0 || k > m {
        return Err(AnalysisError::InvalidOption {
            option: "k",
            value: k as f64,
            requirement: "between 1 and the tangent-space dimension",
        });
    }
    Ok(k)
}

/// Sum of `ln` of the accumulated products into `logs`, resetting them;
/// `false` if a product is zero or not finite (tangent breakdown).
#[inline]
fn fold<const M: usize>(prod: &mut [f64; M], logs: &mut [f64; M], k: usize) -> bool {
    for j in 0..k {
        let p = prod[j];
        if !(p > 0.0 && p.is_finite()) {
            return false;
        }
        logs[j] += p.ln();
        prod[j] = 1.0;
    }
    true
}

fn drive<S: OdeSystem<N> + ?Sized, const N: usize, const M: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &LyapunovOptions,
) -> Result<LyapunovOutcome<N>, AnalysisError> {
    let k = validate(opts, M, t0)?;
    if let Some(&bad) = x0.iter().find(|v| !v.is_finite()) {
        return Err(AnalysisError::InvalidOption {
            option: "x0",
            value: bad,
            requirement: "finite",
        });
    }
    let steps = ((opts.reorth_interval / opts.dt).round() as u64).max(1);
    let tau = steps as f64 * opts.dt;
    let n_transient = (opts.transient / tau).round() as u64;
    let batches = opts.batches as u64;
    let per_batch = ((opts.averaging / tau).round() as u64)
        .div_ceil(batches)
        .max(1);
    let n_avg = per_batch * batches;
    let hist_every = match opts.history_points {
        0 => u64::MAX,
        p => (n_avg / p as u64).max(1),
    };
    if let Some(reason) = opts.escape.check(&x0) {
        return Ok(LyapunovOutcome::Escaped(Escape {
            t: t0,
            last_t: t0,
            last_state: x0,
            reason,
        }));
    }

    let mut st =
        TangentStepper::<&S, N, M>::new(sys, t0, x0, opts.dt, initial_basis(opts.basis), k);
    for _ in 0..n_transient {
        match st.run_interval(steps, &opts.escape) {
            Err(e) => return Ok(LyapunovOutcome::Escaped(e)),
            Ok(r) => {
                if !r[..k].iter().all(|v| *v > 0.0 && v.is_finite()) {
                    return Ok(LyapunovOutcome::TangentBreakdown { t: st.t() });
                }
            }
        }
    }
    let transient_time = st.t() - t0;

    let mut batch_logs: Vec<[f64; M]> = Vec::with_capacity(opts.batches);
    let mut finished = [0.0; M]; // Σ ln R over finished batches
    let mut logs = [0.0; M]; // Σ ln R in the current batch
    let mut prod = [1.0; M];
    let mut div_sum = 0.0;
    let mut history = Vec::with_capacity(opts.history_points.min(n_avg as usize));
    let mut done: u64 = 0;
    for _ in 0..batches {
        for _ in 0..per_batch {
            let jac = sys.jacobian(st.t(), st.state());
            div_sum += (0..N).map(|i| jac[i][i]).sum::<f64>();
            let r = match st.run_interval(steps, &opts.escape) {
                Ok(r) => r,
                Err(e) => return Ok(LyapunovOutcome::Escaped(e)),
            };
            let mut refold = false;
            for j in 0..k {
                prod[j] *= r[j];
                refold |= !(prod[j] > 1e-100 && prod[j] < 1e100);
            }
            done += 1;
            let record = done % hist_every == 0;
            if (refold || record) && !fold(&mut prod, &mut logs, k) {
                return Ok(LyapunovOutcome::TangentBreakdown { t: st.t() });
            }
            if record {
                let elapsed = done as f64 * tau;
                history.push(HistoryPoint {
                    t: st.t(),
                    exponents: (0..k).map(|j| (finished[j] + logs[j]) / elapsed).collect(),
                });
            }
        }
        if !fold(&mut prod, &mut logs, k) {
            return Ok(LyapunovOutcome::TangentBreakdown { t: st.t() });
        }
        for j in 0..k {
            finished[j] += logs[j];
        }
        batch_logs.push(std::mem::replace(&mut logs, [0.0; M]));
    }

    let averaging_time = n_avg as f64 * tau;
    let batch_time = per_batch as f64 * tau;
    let exponents: Vec<f64> = (0..k).map(|j| finished[j] / averaging_time).collect();
    let batch_means: Vec<Vec<f64>> = batch_logs
        .iter()
        .map(|b| (0..k).map(|j| b[j] / batch_time).collect())
        .collect();
    let nb = batch_means.len() as f64;
    let uncertainty = (0..k)
        .map(|j| {
            let mean = batch_means.iter().map(|b| b[j]).sum::<f64>() / nb;
            let var = batch_means
                .iter()
                .map(|b| (b[j] - mean).powi(2))
                .sum::<f64>()
                / (nb - 1.0);
            (var / nb).sqrt()
        })
        .collect();
    let divergence = div_sum / n_avg as f64;
    let sum_minus_divergence = (k == M).then(|| exponents.iter().sum::<f64>() - divergence);
    Ok(LyapunovOutcome::Completed(LyapunovSpectrum {
        exponents,
        uncertainty,
        batch_means,
        divergence,
        sum_minus_divergence,
        history,
        transient_time,
        averaging_time,
        interval: tau,
        end_time: st.t(),
        end_state: *st.state(),
    }))
}

/// The Lyapunov spectrum of `ẋ = f(t, x)` from `(t0, x0)`: the `k` largest
/// of its `N` exponents (see the [module docs](crate::lyapunov) for the method, the
/// uncertainty and what the exponents of a forced system mean).
///
/// ```
/// use analysis::{lyapunov_spectrum, LyapunovOptions, OdeSystem};
///
/// /// ẋ = A x with eigenvalues −0.5 and −2: exponents (−0.5, −2).
/// struct Linear;
/// impl OdeSystem<2> for Linear {
///     fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] { [-0.5 * x[0] + x[1], -2.0 * x[1]] }
///     fn jacobian(&self, _t: f64, _x: &[f64; 2]) -> [[f64; 2]; 2] { [[-0.5, 1.0], [0.0, -2.0]] }
/// }
///
/// let run = lyapunov_spectrum(&Linear, 0.0, [1.0, 1.0], &LyapunovOptions::default()).unwrap();
/// let s = run.spectrum().unwrap();
/// assert!((s.exponents[0] + 0.5).abs() < 1e-6 && (s.exponents[1] + 2.0).abs() < 1e-6);
/// assert!(s.sum_minus_divergence.unwrap().abs() < 1e-6);
/// ```
///
/// # Errors
/// [`AnalysisError::InvalidOption`] naming the option if `dt`,
/// `reorth_interval`, `averaging` or `escape.max_norm` is not finite and
/// positive, `transient` is negative or not finite, `batches < 2`, `k` is 0
/// or above `N`, or `t0`/`x0` is not finite.
///
/// An escape of the trajectory is not an error: it is
/// [`LyapunovOutcome::Escaped`], and no exponents are reported for it.
pub fn lyapunov_spectrum<S: OdeSystem<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &LyapunovOptions,
) -> Result<LyapunovOutcome<N>, AnalysisError> {
    drive::<S, N, N>(sys, t0, x0, opts)
}

/// The Lyapunov spectrum of the autonomous extension `(ẋ, ṡ) = (f(s, x),
/// 1)` of a forced system: `M = N + 1` exponents, the `N` of
/// [`lyapunov_spectrum`] and one that is exactly zero in exact arithmetic
/// (the phase direction). `M` must be `N + 1` (checked at compile time):
/// call as `lyapunov_spectrum_extended::<_, 4, 5>(…)`.
///
/// The tangent map is `(v, w) ↦ (J v + w ∂f/∂t, 0)`, with `∂f/∂t` from
/// [`OdeSystem::time_derivative`] once per RK stage. Use the default
/// random initial basis: from the identity the phase direction stays in
/// the last slot (see the [module docs](crate::lyapunov)).
///
/// # Errors
/// As [`lyapunov_spectrum`] (`k` may be up to `N + 1`).
pub fn lyapunov_spectrum_extended<S: OdeSystem<N> + ?Sized, const N: usize, const M: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &LyapunovOptions,
) -> Result<LyapunovOutcome<N>, AnalysisError> {
    const {
        assert!(M == N + 1, "lyapunov_spectrum_extended: M must be N + 1");
    }
    drive::<S, N, M>(sys, t0, x0, opts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_basis_is_orthonormal_and_seeded() {
        let b: [[f64; 5]; 5] = initial_basis(InitialBasis::Random { seed: 7 });
        for i in 0..5 {
            for j in 0..5 {
                let d: f64 = (0..5).map(|r| b[r][i] * b[r][j]).sum();
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((d - e).abs() < 1e-14, "({i},{j}): {d}");
            }
        }
        let c: [[f64; 5]; 5] = initial_basis(InitialBasis::Random { seed: 7 });
        assert_eq!(b, c);
        let d: [[f64; 5]; 5] = initial_basis(InitialBasis::Random { seed: 8 });
        assert_ne!(b, d);
        let id: [[f64; 3]; 3] = initial_basis(InitialBasis::Identity);
        assert_eq!(id, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    }

    #[test]
    fn bad_options_are_named() {
        struct Decay;
        impl OdeSystem<1> for Decay {
            fn rhs(&self, _t: f64, x: &[f64; 1]) -> [f64; 1] {
                [-x[0]]
            }
            fn jacobian(&self, _t: f64, _x: &[f64; 1]) -> [[f64; 1]; 1] {
                [[-1.0]]
            }
        }
        let run = |o: LyapunovOptions| lyapunov_spectrum(&Decay, 0.0, [1.0], &o).unwrap_err();
        let d = LyapunovOptions::default();
        for (opts, name) in [
            (LyapunovOptions { dt: 0.0, ..d }, "dt"),
            (
                LyapunovOptions {
                    reorth_interval: f64::NAN,
                    ..d
                },
                "reorth_interval",
            ),
            (
                LyapunovOptions {
                    transient: -1.0,
                    ..d
                },
                "transient",
            ),
            (
                LyapunovOptions {
                    averaging: 0.0,
                    ..d
                },
                "averaging",
            ),
            (LyapunovOptions { batches: 1, ..d }, "batches"),
            (LyapunovOptions { k: Some(2), ..d }, "k"),
            (LyapunovOptions { k: Some(0), ..d }, "k"),
        ] {
            let msg = run(opts).to_string();
            assert!(msg.contains(&format!("`{name}`")), "{name}: {msg}");
        }
        let e = lyapunov_spectrum(&Decay, 0.0, [f64::NAN], &d).unwrap_err();
        assert!(e.to_string().contains("x0"));
    }
}
