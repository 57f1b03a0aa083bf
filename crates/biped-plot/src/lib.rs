//! Small SVG figures for the biped simulator, with no dependency: every figure the program
//! writes goes through this crate (Fig. 2, a sweep's trade-off and dose–response figures, the
//! animated stick figure of `biped animate`).
//!
//! - [`svg`]: elements, text and the [`Document`] that holds them, for drawings of one's own
//!   (the animation);
//! - [`plot`]: line plots: a [`Panel`] with two [`Axis`]es (linear or logarithmic, ticks, grid
//!   lines) holding lines, shaded bands (mean ± SD, a reference range), marks, error bars and
//!   reference lines or spans; [`Legend`]s; the [`Figure`] that lays them out;
//! - `png` (feature `png`): the SVG rendered to PNG with resvg.
//!
//! ```
//! use biped_plot::{Axis, Figure, Fill, Key, Legend, Panel, Stroke};
//!
//! let x: Vec<f64> = (0..=100).map(f64::from).collect();
//! let mut fig = Figure::new(480.0, 320.0);
//! let mut p = Panel::new(
//!     60.0, 30.0, 390.0, 220.0,
//!     Axis::linear("gait cycle [%]", 0.0, 100.0).ticks_every(20.0),
//!     Axis::fitted("angle [deg]", [-5.0, 60.0], 1.0).grid(),
//! );
//! p.band(x.iter().map(|&t| (t, 20.0 - 5.0, 20.0 + 5.0)), Fill::new("#d62728", 0.2));
//! p.line(x.iter().map(|&t| (t, 20.0 + 0.1 * t)), Stroke::new("#1f77b4", 2.0));
//! fig.panel(p);
//! let mut legend = Legend::new(60.0, 285.0).columns(2, 200.0);
//! legend.entry(Key::Patch(Fill::new("#d62728", 0.4)), "adults: mean ± SD");
//! legend.entry(Key::Line(Stroke::new("#1f77b4", 2.0)), "model");
//! fig.legend(legend);
//! let svg = fig.to_svg();
//! assert!(svg.starts_with("<svg"));
//! ```

pub mod plot;
#[cfg(feature = "png")]
pub mod png;
pub mod svg;

pub use plot::{Axis, Figure, Fill, Key, Legend, Mark, Panel, Scale, Stroke, TickFormat};
pub use svg::{Document, Element};
