//! Evaluators for the model description and the equilibrium section.

use analysis::Jacobian;
use analysis::{
    divergence, eigenvalues, find_equilibria, Complex, EquilibriumOptions, Kind, OdeSystem,
};
use model::{FuelSlosh, Params, Variant};

use super::context::Context;
use super::criteria::Knobs;
use super::verdict::{verdict_if, Finding, Verdict};
use crate::error::FigureError;
use crate::ledger::Claim;
use crate::table_equilibria::VariantEquilibria;
use crate::text::{complex, missing, nan_aware_max, non_finite_kind, sig};
use analysis::match_distance;

fn ledger_err(e: crate::ledger::LedgerError) -> FigureError {
    FigureError::Ledger(e)
}

fn unforced(ctx: &Context<'_>, v: Variant) -> FuelSlosh {
    FuelSlosh::new(&ctx.params.unforced(), v)
}

fn pt(x: &[f64; 4]) -> String {
    format!(
        "({})",
        x.iter().map(|c| sig(*c, 4)).collect::<Vec<_>>().join(", ")
    )
}

fn e_plus(ve: &VariantEquilibria) -> Option<[f64; 4]> {
    ve.rows.iter().find(|r| r.label == "E+").map(|r| r.x)
}

fn max_entry_diff(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> f64 {
    nan_aware_max((0..4).flat_map(|i| (0..4).map(move |j| (a[i][j] - b[i][j]).abs())))
}

/// A `not checkable` finding for `v` if a value the verdict needs is not
/// finite: `what` names it (e.g. "max |ΔJ|"); `None` if all are finite.
fn not_finite(v: Variant, what: &str, values: &[f64]) -> Option<Finding> {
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

/// The paper's symbolic Jacobian, as printed (the claim under test).
fn printed_jacobian_formula(p: &Params, x: &[f64; 4]) -> [[f64; 4]; 4] {
    let k = -p.omega_n * p.omega_n + 3.0 * p.alpha * x[0] * x[0];
    [
        [0.0, 1.0, 0.0, 0.0],
        [k, -2.0 * p.zeta * p.omega_n, p.k_c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [
            -p.beta * k,
            2.0 * p.beta * p.zeta * p.omega_n,
            -p.omega_s * p.omega_s - p.beta * p.k_c,
            -p.c_s,
        ],
    ]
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
pub fn schematics(_: &Context<'_>, _: &Claim, _k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    Ok(vec![Finding::paper(
        Verdict::NotCheckable,
        "—",
        "schematic figures: no quantity to compute",
    )])
}

/// `concl.experimental`.
pub fn experimental(_: &Context<'_>, _: &Claim, _k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    Ok(vec![Finding::paper(
        Verdict::NotCheckable,
        "—",
        "the paper gives no experimental data or benchmark values to compare with",
    )])
}

/// `model.jacobian_formula`: the printed symbolic J against each variant's.
pub fn jacobian_formula(
    ctx: &Context<'_>,
    _: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let jacobian_tol = k.cutoff("jacobian_tol", 1e-12);
    let p = ctx.params.unforced();
    Ok(Variant::ALL
        .iter()
        .map(|&v| {
            let sys = FuelSlosh::new(&p, v);
            let d = nan_aware_max(
                PROBE_STATES
                    .iter()
                    .map(|x| max_entry_diff(&sys.jacobian(0.0, x), &printed_jacobian_formula(&p, x))),
            );
            if let Some(f) = not_finite(v, "max |ΔJ|", &[d]) {
                return f;
            }
            let ok = d < jacobian_tol;
            Finding::of(
                v,
                verdict_if(ok),
                format!("max |ΔJ| = {}", sig(d, 3)),
                if ok {
                    "the variant's analytic Jacobian equals the printed formula at every probe state".to_string()
                } else {
                    format!("the variant's Jacobian differs from the printed formula by up to {} at probe states", sig(d, 3))
                },
            )
        })
        .collect())
}

/// `ic.fig6_vs_stated`: the paper's two initial conditions.
pub fn fig6_initial_condition(
    ctx: &Context<'_>,
    claim: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let (fig6, tol) = ctx.ledger.vector::<4>(&claim.id).map_err(ledger_err)?;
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
pub fn q_psi_zero(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let zero_tol = k.cutoff("zero_tol", 1e-12);
    Variant::ALL
        .iter()
        .map(|&v| {
            let found = find_equilibria(
                &unforced(ctx, v),
                &EquilibriumOptions::in_box([-3.0; 4], [3.0; 4]),
            )?;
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
pub fn origin(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    Ok(Variant::ALL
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
pub fn eq2_conditions(
    ctx: &Context<'_>,
    _: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let zero_tol = k.cutoff("zero_tol", 1e-12);
    let p = ctx.params;
    let sols = eq2_solutions(&p);
    Variant::ALL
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
pub fn two_symmetric(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let zero_tol = k.cutoff("zero_tol", 1e-12);
    Variant::ALL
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
pub fn phi_opposite_sign(
    ctx: &Context<'_>,
    _: &Claim,
    _k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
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
pub fn e_pm(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let (printed, tol) = ctx.ledger.vector::<4>(&claim.id).map_err(ledger_err)?;
    let tol = k.cutoff("tolerance", tol);
    Variant::ALL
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

/// `eq.J_E_plus`: each variant's Jacobian at its E+, and which formula and
/// point the printed matrix actually comes from.
pub fn j_e_plus(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let (printed, tol) = ctx.ledger.matrix::<4>(&claim.id).map_err(ledger_err)?;
    let tol = k.cutoff("tolerance", tol);
    let p = ctx.params.unforced();
    let mut out = Vec::new();
    let mut best: Option<(f64, Variant, Variant)> = None;
    for &v in &Variant::ALL {
        let ve = ctx.equilibria_of(v)?;
        let Some(x) = e_plus(ve) else {
            out.push(Finding::of(
                v,
                Verdict::NotReproduced,
                "no E+",
                "the variant has no nontrivial equilibria",
            ));
            continue;
        };
        for &formula in &Variant::ALL {
            let d = max_entry_diff(&FuelSlosh::new(&p, formula).jacobian(0.0, &x), &printed);
            if d.is_finite() && best.is_none_or(|b| d < b.0) {
                best = Some((d, formula, v));
            }
        }
        let d = max_entry_diff(&FuelSlosh::new(&p, v).jacobian(0.0, &x), &printed);
        if let Some(f) = not_finite(v, "max |ΔJ| at its E+", &[d]) {
            out.push(f);
            continue;
        }
        out.push(Finding::of(
            v,
            verdict_if(d <= tol),
            format!("max |ΔJ| at its E+ = {}", sig(d, 3)),
            format!(
                "the variant's Jacobian at its own E+ {} (tolerance {})",
                if d <= tol { "matches" } else { "differs" },
                sig(tol, 1)
            ),
        ));
    }
    if let Some((d, formula, at)) = best {
        if formula != at && d <= tol {
            out.push(Finding::paper(
                Verdict::Inconsistent,
                format!("max |ΔJ| = {}", sig(d, 3)),
                format!(
                    "the printed matrix is the `{}` Jacobian formula evaluated at the E+ of `{}`: two readings mixed",
                    formula.name(),
                    at.name()
                ),
            ));
        }
    }
    Ok(out)
}

fn eig_text(ev: &[Complex]) -> String {
    ev.iter()
        .map(|z| complex(z, 4))
        .collect::<Vec<_>>()
        .join("; ")
}

/// `eq.eigenvalues_E_plus`.
pub fn eigenvalues_e_plus(
    ctx: &Context<'_>,
    claim: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let (reported, tol) = ctx.ledger.complex(&claim.id).map_err(ledger_err)?;
    let tol = k.cutoff("tolerance", tol);
    Variant::ALL
        .iter()
        .map(|&v| {
            let ve = ctx.equilibria_of(v)?;
            let row = ve.rows.iter().find(|r| r.label == "E+");
            Ok(match row.map(|r| r.eigenvalues.as_ref()) {
                None => Finding::of(
                    v,
                    Verdict::NotReproduced,
                    "no E+",
                    "the variant has no nontrivial equilibria",
                ),
                Some(Err(e)) => Finding::of(
                    v,
                    Verdict::NotCheckable,
                    missing(&e.to_string()),
                    format!("no eigenvalues at E+: {e}"),
                ),
                Some(Ok(ev)) => {
                    let d = match_distance(ev, &reported);
                    if let Some(f) = not_finite(
                        v,
                        "the eigenvalues at E+",
                        &ev.iter().flat_map(|z| [z.re, z.im, d]).collect::<Vec<_>>(),
                    ) {
                        return Ok(f);
                    }
                    Finding::of(
                        v,
                        verdict_if(d <= tol),
                        eig_text(ev),
                        format!("max |Δλ| = {} (tolerance {})", sig(d, 3), sig(tol, 1)),
                    )
                }
            })
        })
        .collect()
}

/// `eq.J_vs_eigenvalues`: the printed matrix against the printed eigenvalues.
pub fn j_vs_eigenvalues(
    ctx: &Context<'_>,
    _: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let (printed, _) = ctx.ledger.matrix::<4>("eq.J_E_plus").map_err(ledger_err)?;
    let (reported, tol) = ctx
        .ledger
        .complex("eq.eigenvalues_E_plus")
        .map_err(ledger_err)?;
    let tol = k.cutoff("tolerance", tol);
    let ev = eigenvalues(&printed).map_err(|e| FigureError::Audit {
        what: "eigenvalues of the printed J(E+)".into(),
        message: e.to_string(),
    })?;
    let kind = analysis::classify(&ev, analysis::ZERO_TOL);
    let d = match_distance(&ev, &reported);
    Ok(vec![Finding::paper(
        if d <= tol { Verdict::Reproduced } else { Verdict::Inconsistent },
        eig_text(&ev),
        format!("eigenvalues of the printed J(E+): a {} (index {}); max |Δλ| from the printed eigenvalues = {}", kind.kind, kind.index, sig(d, 3)),
    )])
}

/// `eq.stable_foci`.
pub fn stable_foci(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            let ve = ctx.equilibria_of(v)?;
            let pair: Vec<_> = ve.rows.iter().filter(|r| r.label != "O").collect();
            if pair.is_empty() {
                return Ok(Finding::of(
                    v,
                    Verdict::NotReproduced,
                    "no E±",
                    "the variant has no nontrivial equilibria",
                ));
            }
            if let Some(r) = pair.iter().find(|r| r.classification.is_none()) {
                let why = match &r.eigenvalues {
                    Err(e) => e.to_string(),
                    Ok(_) => "the eigenvalues overflow".to_string(),
                };
                return Ok(Finding::of(
                    v,
                    Verdict::NotCheckable,
                    missing(&why),
                    format!("{} cannot be classified: {why}", r.label),
                ));
            }
            let kinds: Vec<Kind> = pair
                .iter()
                .filter_map(|r| r.classification.map(|c| c.kind))
                .collect();
            let ok = kinds.len() == pair.len() && kinds.iter().all(|k| *k == Kind::StableFocus);
            let max_re = pair
                .iter()
                .filter_map(|r| r.eigenvalues.as_ref().ok())
                .flatten()
                .map(|z| z.re)
                .fold(f64::NEG_INFINITY, |m, x| {
                    if m.is_nan() || x.is_nan() {
                        f64::NAN
                    } else {
                        m.max(x)
                    }
                });
            Ok(Finding::of(
                v,
                verdict_if(ok),
                format!("E±: {}", kinds.first().map_or("—", |k| k.name())),
                format!(
                    "largest real part of the eigenvalues at E± = {}",
                    sig(max_re, 3)
                ),
            ))
        })
        .collect()
}

/// `eq.uncoupled_eigenvalues`.
pub fn uncoupled(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let check = crate::table_equilibria::paper_check(&ctx.params, ctx.ledger)?;
    Ok(check
        .uncoupled
        .iter()
        .map(|r| {
            if let Some(why) = &r.not_finite {
                return Finding::of(
                    r.variant,
                    Verdict::NotCheckable,
                    missing(why),
                    format!("not finite: {why}"),
                );
            }
            if let Some(f) = not_finite(r.variant, "max |Δλ|", &[r.max_abs_diff]) {
                return f;
            }
            let ok = r.max_abs_diff < 1e-10;
            Finding::of(
                r.variant,
                verdict_if(ok),
                eig_text(&r.computed),
                if ok {
                    "the formulas give the eigenvalues at the origin with Kc = β = 0".to_string()
                } else {
                    format!(
                        "max |Δλ| = {}: the origin of this variant is not a restoring-stiffness oscillator",
                        sig(r.max_abs_diff, 3)
                    )
                },
            )
        })
        .collect())
}

/// `div.closed_form`.
pub fn divergence_closed_form(
    ctx: &Context<'_>,
    _: &Claim,
    _k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let p = ctx.params;
    let closed = -2.0 * p.zeta * p.omega_n - p.c_s;
    Ok(Variant::ALL
        .iter()
        .map(|&v| {
            let sys = FuelSlosh::new(&p, v);
            let betas = [p.beta, 0.0, 2.5];
            let d = PROBE_STATES
                .iter()
                .flat_map(|x| {
                    betas.map(|b| {
                        (divergence(&FuelSlosh::new(&Params { beta: b, ..p }, v), 1.3, x) - closed)
                            .abs()
                    })
                })
                .chain(std::iter::once(
                    (divergence(&sys, 0.0, &[0.0; 4]) - closed).abs(),
                ));
            let d = nan_aware_max(d);
            if let Some(f) = not_finite(v, "tr J − (−2ζωn − cs)", &[closed, d]) {
                return f;
            }
            Finding::of(
                v,
                verdict_if(d < 1e-14),
                format!(
                    "tr J − (−2ζωn − cs) = {}",
                    crate::text::bounded(d, 1e-14, 3)
                ),
                "trace of the analytic Jacobian at probe states, for β ∈ {1.2, 0, 2.5}",
            )
        })
        .collect())
}

/// `div.value`.
pub fn divergence_value(
    ctx: &Context<'_>,
    claim: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let (reported, tol) = ctx.ledger.scalar(&claim.id).map_err(ledger_err)?;
    let tol = k.cutoff("tolerance", tol);
    Ok(Variant::ALL
        .iter()
        .map(|&v| {
            let d = divergence(&FuelSlosh::new(&ctx.params, v), 0.0, &[0.0; 4]);
            if let Some(f) = not_finite(v, "∇·f", &[d]) {
                return f;
            }
            Finding::of(
                v,
                verdict_if((d - reported).abs() <= tol),
                format!("∇·f = {}", sig(d, 4)),
                format!(
                    "difference from the reported value {}",
                    crate::text::bounded(d - reported, 1e-12, 2)
                ),
            )
        })
        .collect())
}
