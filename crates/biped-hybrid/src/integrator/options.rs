//! Options of an integration, their checks, and the errors an integration reports.

use super::MAX_EVENT_SAMPLES;

use thiserror::Error;

// ---------------------------------------------------------------------------------------------
// Options and errors
// ---------------------------------------------------------------------------------------------

/// The Runge–Kutta method (see the module documentation for the details of each).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Method {
    /// Dormand–Prince 5(4) as in Hairer's `DOPRI5`: order 5 with an embedded order-4 error
    /// estimate, 4th-order dense output, 6 evaluations per step (FSAL). The default; the cheaper
    /// choice at moderate tolerances.
    #[default]
    DormandPrince54,
    /// Dormand–Prince 8(5,3) as in Hairer's `DOP853`: order 8 with embedded order-5 and order-3
    /// error estimates, 7th-order dense output, 11 evaluations per rejected and 15 per accepted
    /// step (12 for the step, 3 for the dense output). Far fewer steps at tight tolerances.
    DormandPrince853,
}

impl Method {
    /// Classical order of the propagated solution (5 or 8).
    pub const fn order(self) -> u32 {
        match self {
            Method::DormandPrince54 => 5,
            Method::DormandPrince853 => 8,
        }
    }

    /// Order of the continuous extension [`DenseStep::eval`](super::DenseStep::eval) (4 or 7): its error on a step of
    /// size `h` is `O(h^(order + 1))`.
    pub const fn dense_order(self) -> u32 {
        match self {
            Method::DormandPrince54 => 4,
            Method::DormandPrince853 => 7,
        }
    }
}

/// Tolerances and limits of the integrator. Check them with [`IntegratorOptions::validate`]
/// (done by [`Integrator::new`](super::Integrator::new) and [`integrate`](super::integrate)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegratorOptions {
    /// The Runge–Kutta pair (default [`Method::DormandPrince54`]). All other options apply to
    /// both methods.
    pub method: Method,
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
            method: Method::DormandPrince54,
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

pub(crate) fn check(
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
    /// The event set reports more than [`MAX_EVENTS`](super::MAX_EVENTS) functions.
    #[error("the event set has {len} event functions; at most {max} are supported")]
    TooManyEvents {
        /// Reported number of events.
        len: usize,
        /// [`MAX_EVENTS`](super::MAX_EVENTS).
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
