//! Figure 7 against Figure 8: on the parameters both sweep (F, Kc), the
//! sign of λ1 against the class of the nearest value's fresh run; the
//! evaluator of `fig8.matches_lyapunov` and the full list of the values
//! where they disagree (`evidence/fig7_vs_fig8.csv`).

use std::cmp::Ordering;

use analysis::AttractorClass;
use model::Variant;

use super::context::Context;
use super::criteria::{class_rule, Knobs};
use super::hair::{all_at_least, Share};
use super::sweep_claims::{lambda1, sweep_panel};
use super::verdict::{Finding, Findings, Verdict};
use crate::csv::Csv;
use crate::error::FigureError;
use crate::ledger::Claim;
use crate::text::{sig, value_pm};

/// One value where Figure 7 and Figure 8 disagree.
#[derive(Debug, Clone, PartialEq)]
pub struct Disagreement {
    /// The swept parameter (JSON name).
    pub parameter: &'static str,
    /// Its value in Figure 7.
    pub value: f64,
    /// λ1 ± σ in Figure 7.
    pub lambda1: (f64, f64),
    /// The class in Figure 8 at the nearest value (fresh start).
    pub class: AttractorClass,
}

/// Figure 7's λ1 sign against Figure 8's class (fresh, nearest value) on
/// the parameters both sweep.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Comparison {
    /// Values where the two agree.
    pub agree: usize,
    /// Of those, values positive in Figure 7 and chaotic in Figure 8.
    pub chaotic: usize,
    /// Values compared (decided and bounded in both).
    pub total: usize,
    /// Where they disagree.
    pub disagreements: Vec<Disagreement>,
}

/// Figure 7's λ1 sign against Figure 8's class (fresh, nearest value) on
/// the parameters both sweep; values escaping or undecided in either are
/// not compared.
pub fn fig7_vs_fig8(ctx: &Context<'_>, v: Variant, k: &Knobs) -> Result<Comparison, FigureError> {
    let t = ctx.sweep_settings().1.averaging;
    let sweeps = ctx.lyapunov_sweeps_as(v, k)?;
    let orbits = ctx.bifurcation(v)?;
    let rule = class_rule(k);
    let mut cmp = Comparison::default();
    for field in ["f", "k_c"] {
        let s = sweep_panel(&sweeps, field);
        let Some(b) = orbits.iter().find(|p| p.name == field) else {
            continue;
        };
        for (x, l) in s.values.iter().zip(lambda1(s, t, k)) {
            let Some((lv, lu, sg)) = l else { continue };
            let j = b
                .values
                .iter()
                .enumerate()
                .min_by(|a, c| (a.1 - x).abs().total_cmp(&(c.1 - x).abs()))
                .map(|(j, _)| j)
                .expect("values");
            let c = &b.sweeps[0][j];
            let e = if k.halved() {
                c.run.halved_evidence()
            } else {
                c.run.evidence
            };
            let class = analysis::decide(&e, &c.facts, &rule).attractor_class();
            let expected = match class {
                AttractorClass::Chaotic => Ordering::Greater,
                AttractorClass::Periodic { .. } => Ordering::Less,
                AttractorClass::QuasiPeriodic => Ordering::Equal,
                _ => continue,
            };
            if sg == Ordering::Equal && expected != Ordering::Equal {
                // λ1 not resolved in Fig. 7: not decided there
                continue;
            }
            cmp.total += 1;
            if sg == expected {
                cmp.agree += 1;
                cmp.chaotic += usize::from(expected == Ordering::Greater);
            } else {
                cmp.disagreements.push(Disagreement {
                    parameter: field,
                    value: *x,
                    lambda1: (lv, lu),
                    class,
                });
            }
        }
    }
    Ok(cmp)
}

/// `fig8.matches_lyapunov`: on the parameters both figures sweep (F, Kc),
/// the sign of λ1 in Figure 7 and the class in Figure 8 agree.
pub fn matches_lyapunov(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let needed = k.cutoff("agree_fraction", 0.8);
    ctx.variants()
        .iter()
        .map(|&v| {
            let cmp = fig7_vs_fig8(ctx, v, k)?;
            let (agree, total, off) = (cmp.agree, cmp.total, &cmp.disagreements);
            if total == 0 {
                return Ok(Finding::of(
                    v,
                    Verdict::NotReproduced,
                    "nothing to compare",
                    "no value of F or Kc is decided in both figures (escaped or undecided)",
                ));
            }
            let agreeing = Share::new(agree, total);
            let frac = agreeing.value();
            let listed: Vec<String> = off
                .iter()
                .take(8)
                .map(|d| {
                    let sym = model::field(d.parameter).map_or(d.parameter, |f| f.symbol);
                    format!(
                        "{sym} = {}: λ1 {} vs {}",
                        sig(d.value, 3),
                        value_pm(d.lambda1.0, d.lambda1.1),
                        d.class
                    )
                })
                .collect();
            let (verdict, hair) = all_at_least(&[(String::new(), agreeing)], needed);
            let (verdict, hair) = match cmp.chaotic {
                0 => (Verdict::NotReproduced, None),
                // "chaos somewhere" rests on one value (the rule on one point)
                1 if verdict == Verdict::Reproduced => (
                    verdict,
                    hair.or(Some((
                        "leaving out the one value where both figures show chaos".to_string(),
                        Verdict::NotReproduced,
                    ))),
                ),
                _ => (verdict, hair),
            };
            Ok(Finding::of(
                v,
                verdict,
                format!("agree at {agree} of {total} values ({:.0} %)", 100.0 * frac),
                format!(
                    "needed ≥ {:.0} % and chaos somewhere (λ1 positive and chaotic together at {} value{}); {} disagreements{}{}",
                    100.0 * needed,
                    cmp.chaotic,
                    if cmp.chaotic == 1 { "" } else { "s" },
                    off.len(),
                    if listed.is_empty() {
                        String::new()
                    } else {
                        format!(": {}", listed.join("; "))
                    },
                    if off.len() > listed.len() { " …" } else { "" }
                ),
            )
            .fragile_by(hair))
        })
        .collect()
}

/// Every value where Figure 7 and Figure 8 disagree, for every variant
/// (nominal cut-offs), as CSV: `variant, parameter, value, lambda1,
/// lambda1_sigma, fig8_class` — the full list behind
/// `fig8.matches_lyapunov`.
///
/// # Errors
/// As [`fig7_vs_fig8`].
pub fn disagreements_csv(ctx: &Context<'_>) -> Result<String, FigureError> {
    let mut csv = Csv::new(&[
        "variant",
        "parameter",
        "value",
        "lambda1",
        "lambda1_sigma",
        "fig8_class",
    ]);
    for v in Variant::ALL {
        for d in fig7_vs_fig8(ctx, v, &Knobs::nominal())?.disagreements {
            csv.row_cells(&[
                v.name().to_string(),
                d.parameter.to_string(),
                d.value.to_string(),
                format!("{:.4e}", d.lambda1.0),
                format!("{:.4e}", d.lambda1.1),
                d.class.name().to_string(),
            ]);
        }
    }
    Ok(csv.into_string())
}
