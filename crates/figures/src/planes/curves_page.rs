//! The curves of one plane on a page of their own (`cargo xtask curves`,
//! any two parameter fields): the curves and their codimension-two points
//! as [`overlay`](super::overlay) draws them on the planes, over the
//! plane's box, with the line of the fixed second parameter the starts were
//! located on (blue, dashed), the key on the right, and the two CSV files beside it.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::overlay;
use crate::compute::curves::{codim2_csv, points_csv, PlaneCurves};
use crate::error::FigureError;
use crate::output::Output;
use crate::plot::{self, Axes, DrawResult, Frame, Layout, Panels, FONT};

/// Title, size and grid of the page.
const LAYOUT: Layout = Layout::new("Bifurcation curves in two parameters", (1400, 1100), (1, 1));

/// The frame of the chart.
const FRAME: Frame = Frame::new(10, Some(20), (48, 72), 160, (15, 17));

/// The colour of the line of the fixed second parameter.
const FIXED_LINE: RGBColor = RGBColor(40, 90, 200);

/// Width of the key strip right of the chart (px).
const KEY_WIDTH: u32 = 230;

struct Page<'a> {
    curves: &'a PlaneCurves,
}

impl Panels for Page<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let Some(area) = areas.first() else {
            return Ok(());
        };
        let spec = &self.curves.spec;
        let (xs, xu) = plot::symbol_unit(spec.x.0);
        let (ys, yu) = plot::symbol_unit(spec.y.0);
        let (w, _) = area.dim_in_pixel();
        let (plot_area, key) = area.split_horizontally(w.saturating_sub(KEY_WIDTH));
        let axes = Axes::new(
            (spec.x.1, spec.x.2),
            (spec.y.1, spec.y.2),
            format!("{xs} ({xu})"),
            format!("{ys} ({yu})"),
        );
        let mut chart = plot::chart(&plot_area, &FRAME, &axes)?;
        let fixed = self.curves.fixed;
        chart.draw_series(DashedLineSeries::new(
            vec![(spec.x.1, fixed), (spec.x.2, fixed)],
            10,
            6,
            FIXED_LINE.stroke_width(2),
        ))?;
        overlay::draw_curves(&mut chart, self.curves)?;
        let font = (FONT, 14).into_font();
        key.draw(&PathElement::new(
            vec![(10, 30), (32, 30)],
            FIXED_LINE.stroke_width(2),
        ))?;
        key.draw(&Text::new(
            format!("{ys} = {fixed}:"),
            (36, 23),
            font.clone(),
        ))?;
        key.draw(&Text::new("the starts' line", (36, 41), font))?;
        overlay::draw_curve_key(&key, 70)?;
        Ok(())
    }
}

/// Write `<stem>.png`, `<stem>.csv` (every curve point,
/// [`points_csv`]) and `<stem>_codim2.csv` ([`codim2_csv`]) of `curves`
/// under `out`, each atomically; the files written, in that order.
///
/// # Errors
/// A file that cannot be written, naming it.
pub fn write_curves_page(
    out: &Output,
    stem: &str,
    caption: Vec<String>,
    curves: &PlaneCurves,
) -> Result<Vec<String>, FigureError> {
    let one = std::slice::from_ref(curves);
    let drawing = plot::Figure::new(&LAYOUT, caption, Page { curves });
    Ok(vec![
        plot::render_png(out, &format!("{stem}.png"), &drawing)?,
        out.write(&format!("{stem}.csv"), points_csv(one).as_bytes())?,
        out.write(&format!("{stem}_codim2.csv"), codim2_csv(one).as_bytes())?,
    ])
}
