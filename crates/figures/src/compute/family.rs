//! One-parameter families of the model: the field of a parameter by its
//! JSON name, and the systems with that field set to each value (Figure 8's
//! sweeps and the continued branches).

use model::{FuelSlosh, InitialState, Inputs, Params, Variant};

use crate::error::FigureError;

/// The field of the parameter or initial-condition entry `name`.
///
/// # Errors
/// [`FigureError::Params`] with [`model::ParamsError::UnknownField`].
pub fn field(name: &str) -> Result<&'static model::Field, FigureError> {
    model::field(name)
        .ok_or_else(|| FigureError::Params(model::ParamsError::UnknownField { field: name.into() }))
}

/// The family of systems of a panel: the parameters `p` with the field
/// `name` set to the argument, as `variant`. The field is set directly (as
/// Figure 8 does), so that a corrector step just outside the panel's range
/// is a system too.
///
/// # Errors
/// [`FigureError::Params`] if `name` is not a parameter field.
pub fn family(
    p: Params,
    variant: Variant,
    name: &'static str,
) -> Result<impl Fn(f64) -> FuelSlosh + Copy + Sync, FigureError> {
    let set = field(name)?.set;
    Ok(move |q: f64| {
        let mut inputs = Inputs {
            params: p,
            initial: InitialState::PAPER,
        };
        set(&mut inputs, q);
        FuelSlosh::new(&inputs.params, variant)
    })
}
