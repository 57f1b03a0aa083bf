//! Walks of versions 1, 2, 3 (Table I): the designed gait with a new draw at every impact.

use crate::generator::{Generator, StartDifference, StepDraw, StepMotion};
use crate::model::VariabilityModel;
use biped_control::human::gait::Gait;
use biped_control::human::walk::{
    STEP_DURATION_MULTIPLE, StepTrajectory, WALK_TOLERANCE, WalkRecord, walk, walk_options_with,
};
use biped_control::hzd::controller::{Actuators, Controller, Feedback};
use biped_control::hzd::motion::{CommandedMotion, MeanMotion};
use biped_hybrid::integrator::Method;
use biped_hybrid::step::{ReferencePath, StepOptions};
use biped_model::Human6;
use nalgebra::SVector;
use serde::Serialize;

/// One walk with variability: its steps, outcome and every step's draw.
#[derive(Clone, Debug, Serialize)]
pub struct VariabilityWalk {
    /// Version (1, 2, 3).
    pub version: crate::Version,
    /// Study seed.
    pub seed: u64,
    /// Index of the walk in the study (its random stream).
    pub walk_index: u64,
    /// Steps and outcome.
    #[serde(flatten)]
    pub record: WalkRecord,
    /// The draw of each attempted step (one more than completed steps when it fell).
    pub draws: Vec<StepDraw>,
}

/// Simulations per subject that have streams of their own: [`study_stream`] keeps 32 bits for
/// the simulation number.
pub const MAX_SIMULATIONS: u64 = 1 << 32;

/// The random stream of simulation `sim` of `subject` in a study (docs/variability.md, "Random
/// streams"). A walk's draws depend on what it is, not on where it sits in a study, so any
/// subset of a study, a shard or a replay gives the same walk. The versions share the stream
/// (common random numbers): simulation k of versions 1, 2 and 3 starts from the same underlying
/// random numbers, which makes the comparison of versions a paired one. `sim` must be below
/// [`MAX_SIMULATIONS`] (studies refuse more).
pub fn study_stream(subject: biped_model::Subject, sim: u64) -> u64 {
    let s = match subject {
        biped_model::Subject::Slow => 0u64,
        biped_model::Subject::Average => 1,
        biped_model::Subject::Fast => 2,
    };
    (s << 32) | (sim % MAX_SIMULATIONS)
}

/// The start-of-step difference of state (q⁺, q̇⁺) against the mean motion.
pub fn start_difference(
    model: &Human6,
    gait: &Gait,
    mean: &MeanMotion<5, 6>,
    q: &SVector<f64, 6>,
    dq: &SVector<f64, 6>,
) -> StartDifference {
    let phase = gait.phase();
    let pk = phase.variable.kinematics(model, q, dq);
    let s_plus = phase.s_of_theta(pk.theta);
    let ds = phase.scale() * (pk.gradient * dq)[0];
    let h0 = Actuators::human6().h0;
    let (h, dh, _) = mean.eval(s_plus);
    // A step that starts moving backwards fails at once in the step; keep the division finite.
    let ds = if ds.abs() > 1e-9 { ds } else { 1e-9 };
    StartDifference {
        s_plus,
        position: h0 * q - h,
        velocity: h0 * dq / ds - dh,
    }
}

/// Walk `steps` steps of `gait`'s subject with variability `model`, random stream
/// (seed, walk_index).
pub fn walk_version(
    gait: &Gait,
    model: &VariabilityModel,
    steps: usize,
    seed: u64,
    walk_index: u64,
) -> VariabilityWalk {
    walk_version_recorded(gait, model, steps, seed, walk_index, None)
}

/// How a walk is simulated beyond its variability model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WalkSettings {
    /// Stabilising feedback (default: PD with ε = 0.1 s, docs/control.md).
    pub feedback: Feedback,
    /// Check the stance foot's ground reaction (lift-off, slip) along every step and the
    /// impact's physical validity (default: on, docs/reproduction.md). Off, only the kinematic falls
    /// count (hip too low, backwards, no or early touchdown, touchdown behind), as in a
    /// simulation that does not look at contact forces.
    pub contact_checks: bool,
    /// Integration tolerance, relative and absolute (default
    /// [`biped_control::human::walk::WALK_TOLERANCE`], docs/benchmarks.md).
    pub tolerance: f64,
    /// Runge–Kutta pair of the walks (default: that of `StepOptions::default()`,
    /// docs/benchmarks.md).
    pub method: Method,
    /// A step longer than this multiple of the gait's step period T* is a failure (default
    /// [`biped_control::human::walk::STEP_DURATION_MULTIPLE`]; a preset's
    /// `walk.step_duration_multiple`, [`crate::preset`]).
    pub step_duration_multiple: f64,
    /// Integrate through [`ReferencePath`]: `q̈ = D⁻¹(Γ − C q̇ − G)` with the Cholesky factor,
    /// instead of the controller's joint solve (default: off; tests compare the two,
    /// docs/benchmarks.md).
    pub reference_path: bool,
}

impl Default for WalkSettings {
    fn default() -> Self {
        WalkSettings {
            feedback: Feedback::default(),
            contact_checks: true,
            tolerance: WALK_TOLERANCE,
            method: StepOptions::default().integrator.method,
            step_duration_multiple: STEP_DURATION_MULTIPLE,
            reference_path: false,
        }
    }
}

/// [`walk_version`], also recording each completed step's joint angles into `trajectories`.
pub fn walk_version_recorded(
    gait: &Gait,
    model: &VariabilityModel,
    steps: usize,
    seed: u64,
    walk_index: u64,
    trajectories: Option<&mut Vec<StepTrajectory>>,
) -> VariabilityWalk {
    walk_version_with(
        gait,
        model,
        &WalkSettings::default(),
        steps,
        seed,
        walk_index,
        trajectories,
    )
}

/// [`walk_version_recorded`] with chosen [`WalkSettings`].
pub fn walk_version_with(
    gait: &Gait,
    model: &VariabilityModel,
    settings: &WalkSettings,
    steps: usize,
    seed: u64,
    walk_index: u64,
    trajectories: Option<&mut Vec<StepTrajectory>>,
) -> VariabilityWalk {
    let human = gait.model();
    let mean = MeanMotion::new(gait.motion());
    let t_star = gait.step_period();
    let mut generator = Generator::new(model, t_star, seed, walk_index);
    let (q0, dq0) = gait.fixed_point();
    let first = generator.draw(&start_difference(human, gait, &mean, &q0, &dq0));
    let mut controller = Controller {
        model: human,
        motion: StepMotion::new(mean, first, t_star),
        phase: gait.phase(),
        actuators: Actuators::human6(),
        feedback: settings.feedback,
    };
    let mut opts = walk_options_with(gait, settings.tolerance, settings.step_duration_multiple);
    opts.check_ground_reaction = settings.contact_checks;
    opts.check_impact = settings.contact_checks;
    opts.integrator.method = settings.method;
    // Grown as steps are drawn, never sized by the requested count.
    let mut draws = Vec::new();
    let mut plan =
        |motion: &mut StepMotion, index: usize, q: &SVector<f64, 6>, dq: &SVector<f64, 6>| {
            let draw = if index == 0 {
                first
            } else {
                generator.draw(&start_difference(human, gait, &mean, q, dq))
            };
            motion.draw = draw;
            draws.push(draw);
        };
    let record = if settings.reference_path {
        let mut reference = ReferencePath(controller);
        walk(
            gait,
            &mut reference,
            q0,
            dq0,
            steps,
            &opts,
            &mut |c, index, q, dq| plan(&mut c.0.motion, index, q, dq),
            trajectories,
        )
    } else {
        walk(
            gait,
            &mut controller,
            q0,
            dq0,
            steps,
            &opts,
            &mut |c, index, q, dq| plan(&mut c.motion, index, q, dq),
            trajectories,
        )
    };
    VariabilityWalk {
        version: model.version,
        seed,
        walk_index,
        record,
        draws,
    }
}
