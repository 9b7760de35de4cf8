//! Table: convergence evidence for the numbers of the Table 1 tables —
//! every Lyapunov exponent and Kaplan–Yorke dimension of
//! `tables/lyapunov.md`, and the escape time of every variant that
//! escapes, recomputed on a ladder of integrators (RK4 at h, h/2, h/4;
//! DOPRI5 at three tolerances) and judged by the one rule of
//! [`analysis::evidence::convergence`]. Beyond the paper, which reports every number
//! from one integrator at one step.
//!
//! Files: `tables/convergence.md` and `tables/convergence.json`. The
//! Lyapunov table reads the same data (the run's
//! [`EvidenceStore`](crate::EvidenceStore)) and widens the error of any
//! exponent whose integrators disagree; the audit marks a verdict fragile
//! when evaluating it on another rung's spectrum flips it.

use std::collections::BTreeMap;

use analysis::{
    Agreement, ConvergenceStudy, Estimate, Integrator, LyapunovOutcome, QuantityConvergence,
};
use model::{Inputs, ESCAPE_RADIUS};
use serde_json::{json, Value};

use crate::artifact::{generated_by, initial_item, parameters_item, table_files, Artifact};
use crate::compute::convergence::{rule_text, VariantConvergence, SPECTRUM_QUANTITIES};
use crate::error::FigureError;
use crate::job::Job;
use crate::settings::{ConvergenceSettings, Quality};
use crate::text::{json_num, md_table, num, sig, value_pm};

fn verdict_text(q: &QuantityConvergence) -> String {
    match &q.agreement {
        Agreement::Agrees => "agrees".into(),
        Agreement::Disagrees { rung, ratio } => {
            format!(
                "**disagrees** (rung {}, {}× the allowance)",
                rung + 1,
                sig(*ratio, 2)
            )
        }
        Agreement::Missing { rung, reason } => {
            format!("**missing** at rung {} ({reason})", rung + 1)
        }
    }
}

/// D_KY of a rung's spectrum where the exponents' signs fix it
/// ([`analysis::kaplan_yorke_by_signs`], signs by the class rule): "0
/// (exact)" when every exponent is negative, "0–1" when λ1 is not resolved
/// from 0 and the rest are negative; `None` otherwise (the formula's value
/// with its error is shown).
fn ky_by_signs(spectrum: &Result<LyapunovOutcome<4>, String>) -> Option<String> {
    let Ok(LyapunovOutcome::Completed(sp)) = spectrum else {
        return None;
    };
    let rule = crate::settings::class_rule();
    let signs: Vec<std::cmp::Ordering> = sp
        .exponents
        .iter()
        .zip(&sp.uncertainty)
        .map(|(&l, &u)| analysis::exponent_sign(l, u, sp.averaging_time, &rule))
        .collect();
    match analysis::kaplan_yorke_by_signs(&signs, 0)? {
        (a, b) if a == b => Some(format!("{a} (exact)")),
        (a, b) => Some(format!("{a}–{b} (λ within resolution of 0)")),
    }
}

/// The scatter of the rungs' values about their inverse-variance-weighted
/// mean in units of their errors, `χ²/dof = Σ ((vᵢ − m)/σᵢ)² / (n − 1)`:
/// near 1 the rungs are independent samples of one average (trajectories
/// that part on a chaotic attractor), near 0 they follow one trajectory
/// (far tighter than their σ), well above 1 the integrator moves the
/// value. `None` with fewer than two rungs with a positive error.
fn scatter(values: &[Option<Estimate>]) -> Option<f64> {
    let v: Vec<&Estimate> = values
        .iter()
        .flatten()
        .filter(|e| e.error > 0.0 && e.error.is_finite() && e.value.is_finite())
        .collect();
    if v.len() < 2 {
        return None;
    }
    let w: f64 = v.iter().map(|e| e.error.powi(-2)).sum();
    let m = v.iter().map(|e| e.value * e.error.powi(-2)).sum::<f64>() / w;
    let chi2: f64 = v.iter().map(|e| ((e.value - m) / e.error).powi(2)).sum();
    Some(chi2 / (v.len() - 1) as f64)
}

fn cell(e: &Option<Estimate>, average: bool) -> String {
    match e {
        None => "—".into(),
        Some(e) if average => value_pm(e.value, e.error),
        Some(e) => num(e.value, 10),
    }
}

/// The table as Markdown.
pub fn render_markdown(
    inputs: &Inputs,
    quality: Quality,
    s: &ConvergenceSettings,
    rows: &[VariantConvergence],
) -> String {
    let ladder = s.ladder.ladder();
    let names: Vec<String> = ladder.iter().map(Integrator::describe).collect();
    let mut md = String::new();
    md.push_str(
        "# Convergence: the Table 1 numbers recomputed with other integrators and steps\n\n",
    );
    md.push_str(&generated_by("table_convergence", quality, ""));
    md.push_str(&parameters_item(&inputs.params, ""));
    md.push_str(&initial_item(&inputs.initial, ""));
    md.push_str(&format!(
        "* Ladder (rung 1 is the setting every other table reports): {}; DOPRI5 with atol = \
         rtol × {}, on state and tangent vectors together (`analysis::tangent_dopri5`).\n",
        names
            .iter()
            .enumerate()
            .map(|(i, n)| format!("{} `{n}`", i + 1))
            .collect::<Vec<_>>()
            .join(", "),
        num(s.ladder.atol_factor, 3)
    ));
    md.push_str(&format!(
        "* Lyapunov settings on every rung: those of `tables/lyapunov.md` (transient {}, \
         averaging {}, Δt = {}, {} batches, random basis seed 1); only the integrator changes.\n",
        num(s.lyapunov.transient, 6),
        num(s.lyapunov.averaging, 6),
        num(s.lyapunov.reorth_interval, 6),
        s.lyapunov.batches
    ));
    md.push_str(&format!("* Rule: {}\n\n", rule_text(s.ladder.z)));

    md.push_str("## Lyapunov exponents and D_KY of the forced system\n\n");
    md.push_str(
        "Averages on an attractor: trajectories computed with different steps part after a few \
         hundred time units, so the rungs are compared within their statistical errors, and \
         no observed order is given. D_KY is exact where the exponents' signs fix it (by \
         the class rule's sign test: 0 when every exponent is negative, a range when λ1 is not \
         resolved from 0), else Kaplan–Yorke's value with its batch-means error. \
         χ²/dof is the scatter of the rungs about their weighted mean in units of their σ: \
         near 1 they are independent samples of one average (on a chaotic attractor each \
         integrator follows its own trajectory, so a split of 2σ between two rungs is \
         sampling, not discretisation), near 0 they follow one trajectory, well above 1 the \
         integrator moves the value.\n\n",
    );
    let header = format!(
        "variant | quantity | {} | δ | χ²/dof | verdict | reported",
        names
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    // a variant without a reference spectrum gets one row: the outcome of
    // every rung (an integrator that changes the outcome is shown so)
    let spectrum_rows: Vec<(&VariantConvergence, Option<usize>)> = rows
        .iter()
        .flat_map(|r| {
            let js: Vec<Option<usize>> = match r.spectrum.rungs[0] {
                Err(_) => vec![None],
                Ok(_) => (0..SPECTRUM_QUANTITIES.len()).map(Some).collect(),
            };
            js.into_iter().map(move |j| (r, j))
        })
        .collect();
    md.push_str(&md_table(&header, spectrum_rows, |(r, j)| {
        let Some(j) = j else {
            let mut cells = vec![format!("`{}`", r.variant.name()), "all".to_string()];
            cells.extend(r.spectrum.rungs.iter().map(|o| match o {
                Ok(_) => "completed".to_string(),
                Err(reason) => reason.clone(),
            }));
            cells.push("—".into());
            cells.push("—".into());
            cells.push(if r.spectrum.rungs.iter().all(Result::is_err) {
                "no exponents on any rung".into()
            } else {
                "**the outcome depends on the integrator**".into()
            });
            cells.push("—".into());
            return cells;
        };
        let q = &r.spectrum.quantities[j];
        let mut cells = vec![
            format!("`{}`", r.variant.name()),
            SPECTRUM_QUANTITIES[j].to_string(),
        ];
        let dky = SPECTRUM_QUANTITIES[j] == "D_KY";
        let by_signs = |i: usize| dky.then(|| ky_by_signs(&r.spectra[i])).flatten();
        cells.extend(
            q.values
                .iter()
                .enumerate()
                .map(|(i, v)| by_signs(i).unwrap_or_else(|| cell(v, true))),
        );
        cells.push(q.spread.map_or("—".into(), |d| sig(d, 2)));
        cells.push(if by_signs(0).is_some() {
            "—".into()
        } else {
            scatter(&q.values).map_or("—".into(), |x| sig(x, 2))
        });
        cells.push(verdict_text(q));
        cells.push(match (by_signs(0), q.values[0], q.widened_error) {
            (Some(t), _, _) => t,
            (None, Some(v), Some(w)) => value_pm(v.value, w),
            _ => "—".into(),
        });
        cells
    }));

    md.push_str("\n## Escape times from the stated initial condition\n\n");
    md.push_str(&format!(
        "Deterministic: the time the trajectory reaches ‖x‖ = {ESCAPE_RADIUS}, located inside \
         the step (cubic Hermite for RK4, the continuous extension for DOPRI5), with the \
         observed order of the RK4 rungs and the Richardson estimate of rung 1's error (given \
         only where both RK4 differences exceed the difference of the two tightest DOPRI5 \
         rungs, the level to which the reference itself is known, and the order is at most 8, \
         twice RK4's), and the DOPRI5 rungs' own order p in their \
         tolerance (error ∝ rtol^p). Tables and figures report the end of the step that \
         crossed (resolution h).\n\n"
    ));
    let escaping: Vec<&VariantConvergence> = rows.iter().filter(|r| r.escape.is_some()).collect();
    if escaping.is_empty() {
        md.push_str("No variant escapes at Table 1.\n");
    } else {
        let header = format!(
            "variant | reported | {} | observed order (RK4) | Richardson error | DOPRI5 order in rtol | δ | verdict",
            names
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        md.push_str(&md_table(&header, escaping, |r| {
            let st = r.escape.as_ref().expect("filtered");
            let q = &st.quantities[0];
            let reported = match &r.spectra[0] {
                Ok(LyapunovOutcome::Escaped(e)) => num(e.t, 4),
                _ => "—".into(),
            };
            let mut cells = vec![format!("`{}`", r.variant.name()), reported];
            cells.extend(q.values.iter().map(|v| cell(v, false)));
            cells.push(q.observed_order.map_or("—".into(), |p| num(p, 3)));
            cells.push(q.richardson_error.map_or("—".into(), |e| sig(e, 2)));
            cells.push(q.tolerance_order.map_or("—".into(), |p| num(p, 2)));
            cells.push(q.spread.map_or("—".into(), |d| sig(d, 2)));
            cells.push(verdict_text(q));
            cells
        }));
    }

    md.push_str("\n## What needs no ladder, and what is not covered yet\n\n");
    md.push_str(
        "* Equilibria and their eigenvalues (`tables/equilibria.md`) are computed by Newton's \
         method and faer without integrating in time: they carry no discretisation error \
         (their Newton residuals are in that table).\n\
         * The five exponents of the autonomous extension differ from the four above by the \
         exact zero of the phase direction; they are not recomputed here.\n\
         * On ladders of their own: the bifurcation points located by continuation \
         (`tables/bifurcations.md`) and λ1 at Figure 7's spot values \
         (`tables/fig7_convergence.md`). Not on a ladder: the sweeps of Figures 7 and 8 \
         themselves (one integrator per value) and Figure 6's fitted growth rate.\n",
    );
    md
}

fn study_json(st: &ConvergenceStudy, names: &[&str]) -> Value {
    json!({
        "ladder": st.ladder.iter().map(Integrator::describe).collect::<Vec<_>>(),
        "rungs_without_values": st.rungs.iter().enumerate().filter_map(|(i, r)| r.as_ref().err().map(|e| json!({"rung": i + 1, "reason": e}))).collect::<Vec<_>>(),
        "quantities": st.quantities.iter().zip(names).map(|(q, n)| json!({
            "quantity": n,
            "values": q.values.iter().map(|v| v.map(|v| json!({"value": json_num(v.value), "error": json_num(v.error)}))).collect::<Vec<_>>(),
            "observed_order": q.observed_order.map(json_num),
            "richardson_error": q.richardson_error.map(json_num),
            "tolerance_order": q.tolerance_order.map(json_num),
            "spread": q.spread.map(json_num),
            "worst_ratio": q.worst_ratio.map(json_num),
            "agreement": q.agreement.name(),
            "widened_error": q.widened_error.map(json_num),
        })).collect::<Vec<_>>(),
    })
}

/// The table as JSON (full precision).
pub fn render_json(
    inputs: &Inputs,
    quality: Quality,
    s: &ConvergenceSettings,
    rows: &[VariantConvergence],
) -> Value {
    json!({
        "table": "convergence",
        "quality": quality,
        "parameters": inputs,
        "initial_condition": inputs.initial.to_array(),
        "rule": rule_text(s.ladder.z),
        "settings": {
            "ladder": s.ladder.ladder().iter().map(Integrator::describe).collect::<Vec<_>>(),
            "atol_factor": s.ladder.atol_factor,
            "z": s.ladder.z,
            "transient": s.lyapunov.transient,
            "averaging": s.lyapunov.averaging,
            "reorth_interval": s.lyapunov.reorth_interval,
            "batches": s.lyapunov.batches,
            "escape_radius": ESCAPE_RADIUS,
        },
        "variants": rows.iter().map(|r| json!({
            "variant": r.variant.name(),
            "spectrum": study_json(&r.spectrum, &SPECTRUM_QUANTITIES),
            "escape_time": r.escape.as_ref().map(|st| study_json(st, &["escape_time"])),
        })).collect::<Vec<_>>(),
    })
}

/// The convergence table (registry id `convergence`).
#[derive(Debug, Clone, Copy)]
pub struct ConvergenceTable;

impl Artifact for ConvergenceTable {
    const REPRODUCES: &'static str = "Beyond the paper: the Table 1 exponents, dimensions and escape times recomputed with RK4 at h, h/2, h/4 and DOPRI5 at three tolerances, judged by one rule";
    type Settings = ConvergenceSettings;
    type Data = Vec<VariantConvergence>;
    /// Per variant: the verdict of each quantity.
    type Summary = BTreeMap<&'static str, BTreeMap<&'static str, &'static str>>;

    fn settings(quality: Quality) -> ConvergenceSettings {
        crate::settings::convergence(quality)
    }

    fn compute(job: &Job<'_>, _: &ConvergenceSettings) -> Result<Self::Data, FigureError> {
        job.convergence().cloned()
    }

    fn render(
        job: &Job<'_>,
        s: &ConvergenceSettings,
        rows: &Self::Data,
    ) -> Result<(Vec<String>, Self::Summary), FigureError> {
        let inputs = job.inputs();
        let md = render_markdown(&inputs, job.quality, s, rows);
        let js = render_json(&inputs, job.quality, s, rows);
        let files = table_files(job, "convergence", &md, &js)?;
        let summary = rows
            .iter()
            .map(|r| {
                let mut m: BTreeMap<&'static str, &'static str> = SPECTRUM_QUANTITIES
                    .iter()
                    .zip(&r.spectrum.quantities)
                    .map(|(n, q)| (*n, q.agreement.name()))
                    .collect();
                if let Some(st) = &r.escape {
                    m.insert("escape_time", st.quantities[0].agreement.name());
                }
                (r.variant.name(), m)
            })
            .collect();
        Ok((files, summary))
    }
}

#[cfg(test)]
mod tests {
    use super::{scatter, Estimate};

    fn e(value: f64, error: f64) -> Option<Estimate> {
        Some(Estimate { value, error })
    }

    #[test]
    fn the_scatter_of_the_rungs_is_in_units_of_their_errors() {
        // ±1σ about the mean: χ² = 2 over 1 degree of freedom
        assert_eq!(scatter(&[e(1.0, 1.0), e(3.0, 1.0)]), Some(2.0));
        // one trajectory: far tighter than σ
        let tight = scatter(&[e(0.5, 0.1), e(0.5 + 1e-9, 0.1), e(0.5, 0.1)]).unwrap();
        assert!(tight < 1e-12, "{tight}");
        // the weighted mean: a precise rung pulls it, an imprecise one scatters
        // (m = 0.4: (0.4/1)² + (1.6/2)² = 0.8)
        let pulled = scatter(&[e(0.0, 1.0), e(2.0, 2.0)]).unwrap();
        assert!((pulled - 0.8).abs() < 1e-15, "{pulled}");
        // a missing rung or an error of 0 does not count
        assert_eq!(scatter(&[e(1.0, 1.0), None, e(2.0, 0.0)]), None);
    }
}
