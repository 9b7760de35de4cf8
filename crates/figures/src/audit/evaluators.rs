//! Every evaluator, one per claim id of the ledger, in ledger order, each
//! with its rule in one sentence; and the coverage of the ledger (a claim
//! without an evaluator, or an evaluator without a claim, is an error).

use super::context::Context;
use super::criteria::Knobs;
use super::verdict::Findings;
use super::{
    bifurcation_claims, dynamics_claims, equilibrium_claims, fig7_vs_fig8, finding_claims,
    linearisation_claims, paper_claims, plane_claims, spectrum_claims, sweep_claims,
};
use crate::ledger::{Claim, Ledger};

/// Evaluates one claim.
#[derive(Clone, Copy)]
pub struct Evaluator {
    /// The claim id.
    pub claim: &'static str,
    /// The rule, in one sentence (printed in the claim's section of
    /// `AUDIT.md`); named cut-offs in backticks.
    pub rule: &'static str,
    /// The computation, with the cut-offs and windows of `Knobs`.
    pub evaluate: fn(&Context<'_>, &Claim, &Knobs) -> Findings,
}

impl std::fmt::Debug for Evaluator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Evaluator")
            .field("claim", &self.claim)
            .finish()
    }
}

/// `fig7a.F_onset`, with the printed equations' bounded attractors
/// continued in F beside the verdict ([`with_attractors_in_f`]).
fn f_onset_read_twice(ctx: &Context<'_>, c: &Claim, k: &Knobs) -> Findings {
    with_attractors_in_f(ctx, sweep_claims::f_onset(ctx, c, k))
}

/// `fig8a.dense_cloud`, with the printed equations' bounded attractors
/// continued in F beside the verdict ([`with_attractors_in_f`]).
fn dense_cloud_read_twice(ctx: &Context<'_>, c: &Claim, k: &Knobs) -> Findings {
    with_attractors_in_f(ctx, bifurcation_claims::dense_cloud(ctx, c, k))
}

/// A claim about an F sweep read twice for the printed equations, whose
/// stated initial condition escapes: the verdict from the sweep's fresh
/// starts, and in its reason what the bounded attractors continued in F
/// show ([`dynamics_claims::in_f_on_attractors`]).
fn with_attractors_in_f(ctx: &Context<'_>, found: Findings) -> Findings {
    let mut found = found?;
    let printed = model::Variant::Printed;
    if ctx.escapes_at_table1(printed) {
        for f in found.iter_mut().filter(|f| f.variant == Some(printed)) {
            f.reason
                .push_str(&dynamics_claims::in_f_on_attractors(ctx, printed)?);
        }
    }
    Ok(found)
}

/// Every evaluator, in ledger order.
pub const EVALUATORS: &[Evaluator] = &[
    Evaluator {
        claim: "model.schematics",
        rule: "Nothing to compute: not checkable.",
        evaluate: equilibrium_claims::schematics,
    },
    Evaluator {
        claim: "model.jacobian_formula",
        rule: "Reproduced if the variant's analytic Jacobian equals the printed formula within `jacobian_tol` at every probe state.",
        evaluate: linearisation_claims::jacobian_formula,
    },
    Evaluator {
        claim: "model.nonlinear_pendulum",
        rule: "Inconsistent if the printed model's slosh acceleration ψ̇ is affine in (φ, ψ): every second difference at the probe states below `affine_tol`.",
        evaluate: paper_claims::nonlinear_pendulum,
    },
    Evaluator {
        claim: "model.mass_ratio_length",
        rule: "Not checkable if no input of the model is a mass ratio or a pendulum length (nothing to relate the parameters to).",
        evaluate: paper_claims::mass_ratio_length,
    },
    Evaluator {
        claim: "text.dimensionless_rad_s",
        rule: "Inconsistent if a frequency of Table 1 (ωn, ωs, ω) carries a unit although the parameters are called dimensionless.",
        evaluate: paper_claims::dimensionless_rad_s,
    },
    Evaluator {
        claim: "ic.fig6_vs_stated",
        rule: "Inconsistent if the Fig. 6 initial condition differs from the stated one by more than `tolerance` in a component.",
        evaluate: equilibrium_claims::fig6_initial_condition,
    },
    Evaluator {
        claim: "eq.q_psi_zero",
        rule: "Reproduced if every equilibrium found by Newton from the grid has |q*|, |ψ*| < `zero_tol`.",
        evaluate: equilibrium_claims::q_psi_zero,
    },
    Evaluator {
        claim: "eq.origin",
        rule: "Reproduced if |f(0)| ≤ `zero_tol` with F = 0.",
        evaluate: equilibrium_claims::origin,
    },
    Evaluator {
        claim: "eq.eq2_conditions",
        rule: "Reproduced if Eq. (2) vanishes (within `zero_tol`) at every equilibrium of the variant and every solution of Eq. (2) is an equilibrium.",
        evaluate: equilibrium_claims::eq2_conditions,
    },
    Evaluator {
        claim: "eq.eq2_vs_eq1",
        rule: "Inconsistent if Eq. (2) has a residual ≥ `eq2_residual_tol` at an equilibrium of Eq. (1) as printed, or Eq. (1) at a solution of Eq. (2).",
        evaluate: paper_claims::eq2_vs_eq1,
    },
    Evaluator {
        claim: "eq.two_symmetric",
        rule: "Reproduced if the variant has exactly two nontrivial equilibria, mirror images within `zero_tol`.",
        evaluate: equilibrium_claims::two_symmetric,
    },
    Evaluator {
        claim: "eq.phi_opposite_sign",
        rule: "Reproduced if φ* has the opposite sign of θ* at E±.",
        evaluate: equilibrium_claims::phi_opposite_sign,
    },
    Evaluator {
        claim: "eq.E_pm",
        rule: "Reproduced if an equilibrium of the variant lies within `tolerance` (the printed precision) of the printed E+.",
        evaluate: equilibrium_claims::e_pm,
    },
    Evaluator {
        claim: "eq.J_E_plus",
        rule: "Reproduced if the variant's Jacobian at its own E+ matches the printed matrix within `tolerance`; inconsistent if it matches only another reading's formula or point.",
        evaluate: linearisation_claims::j_e_plus,
    },
    Evaluator {
        claim: "eq.eigenvalues_E_plus",
        rule: "Reproduced if the eigenvalues of the variant's J(E+) match the printed ones within `tolerance`.",
        evaluate: linearisation_claims::eigenvalues_e_plus,
    },
    Evaluator {
        claim: "eq.J_vs_eigenvalues",
        rule: "Inconsistent if the eigenvalues of the printed matrix differ from the printed eigenvalues by more than `tolerance`.",
        evaluate: linearisation_claims::j_vs_eigenvalues,
    },
    Evaluator {
        claim: "eq.stable_foci",
        rule: "Reproduced if E± are both stable foci (every eigenvalue with negative real part, complex pairs).",
        evaluate: linearisation_claims::stable_foci,
    },
    Evaluator {
        claim: "eq.uncoupled_eigenvalues",
        rule: "Reproduced if the printed uncoupled eigenvalue formula matches the eigenvalues of the variant's uncoupled Jacobian within `zero_tol` (and is a number).",
        evaluate: linearisation_claims::uncoupled,
    },
    Evaluator {
        claim: "div.closed_form",
        rule: "Reproduced if ∇·f = −2ζωn − cs within `zero_tol` at every probe state.",
        evaluate: linearisation_claims::divergence_closed_form,
    },
    Evaluator {
        claim: "div.value",
        rule: "Reproduced if the computed divergence equals the printed value within `tolerance`.",
        evaluate: linearisation_claims::divergence_value,
    },
    Evaluator {
        claim: "div.bounded",
        rule: "Reproduced if the long run from the stated initial condition stays in |x| ≤ 100 (the escape radius). Where it escapes (the printed equations), the claim is judged on the bounded attractors of the Table 1 basin map instead, each certified: its premise is chaotic motion, so it is not applicable if none of them is chaotic, reproduced if one is, not reproduced if there is none. For the printed and the double-well readings the reason adds what their basin maps in `tables/basins.md` say: whether a bounded attractor exists at Table 1, its basin share, whether the stated condition is in it (double well), and the safe share of the stated condition's neighbourhood; and what `tables/stability.md` says: the share of a 4-D box of disturbances that settles at Table 1's F, the F of the tangency of the saddle's manifolds, and the F above which no draw settles.",
        evaluate: dynamics_claims::bounded,
    },
    Evaluator {
        claim: "div.implies_bounded",
        rule: "The inference 'a negative divergence keeps the motion bounded', per reading: not reproduced where ∇·f < 0 and the long run from the stated initial condition escapes (a counterexample), reproduced where ∇·f < 0 and it stays bounded, not applicable where ∇·f ≥ 0.",
        evaluate: finding_claims::implies_bounded,
    },
    Evaluator {
        claim: "fig4.chaotic",
        rule: "Chaotic by the certified class (λ1 − zσ > c/T and the 0-1 test K ≥ K*; periodic only with a converged, stable Newton orbit the run approaches) on the long run from the stated initial condition.",
        evaluate: spectrum_claims::chaotic_time_series,
    },
    Evaluator {
        claim: "text.psi_dot_rate",
        rule: "Inconsistent if φ̇ = ψ (within `rate_tol` at the probe states, in every variant), so that ψ, not ψ̇, is the slosh rate.",
        evaluate: paper_claims::psi_dot_rate,
    },
    Evaluator {
        claim: "fig4.switching",
        rule: "The switching rule on the long run: ≥ `min_switches` passages between θ > θe/2 and θ < −θe/2 with interval CV > `switch_cv`.",
        evaluate: dynamics_claims::switching,
    },
    Evaluator {
        claim: "fig4.low_damping",
        rule: "The long run at Table 1 is not periodic (class chaotic or quasi-periodic), and at the largest ζ of Fig. 7b λ1 is negative (more damping settles it onto a periodic orbit).",
        evaluate: sweep_claims::low_damping,
    },
    Evaluator {
        claim: "fig5.butterfly",
        rule: "E± stable foci, O a saddle, and the switching rule on the long run (as `fig4.switching`).",
        evaluate: dynamics_claims::butterfly,
    },
    Evaluator {
        claim: "fig5.correlation",
        rule: "Reproduced if |r(θ, φ)| ≥ `high_correlation` over the long run after its first fifth.",
        evaluate: paper_claims::correlation,
    },
    Evaluator {
        claim: "fig5.correlation_q_psi",
        rule: "Reproduced if |r(q, ψ)| ≥ `high_correlation` over the long run after its first fifth (the rule of `fig5.correlation` on the rates).",
        evaluate: paper_claims::correlation_q_psi,
    },
    Evaluator {
        claim: "fig5.not_periodic",
        rule: "Neither periodic nor quasi-periodic: the certified class of the long run is chaotic (as `fig4.chaotic`).",
        evaluate: spectrum_claims::not_periodic,
    },
    Evaluator {
        claim: "fig6.growth_law",
        rule: "Reproduced if λ1 of the Lyapunov table is positive beyond `lambda_sigmas`σ and the fitted growth rate of the Fig. 6 twin distance is within `growth_rel_tol`·λ1 of it.",
        evaluate: paper_claims::growth_law,
    },
    Evaluator {
        claim: "fig6.first_cycles",
        rule: "Reproduced if the Fig. 6 twin pitch angles differ by less than `indistinguishable` rad over the first `few_cycles` forcing periods.",
        evaluate: paper_claims::first_cycles,
    },
    Evaluator {
        claim: "fig6.divergence",
        rule: "Reproduced if the distance of the Fig. 6 twins grows to `separation` × the attractor size within the run.",
        evaluate: dynamics_claims::twin_divergence,
    },
    Evaluator {
        claim: "lyap.spectrum",
        rule: "Reproduced if every computed exponent is within `tolerance` (the printed precision) + 2σ of the printed one.",
        evaluate: spectrum_claims::spectrum,
    },
    Evaluator {
        claim: "lyap.positive",
        rule: "λ1 positive by the sign rule (λ1 > max(zσ, c/T)) from the stated start and from at least `min_other_starts` of the other starts.",
        evaluate: spectrum_claims::positive_exponent,
    },
    Evaluator {
        claim: "concl.definitive_proof",
        rule: "Not checkable: numerical exponents are evidence, not proof, and no computer-assisted proof is given.",
        evaluate: paper_claims::definitive_proof,
    },
    Evaluator {
        claim: "lyap.lambda2_zero",
        rule: "Reproduced if λ2 of the autonomous extension (the spectrum in which a zero exponent is expected) is zero by the sign rule and is the phase exponent.",
        evaluate: spectrum_claims::lambda2_zero,
    },
    Evaluator {
        claim: "lyap.sum_reported",
        rule: "Inconsistent if the printed exponents' sum differs from the computed ∇·f by more than 4 × `tolerance`.",
        evaluate: spectrum_claims::sum_reported,
    },
    Evaluator {
        claim: "text.section_3_7",
        rule: "Inconsistent: the text refers to a numbered section the paper does not have (the ledger's quote and note).",
        evaluate: paper_claims::section_3_7,
    },
    Evaluator {
        claim: "lyap.sum_computed",
        rule: "Reproduced if |Σλ − ⟨∇·f⟩| < `sum_tol` for the computed spectrum.",
        evaluate: spectrum_claims::sum_computed,
    },
    Evaluator {
        claim: "ky.from_reported",
        rule: "Inconsistent if Kaplan–Yorke of the printed spectrum differs from the printed dimension by more than `tolerance`.",
        evaluate: spectrum_claims::ky_from_reported,
    },
    Evaluator {
        claim: "ky.dimension",
        rule: "Reproduced if D_KY of the computed spectrum is within `tolerance` + 2σ of the printed value.",
        evaluate: spectrum_claims::ky_dimension,
    },
    Evaluator {
        claim: "ky.exceeds_3",
        rule: "Reproduced if D_KY − zσ > 3 (z = `sigma_factor`).",
        evaluate: spectrum_claims::ky_exceeds_3,
    },
    Evaluator {
        claim: "fig7a.F_onset",
        rule: "On Fig. 7a: λ1 at F = 0 not positive and positive at some larger F (the sign rule). For the printed equations the reason adds the bounded attractors continued in F (`tables/stability.md`) with their certified classes at both ends of their lives.",
        evaluate: f_onset_read_twice,
    },
    Evaluator {
        claim: "fig7b.zeta_collapse",
        rule: "On Fig. 7b: λ1 positive at some ζ and not positive at the largest ζ (the sign rule).",
        evaluate: sweep_claims::zeta_collapse,
    },
    Evaluator {
        claim: "fig7c.Kc_rise_fall",
        rule: "On Fig. 7c: the largest λ1 positive, at an interior Kc, above λ1 at both ends by zσ (combined).",
        evaluate: sweep_claims::kc_rise_fall,
    },
    Evaluator {
        claim: "fig7c.excessive_coupling",
        rule: "On Fig. 7c: λ1 negative (the sign rule) at ≥ `min_share` of the values in the top `top_share` of the Kc range, and there the Fig. 8c maxima reach above those of the bounded orbit at Table 1's Kc.",
        evaluate: sweep_claims::excessive_coupling,
    },
    Evaluator {
        claim: "fig7d.omega_s_competition",
        rule: "On Fig. 7d: the largest λ1 positive and more than two grid steps from ωs = ω and ωs = ωn.",
        evaluate: sweep_claims::omega_s_competition,
    },
    Evaluator {
        claim: "fig7.robust",
        rule: "On the two-parameter planes (F, ω) and (Kc, ωs) (id `planes`): chaotic (certified) on ≥ `chaotic_share` of the points of each plane; not applicable where every point escapes. On the ladder: the planes again with their RK4 step bound halved (rung RK4 h/2; the other rungs have no planes).",
        evaluate: plane_claims::robust,
    },
    Evaluator {
        claim: "fig8.small_periodic",
        rule: "Class periodic of period 1 at the smallest value in ≥ `min_panels` of the four fresh Fig. 8 sweeps.",
        evaluate: bifurcation_claims::small_periodic,
    },
    Evaluator {
        claim: "fig8a.period_doubling",
        rule: "On the continued Fig. 8a branches (period-1 orbits from the stated initial condition and the equilibria, both directions; cascades followed by branch switching): ≥ `min_doublings` successive period doublings from period 1, each a loss of stability (every other Floquet multiplier |μ| ≤ 1 − `unit_margin`), the first within `onset_window` of the printed F.",
        evaluate: bifurcation_claims::period_doubling,
    },
    Evaluator {
        claim: "fig8a.dense_cloud",
        rule: "The onset rule on the fresh Fig. 8a classes: a periodic run, then a chaotic run spanning ≥ `min_run_share` of the values (undecided values skipped over). For the printed equations the reason adds the bounded attractors continued in F (`tables/stability.md`) with their certified classes at both ends of their lives.",
        evaluate: dense_cloud_read_twice,
    },
    Evaluator {
        claim: "fig8c.low_Kc_cycle",
        rule: "On the continued Fig. 8c branches: the period-1 orbit reached from the stated initial condition at the lowest seeded Kc is stable (every |μ| ≤ 1 − `unit_margin`) and stays stable over ≥ `min_stable_share` of the Kc range (up to its first located loss of stability).",
        evaluate: bifurcation_claims::low_kc_cycle,
    },
    Evaluator {
        claim: "fig8c.high_Kc_chaos",
        rule: "Beyond the low-Kc periodic run of Fig. 8c (fresh), ≥ `min_chaotic` chaotic values whose maxima reach above the periodic run's.",
        evaluate: bifurcation_claims::high_kc_chaos,
    },
    Evaluator {
        claim: "fig8b.windows",
        rule: "The periodic-window rule on the fresh Fig. 8b classes: a periodic run with chaotic runs on both sides.",
        evaluate: bifurcation_claims::windows,
    },
    Evaluator {
        claim: "fig8d.cs_onset",
        rule: "The onset rule of `fig8a.dense_cloud` on the fresh Fig. 8d (cs) sweep: periodic values, then a chaotic run of at least `min_run_share` of the values.",
        evaluate: finding_claims::cs_onset,
    },
    Evaluator {
        claim: "fig8.matches_lyapunov",
        rule: "On F and Kc, the sign of λ1 in Fig. 7 and the class in Fig. 8 (fresh, nearest value) agree (positive ↔ chaotic, negative ↔ periodic, zero ↔ quasi-periodic) at ≥ `agree_fraction` of the values where both are decided, and are chaotic together somewhere.",
        evaluate: fig7_vs_fig8::matches_lyapunov,
    },
    Evaluator {
        claim: "concl.period_doubling",
        rule: "On the continued branches of Fig. 8a–d: ≥ `min_doublings` successive period doublings (any first period), each a loss of stability (every other Floquet multiplier |μ| ≤ 1 − `unit_margin`).",
        evaluate: bifurcation_claims::cascades,
    },
    Evaluator {
        claim: "concl.experimental",
        rule: "Nothing to compute: not checkable.",
        evaluate: equilibrium_claims::experimental,
    },
    Evaluator {
        claim: "finding.escape_threshold",
        rule: "On Fig. 8a's fresh F sweep from the stated initial condition: the first value that escapes, to the grid's resolution; holds if it is at or below Table 1's F.",
        evaluate: finding_claims::escape_threshold,
    },
    Evaluator {
        claim: "finding.bounded_attractor",
        rule: "Where the run from the stated initial condition escapes at Table 1: holds if the Table 1 basin map (`tables/basins.md`, printed equations) has an attractor certified periodic, chaotic or quasi-periodic; not applicable where the run stays bounded.",
        evaluate: finding_claims::bounded_attractor,
    },
    Evaluator {
        claim: "finding.self_excited",
        rule: "With F = 0, the run from the stated initial condition still oscillates after 2000 s: θ varies by more than `amplitude` rad over its last 200 s.",
        evaluate: finding_claims::self_excited,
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
