//! Hybrid-zero-dynamics control of the bipeds (docs/control.md, docs/variability.md), in two
//! parts:
//!
//! * [`hzd`], the generic pieces for any planar biped with one degree of underactuation:
//!   Bézier virtual constraints, the phase variable, commanded and mean motions, the
//!   feedback-linearising controller and the zero dynamics of periodic gaits, with the
//!   three-link walker of Westervelt et al. (2007) as their example;
//! * [`human`], their application to the six-link human model: the human reference curves,
//!   the subjects' design targets, the gait design with its Levenberg–Marquardt solver, the
//!   gait files, the typed gait they are read into, and multi-step walks.
//!
//! The human part uses the generic one; the generic part knows nothing of the human model's
//! data.

pub mod human;
pub mod hzd;

pub use human::gait::Gait;
pub use human::walk::{FallDirection, StepRecord, WalkOutcome, WalkRecord};
pub use hzd::controller::{AccelerationPath, Actuators, Controller, Feedback};
