//! Evaluators for statements about trajectories: boundedness, switching
//! between the wells, and the divergence of twin trajectories (Fig. 6).

use analysis::Stepper;
use analysis::{Outcome, Rk4Options, Rk4Stepper};
use model::{FuelSlosh, Variant, ESCAPE_RADIUS};

use super::{verdict_if, Context, Finding, Verdict};
use crate::error::FigureError;
use crate::job::Quality;
use crate::ledger::Claim;
use crate::text::sig;

/// Time discarded before statistics of the long run.
const TRANSIENT: f64 = 100.0;

fn escaped_finding(v: Variant, e: &analysis::Escape<4>) -> Finding {
    Finding::of(
        v,
        Verdict::NotApplicable,
        format!("escapes at t = {}", sig(e.t, 4)),
        format!("the trajectory from the stated initial condition leaves |x| ≤ {ESCAPE_RADIUS} at t = {}", sig(e.t, 4)),
    )
}

/// `div.bounded`.
pub fn bounded(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    let t_end = ctx.long_run_time();
    Ok(Variant::ALL
        .iter()
        .map(|&v| {
            let run = ctx.long_run(v);
            match run.outcome {
                Outcome::Escaped(e) => Finding::of(
                    v,
                    Verdict::NotReproduced,
                    format!("escapes at t = {}", sig(e.t, 4)),
                    format!("from the stated initial condition |x| exceeds {ESCAPE_RADIUS} at t = {} ({})", sig(e.t, 4), e.reason),
                ),
                Outcome::Completed => {
                    let m = run.x.iter().map(|x| x.iter().map(|c| c * c).sum::<f64>().sqrt()).fold(0.0, f64::max);
                    Finding::of(
                        v,
                        Verdict::Reproduced,
                        format!("max |x| = {}", sig(m, 3)),
                        format!("bounded over t ∈ [0, {t_end}] from the stated initial condition"),
                    )
                }
            }
        })
        .collect())
}

/// Times of passage between `θ > θe/2` and `θ < −θe/2` (hysteresis, so
/// noise near 0 is not a switch), after [`TRANSIENT`].
fn switch_times(run: &analysis::Trajectory<4>, th_e: f64) -> Vec<f64> {
    let mut side = 0i8;
    let mut times = Vec::new();
    for (t, x) in run.t.iter().zip(&run.x).filter(|(t, _)| **t >= TRANSIENT) {
        let s = if x[0] > 0.5 * th_e {
            1
        } else if x[0] < -0.5 * th_e {
            -1
        } else {
            0
        };
        if s != 0 && s != side {
            if side != 0 {
                times.push(*t);
            }
            side = s;
        }
    }
    times
}

/// `fig5.butterfly`: E± stable foci, the origin a saddle, and the
/// trajectory switching between their neighbourhoods.
pub fn butterfly(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    use analysis::Kind;
    Variant::ALL
        .iter()
        .map(|&v| {
            let run = ctx.long_run(v);
            if let Outcome::Escaped(e) = run.outcome {
                return Ok(Finding::of(
                    v,
                    Verdict::NotReproduced,
                    format!("escapes at t = {}", sig(e.t, 4)),
                    "no attractor to orbit the foci: the trajectory from the stated initial condition leaves the bounded region",
                ));
            }
            let ve = ctx.equilibria_of(v)?;
            let kind = |label: &str| ve.rows.iter().find(|r| r.label == label).and_then(|r| r.classification).map(|c| c.kind);
            let Some(th_e) = ve.rows.iter().find(|r| r.label == "E+").map(|r| r.x[0]) else {
                return Ok(Finding::of(v, Verdict::NotReproduced, "no E±", "no nontrivial equilibria to orbit"));
            };
            let foci = kind("E+") == Some(Kind::StableFocus) && kind("E-") == Some(Kind::StableFocus);
            let saddle = matches!(kind("O"), Some(Kind::Saddle | Kind::SaddleFocus));
            let n = switch_times(run, th_e).len();
            let name = |k: Option<Kind>| k.map_or("—", Kind::name);
            Ok(Finding::of(
                v,
                verdict_if(foci && saddle && n >= 10),
                format!("E±: {}; O: {}; {n} switches", name(kind("E+")), name(kind("O"))),
                format!(
                    "the picture needs E± stable foci, O a saddle, and ≥ 10 passages between θ > θe/2 and θ < −θe/2 (θe = {}) in t ∈ [{TRANSIENT}, {}]",
                    sig(th_e, 4),
                    ctx.long_run_time()
                ),
            ))
        })
        .collect()
}

/// `fig4.switching`: crossings between the neighbourhoods of E+ and E-.
pub fn switching(ctx: &Context<'_>, _: &Claim) -> Result<Vec<Finding>, FigureError> {
    Variant::ALL
        .iter()
        .map(|&v| {
            let run = ctx.long_run(v);
            if let Outcome::Escaped(e) = run.outcome {
                return Ok(escaped_finding(v, &e));
            }
            let ve = ctx.equilibria_of(v)?;
            let Some(th_e) = ve.rows.iter().find(|r| r.label == "E+").map(|r| r.x[0]) else {
                return Ok(Finding::of(v, Verdict::NotReproduced, "no E±", "no nontrivial equilibria to switch between"));
            };
            let times = switch_times(run, th_e);
            let intervals: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
            let n = intervals.len().max(1) as f64;
            let mean = intervals.iter().sum::<f64>() / n;
            let cv = (intervals.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt() / mean.max(1e-300);
            let ok = times.len() >= 10 && cv > 0.2;
            Ok(Finding::of(
                v,
                verdict_if(ok),
                format!("{} switches, interval CV {}", times.len(), sig(cv, 2)),
                format!(
                    "passages between θ > θe/2 and θ < −θe/2 (θe = {}) in t ∈ [{TRANSIENT}, {}]; irregular means ≥ 10 switches with interval CV > 0.2",
                    sig(th_e, 4),
                    ctx.long_run_time()
                ),
            ))
        })
        .collect()
}

/// `fig6.divergence`: twin trajectories from the Fig. 6 initial condition.
pub fn twin_divergence(ctx: &Context<'_>, claim: &Claim) -> Result<Vec<Finding>, FigureError> {
    let (x1, _) = ctx
        .ledger
        .vector::<4>("ic.fig6_vs_stated")
        .map_err(FigureError::Ledger)?;
    let (delta, _) = ctx.ledger.scalar(&claim.id).map_err(FigureError::Ledger)?;
    let t_end = match ctx.quality {
        Quality::Quick => 300.0,
        Quality::Publication => 1000.0,
    };
    let dt = Rk4Options::default().dt;
    let steps = (t_end / dt).round() as u64;
    let bound = analysis::EscapeBound::new(ESCAPE_RADIUS);
    Ok(Variant::ALL
        .iter()
        .map(|&v| {
            let sys = FuelSlosh::new(&ctx.params, v);
            let mut a = Rk4Stepper::new(&sys, 0.0, x1, dt);
            let mut b = Rk4Stepper::new(&sys, 0.0, [x1[0] + delta, x1[1], x1[2], x1[3]], dt);
            let (mut size, mut d_max, mut t_sep) = (0.0f64, 0.0f64, None);
            for _ in 0..steps {
                if bound.step(&mut a).is_err() || bound.step(&mut b).is_err() {
                    return Finding::of(
                        v,
                        Verdict::NotApplicable,
                        format!("escapes at t = {}", sig(a.t(), 4)),
                        "the twin trajectories leave the bounded region before they can be compared",
                    );
                }
                let d = a.state().iter().zip(b.state()).map(|(p, q)| (p - q).powi(2)).sum::<f64>().sqrt();
                size = size.max(a.state().iter().map(|c| c * c).sum::<f64>().sqrt());
                d_max = d_max.max(d);
                if t_sep.is_none() && d > 0.5 * size {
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
                    "distance from δ = {} grows to half the attractor size (|x| up to {}) {}",
                    sig(delta, 1),
                    sig(size, 3),
                    if ok { "within the run".to_string() } else { format!("nowhere in t ≤ {t_end}") }
                ),
            )
        })
        .collect())
}
