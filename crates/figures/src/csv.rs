//! Plain CSV for the data beside every figure: a header row, then numbers
//! in Rust's shortest round-trip form (re-reading gives the same f64).

use std::fmt::Write;

/// A CSV document under construction.
#[derive(Debug, Clone)]
pub struct Csv {
    text: String,
    columns: usize,
}

impl Csv {
    /// Start with a header row.
    pub fn new(header: &[&str]) -> Self {
        Self {
            text: header.join(",") + "\n",
            columns: header.len(),
        }
    }

    /// Append a row of numbers (must match the header's length).
    pub fn row(&mut self, values: &[f64]) {
        debug_assert_eq!(values.len(), self.columns);
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.text.push(',');
            }
            let _ = write!(self.text, "{v}");
        }
        self.text.push('\n');
    }

    /// Append a row of already-formatted cells (text cells must not contain
    /// commas or quotes).
    pub fn row_cells(&mut self, cells: &[String]) {
        debug_assert_eq!(cells.len(), self.columns);
        self.text.push_str(&cells.join(","));
        self.text.push('\n');
    }

    /// The document.
    pub fn into_string(self) -> String {
        self.text
    }
}
