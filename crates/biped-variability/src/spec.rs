//! What a walk is: its gait, variability, random stream, settings and what it records
//! ([`WalkSpec`]), what it yields ([`WalkResult`]), and the kinds of gait that walk one
//! ([`Walkable`]).

use crate::generator::StepDraw;
use crate::model::VariabilityModel;
use biped_control::human::gait::Gait;
use biped_control::human::walk::{
    STEP_DURATION_MULTIPLE, StepTrajectory, WALK_TOLERANCE, WalkRecord,
};
use biped_control::hzd::controller::Feedback;
use biped_hybrid::StepOptions;
use biped_hybrid::integrator::Method;
use serde::Serialize;

/// One walk to simulate: the gait, its variability (none: the periodic gait), the random
/// stream, how many steps, how, and what to record. `G` is the kind of gait: a single-support
/// [`Gait`] ([`crate::walk::walk`]) or a two-domain one ([`crate::two_domain::TwoDomainWalkSpec`]).
#[derive(Debug)]
pub struct WalkSpec<'a, G = Gait> {
    /// The designed gait (its model, fixed point and mean motion).
    pub gait: &'a G,
    /// The variability model (versions 1–3); `None`: the periodic gait, no draws.
    pub variability: Option<&'a VariabilityModel>,
    /// Study seed.
    pub seed: u64,
    /// Index of the walk's random stream ([`study_stream`] in a study).
    pub walk_index: u64,
    /// Steps to take at most.
    pub steps: usize,
    /// How the walk is simulated.
    pub settings: WalkSettings,
    /// Keep each completed step's trajectory ([`WalkResult::trajectories`]).
    pub record_trajectories: bool,
}

// By hand: the derive would ask `G: Copy`, and the spec only borrows its gait.
impl<G> Clone for WalkSpec<'_, G> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<G> Copy for WalkSpec<'_, G> {}

impl<'a, G> WalkSpec<'a, G> {
    /// The result of this walk: its record, each domain's draws and the kept trajectories,
    /// labelled with the spec's version, seed and stream.
    pub fn result(
        &self,
        record: WalkRecord,
        draws: Vec<StepDraw>,
        double_support_draws: Vec<StepDraw>,
        trajectories: Vec<StepTrajectory>,
    ) -> WalkResult {
        WalkResult {
            version: self.variability.map(|m| m.version),
            seed: self.seed,
            walk_index: self.walk_index,
            record,
            draws,
            double_support_draws,
            trajectories,
        }
    }

    /// `steps` steps of `gait` with `variability`, at seed 0, stream 0, default settings, no
    /// trajectories.
    pub fn new(gait: &'a G, variability: Option<&'a VariabilityModel>, steps: usize) -> Self {
        WalkSpec {
            gait,
            variability,
            seed: 0,
            walk_index: 0,
            steps,
            settings: WalkSettings::default(),
            record_trajectories: false,
        }
    }

    /// On random stream (`seed`, `walk_index`).
    pub fn stream(mut self, seed: u64, walk_index: u64) -> Self {
        self.seed = seed;
        self.walk_index = walk_index;
        self
    }

    /// With `settings`.
    pub fn settings(mut self, settings: WalkSettings) -> Self {
        self.settings = settings;
        self
    }

    /// Recording each completed step's trajectory.
    pub fn recorded(mut self) -> Self {
        self.record_trajectories = true;
        self
    }
}

/// A simulated walk: its steps, outcome, every step's draw and, if asked, its trajectories.
#[derive(Clone, Debug, Serialize)]
pub struct WalkResult {
    /// Version (1, 2, 3); `None` for the periodic gait.
    pub version: Option<crate::Version>,
    /// Study seed.
    pub seed: u64,
    /// Index of the walk's random stream.
    pub walk_index: u64,
    /// Steps and outcome.
    #[serde(flatten)]
    pub record: WalkRecord,
    /// The draw of each attempted step (one more than completed steps when it fell; empty for
    /// the periodic gait).
    pub draws: Vec<StepDraw>,
    /// The draw of each attempted double support, for a walk with a finite double support
    /// ([`crate::two_domain`]); empty otherwise (and then left out of records).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub double_support_draws: Vec<StepDraw>,
    /// Each completed step's trajectory, when [`WalkSpec::record_trajectories`].
    #[serde(skip)]
    pub trajectories: Vec<StepTrajectory>,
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
    /// Integrate on the controller's reference path
    /// ([`biped_control::hzd::controller::Controller::on_reference_path`]): `q̈ = D⁻¹(B u − C q̇ −
    /// G)` with the Cholesky factor, instead of its joint solve (default: off; tests compare the
    /// two, docs/benchmarks.md).
    pub reference_path: bool,
}

impl WalkSettings {
    /// The settings the periodic gait walks with in the program's commands: the integration
    /// tolerance and the step-duration limit of these, the rest at their defaults (the
    /// periodic gait is the reference walk, with contact checks and the default feedback,
    /// whatever the versions are run with).
    pub fn for_periodic_gait(&self) -> WalkSettings {
        WalkSettings {
            tolerance: self.tolerance,
            step_duration_multiple: self.step_duration_multiple,
            ..WalkSettings::default()
        }
    }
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

/// A kind of gait that walks a [`WalkSpec`] of itself: [`Gait`] by [`crate::walk::walk`], a
/// two-domain gait by [`crate::two_domain::walk_two_domain`]; both through the one walk loop
/// ([`crate::walk_loop::walk_steps`]). Procedures that only walk (the λ tuning) take either.
pub trait Walkable: Sized {
    /// Simulate `spec`.
    fn walk(spec: &WalkSpec<'_, Self>) -> WalkResult;
}
