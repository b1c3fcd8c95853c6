//! The one Markdown renderer of the lab's reports: a [`Table`] (header, alignment, rows)
//! rendered as a GitHub table, and a [`Doc`] of blocks (headings, paragraphs, lists,
//! tables) separated by one blank line.
//!
//! The report writers build their tables from data and hand them here; none of them
//! writes a `|` or a `---` rule itself.

use std::fmt;

/// How a column's cells are aligned (its rule: `---`, `---:` or `:-:`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Align {
    /// Left (`---`): text.
    Left,
    /// Right (`---:`): numbers.
    Right,
    /// Centred (`:-:`): marks.
    Center,
}

impl Align {
    fn rule(self) -> &'static str {
        match self {
            Align::Left => "---",
            Align::Right => "---:",
            Align::Center => ":-:",
        }
    }
}

/// A GitHub table: one header line, the alignment rule, one line per row. Cells are
/// written as given, with no padding (`| a | b |`).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Table {
    header: Vec<String>,
    align: Vec<Align>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these columns (title and alignment) and no rows.
    pub(crate) fn new<S: Into<String>>(columns: impl IntoIterator<Item = (S, Align)>) -> Self {
        let (header, align) = columns.into_iter().map(|(t, a)| (t.into(), a)).unzip();
        Table {
            header,
            align,
            rows: Vec::new(),
        }
    }

    /// Adds a column at the right.
    pub(crate) fn column(&mut self, title: impl Into<String>, align: Align) -> &mut Self {
        self.header.push(title.into());
        self.align.push(align);
        self
    }

    /// Adds a row; it must have one cell per column.
    pub(crate) fn row<S: Into<String>>(&mut self, cells: impl IntoIterator<Item = S>) -> &mut Self {
        let row: Vec<String> = cells.into_iter().map(Into::into).collect();
        assert_eq!(row.len(), self.header.len(), "cells of {row:?}");
        self.rows.push(row);
        self
    }

    /// The table's Markdown, every line ending in `\n`.
    pub(crate) fn render(&self) -> String {
        self.to_string()
    }
}

fn write_line<S: AsRef<str>>(f: &mut fmt::Formatter<'_>, cells: &[S]) -> fmt::Result {
    f.write_str("|")?;
    for c in cells {
        write!(f, " {} |", c.as_ref())?;
    }
    f.write_str("\n")
}

impl fmt::Display for Table {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_line(f, &self.header)?;
        f.write_str("|")?;
        for a in &self.align {
            write!(f, "{}|", a.rule())?;
        }
        f.write_str("\n")?;
        for r in &self.rows {
            write_line(f, r)?;
        }
        Ok(())
    }
}

/// A Markdown document: blocks separated by one blank line, the last one ending the
/// text with a single `\n`.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Doc {
    blocks: Vec<String>,
}

impl Doc {
    /// An empty document.
    pub(crate) fn new() -> Self {
        Doc::default()
    }

    fn block(&mut self, text: String) -> &mut Self {
        assert!(!text.ends_with('\n'), "a block ends without a newline");
        self.blocks.push(text);
        self
    }

    /// A heading of `level` (1: `#`).
    pub(crate) fn heading(&mut self, level: usize, text: impl fmt::Display) -> &mut Self {
        self.block(format!("{} {text}", "#".repeat(level)))
    }

    /// A paragraph (or any block of text, written as given).
    pub(crate) fn paragraph(&mut self, text: impl fmt::Display) -> &mut Self {
        self.block(text.to_string())
    }

    /// A list, one `- item` line per item.
    pub(crate) fn list<S: fmt::Display>(
        &mut self,
        items: impl IntoIterator<Item = S>,
    ) -> &mut Self {
        let lines: Vec<String> = items.into_iter().map(|i| format!("- {i}")).collect();
        self.block(lines.join("\n"))
    }

    /// A loose list: the items separated by blank lines.
    pub(crate) fn loose_list<S: fmt::Display>(
        &mut self,
        items: impl IntoIterator<Item = S>,
    ) -> &mut Self {
        let lines: Vec<String> = items.into_iter().map(|i| format!("- {i}")).collect();
        self.block(lines.join("\n\n"))
    }

    /// A table.
    pub(crate) fn table(&mut self, table: &Table) -> &mut Self {
        let mut text = table.render();
        text.pop();
        self.block(text)
    }

    /// One more blank line after the last block (at the end: the text ends in a blank
    /// line).
    pub(crate) fn blank(&mut self) -> &mut Self {
        match self.blocks.last_mut() {
            Some(b) => b.push('\n'),
            None => self.blocks.push(String::new()),
        }
        self
    }

    /// The document's Markdown.
    pub(crate) fn render(&self) -> String {
        self.to_string()
    }
}

impl fmt::Display for Doc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, b) in self.blocks.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            writeln!(f, "{b}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_doc_with_a_table() {
        let mut t = Table::new([("case", Align::Left), ("max LSB", Align::Right)]);
        t.row(["shininess-0", "1"]);
        let mut doc = Doc::new();
        doc.heading(2, "Hazards").table(&t).paragraph("Done.");
        assert_eq!(
            doc.render(),
            "## Hazards\n\n| case | max LSB |\n|---|---:|\n| shininess-0 | 1 |\n\nDone.\n"
        );
    }

    #[test]
    fn table_renders_header_rule_and_rows_without_padding() {
        let mut t = Table::new([("a", Align::Left), ("bb", Align::Right)]);
        t.column("c", Align::Center);
        t.row(["1", "2", "*"]).row(["x", "", ""]);
        assert_eq!(
            t.render(),
            "| a | bb | c |\n|---|---:|:-:|\n| 1 | 2 | * |\n| x |  |  |\n"
        );
    }

    #[test]
    fn doc_separates_blocks_by_one_blank_line() {
        let mut t = Table::new([("k", Align::Left)]);
        t.row(["v"]);
        let mut d = Doc::new();
        d.heading(1, "Title")
            .paragraph("One.")
            .list(["a", "b"])
            .loose_list(["c", "d"])
            .table(&t)
            .blank()
            .paragraph("End.");
        assert_eq!(
            d.render(),
            "# Title\n\nOne.\n\n- a\n- b\n\n- c\n\n- d\n\n| k |\n|---|\n| v |\n\n\nEnd.\n"
        );
        let mut tail = Doc::new();
        tail.table(&t).blank();
        assert_eq!(tail.render(), "| k |\n|---|\n| v |\n\n");
        assert_eq!(Doc::new().render(), "");
    }
}
