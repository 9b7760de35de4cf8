//! Evaluators for the bifurcation discussion (Figure 8): each claim is a
//! test on the per-value classes of Figure 8's own data (escaped,
//! periodic n, quasi-periodic, chaotic, undecided — λ1 and the 0-1 test
//! on the same window as the maxima), or, for the statements about how
//! orbits lose stability (period doubling, cascades, the low-coupling
//! cycle), on the continued periodic-orbit branches of the `branches`
//! figure ([`crate::branches`]): Floquet multipliers, located folds,
//! doublings and Neimark–Sacker points, cascades followed by branch
//! switching. The orbit diagram's section periods are quoted beside them.

use analysis::{AttractorClass, LabelRun};

use super::context::Context;
use super::criteria::Knobs;
use super::criteria::{class_runs, periodic_windows};
use super::diagram_runs::{
    classes, describe, one_value_decides, onset_on_panel, panel, per_panel, runs,
};
use super::hair::Judged;
use super::verdict::{verdict_if, Finding, Findings, Verdict};
use crate::compute::branches::UNIT_MARGIN;
use crate::compute::branches::{course_text, doubling_chains, PanelBranches, SeedSource};
use crate::compute::diagrams::{Panel, PANELS};
use crate::error::FigureError;
use crate::ledger::Claim;
use crate::text::sig;

const KINDS: [&str; 3] = ["fresh", "forward", "backward"];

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

/// `fig8.small_periodic`: the first value of each fresh sweep is periodic
/// of period 1 in at least `min_panels` panels.
pub fn small_periodic(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let needed = k.count("min_panels", 3);
    ctx.variants()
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

/// The stability-losing doubling chains of a panel's cascades (the
/// symmetric twins' identical chains once): `(first period, values)`.
fn panel_chains(pb: &PanelBranches, margin: f64) -> Vec<(usize, Vec<f64>)> {
    let mut out: Vec<(usize, Vec<f64>)> = Vec::new();
    for c in &pb.cascades {
        for ch in doubling_chains(&c.judged(margin)) {
            let same = |o: &(usize, Vec<f64>)| {
                o.0 == ch.0
                    && o.1.len() == ch.1.len()
                    && o.1.iter().zip(&ch.1).all(|(a, b)| (a - b).abs() <= 1e-6)
            };
            if !out.iter().any(same) {
                out.push(ch);
            }
        }
    }
    out
}

/// "2 → 4 → 8 at F = 0.0762, 0.0774".
fn chain_text(sym: &str, (k0, ps): &(usize, Vec<f64>)) -> String {
    let periods: Vec<String> = (0..=ps.len()).map(|i| (k0 << i).to_string()).collect();
    format!(
        "{} at {sym} = {}",
        periods.join(" → "),
        ps.iter().map(|p| sig(*p, 4)).collect::<Vec<_>>().join(", ")
    )
}

/// Every located doubling of a panel's cascades that is *not* a loss of
/// stability (of an orbit already unstable), as text.
fn saddle_doublings(pb: &PanelBranches, margin: f64, sym: &str) -> Vec<String> {
    let mut seen: Vec<(usize, f64)> = Vec::new();
    for c in &pb.cascades {
        for (k, p, loses) in c.judged(margin) {
            if !loses
                && !seen
                    .iter()
                    .any(|(k2, p2)| *k2 == k && (p - p2).abs() <= 1e-6)
            {
                seen.push((k, p));
            }
        }
    }
    seen.iter()
        .map(|(k, p)| format!("{k} → {} at {sym} = {}", 2 * k, sig(*p, 4)))
        .collect()
}

/// The course of the period-1 orbit from the stated initial condition
/// (else the first seed), as text.
fn period1_text(pb: &PanelBranches) -> String {
    let sym = pb.symbol_unit().0;
    pb.period1_course(Some(SeedSource::Initial))
        .or_else(|| pb.period1_course(None))
        .map_or_else(
            || "no period-1 orbit found at the seed value".to_string(),
            |c| course_text(&c, sym),
        )
}

/// The orbit diagram's `p → 2p → 4p` label sequences of a panel, as text.
fn label_doublings_text(p: &Panel) -> String {
    let sym = model::field(p.name).map_or(p.name, |f| f.symbol);
    let found = panel_doublings(p);
    if found.is_empty() {
        "none".into()
    } else {
        found
            .iter()
            .map(|(kind, base, a, b)| {
                format!(
                    "{base} → {} → {} over {sym} ∈ [{}, {}] ({kind})",
                    2 * base,
                    4 * base,
                    sig(*a, 3),
                    sig(*b, 3)
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// `fig8a.period_doubling`: on the continued F branches, a chain of at
/// least `min_doublings` stability-losing doublings from period 1 whose
/// first doubling lies within `onset_window` of the printed F.
pub fn period_doubling(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let (onset_f, _) = ctx.ledger.scalar(&claim.id)?;
    let window = k.cutoff("onset_window", 0.05);
    let margin = k.cutoff("unit_margin", UNIT_MARGIN);
    let min = k.count("min_doublings", 2).max(1);
    ctx.variants()
        .iter()
        .map(|&v| {
            let pb = ctx
                .branches(v)?
                .panel("f")
                .expect("the F panel is continued");
            // on a rung of the convergence ladder, the values it locates
            let chains = panel_chains(pb, margin)
                .into_iter()
                .map(|(k0, ps)| {
                    let ps = ps
                        .iter()
                        .map(|&p| ctx.located(v, "f", p, k))
                        .collect::<Result<Vec<_>, _>>()?;
                    Ok((k0, ps))
                })
                .collect::<Result<Vec<_>, FigureError>>()?;
            let hit = chains.iter().find(|(k0, ps)| {
                *k0 == 1 && ps.len() >= min && (ps[0] - onset_f).abs() <= window
            });
            let listed = if chains.is_empty() {
                "none".to_string()
            } else {
                chains
                    .iter()
                    .map(|c| chain_text("F", c))
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            let saddles = saddle_doublings(pb, margin, "F");
            let labels = label_doublings_text(panel(ctx.bifurcation(v)?, "f"));
            Ok(Finding::of(
                v,
                verdict_if(hit.is_some()),
                match hit {
                    Some(c) => format!("cascade {}", chain_text("F", c)),
                    None => "no cascade from period 1 near the reported onset".to_string(),
                },
                format!(
                    "{}; stability-losing doubling chains: {listed}{}; needed: ≥ {min} successive doublings from period 1, each a loss of stability (other multipliers |μ| ≤ 1 − {}), the first within ±{} of F = {}; orbit-diagram labels: {labels}",
                    period1_text(pb),
                    if saddles.is_empty() {
                        String::new()
                    } else {
                        format!(" (doublings of unstable orbits: {})", saddles.join(", "))
                    },
                    sig(margin, 2),
                    sig(window, 2),
                    sig(onset_f, 2)
                ),
            ))
        })
        .collect()
}

/// `concl.period_doubling`: on the continued branches of Figure 8's four
/// panels, a chain of at least `min_doublings` stability-losing doublings
/// (any first period).
pub fn cascades(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let margin = k.cutoff("unit_margin", UNIT_MARGIN);
    let min = k.count("min_doublings", 2).max(1);
    ctx.variants()
        .iter()
        .map(|&v| {
            let b = ctx.branches(v)?;
            let mut found = Vec::new();
            let mut parts = Vec::new();
            for pb in &b.panels {
                let sym = pb.symbol_unit().0;
                let chains = panel_chains(pb, margin);
                found.extend(
                    chains
                        .iter()
                        .filter(|c| c.1.len() >= min)
                        .map(|c| chain_text(sym, c)),
                );
                let listed = chains
                    .iter()
                    .map(|c| chain_text(sym, c))
                    .collect::<Vec<_>>()
                    .join("; ");
                let saddles = saddle_doublings(pb, margin, sym);
                parts.push(format!(
                    "{sym}: {} stability-losing chain(s){}{}",
                    chains.len(),
                    if chains.is_empty() {
                        String::new()
                    } else {
                        format!(" ({listed})")
                    },
                    if saddles.is_empty() {
                        String::new()
                    } else {
                        format!(", doublings of unstable orbits {}", saddles.join(", "))
                    }
                ));
            }
            let labels: Vec<String> = ctx
                .bifurcation(v)?
                .iter()
                .filter(|p| p.name == "f" || p.name == "k_c")
                .map(|p| {
                    let sym = model::field(p.name).map_or(p.name, |f| f.symbol);
                    format!("{sym}: {}", label_doublings_text(p))
                })
                .collect();
            Ok(Finding::of(
                v,
                verdict_if(!found.is_empty()),
                if found.is_empty() {
                    "no doubling cascade on the continued branches".to_string()
                } else {
                    format!("cascade {}", found.join("; "))
                },
                format!(
                    "continued branches of Fig. 8a–d, cascades followed to period {}: {}; needed: ≥ {min} successive doublings, each a loss of stability (other multipliers |μ| ≤ 1 − {}); orbit-diagram labels: {}",
                    crate::settings::branches::settings(ctx.quality).max_period,
                    parts.join("; "),
                    sig(margin, 2),
                    labels.join("; ")
                ),
            ))
        })
        .collect()
}

/// `fig8a.dense_cloud`: a chaotic onset on the fresh F sweep
/// ([`onset_on_panel`]).
pub fn dense_cloud(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    onset_on_panel(ctx, k, "f")
}

/// `fig8c.low_Kc_cycle`: on the continued Kc branches, the period-1 orbit
/// reached from the stated initial condition at the lowest seeded Kc is
/// stable (every `|μ| ≤ 1 − unit_margin`) and stays stable over at least
/// `min_stable_share` of the Kc range.
pub fn low_kc_cycle(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let margin = k.cutoff("unit_margin", UNIT_MARGIN);
    let share = k.cutoff("min_stable_share", 0.05);
    ctx.variants()
        .iter()
        .map(|&v| {
            let pb = ctx
                .branches(v)?
                .panel("k_c")
                .expect("the Kc panel is continued");
            let width = pb.range.1 - pb.range.0;
            let others: Vec<String> = pb
                .seeds
                .iter()
                .filter(|s| s.source != SeedSource::Initial)
                .map(|s| {
                    format!(
                        "from {}: {}stable",
                        s.source.describe(),
                        if s.orbit.stable { "" } else { "un" }
                    )
                })
                .collect();
            let Some(c) = pb.period1_course(Some(SeedSource::Initial)) else {
                return Ok(Finding::of(
                    v,
                    Verdict::NotReproduced,
                    format!("no cycle from {}", ctx.start_name()),
                    format!(
                        "no period-1 orbit reached from {} at Kc = {} ({}); other period-1 orbits there: {}",
                        ctx.start_name(),
                        sig(pb.seeds.first().map_or(pb.range.0 + pb.grid_step, |s| s.value), 3),
                        pb.seed_failures.join("; "),
                        if others.is_empty() { "none".into() } else { others.join(", ") }
                    ),
                ));
            };
            let seed = pb
                .seeds
                .iter()
                .find(|s| s.source == SeedSource::Initial)
                .expect("the course has its seed");
            let top = seed.orbit.multipliers.first().map_or(f64::NAN, |z| z.abs());
            let theta_max = pb
                .seed_curves(SeedSource::Initial)
                .first()
                .and_then(|cv| cv.maxima.first())
                .and_then(|m| m.first().copied());
            let stable = top <= 1.0 - margin;
            // on a rung of the convergence ladder, the value it locates
            let end = match &c.lost {
                Some(l) => ctx.located(v, "k_c", l.p, k)?,
                None => c.p_max,
            };
            let span = end - c.seed_value;
            let ok = stable && span >= share * width;
            let what = format!(
                "a period-1 orbit locked to the forcing (period 2π/ω = {} s), max θ {} rad, largest |μ| {}",
                sig(seed.orbit.grid.period, 4),
                theta_max.map_or("—".into(), |t| sig(t, 3)),
                sig(top, 3)
            );
            Ok(Finding::of(
                v,
                verdict_if(ok),
                match (&c.lost, stable) {
                    (_, false) => format!(
                        "the low-Kc period-1 orbit is unstable (|μ| = {})",
                        sig(top, 3)
                    ),
                    (Some(l), true) => format!(
                        "stable period-1 orbit up to Kc = {} ({})",
                        sig(l.p, 4),
                        l.kind.map_or("not located", |k| k.name())
                    ),
                    (None, true) => format!(
                        "stable period-1 orbit on the whole branch (to Kc = {})",
                        sig(c.p_max, 3)
                    ),
                },
                format!(
                    "{what}; {}; needed: stable at the seed (|μ| ≤ 1 − {}) and over ≥ {} of the Kc range ({} here, {} needed)",
                    course_text(&c, "Kc"),
                    sig(margin, 2),
                    sig(share, 2),
                    sig(span.max(0.0), 3),
                    sig(share * width, 3)
                ),
            ))
        })
        .collect()
}

/// `fig8c.high_Kc_chaos`: beyond the low-Kc periodic run, at least
/// `min_chaotic` chaotic values whose maxima reach higher than on the
/// periodic run.
pub fn high_kc_chaos(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let min_chaotic = k.count("min_chaotic", 3);
    per_panel(ctx, "k_c", |p| {
        let fresh = &p.sweeps[0];
        let c = classes(fresh, k);
        let r = class_runs(&c);
        let top = |i: usize| {
            fresh[i]
                .run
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
pub fn windows(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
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
        let ok = !found.is_empty();
        Judged {
            ok,
            hair: one_value_decides(k, &p.values, "ω", &c, ok, |c| {
                !periodic_windows(c).is_empty()
            }),
            reproduced: format!("{} windows", found.len()),
            reason: if found.is_empty() {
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
        }
    })
}
