//! Figure 5: the six 2-D projections of the attractor — (a) θ–q, (b) θ–φ,
//! (c) θ–ψ, (d) q–φ, (e) q–ψ, (f) φ–ψ — at the given parameters from the
//! stated initial condition, the transient removed, with the variant's
//! equilibria (of the unforced system, [`model::equilibria`]) overlaid and
//! labelled.
//!
//! The panel letters follow the order of the pairs above (the paper's text
//! calls θ–φ "Fig. 5c" and q–ψ "Fig. 5f", which no ordering of the six
//! pairs satisfies together with θ–q as 5a).
//!
//! A trajectory that escapes is shown up to its last finite state, with the
//! escape marked; if it escapes before the transient is over, the whole
//! trajectory from t = 0 is shown instead, and the caption says so.
//!
//! Files: `<variant>/fig5.png`, `fig5.svg`, and the plotted samples as
//! `fig5.csv` (`t,theta,q,phi,psi`).

use analysis::{rk4, Escape, EscapeBound, Rk4Options};
use model::{Equilibrium, FuelSlosh, ESCAPE_RADIUS};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::artifact::{page, rk4_caption, rk4_integrator, states_csv, variant_csv};
use crate::artifact::{Artifact, Ended};
use crate::error::FigureError;
use crate::job::Job;
use crate::plot::{self, Axes, DrawResult, Frame, Layout, Panels, ESCAPE_COLOR, FONT, PALETTE};
use crate::settings::fig5::{horizon, DT};
use crate::settings::Quality;
use crate::text::num;

/// Title, size and panel grid of the page.
const LAYOUT: Layout = Layout::new(
    "Figure 5 — phase portraits: the six 2-D projections",
    (1800, 1400),
    (2, 3),
);

/// The frame of the six panels.
const FRAME: Frame = Frame::new(10, Some(20), (44, 64), 238, (14, 16));

/// Panel ranges are fitted to samples with `|x|` at most this (and to the
/// equilibria), so an escaping trajectory's blow-up does not flatten the
/// rest; the clipped part leaves the frame at its edge.
pub const DISPLAY_NORM: f64 = 10.0;

const STATES: [(&str, &str); 4] = [("θ", "rad"), ("q", "rad/s"), ("φ", "rad"), ("ψ", "rad/s")];

/// The six projections, as state index pairs, in panel order (a)–(f).
pub const PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];

/// Figure 5 (registry id `fig5`).
#[derive(Debug, Clone, Copy)]
pub struct Fig5;

/// What Figure 5 plots.
#[derive(Debug, Clone)]
pub struct Data {
    /// The plotted samples `(t, x)`.
    pub samples: Vec<(f64, [f64; 4])>,
    /// The escape, if the trajectory escaped.
    pub escape: Option<Escape<4>>,
    /// It escaped before the transient was over (the whole trajectory is
    /// shown).
    pub early: bool,
    /// Start of the shown window (s).
    pub t_from: f64,
    /// The variant's equilibria of the unforced system.
    pub equilibria: model::Equilibria,
}

/// The manifest facts of Figure 5.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The integrator and its step.
    pub integrator: String,
    /// The transient removed (s).
    pub transient: f64,
    /// End of the integration (s).
    pub t_end: f64,
    /// Start of the shown window (s).
    pub shown_from: f64,
    /// Samples plotted.
    pub samples: usize,
    /// How the integration ended (no reason recorded).
    #[serde(flatten)]
    pub ended: Ended,
    /// For an escape: whether it came during the transient.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub escaped_during_transient: Option<bool>,
}

impl Artifact for Fig5 {
    const REPRODUCES: &'static str =
        "Figure 5: the six 2-D phase portraits (θ–q, θ–φ, θ–ψ, q–φ, q–ψ, φ–ψ), transient removed, equilibria overlaid";
    /// `(transient, recorded time, plot every k-th step)`.
    type Settings = (f64, f64, usize);
    type Data = Data;
    type Summary = Summary;

    fn settings(quality: Quality) -> Self::Settings {
        horizon(quality)
    }

    fn compute(
        job: &Job<'_>,
        &(transient, record, every): &Self::Settings,
    ) -> Result<Data, FigureError> {
        let sys = FuelSlosh::new(&job.params, job.variant);
        let opts = Rk4Options {
            dt: DT,
            duration: transient + record,
            sample_dt: DT,
            escape: EscapeBound::new(ESCAPE_RADIUS),
        };
        let traj = rk4(&sys, 0.0, job.initial.to_array(), &opts)?;
        job.check_cancelled()?;
        let escape = traj.outcome.escape().copied();
        // escaped during the transient: nothing after it to show, so show all
        let early = escape.is_some_and(|e| e.last_t < transient);
        let t_from = if early { 0.0 } else { transient };
        let n = traj.len();
        let samples = (0..n)
            .filter(|&i| {
                let t = traj.t[i];
                // every k-th step of the window; all steps of an early escape
                // (a few hundred); always the last sample
                t >= t_from - 1e-9 && (early || i % every == 0 || i == n - 1)
            })
            .map(|i| (traj.t[i], traj.x[i]))
            .collect();
        Ok(Data {
            samples,
            escape,
            early,
            t_from,
            equilibria: model::equilibria(&job.params, job.variant),
        })
    }

    fn render(
        job: &Job<'_>,
        &(transient, record, every): &Self::Settings,
        d: &Data,
    ) -> Result<(Vec<String>, Summary), FigureError> {
        let t_end = transient + record;
        let csv = states_csv(d.samples.iter().map(|(t, x)| (*t, x)));
        let mut files = vec![variant_csv(job, "fig5.csv", &csv)?];
        let eq = &d.equilibria;
        let eq_text: Vec<String> = eq
            .points
            .iter()
            .map(|e| {
                let c: Vec<String> = e.x.iter().map(|v| num(*v, 4)).collect();
                format!("{} = ({})", e.name, c.join(", "))
            })
            .collect();
        let mut caption = rk4_caption(job, DT, every, "");
        caption.push(format!(
            "equilibria of the unforced system (F = 0), (θ, q, φ, ψ): {}{}",
            eq_text.join(";  "),
            eq.note
                .as_ref()
                .map_or(String::new(), |n| format!("  ({n})"))
        ));
        match d.escape {
            None => caption.push(format!(
                "transient t ∈ [0, {}) s removed; shown t ∈ [{}, {}] s",
                num(transient, 6),
                num(transient, 6),
                num(t_end, 6)
            )),
            Some(e) if d.early => caption.push(format!(
                "escaped at t = {} s ({}), before the {} s transient ended: the projections show the whole trajectory from t = 0 up to the escape (×), not an attractor",
                num(e.t, 5),
                e.reason,
                num(transient, 6)
            )),
            Some(e) => caption.push(format!(
                "transient t ∈ [0, {}) s removed; escaped at t = {} s ({}): shown up to the escape (×)",
                num(transient, 6),
                num(e.t, 5),
                e.reason
            )),
        }
        let portraits = Portraits {
            samples: &d.samples,
            equilibria: &eq.points,
            escape: d.escape.map(|e| (e.t, e.last_state)),
        };
        files.extend(page(job, "fig5", &LAYOUT, caption, portraits)?);
        let summary = Summary {
            integrator: rk4_integrator(DT),
            transient,
            t_end,
            shown_from: d.t_from,
            samples: d.samples.len(),
            ended: Ended::without_reason(d.escape.as_ref()),
            escaped_during_transient: d.escape.map(|_| d.early),
        };
        Ok((files, summary))
    }
}

struct Portraits<'a> {
    samples: &'a [(f64, [f64; 4])],
    equilibria: &'a [Equilibrium],
    /// Escape time and last finite state.
    escape: Option<(f64, [f64; 4])>,
}

impl Panels for Portraits<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let shown: Vec<&[f64; 4]> = self
            .samples
            .iter()
            .map(|(_, x)| x)
            .filter(|x| x.iter().map(|v| v * v).sum::<f64>() <= DISPLAY_NORM.powi(2))
            .collect();
        let range = |k: usize| {
            plot::padded_range(
                shown
                    .iter()
                    .map(|x| x[k])
                    .chain(self.equilibria.iter().map(|e| e.x[k])),
                0.1,
            )
        };
        for (n, (&(i, j), panel)) in PAIRS.iter().zip(areas.iter()).enumerate() {
            let (rx, ry) = (range(i), range(j));
            let letter = (b'a' + n as u8) as char;
            let axes = Axes::new(
                rx,
                ry,
                format!("{} ({})", STATES[i].0, STATES[i].1),
                format!("{} ({})", STATES[j].0, STATES[j].1),
            )
            .title(format!("({letter}) {}–{}", STATES[i].0, STATES[j].0), 20);
            let mut chart = plot::chart(panel, &FRAME, &axes)?;
            let pts: Vec<(f64, f64)> = self.samples.iter().map(|(_, x)| (x[i], x[j])).collect();
            let color = PALETTE[0];
            for piece in plot::clip_polyline_2d(&pts, rx, ry) {
                chart.draw_series(LineSeries::new(piece, color.stroke_width(1)))?;
            }
            // equilibria that coincide in this projection share one marker
            let mut marks: Vec<((f64, f64), Vec<String>)> = Vec::new();
            for e in self.equilibria {
                let (x, y) = (e.x[i], e.x[j]);
                let label = e.name.label().replace('-', "−");
                match marks
                    .iter_mut()
                    .find(|(p, _)| (p.0 - x).abs() < 1e-12 && (p.1 - y).abs() < 1e-12)
                {
                    Some((_, labels)) => labels.push(label),
                    None => marks.push(((x, y), vec![label])),
                }
            }
            for ((x, y), labels) in marks {
                if !((rx.0..=rx.1).contains(&x) && (ry.0..=ry.1).contains(&y)) {
                    continue;
                }
                chart.draw_series(std::iter::once(Circle::new(
                    (x, y),
                    6,
                    BLACK.stroke_width(2),
                )))?;
                chart.draw_series(std::iter::once(Circle::new((x, y), 4, WHITE.filled())))?;
                let text = labels.join(", ");
                // a light box keeps the label readable over a dense attractor
                let width = 11 * text.chars().count() as i32 + 8;
                chart.draw_series(std::iter::once(
                    EmptyElement::at((x, y))
                        + Rectangle::new([(6, -27), (6 + width, -5)], WHITE.mix(0.8).filled())
                        + Text::new(
                            text,
                            (10, -25),
                            (FONT, 17).into_font().style(FontStyle::Bold),
                        ),
                ))?;
            }
            if let Some((_, x)) = self.escape {
                let (ex, ey) = (x[i].clamp(rx.0, rx.1), x[j].clamp(ry.0, ry.1));
                chart.draw_series(std::iter::once(Cross::new(
                    (ex, ey),
                    8,
                    ESCAPE_COLOR.stroke_width(3),
                )))?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::artifact::Scratch;
    use crate::settings::Quality;
    use model::Variant;

    #[test]
    fn an_early_escape_is_shown_from_t0_and_a_bounded_run_after_the_transient() {
        let scratch = Scratch::new("fig5");
        let (transient, record, _) = horizon(Quality::Quick);
        for variant in [Variant::Printed, Variant::DoubleWell] {
            let made = scratch.run::<Fig5>(variant).unwrap();
            assert_eq!(made.files.len(), 3);
            let csv = scratch.read(&format!("{}/fig5.csv", variant.name()));
            let times: Vec<f64> = csv
                .lines()
                .skip(1)
                .map(|l| l.split(',').next().unwrap().parse().unwrap())
                .collect();
            assert!(!csv.contains("NaN"));
            match variant {
                // the printed model escapes at t ≈ 8.5, inside the transient
                Variant::Printed => {
                    assert_eq!(made.summary["outcome"], "escaped");
                    assert_eq!(made.summary["escaped_during_transient"], true);
                    assert_eq!(times[0], 0.0);
                    assert!(*times.last().unwrap() < transient);
                }
                _ => {
                    assert_eq!(made.summary["outcome"], "completed");
                    assert!((times[0] - transient).abs() < 1e-9);
                    assert!((times.last().unwrap() - (transient + record)).abs() < 1e-9);
                }
            }
        }
    }
}
