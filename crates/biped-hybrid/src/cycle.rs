//! One hybrid cycle: the domains run in turn from a start state until a witness closes the
//! cycle (docs/hybrid.md, "Domains").
//!
//! In each domain the flow is integrated with its witnesses as terminal events, plus one event
//! of the engine's own: the distance in phase to the domain's next breakpoint, where the
//! integration restarts (docs/hybrid.md, "Breakpoints"). A witness's crossing is a transition
//! (its reset, then the next domain or the end of the cycle) or a typed failure. Screening and
//! dense output work per domain as the integrator provides them.

use crate::domain::{Crossing, Domain, Evaluation, FlowError, FlowFailure};
use crate::integrator::{
    DenseStep, Direction, EventSet, EventSpec, Integrator, IntegratorOptions, OdeSystem, Stats,
};
use nalgebra::SVector;

/// Most restarts of the integration at breakpoints in one segment.
pub const MAX_BREAKPOINTS: usize = 8;

/// Most segments in one cycle: a cycle that has not closed after this many is a failure
/// ([`FlowFailure::TooManySegments`]), not an endless loop between two domains.
pub const MAX_SEGMENTS: usize = 8;

/// The breakpoint event's screening margin in phase ([`EventSpec::screen_margin`]): the
/// measured error of the cubic interpolant in the human walks is 3e-5 (docs/benchmarks.md).
pub const SCREEN_MARGIN_PHASE: f64 = 1e-3;

/// The domains of a cycle, by label.
pub trait Cycle<const D: usize> {
    /// The names of its domains.
    type Label: Copy + PartialEq + std::fmt::Debug;
    /// Its typed failures.
    type Failure: From<FlowFailure>;
    /// What its resets yield.
    type Reset;
    /// The domain named `label`.
    #[allow(clippy::type_complexity)]
    fn domain(
        &mut self,
        label: Self::Label,
    ) -> &mut dyn Domain<D, Label = Self::Label, Failure = Self::Failure, Reset = Self::Reset>;
}

/// A cycle of one domain (single support, a passive walker's step).
#[derive(Clone, Debug)]
pub struct OneDomain<Dom>(pub Dom);

impl<Dom: Domain<D>, const D: usize> Cycle<D> for OneDomain<Dom> {
    type Label = Dom::Label;
    type Failure = Dom::Failure;
    type Reset = Dom::Reset;
    fn domain(
        &mut self,
        _label: Self::Label,
    ) -> &mut dyn Domain<D, Label = Self::Label, Failure = Self::Failure, Reset = Self::Reset> {
        &mut self.0
    }
}

/// Limits of a cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleOptions {
    /// Integrator tolerances and limits (each domain's integration starts from them).
    pub integrator: IntegratorOptions,
    /// A cycle longer than this \[s\] is a failure ([`FlowFailure::TooLong`]).
    pub max_duration: f64,
}

/// One domain's part of a cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment<L, R, const D: usize> {
    /// The domain.
    pub domain: L,
    /// Time since the cycle's start at which the segment began \[s\].
    pub start: f64,
    /// Its duration \[s\].
    pub duration: f64,
    /// The witness that ended it.
    pub witness: &'static str,
    /// The state where that witness crossed (before the reset).
    pub x_end: SVector<f64, D>,
    /// What the reset yielded.
    pub reset: R,
    /// The integrator's work in this segment (its restarts at breakpoints included).
    pub stats: Stats,
}

/// A closed cycle.
#[derive(Clone, Debug)]
pub struct CycleRun<L, R, const D: usize> {
    segments: [Option<Segment<L, R, D>>; MAX_SEGMENTS],
    count: usize,
    /// The state after the closing reset: the next cycle's start.
    pub x_next: SVector<f64, D>,
    /// Size of the first accepted integration step \[s\] (zero if none): a good `h_initial` for
    /// the next, similar cycle.
    pub first_step_size: f64,
}

impl<L, R, const D: usize> CycleRun<L, R, D> {
    /// The segments in order.
    pub fn segments(&self) -> impl Iterator<Item = &Segment<L, R, D>> {
        self.segments[..self.count].iter().flatten()
    }
    /// The last segment (the one whose reset closed the cycle).
    pub fn last(&self) -> &Segment<L, R, D> {
        self.segments[self.count - 1]
            .as_ref()
            .expect("a closed cycle has a segment")
    }
    /// The integrator's work over all segments.
    pub fn stats(&self) -> Stats {
        let mut total = Stats::default();
        for segment in self.segments() {
            add_stats(&mut total, &segment.stats);
        }
        total
    }
    /// The cycle's duration \[s\].
    pub fn duration(&self) -> f64 {
        let last = self.last();
        last.start + last.duration
    }
}

/// The flow of a domain as the integrator's system.
struct FlowOf<'d, Dom: ?Sized>(&'d Dom);

impl<Dom: Domain<D> + ?Sized, const D: usize> OdeSystem<D> for FlowOf<'_, Dom> {
    type Error = FlowError;
    fn rhs(&mut self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, FlowError> {
        self.0.flow(t, x)
    }
}

/// A domain's witnesses and the breakpoint event after them.
struct WitnessesOf<'d, Dom: ?Sized> {
    domain: &'d Dom,
    /// How many witnesses (the breakpoint event's index).
    count: usize,
    /// The next breakpoint, if any.
    breakpoint: Option<f64>,
}

impl<Dom: ?Sized> WitnessesOf<'_, Dom> {
    /// The witnesses' values, then the distance in phase to the next breakpoint (falls through
    /// zero there).
    fn fill<const D: usize>(
        &self,
        t: f64,
        x: &SVector<f64, D>,
        evaluation: Evaluation<'_, D>,
        out: &mut [f64],
    ) where
        Dom: Domain<D>,
    {
        let phase = self
            .domain
            .witness_values(t, x, evaluation, &mut out[..self.count]);
        out[self.count] = match self.breakpoint {
            Some(b) => b - phase,
            None => 1.0,
        };
    }
}

impl<Dom: Domain<D> + ?Sized, const D: usize> EventSet<D> for WitnessesOf<'_, Dom> {
    fn len(&self) -> usize {
        self.count + 1
    }
    fn values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        self.fill(t, x, Evaluation::Full, out);
    }
    fn values_with_rate(
        &mut self,
        t: f64,
        x: &SVector<f64, D>,
        rate: &SVector<f64, D>,
        out: &mut [f64],
    ) {
        self.fill(t, x, Evaluation::WithRate(rate), out);
    }
    fn sample_values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        self.fill(t, x, Evaluation::Sampled, out);
    }
    fn spec(&self, i: usize) -> EventSpec {
        if i == self.count {
            return EventSpec::terminal(Direction::Falling).screened_within(SCREEN_MARGIN_PHASE);
        }
        self.domain.witnesses()[i].spec
    }
}

fn add_stats(total: &mut Stats, more: &Stats) {
    total.accepted += more.accepted;
    total.rejected += more.rejected;
    total.rhs_evals += more.rhs_evals;
    total.event_evals += more.event_evals;
}

/// Run `cycle` from state `x0` in domain `start` until a reset closes it, calling `observer`
/// (if any) with each domain's label and the dense output of every accepted integration step
/// (the last one cut at the crossing). Without an observer the integrator computes its dense
/// output only where the events need it; the cycle is the same.
pub fn step<C: Cycle<D> + ?Sized, const D: usize>(
    cycle: &mut C,
    start: C::Label,
    x0: &SVector<f64, D>,
    opts: &CycleOptions,
    mut observer: Option<&mut dyn FnMut(C::Label, &DenseStep<D>)>,
) -> Result<CycleRun<C::Label, C::Reset, D>, C::Failure> {
    let first = Integrator::new(opts.integrator).map_err(FlowFailure::Options)?;
    let mut segments: [Option<Segment<C::Label, C::Reset, D>>; MAX_SEGMENTS] =
        std::array::from_fn(|_| None);
    let mut first_step_size = 0.0;
    let mut last_h_next: f64;
    let (mut label, mut t, mut x) = (start, 0.0, *x0);
    let mut integrator = first;
    for count in 0..MAX_SEGMENTS {
        let domain = cycle.domain(label);
        domain.enter(t, &x);
        domain.check_entry(t, &x)?;
        let (entry, entry_t) = (x, t);
        let mut segment_stats = Stats::default();
        // The integration restarts at each breakpoint, so that no integration step straddles
        // one: the step-size control would otherwise reject several steps there.
        let mut restart = 0;
        let hit = loop {
            let breakpoint = if restart < MAX_BREAKPOINTS {
                domain.next_breakpoint(&x)
            } else {
                None
            };
            domain.start_segment(Some(&x));
            // A sampled closed loop: integrate to its next sample, at most to the step's bound.
            let sample_at = domain
                .next_sample(t)
                .filter(|&ts| ts > t && ts < opts.max_duration);
            let t_end = sample_at.unwrap_or(opts.max_duration);
            let count_witnesses = domain.witnesses().len();
            let shared: &dyn Domain<D, Label = _, Failure = _, Reset = _> = &*domain;
            let mut sys = FlowOf(shared);
            let mut events = WitnessesOf {
                domain: shared,
                count: count_witnesses,
                breakpoint,
            };
            let solution = match observer.as_deref_mut() {
                Some(observe) => integrator.integrate(
                    &mut sys,
                    &mut events,
                    t,
                    x,
                    t_end,
                    &mut |d: &DenseStep<D>| observe(label, d),
                ),
                None => integrator.integrate_unobserved(&mut sys, &mut events, t, x, t_end),
            };
            let sol = match solution {
                Ok(sol) => sol,
                Err(e) => {
                    domain.start_segment(None);
                    return Err(FlowFailure::of(e).into());
                }
            };
            if count == 0 && restart == 0 {
                first_step_size = sol.h_first;
            }
            add_stats(&mut segment_stats, &sol.stats);
            last_h_next = sol.h_next;
            // A witness that crossed with the breakpoint, to the event tolerance, is the
            // domain's event there: the restart would start past its crossing and miss it (a
            // periodic step's touchdown is at the mean motion's breakpoint s = 1).
            let event = sol.event.map(|mut hit| {
                if hit.index == count_witnesses
                    && let Some(i) = (0..count_witnesses).find(|&i| hit.simultaneous[i])
                {
                    hit.index = i;
                }
                hit
            });
            match event {
                Some(hit) if breakpoint.is_some() && hit.index == count_witnesses => {
                    (t, x) = (hit.t, hit.x);
                    let mut o = opts.integrator;
                    o.h_initial = Some(sol.h_next);
                    integrator = Integrator::new(o).map_err(FlowFailure::Options)?;
                    restart += 1;
                }
                Some(hit) => break hit,
                // The closed loop's sample: it acts there, and the integration goes on.
                None if sample_at.is_some() => {
                    (t, x) = (sol.t, sol.x);
                    domain.sample(t, &x);
                    let mut o = opts.integrator;
                    o.h_initial = Some(sol.h_next);
                    integrator = Integrator::new(o).map_err(FlowFailure::Options)?;
                }
                None => {
                    domain.start_segment(None);
                    return Err(FlowFailure::TooLong {
                        max_duration: opts.max_duration,
                    }
                    .into());
                }
            }
        };
        domain.start_segment(None);
        let witness = domain.witnesses()[hit.index];
        let next = match witness.crossing {
            Crossing::Failure(failure) => return Err(failure(hit.t)),
            Crossing::Transition { next } => next,
        };
        let (x_next, reset) = domain.reset(hit.index, hit.t, &hit.x, &entry)?;
        segments[count] = Some(Segment {
            domain: label,
            start: entry_t,
            duration: hit.t - entry_t,
            witness: witness.name,
            x_end: hit.x,
            reset,
            stats: segment_stats,
        });
        match next {
            None => {
                return Ok(CycleRun {
                    segments,
                    count: count + 1,
                    x_next,
                    first_step_size,
                });
            }
            Some(n) => {
                (label, t, x) = (n, hit.t, x_next);
                // The next domain starts with the step size the last one would have taken: a
                // transition inside the cycle (lift-off) leaves the state where it was, and a
                // fresh estimate cost a rejected step or two at every lift-off.
                let mut o = opts.integrator;
                o.h_initial = Some(last_h_next);
                integrator = Integrator::new(o).map_err(FlowFailure::Options)?;
            }
        }
    }
    Err(FlowFailure::TooManySegments { max: MAX_SEGMENTS }.into())
}
