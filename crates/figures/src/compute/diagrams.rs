//! Figure 8's data: the classified orbit diagrams of four one-parameter
//! sweeps, F ∈ [0, 1], ω ∈ [0.5, 2], Kc ∈ [0, 1.5] and cs ∈ [0, 0.3],
//! each swept three times ([`StartPolicy::ALL`]: fresh starts, forward and
//! backward continuation) with every value classified; and `fig8.csv`, one
//! row per value and sweep (the figure's and the evidence files').

use std::sync::atomic::AtomicBool;

use analysis::{
    certified_orbit_diagram, linspace, AnalysisError, Cancelled, CertifiedDiagramOptions,
    CertifiedOrbit, CertifyOptions, Control, StartPolicy,
};
use model::{FuelSlosh, Params, Variant};
use rayon::prelude::*;

use crate::compute::family::family;
use crate::csv::Csv;
use crate::error::FigureError;
use crate::progress::Progress;
use crate::settings::fig8::{classify, Settings};

/// The swept parameters: JSON name and range.
pub const PANELS: [(&str, f64, f64); 4] = [
    ("f", 0.0, 1.0),
    ("omega", 0.5, 2.0),
    ("k_c", 0.0, 1.5),
    ("c_s", 0.0, 0.3),
];

/// One panel's three sweeps, in [`StartPolicy::ALL`] order.
#[derive(Debug, Clone)]
pub struct Panel {
    /// JSON name of the swept parameter.
    pub name: &'static str,
    /// Its values.
    pub values: Vec<f64>,
    /// One classified orbit per value, for each start policy of
    /// [`StartPolicy::ALL`].
    pub sweeps: Vec<Vec<CertifiedOrbit<4>>>,
}

/// The 12 sweeps of one variant (4 panels × [`StartPolicy::ALL`]) at
/// resolution `s`, every value classified ([`classify`]), run in parallel
/// on the current rayon pool. The audit reads these same panels.
///
/// # Errors
/// An invalid swept parameter value (e.g. a `--params` file that makes
/// one invalid), or cancellation.
pub fn compute(
    p: Params,
    x0: [f64; 4],
    variant: Variant,
    s: Settings,
    progress: &Progress,
    cancel: &AtomicBool,
) -> Result<Vec<Panel>, FigureError> {
    // validate every swept value before computing anything
    let mut axes = Vec::new();
    for (name, a, b) in PANELS {
        let values = linspace(a, b, s.values);
        for &v in &values {
            p.with(name, v)?;
        }
        axes.push((name, family(p, variant, name)?, values));
    }
    let total = (PANELS.len() * StartPolicy::ALL.len() * s.values) as u64;
    let label = format!("fig8 {}", variant.name());
    // 4 panels × 3 policies; fresh sweeps are parallel inside, continuations
    // sequential, so running all 12 on the pool keeps every core busy.
    // Results depend only on the inputs, never on the scheduling.
    let tasks: Vec<(usize, StartPolicy)> = (0..axes.len())
        .flat_map(|i| StartPolicy::ALL.map(|st| (i, st)))
        .collect();
    let results: Vec<Result<Vec<CertifiedOrbit<4>>, AnalysisError>> =
        progress.run(total, &label, cancel, |ctl| {
            tasks
                .par_iter()
                .map(|&(i, start)| {
                    let (_, make, values) = &axes[i];
                    sweep(*make, x0, values, start, &s, ctl)
                })
                .collect()
        });
    let mut results = results.into_iter();
    let mut out = Vec::new();
    for (name, _, values) in axes {
        let sweeps = StartPolicy::ALL
            .iter()
            .map(|_| {
                results
                    .next()
                    .unwrap_or(Err(AnalysisError::Cancelled(Cancelled)))
                    .map_err(FigureError::from)
            })
            .collect::<Result<Vec<_>, _>>()?;
        out.push(Panel {
            name,
            values,
            sweeps,
        });
    }
    Ok(out)
}

/// One sweep of a panel: the family `make` over `values` from `x0` with
/// the start policy `start`, every value classified ([`classify`]) with the
/// windows of `s` (a continued value with the shorter transient).
///
/// # Errors
/// Cancellation, invalid options.
pub fn sweep(
    make: impl Fn(f64) -> FuelSlosh + Sync,
    x0: [f64; 4],
    values: &[f64],
    start: StartPolicy,
    s: &Settings,
    ctl: &Control<'_>,
) -> Result<Vec<CertifiedOrbit<4>>, AnalysisError> {
    let opts = CertifiedDiagramOptions {
        certify: CertifyOptions {
            classify: classify(s),
            ..CertifyOptions::default()
        },
        start,
        continued_transient: Some(s.continued_transient),
    };
    certified_orbit_diagram(values, make, 0.0, x0, &opts, ctl)
}

/// The periodic certificate of a value, if it is certified periodic.
fn periodic(c: &CertifiedOrbit<4>) -> Option<analysis::PeriodicFacts> {
    match c.class {
        analysis::CertifiedClass::Periodic(p) => Some(p),
        _ => None,
    }
}

/// `fig8.csv`: one row per parameter value and sweep kind (section label,
/// λ1, K, range of maxima, and the certified class with its certificate:
/// its period, max |μ|, Newton's residual, the implied λ1, the resolution
/// `c/T`, the window `T` and why undecided).
pub fn summary_csv(panels: &[Panel]) -> String {
    let mut csv = Csv::new(&[
        "parameter",
        "value",
        "sweep",
        "start",
        "label",
        "period",
        "escape_time",
        "transient",
        "return_distance",
        "n_maxima",
        "maxima_min",
        "maxima_max",
        "lambda1",
        "lambda1_sigma",
        "k01",
        "class",
        "class_period",
        "max_mu",
        "newton_residual",
        "implied_lambda1",
        "resolution",
        "window",
        "undecided_because",
    ]);
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let sci = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.4e}"));
    for pn in panels {
        for (start, sw) in StartPolicy::ALL.iter().zip(&pn.sweeps) {
            for (v, c) in pn.values.iter().zip(sw) {
                let o = &c.run.orbit;
                let range = o.maxima_range();
                let escape = o.escape_time();
                let lambda = c.run.lambda1.as_ref();
                csv.row_cells(&[
                    pn.name.to_string(),
                    v.to_string(),
                    start.name().to_string(),
                    if o.continued { "previous" } else { "x0" }.to_string(),
                    o.label.name().to_string(),
                    o.label.period().map_or(String::new(), |n| n.to_string()),
                    opt(escape),
                    o.grid.transient_time().to_string(),
                    o.return_distance
                        .map_or(String::new(), |d| format!("{d:.3e}")),
                    o.maxima.len().to_string(),
                    opt(range.map(|r| r.0)),
                    opt(range.map(|r| r.1)),
                    sci(lambda.map(|l| l.value)),
                    sci(lambda.map(|l| l.sigma)),
                    c.run.k.map_or(String::new(), |k| format!("{k:.3}")),
                    c.class.name().to_string(),
                    c.class.period().map_or(String::new(), |n| n.to_string()),
                    opt(periodic(c).map(|p| p.max_mu)),
                    sci(periodic(c).map(|p| p.newton_residual)),
                    sci(periodic(c).map(|p| p.implied_lambda1)),
                    format!("{:.4e}", c.resolution),
                    c.run.evidence.window.to_string(),
                    c.class.undecided_code().unwrap_or_default(),
                ]);
            }
        }
    }
    csv.into_string()
}
