//! Shared plotting machinery: bundled fonts, PNG/SVG rendering through
//! [`Output`]'s atomic writes, line clipping, colours and captions.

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

/// Split a polyline into the pieces inside `lo ≤ y ≤ hi`, interpolating
/// the crossing points, so nothing is drawn outside a chart's frame.
/// Non-finite points break the line.
pub fn clip_polyline(points: &[(f64, f64)], (lo, hi): (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let finish = |cur: &mut Vec<(f64, f64)>, pieces: &mut Vec<Vec<(f64, f64)>>| {
        if cur.len() > 1 {
            pieces.push(std::mem::take(cur));
        }
        cur.clear();
    };
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
            finish(&mut cur, &mut pieces);
            continue;
        }
        // parameter interval [t0, t1] of the segment a + t (b - a) inside the band
        let (t0, t1) = if a.1 == b.1 {
            if (lo..=hi).contains(&a.1) {
                (0.0, 1.0)
            } else {
                (1.0, 0.0)
            }
        } else {
            let (ta, tb) = ((lo - a.1) / (b.1 - a.1), (hi - a.1) / (b.1 - a.1));
            (ta.min(tb).max(0.0), ta.max(tb).min(1.0))
        };
        if t0 > t1 {
            finish(&mut cur, &mut pieces);
            continue;
        }
        let at = |t: f64| {
            if t == 0.0 {
                a
            } else if t == 1.0 {
                b
            } else {
                (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
            }
        };
        if t0 > 0.0 || cur.is_empty() {
            finish(&mut cur, &mut pieces);
            cur.push(at(t0));
        }
        cur.push(at(t1));
        if t1 < 1.0 {
            finish(&mut cur, &mut pieces);
        }
    }
    finish(&mut cur, &mut pieces);
    pieces
}

/// `(min, max)` of finite values, padded by `pad` of the span on each side;
/// a degenerate span becomes ±1 around the value, an empty set (-1, 1).
pub fn padded_range(values: impl IntoIterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        return (lo - 1.0, hi + 1.0);
    }
    (lo - pad * span, hi + pad * span)
}

/// A number for captions: up to `sig` significant figures, no trailing
/// zeros, plain notation for moderate magnitudes.
pub fn num(v: f64, sig: usize) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{:.*e}", sig.saturating_sub(1), v);
    }
    let decimals = (sig as i32 - 1 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Axis tick label: like [`num`] with 4 significant figures, and never
/// `-0`.
pub fn tick(v: f64) -> String {
    // tick positions are computed in floating point: 0 may arrive as 1e-17
    let s = num(if v.abs() < 1e-12 { 0.0 } else { v }, 4);
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// One caption line listing every Table 1 parameter by its symbol.
pub fn params_caption(p: &model::Params) -> String {
    model::FIELDS
        .iter()
        .filter(|f| !f.name.ends_with('0'))
        .map(|f| format!("{} = {}", f.symbol, num((f.get)(p), 6)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `x(0) = (θ0, q0, φ0, ψ0)` for captions.
pub fn initial_caption(x0: &[f64; 4]) -> String {
    let parts: Vec<String> = x0.iter().map(|v| num(*v, 6)).collect();
    format!("x(0) = (θ, q, φ, ψ) = ({})", parts.join(", "))
}

/// Draw caption lines at the top of `area`; returns the area below them.
pub fn draw_caption<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    lines: &[String],
) -> Result<DrawingArea<DB, Shift>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let line_h: i32 = 20;
    let height = (34 + line_h * lines.len() as i32 + 8) as u32;
    let (top, rest) = area.split_vertically(height);
    top.draw(&Text::new(
        title.to_string(),
        (12, 8),
        (FONT, 22).into_font().style(FontStyle::Bold),
    ))?;
    for (i, l) in lines.iter().enumerate() {
        top.draw(&Text::new(
            l.clone(),
            (12, 36 + line_h * i as i32),
            (FONT, 15).into_font(),
        ))?;
    }
    Ok(rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_interpolates_exits_and_reentries() {
        let pts = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, -3.0), (4.0, 0.5)];
        let pieces = clip_polyline(&pts, (-1.0, 1.0));
        let expected = vec![
            vec![(0.0, 0.0), (0.5, 1.0)],
            vec![(1.5, 1.0), (2.0, 0.0), (2.0 + 1.0 / 3.0, -1.0)],
            vec![(3.0 + 2.0 / 3.5, -1.0), (4.0, 0.5)],
        ];
        assert_eq!(pieces.len(), expected.len());
        for (p, e) in pieces.iter().zip(&expected) {
            assert_eq!(p.len(), e.len());
            for (a, b) in p.iter().zip(e) {
                assert!(
                    (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                    "{p:?} vs {e:?}"
                );
            }
        }
        // a segment crossing the whole band keeps its middle part
        assert_eq!(
            clip_polyline(&[(0.0, -2.0), (4.0, 2.0)], (-1.0, 1.0)),
            vec![vec![(1.0, -1.0), (3.0, 1.0)]]
        );
    }

    #[test]
    fn clipping_drops_non_finite_points() {
        let pts = [(0.0, 0.0), (1.0, f64::NAN), (2.0, 0.0), (3.0, 0.5)];
        assert_eq!(
            clip_polyline(&pts, (-1.0, 1.0)),
            vec![vec![(2.0, 0.0), (3.0, 0.5)]]
        );
    }

    #[test]
    fn numbers_for_captions() {
        assert_eq!(num(0.02, 6), "0.02");
        assert_eq!(num(1.0, 6), "1");
        assert_eq!(num(8.545064, 4), "8.545");
        assert_eq!(num(-0.3266, 3), "-0.327");
        assert_eq!(num(1e-7, 3), "1.00e-7");
        assert_eq!(padded_range([1.0, 3.0], 0.05), (0.9, 3.1));
        assert_eq!(padded_range([], 0.05), (-1.0, 1.0));
        assert_eq!(tick(-5.551e-17), "0");
        assert_eq!(tick(-0.2), "-0.2");
    }
}
