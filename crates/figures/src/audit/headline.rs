//! The top of `AUDIT.md`: the bottom line in three sentences and the
//! executive summary (the paper's headline claims, the paper against
//! itself, this reproduction's own findings), built from the verdicts.

use model::Variant;

use super::markdown::{cell, claim_page_name};
use super::results::{Audit, ClaimResult};
use super::verdict::{Finding, Tally, Verdict};
use crate::ledger::ClaimKind;

/// The verdict of claim `id` under `v`, if the audit has it.
fn finding<'a>(a: &'a Audit, id: &str, v: Variant) -> Option<&'a Finding> {
    a.results
        .iter()
        .find(|r| r.claim.id == id)?
        .findings
        .iter()
        .find(|f| f.variant == Some(v))
}

/// The bottom line, in three sentences built from the verdicts: the
/// reading most consistent with the paper; where the paper's central
/// claim (a positive λ1 at Table 1, `lyap.positive`) holds; and what the
/// equations as printed do.
pub(super) fn bottom_line(a: &Audit) -> String {
    let (best, n) = a.most_consistent();
    let n_disc = a.discriminating().count();
    let claims = a
        .results
        .iter()
        .filter(|r| r.claim.kind != ClaimKind::Finding)
        .count();
    let chaos: Vec<String> = Variant::ALL
        .iter()
        .filter(|&&v| {
            finding(a, "lyap.positive", v).is_some_and(|f| f.verdict == Verdict::Reproduced)
        })
        .map(|v| format!("`{}`", v.name()))
        .collect();
    let printed = Variant::Printed;
    let chaos_text = if chaos.is_empty() {
        "under no reading".to_string()
    } else {
        format!("under {} only", chaos.join(" and "))
    };
    let reread: Vec<&ClaimResult> = a
        .results
        .iter()
        .filter(|r| {
            r.findings
                .iter()
                .any(|f| f.variant == Some(printed) && f.on_attractor.is_some())
        })
        .collect();
    let held: Vec<String> = reread
        .iter()
        .filter(|r| {
            r.findings
                .iter()
                .any(|f| f.variant == Some(printed) && f.tally() == Tally::OnlyFromStart)
        })
        .map(|r| format!("`{}`", r.claim.id))
        .collect();
    let printed_text = if a.bounded.contains(&printed) {
        "their stated initial condition stays bounded".to_string()
    } else if reread.is_empty() {
        "their stated initial condition escapes, and they have no bounded attractor at Table 1 to read the claims on".to_string()
    } else {
        format!(
            "their stated initial condition escapes, and of the {} claims judged on runs from it (at Table 1, or on sweeps \
             through it) and read again from the bounded attractor they have at Table 1, {} hold there{}",
            reread.len(),
            held.len(),
            if held.is_empty() {
                String::new()
            } else {
                format!(" ({})", held.join(", "))
            }
        )
    };
    format!(
        "## Bottom line\n\n\
         Of the paper's {claims} claims, the reading of its equations most consistent with it is `{}`, which reproduces \
         {n} of the {n_disc} claims that tell the readings apart. The central claim, chaos at Table 1 with a positive \
         largest Lyapunov exponent (`lyap.positive`), holds {chaos_text}. As printed, the equations reproduce {} claims \
         robustly and fail {} where their motion exists; {printed_text}.\n\n",
        best.name(),
        a.count(Some(printed), Tally::Reproduced),
        a.count(Some(printed), Tally::NotReproduced),
    )
}

/// The claims the executive summary reads, each with what it says in a
/// few words: the paper's central results, in the order of the paper.
const HEADLINES: [(&str, &str); 9] = [
    ("eq.E_pm", "The equilibria E± of the paper"),
    ("eq.stable_foci", "E± stable foci"),
    ("div.bounded", "Bounded chaotic motion"),
    ("fig4.chaotic", "Chaos in the time series of Fig. 4"),
    ("lyap.spectrum", "The Lyapunov spectrum at Table 1"),
    ("lyap.positive", "A positive λ1 as proof of chaos"),
    ("ky.dimension", "The Kaplan–Yorke dimension"),
    ("fig7a.F_onset", "Chaos setting in as F grows (Fig. 7a)"),
    (
        "fig8a.period_doubling",
        "A period-doubling cascade in F (Fig. 8a)",
    ),
];

/// The executive summary: one bullet per headline claim (which readings
/// reproduce it, and what each other reading gives instead), then the
/// paper against itself. At most twelve bullets.
pub(super) fn executive_summary(a: &Audit) -> String {
    let mut s = String::from("## Executive summary\n\n");
    for (id, what) in HEADLINES {
        let Some(r) = a.results.iter().find(|r| r.claim.id == id) else {
            continue;
        };
        let name =
            |v: Option<Variant>| v.map_or("the paper".to_string(), |v| format!("`{}`", v.name()));
        let holds = |f: &Finding| matches!(f.tally(), Tally::Reproduced | Tally::OnlyFromStart);
        let yes: Vec<String> = r
            .findings
            .iter()
            .filter(|f| holds(f))
            .map(|f| {
                format!(
                    "{}{}{}",
                    name(f.variant),
                    if f.on_attractor.is_some() {
                        " (on its attractor only)"
                    } else {
                        ""
                    },
                    if f.is_fragile() { " (fragile)" } else { "" }
                )
            })
            .collect();
        let no: Vec<String> = r
            .findings
            .iter()
            .filter(|f| !holds(f))
            .map(|f| match &f.on_attractor {
                Some(g) => format!(
                    "{}: {}, and on its attractor {} ({})",
                    name(f.variant),
                    cell(&f.reproduced),
                    cell(&g.reproduced),
                    g.verdict
                ),
                None => format!(
                    "{}: {} ({})",
                    name(f.variant),
                    cell(&f.reproduced),
                    f.verdict
                ),
            })
            .collect();
        let held = if yes.is_empty() {
            "reproduced under no reading".to_string()
        } else {
            format!("reproduced under {}", yes.join(", "))
        };
        let rest = if no.is_empty() {
            String::new()
        } else {
            format!("; elsewhere: {}", no.join("; "))
        };
        s += &format!(
            "* **{what}** ([`{id}`]({})): {held}{rest}.\n",
            claim_page_name(id)
        );
    }
    let own: Vec<String> = a
        .against_itself()
        .map(|(r, _)| format!("[`{}`]({})", r.claim.id, claim_page_name(&r.claim.id)))
        .collect();
    s += &format!(
        "* **The paper against itself**: {} of its statements disagree with others of its own: {}.\n",
        own.len(),
        own.join(", ")
    );
    let findings: Vec<String> = a
        .results
        .iter()
        .filter(|r| r.claim.kind == ClaimKind::Finding)
        .map(|r| {
            let held: Vec<String> = r
                .findings
                .iter()
                .filter(|f| f.verdict == Verdict::Reproduced)
                .filter_map(|f| {
                    f.variant
                        .map(|v| format!("`{}`: {}", v.name(), cell(&f.reproduced)))
                })
                .collect();
            format!(
                "[`{}`]({}) {}",
                r.claim.id,
                claim_page_name(&r.claim.id),
                if held.is_empty() {
                    "holds under no reading".to_string()
                } else {
                    format!("holds under {}", held.join("; "))
                }
            )
        })
        .collect();
    if !findings.is_empty() {
        s += &format!(
            "* **Beside the paper**, findings of this reproduction (not ranked): {}.\n",
            findings.join("; ")
        );
    }
    s += "\n";
    s
}
