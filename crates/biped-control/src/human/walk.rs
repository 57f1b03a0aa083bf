//! What a walk of the human model records, how it ends and its step options
//! (docs/reproduction.md). The walks themselves are `biped_variability::walk`'s.

use crate::human::gait::Gait;
use biped_hybrid::{FailureKind, StepFailure, StepOptions};
use biped_model::Model;
use nalgebra::{SVector, Vector2};
use serde::Serialize;

/// A fall is the hip below this fraction of its minimum height on the periodic step
/// (docs/reproduction.md, reconstruction).
pub const HIP_HEIGHT_FRACTION: f64 = 0.7;
/// A step longer than this multiple of T* is a failure (docs/reproduction.md, reconstruction). Slow
/// steps are the paper's own failure route (a slow step starts the next with too little kinetic
/// energy), so the limit must not pre-empt them: at 2T* stalling walkers that would recover or
/// fall backwards were cut off; at 5T* no step of the Table I study reaches the limit.
pub const STEP_DURATION_MULTIPLE: f64 = 5.0;
/// Integration tolerance of walks (relative and absolute). At 1e-6 a periodic walk repeats
/// its step duration to < 1e-6 s and differs from the fixture's T* (computed at 1e-10) by
/// ~5e-5 s, far below stride-to-stride variability; 1e-8 costs 30 % more (docs/benchmarks.md).
pub const WALK_TOLERANCE: f64 = 1e-6;

/// How a walk ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum WalkOutcome {
    /// All requested steps were taken.
    Completed,
    /// The walker fell.
    Fell {
        /// Zero-based index of the step that failed.
        step: usize,
        /// Time since that step's start \[s\].
        time: f64,
        /// Direction of the fall.
        direction: FallDirection,
        /// What kind of failure ended it (the direction follows from it, [`FallDirection::of`]).
        failure: FailureKind,
        /// What happened, readably.
        reason: String,
        /// Energy margin of the failing step's start state ([`Gait::energy_margin_at`]).
        energy_margin: f64,
    },
}

/// Direction of a fall (Table I's columns).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FallDirection {
    /// Hip progression reversed.
    Backward,
    /// The hip dropped (collapse or no touchdown while moving forward).
    Forward,
    /// Everything else (slip, lift-off, invalid impact, numerical failure, singular control).
    Other,
}

impl FallDirection {
    /// The direction's name in records (`forward`, `backward`, `other`: its serde name).
    pub fn name(self) -> &'static str {
        match self {
            FallDirection::Forward => "forward",
            FallDirection::Backward => "backward",
            FallDirection::Other => "other",
        }
    }

    /// Classify a failure (Table I's columns, docs/reproduction.md).
    pub fn of(failure: FailureKind) -> Self {
        match failure {
            FailureKind::FellBackwards => FallDirection::Backward,
            FailureKind::HipTooLow | FailureKind::TooLong => FallDirection::Forward,
            _ => FallDirection::Other,
        }
    }
}

/// One completed step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepRecord {
    /// Duration \[s\].
    pub duration: f64,
    /// Step length \[m\].
    pub length: f64,
    /// Progression over duration \[m/s\].
    pub speed: f64,
    /// Phase at the start of the step.
    pub s_plus: f64,
    /// Phase at touchdown.
    pub s_minus: f64,
    /// Energy margin of the step's start state on the mean motion's zero dynamics
    /// ([`Gait::energy_margin_at`], docs/control.md): 0 stalls, below 0 falls back.
    pub energy_margin: f64,
}

/// A walk: its steps and how it ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WalkRecord {
    /// Completed steps, in order.
    pub steps: Vec<StepRecord>,
    /// How it ended.
    pub outcome: WalkOutcome,
}

/// The trajectory of one step, sampled on the integrator's dense output (each accepted
/// integration step at its start and three interior points, plus the touchdown): the joint
/// angles and velocities, the stance foot's ground reaction under the step's own feedback, and
/// the swing foot's height (the human-likeness measures of docs/human-likeness.md read them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepTrajectory {
    /// Times since the step's start \[s\].
    pub t: Vec<f64>,
    /// Configurations.
    pub q: Vec<SVector<f64, 6>>,
    /// Velocities.
    pub dq: Vec<SVector<f64, 6>>,
    /// Ground reaction on the stance foot (x forward, y up) \[N\]; NaN where the feedback
    /// could not be evaluated.
    pub ground_reaction: Vec<Vector2<f64>>,
    /// Height of the swing foot's lowest point above the ground \[m\].
    pub swing_height: Vec<f64>,
    /// With a finite double support: the ground reaction on the other (trailing) foot, zero in
    /// single support \[N\]; empty for a walk without double support.
    pub other_reaction: Vec<Vector2<f64>>,
    /// With a finite double support: how long the step's double support lasted \[s\] (0
    /// without one).
    pub double_support_duration: f64,
}

impl StepTrajectory {
    /// Index and weight for linear interpolation at time `t` (clamped to the step).
    fn bracket(&self, t: f64) -> (usize, usize, f64) {
        let last = self.t.len() - 1;
        let i = self.t.partition_point(|&x| x < t);
        if i == 0 {
            return (0, 0, 0.0);
        }
        if i > last {
            return (last, last, 0.0);
        }
        let (t0, t1) = (self.t[i - 1], self.t[i]);
        let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        (i - 1, i, w)
    }

    /// q at time `t` by linear interpolation (clamped to the step).
    pub fn at(&self, t: f64) -> SVector<f64, 6> {
        let (a, b, w) = self.bracket(t);
        self.q[a] * (1.0 - w) + self.q[b] * w
    }

    /// The ground reaction at time `t` by linear interpolation (clamped to the step).
    pub fn ground_reaction_at(&self, t: f64) -> Vector2<f64> {
        let (a, b, w) = self.bracket(t);
        self.ground_reaction[a] * (1.0 - w) + self.ground_reaction[b] * w
    }

    /// The other foot's ground reaction at time `t` by linear interpolation (clamped to the
    /// step; zero for a walk without double support).
    pub fn other_reaction_at(&self, t: f64) -> Vector2<f64> {
        if self.other_reaction.is_empty() {
            return Vector2::zeros();
        }
        let (a, b, w) = self.bracket(t);
        self.other_reaction[a] * (1.0 - w) + self.other_reaction[b] * w
    }
}

/// Smallest and largest integration tolerance a walk accepts (`--tolerance`,
/// docs/benchmarks.md): below 1e-13 the step-size control works against rounding; above
/// 1e-2 the step durations are no longer resolved.
pub const TOLERANCE_RANGE: (f64, f64) = (1e-13, 1e-2);

/// Step options of walks for a designed gait: hip and duration limits from the periodic step,
/// integration tolerance [`WALK_TOLERANCE`].
pub fn walk_options(gait: &Gait) -> StepOptions {
    walk_options_at(gait, WALK_TOLERANCE)
}

/// [`walk_options`] at integration tolerance `tolerance` (relative and absolute).
pub fn walk_options_at(gait: &Gait, tolerance: f64) -> StepOptions {
    walk_options_with(gait, tolerance, STEP_DURATION_MULTIPLE)
}

/// [`walk_options_at`] with a step longer than `step_duration_multiple` × T* a failure instead
/// of [`STEP_DURATION_MULTIPLE`] × T* (a preset's walk setting; at the default the options are
/// those of [`walk_options_at`], bit for bit).
pub fn walk_options_with(gait: &Gait, tolerance: f64, step_duration_multiple: f64) -> StepOptions {
    let mut opts = StepOptions::default();
    opts.integrator.rtol = tolerance;
    opts.integrator.atol = tolerance;
    let model = gait.model();
    let (q, _) = gait.fixed_point();
    let qm = gait.q_minus();
    // Hip height is lowest at the ends of the periodic step.
    let h_min = model.hip(&q).y.min(model.hip(&qm).y);
    opts.min_hip_height = HIP_HEIGHT_FRACTION * h_min;
    opts.max_duration = step_duration_multiple * gait.step_period();
    opts
}

/// How a step of a walk failed: the step, its failure and what the record keeps of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Fall {
    /// Zero-based index of the step that failed.
    pub step: usize,
    /// The failure.
    pub failure: StepFailure,
    /// Energy margin of the failing step's start state ([`Gait::energy_margin_at`]).
    pub energy_margin: f64,
}

impl Fall {
    /// The walk's outcome.
    pub fn outcome(&self) -> WalkOutcome {
        WalkOutcome::Fell {
            step: self.step,
            time: self.failure.time().unwrap_or(f64::NAN),
            direction: FallDirection::of(self.failure.kind()),
            failure: self.failure.kind(),
            reason: self.failure.to_string(),
            energy_margin: self.energy_margin,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names records use are the serde names, for every failure kind and direction, and
    /// every kind has the direction Table I gives it.
    #[test]
    fn record_names_are_the_serde_names() {
        for kind in FailureKind::ALL {
            assert_eq!(
                serde_json::to_value(kind).unwrap(),
                serde_json::Value::from(kind.name())
            );
            let direction = FallDirection::of(kind);
            assert_eq!(
                serde_json::to_value(direction).unwrap(),
                serde_json::Value::from(direction.name())
            );
        }
        assert_eq!(
            FallDirection::of(FailureKind::FellBackwards).name(),
            "backward"
        );
        assert_eq!(FallDirection::of(FailureKind::TooLong).name(), "forward");
        assert_eq!(FallDirection::of(FailureKind::StanceSlip).name(), "other");
    }
}
