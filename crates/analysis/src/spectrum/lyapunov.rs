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
//! through the system's tangent map [`Jacobian::tangent`] (`J v` without
//! forming `J` when the system provides it). Every `Δt` (a whole number of
//! steps) the vectors are re-orthonormalised by a QR factorisation
//! `V = Q R` (modified Gram–Schmidt on stack arrays, [`crate::base::qr`]) and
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
//! [`TimeDerivative::time_derivative`]. The stepping engine is
//! [`TangentStepper`] ([`crate::integrate::tangent`]); this module is the averaging.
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

use crate::base::control::Control;
use crate::base::error::{
    require_finite, require_finite_state, require_non_negative, require_positive, AnalysisError,
};
use crate::base::random::{identity, random_orthonormal};
use crate::integrate::dopri5::Dopri5Tolerances;
use crate::integrate::escape::EscapeBound;
use crate::integrate::outcome::{Escape, Outcome};
use crate::integrate::stepper::Stepper;
use crate::integrate::tangent::{Extended, TangentSpace, TangentStepper, Variational};
use crate::integrate::tangent_dopri5::Dopri5TangentStepper;
use crate::system::traits::{Jacobian, TimeDerivative};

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
/// * `integrator` — [`TangentIntegrator::Rk4`] (step `dt`, the default) or
///   [`TangentIntegrator::Dopri5`] (adaptive, `dt` unused; the interval is
///   then `reorth_interval` exactly).
/// * `target` — `None` (default) averages over `averaging`; a
///   [`PrecisionTarget`] goes on in batches until the exponents' half-width
///   reaches the target or the window its limit (see
///   [`LyapunovSpectrum::stop`]).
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
    /// The integrator of the state and tangent vectors.
    pub integrator: TangentIntegrator,
    /// Average to a target precision instead of over a fixed window.
    pub target: Option<PrecisionTarget>,
}

/// The integrator of the state and tangent vectors of a spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum TangentIntegrator {
    /// Classical RK4 with step [`LyapunovOptions::dt`] ([`TangentStepper`]):
    /// the exponents of the discrete RK4 map.
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4) on state and tangent vectors
    /// ([`Dopri5TangentStepper`]): the exponents of the flow to within the
    /// tolerances.
    Dopri5(Dopri5Tolerances),
}

impl TangentIntegrator {
    /// A short description: `rk4 h=0.01`, `dopri5 rtol=1e-10`.
    pub fn describe(&self, dt: f64) -> String {
        match self {
            TangentIntegrator::Rk4 => format!("rk4 h={dt}"),
            TangentIntegrator::Dopri5(t) => format!("dopri5 rtol={:e} atol={:e}", t.rtol, t.atol),
        }
    }
}

/// Averaging to a target precision: the window grows batch by batch (each
/// of the length a batch of the fixed window would have, `averaging /
/// batches`) until `z σ_j ≤ half_width` for every computed exponent `j`
/// (`σ_j` the batch-means standard error), or until the window would
/// exceed `max_averaging`.
///
/// # Options
/// * `half_width` — the target half-width of the interval `λ ± z σ`.
/// * `z` — the normal quantile of the confidence level. Default `1.96`
///   (95 %); the batch-means σ from ≥ 10 batches is close enough to normal
///   that a Student-t quantile would widen it by at most 15 %.
/// * `max_averaging` — the longest window allowed. Default `1e6`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrecisionTarget {
    /// Target half-width of `λ ± z σ`.
    pub half_width: f64,
    /// Quantile of the confidence level.
    pub z: f64,
    /// Longest window allowed.
    pub max_averaging: f64,
}

impl PrecisionTarget {
    /// A 95 % target of `half_width`, window up to `1e6`.
    pub fn new(half_width: f64) -> Self {
        Self {
            half_width,
            z: 1.96,
            max_averaging: 1e6,
        }
    }
}

/// How the averaging window of a spectrum was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WindowStop {
    /// The fixed window [`LyapunovOptions::averaging`].
    Fixed,
    /// A [`PrecisionTarget`] was reached: the largest `z σ_j` at the end.
    TargetReached {
        /// Largest half-width `z σ_j` over the exponents.
        half_width: f64,
    },
    /// The window hit [`PrecisionTarget::max_averaging`] first.
    LimitReached {
        /// Largest half-width `z σ_j` over the exponents at the limit.
        half_width: f64,
    },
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
            integrator: TangentIntegrator::Rk4,
            target: None,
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
    /// Whether the window was fixed or grown to a target precision.
    pub stop: WindowStop,
}

impl<const N: usize> LyapunovSpectrum<N> {
    /// Exponent `j` estimated from the first half of the batches (the
    /// averaging window halved): `(mean, standard error, window)`. The
    /// check that a statement about an exponent does not hang on the length
    /// of its window.
    pub fn first_half(&self, j: usize) -> (f64, f64, f64) {
        let b: Vec<f64> = self.batch_means[..(self.batch_means.len() / 2).max(1)]
            .iter()
            .map(|b| b[j])
            .collect();
        let (mean, sigma) = mean_and_error(&b);
        let window = self.averaging_time * b.len() as f64 / self.batch_means.len() as f64;
        (mean, sigma, window)
    }
}

/// Mean and standard error of the mean of batch estimates (0 for fewer
/// than two).
pub(crate) fn mean_and_error(b: &[f64]) -> (f64, f64) {
    let n = b.len() as f64;
    let mean = b.iter().sum::<f64>() / n;
    if b.len() < 2 {
        return (mean, 0.0);
    }
    let var = b.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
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

/// The starting basis: the identity, or a seeded random orthonormal one
/// ([`random_orthonormal`]).
fn initial_basis<const M: usize>(basis: InitialBasis) -> [[f64; M]; M] {
    match basis {
        InitialBasis::Identity => identity(),
        InitialBasis::Random { seed } => random_orthonormal(seed),
    }
}

fn validate(opts: &LyapunovOptions, m: usize, t0: f64) -> Result<usize, AnalysisError> {
    require_positive("dt", opts.dt)?;
    require_positive("reorth_interval", opts.reorth_interval)?;
    require_positive("averaging", opts.averaging)?;
    require_positive("escape.max_norm", opts.escape.max_norm)?;
    require_non_negative("transient", opts.transient)?;
    require_finite("t0", t0)?;
    if opts.batches < 2 {
        return Err(AnalysisError::invalid(
            "batches",
            opts.batches,
            ">= 2 (the uncertainty needs a spread)",
        ));
    }
    if let TangentIntegrator::Dopri5(tol) = &opts.integrator {
        tol.validate()?;
    }
    if let Some(target) = &opts.target {
        require_positive("target.half_width", target.half_width)?;
        require_positive("target.z", target.z)?;
        require_positive("target.max_averaging", target.max_averaging)?;
    }
    let k = opts.k.unwrap_or(m);
    if k == 0 || k > m {
        return Err(AnalysisError::invalid(
            "k",
            k,
            "between 1 and the tangent-space dimension",
        ));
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

/// RK4 intervals between two looks at the cancel flag (cheap, but not
/// free): 1024 intervals of 10 steps are about 0.4 ms of work.
const CANCEL_POLL: u64 = 1024;

/// DOPRI5 intervals between two looks at the cancel flag: an interval may
/// take many adaptive steps, so the flag is read every 16 (at 100 attempts
/// per interval, well under a millisecond).
const CANCEL_POLL_ADAPTIVE: u64 = 16;

/// Why an interval did not complete.
enum Stop<const N: usize> {
    /// The trajectory escaped.
    Escape(Escape<N>),
    /// The adaptive integrator used up
    /// [`Dopri5Tolerances::max_attempts`](crate::Dopri5Tolerances).
    Budget { max_steps: u64, t: f64 },
}

impl<const N: usize> From<Escape<N>> for Stop<N> {
    fn from(e: Escape<N>) -> Self {
        Stop::Escape(e)
    }
}

/// One Benettin interval of a state-and-tangent stepper: integrate one
/// interval, re-orthonormalise, return the diagonal of `R`.
trait Intervals<const N: usize, const M: usize> {
    fn interval(&mut self, escape: &EscapeBound) -> Result<[f64; M], Stop<N>>;
    fn time(&self) -> f64;
    fn current(&self) -> &[f64; N];
    /// Intervals between two looks at the cancel flag.
    fn cancel_poll(&self) -> u64;
}

/// RK4: a whole number of fixed steps per interval.
struct Rk4Intervals<T, const N: usize, const M: usize> {
    st: TangentStepper<T, N, M>,
    steps: u64,
}

impl<T: TangentSpace<N, M>, const N: usize, const M: usize> Intervals<N, M>
    for Rk4Intervals<T, N, M>
{
    #[inline(always)]
    fn interval(&mut self, escape: &EscapeBound) -> Result<[f64; M], Stop<N>> {
        Ok(self.st.run_interval(self.steps, escape)?)
    }
    fn cancel_poll(&self) -> u64 {
        CANCEL_POLL
    }
    #[inline(always)]
    fn time(&self) -> f64 {
        self.st.t()
    }
    #[inline(always)]
    fn current(&self) -> &[f64; N] {
        self.st.state()
    }
}

/// DOPRI5: adaptive steps ending exactly at `t0 + m τ`.
struct Dopri5Intervals<T, const N: usize, const M: usize> {
    st: Dopri5TangentStepper<T, N, M>,
    t0: f64,
    tau: f64,
    done: u64,
    max_attempts: u64,
}

impl<T: TangentSpace<N, M>, const N: usize, const M: usize> Intervals<N, M>
    for Dopri5Intervals<T, N, M>
{
    fn interval(&mut self, escape: &EscapeBound) -> Result<[f64; M], Stop<N>> {
        self.done += 1;
        let t_end = self.t0 + self.done as f64 * self.tau;
        // `run_until` step by step, with the attempt budget
        self.st.stop_at(t_end);
        while self.st.t() < t_end {
            if self.st.attempts() >= self.max_attempts {
                return Err(Stop::Budget {
                    max_steps: self.max_attempts,
                    t: self.st.t(),
                });
            }
            escape.step(&mut self.st)?;
        }
        Ok(self.st.reorthonormalise())
    }
    fn cancel_poll(&self) -> u64 {
        CANCEL_POLL_ADAPTIVE
    }
    fn time(&self) -> f64 {
        self.st.t()
    }
    fn current(&self) -> &[f64; N] {
        self.st.state()
    }
}

fn drive<S, T, const N: usize, const M: usize>(
    sys: &S,
    space: T,
    t0: f64,
    x0: [f64; N],
    opts: &LyapunovOptions,
    ctl: &Control<'_>,
) -> Result<LyapunovOutcome<N>, AnalysisError>
where
    S: Jacobian<N> + ?Sized,
    T: TangentSpace<N, M>,
{
    let k = validate(opts, M, t0)?;
    require_finite_state(&x0)?;
    if let Some(reason) = opts.escape.check(&x0) {
        return Ok(LyapunovOutcome::Escaped(Escape {
            t: t0,
            last_t: t0,
            last_state: x0,
            reason,
        }));
    }
    let basis = initial_basis(opts.basis);
    match opts.integrator {
        TangentIntegrator::Rk4 => {
            let steps = ((opts.reorth_interval / opts.dt).round() as u64).max(1);
            let st = TangentStepper::<T, N, M>::new(space, t0, x0, opts.dt, basis, k);
            average(
                sys,
                Rk4Intervals { st, steps },
                steps as f64 * opts.dt,
                t0,
                k,
                opts,
                ctl,
            )
        }
        TangentIntegrator::Dopri5(tol) => {
            let tau = opts.reorth_interval;
            let st = Dopri5TangentStepper::<T, N, M>::new(space, t0, x0, basis, k, tol);
            let iv = Dopri5Intervals {
                st,
                t0,
                tau,
                done: 0,
                max_attempts: tol.max_attempts,
            };
            average(sys, iv, tau, t0, k, opts, ctl)
        }
    }
}

/// The Benettin averaging over intervals of length `tau`, whatever the
/// stepper.
fn average<S, I, const N: usize, const M: usize>(
    sys: &S,
    mut st: I,
    tau: f64,
    t0: f64,
    k: usize,
    opts: &LyapunovOptions,
    ctl: &Control<'_>,
) -> Result<LyapunovOutcome<N>, AnalysisError>
where
    S: Jacobian<N> + ?Sized,
    I: Intervals<N, M>,
{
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
    // with a target, batches go on up to the limit
    let max_batches = match &opts.target {
        None => batches,
        Some(target) => (((target.max_averaging / tau).floor() as u64) / per_batch).max(batches),
    };

    let poll = st.cancel_poll();
    for i in 0..n_transient {
        if i % poll == 0 {
            ctl.check()?;
        }
        match st.interval(&opts.escape) {
            Err(Stop::Escape(e)) => return Ok(LyapunovOutcome::Escaped(e)),
            Err(Stop::Budget { max_steps, t }) => {
                return Err(AnalysisError::TooManySteps { max_steps, t })
            }
            Ok(r) => {
                if !r[..k].iter().all(|v| *v > 0.0 && v.is_finite()) {
                    return Ok(LyapunovOutcome::TangentBreakdown { t: st.time() });
                }
            }
        }
    }
    let transient_time = st.time() - t0;

    let mut batch_logs: Vec<[f64; M]> = Vec::with_capacity(opts.batches);
    let mut finished = [0.0; M]; // Σ ln R over finished batches
    let mut logs = [0.0; M]; // Σ ln R in the current batch
    let mut prod = [1.0; M];
    let mut div_sum = 0.0;
    let mut history = Vec::with_capacity(opts.history_points.min(n_avg as usize));
    let mut done: u64 = 0;
    let batch_time = per_batch as f64 * tau;
    let mut stop = WindowStop::Fixed;
    for b in 0..max_batches {
        if let Some(target) = &opts.target {
            if b >= batches {
                let w = half_width(&batch_logs, batch_time, k, target.z);
                if w <= target.half_width {
                    stop = WindowStop::TargetReached { half_width: w };
                    break;
                }
            }
        }
        for i in 0..per_batch {
            if i % poll == 0 {
                ctl.check()?;
            }
            let jac = sys.jacobian(st.time(), st.current());
            div_sum += (0..N).map(|i| jac[i][i]).sum::<f64>();
            let r = match st.interval(&opts.escape) {
                Ok(r) => r,
                Err(Stop::Escape(e)) => return Ok(LyapunovOutcome::Escaped(e)),
                Err(Stop::Budget { max_steps, t }) => {
                    return Err(AnalysisError::TooManySteps { max_steps, t })
                }
            };
            let mut refold = false;
            for j in 0..k {
                prod[j] *= r[j];
                refold |= !(prod[j] > 1e-100 && prod[j] < 1e100);
            }
            done += 1;
            let record = done % hist_every == 0;
            if (refold || record) && !fold(&mut prod, &mut logs, k) {
                return Ok(LyapunovOutcome::TangentBreakdown { t: st.time() });
            }
            if record {
                let elapsed = done as f64 * tau;
                history.push(HistoryPoint {
                    t: st.time(),
                    exponents: (0..k).map(|j| (finished[j] + logs[j]) / elapsed).collect(),
                });
            }
        }
        if !fold(&mut prod, &mut logs, k) {
            return Ok(LyapunovOutcome::TangentBreakdown { t: st.time() });
        }
        for j in 0..k {
            finished[j] += logs[j];
        }
        batch_logs.push(std::mem::replace(&mut logs, [0.0; M]));
        ctl.tick();
    }
    if let Some(target) = &opts.target {
        if stop == WindowStop::Fixed {
            let w = half_width(&batch_logs, batch_time, k, target.z);
            stop = if w <= target.half_width {
                WindowStop::TargetReached { half_width: w }
            } else {
                WindowStop::LimitReached { half_width: w }
            };
        }
    }

    let n_done = per_batch * batch_logs.len() as u64;
    let averaging_time = n_done as f64 * tau;
    let exponents: Vec<f64> = (0..k).map(|j| finished[j] / averaging_time).collect();
    let batch_means: Vec<Vec<f64>> = batch_logs
        .iter()
        .map(|b| (0..k).map(|j| b[j] / batch_time).collect())
        .collect();
    let uncertainty = (0..k)
        .map(|j| {
            let b: Vec<f64> = batch_means.iter().map(|b| b[j]).collect();
            mean_and_error(&b).1
        })
        .collect();
    let divergence = div_sum / n_done as f64;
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
        end_time: st.time(),
        end_state: *st.current(),
        stop,
    }))
}

/// The largest `z σ_j` over the first `k` exponents, from the batches so
/// far.
fn half_width<const M: usize>(batch_logs: &[[f64; M]], batch_time: f64, k: usize, z: f64) -> f64 {
    (0..k)
        .map(|j| {
            let b: Vec<f64> = batch_logs.iter().map(|l| l[j] / batch_time).collect();
            z * mean_and_error(&b).1
        })
        .fold(0.0, f64::max)
}

/// The Lyapunov spectrum of `ẋ = f(t, x)` from `(t0, x0)`: the `k` largest
/// of its `N` exponents (see the [module docs](crate::spectrum::lyapunov) for the method, the
/// uncertainty and what the exponents of a forced system mean).
///
/// ```
/// use analysis::{lyapunov_spectrum, Jacobian, LyapunovOptions, OdeSystem};
///
/// /// ẋ = A x with eigenvalues −0.5 and −2: exponents (−0.5, −2).
/// struct Linear;
/// impl OdeSystem<2> for Linear {
///     fn rhs(&self, _t: f64, x: &[f64; 2]) -> [f64; 2] { [-0.5 * x[0] + x[1], -2.0 * x[1]] }
/// }
/// impl Jacobian<2> for Linear {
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
pub fn lyapunov_spectrum<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &LyapunovOptions,
) -> Result<LyapunovOutcome<N>, AnalysisError> {
    lyapunov_spectrum_with(sys, t0, x0, opts, &Control::default())
}

/// [`lyapunov_spectrum`] under a [`Control`]: the cancel flag is polled
/// every 1024 re-orthonormalisation intervals, and progress ticks once per
/// finished batch (`opts.batches` ticks in all).
///
/// # Errors
/// As [`lyapunov_spectrum`], and [`AnalysisError::Cancelled`] once the
/// flag is set.
pub fn lyapunov_spectrum_with<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &LyapunovOptions,
    ctl: &Control<'_>,
) -> Result<LyapunovOutcome<N>, AnalysisError> {
    drive::<S, _, N, N>(sys, Variational(sys), t0, x0, opts, ctl)
}

/// The Lyapunov spectrum of the autonomous extension `(ẋ, ṡ) = (f(s, x),
/// 1)` of a forced system: `M = N + 1` exponents, the `N` of
/// [`lyapunov_spectrum`] and one that is exactly zero in exact arithmetic
/// (the phase direction). `M` must be `N + 1` (checked at compile time):
/// call as `lyapunov_spectrum_extended::<_, 4, 5>(…)`.
///
/// The tangent map is `(v, w) ↦ (J v + w ∂f/∂t, 0)`, with `∂f/∂t` from
/// [`TimeDerivative::time_derivative`] once per RK stage. Use the default
/// random initial basis: from the identity the phase direction stays in
/// the last slot (see the [module docs](crate::spectrum::lyapunov)).
///
/// # Errors
/// As [`lyapunov_spectrum`] (`k` may be up to `N + 1`).
pub fn lyapunov_spectrum_extended<S, const N: usize, const M: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &LyapunovOptions,
) -> Result<LyapunovOutcome<N>, AnalysisError>
where
    S: Jacobian<N> + TimeDerivative<N> + ?Sized,
{
    lyapunov_spectrum_extended_with::<S, N, M>(sys, t0, x0, opts, &Control::default())
}

/// [`lyapunov_spectrum_extended`] under a [`Control`] (as
/// [`lyapunov_spectrum_with`]).
///
/// # Errors
/// As [`lyapunov_spectrum_extended`], and [`AnalysisError::Cancelled`].
pub fn lyapunov_spectrum_extended_with<S, const N: usize, const M: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    opts: &LyapunovOptions,
    ctl: &Control<'_>,
) -> Result<LyapunovOutcome<N>, AnalysisError>
where
    S: Jacobian<N> + TimeDerivative<N> + ?Sized,
{
    const {
        assert!(M == N + 1, "lyapunov_spectrum_extended: M must be N + 1");
    }
    drive::<S, _, N, M>(sys, Extended(sys), t0, x0, opts, ctl)
}
