//! Walks of versions 1, 2, 3 with a finite double support (docs/double-support.md,
//! "Variability"): the two-domain gait with a new draw at the entry of every domain.
//!
//! * **Double support**, entered at heel strike: its joint outputs (the stance and swing knees
//!   and the swing ankle) get the Fourier terms of the same joints of the variability model, on
//!   τ = (σ − σ⁺) T_DS*, with the same invariance blend from the post-impact state; versions 2
//!   and 3 add the correction polynomial, joined to the designed curve at lift-off (σ_c = 1).
//!   The hip-velocity output gets no variability.
//! * **Single support**, entered at lift-off: the draw of today's walks from the lift-off state
//!   (Fourier terms on τ = (s − s⁺) T_SS*, the correction polynomial for versions 2 and 3).
//!
//! Both draws come from one random stream per walk ([`Generator`]), so a walk replays alone
//! and does not depend on threads. Each commanded function starts on the state it is drawn
//! from, as far as the version's blend asks, so it is continuous with the motion at heel strike
//! and at lift-off.

use crate::generator::{Correction, Fourier, Generator, StartDifference, StepDraw, StepMotion};
use crate::walk::{WalkResult, WalkSettings, WalkSpec, start_difference_on};
use biped_control::human::design::double_support::{DS_COEFFS, DS_JOINTS};
use biped_control::human::two_domain::DoubleSupportGait;
use biped_control::human::walk::{
    FallDirection, HIP_HEIGHT_FRACTION, StepRecord, StepTrajectory, WalkOutcome, WalkRecord,
};
use biped_control::hzd::controller::{Actuators, Controller, SingularDecoupling};
use biped_control::hzd::double_support::{CurveTerms, DoubleSupportController, DoubleSupportError};
use biped_control::hzd::motion::MeanMotion;
use biped_control::hzd::phase::Phase;
use biped_hybrid::ClosedLoop;
use biped_hybrid::double_support::{ConstrainedLoop, DEFAULT_MAX_PROGRESS};
use biped_hybrid::integrator::DenseStep;
use biped_hybrid::step::{StepOptions, WalkingDomain, split};
use biped_hybrid::walking::{Walking, WalkingStep, walking_step};
use biped_model::{Human6, Model};
use nalgebra::{SVector, Vector2};
use std::cell::RefCell;

/// The variability model's joints (hip, stance knee, swing knee, stance ankle, swing ankle) that
/// the double support's outputs are, in the order of [`DS_JOINTS`] (q3, q4, q6).
pub const DOUBLE_SUPPORT_MODEL_JOINTS: [usize; 3] = [1, 2, 4];
/// Where a double support's correction polynomial joins the designed curve: lift-off.
pub const DOUBLE_SUPPORT_CORRECTION_END: f64 = 1.0;

/// One walk with a finite double support: a [`WalkSpec`] of a two-domain gait (the reference
/// path of its settings does not apply: single support uses the controller's joint solve; the
/// recorded trajectories carry both feet's ground reactions).
pub type TwoDomainWalkSpec<'a> = WalkSpec<'a, DoubleSupportGait>;

/// A double support's variability terms: the Fourier terms and corrections of its three joint
/// outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleSupportTerms {
    /// σ at heel strike.
    pub sigma_plus: f64,
    /// The nominal double support's duration T_DS* \[s\].
    pub t_star: f64,
    /// Fourier terms, in the order of [`DS_JOINTS`].
    pub fourier: [Fourier; 3],
    /// Corrections, likewise.
    pub correction: [Correction; 3],
}

impl DoubleSupportTerms {
    /// No terms (before the first draw).
    pub fn none(t_star: f64) -> Self {
        DoubleSupportTerms {
            sigma_plus: 0.0,
            t_star,
            fourier: [Fourier::ZERO; 3],
            correction: [Correction::ZERO; 3],
        }
    }

    /// The double support's part of a draw on the variability model's five joints.
    pub fn of(draw: &StepDraw, t_star: f64) -> Self {
        let pick = DOUBLE_SUPPORT_MODEL_JOINTS;
        DoubleSupportTerms {
            sigma_plus: draw.s_plus,
            t_star,
            fourier: pick.map(|j| draw.fourier[j]),
            correction: pick.map(|j| draw.correction[j]),
        }
    }
}

impl CurveTerms<3> for DoubleSupportTerms {
    fn eval(&self, sigma: f64) -> (SVector<f64, 3>, SVector<f64, 3>, SVector<f64, 3>) {
        let (mut v, mut d, mut dd) = (SVector::zeros(), SVector::zeros(), SVector::zeros());
        for i in 0..3 {
            let (fv, fd, fdd) = self.fourier[i].eval(sigma, self.sigma_plus, self.t_star);
            let (cv, cd, cdd) = self.correction[i].eval(sigma);
            v[i] = fv + cv;
            d[i] = fd + cd;
            dd[i] = fdd + cdd;
        }
        (v, d, dd)
    }
}

/// The double support's controller with variability terms.
pub type VariableDoubleSupport<'m> =
    DoubleSupportController<'m, Human6, 3, DS_COEFFS, DoubleSupportTerms>;

/// Double support's closed loop drawing its terms at every heel strike.
pub struct DrawingDoubleSupport<'m, 'r, 'v> {
    /// The controller (its terms are this double support's draw).
    pub controller: VariableDoubleSupport<'m>,
    generator: &'r RefCell<Generator<'v>>,
    /// Every draw, in order.
    pub draws: Vec<StepDraw>,
}

impl<'m, 'r, 'v> DrawingDoubleSupport<'m, 'r, 'v> {
    /// The closed loop of `controller` drawing from `generator`.
    pub fn new(
        controller: VariableDoubleSupport<'m>,
        generator: &'r RefCell<Generator<'v>>,
    ) -> Self {
        DrawingDoubleSupport {
            controller,
            generator,
            draws: Vec::new(),
        }
    }

    /// The difference of (q, q̇) from the designed curves at σ⁺, on the model's five joints
    /// (zero on the hip and the stance ankle, which are not outputs here).
    fn start_difference(&self, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) -> StartDifference {
        let model = self.controller.model();
        let motion = &self.controller.motion;
        let (hip, jh, _) = model.hip_kinematics(q, dq);
        let sigma = motion.sigma(hip.x);
        let sigma_dot = (jh * dq).x / (motion.theta_end - motion.theta_start);
        // A double support that starts moving backwards fails at once; keep this finite.
        let sigma_dot = if sigma_dot.abs() > 1e-9 {
            sigma_dot
        } else {
            1e-9
        };
        let (h, dh, _) = motion.curves.eval_polynomial(sigma);
        let (mut position, mut velocity) = (SVector::zeros(), SVector::zeros());
        for (i, &j) in DOUBLE_SUPPORT_MODEL_JOINTS.iter().enumerate() {
            let k = DS_JOINTS[i];
            position[j] = q[k] - h[i];
            velocity[j] = dq[k] / sigma_dot - dh[i];
        }
        StartDifference {
            s_plus: sigma,
            position,
            velocity,
        }
    }
}

impl ConstrainedLoop<6> for DrawingDoubleSupport<'_, '_, '_> {
    type Error = DoubleSupportError;
    fn acceleration(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 6>, DoubleSupportError> {
        ConstrainedLoop::acceleration(&self.controller, q, dq)
    }
    fn trailing_force(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        qdd: &SVector<f64, 6>,
    ) -> Result<Vector2<f64>, DoubleSupportError> {
        ConstrainedLoop::trailing_force(&self.controller, q, dq, qdd)
    }
    fn progress(&self, q: &SVector<f64, 6>) -> f64 {
        ConstrainedLoop::progress(&self.controller, q)
    }
    fn enter(&mut self, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) {
        let diff = self.start_difference(q, dq);
        let t_star = self.controller.terms.t_star;
        let draw =
            self.generator
                .borrow_mut()
                .draw_on(&diff, t_star, DOUBLE_SUPPORT_CORRECTION_END, true);
        self.controller.terms = DoubleSupportTerms::of(&draw, t_star);
        self.draws.push(draw);
    }
}

/// The single support's controller with a step's draw.
pub type VariableSingleSupport<'m> = Controller<'m, Human6, StepMotion, 6, 8, 5, 5>;

/// Single support's closed loop drawing its terms where it is entered (lift-off, or a heel
/// strike that lifted the trailing foot).
pub struct DrawingSingleSupport<'m, 'r, 'v> {
    /// The controller (its motion's draw is this single support's).
    pub controller: VariableSingleSupport<'m>,
    generator: &'r RefCell<Generator<'v>>,
    /// Every draw, in order.
    pub draws: Vec<StepDraw>,
}

impl ClosedLoop<6> for DrawingSingleSupport<'_, '_, '_> {
    type Error = SingularDecoupling;
    fn acceleration(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 6>, SingularDecoupling> {
        self.controller.acceleration(q, dq)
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
        let draw = self.generator.borrow_mut().draw(&diff);
        self.controller.motion.draw = draw;
        self.draws.push(draw);
    }
}

/// The step options of a two-domain gait's walks: the tolerance, the hip-height limit (a
/// fraction of the periodic step's lowest hip, as for single-support gaits) and the step's
/// duration limit of `settings`, the contact checks as they say.
pub fn two_domain_options(gait: &DoubleSupportGait, settings: &WalkSettings) -> StepOptions {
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

/// Simulate the walk `spec` asks for: the periodic two-domain gait, or with variability a new
/// draw at the entry of every domain (this module's doc). A step's phases `s_plus`, `s_minus`
/// are single support's at lift-off and at touchdown; its energy margin is not defined for a
/// two-domain gait (NaN, left out of records).
pub fn walk_two_domain(spec: &TwoDomainWalkSpec<'_>) -> WalkResult {
    let gait = spec.gait;
    let opts = two_domain_options(gait, &spec.settings);
    let phase = gait.single.phase();
    match spec.variability {
        None => {
            let mut cycle = gait.cycle(opts);
            let (record, trajectories) = run(&mut cycle, gait, &phase, spec, &opts);
            result(spec, record, Vec::new(), Vec::new(), trajectories)
        }
        Some(model) => {
            let t_single = gait.step_period - gait.double_support_duration;
            let generator =
                RefCell::new(Generator::new(model, t_single, spec.seed, spec.walk_index));
            let mean = MeanMotion::new(gait.single.motion);
            let double = DrawingDoubleSupport::new(
                gait.double_controller()
                    .with_terms(DoubleSupportTerms::none(gait.double_support_duration)),
                &generator,
            );
            // The single support's draw comes at its entry (lift-off); none before.
            let single = DrawingSingleSupport {
                controller: Controller::new(
                    &gait.model,
                    StepMotion::new(mean, StepDraw::NONE, t_single),
                    phase,
                    Actuators::human6(),
                    spec.settings.feedback,
                ),
                generator: &generator,
                draws: Vec::new(),
            };
            let mut cycle = Walking::new(&gait.model, double, single, opts, DEFAULT_MAX_PROGRESS);
            let (record, trajectories) = run(&mut cycle, gait, &phase, spec, &opts);
            let ds_draws = cycle.double_support().closed_loop.draws.clone();
            let ss_draws = cycle.single_support().closed_loop.draws.clone();
            result(spec, record, ss_draws, ds_draws, trajectories)
        }
    }
}

fn result(
    spec: &TwoDomainWalkSpec<'_>,
    record: WalkRecord,
    draws: Vec<StepDraw>,
    double_support_draws: Vec<StepDraw>,
    trajectories: Vec<StepTrajectory>,
) -> WalkResult {
    WalkResult {
        version: spec.variability.map(|m| m.version),
        seed: spec.seed,
        walk_index: spec.walk_index,
        record,
        draws,
        double_support_draws,
        trajectories,
    }
}

/// The walk loop: each step starts where the last ended, in the domain its heel strike leads
/// to, integrating with the last step's first step size; each completed step's trajectory kept
/// when `spec` asks.
fn run<Ld: ConstrainedLoop<6>, Ls: ClosedLoop<6>>(
    cycle: &mut Walking<'_, Human6, Ld, Ls, 6, 8>,
    gait: &DoubleSupportGait,
    phase: &Phase<6>,
    spec: &TwoDomainWalkSpec<'_>,
    opts: &StepOptions,
) -> (WalkRecord, Vec<StepTrajectory>) {
    let model = &gait.model;
    let mut opts = *opts;
    let (mut q, mut dq) = (gait.q_plus, gait.dq_plus);
    let mut start = WalkingDomain::DoubleSupport;
    let mut done = Vec::new();
    let mut trajectories = Vec::new();
    let mut dense: Vec<(WalkingDomain, DenseStep<12>)> = Vec::new();
    for index in 0..spec.steps {
        dense.clear();
        let stepped = if spec.record_trajectories {
            let mut observe = |label: WalkingDomain, d: &DenseStep<12>| dense.push((label, *d));
            walking_step::<_, _, _, 6, 8, 12>(cycle, start, &q, &dq, &opts, Some(&mut observe))
        } else {
            walking_step::<_, _, _, 6, 8, 12>(cycle, start, &q, &dq, &opts, None)
        };
        match stepped {
            Ok(step) => {
                if spec.record_trajectories {
                    trajectories.push(trajectory(cycle, model, &dense, &step));
                }
                let entry = step.lift_off.map_or(q, |(q_lo, _)| q_lo);
                done.push(StepRecord {
                    duration: step.duration(),
                    length: step.advance,
                    speed: step.speed(),
                    s_plus: phase.s_of_theta(phase.variable.theta(model, &entry)),
                    s_minus: phase.s_of_theta(phase.variable.theta(model, &step.q_minus)),
                    energy_margin: f64::NAN,
                });
                (q, dq) = step.next_state();
                start = step.next_domain();
                if step.first_step_size > 0.0 {
                    opts.integrator.h_initial = Some(step.first_step_size);
                }
            }
            Err(failure) => {
                let outcome = WalkOutcome::Fell {
                    step: index,
                    time: failure.time().unwrap_or(f64::NAN),
                    direction: FallDirection::of(failure.kind()),
                    failure: failure.kind(),
                    reason: failure.to_string(),
                    energy_margin: f64::NAN,
                };
                let record = WalkRecord {
                    steps: done,
                    outcome,
                };
                return (record, trajectories);
            }
        }
    }
    let record = WalkRecord {
        steps: done,
        outcome: WalkOutcome::Completed,
    };
    (record, trajectories)
}

/// A completed step's trajectory from its dense output, sampled as single-support walks are
/// (each accepted integration step at its start and three interior points, and the touchdown),
/// with both feet's ground reactions under the step's own closed loops (their terms are still
/// this step's: the next draw comes when the next step enters its domains).
fn trajectory<Ld: ConstrainedLoop<6>, Ls: ClosedLoop<6>>(
    cycle: &Walking<'_, Human6, Ld, Ls, 6, 8>,
    model: &Human6,
    dense: &[(WalkingDomain, DenseStep<12>)],
    step: &WalkingStep<6, 8>,
) -> StepTrajectory {
    let nan = Vector2::new(f64::NAN, f64::NAN);
    let mut out = StepTrajectory {
        double_support_duration: step.double_support_duration,
        ..StepTrajectory::default()
    };
    let mut push = |domain: WalkingDomain, t: f64, q: SVector<f64, 6>, dq: SVector<f64, 6>| {
        let (stance, other) = match domain {
            WalkingDomain::DoubleSupport => cycle
                .double_support()
                .forces(&q, &dq)
                .map_or((nan, nan), |(_, f)| (f.leading, f.trailing)),
            WalkingDomain::SingleSupport => (
                cycle
                    .single_support()
                    .closed_loop
                    .acceleration(&q, &dq)
                    .map_or(nan, |a| model.ground_reaction(&q, &dq, &a)),
                Vector2::zeros(),
            ),
        };
        out.t.push(t);
        out.q.push(q);
        out.dq.push(dq);
        out.ground_reaction.push(stance);
        out.other_reaction.push(other);
        out.swing_height.push(model.swing_foot_bottom(&q).y);
    };
    for (domain, d) in dense {
        for k in 0..4 {
            let t = d.t_start() + (d.t_end() - d.t_start()) * k as f64 / 4.0;
            let (q, dq) = split::<6, 12>(&d.eval(t));
            push(*domain, t, q, dq);
        }
    }
    push(
        WalkingDomain::SingleSupport,
        step.duration(),
        step.q_minus,
        step.dq_minus,
    );
    out
}
