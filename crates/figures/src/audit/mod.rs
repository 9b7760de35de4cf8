//! The audit: every claim of the paper (`paper/claims.json`) evaluated
//! under every model variant by calling the analysis code, with a verdict
//! and a one-line reason built from the computed numbers.
//!
//! Each claim id has exactly one [`Evaluator`] in [`EVALUATORS`]; a test
//! checks the two lists match. An evaluator returns [`Finding`]s: one per
//! variant, or one variant-independent finding for statements of the paper
//! about itself (an internal inconsistency). Nothing here compares with a
//! typed-in answer: the only numbers from the paper are those read from the
//! ledger.
//!
//! Verdicts:
//! * `reproduced` — the computation agrees within the printed tolerance (or
//!   the qualitative test passes);
//! * `not reproduced` — it does not;
//! * `inconsistent` — the paper's own statements disagree with each other;
//! * `not applicable` — the claim presupposes something the variant lacks
//!   (e.g. an attractor, when the variant escapes);
//! * `not checkable` — nothing to compute (a schematic, an uncited benchmark).

mod bifurcation_claims;
mod context;
mod dynamics_claims;
mod equilibrium_claims;
mod lyapunov_claims;
mod paper_claims;
mod render;

use model::Variant;

pub use context::Context;
pub use render::{to_json, to_markdown};

use crate::error::FigureError;
use crate::ledger::{Claim, Ledger};

/// The outcome of checking one claim under one reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Verdict {
    /// Agrees within tolerance, or the qualitative test passes.
    Reproduced,
    /// Does not.
    NotReproduced,
    /// The paper's own statements disagree.
    Inconsistent,
    /// The claim presupposes what the variant lacks.
    NotApplicable,
    /// Nothing to compute.
    NotCheckable,
}

impl Verdict {
    /// Every verdict, in report order.
    pub const ALL: [Verdict; 5] = [
        Verdict::Reproduced,
        Verdict::NotReproduced,
        Verdict::Inconsistent,
        Verdict::NotApplicable,
        Verdict::NotCheckable,
    ];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "not reproduced",
            Verdict::Inconsistent => "inconsistent",
            Verdict::NotApplicable => "not applicable",
            Verdict::NotCheckable => "not checkable",
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One verdict with its evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// The variant, or `None` for a statement of the paper about itself.
    pub variant: Option<Variant>,
    /// What the code computes, as text (with uncertainty where statistical).
    pub reproduced: String,
    /// The verdict.
    pub verdict: Verdict,
    /// One line built from the computed numbers.
    pub reason: String,
}

impl Finding {
    /// A finding for `variant`.
    pub fn of(
        variant: Variant,
        verdict: Verdict,
        reproduced: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            variant: Some(variant),
            reproduced: reproduced.into(),
            verdict,
            reason: reason.into(),
        }
    }

    /// A variant-independent finding.
    pub fn paper(
        verdict: Verdict,
        reproduced: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            variant: None,
            reproduced: reproduced.into(),
            verdict,
            reason: reason.into(),
        }
    }
}

/// `Reproduced` if `ok`, else `NotReproduced`.
pub fn verdict_if(ok: bool) -> Verdict {
    if ok {
        Verdict::Reproduced
    } else {
        Verdict::NotReproduced
    }
}

/// Evaluates one claim.
#[derive(Clone, Copy)]
pub struct Evaluator {
    /// The claim id.
    pub claim: &'static str,
    /// The computation.
    pub evaluate: fn(&Context<'_>, &Claim) -> Result<Vec<Finding>, FigureError>,
}

impl std::fmt::Debug for Evaluator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Evaluator")
            .field("claim", &self.claim)
            .finish()
    }
}

/// Every evaluator, in ledger order.
pub const EVALUATORS: &[Evaluator] = &[
    Evaluator {
        claim: "model.schematics",
        evaluate: equilibrium_claims::schematics,
    },
    Evaluator {
        claim: "model.jacobian_formula",
        evaluate: equilibrium_claims::jacobian_formula,
    },
    Evaluator {
        claim: "model.nonlinear_pendulum",
        evaluate: paper_claims::nonlinear_pendulum,
    },
    Evaluator {
        claim: "model.mass_ratio_length",
        evaluate: paper_claims::mass_ratio_length,
    },
    Evaluator {
        claim: "text.dimensionless_rad_s",
        evaluate: paper_claims::dimensionless_rad_s,
    },
    Evaluator {
        claim: "ic.fig6_vs_stated",
        evaluate: equilibrium_claims::fig6_initial_condition,
    },
    Evaluator {
        claim: "eq.q_psi_zero",
        evaluate: equilibrium_claims::q_psi_zero,
    },
    Evaluator {
        claim: "eq.origin",
        evaluate: equilibrium_claims::origin,
    },
    Evaluator {
        claim: "eq.eq2_conditions",
        evaluate: equilibrium_claims::eq2_conditions,
    },
    Evaluator {
        claim: "eq.eq2_vs_eq1",
        evaluate: paper_claims::eq2_vs_eq1,
    },
    Evaluator {
        claim: "eq.two_symmetric",
        evaluate: equilibrium_claims::two_symmetric,
    },
    Evaluator {
        claim: "eq.phi_opposite_sign",
        evaluate: equilibrium_claims::phi_opposite_sign,
    },
    Evaluator {
        claim: "eq.E_pm",
        evaluate: equilibrium_claims::e_pm,
    },
    Evaluator {
        claim: "eq.J_E_plus",
        evaluate: equilibrium_claims::j_e_plus,
    },
    Evaluator {
        claim: "eq.eigenvalues_E_plus",
        evaluate: equilibrium_claims::eigenvalues_e_plus,
    },
    Evaluator {
        claim: "eq.J_vs_eigenvalues",
        evaluate: equilibrium_claims::j_vs_eigenvalues,
    },
    Evaluator {
        claim: "eq.stable_foci",
        evaluate: equilibrium_claims::stable_foci,
    },
    Evaluator {
        claim: "eq.uncoupled_eigenvalues",
        evaluate: equilibrium_claims::uncoupled,
    },
    Evaluator {
        claim: "div.closed_form",
        evaluate: equilibrium_claims::divergence_closed_form,
    },
    Evaluator {
        claim: "div.value",
        evaluate: equilibrium_claims::divergence_value,
    },
    Evaluator {
        claim: "div.bounded",
        evaluate: dynamics_claims::bounded,
    },
    Evaluator {
        claim: "fig4.chaotic",
        evaluate: lyapunov_claims::chaotic_time_series,
    },
    Evaluator {
        claim: "text.psi_dot_rate",
        evaluate: paper_claims::psi_dot_rate,
    },
    Evaluator {
        claim: "fig4.switching",
        evaluate: dynamics_claims::switching,
    },
    Evaluator {
        claim: "fig5.butterfly",
        evaluate: dynamics_claims::butterfly,
    },
    Evaluator {
        claim: "fig5.correlation",
        evaluate: paper_claims::correlation,
    },
    Evaluator {
        claim: "fig5.not_periodic",
        evaluate: lyapunov_claims::not_periodic,
    },
    Evaluator {
        claim: "fig6.growth_law",
        evaluate: paper_claims::growth_law,
    },
    Evaluator {
        claim: "fig6.first_cycles",
        evaluate: paper_claims::first_cycles,
    },
    Evaluator {
        claim: "fig6.divergence",
        evaluate: dynamics_claims::twin_divergence,
    },
    Evaluator {
        claim: "lyap.spectrum",
        evaluate: lyapunov_claims::spectrum,
    },
    Evaluator {
        claim: "lyap.positive",
        evaluate: lyapunov_claims::positive_exponent,
    },
    Evaluator {
        claim: "concl.definitive_proof",
        evaluate: paper_claims::definitive_proof,
    },
    Evaluator {
        claim: "lyap.lambda2_zero",
        evaluate: lyapunov_claims::lambda2_zero,
    },
    Evaluator {
        claim: "lyap.sum_reported",
        evaluate: lyapunov_claims::sum_reported,
    },
    Evaluator {
        claim: "text.section_3_7",
        evaluate: paper_claims::section_3_7,
    },
    Evaluator {
        claim: "lyap.sum_computed",
        evaluate: lyapunov_claims::sum_computed,
    },
    Evaluator {
        claim: "ky.from_reported",
        evaluate: lyapunov_claims::ky_from_reported,
    },
    Evaluator {
        claim: "ky.dimension",
        evaluate: lyapunov_claims::ky_dimension,
    },
    Evaluator {
        claim: "ky.exceeds_3",
        evaluate: lyapunov_claims::ky_exceeds_3,
    },
    Evaluator {
        claim: "fig7a.F_onset",
        evaluate: lyapunov_claims::f_onset,
    },
    Evaluator {
        claim: "fig7b.zeta_collapse",
        evaluate: lyapunov_claims::zeta_collapse,
    },
    Evaluator {
        claim: "fig7c.Kc_rise_fall",
        evaluate: lyapunov_claims::kc_rise_fall,
    },
    Evaluator {
        claim: "fig7d.omega_s_competition",
        evaluate: lyapunov_claims::omega_s_competition,
    },
    Evaluator {
        claim: "fig7.robust",
        evaluate: lyapunov_claims::robust,
    },
    Evaluator {
        claim: "fig8.small_periodic",
        evaluate: bifurcation_claims::small_periodic,
    },
    Evaluator {
        claim: "fig8a.period_doubling",
        evaluate: bifurcation_claims::period_doubling,
    },
    Evaluator {
        claim: "fig8a.dense_cloud",
        evaluate: bifurcation_claims::dense_cloud,
    },
    Evaluator {
        claim: "fig8c.low_Kc_cycle",
        evaluate: bifurcation_claims::low_kc_cycle,
    },
    Evaluator {
        claim: "fig8c.high_Kc_chaos",
        evaluate: bifurcation_claims::high_kc_chaos,
    },
    Evaluator {
        claim: "fig8b.windows",
        evaluate: bifurcation_claims::windows,
    },
    Evaluator {
        claim: "fig8.matches_lyapunov",
        evaluate: lyapunov_claims::matches_lyapunov,
    },
    Evaluator {
        claim: "concl.experimental",
        evaluate: equilibrium_claims::experimental,
    },
];

/// The evaluator of a claim id.
pub fn evaluator(id: &str) -> Option<&'static Evaluator> {
    EVALUATORS.iter().find(|e| e.claim == id)
}

/// Claims without an evaluator, and evaluators without a claim.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Coverage {
    /// Ledger ids no evaluator handles.
    pub claims_without_evaluator: Vec<String>,
    /// Evaluator ids the ledger lacks.
    pub evaluators_without_claim: Vec<String>,
}

impl Coverage {
    /// True if every claim has an evaluator and every evaluator a claim.
    pub fn is_complete(&self) -> bool {
        self.claims_without_evaluator.is_empty() && self.evaluators_without_claim.is_empty()
    }
}

/// Compare the ledger's ids with [`EVALUATORS`].
pub fn coverage(ledger: &Ledger) -> Coverage {
    Coverage {
        claims_without_evaluator: ledger
            .claims
            .iter()
            .filter(|c| evaluator(&c.id).is_none())
            .map(|c| c.id.clone())
            .collect(),
        evaluators_without_claim: EVALUATORS
            .iter()
            .filter(|e| ledger.claim(e.claim).is_err())
            .map(|e| e.claim.to_string())
            .collect(),
    }
}

/// One claim with its findings.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimResult {
    /// The claim, as in the ledger.
    pub claim: Claim,
    /// Its findings.
    pub findings: Vec<Finding>,
}

/// A whole audit.
#[derive(Debug, Clone, PartialEq)]
pub struct Audit {
    /// Resolution of the statistical computations.
    pub quality: crate::Quality,
    /// The parameters and initial condition (the paper's unless
    /// overridden).
    pub inputs: model::Inputs,
    /// Every claim, in ledger order.
    pub results: Vec<ClaimResult>,
}

impl Audit {
    /// Number of findings with `verdict` for `variant` (`None`: the
    /// variant-independent ones).
    pub fn count(&self, variant: Option<Variant>, verdict: Verdict) -> usize {
        self.results
            .iter()
            .flat_map(|r| &r.findings)
            .filter(|f| f.variant == variant && f.verdict == verdict)
            .count()
    }

    /// The variant with the most `reproduced` findings (ties: the earlier
    /// in [`Variant::ALL`]) and its count.
    pub fn most_consistent(&self) -> (Variant, usize) {
        Variant::ALL
            .iter()
            .map(|&v| (v, self.count(Some(v), Verdict::Reproduced)))
            .fold(
                (Variant::Printed, 0),
                |best, x| if x.1 > best.1 { x } else { best },
            )
    }
}

/// Evaluate every claim of the ledger.
///
/// # Errors
/// [`FigureError::Coverage`] if a claim has no evaluator or an evaluator no
/// claim; otherwise the first evaluator's error.
pub fn run(ctx: &Context<'_>) -> Result<Audit, FigureError> {
    let cov = coverage(ctx.ledger);
    if !cov.is_complete() {
        return Err(FigureError::Coverage {
            claims_without_evaluator: cov.claims_without_evaluator,
            evaluators_without_claim: cov.evaluators_without_claim,
        });
    }
    evaluate(ctx, &ctx.ledger.claims)
}

/// Evaluate the given claims (no coverage check: for partial audits).
///
/// # Errors
/// [`FigureError::Coverage`] naming a claim without evaluator; otherwise
/// the first evaluator's error.
pub fn evaluate(ctx: &Context<'_>, claims: &[Claim]) -> Result<Audit, FigureError> {
    let bar = ctx.progress.bar(claims.len() as u64, "audit");
    let mut results = Vec::new();
    for claim in claims {
        ctx.check_cancelled()?;
        bar.set_message(claim.id.clone());
        let ev = evaluator(&claim.id).ok_or_else(|| FigureError::Coverage {
            claims_without_evaluator: vec![claim.id.clone()],
            evaluators_without_claim: vec![],
        })?;
        let findings = (ev.evaluate)(ctx, claim)?;
        results.push(ClaimResult {
            claim: claim.clone(),
            findings,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(Audit {
        quality: ctx.quality,
        inputs: model::Inputs {
            params: ctx.params,
            initial: ctx.initial,
        },
        results,
    })
}
