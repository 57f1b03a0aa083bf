//! Line plots: panels with two axes (linear or logarithmic, ticks, grid lines, labels) holding
//! lines, shaded bands, marks, error bars and reference lines or spans, legends, and the figure
//! that lays them out on one document.
//!
//! Coordinates: a panel's frame is given in pixels of the document; everything drawn in it is in
//! the units of its axes.

mod axis;
mod figure;
mod legend;
mod panel;
mod style;

pub use axis::{Axis, Scale, TickFormat, nice_step};
pub use figure::Figure;
pub use legend::{Key, Legend};
pub use panel::Panel;
pub use style::{Fill, Mark, Stroke, ramp};

#[cfg(test)]
mod tests;
