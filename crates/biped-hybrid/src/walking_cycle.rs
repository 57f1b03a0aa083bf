//! What every walking cycle shares: the names of its domains, what its resets yield, and the
//! falls every walking domain watches for (docs/hybrid.md, "Domains").
//!
//! A walking cycle runs from one heel strike to the next (one step); its domains are
//! [`WalkingDomain`]s, its resets yield [`WalkingReset`]s. Single support alone is the cycle
//! with one domain; with a finite double support it has two (docs/architecture.md).

use crate::domain::{Crossing, Witness};
use crate::failure::StepFailure;
use crate::impact::{Impact, TwoFootImpact};
use crate::integrator::{Direction, EventSpec};

/// The domains of a walking cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WalkingDomain {
    /// One foot on the ground, rolling; the other swings.
    SingleSupport,
    /// Both feet on the ground, rolling (docs/hybrid.md, "Double support").
    DoubleSupport,
}

impl WalkingDomain {
    /// The domain's name in records (snake_case).
    pub fn name(self) -> &'static str {
        match self {
            WalkingDomain::SingleSupport => "single_support",
            WalkingDomain::DoubleSupport => "double_support",
        }
    }
}

/// How far from zero the sampled witnesses must stay for a step's interior samples to be taken
/// on the integrator's cubic interpolant ([`EventSpec::screen_margin`]; nearer, the step is
/// sampled on DOP853's dense output). Measured errors of the cubic in the human walks, largest
/// over the study's walks (docs/benchmarks.md): touchdown guard 1e-4 m, hip height 4e-5 m, hip
/// velocity 8e-4 m/s, breakpoint phase 3e-5 ([`crate::cycle::SCREEN_MARGIN_PHASE`]); the margins are
/// ten or more times those, and the tests `unobserved_steps_equal_observed_ones` (passive
/// walkers) and `unrecorded_walks_equal_recorded_ones_to_the_bit` (every variability version)
/// show the steps unchanged to the bit.
pub const SCREEN_MARGIN_GUARD: f64 = 1e-3;
/// The hip-height margin \[m\] (see [`SCREEN_MARGIN_GUARD`]).
pub const SCREEN_MARGIN_HIP_HEIGHT: f64 = 1e-3;
/// The hip-velocity margin \[m/s\] (see [`SCREEN_MARGIN_GUARD`]).
pub const SCREEN_MARGIN_HIP_VELOCITY: f64 = 1e-2;

/// The swing foot's contact point counts as at rest on the ground (just lifted off) when its
/// vertical velocity is below this \[m/s\]: lift-off leaves it at rounding level, a classical
/// impact at a lift-off velocity of order 0.1 m/s.
pub const LIFT_OFF_REST_VELOCITY: f64 = 1e-9;

/// What the resets of a walking cycle yield.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WalkingReset<const N: usize, const NE: usize> {
    /// The trailing foot left the ground (identity reset).
    LiftOff,
    /// Heel strike.
    Touchdown(Touchdown<N, NE>),
}

/// What the touchdown's reset yields: the impact and where the feet were.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touchdown<const N: usize, const NE: usize> {
    /// The impact (post-impact state relabelled, impulse, energy loss).
    pub impact: Impact<N, NE>,
    /// Step length: horizontal distance between the two contact points at impact \[m\].
    pub length: f64,
    /// How far the stance contact point rolled during the domain \[m\].
    pub contact_travel: f64,
    /// With a finite double support ([`crate::single_support::SingleSupport::with_double_support`]): the heel strike
    /// that keeps both feet down, when it is physical; `None`: the trailing foot lifts at the
    /// impact ([`Touchdown::impact`]) and single support follows at once.
    pub double_support: Option<TwoFootImpact<N>>,
}

/// The falls every walking domain watches for: the hip too low, the hip moving backwards.
pub(crate) fn hip_witnesses() -> [Witness<WalkingDomain, StepFailure>; 2] {
    let falling = EventSpec::terminal(Direction::Falling);
    [
        Witness {
            name: "hip too low",
            spec: falling.screened_within(SCREEN_MARGIN_HIP_HEIGHT),
            crossing: Crossing::Failure(|t| StepFailure::HipTooLow { t }),
        },
        Witness {
            name: "hip moving backwards",
            spec: falling.screened_within(SCREEN_MARGIN_HIP_VELOCITY),
            crossing: Crossing::Failure(|t| StepFailure::FellBackwards { t }),
        },
    ]
}
