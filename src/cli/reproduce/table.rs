//! The report's tables: a CSV file and a Markdown table each, and the
//! formats of their numbers.

use std::fmt::Write as _;

use lcrpim::error::Error;

/// A relative difference in percent with its sign, `+0.57 %`; `-` when not
/// finite.
pub(crate) fn pct(v: f64) -> String {
    if v.is_finite() {
        format!("{:+.2} %", 100.0 * v)
    } else {
        "-".into()
    }
}

/// A value to four decimals or three significant exponent digits; `-`
/// when not finite.
pub(crate) fn num(v: f64) -> String {
    if !v.is_finite() {
        "-".into()
    } else if v == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.3e}")
    }
}

/// A table: CSV file and Markdown.
pub(crate) struct Table {
    pub(crate) header: Vec<String>,
    pub(crate) rows: Vec<Vec<String>>,
}

impl Table {
    pub(crate) fn new(header: &[&str]) -> Self {
        Self {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }
    /// The Markdown (GitHub) table, every cell escaped ([`cell`]).
    pub(crate) fn markdown(&self) -> String {
        let row = |cells: &[String]| {
            let cells: Vec<String> = cells.iter().map(|c| cell(c)).collect();
            format!("| {} |", cells.join(" | "))
        };
        let mut s = row(&self.header);
        s.push_str("\n|");
        for _ in &self.header {
            s.push_str("---|");
        }
        s.push('\n');
        for r in &self.rows {
            let _ = writeln!(s, "{}", row(r));
        }
        s
    }

    /// The CSV file (cells as they are: the `csv` crate quotes them).
    pub(crate) fn csv(&self) -> Result<Vec<u8>, Error> {
        let mut w = ::csv::Writer::from_writer(Vec::new());
        let e = |e: ::csv::Error| Error::numerical(format!("CSV: {e}"));
        w.write_record(&self.header).map_err(e)?;
        for r in &self.rows {
            w.write_record(r).map_err(e)?;
        }
        w.into_inner()
            .map_err(|e| Error::numerical(format!("CSV: {e}")))
    }
}

/// A table cell's text as Markdown: `|` escaped (`\|`, which would
/// otherwise end the cell, in code spans too), a backslash before it kept,
/// line breaks (which would end the row) as spaces.
pub(crate) fn cell(text: &str) -> String {
    text.replace('\\', "\\\\")
        .replace('|', "\\|")
        .replace(['\n', '\r'], " ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

    /// The cells of every table in `md`, as a Markdown reader renders them
    /// (tables on): per table, per row (header first), the cells' text.
    pub(crate) fn parsed_tables(md: &str) -> Vec<Vec<Vec<String>>> {
        let mut tables = Vec::new();
        let (mut table, mut row, mut text) = (Vec::new(), Vec::new(), String::new());
        for event in Parser::new_ext(md, Options::ENABLE_TABLES) {
            match event {
                Event::Start(Tag::TableCell) => text.clear(),
                Event::Text(t) | Event::Code(t) => text.push_str(&t),
                Event::End(TagEnd::TableCell) => row.push(std::mem::take(&mut text)),
                Event::End(TagEnd::TableHead | TagEnd::TableRow) => {
                    table.push(std::mem::take(&mut row))
                }
                Event::End(TagEnd::Table) => tables.push(std::mem::take(&mut table)),
                _ => {}
            }
        }
        tables
    }

    #[test]
    fn every_cell_renders_as_itself() {
        // (what, cell text): each a way to break a table.
        let cases = [
            ("a pipe in a header", "max |slip|"),
            ("pipes in a formula", "largest |p - p_ref| / |p_ref|"),
            ("a backslash before a pipe", "a \\| b"),
            ("a line break", "two\nlines"),
            ("a pipe in a code span", "`a|b`"),
            ("plain", "+0.57 %"),
        ];
        let mut t = Table::new(&["what", "cell"]);
        for (what, text) in cases {
            t.rows.push(vec![what.to_string(), text.to_string()]);
        }
        t.header[1] = "max |slip|".into();
        let tables = parsed_tables(&t.markdown());
        assert_eq!(tables.len(), 1);
        let rows = &tables[0];
        assert_eq!(rows.len(), 1 + cases.len());
        assert_eq!(rows[0], ["what", "max |slip|"]);
        for (row, (what, text)) in rows[1..].iter().zip(cases) {
            let want = text.replace('\n', " ").replace('`', "");
            assert_eq!(row, &[what.to_string(), want], "{what}");
        }
    }
}
