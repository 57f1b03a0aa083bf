//! Walks of the two-domain gait (docs/double-support.md, "Variability"): the periodic gait,
//! or versions 1, 2, 3 with a new draw at the entry of every domain, through the one walk loop
//! ([`crate::walk_loop`]).
//!
//! * **Double support**, entered at heel strike: its joint outputs (the stance and swing knees
//!   and the swing ankle) get the Fourier terms of the same joints of the variability model, on
//!   τ = (σ − σ⁺) T_DS*, with the same invariance blend from the post-impact state; versions 2
//!   and 3 add the correction polynomial, joined to the designed curve at lift-off (σ_c = 1).
//!   The hip-velocity output gets no variability.
//! * **Single support**, entered at lift-off: the draw of today's walks from the lift-off state
//!   (Fourier terms on τ = (s − s⁺) T_SS*, the correction polynomial for versions 2 and 3),
//!   plus a term that matches the commanded acceleration to the double support's at lift-off
//!   ([`LiftOffMatch`]), so that the torques and the stance foot's force are continuous there.
//!
//! Both draws come from one random stream per walk ([`Generator`]), so a walk replays alone
//! and does not depend on threads. Each commanded function starts on the state it is drawn
//! from, as far as the version's blend asks, so it is continuous with the motion at heel strike
//! and at lift-off.

mod double_support_terms;
mod lift_off;

pub use double_support_terms::{
    DOUBLE_SUPPORT_CORRECTION_END, DOUBLE_SUPPORT_MODEL_JOINTS, DoubleSupportTerms,
    DrawingDoubleSupport, VariableDoubleSupport,
};
pub use lift_off::{
    DrawingSingleSupport, LIFT_OFF_MATCH_MIN_SPAN, LiftOffMatch, LiftOffMotion,
    VariableSingleSupport, designed_lift_off_gap,
};

use crate::generator::{Generator, StepDraw, StepMotion};
use crate::model::{Clock, VariabilityModel};
use crate::walk::{WalkResult, WalkSettings, WalkSpec, Walkable};
use crate::walk_loop::{StepMeasures, walk_steps};
use biped_control::human::two_domain::TwoDomainGait;
use biped_control::human::walk::{HIP_HEIGHT_FRACTION, StepRecord};
use biped_control::hzd::controller::{Actuators, Controller};
use biped_control::hzd::motion::MeanMotion;
use biped_control::hzd::phase::Phase;
use biped_hybrid::{
    DEFAULT_MAX_PROGRESS, StepOptions, TwoDomainCycle, Walker, WalkingDomain, WalkingStep,
};
use biped_model::{HumanModel, Model};
use nalgebra::SVector;
use std::cell::{Cell, RefCell};

/// One walk with a finite double support: a [`WalkSpec`] of a two-domain gait (the reference
/// path of its settings does not apply: single support uses the controller's joint solve; the
/// recorded trajectories carry both feet's ground reactions).
pub type TwoDomainWalkSpec<'a> = WalkSpec<'a, TwoDomainGait>;

/// The step options of a two-domain gait's walks: the tolerance, the hip-height limit (a
/// fraction of the periodic step's lowest hip, as for single-support gaits) and the step's
/// duration limit of `settings`, the contact checks as they say.
pub fn two_domain_options(gait: &TwoDomainGait, settings: &WalkSettings) -> StepOptions {
    let mut opts = StepOptions::default();
    opts.integrator.rtol = settings.tolerance;
    opts.integrator.atol = settings.tolerance;
    opts.integrator.method = settings.method;
    opts.check_ground_reaction = settings.contact_checks;
    opts.check_impact = settings.contact_checks;
    let model = &gait.model;
    let relabel = model.relabel_matrix();
    // The limit is a fraction of the hip's height at the heel strike, q⁺ and q⁻ = R q⁺, as for
    // single-support gaits (there the lowest of the step). Here the hip sits 0.4–0.6 % lower in
    // mid double support, far above the limit.
    let h_min = model
        .hip(&gait.q_plus)
        .y
        .min(model.hip(&(relabel * gait.q_plus)).y);
    opts.min_hip_height = HIP_HEIGHT_FRACTION * h_min;
    opts.max_duration = settings.step_duration_multiple * gait.step_period;
    opts
}

/// Whether `model` can drive two-domain walks: its Fourier terms must run on the phase
/// ([`Clock::Phase`]); the time clock is built for single support only (docs/variability.md,
/// "Clock"), and an error names the field rather than walking on another clock.
pub fn check_clock(model: &VariabilityModel) -> Result<(), crate::ModelError> {
    if model.clock == Clock::Phase {
        return Ok(());
    }
    Err(crate::ModelError::OutOfRange {
        field: "clock".into(),
        value: 1.0,
        allowed: "\"phase\" in a walk with double support (the time clock is single-support only)",
    })
}

/// Simulate the walk `spec` asks for: the periodic two-domain gait, or with variability a new
/// draw at the entry of every domain (this module's doc). A step's phases `s_plus`, `s_minus`
/// are single support's at lift-off and at touchdown; its energy margin is not defined for a
/// two-domain gait (NaN, left out of records). The variability model's Fourier terms run on the
/// phase whatever its `clock` says: callers refuse a time-clock model first with
/// [`check_clock`] (the study and `Preset::two_domain_model` do).
pub fn walk_two_domain(spec: &TwoDomainWalkSpec<'_>) -> WalkResult {
    let gait = spec.gait;
    let opts = two_domain_options(gait, &spec.settings);
    let measures = TwoDomainSteps::new(gait);
    let (q0, dq0, start) = (gait.q_plus, gait.dq_plus, WalkingDomain::DoubleSupport);
    match spec.variability {
        None => {
            let mut walker = Walker::new(&gait.model, gait.cycle(opts), q0, dq0, start, opts);
            let (record, trajectories) =
                walk_steps(&mut walker, &measures, spec.steps, spec.record_trajectories);
            spec.result(record, Vec::new(), Vec::new(), trajectories)
        }
        Some(model) => {
            let t_single = gait.step_period - gait.double_support_duration;
            let generator =
                RefCell::new(Generator::new(model, t_single, spec.seed, spec.walk_index));
            let mean = MeanMotion::new(gait.single.motion);
            let handoff = Cell::new(None);
            let no_terms = DoubleSupportTerms::none(gait.double_support_duration);
            let double = DrawingDoubleSupport::new(
                gait.double_controller().with_terms(no_terms),
                &generator,
            )
            .handing_off_to(&handoff);
            // The single support's draw comes at its entry (lift-off); none before.
            let single = DrawingSingleSupport::new(
                Controller::new(
                    &gait.model,
                    LiftOffMotion {
                        step: StepMotion::new(mean, StepDraw::NONE, t_single),
                        matching: LiftOffMatch::NONE,
                    },
                    measures.phase,
                    Actuators::human6(),
                    spec.settings.feedback,
                ),
                &generator,
            )
            .after_double_support(
                gait.double_controller().with_terms(no_terms),
                &handoff,
                designed_lift_off_gap(gait, &opts),
            );
            let cycle =
                TwoDomainCycle::new(&gait.model, double, single, opts, DEFAULT_MAX_PROGRESS);
            let mut walker = Walker::new(&gait.model, cycle, q0, dq0, start, opts);
            let (record, trajectories) =
                walk_steps(&mut walker, &measures, spec.steps, spec.record_trajectories);
            let ds_draws = walker.cycle.double_support().closed_loop.draws.clone();
            let ss_draws = walker.cycle.single_support().closed_loop.draws.clone();
            spec.result(record, ss_draws, ds_draws, trajectories)
        }
    }
}

impl Walkable for TwoDomainGait {
    fn walk(spec: &WalkSpec<'_, Self>) -> WalkResult {
        walk_two_domain(spec)
    }
}

/// How a two-domain gait's walks measure their steps: single support's phases at lift-off
/// and at touchdown, the progression over the whole cycle, no energy margin.
pub struct TwoDomainSteps<'g> {
    model: &'g HumanModel,
    /// Single support's phase.
    phase: Phase<6>,
}

impl<'g> TwoDomainSteps<'g> {
    /// The measures of `gait`'s steps.
    pub fn new(gait: &'g TwoDomainGait) -> Self {
        TwoDomainSteps {
            model: &gait.model,
            phase: gait.single.phase(),
        }
    }
}

impl StepMeasures for TwoDomainSteps<'_> {
    fn energy_margin(&self, _q: &SVector<f64, 6>, _dq: &SVector<f64, 6>) -> f64 {
        f64::NAN
    }

    fn record(
        &self,
        q0: &SVector<f64, 6>,
        step: &WalkingStep<6, 8>,
        energy_margin: f64,
    ) -> StepRecord {
        let (phase, model) = (&self.phase, self.model);
        let entry = step.lift_off.map_or(*q0, |(q_lo, _)| q_lo);
        StepRecord {
            duration: step.duration(),
            length: step.advance,
            speed: step.speed(),
            s_plus: phase.s_of_theta(phase.variable.theta(model, &entry)),
            s_minus: phase.s_of_theta(phase.variable.theta(model, &step.q_minus)),
            energy_margin,
        }
    }
}
