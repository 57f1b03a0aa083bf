//! Property tests on hybrid invariance (docs/hybrid.md, "Property tests on hybrid invariance"):
//! the properties as functions of a case, each returning what it measured or an
//! [`InvarianceViolation`] whose message holds the measured error, its tolerance and `biped`
//! command lines that reproduce the state; and proptest strategies for the cases on the human
//! model. The workspace's own targets (`biped-control` and `biped-variability`'s
//! `tests/hybrid_invariance.rs`) run them on the shipped gaits; a crate with its own gait,
//! model or variability calls the same functions.
//!
//! * [`surface`]: single support, any model under one degree of underactuation — the impact
//!   of the surface's pre-impact state lands on the surface; the restricted map's fixed point
//!   is the full order's;
//! * [`variability`]: each step's commanded motion starts on the post-impact state (weight 1),
//!   or as far from it as the blend allows (weight < 1);
//! * [`two_domain`]: the two-domain cycle's heel strike, lift-off and zero-length double support;
//! * [`strategies`]: the cases' strategies on the human model;
//! * [`violation`]: the violation, what held, and the command lines.

pub mod strategies;
pub mod surface;
pub mod two_domain;
pub mod variability;
pub mod violation;

pub use surface::{
    SurfaceCase, impact_lands_on_the_surface, restricted_fixed_point_is_the_full_orders,
};
pub use two_domain::{
    TwoDomainCase, double_support_starts_on_the_heel_strike, single_support_continues_at_lift_off,
    zero_length_double_support_is_the_classical_impact,
};
pub use variability::{
    VariabilityCase, every_step_starts_on_the_state, start_error_within_the_blend,
};
pub use violation::{Checked, CliModel, InvarianceViolation};
