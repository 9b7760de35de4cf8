//! The global-stability page of one variant: the basin shares of every
//! attractor against F, stacked, in the 4-D box and on the slice, with the
//! located bifurcations of Figure 8a's branches marked, and (printed) the
//! erosion map's safe fraction on the slice panel.

use analysis::{BasinMap, BasinPoint, GlobalContinuation, ManifoldBranch};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::compute::stability::Continued;
use crate::compute::tangency::VariantTangency;
use crate::plot::{self, Axes, DrawResult, Frame, Panels, ESCAPE_COLOR, PALETTE, UNDECIDED_COLOR};
use crate::text::num;

const FRAME: Frame = Frame::new(10, Some(20), (44, 64), 240, (14, 16));

/// The escape layer's colour: a light red, so the attractors stand out.
const ESCAPE_FILL: RGBColor = RGBColor(248, 214, 214);

/// The smallest largest share of an attractor given a legend entry (the
/// others are drawn, unlabelled: their shares are in the CSV and table).
const LEGEND_SHARE: f64 = 0.1;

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
    /// Their integrity measures (printed only).
    pub integrity: &'a [super::IntegrityPoint],
    /// The tangency, marked.
    pub tangency: Option<&'a VariantTangency>,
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
        let marks: Vec<(f64, String, bool)> = self.tangency.map_or_else(Vec::new, |t| {
            vec![
                (
                    t.coupled.p,
                    format!("tangency of the coupled model, F = {}", num(t.coupled.p, 3)),
                    false,
                ),
                (
                    t.melnikov,
                    format!(
                        "Melnikov threshold of the pitch equation alone, F = {}",
                        num(t.melnikov, 3)
                    ),
                    true,
                ),
            ]
        });
        for (f, label, dashed) in marks {
            if f < lo || f > hi {
                continue;
            }
            let line = [(f, 0.0), (f, 1.08)];
            if dashed {
                chart
                    .draw_series(DashedLineSeries::new(
                        line,
                        6,
                        4,
                        ESCAPE_COLOR.stroke_width(2),
                    ))?
                    .label(label)
                    .legend(plot::line_key(ESCAPE_COLOR, 1));
            } else {
                chart
                    .draw_series(LineSeries::new(line, ESCAPE_COLOR.stroke_width(2)))?
                    .label(label)
                    .legend(plot::line_key(ESCAPE_COLOR, 2));
            }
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
        if !erosion.is_empty() {
            let line = |pick: fn(&super::IntegrityPoint) -> Option<f64>| -> Vec<(f64, f64)> {
                self.integrity
                    .iter()
                    .filter_map(|p| Some((p.f, pick(p)?)))
                    .collect()
            };
            chart
                .draw_series(DashedLineSeries::new(
                    line(|p| p.gim),
                    8,
                    5,
                    BLACK.stroke_width(2),
                ))?
                .label("GIM (safe fraction / its F = 0 value)")
                .legend(plot::line_key(BLACK, 1));
            chart
                .draw_series(DashedLineSeries::new(
                    line(|p| p.lim),
                    2,
                    4,
                    LIM_COLOR.stroke_width(2),
                ))?
                .label("LIM (safe disc about the attractor / its F = 0 value)")
                .legend(plot::line_key(LIM_COLOR, 1));
        }
        plot::legend(&mut chart, SeriesLabelPosition::MiddleRight, 12)?;
        Ok(())
    }
}

/// The LIM line's colour.
const LIM_COLOR: RGBColor = RGBColor(90, 90, 90);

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

/// Neighbouring points of an image farther apart than this (in the (θ, q)
/// projection) are not joined: the curve is not resolved between them.
const BREAK: f64 = 0.25;

/// The manifold page: the basin map's cells, the branch's images projected
/// on (θ, q), the saddle's section point.
pub(super) struct ManifoldPanel<'a> {
    /// The branch.
    pub branch: &'a ManifoldBranch<4>,
    /// The map it is drawn over.
    pub map: &'a BasinMap<4>,
    /// The saddle's (θ, q).
    pub saddle: Option<(f64, f64)>,
}

/// A map cell's colour: light tints of the attractors' colours, so the
/// branch stands out.
fn tint(p: &BasinPoint) -> RGBColor {
    let mix = |c: RGBColor| {
        RGBColor(
            ((c.0 as u16 + 2 * 255) / 3) as u8,
            ((c.1 as u16 + 2 * 255) / 3) as u8,
            ((c.2 as u16 + 2 * 255) / 3) as u8,
        )
    };
    match p {
        BasinPoint::Escaped { .. } => WHITE,
        BasinPoint::Undecided { .. } => UNDECIDED_COLOR,
        BasinPoint::Attractor { id, .. } => mix(PALETTE[id % PALETTE.len()]),
    }
}

impl Panels for ManifoldPanel<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let m = self.map;
        let (x, y) = (m.slice.x, m.slice.y);
        let axes = Axes::new((x.min, x.max), (y.min, y.max), "θ (rad)", "q (rad/s)");
        let mut chart = plot::chart(&areas[0], &FRAME, &axes)?;
        let (dx, dy) = (x.step() / 2.0, y.step() / 2.0);
        chart.draw_series(m.points.iter().enumerate().map(|(k, p)| {
            let c = m.slice.point(k);
            Rectangle::new(
                [(c[0] - dx, c[1] - dy), (c[0] + dx, c[1] + dy)],
                tint(p).filled(),
            )
        }))?;
        let inside =
            |p: &[f64; 4]| p[0] >= x.min && p[0] <= x.max && p[1] >= y.min && p[1] <= y.max;
        let periods = self.branch.paths.iter().map(Vec::len).max().unwrap_or(0);
        for k in 0..periods {
            // the k-th image in u order, broken where a point has none (it
            // escaped or crossed before) or its neighbour is farther than
            // the curve is resolved (refinement capped there)
            let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            let mut last: Option<[f64; 4]> = None;
            for path in &self.branch.paths {
                match path.get(k) {
                    Some(p) => {
                        let far = last.is_some_and(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > BREAK);
                        if far {
                            pieces.push(Vec::new());
                        }
                        pieces.last_mut().expect("one piece").push((p[0], p[1]));
                        last = Some(*p);
                    }
                    None => {
                        pieces.push(Vec::new());
                        last = None;
                    }
                }
            }
            for piece in pieces.iter().filter(|p| p.len() > 1) {
                for clipped in plot::clip_polyline_2d(piece, (x.min, x.max), (y.min, y.max)) {
                    chart.draw_series(LineSeries::new(clipped, BLACK.stroke_width(1)))?;
                }
            }
            chart.draw_series(
                pieces
                    .iter()
                    .flatten()
                    .filter(|p| inside(&[p.0, p.1, 0.0, 0.0]))
                    .map(|p| Circle::new(*p, 1, BLACK.filled())),
            )?;
        }
        if let Some(s) = self.saddle {
            chart.draw_series(std::iter::once(Cross::new(
                s,
                7,
                ESCAPE_COLOR.stroke_width(3),
            )))?;
        }
        Ok(())
    }
}
