//! Evaluators for the "Quantifying Chaos" section: the spectrum at
//! Table 1, its sum, the Kaplan–Yorke dimension, and the class of the
//! long run (Figures 4 and 5).
//!
//! # Significance
//! Every exponent carries a batch-means standard error σ (see
//! [`analysis::lyapunov`]). An exponent counts as *positive* when it
//! exceeds both `3σ` and the finite-time floor `10/T` (T the averaging
//! time: the O(1/T) bias of a finite-time exponent of a non-chaotic orbit,
//! which batch means do not see); it counts as *zero* when
//! `|λ| ≤ 3σ + 10/T`. A value claim printed to 3 decimals agrees when
//! `|computed − reported| ≤ tolerance + 2σ`.

use std::cmp::Ordering;

use analysis::{kaplan_yorke_dimension, AttractorClass, LyapunovOutcome, LyapunovSpectrum};
use model::{FuelSlosh, Variant};

use super::context::Context;
use super::criteria::Knobs;
use super::criteria::{self, class_rule, sign};
use super::verdict::{verdict_if, Finding, Findings, Verdict};
use crate::error::FigureError;
use crate::ledger::Claim;
use crate::text::sig;
use crate::text::value_pm;
use analysis::kaplan_yorke_with_uncertainty;

/// Exponent `j` of a spectrum with its σ and window: the whole averaging
/// window, or (when the knobs halve windows) the first half of its batches.
fn exponent<const N: usize>(s: &LyapunovSpectrum<N>, j: usize, k: &Knobs) -> (f64, f64, f64) {
    if k.halved() {
        s.first_half(j)
    } else {
        (s.exponents[j], s.uncertainty[j], s.averaging_time)
    }
}

/// The Kaplan–Yorke dimension of a spectrum as its signs allow.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ky {
    /// Exact: no exponent positive, and the only zero ones are zero by
    /// construction (the autonomous extension's phase exponent): 0 for a
    /// periodic orbit of the forced flow, 1 in the extension.
    Exact(usize),
    /// No exponent positive, but some within resolution of 0: D_KY lies
    /// between the two counts (a periodic orbit or a torus, undecided);
    /// with Kaplan–Yorke's value and its error for the verdict.
    Between(usize, usize, f64, f64),
    /// Kaplan & Yorke (1979) on the exponents, with the batch-means error
    /// ([`kaplan_yorke_with_uncertainty`]).
    Value(f64, f64),
}

impl Ky {
    /// The dimension and its error, as the verdicts read them.
    fn value(self) -> (f64, f64) {
        match self {
            Ky::Exact(n) => (n as f64, 0.0),
            Ky::Between(_, _, d, u) | Ky::Value(d, u) => (d, u),
        }
    }

    /// "D_KY = 0 (exact: …)", "D_KY between 0 and 1 (…)" or
    /// "D_KY = 3.54 ± 0.03".
    fn text(self) -> String {
        match self {
            Ky::Exact(n) => format!("D_KY = {n} (exact: no positive exponent)"),
            Ky::Between(a, b, _, _) => {
                format!(
                    "D_KY between {a} and {b} (no positive exponent; {} within resolution of 0)",
                    b - a
                )
            }
            Ky::Value(d, u) => format!("D_KY = {}", value_pm(d, u)),
        }
    }
}

/// The Kaplan–Yorke dimension of `s` whose first `exact_zeros` exponents
/// are known to be zero by construction (1 for the autonomous extension,
/// 0 for the forced flow): signs by the class rule's sign test.
fn ky<const N: usize>(s: &LyapunovSpectrum<N>, exact_zeros: usize, k: &Knobs) -> Ky {
    let signs: Vec<Ordering> = (0..N)
        .map(|j| {
            let (l, u, t) = exponent(s, j, k);
            sign(l, u, t, k)
        })
        .collect();
    let (d, u) = kaplan_yorke_with_uncertainty(s);
    match analysis::kaplan_yorke_by_signs(&signs, exact_zeros) {
        None => Ky::Value(d, u),
        Some((lo, hi)) if lo == hi => Ky::Exact(lo),
        Some((lo, hi)) => Ky::Between(lo, hi, d, u),
    }
}

/// Positive by the sign rule.
fn positive(l: f64, sigma: f64, window: f64, k: &Knobs) -> bool {
    sign(l, sigma, window, k) == Ordering::Greater
}

fn spectrum_text<const N: usize>(s: &LyapunovSpectrum<N>) -> String {
    let parts: Vec<String> = s
        .exponents
        .iter()
        .zip(&s.uncertainty)
        .map(|(l, u)| value_pm(*l, *u))
        .collect();
    format!("({})", parts.join(", "))
}

/// A run without a spectrum: the escape rule, or (tangent breakdown) no
/// exponent to judge.
fn no_spectrum(v: Variant, o: &LyapunovOutcome<4>) -> Finding {
    match o {
        LyapunovOutcome::Escaped(e) => criteria::escaped(v, e),
        LyapunovOutcome::TangentBreakdown { t } => Finding::of(
            v,
            Verdict::NotReproduced,
            format!("tangent breakdown at t = {}", sig(*t, 4)),
            "no exponents to judge",
        ),
        LyapunovOutcome::Completed(_) => unreachable!("only called without a spectrum"),
    }
}

/// Per variant: the forced 4-exponent spectrum, or the escape rule.
fn per_spectrum(
    ctx: &Context<'_>,
    k: &Knobs,
    f: impl Fn(Variant, &LyapunovSpectrum<4>) -> Result<Finding, FigureError>,
) -> Findings {
    ctx.variants()
        .iter()
        .map(|&v| Ok((v, ctx.forced(v, k)?)))
        .collect::<Result<Vec<_>, FigureError>>()?
        .into_iter()
        .map(|(variant, forced)| match forced.spectrum() {
            Some(s) if !finite_spectrum(s) => Ok(Finding::of(
                variant,
                Verdict::NotCheckable,
                "not finite",
                "the spectrum has a value that is not finite (an exponent, its error or the averaged divergence overflowed): nothing to compare",
            )),
            Some(s) => f(variant, s),
            None => Ok(no_spectrum(variant, forced)),
        })
        .collect()
}

/// Whether every exponent, error and the averaged divergence is finite.
fn finite_spectrum<const N: usize>(s: &LyapunovSpectrum<N>) -> bool {
    s.exponents
        .iter()
        .chain(&s.uncertainty)
        .chain(std::iter::once(&s.divergence))
        .all(|x| x.is_finite())
}

/// `lyap.spectrum`: the four exponents against the reported ones.
pub fn spectrum(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let (reported, tol) = ctx.ledger.vector::<4>(&claim.id)?;
    let tol = k.cutoff("tolerance", tol);
    per_spectrum(ctx, k, |v, s| {
        let e: Vec<(f64, f64, f64)> = (0..4).map(|j| exponent(s, j, k)).collect();
        let off: Vec<f64> = (0..4)
            .map(|j| (e[j].0 - reported[j]).abs() - tol - 2.0 * e[j].1)
            .collect();
        let worst = (0..4)
            .max_by(|&a, &b| off[a].total_cmp(&off[b]))
            .expect("four exponents");
        Ok(Finding::of(
            v,
            verdict_if(off.iter().all(|d| *d <= 0.0)),
            spectrum_text(s),
            format!(
                "largest miss λ{}: {} against {} (allowed: printed precision {} + 2σ)",
                worst + 1,
                value_pm(e[worst].0, e[worst].1),
                reported[worst],
                sig(tol, 2)
            ),
        ))
    })
}

/// `lyap.positive`: λ1 positive from the stated initial condition and
/// from at least `min_other_starts` of the other starts
/// ([`Context::other_initial_conditions`]); starts that reach another
/// attractor or escape are listed (coexisting attractors).
pub fn positive_exponent(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let starts = ctx.other_initial_conditions()?;
    let needed = k.count("min_other_starts", 1);
    per_spectrum(ctx, k, |v, s| {
        let (l, u, t) = exponent(s, 0, k);
        let others = ctx.spectra_from_other_starts(v)?;
        let mut confirmed = 0;
        let parts: Vec<String> = starts
            .iter()
            .zip(others)
            .map(|(x, o)| {
                let x = format!(
                    "({})",
                    x.iter().map(|c| sig(*c, 2)).collect::<Vec<_>>().join(", ")
                );
                match o.spectrum() {
                    Some(r) => {
                        let (lr, ur, tr) = exponent(r, 0, k);
                        confirmed += usize::from(positive(lr, ur, tr, k));
                        format!("{x}: {}", value_pm(lr, ur))
                    }
                    None => format!("{x}: escapes"),
                }
            })
            .collect();
        Ok(Finding::of(
            v,
            verdict_if(positive(l, u, t, k) && confirmed >= needed),
            format!(
                "λ1 = {}; positive from {confirmed} of {} other starts",
                value_pm(l, u),
                starts.len()
            ),
            format!(
                "needed: positive from {} and from at least {needed} other; other starts: {}",
                ctx.start_name(),
                parts.join("; ")
            ),
        ))
    })
}

/// `lyap.lambda2_zero`: the autonomous extension's λ2 (the spectrum in
/// which a zero exponent is expected) is zero and is the phase exponent.
pub fn lambda2_zero(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    ctx.spectra()?
        .iter()
        .map(|r| {
            let (Some(f), Some(e)) = (r.forced.spectrum(), r.extended.spectrum()) else {
                return Ok(no_spectrum(r.variant, &r.forced));
            };
            let (l2, u2, t) = exponent(e, 1, k);
            let zero = sign(l2, u2, t, k) == Ordering::Equal;
            // the rank of the extension's phase exponent: the one nearest 0
            let rank = (0..e.exponents.len())
                .min_by(|&a, &b| e.exponents[a].abs().total_cmp(&e.exponents[b].abs()))
                .expect("five exponents")
                + 1;
            Ok(Finding::of(
                r.variant,
                verdict_if(zero && rank == 2),
                format!(
                    "extension λ2 = {}; forced λ2 = {}",
                    value_pm(l2, u2),
                    value_pm(f.exponents[1], f.uncertainty[1])
                ),
                format!(
                    "the extension's phase exponent (exactly 0) is λ{rank} of 5; the forced 4-D spectrum needs no zero exponent and is not consulted"
                ),
            ))
        })
        .collect()
}

/// `lyap.sum_reported`: the paper's spectrum against its divergence.
pub fn sum_reported(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let (reported, tol) = ctx.ledger.vector::<4>("lyap.spectrum")?;
    let tol = k.cutoff("tolerance", tol);
    let sum: f64 = reported.iter().sum();
    let div = analysis::divergence(
        &FuelSlosh::new(&ctx.params, Variant::Printed),
        0.0,
        &ctx.initial.to_array(),
    );
    let allowed = 4.0 * tol;
    let ok = (sum - div).abs() <= allowed;
    Ok(vec![Finding::paper(
        if ok { Verdict::Reproduced } else { Verdict::Inconsistent },
        format!("Σλ (reported) = {}", sig(sum, 4)),
        format!(
            "the reported exponents sum to {} and ∇·f = −2ζωn − cs = {} (computed); allowed: 4 × printed precision = {}",
            sig(sum, 4),
            sig(div, 4),
            sig(allowed, 2)
        ),
    )])
}

/// `lyap.sum_computed`: the computed spectrum against the computed
/// time-averaged divergence.
pub fn sum_computed(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let tol = k.cutoff("sum_tol", 1e-6);
    per_spectrum(ctx, k, |v, s| {
        let d = s.sum_minus_divergence.unwrap_or(f64::INFINITY);
        Ok(Finding::of(
            v,
            verdict_if(d.abs() < tol),
            format!("Σλ − ⟨∇·f⟩ = {}", crate::text::magnitude_bound(d)),
            format!(
                "Σλ = {} against ⟨∇·f⟩ = {}, to the check's tolerance {}",
                crate::text::num(s.exponents.iter().sum::<f64>(), 6),
                crate::text::num(s.divergence, 6),
                sig(tol, 1)
            ),
        ))
    })
}

/// `ky.from_reported`: Kaplan–Yorke of the paper's own spectrum.
pub fn ky_from_reported(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let (spectrum, _) = ctx.ledger.vector::<4>("lyap.spectrum")?;
    let (reported, tol) = ctx.ledger.scalar(&claim.id)?;
    let tol = k.cutoff("tolerance", tol);
    let d = kaplan_yorke_dimension(&spectrum).map_err(FigureError::Analysis)?;
    let ok = (d - reported).abs() <= tol;
    Ok(vec![Finding::paper(
        if ok { Verdict::Reproduced } else { Verdict::Inconsistent },
        format!("D_KY = {}", sig(d, 4)),
        format!(
            "Kaplan–Yorke (1979) of the reported spectrum gives {} against the reported {reported} (tolerance {})",
            sig(d, 4),
            sig(tol, 2)
        ),
    )])
}

/// `ky.dimension`.
pub fn ky_dimension(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let (reported, tol) = ctx.ledger.scalar(&claim.id)?;
    let tol = k.cutoff("tolerance", tol);
    per_spectrum(ctx, k, |v, s| {
        let forced = ky(s, 0, k);
        let (d, u) = forced.value();
        let ext = ctx.spectra_of(v)?.extended.spectrum().map(|e| ky(e, 1, k));
        Ok(Finding::of(
            v,
            verdict_if((d - reported).abs() <= tol + 2.0 * u),
            forced.text(),
            format!(
                "of the 4 forced exponents, against {reported} (allowed: {} + 2σ){}",
                sig(tol, 2),
                ext.map_or(String::new(), |e| format!(
                    "; of the 5-exponent extension: {}",
                    e.text()
                ))
            ),
        ))
    })
}

/// `ky.exceeds_3`.
pub fn ky_exceeds_3(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let z = class_rule(k).sigma_factor;
    per_spectrum(ctx, k, |v, s| {
        let e = ky(s, 0, k);
        let (d, u) = e.value();
        Ok(Finding::of(
            v,
            verdict_if(d - z * u > 3.0),
            e.text(),
            format!("D_KY − {}σ = {}", sig(z, 3), crate::text::num(d - z * u, 3)),
        ))
    })
}

/// The certified class of the long run from the stated initial condition,
/// re-read under the knobs' class rule (the halved window when asked): the
/// one chaos criterion of the claims about the attractor at Table 1.
pub(super) fn class_at_table1(
    ctx: &Context<'_>,
    v: Variant,
    k: &Knobs,
) -> Result<(AttractorClass, String), FigureError> {
    let r = ctx.classified(v)?;
    let e = if k.halved() {
        r.run.halved_evidence()
    } else {
        r.run.evidence
    };
    let class = analysis::decide(&e, &r.facts, &class_rule(k)).attractor_class();
    let f = |x: Option<f64>| x.map_or("—".to_string(), |x| sig(x, 3));
    let l1 = match (e.lambda1, e.sigma) {
        (Some(l), Some(u)) => value_pm(l, u),
        (l, u) => format!("{} ± {}", f(l), f(u)),
    };
    let text = format!(
        "{class}: λ1 = {l1}, K = {}, section {} (window {} s)",
        f(e.k),
        e.return_period
            .map_or("without period".to_string(), |p| format!("period {p}")),
        sig(e.window, 4)
    );
    Ok((class, text))
}

/// Per variant, whether the class of the long run passes `test`; an
/// escaping run by the escape rule.
fn by_class(ctx: &Context<'_>, k: &Knobs, test: impl Fn(&AttractorClass) -> bool) -> Findings {
    ctx.variants()
        .iter()
        .map(|&v| {
            if let Some(e) = ctx.classified(v)?.run.orbit.escape {
                return Ok(criteria::escaped(v, &e));
            }
            let (class, text) = class_at_table1(ctx, v, k)?;
            Ok(Finding::of(
                v,
                verdict_if(test(&class)),
                class.to_string(),
                text,
            ))
        })
        .collect()
}

/// `fig4.chaotic`: the long run is chaotic by the class rule.
pub fn chaotic_time_series(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    by_class(ctx, k, AttractorClass::is_chaotic)
}

/// `fig5.not_periodic`: neither a limit cycle nor a torus — by the one
/// chaos criterion (undecided is neither).
pub fn not_periodic(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    by_class(ctx, k, AttractorClass::is_chaotic)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectrum(divergence: f64) -> LyapunovSpectrum<4> {
        crate::compute::spectra::made_up([0.1, 0.0, -0.1, -0.2], divergence, 0.0)
    }

    /// The made-up spectra average over 10 s: the resolution c/T is 1, so
    /// an exponent is signed only beyond ±1.
    #[test]
    fn kaplan_yorke_is_exact_where_the_signs_fix_it() {
        let k = Knobs::nominal();
        let ky_of =
            |e: [f64; 4], zeros| ky(&crate::compute::spectra::made_up(e, 0.0, 0.0), zeros, &k);
        assert_eq!(ky_of([-2.0, -3.0, -4.0, -5.0], 0), Ky::Exact(0));
        assert_eq!(ky_of([0.0, -3.0, -4.0, -5.0], 1), Ky::Exact(1));
        assert!(matches!(
            ky_of([0.0, -3.0, -4.0, -5.0], 0),
            Ky::Between(0, 1, _, _)
        ));
        assert!(matches!(
            ky_of([0.0, 0.1, -4.0, -5.0], 1),
            Ky::Between(1, 2, _, _)
        ));
        assert!(
            matches!(ky_of([3.0, 0.0, -4.0, -5.0], 1), Ky::Value(d, _) if (d - 2.75).abs() < 1e-12)
        );
        assert_eq!(
            Ky::Exact(1).text(),
            "D_KY = 1 (exact: no positive exponent)"
        );
    }

    #[test]
    fn a_spectrum_with_a_non_finite_value_is_not_judged() {
        assert!(finite_spectrum(&spectrum(-0.2)));
        assert!(!finite_spectrum(&spectrum(f64::INFINITY)));
        assert!(!finite_spectrum(&spectrum(f64::NAN)));
    }
}
