//! How things are drawn: strokes, fills, round marks, and a colour ramp.

use crate::svg::{self, Element};

/// A colour from blue (`t` = 0) through purple to red (`t` = 1), `rgb(r,g,b)`; `t` is clamped.
pub fn ramp(t: f64) -> String {
    let t = if t.is_nan() { 0.5 } else { t.clamp(0.0, 1.0) };
    let (r, g, b) = (
        30.0 + 200.0 * t,
        80.0 + 40.0 * (1.0 - (2.0 * t - 1.0).abs()),
        220.0 - 190.0 * t,
    );
    format!("rgb({r:.0},{g:.0},{b:.0})")
}

/// How a line is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    /// Colour (any SVG colour: `#1f77b4`, `black`, `rgb(…)`).
    pub colour: String,
    /// Width \[px\].
    pub width: f64,
    /// Dash pattern (`6 3`), if dashed.
    pub dash: Option<String>,
    /// Opacity, if not opaque.
    pub opacity: Option<f64>,
}

impl Stroke {
    /// A solid line.
    pub fn new(colour: impl Into<String>, width: f64) -> Self {
        Stroke {
            colour: colour.into(),
            width,
            dash: None,
            opacity: None,
        }
    }

    /// Dashed with `pattern` (`6 3`: 6 px drawn, 3 px left out); an empty pattern is solid.
    pub fn dashed(mut self, pattern: impl Into<String>) -> Self {
        let p = pattern.into();
        self.dash = (!p.is_empty()).then_some(p);
        self
    }

    /// With opacity `o`.
    pub fn opacity(mut self, o: f64) -> Self {
        self.opacity = Some(o);
        self
    }

    /// `e` stroked this way.
    pub fn apply(&self, e: Element) -> Element {
        let mut e = e.attr("stroke", &self.colour);
        if self.width != 1.0 {
            e = e.attr("stroke-width", svg::num(self.width));
        }
        if let Some(d) = &self.dash {
            e = e.attr("stroke-dasharray", d);
        }
        if let Some(o) = self.opacity {
            e = e.attr("stroke-opacity", o);
        }
        e
    }
}

/// How an area is filled.
#[derive(Clone, Debug, PartialEq)]
pub struct Fill {
    /// Colour.
    pub colour: String,
    /// Opacity (1: opaque).
    pub opacity: f64,
}

impl Fill {
    /// A fill of `colour` at `opacity`.
    pub fn new(colour: impl Into<String>, opacity: f64) -> Self {
        Fill {
            colour: colour.into(),
            opacity,
        }
    }

    /// `e` filled this way.
    pub fn apply(&self, e: Element) -> Element {
        let e = e.attr("fill", &self.colour);
        if self.opacity == 1.0 {
            e
        } else {
            e.attr("fill-opacity", self.opacity)
        }
    }
}

/// A round mark (a point of a scatter plot).
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// Position, in the axes' units.
    pub x: f64,
    /// Position, in the axes' units.
    pub y: f64,
    /// Radius \[px\].
    pub radius: f64,
    /// Fill colour.
    pub fill: String,
    /// Outline, if any.
    pub outline: Option<Stroke>,
}

impl Mark {
    pub(super) fn element(&self, cx: f64, cy: f64) -> Element {
        let e = svg::circle(cx, cy, self.radius).attr("fill", &self.fill);
        match &self.outline {
            Some(s) => s.apply(e),
            None => e,
        }
    }
}
