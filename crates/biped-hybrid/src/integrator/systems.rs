//! The systems and events an integration takes: `OdeSystem`, event functions and their specs.

use super::results::DenseStep;

use nalgebra::SVector;

// ---------------------------------------------------------------------------------------------
// Systems and events
// ---------------------------------------------------------------------------------------------

/// A first-order system `x' = f(t, x)` of fixed dimension `D`.
pub trait OdeSystem<const D: usize> {
    /// Error the right-hand side may report (e.g. a singular decoupling matrix); the integration
    /// stops with it ([`IntegrationError::Rhs`](super::IntegrationError::Rhs)).
    type Error;
    /// Evaluate `f(t, x)`.
    ///
    /// It is also called at trial stages of steps that may later be rejected, so an `Err` (or a
    /// non-finite value, which instead leads to a smaller step) can arise from a state the accepted
    /// trajectory never visits.
    fn rhs(&mut self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, Self::Error>;
}

impl<const D: usize, S: OdeSystem<D> + ?Sized> OdeSystem<D> for &mut S {
    type Error = S::Error;
    fn rhs(&mut self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, Self::Error> {
        (**self).rhs(t, x)
    }
}

/// Adapter turning an infallible closure `f(t, &x) -> x'` into an [`OdeSystem`].
#[derive(Clone, Copy, Debug)]
pub struct FnSystem<F>(pub F);

impl<const D: usize, F> OdeSystem<D> for FnSystem<F>
where
    F: FnMut(f64, &SVector<f64, D>) -> SVector<f64, D>,
{
    type Error = std::convert::Infallible;
    fn rhs(&mut self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, Self::Error> {
        Ok((self.0)(t, x))
    }
}

/// Which sign changes of an event function count as a crossing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From `g ≥ 0` to `g < 0` (e.g. a swing foot reaching the ground).
    Falling,
    /// From `g ≤ 0` to `g > 0`.
    Rising,
    /// Either of the above.
    Either,
}

/// Direction, arming and terminal flags of one event function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventSpec {
    /// Which crossings count.
    pub direction: Direction,
    /// If set, the event is inactive until its value has been observed strictly positive (at `t0`
    /// or at a sample point of an accepted step), and it is disarmed again after each firing.
    pub arm_when_positive: bool,
    /// If set, the first crossing stops the integration.
    pub terminal: bool,
    /// If set (the default), the event is also checked at the interior sample points of each
    /// step, so a double crossing inside one step is found. If not, it is bracketed between the
    /// step's end points only (for expensive functions that cannot cross twice within a step,
    /// such as contact forces); [`EventSet::sample_values`] then need not compute it.
    pub sampled: bool,
    /// How far from zero the event's value must stay at a step's interior sample points for the
    /// integrator to take those samples from the step's cubic Hermite interpolant (end points
    /// and their derivatives) instead of the method's dense output, which for DOP853 costs three
    /// more evaluations of the system. A step whose cubic samples come nearer than this, or
    /// cross, is sampled again on the dense output, so the result is the same as with the dense
    /// output whenever the margin exceeds the cubic's error in the event's value (choose it well
    /// above: docs/benchmarks.md). Infinite (the default): always the dense output. Only
    /// integrations without an observer ([`Integrator::integrate_unobserved`](super::Integrator::integrate_unobserved))
    /// screen, and only when every sampled event has a finite margin.
    pub screen_margin: f64,
}

impl EventSpec {
    /// A terminal, always-armed event.
    pub const fn terminal(direction: Direction) -> Self {
        Self {
            direction,
            arm_when_positive: false,
            terminal: true,
            sampled: true,
            screen_margin: f64::INFINITY,
        }
    }

    /// A non-terminal, always-armed event.
    pub const fn non_terminal(direction: Direction) -> Self {
        Self {
            direction,
            arm_when_positive: false,
            terminal: false,
            sampled: true,
            screen_margin: f64::INFINITY,
        }
    }

    /// The same event, bracketed between step end points only (see [`EventSpec::sampled`]).
    pub const fn endpoints_only(mut self) -> Self {
        self.sampled = false;
        self
    }

    /// The same event, its interior samples screened on the cubic interpolant while they stay
    /// `margin` or more from zero (see [`EventSpec::screen_margin`]).
    pub const fn screened_within(mut self, margin: f64) -> Self {
        self.screen_margin = margin;
        self
    }

    /// The same event, armed only after its value has been strictly positive.
    pub const fn armed_when_positive(mut self) -> Self {
        self.arm_when_positive = true;
        self
    }
}

/// A set of at most [`MAX_EVENTS`](super::MAX_EVENTS) event functions `g_i(t, x)`.
pub trait EventSet<const D: usize> {
    /// Number of event functions (at most [`MAX_EVENTS`](super::MAX_EVENTS)).
    fn len(&self) -> usize;
    /// Whether there are no event functions.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Write the values `g_i(t, x)` into `out[..len()]` (`out` has exactly `len()` entries).
    ///
    /// Called where the rate is not at hand: by the root finder locating an end-point-only
    /// event at points inside a step (a sampled event is located through
    /// [`EventSet::sample_values`]), so calls are not monotone in `t`; it should be a pure
    /// function of `(t, x)`. A non-finite value stops the integration
    /// ([`IntegrationError::NonFiniteEvent`](super::IntegrationError::NonFiniteEvent)).
    fn values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]);
    /// Values at the interior sample points of an accepted step (scuff detection) and where the
    /// root finder locates a sampled event: the sampled events' entries must equal
    /// [`EventSet::values`]. The default is [`EventSet::values`]; a set whose functions are
    /// expensive and cannot cross twice within a step may leave any value in the other entries
    /// (their crossings are bracketed between the step's end points).
    fn sample_values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        self.values(t, x, out)
    }
    /// Values at `t0` and at the end of an accepted step, where the integrator already has the
    /// rate `ẋ = f(t, x)`: a set whose functions need ẋ (contact forces need q̈) can take it from
    /// here instead of evaluating the system again. Must equal [`EventSet::values`]; the
    /// default calls it.
    fn values_with_rate(
        &mut self,
        t: f64,
        x: &SVector<f64, D>,
        rate: &SVector<f64, D>,
        out: &mut [f64],
    ) {
        let _ = rate;
        self.values(t, x, out)
    }
    /// Direction, arming and terminal flags of event `i`. Read once at the start of each
    /// integration.
    fn spec(&self, i: usize) -> EventSpec;
    /// Called for every located crossing, terminal or not, in time order, with the located time
    /// and the dense-output state there. The default does nothing.
    fn on_event(&mut self, i: usize, t: f64, x: &SVector<f64, D>) {
        let _ = (i, t, x);
    }
}

impl<const D: usize, E: EventSet<D> + ?Sized> EventSet<D> for &mut E {
    fn len(&self) -> usize {
        (**self).len()
    }
    fn values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        (**self).values(t, x, out)
    }
    fn sample_values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        (**self).sample_values(t, x, out)
    }
    fn values_with_rate(
        &mut self,
        t: f64,
        x: &SVector<f64, D>,
        rate: &SVector<f64, D>,
        out: &mut [f64],
    ) {
        (**self).values_with_rate(t, x, rate, out)
    }
    fn spec(&self, i: usize) -> EventSpec {
        (**self).spec(i)
    }
    fn on_event(&mut self, i: usize, t: f64, x: &SVector<f64, D>) {
        (**self).on_event(i, t, x)
    }
}

/// The empty event set.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoEvents;

impl<const D: usize> EventSet<D> for NoEvents {
    fn len(&self) -> usize {
        0
    }
    fn values(&mut self, _t: f64, _x: &SVector<f64, D>, _out: &mut [f64]) {}
    fn spec(&self, _i: usize) -> EventSpec {
        EventSpec::terminal(Direction::Either)
    }
}

/// A single event function given by a closure `g(t, &x) -> f64`.
#[derive(Clone, Copy, Debug)]
pub struct FnEvent<F> {
    /// Flags of the event.
    pub spec: EventSpec,
    /// The event function.
    pub g: F,
}

impl<F> FnEvent<F> {
    /// Wrap `g` with the given flags.
    pub const fn new(spec: EventSpec, g: F) -> Self {
        Self { spec, g }
    }
}

impl<const D: usize, F> EventSet<D> for FnEvent<F>
where
    F: FnMut(f64, &SVector<f64, D>) -> f64,
{
    fn len(&self) -> usize {
        1
    }
    fn values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        out[0] = (self.g)(t, x);
    }
    fn spec(&self, _i: usize) -> EventSpec {
        self.spec
    }
}

/// An observer that ignores every step.
pub fn no_observer<const D: usize>(_step: &DenseStep<D>) {}
