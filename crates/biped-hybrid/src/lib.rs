//! Hybrid simulation of walking: the single-support flow, guard location and the impact map.
//!
//! * [`integrator`]: adaptive Dormand–Prince 5(4) over fixed-size vectors, with dense output and
//!   event location (method.md §2, §5);
//! * [`impact`](mod@impact): the rigid impact and relabelling map (method.md §2);
//! * [`step`]: one step — flow until touchdown, failure detection, impact;
//! * [`periodic`]: Poincaré map, fixed points by Newton, eigenvalues;
//! * [`spd`]: the fixed-size Cholesky factor of the mass matrix.

pub mod impact;
pub mod integrator;
pub mod periodic;
pub mod spd;
pub mod step;

pub use impact::{Impact, ImpactError, InvalidImpact, impact, project_velocity};
