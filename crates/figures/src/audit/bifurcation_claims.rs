//! Evaluators for the bifurcation discussion (Figure 8): each claim is a
//! test on the per-value labels (escaped, period n, aperiodic) of the
//! stroboscopic section, from fresh starts and forward/backward
//! continuation.

use analysis::{label_runs, ClassifiedOrbit, LabelRun, OrbitLabel};
use model::Variant;

use super::{verdict_if, Context, Finding};
use crate::error::FigureError;
use crate::fig8_bifurcation::{Panel, PANELS};
use crate::ledger::Claim;
use crate::text::sig;

/// Index of a swept parameter in [`PANELS`].
fn panel<'p>(panels: &'p [Panel], name: &str) -> &'p Panel {
    panels
        .iter()
        .find(|p| p.name == name)
        .expect("every Fig. 8 parameter is swept")
}

const KINDS: [&str; 3] = ["fresh", "forward", "backward"];

fn runs(orbits: &[ClassifiedOrbit<4>]) -> Vec<LabelRun> {
    label_runs(orbits.iter().map(|o| &o.orbit.label))
}

/// "period n", "escaped" or the label's name.
pub(super) fn label_text(l: &OrbitLabel) -> String {
    match l {
        OrbitLabel::Periodic { period } => format!("period {period}"),
        OrbitLabel::Escaped => "escaped".into(),
        other => other.name().to_string(),
    }
}

/// "period 1 on [0, 0.08]; aperiodic on [0.09, 1]" (at most `max` runs).
fn describe(values: &[f64], runs: &[LabelRun], max: usize) -> String {
    let mut parts: Vec<String> = runs
        .iter()
        .take(max)
        .map(|r| {
            format!(
                "{} on [{}, {}]",
                label_text(&r.label),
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

/// Runs `p → 2p → 4p` of consecutive periodic labels: `(p, first value of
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

fn is_aperiodic(l: &OrbitLabel) -> bool {
    matches!(l, OrbitLabel::Aperiodic)
}

/// `fig8.small_periodic`: the first value of each fresh sweep is period 1.
pub fn small_periodic(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            let panels = ctx.bifurcation(v)?;
            let firsts: Vec<(String, OrbitLabel)> = PANELS
                .iter()
                .map(|(name, _, _)| {
                    let p = panel(panels, name);
                    let sym = model::field(name).map_or(*name, |f| f.symbol);
                    (
                        format!("{sym} = {}", sig(p.values[0], 3)),
                        p.sweeps[0][0].orbit.label,
                    )
                })
                .collect();
            let n = firsts.iter().filter(|(_, l)| l.period() == Some(1)).count();
            Ok(Finding::of(
                v,
                verdict_if(n >= 3),
                format!("{n} of 4 panels period 1 at their smallest value"),
                format!(
                    "fresh starts at the smallest swept value: {} (\"typically\": at least 3 of 4)",
                    firsts
                        .iter()
                        .map(|(a, l)| format!("{a}: {}", label_text(l)))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ))
        })
        .collect()
}

/// `fig8a.period_doubling`: a 1 → 2 → 4 sequence beginning near the
/// reported F in any sweep kind.
pub fn period_doubling(ctx: &Context<'_>, claim: &Claim) -> Result<Vec<Finding>, FigureError> {
    let (onset, _) = ctx.ledger.scalar(&claim.id).map_err(FigureError::Ledger)?;
    let window = 0.05;
    Variant::ALL
        .iter()
        .map(|&v| {
            let p = panel(ctx.bifurcation(v)?, "f");
            let mut found = Vec::new();
            for (k, sweep) in p.sweeps.iter().enumerate() {
                for (base, a, b) in doublings(&p.values, &runs(sweep)) {
                    found.push((KINDS[k], base, a, b));
                }
            }
            let hit = found.iter().find(|(_, base, a, _)| *base == 1 && (a - onset).abs() <= window);
            let list = if found.is_empty() {
                "no p → 2p → 4p sequence of periods in any sweep kind".to_string()
            } else {
                found
                    .iter()
                    .map(|(k, base, a, b)| format!("{base} → {} → {} over F ∈ [{}, {}] ({k})", 2 * base, 4 * base, sig(*a, 3), sig(*b, 3)))
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            let fresh = describe(&p.values, &runs(&p.sweeps[0]), 4);
            Ok(Finding::of(
                v,
                verdict_if(hit.is_some()),
                match hit {
                    Some((k, _, a, _)) => format!("1 → 2 → 4 from F = {} ({k})", sig(*a, 3)),
                    None => "no 1 → 2 → 4 near the reported onset".to_string(),
                },
                format!(
                    "stroboscopic periods over {} values of F ∈ [0, 1]: {list}; needed: 1 → 2 → 4 with onset within ±{window} of {}; fresh: {fresh}",
                    p.values.len(),
                    sig(onset, 2)
                ),
            ))
        })
        .collect()
}

/// `fig8a.dense_cloud`: a periodic run followed directly by a long
/// aperiodic run in the fresh F sweep.
pub fn dense_cloud(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            let p = panel(ctx.bifurcation(v)?, "f");
            let r = runs(&p.sweeps[0]);
            let min_len = 3.max(p.values.len() / 20);
            let t = r.windows(2).find(|w| w[0].label.period().is_some() && is_aperiodic(&w[1].label) && w[1].last - w[1].first + 1 >= min_len);
            Ok(Finding::of(
                v,
                verdict_if(t.is_some()),
                match t {
                    Some(w) => format!("periodic to F = {}, aperiodic from {}", sig(p.values[w[0].last], 3), sig(p.values[w[1].first], 3)),
                    None => "no periodic-to-aperiodic transition".into(),
                },
                format!("fresh starts: {} (an aperiodic run of ≥ {min_len} values must follow a periodic one)", describe(&p.values, &r, 5)),
            ))
        })
        .collect()
}

/// `fig8c.low_Kc_cycle`: the fresh Kc sweep starts with a periodic run.
pub fn low_kc_cycle(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            let p = panel(ctx.bifurcation(v)?, "k_c");
            let per_kind: Vec<String> = p
                .sweeps
                .iter()
                .enumerate()
                .map(|(k, s)| {
                    let r = runs(s);
                    format!(
                        "{}: {}",
                        KINDS[k],
                        r.first()
                            .map_or("—".into(), |r0| describe(&p.values, &[*r0], 1))
                    )
                })
                .collect();
            let r = runs(&p.sweeps[0]);
            let ok = r
                .first()
                .is_some_and(|r0| r0.label.period().is_some() && r0.last > r0.first);
            Ok(Finding::of(
                v,
                verdict_if(ok),
                r.first()
                    .map_or("—".into(), |r0| describe(&p.values, &[*r0], 1)),
                format!(
                    "first label run of each sweep from Kc = 0: {}",
                    per_kind.join("; ")
                ),
            ))
        })
        .collect()
}

/// `fig8c.high_Kc_chaos`: beyond the low-Kc periodic run, aperiodic values
/// whose maxima reach higher than on the periodic run.
pub fn high_kc_chaos(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            let p = panel(ctx.bifurcation(v)?, "k_c");
            let fresh = &p.sweeps[0];
            let r = runs(fresh);
            let top = |i: usize| fresh[i].orbit.maxima_range().map_or(f64::NEG_INFINITY, |(_, hi)| hi);
            let first_periodic = r.first().filter(|r0| r0.label.period().is_some());
            let cut = first_periodic.map_or(0, |r0| r0.last + 1);
            let aperiodic: Vec<usize> = (cut..fresh.len()).filter(|&i| is_aperiodic(&fresh[i].orbit.label)).collect();
            let low_top = first_periodic.map_or(f64::NEG_INFINITY, |r0| (r0.first..=r0.last).map(top).fold(f64::NEG_INFINITY, f64::max));
            let high_top = aperiodic.iter().map(|&i| top(i)).fold(f64::NEG_INFINITY, f64::max);
            let ok = first_periodic.is_some() && aperiodic.len() >= 3 && high_top > low_top;
            Ok(Finding::of(
                v,
                verdict_if(ok),
                format!("{} aperiodic values above the threshold", aperiodic.len()),
                match first_periodic {
                    None => format!("no low-Kc periodic run to cross from; fresh starts: {}", describe(&p.values, &r, 4)),
                    Some(r0) => format!(
                        "periodic up to Kc = {} (max θ {}); beyond it {} aperiodic values, max θ {}",
                        sig(p.values[r0.last], 3),
                        sig(low_top, 3),
                        aperiodic.len(),
                        if high_top.is_finite() { sig(high_top, 3) } else { "—".into() }
                    ),
                },
            ))
        })
        .collect()
}

/// `fig8b.windows`: periodic runs in the fresh ω sweep with aperiodic runs
/// on both sides.
pub fn windows(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            let p = panel(ctx.bifurcation(v)?, "omega");
            let r = runs(&p.sweeps[0]);
            let found: Vec<String> = r
                .windows(3)
                .filter(|w| {
                    is_aperiodic(&w[0].label)
                        && w[1].label.period().is_some()
                        && is_aperiodic(&w[2].label)
                })
                .map(|w| {
                    format!(
                        "{} on ω ∈ [{}, {}]",
                        label_text(&w[1].label),
                        sig(p.values[w[1].first], 3),
                        sig(p.values[w[1].last], 3)
                    )
                })
                .collect();
            Ok(Finding::of(
                v,
                verdict_if(!found.is_empty()),
                format!("{} windows", found.len()),
                if found.is_empty() {
                    format!(
                        "no periodic run between aperiodic ones; fresh starts: {}",
                        describe(&p.values, &r, 4)
                    )
                } else {
                    format!(
                        "periodic windows inside aperiodic ω ranges (fresh starts): {}",
                        found.join("; ")
                    )
                },
            ))
        })
        .collect()
}

/// Whether a Fig. 8 label is aperiodic (for agreement with λ1 > 0).
pub(super) fn aperiodic_labels(p: &Panel) -> Vec<bool> {
    p.sweeps[0].iter().map(|o| is_aperiodic(&o.orbit.label)).collect()
}
