//! Figure 8's orbit diagrams read as runs of certified classes: the panel
//! of a swept parameter, its per-value classes under the knobs' rule, the
//! runs of equal classes in words, the per-variant wrapper with the escape
//! rule, and the one onset rule (periodic values, then a chaotic run) the
//! F panel (`fig8a.dense_cloud`) and the slosh-damping panel
//! (`fig8d.cs_onset`) share.

use analysis::{label_runs, AttractorClass, CertifiedOrbit, LabelRun};

use super::context::Context;
use super::criteria::{self, class_rule, decided_runs, onset, ClassRun, Knobs};
use super::hair::{self, Judged};
use super::verdict::{verdict_if, Finding, Findings, Verdict};
use crate::compute::diagrams::Panel;
use crate::text::sig;

/// The panel of a swept parameter.
pub(super) fn panel<'p>(panels: &'p [Panel], name: &str) -> &'p Panel {
    panels
        .iter()
        .find(|p| p.name == name)
        .expect("every Fig. 8 parameter is swept")
}

/// The section-period runs of a sweep.
pub(super) fn runs(orbits: &[CertifiedOrbit<4>]) -> Vec<LabelRun> {
    label_runs(orbits.iter().map(|o| &o.run.orbit.label))
}

/// The certified classes of a sweep re-read under the knobs' rule (the
/// halved window when asked) on the facts certification established.
pub(super) fn classes(sweep: &[CertifiedOrbit<4>], k: &Knobs) -> Vec<AttractorClass> {
    let rule = class_rule(k);
    let halved = k.halved();
    sweep
        .iter()
        .map(|c| {
            let e = if halved {
                c.run.halved_evidence()
            } else {
                c.run.evidence
            };
            analysis::decide(&e, &c.facts, &rule).attractor_class()
        })
        .collect()
}

/// "periodic on [0, 0.08]; chaotic on [0.09, 1]" (at most `max` runs).
pub(super) fn describe(values: &[f64], runs: &[ClassRun], max: usize) -> String {
    let mut parts: Vec<String> = runs
        .iter()
        .take(max)
        .map(|r| {
            format!(
                "{} on [{}, {}]",
                r.class,
                sig(values[r.first], 3),
                sig(values[r.last], 3)
            )
        })
        .collect();
    if runs.len() > max {
        parts.push(format!("… ({} runs)", runs.len()));
    }
    parts.join("; ")
}

/// Per variant on one panel; a panel whose every value escapes by the
/// escape rule.
pub(super) fn per_panel<J: Into<Judged>>(
    ctx: &Context<'_>,
    name: &str,
    f: impl Fn(&Panel) -> J,
) -> Findings {
    ctx.variants()
        .iter()
        .map(|&v| {
            let p = panel(ctx.bifurcation(v)?, name);
            if p.sweeps
                .iter()
                .flatten()
                .all(|c| c.run.orbit.escape.is_some())
            {
                let sym = model::field(name).map_or(name, |f| f.symbol);
                return Ok(criteria::all_escape(
                    v,
                    p.values.len(),
                    &format!("{sym}, in every sweep kind"),
                    ctx.start_name(),
                ));
            }
            let j: Judged = f(p).into();
            Ok(Finding::of(v, verdict_if(j.ok), j.reproduced, j.reason).fragile_by(j.hair))
        })
        .collect()
}

/// The onset rule on the fresh sweep of panel `name`: periodic values,
/// then a chaotic run of at least `min_run_share` of the values.
pub(super) fn onset_on_panel(ctx: &Context<'_>, k: &Knobs, name: &str) -> Findings {
    let share = k.cutoff("min_run_share", criteria::MIN_RUN_SHARE);
    let sym = model::field(name).map_or(name, |f| f.symbol);
    per_panel(ctx, name, |p| {
        let c = classes(&p.sweeps[0], k);
        let r = decided_runs(&c);
        let min_len = ((share * p.values.len() as f64).round() as usize).max(2);
        let run = onset(&c, min_len);
        let ok = run.is_some();
        Judged {
            ok,
            hair: one_value_decides(k, &p.values, sym, &c, ok, |c| onset(c, min_len).is_some()),
            reproduced:
            match run {
                Some(x) => format!(
                    "chaotic from {sym} = {} (to {})",
                    sig(p.values[x.first], 3),
                    sig(p.values[x.last], 3)
                ),
                None => "no onset of chaos after periodic values".into(),
            },
            reason: format!(
                "fresh starts: {} (needed: periodic values, then a chaotic run of ≥ {min_len} values)",
                if r.is_empty() {
                    "every value undecided".to_string()
                } else {
                    describe(&p.values, &r, 5)
                }
            ),
        }
    })
}

/// The margin rule on one value ([`hair::rests_on_one`]) for a test on the
/// per-value classes of a sweep: `test` run with each interior value's
/// class left out, at the nominal knobs only (a moved evaluation's mark
/// is never kept).
pub(super) fn one_value_decides(
    k: &Knobs,
    values: &[f64],
    sym: &str,
    classes: &[AttractorClass],
    nominal: bool,
    test: impl Fn(&[AttractorClass]) -> bool,
) -> Option<(String, Verdict)> {
    if !k.is_nominal() {
        return None;
    }
    hair::rests_on_one(
        classes.len(),
        nominal,
        |i| Ok::<bool, std::convert::Infallible>(test(&hair::without(classes, i))),
        |i| format!("{sym} = {}", sig(values[i], 3)),
    )
    .unwrap_or_else(|e| match e {})
}
