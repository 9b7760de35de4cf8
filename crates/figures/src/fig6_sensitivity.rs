//! Figure 6: sensitive dependence on initial conditions — two trajectories
//! from `x1(0) = [0.05, 0, 0.2, 0]` and `x2(0) = x1(0) + [1e-6, 0, 0, 0]`
//! at the Table 1 parameters.
//!
//! **Initial condition.** The paper states `φ0 = 0.02` after Table 1, but
//! Figure 6 and its caption use `x1(0) = [0.05, 0, 0.2, 0]` (`φ0 = 0.2`).
//! This figure uses the Fig. 6 condition ([`X1`]) whatever `--params` sets
//! for the initial condition, and its caption says so.
//!
//! Panel (a): `θ(t)` of both trajectories. Panel (b): `log10 d(t)` with
//! `d = ‖x1 − x2‖` (Euclidean, all four states), the least-squares line of
//! `ln d` against `t` over the growth phase (from `t = 0` until `d` first
//! reaches [`D_FIT_END`]), and, beside the fitted rate, the largest
//! Lyapunov exponent λ1 computed by the Benettin algorithm from `x1(0)`
//! (settings of [`crate::settings::lyapunov`]).
//!
//! Files: `<variant>/fig6.png`, `fig6.svg`, and `fig6.csv`
//! (`t, theta1, q1, phi1, psi1, theta2, q2, phi2, psi2, distance,
//! log10_distance`). If either trajectory escapes (the printed model does,
//! at t ≈ 8.4), the curves end at the last common finite sample, the
//! escape is marked, and no growth rate or λ1 is reported: there is no
//! bounded growth phase to fit.

use analysis::{lyapunov_spectrum, rk4, EscapeBound, LyapunovOptions, LyapunovOutcome};
use analysis::{Escape, Rk4Options, Trajectory};
use model::{FuelSlosh, ESCAPE_RADIUS};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::artifact::{page, rk4_integrator, variant_csv, Artifact, Ended};
use crate::csv::Csv;
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Axes, DrawResult, Layout, Panels, PALETTE, TIME_FRAME};
use crate::settings::fig6::{horizon, DT};
use crate::settings::Quality;
use crate::text::num;

/// Title, size and panel grid of the page.
const LAYOUT: Layout = Layout::new(
    "Figure 6 — sensitive dependence on initial conditions",
    (1400, 1100),
    (2, 1),
);

/// `x1(0)` of Figure 6 (φ0 = 0.2, not the stated 0.02).
pub const X1: [f64; 4] = [0.05, 0.0, 0.2, 0.0];

/// The perturbation of θ0 that gives `x2(0)`.
pub const DELTA: f64 = 1e-6;

/// The growth phase ends when the distance first reaches this (four decades
/// above `d(0)`, still far below the attractor's size of order 1).
pub const D_FIT_END: f64 = 1e-2;

/// A least-squares exponential growth rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthFit {
    /// Slope of `ln d` against `t` (1/s).
    pub rate: f64,
    /// Intercept of `ln d` at `t = 0`.
    pub intercept: f64,
    /// Window start.
    pub t_start: f64,
    /// Window end (first sample with `d ≥ D_FIT_END`).
    pub t_end: f64,
    /// Samples in the window.
    pub samples: usize,
}

/// Fit `ln d = a + r t` by least squares over the samples from the first
/// until (and including) the first with `d ≥ d_end`. `None` if `d` never
/// reaches `d_end`, or fewer than 3 samples are in the window, or a
/// distance is not positive and finite.
pub fn fit_growth(t: &[f64], d: &[f64], d_end: f64) -> Option<GrowthFit> {
    let end = d.iter().position(|&v| v >= d_end)?;
    let (t, d) = (&t[..=end], &d[..=end]);
    if t.len() < 3 || d.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return None;
    }
    let n = t.len() as f64;
    let y: Vec<f64> = d.iter().map(|v| v.ln()).collect();
    let (mt, my) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (ti, yi) in t.iter().zip(&y) {
        sxy += (ti - mt) * (yi - my);
        sxx += (ti - mt) * (ti - mt);
    }
    let rate = sxy / sxx;
    Some(GrowthFit {
        rate,
        intercept: my - rate * mt,
        t_start: t[0],
        t_end: t[end],
        samples: t.len(),
    })
}

/// The twin trajectories of Figure 6 and what is measured on them.
#[derive(Debug, Clone)]
pub struct Twins {
    /// The trajectory from `x1(0)`.
    pub a: Trajectory<4>,
    /// The trajectory from `x2(0) = x1(0) + (δ, 0, 0, 0)`.
    pub b: Trajectory<4>,
    /// The earlier of the two escapes, if any.
    pub escaped: Option<Escape<4>>,
    /// The common sample times.
    pub t: Vec<f64>,
    /// The distance `‖x1 − x2‖` at each common sample.
    pub d: Vec<f64>,
    /// The growth fit ([`fit_growth`] up to [`D_FIT_END`]), if neither
    /// trajectory escaped.
    pub fit: Option<GrowthFit>,
}

/// Integrate `x1` and `x1 + (delta, 0, 0, 0)` by RK4 (step [`DT`], escape
/// radius [`ESCAPE_RADIUS`]) to `t_end`, keeping every `every`-th step, and
/// fit the growth of their distance: Figure 6's computation without λ1
/// (the audit uses it too).
///
/// # Errors
/// Invalid options (a non-positive `t_end` or `every = 0`).
pub fn twins(
    sys: &FuelSlosh,
    x1: [f64; 4],
    delta: f64,
    t_end: f64,
    every: usize,
) -> Result<Twins, FigureError> {
    let opts = Rk4Options {
        dt: DT,
        duration: t_end,
        sample_dt: every as f64 * DT,
        escape: EscapeBound::new(ESCAPE_RADIUS),
    };
    let x2 = [x1[0] + delta, x1[1], x1[2], x1[3]];
    let (a, b) = rayon::join(|| rk4(sys, 0.0, x1, &opts), || rk4(sys, 0.0, x2, &opts));
    let (a, b) = (a?, b?);
    // the earlier of the two escapes, if any
    let escaped = match (a.outcome.escape(), b.outcome.escape()) {
        (Some(ea), Some(eb)) => Some(if eb.t < ea.t { *eb } else { *ea }),
        (ea, eb) => ea.or(eb).copied(),
    };
    // common samples (both integrations use the same time grid)
    let n = a.len().min(b.len());
    let t: Vec<f64> = a.t[..n].to_vec();
    let d: Vec<f64> = (0..n)
        .map(|i| {
            (0..4)
                .map(|k| (a.x[i][k] - b.x[i][k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    let fit = if escaped.is_none() {
        fit_growth(&t, &d, D_FIT_END)
    } else {
        None
    };
    Ok(Twins {
        a,
        b,
        escaped,
        t,
        d,
        fit,
    })
}

/// Figure 6 (registry id `fig6`).
#[derive(Debug, Clone, Copy)]
pub struct Fig6;

/// Figure 6's resolution.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// End of the integrations (s).
    pub t_end: f64,
    /// Keep every k-th step.
    pub every: usize,
    /// The λ1 settings ([`crate::settings::lyapunov`], one exponent).
    pub lyapunov: LyapunovOptions,
}

/// What Figure 6 plots.
#[derive(Debug, Clone)]
pub struct Data {
    /// The trajectory from `x1(0)`.
    pub a: Trajectory<4>,
    /// The trajectory from `x2(0)`.
    pub b: Trajectory<4>,
    /// The earlier of the two escapes, if any.
    pub escaped: Option<Escape<4>>,
    /// λ1 from `x1(0)`, if neither escaped.
    pub lambda: Option<LyapunovOutcome<4>>,
    /// The common sample times.
    pub t: Vec<f64>,
    /// The distance at each common sample.
    pub d: Vec<f64>,
    /// The growth fit, if any.
    pub fit: Option<GrowthFit>,
}

/// The manifest facts of Figure 6.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The integrator and its step.
    pub integrator: String,
    /// `x1(0)`.
    pub x1_0: [f64; 4],
    /// The perturbation of θ0.
    pub delta_theta0: f64,
    /// End of the integrations (s).
    pub t_end: f64,
    /// How the integrations ended (the earlier escape).
    #[serde(flatten)]
    pub ended: Ended,
    /// The fitted growth rate.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fitted_growth_rate: Option<f64>,
    /// The fit window.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit_window: Option<[f64; 2]>,
    /// λ1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda1: Option<f64>,
    /// Its uncertainty.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda1_uncertainty: Option<f64>,
}

impl Artifact for Fig6 {
    const REPRODUCES: &'static str =
        "Figure 6: θ(t) of twin trajectories 1e-6 apart, and the growth of their distance";
    type Settings = Settings;
    type Data = Data;
    type Summary = Summary;

    fn settings(quality: Quality) -> Settings {
        let (t_end, every) = horizon(quality);
        Settings {
            t_end,
            every,
            // λ1 from x1(0): only the largest exponent is needed (k = 1)
            lyapunov: LyapunovOptions {
                k: Some(1),
                ..crate::settings::lyapunov(quality)
            },
        }
    }

    fn compute(job: &Job<'_>, s: &Settings) -> Result<Data, FigureError> {
        let sys = FuelSlosh::new(&job.params, job.variant);
        let Twins {
            a,
            b,
            escaped,
            t,
            d,
            fit,
        } = twins(&sys, X1, DELTA, s.t_end, s.every)?;
        job.check_cancelled()?;
        let lambda = if escaped.is_none() {
            Some(lyapunov_spectrum(&sys, 0.0, X1, &s.lyapunov)?)
        } else {
            None
        };
        job.check_cancelled()?;
        Ok(Data {
            a,
            b,
            escaped,
            lambda,
            t,
            d,
            fit,
        })
    }

    fn render(
        job: &Job<'_>,
        s: &Settings,
        data: &Data,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let Data {
            a,
            b,
            escaped,
            lambda,
            t,
            d,
            fit,
        } = data;
        let (t_end, every) = (s.t_end, s.every);
        let mut csv = Csv::new(&[
            "t",
            "theta1",
            "q1",
            "phi1",
            "psi1",
            "theta2",
            "q2",
            "phi2",
            "psi2",
            "distance",
            "log10_distance",
        ]);
        for i in 0..t.len() {
            let mut cells: Vec<String> = std::iter::once(t[i])
                .chain(a.x[i])
                .chain(b.x[i])
                .chain(std::iter::once(d[i]))
                .map(|v| v.to_string())
                .collect();
            // d = 0 has no logarithm: leave the cell empty rather than write -inf
            cells.push(if d[i] > 0.0 {
                d[i].log10().to_string()
            } else {
                String::new()
            });
            csv.row_cells(&cells);
        }
        let mut files = vec![variant_csv(job, "fig6.csv", &csv.into_string())?];

        let lambda_text = match lambda {
            Some(LyapunovOutcome::Completed(s)) => format!(
                "λ1 = {} (Benettin, averaged over {} time units)",
                crate::text::value_pm(s.exponents[0], s.uncertainty[0]),
                num(s.averaging_time, 6)
            ),
            Some(LyapunovOutcome::Escaped(e)) => {
                format!("λ1: the trajectory escapes at t = {}", num(e.t, 5))
            }
            Some(LyapunovOutcome::TangentBreakdown { t }) => {
                format!("λ1: tangent breakdown at t = {}", num(*t, 5))
            }
            None => "λ1: none (the trajectories escape)".to_string(),
        };
        let fit_text = match (fit, escaped) {
            (Some(f), _) => format!(
                "fitted growth rate of d(t): {} 1/s over t ∈ [{}, {}] s (until d first reaches {D_FIT_END:e})",
                num(f.rate, 3),
                num(f.t_start, 4),
                num(f.t_end, 4)
            ),
            (None, Some(e)) => format!(
                "no growth rate: the trajectories escape at t = {} s ({}) before any bounded growth phase",
                num(e.t, 5),
                e.reason
            ),
            (None, None) => format!("no growth rate: d(t) never reaches {D_FIT_END:e} by t = {t_end} s"),
        };
        let mut caption = vec![
            plot::variant_line(job.variant),
            plot::params_caption(&job.params),
            format!(
                "x1(0) = (0.05, 0, 0.2, 0) as in the paper's Fig. 6 (φ0 = 0.2; the paper's stated initial condition has φ0 = 0.02); x2(0) = x1(0) + ({DELTA:e}, 0, 0, 0)"
            ),
            format!(
                "classical RK4, h = {DT} s, t ∈ [0, {t_end}] s, plotted every {} s; d = ‖x1 − x2‖ over all four states",
                num(DT * every as f64, 3)
            ),
            format!("{fit_text};  {lambda_text}"),
        ];
        if let Some(e) = escaped {
            caption.push(plot::escape_caption(e, "the last common finite sample"));
        }
        let panels = Sensitivity {
            a,
            b,
            t,
            d,
            fit: *fit,
            escape: escaped.map(|e| e.t),
            t_end,
        };
        files.extend(page(job, "fig6", &LAYOUT, caption, panels)?);

        let spectrum = match lambda {
            Some(LyapunovOutcome::Completed(s)) => Some(s),
            _ => None,
        };
        let summary = Summary {
            integrator: rk4_integrator(DT),
            x1_0: X1,
            delta_theta0: DELTA,
            t_end,
            ended: Ended::new(escaped.as_ref()),
            fitted_growth_rate: fit.map(|f| f.rate),
            fit_window: fit.map(|f| [f.t_start, f.t_end]),
            lambda1: spectrum.map(|s| s.exponents[0]),
            lambda1_uncertainty: spectrum.map(|s| s.uncertainty[0]),
        };
        Ok((files, summary))
    }
}

struct Sensitivity<'a> {
    a: &'a Trajectory<4>,
    b: &'a Trajectory<4>,
    t: &'a [f64],
    d: &'a [f64],
    fit: Option<GrowthFit>,
    escape: Option<f64>,
    t_end: f64,
}

impl Panels for Sensitivity<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let t_max = self
            .escape
            .map_or(self.t_end, |te| (1.2 * te).ceil().clamp(1.0, self.t_end));

        // (a) θ(t) of both trajectories
        let th = |tr: &Trajectory<4>| -> Vec<(f64, f64)> {
            tr.t.iter().zip(&tr.x).map(|(t, x)| (*t, x[0])).collect()
        };
        let (pa, pb) = (th(self.a), th(self.b));
        let shown = pa
            .iter()
            .chain(&pb)
            .filter(|p| p.1.abs() <= 10.0)
            .map(|p| p.1);
        let range = plot::padded_range(shown, 0.05);
        let axes = Axes::new((0.0, t_max), range, "t (s)", "θ (rad)")
            .title("(a) pitch angle of both trajectories", 18);
        let mut chart = plot::chart(&areas[0], &TIME_FRAME, &axes)?;
        for (k, (pts, label)) in [(&pa, "θ of x1"), (&pb, "θ of x2 (θ0 + 1e-6)")]
            .into_iter()
            .enumerate()
        {
            let width = if k == 0 { 2 } else { 1 };
            let pieces = plot::clip_polyline(pts, range);
            plot::pieces(&mut chart, pieces, (PALETTE[k], width), label, |_| false)?;
        }
        if let Some(te) = self.escape {
            plot::escape_line(&mut chart, te, range)?;
        }
        plot::legend(&mut chart, SeriesLabelPosition::UpperLeft, 16)?;

        // (b) log10 of the distance, with the fitted growth
        let pts: Vec<(f64, f64)> = self
            .t
            .iter()
            .zip(self.d)
            .filter(|(_, d)| **d > 0.0)
            .map(|(t, d)| (*t, d.log10()))
            .collect();
        let range = plot::padded_range(pts.iter().map(|p| p.1), 0.05);
        let axes = Axes::new((0.0, t_max), range, "t (s)", "log10 ‖x1 − x2‖")
            .title("(b) distance between the trajectories", 18);
        let mut chart = plot::chart(&areas[1], &TIME_FRAME, &axes)?;
        let color = PALETTE[0];
        chart
            .draw_series(LineSeries::new(pts, color.stroke_width(2)))?
            .label("log10 d(t)")
            .legend(plot::line_key(color, 2));
        if let Some(f) = self.fit {
            let line = |t: f64| (f.intercept + f.rate * t) / std::f64::consts::LN_10;
            let fit_color = PALETTE[1];
            chart
                .draw_series(LineSeries::new(
                    vec![(f.t_start, line(f.t_start)), (f.t_end, line(f.t_end))],
                    fit_color.stroke_width(3),
                ))?
                .label(format!(
                    "fit over the growth phase: rate {} 1/s",
                    num(f.rate, 3)
                ))
                .legend(plot::line_key(fit_color, 3));
        }
        if let Some(te) = self.escape {
            plot::escape_line(&mut chart, te, range)?;
        }
        plot::legend(&mut chart, SeriesLabelPosition::UpperLeft, 16)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_exponential_is_fitted_exactly() {
        let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
        let d: Vec<f64> = t.iter().map(|t| 1e-6 * (0.5 * t).exp()).collect();
        let f = fit_growth(&t, &d, 1e-2).unwrap();
        assert!((f.rate - 0.5).abs() < 1e-12 && (f.intercept - 1e-6f64.ln()).abs() < 1e-9);
        // first sample with d ≥ 1e-2: t = ln(1e4)/0.5 = 18.42 → 18.5
        assert_eq!(f.t_end, t[185]);
        assert!(fit_growth(&t, &d, 1.0).is_none(), "never reaches 1");
    }
}
