//! Line plots: panels with two axes (linear or logarithmic, ticks, grid lines, labels) holding
//! lines, shaded bands, marks, error bars and reference lines or spans, legends, and the figure
//! that lays them out on one document.
//!
//! Coordinates: a panel's frame is given in pixels of the document; everything drawn in it is in
//! the units of its axes.

use crate::svg::{self, Document, Element};

/// A round step near `raw` for ticks: 1, 2 or 5 × 10ᵏ.
pub fn nice_step(raw: f64) -> f64 {
    let e = 10f64.powf(raw.log10().floor());
    let m = raw / e;
    let nice = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * e
}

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

/// How an axis maps values to its length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Evenly.
    Linear,
    /// By the decimal logarithm (positive limits; values at or below the lower limit are drawn
    /// at it).
    Log10,
}

/// How tick labels are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TickFormat {
    /// With this many decimals (`Decimals(0)`: `20`).
    Decimals(usize),
    /// The shortest form that reads back the value (`-0.75`, `1.5`, `2`).
    Shortest,
    /// As a power of ten (`1e-3`): for logarithmic axes.
    PowerOfTen,
}

impl TickFormat {
    fn write(self, v: f64) -> String {
        match self {
            TickFormat::Decimals(n) => format!("{v:.n$}"),
            TickFormat::Shortest => format!("{v}"),
            TickFormat::PowerOfTen => format!("1e{}", v.log10().round()),
        }
    }
}

/// One axis of a panel: its label, limits, scale and ticks.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The label (empty: none).
    pub label: String,
    /// The value at the start (left, bottom).
    pub min: f64,
    /// The value at the end (right, top).
    pub max: f64,
    /// Linear or logarithmic.
    pub scale: Scale,
    /// Values with a tick and a label.
    pub ticks: Vec<f64>,
    /// How the tick labels are written.
    pub format: TickFormat,
    /// Grid lines across the panel at the ticks.
    pub grid: bool,
    /// Values outside the limits are drawn at the nearest limit (always for [`Scale::Log10`]).
    pub clamp: bool,
    /// Distance of the label from the frame \[px\].
    pub label_offset: f64,
}

impl Axis {
    /// A linear axis from `min` to `max` without ticks.
    pub fn linear(label: impl Into<String>, min: f64, max: f64) -> Self {
        Axis {
            label: label.into(),
            min,
            max,
            scale: Scale::Linear,
            ticks: Vec::new(),
            format: TickFormat::Shortest,
            grid: false,
            clamp: false,
            label_offset: 35.0,
        }
    }

    /// A logarithmic axis from `min` to `max` (both positive), ticks at the powers of ten.
    pub fn log10(label: impl Into<String>, min: f64, max: f64) -> Self {
        let (lo, hi) = (min.log10().ceil() as i32, max.log10().floor() as i32);
        Axis {
            scale: Scale::Log10,
            ticks: (lo..=hi).map(|k| 10f64.powi(k)).collect(),
            format: TickFormat::PowerOfTen,
            clamp: true,
            ..Axis::linear(label, min, max)
        }
    }

    /// A linear axis that holds every finite value of `values` (at least a span of
    /// `min_span`), its limits rounded out to a [`nice_step`] near a fifth of the span, with a
    /// tick at every step.
    pub fn fitted(
        label: impl Into<String>,
        values: impl IntoIterator<Item = f64>,
        min_span: f64,
    ) -> Self {
        let (lo, hi) = values
            .into_iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
        let step = nice_step((hi - lo).max(min_span) / 5.0);
        let (lo, hi) = ((lo / step).floor() * step, (hi / step).ceil() * step);
        Axis::linear(label, lo, hi).ticks_every(step)
    }

    /// Ticks at `min`, `min + step`, … up to `max`.
    pub fn ticks_every(mut self, step: f64) -> Self {
        self.ticks.clear();
        let n = ((self.max - self.min) / step + 1e-9).floor();
        if n.is_finite() && n >= 0.0 {
            self.ticks = (0..=n as usize)
                .map(|k| self.min + k as f64 * step)
                .collect();
        }
        self
    }

    /// Ticks at `values` (those within the limits).
    pub fn ticks_at(mut self, values: impl IntoIterator<Item = f64>) -> Self {
        let (lo, hi) = (self.min.min(self.max), self.min.max(self.max));
        self.ticks = values
            .into_iter()
            .filter(|v| (lo..=hi).contains(v))
            .collect();
        self
    }

    /// Tick labels written as `format`.
    pub fn format(mut self, format: TickFormat) -> Self {
        self.format = format;
        self
    }

    /// Grid lines at the ticks.
    pub fn grid(mut self) -> Self {
        self.grid = true;
        self
    }

    /// Values outside the limits drawn at the nearest limit.
    pub fn clamped(mut self) -> Self {
        self.clamp = true;
        self
    }

    /// The label this far from the frame \[px\].
    pub fn label_offset(mut self, px: f64) -> Self {
        self.label_offset = px;
        self
    }

    /// Where `v` lies along the axis: 0 at `min`, 1 at `max`.
    pub fn fraction(&self, v: f64) -> f64 {
        let f = match self.scale {
            Scale::Linear => (v - self.min) / (self.max - self.min),
            Scale::Log10 => {
                let (lo, hi) = (self.min.log10(), self.max.log10());
                (v.max(self.min).log10() - lo) / (hi - lo)
            }
        };
        if self.clamp || self.scale == Scale::Log10 {
            f.clamp(0.0, 1.0)
        } else {
            f
        }
    }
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
    fn element(&self, cx: f64, cy: f64) -> Element {
        let e = svg::circle(cx, cy, self.radius).attr("fill", &self.fill);
        match &self.outline {
            Some(s) => s.apply(e),
            None => e,
        }
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_one_two_or_five() {
        assert_eq!(nice_step(0.9), 1.0);
        assert_eq!(nice_step(2.4), 2.0);
        assert_eq!(nice_step(13.0), 10.0);
        assert_eq!(nice_step(40.0), 50.0);
        assert_eq!(nice_step(0.03), 0.02);
    }

    #[test]
    fn fitted_axes_round_out_to_their_ticks() {
        let a = Axis::fitted("", [-12.0, 3.0, 47.0, f64::NAN], 1.0);
        assert_eq!((a.min, a.max), (-20.0, 50.0));
        assert_eq!(
            a.ticks,
            vec![-20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0, 50.0]
        );
    }

    #[test]
    fn axes_map_values_to_fractions() {
        let a = Axis::linear("", 0.0, 4.0);
        assert_eq!(a.fraction(1.0), 0.25);
        assert_eq!(a.fraction(5.0), 1.25);
        assert_eq!(a.clone().clamped().fraction(5.0), 1.0);
        let l = Axis::log10("", 1e-4, 1.0);
        assert_eq!(l.ticks.len(), 5);
        assert!((l.fraction(1e-2) - 0.5).abs() < 1e-12);
        assert_eq!(l.fraction(0.0), 0.0);
        assert_eq!(TickFormat::PowerOfTen.write(1e-3), "1e-3");
        assert_eq!(TickFormat::Shortest.write(-0.75), "-0.75");
    }

    #[test]
    fn a_line_breaks_where_a_point_is_not_finite() {
        let mut p = Panel::new(
            0.0,
            0.0,
            100.0,
            100.0,
            Axis::linear("", 0.0, 10.0),
            Axis::linear("", 0.0, 10.0),
        );
        p.line(
            [
                (0.0, 0.0),
                (1.0, 1.0),
                (2.0, f64::NAN),
                (3.0, 3.0),
                (4.0, 4.0),
            ],
            Stroke::new("red", 2.0),
        );
        let mut d = Document::new(100.0, 100.0, 12.0);
        p.draw(&mut d);
        let lines: Vec<_> = d
            .elements()
            .iter()
            .filter(|e| e.name() == "polyline")
            .collect();
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].get("points"), Some("0,100 10,90"));
        assert_eq!(lines[1].get("stroke-width"), Some("2"));
    }

    /// The figure the ground-reaction comparison needs: a line per series against shaded
    /// reference bands, with a legend.
    #[test]
    fn lines_against_reference_bands_with_a_legend() {
        let x: Vec<f64> = (0..=10).map(|i| 10.0 * i as f64).collect();
        let mut fig = Figure::new(500.0, 320.0);
        let mut p = Panel::new(
            60.0,
            30.0,
            400.0,
            220.0,
            Axis::linear("stance [%]", 0.0, 100.0).ticks_every(20.0),
            Axis::fitted("vertical force [BW]", [0.0, 1.3], 1.0).grid(),
        );
        p.band(x.iter().map(|&x| (x, 0.9, 1.2)), Fill::new("#d62728", 0.2));
        p.line(
            x.iter().map(|&x| (x, 1.0 + x / 1000.0)),
            Stroke::new("#1f77b4", 2.0),
        );
        p.line(
            x.iter().map(|&x| (x, 1.1)),
            Stroke::new("#555", 1.5).dashed("6 3"),
        );
        fig.panel(p);
        let mut l = Legend::new(60.0, 280.0).columns(3, 150.0);
        l.entry(Key::Patch(Fill::new("#d62728", 0.4)), "adults");
        l.entry(Key::Line(Stroke::new("#1f77b4", 2.0)), "model");
        l.entry(Key::Line(Stroke::new("#555", 1.5).dashed("6 3")), "slow");
        fig.legend(l);
        let svg = fig.to_svg();
        assert_eq!(svg.matches("<polygon").count(), 1);
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert!(svg.contains(">stance [%]</text>"));
        assert!(svg.contains(r#"stroke-dasharray="6 3""#));
        // The legend's three entries on one row.
        assert_eq!(svg.matches(r#"y="293""#).count(), 3);
    }
}
