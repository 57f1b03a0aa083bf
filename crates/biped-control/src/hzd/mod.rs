//! Generic hybrid-zero-dynamics pieces (docs/control.md): nothing here knows the human model's
//! data, only the [`biped_model::Model`] interface.
//!
//! * [`bezier`]: Bézier curves of any order with derivatives and the constant-velocity
//!   extension outside \[0, 1\] (paper eq. 8);
//! * [`phase`]: the phase variable θ(q) and s (docs/control.md);
//! * [`motion`]: commanded motions h_c(s) (paper eq. 7) and the mean motion's extension;
//! * [`controller`]: outputs and feedback linearisation (paper eqs. 4–6), for any actuation
//!   pattern (as many inputs as outputs, or more, resolved by a weighted minimum norm);
//! * [`double_support`]: the fully actuated double support's controller (a hip-velocity output,
//!   joint outputs, the spare input fixed by sharing friction between the feet);
//! * [`zero_dynamics`]: periodic hybrid invariance and the zero dynamics (docs/variability.md,
//!   §7);
//! * [`linalg`]: small allocation-free solves;
//! * [`three_link`]: the example of these pieces on another walker, the three-link walker of
//!   Westervelt et al. (2007).

pub mod bezier;
pub mod controller;
pub mod double_support;
pub mod linalg;
pub mod motion;
pub mod phase;
pub mod three_link;
pub mod zero_dynamics;
