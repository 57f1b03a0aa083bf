//! Single support's variability in a two-domain walk: the draw of single-support walks from
//! the lift-off state, plus the term that keeps the stance foot's force continuous at lift-off
//! ([`LiftOffMatch`]; docs/double-support.md, "Variability").

use super::double_support_terms::{DoubleSupportTerms, VariableDoubleSupport};
use crate::generator::{Generator, StepDraw, StepMotion};
use crate::walk::start_difference_on;
use biped_control::human::two_domain::TwoDomainGait;
use biped_control::hzd::controller::{Controller, SingularDecoupling};
use biped_control::hzd::motion::CommandedMotion;
use biped_hybrid::{ClosedLoop, StepOptions, WalkingDomain, walking_step};
use biped_model::{HumanModel, Model};
use nalgebra::{SMatrix, SVector, Vector2};
use std::cell::{Cell, RefCell};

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
pub type VariableSingleSupport<'m> = Controller<'m, HumanModel, LiftOffMotion, 6, 8, 5, 5>;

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
pub fn designed_lift_off_gap(gait: &TwoDomainGait, opts: &StepOptions) -> Vector2<f64> {
    let mut cycle = gait.cycle(*opts);
    let stepped = walking_step::<_, _, 6, 8, 12>(
        &gait.model,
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
    let double = ClosedLoop::acceleration(&gait.double_controller(), &q, &dq);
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
            let force = ClosedLoop::acceleration(&*double, q, dq)
                .ok()
                .map(|qdd| self.controller.model.ground_reaction(q, dq, &qdd) + gap);
            self.controller.motion.matching = match force {
                Some(f) => self.lift_off_match(q, dq, &f, s_end),
                None => LiftOffMatch::NONE,
            };
        }
    }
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
