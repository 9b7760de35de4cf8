//! The model's inputs: its parameters (Table 1 of the paper, [`Params`]),
//! its initial condition ([`InitialState`]), and what a parameter file
//! sets, both together ([`Inputs`]), with a strict JSON reader that names
//! every problem it finds.
//!
//! One concept a file: the parameter types (`inputs`), the field registry
//! every check and message goes through (`fields`), the errors (`error`),
//! the rules a parameter set must meet (`validate`) and the strict JSON
//! reader (`json`). The family uses serde and
//! serde_json and nothing else of this crate. Reading files is not its
//! job: [`Inputs::from_json`] takes text.

mod error;
mod fields;
mod inputs;
mod json;
mod validate;

pub use error::ParamsError;
pub use fields::{field, Constraint, Field, FieldKind, FIELDS};
pub use inputs::{InitialState, Inputs, Params};
