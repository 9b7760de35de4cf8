//! Plain CSV for the data beside every figure: a header row, then numbers
//! in Rust's shortest round-trip form (re-reading gives the same f64).
//!
//! And the rows of the files `cargo xtask` writes and reads back (plane,
//! basin and stability shard files), through the `csv` crate:
//! [`row_writer`] and [`row_text`] write already-formatted fields (the
//! numbers are this project's text, so the bytes are those of a plain
//! `join(",")`: csv quotes only a field holding a comma, a quote or a line
//! end, which none of ours do), [`read_rows`] reads the body of such a file
//! after its `#` header, each failure naming the file and the line.

use std::fmt::Write;

use ::csv::{ErrorKind, ReaderBuilder, StringRecord, Terminator, WriterBuilder};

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

    /// Append a row of numbers (must match the header's length). A value
    /// that is not finite (NaN: not computable, ±inf: overflowed) is an
    /// empty cell, the missing value of every CSV here; never `NaN` or
    /// `inf`.
    pub fn row(&mut self, values: &[f64]) {
        debug_assert_eq!(values.len(), self.columns);
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.text.push(',');
            }
            if v.is_finite() {
                let _ = write!(self.text, "{v}");
            }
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

/// A writer of file rows: no header row, `\n` line ends, rows of any
/// length (a basin shard's rows differ by kind), a field quoted only when
/// it must be. Flush it (or drop it) before writing past it.
pub fn row_writer<W: std::io::Write>(w: W) -> ::csv::Writer<W> {
    WriterBuilder::new()
        .has_headers(false)
        .flexible(true)
        .terminator(Terminator::Any(b'\n'))
        .from_writer(w)
}

/// One row as [`row_writer`] writes it, without its line end.
pub fn row_text<I, T>(fields: I) -> String
where
    I: IntoIterator<Item = T>,
    T: AsRef<[u8]>,
{
    let mut w = WriterBuilder::new()
        .has_headers(false)
        .flexible(true)
        .terminator(Terminator::Any(b'\n'))
        .buffer_capacity(256)
        .from_writer(Vec::new());
    w.write_record(fields).expect("a row writes to memory");
    let mut bytes = w.into_inner().expect("a row flushes to memory");
    bytes.pop();
    String::from_utf8(bytes).expect("fields of text make a row of text")
}

/// The lines of a file's `#` header, one at a time, then the rest of it
/// (its body, for [`read_rows`]).
#[derive(Debug, Clone)]
pub struct HeaderLines<'a> {
    text: &'a str,
    at: usize,
    line: u64,
}

impl<'a> HeaderLines<'a> {
    /// The lines of `text` from its first.
    pub fn new(text: &'a str) -> Self {
        Self {
            text,
            at: 0,
            line: 1,
        }
    }

    /// The rest of the text and the number of its first line.
    pub fn rest(&self) -> (u64, &'a str) {
        (self.line, &self.text[self.at..])
    }
}

impl<'a> Iterator for HeaderLines<'a> {
    /// The line's number (from 1) and its text without its line end.
    type Item = (u64, &'a str);

    fn next(&mut self) -> Option<(u64, &'a str)> {
        let rest = &self.text[self.at..];
        if rest.is_empty() {
            return None;
        }
        let len = rest.find('\n').map_or(rest.len(), |k| k + 1);
        let line = rest[..len].trim_end_matches('\n').trim_end_matches('\r');
        self.at += len;
        self.line += 1;
        Some((self.line - 1, line))
    }
}

/// One row of a file's body, as [`read_rows`] hands it over.
#[derive(Debug)]
pub struct Row<'a> {
    /// The line of the file it starts on (from 1).
    pub line: u64,
    /// Its fields, unquoted.
    pub fields: &'a StringRecord,
    /// The row as written, without its line end.
    pub text: &'a str,
}

impl Row<'_> {
    /// Whether the row is the column line `columns` (names joined by
    /// commas).
    pub fn is_columns(&self, columns: &str) -> bool {
        self.fields.iter().eq(columns.split(','))
    }
}

/// At most 60 characters of a row, for a message (a line end in a quoted
/// field shown as `\n`).
fn excerpt(text: &str) -> String {
    let mut s: String = text.chars().take(60).collect();
    if s.len() < text.len() {
        s.push('…');
    }
    s.replace('\r', "\\r").replace('\n', "\\n")
}

/// Read `body`, the part of file `file` that starts on its line
/// `first_line` (from 1) after its `#` header, as CSV rows (no header row,
/// quoting as CSV has it; `flexible`: rows of any length, else every row
/// as long as the first), and hand each row to `each`.
///
/// # Errors
/// A row that is not CSV, one of another length (unless `flexible`) or
/// one `each` refuses (its message): `FILE, line N: what (the row
/// `text`)`.
pub fn read_rows(
    file: &str,
    body: &str,
    first_line: u64,
    flexible: bool,
    mut each: impl FnMut(&Row<'_>) -> Result<(), String>,
) -> Result<(), String> {
    let mut reader = ReaderBuilder::new()
        .has_headers(false)
        .flexible(flexible)
        .from_reader(body.as_bytes());
    let at = |line: u64| first_line + line.saturating_sub(1);
    let fail = |line: u64, what: String, text: &str| {
        format!(
            "{file}, line {}: {what} (the row `{}`)",
            at(line),
            excerpt(text)
        )
    };
    let mut fields = StringRecord::new();
    loop {
        match reader.read_record(&mut fields) {
            Ok(false) => return Ok(()),
            Ok(true) => {}
            Err(e) => {
                let pos = e.position().cloned().unwrap_or_else(::csv::Position::new);
                let start = (pos.byte() as usize).min(body.len());
                let text = body[start..].lines().next().unwrap_or("");
                let what = match e.kind() {
                    ErrorKind::UnequalLengths {
                        expected_len, len, ..
                    } => format!("{len} fields where the first row has {expected_len}"),
                    _ => e.to_string(),
                };
                return Err(fail(pos.line(), what, text));
            }
        }
        let pos = fields
            .position()
            .cloned()
            .unwrap_or_else(::csv::Position::new);
        let start = (pos.byte() as usize).min(body.len());
        let end = (reader.position().byte() as usize).clamp(start, body.len());
        let text = body[start..end].trim_end_matches(['\r', '\n']);
        let row = Row {
            line: at(pos.line()),
            fields: &fields,
            text,
        };
        each(&row).map_err(|what| fail(pos.line(), what, text))?;
    }
}

/// [`read_rows`] of a table whose first row is the column line `columns`:
/// that row is checked, then every other row goes to `each`.
///
/// # Errors
/// As [`read_rows`]; a first row that is not `columns`, or no row at all:
/// `FILE, line N: expected the column line `columns``.
pub fn read_table(
    file: &str,
    body: &str,
    first_line: u64,
    flexible: bool,
    columns: &str,
    mut each: impl FnMut(&Row<'_>) -> Result<(), String>,
) -> Result<(), String> {
    let expected = || format!("expected the column line `{columns}`");
    let mut seen = false;
    read_rows(file, body, first_line, flexible, |r| {
        if seen {
            return each(r);
        }
        seen = r.is_columns(columns);
        if seen {
            Ok(())
        } else {
            Err(expected())
        }
    })?;
    if !seen {
        return Err(format!(
            "{file}, line {first_line}: {}, found the end of the file",
            expected()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_checks_its_column_line_then_reads_its_rows() {
        let mut got = Vec::new();
        read_table("t.csv", "a,b\n1,2\n", 3, false, "a,b", |r| {
            got.push((r.line, r.text.to_string()));
            Ok(())
        })
        .unwrap();
        assert_eq!(got, [(4, "1,2".to_string())]);
        let e = read_table("t.csv", "x,y\n", 3, false, "a,b", |_| Ok(())).unwrap_err();
        assert_eq!(
            e,
            "t.csv, line 3: expected the column line `a,b` (the row `x,y`)"
        );
        let e = read_table("t.csv", "", 3, false, "a,b", |_| Ok(())).unwrap_err();
        assert_eq!(
            e,
            "t.csv, line 3: expected the column line `a,b`, found the end of the file"
        );
    }

    #[test]
    fn rows_are_written_as_joined_text_and_read_back_naming_the_line() {
        let cells = ["1", "", "-0.5", "c", ""];
        assert_eq!(row_text(cells), cells.join(","));
        assert_eq!(row_text(["u"]), "u");
        let mut w = row_writer(Vec::new());
        w.write_record(["a", "b"]).unwrap();
        w.write_record(["1"]).unwrap();
        assert_eq!(w.into_inner().unwrap(), b"a,b\n1\n");

        let body = "a,b\n\"x,y\",2\n3,4\n";
        let mut seen = Vec::new();
        read_rows("f.csv", body, 10, false, |r| {
            seen.push((
                r.line,
                r.fields.iter().collect::<Vec<_>>().join("|"),
                r.text.to_string(),
            ));
            Ok(())
        })
        .unwrap();
        assert_eq!(
            seen,
            [
                (10, "a|b".into(), "a,b".into()),
                (11, "x,y|2".into(), "\"x,y\",2".into()),
                (12, "3|4".into(), "3,4".into()),
            ]
        );
        let e = read_rows("f.csv", "a,b\n1,2,3\n", 5, false, |_| Ok(())).unwrap_err();
        assert_eq!(
            e,
            "f.csv, line 6: 3 fields where the first row has 2 (the row `1,2,3`)"
        );
        let e = read_rows("f.csv", "a\nb\n", 1, true, |r| {
            if r.is_columns("a") {
                Ok(())
            } else {
                Err("not a".into())
            }
        })
        .unwrap_err();
        assert_eq!(e, "f.csv, line 2: not a (the row `b`)");

        let mut h = HeaderLines::new("# a\r\n# b\nc,d\n");
        assert_eq!(h.next(), Some((1, "# a")));
        assert_eq!(h.next(), Some((2, "# b")));
        assert_eq!(h.rest(), (3, "c,d\n"));
        assert_eq!(h.next(), Some((3, "c,d")));
        assert_eq!(h.next(), None);
    }

    #[test]
    fn a_value_that_is_not_finite_is_an_empty_cell() {
        let mut c = Csv::new(&["a", "b", "c", "d"]);
        c.row(&[0.1, f64::NAN, f64::INFINITY, -f64::INFINITY]);
        c.row(&[1.0, 2.0, -0.5, 0.25]);
        assert_eq!(c.into_string(), "a,b,c,d\n0.1,,,\n1,2,-0.5,0.25\n");
    }
}
