//! The bifurcation curves drawn over a plane ([`crate::compute::curves`]):
//! a colour per kind, solid where the orbit's other multipliers are inside
//! the unit circle (a stable orbit bifurcates there: the orbit diagrams
//! and the class map see it), thin dashed where they are not; the
//! neutral-saddle stretches of a Neimark–Sacker curve (no bifurcation)
//! are not drawn. Codimension-two points are white-filled markers.

use analysis::{BifurcationKind, Codim2Kind};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::compute::curves::PlaneCurves;
use crate::plot::{Chart, DrawResult, FONT};

/// The colour of a curve of `kind`.
pub(super) fn curve_color(kind: BifurcationKind) -> RGBColor {
    match kind {
        BifurcationKind::PeriodDoubling => RGBColor(215, 25, 28),
        BifurcationKind::NeimarkSacker => RGBColor(240, 160, 0),
        _ => RGBColor(0, 0, 0),
    }
}

/// Draw every curve of `curves` and its codimension-two points.
pub(super) fn draw_curves<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    curves: &PlaneCurves,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    for c in &curves.curves {
        let color = curve_color(c.curve.kind);
        let pts = &c.curve.points;
        // runs of points with the same drawing
        let mut start = 0;
        while start < pts.len() {
            let style = |i: usize| (pts[i].others_stable, pts[i].neutral_saddle);
            let mut end = start + 1;
            while end < pts.len() && style(end) == style(start) {
                end += 1;
            }
            // the run's last segment reaches the next run's first point
            let to = end.min(pts.len() - 1);
            let line: Vec<(f64, f64)> = pts[start..=to].iter().map(|p| (p.a, p.b)).collect();
            match style(start) {
                (_, true) => {}
                (true, false) => {
                    chart.draw_series(LineSeries::new(line, color.stroke_width(3)))?;
                }
                (false, false) => {
                    chart.draw_series(DashedLineSeries::new(line, 6, 4, color.stroke_width(1)))?;
                }
            }
            start = end;
        }
        for z in &c.curve.codim2 {
            let at = EmptyElement::at((z.a, z.b));
            let white = WHITE.filled();
            let edge = BLACK.stroke_width(2);
            match z.kind {
                Codim2Kind::Cusp => chart.draw_series(std::iter::once(
                    at + TriangleMarker::new((0, 0), 8, white)
                        + TriangleMarker::new((0, 0), 8, edge),
                ))?,
                Codim2Kind::Resonance1to1
                | Codim2Kind::Resonance1to2
                | Codim2Kind::Resonance1to3
                | Codim2Kind::Resonance1to4 => chart.draw_series(std::iter::once(
                    at + Circle::new((0, 0), 6, white) + Circle::new((0, 0), 6, edge),
                ))?,
                _ => chart.draw_series(std::iter::once(
                    at + Rectangle::new([(-5, -5), (5, 5)], white)
                        + Rectangle::new([(-5, -5), (5, 5)], edge),
                ))?,
            };
        }
    }
    Ok(())
}

/// The key of the curves, from `y` down in `key`.
pub(super) fn draw_curve_key<DB: DrawingBackend>(key: &DrawingArea<DB, Shift>, y: i32) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let font = (FONT, 14).into_font();
    let kinds = [
        ("fold", BifurcationKind::Fold),
        ("period doubling", BifurcationKind::PeriodDoubling),
        ("Neimark–Sacker", BifurcationKind::NeimarkSacker),
    ];
    for (i, (name, kind)) in kinds.iter().enumerate() {
        let yy = y + 26 * i as i32 + 8;
        key.draw(&PathElement::new(
            vec![(10, yy), (32, yy)],
            curve_color(*kind).stroke_width(3),
        ))?;
        key.draw(&Text::new(*name, (36, yy - 7), font.clone()))?;
    }
    let y = y + 26 * kinds.len() as i32;
    key.draw(&Text::new(
        "solid: of a stable orbit",
        (10, y),
        font.clone(),
    ))?;
    key.draw(&Text::new(
        "dashed: of an unstable one",
        (10, y + 18),
        font.clone(),
    ))?;
    let y = y + 46;
    let white = WHITE.filled();
    let edge = BLACK.stroke_width(2);
    key.draw(
        &(EmptyElement::at((21, y + 8))
            + TriangleMarker::new((0, 0), 8, white)
            + TriangleMarker::new((0, 0), 8, edge)),
    )?;
    key.draw(&Text::new("cusp", (36, y + 1), font.clone()))?;
    key.draw(
        &(EmptyElement::at((21, y + 34))
            + Circle::new((0, 0), 6, white)
            + Circle::new((0, 0), 6, edge)),
    )?;
    key.draw(&Text::new("strong resonance", (36, y + 27), font.clone()))?;
    key.draw(
        &(EmptyElement::at((21, y + 60))
            + Rectangle::new([(-5, -5), (5, 5)], white)
            + Rectangle::new([(-5, -5), (5, 5)], edge)),
    )?;
    key.draw(&Text::new("fold-flip, fold/flip–NS", (36, y + 53), font))?;
    Ok(())
}
