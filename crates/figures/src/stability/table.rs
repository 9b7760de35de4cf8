//! `tables/stability.{md,json}`: per variant, the attractors continued in
//! F with their certified classes and largest shares, the bifurcations
//! located where each is born or dies, the shares at every F, and the
//! slice's Monte-Carlo safe share against the erosion maps'.

use analysis::{Fraction, GlobalContinuation};
use model::Inputs;
use serde_json::{json, Value};

use super::StabilityPage;
use crate::artifact::{generated_by, parameters_item};
use crate::compute::stability::class_text;
use crate::compute::stability::{
    half_width as half, last_settled, settled as safe, Continued, Life,
};
use crate::compute::tangency::{VariantTangency, BASE, QUICK};
use crate::settings::Quality;
use crate::text::{json_num, md_table, num, value_pm};

/// A share at the precision of its interval: `0.10 ± 0.01`.
fn share(f: &Fraction) -> String {
    value_pm(f.value, half(f))
}

/// The slice's Monte-Carlo safe share against an erosion map's, at one F
/// both have.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Agreement {
    /// F.
    pub f: f64,
    /// The Monte-Carlo share.
    pub mc: Fraction,
    /// The map's share (its points read as draws).
    pub map: Fraction,
}

impl Agreement {
    /// The rule: the difference is at most the two 95 % half-widths
    /// combined in quadrature.
    pub fn agrees(&self) -> bool {
        (self.mc.value - self.map.value).abs() <= half(&self.mc).hypot(half(&self.map))
    }
}

/// The agreements at every F of the slice continuation that an erosion
/// map has (to 1e-9).
pub(super) fn agreements(c: &Continued, erosion: &[(f64, Fraction)]) -> Vec<Agreement> {
    erosion
        .iter()
        .filter_map(|(f, map)| {
            let k = c.f.iter().position(|g| (g - f).abs() < 1e-9)?;
            Some(Agreement {
                f: *f,
                mc: safe(&c.slice, k),
                map: *map,
            })
        })
        .collect()
}

/// The located bifurcations with `lo < p ≤ hi`, in words (empty: none).
fn located_in(points: &[(f64, &'static str)], lo: f64, hi: f64) -> String {
    let mut v: Vec<String> = points
        .iter()
        .filter(|(p, _)| lo < *p && *p <= hi)
        .map(|(p, kind)| format!("{kind} at {}", num(*p, 4)))
        .collect();
    // a point met on two branches (a symmetric pair) is one point
    v.dedup();
    if v.is_empty() {
        "none located".to_string()
    } else {
        v.join("; ")
    }
}

/// Where a life begins and ends, with the bifurcations located there.
fn ends(c: &Continued, l: &Life, points: &[(f64, &'static str)]) -> (String, String) {
    let f = &c.f;
    let birth = if l.born == 0 {
        "present from the first F".to_string()
    } else {
        located_in(points, f[l.born - 1], f[l.born])
    };
    let death = if l.last + 1 == f.len() {
        "present to the last F".to_string()
    } else {
        located_in(points, f[l.last], f[l.last + 1])
    };
    (birth, death)
}

/// A rung in words.
fn rung_text(r: &crate::compute::tangency::Rung, p: f64) -> String {
    let what = match r.name {
        "periods" => format!("{} periods", r.at.0),
        "points" => format!("{} points", r.at.1),
        _ => format!("step {}", r.at.2),
    };
    match r.relocated {
        None => format!("{what}: the bracket holds"),
        Some(q) => format!("{what}: moves to {} ({:+.1e})", num(q, 4), q - p),
    }
}

/// The tangency paragraph of a variant.
fn tangency_markdown(t: &VariantTangency) -> String {
    let (lo, hi) = t.coupled.bracket;
    let err = t.error();
    let (per, pts, dt) = if t.rungs.is_empty() { QUICK } else { BASE };
    let shift = (t.coupled.p - t.melnikov) / t.melnikov;
    let mut md = format!(
        "Tangency (`compute::tangency`): the inner branch of the saddle's unstable manifold first crosses at **F = {}** (bisection bracket [{}, {}] at {per} periods, {pts} points, step {dt}{}). ",
        value_pm(t.coupled.p, err),
        num(lo, 5),
        num(hi, 5),
        t.rungs
            .iter()
            .map(|r| format!("; {}", rung_text(r, t.coupled.p)))
            .collect::<String>(),
    );
    md.push_str(&format!(
        "The pitch equation alone (Kc = 0) crosses at F = {}, against its Melnikov threshold {} (closed form; by quadrature {}). The coupling shifts the threshold by {:+.0} %.\n",
        value_pm(t.uncoupled.p, (t.uncoupled.bracket.1 - t.uncoupled.bracket.0) / 2.0),
        num(t.melnikov, 4),
        num(t.melnikov_quadrature, 4),
        100.0 * shift
    ));
    md
}

fn variant_markdown(page: &StabilityPage, i: usize) -> String {
    let c = &page.variants[i];
    let points = &page.points[i];
    let s = &c.settings;
    let mut md = format!("## `{}`\n\n", c.variant.name());
    md.push_str(&format!(
        "* F from {} to {} in {} values; {} draws, seed {}: the 4-D box θ0, q0, φ0, ψ0 ∈ [−{h}, {h}] and its (θ0, q0) slice through the stated φ0, ψ0.\n",
        num(s.f_min, 3),
        num(s.f_max, 3),
        s.f_count,
        s.samples,
        s.seed,
        h = s.half_width[0],
    ));
    md.push_str(&format!(
        "* Attractors followed: {} in the box, {} on the slice. Bifurcations located on Figure 8a's branches: {}.\n\n",
        c.full.lifetimes.len(),
        c.slice.lifetimes.len(),
        points.len()
    ));
    md.push_str("Attractors of the box (classes certified from each attractor's last section point at its first and last F):\n\n");
    let rows: Vec<Vec<String>> = c
        .lives
        .iter()
        .map(|l| {
            let (birth, death) = ends(c, l, points);
            let cell = |t: String| t.replace('|', "\\|");
            vec![
                format!("#{}", l.id),
                format!("{} – {}", num(c.f[l.born], 3), num(c.f[l.last], 3)),
                cell(class_text(&l.first_class)),
                cell(class_text(&l.last_class)),
                format!("{} at F = {}", share(&l.peak.1), num(c.f[l.peak.0], 3)),
                birth,
                death,
            ]
        })
        .collect();
    md.push_str(&md_table(
        "attractor | found for F in | class at the first F | class at the last F | largest share of the box | located where it is born | located where it dies",
        rows,
        |r| r,
    ));
    md.push('\n');
    match &page.tangencies[i] {
        Ok(t) => {
            md.push_str(&tangency_markdown(t));
            md.push_str(&meaning(c, t));
        }
        Err(why) => md.push_str(&format!("Tangency: not located ({why}).\n")),
    }
    md.push_str("\nShares at every F (95 % Wilson half-widths):\n\n");
    let rows: Vec<Vec<String>> = (0..c.f.len())
        .map(|k| {
            let fb = &c.full.values[k].stability.fractions;
            vec![
                num(c.f[k], 3),
                c.full.values[k].ids.len().to_string(),
                share(&safe(&c.full, k)),
                share(&fb.escaped),
                share(&fb.undecided),
                c.slice.values[k].ids.len().to_string(),
                share(&safe(&c.slice, k)),
            ]
        })
        .collect();
    md.push_str(&md_table(
        "F | attractors (box) | safe (box) | escapes (box) | undecided (box) | attractors (slice) | safe (slice)",
        rows,
        |r| r,
    ));
    let a = agreements(c, page.erosion_of(c.variant));
    if !a.is_empty() {
        let ok = a.iter().filter(|a| a.agrees()).count();
        md.push_str(&format!(
            "\nThe slice's Monte-Carlo safe share and the {0} × {0} erosion maps' safe fraction (its cell-centred grid read as {1} draws) agree, by the rule |difference| ≤ the two 95 % half-widths in quadrature, at {ok} of the {2} F values both have",
            page.erosion_n,
            page.erosion_n * page.erosion_n,
            a.len()
        ));
        let off: Vec<String> = a
            .iter()
            .filter(|a| !a.agrees())
            .map(|a| {
                format!(
                    "F = {}: {} against {}",
                    num(a.f, 3),
                    share(&a.mc),
                    share(&a.map)
                )
            })
            .collect();
        if off.is_empty() {
            md.push_str(".\n");
        } else {
            md.push_str(&format!("; not at {}.\n", off.join(", ")));
        }
    }
    md
}

/// The table as Markdown.
pub fn render_markdown(inputs: &Inputs, quality: Quality, page: &StabilityPage) -> String {
    let mut md =
        String::from("# Global stability: attractors and their basin shares continued in F\n\n");
    md.push_str(&generated_by("stability", quality, "; beyond the paper"));
    md.push_str(&parameters_item(&inputs.params, ", F swept"));
    md.push_str("* Method: `analysis::global_continuation` over `analysis::basin_stability` (Monte-Carlo basin stability, Menck et al. 2013): at each F the same uniform draws of initial states are followed on the stroboscopic map as the basin maps' points are (`figures::settings::basin_options` of the variant), discovery seeded with the previous F's attractors; an attractor is matched to the previous F's by the Hausdorff distance of their section samples, nearest first (no distance bound). A share is the fraction of the draws with that outcome, with its 95 % Wilson interval; escapes (‖x‖ > 100) and undecided states (bounded at the end of the run, no attractor reached or certified) are shares of their own.\n");
    md.push_str("* Located bifurcations: the points of the continued branches of Figure 8a (`branches`) with F between the two values where an attractor is first found (or last found) and the value before (after) it; an explanation where one exists, not a proof.\n\n");
    for i in 0..page.variants.len() {
        md.push_str(&variant_markdown(page, i));
        md.push('\n');
    }
    md
}

fn fraction_json(f: &Fraction) -> Value {
    json!({"count": f.count, "value": json_num(f.value), "lower": json_num(f.lower), "upper": json_num(f.upper)})
}

fn continuation_json(c: &Continued, g: &GlobalContinuation<4>) -> Value {
    json!(g.values.iter().enumerate().map(|(k, v)| {
        let fr = &v.stability.fractions;
        json!({
            "f": json_num(c.f[k]),
            "attractors": v.ids.iter().enumerate().map(|(local, id)| json!({
                "id": id,
                "share": fraction_json(&fr.attractors[local]),
                "distance_to_predecessor": v.distances[local].map(json_num),
                "section_point": v.stability.attractors[local].sample.last().map(|p| p.iter().map(|x| json_num(*x)).collect::<Vec<_>>()),
            })).collect::<Vec<_>>(),
            "safe": fraction_json(&safe(g, k)),
            "escaped": fraction_json(&fr.escaped),
            "undecided": fraction_json(&fr.undecided),
        })
    }).collect::<Vec<_>>())
}

/// The table as JSON.
pub fn render_json(inputs: &Inputs, quality: Quality, page: &StabilityPage) -> Value {
    json!({
        "table": "stability",
        "quality": quality,
        "parameters": inputs,
        "variants": page.variants.iter().zip(&page.points).zip(&page.tangencies).map(|((c, points), t)| {
            let s = &c.settings;
            let a = agreements(c, page.erosion_of(c.variant));
            json!({
                "variant": c.variant.name(),
                "f": c.f.iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
                "samples": s.samples,
                "seed": s.seed,
                "half_width": s.half_width.iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
                "located_bifurcations": points.iter().map(|(p, kind)| json!({"f": json_num(*p), "kind": kind})).collect::<Vec<_>>(),
                "attractors": c.lives.iter().map(|l| {
                    let (birth, death) = ends(c, l, points);
                    json!({
                        "id": l.id,
                        "first_f": json_num(c.f[l.born]),
                        "last_f": json_num(c.f[l.last]),
                        "first_class": l.first_class.name(),
                        "first_class_text": class_text(&l.first_class),
                        "last_class": l.last_class.name(),
                        "last_class_text": class_text(&l.last_class),
                        "largest_share": fraction_json(&l.peak.1),
                        "largest_share_f": json_num(c.f[l.peak.0]),
                        "born_where": birth,
                        "dies_where": death,
                    })
                }).collect::<Vec<_>>(),
                "box": continuation_json(c, &c.full),
                "slice": continuation_json(c, &c.slice),
                "tangency": t.as_ref().map_or_else(|why| json!({"not_located": why}), |t| json!({
                    "f": json_num(t.coupled.p),
                    "error": json_num(t.error()),
                    "bracket": [json_num(t.coupled.bracket.0), json_num(t.coupled.bracket.1)],
                    "crossing_period": t.coupled.crossing.period,
                    "rungs": t.rungs.iter().map(|r| json!({
                        "doubles": r.name,
                        "periods": r.at.0,
                        "points": r.at.1,
                        "dt": json_num(r.at.2),
                        "holds": r.holds(),
                        "relocated": r.relocated.map(json_num),
                    })).collect::<Vec<_>>(),
                    "uncoupled_f": json_num(t.uncoupled.p),
                    "melnikov": json_num(t.melnikov),
                    "melnikov_quadrature": json_num(t.melnikov_quadrature),
                })),
                "slice_against_erosion_maps": a.iter().map(|a| json!({
                    "f": json_num(a.f),
                    "monte_carlo": fraction_json(&a.mc),
                    "map": fraction_json(&a.map),
                    "agree": a.agrees(),
                })).collect::<Vec<_>>(),
            })
        }).collect::<Vec<_>>(),
    })
}

/// What the erosion means for a disturbance, in plain words.
fn meaning(c: &Continued, t: &VariantTangency) -> String {
    let first = safe(&c.full, 0);
    let last_safe = last_settled(&c.full);
    let half = (0..c.f.len()).find(|&k| safe(&c.full, k).value < first.value / 2.0);
    let mut s = format!(
        "\nIn plain words: unforced, a share {} of the disturbances in the box (any θ, q, φ, ψ within ±{}) settles on an attractor",
        share(&first),
        c.settings.half_width[0]
    );
    match c.variant {
        model::Variant::Printed => s.push_str(" and the rest escape over a hilltop"),
        _ => s.push_str(" (none escapes)"),
    }
    let escapes = (0..c.f.len()).any(|k| c.full.values[k].stability.fractions.escaped.count > 0);
    if !escapes {
        s.push_str(&format!(
            ". Above F ≈ {} the saddle's manifolds cross, so the boundary between the wells' basins is no longer smooth: a disturbance near it may end in either well. No draw escapes at any F of the sweep.\n",
            num(t.coupled.p, 2)
        ));
        return s;
    }
    s.push_str(&format!(
        ". Above F ≈ {} the saddle's manifolds cross, so the safe basin's boundary is no longer smooth and erodes",
        num(t.coupled.p, 2)
    ));
    if let Some(k) = half {
        s.push_str(&format!(
            "; the safe share is below half its unforced value from F = {}",
            num(c.f[k], 3)
        ));
    }
    match last_safe {
        Some(k) if k + 1 < c.f.len() => s.push_str(&format!(
            ", and above F = {} no draw of the box settles: every disturbance of that size escapes.\n",
            num(c.f[k], 3)
        )),
        Some(_) => s.push_str(", and some draws still settle at the largest F.\n"),
        None => s.push_str(".\n"),
    }
    s
}
