//! The convergence table's data: the forced spectrum of every variant on
//! every rung of the integrator ladder (RK4 at h, h/2, h/4; DOPRI5 at three
//! tolerances) and the escape time of every variant that escapes, each
//! judged by the one rule of [`analysis::convergence_study`].

use std::sync::atomic::AtomicBool;

use analysis::{
    convergence_study, exit_time, kaplan_yorke_with_uncertainty, lyapunov_spectrum_with, sweep,
    Agreement, AnalysisError, Control, ConvergenceStudy, Estimate, ExitTimeOptions, Integrator,
    LyapunovOutcome, LyapunovSpectrum, QuantityConvergence, QuantityKind,
};
use model::{FuelSlosh, Params, Variant, ESCAPE_RADIUS};

use crate::budget;
use crate::error::FigureError;
use crate::progress::Progress;
use crate::settings::{self, ConvergenceSettings, Quality};
use crate::text::{num, sig};

/// The quantities of the spectrum study, in order.
pub const SPECTRUM_QUANTITIES: [&str; 5] = ["λ1", "λ2", "λ3", "λ4", "D_KY"];

/// The convergence evidence of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantConvergence {
    /// The variant.
    pub variant: Variant,
    /// The forced spectrum at every rung (rung 0 is the Lyapunov table's),
    /// or why a rung has none: a DOPRI5 rung that reached its attempt cap
    /// ([`crate::budget::dopri5_attempts`]).
    pub spectra: Vec<Result<LyapunovOutcome<4>, String>>,
    /// λ1 … λ4 and D_KY over the ladder.
    pub spectrum: ConvergenceStudy,
    /// The escape time over the ladder, for a variant whose reference run
    /// escapes: located on the sphere `|x| = ESCAPE_RADIUS`.
    pub escape: Option<ConvergenceStudy>,
}

impl VariantConvergence {
    /// The convergence of exponent `j` of the forced spectrum.
    pub fn exponent(&self, j: usize) -> &QuantityConvergence {
        &self.spectrum.quantities[j]
    }
}

/// The ladder of each of `variants`: the forced spectrum on every rung (in
/// parallel over variants and rungs, results in order), then the studies.
///
/// # Errors
/// [`FigureError::Cancelled`], analysis errors for invalid options.
pub fn compute(
    params: &Params,
    x0: [f64; 4],
    variants: &[Variant],
    s: &ConvergenceSettings,
    ctl: &Control<'_>,
) -> Result<Vec<VariantConvergence>, FigureError> {
    let ladder = s.ladder.ladder();
    let jobs: Vec<(Variant, Integrator)> = variants
        .iter()
        .flat_map(|&v| ladder.iter().map(move |&r| (v, r)))
        .collect();
    // the cancel flag reaches into every run; progress ticks per run
    let inner = Control {
        cancel: ctl.cancel,
        on_progress: None,
    };
    let runs = sweep(
        &jobs,
        |_, (variant, rung)| {
            let sys = FuelSlosh::new(params, variant);
            let opts = budget::rung_options(&rung, &s.lyapunov);
            match lyapunov_spectrum_with(&sys, 0.0, x0, &opts, &inner) {
                Err(AnalysisError::TooManySteps { max_steps, t }) => Ok(Err(format!(
                    "more than {max_steps} DOPRI5 steps by t = {} s (at most {} per second: \
                     the system is stiff)",
                    num(t, 3),
                    num(budget::MAX_DOPRI5_ATTEMPTS_PER_SECOND, 3)
                ))),
                r => r.map(Ok),
            }
        },
        ctl,
    )
    .map_err(|_| FigureError::Cancelled)?;
    let mut runs = runs.into_iter();
    let quiet = Control::default();
    let mut out = Vec::new();
    for &variant in variants {
        let spectra = (0..ladder.len())
            .map(|_| runs.next().expect("one run per rung"))
            .collect::<Result<Vec<_>, _>>()?;
        let kinds = [QuantityKind::Average; 5];
        let spectrum = convergence_study(
            &s.ladder,
            &kinds,
            |rung| {
                let i = ladder.iter().position(|r| r == rung).expect("a rung");
                Ok(match &spectra[i] {
                    Ok(o) => spectrum_estimates(o),
                    Err(reason) => Err(reason.clone()),
                })
            },
            &quiet,
        )?;
        let escape = match &spectra[0] {
            Ok(LyapunovOutcome::Escaped(_)) => Some(escape_study(params, variant, x0, s, ctl)?),
            _ => None,
        };
        out.push(VariantConvergence {
            variant,
            spectra,
            spectrum,
            escape,
        });
    }
    Ok(out)
}

/// [`compute`] with the convergence table's settings at `quality`, under a
/// progress bar labelled `label` that advances once per run (the table,
/// the Lyapunov table and the audit read the same).
///
/// # Errors
/// As [`compute`].
pub fn compute_at(
    params: &Params,
    x0: [f64; 4],
    variants: &[Variant],
    quality: Quality,
    progress: &Progress,
    label: &str,
    cancel: &AtomicBool,
) -> Result<Vec<VariantConvergence>, FigureError> {
    let s = settings::convergence(quality);
    let n = (variants.len() * s.ladder.ladder().len()) as u64;
    progress.run(n, label, cancel, |ctl| {
        compute(params, x0, variants, &s, ctl)
    })
}

/// λ1 … λ4 and D_KY with their batch-means errors, or why there are none.
fn spectrum_estimates(o: &LyapunovOutcome<4>) -> Result<Vec<Estimate>, String> {
    from_spectrum(o, |sp| {
        let mut v: Vec<Estimate> = sp
            .exponents
            .iter()
            .zip(&sp.uncertainty)
            .map(|(&value, &error)| Estimate { value, error })
            .collect();
        let (d, du) = kaplan_yorke_with_uncertainty(sp);
        v.push(Estimate {
            value: d,
            error: du,
        });
        v
    })
}

/// The estimates `f` reads from a completed spectrum, or why a run has
/// none (`escaped at t = …`, `tangent breakdown at t = …`).
pub fn from_spectrum(
    o: &LyapunovOutcome<4>,
    f: impl FnOnce(&LyapunovSpectrum<4>) -> Vec<Estimate>,
) -> Result<Vec<Estimate>, String> {
    match o {
        LyapunovOutcome::Completed(sp) => Ok(f(sp)),
        LyapunovOutcome::Escaped(e) => Err(format!("escaped at t = {}", num(e.t, 4))),
        LyapunovOutcome::TangentBreakdown { t } => {
            Err(format!("tangent breakdown at t = {}", num(*t, 4)))
        }
    }
}

/// The escape time of `variant` from `x0` on every rung, located on the
/// sphere. The reference's stated error is its step (the escape times
/// reported elsewhere are the end of the step that crossed); the other
/// rungs' are zero, so the rule allows `3 h`.
fn escape_study(
    params: &Params,
    variant: Variant,
    x0: [f64; 4],
    s: &ConvergenceSettings,
    ctl: &Control<'_>,
) -> Result<ConvergenceStudy, FigureError> {
    let sys = FuelSlosh::new(params, variant);
    let opts = ExitTimeOptions {
        radius: ESCAPE_RADIUS,
        duration: s.lyapunov.transient + s.lyapunov.averaging,
        max_steps: budget::dopri5_attempts(&s.lyapunov),
    };
    let h_ref = s.ladder.h;
    Ok(convergence_study(
        &s.ladder,
        &[QuantityKind::Deterministic],
        |rung| {
            let error = match rung {
                Integrator::Rk4 { h } if *h == h_ref => h_ref,
                _ => 0.0,
            };
            match exit_time(&sys, 0.0, x0, rung, &opts) {
                Err(AnalysisError::TooManySteps { max_steps, t }) => Ok(Err(format!(
                    "more than {max_steps} steps by t = {} s (the system is stiff)",
                    num(t, 3)
                ))),
                r => Ok(r?.map(|t| vec![Estimate { value: t, error }])),
            }
        },
        ctl,
    )?)
}

/// The agreement of quantity `q` of `study` by the rule, naming the rung
/// by its integrator (the ladders of `tables/bifurcations.md` and
/// `tables/fig7_convergence.md`).
pub fn agreement_with_integrator(study: &ConvergenceStudy, q: usize) -> String {
    match &study.quantities[q].agreement {
        Agreement::Agrees => "agrees".into(),
        Agreement::Disagrees { rung, ratio } => format!(
            "disagrees ({}: {}× the allowed)",
            study.ladder[*rung].describe(),
            sig(*ratio, 2)
        ),
        Agreement::Missing { rung, reason } => {
            format!("missing at {}: {reason}", study.ladder[*rung].describe())
        }
    }
}

/// The rule, as printed beside every verdict.
pub fn rule_text(z: f64) -> String {
    format!(
        "rung i agrees with the reference (rung 1) when |q_i − q_ref| ≤ {z} √(σ_ref² + σ_i²), \
         σ the stated 1σ error (batch-means standard error of an average; for an escape time \
         the reference's step, since reported escape times are the end of the step that \
         crossed). A quantity agrees when every rung does; δ = max |q_i − q_ref| is its \
         discretisation spread. A quantity that does not agree is reported with the widened \
         error √(σ_ref² + δ²), never with its statistical error alone."
    )
}
