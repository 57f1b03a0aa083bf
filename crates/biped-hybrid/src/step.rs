//! One step of single support: flow until touchdown, then the impact map (docs/hybrid.md).
//!
//! [`step`] runs the [`SingleSupport`] domain as a one-domain [`crate::cycle`] and summarises
//! it as a [`Step`] (for passive walkers, periodic orbits and tests; walks take their steps
//! through [`crate::walker::Walker`], which runs any walking cycle).

use crate::closed_loop::ClosedLoop;
use crate::cycle::{self, CycleOptions, OneDomain};
use crate::failure::StepFailure;
use crate::impact::Impact;
use crate::integrator::DenseStep;
use crate::options::StepOptions;
use crate::single_support::SingleSupport;
use crate::state::{join, split};
use crate::walking_cycle::{Touchdown, WalkingDomain, WalkingReset};
use biped_model::Model;
use nalgebra::SVector;

/// A completed step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step<const N: usize, const NE: usize> {
    /// Duration of the single-support phase \[s\].
    pub duration: f64,
    /// State just before impact.
    pub q_minus: SVector<f64, N>,
    /// Velocities just before impact.
    pub dq_minus: SVector<f64, N>,
    /// The impact (post-impact state relabelled, impulse, energy loss).
    pub impact: Impact<N, NE>,
    /// Step length: horizontal distance between the two contact points at impact \[m\].
    pub length: f64,
    /// How far the stance contact point rolled during the step \[m\].
    pub contact_travel: f64,
    /// How far the stance contact moves from this step's start to the next's:
    /// `contact_travel + length` \[m\]. The walker's progression per step.
    pub advance: f64,
    /// Right-hand-side evaluations used.
    pub rhs_evals: usize,
    /// The integrator's work: accepted and rejected steps, evaluations (docs/benchmarks.md).
    pub stats: crate::integrator::Stats,
    /// Size of the integrator's first accepted step \[s\]: the next step of a walk starts with
    /// it ([`StepOptions::integrator`]'s `h_initial`) instead of the starting-step heuristic.
    pub first_step_size: f64,
}

/// Simulate one step from the post-impact state `(q0, dq0)` (swing foot on the ground) until
/// touchdown and apply the impact map (docs/hybrid.md). `D` is the state dimension `2N`.
pub fn step<M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    closed_loop: &mut L,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
) -> Result<Step<N, NE>, StepFailure> {
    step_with::<M, L, N, NE, D>(model, closed_loop, q0, dq0, opts, None)
}

/// [`step`], calling `observer` with the dense output of every accepted integration step (the
/// last one cut at touchdown): for recording trajectories without allocation in the step.
/// The same step as [`step`]'s (test `unobserved_steps_equal_observed_ones`), which computes
/// DOP853's dense output only where the witnesses need it.
pub fn step_observed<
    M: Model<N, NE>,
    L: ClosedLoop<N>,
    const N: usize,
    const NE: usize,
    const D: usize,
>(
    model: &M,
    closed_loop: &mut L,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
    observer: &mut dyn FnMut(&DenseStep<D>),
) -> Result<Step<N, NE>, StepFailure> {
    step_with::<M, L, N, NE, D>(model, closed_loop, q0, dq0, opts, Some(observer))
}

fn step_with<M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    closed_loop: &mut L,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
    observer: Option<&mut dyn FnMut(&DenseStep<D>)>,
) -> Result<Step<N, NE>, StepFailure> {
    let mut cycle = OneDomain(SingleSupport::new(model, closed_loop, *opts));
    let cycle_opts = CycleOptions {
        integrator: opts.integrator,
        max_duration: opts.max_duration,
    };
    let x0 = join::<N, D>(q0, dq0);
    let run = match observer {
        Some(observe) => {
            let mut labelled = |_: WalkingDomain, d: &DenseStep<D>| observe(d);
            cycle::step(
                &mut cycle,
                WalkingDomain::SingleSupport,
                &x0,
                &cycle_opts,
                Some(&mut labelled),
            )?
        }
        None => cycle::step(
            &mut cycle,
            WalkingDomain::SingleSupport,
            &x0,
            &cycle_opts,
            None,
        )?,
    };
    let touchdown = run.last();
    let (q_minus, dq_minus) = split::<N, D>(&touchdown.x_end);
    let WalkingReset::Touchdown(Touchdown {
        impact,
        length,
        contact_travel,
        ..
    }) = touchdown.reset
    else {
        unreachable!("single support's only transition is touchdown")
    };
    Ok(Step {
        duration: touchdown.start + touchdown.duration,
        q_minus,
        dq_minus,
        impact,
        length,
        contact_travel,
        advance: contact_travel + length,
        rhs_evals: run.stats().rhs_evals,
        stats: run.stats(),
        first_step_size: run.first_step_size,
    })
}
