//! A figure: panels, legends and free text on one document.

use super::legend::Legend;
use super::panel::Panel;
use crate::svg::{self, Document, Element};

/// A figure: a document of a given size with panels, legends and free text (a title).
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Width \[px\].
    pub width: f64,
    /// Height \[px\].
    pub height: f64,
    /// Default font size \[px\].
    pub font_size: f64,
    /// The panels.
    pub panels: Vec<Panel>,
    /// The legends.
    pub legends: Vec<Legend>,
    texts: Vec<Element>,
}

impl Figure {
    /// An empty figure, text at 12 px.
    pub fn new(width: f64, height: f64) -> Self {
        Figure {
            width,
            height,
            font_size: 12.0,
            panels: Vec::new(),
            legends: Vec::new(),
            texts: Vec::new(),
        }
    }

    /// Add a panel.
    pub fn panel(&mut self, panel: Panel) {
        self.panels.push(panel);
    }

    /// Add a legend.
    pub fn legend(&mut self, legend: Legend) {
        self.legends.push(legend);
    }

    /// Add a title (14 px) with its baseline starting at (x, y).
    pub fn title(&mut self, x: f64, y: f64, title: impl Into<String>) {
        self.texts
            .push(svg::text(x, y, title).attr("font-size", 14));
    }

    /// The figure as a document (to add drawings of one's own before writing it).
    pub fn document(&self) -> Document {
        let mut doc = Document::new(self.width, self.height, self.font_size);
        for p in &self.panels {
            p.draw(&mut doc);
        }
        for l in &self.legends {
            l.draw(&mut doc);
        }
        for t in &self.texts {
            doc.push(t.clone());
        }
        doc
    }

    /// The figure as SVG text.
    pub fn to_svg(&self) -> String {
        self.document().to_svg()
    }
}
