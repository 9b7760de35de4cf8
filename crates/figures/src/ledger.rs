//! The paper's claims as data (`paper/claims.json`): parsing, validation
//! and typed access. The xtask reads the file; this module parses text.
//!
//! A claim has an `id`, where it stands in the paper (`location`), a
//! `kind` — `value` (a number with the tolerance its printed digits imply),
//! `identity` (a relation the paper asserts) or `qualitative` (a statement
//! with a computable test) or `finding` (a finding of this reproduction
//! beside the paper's claims, stated in `quote`) — the paper's words (`quote`), and for values the
//! `reported` number(s) and `tolerance`.

use serde::{Deserialize, Serialize};

/// The whole ledger (`Default`: empty, for tests of figures that need none).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ledger {
    /// The paper, as cited.
    pub paper: String,
    /// Where its text is.
    pub source: String,
    /// Every claim.
    pub claims: Vec<Claim>,
}

/// What sort of statement a claim is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClaimKind {
    /// A number (or numbers) with a tolerance.
    Value,
    /// An internal relation the paper asserts.
    Identity,
    /// A statement with a computable test.
    Qualitative,
    /// A finding of this reproduction beside the paper's claims (its
    /// `quote` states the finding, not the paper's words; its `location`
    /// names the passage it bears on): never used to rank the readings.
    Finding,
}

/// A reported number, vector, matrix or list of complex numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reported {
    /// One number.
    Scalar(f64),
    /// A vector.
    Vector(Vec<f64>),
    /// A matrix, row-major.
    Matrix(Vec<Vec<f64>>),
    /// Complex numbers as `[re, im]` pairs.
    Complex(Vec<[f64; 2]>),
}

/// One claim of the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// Unique id, e.g. `eq.E_pm`.
    pub id: String,
    /// Section, equation, table or figure.
    pub location: String,
    /// Value, identity or qualitative.
    pub kind: ClaimKind,
    /// The paper's words, no longer than needed to identify the claim.
    pub quote: String,
    /// The reported value (kind `value`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reported: Option<Reported>,
    /// Tolerance implied by the printed digits (kind `value`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Anything a reader should know.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// What is wrong with the ledger or a lookup in it.
#[derive(Debug, Clone, PartialEq)]
pub enum LedgerError {
    /// Not valid JSON, an unknown field or kind, a missing field.
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// serde's description (names the field or kind).
        message: String,
    },
    /// Two claims share an id.
    DuplicateId(String),
    /// A `value` claim without `reported` or without a finite positive
    /// `tolerance`.
    IncompleteValue {
        /// The claim.
        id: String,
        /// What is missing.
        missing: &'static str,
    },
    /// A tolerance (on a claim of any kind) that is negative (`-0`
    /// included) or not finite.
    BadTolerance {
        /// The claim.
        id: String,
        /// The tolerance, as written when it was beyond the `f64` range.
        value: String,
    },
    /// A lookup for an id that is not in the ledger.
    Missing(String),
    /// A claim whose reported value has another shape than its user needs.
    WrongShape {
        /// The claim.
        id: String,
        /// What was expected.
        expected: String,
    },
}

impl std::fmt::Display for LedgerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LedgerError::Syntax {
                line,
                column,
                message,
            } => write!(f, "line {line}, column {column}: {message}"),
            LedgerError::DuplicateId(id) => write!(f, "claim id `{id}` appears more than once"),
            LedgerError::IncompleteValue { id, missing } => {
                write!(f, "claim `{id}` is a value claim without {missing}")
            }
            LedgerError::BadTolerance { id, value } => write!(
                f,
                "claim `{id}`: `tolerance` {value} must be a finite number >= 0"
            ),
            LedgerError::Missing(id) => write!(f, "no claim with id `{id}`"),
            LedgerError::WrongShape { id, expected } => {
                write!(f, "claim `{id}`: expected {expected}")
            }
        }
    }
}

impl std::error::Error for LedgerError {}

impl Ledger {
    /// Parse and validate.
    ///
    /// # Errors
    /// [`LedgerError`] naming the position, field, kind or claim id.
    pub fn parse(text: &str) -> Result<Ledger, LedgerError> {
        let ledger: Ledger = serde_json::from_str(text).map_err(|e| {
            overflowing_tolerance(text, &e).unwrap_or_else(|| LedgerError::Syntax {
                line: e.line(),
                column: e.column(),
                message: e.to_string(),
            })
        })?;
        let mut seen = std::collections::BTreeSet::new();
        for c in &ledger.claims {
            if !seen.insert(c.id.as_str()) {
                return Err(LedgerError::DuplicateId(c.id.clone()));
            }
            if let Some(t) = c.tolerance {
                if !t.is_finite() || t.is_sign_negative() {
                    return Err(LedgerError::BadTolerance {
                        id: c.id.clone(),
                        value: format!("{t:?}"),
                    });
                }
            }
            if c.kind == ClaimKind::Value {
                if c.reported.is_none() {
                    return Err(LedgerError::IncompleteValue {
                        id: c.id.clone(),
                        missing: "`reported`",
                    });
                }
                if !c.tolerance.is_some_and(|t| t.is_finite() && t > 0.0) {
                    return Err(LedgerError::IncompleteValue {
                        id: c.id.clone(),
                        missing: "a positive `tolerance`",
                    });
                }
            }
        }
        Ok(ledger)
    }

    /// The claim with this id.
    ///
    /// # Errors
    /// [`LedgerError::Missing`].
    pub fn claim(&self, id: &str) -> Result<&Claim, LedgerError> {
        self.claims
            .iter()
            .find(|c| c.id == id)
            .ok_or_else(|| LedgerError::Missing(id.to_string()))
    }

    /// The reported value and its tolerance (0 when the claim gives none,
    /// as for the setup values of qualitative claims).
    fn reported(&self, id: &str) -> Result<(&Reported, f64), LedgerError> {
        let c = self.claim(id)?;
        match &c.reported {
            Some(r) => Ok((r, c.tolerance.unwrap_or(0.0))),
            None => Err(LedgerError::IncompleteValue {
                id: id.into(),
                missing: "`reported`",
            }),
        }
    }

    /// A reported scalar and its tolerance.
    ///
    /// # Errors
    /// Missing claim or another shape.
    pub fn scalar(&self, id: &str) -> Result<(f64, f64), LedgerError> {
        match self.reported(id)? {
            (Reported::Scalar(v), t) => Ok((*v, t)),
            _ => Err(LedgerError::WrongShape {
                id: id.into(),
                expected: "a scalar".into(),
            }),
        }
    }

    /// A reported vector of length `N` and its tolerance.
    ///
    /// # Errors
    /// Missing claim or another shape.
    pub fn vector<const N: usize>(&self, id: &str) -> Result<([f64; N], f64), LedgerError> {
        match self.reported(id)? {
            (Reported::Vector(v), t) if v.len() == N => Ok((std::array::from_fn(|i| v[i]), t)),
            _ => Err(LedgerError::WrongShape {
                id: id.into(),
                expected: format!("a vector of {N} numbers"),
            }),
        }
    }

    /// A reported `N × N` matrix and its tolerance.
    ///
    /// # Errors
    /// Missing claim or another shape.
    pub fn matrix<const N: usize>(&self, id: &str) -> Result<([[f64; N]; N], f64), LedgerError> {
        match self.reported(id)? {
            (Reported::Matrix(m), t) if m.len() == N && m.iter().all(|r| r.len() == N) => {
                Ok((std::array::from_fn(|i| std::array::from_fn(|j| m[i][j])), t))
            }
            _ => Err(LedgerError::WrongShape {
                id: id.into(),
                expected: format!("a {N}×{N} matrix"),
            }),
        }
    }

    /// Reported complex numbers and their tolerance.
    ///
    /// # Errors
    /// Missing claim or another shape.
    pub fn complex(&self, id: &str) -> Result<(Vec<analysis::Complex>, f64), LedgerError> {
        match self.reported(id)? {
            (Reported::Complex(z), t) => Ok((
                z.iter()
                    .map(|p| analysis::Complex::new(p[0], p[1]))
                    .collect(),
                t,
            )),
            _ => Err(LedgerError::WrongShape {
                id: id.into(),
                expected: "complex numbers".into(),
            }),
        }
    }
}

/// A JSON number beyond the `f64` range is a syntax error to serde_json
/// (so a tolerance of `1e999` never reaches validation): when that is the
/// error and the number is a claim's `tolerance`, say which claim.
fn overflowing_tolerance(text: &str, e: &serde_json::Error) -> Option<LedgerError> {
    if !e.to_string().starts_with("number out of range") {
        return None;
    }
    // serde_json's position is within the number (at its last byte, or
    // where the exponent overflowed): widen it to the whole token
    let line_start: usize = text
        .split_inclusive('\n')
        .take(e.line().checked_sub(1)?)
        .map(str::len)
        .sum();
    let bytes = text.as_bytes();
    let at = (line_start + e.column()).checked_sub(1)?;
    let is_num = |b: u8| b.is_ascii_digit() || matches!(b, b'-' | b'+' | b'.' | b'e' | b'E');
    if !is_num(*bytes.get(at)?) {
        return None;
    }
    let start = (0..=at).rev().take_while(|&i| is_num(bytes[i])).last()?;
    let end = (at..bytes.len()).take_while(|&i| is_num(bytes[i])).last()? + 1;
    let token = &text[start..end];
    const MARK: &str = "<number out of range: ledger.rs placeholder>";
    let patched = format!("{}\"{MARK}\"{}", &text[..start], &text[end..]);
    let value: serde_json::Value = serde_json::from_str(&patched).ok()?;
    let claim = value
        .get("claims")?
        .as_array()?
        .iter()
        .find(|c| c.get("tolerance").and_then(|t| t.as_str()) == Some(MARK))?;
    Some(LedgerError::BadTolerance {
        id: claim.get("id")?.as_str()?.to_string(),
        value: token.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const ONE: &str = r#"{"paper": "p", "source": "s", "claims": [
        {"id": "a", "location": "l", "kind": "value", "quote": "q", "reported": {"scalar": 1.0}, "tolerance": 0.1}
    ]}"#;

    #[test]
    fn parses_and_looks_up() {
        let l = Ledger::parse(ONE).unwrap();
        assert_eq!(l.scalar("a").unwrap(), (1.0, 0.1));
        assert_eq!(l.claim("b").unwrap_err(), LedgerError::Missing("b".into()));
        assert!(matches!(
            l.vector::<2>("a"),
            Err(LedgerError::WrongShape { .. })
        ));
    }

    #[test]
    fn errors_name_what_is_wrong() {
        let e = Ledger::parse(&ONE.replace("\"value\"", "\"guess\""))
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown variant `guess`"), "{e}");
        let e = Ledger::parse(&ONE.replace("\"quote\": \"q\", ", ""))
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing field `quote`"), "{e}");
        let dup = ONE.replace(
            "]}",
            r#", {"id": "a", "location": "l", "kind": "qualitative", "quote": "q"}]}"#,
        );
        assert_eq!(
            Ledger::parse(&dup).unwrap_err(),
            LedgerError::DuplicateId("a".into())
        );
        let e = Ledger::parse(&ONE.replace(", \"tolerance\": 0.1", "")).unwrap_err();
        assert!(matches!(e, LedgerError::IncompleteValue { .. }));
        let e = Ledger::parse(&ONE.replace("\"quote\"", "\"quotation\""))
            .unwrap_err()
            .to_string();
        assert!(e.contains("quotation"), "{e}");
    }

    #[test]
    fn a_negative_or_non_finite_tolerance_is_rejected_on_any_kind() {
        let qualitative = r#"{"paper": "p", "source": "s", "claims": [
            {"id": "q", "location": "l", "kind": "qualitative", "quote": "q", "tolerance": TOL}
        ]}"#;
        for ledger in [ONE.replace("0.1", "TOL"), qualitative.to_string()] {
            for tol in ["-0.1", "-0", "-1e-300", "1e999", "-1e999"] {
                let e = Ledger::parse(&ledger.replace("TOL", tol)).unwrap_err();
                assert!(
                    matches!(&e, LedgerError::BadTolerance { .. }),
                    "{tol}: {e:?}"
                );
                let id = if ledger.contains("\"q\", \"location\"") {
                    "`q`"
                } else {
                    "`a`"
                };
                assert!(e.to_string().contains(id), "{e}");
            }
        }
        // zero is fine where no tolerance is needed
        Ledger::parse(&qualitative.replace("TOL", "0")).unwrap();
    }

    #[test]
    fn the_committed_ledger_is_valid() {
        let text = include_str!("../../../paper/claims.json");
        Ledger::parse(text).unwrap();
    }
}
