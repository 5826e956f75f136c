//! Plain-text tables of figures, as the sweep, the loss target and the
//! analysis of real drives print them: a header line, then a row per
//! record, each column padded to its width (counted in characters, as
//! `format!` pads) with its gap of spaces before it.

/// Which side of its column a cell keeps to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    Left,
    Right,
}

/// One column: its header, its width, its side, and the spaces before it
/// (none before the first).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    pub header: &'static str,
    pub width: usize,
    pub align: Align,
    pub gap: usize,
}

impl Column {
    #[must_use]
    pub const fn left(header: &'static str, width: usize) -> Self {
        Self {
            header,
            width,
            align: Align::Left,
            gap: 1,
        }
    }

    #[must_use]
    pub const fn right(header: &'static str, width: usize) -> Self {
        Self {
            header,
            width,
            align: Align::Right,
            gap: 1,
        }
    }

    /// The same column with `gap` spaces before it.
    #[must_use]
    pub const fn gap(self, gap: usize) -> Self {
        Self { gap, ..self }
    }
}

/// A table being written: its columns, and the text so far (the header
/// first).
#[derive(Debug, Clone)]
pub struct Table {
    columns: Vec<Column>,
    text: String,
}

impl Table {
    /// A table of `columns`, its header line written.
    #[must_use]
    pub fn new(columns: &[Column]) -> Self {
        let mut t = Self {
            columns: columns.to_vec(),
            text: String::new(),
        };
        let headers: Vec<&str> = columns.iter().map(|c| c.header).collect();
        t.row(&headers);
        t
    }

    /// A row: one cell per column (a missing cell is empty). Trailing
    /// spaces are left off the line.
    pub fn row<S: AsRef<str>>(&mut self, cells: &[S]) {
        self.row_ending(cells, "");
    }

    /// A row of the first columns only (one per cell), then `tail` as it
    /// is: `drive  12  3  (the car never leaves)`.
    pub fn row_ending<S: AsRef<str>>(&mut self, cells: &[S], tail: &str) {
        let mut line = String::new();
        let shown = if tail.is_empty() {
            self.columns.len()
        } else {
            cells.len().min(self.columns.len())
        };
        for (i, c) in self.columns.iter().take(shown).enumerate() {
            let cell = cells.get(i).map_or("", AsRef::as_ref);
            if i > 0 {
                line.extend(std::iter::repeat_n(' ', c.gap));
            }
            let pad = c.width.saturating_sub(cell.chars().count());
            match c.align {
                Align::Left => {
                    line.push_str(cell);
                    line.extend(std::iter::repeat_n(' ', pad));
                }
                Align::Right => {
                    line.extend(std::iter::repeat_n(' ', pad));
                    line.push_str(cell);
                }
            }
        }
        if tail.is_empty() {
            line.truncate(line.trim_end().len());
        }
        line.push_str(tail);
        self.text.push_str(&line);
        self.text.push('\n');
    }

    /// A line of its own (a note between rows).
    pub fn line(&mut self, text: &str) {
        self.text.push_str(text);
        self.text.push('\n');
    }

    /// The table's text.
    #[must_use]
    pub fn finish(self) -> String {
        self.text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_pad_by_characters_and_lines_end_without_spaces() {
        let mut t = Table::new(&[
            Column::left("fault", 8).gap(0),
            Column::right("runs", 5),
            Column::left("∫|a|dt", 7).gap(2),
        ]);
        t.row(&["loss", "12", "3.1 → 2"]);
        t.row(&["a-much-longer", "1"]);
        t.row_ending(&["x", "2"], "  (none)");
        t.line("(a note)");
        assert_eq!(
            t.finish(),
            "fault     runs  ∫|a|dt\nloss        12  3.1 → 2\na-much-longer     1\nx            2  (none)\n(a note)\n"
        );
    }
}
