//! Hybrid simulation of walking: the single-support flow, guard location and the impact map.
//!
//! * [`integrator`]: adaptive Dormand–Prince 5(4) over fixed-size vectors, with dense output and
//!   event location (method.md §2, §5).

pub mod integrator;
