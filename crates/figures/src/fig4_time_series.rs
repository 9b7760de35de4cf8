//! Figure 4: time series of the four states θ, q, φ, ψ at the Table 1
//! parameters from the stated initial condition.
//!
//! Files: `<variant>/fig4.png`, `fig4.svg`, and the plotted samples as
//! `fig4.csv` (`t,theta,q,phi,psi`). An escape (the printed model leaves
//! every bounded region after ~8.5 s) ends the curves at the last finite
//! state, with the escape time marked and labelled; nothing is NaN.

use analysis::{rk4, EscapeBound, Outcome, Rk4Options, Trajectory};
use model::{FuelSlosh, ESCAPE_RADIUS};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::artifact::{page, rk4_caption, rk4_integrator, states_csv, variant_csv};
use crate::artifact::{Artifact, Ended};
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Axes, DrawResult, Layout, Panels, ESCAPE_COLOR, PALETTE, TIME_FRAME};
use crate::settings::fig4::{horizon, DT};
use crate::settings::Quality;

/// Title, size and panel grid of the page.
const LAYOUT: Layout = Layout::new(
    "Figure 4 — time series of the four states",
    (1400, 1500),
    (4, 1),
);

/// Panel y-ranges are fitted to samples with `|x|` at most this, so an
/// escaping trajectory's last blow-up does not flatten the rest; the clipped
/// part leaves the frame at its edge.
pub const DISPLAY_NORM: f64 = 10.0;

const STATES: [(&str, &str, &str); 4] = [
    ("theta", "θ", "rad"),
    ("q", "q", "rad/s"),
    ("phi", "φ", "rad"),
    ("psi", "ψ", "rad/s"),
];

/// Figure 4 (registry id `fig4`).
#[derive(Debug, Clone, Copy)]
pub struct Fig4;

/// The manifest facts of Figure 4.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The integrator and its step.
    pub integrator: String,
    /// End of the integration (s).
    pub t_end: f64,
    /// Samples plotted.
    pub samples: usize,
    /// How the integration ended.
    #[serde(flatten)]
    pub ended: Ended,
}

impl Artifact for Fig4 {
    const REPRODUCES: &'static str =
        "Figure 4: time series of θ, q, φ, ψ (Table 1 parameters, stated initial condition)";
    /// `(t_end, keep every k-th step)`.
    type Settings = (f64, usize);
    type Data = Trajectory<4>;
    type Summary = Summary;

    fn settings(quality: Quality) -> Self::Settings {
        horizon(quality)
    }

    fn compute(job: &Job<'_>, &(t_end, every): &Self::Settings) -> Result<Self::Data, FigureError> {
        let sys = FuelSlosh::new(&job.params, job.variant);
        let opts = Rk4Options {
            dt: DT,
            duration: t_end,
            sample_dt: every as f64 * DT,
            escape: EscapeBound::new(ESCAPE_RADIUS),
        };
        Ok(rk4(&sys, 0.0, job.initial.to_array(), &opts)?)
    }

    fn render(
        job: &Job<'_>,
        &(t_end, every): &Self::Settings,
        traj: &Self::Data,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let csv = states_csv(traj.t.iter().copied().zip(&traj.x));
        let mut files = vec![variant_csv(job, "fig4.csv", &csv)?];
        let mut caption = rk4_caption(job, DT, every, &format!(", t ∈ [0, {t_end}] s"));
        if let Outcome::Escaped(e) = &traj.outcome {
            caption.push(plot::escape_caption(e, "the last finite state"));
        }
        files.extend(page(
            job,
            "fig4",
            &LAYOUT,
            caption,
            TimeSeries { traj, t_end },
        )?);
        let summary = Summary {
            integrator: rk4_integrator(DT),
            t_end,
            samples: traj.len(),
            ended: Ended::new(traj.outcome.escape()),
        };
        Ok((files, summary))
    }
}

struct TimeSeries<'a> {
    traj: &'a Trajectory<4>,
    t_end: f64,
}

impl Panels for TimeSeries<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let escape = self.traj.outcome.escape().copied();
        // an early escape is shown zoomed: the time axis ends shortly after it
        let t_max = escape.map_or(self.t_end, |e| (1.2 * e.t).ceil().clamp(1.0, self.t_end));
        let shown: Vec<usize> = (0..self.traj.len())
            .filter(|&i| self.traj.x[i].iter().map(|v| v * v).sum::<f64>() <= DISPLAY_NORM.powi(2))
            .collect();
        for (k, panel) in areas.iter().enumerate() {
            let (_, symbol, unit) = STATES[k];
            let range = plot::padded_range(shown.iter().map(|&i| self.traj.x[i][k]), 0.05);
            let axes = Axes::new((0.0, t_max), range, "t (s)", format!("{symbol} ({unit})"));
            let mut chart = plot::chart(panel, &TIME_FRAME, &axes)?;
            let pts: Vec<(f64, f64)> = self
                .traj
                .t
                .iter()
                .zip(&self.traj.x)
                .map(|(t, x)| (*t, x[k]))
                .collect();
            let label = format!("{symbol}(t)");
            plot::pieces(
                &mut chart,
                plot::clip_polyline(&pts, range),
                (PALETTE[k], 1),
                &label,
                |_| false,
            )?;
            if let Some(e) = escape {
                let v = e.last_state[k].clamp(range.0, range.1);
                chart.draw_series(std::iter::once(Cross::new(
                    (e.last_t, v),
                    6,
                    ESCAPE_COLOR.stroke_width(2),
                )))?;
                plot::escape_line(&mut chart, e.t, range)?;
            }
            plot::legend(&mut chart, SeriesLabelPosition::UpperRight, 16)?;
        }
        Ok(())
    }
}
