//! The planes' page: per plane, λ1 on a diverging scale centred on zero
//! (escapes in their own colour) and the class map with periodic regions by
//! period, the Table 1 point and the Figure 7 and 8 slices drawn on both.

use analysis::{AttractorClass, PlanePoint};
use model::{Inputs, Params};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::overlay;

use crate::compute::curves::{PlaneCurves, VariantCurves};
use crate::compute::planes::PlaneData;
use crate::plot::{self, Axes, DrawResult, Frame, Panels, ESCAPE_COLOR, FONT, PALETTE};
use crate::text::sig;

/// The frame of the panels.
const FRAME: Frame = Frame::new(10, Some(20), (48, 72), 240, (15, 17));

/// Width of the colour bar / legend strip right of each panel (px).
const KEY_WIDTH: u32 = 190;

/// Colour of λ1 on a diverging scale (green below zero, white at zero,
/// purple above), `scale` the |λ1| of full colour.
fn lambda_color(l: f64, scale: f64) -> RGBColor {
    let t = (l / scale).clamp(-1.0, 1.0);
    let (end, s) = if t < 0.0 {
        ((27.0, 120.0, 55.0), -t)
    } else {
        ((118.0, 42.0, 131.0), t)
    };
    let mix = |a: f64| (255.0 + (a - 255.0) * s).round() as u8;
    RGBColor(mix(end.0), mix(end.1), mix(end.2))
}

/// Colour of a point without an exponent that did not escape.
const NO_EXPONENT: RGBColor = RGBColor(150, 150, 150);

/// Colours of the periods 1, 2, 3, 4, 5–8, 9+ in the class map.
const PERIOD_COLORS: [(&str, RGBColor); 6] = [
    ("period 1", PALETTE[0]),
    ("period 2", PALETTE[1]),
    ("period 3", PALETTE[2]),
    ("period 4", RGBColor(230, 171, 2)),
    ("period 5–8", PALETTE[4]),
    ("period ≥ 9", RGBColor(140, 86, 75)),
];

const CHAOTIC: RGBColor = RGBColor(120, 0, 160);
const QUASI: RGBColor = RGBColor(102, 194, 165);
const UNDECIDED: RGBColor = crate::plot::UNDECIDED_COLOR;

fn class_color(c: &AttractorClass) -> RGBColor {
    match c {
        AttractorClass::Periodic { period } => {
            let i = match period {
                1..=4 => period - 1,
                5..=8 => 4,
                _ => 5,
            };
            PERIOD_COLORS[i].1
        }
        AttractorClass::Stationary => PERIOD_COLORS[0].1,
        AttractorClass::Chaotic => CHAOTIC,
        AttractorClass::QuasiPeriodic => QUASI,
        AttractorClass::Undecided(_) => UNDECIDED,
        AttractorClass::Escaped => ESCAPE_COLOR,
    }
}

pub(super) struct Drawn<'a> {
    /// The planes.
    pub data: &'a [PlaneData],
    /// The bifurcation curves over them.
    pub curves: &'a VariantCurves,
    /// The parameters (the Table 1 point and the slices).
    pub params: Params,
}

impl Panels for Drawn<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        for (k, d) in self.data.iter().enumerate() {
            let curves = self.curves.planes.iter().find(|c| c.spec.id == d.spec.id);
            draw_plane(d, curves, &self.params, k, false, &areas[2 * k])?;
            draw_plane(d, curves, &self.params, k, true, &areas[2 * k + 1])?;
        }
        Ok(())
    }
}

fn draw_plane<DB: DrawingBackend>(
    d: &PlaneData,
    curves: Option<&PlaneCurves>,
    params: &Params,
    k: usize,
    classes: bool,
    area: &DrawingArea<DB, Shift>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (xs, xu) = plot::symbol_unit(&d.grid.x.name);
    let (ys, yu) = plot::symbol_unit(&d.grid.y.name);
    let letter = (b'a' + 2 * k as u8 + classes as u8) as char;
    let c = d.counts();
    let (head, body) = area.split_vertically(50);
    let what = if classes { "attractor class" } else { "λ1" };
    head.draw(&Text::new(
        format!("({letter}) {what} over ({xs}, {ys})"),
        (16, 4),
        (FONT, 20).into_font(),
    ))?;
    head.draw(&Text::new(
        format!(
            "chaotic {:.1} % (area {} {xu}·{yu}), periodic {}, quasi-periodic {}, undecided {}, escaped {} of {} points",
            100.0 * c.chaotic_fraction,
            sig(c.chaotic_area, 3),
            c.periodic,
            c.quasi_periodic,
            c.undecided,
            c.escaped,
            c.points
        ),
        (16, 28),
        (FONT, 14).into_font(),
    ))?;
    let (w, _) = body.dim_in_pixel();
    let (plot_area, key) = body.split_horizontally(w.saturating_sub(KEY_WIDTH));
    let (gx, gy) = (&d.grid.x, &d.grid.y);
    let (dx, dy) = (gx.step().max(1e-12) / 2.0, gy.step().max(1e-12) / 2.0);
    let axes = Axes::new(
        (gx.min - dx, gx.max + dx),
        (gy.min - dy, gy.max + dy),
        format!("{xs} ({xu})"),
        format!("{ys} ({yu})"),
    );
    let mut chart = plot::chart(&plot_area, &FRAME, &axes)?;
    let scale = d
        .points
        .iter()
        .filter_map(PlanePoint::lambda1)
        .fold(0.0f64, |m, l| m.max(l.abs()))
        .max(1e-3);
    chart.draw_series(d.points.iter().map(|p| {
        let color = if classes {
            class_color(&p.class)
        } else if p.escape_time().is_some() {
            ESCAPE_COLOR
        } else {
            p.lambda1().map_or(NO_EXPONENT, |l| lambda_color(l, scale))
        };
        Rectangle::new([(p.x - dx, p.y - dy), (p.x + dx, p.y + dy)], color.filled())
    }))?;
    // the slices of Figures 7 and 8 and the Table 1 point
    let get = |name: &str| {
        let i = Inputs {
            params: *params,
            initial: model::InitialState::PAPER,
        };
        model::field(name).map_or(0.0, |f| (f.get)(&i))
    };
    let (px, py) = (get(&d.grid.x.name), get(&d.grid.y.name));
    let line = BLACK.stroke_width(2);
    if (gy.min..=gy.max).contains(&py) {
        chart.draw_series(DashedLineSeries::new(
            vec![(gx.min, py), (gx.max, py)],
            8,
            5,
            line,
        ))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at((gx.min, py))
                + Rectangle::new([(4, -22), (104, -4)], WHITE.mix(0.85).filled())
                + Text::new(d.spec.along_x, (7, -20), (FONT, 14).into_font()),
        ))?;
    }
    if (gx.min..=gx.max).contains(&px) {
        chart.draw_series(DashedLineSeries::new(
            vec![(px, gy.min), (px, gy.max)],
            8,
            5,
            line,
        ))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at((px, gy.max))
                + Rectangle::new([(4, 4), (74, 22)], WHITE.mix(0.85).filled())
                + Text::new(d.spec.along_y, (7, 6), (FONT, 14).into_font()),
        ))?;
    }
    if let Some(c) = curves {
        overlay::draw_curves(&mut chart, c)?;
    }
    chart.draw_series(std::iter::once(
        EmptyElement::at((px, py))
            + Circle::new((0, 0), 8, WHITE.filled())
            + Circle::new((0, 0), 8, BLACK.stroke_width(2))
            + Cross::new((0, 0), 5, BLACK.stroke_width(2))
            + Text::new("Table 1", (10, 6), (FONT, 15).into_font()),
    ))?;
    if classes {
        draw_class_key(&key)?;
        if curves.is_some() {
            overlay::draw_curve_key(&key, 300)?;
        }
        Ok(())
    } else {
        draw_colour_bar(&key, scale)
    }
}

/// The colour bar of λ1 (with the escape and no-exponent swatches below).
fn draw_colour_bar<DB: DrawingBackend>(key: &DrawingArea<DB, Shift>, scale: f64) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (_, h) = key.dim_in_pixel();
    let (bar, swatches) = key.split_vertically(h.saturating_sub(80));
    let mut chart = ChartBuilder::on(&bar)
        .margin(10)
        .margin_right(90)
        .y_label_area_size(0)
        .right_y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, -scale..scale)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_label_formatter(&|v| crate::text::tick(*v))
        .y_desc("λ1 (1/s)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .draw()?;
    let n = 120;
    chart.draw_series((0..n).map(|i| {
        let a = -scale + 2.0 * scale * i as f64 / n as f64;
        let b = -scale + 2.0 * scale * (i + 1) as f64 / n as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            lambda_color((a + b) / 2.0, scale).filled(),
        )
    }))?;
    for (i, (name, color)) in [("escaped", ESCAPE_COLOR), ("no exponent", NO_EXPONENT)]
        .iter()
        .enumerate()
    {
        let y = 10 + 24 * i as i32;
        swatches.draw(&Rectangle::new([(12, y), (30, y + 16)], color.filled()))?;
        swatches.draw(&Text::new(*name, (36, y + 1), (FONT, 14).into_font()))?;
    }
    Ok(())
}

/// The key of the class map.
fn draw_class_key<DB: DrawingBackend>(key: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut entries: Vec<(&str, RGBColor)> = vec![("chaotic", CHAOTIC), ("quasi-periodic", QUASI)];
    entries.extend(PERIOD_COLORS.iter().copied());
    entries.extend([("undecided", UNDECIDED), ("escaped", ESCAPE_COLOR)]);
    for (i, (name, color)) in entries.iter().enumerate() {
        let y = 20 + 26 * i as i32;
        key.draw(&Rectangle::new([(12, y), (30, y + 16)], color.filled()))?;
        key.draw(&Text::new(*name, (36, y + 1), (FONT, 14).into_font()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_diverging_scale_is_white_at_zero_and_saturates() {
        assert_eq!(lambda_color(0.0, 1.0), RGBColor(255, 255, 255));
        assert_eq!(lambda_color(5.0, 1.0), RGBColor(118, 42, 131));
        assert_eq!(lambda_color(-5.0, 1.0), RGBColor(27, 120, 55));
    }
}
