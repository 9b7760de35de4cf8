//! Captions: the block of lines at the top of every figure, and the lines
//! every caption shares (variant, parameters, initial condition, escape).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::FONT;
use crate::text::num;

/// `variant <name>: <summary>`, the first line of every caption (every
/// caption names the variant that produced it).
pub fn variant_line(variant: model::Variant) -> String {
    let spec = variant.spec();
    format!("variant `{}`: {}", spec.name, spec.summary)
}

/// The symbol and unit of the parameter `name` (its JSON name), for axis
/// labels and captions; `("?", "")` for a name that is no field.
pub fn symbol_unit(name: &str) -> (&'static str, &'static str) {
    model::field(name).map_or(("?", ""), |f| (f.symbol, f.unit))
}

/// One caption line listing every Table 1 parameter by its symbol.
pub fn params_caption(p: &model::Params) -> String {
    let inputs = model::Inputs {
        params: *p,
        ..model::Inputs::PAPER
    };
    model::FIELDS
        .iter()
        .filter(|f| f.kind == model::FieldKind::Parameter)
        .map(|f| format!("{} = {}", f.symbol, num((f.get)(&inputs), 6)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `x(0) = (θ0, q0, φ0, ψ0)` for captions.
pub fn initial_caption(x0: &[f64; 4]) -> String {
    let parts: Vec<String> = x0.iter().map(|v| num(*v, 6)).collect();
    format!("x(0) = (θ, q, φ, ψ) = ({})", parts.join(", "))
}

/// The caption line of an escape that ends the curves early:
/// `escaped at t = … s (reason): curves end at <where>; time axis
/// shortened to show it`.
pub fn escape_caption(e: &analysis::Escape<4>, curves_end_at: &str) -> String {
    format!(
        "escaped at t = {} s ({}): curves end at {curves_end_at}; time axis shortened to show it",
        num(e.t, 5),
        e.reason
    )
}

/// Draw caption lines at the top of `area`; returns the area below them.
///
/// # Errors
/// Drawing errors of the backend.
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
