//! The global-stability page of one variant: the basin shares of every
//! attractor against F, stacked, in the 4-D box and on the slice, with the
//! located bifurcations of Figure 8a's branches marked, and (printed) the
//! erosion map's safe fraction on the slice panel.

use analysis::GlobalContinuation;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::compute::stability::Continued;
use crate::plot::{self, Axes, DrawResult, Frame, Panels, PALETTE, UNDECIDED_COLOR};

const FRAME: Frame = Frame::new(10, Some(20), (44, 64), 240, (14, 16));

/// The escape layer's colour: a light red, so the attractors stand out.
const ESCAPE_FILL: RGBColor = RGBColor(248, 214, 214);

/// The smallest largest share of an attractor given a legend entry (the
/// others are drawn, unlabelled).
const LEGEND_SHARE: f64 = 0.02;

/// The stacked layers of `g`: per value, the shares of global attractors
/// `0..n` (0 where absent), then the undecided share, then the escapes'.
pub(super) fn layers(g: &GlobalContinuation<4>) -> Vec<Vec<f64>> {
    let n = g.lifetimes.len();
    g.values
        .iter()
        .map(|v| {
            let fr = &v.stability.fractions;
            let mut row = vec![0.0; n + 2];
            for (local, &id) in v.ids.iter().enumerate() {
                row[id] = fr.attractors[local].value;
            }
            row[n] = fr.undecided.value;
            row[n + 1] = fr.escaped.value;
            row
        })
        .collect()
}

/// What the page draws.
pub(super) struct StackPanels<'a> {
    /// The continuations.
    pub c: &'a Continued,
    /// The located bifurcations on Figure 8a's branches: F and kind.
    pub points: &'a [(f64, &'static str)],
    /// The erosion maps' safe fractions on the slice (F, share), printed
    /// only.
    pub erosion: &'a [(f64, f64)],
    /// The erosion maps' points per axis.
    pub erosion_n: usize,
}

impl StackPanels<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        g: &GlobalContinuation<4>,
        title: String,
        erosion: &[(f64, f64)],
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let f = &self.c.f;
        let (lo, hi) = (f[0], *f.last().expect("at least one F"));
        let axes = Axes::new(
            (lo, hi.max(lo + 1e-9)),
            (0.0, 1.08),
            "F (rad/s²)",
            "share of the initial states (1)",
        )
        .title(title, 16);
        let mut chart = plot::chart(area, &FRAME, &axes)?;
        let rows = layers(g);
        let n = g.lifetimes.len();
        let mut below = vec![0.0; f.len()];
        for layer in 0..n + 2 {
            let above: Vec<f64> = below.iter().zip(&rows).map(|(b, r)| b + r[layer]).collect();
            let color = match layer {
                l if l < n => PALETTE[l % PALETTE.len()],
                l if l == n => UNDECIDED_COLOR,
                _ => ESCAPE_FILL,
            };
            let outline: Vec<(f64, f64)> = f
                .iter()
                .zip(&below)
                .map(|(x, y)| (*x, *y))
                .chain(f.iter().zip(&above).rev().map(|(x, y)| (*x, *y)))
                .collect();
            let peak = rows.iter().map(|r| r[layer]).fold(0.0, f64::max);
            let s = chart.draw_series(std::iter::once(Polygon::new(outline, color.filled())))?;
            if layer < n && peak >= LEGEND_SHARE {
                s.label(format!("attractor #{layer}"))
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled())
                    });
            } else if layer == n && peak > 0.0 {
                s.label("undecided").legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled())
                });
            } else if layer == n + 1 && peak > 0.0 {
                s.label("escapes").legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled())
                });
            }
            below = above;
        }
        if !self.points.is_empty() {
            chart
                .draw_series(self.points.iter().map(|(p, _)| {
                    PathElement::new([(*p, 1.0), (*p, 1.08)], BLACK.stroke_width(2))
                }))?
                .label("located bifurcation (Fig. 8a branches)")
                .legend(plot::line_key(BLACK, 2));
        }
        if !erosion.is_empty() {
            chart
                .draw_series(LineSeries::new(
                    erosion.iter().copied(),
                    BLACK.stroke_width(2),
                ))?
                .label(format!(
                    "safe fraction of the {0} × {0} basin maps",
                    self.erosion_n
                ))
                .legend(plot::line_key(BLACK, 2));
            chart.draw_series(
                erosion
                    .iter()
                    .map(|&(x, y)| Circle::new((x, y), 3, BLACK.filled())),
            )?;
        }
        plot::legend(&mut chart, SeriesLabelPosition::UpperRight, 13)?;
        Ok(())
    }
}

impl Panels for StackPanels<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let s = &self.c.settings;
        self.panel(
            &areas[0],
            &self.c.full,
            format!(
                "4-D box: θ0, q0, φ0, ψ0 within ±{} ({} draws)",
                s.half_width[0], s.samples
            ),
            &[],
        )?;
        self.panel(
            &areas[1],
            &self.c.slice,
            format!("(θ0, q0) slice, φ0, ψ0 as stated ({} draws)", s.samples),
            self.erosion,
        )
    }
}
