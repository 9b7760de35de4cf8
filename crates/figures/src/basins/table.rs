//! `tables/basins.{md,json}`: the attractors found, their classes and
//! basin fractions with 95 % intervals, the escaped and undecided
//! fractions (with the attractors' they sum to 1), basin entropy,
//! uncertainty exponent, the erosion curve, and the stated condition's
//! fate, for both readings.

use analysis::{
    basin_entropy, basin_fractions, uncertainty_exponent, BasinFractions, BasinMap, Fraction,
};
use model::{Inputs, ESCAPE_RADIUS};
use serde_json::{json, Value};

use crate::artifact::{generated_by, parameters_item};
use crate::compute::basin_maps::{
    double_well_safety, double_well_stated, neighbourhood_text, BasinData, DoubleWellBasins,
    HALF_WIDTH, NEIGHBOURHOOD,
};
use crate::plot;
use crate::settings::{BasinSettings, Quality};
use crate::text::{json_num, md_table, num, sig};

pub(super) fn fractions(m: &BasinMap<4>) -> BasinFractions {
    basin_fractions(&m.labels(), m.attractors.len()).expect("a map has points and valid labels")
}

fn fraction_text(f: &Fraction) -> String {
    format!(
        "{} [{}, {}]",
        num(f.value, 3),
        num(f.lower, 3),
        num(f.upper, 3)
    )
}

/// The table as Markdown.
pub fn render_markdown(
    inputs: &Inputs,
    quality: Quality,
    s: &BasinSettings,
    d: &BasinData,
) -> String {
    let m = &d.table1;
    let BasinFractions {
        attractors: fr,
        escaped: esc,
        undecided,
    } = fractions(m);
    let labels = m.labels();
    let mut md = String::new();
    md.push_str("# Basins of attraction of the printed equations and of the double well\n\n");
    md.push_str(&generated_by("basins", quality, "; beyond the paper"));
    md.push_str(&parameters_item(
        &inputs.params,
        "; variant `printed` (Eq. (1) as printed)",
    ));
    md.push_str(&format!(
        "* Slice: θ0, q0 ∈ [−{HALF_WIDTH}, {HALF_WIDTH}] on {0} × {0} points; φ0, ψ0 as stated; forcing phase 0.\n",
        s.n
    ));
    md.push_str(&format!(
        "* Method: `analysis::basins` (recurrence on occupancy cells of side {}, attractors from {}² seeds run {} periods (the seed grid refined up to {} times while every seed escapes), capture after {} consecutive periods in an attractor's cells, at most {} periods; a point not captured is a late attractor's only if its last {} section points are recurrent, else undecided); escape when ‖x‖ > {ESCAPE_RADIUS}. Classes by the verdicts rule (`analysis::classify`) from each attractor's last section point.\n\n",
        num(s.options.cell, 3),
        s.options.seeds_per_axis,
        s.options.discovery_periods,
        s.options.discovery_rounds,
        s.options.capture,
        s.options.max_periods,
        s.options.record_periods
    ));
    md.push_str("## Attractors at Table 1\n\n");
    md.push_str(&md_table(
        "attractor | class | section point (θ, q, φ, ψ) | basin fraction [95 %]",
        m.attractors.iter().zip(&d.classes).zip(&fr),
        |((a, c), f)| {
            let p = a.sample.last().expect("section points");
            vec![
                format!("#{}", a.id),
                c.to_string(),
                format!(
                    "({}, {}, {}, {})",
                    sig(p[0], 4),
                    sig(p[1], 4),
                    sig(p[2], 4),
                    sig(p[3], 4)
                ),
                fraction_text(f),
            ]
        },
    ));
    md.push_str(&format!(
        "\nEscapes: {} of the slice; undecided (bounded at the end of the run, no attractor reached or certified): {}.\n\n",
        fraction_text(&esc),
        fraction_text(&undecided)
    ));
    let (sb, sbb) = basin_entropy(&labels, m.slice.x.n, m.slice.y.n, 5.min(m.slice.x.n))
        .unwrap_or((f64::NAN, f64::NAN));
    let alpha = uncertainty_exponent(&labels, m.slice.x.n, m.slice.y.n)
        .ok()
        .and_then(|u| u.alpha);
    md.push_str(&format!(
        "Basin entropy S_b = {}, boundary basin entropy S_bb = {} (boxes of 5 × 5 points; S_bb > ln 2 = 0.693 would prove a fractal boundary), uncertainty exponent α = {} (1 for a smooth boundary).\n\n",
        num(sb, 3),
        num(sbb, 3),
        alpha.map_or("— (no boundary)".to_string(), |a| num(a, 3))
    ));
    md.push_str("## The stated initial condition\n\n");
    md.push_str(&match d.stated_escape {
        Some(t) => format!(
            "{} escapes at t = {} (RK4, the step of the maps): it lies outside every bounded basin{}.\n\n",
            plot::initial_caption(&inputs.initial.to_array()),
            num(t, 4),
            if m.attractors.is_empty() {
                ", and there is none on the slice".to_string()
            } else {
                format!(", although the printed equations do have {} bounded attractor(s) on this slice", m.attractors.len())
            }
        ),
        None => format!(
            "{} stays bounded.\n\n",
            plot::initial_caption(&inputs.initial.to_array())
        ),
    });
    md.push_str("## Erosion of the safe basin with F\n\n");
    let safe0 = d.erosion.first().map_or(f64::NAN, |e| e.safe);
    md.push_str(&md_table(
        "F | safe fraction | undecided | GIM | integrity factor | attractors",
        &d.erosion,
        |e| {
            vec![
                num(e.f, 3),
                num(e.safe, 3),
                num(fractions(&e.map).undecided.value, 3),
                if safe0 > 0.0 {
                    num(e.safe / safe0, 3)
                } else {
                    "—".into()
                },
                e.factor.map_or("—".into(), |r| num(r, 3)),
                e.map.attractors.len().to_string(),
            ]
        },
    ));
    if let Some(dw) = &d.double_well {
        md.push_str(&double_well_markdown(inputs, s, dw));
    }
    md
}

fn double_well_markdown(inputs: &Inputs, s: &BasinSettings, dw: &DoubleWellBasins) -> String {
    let m = &dw.map;
    let BasinFractions {
        attractors: fr,
        escaped: esc,
        undecided,
    } = fractions(m);
    let mut md = String::new();
    md.push_str("\n## Basins of the two-well reading (`double-well`) at Table 1\n\n");
    md.push_str(&format!(
        "* Slice as above on {0} × {0} points; variant `double-well` (linear stiffness sign reversed: wells at θ* = ±1).\n",
        s.double_well_n
    ));
    md.push_str(&format!(
        "* Method: as above, with at most {} periods per point and feature matching (`analysis::FeatureMatching`): a sample that does not revisit its cells is one attractor with another when the means and standard deviations of θ, q, φ, ψ over its last {} section points all differ by at most {} (`figures::settings::TWO_WELL_FEATURE_TOLERANCE`: the scatter of those statistics between samples of the one chaotic set, at the scale ωs·|φ| of the slosh rate ψ; periodic orbits are matched by cells).\n\n",
        s.double_well_options.max_periods,
        s.double_well_options.record_periods,
        num(s.double_well_options.features.map_or(f64::NAN, |f| f.tolerance), 3)
    ));
    md.push_str(&md_table(
        "attractor | class | matched by | features (means θ, q, φ, ψ; std θ, q, φ, ψ) | basin fraction [95 %]",
        m.attractors.iter().zip(&dw.classes).zip(&fr),
        |((a, c), f)| {
            vec![
                format!("#{}", a.id),
                c.to_string(),
                if a.features.is_some() { "features" } else { "cells" }.to_string(),
                a.features.as_ref().map_or("—".to_string(), |v| {
                    v.iter().map(|x| sig(*x, 3)).collect::<Vec<_>>().join(", ")
                }),
                fraction_text(f),
            ]
        },
    ));
    let (_, near, n) = double_well_safety(inputs, dw);
    md.push_str(&format!(
        "\nEscapes: {} of the slice; undecided: {}. The stated initial condition {}; {}.\n",
        fraction_text(&esc),
        fraction_text(&undecided),
        double_well_stated(dw),
        neighbourhood_text(near, n)
    ));
    md
}

/// The table as JSON.
pub fn render_json(inputs: &Inputs, quality: Quality, s: &BasinSettings, d: &BasinData) -> Value {
    let BasinFractions {
        attractors: fr,
        escaped: esc,
        undecided,
    } = fractions(&d.table1);
    let fj = |f: &Fraction| json!({"count": f.count, "value": json_num(f.value), "lower": json_num(f.lower), "upper": json_num(f.upper)});
    json!({
        "table": "basins",
        "quality": quality,
        "variant": "printed",
        "parameters": inputs,
        "resolution": [s.n, s.erosion_n],
        "attractors": d.table1.attractors.iter().zip(&d.classes).zip(&fr).map(|((a, c), f)| json!({
            "id": a.id,
            "class": c.to_string(),
            "section_point": a.sample.last().map(|p| p.iter().map(|v| json_num(*v)).collect::<Vec<_>>()),
            "cells": a.cells.len(),
            "fraction": fj(f),
        })).collect::<Vec<_>>(),
        "escaped": fj(&esc),
        "undecided": fj(&undecided),
        "stated_escape_time": d.stated_escape.map(json_num),
        "erosion": d.erosion.iter().map(|e| json!({
            "f": json_num(e.f),
            "safe_fraction": json_num(e.safe),
            "undecided_fraction": json_num(fractions(&e.map).undecided.value),
            "integrity_factor": e.factor.map(json_num),
            "attractors": e.map.attractors.len(),
        })).collect::<Vec<_>>(),
        "double_well": d.double_well.as_ref().map(|dw| {
            let BasinFractions { attractors: fr, escaped: esc, undecided } = fractions(&dw.map);
            let (safe, near, n) = double_well_safety(inputs, dw);
            json!({
                "resolution": s.double_well_n,
                "feature_tolerance": s.double_well_options.features.map(|f| json_num(f.tolerance)),
                "attractors": dw.map.attractors.iter().zip(&dw.classes).zip(&fr).map(|((a, c), f)| json!({
                    "id": a.id,
                    "class": c.to_string(),
                    "matched_by": if a.features.is_some() { "features" } else { "cells" },
                    "features": a.features.as_ref().map(|v| v.iter().map(|x| json_num(*x)).collect::<Vec<_>>()),
                    "section_point": a.sample.last().map(|p| p.iter().map(|v| json_num(*v)).collect::<Vec<_>>()),
                    "fraction": fj(f),
                })).collect::<Vec<_>>(),
                "escaped": fj(&esc),
                "undecided": fj(&undecided),
                "safe_fraction": json_num(safe),
                "stated_attractor": dw.stated,
                "stated_escapes": dw.stated_escapes,
                "stated_undecided": dw.stated_undecided,
                "neighbourhood": {"radius": json_num(NEIGHBOURHOOD), "points": n, "safe_share": json_num(near)},
            })
        }),
    })
}
