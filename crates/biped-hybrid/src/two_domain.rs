//! The two-domain walking cycle: heel strike to heel strike, double support then single support
//! (docs/hybrid.md, "Double support").
//!
//! The cycle starts just after a heel strike, legs relabelled, in double support; the trailing
//! foot's lift-off leads to single support, whose touchdown (the next heel strike, both feet
//! kept down where that is physical) closes the cycle. Where the heel strike cannot keep the
//! trailing foot down, the classical impact applies and the next cycle starts in single support
//! (a double support of zero length), as [`crate::walker::WalkingStep::next_domain`] says.

use crate::closed_loop::ClosedLoop;
use crate::constrained_loop::ConstrainedLoop;
use crate::cycle::Cycle;
use crate::domain::Domain;
use crate::double_support::DoubleSupport;
use crate::failure::StepFailure;
use crate::options::StepOptions;
use crate::single_support::SingleSupport;
use crate::walker::WalkingCycle;
use crate::walking_cycle::{WalkingDomain, WalkingReset};
use biped_model::Model;
use nalgebra::{SVector, Vector2};

/// The two domains of a walking cycle of model `M`: double support under closed loop `Ld`,
/// single support under `Ls`.
pub struct TwoDomainCycle<'m, M, Ld, Ls, const N: usize, const NE: usize> {
    double: DoubleSupport<'m, M, Ld, N, NE>,
    single: SingleSupport<'m, M, Ls, N, NE>,
}

impl<
    'm,
    M: Model<N, NE>,
    Ld: ConstrainedLoop<N>,
    Ls: ClosedLoop<N>,
    const N: usize,
    const NE: usize,
> TwoDomainCycle<'m, M, Ld, Ls, N, NE>
{
    /// The cycle, with the double support's back-stop at `max_progress`
    /// ([`DoubleSupport::with_max_progress`]).
    pub fn new(model: &'m M, double: Ld, single: Ls, opts: StepOptions, max_progress: f64) -> Self {
        TwoDomainCycle {
            double: DoubleSupport::new(model, double, opts).with_max_progress(max_progress),
            single: SingleSupport::new(model, single, opts).with_double_support(),
        }
    }

    /// The cycle with the heel strike's trailing-pull tolerance at `tolerance`
    /// ([`SingleSupport::with_trailing_pull_tolerance`]; `f64::NEG_INFINITY`: every double
    /// support of zero length, the classical impact at every heel strike).
    pub fn with_trailing_pull_tolerance(mut self, tolerance: f64) -> Self {
        self.single = self.single.with_trailing_pull_tolerance(tolerance);
        self
    }

    /// The double-support domain.
    pub fn double_support(&self) -> &DoubleSupport<'m, M, Ld, N, NE> {
        &self.double
    }

    /// The single-support domain.
    pub fn single_support(&self) -> &SingleSupport<'m, M, Ls, N, NE> {
        &self.single
    }
}

impl<
    M: Model<N, NE>,
    Ld: ConstrainedLoop<N>,
    Ls: ClosedLoop<N>,
    const N: usize,
    const NE: usize,
    const D: usize,
> Cycle<D> for TwoDomainCycle<'_, M, Ld, Ls, N, NE>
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

impl<
    M: Model<N, NE>,
    Ld: ConstrainedLoop<N>,
    Ls: ClosedLoop<N>,
    const N: usize,
    const NE: usize,
    const D: usize,
> WalkingCycle<N, NE, D> for TwoDomainCycle<'_, M, Ld, Ls, N, NE>
{
    fn ground_reactions(
        &self,
        domain: WalkingDomain,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> (Vector2<f64>, Vector2<f64>) {
        let nan = Vector2::new(f64::NAN, f64::NAN);
        match domain {
            WalkingDomain::DoubleSupport => self
                .double
                .forces(q, dq)
                .map_or((nan, nan), |(_, f)| (f.leading, f.trailing)),
            WalkingDomain::SingleSupport => (
                self.single
                    .closed_loop
                    .acceleration_at(t, q, dq)
                    .map_or(nan, |a| self.single.model().ground_reaction(q, dq, &a)),
                Vector2::zeros(),
            ),
        }
    }

    fn has_double_support(&self) -> bool {
        true
    }

    /// Both domains' closed loops are told (each keeps its own state across steps).
    fn step_completed(&mut self, duration: f64) {
        self.double.closed_loop.step_completed(duration);
        self.single.closed_loop.step_completed(duration);
    }
}
