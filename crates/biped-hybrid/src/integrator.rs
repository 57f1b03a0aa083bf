//! Adaptive explicit Runge–Kutta integration for hybrid (event-driven) simulation.
//!
//! # Method
//!
//! The integrator is the Dormand–Prince 5(4) embedded pair (J. R. Dormand & P. J. Prince, "A
//! family of embedded Runge–Kutta formulae", *J. Comput. Appl. Math.* 6 (1980) 19–26), with the
//! coefficients, the error estimate, the step-size controller, the starting-step heuristic and the
//! continuous extension of E. Hairer, S. P. Nørsett & G. Wanner, *Solving Ordinary Differential
//! Equations I*, 2nd ed., Springer 1993, §II.4 (error estimation, step-size selection, starting
//! step), §II.5 (the DOPRI5 tableau) and §II.6 (dense output), as implemented in their code
//! `DOPRI5`:
//!
//! * 7 stages, *first same as last* (FSAL): the 7th stage is the derivative at the new point, so an
//!   accepted step costs 6 right-hand-side evaluations. The 5th-order solution is propagated (local
//!   extrapolation); the embedded 4th-order one only serves the error estimate.
//! * Error norm: the **RMS norm** `err = sqrt(1/D · Σ (e_i / sc_i)²)` with the mixed scale
//!   `sc_i = atol + rtol · max(|x_i|, |x_new_i|)`; a step is accepted when `err ≤ 1`.
//! * Step-size controller: the PI ("Lund-stabilised") controller of `DOPRI5` (HNW II §IV.2),
//!   `h_new = h · safety · err^-(1/5 − 0.75 β) · err_prev^β`, with β = [`IntegratorOptions::pi_beta`]
//!   (β = 0 gives the classical I controller), clamped to `[fac_min, fac_max]·h`, and never
//!   increased directly after a rejection.
//! * Starting step: the heuristic of HNW I §II.4 ("Starting step size") unless
//!   [`IntegratorOptions::h_initial`] is given (it costs one extra evaluation).
//! * Dense output: the 4th-order continuous extension of `DOPRI5` (HNW I §II.6, coefficients
//!   `d1…d7` of Hairer's code), exposed per accepted step as a [`DenseStep`].
//!
//! A fixed-step mode ([`IntegratorOptions::fixed_step`]) takes steps of exactly `h_initial` without
//! error control (used to verify the order of the method).
//!
//! # Events
//!
//! Up to [`MAX_EVENTS`] event functions `g_i(t, x)` (an [`EventSet`]) are monitored. For every
//! accepted step `[t, t + h]` the event functions are evaluated on the dense output at
//! [`IntegratorOptions::event_samples`] equally spaced interior points and at the step's end, and
//! each consecutive pair of samples is checked for a sign change in the event's [`Direction`]:
//!
//! * *falling*: `g(a) ≥ 0` and `g(b) < 0` (the value becomes negative);
//! * *rising*: `g(a) ≤ 0` and `g(b) > 0` (the value becomes positive).
//!
//! The first bracketing pair is refined with the Illinois variant of regula falsi on the dense
//! output until the bracket is shorter than [`IntegratorOptions::event_tolerance`]; the reported
//! time is the bracket end *past* the crossing, so the event condition already holds there (for a
//! falling event `g(t_event) < 0` on the interpolant) and the root of the interpolant lies at most
//! `event_tolerance` earlier. Sampling the interior matters for hybrid walking: a swing foot that
//! scuffs the ground and lifts again within one step (`g` goes `+, −, +` between the step's end
//! points) would be invisible to end-point checks alone.
//!
//! An event with [`EventSpec::arm_when_positive`] is *armed* only once its value has been observed
//! strictly positive at a sample point; before that it cannot fire. This is how a swing-foot height,
//! which is zero at the start of a step, is prevented from triggering at `t0` or while the foot is
//! still on or below the ground before lift-off. A firing disarms such an event again.
//!
//! When several crossings fall in the same sample interval, they are handled in time order; the
//! earliest *terminal* event stops the integration at its located time with the state taken from
//! the dense output. Non-terminal events are reported through [`EventSet::on_event`] and counted in
//! [`Solution::event_counts`].
//!
//! **Limitation.** The sampling is a heuristic: a dip (or a positive excursion that would arm an
//! event) narrower than the sample spacing `h / (event_samples + 1)` can fall between two samples
//! and be missed, and two crossings between the same pair of samples cancel. Bound the step with
//! [`IntegratorOptions::h_max`] (or raise `event_samples`) to resolve the narrowest excursion that
//! matters. The location is exact for the interpolant, which is 4th-order accurate.
//!
//! # Allocation
//!
//! All workspace is fixed size (stage vectors `SVector<f64, D>`, event buffers
//! `[f64; MAX_EVENTS]`) and lives on the stack; nothing on the stepping path allocates. Only the
//! error path of [`IntegratorOptions::validate`] builds a `String`.
//!
//! # Example
//!
//! ```
//! use biped_hybrid::integrator::{
//!     integrate, no_observer, Direction, EventSpec, FnEvent, FnSystem, IntegratorOptions,
//! };
//! use nalgebra::Vector2;
//!
//! // Projectile: height and vertical velocity; stop when it hits the ground.
//! let mut sys = FnSystem(|_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -9.81));
//! let mut ground = FnEvent::new(EventSpec::terminal(Direction::Falling), |_t, x: &Vector2<f64>| x[0]);
//! let opts = IntegratorOptions::default();
//! let sol = integrate(&mut sys, &mut ground, 0.0, Vector2::new(1.0, 0.0), 10.0, &opts, &mut no_observer)
//!     .unwrap();
//! let hit = sol.event.unwrap();
//! assert!((hit.t - (2.0_f64 / 9.81).sqrt()).abs() < 1e-11);
//! ```

use nalgebra::SVector;
use thiserror::Error;

/// Maximum number of event functions an [`EventSet`] may report.
pub const MAX_EVENTS: usize = 8;

/// Largest allowed [`IntegratorOptions::event_samples`].
pub const MAX_EVENT_SAMPLES: usize = 1024;

// ---------------------------------------------------------------------------------------------
// Dormand–Prince 5(4) coefficients (Dormand & Prince 1980; HNW I, Table II.5.2).
// ---------------------------------------------------------------------------------------------

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights = last row of A (FSAL); b2 = b7 = 0.
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights b_i − b̂_i (5th minus embedded 4th order); e2 = 0.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (HNW I §II.6; Hairer's DOPRI5, d2 = 0).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// ---------------------------------------------------------------------------------------------
// Systems and events
// ---------------------------------------------------------------------------------------------

/// A first-order system `x' = f(t, x)` of fixed dimension `D`.
pub trait OdeSystem<const D: usize> {
    /// Error the right-hand side may report (e.g. a singular decoupling matrix); the integration
    /// stops with it ([`IntegrationError::Rhs`]).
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
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EventSpec {
    /// Which crossings count.
    pub direction: Direction,
    /// If set, the event is inactive until its value has been observed strictly positive (at `t0`
    /// or at a sample point of an accepted step), and it is disarmed again after each firing.
    pub arm_when_positive: bool,
    /// If set, the first crossing stops the integration.
    pub terminal: bool,
}

impl EventSpec {
    /// A terminal, always-armed event.
    pub const fn terminal(direction: Direction) -> Self {
        Self {
            direction,
            arm_when_positive: false,
            terminal: true,
        }
    }

    /// A non-terminal, always-armed event.
    pub const fn non_terminal(direction: Direction) -> Self {
        Self {
            direction,
            arm_when_positive: false,
            terminal: false,
        }
    }

    /// The same event, armed only after its value has been strictly positive.
    pub const fn armed_when_positive(mut self) -> Self {
        self.arm_when_positive = true;
        self
    }
}

/// A set of at most [`MAX_EVENTS`] event functions `g_i(t, x)`.
pub trait EventSet<const D: usize> {
    /// Number of event functions (at most [`MAX_EVENTS`]).
    fn len(&self) -> usize;
    /// Whether there are no event functions.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Write the values `g_i(t, x)` into `out[..len()]` (`out` has exactly `len()` entries).
    ///
    /// Called at `t0`, at the sample points and end of every accepted step, and by the root
    /// finder at points inside a step, so calls are not monotone in `t`; it should be a pure
    /// function of `(t, x)`. A non-finite value stops the integration
    /// ([`IntegrationError::NonFiniteEvent`]).
    fn values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]);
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

// ---------------------------------------------------------------------------------------------
// Options and errors
// ---------------------------------------------------------------------------------------------

/// Tolerances and limits of the integrator. Check them with [`IntegratorOptions::validate`]
/// (done by [`Integrator::new`] and [`integrate`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegratorOptions {
    /// Relative tolerance, `≥ 0` and finite (default `1e-8`).
    pub rtol: f64,
    /// Absolute tolerance, `≥ 0` and finite; `rtol + atol > 0` (default `1e-10`).
    pub atol: f64,
    /// First step size; `None` chooses it automatically (HNW I §II.4). Required in fixed-step mode.
    pub h_initial: Option<f64>,
    /// Smallest step allowed, `≥ 0` (default 0). A rejected step at the minimum stops the
    /// integration with [`IntegrationError::StepUnderflow`]. The effective minimum is never below
    /// `16 ε max(|t|, |t_end|)`, where time can no longer be resolved.
    pub h_min: f64,
    /// Largest step allowed, `> 0`, may be `+∞` (default `+∞`). Also bounds the width of an event
    /// excursion that sampling can miss (see the module documentation).
    pub h_max: f64,
    /// Maximum number of step attempts, accepted plus rejected, `≥ 1` (default 100 000).
    pub max_steps: usize,
    /// Width in time to which event crossings are located, `> 0` and finite (default `1e-12`).
    pub event_tolerance: f64,
    /// Number of interior sample points per accepted step at which the event functions are
    /// evaluated on the dense output, `0..=MAX_EVENT_SAMPLES` (default 6).
    pub event_samples: usize,
    /// Safety factor of the step-size controller, in `(0, 1]` (default 0.9).
    pub safety: f64,
    /// Smallest factor by which one step may shrink the step size, in `(0, 1)` (default 0.2).
    pub fac_min: f64,
    /// Largest factor by which one step may grow the step size, in `(1, 100]` (default 10).
    pub fac_max: f64,
    /// β of the PI controller, in `[0, 0.2]`; 0 gives the I controller (default 0.04, as `DOPRI5`).
    pub pi_beta: f64,
    /// Fixed-step mode: every step is exactly `h_initial` (the last one is shortened, or stretched
    /// by at most 1 %, to end on `t_end`), accepted without error control; `h_min`, `h_max`,
    /// `rtol`, `atol` and the controller are ignored (default `false`).
    pub fixed_step: bool,
}

impl Default for IntegratorOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_initial: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            event_tolerance: 1e-12,
            event_samples: 6,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            pi_beta: 0.04,
            fixed_step: false,
        }
    }
}

/// An option outside its allowed range.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("invalid integrator option `{field}` = {value}: must be {allowed}")]
pub struct OptionsError {
    /// Name of the offending field of [`IntegratorOptions`].
    pub field: &'static str,
    /// Its value, formatted.
    pub value: String,
    /// The allowed range.
    pub allowed: &'static str,
}

fn check(
    ok: bool,
    field: &'static str,
    value: impl std::fmt::Debug,
    allowed: &'static str,
) -> Result<(), OptionsError> {
    if ok {
        Ok(())
    } else {
        Err(OptionsError {
            field,
            value: format!("{value:?}"),
            allowed,
        })
    }
}

impl IntegratorOptions {
    /// Check every field against its allowed range; the error names the first offending field.
    pub fn validate(&self) -> Result<(), OptionsError> {
        let finite_nonneg = |v: f64| v.is_finite() && v >= 0.0;
        check(
            finite_nonneg(self.rtol),
            "rtol",
            self.rtol,
            "finite and >= 0",
        )?;
        check(
            finite_nonneg(self.atol),
            "atol",
            self.atol,
            "finite and >= 0",
        )?;
        check(
            self.rtol + self.atol > 0.0,
            "atol",
            self.atol,
            "> 0 when rtol = 0 (rtol + atol must be positive)",
        )?;
        if let Some(h) = self.h_initial {
            check(
                h.is_finite() && h > 0.0,
                "h_initial",
                h,
                "finite and > 0, or None",
            )?;
        }
        check(
            finite_nonneg(self.h_min),
            "h_min",
            self.h_min,
            "finite and >= 0",
        )?;
        check(self.h_max > 0.0, "h_max", self.h_max, "> 0 (may be +inf)")?;
        check(self.h_max >= self.h_min, "h_max", self.h_max, ">= h_min")?;
        check(self.max_steps >= 1, "max_steps", self.max_steps, ">= 1")?;
        check(
            self.event_tolerance.is_finite() && self.event_tolerance > 0.0,
            "event_tolerance",
            self.event_tolerance,
            "finite and > 0",
        )?;
        check(
            self.event_samples <= MAX_EVENT_SAMPLES,
            "event_samples",
            self.event_samples,
            "in 0..=1024 (MAX_EVENT_SAMPLES)",
        )?;
        check(
            self.safety > 0.0 && self.safety <= 1.0,
            "safety",
            self.safety,
            "in (0, 1]",
        )?;
        check(
            self.fac_min > 0.0 && self.fac_min < 1.0,
            "fac_min",
            self.fac_min,
            "in (0, 1)",
        )?;
        check(
            self.fac_max > 1.0 && self.fac_max <= 100.0,
            "fac_max",
            self.fac_max,
            "in (1, 100]",
        )?;
        check(
            (0.0..=0.2).contains(&self.pi_beta),
            "pi_beta",
            self.pi_beta,
            "in [0, 0.2]",
        )?;
        if self.fixed_step {
            check(
                self.h_initial.is_some(),
                "h_initial",
                self.h_initial,
                "set (Some(h) with h > 0) when fixed_step is true",
            )?;
        }
        Ok(())
    }
}

/// Why an integration failed. `E` is the right-hand side's error type.
#[derive(Debug, Error)]
pub enum IntegrationError<E> {
    /// The options failed [`IntegratorOptions::validate`].
    #[error("invalid integrator options: {0}")]
    InvalidOptions(#[from] OptionsError),
    /// `t0` or `t_end` is not finite, or `t_end < t0` (backward integration is not supported).
    #[error("invalid time interval: t0 = {t0}, t_end = {t_end} (need finite t0 <= t_end)")]
    InvalidInterval {
        /// Start time.
        t0: f64,
        /// End time.
        t_end: f64,
    },
    /// The event set reports more than [`MAX_EVENTS`] functions.
    #[error("the event set has {len} event functions; at most {max} are supported")]
    TooManyEvents {
        /// Reported number of events.
        len: usize,
        /// [`MAX_EVENTS`].
        max: usize,
    },
    /// The right-hand side returned an error.
    #[error("right-hand side failed at t = {t}")]
    Rhs {
        /// Time of the failing evaluation (possibly a trial stage).
        t: f64,
        /// The error it returned.
        #[source]
        source: E,
    },
    /// The initial state, or the right-hand side at an accepted state, is not finite, or a
    /// non-finite trial step persisted down to the minimum step size. `t` is the last finite
    /// accepted time.
    #[error("non-finite state or derivative at t = {t}")]
    NonFinite {
        /// Last accepted time with a finite state.
        t: f64,
    },
    /// An event function returned NaN or ±∞.
    #[error("event function {index} returned a non-finite value at t = {t}")]
    NonFiniteEvent {
        /// Index of the event.
        index: usize,
        /// Time of the evaluation.
        t: f64,
    },
    /// A step at the minimum step size was rejected by the error control.
    #[error(
        "step size underflow at t = {t}: step h = {h} rejected at the minimum step size {h_min}"
    )]
    StepUnderflow {
        /// Last accepted time.
        t: f64,
        /// The rejected step size.
        h: f64,
        /// The effective minimum step size there.
        h_min: f64,
    },
    /// [`IntegratorOptions::max_steps`] attempts did not reach `t_end`.
    #[error("maximum number of steps ({max_steps}) exceeded at t = {t}")]
    MaxSteps {
        /// Last accepted time.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
}

// ---------------------------------------------------------------------------------------------
// Results
// ---------------------------------------------------------------------------------------------

/// Work counters of one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps (error too large or non-finite trial).
    pub rejected: usize,
    /// Right-hand-side evaluations, including the starting-step heuristic.
    pub rhs_evals: usize,
    /// Evaluations of the event set (each evaluates all event functions).
    pub event_evals: usize,
}

/// A located event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventHit<const D: usize> {
    /// Index of the event in the [`EventSet`].
    pub index: usize,
    /// Located time (see the module documentation for its side of the crossing).
    pub t: f64,
    /// State there, from the dense output.
    pub x: SVector<f64, D>,
}

/// Outcome of a successful integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<const D: usize> {
    /// Final time: `t_end`, or the time of the terminal event.
    pub t: f64,
    /// Final state.
    pub x: SVector<f64, D>,
    /// The terminal event that stopped the integration, if any.
    pub event: Option<EventHit<D>>,
    /// Work counters.
    pub stats: Stats,
    /// Step size the controller proposes for continuing from `t` (usable as `h_initial`).
    pub h_next: f64,
    /// Number of located crossings of each event (terminal and non-terminal).
    pub event_counts: [usize; MAX_EVENTS],
}

/// Dense output of one accepted step: the 4th-order continuous extension of Dormand–Prince 5(4)
/// (HNW I §II.6).
///
/// With `θ = (t − t_start)/h` and `θ' = 1 − θ`,
/// `u(θ) = r0 + θ (r1 + θ' (r2 + θ (r3 + θ' r4)))`, where `r0 = x_start`, `r1 = x_new − x_start`,
/// `r2 = h k1 − r1`, `r3 = r1 − h k7 − r2`, `r4 = h Σ d_i k_i`. It interpolates both end points and
/// their derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenseStep<const D: usize> {
    t_start: f64,
    h: f64,
    t_end: f64,
    truncated: bool,
    r: [SVector<f64, D>; 5],
    x_end: SVector<f64, D>,
}

impl<const D: usize> DenseStep<D> {
    /// Start of the step.
    pub fn t_start(&self) -> f64 {
        self.t_start
    }
    /// End of the valid range: the step's end, or the located time of the terminal event that
    /// cut it short.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// Full size of the step the polynomial was built on (`t_end − t_start` unless truncated).
    pub fn h(&self) -> f64 {
        self.h
    }
    /// Whether a terminal event cut this step short.
    pub fn is_truncated(&self) -> bool {
        self.truncated
    }
    /// State at [`t_start`](Self::t_start).
    pub fn x_start(&self) -> &SVector<f64, D> {
        &self.r[0]
    }
    /// State at [`t_end`](Self::t_end): the Runge–Kutta solution, or for a truncated step the
    /// dense-output state at the event.
    pub fn x_end(&self) -> &SVector<f64, D> {
        &self.x_end
    }
    /// Evaluate the interpolant at `t`. Meant for `t` in `[t_start, t_end]`; outside it the
    /// polynomial is extrapolated without any accuracy guarantee.
    pub fn eval(&self, t: f64) -> SVector<f64, D> {
        let theta = (t - self.t_start) / self.h;
        let theta1 = 1.0 - theta;
        let [r0, r1, r2, r3, r4] = &self.r;
        r0 + (r1 + (r2 + (r3 + r4 * theta1) * theta) * theta1) * theta
    }
}

// ---------------------------------------------------------------------------------------------
// Integrator
// ---------------------------------------------------------------------------------------------

/// Dormand–Prince 5(4) integrator with validated options. Cheap to copy; all step workspace is on
/// the stack of [`Integrator::integrate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integrator {
    opts: IntegratorOptions,
}

/// Integrate `sys` from `(t0, x0)` to `t_end` or to the first terminal event, calling `observer`
/// after every accepted step. Validates `opts` on each call; see [`Integrator`] to validate once.
pub fn integrate<const D: usize, S, E, O>(
    sys: &mut S,
    events: &mut E,
    t0: f64,
    x0: SVector<f64, D>,
    t_end: f64,
    opts: &IntegratorOptions,
    observer: &mut O,
) -> Result<Solution<D>, IntegrationError<S::Error>>
where
    S: OdeSystem<D> + ?Sized,
    E: EventSet<D> + ?Sized,
    O: FnMut(&DenseStep<D>) + ?Sized,
{
    Integrator::new(*opts)?.integrate(sys, events, t0, x0, t_end, observer)
}

fn all_finite<const D: usize>(v: &SVector<f64, D>) -> bool {
    v.iter().all(|c| c.is_finite())
}

/// RMS norm of `e` scaled by `atol + rtol·max(|x|, |y|)` (HNW I eq. (II.4.11)).
fn error_norm<const D: usize>(
    e: &SVector<f64, D>,
    x: &SVector<f64, D>,
    y: &SVector<f64, D>,
    atol: f64,
    rtol: f64,
) -> f64 {
    if D == 0 {
        return 0.0;
    }
    let mut sum = 0.0;
    for i in 0..D {
        let sc = atol + rtol * x[i].abs().max(y[i].abs());
        let r = if sc > 0.0 {
            e[i] / sc
        } else if e[i] == 0.0 {
            0.0
        } else {
            f64::INFINITY
        };
        sum += r * r;
    }
    (sum / D as f64).sqrt()
}

impl Integrator {
    /// Validate `opts` and build the integrator.
    pub fn new(opts: IntegratorOptions) -> Result<Self, OptionsError> {
        opts.validate()?;
        Ok(Self { opts })
    }

    /// The options.
    pub fn options(&self) -> &IntegratorOptions {
        &self.opts
    }

    /// Integrate `sys` from `(t0, x0)` to `t_end` (`t_end ≥ t0`) or to the first terminal event.
    ///
    /// `observer` is called after every accepted step with its dense output (for the step cut
    /// short by a terminal event, after truncation to the event time). Nothing on this path
    /// allocates.
    pub fn integrate<const D: usize, S, E, O>(
        &self,
        sys: &mut S,
        events: &mut E,
        t0: f64,
        x0: SVector<f64, D>,
        t_end: f64,
        observer: &mut O,
    ) -> Result<Solution<D>, IntegrationError<S::Error>>
    where
        S: OdeSystem<D> + ?Sized,
        E: EventSet<D> + ?Sized,
        O: FnMut(&DenseStep<D>) + ?Sized,
    {
        let o = &self.opts;
        if !(t0.is_finite() && t_end.is_finite() && t_end >= t0) {
            return Err(IntegrationError::InvalidInterval { t0, t_end });
        }
        let n_ev = events.len();
        if n_ev > MAX_EVENTS {
            return Err(IntegrationError::TooManyEvents {
                len: n_ev,
                max: MAX_EVENTS,
            });
        }
        if !all_finite(&x0) {
            return Err(IntegrationError::NonFinite { t: t0 });
        }
        let mut stats = Stats::default();
        let mut ev = EventState::new(events, n_ev, t0, &x0, &mut stats)?;
        if t_end == t0 {
            return Ok(Solution {
                t: t0,
                x: x0,
                event: None,
                stats,
                h_next: o.h_initial.unwrap_or(0.0),
                event_counts: ev.counts,
            });
        }

        let mut rhs = |stats: &mut Stats, t: f64, x: &SVector<f64, D>| {
            stats.rhs_evals += 1;
            sys.rhs(t, x)
                .map_err(|source| IntegrationError::Rhs { t, source })
        };

        let mut k1 = rhs(&mut stats, t0, &x0)?;
        if !all_finite(&k1) {
            return Err(IntegrationError::NonFinite { t: t0 });
        }

        // Below this step size time itself is no longer resolved (or the user's h_min is hit).
        let floor_at = |t: f64| o.h_min.max(16.0 * f64::EPSILON * t.abs().max(t_end.abs()));
        let h_fixed = o.h_initial.unwrap_or(t_end - t0);
        let mut h = if o.fixed_step {
            h_fixed
        } else {
            let h = match o.h_initial {
                Some(h) => h,
                None => initial_step(&mut rhs, &mut stats, t0, &x0, &k1, t_end - t0, o)?,
            };
            h.min(o.h_max).max(floor_at(t0))
        };
        let mut t = t0;
        let mut x = x0;

        // PI controller state (DOPRI5): previous accepted error, exponent 1/5 − 0.75 β.
        let expo1 = 0.2 - 0.75 * o.pi_beta;
        let mut err_old = 1e-4_f64;
        let mut prev_rejected = false;

        loop {
            if stats.accepted + stats.rejected >= o.max_steps {
                return Err(IntegrationError::MaxSteps {
                    t,
                    max_steps: o.max_steps,
                });
            }
            // Land exactly on t_end: take the remainder if it is at most 1 % more than the
            // planned step (avoids a sliver of a last step), but never exceed h_max in adaptive
            // mode beyond rounding.
            let remaining = t_end - t;
            let last =
                remaining <= 1.01 * h && (o.fixed_step || remaining <= o.h_max * (1.0 + 1e-9));
            if last {
                h = remaining;
            }
            let t_new = if last { t_end } else { t + h };

            let k2 = rhs(&mut stats, t + C2 * h, &(x + k1 * (A21 * h)))?;
            let k3 = rhs(&mut stats, t + C3 * h, &(x + (k1 * A31 + k2 * A32) * h))?;
            let k4 = rhs(
                &mut stats,
                t + C4 * h,
                &(x + (k1 * A41 + k2 * A42 + k3 * A43) * h),
            )?;
            let k5 = rhs(
                &mut stats,
                t + C5 * h,
                &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
            )?;
            let k6 = rhs(
                &mut stats,
                t_new,
                &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
            )?;
            let x_new = x + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
            let k7 = rhs(&mut stats, t_new, &x_new)?;
            let finite = all_finite(&x_new) && all_finite(&k7);
            let mut h_next: f64;

            if o.fixed_step {
                if !finite {
                    return Err(IntegrationError::NonFinite { t });
                }
                h_next = h_fixed;
            } else {
                let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
                let floor = floor_at(t);
                if !finite || !all_finite(&e) {
                    // A trial stage left the domain or overflowed: retry with a smaller step;
                    // if that is impossible the non-finiteness is genuine.
                    stats.rejected += 1;
                    if h <= floor {
                        return Err(IntegrationError::NonFinite { t });
                    }
                    h = (h * o.fac_min).max(floor);
                    prev_rejected = true;
                    continue;
                }
                let err = error_norm(&e, &x, &x_new, o.atol, o.rtol);
                let fac11 = err.powf(expo1);
                if err <= 1.0 {
                    // Lund stabilisation: divide by err_old^β (HNW II §IV.2, DOPRI5).
                    let fac = (fac11 / err_old.powf(o.pi_beta) / o.safety)
                        .clamp(1.0 / o.fac_max, 1.0 / o.fac_min);
                    h_next = h / fac;
                    if prev_rejected {
                        // Do not grow right after a rejection (HNW I §II.4).
                        h_next = h_next.min(h);
                    }
                    h_next = h_next.min(o.h_max).max(o.h_min);
                    err_old = err.max(1e-4);
                    prev_rejected = false;
                } else {
                    stats.rejected += 1;
                    if h <= floor {
                        return Err(IntegrationError::StepUnderflow { t, h, h_min: floor });
                    }
                    h = (h / (fac11 / o.safety).min(1.0 / o.fac_min)).max(floor);
                    prev_rejected = true;
                    continue;
                }
            }

            // Accepted.
            stats.accepted += 1;
            let ydiff = x_new - x;
            let bspl = k1 * h - ydiff;
            let mut dense = DenseStep {
                t_start: t,
                h,
                t_end: t_new,
                truncated: false,
                r: [
                    x,
                    ydiff,
                    bspl,
                    ydiff - k7 * h - bspl,
                    (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h,
                ],
                x_end: x_new,
            };

            if n_ev > 0
                && let Some(hit) = ev.process_step(events, &dense, &x_new, o, &mut stats)?
            {
                dense.t_end = hit.t;
                dense.x_end = hit.x;
                dense.truncated = true;
                observer(&dense);
                return Ok(Solution {
                    t: hit.t,
                    x: hit.x,
                    event: Some(hit),
                    stats,
                    h_next,
                    event_counts: ev.counts,
                });
            }
            observer(&dense);

            t = t_new;
            x = x_new;
            k1 = k7; // FSAL
            if last {
                return Ok(Solution {
                    t,
                    x,
                    event: None,
                    stats,
                    h_next,
                    event_counts: ev.counts,
                });
            }
            h = h_next;
        }
    }
}

/// Starting step size, HNW I §II.4 (algorithm "(a)–(f)") with exponent 1/5, as in `DOPRI5`.
fn initial_step<const D: usize, Er>(
    rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
    stats: &mut Stats,
    t0: f64,
    x0: &SVector<f64, D>,
    f0: &SVector<f64, D>,
    span: f64,
    o: &IntegratorOptions,
) -> Result<f64, Er> {
    // Components with a zero scale (atol = 0 and x = 0) are left out of these rough norms.
    let norm = |v: &SVector<f64, D>| {
        let mut s = 0.0;
        for i in 0..D {
            let sc = o.atol + o.rtol * x0[i].abs();
            if sc > 0.0 {
                s += (v[i] / sc).powi(2);
            }
        }
        (s / D.max(1) as f64).sqrt()
    };
    let d0 = norm(x0);
    let d1 = norm(f0);
    let mut h0 = 0.01 * d0 / d1;
    if d0 < 1e-5 || d1 < 1e-5 || !(h0.is_finite() && h0 > 0.0) {
        h0 = 1e-6;
    }
    h0 = h0.min(o.h_max).min(span);
    let f1 = rhs(stats, t0 + h0, &(x0 + f0 * h0))?;
    if !all_finite(&f1) {
        return Ok(h0);
    }
    let d2 = norm(&(f1 - f0)) / h0;
    let dmax = d1.max(d2);
    let h1 = if dmax <= 1e-15 || !dmax.is_finite() {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dmax).powf(0.2)
    };
    Ok((100.0 * h0).min(h1).min(o.h_max).min(span))
}

// ---------------------------------------------------------------------------------------------
// Event bookkeeping
// ---------------------------------------------------------------------------------------------

struct EventState {
    n: usize,
    specs: [EventSpec; MAX_EVENTS],
    armed: [bool; MAX_EVENTS],
    /// Values at the end of the last accepted step.
    g: [f64; MAX_EVENTS],
    counts: [usize; MAX_EVENTS],
}

/// For a crossing between values `ga` and `gb` in `dir`, the sign σ making `σ g` fall from
/// `≥ 0` to `< 0`.
fn crossing(dir: Direction, ga: f64, gb: f64) -> Option<f64> {
    let falling = ga >= 0.0 && gb < 0.0;
    let rising = ga <= 0.0 && gb > 0.0;
    match dir {
        Direction::Falling if falling => Some(1.0),
        Direction::Rising if rising => Some(-1.0),
        Direction::Either if falling => Some(1.0),
        Direction::Either if rising => Some(-1.0),
        _ => None,
    }
}

fn eval_events<const D: usize, E: EventSet<D> + ?Sized, Er>(
    events: &mut E,
    n: usize,
    t: f64,
    x: &SVector<f64, D>,
    out: &mut [f64; MAX_EVENTS],
    stats: &mut Stats,
) -> Result<(), IntegrationError<Er>> {
    stats.event_evals += 1;
    events.values(t, x, &mut out[..n]);
    match out[..n].iter().position(|g| !g.is_finite()) {
        Some(index) => Err(IntegrationError::NonFiniteEvent { index, t }),
        None => Ok(()),
    }
}

impl EventState {
    fn new<const D: usize, E: EventSet<D> + ?Sized, Er>(
        events: &mut E,
        n: usize,
        t0: f64,
        x0: &SVector<f64, D>,
        stats: &mut Stats,
    ) -> Result<Self, IntegrationError<Er>> {
        let mut s = EventState {
            n,
            specs: [EventSpec::terminal(Direction::Either); MAX_EVENTS],
            armed: [false; MAX_EVENTS],
            g: [0.0; MAX_EVENTS],
            counts: [0; MAX_EVENTS],
        };
        if n == 0 {
            return Ok(s);
        }
        eval_events(events, n, t0, x0, &mut s.g, stats)?;
        for i in 0..n {
            s.specs[i] = events.spec(i);
            s.armed[i] = !s.specs[i].arm_when_positive || s.g[i] > 0.0;
        }
        Ok(s)
    }

    /// Scan one accepted step for crossings; report non-terminal ones and return the earliest
    /// terminal one.
    fn process_step<const D: usize, E: EventSet<D> + ?Sized, Er>(
        &mut self,
        events: &mut E,
        dense: &DenseStep<D>,
        x_new: &SVector<f64, D>,
        o: &IntegratorOptions,
        stats: &mut Stats,
    ) -> Result<Option<EventHit<D>>, IntegrationError<Er>> {
        let n = self.n;
        let m = o.event_samples;
        let mut ta = dense.t_start;
        let mut ga = self.g;
        let mut gb = [0.0; MAX_EVENTS];
        for j in 1..=m + 1 {
            let (tb, xb) = if j == m + 1 {
                (dense.t_end, *x_new)
            } else {
                let tb = dense.t_start + dense.h * (j as f64 / (m + 1) as f64);
                (tb, dense.eval(tb))
            };
            eval_events(events, n, tb, &xb, &mut gb, stats)?;

            // Crossings in [ta, tb], located and sorted by time (ties: lower index first).
            let mut found = [(0.0_f64, 0_usize); MAX_EVENTS];
            let mut nf = 0;
            for i in 0..n {
                if !self.armed[i] {
                    continue;
                }
                if let Some(sigma) = crossing(self.specs[i].direction, ga[i], gb[i]) {
                    let tr = locate(
                        events,
                        n,
                        i,
                        sigma,
                        (ta, ga[i]),
                        (tb, gb[i]),
                        dense,
                        o,
                        stats,
                    )?;
                    let mut k = nf;
                    while k > 0 && found[k - 1].0 > tr {
                        found[k] = found[k - 1];
                        k -= 1;
                    }
                    found[k] = (tr, i);
                    nf += 1;
                }
            }
            for &(tr, i) in &found[..nf] {
                self.counts[i] += 1;
                let xr = if tr == tb { xb } else { dense.eval(tr) };
                events.on_event(i, tr, &xr);
                if self.specs[i].terminal {
                    return Ok(Some(EventHit {
                        index: i,
                        t: tr,
                        x: xr,
                    }));
                }
                if self.specs[i].arm_when_positive {
                    self.armed[i] = false;
                }
            }
            for i in 0..n {
                if gb[i] > 0.0 {
                    self.armed[i] = true;
                }
            }
            ta = tb;
            ga = gb;
        }
        self.g = ga;
        Ok(None)
    }
}

/// Illinois regula falsi on `u = σ g_i` along the dense output, keeping `u(a) ≥ 0 > u(b)`, until
/// `b − a ≤ event_tolerance`; returns `b` (the first point known to be past the crossing).
fn locate<const D: usize, E: EventSet<D> + ?Sized, Er>(
    events: &mut E,
    n: usize,
    i: usize,
    sigma: f64,
    (mut a, ga): (f64, f64),
    (mut b, gb): (f64, f64),
    dense: &DenseStep<D>,
    o: &IntegratorOptions,
    stats: &mut Stats,
) -> Result<f64, IntegrationError<Er>> {
    let tol = o.event_tolerance;
    let (mut ua, mut ub) = (sigma * ga, sigma * gb);
    let mut buf = [0.0; MAX_EVENTS];
    // Which end was replaced last: +1 = a, −1 = b.
    let mut side = 0;
    for iter in 0..200 {
        if b - a <= tol {
            break;
        }
        let mid = 0.5 * (a + b);
        // Regula falsi (ub < 0 ≤ ua, so the denominator is negative) kept at least tol/2 inside
        // the bracket so that it shrinks by at least that much; plain bisection as a fallback.
        let mut t = if iter < 60 {
            (b - ub * (b - a) / (ub - ua)).clamp(a + 0.5 * tol, b - 0.5 * tol)
        } else {
            mid
        };
        if !(t > a && t < b) {
            t = mid;
            if !(t > a && t < b) {
                break; // bracket at floating-point resolution
            }
        }
        eval_events(events, n, t, &dense.eval(t), &mut buf, stats)?;
        let u = sigma * buf[i];
        if u < 0.0 {
            b = t;
            ub = u;
            if side == -1 {
                ua *= 0.5; // a retained twice: Illinois modification
            }
            side = -1;
        } else {
            a = t;
            ua = u;
            if side == 1 {
                ub *= 0.5;
            }
            side = 1;
        }
    }
    Ok(b)
}
