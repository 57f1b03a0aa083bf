//! Hybrid simulation of walking: the single-support flow, guard location and the impact map.
//!
//! * [`integrator`]: adaptive Dormand–Prince 5(4) over fixed-size vectors, with dense output and
//!   event location (docs/hybrid.md, §5);
//! * [`impact`](mod@impact): the rigid impact and relabelling map (docs/hybrid.md);
//! * [`step`]: one step — flow until touchdown, failure detection, impact;
//! * [`periodic`]: Poincaré map, fixed points by Newton, eigenvalues.

pub mod impact;
pub mod integrator;
pub mod periodic;
pub mod step;

/// The fixed-size Cholesky factor of the mass matrix (defined in `biped-model`).
pub use biped_model::spd;

pub use impact::{Impact, ImpactError, InvalidImpact, impact, project_velocity};
