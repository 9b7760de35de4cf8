//! The error type of this crate: bad options, named; exhausted budgets;
//! which value of a sweep failed; cancellation.

use crate::base::control::Cancelled;

/// Why an algorithm returned no result. Every variant names what was wrong.
///
/// An escape of the trajectory is never an error: it is a typed outcome of
/// the run ([`Outcome`](crate::Outcome), [`LyapunovOutcome`](crate::LyapunovOutcome),
/// [`OrbitLabel::Escaped`](crate::OrbitLabel)).
#[derive(Debug, Clone, PartialEq)]
pub enum AnalysisError {
    /// An option is outside its valid range.
    InvalidOption {
        /// The option's name, e.g. `"dt"`.
        option: &'static str,
        /// The value given, as text (integers stay integers).
        value: String,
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
    /// One value of a sweep failed (e.g. the system made for it rejected the
    /// options); the others were not looked at.
    AtValue {
        /// Index of the value in the sweep.
        index: usize,
        /// The value, as text.
        value: String,
        /// What was wrong.
        source: Box<AnalysisError>,
    },
    /// The run was cancelled through its [`Control`](crate::Control).
    Cancelled(Cancelled),
}

impl AnalysisError {
    /// An [`AnalysisError::InvalidOption`].
    pub fn invalid(
        option: &'static str,
        value: impl std::fmt::Display,
        requirement: &'static str,
    ) -> Self {
        AnalysisError::InvalidOption {
            option,
            value: value.to_string(),
            requirement,
        }
    }

    /// The same error with the option renamed (for options derived from
    /// another, e.g. a continued transient).
    pub fn renamed(self, option: &'static str) -> Self {
        match self {
            AnalysisError::InvalidOption {
                value, requirement, ..
            } => AnalysisError::InvalidOption {
                option,
                value,
                requirement,
            },
            other => other,
        }
    }

    /// True if this is (or wraps) a cancellation.
    pub fn is_cancelled(&self) -> bool {
        match self {
            AnalysisError::Cancelled(_) => true,
            AnalysisError::AtValue { source, .. } => source.is_cancelled(),
            _ => false,
        }
    }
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
                    "adaptive integrator exceeded max_steps = {max_steps} at t = {}",
                    shown(*t)
                )
            }
            AnalysisError::AtValue {
                index,
                value,
                source,
            } => write!(f, "at sweep value #{index} = {value}: {source}"),
            AnalysisError::Cancelled(c) => write!(f, "{c}"),
        }
    }
}

impl std::error::Error for AnalysisError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            AnalysisError::AtValue { source, .. } => Some(source.as_ref()),
            AnalysisError::Cancelled(c) => Some(c),
            _ => None,
        }
    }
}

impl From<Cancelled> for AnalysisError {
    fn from(c: Cancelled) -> Self {
        AnalysisError::Cancelled(c)
    }
}

pub(crate) fn require_positive(option: &'static str, value: f64) -> Result<(), AnalysisError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(AnalysisError::invalid(option, value, "finite and > 0"))
    }
}

pub(crate) fn require_finite(option: &'static str, value: f64) -> Result<(), AnalysisError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(AnalysisError::invalid(option, value, "finite"))
    }
}

pub(crate) fn require_non_negative(option: &'static str, value: f64) -> Result<(), AnalysisError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(AnalysisError::invalid(option, value, "finite and >= 0"))
    }
}

/// Every component of the initial state finite.
pub(crate) fn require_finite_state<const N: usize>(x0: &[f64; N]) -> Result<(), AnalysisError> {
    match x0.iter().find(|v| !v.is_finite()) {
        Some(bad) => Err(AnalysisError::invalid("x0", bad, "finite")),
        None => Ok(()),
    }
}

/// A number in a message, at 5 significant digits (trailing zeros
/// dropped; exponent form outside `[1e-4, 1e6)`), instead of its
/// shortest round-trip form (`2.7161894525633303`): messages are read,
/// and the full value is in the data.
pub(crate) fn shown(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if (-4..6).contains(&mag) {
        let decimals = (4 - mag).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.4e}")
    }
}

#[cfg(test)]
mod tests {
    use super::shown;

    #[test]
    fn message_numbers_have_five_significant_digits() {
        assert_eq!(shown(2.7161894525633303), "2.7162");
        assert_eq!(shown(0.009941531913129846), "0.0099415");
        assert_eq!(shown(0.01), "0.01");
        assert_eq!(shown(5.18272913926606), "5.1827");
        assert_eq!(shown(12345.678), "12346");
        assert_eq!(shown(-0.866854999255878), "-0.86685");
        assert_eq!(shown(1e-7), "1.0000e-7");
        assert_eq!(shown(0.0), "0");
        assert_eq!(shown(f64::NAN), "NaN");
    }
}
