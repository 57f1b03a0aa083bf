//! Adaptive explicit Runge–Kutta integration for hybrid (event-driven) simulation.
//!
//! # Methods
//!
//! Two embedded pairs are available, chosen with [`IntegratorOptions::method`] ([`Method`]). Both
//! share the driver: tolerances and error scale, PI step-size controller, starting-step heuristic,
//! step bounds, fixed-step mode, the event machinery below and the [`DenseStep`] handed to the
//! observer.
//!
//! ## Dormand–Prince 5(4) (default)
//!
//! The Dormand–Prince 5(4) embedded pair (J. R. Dormand & P. J. Prince, "A family of embedded
//! Runge–Kutta formulae", *J. Comput. Appl. Math.* 6 (1980) 19–26), with the coefficients, the
//! error estimate, the step-size controller, the starting-step heuristic and the continuous
//! extension of E. Hairer, S. P. Nørsett & G. Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, §II.4 (error estimation, step-size selection, starting step), §II.5
//! (the DOPRI5 tableau) and §II.6 (dense output), as implemented in their code `DOPRI5`:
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
//!   `d1…d7` of Hairer's code), exposed per accepted step as a [`DenseStep`]; it costs no extra
//!   evaluation.
//!
//! Cost: 2 evaluations at the start (1 with `h_initial`), then 6 per step attempt.
//!
//! ## Dormand–Prince 8(5,3)
//!
//! The 8th-order method of Dormand & Prince (P. J. Prince & J. R. Dormand, "High order embedded
//! Runge–Kutta formulae", *J. Comput. Appl. Math.* 7 (1981) 67–75) in the form of Hairer's code
//! `DOP853` (HNW I §II.10 and the 1996/2002 `dop853.f`, from which the coefficients are taken
//! digit for digit):
//!
//! * 12 stages give the 8th-order solution, which is propagated. The derivative at the new point
//!   is evaluated only once a step is accepted and becomes the first stage of the next step (the
//!   FSAL-like reuse of `dop853.f`), so a rejected step costs 11 evaluations and an accepted one 12,
//!   plus the dense output below.
//! * Error estimate: two embedded estimates, of order 5 (`e5 = h Σ er_i k_i`) and order 3
//!   (`e3 = h (Σ b_i k_i − bhh1 k1 − bhh2 k9 − bhh3 k12)`), combined as in `dop853.f` into
//!   `err = ‖e5‖² / sqrt(‖e5‖² + 0.01 ‖e3‖²)` with the same RMS norm and scale as above. For small
//!   steps `err ≈ 10 ‖e5‖² / ‖e3‖ = O(h⁸)`, hence the controller exponent 1/8; the 3rd-order term
//!   makes the estimate more reliable for large steps (HNW I §II.10).
//! * Step-size controller: the same PI controller with the exponents of `dop853.f`,
//!   `h_new = h · safety · err^-(1/8 − 0.2 β) · err_prev^β`, the same `safety`, `fac_min`,
//!   `fac_max`, `pi_beta`, `h_min`, `h_max` options and the same no-growth-after-rejection rule.
//!   (The defaults are those of `DOPRI5`; `dop853.f` itself defaults to `fac_min = 0.333`,
//!   `fac_max = 6`, β = 0.)
//! * Starting step: the same heuristic with exponent 1/8.
//! * Dense output: the 7th-order continuous extension of `dop853.f` (coefficients `d4…d7`), which
//!   needs 3 further stages (14–16) per accepted step. They are always computed (the observer and
//!   the event functions both need the interpolant), so an accepted step costs 15 evaluations in
//!   all, 3 of them (20 %) for the dense output. They are counted in [`Stats::rhs_evals`].
//!
//! Cost: 2 evaluations at the start (1 with `h_initial`), then 15 per accepted and 11 per rejected
//! step. With 2.5 times the evaluations per step, DOP853 pays off from moderate tolerances on,
//! because the step size scales like `tol^(1/8)` instead of `tol^(1/5)`: on the smooth problems
//! of the tests and benchmarks it needs fewer evaluations from about `1e-6` and is 2–5 times
//! faster at `1e-8…1e-10` (it also has far fewer steps, so less per-step and event overhead);
//! at loose tolerances (`1e-4`) DP5(4) is cheaper. Neither path has stiffness detection.
//!
//! ## Fixed-step mode
//!
//! A fixed-step mode ([`IntegratorOptions::fixed_step`]) takes steps of exactly `h_initial` without
//! error control (used to verify the order of the methods).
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
//! matters. The location is exact for the interpolant, which is 4th-order accurate with DP5(4) and
//! 7th-order accurate with DOP853.
//!
//! **Screening on the cubic.** DOP853's dense output costs three evaluations of the system per
//! step beyond the step itself. [`Integrator::integrate_unobserved`] (no observer wants the dense
//! output) first samples a step's events on the cubic Hermite interpolant of its end points and
//! their derivatives, which is free; if no armed event crosses and every sampled event stays at
//! least its [`EventSpec::screen_margin`] from zero, the step is passed, with the same arming
//! decisions the dense output would give (their values differ by less than the margin). Otherwise
//! the three stages are evaluated and the step is sampled and located on the dense output as
//! always. Where the margins exceed the cubic's error, the result is bit for bit that of
//! [`Integrator::integrate`].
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

mod dop853;
#[cfg(test)]
mod dop853_tests;
mod dopri5;
mod driver;
mod events;
mod norm;
mod options;
mod results;
mod scheme;
mod systems;

pub use driver::{Integrator, integrate};
pub use options::{IntegrationError, IntegratorOptions, Method, OptionsError};
pub use results::{DenseStep, EventHit, Solution, Stats};
pub use systems::{
    Direction, EventSet, EventSpec, FnEvent, FnSystem, NoEvents, OdeSystem, no_observer,
};

/// Maximum number of event functions an [`EventSet`] may report.
pub const MAX_EVENTS: usize = 8;

/// Largest allowed [`IntegratorOptions::event_samples`].
pub const MAX_EVENT_SAMPLES: usize = 1024;
