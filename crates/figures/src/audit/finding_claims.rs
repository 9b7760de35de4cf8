//! Evaluators for the rows the first ledger lacked: the paper's inference
//! that a negative divergence keeps the motion bounded, its general
//! Figure 8 statement read on the slosh-damping panel (Fig. 8d), and the
//! findings of this reproduction a reader needs beside the paper's claims
//! (ledger kind `finding`): the F above which the stated initial condition
//! escapes, the bounded attractor the printed equations have at Table 1,
//! and whether any reading oscillates unforced.

use analysis::{rk4, EscapeBound, Outcome, Rk4Options};
use model::{FuelSlosh, Params, Variant, ESCAPE_RADIUS};

use super::context::Context;
use super::criteria::Knobs;
use super::diagram_runs::{onset_on_panel, panel};
use super::on_attractor::bounded_certified;
use super::verdict::{verdict_if, Finding, Findings, Verdict};
use crate::compute::stability;
use crate::error::FigureError;
use crate::ledger::Claim;
use crate::text::sig;

/// `div.implies_bounded`: the inference "∇·f < 0, so the motion stays
/// bounded", tested per reading: a reading with ∇·f < 0 whose run from the
/// stated initial condition escapes is a counterexample (not reproduced);
/// one whose run stays bounded is consistent with it (reproduced).
pub fn implies_bounded(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    ctx.variants()
        .iter()
        .map(|&v| {
            let div = FuelSlosh::new(&ctx.params, v).divergence();
            let run = ctx.long_run(v);
            let d = format!("∇·f = {} < 0 at every state", sig(div, 2));
            Ok(match (div < 0.0, run.outcome) {
                (false, _) => Finding::of(
                    v,
                    Verdict::NotApplicable,
                    format!("∇·f = {}", sig(div, 2)),
                    "the premise, a negative divergence, is absent",
                ),
                (true, Outcome::Escaped(e)) => {
                    // the basin map only adds to the counterexample: where it
                    // cannot be computed the reason says so (Ctrl-C stops)
                    let escaped = match ctx.basins() {
                        Ok(b) => {
                            let m = &b.table1;
                            let n = m
                                .points
                                .iter()
                                .filter(|p| p.label() == analysis::BasinLabel::Escaped)
                                .count();
                            format!(
                                ", and {} of the (θ0, q0) slice of `tables/basins.md` escapes",
                                sig(n as f64 / m.points.len().max(1) as f64, 2)
                            )
                        }
                        Err(FigureError::Cancelled) => return Err(FigureError::Cancelled),
                        Err(e) => format!(" (the basin map, which would show how much of the slice escapes, failed: {e})"),
                    };
                    Finding::of(
                        v,
                        Verdict::NotReproduced,
                        format!("{d}; escapes at t = {}", sig(e.t, 4)),
                        format!(
                            "a counterexample: {d}, yet the run from the stated initial condition leaves |x| ≤ {ESCAPE_RADIUS} at t = {}{escaped}; a negative divergence shrinks phase-space volumes, it does not keep trajectories bounded",
                            sig(e.t, 4)
                        ),
                    )
                }
                (true, Outcome::Completed) => Finding::of(
                    v,
                    Verdict::Reproduced,
                    format!("{d}; bounded"),
                    format!(
                        "consistent: {d} and the run from the stated initial condition stays bounded to t = {}; the bound comes from the stiffening cubic −αθ³ of this reading, not from the divergence",
                        sig(ctx.long_run_time(), 3)
                    ),
                ),
            })
        })
        .collect()
}

/// `fig8d.cs_onset`: the onset rule of `fig8a.dense_cloud` on the fresh
/// slosh-damping sweep.
pub fn cs_onset(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    onset_on_panel(ctx, k, "c_s")
}

/// `finding.escape_threshold`: on Figure 8a's fresh F sweep from the
/// stated initial condition, the first value that escapes. Holds
/// (reproduced) if it lies below Table 1's F, so that the stated run at
/// Table 1 escapes because F is beyond it.
pub fn escape_threshold(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    let f0 = ctx.params.f;
    ctx.variants()
        .iter()
        .map(|&v| {
            let p = panel(ctx.bifurcation(v)?, "f");
            let fresh = &p.sweeps[0];
            let escapes = |i: usize| fresh[i].run.orbit.escape.is_some();
            let Some(first) = (0..fresh.len()).find(|&i| escapes(i)) else {
                return Ok(Finding::of(
                    v,
                    Verdict::NotReproduced,
                    "no escape",
                    format!(
                        "none of the {} fresh starts on F ∈ [{}, {}] escapes",
                        fresh.len(),
                        sig(p.values[0], 2),
                        sig(p.values[p.values.len() - 1], 2)
                    ),
                ));
            };
            let above = (first..fresh.len()).filter(|&i| escapes(i)).count();
            let share = above as f64 / (fresh.len() - first) as f64;
            let lower = if first == 0 {
                "below the first value".to_string()
            } else {
                format!("in ({}, {}]", sig(p.values[first - 1], 3), sig(p.values[first], 3))
            };
            let at = p.values[first];
            Ok(Finding::of(
                v,
                verdict_if(at <= f0),
                format!("first escape at F = {}", sig(at, 3)),
                format!(
                    "the fresh starts from the stated initial condition (Fig. 8a, {} values) stay bounded up to the first escape {lower}, the grid's resolution; above it {} of the values escape; Table 1's F = {} is {} it",
                    fresh.len(),
                    sig(share, 2),
                    sig(f0, 2),
                    if at <= f0 { "beyond" } else { "below" }
                ),
            ))
        })
        .collect()
}

/// `finding.bounded_attractor`: where the stated initial condition
/// escapes at Table 1, a bounded attractor certified on the Table 1 basin
/// map (the printed equations'); not applicable where it stays bounded.
pub fn bounded_attractor(ctx: &Context<'_>, _: &Claim, _k: &Knobs) -> Findings {
    ctx.variants()
        .iter()
        .map(|&v| {
            let Some(e) = ctx.long_run(v).outcome.escape() else {
                return Ok(Finding::of(
                    v,
                    Verdict::NotApplicable,
                    "stated run bounded",
                    "the run from the stated initial condition stays bounded: it reaches its attractor",
                ));
            };
            if v != Variant::Printed {
                return Ok(Finding::of(
                    v,
                    Verdict::NotCheckable,
                    format!("escapes at t = {}", sig(e.t, 4)),
                    "no basin map of this reading at Table 1",
                ));
            }
            let map = &ctx.basins()?.table1;
            let classes = ctx.table1_attractors()?;
            let bounded: Vec<String> = classes
                .iter()
                .filter(|c| bounded_certified(c))
                .map(stability::class_text)
                .collect();
            let safe = map.points.iter().filter(|p| p.label().is_safe()).count();
            Ok(Finding::of(
                v,
                verdict_if(!bounded.is_empty()),
                if bounded.is_empty() {
                    "none certified".to_string()
                } else {
                    bounded.join(", ")
                },
                format!(
                    "the stated initial condition escapes at t = {}, yet the (θ0, q0) slice of `tables/basins.md` holds {} attractor(s) ({}), certified: {}; their basins are {} of the slice",
                    sig(e.t, 4),
                    classes.len(),
                    classes.iter().map(stability::class_text).collect::<Vec<_>>().join(", "),
                    bounded.len(),
                    sig(safe as f64 / map.points.len().max(1) as f64, 2)
                ),
            ))
        })
        .collect()
}

/// How long the unforced run of `finding.self_excited` lasts, and the
/// window at its end over which the oscillation is measured (s).
const UNFORCED_RUN: f64 = 2000.0;
const UNFORCED_WINDOW: f64 = 200.0;

/// `finding.self_excited`: with the forcing off (F = 0), the run from the
/// stated initial condition still oscillates after [`UNFORCED_RUN`]: its
/// θ varies by more than `amplitude` over the last [`UNFORCED_WINDOW`].
pub fn self_excited(ctx: &Context<'_>, _: &Claim, k: &Knobs) -> Findings {
    let amplitude = k.cutoff("amplitude", 1e-3);
    let unforced = Params {
        f: 0.0,
        ..ctx.params
    };
    let opts = Rk4Options {
        dt: crate::settings::audit::DT,
        duration: UNFORCED_RUN,
        sample_dt: 5.0 * crate::settings::audit::DT,
        escape: EscapeBound::new(ESCAPE_RADIUS),
    };
    ctx.variants()
        .iter()
        .map(|&v| {
            let run = rk4(
                &FuelSlosh::new(&unforced, v),
                0.0,
                ctx.initial.to_array(),
                &opts,
            )
            .expect("valid fixed options");
            if let Outcome::Escaped(e) = run.outcome {
                return Ok(Finding::of(
                    v,
                    Verdict::NotReproduced,
                    format!("escapes at t = {}", sig(e.t, 4)),
                    format!(
                        "with F = 0 the run from the stated initial condition leaves |x| ≤ {ESCAPE_RADIUS} at t = {}: it does not oscillate, it escapes",
                        sig(e.t, 4)
                    ),
                ));
            }
            let (lo, hi) = run
                .t
                .iter()
                .zip(&run.x)
                .filter(|(t, _)| **t >= UNFORCED_RUN - UNFORCED_WINDOW)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, x)| {
                    (lo.min(x[0]), hi.max(x[0]))
                });
            let swing = hi - lo;
            Ok(Finding::of(
                v,
                verdict_if(swing > amplitude),
                if swing > amplitude {
                    format!("oscillates: θ swings {} rad", sig(swing, 2))
                } else {
                    "settles at rest".to_string()
                },
                format!(
                    "with F = 0, θ varies by {} rad over t ∈ [{}, {}] (an oscillation needs more than {} rad)",
                    crate::text::bounded(swing, 1e-12, 2),
                    sig(UNFORCED_RUN - UNFORCED_WINDOW, 4),
                    sig(UNFORCED_RUN, 4),
                    sig(amplitude, 1)
                ),
            ))
        })
        .collect()
}
