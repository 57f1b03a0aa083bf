//! A panel: one plotting area with its axes and what is drawn in it.

use super::axis::Axis;
use super::style::{Fill, Mark, Stroke};
use crate::svg::{self, Document};

/// What a panel draws, in the axes' units.
#[derive(Clone, Debug, PartialEq)]
enum Layer {
    Line(Vec<(f64, f64)>, Stroke),
    Band(Vec<(f64, f64, f64)>, Fill),
    Marks(Vec<Mark>),
    ErrorBars(Vec<(f64, f64, f64)>, Stroke),
    HLine(f64, Stroke),
    XSpan(f64, f64, Fill),
}

/// One plotting area: a frame, two axes, a title, and what is drawn in it (in the order added,
/// later on top).
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Left edge of the frame \[px\].
    pub left: f64,
    /// Top edge of the frame \[px\].
    pub top: f64,
    /// Width of the frame \[px\].
    pub width: f64,
    /// Height of the frame \[px\].
    pub height: f64,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Title above the frame.
    pub title: Option<String>,
    layers: Vec<Layer>,
}

impl Panel {
    /// An empty panel with its frame at (`left`, `top`), `width` × `height` pixels.
    pub fn new(left: f64, top: f64, width: f64, height: f64, x: Axis, y: Axis) -> Self {
        Panel {
            left,
            top,
            width,
            height,
            x,
            y,
            title: None,
            layers: Vec::new(),
        }
    }

    /// With a title above the frame.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// The horizontal pixel of value `x`.
    pub fn px(&self, x: f64) -> f64 {
        self.left + self.x.fraction(x) * self.width
    }

    /// The vertical pixel of value `y`.
    pub fn py(&self, y: f64) -> f64 {
        self.top + (1.0 - self.y.fraction(y)) * self.height
    }

    /// A line through `points`; a point that is not finite breaks it.
    pub fn line(&mut self, points: impl IntoIterator<Item = (f64, f64)>, stroke: Stroke) {
        self.layers
            .push(Layer::Line(points.into_iter().collect(), stroke));
    }

    /// A shaded band between `low` and `high` at each `x` (a reference range, mean ± SD); a
    /// point that is not finite breaks it.
    pub fn band(&mut self, points: impl IntoIterator<Item = (f64, f64, f64)>, fill: Fill) {
        self.layers
            .push(Layer::Band(points.into_iter().collect(), fill));
    }

    /// Round marks.
    pub fn marks(&mut self, marks: impl IntoIterator<Item = Mark>) {
        self.layers.push(Layer::Marks(marks.into_iter().collect()));
    }

    /// Vertical bars from `low` to `high` at each `x` (intervals).
    pub fn error_bars(&mut self, bars: impl IntoIterator<Item = (f64, f64, f64)>, stroke: Stroke) {
        self.layers
            .push(Layer::ErrorBars(bars.into_iter().collect(), stroke));
    }

    /// A horizontal line across the panel at `y`.
    pub fn hline(&mut self, y: f64, stroke: Stroke) {
        self.layers.push(Layer::HLine(y, stroke));
    }

    /// A shaded span of the whole height from `x = from` to `x = to` (a reference range).
    pub fn x_span(&mut self, from: f64, to: f64, fill: Fill) {
        self.layers.push(Layer::XSpan(from, to, fill));
    }

    /// Runs of consecutive finite points.
    fn runs<T: Copy>(points: &[T], finite: impl Fn(&T) -> bool) -> Vec<Vec<T>> {
        let mut runs = vec![Vec::new()];
        for p in points {
            if finite(p) {
                runs.last_mut().expect("one run").push(*p);
            } else if !runs.last().expect("one run").is_empty() {
                runs.push(Vec::new());
            }
        }
        runs.retain(|r| !r.is_empty());
        runs
    }

    fn layer(&self, layer: &Layer, doc: &mut Document) {
        let right = self.left + self.width;
        match layer {
            Layer::Line(points, stroke) => {
                for run in Self::runs(points, |(x, y)| x.is_finite() && y.is_finite()) {
                    let pts: Vec<_> = run.iter().map(|&(x, y)| (self.px(x), self.py(y))).collect();
                    doc.push(stroke.apply(svg::polyline(&pts)));
                }
            }
            Layer::Band(points, fill) => {
                let finite = |(x, lo, hi): &(f64, f64, f64)| {
                    x.is_finite() && lo.is_finite() && hi.is_finite()
                };
                for run in Self::runs(points, finite) {
                    let mut pts: Vec<_> = run
                        .iter()
                        .map(|&(x, _, hi)| (self.px(x), self.py(hi)))
                        .collect();
                    pts.extend(
                        run.iter()
                            .rev()
                            .map(|&(x, lo, _)| (self.px(x), self.py(lo))),
                    );
                    doc.push(fill.apply(svg::polygon(&pts)).attr("stroke", "none"));
                }
            }
            Layer::Marks(marks) => {
                for m in marks.iter().filter(|m| m.x.is_finite() && m.y.is_finite()) {
                    doc.push(m.element(self.px(m.x), self.py(m.y)));
                }
            }
            Layer::ErrorBars(bars, stroke) => {
                for &(x, lo, hi) in bars {
                    if x.is_finite() && lo.is_finite() && hi.is_finite() {
                        let x = self.px(x);
                        doc.push(stroke.apply(svg::line(x, self.py(lo), x, self.py(hi))));
                    }
                }
            }
            Layer::HLine(y, stroke) => {
                let y = self.py(*y);
                doc.push(stroke.apply(svg::line(self.left, y, right, y)));
            }
            Layer::XSpan(from, to, fill) => {
                let (a, b) = (self.px(*from), self.px(*to));
                doc.push(fill.apply(svg::rect(a.min(b), self.top, (b - a).abs(), self.height)));
            }
        }
    }

    /// Draw the panel: grid lines, what it holds, the frame, ticks and labels.
    pub fn draw(&self, doc: &mut Document) {
        let (bottom, right) = (self.top + self.height, self.left + self.width);
        let grid = Stroke::new("#ddd", 1.0);
        if self.y.grid {
            for &v in &self.y.ticks {
                let y = self.py(v);
                doc.push(grid.apply(svg::line(self.left, y, right, y)));
            }
        }
        if self.x.grid {
            for &v in &self.x.ticks {
                let x = self.px(v);
                doc.push(grid.apply(svg::line(x, self.top, x, bottom)));
            }
        }
        for layer in &self.layers {
            self.layer(layer, doc);
        }
        doc.push(
            svg::rect(self.left, self.top, self.width, self.height)
                .attr("fill", "none")
                .attr("stroke", "black"),
        );
        for &v in &self.x.ticks {
            let x = self.px(v);
            doc.push(svg::line(x, bottom, x, bottom + 4.0).attr("stroke", "black"));
            doc.push(
                svg::text(x, bottom + 17.0, self.x.format.write(v)).attr("text-anchor", "middle"),
            );
        }
        for &v in &self.y.ticks {
            let y = self.py(v);
            doc.push(svg::line(self.left - 4.0, y, self.left, y).attr("stroke", "black"));
            doc.push(
                svg::text(self.left - 7.0, y + 4.0, self.y.format.write(v))
                    .attr("text-anchor", "end"),
            );
        }
        let (cx, cy) = (self.left + self.width / 2.0, self.top + self.height / 2.0);
        if !self.x.label.is_empty() {
            doc.push(
                svg::text(cx, bottom + self.x.label_offset, &self.x.label)
                    .attr("text-anchor", "middle"),
            );
        }
        if !self.y.label.is_empty() {
            let x = self.left - self.y.label_offset;
            doc.push(
                svg::text(x, cy, &self.y.label)
                    .attr("text-anchor", "middle")
                    .attr(
                        "transform",
                        format!("rotate(-90 {} {})", svg::num(x), svg::num(cy)),
                    ),
            );
        }
        if let Some(t) = &self.title {
            doc.push(
                svg::text(cx, self.top - 12.0, t)
                    .attr("text-anchor", "middle")
                    .attr("font-size", 14),
            );
        }
    }
}
