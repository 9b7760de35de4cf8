//! The basins' pages: the Table 1 map, the safe basins at the panels'
//! amplitudes and the double-well map; and the erosion curve.

use analysis::{BasinMap, BasinPoint};
use model::Inputs;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::table::fractions;
use super::PANEL_F;
use crate::compute::basin_maps::{BasinData, HALF_WIDTH};
use crate::plot::{self, Axes, DrawResult, Frame, Panels, ESCAPE_COLOR, PALETTE, UNDECIDED_COLOR};

/// An escaping point: blank (white), so that the undecided points take
/// the planes' grey and the safe basins stand out on a mostly escaping
/// slice (the planes' red filled most of a panel).
const ESCAPED: RGBColor = RGBColor(255, 255, 255);
use crate::text::num;

const FRAME: Frame = Frame::new(10, Some(16), (44, 64), 240, (14, 16));

/// The colour of a point: its attractor's, white for an escape and the
/// planes' grey for an undecided point.
fn color(p: &BasinPoint) -> RGBColor {
    match p {
        BasinPoint::Escaped { .. } => ESCAPED,
        BasinPoint::Undecided { .. } => UNDECIDED_COLOR,
        BasinPoint::Attractor { id, .. } => PALETTE[id % PALETTE.len()],
    }
}

fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &BasinMap<4>,
    title: String,
    stated: (f64, f64),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let axes = Axes::new(
        (-HALF_WIDTH, HALF_WIDTH),
        (-HALF_WIDTH, HALF_WIDTH),
        "θ0 (rad)",
        "q0 (rad/s)",
    )
    .title(title, 16);
    let mut chart = plot::chart(area, &FRAME, &axes)?;
    let (dx, dy) = (m.slice.x.step() / 2.0, m.slice.y.step() / 2.0);
    chart.draw_series(m.points.iter().enumerate().map(|(k, p)| {
        let x = m.slice.point(k);
        Rectangle::new(
            [(x[0] - dx, x[1] - dy), (x[0] + dx, x[1] + dy)],
            color(p).filled(),
        )
    }))?;
    chart.draw_series(std::iter::once(Cross::new(
        stated,
        7,
        BLACK.stroke_width(3),
    )))?;
    Ok(())
}

/// A panel title's undecided share (nothing when there is none).
fn undecided_text(share: f64) -> String {
    if share > 0.0 {
        format!(", undecided {}", num(share, 3))
    } else {
        String::new()
    }
}

/// The maps' page.
pub(super) struct MapPanels<'a> {
    /// The maps.
    pub d: &'a BasinData,
    /// The inputs (the stated condition is marked).
    pub inputs: &'a Inputs,
}

impl Panels for MapPanels<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let stated = (self.inputs.initial.theta0, self.inputs.initial.q0);
        let f = fractions(&self.d.table1);
        draw_map(
            &areas[0],
            &self.d.table1,
            format!(
                "Table 1 (F = {}): escapes {}{}",
                num(self.inputs.params.f, 3),
                num(f.escaped.value, 3),
                undecided_text(f.undecided.value)
            ),
            stated,
        )?;
        if let (Some(dw), Some(area)) = (&self.d.double_well, areas.get(1 + PANEL_F.len())) {
            let safe = dw.map.points.iter().filter(|p| p.label().is_safe()).count();
            draw_map(
                area,
                &dw.map,
                format!(
                    "double-well, Table 1: safe {}{}",
                    num(safe as f64 / dw.map.points.len().max(1) as f64, 3),
                    undecided_text(fractions(&dw.map).undecided.value)
                ),
                stated,
            )?;
        }
        for (area, f) in areas[1..].iter().zip(PANEL_F) {
            if let Some(e) = self.d.erosion.iter().find(|e| (e.f - f).abs() < 1e-9) {
                let undecided = fractions(&e.map).undecided.value;
                draw_map(
                    area,
                    &e.map,
                    format!(
                        "F = {}: safe {}{}",
                        num(f, 3),
                        num(e.safe, 3),
                        undecided_text(undecided)
                    ),
                    stated,
                )?;
            }
        }
        Ok(())
    }
}

/// The erosion curve's page.
pub(super) struct ErosionPanel<'a> {
    /// The maps.
    pub d: &'a BasinData,
    /// Table 1's F, marked.
    pub f_table: f64,
}

impl Panels for ErosionPanel<'_> {
    fn draw<DB: DrawingBackend>(&self, areas: &[DrawingArea<DB, Shift>]) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let e = &self.d.erosion;
        let f_max = e.last().map_or(1.0, |p| p.f).max(1e-9);
        let axes = Axes::new(
            (0.0, f_max),
            (0.0, 1.05),
            "F (rad/s²)",
            "fraction of the slice (1)",
        );
        let mut chart = plot::chart(&areas[0], &FRAME, &axes)?;
        let safe0 = e.first().map_or(0.0, |p| p.safe);
        chart
            .draw_series(LineSeries::new(
                e.iter().map(|p| (p.f, p.safe)),
                PALETTE[0].stroke_width(2),
            ))?
            .label("safe fraction")
            .legend(plot::line_key(PALETTE[0], 2));
        if safe0 > 0.0 {
            chart
                .draw_series(LineSeries::new(
                    e.iter().map(|p| (p.f, p.safe / safe0)),
                    PALETTE[1].stroke_width(2),
                ))?
                .label("GIM (safe / safe at F = 0)")
                .legend(plot::line_key(PALETTE[1], 2));
        }
        let half = HALF_WIDTH * 2.0;
        chart
            .draw_series(LineSeries::new(
                e.iter()
                    .map(|p| (p.f, p.factor.map_or(0.0, |r| (r / half).min(1.0)))),
                PALETTE[2].stroke_width(2),
            ))?
            .label("IF / slice width")
            .legend(plot::line_key(PALETTE[2], 2));
        chart.draw_series(DashedLineSeries::new(
            [(self.f_table, 0.0), (self.f_table, 1.05)],
            6,
            4,
            ESCAPE_COLOR.stroke_width(1),
        ))?;
        plot::legend(&mut chart, SeriesLabelPosition::UpperRight, 14)?;
        Ok(())
    }
}
