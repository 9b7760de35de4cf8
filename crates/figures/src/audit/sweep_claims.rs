//! Evaluators for Figure 7: the trends of λ1 along the four parameter
//! sweeps, each value's λ1 positive, zero or negative by the significance
//! rule of the spectrum claims (above `3σ` and `10/T`), on the figure's
//! data (or a rung's spot values, or the halved window, as the knobs ask).

use std::cmp::Ordering;

use analysis::AttractorClass;
use model::Variant;

use super::context::Context;
use super::criteria::{self, class_rule, sign, Knobs};
use super::hair::{self, all_at_least, Judged, Share};
use super::spectrum_claims::class_at_table1;
use super::verdict::{verdict_if, Finding, Findings, Verdict};
use crate::compute::sweeps::{PanelResult, Point};
use crate::error::FigureError;
use crate::ledger::Claim;
use crate::text::{sig, value_pm};

/// λ1, its σ and its sign at every value of a panel (`None` where the run
/// escaped); the halved window when the knobs ask, with the window used.
pub(super) fn lambda1(
    p: &PanelResult,
    averaging: f64,
    k: &Knobs,
) -> Vec<Option<(f64, f64, Ordering)>> {
    let halved = k.halved();
    let window = if halved { averaging / 2.0 } else { averaging };
    p.points
        .iter()
        .map(|pt| match pt {
            Point::Spectrum {
                exponents,
                uncertainty,
                lambda1_half,
            } => {
                let (l, u) = if halved {
                    (lambda1_half[0], lambda1_half[1])
                } else {
                    (exponents[0], uncertainty[0])
                };
                Some((l, u, sign(l, u, window, k)))
            }
            _ => None,
        })
        .collect()
}

type Lambdas = [Option<(f64, f64, Ordering)>];

pub(super) fn sweep_panel<'p>(panels: &'p [PanelResult], field: &str) -> &'p PanelResult {
    panels
        .iter()
        .find(|p| p.panel.field == field)
        .expect("every Fig. 7 parameter is swept")
}

/// Per variant, a test on one Fig. 7 panel; a panel whose every value
/// escapes by the escape rule. At the nominal knobs the test is run again
/// with each interior value left out ([`hair::rests_on_one`]): a verdict one
/// value decides is fragile.
fn per_panel<J: Into<Judged>>(
    ctx: &Context<'_>,
    field: &str,
    k: &Knobs,
    f: impl Fn(Variant, &PanelResult, &Lambdas) -> Result<J, FigureError>,
) -> Findings {
    let t = ctx.sweep_settings().1.averaging;
    ctx.variants()
        .iter()
        .map(|&v| {
            let sweeps = ctx.lyapunov_sweeps_as(v, k)?;
            let p = sweep_panel(&sweeps, field);
            let l = lambda1(p, t, k);
            if l.iter().all(Option::is_none) {
                return Ok(criteria::all_escape(
                    v,
                    l.len(),
                    p.panel.symbol,
                    ctx.start_name(),
                ));
            }
            let j: Judged = f(v, p, &l)?.into();
            let one = if k.is_nominal() {
                hair::rests_on_one(
                    p.values.len(),
                    j.ok,
                    |i| {
                        let q = PanelResult {
                            panel: p.panel,
                            values: hair::without(&p.values, i),
                            points: hair::without(&p.points, i),
                        };
                        let lq = lambda1(&q, t, k);
                        let j: Judged = f(v, &q, &lq)?.into();
                        Ok::<bool, FigureError>(j.ok)
                    },
                    |i| format!("{} = {}", p.panel.symbol, sig(p.values[i], 3)),
                )?
            } else {
                None
            };
            let escapes = l.iter().filter(|x| x.is_none()).count();
            let reason = if escapes > 0 {
                format!("{} ({escapes} of {} values escape)", j.reason, l.len())
            } else {
                j.reason
            };
            Ok(Finding::of(v, verdict_if(j.ok), j.reproduced, reason)
                .fragile_by(j.hair)
                .fragile_by(one))
        })
        .collect()
}

/// Index and value of the largest λ1.
fn argmax(l: &Lambdas) -> Option<(usize, f64, f64)> {
    l.iter()
        .enumerate()
        .filter_map(|(i, x)| x.map(|(a, u, _)| (i, a, u)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

fn sign_at(l: &Lambdas, i: usize) -> Option<Ordering> {
    l[i].map(|(_, _, s)| s)
}

fn positive_at(l: &Lambdas, i: usize) -> bool {
    sign_at(l, i) == Some(Ordering::Greater)
}

fn fraction(l: &[Option<(f64, f64, Ordering)>], s: Ordering) -> f64 {
    l.iter().filter(|x| x.is_some_and(|x| x.2 == s)).count() as f64 / l.len().max(1) as f64
}

fn at(x: Option<(f64, f64, Ordering)>) -> String {
    x.map_or("escaped".into(), |(a, u, _)| value_pm(a, u))
}

/// `fig7a.F_onset`: not chaotic at F = 0, chaotic for some larger F.
pub fn f_onset(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    per_panel(ctx, "f", k, |_, p, l| {
        let onset = (0..l.len()).find(|&i| positive_at(l, i));
        let ok = !positive_at(l, 0) && l[0].is_some() && onset.is_some();
        Ok((
            ok,
            match onset {
                Some(i) => format!("λ1 > 0 first at F = {}", sig(p.values[i], 3)),
                None => "λ1 never positive".into(),
            },
            format!(
                "λ1(F = 0) = {}; λ1 positive at {:.0} % of the values",
                at(l[0]),
                100.0 * fraction(l, Ordering::Greater)
            ),
        ))
    })
}

/// `fig7b.zeta_collapse`: chaotic at some ζ, not at the largest ζ.
pub fn zeta_collapse(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    per_panel(ctx, "zeta", k, |_, p, l| {
        let last_pos = (0..l.len()).rev().find(|&i| positive_at(l, i));
        let end = l.len() - 1;
        let ok = last_pos.is_some_and(|i| i < end) && l[end].is_some() && !positive_at(l, end);
        Ok((
            ok,
            match last_pos {
                Some(i) => format!("λ1 > 0 up to ζ = {}", sig(p.values[i], 3)),
                None => "λ1 never positive".into(),
            },
            format!("λ1(ζ = {}) = {}", sig(p.values[end], 3), at(l[end])),
        ))
    })
}

/// `fig4.low_damping`: at Table 1 the long run is not periodic, and the
/// largest ζ of Fig. 7b settles onto a periodic orbit (λ1 negative).
pub fn low_damping(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    per_panel(ctx, "zeta", k, |v, p, l| {
        let (class, text) = class_at_table1(ctx, v, k)?;
        let unsettled = matches!(
            class,
            AttractorClass::Chaotic | AttractorClass::QuasiPeriodic
        );
        let end = l.len() - 1;
        let settles = sign_at(l, end) == Some(Ordering::Less);
        Ok((
            unsettled && settles,
            format!(
                "at Table 1 {class}; λ1(ζ = {}) = {}",
                sig(p.values[end], 3),
                at(l[end])
            ),
            format!("long run at ζ = {}: {text}", sig(ctx.params.zeta, 3)),
        ))
    })
}

/// `fig7c.Kc_rise_fall`: λ1 largest at an interior Kc, clearly below that
/// at both ends.
pub fn kc_rise_fall(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let z = class_rule(k).sigma_factor;
    per_panel(ctx, "k_c", k, |_, p, l| {
        let Some((i, m, u)) = argmax(l) else {
            return Ok((false, "no exponents".into(), String::new()));
        };
        let end = l.len() - 1;
        let below =
            |x: Option<(f64, f64, Ordering)>| x.is_none_or(|(a, ua, _)| a < m - z * (u + ua));
        let ok = positive_at(l, i) && i > 0 && i < end && below(l[0]) && below(l[end]);
        Ok((
            ok,
            format!(
                "max λ1 = {} at Kc = {}",
                value_pm(m, u),
                sig(p.values[i], 3)
            ),
            format!(
                "λ1(Kc = 0) = {}, λ1(Kc = {}) = {}",
                at(l[0]),
                sig(p.values[end], 3),
                at(l[end])
            ),
        ))
    })
}

/// `fig7c.excessive_coupling`: λ1 negative over most of the top of the
/// Kc range, where the Fig. 8c maxima are larger than at Table 1's Kc.
pub fn excessive_coupling(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let top = k.cutoff("top_share", 0.2);
    let share = k.cutoff("min_share", 0.5);
    let kc0 = ctx.params.k_c;
    per_panel(ctx, "k_c", k, |v, p, l| {
        let (lo, hi) = p.panel.range;
        let from = hi - top * (hi - lo);
        let idx: Vec<usize> = (0..l.len()).filter(|&i| p.values[i] >= from).collect();
        let negative = Share::new(
            idx.iter()
                .filter(|&&i| sign_at(l, i) == Some(Ordering::Less))
                .count(),
            idx.len(),
        );
        let neg = negative.value();
        let b = ctx
            .bifurcation(v)?
            .iter()
            .find(|b| b.name == "k_c")
            .expect("Fig. 8 sweeps Kc");
        let top_of = |pred: &dyn Fn(f64) -> bool| {
            b.values
                .iter()
                .zip(&b.sweeps[0])
                .filter(|(x, _)| pred(**x))
                .filter_map(|(_, c)| c.run.orbit.maxima_range().map(|r| r.1))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let high = top_of(&|x| x >= from);
        let step = b.values.get(1).map_or(0.0, |x1| x1 - b.values[0]);
        let at_table = top_of(&|x| (x - kc0).abs() <= step);
        // the comparison needs a bounded orbit at Table 1's Kc
        let (enough, hair) = all_at_least(&[(String::new(), negative)], share);
        let larger = at_table.is_finite() && high > at_table;
        Ok(Judged {
            ok: enough == Verdict::Reproduced && larger,
            hair: hair.filter(|_| larger),
            reproduced: format!("λ1 < 0 at {:.0} % of Kc ≥ {}", 100.0 * neg, sig(from, 3)),
            reason: format!(
                "needed ≥ {:.0} % negative; Fig. 8c (fresh) max θ there {}, at Kc = {} {}",
                100.0 * share,
                if high.is_finite() {
                    sig(high, 3)
                } else {
                    "—".into()
                },
                sig(kc0, 3),
                if at_table.is_finite() {
                    sig(at_table, 3)
                } else {
                    "—".into()
                }
            ),
        })
    })
}

/// `fig7d.omega_s_competition`: the largest λ1 away from ωs = ω and
/// ωs = ωn.
pub fn omega_s_competition(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let (w, wn) = (ctx.params.omega, ctx.params.omega_n);
    per_panel(ctx, "omega_s", k, |_, p, l| {
        let Some((i, m, u)) = argmax(l) else {
            return Ok((false, "no exponents".into(), String::new()));
        };
        // the grid step (the smallest spacing: a value may be left out)
        let step = p
            .values
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let at_peak = p.values[i];
        let away = (at_peak - w).abs() > 2.0 * step && (at_peak - wn).abs() > 2.0 * step;
        let ok = positive_at(l, i) && away;
        Ok((
            ok,
            format!("max λ1 = {} at ωs = {}", value_pm(m, u), sig(at_peak, 3)),
            format!(
                "two grid steps = {}; ωs = ω = {}, ωs = ωn = {}",
                sig(2.0 * step, 2),
                sig(w, 3),
                sig(wn, 3)
            ),
        ))
    })
}

/// `fig7.robust`: in every panel, λ1 positive at `positive_share` of the
/// values or more (periodic windows inside a chaotic range are allowed: the
/// paper itself reports them); the longest run of consecutive positive
/// values is shown beside.
pub fn robust(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let t = ctx.sweep_settings().1.averaging;
    let share = k.cutoff("positive_share", 0.5);
    ctx.variants()
        .iter()
        .map(|&v| {
            let panels = ctx.lyapunov_sweeps_as(v, k)?;
            let mut all = true;
            let (mut fractions, mut runs) = (Vec::new(), Vec::new());
            for p in panels.iter() {
                let l = lambda1(p, t, k);
                let (mut best, mut cur) = (0usize, 0usize);
                for x in &l {
                    cur = if x.is_some_and(|x| x.2 == Ordering::Greater) { cur + 1 } else { 0 };
                    best = best.max(cur);
                }
                let span = if best > 0 { (best - 1) as f64 / (l.len() - 1) as f64 } else { 0.0 };
                let frac = fraction(&l, Ordering::Greater);
                all &= frac >= share;
                fractions.push(format!("{} {:.0} %", p.panel.symbol, 100.0 * frac));
                runs.push(format!("{} {:.0} %", p.panel.symbol, 100.0 * span));
            }
            Ok(Finding::of(
                v,
                verdict_if(all),
                format!("λ1 positive at: {}", fractions.join(", ")),
                format!(
                    "needed ≥ {:.0} % in every panel; longest run of consecutive positive values, as a share of the range: {}",
                    100.0 * share,
                    runs.join(", ")
                ),
            ))
        })
        .collect()
}
