//! The plotting kit every figure draws with: bundled fonts, colours, one
//! [`Drawing`] rendered to PNG and SVG through [`Output`]'s atomic writes
//! ([`render_pair`]), line clipping and ranges; chart frames, legends and
//! escape markers in [`chart`](mod@chart); caption blocks and caption lines in
//! [`caption`]. Numbers in captions and tick labels are formatted by
//! [`crate::text`].

pub mod caption;
pub mod chart;
pub mod clip;

pub use caption::{
    draw_caption, escape_caption, initial_caption, params_caption, symbol_unit, variant_line,
};
pub use chart::{
    chart, escape_line, legend, line_key, nothing_to_plot, pieces, Axes, Chart, Frame, TIME_FRAME,
};
pub use clip::{clip_polyline, clip_polyline_2d, padded_range};

use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::FigureError;
use crate::output::Output;

/// The font family every figure uses; registered from the bundled DejaVu
/// Sans, so no system fonts are needed.
pub const FONT: &str = "sans-serif";

/// Series colours (colour-blind-safe Okabe–Ito palette).
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];

/// Colour of escape markers.
pub const ESCAPE_COLOR: RGBColor = RGBColor(200, 0, 0);

/// Colour of an undecided point (the planes' class, the basins' outcome).
pub const UNDECIDED_COLOR: RGBColor = RGBColor(205, 205, 205);

static FONTS: Once = Once::new();

/// Register the bundled fonts with plotters (idempotent, thread-safe).
pub fn ensure_fonts() {
    FONTS.call_once(|| {
        for (style, bytes) in [
            (FontStyle::Normal, dejavu::sans::regular()),
            (FontStyle::Bold, dejavu::sans::bold()),
            (FontStyle::Italic, dejavu::sans::oblique()),
            (FontStyle::Oblique, dejavu::sans::oblique()),
        ] {
            // The bundled TTFs are valid; a failure here would be a broken
            // dependency, and plotters would then fail visibly on first text.
            let _ = plotters::style::register_font(FONT, style, bytes);
        }
    });
}

/// Error type of drawing code, generic over the backend.
pub type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// A picture that can be drawn on any plotters backend (so the same code
/// makes the PNG and the SVG).
pub trait Drawing {
    /// Pixel size.
    fn size(&self) -> (u32, u32);
    /// Draw on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// Title, pixel size and panel grid (rows, columns) of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Bold title at the top.
    pub title: &'static str,
    /// Pixel size.
    pub size: (u32, u32),
    /// Panel grid, rows × columns.
    pub grid: (usize, usize),
}

/// What a figure draws into the areas of its panel grid (row by row).
pub trait Panels {
    /// Draw into `areas`.
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// A figure page: white, the layout's title and the caption lines at the
/// top, the panels below in the layout's grid.
#[derive(Debug, Clone)]
pub struct Figure<'l, P> {
    layout: &'l Layout,
    caption: Vec<String>,
    panels: P,
}

impl Layout {
    /// A layout (see the fields).
    pub const fn new(title: &'static str, size: (u32, u32), grid: (usize, usize)) -> Self {
        Self { title, size, grid }
    }
}

impl<'l, P: Panels> Figure<'l, P> {
    /// A page of `layout` with `caption` lines and `panels`.
    pub fn new(layout: &'l Layout, caption: Vec<String>, panels: P) -> Self {
        Self {
            layout,
            caption,
            panels,
        }
    }
}

impl<P: Panels> Drawing for Figure<'_, P> {
    fn size(&self) -> (u32, u32) {
        self.layout.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let body = draw_caption(root, self.layout.title, &self.caption)?;
        self.panels.draw(&body.split_evenly(self.layout.grid))
    }
}

/// Render `drawing` to `rel` (a `.png`) atomically.
///
/// # Errors
/// [`FigureError::Plot`] or [`FigureError::Io`] naming the file.
pub fn render_png(out: &Output, rel: &str, drawing: &impl Drawing) -> Result<String, FigureError> {
    ensure_fonts();
    let dest = out.path(rel);
    out.write_with(rel, |tmp| {
        let plot_err = |e: Box<dyn std::error::Error>| FigureError::Plot {
            path: dest.clone(),
            message: e.to_string(),
        };
        let root = BitMapBackend::new(tmp, drawing.size()).into_drawing_area();
        drawing.draw(&root).map_err(plot_err)?;
        root.present().map_err(|e| plot_err(Box::new(e)))
    })
}

/// Render `drawing` to `rel` (an `.svg`) atomically.
///
/// # Errors
/// [`FigureError::Plot`] or [`FigureError::Io`] naming the file.
pub fn render_svg(out: &Output, rel: &str, drawing: &impl Drawing) -> Result<String, FigureError> {
    ensure_fonts();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, drawing.size()).into_drawing_area();
        let plot_err = |e: Box<dyn std::error::Error>| FigureError::Plot {
            path: out.path(rel),
            message: e.to_string(),
        };
        drawing.draw(&root).map_err(plot_err)?;
        root.present().map_err(|e| plot_err(Box::new(e)))?;
    }
    out.write(rel, svg.as_bytes())
}

/// Render `drawing` to `<stem>.png` and `<stem>.svg` (in that order);
/// returns both relative names for the manifest.
///
/// # Errors
/// As [`render_png`] and [`render_svg`].
pub fn render_pair(
    out: &Output,
    stem: &str,
    drawing: &impl Drawing,
) -> Result<Vec<String>, FigureError> {
    Ok(vec![
        render_png(out, &format!("{stem}.png"), drawing)?,
        render_svg(out, &format!("{stem}.svg"), drawing)?,
    ])
}
