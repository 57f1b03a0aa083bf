//! Walks of versions 1, 2, 3 with a finite double support (docs/double-support.md,
//! "Variability"): the two-domain gait with a new draw at the entry of every domain.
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

use crate::generator::{Correction, Fourier, Generator, StartDifference, StepDraw, StepMotion};
use crate::model::{Clock, VariabilityModel};
use crate::walk::{WalkResult, WalkSettings, WalkSpec, Walkable, start_difference_on};
use biped_control::human::design::double_support::{DS_COEFFS, DS_JOINTS};
use biped_control::human::two_domain::DoubleSupportGait;
use biped_control::human::walk::{
    FallDirection, HIP_HEIGHT_FRACTION, StepRecord, StepTrajectory, WalkOutcome, WalkRecord,
};
use biped_control::hzd::controller::{Actuators, Controller, SingularDecoupling};
use biped_control::hzd::double_support::{CurveTerms, DoubleSupportController, DoubleSupportError};
use biped_control::hzd::motion::{CommandedMotion, MeanMotion};
use biped_control::hzd::phase::Phase;
use biped_hybrid::ClosedLoop;
use biped_hybrid::double_support::{ConstrainedLoop, DEFAULT_MAX_PROGRESS};
use biped_hybrid::integrator::DenseStep;
use biped_hybrid::step::{StepOptions, WalkingDomain, split};
use biped_hybrid::walking::{Walking, WalkingStep, walking_step};
use biped_model::{Human6, Model};
use nalgebra::{SMatrix, SVector, Vector2};
use std::cell::{Cell, RefCell};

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
    /// Where this double support's terms are handed to the single support that follows it at
    /// lift-off ([`DrawingSingleSupport::after_double_support`]).
    handoff: Option<&'r Cell<Option<DoubleSupportTerms>>>,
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
            handoff: None,
            draws: Vec::new(),
        }
    }

    /// The same closed loop, handing each double support's terms to `handoff` when it is
    /// entered (for the single support that follows it).
    pub fn handing_off_to(mut self, handoff: &'r Cell<Option<DoubleSupportTerms>>) -> Self {
        self.handoff = Some(handoff);
        self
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
            phase_rate: sigma_dot,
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
        if let Some(handoff) = self.handoff {
            handoff.set(Some(self.controller.terms));
        }
        self.draws.push(draw);
    }
}

/// The smallest span in s over which [`LiftOffMatch`] returns to zero; a lift-off later in
/// single support's phase than its end less this gets no match (none has been seen: lift-off
/// comes within a few hundredths of s = 0).
pub const LIFT_OFF_MATCH_MIN_SPAN: f64 = 0.05;

/// A term that keeps the stance foot's force continuous at lift-off: `c ⊙ φ(s)` with
/// φ(s) = ½ x² (1 − x/Δ)³, x = s − s⁺, Δ = s_end − s⁺, so φ(s⁺) = φ′(s⁺) = 0, φ″(s⁺) = 1,
/// and φ and its first two derivatives vanish at s_end (a C² join; zero after). c is the
/// least-norm change of the commanded second derivatives at s⁺ that gives single support's
/// closed loop the double support's ground force at the lift-off state.
///
/// *Why*: single support's draw starts on the lift-off state in position and velocity, not
/// in acceleration, and the feedback linearisation turns the difference into a jump of the
/// torques and of the stance foot's force. After a slow double support (lift-off at s⁺ < 0)
/// the stance foot's normal force fell from 720 N to 170 N at lift-off and the foot slipped
/// (docs/double-support.md, "Variability"). The designed gait's own swing-leg accelerations
/// change at lift-off (the released knee and ankle), so matching the joints' accelerations
/// would fight the design; matching the force changes the motion only as far as the stance
/// foot's load needs. The force kept is the double support's plus the designed gait's own
/// difference at its lift-off (0.6 N normal, 27 N tangential for the average subject,
/// [`designed_lift_off_gap`]), so that a walk whose draws are all zero is the periodic gait.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiftOffMatch {
    /// s⁺, where the term starts.
    pub s_plus: f64,
    /// s_end, where it has returned to zero.
    pub s_end: f64,
    /// The second derivative it adds at s⁺, per output.
    pub c: SVector<f64, 5>,
}

impl LiftOffMatch {
    /// No term.
    pub const NONE: LiftOffMatch = LiftOffMatch {
        s_plus: 0.0,
        s_end: 0.0,
        c: SVector::<f64, 5>::new(0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// (value, ∂/∂s, ∂²/∂s²) at s, evaluated on the piece that holds `piece`.
    fn eval_on(&self, s: f64, piece: f64) -> (SVector<f64, 5>, SVector<f64, 5>, SVector<f64, 5>) {
        let span = self.s_end - self.s_plus;
        if self.c == SVector::<f64, 5>::zeros() || piece >= self.s_end || span <= 0.0 {
            return (SVector::zeros(), SVector::zeros(), SVector::zeros());
        }
        let x = s - self.s_plus;
        let w = 1.0 - x / span;
        let phi = 0.5 * x * x * w * w * w;
        let dphi = x * w * w * w - 1.5 * x * x * w * w / span;
        let ddphi = w * w * w - 6.0 * x * w * w / span + 3.0 * x * x * w / (span * span);
        (self.c * phi, self.c * dphi, self.c * ddphi)
    }
}

/// Single support's commanded motion in a two-domain walk: the step's draw ([`StepMotion`])
/// plus the [`LiftOffMatch`] of its lift-off.
#[derive(Clone, Copy, Debug)]
pub struct LiftOffMotion {
    /// The mean motion and this single support's draw.
    pub step: StepMotion,
    /// The force match of its lift-off ([`LiftOffMatch::NONE`] after a heel strike that lifted
    /// the trailing foot: no double support came before).
    pub matching: LiftOffMatch,
}

impl CommandedMotion<5> for LiftOffMotion {
    fn set_segment(&mut self, at: Option<f64>) {
        self.step.set_segment(at);
    }

    /// The step's, with the match's end where the step has none (version 1: no correction).
    fn breakpoints(&self) -> [f64; biped_control::hzd::motion::BREAKPOINTS] {
        let mut b = self.step.breakpoints();
        let end = self.matching.s_end;
        if self.matching != LiftOffMatch::NONE && !b.contains(&end) && b[0].is_infinite() {
            b[0] = end;
        }
        b
    }

    fn eval(&self, s: f64) -> (SVector<f64, 5>, SVector<f64, 5>, SVector<f64, 5>) {
        let (h, dh, ddh) = self.step.eval(s);
        let (m, dm, ddm) = self.matching.eval_on(s, self.step.segment.unwrap_or(s));
        (h + m, dh + dm, ddh + ddm)
    }
}

/// The single support's controller with a step's draw.
pub type VariableSingleSupport<'m> = Controller<'m, Human6, LiftOffMotion, 6, 8, 5, 5>;

/// Single support's closed loop drawing its terms where it is entered (lift-off, or a heel
/// strike that lifted the trailing foot).
pub struct DrawingSingleSupport<'m, 'r, 'v> {
    /// The controller (its motion's draw is this single support's).
    pub controller: VariableSingleSupport<'m>,
    generator: &'r RefCell<Generator<'v>>,
    /// The double support before it, to match its ground force at lift-off: its controller,
    /// where its terms are handed over and the designed gait's force gap at lift-off
    /// ([`Self::after_double_support`]).
    double: Option<(
        VariableDoubleSupport<'m>,
        &'r Cell<Option<DoubleSupportTerms>>,
        Vector2<f64>,
    )>,
    /// Every draw, in order.
    pub draws: Vec<StepDraw>,
}

impl<'m, 'r, 'v> DrawingSingleSupport<'m, 'r, 'v> {
    /// The closed loop of `controller` drawing from `generator`.
    pub fn new(
        controller: VariableSingleSupport<'m>,
        generator: &'r RefCell<Generator<'v>>,
    ) -> Self {
        DrawingSingleSupport {
            controller,
            generator,
            double: None,
            draws: Vec::new(),
        }
    }

    /// The same closed loop matching, at each lift-off, the ground force of the double support
    /// `double` with the terms its drawing loop handed to `handoff`
    /// ([`DrawingDoubleSupport::handing_off_to`]), plus `designed_gap`
    /// ([`designed_lift_off_gap`]). An entry with nothing handed over (a heel strike that
    /// lifted the trailing foot) gets no match.
    pub fn after_double_support(
        mut self,
        double: VariableDoubleSupport<'m>,
        handoff: &'r Cell<Option<DoubleSupportTerms>>,
        designed_gap: Vector2<f64>,
    ) -> Self {
        self.double = Some((double, handoff, designed_gap));
        self
    }

    /// The match at (q, q̇) of a lift-off whose double support's ground force is `force`;
    /// `s_end` where it returns to zero. The force is affine in c, so its 2 × 5 sensitivity
    /// comes exactly from one evaluation per output.
    fn lift_off_match(
        &mut self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        force: &Vector2<f64>,
        s_end: f64,
    ) -> LiftOffMatch {
        let model = self.controller.model;
        let s_plus = self.controller.phase.s_of_theta(model.hip(q).x);
        if s_end - s_plus < LIFT_OFF_MATCH_MIN_SPAN {
            return LiftOffMatch::NONE;
        }
        let mut force_with = |c: SVector<f64, 5>| {
            self.controller.motion.matching = LiftOffMatch { s_plus, s_end, c };
            self.controller
                .acceleration(q, dq)
                .ok()
                .map(|a| model.ground_reaction(q, dq, &a))
        };
        let Some(base) = force_with(SVector::zeros()) else {
            return LiftOffMatch::NONE;
        };
        let mut g = SMatrix::<f64, 2, 5>::zeros();
        for i in 0..5 {
            let Some(f) = force_with(SVector::<f64, 5>::ith(i, 1.0)) else {
                return LiftOffMatch::NONE;
            };
            g.set_column(i, &(f - base));
        }
        // Least norm: c = Gᵀ (G Gᵀ)⁻¹ (F_DS − F₀).
        match (g * g.transpose()).try_inverse() {
            Some(inv) => LiftOffMatch {
                s_plus,
                s_end,
                c: g.transpose() * (inv * (force - base)),
            },
            None => LiftOffMatch::NONE,
        }
    }
}

/// The designed gait's own ground-force difference at its lift-off, single support's closed
/// loop less the double support's (the periodic step's lift-off state, `opts` as the walk's);
/// zero if the periodic step does not lift off (every designed gait does).
pub fn designed_lift_off_gap(gait: &DoubleSupportGait, opts: &StepOptions) -> Vector2<f64> {
    let mut cycle = gait.cycle(*opts);
    let stepped = walking_step::<_, _, _, 6, 8, 12>(
        &mut cycle,
        WalkingDomain::DoubleSupport,
        &gait.q_plus,
        &gait.dq_plus,
        opts,
        None,
    );
    let Some((q, dq)) = stepped.ok().and_then(|s| s.lift_off) else {
        return Vector2::zeros();
    };
    let model = &gait.model;
    let double = ConstrainedLoop::acceleration(&gait.double_controller(), &q, &dq);
    let single = gait.single_controller().acceleration(&q, &dq);
    match (double, single) {
        (Ok(d), Ok(s)) => model.ground_reaction(&q, &dq, &s) - model.ground_reaction(&q, &dq, &d),
        _ => Vector2::zeros(),
    }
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
        let diff = start_difference_on(c.model, &c.phase, &c.motion.step.mean, q, dq);
        let mut generator = self.generator.borrow_mut();
        let draw = generator.draw(&diff);
        let s_end = generator.model().s_c;
        drop(generator);
        self.controller.motion.step.draw = draw;
        self.controller.motion.matching = LiftOffMatch::NONE;
        self.draws.push(draw);
        let handed = self.double.as_ref().and_then(|(_, h, _)| h.take());
        if let (Some(terms), Some((double, _, gap))) = (handed, self.double.as_mut()) {
            double.terms = terms;
            let gap = *gap;
            let force = ConstrainedLoop::acceleration(&*double, q, dq)
                .ok()
                .map(|qdd| self.controller.model.ground_reaction(q, dq, &qdd) + gap);
            self.controller.motion.matching = match force {
                Some(f) => self.lift_off_match(q, dq, &f, s_end),
                None => LiftOffMatch::NONE,
            };
        }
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
    let phase = gait.single.phase();
    match spec.variability {
        None => {
            let mut cycle = gait.cycle(opts);
            let (record, trajectories) = run(&mut cycle, gait, &phase, spec, &opts);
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
                    phase,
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
            let mut cycle = Walking::new(&gait.model, double, single, opts, DEFAULT_MAX_PROGRESS);
            let (record, trajectories) = run(&mut cycle, gait, &phase, spec, &opts);
            let ds_draws = cycle.double_support().closed_loop.draws.clone();
            let ss_draws = cycle.single_support().closed_loop.draws.clone();
            spec.result(record, ss_draws, ds_draws, trajectories)
        }
    }
}

impl Walkable for DoubleSupportGait {
    fn walk(spec: &WalkSpec<'_, Self>) -> WalkResult {
        walk_two_domain(spec)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// φ leaves the value and slope at s⁺ alone, adds c to the second derivative there, and
    /// joins zero at s_end with its first two derivatives (C²); its derivatives are those of
    /// its value (central differences).
    #[test]
    fn the_lift_off_match_is_a_c2_bump() {
        let c = SVector::<f64, 5>::new(1.0, -2.0, 0.5, 3.0, -0.25);
        let m = LiftOffMatch {
            s_plus: -0.01,
            s_end: 0.5,
            c,
        };
        let (v, d, dd) = m.eval_on(m.s_plus, m.s_plus);
        assert!(v.amax() < 1e-15 && d.amax() < 1e-15);
        assert!((dd - c).amax() < 1e-12);
        let (v, d, dd) = m.eval_on(m.s_end - 1e-12, 0.0);
        assert!(v.amax() < 1e-12 && d.amax() < 1e-9 && dd.amax() < 1e-9);
        assert_eq!(m.eval_on(0.7, 0.7).0, SVector::<f64, 5>::zeros());
        let h = 1e-6;
        for s in [0.0, 0.1, 0.3, 0.45] {
            let (_, d, dd) = m.eval_on(s, 0.0);
            let (vp, dp, _) = m.eval_on(s + h, 0.0);
            let (vm, dm, _) = m.eval_on(s - h, 0.0);
            assert!(((vp - vm) / (2.0 * h) - d).amax() < 1e-7, "s = {s}");
            assert!(((dp - dm) / (2.0 * h) - dd).amax() < 1e-6, "s = {s}");
        }
        assert_eq!(
            LiftOffMatch::NONE.eval_on(0.1, 0.1).2,
            SVector::<f64, 5>::zeros()
        );
    }
}
