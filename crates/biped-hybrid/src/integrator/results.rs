//! What an integration returns: work counters, the located event, the solution and each accepted step's dense output.

use super::MAX_EVENTS;
use super::options::Method;

use nalgebra::SVector;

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
    /// Right-hand-side evaluations, including the starting-step heuristic and (for
    /// [`Method::DormandPrince853`]) the three dense-output stages of every accepted step.
    pub rhs_evals: usize,
    /// Evaluations of the event set (each evaluates all event functions).
    pub event_evals: usize,
}

/// A located event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventHit<const D: usize> {
    /// Index of the event in the [`EventSet`](super::EventSet).
    pub index: usize,
    /// Located time (see the module documentation for its side of the crossing).
    pub t: f64,
    /// State there, from the dense output.
    pub x: SVector<f64, D>,
    /// The other events whose crossings were located in the same step no more than the event
    /// tolerance after this one: simultaneous with it to the tolerance (the crossing reported
    /// is the earliest located; a caller that restarts at an event of its own, such as a
    /// breakpoint, must not lose these).
    pub simultaneous: [bool; MAX_EVENTS],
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
    /// Size of the first accepted step (zero if none was taken): a good `h_initial` for a
    /// similar integration from a similar start, such as the next step of a walk.
    pub h_first: f64,
    /// Number of located crossings of each event (terminal and non-terminal).
    pub event_counts: [usize; MAX_EVENTS],
}

/// Dense output of one accepted step: the continuous extension of the method, 4th order for
/// Dormand–Prince 5(4) (HNW I §II.6) and 7th order for DOP853 (HNW I §II.10, `dop853.f`).
///
/// With `θ = (t − t_start)/h` and `θ' = 1 − θ`, both are evaluated in Hairer's nested form
/// `u(θ) = r0 + θ (r1 + θ' (r2 + θ (r3 + θ' p(θ))))`, where `r0 = x_start`, `r1 = x_new − x_start`,
/// `r2 = h f_start − r1`, `r3 = r1 − h f_new − r2`, and
///
/// * Dormand–Prince 5(4): `p = r4 = h Σ d_i k_i`;
/// * DOP853: `p(θ) = r4 + θ (r5 + θ' (r6 + θ r7))` with `r4…r7 = h Σ d_{4…7,i} k_i` over the 16
///   stages.
///
/// It interpolates both end points and their derivatives. The representation is the same for
/// both methods (a fixed array of coefficient vectors, unused ones zero), so a `DenseStep` is
/// `Copy` and never allocates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenseStep<const D: usize> {
    pub(crate) t_start: f64,
    pub(crate) h: f64,
    pub(crate) t_end: f64,
    pub(crate) truncated: bool,
    pub(crate) method: Method,
    pub(crate) r: [SVector<f64, D>; 8],
    pub(crate) x_end: SVector<f64, D>,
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
    /// The method whose continuous extension this is.
    pub fn method(&self) -> Method {
        self.method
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
    #[inline]
    pub fn eval(&self, t: f64) -> SVector<f64, D> {
        match self.method {
            Method::DormandPrince54 => self.eval_dp54(t),
            Method::DormandPrince853 => self.eval_dop853(t),
        }
    }

    /// [`eval`](Self::eval) for a Dormand–Prince 5(4) step (the event machinery calls the
    /// method's own evaluation directly, without the dispatch).
    #[inline(always)]
    pub(crate) fn eval_dp54(&self, t: f64) -> SVector<f64, D> {
        let theta = (t - self.t_start) / self.h;
        let theta1 = 1.0 - theta;
        let [r0, r1, r2, r3, r4, ..] = &self.r;
        r0 + (r1 + (r2 + (r3 + r4 * theta1) * theta) * theta1) * theta
    }

    /// [`eval`](Self::eval) for a DOP853 step (`CONTD8` of `dop853.f`).
    #[inline(always)]
    pub(crate) fn eval_dop853(&self, t: f64) -> SVector<f64, D> {
        let theta = (t - self.t_start) / self.h;
        let theta1 = 1.0 - theta;
        let [r0, r1, r2, r3, r4, r5, r6, r7] = &self.r;
        let p = r4 + (r5 + (r6 + r7 * theta) * theta1) * theta;
        r0 + (r1 + (r2 + (r3 + p * theta1) * theta) * theta1) * theta
    }
}
