//! Walks of the single-support gait: the periodic gait, or versions 1, 2, 3 (Table I) with a
//! new draw at the entry of every step, through the one walk loop ([`crate::walk_loop`]).

use crate::generator::{Generator, StartDifference, StepDraw, StepMotion};
pub use crate::spec::{
    MAX_SIMULATIONS, WalkResult, WalkSettings, WalkSpec, Walkable, study_stream,
};
use crate::walk_loop::{StepMeasures, walk_steps};
use biped_control::human::gait::Gait;
use biped_control::human::walk::{StepRecord, WalkRecord, walk_options_with};
use biped_control::hzd::controller::{Actuators, Controller, SingularDecoupling};
use biped_control::hzd::motion::{CommandedMotion, MeanMotion};
use biped_control::hzd::phase::Phase;
use biped_hybrid::{ClosedLoop, OneDomain, SingleSupport, Walker, WalkingDomain, WalkingStep};
use biped_model::{HumanModel, Model};
use nalgebra::{SVector, Vector2};

/// The start-of-step difference of state (q⁺, q̇⁺) against the mean motion.
pub fn start_difference<M: Model<6, 8>>(
    model: &M,
    gait: &Gait,
    mean: &MeanMotion<5, 6>,
    q: &SVector<f64, 6>,
    dq: &SVector<f64, 6>,
) -> StartDifference {
    start_difference_on(model, &gait.phase(), mean, q, dq)
}

/// [`start_difference`] on phase `phase` (a two-domain gait's single support, entered at
/// lift-off).
pub fn start_difference_on<M: Model<6, 8>>(
    model: &M,
    phase: &Phase<6>,
    mean: &MeanMotion<5, 6>,
    q: &SVector<f64, 6>,
    dq: &SVector<f64, 6>,
) -> StartDifference {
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
        phase_rate: ds,
    }
}

impl Walkable for Gait {
    fn walk(spec: &WalkSpec<'_, Self>) -> WalkResult {
        walk(spec)
    }
}

/// Simulate the walk `spec` asks for (docs/reproduction.md): the periodic gait's controller,
/// or with variability a new draw of the commanded motion at the start of every step.
pub fn walk(spec: &WalkSpec<'_>) -> WalkResult {
    let (gait, settings) = (spec.gait, &spec.settings);
    let mut opts = walk_options_with(gait, settings.tolerance, settings.step_duration_multiple);
    opts.check_ground_reaction = settings.contact_checks;
    opts.check_impact = settings.contact_checks;
    opts.integrator.method = settings.method;
    let (q0, dq0) = gait.fixed_point();
    let human = gait.model();
    let mean = MeanMotion::new(gait.motion());
    let measures = SingleSupportSteps(gait);
    let steps = spec.steps;
    match spec.variability {
        None => {
            let cycle = OneDomain(SingleSupport::new(
                human,
                controller(gait, settings, mean),
                opts,
            ));
            let mut walker = Walker::new(human, cycle, q0, dq0, WalkingDomain::SingleSupport, opts);
            let (record, trajectories) =
                walk_steps(&mut walker, &measures, steps, spec.record_trajectories);
            spec.result(record, Vec::new(), Vec::new(), trajectories)
        }
        Some(model) => {
            let t_star = gait.step_period();
            let generator = Generator::new(model, t_star, spec.seed, spec.walk_index);
            // The step's draw comes at its entry ([`DrawingStep`]); none before.
            let motion = StepMotion::new(mean, StepDraw::NONE, t_star).on_clock(model.clock);
            let drawing = DrawingStep {
                controller: controller(gait, settings, motion),
                generator,
                draws: Vec::new(),
            };
            let cycle = OneDomain(SingleSupport::new(human, drawing, opts));
            let mut walker = Walker::new(human, cycle, q0, dq0, WalkingDomain::SingleSupport, opts);
            let (record, trajectories) =
                walk_steps(&mut walker, &measures, steps, spec.record_trajectories);
            let draws = std::mem::take(&mut walker.cycle.0.closed_loop.draws);
            spec.result(record, draws, Vec::new(), trajectories)
        }
    }
}

/// Walk the periodic gait `steps` steps at the default settings ([`WalkSettings::default`]:
/// the options of [`biped_control::human::walk::walk_options`], the designed controller).
pub fn walk_periodic(gait: &Gait, steps: usize) -> WalkRecord {
    walk(&WalkSpec::new(gait, None, steps)).record
}

/// How a single-support gait's walks measure their steps: phases and energy margins on the
/// gait, the step length between the contacts at touchdown.
pub struct SingleSupportSteps<'g>(pub &'g Gait);

impl StepMeasures for SingleSupportSteps<'_> {
    fn energy_margin(&self, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) -> f64 {
        self.0.energy_margin_at(q, dq).unwrap_or(f64::NAN)
    }

    fn record(
        &self,
        q0: &SVector<f64, 6>,
        step: &WalkingStep<6, 8>,
        energy_margin: f64,
    ) -> StepRecord {
        let touchdown = &step.touchdown;
        let duration = step.duration();
        StepRecord {
            duration,
            length: touchdown.length,
            speed: (touchdown.contact_travel + touchdown.length) / duration,
            s_plus: self.0.s_of(q0),
            s_minus: self.0.s_of(&step.q_minus),
            energy_margin,
        }
    }
}

/// The single-support controller of a variable walk, drawing each step's terms where the step
/// is entered (its post-impact state), from the walk's one random stream.
pub struct DrawingStep<'g, 'v> {
    /// The controller (its motion's draw is the current step's).
    pub controller: Controller<'g, HumanModel, StepMotion, 6, 8, 5, 5>,
    /// The walk's random stream.
    pub generator: Generator<'v>,
    /// Every draw, in order (one more than completed steps when the walk fell).
    pub draws: Vec<StepDraw>,
}

impl ClosedLoop<6> for DrawingStep<'_, '_> {
    type Error = SingularDecoupling;
    fn acceleration(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 6>, SingularDecoupling> {
        self.controller.acceleration(q, dq)
    }
    fn acceleration_at(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 6>, SingularDecoupling> {
        self.controller.acceleration_at(t, q, dq)
    }
    fn next_breakpoint(&self, q: &SVector<f64, 6>) -> Option<f64> {
        self.controller.next_breakpoint(q)
    }
    fn breakpoint_phase_at(&self, q: &SVector<f64, 6>, hip: &Vector2<f64>) -> f64 {
        self.controller.breakpoint_phase_at(q, hip)
    }
    fn start_segment(&mut self, q: Option<&SVector<f64, 6>>) {
        self.controller.start_segment(q)
    }
    fn enter(&mut self, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) {
        let c = &self.controller;
        let diff = start_difference_on(c.model, &c.phase, &c.motion.mean, q, dq);
        let draw = self.generator.draw(&diff);
        self.controller.motion.draw = draw;
        self.draws.push(draw);
    }
}

/// The controller of `motion` on `gait`'s model, as `settings` say.
pub fn controller<'g, C: CommandedMotion<5>>(
    gait: &'g Gait,
    settings: &WalkSettings,
    motion: C,
) -> Controller<'g, HumanModel, C, 6, 8, 5, 5> {
    let c = Controller::new(
        gait.model(),
        motion,
        gait.phase(),
        Actuators::human6(),
        settings.feedback,
    );
    if settings.reference_path {
        c.on_reference_path()
    } else {
        c
    }
}
