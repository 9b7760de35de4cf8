//! Evaluators for the linearisation in the equilibrium section and the
//! divergence paragraph: the printed Jacobian formula and J(E+), its
//! eigenvalues and their classes, the uncoupled formulas, and the
//! divergence in closed form and as a value.

use analysis::Jacobian;
use analysis::{divergence, eigenvalues, match_distance, Complex, Kind};
use model::{FuelSlosh, Params, Variant};

use super::context::Context;
use super::criteria::Knobs;
use super::equilibrium_claims::{e_plus, not_finite, PROBE_STATES};
use super::verdict::{verdict_if, Finding, Findings, Verdict};
use crate::error::FigureError;
use crate::ledger::Claim;
use crate::text::{complex, missing, nan_aware_max, sig};

fn max_entry_diff(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> f64 {
    nan_aware_max((0..4).flat_map(|i| (0..4).map(move |j| (a[i][j] - b[i][j]).abs())))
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

/// `model.jacobian_formula`: the printed symbolic J against each variant's.
pub fn jacobian_formula(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let jacobian_tol = k.cutoff("jacobian_tol", 1e-12);
    let p = ctx.params.unforced();
    Ok(ctx.variants()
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

/// `eq.J_E_plus`: each variant's Jacobian at its E+, and which formula and
/// point the printed matrix actually comes from.
pub fn j_e_plus(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let (printed, tol) = ctx.ledger.matrix::<4>(&claim.id)?;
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
    // the paper's own finding compares every variant; the per-variant ones
    // are the judged variants'
    out.retain(|f| f.variant.is_none_or(|v| ctx.variants().contains(&v)));
    Ok(out)
}

fn eig_text(ev: &[Complex]) -> String {
    ev.iter()
        .map(|z| complex(z, 4))
        .collect::<Vec<_>>()
        .join("; ")
}

/// `eq.eigenvalues_E_plus`.
pub fn eigenvalues_e_plus(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let (reported, tol) = ctx.ledger.complex(&claim.id)?;
    let tol = k.cutoff("tolerance", tol);
    ctx.variants()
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
pub fn j_vs_eigenvalues(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let (printed, _) = ctx.ledger.matrix::<4>("eq.J_E_plus")?;
    let (reported, tol) = ctx.ledger.complex("eq.eigenvalues_E_plus")?;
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
pub fn stable_foci(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    ctx.variants()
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
pub fn uncoupled(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    let check = crate::table_equilibria::paper_check(&ctx.params, ctx.ledger)?;
    Ok(check
        .uncoupled
        .iter()
        .filter(|r| ctx.variants().contains(&r.variant))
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
pub fn divergence_closed_form(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    let p = ctx.params;
    let closed = -2.0 * p.zeta * p.omega_n - p.c_s;
    Ok(ctx
        .variants()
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
pub fn divergence_value(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let (reported, tol) = ctx.ledger.scalar(&claim.id)?;
    let tol = k.cutoff("tolerance", tol);
    Ok(ctx
        .variants()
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
