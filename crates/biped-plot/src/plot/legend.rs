//! Legends: keys and labels laid out in rows and columns.

use super::style::{Fill, Mark, Stroke};
use crate::svg::{self, Document};

/// What a legend entry shows before its label.
#[derive(Clone, Debug, PartialEq)]
pub enum Key {
    /// A short line.
    Line(Stroke),
    /// A filled box (a band).
    Patch(Fill),
    /// A round mark.
    Mark {
        /// Fill colour.
        fill: String,
        /// Outline, if any.
        outline: Option<Stroke>,
    },
    /// Nothing: the label alone, from the key's left edge (a heading).
    None,
}

#[derive(Clone, Debug, PartialEq)]
struct Entry {
    key: Key,
    label: String,
    font_size: Option<f64>,
}

/// A legend: entries (a key and a label, which may have several lines) laid out in rows and
/// columns from its top left corner, row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct Legend {
    /// Left edge \[px\].
    pub left: f64,
    /// Top edge \[px\].
    pub top: f64,
    /// Entries per row.
    pub columns: usize,
    /// Width of a column \[px\].
    pub column_width: f64,
    /// Height of a row \[px\] (a label of several lines takes more than one).
    pub row_height: f64,
    entries: Vec<Entry>,
}

/// Height of a label's further lines \[px\].
const LINE_HEIGHT: f64 = 13.0;

impl Legend {
    /// An empty legend of one column, rows 18 px apart.
    pub fn new(left: f64, top: f64) -> Self {
        Legend {
            left,
            top,
            columns: 1,
            column_width: 0.0,
            row_height: 18.0,
            entries: Vec::new(),
        }
    }

    /// `columns` entries per row, `width` pixels apart.
    pub fn columns(mut self, columns: usize, width: f64) -> Self {
        self.columns = columns.max(1);
        self.column_width = width;
        self
    }

    /// Rows `height` pixels apart.
    pub fn row_height(mut self, height: f64) -> Self {
        self.row_height = height;
        self
    }

    /// Add an entry (`\n` in `label` starts a new line).
    pub fn entry(&mut self, key: Key, label: impl Into<String>) {
        self.entries.push(Entry {
            key,
            label: label.into(),
            font_size: None,
        });
    }

    /// Add an entry whose label has font size `size`.
    pub fn entry_sized(&mut self, key: Key, label: impl Into<String>, size: f64) {
        self.entries.push(Entry {
            key,
            label: label.into(),
            font_size: Some(size),
        });
    }

    /// Draw the legend.
    pub fn draw(&self, doc: &mut Document) {
        let mut row_top = self.top;
        for row in self.entries.chunks(self.columns) {
            let mut lines = 1;
            for (c, e) in row.iter().enumerate() {
                let x = self.left + c as f64 * self.column_width;
                // The key is centred on the row's middle; the label's baseline 4 px below it.
                let y = row_top + self.row_height / 2.0;
                let text_x = match &e.key {
                    Key::Line(s) => {
                        doc.push(s.apply(svg::line(x, y, x + 24.0, y)));
                        x + 30.0
                    }
                    Key::Patch(f) => {
                        doc.push(f.apply(svg::rect(x, y - 5.0, 24.0, 10.0)));
                        x + 30.0
                    }
                    Key::Mark { fill, outline } => {
                        let m = Mark {
                            x: 0.0,
                            y: 0.0,
                            radius: 5.0,
                            fill: fill.clone(),
                            outline: outline.clone(),
                        };
                        doc.push(m.element(x + 6.0, y));
                        x + 16.0
                    }
                    Key::None => x,
                };
                let label_lines: Vec<&str> = e.label.split('\n').collect();
                lines = lines.max(label_lines.len());
                for (k, line) in label_lines.iter().enumerate() {
                    let mut t = svg::text(text_x, y + 4.0 + k as f64 * LINE_HEIGHT, *line);
                    if let Some(s) = e.font_size {
                        t = t.attr("font-size", svg::num(s));
                    }
                    doc.push(t);
                }
            }
            row_top += self.row_height + (lines - 1) as f64 * LINE_HEIGHT;
        }
    }
}
