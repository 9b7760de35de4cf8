//! The error type of this crate: bad options, named.

/// An algorithm was called with options it cannot work with. Every variant
/// names the option and the offending value.
#[derive(Debug, Clone, PartialEq)]
pub enum AnalysisError {
    /// An option is outside its valid range.
    InvalidOption {
        /// The option's name, e.g. `"dt"`.
        option: &'static str,
        /// The value given.
        value: f64,
        /// What is required, e.g. `"finite and > 0"`.
        requirement: &'static str,
    },
    /// An adaptive integrator used up its step budget.
    TooManySteps {
        /// The budget.
        max_steps: u64,
        /// The time reached.
        t: f64,
    },
}

impl std::fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AnalysisError::InvalidOption {
                option,
                value,
                requirement,
            } => {
                write!(f, "option `{option}` = {value}: must be {requirement}")
            }
            AnalysisError::TooManySteps { max_steps, t } => {
                write!(
                    f,
                    "adaptive integrator exceeded max_steps = {max_steps} at t = {t}"
                )
            }
        }
    }
}

impl std::error::Error for AnalysisError {}

pub(crate) fn require_positive(option: &'static str, value: f64) -> Result<(), AnalysisError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(AnalysisError::InvalidOption {
            option,
            value,
            requirement: "finite and > 0",
        })
    }
}

pub(crate) fn require_finite(option: &'static str, value: f64) -> Result<(), AnalysisError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(AnalysisError::InvalidOption {
            option,
            value,
            requirement: "finite",
        })
    }
}
