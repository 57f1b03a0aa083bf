//! Multi-step walks of the human model and how they end (method.md §5).

use crate::fixture::GaitFixture;
use biped_hybrid::step::{Actuation, StepFailure, StepOptions, step_observed};
use biped_model::{Human6, Model};
use nalgebra::SVector;
use serde::Serialize;

/// A fall is the hip below this fraction of its minimum height on the periodic step
/// (method.md §5, reconstruction).
pub const HIP_HEIGHT_FRACTION: f64 = 0.7;
/// A step longer than this multiple of T* is a failure (method.md §5, reconstruction). Slow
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
        /// What happened.
        reason: String,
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
    /// Classify a step failure.
    pub fn of(failure: &StepFailure) -> Self {
        match failure {
            StepFailure::FellBackwards { .. } => FallDirection::Backward,
            StepFailure::HipTooLow { .. } | StepFailure::TooLong { .. } => FallDirection::Forward,
            _ => FallDirection::Other,
        }
    }

    /// The failure's time, where it has one.
    fn time(failure: &StepFailure) -> f64 {
        match failure {
            StepFailure::NonFinite { t }
            | StepFailure::StepSizeUnderflow { t }
            | StepFailure::StanceLiftOff { t }
            | StepFailure::StanceSlip { t }
            | StepFailure::HipTooLow { t }
            | StepFailure::FellBackwards { t }
            | StepFailure::TouchdownBehind { t, .. }
            | StepFailure::Actuation { t, .. } => *t,
            StepFailure::TooLong { max_duration } => *max_duration,
            _ => f64::NAN,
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
}

/// A walk: its steps and how it ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WalkRecord {
    /// Completed steps, in order.
    pub steps: Vec<StepRecord>,
    /// How it ended.
    pub outcome: WalkOutcome,
}

/// The joint angles of one step, sampled on the integrator's dense output (each accepted
/// integration step at its start and three interior points, plus the touchdown).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepTrajectory {
    /// Times since the step's start \[s\].
    pub t: Vec<f64>,
    /// Configurations.
    pub q: Vec<SVector<f64, 6>>,
}

impl StepTrajectory {
    /// q at time `t` by linear interpolation (clamped to the step).
    pub fn at(&self, t: f64) -> SVector<f64, 6> {
        let i = self.t.partition_point(|&x| x < t);
        if i == 0 {
            return self.q[0];
        }
        if i >= self.t.len() {
            return *self.q.last().expect("non-empty trajectory");
        }
        let (t0, t1) = (self.t[i - 1], self.t[i]);
        let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        self.q[i - 1] * (1.0 - w) + self.q[i] * w
    }
}

/// Step options of walks for a designed gait: hip and duration limits from the periodic step.
pub fn walk_options(fixture: &GaitFixture, model: &Human6) -> StepOptions {
    let mut opts = StepOptions::default();
    opts.integrator.rtol = WALK_TOLERANCE;
    opts.integrator.atol = WALK_TOLERANCE;
    let (q, _) = fixture.fixed_point();
    let qm = SVector::<f64, 6>::from_column_slice(&fixture.q_minus);
    // Hip height is lowest at the ends of the periodic step.
    let h_min = model.hip(&q).y.min(model.hip(&qm).y);
    opts.min_hip_height = HIP_HEIGHT_FRACTION * h_min;
    opts.max_duration = STEP_DURATION_MULTIPLE * fixture.step_period;
    opts
}

/// Walk `steps` steps from the post-impact state `(q, q̇)`, with `plan` called before every
/// step with its index and start state to set up the actuation (the periodic gait ignores it;
/// the variability versions draw new coefficients there).
pub fn walk<A: Actuation<6>>(
    model: &Human6,
    actuation: &mut A,
    q0: SVector<f64, 6>,
    dq0: SVector<f64, 6>,
    steps: usize,
    opts: &StepOptions,
    phase: &dyn Fn(&SVector<f64, 6>) -> f64,
    plan: &mut dyn FnMut(&mut A, usize, &SVector<f64, 6>, &SVector<f64, 6>),
    mut trajectories: Option<&mut Vec<StepTrajectory>>,
) -> WalkRecord {
    let (mut q, mut dq) = (q0, dq0);
    let mut records = Vec::with_capacity(steps);
    for index in 0..steps {
        plan(actuation, index, &q, &dq);
        let mut traj = StepTrajectory::default();
        let recording = trajectories.is_some();
        let result = step_observed::<_, _, 6, 8, 12>(model, actuation, &q, &dq, opts, &mut |d| {
            if recording {
                for k in 0..4 {
                    let t = d.t_start() + (d.t_end() - d.t_start()) * k as f64 / 4.0;
                    traj.t.push(t);
                    traj.q.push(d.eval(t).fixed_rows::<6>(0).into_owned());
                }
            }
        });
        match result {
            Ok(s) => {
                if let Some(list) = trajectories.as_deref_mut() {
                    traj.t.push(s.duration);
                    traj.q.push(s.q_minus);
                    list.push(traj);
                }
                records.push(StepRecord {
                    duration: s.duration,
                    length: s.length,
                    speed: s.advance / s.duration,
                    s_plus: phase(&q),
                    s_minus: phase(&s.q_minus),
                });
                q = s.impact.q_plus;
                dq = s.impact.dq_plus;
            }
            Err(failure) => {
                return WalkRecord {
                    steps: records,
                    outcome: WalkOutcome::Fell {
                        step: index,
                        time: FallDirection::time(&failure),
                        direction: FallDirection::of(&failure),
                        reason: failure.to_string(),
                    },
                };
            }
        }
    }
    WalkRecord {
        steps: records,
        outcome: WalkOutcome::Completed,
    }
}

/// Walk the periodic gait of a fixture.
pub fn walk_periodic(fixture: &GaitFixture, steps: usize) -> WalkRecord {
    let model = fixture.model();
    let mut controller = fixture.controller(&model);
    let (q, dq) = fixture.fixed_point();
    let opts = walk_options(fixture, &model);
    let phase = fixture.phase();
    let s_of = |q: &SVector<f64, 6>| phase.s_of_theta(phase.variable.theta(&model, q));
    walk(
        &model,
        &mut controller,
        q,
        dq,
        steps,
        &opts,
        &s_of,
        &mut |_, _, _, _| {},
        None,
    )
}
