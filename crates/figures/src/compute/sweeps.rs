//! Figure 7's data: the Lyapunov spectrum of the forced system at every
//! value of four one-parameter sweeps, F ∈ [0, 1], ζ ∈ [0, 0.2],
//! Kc ∈ [0, 1.5] and ωs ∈ [0.5, 3], each value from the stated initial
//! condition, and the panel CSVs that hold it (the figure's and the
//! evidence files').

use analysis::{linspace, lyapunov_spectrum, sweep, Control, LyapunovOptions, LyapunovOutcome};
use model::{FuelSlosh, Params};

use crate::csv::Csv;
use crate::error::FigureError;

/// One panel: parameter (JSON name), symbol, unit, range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    /// Panel letter.
    pub letter: char,
    /// JSON name of the parameter (see `model::FIELDS`).
    pub field: &'static str,
    /// The paper's symbol.
    pub symbol: &'static str,
    /// Unit for the axis label.
    pub unit: &'static str,
    /// Swept range, inclusive.
    pub range: (f64, f64),
}

/// The four panels of Figure 7.
pub const PANELS: [Panel; 4] = [
    Panel {
        letter: 'a',
        field: "f",
        symbol: "F",
        unit: "rad/s²",
        range: (0.0, 1.0),
    },
    Panel {
        letter: 'b',
        field: "zeta",
        symbol: "ζ",
        unit: "1",
        range: (0.0, 0.2),
    },
    Panel {
        letter: 'c',
        field: "k_c",
        symbol: "Kc",
        unit: "1/s²",
        range: (0.0, 1.5),
    },
    Panel {
        letter: 'd',
        field: "omega_s",
        symbol: "ωs",
        unit: "rad/s",
        range: (0.5, 3.0),
    },
];

/// The result at one parameter value.
#[derive(Debug, Clone, PartialEq)]
pub enum Point {
    /// Exponents and their uncertainties.
    Spectrum {
        /// λ1..λ4.
        exponents: [f64; 4],
        /// Batch-means standard errors.
        uncertainty: [f64; 4],
        /// λ1 and its standard error from the first half of the batches
        /// (the averaging window halved: the audit's check that a verdict
        /// does not hang on the window).
        lambda1_half: [f64; 2],
    },
    /// The trajectory escaped at this time: no exponents.
    Escaped {
        /// Escape time.
        t: f64,
    },
    /// The tangent vectors broke down at this time: no exponents.
    Breakdown {
        /// Detection time.
        t: f64,
    },
}

/// One panel's values and results.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelResult {
    /// The panel.
    pub panel: Panel,
    /// Parameter values.
    pub values: Vec<f64>,
    /// Results, in the order of `values`.
    pub points: Vec<Point>,
}

/// Compute all four panels for `variant` (one parallel sweep over every
/// value of every panel).
///
/// # Errors
/// [`FigureError::Params`] if a swept value is invalid for the model,
/// [`FigureError::Cancelled`], or analysis errors for bad options.
pub fn compute(
    params: &Params,
    x0: [f64; 4],
    variant: model::Variant,
    n: usize,
    opts: &LyapunovOptions,
    ctl: &Control<'_>,
) -> Result<Vec<PanelResult>, FigureError> {
    let per_panel: Vec<Vec<f64>> = PANELS
        .iter()
        .map(|p| linspace(p.range.0, p.range.1, n))
        .collect();
    // validate every point before computing anything
    let mut systems = Vec::with_capacity(4 * n);
    for (panel, values) in PANELS.iter().zip(&per_panel) {
        for &v in values {
            systems.push(FuelSlosh::new(&params.with(panel.field, v)?, variant));
        }
    }
    let flat: Vec<f64> = per_panel.iter().flatten().copied().collect();
    let runs = sweep(
        &flat,
        |i, _| lyapunov_spectrum(&systems[i], 0.0, x0, opts),
        ctl,
    )
    .map_err(|_| FigureError::Cancelled)?;
    let mut points = Vec::with_capacity(runs.len());
    for r in runs {
        points.push(match r? {
            LyapunovOutcome::Completed(s) => Point::Spectrum {
                exponents: std::array::from_fn(|j| s.exponents[j]),
                uncertainty: std::array::from_fn(|j| s.uncertainty[j]),
                lambda1_half: {
                    let (l, u, _) = s.first_half(0);
                    [l, u]
                },
            },
            LyapunovOutcome::Escaped(e) => Point::Escaped { t: e.t },
            LyapunovOutcome::TangentBreakdown { t } => Point::Breakdown { t },
        });
    }
    let mut points = points.into_iter();
    Ok(PANELS
        .iter()
        .zip(per_panel)
        .map(|(panel, values)| PanelResult {
            panel: *panel,
            points: points.by_ref().take(values.len()).collect(),
            values,
        })
        .collect())
}

/// Every panel's CSV with its file name (`fig7a_f.csv` …).
pub fn panel_csvs(panels: &[PanelResult]) -> Vec<(String, String)> {
    panels
        .iter()
        .map(|r| {
            (
                format!("fig7{}_{}.csv", r.panel.letter, r.panel.field),
                panel_csv(r),
            )
        })
        .collect()
}

/// One panel's CSV.
pub fn panel_csv(r: &PanelResult) -> String {
    let mut csv = Csv::new(&[
        r.panel.field,
        "outcome",
        "escape_time",
        "lambda1",
        "lambda2",
        "lambda3",
        "lambda4",
        "uncertainty1",
        "uncertainty2",
        "uncertainty3",
        "uncertainty4",
    ]);
    for (v, p) in r.values.iter().zip(&r.points) {
        let mut cells = vec![v.to_string()];
        match p {
            Point::Spectrum {
                exponents,
                uncertainty,
                ..
            } => {
                cells.push("completed".into());
                cells.push(String::new());
                cells.extend(exponents.iter().chain(uncertainty).map(|x| x.to_string()));
            }
            Point::Escaped { t } | Point::Breakdown { t } => {
                cells.push(
                    if matches!(p, Point::Escaped { .. }) {
                        "escaped"
                    } else {
                        "tangent_breakdown"
                    }
                    .into(),
                );
                cells.push(t.to_string());
                cells.extend(std::iter::repeat_n(String::new(), 8));
            }
        }
        csv.row_cells(&cells);
    }
    csv.into_string()
}
