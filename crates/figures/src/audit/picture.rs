//! The verdicts in one picture (`verdicts.png`, `verdicts.svg` beside
//! `AUDIT.md`): a row per claim, a column per variant and one for the
//! paper against itself, each cell coloured by what its finding counts as
//! ([`super::Tally`]), a fragile
//! verdict marked with a black dot.

use plotters::coord::Shift;
use plotters::prelude::*;

use model::Variant;

use super::results::Audit;
use super::verdict::Tally;
use crate::plot::{draw_caption, DrawResult, Drawing, FONT};

/// A row's height and a cell's width, in pixels.
const ROW: i32 = 16;
const CELL: i32 = 120;
/// The width of the claim-id column.
const LABEL: i32 = 230;

/// The colour of what a finding counts as ([`Tally`]), and of no finding
/// (a claim about the paper alone has none per variant, a variant claim
/// none for the paper).
fn colour(t: Option<Tally>) -> RGBColor {
    match t {
        Some(Tally::Reproduced) => RGBColor(77, 175, 74),
        Some(Tally::NotReproduced) => RGBColor(228, 26, 28),
        Some(Tally::OnlyFromStart) => RGBColor(55, 126, 184),
        Some(Tally::Inconsistent) => RGBColor(255, 127, 0),
        Some(Tally::NotApplicable) => RGBColor(190, 190, 190),
        Some(Tally::NotCheckable) => RGBColor(235, 235, 235),
        None => WHITE,
    }
}

/// The picture of an audit's verdicts.
pub struct VerdictGrid<'a> {
    /// The audit.
    pub audit: &'a Audit,
}

impl VerdictGrid<'_> {
    fn columns() -> Vec<Option<Variant>> {
        Variant::ALL
            .iter()
            .copied()
            .map(Some)
            .chain(std::iter::once(None))
            .collect()
    }

    fn caption() -> Vec<String> {
        vec![
            "A row per claim of paper/claims.json (its page: paper/claims/<id>.md), a column per reading of the equations and one for the paper against itself.".to_string(),
            "Green reproduced, red not reproduced, blue fails only from the stated initial condition (it escapes; the claim holds on the bounded attractor), orange inconsistent, grey not applicable, light grey not checkable;".to_string(),
            "a black dot: fragile (the verdict moves with a cut-off, the window or the integrator).".to_string(),
        ]
    }
}

impl Drawing for VerdictGrid<'_> {
    fn size(&self) -> (u32, u32) {
        let cols = Self::columns().len() as i32;
        let rows = self.audit.results.len() as i32;
        (
            (LABEL + cols * CELL + 20).max(1400) as u32,
            (120 + 40 + rows * ROW + 20) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let body = draw_caption(root, "Every verdict of the audit", &Self::caption())?;
        let cols = Self::columns();
        let head = 30;
        for (c, v) in cols.iter().enumerate() {
            let name = v.map_or("(paper)".to_string(), |v| v.name().to_string());
            body.draw(&Text::new(
                name,
                (LABEL + c as i32 * CELL + 6, 8),
                (FONT, 14).into_font().style(FontStyle::Bold),
            ))?;
        }
        for (r, result) in self.audit.results.iter().enumerate() {
            let y = head + r as i32 * ROW;
            body.draw(&Text::new(
                result.claim.id.clone(),
                (8, y + 4),
                (FONT, 12).into_font(),
            ))?;
            for (c, v) in cols.iter().enumerate() {
                let f = result.findings.iter().find(|f| f.variant == *v);
                let x = LABEL + c as i32 * CELL;
                body.draw(&Rectangle::new(
                    [(x + 1, y + 1), (x + CELL - 1, y + ROW - 1)],
                    colour(f.map(|f| f.tally())).filled(),
                ))?;
                if f.is_some_and(|f| f.is_fragile()) {
                    body.draw(&Circle::new((x + CELL / 2, y + ROW / 2), 4, BLACK.filled()))?;
                }
            }
        }
        Ok(())
    }
}

/// Write `verdicts.png` and `verdicts.svg` of `audit` into `out`; returns
/// their names.
///
/// # Errors
/// Drawing and file errors, naming the file.
pub fn write_picture(
    out: &crate::output::Output,
    audit: &Audit,
) -> Result<Vec<String>, crate::error::FigureError> {
    crate::plot::render_pair(out, "verdicts", &VerdictGrid { audit })
}
