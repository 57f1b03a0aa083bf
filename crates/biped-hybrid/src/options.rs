//! Limits and tolerances of a walking cycle's domains.

use crate::integrator::{IntegratorOptions, Method};

/// Limits and tolerances of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOptions {
    /// Integrator tolerances and limits.
    pub integrator: IntegratorOptions,
    /// A step longer than this \[s\] is a failure.
    pub max_duration: f64,
    /// Friction coefficient μ for stance and impact (docs/hybrid.md default 0.8).
    pub friction: f64,
    /// The hip below this height \[m\] is a fall.
    pub min_hip_height: f64,
    /// Check the stance foot's ground reaction (lift-off, slip) along the step.
    pub check_ground_reaction: bool,
    /// Check that the impact is physical (normal impulse, friction, lift-off of the old stance).
    pub check_impact: bool,
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            // Walking runs at tight tolerances, where the 8th-order pair needs a third of the
            // right-hand-side evaluations of DP5(4) (docs/benchmarks.md).
            integrator: IntegratorOptions {
                method: Method::DormandPrince853,
                ..IntegratorOptions::default()
            },
            max_duration: 5.0,
            friction: 0.8,
            min_hip_height: 0.0,
            check_ground_reaction: true,
            check_impact: true,
        }
    }
}
