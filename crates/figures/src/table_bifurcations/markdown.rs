//! `tables/bifurcations.md`: the method and citations, per variant the
//! located points, the cascades and the course of each seed's period-1
//! orbit, the printed variant's statement, and the discretisation ladder of
//! every point.

use analysis::{Agreement, Estimate, Integrator};
use model::{Inputs, Variant};

use super::statement::{agreement_text, mus, printed_grid_step, printed_statement, sym};
use super::{TableData, CITATIONS, LADDER_METHOD, METHOD};
use crate::compute::branches::{
    course_text, stop_text, Detected, Origin, PanelBranches, FINE_VALUES, UNIT_MARGIN,
};
use crate::compute::point_ladders::PointLadder;
use crate::settings::branches::Settings;
use crate::settings::Quality;
use crate::text::{at_error, complex, md_table, sig};

/// A located value at the digits its ladder's error (1σ) supports: to the
/// decimal of the error's leading figure; 8 significant figures (the
/// locator's `1e-8` relative) where the point has no ladder error.
fn to_its_error(p: f64, error: Option<f64>) -> String {
    match error.filter(|e| e.is_finite() && *e > 0.0) {
        Some(e) => {
            let mut lead = e.log10().floor() as i32;
            if (e / 10f64.powi(lead)).round() >= 10.0 {
                lead += 1;
            }
            let decimals = (-lead).clamp(0, 15) as usize;
            format!("{p:.decimals$}")
        }
        None => sig(p, 8),
    }
}

/// The ladder error (1σ) of point `index` of `pb` under `v`, if it has one.
fn ladder_error(data: &TableData, v: Variant, pb: &PanelBranches, index: usize) -> Option<f64> {
    data.ladders
        .iter()
        .find(|l| l.variant == v && l.parameter == pb.name && l.index == index)
        .and_then(|l| l.study.quantities[0].widened_error)
}

fn point_row(v: Variant, pb: &PanelBranches, d: &Detected, error: Option<f64>) -> Vec<String> {
    let b = &d.point;
    vec![
        v.name().to_string(),
        sym(pb).to_string(),
        sig(d.theta_max, 4),
        to_its_error(b.p, error),
        b.kind.name().to_string(),
        b.orbit.period.to_string(),
        complex(&b.critical, 6),
        mus(&b.orbit.multipliers),
        format!("{:.1e}", b.orbit.liouville.rel_diff),
    ]
}

/// The located point of a ladder.
fn ladder_point<'a>(
    data: &'a TableData,
    l: &PointLadder,
) -> Option<(&'a PanelBranches, &'a Detected)> {
    let pb = data
        .variants
        .iter()
        .find(|v| v.variant == l.variant)?
        .panel(l.parameter)?;
    Some((pb, pb.detected.get(l.index)?))
}

/// A rung's value, or `—` with nothing.
fn rung_value(v: Option<Estimate>) -> String {
    v.map_or("—".into(), |e| sig(e.value, 10))
}

/// The section "Discretisation" of `tables/bifurcations.md`.
fn discretisation_markdown(data: &TableData) -> String {
    let mut md = String::from("\n## Discretisation: every point on the integrator ladder\n\n");
    md += &format!("{LADDER_METHOD}\n\n");
    if data.ladders.is_empty() {
        md += "No point was located.\n";
        return md;
    }
    let ladder = &data.ladders[0].study.ladder;
    let heads: Vec<String> = ladder.iter().map(Integrator::describe).collect();
    let header = format!(
        "variant | parameter | type | period | value (to its error) | {} | spread δ / |value| | observed order (RK4) | Richardson error (RK4 h) | DOPRI5 order in rtol | agreement | error (1σ)",
        heads.join(" | ")
    );
    let rows: Vec<Vec<String>> = data
        .ladders
        .iter()
        .filter_map(|l| {
            let (pb, d) = ladder_point(data, l)?;
            let q = &l.study.quantities[0];
            let mut r = vec![
                l.variant.name().to_string(),
                sym(pb).to_string(),
                d.point.kind.name().to_string(),
                d.point.orbit.period.to_string(),
                to_its_error(d.point.p, q.widened_error),
            ];
            r.extend(q.values.iter().map(|v| rung_value(*v)));
            r.push(q.spread.map_or("—".into(), |x| sig(x / d.point.p.abs(), 2)));
            r.push(q.observed_order.map_or("—".into(), |x| sig(x, 3)));
            r.push(q.richardson_error.map_or("—".into(), |x| sig(x, 2)));
            r.push(q.tolerance_order.map_or("—".into(), |x| sig(x, 2)));
            r.push(agreement_text(l));
            r.push(q.widened_error.map_or("—".into(), |x| sig(x, 2)));
            Some(r)
        })
        .collect();
    md += &md_table(&header, rows, |r| r);
    let (agree, n) = (
        data.ladders
            .iter()
            .filter(|l| l.study.quantities[0].agreement == Agreement::Agrees)
            .count(),
        data.ladders.len(),
    );
    let worst = data
        .ladders
        .iter()
        .filter_map(|l| {
            let (_, d) = ladder_point(data, l)?;
            Some(l.study.quantities[0].spread? / d.point.p.abs())
        })
        .fold(0.0_f64, f64::max);
    md += &format!(
        "\n{agree} of {n} points agree on every rung; the largest spread is {} of the value.\n",
        sig(worst, 2)
    );
    md
}

/// `tables/bifurcations.md`.
pub fn render_markdown(
    inputs: &Inputs,
    quality: Quality,
    s: &Settings,
    data: &TableData,
) -> String {
    let mut md = String::from(
        "# Bifurcation points of the continued periodic orbits (Figure 8, F, ω, Kc and cs)\n\n",
    );
    md += &format!(
        "Generated by `cargo xtask figures` (quality: {}). Parameters: {}; every other parameter as Table 1 unless listed. Beyond the paper: the paper judges Figure 8 from orbit diagrams only.\n\n",
        quality.name(),
        crate::plot::params_caption(&inputs.params)
    );
    md += &format!("**Method.** {METHOD}\n\n");
    md += &format!(
        "Settings: continuation ds ≤ {}, ≤ {} steps per direction, residual ≤ {}, cascades to period {}; seeds at the second value of Figure 8's grid ({} values per panel).\n\n",
        sig(s.ds_max, 2),
        s.max_steps,
        sig(s.residual_tol, 2),
        s.max_period,
        s.diagram.values
    );
    md += "**References.**\n\n";
    for c in CITATIONS {
        md += &format!("* {c}\n");
    }
    md += "\n## Every located point\n\nOne row per orbit: the symmetric twins of the double-well variants (θ → −θ half a period later) appear as two rows at the same value, told apart by the largest maximum of θ on the orbit. Each value is given to the decimal of its error's leading figure (the error, 1σ, of its discretisation ladder below), or to 8 significant figures (the locator's 1e-8 relative) where it has no ladder.\n\n";
    let rows: Vec<Vec<String>> = data
        .variants
        .iter()
        .flat_map(|vb| {
            vb.panels.iter().flat_map(move |pb| {
                pb.detected.iter().enumerate().map(move |(i, d)| {
                    point_row(vb.variant, pb, d, ladder_error(data, vb.variant, pb, i))
                })
            })
        })
        .collect();
    if rows.is_empty() {
        md += "No bifurcation point was located.\n";
    } else {
        md += &md_table(
            "variant | parameter | orbit: max θ (rad) | value | type | period | critical μ | multipliers (by modulus) | Liouville rel. diff.",
            rows,
            |r| r,
        );
    }
    md += &discretisation_markdown(data);
    md += "\n## Per variant: the period-1 orbits and the cascades\n\n";
    for vb in &data.variants {
        md += &format!("### `{}`\n\n", vb.variant.name());
        for pb in &vb.panels {
            let s = sym(pb);
            md += &format!(
                "* **{s}** ∈ [{}, {}], {} seed(s), {} branch(es), {} point(s).",
                sig(pb.range.0, 3),
                sig(pb.range.1, 3),
                pb.seeds.len(),
                pb.curves.len(),
                pb.detected.len()
            );
            for f in &pb.seed_failures {
                md += &format!(" No seed from {f}.");
            }
            md += "\n";
            for src in pb.seeds.iter().map(|x| x.source) {
                if let Some(c) = pb.period1_course(Some(src)) {
                    md += &format!("  * {}.\n", capitalise(&course_text(&c, s)));
                }
            }
            for c in &pb.curves {
                let (Origin::BranchPoint { value }, Some(b)) = (c.origin, c.born) else {
                    continue;
                };
                let pts = &c.branch.points;
                let (first, last) = (pts[0].p, pts[pts.len() - 1].p);
                let kind = pb
                    .detected
                    .iter()
                    .find(|d| d.point.p == value)
                    .map_or("branch point", |d| d.point.kind.name());
                md += &format!(
                    "  * At the {kind} {s} = {}: a new period-{} branch, born there (collapse exponent {:.2}, ½ expected), {} at its start, followed from {} to {} ({}).\n",
                    sig(value, 6),
                    c.branch.period,
                    b.exponent,
                    if pts[0].orbit.stable { "stable" } else { "unstable" },
                    sig(first, 4),
                    sig(last, 4),
                    stop_text(&c.branch.stop)
                );
            }
            for f in &pb.switch_failures {
                md += &format!("  * No new branch at the {f}.\n");
            }
            for c in &pb.doubling_checks {
                md += &match c.bracket {
                    Some((a, b)) => format!(
                        "  * Brute force at the doubling {} → {} of a stable orbit at {s} = {}: a certified orbit diagram of {} values (step {}) from the parent orbit changes period between {s} = {} and {}: {}.\n",
                        c.period,
                        2 * c.period,
                        sig(c.value, 6),
                        FINE_VALUES,
                        sig(c.fine_step, 2),
                        sig(a, 6),
                        sig(b, 6),
                        if c.agrees { "agrees" } else { "does not agree" }
                    ),
                    None => format!(
                        "  * Brute force at the doubling {} → {} of a stable orbit at {s} = {}: not resolved, {} ({} values, step {}; labels {}).\n",
                        c.period,
                        2 * c.period,
                        sig(c.value, 6),
                        c.why_unresolved().unwrap_or_default(),
                        FINE_VALUES,
                        sig(c.fine_step, 2),
                        c.labels.join(" ")
                    ),
                };
            }
            let mut on_branch = 0;
            for w in &pb.windows {
                if w.outcome.starts_with("on curve") {
                    on_branch += 1;
                    continue;
                }
                let mine = pb.curves.iter().filter(|c| {
                    matches!(c.origin, Origin::Window { value, period } if value == w.seed.value && period == w.seed.period)
                });
                let (mut lo, mut hi, mut n, mut stable) = (f64::INFINITY, f64::NEG_INFINITY, 0, 0);
                for c in mine {
                    for pt in &c.branch.points {
                        lo = lo.min(pt.p);
                        hi = hi.max(pt.p);
                        n += 1;
                        stable += usize::from(pt.orbit.stable);
                    }
                }
                let reach = if n > 0 {
                    format!(
                        " (its branches span {s} ∈ [{}, {}], {stable} of {n} points stable)",
                        sig(lo, 4),
                        sig(hi, 4)
                    )
                } else {
                    String::new()
                };
                md += &format!(
                    "  * Figure 8's period-{} window at {s} = {} ({} value(s) wide): {}{reach}.\n",
                    w.seed.period,
                    sig(w.seed.value, 4),
                    w.seed.width,
                    w.outcome
                );
            }
            if on_branch > 0 {
                md += &format!(
                    "  * {on_branch} more periodic window(s) of Figure 8 lie on branches already continued (listed in `bifurcations.json`).\n"
                );
            }
            for (i, c) in pb.cascades.iter().enumerate() {
                let born = if c.collapse_exponents.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; every daughter born at its doubling (collapse exponents {})",
                        c.collapse_exponents
                            .iter()
                            .map(|e| format!("{e:.2}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                md += &format!(
                    "  * cascade {i}: doublings {}{born}; Feigenbaum ratios {}; {}.\n",
                    c.judged(UNIT_MARGIN)
                        .iter()
                        .map(|(k, p, loses)| format!(
                            "{k} → {} at {s} = {}{}",
                            2 * k,
                            sig(*p, 6),
                            if *loses {
                                " (a stable orbit loses stability)"
                            } else {
                                " (of an unstable orbit)"
                            }
                        ))
                        .collect::<Vec<_>>()
                        .join(", "),
                    if c.feigenbaum.is_empty() {
                        "—".to_string()
                    } else {
                        c.feigenbaum
                            .iter()
                            .zip(super::ratios::ratio_errors(data, vb.variant, pb, c))
                            .map(|(d, e)| match e {
                                Some(e) => at_error(*d, e),
                                None => format!("{} (no ladder)", sig(*d, 3)),
                            })
                            .collect::<Vec<_>>()
                            .join(", ")
                    },
                    c.stop
                );
            }
        }
        md += "\n";
    }
    let step = printed_grid_step(data);
    md += "## `printed`: how the period-1 orbit ends as F grows\n\n";
    md += &printed_statement(data, step);
    md += "\n";
    md
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or(String::new(), |f| {
        f.to_uppercase().collect::<String>() + c.as_str()
    })
}

#[cfg(test)]
mod tests {
    use super::to_its_error;

    #[test]
    fn a_located_value_keeps_the_digits_its_error_allows() {
        // the double-well Kc pitchfork: rungs spread over 1.5e-5
        assert_eq!(to_its_error(1.461927710, Some(1.5e-5)), "1.46193");
        assert_eq!(to_its_error(0.8202800939, Some(8.2e-9)), "0.820280094");
        // an error that rounds up to the next decade
        assert_eq!(to_its_error(0.123456, Some(9.6e-4)), "0.123");
        assert_eq!(to_its_error(0.123456, Some(9.4e-4)), "0.1235");
        // no ladder: the locator's 8 figures
        assert_eq!(to_its_error(1.461927710, None), "1.4619277");
        assert_eq!(to_its_error(1.461927710, Some(f64::NAN)), "1.4619277");
    }
}
