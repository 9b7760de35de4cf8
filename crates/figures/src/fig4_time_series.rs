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

use crate::csv::Csv;
use crate::error::FigureError;
use crate::plot::{self, num, DrawResult, Drawing, ESCAPE_COLOR, FONT, PALETTE};
use crate::registry::{Job, Produced, Quality};

/// Registry description.
pub const REPRODUCES: &str =
    "Figure 4: time series of θ, q, φ, ψ (Table 1 parameters, stated initial condition)";

/// Integration step (s).
pub const DT: f64 = 0.01;

/// Panel y-ranges are fitted to samples with `|x|` at most this, so an
/// escaping trajectory's last blow-up does not flatten the rest; the clipped
/// part leaves the frame at its edge.
pub const DISPLAY_NORM: f64 = 10.0;

/// `(t_end, keep every k-th step)` for a quality.
pub fn horizon(quality: Quality) -> (f64, usize) {
    match quality {
        Quality::Quick => (60.0, 10),
        Quality::Publication => (300.0, 5),
    }
}

const STATES: [(&str, &str, &str); 4] = [
    ("theta", "θ", "rad"),
    ("q", "q", "rad/s"),
    ("phi", "φ", "rad"),
    ("psi", "ψ", "rad/s"),
];

/// Integrate, write CSV, PNG and SVG.
///
/// # Errors
/// File and plotting errors, naming the file.
pub fn run(job: &Job<'_>) -> Result<Produced, FigureError> {
    let p = job.params;
    let sys = FuelSlosh::new(&p, job.variant);
    let (t_end, every) = horizon(job.quality);
    let opts = Rk4Options {
        dt: DT,
        sample_every: every,
        escape: EscapeBound::new(ESCAPE_RADIUS),
    };
    let traj = rk4(&sys, 0.0, p.initial_state(), t_end, &opts)?;

    let mut csv = Csv::new(&["t", "theta", "q", "phi", "psi"]);
    for (t, x) in traj.t.iter().zip(&traj.x) {
        csv.row(&[*t, x[0], x[1], x[2], x[3]]);
    }
    let mut files = vec![job
        .out
        .write(&job.variant_file("fig4.csv"), csv.into_string().as_bytes())?];

    let spec = job.variant.spec();
    let mut caption = vec![
        format!("variant `{}`: {}", spec.name, spec.summary),
        plot::params_caption(&p),
        format!(
            "{};  classical RK4, h = {DT} s, t ∈ [0, {t_end}] s, plotted every {} s",
            plot::initial_caption(&p.initial_state()),
            num(DT * every as f64, 3)
        ),
    ];
    if let Outcome::Escaped(e) = traj.outcome {
        caption.push(format!(
            "escaped at t = {} s ({}): curves end at the last finite state; time axis shortened to show it",
            num(e.t, 5),
            e.reason
        ));
    }
    let drawing = TimeSeries {
        traj: &traj,
        caption,
        t_end,
    };
    files.push(plot::render_png(
        job.out,
        &job.variant_file("fig4.png"),
        &drawing,
    )?);
    files.push(plot::render_svg(
        job.out,
        &job.variant_file("fig4.svg"),
        &drawing,
    )?);

    let mut summary = serde_json::Map::new();
    summary.insert("integrator".into(), format!("rk4 h={DT}").into());
    summary.insert("t_end".into(), t_end.into());
    summary.insert("samples".into(), traj.len().into());
    match traj.outcome {
        Outcome::Completed => {
            summary.insert("outcome".into(), "completed".into());
        }
        Outcome::Escaped(e) => {
            summary.insert("outcome".into(), "escaped".into());
            summary.insert("escape_time".into(), e.t.into());
            summary.insert("escape_reason".into(), e.reason.to_string().into());
        }
    }
    Ok(Produced { files, summary })
}

struct TimeSeries<'a> {
    traj: &'a Trajectory<4>,
    caption: Vec<String>,
    t_end: f64,
}

impl Drawing for TimeSeries<'_> {
    fn size(&self) -> (u32, u32) {
        (1400, 1500)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let body = plot::draw_caption(
            root,
            "Figure 4 — time series of the four states",
            &self.caption,
        )?;
        let panels = body.split_evenly((4, 1));
        let escape = self.traj.outcome.escape().copied();
        // an early escape is shown zoomed: the time axis ends shortly after it
        let t_max = escape.map_or(self.t_end, |e| (1.2 * e.t).ceil().clamp(1.0, self.t_end));
        let shown: Vec<usize> = (0..self.traj.len())
            .filter(|&i| self.traj.x[i].iter().map(|v| v * v).sum::<f64>() <= DISPLAY_NORM.powi(2))
            .collect();
        for (k, panel) in panels.iter().enumerate() {
            let (_, symbol, unit) = STATES[k];
            let range = plot::padded_range(shown.iter().map(|&i| self.traj.x[i][k]), 0.05);
            let mut chart = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(48)
                .y_label_area_size(80)
                .build_cartesian_2d(0.0..t_max, range.0..range.1)?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| plot::tick(*v))
                .y_label_formatter(&|v| plot::tick(*v))
                .light_line_style(RGBColor(235, 235, 235))
                .x_desc("t (s)")
                .y_desc(format!("{symbol} ({unit})"))
                .label_style((FONT, 16))
                .axis_desc_style((FONT, 18))
                .draw()?;
            let color = PALETTE[k];
            let pts: Vec<(f64, f64)> = self
                .traj
                .t
                .iter()
                .zip(&self.traj.x)
                .map(|(t, x)| (*t, x[k]))
                .collect();
            let pieces = plot::clip_polyline(&pts, range);
            for (j, piece) in pieces.into_iter().enumerate() {
                let s = chart.draw_series(LineSeries::new(piece, color.stroke_width(1)))?;
                if j == 0 {
                    s.label(format!("{symbol}(t)")).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
            }
            if let Some(e) = escape {
                let v = e.last_state[k].clamp(range.0, range.1);
                chart.draw_series(std::iter::once(Cross::new(
                    (e.last_t, v),
                    6,
                    ESCAPE_COLOR.stroke_width(2),
                )))?;
                chart
                    .draw_series(LineSeries::new(
                        vec![(e.t, range.0), (e.t, range.1)],
                        ESCAPE_COLOR.stroke_width(2),
                    ))?
                    .label(format!("escape at t = {} s", num(e.t, 5)))
                    .legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], ESCAPE_COLOR.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font((FONT, 16))
                .draw()?;
        }
        Ok(())
    }
}
