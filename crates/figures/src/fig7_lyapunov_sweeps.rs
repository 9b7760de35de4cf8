//! Figure 7: the Lyapunov spectrum versus four parameters — (a) forcing
//! amplitude F ∈ [0, 1], (b) damping ratio ζ ∈ [0, 0.2], (c) slosh-to-pitch
//! coupling Kc ∈ [0, 1.5], (d) slosh frequency ωs ∈ [0.5, 3] — each varied
//! alone, every other parameter at Table 1 (or `--params`).
//!
//! Each panel shows the four exponents of the forced system (Eq. 1) as
//! lines and marks λ = 0. (The autonomous extension would add an exactly
//! zero fifth exponent at every parameter value; it carries no information
//! and is not drawn — see [`analysis::spectrum::lyapunov`].) Every parameter value
//! starts afresh from the stated initial condition of `job.params`; a value
//! whose trajectory escapes has no exponents: it is marked as escaped below
//! the curves, the lines break there, and its CSV row says `escaped` with
//! the escape time and empty exponent cells.
//!
//! Files: `<variant>/fig7.png`, `fig7.svg`, and one CSV per panel,
//! `fig7a_f.csv`, `fig7b_zeta.csv`, `fig7c_k_c.csv`, `fig7d_omega_s.csv`
//! (`<param>, outcome, escape_time, lambda1..4, uncertainty1..4`).
//!
//! All 4 × n values run as one parallel [`analysis::sweep()`] (results are
//! bitwise identical for any thread count), cancellable with Ctrl-C before
//! anything is written, with a progress bar ([`crate::compute::sweeps`]).

use std::collections::BTreeMap;

use analysis::LyapunovOptions;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::artifact::{page, variant_csv, Artifact};
use crate::compute::sweeps::{self, PanelResult, Point, PANELS};
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Axes, DrawResult, Frame, Layout, Panels, ESCAPE_COLOR, PALETTE};
use crate::settings::Quality;
use crate::text::num;

/// Title, size and panel grid of the page.
const LAYOUT: Layout = Layout::new(
    "Figure 7 — Lyapunov spectrum versus parameters",
    (1600, 1250),
    (2, 2),
);

/// The frame of the four panels.
const FRAME: Frame = Frame::new(14, None, (48, 80), 235, (15, 17));

/// Figure 7 (registry id `fig7`).
#[derive(Debug, Clone, Copy)]
pub struct Fig7;

/// The manifest facts of one panel of Figure 7.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PanelSummary {
    /// Values without exponents (escaped or broken down).
    pub no_exponents: usize,
    /// The largest λ1 of the panel.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_lambda1: Option<f64>,
    /// The value where it is reached.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
}

/// The manifest facts of Figure 7.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Values per panel.
    pub values_per_panel: usize,
    /// Lyapunov transient (s).
    pub transient: f64,
    /// Lyapunov averaging time (s).
    pub averaging: f64,
    /// Per panel, keyed by the swept parameter's JSON name.
    #[serde(flatten)]
    pub panels: BTreeMap<&'static str, PanelSummary>,
}

impl PanelSummary {
    fn new(r: &PanelResult) -> Self {
        let no_exponents = r
            .points
            .iter()
            .filter(|p| !matches!(p, Point::Spectrum { .. }))
            .count();
        let best = r
            .values
            .iter()
            .zip(&r.points)
            .filter_map(|(v, p)| match p {
                Point::Spectrum { exponents, .. } => Some((*v, exponents[0])),
                _ => None,
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        Self {
            no_exponents,
            max_lambda1: best.map(|b| b.1),
            at: best.map(|b| b.0),
        }
    }
}

impl Artifact for Fig7 {
    const REPRODUCES: &'static str =
        "Figure 7: Lyapunov spectrum versus F, ζ, Kc and ωs (others at Table 1)";
    /// Values per panel and the Lyapunov options.
    type Settings = (usize, LyapunovOptions);
    type Data = Vec<PanelResult>;
    type Summary = Summary;

    fn settings(quality: Quality) -> Self::Settings {
        crate::settings::fig7::sweeps(quality)
    }

    fn compute(job: &Job<'_>, (n, opts): &Self::Settings) -> Result<Self::Data, FigureError> {
        let label = format!("fig7 {}", job.variant.name());
        let panels = job
            .progress
            .run((PANELS.len() * n) as u64, &label, job.cancel, |ctl| {
                sweeps::compute(
                    &job.params,
                    job.initial.to_array(),
                    job.variant,
                    *n,
                    opts,
                    ctl,
                )
            })?;
        job.evidence.sweeps.of(job.variant).keep(panels.clone());
        Ok(panels)
    }

    fn render(
        job: &Job<'_>,
        (n, opts): &Self::Settings,
        panels: &Self::Data,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let mut files = Vec::new();
        for (name, text) in sweeps::panel_csvs(panels) {
            files.push(variant_csv(job, &name, &text)?);
        }
        let caption = vec![
            plot::variant_line(job.variant),
            format!(
                "each panel varies one parameter, all others at: {}",
                plot::params_caption(&job.params)
            ),
            format!(
                "{} values per panel, each from {} (fresh start); Benettin/QR: RK4 h = {}, re-orthonormalised every {} s, transient {} s, averaged over {} s",
                n,
                plot::initial_caption(&job.initial.to_array()),
                num(opts.dt, 4),
                num(opts.reorth_interval, 4),
                num(opts.transient, 6),
                num(opts.averaging, 6)
            ),
            "the four exponents of the forced system (Eq. 1); its autonomous extension adds an exactly zero fifth exponent, not drawn; ✕ below the curves: trajectory escaped (‖x‖ > 100), no exponents".to_string(),
        ];
        files.extend(page(job, "fig7", &LAYOUT, caption, Sweeps { panels })?);
        let summary = Summary {
            values_per_panel: *n,
            transient: opts.transient,
            averaging: opts.averaging,
            panels: panels
                .iter()
                .map(|r| (r.panel.field, PanelSummary::new(r)))
                .collect(),
        };
        Ok((files, summary))
    }
}

struct Sweeps<'a> {
    panels: &'a [PanelResult],
}

/// Maximal runs of consecutive values with exponents, as polylines of
/// exponent `j`.
fn segments(r: &PanelResult, j: usize) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![];
    let mut cur: Vec<(f64, f64)> = vec![];
    for (v, p) in r.values.iter().zip(&r.points) {
        match p {
            Point::Spectrum { exponents, .. } => cur.push((*v, exponents[j])),
            _ => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

impl Panels for Sweeps<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        for (r, area) in self.panels.iter().zip(areas.iter()) {
            let finite = r.points.iter().flat_map(|p| match p {
                Point::Spectrum { exponents, .. } => exponents.to_vec(),
                _ => vec![],
            });
            let (lo, hi) = plot::padded_range(finite.chain([0.0]), 0.08);
            // room below the curves for the escape markers, above for the legend
            let span = hi - lo;
            let (lo, hi) = (lo - 0.06 * span, hi + 0.45 * span);
            let (x0, x1) = r.panel.range;
            let axes = Axes::new(
                (x0, x1),
                (lo, hi),
                format!("{} ({})", r.panel.symbol, r.panel.unit),
                "λ (1/s)",
            )
            .title(
                format!("({}) spectrum versus {}", r.panel.letter, r.panel.symbol),
                18,
            );
            let mut chart = plot::chart(area, &FRAME, &axes)?;
            chart
                .draw_series(LineSeries::new(
                    vec![(x0, 0.0), (x1, 0.0)],
                    BLACK.stroke_width(1),
                ))?
                .label("λ = 0")
                .legend(plot::line_key(BLACK, 1));
            for (j, &color) in PALETTE.iter().enumerate().take(4) {
                // dots at quick resolution, and always for a value isolated
                // between escapes (a line of one point is invisible)
                let quick = r.values.len() <= 41;
                let label = format!("λ{}", j + 1);
                plot::pieces(&mut chart, segments(r, j), (color, 2), &label, |seg| {
                    quick || seg.len() == 1
                })?;
            }
            let marker_y = lo + 0.03 * (hi - lo);
            let escaped: Vec<(f64, f64)> = r
                .values
                .iter()
                .zip(&r.points)
                .filter(|(_, p)| !matches!(p, Point::Spectrum { .. }))
                .map(|(v, _)| (*v, marker_y))
                .collect();
            if !escaped.is_empty() {
                chart
                    .draw_series(
                        escaped
                            .iter()
                            .map(|&p| Cross::new(p, 4, ESCAPE_COLOR.stroke_width(2))),
                    )?
                    .label(format!(
                        "escaped: {} of {} values",
                        escaped.len(),
                        r.values.len()
                    ))
                    .legend(|(x, y)| Cross::new((x + 10, y), 4, ESCAPE_COLOR.stroke_width(2)));
            }
            plot::legend(&mut chart, SeriesLabelPosition::UpperRight, 14)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_break_at_escaped_values() {
        let r = PanelResult {
            panel: PANELS[0],
            values: vec![0.0, 0.1, 0.2, 0.3, 0.4],
            points: vec![
                Point::Spectrum {
                    exponents: [0.1, 0.0, -0.1, -0.2],
                    uncertainty: [0.0; 4],
                    lambda1_half: [0.0; 2],
                },
                Point::Spectrum {
                    exponents: [0.2, 0.0, -0.1, -0.2],
                    uncertainty: [0.0; 4],
                    lambda1_half: [0.0; 2],
                },
                Point::Escaped { t: 8.5 },
                Point::Spectrum {
                    exponents: [0.3, 0.0, -0.1, -0.2],
                    uncertainty: [0.0; 4],
                    lambda1_half: [0.0; 2],
                },
                Point::Breakdown { t: 3.0 },
            ],
        };
        assert_eq!(
            segments(&r, 0),
            vec![vec![(0.0, 0.1), (0.1, 0.2)], vec![(0.3, 0.3)]]
        );
        let csv = sweeps::panel_csv(&r);
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows[0], "f,outcome,escape_time,lambda1,lambda2,lambda3,lambda4,uncertainty1,uncertainty2,uncertainty3,uncertainty4");
        assert_eq!(rows[3], "0.2,escaped,8.5,,,,,,,,");
        assert_eq!(rows[5], "0.4,tangent_breakdown,3,,,,,,,,");
        assert!(!csv.contains("NaN") && !csv.contains("inf"));
    }
}
