//! The walking cycle with a finite double support: heel strike to heel strike, double support
//! then single support (docs/hybrid.md, "Double support").
//!
//! The cycle starts just after a heel strike, legs relabelled, in double support; the trailing
//! foot's lift-off leads to single support, whose touchdown (the next heel strike, both feet
//! kept down where that is physical) closes the cycle. Where the heel strike cannot keep the
//! trailing foot down, the classical impact applies and the next cycle starts in single support
//! (a double support of zero length), as [`WalkingStep::next_domain`] says.

use crate::closed_loop::ClosedLoop;
use crate::cycle::{self, Cycle, CycleOptions, CycleRun};
use crate::domain::{Domain, Evaluation, Witness};
use crate::double_support::{ConstrainedLoop, DoubleSupport};
use crate::integrator::{DenseStep, Stats};
use crate::step::{SingleSupport, StepFailure, StepOptions, Touchdown, WalkingDomain, join, split};
use biped_model::Model;
use nalgebra::SVector;

/// What the resets of a walking cycle yield.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WalkingReset<const N: usize, const NE: usize> {
    /// The trailing foot left the ground (identity reset).
    LiftOff,
    /// Heel strike.
    Touchdown(Touchdown<N, NE>),
}

/// Single support inside a walking cycle: its touchdown's reset as a [`WalkingReset`].
struct InCycle<'m, M, L, const N: usize, const NE: usize>(SingleSupport<'m, M, L, N, NE>);

impl<M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize, const D: usize> Domain<D>
    for InCycle<'_, M, L, N, NE>
{
    type Label = WalkingDomain;
    type Failure = StepFailure;
    type Reset = WalkingReset<N, NE>;
    fn label(&self) -> WalkingDomain {
        Domain::<D>::label(&self.0)
    }
    fn witnesses(&self) -> &[Witness<WalkingDomain, StepFailure>] {
        Domain::<D>::witnesses(&self.0)
    }
    fn flow(&self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, String> {
        self.0.flow(t, x)
    }
    fn witness_values(
        &self,
        t: f64,
        x: &SVector<f64, D>,
        evaluation: Evaluation<'_, D>,
        out: &mut [f64],
    ) -> f64 {
        self.0.witness_values(t, x, evaluation, out)
    }
    fn enter(&mut self, t: f64, x: &SVector<f64, D>) {
        Domain::<D>::enter(&mut self.0, t, x)
    }
    fn check_entry(&self, t: f64, x: &SVector<f64, D>) -> Result<(), StepFailure> {
        self.0.check_entry(t, x)
    }
    fn reset(
        &self,
        witness: usize,
        t: f64,
        x: &SVector<f64, D>,
        entry: &SVector<f64, D>,
    ) -> Result<(SVector<f64, D>, WalkingReset<N, NE>), StepFailure> {
        let (x, touchdown) = self.0.reset(witness, t, x, entry)?;
        Ok((x, WalkingReset::Touchdown(touchdown)))
    }
    fn next_breakpoint(&self, x: &SVector<f64, D>) -> Option<f64> {
        self.0.next_breakpoint(x)
    }
    fn start_segment(&mut self, x: Option<&SVector<f64, D>>) {
        self.0.start_segment(x)
    }
}

/// The two domains of a walking cycle of model `M`: double support under closed loop `Ld`,
/// single support under `Ls`.
pub struct Walking<'m, M, Ld, Ls, const N: usize, const NE: usize> {
    double: DoubleSupport<'m, M, Ld, N, NE>,
    single: InCycle<'m, M, Ls, N, NE>,
}

impl<
    'm,
    M: Model<N, NE>,
    Ld: ConstrainedLoop<N>,
    Ls: ClosedLoop<N>,
    const N: usize,
    const NE: usize,
> Walking<'m, M, Ld, Ls, N, NE>
{
    /// The cycle, with the double support's back-stop at `max_progress`
    /// ([`DoubleSupport::with_max_progress`]).
    pub fn new(model: &'m M, double: Ld, single: Ls, opts: StepOptions, max_progress: f64) -> Self {
        Walking {
            double: DoubleSupport::new(model, double, opts).with_max_progress(max_progress),
            single: InCycle(SingleSupport::new(model, single, opts).with_double_support()),
        }
    }

    /// The double-support domain.
    pub fn double_support(&self) -> &DoubleSupport<'m, M, Ld, N, NE> {
        &self.double
    }

    /// The single-support domain.
    pub fn single_support(&self) -> &SingleSupport<'m, M, Ls, N, NE> {
        &self.single.0
    }
}

impl<
    M: Model<N, NE>,
    Ld: ConstrainedLoop<N>,
    Ls: ClosedLoop<N>,
    const N: usize,
    const NE: usize,
    const D: usize,
> Cycle<D> for Walking<'_, M, Ld, Ls, N, NE>
{
    type Label = WalkingDomain;
    type Failure = StepFailure;
    type Reset = WalkingReset<N, NE>;
    fn domain(
        &mut self,
        label: WalkingDomain,
    ) -> &mut dyn Domain<D, Label = WalkingDomain, Failure = StepFailure, Reset = WalkingReset<N, NE>>
    {
        match label {
            WalkingDomain::DoubleSupport => &mut self.double,
            WalkingDomain::SingleSupport => &mut self.single,
        }
    }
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

/// Run one walking cycle from the post-impact state `(q0, dq0)` in domain `start`, calling
/// `observer` (if any) with each domain's label and dense output. `D` is `2N`.
pub fn walking_step<
    M: Model<N, NE>,
    Ld: ConstrainedLoop<N>,
    Ls: ClosedLoop<N>,
    const N: usize,
    const NE: usize,
    const D: usize,
>(
    cycle: &mut Walking<'_, M, Ld, Ls, N, NE>,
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
    for segment in run.segments() {
        match (segment.domain, segment.reset) {
            (WalkingDomain::DoubleSupport, _) => {
                ds += segment.duration;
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
    let model = cycle.single.0.model();
    let advance = model.swing_foot_bottom(&q_minus).x - model.stance_base(q0).x;
    Ok(WalkingStep {
        advance,
        double_support_duration: ds,
        single_support_duration: ss,
        lift_off,
        q_minus,
        dq_minus,
        touchdown,
        stats: run.stats,
        first_step_size: run.first_step_size,
    })
}
