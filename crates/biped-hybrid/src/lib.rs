//! Hybrid simulation of walking: domains and their witnesses, guard location and the impact map
//! (docs/hybrid.md).
//!
//! * [`integrator`]: adaptive Runge–Kutta pairs over fixed-size vectors, with dense output and
//!   event location (docs/hybrid.md, §5);
//! * [`domain`]: a continuous phase of a hybrid cycle, its flow and its named witnesses, each
//!   paired with a reset or a typed failure;
//! * [`cycle`]: one hybrid cycle, the domains run in turn until a reset closes it;
//! * [`closed_loop`]: the closed-loop acceleration a domain flows by ([`Passive`] forward
//!   dynamics, or a controller);
//! * [`impact`](mod@impact): the rigid impact and relabelling map (docs/hybrid.md);
//! * [`step`]: the single-support domain and one step — flow until touchdown, failure
//!   detection, impact;
//! * [`walker`]: steps taken one at a time, the caller owning the loop;
//! * [`double_support`]: both feet rolling, lift-off at the trailing foot's zero normal force;
//! * [`walking`]: the cycle with a finite double support, heel strike to heel strike;
//! * [`periodic`]: Poincaré map, fixed points by Newton, eigenvalues.

pub mod closed_loop;
pub mod cycle;
pub mod domain;
pub mod double_support;
pub mod impact;
pub mod integrator;
pub mod periodic;
pub mod step;
pub mod walker;
pub mod walking;

/// The fixed-size Cholesky factor of the mass matrix (defined in `biped-model`).
pub use biped_model::spd;

pub use closed_loop::{ClosedLoop, DynamicsAt, Passive};
pub use cycle::{Cycle, CycleOptions, CycleRun, OneDomain, Segment};
pub use domain::{Crossing, Domain, Evaluation, FlowFailure, Witness};
pub use double_support::{
    ConstrainedLoop, ConstrainedMotion, ContactForces, DoubleSupport, PassiveDoubleSupport,
};
pub use impact::{
    Impact, ImpactError, InvalidImpact, TwoFootImpact, impact, project_velocity, two_foot_impact,
};
pub use step::{
    FailureKind, SingleSupport, Step, StepFailure, StepOptions, Touchdown, WalkingDomain,
};
pub use walker::Walker;
pub use walking::{Walking, WalkingReset, WalkingStep, walking_step};
