//! The certified class as a pure function of a run's evidence, the facts
//! certification established about it, and the rule: [`decide`],
//! [`Facts`].
//!
//! What Newton, the section's curve and the two-exponent run established
//! does not depend on a cut-off; which class those facts earn does. Kept
//! apart, the decision is written once: [`certified_orbit`](crate::certified_orbit)
//! and the planes gather the facts the run's own rule asks for (each
//! [`Uncertain::Unchecked`] answer names the next one to compute), and a
//! reader re-reads a class under another rule (a halved window, a moved
//! cut-off) without integrating again.
//!
//! # Method
//! With `z`, `c`, `K*` of the rule, `T` the window, `res = c / T` and `tol =
//! max(zσ, res)`, in this order:
//!
//! 1. escaped: the escape time; no λ1: undecided (no exponent);
//! 2. `λ1 − zσ > res`: chaotic if `K ≥ K*`, else the tests disagree (a
//!    stable orbit has λ1 < 0, so Newton is not needed);
//! 3. where `λ1 + zσ < 0` (a stable orbit has λ1 < 0; a torus or a
//!    marginal orbit, λ1 ≈ 0 within its error, is not sent to Newton),
//!    Newton's certificate: periodic k if `|λ1 − λ1(μ)| ≤ tol`, else the
//!    tests disagree;
//! 4. `λ1 < −tol` without a certificate: the transient is still shrinking;
//! 5. `K ≥ K*`: the tests disagree;
//! 6. a torus on the section and `λ2 + zσ₂ < 0`: quasi-periodic; otherwise
//!    within resolution, no torus.

use crate::certify::certified_class::{
    CertifiedClass, ChaosCertificate, Check, Disagreement, TorusCertificate, Uncertain,
};
use crate::certify::periodic_certificate::{NotPeriodic, PeriodicFacts};
use crate::certify::torus::TorusEvidence;
use crate::classify::rule::{ClassRule, Evidence};

/// What certification established about one run; `None` where it was not
/// computed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Facts {
    /// Newton's outcome on the proposed periods.
    pub periodic: Option<Result<PeriodicFacts, NotPeriodic>>,
    /// The section's curve evidence (`Some(None)`: too few points).
    pub curve: Option<Option<TorusEvidence>>,
    /// λ2 and its error from the two-exponent run (`Some(None)`: the run
    /// broke down).
    pub lambda2: Option<Option<(f64, f64)>>,
}

/// The certified class of a run with `evidence`, given `facts`, under
/// `rule` (see the [module docs](self)). A fact the rule needs and `facts`
/// lacks gives [`Uncertain::Unchecked`] naming it.
pub fn decide(evidence: &Evidence, facts: &Facts, rule: &ClassRule) -> CertifiedClass {
    let window = evidence.window;
    let resolution = rule.resolution / window;
    if let Some(time) = evidence.escape_time {
        return CertifiedClass::Escaped { time };
    }
    let (Some(l1), Some(sigma)) = (evidence.lambda1, evidence.sigma) else {
        return CertifiedClass::Undecided(Uncertain::NoExponent);
    };
    let tol = rule.tolerance(sigma, window);
    let z = rule.sigma_factor;
    let k = evidence.k;
    let chaotic_k = k.is_some_and(|k| k >= rule.k_chaos);
    if l1 - z * sigma > resolution {
        return match k {
            Some(k) if chaotic_k => CertifiedClass::Chaotic(ChaosCertificate {
                lambda1: l1,
                sigma,
                lower_bound: l1 - z * sigma,
                resolution,
                k,
            }),
            _ => CertifiedClass::Undecided(Uncertain::TestsDisagree(
                Disagreement::ExponentWithoutZeroOne,
            )),
        };
    }
    // a stable orbit has λ1 < 0: Newton only where λ1 is negative beyond
    // its own error (a slowly contracting orbit inside the resolution
    // qualifies; a torus or a marginal orbit, λ1 ≈ 0 ± zσ, does not)
    if l1 + z * sigma < 0.0 {
        let not_periodic = match facts.periodic {
            None => return CertifiedClass::Undecided(Uncertain::Unchecked(Check::Periodic)),
            Some(Ok(cert)) if (l1 - cert.implied_lambda1).abs() <= tol => {
                return CertifiedClass::Periodic(cert);
            }
            Some(Ok(cert)) => {
                return CertifiedClass::Undecided(Uncertain::TestsDisagree(
                    Disagreement::PeriodicExponent {
                        period: cert.period,
                        measured: l1,
                        implied: cert.implied_lambda1,
                    },
                ));
            }
            Some(Err(why)) => why,
        };
        if l1 < -tol {
            return CertifiedClass::Undecided(Uncertain::TransientShrinking(not_periodic));
        }
    }
    if chaotic_k {
        return CertifiedClass::Undecided(Uncertain::TestsDisagree(
            Disagreement::ZeroOneWithoutExponent,
        ));
    }
    let Some(curve) = facts.curve else {
        return CertifiedClass::Undecided(Uncertain::Unchecked(Check::Curve));
    };
    let (Some(c), Some(kv)) = (curve.filter(|c| c.torus), k) else {
        return CertifiedClass::Undecided(Uncertain::WithinResolution {
            curve,
            lambda2: None,
        });
    };
    match facts.lambda2 {
        None => CertifiedClass::Undecided(Uncertain::Unchecked(Check::SecondExponent)),
        Some(Some((l2, s2))) if l2 + z * s2 < 0.0 => {
            CertifiedClass::QuasiPeriodic(TorusCertificate {
                lambda1: l1,
                sigma,
                lambda2: l2,
                sigma2: s2,
                k: kv,
                curve: c,
            })
        }
        Some(lambda2) => CertifiedClass::Undecided(Uncertain::WithinResolution { curve, lambda2 }),
    }
}
