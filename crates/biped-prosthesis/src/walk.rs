//! Walks with a device on one leg, through the one walker and walk loop (docs/prosthesis.md,
//! "Walking with a device"): the same gait, variability streams and records as an intact walk
//! ([`biped_variability::walk()`]), the human's closed loop wrapped in a [`ProstheticLoop`].

use crate::closed_loop::{DeviceStep, Execution, ExecutionError, ProstheticLoop};
use crate::controller::DeviceController;
use crate::core::DeviceCore;
use crate::double_support::ProstheticDoubleSupport;
use crate::limits::DeviceLimits;
use crate::observation::LegRole;
use biped_control::human::walk::WalkOutcome;
use biped_control::hzd::controller::{Actuators, Controller};
use biped_control::hzd::motion::MeanMotion;
use biped_hybrid::integrator::Method;
use biped_hybrid::{DEFAULT_MAX_PROGRESS, TwoDomainCycle};
use biped_hybrid::{OneDomain, SingleSupport, Walker, WalkingDomain};
use biped_variability::WalkSpec;
use biped_variability::generator::{Generator, StepDraw, StepMotion};
use biped_variability::two_domain::{
    DoubleSupportTerms, DrawingDoubleSupport, DrawingSingleSupport, LiftOffMatch, LiftOffMotion,
    TwoDomainSteps, TwoDomainWalkSpec, designed_lift_off_gap, two_domain_options,
};
use biped_variability::walk::{DrawingStep, SingleSupportSteps, WalkResult, controller};
use biped_variability::walk_loop::walk_steps;
use serde::Serialize;
use std::cell::RefCell;

/// The Runge–Kutta pair of a sampled device's walks (at the walks' tolerance).
pub const SAMPLED_METHOD: Method = Method::DormandPrince54;

/// The device of a walk: its controller, how it runs, its ratings and its leg.
#[derive(Clone, Copy, Debug)]
pub struct Device<'a, K> {
    /// The controller.
    pub controller: &'a K,
    /// Sampled (the default, 200 Hz) or continuous.
    pub execution: Execution,
    /// The ratings the torque is clipped to and reported against.
    pub limits: DeviceLimits,
    /// The prosthetic leg's role in the first step (the walk starts just after a heel strike:
    /// `Stance`, the prosthetic foot just landed).
    pub first_role: LegRole,
    /// Whether the records measure the stance foot's ground reaction at every sample (its
    /// first peak per step, [`DeviceStep::stance_grf_first_peak_bw`]): one more evaluation of
    /// the dynamics a sample when the controller does not read the load itself.
    pub measure_ground_reaction: bool,
}

impl<'a, K: DeviceController> Device<'a, K> {
    /// `controller` sampled at [`crate::DEFAULT_RATE_HZ`], without latency, within the OSL's
    /// ratings, in stance in the first step.
    pub fn new(controller: &'a K) -> Self {
        Device {
            controller,
            execution: Execution::Sampled {
                rate_hz: crate::DEFAULT_RATE_HZ,
                latency: 0,
            },
            limits: DeviceLimits::OSL,
            first_role: LegRole::Stance,
            measure_ground_reaction: false,
        }
    }
}

impl<K: DeviceController + Clone> Device<'_, K> {
    /// The device's side of a walk on `model`.
    fn core<'m>(
        &self,
        model: &'m biped_model::HumanModel,
    ) -> Result<DeviceCore<'m, K>, ExecutionError> {
        Ok(DeviceCore::new(
            model,
            self.controller.clone(),
            self.first_role,
            self.execution,
            self.limits,
        )?
        .measuring_ground_reaction(self.measure_ground_reaction))
    }

    /// The walk `walk` with the device's records `steps`.
    fn finish(&self, walk: WalkResult, steps: Vec<DeviceStep>) -> DeviceWalk {
        DeviceWalk {
            walk,
            controller: self.controller.name().to_string(),
            execution: self.execution,
            limits: self.limits.name,
            device_steps: steps,
        }
    }
}

/// A walk with a device: the walk's record and draws as an intact walk's, and what the device
/// did in each completed step.
#[derive(Clone, Debug, Serialize)]
pub struct DeviceWalk {
    /// The walk (steps, outcome, draws).
    #[serde(flatten)]
    pub walk: WalkResult,
    /// The controller's name.
    pub controller: String,
    /// How it ran.
    pub execution: Execution,
    /// The ratings' name.
    pub limits: &'static str,
    /// Per step, the failed one last when the walk fell (sampled mode: read at the samples;
    /// continuous mode: the roles only).
    pub device_steps: Vec<DeviceStep>,
}

/// Walk `spec` (single support) with `device` on one leg.
pub fn walk<K: DeviceController + Clone>(
    spec: &WalkSpec<'_>,
    device: &Device<'_, K>,
) -> Result<DeviceWalk, ExecutionError> {
    let (gait, settings) = (spec.gait, &spec.settings);
    let mut opts = biped_control::human::walk::walk_options_with(
        gait,
        settings.tolerance,
        settings.step_duration_multiple,
    );
    opts.check_ground_reaction = settings.contact_checks;
    opts.check_impact = settings.contact_checks;
    opts.integrator.method = settings.method;
    if matches!(device.execution, Execution::Sampled { .. }) {
        // Restarted at every sample (5 ms at 200 Hz, against about 40 ms for an intact walk's
        // steps), the high order of DOP853 is wasted: one Dormand–Prince 5(4) step per sample
        // meets the same tolerance with fewer stages (docs/benchmarks.md, "A device in the loop").
        opts.integrator.method = SAMPLED_METHOD;
    }
    let (q0, dq0) = gait.fixed_point();
    let human = gait.model();
    let mean = MeanMotion::new(gait.motion());
    let measures = SingleSupportSteps(gait);
    let core = RefCell::new(device.core(human)?);
    let (walk, fell) = match spec.variability {
        None => {
            let cycle = OneDomain(SingleSupport::new(
                human,
                ProstheticLoop::new(human, controller(gait, settings, mean), &core),
                opts,
            ));
            let mut walker = Walker::new(human, cycle, q0, dq0, WalkingDomain::SingleSupport, opts);
            let (record, trajectories) =
                walk_steps(&mut walker, &measures, spec.steps, spec.record_trajectories);
            let fell = record.outcome != WalkOutcome::Completed;
            (
                spec.result(record, Vec::new(), Vec::new(), trajectories),
                fell,
            )
        }
        Some(model) => {
            let t_star = gait.step_period();
            let motion = StepMotion::new(mean, StepDraw::NONE, t_star).on_clock(model.clock);
            let drawing = DrawingStep {
                controller: controller(gait, settings, motion),
                generator: Generator::new(model, t_star, spec.seed, spec.walk_index),
                draws: Vec::new(),
            };
            let cycle = OneDomain(SingleSupport::new(
                human,
                ProstheticLoop::new(human, drawing, &core),
                opts,
            ));
            let mut walker = Walker::new(human, cycle, q0, dq0, WalkingDomain::SingleSupport, opts);
            let (record, trajectories) =
                walk_steps(&mut walker, &measures, spec.steps, spec.record_trajectories);
            let fell = record.outcome != WalkOutcome::Completed;
            let draws = std::mem::take(&mut walker.cycle.0.closed_loop.human.draws);
            (spec.result(record, draws, Vec::new(), trajectories), fell)
        }
    };
    Ok(device.finish(walk, core.into_inner().into_steps(fell)))
}

/// Walk `spec` (a two-domain gait: a finite double support) with `device` on one leg: the same
/// cycle, draws and records as [`biped_variability::two_domain::walk_two_domain`], each
/// domain's human loop wrapped in the device's ([`ProstheticDoubleSupport`], [`ProstheticLoop`])
/// on one [`DeviceCore`].
pub fn walk_two_domain<K: DeviceController + Clone>(
    spec: &TwoDomainWalkSpec<'_>,
    device: &Device<'_, K>,
) -> Result<DeviceWalk, ExecutionError> {
    let gait = spec.gait;
    let mut opts = two_domain_options(gait, &spec.settings);
    if matches!(device.execution, Execution::Sampled { .. }) && std::env::var("NOSM").is_err() {
        opts.integrator.method = SAMPLED_METHOD;
    }
    let model = &gait.model;
    let measures = TwoDomainSteps::new(gait);
    let (q0, dq0, start) = (gait.q_plus, gait.dq_plus, WalkingDomain::DoubleSupport);
    let core = RefCell::new(device.core(model)?);
    let (walk, fell) = match spec.variability {
        None => {
            let cycle = TwoDomainCycle::new(
                model,
                ProstheticDoubleSupport::new(model, gait.double_controller(), &core),
                ProstheticLoop::new(model, gait.single_controller(), &core),
                opts,
                DEFAULT_MAX_PROGRESS,
            );
            let mut walker = Walker::new(model, cycle, q0, dq0, start, opts);
            let (record, trajectories) =
                walk_steps(&mut walker, &measures, spec.steps, spec.record_trajectories);
            let fell = record.outcome != WalkOutcome::Completed;
            (
                spec.result(record, Vec::new(), Vec::new(), trajectories),
                fell,
            )
        }
        Some(variability) => {
            let t_single = gait.step_period - gait.double_support_duration;
            let generator = std::cell::RefCell::new(Generator::new(
                variability,
                t_single,
                spec.seed,
                spec.walk_index,
            ));
            let mean = MeanMotion::new(gait.single.motion);
            let handoff = std::cell::Cell::new(None);
            let no_terms = DoubleSupportTerms::none(gait.double_support_duration);
            let double = DrawingDoubleSupport::new(
                gait.double_controller().with_terms(no_terms),
                &generator,
            )
            .handing_off_to(&handoff);
            let single = DrawingSingleSupport::new(
                Controller::new(
                    model,
                    LiftOffMotion {
                        step: StepMotion::new(mean, StepDraw::NONE, t_single),
                        matching: LiftOffMatch::NONE,
                    },
                    gait.single.phase(),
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
            let cycle = TwoDomainCycle::new(
                model,
                ProstheticDoubleSupport::new(model, double, &core),
                ProstheticLoop::new(model, single, &core),
                opts,
                DEFAULT_MAX_PROGRESS,
            );
            let mut walker = Walker::new(model, cycle, q0, dq0, start, opts);
            let (record, trajectories) =
                walk_steps(&mut walker, &measures, spec.steps, spec.record_trajectories);
            let fell = record.outcome != WalkOutcome::Completed;
            let ds_draws = walker
                .cycle
                .double_support()
                .closed_loop
                .human
                .draws
                .clone();
            let ss_draws = walker
                .cycle
                .single_support()
                .closed_loop
                .human
                .draws
                .clone();
            (spec.result(record, ss_draws, ds_draws, trajectories), fell)
        }
    };
    Ok(device.finish(walk, core.into_inner().into_steps(fell)))
}
