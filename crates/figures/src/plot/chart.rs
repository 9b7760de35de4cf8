//! Charts: one frame style per figure ([`Frame`]), axes with their tick
//! labels and descriptions ([`Axes`], [`chart`]), legends, line series cut
//! into pieces, and the escape marker.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{DrawResult, ESCAPE_COLOR, FONT};
use crate::text::{num, tick};

/// A chart with `f64` axes on any backend.
pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The frame of a chart: margins, label areas, grid and font sizes (one
/// style per figure, shared by its panels).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frame {
    /// Margin on every side (px).
    pub margin: u32,
    /// A different right margin, if any (px).
    pub margin_right: Option<u32>,
    /// Heights of the x and widths of the y label areas (px).
    pub label_areas: (u32, u32),
    /// Grey level of the light grid lines.
    pub grid: u8,
    /// Font sizes of the tick labels and of the axis descriptions.
    pub fonts: (u32, u32),
}

impl Frame {
    /// A frame (see the fields).
    pub const fn new(
        margin: u32,
        margin_right: Option<u32>,
        label_areas: (u32, u32),
        grid: u8,
        fonts: (u32, u32),
    ) -> Self {
        Self {
            margin,
            margin_right,
            label_areas,
            grid,
            fonts,
        }
    }
}

/// The frame of the time-series panels (Figures 4 and 6).
pub const TIME_FRAME: Frame = Frame::new(12, None, (48, 80), 235, (16, 18));

/// What one chart shows: ranges, axis descriptions, an optional title.
#[derive(Debug, Clone, PartialEq)]
pub struct Axes {
    /// x range.
    pub x: (f64, f64),
    /// y range.
    pub y: (f64, f64),
    /// x-axis description.
    pub x_desc: String,
    /// y-axis description.
    pub y_desc: String,
    /// Title above the chart and its font size.
    pub title: Option<(String, u32)>,
    /// y tick labels below this value are left blank (a strip below the
    /// data that is not on the y scale).
    pub y_ticks_from: Option<f64>,
}

impl Axes {
    /// Ranges and axis descriptions, no title.
    pub fn new(
        x: (f64, f64),
        y: (f64, f64),
        x_desc: impl Into<String>,
        y_desc: impl Into<String>,
    ) -> Self {
        Self {
            x,
            y,
            x_desc: x_desc.into(),
            y_desc: y_desc.into(),
            title: None,
            y_ticks_from: None,
        }
    }

    /// With a title of font size `size` above the chart.
    pub fn title(self, text: impl Into<String>, size: u32) -> Self {
        Self {
            title: Some((text.into(), size)),
            ..self
        }
    }

    /// With blank y tick labels below `lo`.
    pub fn y_ticks_from(self, lo: f64) -> Self {
        Self {
            y_ticks_from: Some(lo),
            ..self
        }
    }
}

/// Build a chart on `area` in `frame` and draw its mesh: light grid, tick
/// labels by [`tick`], axis descriptions.
///
/// # Errors
/// Drawing errors of the backend.
pub fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    frame: &Frame,
    axes: &Axes,
) -> Result<Chart<'a, DB>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let mut builder = ChartBuilder::on(area);
    builder.margin(frame.margin);
    if let Some(right) = frame.margin_right {
        builder.margin_right(right);
    }
    if let Some((text, size)) = &axes.title {
        builder.caption(text, (FONT, *size));
    }
    builder
        .x_label_area_size(frame.label_areas.0)
        .y_label_area_size(frame.label_areas.1);
    let mut chart = builder.build_cartesian_2d(axes.x.0..axes.x.1, axes.y.0..axes.y.1)?;
    let floor = axes.y_ticks_from;
    let grid = frame.grid;
    chart
        .configure_mesh()
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| {
            if floor.is_some_and(|lo| *v < lo) {
                String::new()
            } else {
                tick(*v)
            }
        })
        .light_line_style(RGBColor(grid, grid, grid))
        .x_desc(axes.x_desc.clone())
        .y_desc(axes.y_desc.clone())
        .label_style((FONT, frame.fonts.0))
        .axis_desc_style((FONT, frame.fonts.1))
        .draw()?;
    Ok(chart)
}

/// The legend box: white, translucent, black border, at `position`.
///
/// # Errors
/// Drawing errors of the backend.
pub fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
    font_size: u32,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, font_size))
        .draw()?;
    Ok(())
}

/// A note across a chart with nothing to plot, `text` at 30 % of the x
/// range `x` and half the y range `y`.
///
/// # Errors
/// Drawing errors of the backend.
pub fn nothing_to_plot<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    text: &str,
    (x_lo, x_hi): (f64, f64),
    (lo, hi): (f64, f64),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart.draw_series(std::iter::once(Text::new(
        text.to_string(),
        (x_lo + 0.3 * (x_hi - x_lo), lo + 0.5 * (hi - lo)),
        (FONT, 18).into_font(),
    )))?;
    Ok(())
}

/// The legend key of a line series: a 20 px line of `color`, `width` px.
pub fn line_key(color: RGBColor, width: u32) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width))
}

/// Draw the pieces of one series in `color` with lines `width` px wide,
/// the first labelled `label` in the legend (key 2 px wide); a piece for
/// which `dots` is true also gets its points as dots, drawn before its
/// line.
///
/// # Errors
/// Drawing errors of the backend.
pub fn pieces<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    pieces: Vec<Vec<(f64, f64)>>,
    (color, width): (RGBColor, u32),
    label: &str,
    dots: impl Fn(&[(f64, f64)]) -> bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    for (j, piece) in pieces.into_iter().enumerate() {
        if dots(&piece) {
            chart.draw_series(piece.iter().map(|&p| Circle::new(p, 2, color.filled())))?;
        }
        let s = chart.draw_series(LineSeries::new(piece, color.stroke_width(width)))?;
        if j == 0 {
            s.label(label).legend(line_key(color, 2));
        }
    }
    Ok(())
}

/// The escape marker of a time axis: a vertical line at `t` across
/// `(lo, hi)`, labelled `escape at t = … s`.
///
/// # Errors
/// Drawing errors of the backend.
pub fn escape_line<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    t: f64,
    (lo, hi): (f64, f64),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart
        .draw_series(LineSeries::new(
            vec![(t, lo), (t, hi)],
            ESCAPE_COLOR.stroke_width(2),
        ))?
        .label(format!("escape at t = {} s", num(t, 5)))
        .legend(line_key(ESCAPE_COLOR, 2));
    Ok(())
}
