//! A walker: steps of one model under one closed loop, taken one at a time by the caller
//! (docs/hybrid.md, "Walkers").
//!
//! [`Walker::step`] takes the next step from the current post-impact state and, when it
//! completes, moves the state to the next step's start. The caller owns the loop: it may change
//! the closed loop between steps (a new draw of the variability, a new commanded motion) through
//! [`Walker::closed_loop`], and decides when to stop. Each step starts integrating with the
//! previous step's first step size: the steps are alike, and the starting-step heuristic's guess
//! was rejected in half the steps of a version-3 walk (docs/benchmarks.md, "Third round").

use crate::closed_loop::ClosedLoop;
use crate::integrator::DenseStep;
use crate::step::{Step, StepFailure, StepOptions, step, step_observed};
use biped_model::Model;
use nalgebra::SVector;

/// Steps of `model` under `closed_loop`, from a post-impact state. `D` is the state dimension
/// `2N`.
pub struct Walker<'m, M, L, const N: usize, const NE: usize, const D: usize> {
    model: &'m M,
    /// The closed loop the next step flows by (the caller may change it between steps).
    pub closed_loop: L,
    opts: StepOptions,
    q: SVector<f64, N>,
    dq: SVector<f64, N>,
    index: usize,
}

impl<'m, M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize, const D: usize>
    Walker<'m, M, L, N, NE, D>
{
    /// A walker at post-impact state `(q, q̇)`. A caller's `opts.integrator.h_initial` serves
    /// the first step only.
    pub fn new(
        model: &'m M,
        closed_loop: L,
        q: SVector<f64, N>,
        dq: SVector<f64, N>,
        opts: StepOptions,
    ) -> Self {
        Walker {
            model,
            closed_loop,
            opts,
            q,
            dq,
            index: 0,
        }
    }

    /// The model.
    pub fn model(&self) -> &'m M {
        self.model
    }

    /// The next step's start state (q⁺, q̇⁺).
    pub fn state(&self) -> (&SVector<f64, N>, &SVector<f64, N>) {
        (&self.q, &self.dq)
    }

    /// The next step's index (the number of steps completed).
    pub fn index(&self) -> usize {
        self.index
    }

    /// Take the next step. On success the walker moves to the next step's start; on failure
    /// it stays at the failed step's start.
    pub fn step(&mut self) -> Result<Step<N, NE>, StepFailure> {
        let result = step::<M, L, N, NE, D>(
            self.model,
            &mut self.closed_loop,
            &self.q,
            &self.dq,
            &self.opts,
        );
        self.advance(result)
    }

    /// [`Walker::step`], calling `observer` with the dense output of every accepted
    /// integration step ([`step_observed`]: the same step).
    pub fn step_observed(
        &mut self,
        observer: &mut dyn FnMut(&DenseStep<D>),
    ) -> Result<Step<N, NE>, StepFailure> {
        let result = step_observed::<M, L, N, NE, D>(
            self.model,
            &mut self.closed_loop,
            &self.q,
            &self.dq,
            &self.opts,
            observer,
        );
        self.advance(result)
    }

    fn advance(
        &mut self,
        result: Result<Step<N, NE>, StepFailure>,
    ) -> Result<Step<N, NE>, StepFailure> {
        let s = result?;
        self.q = s.impact.q_plus;
        self.dq = s.impact.dq_plus;
        self.index += 1;
        if s.first_step_size > 0.0 {
            self.opts.integrator.h_initial = Some(s.first_step_size);
        }
        Ok(s)
    }
}
