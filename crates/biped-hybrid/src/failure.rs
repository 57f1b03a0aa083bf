//! How a step of walking fails: the typed failures of every walking domain, and their kinds as
//! records name them.

use crate::domain::FlowFailure;
use crate::impact::{ImpactError, InvalidImpact};
use crate::integrator::OptionsError;

/// How a step failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepFailure {
    /// The step options are invalid.
    #[error("invalid step options: {0}")]
    Options(#[from] OptionsError),
    /// The state became NaN or infinite.
    #[error("non-finite state at t = {t}")]
    NonFinite {
        /// Time.
        t: f64,
    },
    /// The adaptive step size fell below its minimum.
    #[error("step size underflow at t = {t}")]
    StepSizeUnderflow {
        /// Time.
        t: f64,
    },
    /// No touchdown within the step-duration limit.
    #[error("no touchdown within {max_duration} s")]
    TooLong {
        /// The limit.
        max_duration: f64,
    },
    /// The ground would have to pull the stance foot (F_normal ≤ 0).
    #[error("stance foot lifts off at t = {t}")]
    StanceLiftOff {
        /// Time.
        t: f64,
    },
    /// The stance foot would slip (|F_t| > μ F_n).
    #[error("stance foot slips at t = {t}")]
    StanceSlip {
        /// Time.
        t: f64,
    },
    /// The hip fell below its height limit.
    #[error("hip below its height limit at t = {t}")]
    HipTooLow {
        /// Time.
        t: f64,
    },
    /// Touchdown with the swing foot not ahead of the stance foot (a scuff, not a step).
    #[error("touchdown {length} m from the stance foot, not ahead of it, at t = {t}")]
    TouchdownBehind {
        /// Time.
        t: f64,
        /// Signed distance of the swing contact ahead of the stance contact.
        length: f64,
    },
    /// The hip moved backwards (falling back).
    #[error("falling backwards at t = {t}")]
    FellBackwards {
        /// Time.
        t: f64,
    },
    /// The actuation failed (e.g. a singular decoupling matrix).
    #[error("actuation failed at t = {t}: {reason}")]
    Actuation {
        /// Time.
        t: f64,
        /// Why.
        reason: String,
    },
    /// The impact could not be computed.
    #[error("impact failed: {0}")]
    Impact(#[from] ImpactError),
    /// The impact is not physical.
    #[error("invalid impact: {0}")]
    InvalidImpact(#[from] InvalidImpact),
    /// The integration failed in another way.
    #[error("integration failed: {0}")]
    Integration(String),
    /// In double support, the ground would have to pull the leading foot.
    #[error("leading foot unloaded in double support at t = {t}")]
    LeadingUnloaded {
        /// Time.
        t: f64,
    },
    /// In double support, a foot would slip (|F_t| > μ F_n).
    #[error("a foot slips in double support at t = {t}")]
    DoubleSupportSlip {
        /// Time.
        t: f64,
    },
    /// After lift-off the single-support torques would push the trailing foot into the ground.
    #[error("the trailing foot cannot leave the ground at t = {t}")]
    LiftOffFailed {
        /// Time.
        t: f64,
    },
    /// Double support lasted past its back-stop.
    #[error("double support too long at t = {t}")]
    DoubleSupportTooLong {
        /// Time.
        t: f64,
    },
}

/// What kind of failure a [`StepFailure`] is, without its data: the typed field of a record
/// (`walks.jsonl`'s `failure`, snake_case), from which a fall's direction is recomputed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// [`StepFailure::Options`].
    Options,
    /// [`StepFailure::NonFinite`].
    NonFinite,
    /// [`StepFailure::StepSizeUnderflow`].
    StepSizeUnderflow,
    /// [`StepFailure::TooLong`].
    TooLong,
    /// [`StepFailure::StanceLiftOff`].
    StanceLiftOff,
    /// [`StepFailure::StanceSlip`].
    StanceSlip,
    /// [`StepFailure::HipTooLow`].
    HipTooLow,
    /// [`StepFailure::TouchdownBehind`].
    TouchdownBehind,
    /// [`StepFailure::FellBackwards`].
    FellBackwards,
    /// [`StepFailure::Actuation`].
    Actuation,
    /// [`StepFailure::Impact`].
    Impact,
    /// [`StepFailure::InvalidImpact`].
    InvalidImpact,
    /// [`StepFailure::Integration`].
    Integration,
    /// [`StepFailure::LeadingUnloaded`].
    LeadingUnloaded,
    /// [`StepFailure::DoubleSupportSlip`].
    DoubleSupportSlip,
    /// [`StepFailure::LiftOffFailed`].
    LiftOffFailed,
    /// [`StepFailure::DoubleSupportTooLong`].
    DoubleSupportTooLong,
}

impl FailureKind {
    /// Every kind, in declaration order.
    pub const ALL: [FailureKind; 17] = [
        FailureKind::Options,
        FailureKind::NonFinite,
        FailureKind::StepSizeUnderflow,
        FailureKind::TooLong,
        FailureKind::StanceLiftOff,
        FailureKind::StanceSlip,
        FailureKind::HipTooLow,
        FailureKind::TouchdownBehind,
        FailureKind::FellBackwards,
        FailureKind::Actuation,
        FailureKind::Impact,
        FailureKind::InvalidImpact,
        FailureKind::Integration,
        FailureKind::LeadingUnloaded,
        FailureKind::DoubleSupportSlip,
        FailureKind::LiftOffFailed,
        FailureKind::DoubleSupportTooLong,
    ];

    /// The kind's name in records (snake_case: its serde name).
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::Options => "options",
            FailureKind::NonFinite => "non_finite",
            FailureKind::StepSizeUnderflow => "step_size_underflow",
            FailureKind::TooLong => "too_long",
            FailureKind::StanceLiftOff => "stance_lift_off",
            FailureKind::StanceSlip => "stance_slip",
            FailureKind::HipTooLow => "hip_too_low",
            FailureKind::TouchdownBehind => "touchdown_behind",
            FailureKind::FellBackwards => "fell_backwards",
            FailureKind::Actuation => "actuation",
            FailureKind::Impact => "impact",
            FailureKind::InvalidImpact => "invalid_impact",
            FailureKind::Integration => "integration",
            FailureKind::LeadingUnloaded => "leading_unloaded",
            FailureKind::DoubleSupportSlip => "double_support_slip",
            FailureKind::LiftOffFailed => "lift_off_failed",
            FailureKind::DoubleSupportTooLong => "double_support_too_long",
        }
    }
}

impl StepFailure {
    /// The failure's kind.
    pub fn kind(&self) -> FailureKind {
        match self {
            StepFailure::Options(_) => FailureKind::Options,
            StepFailure::NonFinite { .. } => FailureKind::NonFinite,
            StepFailure::StepSizeUnderflow { .. } => FailureKind::StepSizeUnderflow,
            StepFailure::TooLong { .. } => FailureKind::TooLong,
            StepFailure::StanceLiftOff { .. } => FailureKind::StanceLiftOff,
            StepFailure::StanceSlip { .. } => FailureKind::StanceSlip,
            StepFailure::HipTooLow { .. } => FailureKind::HipTooLow,
            StepFailure::TouchdownBehind { .. } => FailureKind::TouchdownBehind,
            StepFailure::FellBackwards { .. } => FailureKind::FellBackwards,
            StepFailure::Actuation { .. } => FailureKind::Actuation,
            StepFailure::Impact(_) => FailureKind::Impact,
            StepFailure::InvalidImpact(_) => FailureKind::InvalidImpact,
            StepFailure::Integration(_) => FailureKind::Integration,
            StepFailure::LeadingUnloaded { .. } => FailureKind::LeadingUnloaded,
            StepFailure::DoubleSupportSlip { .. } => FailureKind::DoubleSupportSlip,
            StepFailure::LiftOffFailed { .. } => FailureKind::LiftOffFailed,
            StepFailure::DoubleSupportTooLong { .. } => FailureKind::DoubleSupportTooLong,
        }
    }

    /// The failure's time since the step's start \[s\], where it has one (a step over its
    /// duration limit: the limit).
    pub fn time(&self) -> Option<f64> {
        match self {
            StepFailure::NonFinite { t }
            | StepFailure::StepSizeUnderflow { t }
            | StepFailure::StanceLiftOff { t }
            | StepFailure::StanceSlip { t }
            | StepFailure::HipTooLow { t }
            | StepFailure::FellBackwards { t }
            | StepFailure::TouchdownBehind { t, .. }
            | StepFailure::Actuation { t, .. }
            | StepFailure::LeadingUnloaded { t }
            | StepFailure::DoubleSupportSlip { t }
            | StepFailure::LiftOffFailed { t }
            | StepFailure::DoubleSupportTooLong { t } => Some(*t),
            StepFailure::TooLong { max_duration } => Some(*max_duration),
            _ => None,
        }
    }
}

impl From<FlowFailure> for StepFailure {
    fn from(f: FlowFailure) -> Self {
        match f {
            FlowFailure::Options(e) => StepFailure::Options(e),
            FlowFailure::Rhs { t, reason } => StepFailure::Actuation { t, reason },
            FlowFailure::NonFinite { t } => StepFailure::NonFinite { t },
            FlowFailure::StepSizeUnderflow { t } => StepFailure::StepSizeUnderflow { t },
            FlowFailure::TooLong { max_duration } => StepFailure::TooLong { max_duration },
            other @ FlowFailure::TooManySegments { .. } => {
                StepFailure::Integration(format!("{other:?}"))
            }
            FlowFailure::Other(reason) => StepFailure::Integration(reason),
        }
    }
}
