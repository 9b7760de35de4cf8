//! [`ParamsError`]: what is wrong with a parameter set or a parameter
//! file, each variant naming the field (or the place in the text) and the
//! value as written.

use super::fields::FIELDS;

/// What is wrong with a parameter set. Every variant names the field (or
/// the position in the text) and the value.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamsError {
    /// The text is not valid JSON.
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// serde_json's description.
        message: String,
    },
    /// The JSON is valid but not an object.
    NotAnObject {
        /// What it is instead (`"array"`, `"number"`, …).
        found: &'static str,
    },
    /// A key that is not a parameter.
    UnknownField {
        /// The key.
        field: String,
    },
    /// A parameter whose value is not a number.
    NotANumber {
        /// The key.
        field: String,
        /// The JSON value given, as text.
        found: String,
    },
    /// A parameter that is NaN or infinite.
    NonFinite {
        /// The key.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A damping (ζ, cs) below zero.
    NegativeDamping {
        /// The key.
        field: &'static str,
        /// The value.
        value: f64,
        /// The value as written in the parameter file (`-1.50`), when it
        /// came from one; `None` for a value set in code.
        written: Option<String>,
    },
    /// A frequency (ωn, ωs, ω) that is zero or negative.
    NonPositiveFrequency {
        /// The key.
        field: &'static str,
        /// The value.
        value: f64,
        /// The value as written in the parameter file (`-1.50`), when it
        /// came from one; `None` for a value set in code.
        written: Option<String>,
    },
    /// The text starts with a UTF-8 byte-order mark, which JSON forbids
    /// (RFC 8259 §8.1) and which editors hide.
    ByteOrderMark,
    /// The text is empty or only whitespace.
    Empty,
    /// The object sets the same field twice (JSON parsers disagree on
    /// which one wins; serde_json would silently keep the last).
    DuplicateField {
        /// The key.
        field: &'static str,
        /// The first value, as written.
        first: String,
        /// The repeated value, as written.
        second: String,
    },
    /// A number written as `-0` (any spelling of negative zero): a sign
    /// that means nothing in the model and usually a typo.
    NegativeZero {
        /// The key.
        field: &'static str,
        /// The value, as written.
        text: String,
    },
    /// A nonzero number too small for an `f64`: it would be read as 0 or
    /// as a subnormal number (below 2.2e-308 in magnitude), losing what
    /// was written.
    Underflow {
        /// The key.
        field: &'static str,
        /// The value, as written.
        text: String,
    },
}

impl ParamsError {
    /// The field the error is about, if it is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            ParamsError::Syntax { .. }
            | ParamsError::NotAnObject { .. }
            | ParamsError::ByteOrderMark
            | ParamsError::Empty => None,
            ParamsError::UnknownField { field } | ParamsError::NotANumber { field, .. } => {
                Some(field)
            }
            ParamsError::NonFinite { field, .. }
            | ParamsError::NegativeDamping { field, .. }
            | ParamsError::NonPositiveFrequency { field, .. }
            | ParamsError::DuplicateField { field, .. }
            | ParamsError::NegativeZero { field, .. }
            | ParamsError::Underflow { field, .. } => Some(field),
        }
    }
}

impl std::fmt::Display for ParamsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamsError::Syntax {
                line,
                column,
                message,
            } => {
                write!(
                    f,
                    "malformed JSON at line {line}, column {column}: {message}"
                )
            }
            ParamsError::NotAnObject { found } => {
                write!(f, "expected a JSON object of parameters, found {found}")
            }
            ParamsError::UnknownField { field } => {
                let known: Vec<&str> = FIELDS.iter().map(|f| f.name).collect();
                write!(
                    f,
                    "unknown field `{field}`; known fields: {}",
                    known.join(", ")
                )
            }
            ParamsError::NotANumber { field, found } => {
                let found = abbreviate(found);
                write!(f, "field `{field}`: expected a number, found {found}")
            }
            ParamsError::NonFinite { field, value } => {
                write!(f, "field `{field}`: value {value:?} is not finite")
            }
            ParamsError::NegativeDamping {
                field,
                value,
                written,
            } => {
                let got = as_written(*value, written.as_deref());
                write!(f, "field `{field}`: damping must be >= 0, got {got}")
            }
            ParamsError::NonPositiveFrequency {
                field,
                value,
                written,
            } => {
                let got = as_written(*value, written.as_deref());
                write!(f, "field `{field}`: frequency must be > 0, got {got}")
            }
            ParamsError::ByteOrderMark => write!(
                f,
                "the text starts with a byte-order mark (U+FEFF), which JSON does not allow; \
                 remove the UTF-8 byte-order mark (save the file as UTF-8 without BOM)"
            ),
            ParamsError::Empty => write!(
                f,
                "the parameter file is empty; expected a JSON object such as {{\"beta\": 0.8}} \
                 (or {{}} for Table 1)"
            ),
            ParamsError::DuplicateField {
                field,
                first,
                second,
            } => {
                let (first, second) = (abbreviate(first), abbreviate(second));
                write!(
                    f,
                    "field `{field}` is set more than once (first {first}, then {second}); \
                     set each field at most once"
                )
            }
            ParamsError::NegativeZero { field, text } => write!(
                f,
                "field `{field}`: value {text} is negative zero; write 0 without a sign"
            ),
            ParamsError::Underflow { field, text } => write!(
                f,
                "field `{field}`: value {text} underflows: it is nonzero but too small for a \
                 64-bit float (it would be read as 0 or a subnormal number, below 2.2e-308 \
                 in magnitude); write 0 or a larger value"
            ),
        }
    }
}

impl std::error::Error for ParamsError {}

/// A value for a message: its text as written (abbreviated) if known,
/// else the parsed number.
fn as_written(value: f64, written: Option<&str>) -> String {
    match written {
        Some(text) => abbreviate(text).into_owned(),
        None => format!("{value:?}"),
    }
}

/// At most 80 characters of a value as written, for messages.
pub(super) fn abbreviate(text: &str) -> std::borrow::Cow<'_, str> {
    const MAX: usize = 80;
    match text.char_indices().nth(MAX) {
        None => text.into(),
        Some((cut, _)) => format!("{}… ({} bytes in all)", &text[..cut], text.len()).into(),
    }
}
