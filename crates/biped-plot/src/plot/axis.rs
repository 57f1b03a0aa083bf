//! Axes: how values map to a panel's length, their ticks and tick labels.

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
    pub(super) fn write(self, v: f64) -> String {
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
