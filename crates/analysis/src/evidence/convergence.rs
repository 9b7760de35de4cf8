//! Convergence evidence: a reported quantity computed again with other
//! integrators and steps, and the rule that says whether it moved.
//!
//! A number computed with one integrator at one step carries a
//! discretisation error that its statistical error bar does not include.
//! A [`convergence_study`] recomputes it on a *ladder* of integrators
//! ([`ConvergenceOptions::ladder`]): classical RK4 at `h`, `h/2`, `h/4`,
//! … and adaptive Dormand–Prince 5(4) at relative tolerances `1e-8`,
//! `1e-10`, `1e-12`. The first rung is the reference: the setting the
//! number is reported at.
//!
//! # Method
//! *Deterministic quantities* (an escape time, a periodic orbit, a
//! bifurcation value: anything that converges to one exact value as the
//! step goes to zero) get the **observed order** of the RK4 ladder,
//! `p = log2(|q_h − q_{h/2}| / |q_{h/2} − q_{h/4}|)`, and the **Richardson
//! estimate** of the reference's error, `(q_h − q_{h/2}) 2^p / (2^p − 1)`
//! (Richardson 1911; Roache, *Verification and Validation in Computational
//! Science*, 1998, §5.4). Both are reported only in the asymptotic range:
//! differences of one sign, shrinking (`p > 0.5`), and above rounding
//! (`1e-13` relative).
//!
//! *Averages on a chaotic attractor* (a Lyapunov exponent) cannot
//! converge pointwise: trajectories computed with different steps part
//! after a few hundred time units and sample the attractor differently. Two
//! rungs agree when their averages differ by less than their combined
//! statistical error.
//!
//! # The rule (one, for both kinds)
//! Each rung's value `q_i` comes with its stated 1σ error `σ_i` (the
//! batch-means standard error of an average; the resolution of a
//! deterministic value, e.g. the step for a step-quantised time). Rung `i`
//! **agrees** with the reference when
//! `|q_i − q_ref| ≤ z √(σ_ref² + σ_i²)` (default `z = 3`). The quantity
//! agrees when every rung does; its **discretisation spread** is
//! `δ = max_i |q_i − q_ref|`. A quantity that does not agree is never
//! left with its statistical error: [`QuantityConvergence::widened_error`]
//! is `√(σ_ref² + δ²)`, and it is `σ_ref` when the rungs agree. A rung
//! without a value (the run escaped there, say) is a disagreement of its
//! own kind ([`Agreement::Missing`]).

use crate::base::control::Control;
use crate::base::error::{AnalysisError, require_positive};
use crate::base::sweep::sweep;
use crate::integrate::dopri5::Dopri5Tolerances;
use crate::spectrum::lyapunov::options::{LyapunovOptions, TangentIntegrator};

/// One rung of the ladder: an integrator with its step or tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical RK4 with fixed step `h`.
    Rk4 {
        /// Step.
        h: f64,
    },
    /// Adaptive Dormand–Prince 5(4).
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

impl Integrator {
    /// `rk4 h=0.005`, `dopri5 rtol=1e-10` (h at 5 significant digits).
    pub fn describe(&self) -> String {
        match self {
            Integrator::Rk4 { h } => format!("rk4 h={}", crate::base::error::shown(*h)),
            Integrator::Dopri5 { rtol, .. } => format!("dopri5 rtol={rtol:e}"),
        }
    }

    /// The DOPRI5 tolerances of this rung (`None` for RK4).
    pub fn tolerances(&self) -> Option<Dopri5Tolerances> {
        match *self {
            Integrator::Rk4 { .. } => None,
            Integrator::Dopri5 { rtol, atol } => Some(Dopri5Tolerances {
                rtol,
                atol,
                ..Default::default()
            }),
        }
    }

    /// `opts` with this rung's integrator: `dt = h` for RK4, the
    /// tolerances for DOPRI5; every other option (window, interval,
    /// basis, …) as given, so the rungs differ only in the integrator.
    pub fn lyapunov_options(&self, opts: &LyapunovOptions) -> LyapunovOptions {
        let mut o = *opts;
        match self.tolerances() {
            None => {
                if let Integrator::Rk4 { h } = *self {
                    o.dt = h;
                }
                o.integrator = TangentIntegrator::Rk4;
            }
            Some(tol) => o.integrator = TangentIntegrator::Dopri5(tol),
        }
        o
    }
}

/// What a quantity is, which decides what the study reports of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QuantityKind {
    /// Converges to one value as the step goes to zero: observed order and
    /// Richardson estimate.
    Deterministic,
    /// A long-run average on an attractor: agreement within errors only.
    Average,
}

/// A value and its stated 1σ error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The value.
    pub value: f64,
    /// Its stated error (statistical σ, or resolution).
    pub error: f64,
}

/// Options of [`convergence_study`].
///
/// # Options
/// * `h` — the reference RK4 step. Default `0.01`.
/// * `halvings` — RK4 rungs below the reference: `h/2, …, h/2^halvings`.
///   Default `2` (so `h`, `h/2`, `h/4`; at least 2 for an observed order).
/// * `rtols` — DOPRI5 rungs. Default `[1e-8, 1e-10, 1e-12]`.
/// * `atol_factor` — `atol = rtol × atol_factor`. Default `1e-2`.
/// * `z` — the agreement factor of the rule. Default `3`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceOptions {
    /// Reference RK4 step.
    pub h: f64,
    /// RK4 halvings below the reference.
    pub halvings: usize,
    /// DOPRI5 relative tolerances.
    pub rtols: Vec<f64>,
    /// `atol / rtol`.
    pub atol_factor: f64,
    /// Agreement factor.
    pub z: f64,
}

impl Default for ConvergenceOptions {
    fn default() -> Self {
        Self {
            h: 0.01,
            halvings: 2,
            rtols: vec![1e-8, 1e-10, 1e-12],
            atol_factor: 1e-2,
            z: 3.0,
        }
    }
}

impl ConvergenceOptions {
    /// Check every field.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidOption`] naming the first bad field.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        require_positive("h", self.h)?;
        require_positive("atol_factor", self.atol_factor)?;
        require_positive("z", self.z)?;
        if self.halvings > 10 {
            return Err(AnalysisError::invalid(
                "halvings",
                self.halvings,
                "at most 10 (h / 1024)",
            ));
        }
        for r in &self.rtols {
            require_positive("rtols", *r)?;
        }
        Ok(())
    }

    /// The rungs: RK4 at `h, h/2, …`, then DOPRI5 at each `rtol`. The first
    /// is the reference.
    pub fn ladder(&self) -> Vec<Integrator> {
        let rk4 = (0..=self.halvings).map(|i| Integrator::Rk4 {
            h: self.h / (1u64 << i) as f64,
        });
        let dopri = self.rtols.iter().map(|&rtol| Integrator::Dopri5 {
            rtol,
            atol: rtol * self.atol_factor,
        });
        rk4.chain(dopri).collect()
    }
}

/// How a quantity's rungs compare with the reference.
#[derive(Debug, Clone, PartialEq)]
pub enum Agreement {
    /// Every rung within `z √(σ_ref² + σ_i²)`.
    Agrees,
    /// The rung (index into the ladder) farthest outside, with
    /// `|q_i − q_ref| / (z √(σ_ref² + σ_i²))`.
    Disagrees {
        /// Ladder index.
        rung: usize,
        /// The ratio (> 1).
        ratio: f64,
    },
    /// A rung (or the reference) has no value.
    Missing {
        /// Ladder index.
        rung: usize,
        /// Why (e.g. the run escaped there).
        reason: String,
    },
}

impl Agreement {
    /// `agrees`, `disagrees`, `missing`.
    pub fn name(&self) -> &'static str {
        match self {
            Agreement::Agrees => "agrees",
            Agreement::Disagrees { .. } => "disagrees",
            Agreement::Missing { .. } => "missing",
        }
    }
}

/// The convergence of one quantity over the ladder.
#[derive(Debug, Clone, PartialEq)]
pub struct QuantityConvergence {
    /// What it is.
    pub kind: QuantityKind,
    /// Its value at each rung (`None` where the rung has none).
    pub values: Vec<Option<Estimate>>,
    /// Observed order of the RK4 rungs (deterministic quantities in the
    /// asymptotic range only: an order at most 8, both differences above
    /// the two tightest DOPRI5 rungs' difference, the level to which the
    /// reference itself is known).
    pub observed_order: Option<f64>,
    /// Richardson estimate of the reference's error (same condition).
    pub richardson_error: Option<f64>,
    /// The DOPRI5 rungs' own order in their tolerance: `p` in
    /// `error ∝ rtol^p` from three tolerances in a constant ratio
    /// (deterministic quantities, same conditions as
    /// [`observed_order`](Self::observed_order) at rounding level).
    pub tolerance_order: Option<f64>,
    /// `max_i |q_i − q_ref|` over the rungs with a value.
    pub spread: Option<f64>,
    /// Largest `|q_i − q_ref| / (z √(σ_ref² + σ_i²))`.
    pub worst_ratio: Option<f64>,
    /// The rule's verdict.
    pub agreement: Agreement,
    /// The error to report: `σ_ref` if the rungs agree, else
    /// `√(σ_ref² + δ²)` (`None` without a reference value).
    pub widened_error: Option<f64>,
}

/// A study: the ladder, each rung's raw outcome, and each quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceStudy {
    /// The rungs, reference first.
    pub ladder: Vec<Integrator>,
    /// Per rung: the estimates, or why there are none.
    pub rungs: Vec<Result<Vec<Estimate>, String>>,
    /// Per quantity.
    pub quantities: Vec<QuantityConvergence>,
    /// The agreement factor used.
    pub z: f64,
}

/// Compute `kinds.len()` quantities on every rung of `opts.ladder()` (in
/// parallel, results in ladder order) and judge them by the rule of the
/// [module docs](crate::evidence::convergence).
///
/// `measure` returns, for one integrator, `Ok(Ok(estimates))` (one per
/// quantity, in the order of `kinds`), `Ok(Err(reason))` when the run has
/// no values there (an escape, say), or an error that aborts the study.
///
/// # Errors
/// [`AnalysisError::InvalidOption`] for bad options or a rung returning
/// the wrong number of estimates; the first error `measure` returns;
/// [`AnalysisError::Cancelled`].
pub fn convergence_study<F>(
    opts: &ConvergenceOptions,
    kinds: &[QuantityKind],
    measure: F,
    ctl: &Control<'_>,
) -> Result<ConvergenceStudy, AnalysisError>
where
    F: Fn(&Integrator) -> Result<Result<Vec<Estimate>, String>, AnalysisError> + Sync,
{
    opts.validate()?;
    let ladder = opts.ladder();
    let outs = sweep(&ladder, |_, rung| measure(&rung), ctl)?;
    let mut rungs = Vec::with_capacity(outs.len());
    for out in outs {
        let out = out?;
        if let Ok(v) = &out {
            if v.len() != kinds.len() {
                return Err(AnalysisError::invalid(
                    "measure",
                    v.len(),
                    "one estimate per quantity kind",
                ));
            }
        }
        rungs.push(out);
    }
    let quantities = kinds
        .iter()
        .enumerate()
        .map(|(q, &kind)| judge(kind, &ladder, &rungs, q, opts.z))
        .collect();
    Ok(ConvergenceStudy {
        ladder,
        rungs,
        quantities,
        z: opts.z,
    })
}

/// The rule applied to quantity `q` of every rung.
fn judge(
    kind: QuantityKind,
    ladder: &[Integrator],
    rungs: &[Result<Vec<Estimate>, String>],
    q: usize,
    z: f64,
) -> QuantityConvergence {
    let values: Vec<Option<Estimate>> = rungs
        .iter()
        .map(|r| r.as_ref().ok().map(|v| v[q]))
        .map(|e| e.filter(|e| e.value.is_finite() && e.error.is_finite()))
        .collect();
    let missing = |i: usize| Agreement::Missing {
        rung: i,
        reason: match &rungs[i] {
            Err(reason) => reason.clone(),
            Ok(_) => "not finite".to_string(),
        },
    };
    let (observed_order, richardson_error, tolerance_order) = match kind {
        QuantityKind::Deterministic => order(ladder, &values),
        QuantityKind::Average => (None, None, None),
    };
    let Some(Some(reference)) = values.first().copied() else {
        return QuantityConvergence {
            kind,
            values,
            observed_order,
            richardson_error,
            tolerance_order,
            spread: None,
            worst_ratio: None,
            agreement: missing(0),
            widened_error: None,
        };
    };
    let mut spread = 0.0_f64;
    let mut worst: Option<(usize, f64)> = None;
    let mut first_missing = None;
    for (i, v) in values.iter().enumerate().skip(1) {
        let Some(v) = v else {
            first_missing.get_or_insert(i);
            continue;
        };
        let d = (v.value - reference.value).abs();
        spread = spread.max(d);
        let allowed = z * reference.error.hypot(v.error);
        let ratio = if d == 0.0 {
            0.0
        } else if allowed > 0.0 {
            d / allowed
        } else {
            f64::INFINITY
        };
        if worst.is_none_or(|(_, w)| ratio > w) {
            worst = Some((i, ratio));
        }
    }
    let agreement = match (first_missing, worst) {
        (Some(i), _) => missing(i),
        (None, Some((rung, ratio))) if ratio > 1.0 => Agreement::Disagrees { rung, ratio },
        _ => Agreement::Agrees,
    };
    let widened_error = Some(match agreement {
        Agreement::Agrees => reference.error,
        _ => reference.error.hypot(spread),
    });
    QuantityConvergence {
        kind,
        values,
        observed_order,
        richardson_error,
        tolerance_order,
        spread: Some(spread),
        worst_ratio: worst.map(|(_, r)| r),
        agreement,
        widened_error,
    }
}

/// The largest observed RK4 order taken as one: twice the method's order
/// 4. Beyond it the differences are not truncation errors in the
/// asymptotic range (e.g. an error that changes its cause between the
/// rungs), and no order is given.
const MAX_RK4_ORDER: f64 = 8.0;

/// Observed order and Richardson error of the first three RK4 rungs (steps
/// `h, h/2, h/4`), in the asymptotic range (an order at most
/// [`MAX_RK4_ORDER`]) and with both differences above the difference of
/// the two tightest DOPRI5 rungs (below it the RK4 differences are not
/// resolved: the reference is known no better); and the DOPRI5 rungs' own
/// order in their tolerance.
fn order(
    ladder: &[Integrator],
    values: &[Option<Estimate>],
) -> (Option<f64>, Option<f64>, Option<f64>) {
    let dopri: Vec<(f64, f64)> = ladder
        .iter()
        .zip(values)
        .filter_map(|(i, v)| match (i, v) {
            (Integrator::Dopri5 { rtol, .. }, Some(v)) => Some((*rtol, v.value)),
            _ => None,
        })
        .collect();
    // the level to which the reference is known: the two tightest DOPRI5
    // rungs' difference
    let floor = match dopri[..] {
        [.., (_, a), (_, b)] => (a - b).abs(),
        _ => 0.0,
    };
    let tolerance_order = match dopri[..] {
        [(r0, q0), (r1, q1), (r2, q2)] => observed_order([r0, r1, r2], [q0, q1, q2]).map(|x| x.0),
        _ => None,
    };
    let rk4: Vec<(f64, f64)> = ladder
        .iter()
        .zip(values)
        .filter_map(|(i, v)| match (i, v) {
            (Integrator::Rk4 { h }, Some(v)) => Some((*h, v.value)),
            _ => None,
        })
        .take(3)
        .collect();
    let resolved = |a: f64, b: f64| (a - b).abs() > floor;
    match rk4[..] {
        [(h0, q0), (h1, q1), (h2, q2)] if resolved(q0, q1) && resolved(q1, q2) => {
            match observed_order([h0, h1, h2], [q0, q1, q2]) {
                Some((p, e)) if p <= MAX_RK4_ORDER => (Some(p), Some(e), tolerance_order),
                _ => (None, None, tolerance_order),
            }
        }
        _ => (None, None, tolerance_order),
    }
}

/// The observed order `p` of a method from a quantity computed at three
/// steps in a constant ratio `r = h0/h1 = h1/h2`, and the Richardson
/// estimate of the error of the coarsest value, `|q0 − q1| r^p / (r^p −
/// 1)`. `None` outside the asymptotic range: steps not in a constant
/// ratio, differences of opposite signs or at rounding level (`1e-13`
/// relative), or `p ≤ 0.5`.
pub fn observed_order(steps: [f64; 3], values: [f64; 3]) -> Option<(f64, f64)> {
    let [h0, h1, h2] = steps;
    let [q0, q1, q2] = values;
    let r = h0 / h1;
    if !(r > 1.0 && r.is_finite()) || (h1 / h2 - r).abs() > 1e-12 * r {
        return None;
    }
    let (d1, d2) = (q0 - q1, q1 - q2);
    let floor = 1e-13 * q0.abs().max(q1.abs()).max(f64::MIN_POSITIVE);
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // also rejects NaN
    if !(d1.abs() > floor && d2.abs() > floor) || d1.signum() != d2.signum() {
        return None;
    }
    let p = (d1 / d2).abs().ln() / r.ln();
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(p > 0.5) {
        return None;
    }
    let rp = r.powf(p);
    Some((p, (d1 * rp / (rp - 1.0)).abs()))
}
