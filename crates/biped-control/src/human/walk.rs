//! Multi-step walks of the human model and how they end (docs/reproduction.md).

use crate::human::gait::Gait;
use biped_hybrid::step::{
    Actuation, DynamicsAt, StepFailure, StepOptions, split, step, step_observed,
};
use biped_model::{Human6, Model};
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
        /// What happened.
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

    /// Append the sample at (t, q, q̇), evaluating the ground reaction under `actuation`.
    fn push<A: Actuation<6>>(
        &mut self,
        model: &Human6,
        actuation: &mut A,
        t: f64,
        q: SVector<f64, 6>,
        dq: SVector<f64, 6>,
    ) {
        // q̈ as the flow computes it: from the unactuated row or the actuation's closed form
        // where it has one (docs/benchmarks.md), else D⁻¹(Γ − C q̇ − G).
        let from_row = if actuation.uses_unactuated_row() {
            let terms = model.unactuated_row_and_hip(&q, &dq);
            actuation.closed_loop_acceleration_from_row(&q, &dq, &terms)
        } else {
            None
        };
        let closed_form = from_row.or_else(|| {
            let (mass_matrix, bias) = model.dynamics(&q, &dq);
            actuation.closed_loop_acceleration(&q, &dq, &mass_matrix, &bias)
        });
        let qdd = match closed_form {
            Some(qdd) => qdd.ok(),
            None => DynamicsAt::new(model, &q, &dq).and_then(|d| {
                let force = actuation.generalized_force(&q, &dq, &d).ok()?;
                Some(d.acceleration(&force))
            }),
        };
        let reaction = qdd
            .map(|a| model.ground_reaction(&q, &dq, &a))
            .unwrap_or(Vector2::new(f64::NAN, f64::NAN));
        self.t.push(t);
        self.q.push(q);
        self.dq.push(dq);
        self.ground_reaction.push(reaction);
        self.swing_height.push(model.swing_foot_bottom(&q).y);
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

/// Walk `steps` steps of `gait`'s model from the post-impact state `(q, q̇)`, with `plan`
/// called before every step with its index and start state to set up the actuation (the
/// periodic gait ignores it; the variability versions draw new coefficients there). Phases and
/// energy margins are measured on `gait`.
pub fn walk<A: Actuation<6>>(
    gait: &Gait,
    actuation: &mut A,
    q0: SVector<f64, 6>,
    dq0: SVector<f64, 6>,
    steps: usize,
    opts: &StepOptions,
    plan: &mut dyn FnMut(&mut A, usize, &SVector<f64, 6>, &SVector<f64, 6>),
    mut trajectories: Option<&mut Vec<StepTrajectory>>,
) -> WalkRecord {
    let model = gait.model();
    let (mut q, mut dq) = (q0, dq0);
    // Each step starts integrating with the previous step's first step size: the steps are
    // alike, and the starting-step heuristic's guess was rejected in half the steps of a
    // version-3 walk (docs/benchmarks.md, "Third round"). A caller's `h_initial` serves the
    // first step only.
    let mut step_opts = *opts;
    // Grown as steps complete: a walk may fall long before `steps`, and `steps` is the user's.
    let mut records = Vec::new();
    for index in 0..steps {
        plan(actuation, index, &q, &dq);
        let energy_margin = gait.energy_margin_at(&q, &dq).unwrap_or(f64::NAN);
        // Dense-output samples (t, x) of the step; the ground reaction is evaluated after the
        // step, when the actuation is free again (it is borrowed by the integration).
        let mut samples: Vec<(f64, SVector<f64, 12>)> = Vec::new();
        // Unrecorded steps go without an observer: the integrator then computes its dense
        // output only where the events need it (the same step: docs/benchmarks.md).
        let result = if trajectories.is_some() {
            step_observed::<_, _, 6, 8, 12>(model, actuation, &q, &dq, &step_opts, &mut |d| {
                for k in 0..4 {
                    let t = d.t_start() + (d.t_end() - d.t_start()) * k as f64 / 4.0;
                    samples.push((t, d.eval(t)));
                }
            })
        } else {
            step::<_, _, 6, 8, 12>(model, actuation, &q, &dq, &step_opts)
        };
        match result {
            Ok(s) => {
                if let Some(list) = trajectories.as_deref_mut() {
                    let mut traj = StepTrajectory::default();
                    for (t, x) in &samples {
                        let (sq, sdq) = split::<6, 12>(x);
                        traj.push(model, actuation, *t, sq, sdq);
                    }
                    traj.push(model, actuation, s.duration, s.q_minus, s.dq_minus);
                    list.push(traj);
                }
                records.push(StepRecord {
                    duration: s.duration,
                    length: s.length,
                    speed: s.advance / s.duration,
                    s_plus: gait.s_of(&q),
                    s_minus: gait.s_of(&s.q_minus),
                    energy_margin,
                });
                q = s.impact.q_plus;
                dq = s.impact.dq_plus;
                if s.first_step_size > 0.0 {
                    step_opts.integrator.h_initial = Some(s.first_step_size);
                }
            }
            Err(failure) => {
                return WalkRecord {
                    steps: records,
                    outcome: WalkOutcome::Fell {
                        step: index,
                        time: FallDirection::time(&failure),
                        direction: FallDirection::of(&failure),
                        reason: failure.to_string(),
                        energy_margin,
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

/// Walk the periodic gait.
pub fn walk_periodic(gait: &Gait, steps: usize) -> WalkRecord {
    walk_periodic_recorded(gait, steps, None)
}

/// [`walk_periodic`], also recording each completed step's trajectory into `trajectories`.
pub fn walk_periodic_recorded(
    gait: &Gait,
    steps: usize,
    trajectories: Option<&mut Vec<StepTrajectory>>,
) -> WalkRecord {
    walk_periodic_at(gait, steps, WALK_TOLERANCE, trajectories)
}

/// [`walk_periodic_recorded`] at integration tolerance `tolerance` (docs/benchmarks.md).
pub fn walk_periodic_at(
    gait: &Gait,
    steps: usize,
    tolerance: f64,
    trajectories: Option<&mut Vec<StepTrajectory>>,
) -> WalkRecord {
    walk_periodic_with(gait, steps, tolerance, STEP_DURATION_MULTIPLE, trajectories)
}

/// [`walk_periodic_at`] with the step-duration limit `step_duration_multiple` × T*
/// ([`walk_options_with`]).
pub fn walk_periodic_with(
    gait: &Gait,
    steps: usize,
    tolerance: f64,
    step_duration_multiple: f64,
    trajectories: Option<&mut Vec<StepTrajectory>>,
) -> WalkRecord {
    let mut controller = gait.controller();
    let (q, dq) = gait.fixed_point();
    let opts = walk_options_with(gait, tolerance, step_duration_multiple);
    walk(
        gait,
        &mut controller,
        q,
        dq,
        steps,
        &opts,
        &mut |_, _, _, _| {},
        trajectories,
    )
}
