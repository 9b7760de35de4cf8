//! Evaluators for the bifurcation discussion (Figure 8): each claim is a
//! test on the per-value classes of Figure 8's own data (escaped,
//! periodic n, quasi-periodic, chaotic, undecided — λ1 and the 0-1 test
//! on the same window as the maxima) or, for statements about periods, on
//! the section periods; fresh starts and forward/backward continuation.

use analysis::{label_runs, AttractorClass, ClassifiedOrbit, LabelRun};
use model::Variant;

use super::criteria::{
    self, class_rule, class_runs, decided_runs, onset, periodic_windows, ClassRun,
};
use super::{verdict_if, Context, Finding, Knobs, Verdict};
use crate::error::FigureError;
use crate::fig8_bifurcation::{Panel, PANELS};
use crate::ledger::Claim;
use crate::text::sig;

/// The panel of a swept parameter.
fn panel<'p>(panels: &'p [Panel], name: &str) -> &'p Panel {
    panels
        .iter()
        .find(|p| p.name == name)
        .expect("every Fig. 8 parameter is swept")
}

const KINDS: [&str; 3] = ["fresh", "forward", "backward"];

/// The section-period runs of a sweep.
fn runs(orbits: &[ClassifiedOrbit<4>]) -> Vec<LabelRun> {
    label_runs(orbits.iter().map(|o| &o.orbit.label))
}

/// The classes of a sweep by the knobs' rule (the halved window when
/// asked).
fn classes(sweep: &[ClassifiedOrbit<4>], k: &Knobs) -> Vec<AttractorClass> {
    let rule = class_rule(k);
    let halved = k.halved();
    sweep
        .iter()
        .map(|c| {
            rule.classify(&if halved {
                c.halved_evidence()
            } else {
                c.evidence
            })
        })
        .collect()
}

/// "periodic on [0, 0.08]; chaotic on [0.09, 1]" (at most `max` runs).
fn describe(values: &[f64], runs: &[ClassRun], max: usize) -> String {
    let mut parts: Vec<String> = runs
        .iter()
        .take(max)
        .map(|r| {
            format!(
                "{} on [{}, {}]",
                r.class,
                sig(values[r.first], 3),
                sig(values[r.last], 3)
            )
        })
        .collect();
    if runs.len() > max {
        parts.push(format!("… ({} runs)", runs.len()));
    }
    parts.join("; ")
}

/// Runs `p → 2p → 4p` of consecutive section periods: `(p, first value of
/// the 2p run, last value of the 4p run)`.
fn doublings(values: &[f64], runs: &[LabelRun]) -> Vec<(usize, f64, f64)> {
    runs.windows(3)
        .filter_map(|w| {
            match (
                w[0].label.period(),
                w[1].label.period(),
                w[2].label.period(),
            ) {
                (Some(a), Some(b), Some(c)) if b == 2 * a && c == 2 * b => {
                    Some((a, values[w[1].first], values[w[2].last]))
                }
                _ => None,
            }
        })
        .collect()
}

/// Every `p → 2p → 4p` sequence of a panel, with its sweep kind.
fn panel_doublings(p: &Panel) -> Vec<(&'static str, usize, f64, f64)> {
    let mut found = Vec::new();
    for (k, sweep) in p.sweeps.iter().enumerate() {
        for (base, a, b) in doublings(&p.values, &runs(sweep)) {
            found.push((KINDS[k], base, a, b));
        }
    }
    found
}

/// Per variant on one panel; a panel whose every value escapes by the
/// escape rule.
fn per_panel(
    ctx: &Context<'_>,
    name: &str,
    f: impl Fn(&Panel) -> (bool, String, String),
) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            let p = panel(ctx.bifurcation(v)?, name);
            if p.sweeps.iter().flatten().all(|c| c.orbit.escape.is_some()) {
                let sym = model::field(name).map_or(name, |f| f.symbol);
                return Ok(criteria::all_escape(
                    v,
                    p.values.len(),
                    &format!("{sym}, in every sweep kind"),
                ));
            }
            let (ok, reproduced, reason) = f(p);
            Ok(Finding::of(v, verdict_if(ok), reproduced, reason))
        })
        .collect()
}

/// `fig8.small_periodic`: the first value of each fresh sweep is periodic
/// of period 1 in at least `min_panels` panels.
pub fn small_periodic(
    ctx: &Context<'_>,
    _: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let needed = k.count("min_panels", 3);
    Variant::ALL
        .iter()
        .map(|&v| {
            let panels = ctx.bifurcation(v)?;
            let firsts: Vec<(String, AttractorClass)> = PANELS
                .iter()
                .map(|(name, _, _)| {
                    let p = panel(panels, name);
                    let sym = model::field(name).map_or(*name, |f| f.symbol);
                    (
                        format!("{sym} = {}", sig(p.values[0], 3)),
                        classes(&p.sweeps[0][..1], k)[0],
                    )
                })
                .collect();
            let n = firsts.iter().filter(|(_, c)| c.period() == Some(1)).count();
            Ok(Finding::of(
                v,
                verdict_if(n >= needed),
                format!("{n} of 4 panels period 1 at their smallest value"),
                format!(
                    "fresh starts at the smallest swept value: {} (needed: {needed} of 4)",
                    firsts
                        .iter()
                        .map(|(a, c)| format!("{a}: {c}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ))
        })
        .collect()
}

/// `fig8a.period_doubling`: a 1 → 2 → 4 sequence beginning near the
/// reported F in any sweep kind.
pub fn period_doubling(
    ctx: &Context<'_>,
    claim: &Claim,
    k: &Knobs,
) -> Result<Vec<Finding>, FigureError> {
    let (onset_f, _) = ctx.ledger.scalar(&claim.id).map_err(FigureError::Ledger)?;
    let window = k.cutoff("onset_window", 0.05);
    per_panel(ctx, "f", |p| {
        let found = panel_doublings(p);
        let hit = found
            .iter()
            .find(|(_, base, a, _)| *base == 1 && (a - onset_f).abs() <= window);
        let list = if found.is_empty() {
            "no p → 2p → 4p sequence of periods in any sweep kind".to_string()
        } else {
            found
                .iter()
                .map(|(kind, base, a, b)| {
                    format!(
                        "{base} → {} → {} over F ∈ [{}, {}] ({kind})",
                        2 * base,
                        4 * base,
                        sig(*a, 3),
                        sig(*b, 3)
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        };
        (
            hit.is_some(),
            match hit {
                Some((kind, _, a, _)) => format!("1 → 2 → 4 from F = {} ({kind})", sig(*a, 3)),
                None => "no 1 → 2 → 4 near the reported onset".to_string(),
            },
            format!(
                "section periods over {} values of F: {list}; needed: 1 → 2 → 4 with onset within ±{} of {}",
                p.values.len(),
                sig(window, 2),
                sig(onset_f, 2)
            ),
        )
    })
}

/// `concl.period_doubling`: a `p → 2p → 4p` sequence in any panel and any
/// sweep kind of Figure 8.
pub fn cascades(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            let panels = ctx.bifurcation(v)?;
            if panels
                .iter()
                .flat_map(|p| p.sweeps.iter().flatten())
                .all(|c| c.orbit.escape.is_some())
            {
                return Ok(Finding::of(
                    v,
                    Verdict::NotReproduced,
                    "every value escapes",
                    "every value of every panel escapes: no orbits to double",
                ));
            }
            let mut found = Vec::new();
            for p in panels {
                let sym = model::field(p.name).map_or(p.name, |f| f.symbol);
                for (kind, base, a, b) in panel_doublings(p) {
                    found.push(format!(
                        "{base} → {} → {} over {sym} ∈ [{}, {}] ({kind})",
                        2 * base,
                        4 * base,
                        sig(a, 3),
                        sig(b, 3)
                    ));
                }
            }
            Ok(Finding::of(
                v,
                verdict_if(!found.is_empty()),
                format!("{} doubling sequences", found.len()),
                if found.is_empty() {
                    "no p → 2p → 4p sequence of section periods in any panel or sweep kind"
                        .to_string()
                } else {
                    found.join("; ")
                },
            ))
        })
        .collect()
}

/// `fig8a.dense_cloud`: the onset rule on the fresh F sweep: periodic
/// values, then a chaotic run of at least `min_run_share` of the values.
pub fn dense_cloud(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let share = k.cutoff("min_run_share", 0.05);
    let classes_of = |p: &Panel| classes(&p.sweeps[0], k);
    per_panel(ctx, "f", |p| {
        let c = classes_of(p);
        let r = decided_runs(&c);
        let min_len = ((share * p.values.len() as f64).round() as usize).max(2);
        let run = onset(&c, min_len);
        let ok = run.is_some();
        (
            ok,
            match run {
                Some(x) => format!(
                    "chaotic from F = {} (to {})",
                    sig(p.values[x.first], 3),
                    sig(p.values[x.last], 3)
                ),
                None => "no onset of chaos after periodic values".into(),
            },
            format!(
                "fresh starts: {} (needed: periodic values, then a chaotic run of ≥ {min_len} values)",
                describe(&p.values, &r, 5)
            ),
        )
    })
}

/// `fig8c.low_Kc_cycle`: the fresh Kc sweep starts with a periodic run of
/// at least `min_run` values.
pub fn low_kc_cycle(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let min_run = k.count("min_run", 2);
    per_panel(ctx, "k_c", |p| {
        let per_kind: Vec<String> = p
            .sweeps
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let r = class_runs(&classes(s, k));
                format!(
                    "{}: {}",
                    KINDS[i],
                    r.first()
                        .map_or("—".into(), |r0| describe(&p.values, &[*r0], 1))
                )
            })
            .collect();
        let r = class_runs(&classes(&p.sweeps[0], k));
        let ok = r
            .first()
            .is_some_and(|r0| r0.class == "periodic" && r0.len() >= min_run);
        (
            ok,
            r.first().map_or("—".into(), |r0| describe(&p.values, &[*r0], 1)),
            format!(
                "first class run of each sweep from Kc = 0: {} (needed: periodic, ≥ {min_run} values)",
                per_kind.join("; ")
            ),
        )
    })
}

/// `fig8c.high_Kc_chaos`: beyond the low-Kc periodic run, at least
/// `min_chaotic` chaotic values whose maxima reach higher than on the
/// periodic run.
pub fn high_kc_chaos(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    let min_chaotic = k.count("min_chaotic", 3);
    per_panel(ctx, "k_c", |p| {
        let fresh = &p.sweeps[0];
        let c = classes(fresh, k);
        let r = class_runs(&c);
        let top = |i: usize| {
            fresh[i]
                .orbit
                .maxima_range()
                .map_or(f64::NEG_INFINITY, |(_, hi)| hi)
        };
        let first_periodic = r.first().filter(|r0| r0.class == "periodic");
        let cut = first_periodic.map_or(0, |r0| r0.last + 1);
        let chaotic: Vec<usize> = (cut..fresh.len()).filter(|&i| c[i].is_chaotic()).collect();
        let low_top = first_periodic.map_or(f64::NEG_INFINITY, |r0| {
            (r0.first..=r0.last)
                .map(top)
                .fold(f64::NEG_INFINITY, f64::max)
        });
        let high_top = chaotic
            .iter()
            .map(|&i| top(i))
            .fold(f64::NEG_INFINITY, f64::max);
        let ok = first_periodic.is_some() && chaotic.len() >= min_chaotic && high_top > low_top;
        (
            ok,
            format!("{} chaotic values above the threshold", chaotic.len()),
            match first_periodic {
                None => format!(
                    "no low-Kc periodic run to cross from; fresh starts: {}",
                    describe(&p.values, &r, 4)
                ),
                Some(r0) => format!(
                    "periodic up to Kc = {} (max θ {}); beyond it {} chaotic values (needed ≥ {min_chaotic}), max θ {}",
                    sig(p.values[r0.last], 3),
                    sig(low_top, 3),
                    chaotic.len(),
                    if high_top.is_finite() { sig(high_top, 3) } else { "—".into() }
                ),
            },
        )
    })
}

/// `fig8b.windows`: the periodic-window rule on the fresh ω sweep.
pub fn windows(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Result<Vec<Finding>, FigureError> {
    per_panel(ctx, "omega", |p| {
        let c = classes(&p.sweeps[0], k);
        let found: Vec<String> = periodic_windows(&c)
            .iter()
            .map(|w| {
                format!(
                    "periodic on ω ∈ [{}, {}]",
                    sig(p.values[w.first], 3),
                    sig(p.values[w.last], 3)
                )
            })
            .collect();
        (
            !found.is_empty(),
            format!("{} windows", found.len()),
            if found.is_empty() {
                format!(
                    "no periodic run between chaotic ones; fresh starts: {}",
                    describe(&p.values, &class_runs(&c), 4)
                )
            } else {
                format!(
                    "periodic windows inside chaotic ω ranges (fresh starts): {}",
                    found.join("; ")
                )
            },
        )
    })
}
