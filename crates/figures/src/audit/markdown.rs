//! Markdown pieces the audit's documents share: a table cell escaped, and
//! the file name of a claim's page.

/// `s` as one Markdown table cell: `|` escaped, line breaks as spaces.
pub(super) fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The file name of a claim's page, relative to `AUDIT.md`.
pub fn claim_page_name(id: &str) -> String {
    format!("claims/{id}.md")
}
