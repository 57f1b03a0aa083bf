//! Hybrid simulation of walking: domains and their witnesses, guard location and the impact map
//! (docs/hybrid.md).
//!
//! * [`integrator`]: adaptive Runge–Kutta pairs over fixed-size vectors, with dense output and
//!   event location (docs/hybrid.md, §5);
//! * [`domain`]: a continuous phase of a hybrid cycle, its flow and its named witnesses, each
//!   paired with a reset or a typed failure;
//! * [`cycle`]: one hybrid cycle, the domains run in turn until a reset closes it;
//! * [`closed_loop`]: the closed-loop acceleration a domain flows by ([`Passive`] forward
//!   dynamics, or a controller); [`constrained_loop`]: a closed loop of double support, with
//!   the trailing foot's force;
//! * [`impact`](mod@impact): the rigid impact and relabelling map (docs/hybrid.md);
//! * the walking cycle: [`walking_cycle`] its domains' names, resets and shared witnesses,
//!   [`options`] its limits, [`failure`] its typed failures, [`single_support`] and
//!   [`double_support`] its two domains, [`two_domain`] the cycle with both;
//! * [`walker`]: the one walker, steps of any walking cycle taken one at a time by the caller;
//!   [`step`]: one step of single support alone, summarised for passive walkers and orbits;
//! * [`periodic`]: Poincaré map, fixed points by Newton, eigenvalues;
//! * [`state`]: x = (q, q̇).

pub mod closed_loop;
pub mod constrained_loop;
pub mod cycle;
pub mod domain;
pub mod double_support;
pub mod failure;
pub mod impact;
pub mod integrator;
pub mod options;
pub mod periodic;
pub mod single_support;
pub mod state;
pub mod step;
pub mod two_domain;
pub mod walker;
pub mod walking_cycle;

/// The fixed-size Cholesky factor of the mass matrix (defined in `biped-model`).
pub use biped_model::spd;

pub use closed_loop::{ClosedLoop, DynamicsAt, Passive};
pub use constrained_loop::{
    ConstrainedLoop, ConstrainedMotion, PassiveDoubleSupport, SingularDoubleSupport,
};
pub use cycle::{Cycle, CycleOptions, CycleRun, OneDomain, Segment};
pub use domain::{Crossing, Domain, Evaluation, FlowError, FlowFailure, Witness};
pub use double_support::{ContactForces, DEFAULT_MAX_PROGRESS, DoubleSupport};
pub use failure::{FailureKind, StepFailure};
pub use impact::{
    Impact, ImpactError, InvalidImpact, TwoFootImpact, impact, project_velocity, two_foot_impact,
};
pub use options::StepOptions;
pub use single_support::SingleSupport;
pub use state::{join, split};
pub use step::{Step, step, step_observed};
pub use two_domain::TwoDomainCycle;
pub use walker::{Walker, WalkingCycle, WalkingStep, walking_step};
pub use walking_cycle::{Touchdown, WalkingDomain, WalkingReset};
