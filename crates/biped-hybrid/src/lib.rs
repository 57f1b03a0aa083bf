//! Hybrid simulation of walking: the single-support flow, guard location and the impact map.
//!
//! * [`integrator`]: adaptive Dormand–Prince 5(4) over fixed-size vectors, with dense output and
//!   event location (method.md §2, §5);
//! * [`impact`]: the rigid impact and relabelling map (method.md §2).

pub mod impact;
pub mod integrator;

pub use impact::{Impact, ImpactError, InvalidImpact, impact, project_velocity};
