//! The certificate of a periodic orbit found from a trajectory's section:
//! [`certify_periodic`], [`PeriodicCertificate`], and why a section is not
//! certified ([`NotPeriodic`]).
//!
//! # Method
//! 1. **Propose.** With `P_0, …, P_m` the section points (one per forcing
//!    period, on the RK4 grid of the run) and `s = max(1, max_j |P_j|)`,
//!    every `k ≤ max_period` whose last two returns are close, `|P_m −
//!    P_{m−k}|₂` and `|P_{m−k} − P_{m−2k}|₂` (where `m ≥ 2k`) both `≤
//!    recurrence_tol · s`, is a candidate; the `candidates` closest returns are tried in order (a
//!    multiple `k` of the true period converges to the orbit of period `d`,
//!    which is then certified at `d`).
//! 2. **Newton** on `G(x) = P^k(x) − x` from `P_m` with the exact
//!    derivative of the stepped map ([`periodic_orbit`], damped Newton):
//!    converged when `|G| ≤ residual_tol · max(1, |x|)`.
//! 3. **Minimal:** no proper divisor `d` of `k` with `|P^d(x*) − x*| ≤
//!    minimal_tol · max(1, |x*|)` (else the orbit has period `d`).
//! 4. **Stable:** every Floquet multiplier `|μ| < 1`.
//! 5. **Approached:** with `e_j = |P_{m − jk} − x*|` for `j = 0 … J` (`J =
//!    min(approach_periods, m / k)`), either `e_0 ≤ floor · max(1, |x*|)`
//!    (the trajectory is on the orbit to rounding), or the measured rate per
//!    forcing period `ρ = ln(e_0 / e_J) / (J k)` agrees with the linear
//!    prediction: `ln|μ_min| / k − δ ≤ ρ ≤ (1 − rate_tol) ln|μ_max| / k + δ`,
//!    `δ = ln 2 / (J k)` (the transient contracts at least as fast as the
//!    leading mode predicts, up to the fit's slack, and no faster than the
//!    fastest mode allows).
//!
//! The λ1 an orbit implies is `ln max|μ| / (kT)`: the exponent a long window
//! would measure, known here to Newton's accuracy whatever the window.

use crate::base::error::AnalysisError;
use crate::base::vector::norm_sq;
use crate::certify::options::PeriodicCertifyOptions;
use crate::integrate::escape::EscapeBound;
use crate::local::eigen::Complex;
use crate::periodic::periodic_orbit::{
    PeriodicOrbit, PeriodicOrbitError, PeriodicOrbitOptions, Shooting,
};
use crate::periodic::shooting::periodic_orbit;
use crate::periodic::strobe::{StrobeIntegrator, StrobeOptions};
use crate::periodic::winding::Winding;
use crate::system::traits::Jacobian;

/// The certificate of a stable periodic orbit reached by a trajectory:
/// its [`PeriodicFacts`], the orbit's section point and its multipliers.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicCertificate<const N: usize> {
    /// Period, `max |μ|`, Newton's residual, the implied λ1, the approach.
    pub facts: PeriodicFacts,
    /// `x*`, the section point of the orbit in phase with the trajectory's
    /// latest section point.
    pub x: [f64; N],
    /// The Floquet multipliers, by decreasing modulus.
    pub multipliers: Vec<Complex>,
}

/// A periodic certificate without the orbit's state and multipliers:
/// what a class, a CSV row and a re-read under another rule need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicFacts {
    /// The minimal period `k` (forcing periods).
    pub period: usize,
    /// `max |μ|` (< 1).
    pub max_mu: f64,
    /// Newton's final residual `|P^k(x*) − x*|₂`.
    pub newton_residual: f64,
    /// Newton iterations used.
    pub newton_iterations: usize,
    /// `ln max|μ| / (kT)`: the λ1 the orbit implies.
    pub implied_lambda1: f64,
    /// `e_0`: the latest section point's distance to `x*`.
    pub distance: f64,
    /// The measured contraction rate per forcing period, `ρ` (`None` when
    /// the trajectory is on the orbit to rounding).
    pub approach_rate: Option<f64>,
    /// Section periods `J k` the rate was measured over.
    pub approach_span: usize,
}

/// Why a section is not certified periodic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NotPeriodic {
    /// No `k ≤ max_period` returns within the loose recurrence tolerance
    /// (the smallest relative return distance seen, if any).
    NoRecurrence {
        /// `min_k |P_m − P_{m−k}| / s`.
        best: Option<f64>,
    },
    /// Newton did not converge (or the map escaped) for any proposed `k`;
    /// the last one tried.
    NewtonFailed {
        /// The period tried.
        period: usize,
        /// The last residual, if Newton ran.
        residual: Option<f64>,
    },
    /// Newton converged to an orbit of a proper divisor of `k`, or `k` was
    /// not minimal.
    NotMinimal {
        /// The period tried.
        period: usize,
        /// The divisor the orbit repeats after.
        divisor: usize,
    },
    /// The orbit has a multiplier on or outside the unit circle.
    Unstable {
        /// Its period.
        period: usize,
        /// `max |μ|`.
        max_mu: f64,
    },
    /// The trajectory does not approach the orbit at the predicted rate
    /// (a transient passing near a saddle orbit, or still far away).
    NotApproaching {
        /// Its period.
        period: usize,
        /// The measured rate per forcing period.
        measured: f64,
        /// `ln max|μ| / k`.
        predicted: f64,
    },
}

impl NotPeriodic {
    /// `no-recurrence`, `newton-failed`, `not-minimal`, `unstable`,
    /// `not-approaching`.
    pub fn code(&self) -> &'static str {
        match self {
            NotPeriodic::NoRecurrence { .. } => "no-recurrence",
            NotPeriodic::NewtonFailed { .. } => "newton-failed",
            NotPeriodic::NotMinimal { .. } => "not-minimal",
            NotPeriodic::Unstable { .. } => "unstable",
            NotPeriodic::NotApproaching { .. } => "not-approaching",
        }
    }

    /// One line for captions, CSVs and the CLI.
    pub fn describe(&self) -> String {
        match self {
            NotPeriodic::NoRecurrence { best: Some(b) } => {
                format!("no period up to the longest proposed (closest return {b:.1e})")
            }
            NotPeriodic::NoRecurrence { best: None } => "too few section points".to_string(),
            NotPeriodic::NewtonFailed {
                period,
                residual: Some(r),
            } => format!("Newton on period {period} did not converge (residual {r:.1e})"),
            NotPeriodic::NewtonFailed {
                period,
                residual: None,
            } => format!("Newton on period {period} escaped or was singular"),
            NotPeriodic::NotMinimal { period, divisor } => {
                format!("period {period} repeats after {divisor}")
            }
            NotPeriodic::Unstable { period, max_mu } => {
                format!("the period-{period} orbit is unstable (max |μ| = {max_mu:.4})")
            }
            NotPeriodic::NotApproaching {
                period,
                measured,
                predicted,
            } => format!(
                "the trajectory approaches the period-{period} orbit at {measured:.2e} per \
                 period, not the predicted {predicted:.2e}"
            ),
        }
    }
}

/// The periods a section proposes: every `k ≤ max_period` whose return
/// distance `max(|P_m − P_{m−k}|, |P_{m−k} − P_{m−2k}|) / s` (the second
/// where `m ≥ 2k`) is within `tol`, closest return first
/// (ties, and all returns below `1e-9`, which is rounding level: shorter
/// first), with the smallest distance over all `k` tried
/// (`None` for fewer than two points).
pub fn propose_periods<const N: usize>(
    section: &[[f64; N]],
    max_period: usize,
    tol: f64,
) -> (Vec<usize>, Option<f64>) {
    let Some(last) = section.last() else {
        return (Vec::new(), None);
    };
    let m = section.len() - 1;
    let s = section
        .iter()
        .map(|p| norm_sq(p).sqrt())
        .fold(1.0f64, f64::max);
    let mut best: Option<f64> = None;
    let mut out = Vec::new();
    for k in 1..=max_period.min(m) {
        // a returning orbit returns again: the return before this one too,
        // where the section is long enough
        let mut d = distance(last, &section[m - k]) / s;
        if m >= 2 * k {
            d = d.max(distance(&section[m - k], &section[m - 2 * k]) / s);
        }
        best = Some(best.map_or(d, |b| b.min(d)));
        if d <= tol {
            out.push((d, k));
        }
    }
    // returns at rounding level are ties: the shorter period first
    let key = |d: f64| d.max(1e-9);
    out.sort_by(|a, b| key(a.0).total_cmp(&key(b.0)).then(a.1.cmp(&b.1)));
    (out.into_iter().map(|(_, k)| k).collect(), best)
}

/// Certify that the trajectory whose section is `section` (points at
/// forcing phase `t_section`, on the RK4 grid of largest step `dt`, under
/// `escape`) has reached a stable periodic orbit (see the module docs).
///
/// # Errors
/// `Ok(Err(reason))` when it is not certified; `Err` only for bad options or
/// a system without a forcing period.
pub fn certify_periodic<S: Jacobian<N> + ?Sized, const N: usize>(
    sys: &S,
    t_section: f64,
    dt: f64,
    escape: EscapeBound,
    section: &[[f64; N]],
    opts: &PeriodicCertifyOptions,
) -> Result<Result<PeriodicCertificate<N>, NotPeriodic>, AnalysisError> {
    opts.validate()?;
    let strobe = StrobeOptions {
        t0: t_section,
        dt,
        escape,
        integrator: StrobeIntegrator::Rk4,
    };
    strobe.validate()?;
    let (candidates, best) = propose_periods(section, opts.max_period, opts.recurrence_tol);
    let Some(&start) = section.last() else {
        return Ok(Err(NotPeriodic::NoRecurrence { best }));
    };
    if candidates.is_empty() {
        return Ok(Err(NotPeriodic::NoRecurrence { best }));
    }
    let mut last = NotPeriodic::NoRecurrence { best };
    let mut queue: std::collections::VecDeque<usize> =
        candidates.iter().copied().take(opts.candidates).collect();
    let mut tried = Vec::new();
    let residual_tol = opts.residual_tol * norm_sq(&start).sqrt().max(1.0);
    while let Some(k) = queue.pop_front() {
        if tried.contains(&k) {
            continue;
        }
        tried.push(k);
        let newton = PeriodicOrbitOptions {
            period: k,
            strobe,
            residual_tol,
            step_tol: 1e-14,
            max_iter: opts.max_iter,
            min_damping: opts.min_damping,
            shooting: Shooting::Multiple,
            winding: Winding::NONE,
        };
        let orbit = match periodic_orbit(sys, start, &newton) {
            Ok(o) => o,
            Err(PeriodicOrbitError::Analysis(e)) => return Err(e),
            Err(PeriodicOrbitError::NoConvergence { residual, .. }) => {
                last = NotPeriodic::NewtonFailed {
                    period: k,
                    residual: Some(residual),
                };
                continue;
            }
            Err(_) => {
                last = NotPeriodic::NewtonFailed {
                    period: k,
                    residual: None,
                };
                continue;
            }
        };
        match judge(&orbit, section, opts) {
            Ok(c) => return Ok(Ok(c)),
            // the orbit of a multiple: certify it at its own period next
            Err(NotPeriodic::NotMinimal { divisor, .. }) => {
                if !tried.contains(&divisor) {
                    queue.push_front(divisor);
                }
                // else: the divisor's own reason stands
            }
            Err(why) => last = why,
        }
    }
    Ok(Err(last))
}

/// Steps 3–5 of the method for a converged orbit.
fn judge<const N: usize>(
    orbit: &PeriodicOrbit<N>,
    section: &[[f64; N]],
    opts: &PeriodicCertifyOptions,
) -> Result<PeriodicCertificate<N>, NotPeriodic> {
    let k = orbit.period;
    let x = orbit.x();
    let scale = norm_sq(&x).sqrt().max(1.0);
    if let Some(divisor) = (1..k)
        .filter(|d| k % d == 0)
        .find(|&d| distance(&orbit.points[d], &x) <= opts.minimal_tol * scale)
    {
        return Err(NotPeriodic::NotMinimal { period: k, divisor });
    }
    let max_mu = orbit.multipliers.first().map_or(0.0, |z| z.abs());
    if max_mu >= 1.0 {
        return Err(NotPeriodic::Unstable { period: k, max_mu });
    }
    let min_mu = orbit.multipliers.last().map_or(0.0, |z| z.abs());
    let m = section.len() - 1;
    let e0 = distance(&section[m], &x);
    // k ≤ m by the proposal, so at least one period k back exists
    let j = opts.approach_periods.min(m / k).max(1);
    let period_t = orbit.grid.period;
    let implied = max_mu.ln() / (k as f64 * period_t);
    let certificate = |rate: Option<f64>, span: usize| PeriodicCertificate {
        facts: PeriodicFacts {
            period: k,
            max_mu,
            newton_residual: orbit.residual,
            newton_iterations: orbit.iterations,
            implied_lambda1: implied,
            distance: e0,
            approach_rate: rate,
            approach_span: span,
        },
        x,
        multipliers: orbit.multipliers.clone(),
    };
    if e0 <= opts.floor * scale {
        return Ok(certificate(None, 0));
    }
    let predicted = max_mu.ln() / k as f64;
    let span = j * k;
    let ej = distance(&section[m - span], &x);
    let measured = (e0 / ej).ln() / span as f64;
    let slack = 2f64.ln() / span as f64;
    let fastest = if min_mu > 0.0 {
        min_mu.ln() / k as f64
    } else {
        f64::NEG_INFINITY
    };
    let ok = measured.is_finite()
        && measured <= (1.0 - opts.rate_tol) * predicted + slack
        && measured >= fastest - slack
        && measured < 0.0;
    if ok {
        Ok(certificate(Some(measured), span))
    } else {
        Err(NotPeriodic::NotApproaching {
            period: k,
            measured,
            predicted,
        })
    }
}

fn distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q) * (p - q))
        .sum::<f64>()
        .sqrt()
}
