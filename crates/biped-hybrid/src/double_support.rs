//! The double-support domain: both feet rolling on the ground from heel strike until the
//! trailing foot's normal force falls to zero (docs/hybrid.md, "Double support").
//!
//! After the heel strike's relabelling the leading foot is the stance foot, whose rolling is
//! built into the coordinates; the trailing foot (labelled "swing") adds its rolling constraint
//! `J q̇ = 0` ([`Model::swing_rolling_jacobian`]), so the closed chain has N − 2 degrees of
//! freedom. Its closed loop ([`ConstrainedLoop`]) gives q̈ and the trailing foot's ground force
//! λ. Lift-off is the falling zero of λ's normal component: an input-dependent witness, so it is
//! evaluated with the controller's own forces. Its reset is the identity; the walk goes on in
//! single support. The other witnesses are typed failures: the leading foot unloaded or
//! slipping, the trailing foot slipping, the hip too low or moving backwards, and the back-stop
//! (double support lasting past its limit).

use crate::constrained_loop::{ConstrainedLoop, ConstrainedMotion};
use crate::domain::{Crossing, Domain, Evaluation, FlowError, Witness};
use crate::failure::StepFailure;
use crate::integrator::{Direction, EventSpec};
use crate::options::StepOptions;
use crate::state::{join, split};
use crate::walking_cycle::{WalkingDomain, WalkingReset, hip_witnesses};
use biped_model::{JointTrig, Model};
use nalgebra::{SVector, Vector2};

/// Both feet's ground forces at one double-support state, (tangential, normal) \[N\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForces {
    /// On the leading (stance) foot.
    pub leading: Vector2<f64>,
    /// On the trailing foot.
    pub trailing: Vector2<f64>,
}

impl ContactForces {
    /// The leading foot's force is the total (the momentum's rate less gravity,
    /// [`Model::ground_reaction`]) less the trailing foot's.
    pub fn of<M: Model<N, NE>, const N: usize, const NE: usize>(
        model: &M,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        motion: &ConstrainedMotion<N>,
    ) -> Self {
        Self::of_with(model, &model.joint_trig(q), q, dq, motion)
    }

    /// [`Self::of`] with q's joint sines and cosines given (`Model::joint_trig`).
    pub fn of_with<M: Model<N, NE>, const N: usize, const NE: usize>(
        model: &M,
        trig: &JointTrig<N>,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        motion: &ConstrainedMotion<N>,
    ) -> Self {
        let total = model.ground_reaction_with(trig, q, dq, &motion.qdd);
        ContactForces {
            leading: total - motion.trailing_force,
            trailing: motion.trailing_force,
        }
    }
}

/// The back-stop: double support longer than this many times its nominal progress is a
/// failure ([`StepFailure::DoubleSupportTooLong`]).
pub const DEFAULT_MAX_PROGRESS: f64 = 2.0;

/// The double-support witnesses, in order.
const LIFT_OFF: usize = 0;
const HIP_LOW: usize = 1;
const BACKWARDS: usize = 2;
const LEAD_UNLOADED: usize = 3;
const LEAD_SLIP: usize = 4;
const TRAIL_SLIP: usize = 5;
const TOO_LONG: usize = 6;
/// How many.
const WITNESSES: usize = 7;

fn witness_table() -> [Witness<WalkingDomain, StepFailure>; WITNESSES] {
    let falling = EventSpec::terminal(Direction::Falling);
    let hip = hip_witnesses();
    [
        // Contact forces cost a dynamics evaluation and cross once in a double support.
        Witness {
            name: "trailing foot lift-off",
            spec: falling.endpoints_only(),
            crossing: Crossing::Transition {
                next: Some(WalkingDomain::SingleSupport),
            },
        },
        hip[0],
        hip[1],
        Witness {
            name: "leading foot unloaded",
            spec: falling.endpoints_only(),
            crossing: Crossing::Failure(|t| StepFailure::LeadingUnloaded { t }),
        },
        Witness {
            name: "leading foot slipping",
            spec: falling.endpoints_only(),
            crossing: Crossing::Failure(|t| StepFailure::DoubleSupportSlip { t }),
        },
        Witness {
            name: "trailing foot slipping",
            spec: falling.endpoints_only(),
            crossing: Crossing::Failure(|t| StepFailure::DoubleSupportSlip { t }),
        },
        Witness {
            name: "double support too long",
            spec: falling.endpoints_only(),
            crossing: Crossing::Failure(|t| StepFailure::DoubleSupportTooLong { t }),
        },
    ]
}

/// The double-support domain of model `M` under closed loop `L`: state x = (q, q̇), `D = 2N`.
pub struct DoubleSupport<'m, M, L, const N: usize, const NE: usize> {
    model: &'m M,
    /// The closed loop.
    pub closed_loop: L,
    opts: StepOptions,
    max_progress: f64,
    witnesses: [Witness<WalkingDomain, StepFailure>; WITNESSES],
}

impl<'m, M: Model<N, NE>, L: ConstrainedLoop<N>, const N: usize, const NE: usize>
    DoubleSupport<'m, M, L, N, NE>
{
    /// Double support whose lift-off leads to single support, with the back-stop at
    /// [`DEFAULT_MAX_PROGRESS`].
    pub fn new(model: &'m M, closed_loop: L, opts: StepOptions) -> Self {
        DoubleSupport {
            model,
            closed_loop,
            opts,
            max_progress: DEFAULT_MAX_PROGRESS,
            witnesses: witness_table(),
        }
    }

    /// The back-stop at `max_progress` ([`ConstrainedLoop::progress`]).
    pub fn with_max_progress(mut self, max_progress: f64) -> Self {
        self.max_progress = max_progress;
        self
    }

    /// The motion and both feet's forces at (q, q̇), or why not.
    pub fn forces(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<(ConstrainedMotion<N>, ContactForces), L::Error> {
        let motion = self.closed_loop.motion(q, dq)?;
        Ok((motion, ContactForces::of(self.model, q, dq, &motion)))
    }

    fn contact_values(&self, forces: Option<&ContactForces>, out: &mut [f64]) {
        let mu = self.opts.friction;
        // A failing closed loop gives NaN here; the integration then stops with an error.
        let Some(f) = forces else {
            for i in [LIFT_OFF, LEAD_UNLOADED, LEAD_SLIP, TRAIL_SLIP] {
                out[i] = f64::NAN;
            }
            return;
        };
        out[LIFT_OFF] = f.trailing.y;
        // Without contact checks only the lift-off (a transition, not a check) is watched, as
        // single support then watches no contact force (StepOptions::check_ground_reaction).
        if !self.opts.check_ground_reaction {
            for i in [LEAD_UNLOADED, LEAD_SLIP, TRAIL_SLIP] {
                out[i] = 1.0;
            }
            return;
        }
        out[LEAD_UNLOADED] = f.leading.y;
        out[LEAD_SLIP] = mu * f.leading.y - f.leading.x.abs();
        // The ratio, not μN − |F_t|: the trailing normal force falls to zero at lift-off, where
        // the product would cross zero with it. A controller that unloads the foot brings its
        // tangential force down with the normal one (docs/hybrid.md).
        out[TRAIL_SLIP] = if f.trailing.y > 0.0 {
            mu - f.trailing.x.abs() / f.trailing.y
        } else {
            mu
        };
    }
}

impl<M: Model<N, NE>, L: ConstrainedLoop<N>, const N: usize, const NE: usize, const D: usize>
    Domain<D> for DoubleSupport<'_, M, L, N, NE>
{
    type Label = WalkingDomain;
    type Failure = StepFailure;
    type Reset = WalkingReset<N, NE>;

    fn label(&self) -> WalkingDomain {
        WalkingDomain::DoubleSupport
    }

    fn witnesses(&self) -> &[Witness<WalkingDomain, StepFailure>] {
        &self.witnesses
    }

    fn flow(&self, _t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, FlowError> {
        let (q, dq) = split::<N, D>(x);
        let qdd = self
            .closed_loop
            .acceleration(&q, &dq)
            .map_err(FlowError::of)?;
        Ok(join::<N, D>(&dq, &qdd))
    }

    fn witness_values(
        &self,
        _t: f64,
        x: &SVector<f64, D>,
        evaluation: Evaluation<'_, D>,
        out: &mut [f64],
    ) -> f64 {
        let (q, dq) = split::<N, D>(x);
        let trig = self.model.joint_trig(&q);
        let (hip, hip_jacobian, _) = self.model.hip_and_guard_with(&trig, &q);
        out[HIP_LOW] = hip.y - self.opts.min_hip_height;
        out[BACKWARDS] = (hip_jacobian * dq).x;
        out[TOO_LONG] = self.max_progress - self.closed_loop.progress(&q);
        match evaluation {
            Evaluation::Full => {
                let forces = self.forces(&q, &dq).ok().map(|(_, f)| f);
                self.contact_values(forces.as_ref(), out);
            }
            // At a step's end the rate holds q̈: only the force is left to compute.
            Evaluation::WithRate(rate) => {
                let (_, qdd) = split::<N, D>(rate);
                let forces =
                    self.closed_loop
                        .trailing_force(&q, &dq, &qdd)
                        .ok()
                        .map(|trailing_force| {
                            ContactForces::of_with(
                                self.model,
                                &trig,
                                &q,
                                &dq,
                                &ConstrainedMotion {
                                    qdd,
                                    trailing_force,
                                },
                            )
                        });
                self.contact_values(forces.as_ref(), out);
            }
            Evaluation::Sampled => {}
        }
        self.closed_loop.breakpoint_phase_at(&q, &hip)
    }

    fn enter(&mut self, _t: f64, x: &SVector<f64, D>) {
        let (q, dq) = split::<N, D>(x);
        self.closed_loop.enter(&q, &dq);
    }

    fn next_breakpoint(&self, x: &SVector<f64, D>) -> Option<f64> {
        let (q, _) = split::<N, D>(x);
        self.closed_loop.next_breakpoint(&q)
    }

    fn start_segment(&mut self, x: Option<&SVector<f64, D>>) {
        let q = x.map(|x| split::<N, D>(x).0);
        self.closed_loop.start_segment(q.as_ref());
    }

    fn next_sample(&self, t: f64) -> Option<f64> {
        self.closed_loop.next_sample(t)
    }

    fn sample(&mut self, t: f64, x: &SVector<f64, D>) {
        let (q, dq) = split::<N, D>(x);
        self.closed_loop.sample(t, &q, &dq);
    }

    fn check_entry(&self, t: f64, x: &SVector<f64, D>) -> Result<(), StepFailure> {
        let (q, dq) = split::<N, D>(x);
        if (self.model.hip_jacobian(&q) * dq).x <= 0.0 {
            return Err(StepFailure::FellBackwards { t });
        }
        let mut g = [0.0; WITNESSES];
        Domain::<D>::witness_values(self, t, x, Evaluation::Full, &mut g);
        if g[LIFT_OFF].is_nan() {
            let reason = self
                .forces(&q, &dq)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default();
            return Err(StepFailure::Actuation { t, reason });
        }
        if !(g[LEAD_UNLOADED] > 0.0) {
            return Err(StepFailure::LeadingUnloaded { t });
        }
        if !(g[LEAD_SLIP] >= 0.0 && g[TRAIL_SLIP] >= 0.0) {
            return Err(StepFailure::DoubleSupportSlip { t });
        }
        Ok(())
    }

    fn reset(
        &self,
        witness: usize,
        _t: f64,
        x: &SVector<f64, D>,
        _entry: &SVector<f64, D>,
    ) -> Result<(SVector<f64, D>, WalkingReset<N, NE>), StepFailure> {
        debug_assert_eq!(witness, LIFT_OFF, "lift-off is the only transition");
        Ok((*x, WalkingReset::LiftOff))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constrained_loop::PassiveDoubleSupport;

    /// The leading foot's friction witness is μN − |F_t| of the leading force alone.
    #[test]
    fn leading_slip_witness_is_the_leading_cone() {
        let model = biped_model::Human6::for_subject(biped_model::Subject::Average);
        let ds = DoubleSupport::new(&model, PassiveDoubleSupport(&model), StepOptions::default());
        let f = ContactForces {
            leading: Vector2::new(-30.0, 400.0),
            trailing: Vector2::new(10.0, 100.0),
        };
        let mut out = [0.0; WITNESSES];
        ds.contact_values(Some(&f), &mut out);
        assert_eq!(out[LEAD_SLIP], 0.8 * 400.0 - 30.0);
        assert_eq!(out[TRAIL_SLIP], 0.8 - 0.1);
        assert_eq!(out[LIFT_OFF], 100.0);
        assert_eq!(out[LEAD_UNLOADED], 400.0);
    }
}
