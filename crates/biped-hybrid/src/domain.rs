//! A continuous phase of a hybrid cycle: its flow, its named witnesses and what each crossing
//! means (docs/hybrid.md, "Domains").
//!
//! A witness is a function of the state whose falling zero ends the domain. Its crossing is
//! either a transition (the domain's reset map for that witness, then the next domain or the
//! end of the cycle) or a typed failure. The pairing follows Drake's hybrid systems
//! (`MakeWitnessFunction(name, …, guard, reset)`): the engine ([`crate::cycle`]) reads what to
//! do from the witness, never from its position.

use crate::integrator::{EventSpec, IntegrationError, OptionsError};
use nalgebra::SVector;

/// What a witness's crossing means.
#[derive(Debug)]
pub enum Crossing<L, F> {
    /// Apply the domain's [`Domain::reset`] for this witness, then continue in domain `next`;
    /// `None`: the reset closes the cycle.
    Transition {
        /// The next domain, or `None` at the end of the cycle.
        next: Option<L>,
    },
    /// The cycle fails at the crossing's time `t` with `failure(t)`.
    Failure(fn(f64) -> F),
}

// Copy whatever the failure type is (the derive would ask F: Copy of a function's result).
impl<L: Copy, F> Clone for Crossing<L, F> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<L: Copy, F> Copy for Crossing<L, F> {}

/// A named witness function of a domain.
#[derive(Debug)]
pub struct Witness<L, F> {
    /// A short name for records and messages ("touchdown", "hip too low", …).
    pub name: &'static str,
    /// Direction, arming and screening of its crossing (the integrator's [`EventSpec`]).
    pub spec: EventSpec,
    /// What its crossing means.
    pub crossing: Crossing<L, F>,
}

impl<L: Copy, F> Clone for Witness<L, F> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<L: Copy, F> Copy for Witness<L, F> {}

/// Which witness values a caller needs at one state (the integrator's three kinds of event
/// evaluation, [`crate::integrator::EventSet`]).
#[derive(Clone, Copy, Debug)]
pub enum Evaluation<'a, const D: usize> {
    /// Every witness, from the state alone.
    Full,
    /// Every witness, with the flow's rate ẋ at the state at hand (a step's end points): a
    /// witness that needs ẋ (a contact force needs q̈) takes it from here.
    WithRate(&'a SVector<f64, D>),
    /// The sampled witnesses only: entries of end-point-only witnesses may hold anything.
    Sampled,
}

/// Why a domain's flow could not be evaluated at a state (the closed loop's error, e.g. a
/// singular decoupling matrix, in words).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{reason}")]
pub struct FlowError {
    /// Why.
    pub reason: String,
}

impl FlowError {
    /// The flow failed because of `error` (a closed loop's error).
    pub fn of(error: impl std::fmt::Display) -> Self {
        FlowError {
            reason: error.to_string(),
        }
    }
}

/// How the flow of a domain failed (the integrator's errors, named for a cycle). Every cycle's
/// failure type converts from it.
#[derive(Debug, Clone, PartialEq)]
pub enum FlowFailure {
    /// The integrator's options are invalid.
    Options(OptionsError),
    /// The flow could not be evaluated (e.g. a singular decoupling matrix).
    Rhs {
        /// Time.
        t: f64,
        /// Why.
        reason: String,
    },
    /// The state became NaN or infinite.
    NonFinite {
        /// Time.
        t: f64,
    },
    /// The adaptive step size fell below its minimum.
    StepSizeUnderflow {
        /// Time.
        t: f64,
    },
    /// No witness ended the cycle within its duration limit.
    TooLong {
        /// The limit \[s\].
        max_duration: f64,
    },
    /// The cycle did not close within [`crate::cycle::MAX_SEGMENTS`] segments.
    TooManySegments {
        /// The limit.
        max: usize,
    },
    /// The integration failed in another way.
    Other(String),
}

impl FlowFailure {
    /// Name an integration error.
    pub fn of(error: IntegrationError<FlowError>) -> Self {
        match error {
            IntegrationError::Rhs { t, source } => FlowFailure::Rhs {
                t,
                reason: source.reason,
            },
            IntegrationError::NonFinite { t } => FlowFailure::NonFinite { t },
            IntegrationError::StepUnderflow { t, .. } => FlowFailure::StepSizeUnderflow { t },
            IntegrationError::InvalidOptions(e) => FlowFailure::Options(e),
            other => FlowFailure::Other(other.to_string()),
        }
    }
}

/// One continuous phase of a hybrid cycle over the state x ∈ ℝᴰ.
///
/// Methods that the integration calls take `&self`: the flow and the witnesses are evaluated
/// together, and a domain whose witnesses need the flow (contact forces need q̈) calls its own
/// [`Domain::flow`]. Between integrations the engine calls [`Domain::start_segment`].
pub trait Domain<const D: usize> {
    /// The cycle's names for its domains.
    type Label: Copy + PartialEq + std::fmt::Debug;
    /// The cycle's typed failures.
    type Failure: From<FlowFailure>;
    /// What a transition's reset yields besides the new state (an impact, for example).
    type Reset;

    /// This domain's name in its cycle.
    fn label(&self) -> Self::Label;

    /// The witnesses, in order (at most [`crate::integrator::MAX_EVENTS`] − 1: the engine adds
    /// the breakpoint event after them).
    fn witnesses(&self) -> &[Witness<Self::Label, Self::Failure>];

    /// The flow ẋ = f(x) (a failure is the integration's [`FlowFailure::Rhs`]).
    fn flow(&self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, FlowError>;

    /// Write the witnesses' values at x into `out` (one entry per witness) and return the
    /// breakpoint phase at x ([`Domain::next_breakpoint`]; any value if there are none), so that
    /// the witnesses and the phase can share their kinematics.
    fn witness_values(
        &self,
        t: f64,
        x: &SVector<f64, D>,
        evaluation: Evaluation<'_, D>,
        out: &mut [f64],
    ) -> f64;

    /// The domain is entered at (t, x), before [`Domain::check_entry`]: a closed loop that
    /// plans per domain (a variability draw from the entry state) plans here. Default: nothing.
    fn enter(&mut self, _t: f64, _x: &SVector<f64, D>) {}

    /// Checks at the domain's entry, before the integration (a witness only sees crossings
    /// inside the domain). Default: none.
    fn check_entry(&self, _t: f64, _x: &SVector<f64, D>) -> Result<(), Self::Failure> {
        Ok(())
    }

    /// The reset map of witness `witness` (a [`Crossing::Transition`]), crossed at (t, x), for
    /// a segment that entered this domain at `entry`: the state the next domain starts from and
    /// what the reset yields; or why the transition is not physical.
    fn reset(
        &self,
        witness: usize,
        t: f64,
        x: &SVector<f64, D>,
        entry: &SVector<f64, D>,
    ) -> Result<(SVector<f64, D>, Self::Reset), Self::Failure>;

    /// Where ahead of x the flow is less smooth than elsewhere (a kink of a commanded motion):
    /// the next value of the breakpoint phase at which the engine restarts the integration, so
    /// that no integration step straddles it. Default: none.
    fn next_breakpoint(&self, _x: &SVector<f64, D>) -> Option<f64> {
        None
    }

    /// An integration between breakpoints starts at x (`Some`), or the segment is over
    /// (`None`). Default: ignored.
    fn start_segment(&mut self, _x: Option<&SVector<f64, D>>) {}

    /// The next time after `t` at which the domain's closed loop samples (a device controller
    /// at its rate, [`crate::ClosedLoop::next_sample`]): the engine integrates to it, calls
    /// [`Domain::sample`] and restarts there. Default: none.
    fn next_sample(&self, _t: f64) -> Option<f64> {
        None
    }

    /// The integration reached the sample time `t` at x. Default: nothing.
    fn sample(&mut self, _t: f64, _x: &SVector<f64, D>) {}
}
