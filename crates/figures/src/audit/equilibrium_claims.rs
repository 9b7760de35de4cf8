//! Evaluators for the model description and the equilibria of the
//! equilibrium section: where they are, how many, their symmetry, and the
//! printed point E±; with the helpers the linearisation claims share.

use analysis::OdeSystem;
use model::{FuelSlosh, Params, Variant};

use super::context::Context;
use super::criteria::Knobs;
use super::verdict::{verdict_if, Finding, Findings, Verdict};
use crate::ledger::Claim;
use crate::table_equilibria::VariantEquilibria;
use crate::text::{missing, nan_aware_max, non_finite_kind, sig};

fn unforced(ctx: &Context<'_>, v: Variant) -> FuelSlosh {
    FuelSlosh::new(&ctx.params.unforced(), v)
}

fn pt(x: &[f64; 4]) -> String {
    format!(
        "({})",
        x.iter().map(|c| sig(*c, 4)).collect::<Vec<_>>().join(", ")
    )
}

pub(super) fn e_plus(ve: &VariantEquilibria) -> Option<[f64; 4]> {
    ve.rows.iter().find(|r| r.label == "E+").map(|r| r.x)
}

/// A `not checkable` finding for `v` if a value the verdict needs is not
/// finite: `what` names it (e.g. "max |ΔJ|"); `None` if all are finite.
pub(super) fn not_finite(v: Variant, what: &str, values: &[f64]) -> Option<Finding> {
    let bad = values.iter().copied().find(|x| !x.is_finite())?;
    let why = non_finite_kind(bad);
    Some(Finding::of(
        v,
        Verdict::NotCheckable,
        format!("{what} {}", missing(why)),
        format!("{what} is not finite ({why}) at these parameters: nothing to compare"),
    ))
}

/// [`not_finite`] for a point: its coordinates.
fn point_not_finite(v: Variant, what: &str, x: &[f64; 4]) -> Option<Finding> {
    not_finite(v, what, x)
}

/// States at which vector-field identities are checked (a spread of signs
/// and magnitudes).
pub(super) const PROBE_STATES: [[f64; 4]; 4] = [
    [0.3, -0.2, 0.1, 0.4],
    [-1.2, 0.7, -0.5, 0.2],
    [0.9, 0.0, -0.3, 0.0],
    [2.0, 1.5, 1.0, -1.0],
];

/// `model.schematics`.
pub fn schematics(_: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    Ok(vec![Finding::paper(
        Verdict::NotCheckable,
        "—",
        "schematic figures: no quantity to compute",
    )])
}

/// `concl.experimental`.
pub fn experimental(_: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    Ok(vec![Finding::paper(
        Verdict::NotCheckable,
        "—",
        "the paper gives no experimental data or benchmark values to compare with",
    )])
}

/// `ic.fig6_vs_stated`: the paper's two initial conditions.
pub fn fig6_initial_condition(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let (fig6, tol) = ctx.ledger.vector::<4>(&claim.id)?;
    let tol = k.cutoff("tolerance", tol);
    let stated = model::InitialState::PAPER.to_array();
    let d = nan_aware_max(fig6.iter().zip(&stated).map(|(a, b)| (a - b).abs()));
    let names = ["θ0", "q0", "φ0", "ψ0"];
    let diffs: Vec<String> = (0..4)
        .filter(|&i| (fig6[i] - stated[i]).abs() > tol)
        .map(|i| {
            format!(
                "{} = {} stated vs {} in Fig. 6",
                names[i],
                sig(stated[i], 3),
                sig(fig6[i], 3)
            )
        })
        .collect();
    Ok(vec![if d <= tol {
        Finding::paper(
            Verdict::Reproduced,
            pt(&fig6),
            "Fig. 6 starts from the stated initial condition",
        )
    } else {
        Finding::paper(Verdict::Inconsistent, pt(&fig6), diffs.join("; "))
    }])
}

/// `eq.q_psi_zero`: every equilibrium the generic finder locates.
pub fn q_psi_zero(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let zero_tol = k.cutoff("zero_tol", 1e-12);
    ctx.variants()
        .iter()
        .map(|&v| {
            let found = ctx.newton_equilibria(v)?;
            let worst = nan_aware_max(
                found
                    .iter()
                    .map(|e| nan_aware_max([e.x[1].abs(), e.x[3].abs()])),
            );
            if let Some(f) = not_finite(v, "max |q*|, |ψ*|", &[worst]) {
                return Ok(f);
            }
            Ok(Finding::of(
                v,
                verdict_if(worst < zero_tol),
                format!(
                    "{} equilibri{}, max |q*|, |ψ*| {}",
                    found.len(),
                    if found.len() == 1 { "um" } else { "a" },
                    crate::text::bounded(worst, zero_tol, 3)
                ),
                "Newton from a grid in [-3, 3]^4: every equilibrium found has q* = ψ* = 0",
            ))
        })
        .collect()
}

/// `eq.origin`.
pub fn origin(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    Ok(ctx
        .variants()
        .iter()
        .map(|&v| {
            let f = unforced(ctx, v).rhs(0.0, &[0.0; 4]);
            let r = nan_aware_max(f.iter().map(|c| c.abs()));
            if let Some(f) = not_finite(v, "|f(0)|", &[r]) {
                return f;
            }
            Finding::of(
                v,
                verdict_if(r == 0.0),
                format!("|f(0)| = {}", sig(r, 3)),
                "f vanishes at the origin when F = 0",
            )
        })
        .collect())
}

/// Residual of the paper's Eq. (2) at `(θ, φ)`.
pub(super) fn eq2_residual(p: &Params, th: f64, ph: f64) -> f64 {
    let a = -p.omega_n * p.omega_n * th + p.alpha * th.powi(3) - p.k_c * ph;
    let b = -p.omega_s * p.omega_s * ph - p.beta * th;
    nan_aware_max([a.abs(), b.abs()])
}

/// The solutions of the paper's Eq. (2) as printed: `θ* = 0` or
/// `θ*² = (ωn² − Kcβ/ωs²)/α`, with `φ* = −βθ*/ωs²`.
pub(super) fn eq2_solutions(p: &Params) -> Vec<[f64; 4]> {
    let ws2 = p.omega_s * p.omega_s;
    let mut out = vec![[0.0; 4]];
    if p.alpha != 0.0 {
        let r = (p.omega_n * p.omega_n - p.k_c * p.beta / ws2) / p.alpha;
        if r > 0.0 {
            let th = r.sqrt();
            out.push([th, 0.0, -p.beta * th / ws2, 0.0]);
            out.push([-th, 0.0, p.beta * th / ws2, 0.0]);
        }
    }
    out
}

/// `eq.eq2_conditions`: are Eq. (2)'s solutions the variant's equilibria?
/// Both directions: every equilibrium satisfies Eq. (2), and every solution
/// of Eq. (2) is an equilibrium.
pub fn eq2_conditions(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let zero_tol = k.cutoff("zero_tol", 1e-12);
    let p = ctx.params;
    let sols = eq2_solutions(&p);
    ctx.variants()
        .iter()
        .map(|&v| {
            let ve = ctx.equilibria_of(v)?;
            let worst = nan_aware_max(ve.rows.iter().map(|r| eq2_residual(&p, r.x[0], r.x[2])));
            let sys = unforced(ctx, v);
            let worst_back = nan_aware_max(
                sols.iter().map(|x| nan_aware_max(sys.rhs(0.0, x).iter().map(|c| c.abs()))),
            );
            if let Some(f) = not_finite(v, "the Eq. (2) residual", &[worst, worst_back]) {
                return Ok(f);
            }
            let ok = worst < zero_tol && worst_back < zero_tol;
            let reason = if ok {
                format!("Eq. (2)'s {} solutions are exactly the variant's equilibria", sols.len())
            } else if worst >= zero_tol {
                let bad: Vec<_> = ve.rows.iter().filter(|r| eq2_residual(&p, r.x[0], r.x[2]) >= zero_tol).map(|r| r.label).collect();
                format!("Eq. (2) fails at {} of this variant (residual {})", bad.join(", "), sig(worst, 3))
            } else {
                format!(
                    "Eq. (2) has {} solutions but the variant has {} equilibria: |f| = {} at an Eq. (2) solution",
                    sols.len(),
                    ve.rows.len(),
                    sig(worst_back, 3)
                )
            };
            Ok(Finding::of(
                v,
                verdict_if(ok),
                format!(
                    "Eq. (2) residual at equilibria {}; |f| at Eq. (2) solutions {}",
                    crate::text::bounded(worst, zero_tol, 3),
                    crate::text::bounded(worst_back, zero_tol, 3)
                ),
                reason,
            ))
        })
        .collect()
}

/// `eq.two_symmetric`.
pub fn two_symmetric(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let zero_tol = k.cutoff("zero_tol", 1e-12);
    ctx.variants()
        .iter()
        .map(|&v| {
            let ve = ctx.equilibria_of(v)?;
            let nontrivial: Vec<_> = ve.rows.iter().filter(|r| r.label != "O").collect();
            if let Some(f) = nontrivial
                .iter()
                .find_map(|r| point_not_finite(v, r.label, &r.x))
            {
                return Ok(f);
            }
            let symmetric = nontrivial.len() == 2
                && nontrivial[0]
                    .x
                    .iter()
                    .zip(&nontrivial[1].x)
                    .all(|(a, b)| (a + b).abs() < zero_tol);
            Ok(Finding::of(
                v,
                verdict_if(symmetric),
                format!("{} nontrivial equilibria", nontrivial.len()),
                match (symmetric, &ve.note) {
                    (true, _) => format!("E± = ±{}", pt(&nontrivial[0].x)),
                    (false, Some(n)) => n.clone(),
                    (false, None) => "the nontrivial equilibria are not a mirror pair".into(),
                },
            ))
        })
        .collect()
}

/// `eq.phi_opposite_sign`.
pub fn phi_opposite_sign(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    ctx.variants()
        .iter()
        .map(|&v| {
            let ve = ctx.equilibria_of(v)?;
            Ok(match e_plus(ve) {
                None => Finding::of(v, Verdict::NotReproduced, "no E±", "the variant has no nontrivial equilibria"),
                Some(x) if !x.iter().all(|c| c.is_finite()) => {
                    point_not_finite(v, "E+", &x).expect("not finite")
                }
                Some(x) => {
                    let ok = x[2] != 0.0 && x[2].signum() == -x[0].signum();
                    Finding::of(
                        v,
                        verdict_if(ok),
                        format!("E+: θ* = {}, φ* = {}", sig(x[0], 4), sig(x[2], 4)),
                        if ok {
                            "φ* = −βθ*/ωs² has the opposite sign".to_string()
                        } else {
                            "φ* = 0 at E±: the slosh equation at rest forces φ* = 0 when driven by q̇".to_string()
                        },
                    )
                }
            })
        })
        .collect()
}

/// `eq.E_pm`: the printed point against each variant's equilibria.
pub fn e_pm(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let (printed, tol) = ctx.ledger.vector::<4>(&claim.id)?;
    let tol = k.cutoff("tolerance", tol);
    ctx.variants()
        .iter()
        .map(|&v| {
            let ve = ctx.equilibria_of(v)?;
            let f = unforced(ctx, v).rhs(0.0, &printed);
            let res = f.iter().map(|c| c * c).sum::<f64>().sqrt();
            Ok(match e_plus(ve) {
                None => Finding::of(
                    v,
                    Verdict::NotReproduced,
                    "no E±",
                    format!(
                        "the variant has no nontrivial equilibria; |f(printed E+)| = {}",
                        sig(res, 3)
                    ),
                ),
                Some(x) => {
                    let d = nan_aware_max(x.iter().zip(&printed).map(|(a, b)| (a - b).abs()));
                    if let Some(f) = not_finite(v, "max |Δ| from the printed E+", &[d]) {
                        return Ok(f);
                    }
                    Finding::of(
                        v,
                        verdict_if(d <= tol),
                        format!("E+ = {}", pt(&x)),
                        format!(
                            "max |Δ| = {} (tolerance {}); |f(printed E+)| = {}",
                            sig(d, 3),
                            sig(tol, 1),
                            sig(res, 3)
                        ),
                    )
                }
            })
        })
        .collect()
}
