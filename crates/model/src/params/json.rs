//! The strict JSON reader of parameter files: [`Inputs::override_json`]
//! and [`Inputs::from_json`], which accept exactly strict JSON whose every
//! number means what was written, and name the field and the value as
//! written in every error.
//!
//! serde_json reads the value; a scan of the text itself
//! ([`scan_members`]) finds what serde_json's map has lost: repeated keys
//! and the numbers as written (negative zero, underflow), and the field a
//! syntax error is in.

use super::error::{abbreviate, ParamsError};
use super::fields::field;
use super::inputs::Inputs;

impl Inputs {
    /// Parse a JSON object whose keys override the fields of `self`, then
    /// [`validate`](Inputs::validate). Keys not named keep their values, so
    /// `Inputs::PAPER.override_json(r#"{"beta": 0.8}"#)` is Table 1 with
    /// β = 0.8.
    ///
    /// The text must be strict JSON: no byte-order mark, not empty, one
    /// object, each key at most once, and every number exactly an `f64`
    /// that means what was written (no `-0`, nothing that underflows to 0
    /// or to a subnormal, nothing beyond the finite range).
    ///
    /// # Errors
    /// [`ParamsError`]: malformed JSON (line and column, and the field when
    /// the problem is in a value), a byte-order mark, an empty text, not an
    /// object, an unknown or repeated key, a value that is not a number, is
    /// negative zero or underflows, or a value rejected by
    /// [`validate`](Inputs::validate). Each names the field and the value
    /// as written.
    pub fn override_json(&self, text: &str) -> Result<Inputs, ParamsError> {
        if text
            .trim_start_matches(|c: char| c.is_ascii() && is_json_ws(c as u8))
            .starts_with('\u{feff}')
        {
            return Err(ParamsError::ByteOrderMark);
        }
        if text.bytes().all(is_json_ws) {
            return Err(ParamsError::Empty);
        }
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| syntax_error(text, &e))?;
        if !value.is_object() {
            return Err(ParamsError::NotAnObject {
                found: json_kind(&value),
            });
        }
        // serde_json's map keeps the last of duplicate keys and has lost
        // how numbers were written: read the members again from the text.
        let (members, complete) = scan_members(text);
        if !complete {
            return Err(ParamsError::Syntax {
                line: 1,
                column: 1,
                message: "the object could not be read member by member (a bug: please report \
                          it with the file)"
                    .into(),
            });
        }
        let mut p = *self;
        let mut seen: Vec<(&'static str, &str)> = Vec::new();
        for m in &members {
            let key = m.key.clone().unwrap_or_default();
            let fld = field(&key).ok_or(ParamsError::UnknownField { field: key })?;
            let field = fld.name;
            if let Some((_, first)) = seen.iter().find(|(n, _)| *n == field) {
                return Err(ParamsError::DuplicateField {
                    field,
                    first: (*first).to_string(),
                    second: m.raw.to_string(),
                });
            }
            seen.push((field, m.raw));
            let v: serde_json::Value =
                serde_json::from_str(m.raw).map_err(|e| syntax_error(text, &e))?;
            let x = v.as_f64().ok_or_else(|| ParamsError::NotANumber {
                field: field.to_string(),
                found: m.raw.to_string(),
            })?;
            if mantissa_is_nonzero(m.raw) && (x == 0.0 || x.is_subnormal()) {
                return Err(ParamsError::Underflow {
                    field,
                    text: m.raw.to_string(),
                });
            }
            if x == 0.0 && x.is_sign_negative() {
                return Err(ParamsError::NegativeZero {
                    field,
                    text: m.raw.to_string(),
                });
            }
            (fld.set)(&mut p, x);
        }
        // a rejected value is named as the file wrote it (`-1.50`)
        p.validate().map_err(|mut e| {
            if let ParamsError::NegativeDamping { field, written, .. }
            | ParamsError::NonPositiveFrequency { field, written, .. } = &mut e
            {
                *written = seen
                    .iter()
                    .find(|(n, _)| n == field)
                    .map(|(_, raw)| (*raw).to_string());
            }
            e
        })?;
        Ok(p)
    }

    /// [`override_json`](Inputs::override_json) on top of Table 1 and the
    /// stated initial condition.
    ///
    /// # Errors
    /// As [`override_json`](Inputs::override_json).
    pub fn from_json(text: &str) -> Result<Inputs, ParamsError> {
        Inputs::PAPER.override_json(text)
    }

    /// All fields as a pretty-printed JSON object (round-trips through
    /// [`from_json`](Inputs::from_json)).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a struct of f64 always serialises")
    }
}

/// JSON whitespace (RFC 8259 §2).
fn is_json_ws(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r')
}

/// One `"key": value` member of the top-level object, as written.
struct RawMember<'a> {
    /// The key, unescaped (`None` if it is not a valid JSON string).
    key: Option<String>,
    /// The value's text, exactly as written (no surrounding whitespace).
    raw: &'a str,
}

/// A lenient scan of the members of the top-level object of `text`, in
/// order and keeping duplicates (which `serde_json::Map` does not). It
/// never checks more than structure: on valid JSON it returns every
/// member and `true`; on invalid JSON the members before the first
/// problem it sees and `false` (used to say which field a syntax error
/// is in).
fn scan_members(text: &str) -> (Vec<RawMember<'_>>, bool) {
    let b = text.as_bytes();
    let mut members = Vec::new();
    let mut i = 0;
    let ws = |i: &mut usize| {
        while *i < b.len() && is_json_ws(b[*i]) {
            *i += 1;
        }
    };
    // the end (exclusive) of the string starting at the quote at `i`
    let string_end = |mut i: usize| -> Option<usize> {
        i += 1;
        while i < b.len() {
            match b[i] {
                b'\\' => i += 2,
                b'"' => return Some(i + 1),
                _ => i += 1,
            }
        }
        None
    };
    ws(&mut i);
    if b.get(i) != Some(&b'{') {
        return (members, false);
    }
    i += 1;
    loop {
        ws(&mut i);
        match b.get(i) {
            Some(b'}') => return (members, true),
            Some(b'"') => {}
            _ => return (members, false),
        }
        let Some(key_end) = string_end(i) else {
            return (members, false);
        };
        let key = serde_json::from_str::<String>(&text[i..key_end]).ok();
        i = key_end;
        ws(&mut i);
        if b.get(i) != Some(&b':') {
            return (members, false);
        }
        i += 1;
        ws(&mut i);
        let start = i;
        match b.get(i) {
            None => return (members, false),
            Some(b'"') => match string_end(i) {
                Some(e) => i = e,
                None => return (members, false),
            },
            Some(b'{' | b'[') => {
                let mut depth = 0usize;
                while i < b.len() {
                    match b[i] {
                        b'"' => match string_end(i) {
                            Some(e) => {
                                i = e;
                                continue;
                            }
                            None => return (members, false),
                        },
                        b'{' | b'[' => depth += 1,
                        b'}' | b']' => {
                            depth -= 1;
                            if depth == 0 {
                                i += 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                    i += 1;
                }
                if depth != 0 {
                    return (members, false);
                }
            }
            Some(_) => {
                while i < b.len() && !is_json_ws(b[i]) && !matches!(b[i], b',' | b'}' | b']') {
                    i += 1;
                }
            }
        }
        members.push(RawMember {
            key,
            raw: &text[start..i],
        });
        ws(&mut i);
        match b.get(i) {
            Some(b',') => i += 1,
            Some(b'}') => return (members, true),
            _ => return (members, false),
        }
    }
}

/// Whether the mantissa of a JSON number as written has a nonzero digit.
fn mantissa_is_nonzero(raw: &str) -> bool {
    raw.bytes()
        .take_while(|c| !matches!(c, b'e' | b'E'))
        .any(|c| matches!(c, b'1'..=b'9'))
}

/// A syntax error, with the field it is in when a scan can tell.
fn syntax_error(text: &str, e: &serde_json::Error) -> ParamsError {
    let mut message = e.to_string();
    let (members, _) = scan_members(text);
    // the first member whose value does not parse alone is where it is
    if let Some(m) = members
        .iter()
        .find(|m| serde_json::from_str::<serde_json::Value>(m.raw).is_err())
    {
        let key = m.key.as_deref().unwrap_or("?");
        let raw = abbreviate(m.raw);
        let why = match m.raw.trim_start_matches(['-', '+']).to_ascii_lowercase() {
            t if t == "nan" || t.starts_with("inf") => {
                "JSON has no NaN or infinity; write a finite number"
            }
            _ if m.raw.parse::<f64>().is_ok_and(f64::is_infinite) => {
                "the number is beyond the largest finite 64-bit float (about 1.8e308)"
            }
            _ => "not a JSON value",
        };
        message = format!("{message} (in field `{key}`, value {raw}: {why})");
    } else if let (members, true) = scan_members(text) {
        // the object is whole: what fails is after its closing brace
        let last = members
            .last()
            .and_then(|m| m.key.as_deref())
            .map_or(String::new(), |k| format!(", whose last field is `{k}`"));
        message = format!(
            "{message} (after the last field: text after the object's closing brace{last}; \
             a parameter file holds one object and nothing else)"
        );
    }
    ParamsError::Syntax {
        line: e.line(),
        column: e.column(),
        message,
    }
}

fn json_kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}
