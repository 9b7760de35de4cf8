//! `tables/bifurcations.json`: the table at full precision, with every
//! point's ladder.

use analysis::Complex;
use model::Inputs;
use serde_json::{json, Value};

use super::statement::{agreement_text, printed_grid_step, printed_statement, sym};
use super::{TableData, CITATIONS, LADDER_METHOD, METHOD};
use crate::compute::branches::{course_text, UNIT_MARGIN};
use crate::compute::point_ladders::PointLadder;
use crate::settings::branches::Settings;
use crate::settings::Quality;
use crate::text::json_num;

/// The `discretisation` block of a point in `tables/bifurcations.json`.
fn ladder_json(l: &PointLadder) -> Value {
    let q = &l.study.quantities[0];
    let opt = |v: Option<f64>| v.map_or(json!("not in the asymptotic range"), json_num);
    json!({
        "rungs": l.study.ladder.iter().zip(&q.values).zip(&l.study.rungs).map(|((i, v), r)| match (v, r) {
            (Some(e), _) => json!({
                "integrator": i.describe(),
                "value": json_num(e.value),
                "error": json_num(e.error),
            }),
            (None, r) => json!({
                "integrator": i.describe(),
                "missing": r.as_ref().err().map_or("not finite", |s| s.as_str()),
            }),
        }).collect::<Vec<_>>(),
        "spread": q.spread.map_or(json!("missing"), json_num),
        "observed_order": opt(q.observed_order),
        "richardson_error": opt(q.richardson_error),
        "tolerance_order": opt(q.tolerance_order),
        "agreement": agreement_text(l),
        "error": q.widened_error.map_or(json!("missing"), json_num),
    })
}

fn cplx(z: &Complex) -> Value {
    json!({"re": json_num(z.re), "im": json_num(z.im)})
}

/// `tables/bifurcations.json`.
pub fn render_json(inputs: &Inputs, quality: Quality, s: &Settings, data: &TableData) -> Value {
    let variants: Vec<Value> = data
        .variants
        .iter()
        .map(|vb| {
            let panels: Vec<Value> = vb
                .panels
                .iter()
                .map(|pb| {
                    let points: Vec<Value> = pb
                        .detected
                        .iter()
                        .enumerate()
                        .map(|(i, d)| {
                            let b = &d.point;
                            let ladder = data
                                .ladders
                                .iter()
                                .find(|l| l.variant == vb.variant && l.parameter == pb.name && l.index == i)
                                .map_or(json!("not studied"), ladder_json);
                            json!({
                                "type": b.kind.name(),
                                "value": json_num(b.p),
                                "period": b.orbit.period,
                                "critical_multiplier": cplx(&b.critical),
                                "multipliers": b.orbit.multipliers.iter().map(cplx).collect::<Vec<_>>(),
                                "section_point": b.orbit.x().iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
                                "theta_max": json_num(d.theta_max),
                                "liouville": {
                                    "det": json_num(b.orbit.liouville.det),
                                    "exp_div_integral": json_num(b.orbit.liouville.exp_div_integral),
                                    "rel_diff": json_num(b.orbit.liouville.rel_diff),
                                },
                                "discretisation": ladder,
                            })
                        })
                        .collect();
                    let cascades: Vec<Value> = pb
                        .cascades
                        .iter()
                        .map(|c| {
                            json!({
                                "doublings": c.doublings.iter().map(|(k, p)| json!({"period": k, "value": json_num(*p)})).collect::<Vec<_>>(),
                                "doubled_orbit_stable": c.supercritical,
                                "loss_of_stability": c.judged(UNIT_MARGIN).iter().map(|j| j.2).collect::<Vec<_>>(),
                                "feigenbaum_ratios": c.feigenbaum.iter().map(|d| json_num(*d)).collect::<Vec<_>>(),
                                "feigenbaum_ratio_errors": super::ratios::ratio_errors(data, vb.variant, pb, c).iter().map(|e| e.map_or(json!("not studied"), json_num)).collect::<Vec<_>>(),
                                "collapse_exponents": c.collapse_exponents.iter().map(|d| json_num(*d)).collect::<Vec<_>>(),
                                "stop": c.stop,
                            })
                        })
                        .collect();
                    let courses: Vec<Value> = pb
                        .seeds
                        .iter()
                        .filter_map(|sd| pb.period1_course(Some(sd.source)))
                        .map(|c| {
                            json!({
                                "seed": c.source.describe(),
                                "seed_value": json_num(c.seed_value),
                                "stable_at_seed": c.stable_at_seed,
                                "loses_stability": c.lost.as_ref().map_or(json!("stays stable or unstable at the seed"), |l| json!({
                                    "type": l.kind.map_or("not located", |k| k.name()),
                                    "value": json_num(l.p),
                                })),
                                "text": course_text(&c, sym(pb)),
                            })
                        })
                        .collect();
                    json!({
                        "parameter": pb.name,
                        "symbol": sym(pb),
                        "range": [json_num(pb.range.0), json_num(pb.range.1)],
                        "grid_step": json_num(pb.grid_step),
                        "seeds": pb.seeds.iter().map(|sd| json!({
                            "source": sd.source.describe(),
                            "value": json_num(sd.value),
                            "stable": sd.orbit.stable,
                            "section_point": sd.orbit.x().iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
                        })).collect::<Vec<_>>(),
                        "seed_failures": pb.seed_failures,
                        "switch_failures": pb.switch_failures,
                        "doubling_checks": pb.doubling_checks.iter().map(|c| json!({
                            "value": json_num(c.value),
                            "period": c.period,
                            "fine_step": json_num(c.fine_step),
                            "bracket": c.bracket.map_or_else(|| json!(format!("not resolved: {}", c.why_unresolved().unwrap_or_default())), |(a, b)| json!([json_num(a), json_num(b)])),
                            "values": c.values.iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
                            "agrees": c.agrees,
                            "labels": c.labels,
                        })).collect::<Vec<_>>(),
                        "windows": pb.windows.iter().map(|w| json!({
                            "value": json_num(w.seed.value),
                            "period": w.seed.period,
                            "width": w.seed.width,
                            "outcome": w.outcome,
                        })).collect::<Vec<_>>(),
                        "branches": pb.curves.len(),
                        "born": pb.curves.iter().enumerate().filter_map(|(i, c)| c.born.map(|b| json!({
                            "curve": i,
                            "period": c.branch.period,
                            "parent_curve": b.parent,
                            "born_at": json_num(b.at),
                            "collapse_exponent": json_num(b.exponent),
                            "from": json_num(c.branch.points[0].p),
                            "to": json_num(c.branch.points[c.branch.points.len() - 1].p),
                        }))).collect::<Vec<_>>(),
                        "points": points,
                        "cascades": cascades,
                        "period1": courses,
                    })
                })
                .collect();
            json!({"variant": vb.variant.name(), "panels": panels})
        })
        .collect();
    json!({
        "quality": quality.name(),
        "parameters": serde_json::to_value(inputs.params).expect("params serialise"),
        "method": METHOD,
        "discretisation_method": LADDER_METHOD,
        "citations": CITATIONS,
        "settings": {
            "ds": json_num(s.ds),
            "ds_max": json_num(s.ds_max),
            "max_steps": s.max_steps,
            "residual_tol": json_num(s.residual_tol),
            "max_period": s.max_period,
            "diagram_values": s.diagram.values,
        },
        "variants": variants,
        "printed_f": {
            "first_escape_fresh_sweep": data.printed_first_escape.map_or(json!("no escaped value"), json_num),
            "statement": printed_statement(data, printed_grid_step(data)),
        },
    })
}
