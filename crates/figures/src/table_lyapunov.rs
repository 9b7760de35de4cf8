//! Table: the Lyapunov spectrum at the Table 1 parameters for **every**
//! model variant — exponents with uncertainties, their sum against the
//! time-averaged divergence, and the Kaplan–Yorke dimension — for the
//! forced 4-D system and for its autonomous extension (forcing phase as a
//! fifth state). Reproduces the paper's "Quantifying Chaos" section.
//!
//! Files: `tables/lyapunov.md` (the table, with its method, settings and
//! precision stated) and `tables/lyapunov.json` (the same at full
//! precision, with batch estimates). A variant whose trajectory escapes
//! (the printed model, at t ≈ 8.5) is reported as escaped with its escape
//! time; it has no exponents.
//!
//! # Precision
//! Each exponent is rounded to the decimal place of the first significant
//! figure of its uncertainty (the batch-means standard error; see
//! [`analysis::spectrum::lyapunov`]), never finer than [`MAX_DECIMALS`]; see
//! [`value_pm`].

use std::collections::BTreeMap;

use analysis::{
    kaplan_yorke_with_uncertainty, Agreement, LyapunovOptions, LyapunovOutcome, QuantityConvergence,
};
use model::{Inputs, Variant, ESCAPE_RADIUS};
use serde_json::{json, Value};

use crate::artifact::{generated_by, initial_item, parameters_item, table_files, Artifact};
use crate::compute::convergence::{rule_text, VariantConvergence};
use crate::compute::spectra::{self, VariantSpectra};
use crate::error::FigureError;
use crate::job::Job;
use crate::settings::Quality;
use crate::text::{
    fixed, json_num, json_nums, magnitude_bound, md_table, num, sig, value_pm, MAX_DECIMALS,
};

fn outcome_text(o: &LyapunovOutcome<4>) -> String {
    match o {
        LyapunovOutcome::Completed(_) => "completed".into(),
        LyapunovOutcome::Escaped(e) => {
            format!("escaped at t = {} (‖x‖ > {ESCAPE_RADIUS})", num(e.t, 4))
        }
        LyapunovOutcome::TangentBreakdown { t } => {
            format!("tangent breakdown at t = {}", num(*t, 4))
        }
    }
}

fn spectrum_cells(
    o: &LyapunovOutcome<4>,
    n: usize,
    conv: Option<&VariantConvergence>,
) -> Vec<String> {
    match o.spectrum() {
        Some(s) => {
            let mut cells: Vec<String> = s
                .exponents
                .iter()
                .zip(&s.uncertainty)
                .enumerate()
                .map(|(j, (l, u))| widened(*l, *u, conv.map(|c| c.exponent(j))))
                .collect();
            let sum: f64 = s.exponents.iter().sum();
            let smd = s.sum_minus_divergence.unwrap_or(f64::NAN);
            let (d, du) = kaplan_yorke_with_uncertainty(s);
            cells.push(fixed(sum, MAX_DECIMALS));
            cells.push(num(s.divergence, 6));
            cells.push(magnitude_bound(smd));
            // every batch gives the same integer (no partial sum near zero):
            // exact
            cells.push(if du == 0.0 && d.fract() == 0.0 {
                format!("{d}")
            } else {
                value_pm(d, du)
            });
            cells
        }
        None => vec!["—".to_string(); n + 4],
    }
}

/// `l ± u`, or `l ± widened†` when the convergence study of this exponent
/// says its integrators disagree (the rule of [`analysis::evidence::convergence`]).
fn widened(l: f64, u: f64, q: Option<&QuantityConvergence>) -> String {
    match q {
        Some(q) if q.agreement != Agreement::Agrees => match q.widened_error {
            Some(w) if q.values[0].is_some_and(|v| v.value == l) => format!("{}†", value_pm(l, w)),
            _ => value_pm(l, u),
        },
        _ => value_pm(l, u),
    }
}

/// One Markdown table of `n` exponents per variant: header, rule, a row
/// per variant with the spectrum `pick` chooses (with `conv`, the forced
/// exponents' errors widened where the integrators disagree).
fn spectrum_table(
    md: &mut String,
    rows: &[VariantSpectra],
    n: usize,
    pick: fn(&VariantSpectra) -> &LyapunovOutcome<4>,
    conv: Option<&[VariantConvergence]>,
) {
    let lambdas: Vec<String> = (1..=n).map(|i| format!("λ{i}")).collect();
    let header = format!(
        "variant | outcome | {} | Σλ | ⟨∇·f⟩ | Σλ − ⟨∇·f⟩ | D_KY",
        lambdas.join(" | ")
    );
    md.push_str(&md_table(&header, rows, |r| {
        let o = pick(r);
        let mut cells = vec![format!("`{}`", r.variant.name()), outcome_text(o)];
        let c = conv.and_then(|c| c.iter().find(|c| c.variant == r.variant));
        cells.extend(spectrum_cells(o, n, c));
        cells
    }));
}

/// The table as Markdown; with `conv` (the convergence table's ladders),
/// a forced exponent whose integrators disagree is shown with its widened
/// error and `†`, and a section says how each variant fared.
pub fn render_markdown(
    inputs: &Inputs,
    quality: Quality,
    opts: &LyapunovOptions,
    rows: &[VariantSpectra],
    conv: Option<&[VariantConvergence]>,
) -> String {
    let mut md = String::new();
    md.push_str("# Lyapunov spectra at Table 1, every model variant\n\n");
    md.push_str(&generated_by("table_lyapunov", quality, ""));
    md.push_str(&parameters_item(&inputs.params, ""));
    md.push_str(&initial_item(
        &inputs.initial,
        " (the condition stated after Table 1)",
    ));
    md.push_str(&format!(
        "* Method: Benettin et al. (1980) / Geist et al. (1990): state and tangent vectors by \
         classical RK4 (h = {}), tangent vectors re-orthonormalised by modified Gram–Schmidt \
         every Δt = {}, transient {} then averaging over {} time units, random orthonormal \
         initial basis (seed 1), escape when ‖x‖ > {ESCAPE_RADIUS}.\n",
        num(opts.dt, 6),
        num(opts.reorth_interval, 6),
        num(opts.transient, 6),
        num(opts.averaging, 6)
    ));
    md.push_str(&format!(
        "* Uncertainty (±): standard error of the mean over {} equal batches of the averaging \
         window (batch means); for D_KY, the standard error of the batch spectra's dimensions.\n\n",
        opts.batches
    ));

    md.push_str("## The forced system, Eq. (1): four exponents\n\n");
    spectrum_table(&mut md, rows, 4, |r| &r.forced, conv);
    md.push_str("\n## Autonomous extension (forcing phase as a fifth state): five exponents\n\n");
    spectrum_table(&mut md, rows, 5, |r| &r.extended, None);
    if let Some(conv) = conv {
        md.push_str(&discretisation_section(conv));
    }

    md.push_str("\n## Precision\n\n");
    md.push_str(&format!(
        "Each exponent and dimension is given to the decimal place of the first significant \
         figure of its uncertainty (never more than {MAX_DECIMALS} decimals; `<1e-{MAX_DECIMALS}` \
         marks an uncertainty below that): more digits would be noise of the finite averaging \
         window. A chaotic trajectory computed on another platform (another libm, no FMA) \
         departs from this one after a few hundred time units and samples the same attractor \
         differently, so a rerun there is expected to agree within about twice the stated \
         uncertainty, not digit for digit. Σλ is shown to {MAX_DECIMALS} decimals because it is \
         fixed by the volume contraction, not by sampling; Σλ − ⟨∇·f⟩ (the accuracy check: \
         zero in exact arithmetic) is shown as an order of magnitude; ⟨∇·f⟩ is the divergence \
         averaged over the window (for this model it is the constant −2ζωn − cs).\n"
    ));

    md.push_str("\n## Reading\n\n");
    md.push_str(
        "* A forced system has no guaranteed zero exponent: its four exponents are those of the \
         stroboscopic (period-2π/ω) map. Its autonomous extension has five, one of which is \
         exactly zero (the phase direction); with a random initial basis it appears in its \
         rank, not last. A statement that \"λ2 ≈ 0 as expected for a forced system, one \
         exponent corresponding to the phase of the drive\" can only refer to the five-exponent \
         spectrum; the four exponents of Eq. (1) need no zero. Both spectra have the same sum.\n\
         * D_KY of the four-exponent spectrum is the dimension of the attractor of the \
         stroboscopic map; that of the extension is the dimension of the flow's attractor in \
         (x, phase) space, one more when λ1 > 0. When a partial sum of exponents is zero within \
         its uncertainty (a periodic or quasi-periodic state, λ1 ≈ 0) D_KY jumps by one across \
         that zero and is ill-conditioned; its uncertainty then shows it.\n\n",
    );
    md.push_str("## Variants\n\n");
    for r in rows {
        let spec = r.variant.spec();
        md.push_str(&format!("* `{}` — {}\n", spec.name, spec.summary));
    }
    md
}

/// How the forced exponents fared on the convergence ladder.
fn discretisation_section(conv: &[VariantConvergence]) -> String {
    let mut md = String::from("\n## Discretisation\n\n");
    md.push_str(&format!(
        "Every forced exponent above was recomputed with RK4 at h/2 and h/4 and with DOPRI5 at \
         three tolerances (`tables/convergence.md`). Rule: {}\n\n",
        rule_text(conv.first().map_or(3.0, |c| c.spectrum.z))
    ));
    for c in conv {
        let qs = &c.spectrum.quantities[..4];
        let line = if qs.iter().all(|q| q.values[0].is_none()) {
            "no exponents on rung 1 (see the escape times in `tables/convergence.md`)".to_string()
        } else {
            let bad: Vec<String> = qs
                .iter()
                .enumerate()
                .filter(|(_, q)| q.agreement != Agreement::Agrees)
                .map(|(j, q)| format!("λ{} ({})", j + 1, q.agreement.name()))
                .collect();
            let spread = qs.iter().filter_map(|q| q.spread).fold(0.0, f64::max);
            if bad.is_empty() {
                format!(
                    "every integrator agrees within the rule (largest spread {})",
                    sig(spread, 2)
                )
            } else {
                format!("† widened: {}", bad.join(", "))
            }
        };
        md.push_str(&format!("* `{}`: {line}.\n", c.variant.name()));
    }
    md
}

fn spectrum_json(o: &LyapunovOutcome<4>) -> Value {
    match o {
        LyapunovOutcome::Completed(s) => {
            let (d, du) = kaplan_yorke_with_uncertainty(s);
            // every number through `json_num`: a non-finite one is written as
            // a missing value with its reason, never as `null`
            json!({
                "outcome": "completed",
                "exponents": json_nums(&s.exponents),
                "uncertainty": json_nums(&s.uncertainty),
                "batch_means": s.batch_means.iter().map(|b| json_nums(b)).collect::<Vec<_>>(),
                "sum": json_num(s.exponents.iter().sum::<f64>()),
                "divergence": json_num(s.divergence),
                "sum_minus_divergence": s.sum_minus_divergence.map(json_num),
                "kaplan_yorke_dimension": json_num(d),
                "kaplan_yorke_uncertainty": json_num(du),
                "transient_time": json_num(s.transient_time),
                "averaging_time": json_num(s.averaging_time),
            })
        }
        LyapunovOutcome::Escaped(e) => json!({
            "outcome": "escaped",
            "escape_time": json_num(e.t),
            "escape_reason": e.reason.to_string(),
            "last_state": json_nums(&e.last_state),
        }),
        LyapunovOutcome::TangentBreakdown { t } => json!({
            "outcome": "tangent_breakdown",
            "time": json_num(*t),
        }),
    }
}

/// The table as JSON (full precision); with `conv`, each forced spectrum
/// gains its discretisation spreads, agreements and reported errors.
pub fn render_json(
    inputs: &Inputs,
    quality: Quality,
    opts: &LyapunovOptions,
    rows: &[VariantSpectra],
    conv: Option<&[VariantConvergence]>,
) -> Value {
    json!({
        "table": "lyapunov",
        "quality": quality,
        "parameters": inputs,
        "initial_condition": inputs.initial.to_array(),
        "settings": {
            "method": "Benettin et al. 1980 / Geist et al. 1990; RK4; modified Gram-Schmidt",
            "dt": opts.dt,
            "reorth_interval": opts.reorth_interval,
            "transient": opts.transient,
            "averaging": opts.averaging,
            "batches": opts.batches,
            "initial_basis": "random orthonormal, seed 1",
            "escape_radius": ESCAPE_RADIUS,
            "uncertainty": "standard error of batch means",
        },
        "variants": rows.iter().map(|r| {
            let c = conv.and_then(|c| c.iter().find(|c| c.variant == r.variant));
            json!({
                "variant": r.variant.name(),
                "forced": spectrum_json(&r.forced),
                "forced_discretisation": c.map(|c| {
                    let qs = &c.spectrum.quantities[..4];
                    json!({
                        "spread": qs.iter().map(|q| q.spread.map(json_num)).collect::<Vec<_>>(),
                        "agreement": qs.iter().map(|q| q.agreement.name()).collect::<Vec<_>>(),
                        "reported_uncertainty": qs.iter().map(|q| q.widened_error.map(json_num)).collect::<Vec<_>>(),
                    })
                }),
                "autonomous_extension": spectrum_json(&r.extended),
            })
        }).collect::<Vec<_>>(),
    })
}

/// The Lyapunov table (registry id `lyapunov`).
#[derive(Debug, Clone, Copy)]
pub struct LyapunovTable;

/// The manifest facts of one variant's forced spectrum.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum ForcedSummary {
    /// λ1 and its uncertainty.
    Completed {
        /// λ1.
        lambda1: f64,
        /// Its batch-means standard error.
        lambda1_uncertainty: f64,
    },
    /// The trajectory escaped.
    Escaped {
        /// Escape time.
        escape_time: f64,
        /// Why.
        escape_reason: String,
        /// The last finite state.
        last_state: [f64; 4],
    },
    /// The tangent vectors broke down.
    TangentBreakdown {
        /// Detection time.
        time: f64,
    },
}

impl ForcedSummary {
    fn new(o: &LyapunovOutcome<4>) -> Self {
        match o {
            LyapunovOutcome::Completed(s) => Self::Completed {
                lambda1: s.exponents[0],
                lambda1_uncertainty: s.uncertainty[0],
            },
            LyapunovOutcome::Escaped(e) => Self::Escaped {
                escape_time: e.t,
                escape_reason: e.reason.to_string(),
                last_state: e.last_state,
            },
            LyapunovOutcome::TangentBreakdown { t } => Self::TangentBreakdown { time: *t },
        }
    }
}

impl Artifact for LyapunovTable {
    const REPRODUCES: &'static str = "Lyapunov spectrum, Σλ vs divergence and Kaplan–Yorke dimension at Table 1, every variant (\"Quantifying Chaos\")";
    type Settings = LyapunovOptions;
    /// The spectra and the convergence ladders (from the run's store).
    type Data = (Vec<VariantSpectra>, Vec<VariantConvergence>);
    /// The forced spectrum of each variant, keyed by its name.
    type Summary = BTreeMap<&'static str, ForcedSummary>;

    fn settings(quality: Quality) -> LyapunovOptions {
        crate::settings::lyapunov(quality)
    }

    fn compute(job: &Job<'_>, opts: &LyapunovOptions) -> Result<Self::Data, FigureError> {
        let x0 = job.initial.to_array();
        let n = 2 * Variant::ALL.len() as u64;
        let rows = job.progress.run(n, "lyapunov", job.cancel, |ctl| {
            spectra::compute(&job.params, x0, opts, ctl)
        })?;
        job.evidence.spectra.keep(rows.clone());
        let conv = job.convergence()?.clone();
        Ok((rows, conv))
    }

    fn render(
        job: &Job<'_>,
        opts: &LyapunovOptions,
        (rows, conv): &Self::Data,
    ) -> Result<(Vec<String>, Self::Summary), FigureError> {
        let inputs = job.inputs();
        let md = render_markdown(&inputs, job.quality, opts, rows, Some(conv));
        let js = render_json(&inputs, job.quality, opts, rows, Some(conv));
        let files = table_files(job, "lyapunov", &md, &js)?;
        let summary = rows
            .iter()
            .map(|r| (r.variant.name(), ForcedSummary::new(&r.forced)))
            .collect();
        Ok((files, summary))
    }
}

#[cfg(test)]
mod non_finite_tests {
    use super::*;

    fn convergence(agreement: Agreement, reference: f64) -> QuantityConvergence {
        QuantityConvergence {
            kind: analysis::QuantityKind::Average,
            values: vec![Some(analysis::Estimate {
                value: reference,
                error: 0.002,
            })],
            observed_order: None,
            tolerance_order: None,
            richardson_error: None,
            spread: Some(0.01),
            worst_ratio: Some(1.7),
            widened_error: Some(0.002f64.hypot(0.01)),
            agreement,
        }
    }

    #[test]
    fn an_exponent_whose_integrators_disagree_is_widened_and_marked() {
        let agrees = convergence(Agreement::Agrees, 0.16);
        let disagrees = convergence(
            Agreement::Disagrees {
                rung: 4,
                ratio: 1.7,
            },
            0.16,
        );
        assert_eq!(widened(0.16, 0.002, None), "0.160 ± 0.002");
        assert_eq!(widened(0.16, 0.002, Some(&agrees)), "0.160 ± 0.002");
        assert_eq!(widened(0.16, 0.002, Some(&disagrees)), "0.16 ± 0.01†");
        // a study of another spectrum (other settings) is not applied
        let other = convergence(
            Agreement::Disagrees {
                rung: 4,
                ratio: 1.7,
            },
            0.15,
        );
        assert_eq!(widened(0.16, 0.002, Some(&other)), "0.160 ± 0.002");
    }

    #[test]
    fn a_non_finite_number_is_written_as_missing_never_null() {
        // a NaN exponent (and batch mean), an infinite divergence, a NaN sum
        let s = spectra::made_up([0.1, f64::NAN, -0.1, -0.2], f64::INFINITY, f64::NAN);
        let text = spectrum_json(&LyapunovOutcome::Completed(s)).to_string();
        assert!(!text.contains("null") && !text.contains("NaN"), "{text}");
        assert!(text.contains("missing"), "{text}");
    }
}
