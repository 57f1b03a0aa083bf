//! The one walk loop: steps of any walking cycle on the one walker ([`Walker`]), each recorded
//! as its gait measures it, until the walk completes or falls (docs/architecture.md, "The
//! cycle").
//!
//! Every gait walks through here: single support alone and the two-domain gait today, a foot
//! with more domains or a prosthesis's closed loop tomorrow. What differs between gaits is
//! the cycle the walker runs (its domains and closed loops, where variability draws happen at
//! each domain's entry) and how a completed step is measured ([`StepMeasures`]); the loop, the
//! step-size carry-over between steps (the walker's), the fall record and the trajectories are
//! shared.

use biped_control::human::walk::{Fall, StepRecord, StepTrajectory, WalkOutcome, WalkRecord};
use biped_hybrid::integrator::DenseStep;
use biped_hybrid::{Walker, WalkingCycle, WalkingDomain, WalkingStep, split};
use biped_model::Model;
use nalgebra::SVector;

/// How a gait's walks measure their steps.
pub trait StepMeasures {
    /// The energy margin of a step's start state on the gait's zero dynamics (NaN where the
    /// gait does not define one).
    fn energy_margin(&self, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) -> f64;

    /// The record of `step`, which started at `q0` with energy margin `energy_margin`.
    fn record(
        &self,
        q0: &SVector<f64, 6>,
        step: &WalkingStep<6, 8>,
        energy_margin: f64,
    ) -> StepRecord;
}

/// Take up to `steps` steps on `walker`, measured by `measures`: the walk's record and, when
/// `record_trajectories`, each completed step's trajectory. A failure ends the walk and is
/// recorded with the steps before it.
pub fn walk_steps<M: Model<6, 8>, C: WalkingCycle<6, 8, 12>, S: StepMeasures + ?Sized>(
    walker: &mut Walker<'_, M, C, 6, 8, 12>,
    measures: &S,
    steps: usize,
    record_trajectories: bool,
) -> (WalkRecord, Vec<StepTrajectory>) {
    // Grown as steps complete: a walk may fall long before `steps`, and `steps` is the user's.
    let mut done = Vec::new();
    let mut trajectories = Vec::new();
    let mut dense: Vec<(WalkingDomain, DenseStep<12>)> = Vec::new();
    for _ in 0..steps {
        let (q0, dq0) = (*walker.state().0, *walker.state().1);
        let energy_margin = measures.energy_margin(&q0, &dq0);
        let index = walker.index();
        // Unrecorded steps go without an observer: the integrator then computes its dense
        // output only where the witnesses need it (the same step: docs/benchmarks.md).
        let result = if record_trajectories {
            dense.clear();
            walker.step_observed(&mut |label, d| dense.push((label, *d)))
        } else {
            walker.step()
        };
        match result {
            Ok(step) => {
                if record_trajectories {
                    trajectories.push(trajectory(&walker.cycle, walker.model(), &dense, &step));
                }
                done.push(measures.record(&q0, &step, energy_margin));
            }
            Err(failure) => {
                let fall = Fall {
                    step: index,
                    failure,
                    energy_margin,
                };
                let record = WalkRecord {
                    steps: done,
                    outcome: fall.outcome(),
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

/// A completed step's trajectory from its dense output: each accepted integration step at its
/// start and three interior points, and the touchdown, with the stance foot's ground reaction
/// (and, with a finite double support, the other foot's) under the step's own closed loops
/// (their terms are still this step's: the next draw comes when the next step enters its
/// domains).
fn trajectory<M: Model<6, 8>, C: WalkingCycle<6, 8, 12>>(
    cycle: &C,
    model: &M,
    dense: &[(WalkingDomain, DenseStep<12>)],
    step: &WalkingStep<6, 8>,
) -> StepTrajectory {
    let two_feet = cycle.has_double_support();
    let mut out = StepTrajectory {
        double_support_duration: step.double_support_duration,
        ..StepTrajectory::default()
    };
    let mut push = |domain: WalkingDomain, t: f64, q: SVector<f64, 6>, dq: SVector<f64, 6>| {
        let (stance, other) = cycle.ground_reactions(domain, t, &q, &dq);
        out.t.push(t);
        out.q.push(q);
        out.dq.push(dq);
        out.ground_reaction.push(stance);
        if two_feet {
            out.other_reaction.push(other);
        }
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
