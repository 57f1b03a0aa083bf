//! Event bookkeeping: sign changes of the event functions on the dense output, armed events, interior samples and root finding.

use super::MAX_EVENTS;
use super::options::{IntegrationError, IntegratorOptions};
use super::results::{DenseStep, EventHit, Stats};
use super::scheme::Scheme;
use super::systems::{Direction, EventSet, EventSpec};

use nalgebra::SVector;

// ---------------------------------------------------------------------------------------------
// Event bookkeeping
// ---------------------------------------------------------------------------------------------

pub(crate) struct EventState {
    pub(crate) n: usize,
    pub(crate) specs: [EventSpec; MAX_EVENTS],
    pub(crate) armed: [bool; MAX_EVENTS],
    /// Values at the end of the last accepted step.
    pub(crate) g: [f64; MAX_EVENTS],
    pub(crate) counts: [usize; MAX_EVENTS],
}

/// For a crossing between values `ga` and `gb` in `dir`, the sign σ making `σ g` fall from
/// `≥ 0` to `< 0`.
pub(crate) fn crossing(dir: Direction, ga: f64, gb: f64) -> Option<f64> {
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

/// The `j`-th of the `m` equally spaced interior sample points of a step (`j = m + 1`: its end).
fn sample_time<const D: usize>(step: &DenseStep<D>, j: usize, m: usize) -> f64 {
    step.t_start + step.h * (j as f64 / (m + 1) as f64)
}

/// The `j`-th of a step's `m` interior sample points on its dense output (`j = m + 1`: its
/// end, whose values `g_end` are known): time, state and the events' values (the sampled ones
/// only at an interior point).
fn sample_point<const D: usize, M: Scheme<D>, E: EventSet<D> + ?Sized, Er>(
    events: &mut E,
    n: usize,
    dense: &DenseStep<D>,
    x_new: &SVector<f64, D>,
    g_end: &[f64; MAX_EVENTS],
    j: usize,
    m: usize,
    specs: &[EventSpec; MAX_EVENTS],
    stats: &mut Stats,
) -> Result<(f64, SVector<f64, D>, [f64; MAX_EVENTS]), IntegrationError<Er>> {
    if j == m + 1 {
        return Ok((dense.t_end, *x_new, *g_end));
    }
    let tb = sample_time(dense, j, m);
    let xb = M::eval(dense, tb);
    let mut gb = [0.0; MAX_EVENTS];
    eval_events_with(events, n, tb, &xb, None, &mut gb, stats, Some(specs))?;
    Ok((tb, xb, gb))
}

/// Arm the events whose value `g` is strictly positive at a sample point: sampled events at
/// every sample, end-point-only events at the step's end only.
fn arm_positive(
    specs: &[EventSpec],
    armed: &mut [bool; MAX_EVENTS],
    g: &[f64; MAX_EVENTS],
    at_end: bool,
) {
    for (i, spec) in specs.iter().enumerate() {
        if g[i] > 0.0 && (spec.sampled || at_end) {
            armed[i] = true;
        }
    }
}

/// The event values at `(t, x)`: through [`EventSet::values_with_rate`] when the rate is given,
/// through [`EventSet::sample_values`] at an interior sample point when the specs are given
/// (then only the sampled events' values must be finite), else [`EventSet::values`].
pub(crate) fn eval_events_with<const D: usize, E: EventSet<D> + ?Sized, Er>(
    events: &mut E,
    n: usize,
    t: f64,
    x: &SVector<f64, D>,
    rate: Option<&SVector<f64, D>>,
    out: &mut [f64; MAX_EVENTS],
    stats: &mut Stats,
    sample: Option<&[EventSpec; MAX_EVENTS]>,
) -> Result<(), IntegrationError<Er>> {
    stats.event_evals += 1;
    if let Some(specs) = sample {
        events.sample_values(t, x, &mut out[..n]);
        for i in 0..n {
            if !specs[i].sampled {
                out[i] = 0.0;
            }
        }
    } else if let Some(r) = rate {
        events.values_with_rate(t, x, r, &mut out[..n]);
    } else {
        events.values(t, x, &mut out[..n]);
    }
    match out[..n].iter().position(|g| !g.is_finite()) {
        Some(index) => Err(IntegrationError::NonFiniteEvent { index, t }),
        None => Ok(()),
    }
}

impl EventState {
    /// The state at `(t0, x0)`; `rate` is `f(t0, x0)` when the driver has it (the events then
    /// take it through [`EventSet::values_with_rate`] instead of evaluating the system again).
    pub(crate) fn new<const D: usize, E: EventSet<D> + ?Sized, Er>(
        events: &mut E,
        n: usize,
        t0: f64,
        x0: &SVector<f64, D>,
        rate: Option<&SVector<f64, D>>,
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
        eval_events_with(events, n, t0, x0, rate, &mut s.g, stats, None)?;
        for i in 0..n {
            s.specs[i] = events.spec(i);
            s.armed[i] = !s.specs[i].arm_when_positive || s.g[i] > 0.0;
        }
        Ok(s)
    }

    /// Whether the interior samples may be screened on a step's cubic interpolant: every
    /// sampled event has a finite [`EventSpec::screen_margin`].
    pub(crate) fn screenable(&self) -> bool {
        self.specs[..self.n]
            .iter()
            .all(|s| !s.sampled || s.screen_margin.is_finite())
    }

    /// The event values at the end `(t_new, x_new)` of an accepted step, with its rate `k_new`.
    pub(crate) fn end_values<const D: usize, E: EventSet<D> + ?Sized, Er>(
        &self,
        events: &mut E,
        t_new: f64,
        x_new: &SVector<f64, D>,
        k_new: &SVector<f64, D>,
        stats: &mut Stats,
    ) -> Result<[f64; MAX_EVENTS], IntegrationError<Er>> {
        let mut g_end = [0.0; MAX_EVENTS];
        if self.n > 0 {
            eval_events_with(
                events,
                self.n,
                t_new,
                x_new,
                Some(k_new),
                &mut g_end,
                stats,
                None,
            )?;
        }
        Ok(g_end)
    }

    /// Try to pass an accepted step on its cubic Hermite interpolant `cubic` (end values
    /// `g_end`): if no armed event crosses and every sampled event's value stays at least its
    /// [`EventSpec::screen_margin`] from zero at the interior samples, the step has no event and
    /// every arming decision is the one [`EventState::process_step`] would take on the dense
    /// output (the values there differ from the cubic's by less than the margin, so their signs
    /// agree); the state moves past the step and `true` is returned. Otherwise nothing changes
    /// and `false` says that the step needs its dense output.
    pub(crate) fn screen_step<const D: usize, M: Scheme<D>, E: EventSet<D> + ?Sized, Er>(
        &mut self,
        events: &mut E,
        cubic: &DenseStep<D>,
        g_end: &[f64; MAX_EVENTS],
        o: &IntegratorOptions,
        stats: &mut Stats,
    ) -> Result<bool, IntegrationError<Er>> {
        let n = self.n;
        let m = o.event_samples;
        for i in 0..n {
            if !self.specs[i].sampled
                && self.armed[i]
                && crossing(self.specs[i].direction, self.g[i], g_end[i]).is_some()
            {
                return Ok(false);
            }
        }
        let mut armed = self.armed;
        let mut ga = self.g;
        let mut gb = [0.0; MAX_EVENTS];
        for j in 1..=m + 1 {
            if j == m + 1 {
                gb = *g_end;
            } else {
                let tb = sample_time(cubic, j, m);
                // Through `sample_values` directly: a non-finite value here sends the step to
                // its dense output, which reports it if it is there too.
                stats.event_evals += 1;
                events.sample_values(tb, &M::eval(cubic, tb), &mut gb[..n]);
            }
            for i in 0..n {
                if !self.specs[i].sampled {
                    continue;
                }
                let near = j <= m && !(gb[i].abs() >= self.specs[i].screen_margin);
                if near || armed[i] && crossing(self.specs[i].direction, ga[i], gb[i]).is_some() {
                    return Ok(false);
                }
            }
            arm_positive(&self.specs[..n], &mut armed, &gb, j == m + 1);
            ga = gb;
        }
        self.armed = armed;
        self.g = *g_end;
        Ok(true)
    }

    /// Scan one accepted step (end values `g_end`) for crossings on its dense output; report
    /// non-terminal ones and return the earliest terminal one.
    pub(crate) fn process_step<const D: usize, M: Scheme<D>, E: EventSet<D> + ?Sized, Er>(
        &mut self,
        events: &mut E,
        dense: &DenseStep<D>,
        x_new: &SVector<f64, D>,
        g_end: &[f64; MAX_EVENTS],
        o: &IntegratorOptions,
        stats: &mut Stats,
    ) -> Result<Option<EventHit<D>>, IntegrationError<Er>> {
        if self.specs[..self.n].iter().all(|s| s.terminal) {
            return self
                .process_step_terminal::<D, M, E, Er>(events, dense, x_new, g_end, o, stats);
        }
        let n = self.n;
        let m = o.event_samples;
        let mut ta = dense.t_start;
        let mut ga = self.g;
        // End-point-only events: bracket over the whole step first, so their crossings can be
        // merged in time order with the sampled ones below.
        let g_end = *g_end;
        let mut unsampled = [(0.0_f64, 0_usize); MAX_EVENTS];
        let mut nu = 0;
        for i in 0..n {
            if self.specs[i].sampled || !self.armed[i] {
                continue;
            }
            if let Some(sigma) = crossing(self.specs[i].direction, ga[i], g_end[i]) {
                let tr = locate::<D, M, E, Er>(
                    events,
                    n,
                    i,
                    &self.specs,
                    sigma,
                    (dense.t_start, ga[i]),
                    (dense.t_end, g_end[i]),
                    &mut { g_end },
                    dense,
                    o,
                    stats,
                )?;
                unsampled[nu] = (tr, i);
                nu += 1;
            }
        }
        for j in 1..=m + 1 {
            let (tb, xb, gb) = sample_point::<D, M, E, Er>(
                events,
                n,
                dense,
                x_new,
                &g_end,
                j,
                m,
                &self.specs,
                stats,
            )?;

            // Crossings in [ta, tb], located and sorted by time (ties: lower index first).
            let mut found = [(0.0_f64, 0_usize); MAX_EVENTS];
            let mut nf = 0;
            let insert =
                |found: &mut [(f64, usize); MAX_EVENTS], nf: &mut usize, tr: f64, i: usize| {
                    let mut k = *nf;
                    while k > 0 && found[k - 1].0 > tr {
                        found[k] = found[k - 1];
                        k -= 1;
                    }
                    found[k] = (tr, i);
                    *nf += 1;
                };
            for &(tr, i) in &unsampled[..nu] {
                if tr > ta && tr <= tb || (j == 1 && tr == ta) {
                    insert(&mut found, &mut nf, tr, i);
                }
            }
            for i in 0..n {
                if !self.armed[i] || !self.specs[i].sampled {
                    continue;
                }
                if let Some(sigma) = crossing(self.specs[i].direction, ga[i], gb[i]) {
                    let tr = locate::<D, M, E, Er>(
                        events,
                        n,
                        i,
                        &self.specs,
                        sigma,
                        (ta, ga[i]),
                        (tb, gb[i]),
                        &mut { gb },
                        dense,
                        o,
                        stats,
                    )?;
                    insert(&mut found, &mut nf, tr, i);
                }
            }
            for (k, &(tr, i)) in found[..nf].iter().enumerate() {
                self.counts[i] += 1;
                let xr = if tr == tb { xb } else { M::eval(dense, tr) };
                events.on_event(i, tr, &xr);
                if self.specs[i].terminal {
                    let mut simultaneous = [false; MAX_EVENTS];
                    for &(tj, j) in &found[k + 1..nf] {
                        simultaneous[j] = tj - tr <= o.event_tolerance;
                    }
                    return Ok(Some(EventHit {
                        index: i,
                        t: tr,
                        x: xr,
                        simultaneous,
                    }));
                }
                if self.specs[i].arm_when_positive {
                    self.armed[i] = false;
                }
            }
            arm_positive(&self.specs[..n], &mut self.armed, &gb, j == m + 1);
            ta = tb;
            ga = gb;
        }
        self.g = ga;
        Ok(None)
    }
}

impl EventState {
    /// [`EventState::process_step`] when every event is terminal (a walking cycle's witnesses
    /// and breakpoints): the step reports at most its earliest crossing, so the sampled events
    /// are scanned first and an end-point-only event is located only if it has already crossed
    /// where the earliest sampled one does (one evaluation there instead of a root search: the
    /// contact witnesses often change sign just past a touchdown or a lift-off, in the same
    /// step; docs/benchmarks.md). The crossing found is the one the general scan finds: the
    /// earliest, end-point-only events before sampled ones at equal times, then lower indices.
    fn process_step_terminal<const D: usize, M: Scheme<D>, E: EventSet<D> + ?Sized, Er>(
        &mut self,
        events: &mut E,
        dense: &DenseStep<D>,
        x_new: &SVector<f64, D>,
        g_end: &[f64; MAX_EVENTS],
        o: &IntegratorOptions,
        stats: &mut Stats,
    ) -> Result<Option<EventHit<D>>, IntegrationError<Er>> {
        let n = self.n;
        let m = o.event_samples;
        // 1. The earliest crossing of a sampled event: the first sample interval with one.
        let mut armed = self.armed;
        let (mut ta, mut ga) = (dense.t_start, self.g);
        let mut sampled_hit: Option<(f64, usize)> = None;
        // Every crossing located, (time, index): the simultaneous ones are told with the hit.
        let mut located = [(f64::INFINITY, 0_usize); MAX_EVENTS];
        let mut nl = 0;
        for j in 1..=m + 1 {
            let (tb, _, gb) = sample_point::<D, M, E, Er>(
                events,
                n,
                dense,
                x_new,
                g_end,
                j,
                m,
                &self.specs,
                stats,
            )?;
            for i in 0..n {
                if !armed[i] || !self.specs[i].sampled {
                    continue;
                }
                if let Some(sigma) = crossing(self.specs[i].direction, ga[i], gb[i]) {
                    let tr = locate::<D, M, E, Er>(
                        events,
                        n,
                        i,
                        &self.specs,
                        sigma,
                        (ta, ga[i]),
                        (tb, gb[i]),
                        &mut { gb },
                        dense,
                        o,
                        stats,
                    )?;
                    located[nl] = (tr, i);
                    nl += 1;
                    if sampled_hit.is_none_or(|(t, _)| tr < t) {
                        sampled_hit = Some((tr, i));
                    }
                }
            }
            if sampled_hit.is_some() {
                break;
            }
            arm_positive(&self.specs[..n], &mut armed, &gb, j == m + 1);
            ta = tb;
            ga = gb;
        }
        // 2. The end-point-only events that cross over the step, each located unless it has
        // not crossed yet where an earlier crossing is known (it would come after it).
        let ga = self.g;
        let mut best: Option<(f64, usize)> = None;
        // The earliest crossing known so far and every event's value there (computed when
        // first needed).
        let mut earliest: Option<(f64, Option<[f64; MAX_EVENTS]>)> =
            sampled_hit.map(|(t, _)| (t, None));
        for i in 0..n {
            if self.specs[i].sampled || !self.armed[i] {
                continue;
            }
            let Some(sigma) = crossing(self.specs[i].direction, ga[i], g_end[i]) else {
                continue;
            };
            if let Some((t, values)) = &mut earliest {
                let g = match values {
                    Some(g) => *g,
                    None => {
                        let mut g = [0.0; MAX_EVENTS];
                        let x = if *t == dense.t_end {
                            *x_new
                        } else {
                            M::eval(dense, *t)
                        };
                        eval_events_with(events, n, *t, &x, None, &mut g, stats, None)?;
                        *values = Some(g);
                        g
                    }
                };
                if crossing(self.specs[i].direction, ga[i], g[i]).is_none() {
                    continue;
                }
            }
            let mut at_root = *g_end;
            let tr = locate::<D, M, E, Er>(
                events,
                n,
                i,
                &self.specs,
                sigma,
                (dense.t_start, ga[i]),
                (dense.t_end, g_end[i]),
                &mut at_root,
                dense,
                o,
                stats,
            )?;
            located[nl] = (tr, i);
            nl += 1;
            if best.is_none_or(|(t, _)| tr < t) {
                best = Some((tr, i));
            }
            if earliest.is_none_or(|(t, _)| tr < t) {
                earliest = Some((tr, Some(at_root)));
            }
        }
        let hit = match (best, sampled_hit) {
            (Some((tu, iu)), Some((ts, _))) if tu <= ts => Some((tu, iu)),
            (Some(u), None) => Some(u),
            (_, s) => s,
        };
        let Some((tr, i)) = hit else {
            // No crossing: the scan above went through every sample, the end included.
            self.armed = armed;
            self.g = *g_end;
            return Ok(None);
        };
        self.counts[i] += 1;
        let xr = if tr == dense.t_end {
            *x_new
        } else {
            M::eval(dense, tr)
        };
        events.on_event(i, tr, &xr);
        let mut simultaneous = [false; MAX_EVENTS];
        for &(tj, j) in &located[..nl] {
            simultaneous[j] = j != i && tj - tr <= o.event_tolerance;
        }
        Ok(Some(EventHit {
            index: i,
            t: tr,
            x: xr,
            simultaneous,
        }))
    }
}

/// Illinois regula falsi on `u = σ g_i` along the dense output, keeping `u(a) ≥ 0 > u(b)`, until
/// `b − a ≤ event_tolerance`; returns `b` (the first point known to be past the crossing) and
/// leaves in `at_b` the events' values there (`at_b` comes in holding them at the bracket's
/// end; for a sampled event only the sampled events' values are computed).
/// A sampled event is evaluated through [`EventSet::sample_values`], which must give its value
/// (the end-point-only functions, such as contact forces, are then not computed at every
/// iteration: docs/benchmarks.md).
pub(crate) fn locate<const D: usize, M: Scheme<D>, E: EventSet<D> + ?Sized, Er>(
    events: &mut E,
    n: usize,
    i: usize,
    specs: &[EventSpec; MAX_EVENTS],
    sigma: f64,
    (mut a, ga): (f64, f64),
    (mut b, gb): (f64, f64),
    at_b: &mut [f64; MAX_EVENTS],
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
        let sample = specs[i].sampled.then_some(specs);
        eval_events_with(
            events,
            n,
            t,
            &M::eval(dense, t),
            None,
            &mut buf,
            stats,
            sample,
        )?;
        let u = sigma * buf[i];
        if u < 0.0 {
            b = t;
            ub = u;
            *at_b = buf;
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
