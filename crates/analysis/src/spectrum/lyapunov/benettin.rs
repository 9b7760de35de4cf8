//! Benettin's averaging over the intervals of a window, or grown in
//! batches to a target precision, and the four entry points.

use crate::base::control::Control;
use crate::base::error::{
    AnalysisError, require_finite, require_finite_state, require_non_negative, require_positive,
};
use crate::base::random::{identity, random_orthonormal};
use crate::integrate::outcome::Escape;
use crate::integrate::tangent::{Extended, TangentSpace, TangentStepper, Variational};
use crate::integrate::tangent_dopri5::Dopri5TangentStepper;
use crate::spectrum::lyapunov::intervals::{Dopri5Intervals, Intervals, Rk4Intervals, Stop, fold};
use crate::spectrum::lyapunov::options::{
    InitialBasis, LyapunovOptions, TangentIntegrator, WindowStop,
};
use crate::spectrum::lyapunov::spectrum::{HistoryPoint, LyapunovOutcome, LyapunovSpectrum};
use crate::spectrum::statistics::mean_and_error;
use crate::system::traits::{Jacobian, TimeDerivative};

/// The starting basis: the identity, or a seeded random orthonormal one
/// ([`random_orthonormal`]).
pub(crate) fn initial_basis<const M: usize>(basis: InitialBasis) -> [[f64; M]; M] {
    match basis {
        InitialBasis::Identity => identity(),
        InitialBasis::Random { seed } => random_orthonormal(seed),
    }
}

pub(crate) fn validate(opts: &LyapunovOptions, m: usize, t0: f64) -> Result<usize, AnalysisError> {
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

pub(crate) fn drive<S, T, const N: usize, const M: usize>(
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
                return Err(AnalysisError::TooManySteps { max_steps, t });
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
                    return Err(AnalysisError::TooManySteps { max_steps, t });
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
