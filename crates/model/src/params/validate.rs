//! The rules a parameter set must meet: every field finite, the dampings
//! ζ, cs ≥ 0, the frequencies ωn, ωs, ω > 0 (each field's
//! [`Constraint`]), checked in [`FIELDS`] order.

use super::error::ParamsError;
use super::fields::{field, Constraint, FieldKind, FIELDS};
use super::inputs::{InitialState, Inputs, Params};

impl Params {
    /// Check every parameter: finite; dampings ζ, cs ≥ 0; frequencies ωn,
    /// ωs, ω > 0. The first problem found (in [`FIELDS`] order) is returned.
    ///
    /// # Errors
    /// [`ParamsError::NonFinite`], [`ParamsError::NegativeDamping`] or
    /// [`ParamsError::NonPositiveFrequency`], naming the field and value.
    pub fn validate(&self) -> Result<(), ParamsError> {
        Inputs {
            params: *self,
            initial: InitialState::PAPER,
        }
        .validate()
    }

    /// A copy with the parameter `name` set to `value` (for parameter
    /// sweeps), validated.
    ///
    /// # Errors
    /// [`ParamsError::UnknownField`] for a name that is not a parameter (the
    /// initial condition is not one); validation errors as
    /// [`validate`](Params::validate).
    pub fn with(&self, name: &str, value: f64) -> Result<Params, ParamsError> {
        let fld = field(name)
            .filter(|f| f.kind == FieldKind::Parameter)
            .ok_or_else(|| ParamsError::UnknownField {
                field: name.to_string(),
            })?;
        let mut i = Inputs {
            params: *self,
            initial: InitialState::PAPER,
        };
        (fld.set)(&mut i, value);
        i.validate()?;
        Ok(i.params)
    }
}

impl Inputs {
    /// Check every field: finite; dampings ζ, cs ≥ 0; frequencies ωn, ωs,
    /// ω > 0. The first problem found (in [`FIELDS`] order) is returned.
    ///
    /// # Errors
    /// [`ParamsError::NonFinite`], [`ParamsError::NegativeDamping`] or
    /// [`ParamsError::NonPositiveFrequency`], naming the field and value.
    pub fn validate(&self) -> Result<(), ParamsError> {
        for fld in FIELDS {
            let value = (fld.get)(self);
            let field = fld.name;
            if !value.is_finite() {
                return Err(ParamsError::NonFinite { field, value });
            }
            match fld.constraint {
                Constraint::Any => {}
                Constraint::NonNegative if value < 0.0 => {
                    return Err(ParamsError::NegativeDamping {
                        field,
                        value,
                        written: None,
                    })
                }
                Constraint::Positive if value <= 0.0 => {
                    return Err(ParamsError::NonPositiveFrequency {
                        field,
                        value,
                        written: None,
                    })
                }
                _ => {}
            }
        }
        Ok(())
    }
}
