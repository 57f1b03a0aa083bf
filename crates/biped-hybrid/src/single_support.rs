//! The single-support domain: one foot rolling on the ground, the other swinging, until the
//! swing foot touches down (docs/hybrid.md).
//!
//! The flow is the closed loop's q̈ ([`ClosedLoop`]: a controller, or
//! [`crate::closed_loop::Passive`] forward dynamics). Touchdown is the falling zero of the swing
//! foot's height, armed only once the foot has lifted (it starts on the ground); its reset is
//! the impact map, which closes the cycle. The other witnesses are typed failures
//! ([`StepFailure`]) with the time they happened, never a panic.

use crate::closed_loop::ClosedLoop;
use crate::cycle::OneDomain;
use crate::domain::{Crossing, Domain, Evaluation, FlowError, Witness};
use crate::failure::StepFailure;
use crate::impact::{Impact, impact, two_foot_impact};
use crate::integrator::{Direction, EventSpec};
use crate::options::StepOptions;
use crate::state::{join, split};
use crate::walker::WalkingCycle;
use crate::walking_cycle::{
    LIFT_OFF_REST_VELOCITY, SCREEN_MARGIN_GUARD, Touchdown, WalkingDomain, WalkingReset,
    hip_witnesses,
};
use biped_model::{JointTrig, Model};
use nalgebra::{SVector, Vector2};

/// The single-support witnesses, in order: touchdown, hip height, hip forward velocity, and
/// (with contact checks) the stance foot's normal force and friction margin.
const TOUCHDOWN: usize = 0;
const HIP_LOW: usize = 1;
const BACKWARDS: usize = 2;
const LIFT_OFF: usize = 3;
const SLIP: usize = 4;

fn witness_table(closes_cycle: Option<WalkingDomain>) -> [Witness<WalkingDomain, StepFailure>; 5] {
    let falling = EventSpec::terminal(Direction::Falling);
    let hip = hip_witnesses();
    [
        Witness {
            name: "touchdown",
            spec: falling
                .armed_when_positive()
                .screened_within(SCREEN_MARGIN_GUARD),
            crossing: Crossing::Transition { next: closes_cycle },
        },
        hip[0],
        hip[1],
        // Contact forces cost a full dynamics evaluation and cannot cross twice in a step.
        Witness {
            name: "stance foot unloaded",
            spec: falling.endpoints_only(),
            crossing: Crossing::Failure(|t| StepFailure::StanceLiftOff { t }),
        },
        Witness {
            name: "stance foot slipping",
            spec: falling.endpoints_only(),
            crossing: Crossing::Failure(|t| StepFailure::StanceSlip { t }),
        },
    ]
}

/// The single-support domain of model `M` under closed loop `L`: state x = (q, q̇), `D = 2N`.
pub struct SingleSupport<'m, M, L, const N: usize, const NE: usize> {
    model: &'m M,
    /// The closed loop (a controller, [`crate::closed_loop::Passive`], or `&mut` either).
    pub closed_loop: L,
    opts: StepOptions,
    witnesses: [Witness<WalkingDomain, StepFailure>; 5],
    /// Touchdown keeps both feet down where that is physical, and entry from rest checks the
    /// lift-off ([`SingleSupport::with_double_support`]).
    double_support: bool,
    /// The largest pull on the trailing foot at a heel strike that keeps it down \[N·s\]
    /// ([`SingleSupport::with_trailing_pull_tolerance`]).
    trailing_pull_tolerance: f64,
}

impl<'m, M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize>
    SingleSupport<'m, M, L, N, NE>
{
    /// Single support whose touchdown closes the cycle.
    pub fn new(model: &'m M, closed_loop: L, opts: StepOptions) -> Self {
        SingleSupport {
            model,
            closed_loop,
            opts,
            witnesses: witness_table(None),
            double_support: false,
            trailing_pull_tolerance: crate::impact::trailing_pull_tolerance(model),
        }
    }

    /// Single support in a walking cycle with a finite double support (docs/hybrid.md,
    /// "Double support"). Touchdown is the heel strike with both feet kept down
    /// ([`crate::impact::two_foot_impact`]); where its impulses are not physical (the trailing
    /// foot pulled by more than [`crate::impact::trailing_pull_tolerance`]), the classical
    /// impact applies (the trailing foot lifts at once). An entry with the swing foot
    /// at rest on the ground (after lift-off) needs the foot to accelerate upwards under this
    /// domain's closed loop ([`StepFailure::LiftOffFailed`]).
    pub fn with_double_support(mut self) -> Self {
        self.double_support = true;
        self
    }

    /// The heel strike keeps the trailing foot down only while the ground pulls it by at most
    /// `tolerance` \[N·s\] (default [`crate::impact::trailing_pull_tolerance`]). With
    /// `f64::NEG_INFINITY` no heel strike keeps both feet down: every step takes the classical
    /// impact, a double support of zero length (the instantaneous model's cycle).
    pub fn with_trailing_pull_tolerance(mut self, tolerance: f64) -> Self {
        self.trailing_pull_tolerance = tolerance;
        self
    }

    /// The model.
    pub fn model(&self) -> &'m M {
        self.model
    }

    /// q̈ at (q, q̇) at time `t` since the step began, or why not: the closed loop's.
    pub fn acceleration_at(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, L::Error> {
        self.closed_loop.acceleration_at(t, q, dq)
    }

    /// The unloading and slip witnesses from the acceleration (`None`: the closed loop failed,
    /// NaN).
    fn contact_values(
        &self,
        trig: &JointTrig<N>,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        qdd: Option<&SVector<f64, N>>,
        out: &mut [f64],
    ) {
        let f = qdd
            .map(|a| self.model.ground_reaction_with(trig, q, dq, a))
            .unwrap_or(Vector2::new(f64::NAN, f64::NAN));
        out[LIFT_OFF] = f.y;
        out[SLIP] = self.opts.friction * f.y - f.x.abs();
    }
}

impl<M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize, const D: usize> Domain<D>
    for SingleSupport<'_, M, L, N, NE>
{
    type Label = WalkingDomain;
    type Failure = StepFailure;
    type Reset = WalkingReset<N, NE>;

    fn label(&self) -> WalkingDomain {
        WalkingDomain::SingleSupport
    }

    fn witnesses(&self) -> &[Witness<WalkingDomain, StepFailure>] {
        let count = if self.opts.check_ground_reaction {
            5
        } else {
            3
        };
        &self.witnesses[..count]
    }

    fn flow(&self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, FlowError> {
        let (q, dq) = split::<N, D>(x);
        let qdd = self.acceleration_at(t, &q, &dq).map_err(FlowError::of)?;
        Ok(join::<N, D>(&dq, &qdd))
    }

    fn witness_values(
        &self,
        t: f64,
        x: &SVector<f64, D>,
        evaluation: Evaluation<'_, D>,
        out: &mut [f64],
    ) -> f64 {
        let (q, dq) = split::<N, D>(x);
        // One pass over the kinematics for the guard, the hip and the phase (they share their
        // sines and cosines).
        let trig = self.model.joint_trig(&q);
        let (hip, hip_jacobian, guard) = self.model.hip_and_guard_with(&trig, &q);
        out[TOUCHDOWN] = guard;
        out[HIP_LOW] = hip.y - self.opts.min_hip_height;
        out[BACKWARDS] = (hip_jacobian * dq).x;
        if self.opts.check_ground_reaction {
            match evaluation {
                // A failing closed loop gives NaN here; the integration then stops with an
                // error.
                Evaluation::Full => {
                    let qdd = self.closed_loop.acceleration_at(t, &q, &dq).ok();
                    self.contact_values(&trig, &q, &dq, qdd.as_ref(), out);
                }
                // At a step's end the integrator's rate holds q̈: no second evaluation.
                Evaluation::WithRate(rate) => {
                    let (_, qdd) = split::<N, D>(rate);
                    self.contact_values(&trig, &q, &dq, Some(&qdd), out);
                }
                // The contact witnesses are end-point-only.
                Evaluation::Sampled => {}
            }
        }
        self.closed_loop.breakpoint_phase_at(&q, &hip)
    }

    fn enter(&mut self, _t: f64, x: &SVector<f64, D>) {
        let (q, dq) = split::<N, D>(x);
        self.closed_loop.enter(&q, &dq);
    }

    fn check_entry(&self, t: f64, x: &SVector<f64, D>) -> Result<(), StepFailure> {
        // The backwards witness catches the hip's forward velocity falling through zero; a step
        // that starts moving backwards has already failed. Likewise the contact limits.
        let (q, dq) = split::<N, D>(x);
        if (self.model.hip_jacobian(&q) * dq).x <= 0.0 {
            return Err(StepFailure::FellBackwards { t });
        }
        if self.double_support {
            let (_, j, jdot_qdot) = self.model.swing_rolling_kinematics(&q, &dq);
            // At rest on the ground: the foot must accelerate upwards (a lift-off).
            if (j * dq).y.abs() <= LIFT_OFF_REST_VELOCITY {
                let qdd = self
                    .acceleration_at(t, &q, &dq)
                    .map_err(|e| StepFailure::Actuation {
                        t,
                        reason: e.to_string(),
                    })?;
                if (j * qdd + jdot_qdot).y < 0.0 {
                    return Err(StepFailure::LiftOffFailed { t });
                }
            }
        }
        if self.opts.check_ground_reaction {
            let mut g = [0.0; 5];
            Domain::<D>::witness_values(self, t, x, Evaluation::Full, &mut g);
            if !(g[LIFT_OFF] > 0.0) {
                return Err(StepFailure::StanceLiftOff { t });
            }
            if !(g[SLIP] >= 0.0) {
                return Err(StepFailure::StanceSlip { t });
            }
        }
        Ok(())
    }

    fn reset(
        &self,
        witness: usize,
        t: f64,
        x: &SVector<f64, D>,
        entry: &SVector<f64, D>,
    ) -> Result<(SVector<f64, D>, WalkingReset<N, NE>), StepFailure> {
        debug_assert_eq!(witness, TOUCHDOWN, "touchdown is the only transition");
        let (q_minus, dq_minus) = split::<N, D>(x);
        let stance = self.model.stance_base(&q_minus);
        let swing = self.model.swing_foot_bottom(&q_minus);
        let length = swing.x - stance.x;
        if length <= 0.0 {
            return Err(StepFailure::TouchdownBehind { t, length });
        }
        let (q0, _) = split::<N, D>(entry);
        let contact_travel = stance.x - self.model.stance_base(&q0).x;
        let touchdown = |impact: Impact<N, NE>, double_support| {
            WalkingReset::Touchdown(Touchdown {
                impact,
                length,
                contact_travel,
                double_support,
            })
        };
        if self.double_support {
            let both = two_foot_impact(self.model, &q_minus, &dq_minus)?;
            let kept = if self.opts.check_impact {
                both.validity(self.opts.friction, self.trailing_pull_tolerance)
            } else {
                Ok(())
            };
            match kept {
                Ok(()) => {
                    let imp = both.as_impact(self.model, &q_minus, &dq_minus);
                    return Ok((
                        join::<N, D>(&imp.q_plus, &imp.dq_plus),
                        touchdown(imp, Some(both)),
                    ));
                }
                // The classical impact, where it is physical; otherwise both modes fail, and
                // the failure named is the double support's.
                Err(why) => {
                    let imp = impact(self.model, &q_minus, &dq_minus)?;
                    imp.validity(self.opts.friction).map_err(|_| why)?;
                    return Ok((
                        join::<N, D>(&imp.q_plus, &imp.dq_plus),
                        touchdown(imp, None),
                    ));
                }
            }
        }
        let imp = impact(self.model, &q_minus, &dq_minus)?;
        if self.opts.check_impact {
            imp.validity(self.opts.friction)?;
        }
        Ok((
            join::<N, D>(&imp.q_plus, &imp.dq_plus),
            touchdown(imp, None),
        ))
    }

    fn next_breakpoint(&self, x: &SVector<f64, D>) -> Option<f64> {
        let (q, _) = split::<N, D>(x);
        self.closed_loop.next_breakpoint(&q)
    }

    fn start_segment(&mut self, x: Option<&SVector<f64, D>>) {
        match x {
            Some(x) => {
                let (q, _) = split::<N, D>(x);
                self.closed_loop.start_segment(Some(&q));
            }
            None => self.closed_loop.start_segment(None),
        }
    }

    fn next_sample(&self, t: f64) -> Option<f64> {
        self.closed_loop.next_sample(t)
    }

    fn sample(&mut self, t: f64, x: &SVector<f64, D>) {
        let (q, dq) = split::<N, D>(x);
        self.closed_loop.sample(t, &q, &dq);
    }
}

/// Single support alone is a walking cycle of one domain: each touchdown closes it, and the
/// next cycle starts in single support again (no double support: the other foot's reaction is
/// not recorded).
impl<M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize, const D: usize>
    WalkingCycle<N, NE, D> for OneDomain<SingleSupport<'_, M, L, N, NE>>
{
    fn ground_reactions(
        &self,
        _domain: WalkingDomain,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> (Vector2<f64>, Vector2<f64>) {
        let stance = self
            .0
            .closed_loop
            .acceleration_at(t, q, dq)
            .ok()
            .map(|a| self.0.model.ground_reaction(q, dq, &a))
            .unwrap_or(Vector2::new(f64::NAN, f64::NAN));
        (stance, Vector2::zeros())
    }

    fn has_double_support(&self) -> bool {
        false
    }

    fn step_completed(&mut self, duration: f64) {
        self.0.closed_loop.step_completed(duration);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::Passive;
    use biped_model::{Human6, Subject};

    /// The contact witnesses at a step's end from the integrator's rate equal those computed
    /// from the state alone (bit for bit: the rate is the same closed-loop evaluation).
    #[test]
    fn contact_values_from_the_rate_equal_those_from_the_state() {
        let model = Human6::for_subject(Subject::Average);
        let domain = SingleSupport::new(&model, Passive(&model), StepOptions::default());
        for k in 0..20 {
            let a = k as f64 * 0.37;
            let q = SVector::<f64, 6>::from_fn(|i, _| 0.3 * (a + i as f64).sin());
            let dq = SVector::<f64, 6>::from_fn(|i, _| (2.0 * a + i as f64).cos());
            let x = join::<6, 12>(&q, &dq);
            let qdd = domain.acceleration_at(0.0, &q, &dq).unwrap();
            let rate = join::<6, 12>(&dq, &qdd);
            let (mut plain, mut with_rate) = ([0.0; 5], [0.0; 5]);
            Domain::<12>::witness_values(&domain, 0.0, &x, Evaluation::Full, &mut plain);
            Domain::<12>::witness_values(
                &domain,
                0.0,
                &x,
                Evaluation::WithRate(&rate),
                &mut with_rate,
            );
            assert_eq!(plain, with_rate);
            assert!(plain.iter().all(|v| v.is_finite()));
        }
    }
}
