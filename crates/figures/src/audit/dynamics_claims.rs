//! Evaluators for statements about trajectories: boundedness, switching
//! between the wells, and the divergence of twin trajectories (Fig. 6).

use analysis::Stepper;
use analysis::{Outcome, Rk4Options, Rk4Stepper};
use model::{FuelSlosh, Variant, ESCAPE_RADIUS};

use super::context::Context;
use super::criteria;
use super::criteria::Knobs;
use super::verdict::{verdict_if, Finding, Findings, Verdict};
use crate::compute::basin_maps;
use crate::compute::stability;
use crate::error::FigureError;
use crate::ledger::Claim;
use crate::settings::Quality;
use crate::text::sig;

/// Time discarded before statistics of the long run.
const TRANSIENT: f64 = 100.0;

/// `div.bounded`.
pub fn bounded(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    let t_end = ctx.long_run_time();
    ctx.variants()
        .iter()
        .map(|&v| {
            let run = ctx.long_run(v);
            Ok(match run.outcome {
                Outcome::Escaped(e) if v == Variant::Printed => on_attractors(ctx, v, e.t)?,
                Outcome::Escaped(e) => {
                    let mut f = criteria::escaped(v, &e);
                    if v == Variant::DoubleWell {
                        f.reason.push_str(&double_well_context(ctx)?);
                    }
                    f
                }
                Outcome::Completed => {
                    let m = run
                        .x
                        .iter()
                        .map(|x| x.iter().map(|c| c * c).sum::<f64>().sqrt())
                        .fold(0.0, f64::max);
                    let mut f = Finding::of(
                        v,
                        Verdict::Reproduced,
                        format!("max |x| = {}", sig(m, 3)),
                        format!(
                            "bounded over t ∈ [0, {t_end}] from {} (|x| ≤ {ESCAPE_RADIUS})",
                            ctx.start_name()
                        ),
                    );
                    if v == Variant::DoubleWell {
                        f.reason.push_str(&double_well_context(ctx)?);
                        f.reason.push_str(&global_context(ctx, v)?);
                    }
                    f
                }
            })
        })
        .collect()
}

/// `div.bounded` for a variant whose stated initial condition escapes
/// (at `t`), judged on its bounded attractors at Table 1 instead (the
/// basin map's, each certified from its last section point): the claim's
/// premise is chaotic motion, so with no chaotic attractor among them it
/// is not applicable; with one, reproduced (an attractor stays inside the
/// escape bound); with none at all, not reproduced.
fn on_attractors(ctx: &Context<'_>, v: Variant, t: f64) -> Result<Finding, FigureError> {
    let classes = ctx.table1_attractors()?;
    let names: Vec<String> = classes.iter().map(stability::class_text).collect();
    let chaotic = classes
        .iter()
        .any(|c| matches!(c, analysis::CertifiedClass::Chaotic(_)));
    let (verdict, reproduced, lead) = match (classes.is_empty(), chaotic) {
        (true, _) => (
            Verdict::NotReproduced,
            "no bounded attractor".to_string(),
            format!(
                "no bounded attractor at Table 1, and the stated initial condition escapes at t = {}",
                sig(t, 4)
            ),
        ),
        (false, true) => (
            Verdict::Reproduced,
            format!("bounded chaotic attractor ({})", names.join(", ")),
            format!(
                "a certified chaotic attractor exists at Table 1 ({}) and stays bounded, although the stated initial condition lies outside its basin (it escapes at t = {})",
                names.join(", "),
                sig(t, 4)
            ),
        ),
        (false, false) => (
            Verdict::NotApplicable,
            format!("no chaotic attractor; {}", names.join(", ")),
            format!(
                "the premise, chaotic motion, is absent: the bounded attractor(s) at Table 1 are {}, none chaotic; the stated initial condition escapes at t = {}",
                names.join(", "),
                sig(t, 4)
            ),
        ),
    };
    let mut reason = lead;
    reason.push_str(&basin_context(ctx)?);
    reason.push_str(&global_context(ctx, v)?);
    Ok(Finding::of(v, verdict, reproduced, reason))
}

/// What the attractors continued in F (`tables/stability.md`) add to a
/// claim about an F sweep that the stated initial condition's fresh starts
/// fail by escaping: each bounded attractor's life in F with its certified
/// class at both ends, and whether any is chaotic there.
///
/// # Errors
/// Those of the continuation.
pub fn in_f_on_attractors(ctx: &Context<'_>, v: Variant) -> Result<String, FigureError> {
    let c = ctx.stability(v)?;
    let lives: Vec<String> = c
        .lives
        .iter()
        .filter(|l| l.peak.1.count > 0)
        .map(|l| {
            format!(
                "#{} over F ∈ [{}, {}], {} at F = {} and {} at F = {}",
                l.id,
                crate::text::num(c.f[l.born], 3),
                crate::text::num(c.f[l.last], 3),
                stability::class_text(&l.first_class),
                crate::text::num(c.f[l.born], 3),
                stability::class_text(&l.last_class),
                crate::text::num(c.f[l.last], 3)
            )
        })
        .collect();
    let chaotic = c.lives.iter().any(|l| {
        [&l.first_class, &l.last_class]
            .iter()
            .any(|k| matches!(k, analysis::CertifiedClass::Chaotic(_)))
    });
    Ok(format!(
        "; on the bounded attractors continued in F from a 4-D box of disturbances (`tables/stability.md`): {}; {}",
        if lives.is_empty() { "none".to_string() } else { lives.join("; ") },
        if chaotic {
            "one is certified chaotic at an end of its life"
        } else {
            "none is certified chaotic at either end of its life (the values between are not certified), so the claim fails on the bounded attractors too, not only from the stated initial condition"
        }
    ))
}

/// What global stability adds (`tables/stability.md`): the share of a
/// 4-D box of disturbances that settles at Table 1's F (at the nearest F of
/// the continuation), the tangency of the saddle's manifolds above which
/// the safe basin erodes, and the F above which no draw settles.
fn global_context(ctx: &Context<'_>, v: Variant) -> Result<String, FigureError> {
    let c = ctx.stability(v)?;
    let t = ctx.tangency(v)?;
    let f = ctx.params.f;
    let k = (0..c.f.len())
        .min_by(|&a, &b| (c.f[a] - f).abs().total_cmp(&(c.f[b] - f).abs()))
        .expect("at least one F");
    let settled = stability::settled(&c.full, k);
    let none_after = stability::last_settled(&c.full)
        .filter(|&j| j + 1 < c.f.len())
        .map(|j| {
            format!(
                ", and above F = {} no draw settles",
                crate::text::num(c.f[j], 3)
            )
        })
        .unwrap_or_default();
    let crossing = match t {
        Ok(t) => format!(
            "the saddle's manifolds cross above F = {}, where the safe basin begins to erode",
            crate::text::value_pm(t.coupled.p, t.error())
        ),
        Err(why) => format!("the tangency of the saddle's manifolds was not located ({why})"),
    };
    Ok(format!(
        "; of a 4-D box of disturbances (θ0, q0, φ0, ψ0 within ±{}) a share {} settles on a bounded attractor at F = {} (`tables/stability.md`); {crossing}{none_after}",
        c.settings.half_width[0],
        crate::text::value_pm(settled.value, stability::half_width(&settled)),
        crate::text::num(c.f[k], 3),
    ))
}

/// What the basin maps of the printed equations add to an escape: whether
/// a bounded attractor exists at Table 1 on the (θ0, q0) slice, and how
/// much of the stated condition's neighbourhood is safe.
fn basin_context(ctx: &Context<'_>) -> Result<String, FigureError> {
    let d = ctx.basins()?;
    let m = &d.table1;
    let safe = m.points.iter().filter(|p| p.label().is_safe()).count();
    let centre = (ctx.initial.theta0, ctx.initial.q0);
    let (near, n) = basin_maps::safe_near(d, centre, basin_maps::NEIGHBOURHOOD);
    let attractors: Vec<String> = d.classes.iter().map(|c| c.to_string()).collect();
    Ok(if m.attractors.is_empty() {
        no_attractor_text(m)
    } else {
        format!(
            "; yet the printed equations have {} bounded attractor(s) at Table 1 ({}) whose basin is {} of the (θ0, q0) slice of `tables/basins.md`{}, and {} of the {n} grid points within {} of the stated condition are safe: the stated condition lies outside the basin, so this escape does not mean no bounded motion exists",
            m.attractors.len(),
            attractors.join(", "),
            sig(safe as f64 / m.points.len() as f64, 2),
            basin_maps::undecided_text(m),
            sig(near, 2),
            basin_maps::NEIGHBOURHOOD
        )
    })
}

/// A map without attractors in words: every point escapes, or some are
/// undecided.
fn no_attractor_text(m: &analysis::BasinMap<4>) -> String {
    let undecided = basin_maps::undecided_text(m);
    if undecided.is_empty() {
        "; on the (θ0, q0) slice of `tables/basins.md` every point escapes: no bounded attractor is found at Table 1".to_string()
    } else {
        format!("; on the (θ0, q0) slice of `tables/basins.md` no bounded attractor is found at Table 1{undecided}")
    }
}

/// What the double-well basin map of `tables/basins.md` adds: whether a
/// bounded attractor exists at Table 1 on the (θ0, q0) slice, whether the
/// stated condition is in its basin, and how much of its neighbourhood is
/// safe — the reading of "negative divergence … bounded attractor" on a
/// region of initial states, not one trajectory.
fn double_well_context(ctx: &Context<'_>) -> Result<String, FigureError> {
    let d = ctx.basins()?;
    let Some(dw) = &d.double_well else {
        return Ok(String::new());
    };
    let inputs = model::Inputs {
        params: ctx.params,
        initial: ctx.initial,
    };
    let (safe, near, n) = basin_maps::double_well_safety(&inputs, dw);
    let classes: Vec<String> = dw.classes.iter().map(|c| c.to_string()).collect();
    Ok(if dw.map.attractors.is_empty() {
        no_attractor_text(&dw.map)
    } else {
        format!(
            "; the basin map of `tables/basins.md` finds {} bounded attractor(s) at Table 1 ({}) attracting {} of the (θ0, q0) slice{}; the stated condition {}, and {}",
            dw.map.attractors.len(),
            classes.join(", "),
            sig(safe, 2),
            basin_maps::undecided_text(&dw.map),
            basin_maps::double_well_stated(dw),
            basin_maps::neighbourhood_text(near, n)
        )
    })
}

/// The switching rule on the long run of `v` after [`TRANSIENT`]: `(ok,
/// text)`, or the finding that ends the evaluation (escape, no E±).
fn switching_of(
    ctx: &Context<'_>,
    v: Variant,
    k: &Knobs,
) -> Result<Result<(bool, String), Finding>, FigureError> {
    let run = ctx.long_run(v);
    if let Outcome::Escaped(e) = run.outcome {
        return Ok(Err(criteria::escaped(v, &e)));
    }
    let ve = ctx.equilibria_of(v)?;
    let Some(th_e) = ve.rows.iter().find(|r| r.label == "E+").map(|r| r.x[0]) else {
        return Ok(Err(Finding::of(
            v,
            Verdict::NotReproduced,
            "no E±",
            "no nontrivial equilibria to switch between",
        )));
    };
    let times = criteria::switch_times(&run.t, run.x.iter().map(|x| x[0]), th_e, TRANSIENT);
    let (ok, n, cv) = criteria::switching(&times, k);
    Ok(Ok((
        ok,
        format!(
            "{n} passages between θ > θe/2 and θ < −θe/2 (θe = {}) in t ∈ [{TRANSIENT}, {}], interval CV {} (needed: ≥ {} passages, CV > {})",
            sig(th_e, 4),
            ctx.long_run_time(),
            sig(cv, 2),
            k.count("min_switches", criteria::MIN_SWITCHES),
            sig(k.cutoff("switch_cv", criteria::SWITCH_CV), 2)
        ),
    )))
}

/// `fig5.butterfly`: E± stable foci, the origin a saddle, and the
/// switching rule.
pub fn butterfly(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    use analysis::Kind;
    ctx.variants()
        .iter()
        .map(|&v| {
            let (switches, text) = match switching_of(ctx, v, k)? {
                Ok(x) => x,
                Err(f) => return Ok(f),
            };
            let ve = ctx.equilibria_of(v)?;
            let kind = |label: &str| {
                ve.rows
                    .iter()
                    .find(|r| r.label == label)
                    .and_then(|r| r.classification)
                    .map(|c| c.kind)
            };
            let foci =
                kind("E+") == Some(Kind::StableFocus) && kind("E-") == Some(Kind::StableFocus);
            let saddle = matches!(kind("O"), Some(Kind::Saddle | Kind::SaddleFocus));
            let name = |k: Option<Kind>| k.map_or("—", Kind::name);
            Ok(Finding::of(
                v,
                verdict_if(foci && saddle && switches),
                format!(
                    "E±: {}; O: {}; switching {}",
                    name(kind("E+")),
                    name(kind("O")),
                    if switches { "yes" } else { "no" }
                ),
                text,
            ))
        })
        .collect()
}

/// `fig4.switching`: the switching rule.
pub fn switching(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    ctx.variants()
        .iter()
        .map(|&v| {
            Ok(match switching_of(ctx, v, k)? {
                Ok((ok, text)) => Finding::of(
                    v,
                    verdict_if(ok),
                    if ok {
                        "irregular switching"
                    } else {
                        "no irregular switching"
                    },
                    text,
                ),
                Err(f) => f,
            })
        })
        .collect()
}

/// `fig6.divergence`: twin trajectories from the Fig. 6 initial condition
/// ([`Context::fig6_start`]).
pub fn twin_divergence(ctx: &Context<'_>, claim: &Claim, k: &Knobs) -> Findings {
    let x1 = ctx.fig6_start()?;
    let (delta, _) = ctx.ledger.scalar(&claim.id)?;
    let t_end = match ctx.quality {
        Quality::Quick => 300.0,
        Quality::Publication => 1000.0,
    };
    let dt = Rk4Options::default().dt;
    let steps = (t_end / dt).round() as u64;
    let bound = analysis::EscapeBound::new(ESCAPE_RADIUS);
    let separation = k.cutoff("separation", 0.5);
    Ok(ctx
        .variants()
        .iter()
        .map(|&v| {
            let sys = FuelSlosh::new(&ctx.params, v);
            let mut a = Rk4Stepper::new(&sys, 0.0, x1, dt);
            let mut b = Rk4Stepper::new(&sys, 0.0, [x1[0] + delta, x1[1], x1[2], x1[3]], dt);
            let (mut size, mut d_max, mut t_sep) = (0.0f64, 0.0f64, None);
            for _ in 0..steps {
                if bound.step(&mut a).is_err() || bound.step(&mut b).is_err() {
                    return criteria::escaped_at(v, a.t());
                }
                let d = a
                    .state()
                    .iter()
                    .zip(b.state())
                    .map(|(p, q)| (p - q).powi(2))
                    .sum::<f64>()
                    .sqrt();
                size = size.max(a.state().iter().map(|c| c * c).sum::<f64>().sqrt());
                d_max = d_max.max(d);
                if t_sep.is_none() && d > separation * size {
                    t_sep = Some(a.t());
                }
            }
            let ok = t_sep.is_some();
            Finding::of(
                v,
                verdict_if(ok),
                match t_sep {
                    Some(t) => format!("separated at t = {}", sig(t, 3)),
                    None => format!("max distance {}", sig(d_max, 3)),
                },
                format!(
                    "distance from δ = {} grows to {} × the attractor size (|x| up to {}) {}",
                    sig(delta, 1),
                    sig(separation, 2),
                    sig(size, 3),
                    if ok {
                        "within the run".to_string()
                    } else {
                        format!("nowhere in t ≤ {t_end}")
                    }
                ),
            )
        })
        .collect())
}
