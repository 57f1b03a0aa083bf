//! The one walker: steps of any walking cycle, taken one at a time by the caller
//! (docs/hybrid.md, "Walkers").
//!
//! A walking cycle ([`WalkingCycle`]) runs from one heel strike to the next through its domains
//! (single support alone, or double support then single support). [`walking_step`] runs one
//! cycle and summarises it as a [`WalkingStep`]; [`Walker::step`] takes the next one from the
//! current post-impact state and, when it completes, moves to the next cycle's start: its state,
//! the domain its heel strike leads to, and the integrator's first step size (the steps are
//! alike, and the starting-step heuristic's guess was rejected in half the steps of a version-3
//! walk, docs/benchmarks.md, "Third round"). The caller owns the loop: it may change the
//! cycle's closed loops between steps through [`Walker::cycle`], and decides when to stop.

use crate::cycle::{self, Cycle, CycleOptions, CycleRun};
use crate::failure::StepFailure;
use crate::integrator::{DenseStep, Stats};
use crate::options::StepOptions;
use crate::state::{join, split};
use crate::walking_cycle::{Touchdown, WalkingDomain, WalkingReset};
use biped_model::Model;
use nalgebra::{SVector, Vector2};

/// A hybrid cycle of walking, heel strike to heel strike: its domains are [`WalkingDomain`]s,
/// its failures [`StepFailure`]s and its resets [`WalkingReset`]s; what a recorded step reads
/// besides the state is the ground's force on each foot under the domain's closed loop.
pub trait WalkingCycle<const N: usize, const NE: usize, const D: usize>:
    Cycle<D, Label = WalkingDomain, Failure = StepFailure, Reset = WalkingReset<N, NE>>
{
    /// The ground's force on the stance foot and on the other foot (zero where it is in the
    /// air), (tangential, normal) \[N\], at (q, q̇) at time `t` since the cycle began in
    /// domain `domain`, under that domain's closed loop; NaN where it cannot be evaluated.
    fn ground_reactions(
        &self,
        domain: WalkingDomain,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> (Vector2<f64>, Vector2<f64>);

    /// Whether the cycle has a finite double support (records then keep the other foot's
    /// force).
    fn has_double_support(&self) -> bool;

    /// A step of `duration` \[s\] completed and the walker moved to the next one (the legs
    /// relabelled): closed loops with state across steps (a device's leg role and clock) are
    /// told here ([`crate::ClosedLoop::step_completed`]). Default: nothing.
    fn step_completed(&mut self, _duration: f64) {}
}

/// One completed walking cycle, heel strike to heel strike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkingStep<const N: usize, const NE: usize> {
    /// Duration of the double support \[s\] (zero when the cycle started in single support).
    pub double_support_duration: f64,
    /// Duration of the single support \[s\].
    pub single_support_duration: f64,
    /// The state at lift-off (`None` without a double support).
    pub lift_off: Option<(SVector<f64, N>, SVector<f64, N>)>,
    /// The state just before the heel strike.
    pub q_minus: SVector<f64, N>,
    /// Its velocities.
    pub dq_minus: SVector<f64, N>,
    /// The heel strike.
    pub touchdown: Touchdown<N, NE>,
    /// How far the walker progressed: from the stance contact at the cycle's start to the new
    /// contact at heel strike \[m\] (both domains' rolling included).
    pub advance: f64,
    /// The integrator's work.
    pub stats: Stats,
    /// Its part in the double support (zero without one): where a two-domain step's work goes.
    pub double_support_stats: Stats,
    /// Size of the first accepted integration step \[s\].
    pub first_step_size: f64,
}

impl<const N: usize, const NE: usize> WalkingStep<N, NE> {
    /// Mean speed over the cycle: [`WalkingStep::advance`] over its duration \[m/s\].
    pub fn speed(&self) -> f64 {
        self.advance / self.duration()
    }

    /// The cycle's duration: the step period \[s\].
    pub fn duration(&self) -> f64 {
        self.double_support_duration + self.single_support_duration
    }

    /// The post-impact state: the next cycle's start.
    pub fn next_state(&self) -> (SVector<f64, N>, SVector<f64, N>) {
        (self.touchdown.impact.q_plus, self.touchdown.impact.dq_plus)
    }

    /// Where the next cycle starts: double support after a heel strike that kept both feet
    /// down, single support after a classical one.
    pub fn next_domain(&self) -> WalkingDomain {
        if self.touchdown.double_support.is_some() {
            WalkingDomain::DoubleSupport
        } else {
            WalkingDomain::SingleSupport
        }
    }
}

/// Run one cycle of `model`'s walking cycle `cycle` from the post-impact state `(q0, dq0)` in
/// domain `start`, calling `observer` (if any) with each domain's label and the dense output of
/// every accepted integration step (the last one cut at the crossing). Without an observer the
/// integrator computes its dense output only where the witnesses need it; the cycle is the
/// same. `D` is `2N`.
pub fn walking_step<
    M: Model<N, NE>,
    C: WalkingCycle<N, NE, D> + ?Sized,
    const N: usize,
    const NE: usize,
    const D: usize,
>(
    model: &M,
    cycle: &mut C,
    start: WalkingDomain,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
    observer: Option<&mut dyn FnMut(WalkingDomain, &DenseStep<D>)>,
) -> Result<WalkingStep<N, NE>, StepFailure> {
    let cycle_opts = CycleOptions {
        integrator: opts.integrator,
        max_duration: opts.max_duration,
    };
    let x0 = join::<N, D>(q0, dq0);
    let run: CycleRun<WalkingDomain, WalkingReset<N, NE>, D> =
        cycle::step(cycle, start, &x0, &cycle_opts, observer)?;
    let mut step = None;
    let (mut ds, mut ss, mut lift_off) = (0.0, 0.0, None);
    let mut ds_stats = Stats::default();
    for segment in run.segments() {
        match (segment.domain, segment.reset) {
            (WalkingDomain::DoubleSupport, _) => {
                ds += segment.duration;
                ds_stats = segment.stats;
                lift_off = Some(split::<N, D>(&segment.x_end));
            }
            (WalkingDomain::SingleSupport, WalkingReset::Touchdown(touchdown)) => {
                ss += segment.duration;
                let (q_minus, dq_minus) = split::<N, D>(&segment.x_end);
                step = Some((q_minus, dq_minus, touchdown));
            }
            (WalkingDomain::SingleSupport, WalkingReset::LiftOff) => {
                unreachable!("single support ends at touchdown")
            }
        }
    }
    let (q_minus, dq_minus, touchdown) = step.expect("a walking cycle closes at touchdown");
    let advance = model.swing_foot_bottom(&q_minus).x - model.stance_base(q0).x;
    Ok(WalkingStep {
        advance,
        double_support_duration: ds,
        single_support_duration: ss,
        lift_off,
        q_minus,
        dq_minus,
        touchdown,
        stats: run.stats(),
        double_support_stats: ds_stats,
        first_step_size: run.first_step_size,
    })
}

/// Steps of `model` on walking cycle `C`, from a post-impact state. `D` is the state
/// dimension `2N`.
pub struct Walker<'m, M, C, const N: usize, const NE: usize, const D: usize> {
    model: &'m M,
    /// The cycle the next step runs (the caller may change its closed loops between steps).
    pub cycle: C,
    opts: StepOptions,
    q: SVector<f64, N>,
    dq: SVector<f64, N>,
    start: WalkingDomain,
    index: usize,
}

impl<
    'm,
    M: Model<N, NE>,
    C: WalkingCycle<N, NE, D>,
    const N: usize,
    const NE: usize,
    const D: usize,
> Walker<'m, M, C, N, NE, D>
{
    /// A walker at post-impact state `(q, q̇)`, its first cycle starting in domain `start`. A
    /// caller's `opts.integrator.h_initial` serves the first step only.
    pub fn new(
        model: &'m M,
        cycle: C,
        q: SVector<f64, N>,
        dq: SVector<f64, N>,
        start: WalkingDomain,
        opts: StepOptions,
    ) -> Self {
        Walker {
            model,
            cycle,
            opts,
            q,
            dq,
            start,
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

    /// The domain the next step starts in.
    pub fn start_domain(&self) -> WalkingDomain {
        self.start
    }

    /// The next step's index (the number of steps completed).
    pub fn index(&self) -> usize {
        self.index
    }

    /// Take the next step. On success the walker moves to the next step's start; on failure
    /// it stays at the failed step's start.
    pub fn step(&mut self) -> Result<WalkingStep<N, NE>, StepFailure> {
        self.step_with(None)
    }

    /// [`Walker::step`], calling `observer` with each domain's label and the dense output of
    /// every accepted integration step ([`walking_step`]: the same step).
    pub fn step_observed(
        &mut self,
        observer: &mut dyn FnMut(WalkingDomain, &DenseStep<D>),
    ) -> Result<WalkingStep<N, NE>, StepFailure> {
        self.step_with(Some(observer))
    }

    fn step_with(
        &mut self,
        observer: Option<&mut dyn FnMut(WalkingDomain, &DenseStep<D>)>,
    ) -> Result<WalkingStep<N, NE>, StepFailure> {
        let s = walking_step::<M, C, N, NE, D>(
            self.model,
            &mut self.cycle,
            self.start,
            &self.q,
            &self.dq,
            &self.opts,
            observer,
        )?;
        (self.q, self.dq) = s.next_state();
        self.start = s.next_domain();
        self.index += 1;
        self.cycle.step_completed(s.duration());
        if s.first_step_size > 0.0 {
            self.opts.integrator.h_initial = Some(s.first_step_size);
        }
        Ok(s)
    }
}
