//! The integrator: step-size control, the accepted-step loop, dense output to the observer, and event location.

use super::MAX_EVENTS;
use super::dop853::Dop853;
use super::dopri5::Dp54;
use super::events::EventState;
use super::norm::all_finite;
use super::options::{IntegrationError, IntegratorOptions, Method, OptionsError};
use super::results::{DenseStep, Solution, Stats};
use super::scheme::Scheme;
use super::systems::{EventSet, OdeSystem};

use nalgebra::SVector;

// ---------------------------------------------------------------------------------------------
// Integrator
// ---------------------------------------------------------------------------------------------

/// Embedded Runge–Kutta integrator (Dormand–Prince 5(4) or 8(5,3), see [`Method`]) with validated
/// options. Cheap to copy; all step workspace is on the stack of [`Integrator::integrate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integrator {
    pub(crate) opts: IntegratorOptions,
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
        // One monomorphised driver per method: no per-stage dispatch on the hot path.
        match self.opts.method {
            Method::DormandPrince54 => {
                self.run::<D, Dp54, S, E, O>(sys, events, t0, x0, t_end, Some(observer))
            }
            Method::DormandPrince853 => {
                self.run::<D, Dop853, S, E, O>(sys, events, t0, x0, t_end, Some(observer))
            }
        }
    }

    /// [`Integrator::integrate`] without an observer. With nobody to see the dense output, a
    /// DOP853 step computes it (three more evaluations of the system) only when its events need
    /// it: when every sampled event has a finite [`EventSpec::screen_margin`](super::EventSpec::screen_margin),
    /// a step whose events stay clear of zero by their margins on the cubic Hermite interpolant
    /// is passed on that (docs/benchmarks.md). The result is the same as
    /// [`Integrator::integrate`]'s while the margins hold, with one difference: a step whose
    /// skipped dense-output stages would have been non-finite (or failed) is not rejected for
    /// them.
    pub fn integrate_unobserved<const D: usize, S, E>(
        &self,
        sys: &mut S,
        events: &mut E,
        t0: f64,
        x0: SVector<f64, D>,
        t_end: f64,
    ) -> Result<Solution<D>, IntegrationError<S::Error>>
    where
        S: OdeSystem<D> + ?Sized,
        E: EventSet<D> + ?Sized,
    {
        type Unseen<const D: usize> = fn(&DenseStep<D>);
        match self.opts.method {
            Method::DormandPrince54 => {
                self.run::<D, Dp54, S, E, Unseen<D>>(sys, events, t0, x0, t_end, None)
            }
            Method::DormandPrince853 => {
                self.run::<D, Dop853, S, E, Unseen<D>>(sys, events, t0, x0, t_end, None)
            }
        }
    }

    /// The driver shared by both methods: validation, starting step, controller, events.
    pub(crate) fn run<const D: usize, M, S, E, O>(
        &self,
        sys: &mut S,
        events: &mut E,
        t0: f64,
        x0: SVector<f64, D>,
        t_end: f64,
        mut observer: Option<&mut O>,
    ) -> Result<Solution<D>, IntegrationError<S::Error>>
    where
        M: Scheme<D>,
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
        if t_end == t0 {
            let ev = EventState::new(events, n_ev, t0, &x0, None, &mut stats)?;
            return Ok(Solution {
                t: t0,
                x: x0,
                event: None,
                stats,
                h_next: o.h_initial.unwrap_or(0.0),
                h_first: 0.0,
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
        // The events at t0 take the rate just computed (contact forces need it).
        let mut ev = EventState::new(events, n_ev, t0, &x0, Some(&k1), &mut stats)?;
        // Every accepted step's dense output is computed when someone looks at it; else only
        // when the events need it (see `integrate_unobserved`).
        let dense_always =
            !M::DENSE_NEEDS_STAGES || observer.is_some() || (n_ev > 0 && !ev.screenable());

        // Below this step size time itself is no longer resolved (or the user's h_min is hit).
        let floor_at = |t: f64| o.h_min.max(16.0 * f64::EPSILON * t.abs().max(t_end.abs()));
        let h_fixed = o.h_initial.unwrap_or(t_end - t0);
        let mut h = if o.fixed_step {
            h_fixed
        } else {
            let h = match o.h_initial {
                Some(h) => h,
                None => initial_step(
                    &mut rhs,
                    &mut stats,
                    t0,
                    &x0,
                    &k1,
                    t_end - t0,
                    M::METHOD.order(),
                    o,
                )?,
            };
            h.min(o.h_max).max(floor_at(t0))
        };
        let mut t = t0;
        let mut x = x0;

        // PI controller state (DOPRI5 / DOP853): previous accepted error, exponent α0 − α1 β.
        let expo1 = M::EXPONENT.0 - M::EXPONENT.1 * o.pi_beta;
        let mut err_old = 1e-4_f64;
        let mut h_first = 0.0;
        let mut prev_rejected = false;
        // A trial stage left the domain or overflowed: retry with a smaller step; if that is
        // impossible the non-finiteness is genuine.
        let shrink_non_finite = |h: f64, floor: f64, t: f64| {
            if h <= floor {
                Err(IntegrationError::NonFinite { t })
            } else {
                Ok((h * o.fac_min).max(floor))
            }
        };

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

            let trial = M::trial(&mut rhs, &mut stats, t, t_new, h, &x, &k1, o)?;
            // Error of the step (for the PI controller) and the proposed next step size.
            let (err, h_next) = if o.fixed_step {
                if !trial.finite {
                    return Err(IntegrationError::NonFinite { t });
                }
                (0.0, h_fixed)
            } else {
                let floor = floor_at(t);
                if !trial.finite {
                    stats.rejected += 1;
                    h = shrink_non_finite(h, floor, t)?;
                    prev_rejected = true;
                    continue;
                }
                let err = trial.err;
                let fac11 = err.powf(expo1);
                if err > 1.0 {
                    stats.rejected += 1;
                    if h <= floor {
                        return Err(IntegrationError::StepUnderflow { t, h, h_min: floor });
                    }
                    h = (h / (fac11 / o.safety).min(1.0 / o.fac_min)).max(floor);
                    prev_rejected = true;
                    continue;
                }
                // Lund stabilisation: divide by err_old^β (HNW II §IV.2, DOPRI5, DOP853).
                let fac = (fac11 / err_old.powf(o.pi_beta) / o.safety)
                    .clamp(1.0 / o.fac_max, 1.0 / o.fac_min);
                let mut h_next = h / fac;
                if prev_rejected {
                    // Do not grow right after a rejection (HNW I §II.4).
                    h_next = h_next.min(h);
                }
                (err, h_next.min(o.h_max).max(o.h_min))
            };

            // Accepted by the error test: derivative at the new point and dense output (for
            // DOP853 its cubic part first; the rest when needed, below).
            let x_new = trial.x_new;
            let completed = match M::complete_end(&mut rhs, &mut stats, t_new, h, &x, &k1, &trial)?
            {
                Some((k_new, r)) => {
                    let mut dense = DenseStep {
                        t_start: t,
                        h,
                        t_end: t_new,
                        truncated: false,
                        method: M::METHOD,
                        r,
                        x_end: x_new,
                    };
                    let mut complete_dense = |dense: &mut DenseStep<D>, stats: &mut Stats| {
                        M::complete_dense(
                            &mut rhs,
                            stats,
                            t,
                            h,
                            &x,
                            &k1,
                            &trial,
                            &k_new,
                            &mut dense.r,
                        )
                    };
                    if dense_always {
                        if complete_dense(&mut dense, &mut stats)? {
                            let g_end = ev.end_values(events, t_new, &x_new, &k_new, &mut stats)?;
                            Some((k_new, dense, g_end, false))
                        } else {
                            None
                        }
                    } else {
                        let g_end = ev.end_values(events, t_new, &x_new, &k_new, &mut stats)?;
                        // Passed: the events are past this step on its cubic interpolant.
                        let passed = n_ev == 0
                            || ev
                                .screen_step::<D, M, E, _>(events, &dense, &g_end, o, &mut stats)?;
                        if passed || complete_dense(&mut dense, &mut stats)? {
                            Some((k_new, dense, g_end, passed))
                        } else {
                            None
                        }
                    }
                }
                None => None,
            };
            let Some((k_new, mut dense, g_end, passed)) = completed else {
                // Only DOP853 evaluates after the error test; a non-finite value there is
                // handled like a non-finite trial stage.
                if o.fixed_step {
                    return Err(IntegrationError::NonFinite { t });
                }
                stats.rejected += 1;
                h = shrink_non_finite(h, floor_at(t), t)?;
                prev_rejected = true;
                continue;
            };
            // A passed step's dense output is only its cubic: nobody may see it.
            debug_assert!(!passed || observer.is_none());
            if !o.fixed_step {
                err_old = err.max(1e-4);
                prev_rejected = false;
            }

            if stats.accepted == 0 {
                h_first = h;
            }
            stats.accepted += 1;
            if n_ev > 0
                && !passed
                && let Some(hit) =
                    ev.process_step::<D, M, E, _>(events, &dense, &x_new, &g_end, o, &mut stats)?
            {
                dense.t_end = hit.t;
                dense.x_end = hit.x;
                dense.truncated = true;
                if let Some(observer) = observer.as_deref_mut() {
                    observer(&dense);
                }
                return Ok(Solution {
                    t: hit.t,
                    x: hit.x,
                    event: Some(hit),
                    stats,
                    h_next,
                    h_first,
                    event_counts: ev.counts,
                });
            }
            if let Some(observer) = observer.as_deref_mut() {
                observer(&dense);
            }

            t = t_new;
            x = x_new;
            k1 = k_new; // FSAL (DP5(4)) / first stage of the next step (DOP853)
            if last {
                return Ok(Solution {
                    t,
                    x,
                    event: None,
                    stats,
                    h_next,
                    h_first,
                    event_counts: ev.counts,
                });
            }
            h = h_next;
        }
    }
}

/// Starting step size, HNW I §II.4 (algorithm "(a)–(f)") with exponent `1/order` (1/5 as in
/// `DOPRI5`, 1/8 as in `DOP853`). The norms are RMS norms for both methods (`dop853.f` uses
/// unnormalised sums in part of it, which changes the guess by at most a factor `D^(1/16)`).
pub(crate) fn initial_step<const D: usize, Er>(
    rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
    stats: &mut Stats,
    t0: f64,
    x0: &SVector<f64, D>,
    f0: &SVector<f64, D>,
    span: f64,
    order: u32,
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
        (0.01 / dmax).powf(1.0 / f64::from(order))
    };
    Ok((100.0 * h0).min(h1).min(o.h_max).min(span))
}
