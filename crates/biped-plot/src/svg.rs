//! The SVG layer: elements with attributes, text and children, and the document that holds
//! them. Every figure is written through it, the plots ([`crate::plot`]) as well as drawings of
//! their own (the animated stick figure of `biped animate`).

use std::fmt::Write as _;

/// A number as an SVG coordinate: one decimal, without a trailing `.0` (`12`, `12.5`, `-3.2`).
pub fn num(v: f64) -> String {
    let s = format!("{v:.1}");
    let s = s.strip_suffix(".0").unwrap_or(&s);
    if s == "-0" { "0".into() } else { s.into() }
}

/// `x,y x,y …`: the `points` of a polyline or polygon.
pub fn points(pts: &[(f64, f64)]) -> String {
    pts.iter()
        .map(|&(x, y)| format!("{},{}", num(x), num(y)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Text with `&`, `<`, `>` and `"` escaped (for text content and attribute values).
pub fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            c => s.push(c),
        }
    }
    s
}

#[derive(Clone, Debug, PartialEq)]
enum Node {
    Element(Element),
    Text(String),
}

/// One SVG element: a name, attributes in the order given, and children (elements or text).
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    name: &'static str,
    attributes: Vec<(&'static str, String)>,
    children: Vec<Node>,
}

impl Element {
    /// An element `<name/>` without attributes.
    pub fn new(name: &'static str) -> Self {
        Element {
            name,
            attributes: Vec::new(),
            children: Vec::new(),
        }
    }

    /// With attribute `name="value"` (the value escaped).
    pub fn attr(mut self, name: &'static str, value: impl std::fmt::Display) -> Self {
        self.attributes.push((name, escape(&value.to_string())));
        self
    }

    /// With the coordinate attribute `name` ([`num`]).
    pub fn at(self, name: &'static str, value: f64) -> Self {
        self.attr(name, num(value))
    }

    /// With a child element.
    pub fn child(mut self, child: Element) -> Self {
        self.children.push(Node::Element(child));
        self
    }

    /// With text content (escaped).
    pub fn text(mut self, text: impl Into<String>) -> Self {
        self.children.push(Node::Text(text.into()));
        self
    }

    /// Add a child element.
    pub fn push(&mut self, child: Element) {
        self.children.push(Node::Element(child));
    }

    /// The element's name.
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// The (escaped) value of attribute `name`, if it has one.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_str())
    }

    /// Write the element and its children on one line.
    pub fn write(&self, out: &mut String) {
        let _ = write!(out, "<{}", self.name);
        for (n, v) in &self.attributes {
            let _ = write!(out, r#" {n}="{v}""#);
        }
        if self.children.is_empty() {
            out.push_str("/>");
            return;
        }
        out.push('>');
        for c in &self.children {
            match c {
                Node::Element(e) => e.write(out),
                Node::Text(t) => out.push_str(&escape(t)),
            }
        }
        let _ = write!(out, "</{}>", self.name);
    }
}

/// A line from (x1, y1) to (x2, y2).
pub fn line(x1: f64, y1: f64, x2: f64, y2: f64) -> Element {
    Element::new("line")
        .at("x1", x1)
        .at("y1", y1)
        .at("x2", x2)
        .at("y2", y2)
}

/// A rectangle with its top left corner at (x, y).
pub fn rect(x: f64, y: f64, width: f64, height: f64) -> Element {
    Element::new("rect")
        .at("x", x)
        .at("y", y)
        .at("width", width)
        .at("height", height)
}

/// A circle of radius `r` around (cx, cy).
pub fn circle(cx: f64, cy: f64, r: f64) -> Element {
    Element::new("circle").at("cx", cx).at("cy", cy).at("r", r)
}

/// An open line through `pts`, unfilled.
pub fn polyline(pts: &[(f64, f64)]) -> Element {
    Element::new("polyline")
        .attr("points", points(pts))
        .attr("fill", "none")
}

/// A closed, filled shape through `pts`.
pub fn polygon(pts: &[(f64, f64)]) -> Element {
    Element::new("polygon").attr("points", points(pts))
}

/// Text at (x, y) (its baseline; `text-anchor` says where along it).
pub fn text(x: f64, y: f64, content: impl Into<String>) -> Element {
    Element::new("text").at("x", x).at("y", y).text(content)
}

/// An SVG document: its size in pixels, its default font size, a white background and the
/// elements in drawing order (later ones on top).
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    /// Width \[px\].
    pub width: f64,
    /// Height \[px\].
    pub height: f64,
    /// Font size of text that does not set its own \[px\].
    pub font_size: f64,
    elements: Vec<Element>,
}

impl Document {
    /// An empty document.
    pub fn new(width: f64, height: f64, font_size: f64) -> Self {
        Document {
            width,
            height,
            font_size,
            elements: Vec::new(),
        }
    }

    /// Add an element on top of those before it.
    pub fn push(&mut self, e: Element) {
        self.elements.push(e);
    }

    /// The elements, in drawing order.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// The document as SVG text: one top-level element per line.
    pub fn to_svg(&self) -> String {
        let (w, h) = (num(self.width), num(self.height));
        let mut s = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="{}">"#,
            num(self.font_size)
        );
        s.push('\n');
        s.push_str(r#"<rect width="100%" height="100%" fill="white"/>"#);
        s.push('\n');
        for e in &self.elements {
            e.write(&mut s);
            s.push('\n');
        }
        s.push_str("</svg>\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_one_decimal_at_most() {
        assert_eq!(num(12.0), "12");
        assert_eq!(num(12.25), "12.2");
        assert_eq!(num(-0.01), "0");
        assert_eq!(num(-3.26), "-3.3");
        assert_eq!(points(&[(1.0, 2.5), (3.0, -1.0)]), "1,2.5 3,-1");
    }

    #[test]
    fn elements_nest_and_escape() {
        let e = Element::new("g")
            .attr("transform", "translate(1 0)")
            .child(text(1.0, 2.0, "a < b & \"c\"").attr("text-anchor", "end"))
            .child(line(0.0, 0.0, 1.0, 1.0).attr("stroke", "#ddd"));
        let mut s = String::new();
        e.write(&mut s);
        assert_eq!(
            s,
            r##"<g transform="translate(1 0)"><text x="1" y="2" text-anchor="end">a &lt; b &amp; &quot;c&quot;</text><line x1="0" y1="0" x2="1" y2="1" stroke="#ddd"/></g>"##
        );
    }

    #[test]
    fn a_document_has_its_size_and_a_white_background() {
        let mut d = Document::new(100.0, 50.0, 12.0);
        d.push(circle(1.0, 2.0, 3.0));
        let s = d.to_svg();
        assert!(s.starts_with(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="50" viewBox="0 0 100 50" font-family="sans-serif" font-size="12">"#
        ));
        assert!(s.contains("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<circle cx=\"1\" cy=\"2\" r=\"3\"/>\n</svg>\n"));
    }
}
