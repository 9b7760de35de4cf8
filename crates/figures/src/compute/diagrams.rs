//! Figure 8's data: the classified orbit diagrams of four one-parameter
//! sweeps, F ∈ [0, 1], ω ∈ [0.5, 2], Kc ∈ [0, 1.5] and cs ∈ [0, 0.3],
//! each swept three times ([`StartPolicy::ALL`]: fresh starts, forward and
//! backward continuation) with every value classified; and `fig8.csv`, one
//! row per value and sweep (the figure's and the evidence files').

use std::sync::atomic::AtomicBool;

use analysis::{
    classified_orbit_diagram, linspace, AnalysisError, AttractorClass, Cancelled,
    ClassifiedDiagramOptions, ClassifiedOrbit, Control, StartPolicy,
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
    pub sweeps: Vec<Vec<ClassifiedOrbit<4>>>,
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
    let results: Vec<Result<Vec<ClassifiedOrbit<4>>, AnalysisError>> =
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
) -> Result<Vec<ClassifiedOrbit<4>>, AnalysisError> {
    let opts = ClassifiedDiagramOptions {
        classify: classify(s),
        start,
        continued_transient: Some(s.continued_transient),
    };
    classified_orbit_diagram(values, make, 0.0, x0, &opts, ctl)
}

/// `fig8.csv`: one row per parameter value and sweep kind (label, class,
/// λ1, K, range of maxima).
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
        "undecided_because",
    ]);
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let sci = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.4e}"));
    for pn in panels {
        for (start, sw) in StartPolicy::ALL.iter().zip(&pn.sweeps) {
            for (v, c) in pn.values.iter().zip(sw) {
                let o = &c.orbit;
                let range = o.maxima_range();
                let escape = o.escape_time();
                let lambda = c.lambda1.as_ref();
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
                    c.k.map_or(String::new(), |k| format!("{k:.3}")),
                    c.class.name().to_string(),
                    match c.class {
                        AttractorClass::Undecided(u) => u.name().to_string(),
                        _ => String::new(),
                    },
                ]);
            }
        }
    }
    csv.into_string()
}
