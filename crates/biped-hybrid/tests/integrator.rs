//! Tests of the Dormand–Prince 5(4) integrator: accuracy, order, dense output, events, errors.

use std::convert::Infallible;
use std::f64::consts::{FRAC_PI_2, PI};

use biped_hybrid::integrator::{
    DenseStep, Direction, EventSet, EventSpec, FnEvent, FnSystem, IntegrationError, Integrator,
    IntegratorOptions, MAX_EVENTS, NoEvents, OdeSystem, integrate, no_observer,
};
use nalgebra::{SVector, Vector1, Vector2, Vector4};
use proptest::prelude::*;

fn opts(rtol: f64, atol: f64) -> IntegratorOptions {
    IntegratorOptions {
        rtol,
        atol,
        ..IntegratorOptions::default()
    }
}

/// x'' = −x as (x, v).
fn oscillator() -> FnSystem<impl FnMut(f64, &Vector2<f64>) -> Vector2<f64>> {
    FnSystem(|_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0]))
}

/// Projectile height (y, v) under gravity g.
const G: f64 = 9.81;
fn projectile() -> FnSystem<impl FnMut(f64, &Vector2<f64>) -> Vector2<f64>> {
    FnSystem(|_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -G))
}

/// First positive root of y0 + v0 t − g t²/2.
fn projectile_impact(y0: f64, v0: f64) -> f64 {
    (v0 + (v0 * v0 + 2.0 * G * y0).sqrt()) / G
}

// ------------------------------------------------------------------------------------------
// Accuracy
// ------------------------------------------------------------------------------------------

#[test]
fn harmonic_oscillator_error_tied_to_tolerance() {
    for (tol, bound) in [(1e-6, 1e-4), (1e-8, 1e-6), (1e-10, 1e-8)] {
        let sol = integrate(
            &mut oscillator(),
            &mut NoEvents,
            0.0,
            Vector2::new(1.0, 0.0),
            10.0,
            &opts(tol, tol),
            &mut no_observer,
        )
        .unwrap();
        assert_eq!(sol.t, 10.0);
        assert!(sol.event.is_none());
        let err = (sol.x - Vector2::new(10f64.cos(), -10f64.sin())).amax();
        assert!(err < bound, "tol {tol}: error {err} >= {bound}");
        // And the tolerance is not absurdly over-satisfied (the controller does work).
        assert!(
            err > tol * 1e-3,
            "tol {tol}: error {err} suspiciously small"
        );
        // FSAL bookkeeping: f(x0), one for the starting heuristic, 6 per attempt.
        let s = sol.stats;
        assert_eq!(s.rhs_evals, 2 + 6 * (s.accepted + s.rejected));
    }
}

#[test]
fn tighter_tolerance_takes_more_steps_and_is_more_accurate() {
    let mut prev = (0usize, f64::INFINITY);
    for tol in [1e-4, 1e-6, 1e-8, 1e-10, 1e-12] {
        let sol = integrate(
            &mut oscillator(),
            &mut NoEvents,
            0.0,
            Vector2::new(1.0, 0.0),
            10.0,
            &opts(tol, tol),
            &mut no_observer,
        )
        .unwrap();
        let err = (sol.x - Vector2::new(10f64.cos(), -10f64.sin())).amax();
        assert!(sol.stats.accepted > prev.0);
        assert!(err < prev.1);
        prev = (sol.stats.accepted, err);
    }
}

struct Kepler;
impl OdeSystem<4> for Kepler {
    type Error = Infallible;
    fn rhs(&mut self, _t: f64, s: &Vector4<f64>) -> Result<Vector4<f64>, Infallible> {
        let r3 = (s[0] * s[0] + s[1] * s[1]).powf(1.5);
        Ok(Vector4::new(s[2], s[3], -s[0] / r3, -s[1] / r3))
    }
}

fn kepler_invariants(s: &Vector4<f64>) -> (f64, f64) {
    let r = (s[0] * s[0] + s[1] * s[1]).sqrt();
    let energy = 0.5 * (s[2] * s[2] + s[3] * s[3]) - 1.0 / r;
    let ang = s[0] * s[3] - s[1] * s[2];
    (energy, ang)
}

#[test]
fn kepler_orbit_conserves_invariants_and_closes() {
    // a = 1, e = 0.5, GM = 1: perihelion r = 0.5, speed sqrt((1+e)/(1-e)) = sqrt 3, period 2π.
    let e: f64 = 0.5;
    let s0 = Vector4::new(1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt());
    let (e0, l0) = kepler_invariants(&s0);
    assert!((e0 + 0.5).abs() < 1e-15);
    let mut worst = (0.0f64, 0.0f64);
    let sol = integrate(
        &mut Kepler,
        &mut NoEvents,
        0.0,
        s0,
        2.0 * PI,
        &opts(1e-12, 1e-12),
        &mut |step: &DenseStep<4>| {
            let (en, l) = kepler_invariants(step.x_end());
            worst.0 = worst.0.max((en - e0).abs());
            worst.1 = worst.1.max((l - l0).abs());
        },
    )
    .unwrap();
    assert!(worst.0 < 1e-9, "energy drift {}", worst.0);
    assert!(worst.1 < 1e-9, "angular momentum drift {}", worst.1);
    let dpos = ((sol.x[0] - s0[0]).powi(2) + (sol.x[1] - s0[1]).powi(2)).sqrt();
    assert!(dpos < 1e-8, "orbit does not close: {dpos}");
    assert!((sol.x - s0).amax() < 1e-8);
}

// ------------------------------------------------------------------------------------------
// Order of convergence (fixed-step mode)
// ------------------------------------------------------------------------------------------

fn fixed_step_error(h: f64) -> (f64, usize) {
    // x' = x cos t, x(0) = 1: x = exp(sin t).
    let mut sys = FnSystem(|t: f64, x: &Vector1<f64>| x * t.cos());
    let o = IntegratorOptions {
        h_initial: Some(h),
        fixed_step: true,
        ..IntegratorOptions::default()
    };
    let t_end = 8.0;
    let sol = integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector1::new(1.0),
        t_end,
        &o,
        &mut no_observer,
    )
    .unwrap();
    assert_eq!(sol.t, t_end);
    assert_eq!(sol.stats.rejected, 0);
    ((sol.x[0] - t_end.sin().exp()).abs(), sol.stats.accepted)
}

#[test]
fn fixed_step_global_error_is_fifth_order() {
    let hs = [0.4, 0.2, 0.1, 0.05];
    let res: Vec<(f64, usize)> = hs.iter().map(|&h| fixed_step_error(h)).collect();
    for (k, &h) in hs.iter().enumerate() {
        assert_eq!(
            res[k].1,
            (8.0 / h).round() as usize,
            "h = {h}: wrong step count"
        );
    }
    for k in 0..hs.len() - 1 {
        let order = (res[k].0 / res[k + 1].0).log2();
        assert!(
            (4.5..=5.5).contains(&order),
            "observed order {order} between h = {} (err {}) and h = {} (err {})",
            hs[k],
            res[k].0,
            hs[k + 1],
            res[k + 1].0
        );
    }
}

// ------------------------------------------------------------------------------------------
// Dense output
// ------------------------------------------------------------------------------------------

#[test]
fn dense_output_matches_exact_solution_between_steps() {
    let mut worst = 0.0f64;
    let mut steps = 0;
    let sol = integrate(
        &mut oscillator(),
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        10.0,
        &opts(1e-10, 1e-10),
        &mut |s: &DenseStep<2>| {
            steps += 1;
            assert!(s.t_end() > s.t_start());
            assert!(!s.is_truncated());
            // End points are reproduced.
            assert!((s.eval(s.t_start()) - s.x_start()).amax() < 1e-15);
            assert!((s.eval(s.t_end()) - s.x_end()).amax() < 1e-14);
            for k in 1..10 {
                let t = s.t_start() + (s.t_end() - s.t_start()) * k as f64 / 10.0;
                let e = (s.eval(t) - Vector2::new(t.cos(), -t.sin())).amax();
                worst = worst.max(e);
            }
        },
    )
    .unwrap();
    assert_eq!(steps, sol.stats.accepted);
    assert!(worst < 1e-8, "dense output error {worst}");
}

#[test]
fn dense_output_is_exact_for_quartic_solutions() {
    // x' = t³ → x = t⁴/4; a 4th-order continuous extension reproduces it exactly, so this pins
    // down the d-coefficients. (A single step of h = 1.)
    let mut sys = FnSystem(|t: f64, _x: &Vector1<f64>| Vector1::new(t * t * t));
    let o = IntegratorOptions {
        h_initial: Some(1.0),
        fixed_step: true,
        ..IntegratorOptions::default()
    };
    let mut worst = 0.0f64;
    integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector1::new(0.0),
        1.0,
        &o,
        &mut |s: &DenseStep<1>| {
            for k in 0..=20 {
                let t = k as f64 / 20.0;
                worst = worst.max((s.eval(t)[0] - t.powi(4) / 4.0).abs());
            }
        },
    )
    .unwrap();
    assert!(worst < 1e-15, "quartic not reproduced: {worst}");

    // x' = t⁴ is beyond the interpolant's order: interior error visible, end point exact (order 5).
    let mut sys = FnSystem(|t: f64, _x: &Vector1<f64>| Vector1::new(t.powi(4)));
    let mut interior = 0.0f64;
    let sol = integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector1::new(0.0),
        1.0,
        &o,
        &mut |s: &DenseStep<1>| {
            interior = (s.eval(0.5)[0] - 0.5f64.powi(5) / 5.0).abs();
        },
    )
    .unwrap();
    assert!((sol.x[0] - 0.2).abs() < 1e-15);
    assert!(interior > 1e-6, "interior {interior}");
}

// ------------------------------------------------------------------------------------------
// Event location
// ------------------------------------------------------------------------------------------

#[test]
fn cosine_falling_zero_located_at_half_pi() {
    let o = IntegratorOptions {
        event_tolerance: 1e-12,
        ..opts(1e-12, 1e-12)
    };
    let mut last: Option<DenseStep<2>> = None;
    let mut ev = FnEvent::new(
        EventSpec::terminal(Direction::Falling),
        |_t, x: &Vector2<f64>| x[0],
    );
    let sol = integrate(
        &mut oscillator(),
        &mut ev,
        0.0,
        Vector2::new(1.0, 0.0),
        10.0,
        &o,
        &mut |s: &DenseStep<2>| last = Some(*s),
    )
    .unwrap();
    let hit = sol.event.expect("event must fire");
    assert_eq!(hit.index, 0);
    assert_eq!(sol.t, hit.t);
    assert_eq!(sol.x, hit.x);
    assert_eq!(sol.event_counts[0], 1);
    assert!(
        (hit.t - FRAC_PI_2).abs() < 2e-12,
        "t = {}, off by {}",
        hit.t,
        hit.t - FRAC_PI_2
    );
    // Bracket on the interpolant: past the crossing at t, not yet crossed tol earlier.
    let last = last.unwrap();
    assert!(last.is_truncated());
    assert_eq!(last.t_end(), hit.t);
    assert!(last.eval(hit.t)[0] < 0.0);
    assert!(last.eval(hit.t - o.event_tolerance)[0] >= 0.0);
    assert!((hit.x - Vector2::new(0.0, -1.0)).amax() < 1e-11);
}

#[test]
fn projectile_ground_hit_located_to_tolerance() {
    for tol in [1e-6, 1e-9, 1e-12] {
        let o = IntegratorOptions {
            event_tolerance: tol,
            ..IntegratorOptions::default()
        };
        let mut ground = FnEvent::new(
            EventSpec::terminal(Direction::Falling),
            |_t, x: &Vector2<f64>| x[0],
        );
        let sol = integrate(
            &mut projectile(),
            &mut ground,
            0.0,
            Vector2::new(1.0, 3.0),
            100.0,
            &o,
            &mut no_observer,
        )
        .unwrap();
        let hit = sol.event.unwrap();
        let exact = projectile_impact(1.0, 3.0);
        // Dense output is exact for the quadratic, so only the bracket width (and rounding) remain;
        // the reported point lies past the crossing.
        assert!(
            hit.t >= exact - 1e-14,
            "tol {tol}: t {} before root {exact}",
            hit.t
        );
        assert!(
            hit.t - exact <= tol + 1e-14,
            "tol {tol}: t {} vs {exact}",
            hit.t
        );
        assert!(hit.x[0] < 0.0 && hit.x[0] > -(G * exact + 3.0) * (tol + 1e-14));
    }
}

#[test]
fn root_finder_converges_superlinearly() {
    // With no interior samples, event evaluations = 1 (at t0) + 1 per accepted step + the root
    // finder's iterations. Bisection alone would need ~log2(h / 1e-12) ≈ 40 of them (Illinois takes ~10); regula falsi
    // without the Illinois modification stalls on the convex parabola.
    for (y0, v0) in [(1.0, 3.0), (10.0, -2.0), (0.5, 0.0)] {
        let o = IntegratorOptions {
            event_samples: 0,
            event_tolerance: 1e-12,
            ..IntegratorOptions::default()
        };
        let mut ground = FnEvent::new(
            EventSpec::terminal(Direction::Falling),
            |_t, x: &Vector2<f64>| x[0],
        );
        let sol = integrate(
            &mut projectile(),
            &mut ground,
            0.0,
            Vector2::new(y0, v0),
            100.0,
            &o,
            &mut no_observer,
        )
        .unwrap();
        let exact = projectile_impact(y0, v0);
        let hit = sol.event.unwrap();
        assert!(hit.t >= exact - 1e-14 && hit.t - exact <= 1e-12 + 1e-14);
        let iterations = sol.stats.event_evals - 1 - sol.stats.accepted;
        assert!(iterations <= 15, "{iterations} root-finder iterations");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn projectile_impacts_located(y0 in 0.01f64..10.0, v0 in -5.0f64..5.0, samples in 0usize..10) {
        let o = IntegratorOptions { event_samples: samples, ..IntegratorOptions::default() };
        let mut ground = FnEvent::new(EventSpec::terminal(Direction::Falling), |_t, x: &Vector2<f64>| x[0]);
        let sol = integrate(&mut projectile(), &mut ground, 0.0, Vector2::new(y0, v0), 100.0, &o, &mut no_observer).unwrap();
        let hit = sol.event.unwrap();
        let exact = projectile_impact(y0, v0);
        prop_assert!(hit.t >= exact - 1e-13 && hit.t - exact <= 1e-12 + 1e-13, "t {} exact {}", hit.t, exact);
    }
}

/// A set of several closures over t only (the state is x' = 1, x = t).
struct TimeEvents<const N: usize> {
    g: [fn(f64) -> f64; N],
    spec: [EventSpec; N],
    fired: Vec<(usize, f64)>,
}

impl<const N: usize> EventSet<1> for TimeEvents<N> {
    fn len(&self) -> usize {
        N
    }
    fn values(&mut self, t: f64, _x: &Vector1<f64>, out: &mut [f64]) {
        for (o, g) in out.iter_mut().zip(self.g) {
            *o = g(t);
        }
    }
    fn spec(&self, i: usize) -> EventSpec {
        self.spec[i]
    }
    fn on_event(&mut self, i: usize, t: f64, _x: &Vector1<f64>) {
        self.fired.push((i, t));
    }
}

fn clock() -> FnSystem<impl FnMut(f64, &Vector1<f64>) -> Vector1<f64>> {
    FnSystem(|_t: f64, _x: &Vector1<f64>| Vector1::new(1.0))
}

fn run_time_events<const N: usize>(
    ev: &mut TimeEvents<N>,
    t_end: f64,
    o: &IntegratorOptions,
) -> biped_hybrid::integrator::Solution<1> {
    integrate(
        &mut clock(),
        ev,
        0.0,
        Vector1::new(0.0),
        t_end,
        o,
        &mut no_observer,
    )
    .unwrap()
}

#[test]
fn arming_skips_the_initial_zero_and_fires_after_lift_off() {
    // Swing-foot-like height: 0 at t0, positive, then back through 0 at t = π.
    let falling_armed = EventSpec::terminal(Direction::Falling).armed_when_positive();
    let mut ev = TimeEvents {
        g: [|t: f64| t.sin()],
        spec: [falling_armed],
        fired: vec![],
    };
    let sol = run_time_events(&mut ev, 10.0, &IntegratorOptions::default());
    assert!((sol.event.unwrap().t - PI).abs() < 1e-11);

    // Starts at 0, dips *below* first (foot scuffing right after the start), then lifts and lands at
    // t = 2: g = −t(t−1)(t−2). Without arming this fires at t0; with arming only at t = 2.
    let g: fn(f64) -> f64 = |t| -t * (t - 1.0) * (t - 2.0);
    let mut ev = TimeEvents {
        g: [g],
        spec: [falling_armed],
        fired: vec![],
    };
    let sol = run_time_events(&mut ev, 10.0, &IntegratorOptions::default());
    let hit = sol.event.expect("fires at the landing");
    assert!((hit.t - 2.0).abs() < 1e-11, "t = {}", hit.t);
    assert_eq!(ev.fired, vec![(0, hit.t)]);

    let mut ev = TimeEvents {
        g: [g],
        spec: [EventSpec::terminal(Direction::Falling)],
        fired: vec![],
    };
    let sol = run_time_events(&mut ev, 10.0, &IntegratorOptions::default());
    let hit = sol
        .event
        .expect("unarmed semantics: leaving g = 0 downwards is a crossing");
    assert!(hit.t <= 1e-11, "t = {}", hit.t);
}

#[test]
fn never_armed_event_never_fires() {
    // Starts negative, touches zero from below at t = 1, stays ≤ 0: never observed positive.
    let mut ev = TimeEvents {
        g: [|t: f64| -(t - 1.0).powi(2), |t: f64| -t],
        spec: [
            EventSpec::terminal(Direction::Either).armed_when_positive(),
            EventSpec::terminal(Direction::Falling).armed_when_positive(),
        ],
        fired: vec![],
    };
    let o = IntegratorOptions {
        h_max: 0.1,
        ..IntegratorOptions::default()
    };
    let sol = run_time_events(&mut ev, 3.0, &o);
    assert!(sol.event.is_none());
    assert_eq!(sol.t, 3.0);
    assert!(ev.fired.is_empty());
    assert_eq!(sol.event_counts, [0; MAX_EVENTS]);
}

#[test]
fn scuff_within_one_step_is_detected() {
    // x' = 1 is integrated exactly, so the controller takes the whole interval in one step.
    // g = (x − 1)² − δ² is positive at both ends of [0, 2] and dips below zero on (1 − δ, 1 + δ).
    let delta = 0.25;
    let mut sys = clock();
    let mut ev = FnEvent::new(
        EventSpec::terminal(Direction::Falling),
        move |_t, x: &Vector1<f64>| (x[0] - 1.0).powi(2) - delta * delta,
    );
    let one_step = IntegratorOptions {
        h_initial: Some(2.0),
        event_samples: 4,
        ..IntegratorOptions::default()
    };
    let sol = integrate(
        &mut sys,
        &mut ev,
        0.0,
        Vector1::new(0.0),
        2.0,
        &one_step,
        &mut no_observer,
    )
    .unwrap();
    assert_eq!(sol.stats.accepted, 1);
    let hit = sol.event.expect("scuff must be detected");
    assert!((hit.t - (1.0 - delta)).abs() <= 1e-12, "t = {}", hit.t);

    // Without interior samples the same dip is invisible: the sampling is what finds it.
    let no_samples = IntegratorOptions {
        event_samples: 0,
        ..one_step
    };
    let sol = integrate(
        &mut sys,
        &mut ev,
        0.0,
        Vector1::new(0.0),
        2.0,
        &no_samples,
        &mut no_observer,
    )
    .unwrap();
    assert!(sol.event.is_none());

    // Documented limitation: a dip narrower than the sample spacing h/(samples+1) = 0.4 is
    // missed, and resolved by more samples (or a smaller h_max).
    let narrow = 0.05;
    let mut ev = FnEvent::new(
        EventSpec::terminal(Direction::Falling),
        move |_t, x: &Vector1<f64>| (x[0] - 1.1).powi(2) - narrow * narrow,
    );
    let sol = integrate(
        &mut sys,
        &mut ev,
        0.0,
        Vector1::new(0.0),
        2.0,
        &one_step,
        &mut no_observer,
    )
    .unwrap();
    assert!(
        sol.event.is_none(),
        "narrow dip between samples is (knowingly) missed"
    );
    let many = IntegratorOptions {
        event_samples: 64,
        ..one_step
    };
    let sol = integrate(
        &mut sys,
        &mut ev,
        0.0,
        Vector1::new(0.0),
        2.0,
        &many,
        &mut no_observer,
    )
    .unwrap();
    assert!((sol.event.unwrap().t - (1.1 - narrow)).abs() <= 1e-12);
    let bounded = IntegratorOptions {
        h_max: 0.05,
        h_initial: None,
        ..one_step
    };
    let sol = integrate(
        &mut sys,
        &mut ev,
        0.0,
        Vector1::new(0.0),
        2.0,
        &bounded,
        &mut no_observer,
    )
    .unwrap();
    assert!((sol.event.unwrap().t - (1.1 - narrow)).abs() <= 1e-12);
}

#[test]
fn scuff_with_automatic_step_is_detected() {
    // Same kind of scuff, adaptive steps from the automatic initial step and no h_max: on this
    // exactly-integrated problem the steps grow tenfold each time (…, 0.0111 → 0.1111 → 1.1111),
    // so the dip (0.3, 0.9) lies strictly inside one long step with g > 0 at both its ends.
    let (centre, delta) = (0.6, 0.3);
    let g = move |x: f64| (x - centre).powi(2) - delta * delta;
    let mut ev = FnEvent::new(
        EventSpec::terminal(Direction::Falling),
        move |_t, x: &Vector1<f64>| g(x[0]),
    );
    let mut last: Option<DenseStep<1>> = None;
    let sol = integrate(
        &mut clock(),
        &mut ev,
        0.0,
        Vector1::new(0.0),
        5.0,
        &IntegratorOptions::default(),
        &mut |s: &DenseStep<1>| last = Some(*s),
    )
    .unwrap();
    let hit = sol.event.expect("scuff inside one step must be detected");
    assert!((hit.t - (centre - delta)).abs() <= 1e-12, "t = {}", hit.t);
    // Check the scenario really is a double crossing within one step.
    let s = last.unwrap();
    let full_end = s.t_start() + s.h();
    assert!(g(s.eval(s.t_start())[0]) > 0.0 && g(s.eval(full_end)[0]) > 0.0);
    assert!(s.t_start() < centre - delta && full_end > centre + delta);
}

#[test]
fn direction_filtering() {
    let rising: fn(f64) -> f64 = |t| t - 1.0;
    for (dir, expect) in [
        (Direction::Falling, None),
        (Direction::Rising, Some(1.0)),
        (Direction::Either, Some(1.0)),
    ] {
        let mut ev = TimeEvents {
            g: [rising],
            spec: [EventSpec::terminal(dir)],
            fired: vec![],
        };
        let sol = run_time_events(&mut ev, 3.0, &IntegratorOptions::default());
        match expect {
            None => assert!(sol.event.is_none(), "{dir:?} fired on a rising crossing"),
            Some(t) => {
                let hit = sol.event.unwrap_or_else(|| panic!("{dir:?} missed"));
                assert!((hit.t - t).abs() <= 1e-12);
                // Reported point is past the crossing.
                assert!(rising(hit.t) > 0.0);
            }
        }
    }
    // And a falling crossing does not trigger a Rising event.
    let mut ev = TimeEvents {
        g: [|t: f64| 1.0 - t],
        spec: [EventSpec::terminal(Direction::Rising)],
        fired: vec![],
    };
    assert!(
        run_time_events(&mut ev, 3.0, &IntegratorOptions::default())
            .event
            .is_none()
    );
}

#[test]
fn earliest_event_wins_and_non_terminal_events_are_reported() {
    // Everything happens inside one step of size 2 (h_initial = 2 on x' = 1).
    let mut ev = TimeEvents {
        g: [
            |t: f64| 1.3 - t,
            |t: f64| 1.2 - t,
            |t: f64| t - 0.5,
            |t: f64| 1.25 - t,
        ],
        spec: [
            EventSpec::terminal(Direction::Falling),
            EventSpec::terminal(Direction::Falling),
            EventSpec::non_terminal(Direction::Rising),
            EventSpec::non_terminal(Direction::Falling),
        ],
        fired: vec![],
    };
    let o = IntegratorOptions {
        h_initial: Some(2.0),
        ..IntegratorOptions::default()
    };
    let sol = run_time_events(&mut ev, 2.0, &o);
    assert_eq!(sol.stats.accepted, 1);
    let hit = sol.event.unwrap();
    assert_eq!(hit.index, 1);
    assert!((hit.t - 1.2).abs() <= 1e-12);
    assert!((hit.x[0] - 1.2).abs() <= 1e-12);
    // The non-terminal at 0.5 came first; the one at 1.25 and the terminal at 1.3 come after the
    // stop and are not reported.
    assert_eq!(ev.fired.len(), 2);
    assert_eq!(ev.fired[0].0, 2);
    assert!((ev.fired[0].1 - 0.5).abs() <= 1e-12);
    assert_eq!(ev.fired[1], (1, hit.t));
    assert_eq!(&sol.event_counts[..4], &[0, 1, 1, 0]);
}

#[test]
fn non_terminal_events_repeat_and_arming_resets() {
    // sin t over [0, 4π + 0.5] with small steps. g(0) = 0 exactly:
    // * falling, armed when positive: π, 3π;
    // * rising, always armed: leaving g = 0 upwards at t0 counts (documented semantics), 2π, 4π;
    // * rising, armed when positive: the start is suppressed; 2π, 4π (re-armed after each firing
    //   by the positive values that follow it).
    let sin: fn(f64) -> f64 = f64::sin;
    let mut ev = TimeEvents {
        g: [sin, sin, sin],
        spec: [
            EventSpec::non_terminal(Direction::Falling).armed_when_positive(),
            EventSpec::non_terminal(Direction::Rising),
            EventSpec::non_terminal(Direction::Rising).armed_when_positive(),
        ],
        fired: vec![],
    };
    let o = IntegratorOptions {
        h_max: 0.3,
        ..IntegratorOptions::default()
    };
    let sol = run_time_events(&mut ev, 4.0 * PI + 0.5, &o);
    assert!(sol.event.is_none());
    assert_eq!(sol.t, 4.0 * PI + 0.5);
    assert_eq!(&sol.event_counts[..3], &[2, 3, 2]);
    let expect = [
        (1, 0.0),
        (0, PI),
        (1, 2.0 * PI),
        (2, 2.0 * PI),
        (0, 3.0 * PI),
        (1, 4.0 * PI),
        (2, 4.0 * PI),
    ];
    assert_eq!(ev.fired.len(), expect.len(), "{:?}", ev.fired);
    for (&(i, t), (ie, te)) in ev.fired.iter().zip(expect) {
        assert_eq!(i, ie, "{:?}", ev.fired);
        assert!((t - te).abs() < 1e-9, "event {i}: {t} vs {te}");
    }
}

// ------------------------------------------------------------------------------------------
// Errors
// ------------------------------------------------------------------------------------------

#[derive(Debug, PartialEq)]
struct Singular(f64);
impl std::fmt::Display for Singular {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "singular decoupling matrix (det = {})", self.0)
    }
}
impl std::error::Error for Singular {}

struct FailsAfter(f64);
impl OdeSystem<2> for FailsAfter {
    type Error = Singular;
    fn rhs(&mut self, t: f64, x: &Vector2<f64>) -> Result<Vector2<f64>, Singular> {
        if t > self.0 {
            Err(Singular(1e-17))
        } else {
            Ok(Vector2::new(x[1], -x[0]))
        }
    }
}

#[test]
fn rhs_error_stops_the_integration() {
    let err = integrate(
        &mut FailsAfter(0.5),
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        2.0,
        &IntegratorOptions::default(),
        &mut no_observer,
    )
    .unwrap_err();
    match &err {
        IntegrationError::Rhs { t, source } => {
            assert!(*t > 0.5 && *t < 2.0);
            assert_eq!(*source, Singular(1e-17));
        }
        other => panic!("expected Rhs, got {other:?}"),
    }
    let msg = err.to_string();
    assert!(msg.contains("right-hand side"), "{msg}");
    let src = std::error::Error::source(&err)
        .expect("source chained")
        .to_string();
    assert!(src.contains("singular"), "{src}");
}

#[test]
fn nan_yields_non_finite_error() {
    // NaN right-hand side from the start.
    let mut sys = FnSystem(|_t: f64, _x: &Vector2<f64>| Vector2::new(f64::NAN, 0.0));
    let err = integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &IntegratorOptions::default(),
        &mut no_observer,
    )
    .unwrap_err();
    assert!(
        matches!(err, IntegrationError::NonFinite { t } if t == 0.0),
        "{err:?}"
    );

    // NaN initial state.
    let err = integrate(
        &mut oscillator(),
        &mut NoEvents,
        0.0,
        Vector2::new(f64::NAN, 0.0),
        1.0,
        &IntegratorOptions::default(),
        &mut no_observer,
    )
    .unwrap_err();
    assert!(
        matches!(err, IntegrationError::NonFinite { t } if t == 0.0),
        "{err:?}"
    );

    // NaN beyond t = 0.5 (e.g. leaving the domain): steps shrink towards it, then give up.
    let mut sys = FnSystem(|t: f64, x: &Vector2<f64>| {
        if t > 0.5 {
            Vector2::new(f64::NAN, f64::NAN)
        } else {
            Vector2::new(x[1], -x[0])
        }
    });
    let err = integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &IntegratorOptions::default(),
        &mut no_observer,
    )
    .unwrap_err();
    match err {
        IntegrationError::NonFinite { t } => assert!(t <= 0.5 && t > 0.5 - 1e-9, "t = {t}"),
        other => panic!("expected NonFinite, got {other:?}"),
    }

    // Fixed-step mode cannot shrink: immediate NonFinite.
    let o = IntegratorOptions {
        h_initial: Some(0.3),
        fixed_step: true,
        ..IntegratorOptions::default()
    };
    let err = integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &o,
        &mut no_observer,
    )
    .unwrap_err();
    assert!(
        matches!(err, IntegrationError::NonFinite { t } if (t - 0.3).abs() < 1e-15),
        "{err:?}"
    );

    // Finite-time blow-up x' = x², x(0) = 1 (singular at t = 1): an error, not a panic.
    let mut sys = FnSystem(|_t: f64, x: &Vector1<f64>| x.component_mul(x));
    let err = integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector1::new(1.0),
        2.0,
        &IntegratorOptions::default(),
        &mut no_observer,
    )
    .unwrap_err();
    match err {
        IntegrationError::NonFinite { t }
        | IntegrationError::StepUnderflow { t, .. }
        | IntegrationError::MaxSteps { t, .. } => {
            // Near the singularity; the numerical blow-up time is itself only approximate.
            assert!(t > 0.99 && t < 1.0 + 1e-6, "t = {t}")
        }
        other => panic!("unexpected {other:?}"),
    }

    // NaN from an event function.
    let mut ev = FnEvent::new(
        EventSpec::terminal(Direction::Falling),
        |t: f64, _x: &Vector2<f64>| if t > 0.3 { f64::NAN } else { 1.0 },
    );
    let err = integrate(
        &mut oscillator(),
        &mut ev,
        0.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &IntegratorOptions::default(),
        &mut no_observer,
    )
    .unwrap_err();
    assert!(
        matches!(err, IntegrationError::NonFiniteEvent { index: 0, t } if t > 0.3),
        "{err:?}"
    );
}

#[test]
fn impossible_tolerance_fails_cleanly() {
    // rtol = atol = 1e-300 cannot be met in floating point.
    let o = opts(1e-300, 1e-300);
    let err = integrate(
        &mut oscillator(),
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &o,
        &mut no_observer,
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            IntegrationError::StepUnderflow { .. } | IntegrationError::MaxSteps { .. }
        ),
        "{err:?}"
    );

    // A user h_min above what the tolerance needs: underflow at h_min.
    let o = IntegratorOptions {
        h_min: 0.1,
        h_initial: Some(0.1),
        ..opts(1e-14, 1e-14)
    };
    let err = integrate(
        &mut oscillator(),
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &o,
        &mut no_observer,
    )
    .unwrap_err();
    match err {
        IntegrationError::StepUnderflow { h, h_min, .. } => {
            assert_eq!(h_min, 0.1);
            assert!(h <= 0.1);
        }
        other => panic!("expected StepUnderflow, got {other:?}"),
    }

    // Step budget.
    let o = IntegratorOptions {
        max_steps: 10,
        ..opts(1e-10, 1e-10)
    };
    let err = integrate(
        &mut oscillator(),
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        100.0,
        &o,
        &mut no_observer,
    )
    .unwrap_err();
    match err {
        IntegrationError::MaxSteps { max_steps, t } => {
            assert_eq!(max_steps, 10);
            assert!(t > 0.0 && t < 100.0);
        }
        other => panic!("expected MaxSteps, got {other:?}"),
    }
}

#[test]
fn invalid_options_are_rejected_with_field_name() {
    let d = IntegratorOptions::default();
    assert_eq!(d.validate(), Ok(()));
    let cases: Vec<(IntegratorOptions, &str)> = vec![
        (IntegratorOptions { rtol: -1.0, ..d }, "rtol"),
        (
            IntegratorOptions {
                rtol: f64::NAN,
                ..d
            },
            "rtol",
        ),
        (
            IntegratorOptions {
                atol: f64::INFINITY,
                ..d
            },
            "atol",
        ),
        (
            IntegratorOptions {
                rtol: 0.0,
                atol: 0.0,
                ..d
            },
            "atol",
        ),
        (
            IntegratorOptions {
                h_initial: Some(0.0),
                ..d
            },
            "h_initial",
        ),
        (
            IntegratorOptions {
                h_initial: Some(f64::NAN),
                ..d
            },
            "h_initial",
        ),
        (IntegratorOptions { h_min: -1.0, ..d }, "h_min"),
        (IntegratorOptions { h_max: 0.0, ..d }, "h_max"),
        (
            IntegratorOptions {
                h_max: f64::NAN,
                ..d
            },
            "h_max",
        ),
        (
            IntegratorOptions {
                h_min: 1.0,
                h_max: 0.5,
                ..d
            },
            "h_max",
        ),
        (IntegratorOptions { max_steps: 0, ..d }, "max_steps"),
        (
            IntegratorOptions {
                event_tolerance: 0.0,
                ..d
            },
            "event_tolerance",
        ),
        (
            IntegratorOptions {
                event_samples: 100_000,
                ..d
            },
            "event_samples",
        ),
        (IntegratorOptions { safety: 1.5, ..d }, "safety"),
        (IntegratorOptions { fac_min: 0.0, ..d }, "fac_min"),
        (IntegratorOptions { fac_max: 0.5, ..d }, "fac_max"),
        (IntegratorOptions { pi_beta: -0.1, ..d }, "pi_beta"),
        (
            IntegratorOptions {
                fixed_step: true,
                ..d
            },
            "h_initial",
        ),
    ];
    for (o, field) in cases {
        let e = o.validate().unwrap_err();
        assert_eq!(e.field, field);
        let msg = e.to_string();
        assert!(
            msg.contains(&format!("`{field}`")) && msg.contains("must be"),
            "{msg}"
        );
        assert!(Integrator::new(o).is_err());
        let err = integrate(
            &mut oscillator(),
            &mut NoEvents,
            0.0,
            Vector2::new(1.0, 0.0),
            1.0,
            &o,
            &mut no_observer,
        )
        .unwrap_err();
        assert!(
            matches!(&err, IntegrationError::InvalidOptions(e) if e.field == field),
            "{err:?}"
        );
        assert!(err.to_string().contains(field));
    }
}

#[test]
fn invalid_arguments_are_rejected() {
    let o = IntegratorOptions::default();
    for (t0, t1) in [(1.0, 0.0), (f64::NAN, 1.0), (0.0, f64::INFINITY)] {
        let err = integrate(
            &mut oscillator(),
            &mut NoEvents,
            t0,
            Vector2::new(1.0, 0.0),
            t1,
            &o,
            &mut no_observer,
        )
        .unwrap_err();
        assert!(
            matches!(err, IntegrationError::InvalidInterval { .. }),
            "{err:?}"
        );
    }
    // Zero-length interval: nothing to do.
    let sol = integrate(
        &mut oscillator(),
        &mut NoEvents,
        1.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &o,
        &mut no_observer,
    )
    .unwrap();
    assert_eq!(
        (sol.t, sol.x, sol.stats.accepted),
        (1.0, Vector2::new(1.0, 0.0), 0)
    );

    struct TooMany;
    impl EventSet<2> for TooMany {
        fn len(&self) -> usize {
            MAX_EVENTS + 1
        }
        fn values(&mut self, _t: f64, _x: &Vector2<f64>, out: &mut [f64]) {
            out.fill(1.0);
        }
        fn spec(&self, _i: usize) -> EventSpec {
            EventSpec::terminal(Direction::Falling)
        }
    }
    let err = integrate(
        &mut oscillator(),
        &mut TooMany,
        0.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &o,
        &mut no_observer,
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            IntegrationError::TooManyEvents {
                len: 9,
                max: MAX_EVENTS
            }
        ),
        "{err:?}"
    );
}

// ------------------------------------------------------------------------------------------
// Controller behaviour
// ------------------------------------------------------------------------------------------

#[test]
fn step_bounds_are_respected_and_steps_tile_the_interval() {
    let o = IntegratorOptions {
        h_max: 0.07,
        ..opts(1e-6, 1e-6)
    };
    let mut t_prev = 0.0;
    let mut x_prev = Vector2::new(1.0, 0.0);
    let sol = Integrator::new(o)
        .unwrap()
        .integrate(
            &mut oscillator(),
            &mut NoEvents,
            0.0,
            x_prev,
            3.0,
            &mut |s: &DenseStep<2>| {
                assert_eq!(s.t_start(), t_prev);
                assert_eq!(*s.x_start(), x_prev);
                assert!(s.h() <= 0.07 * (1.0 + 1e-9), "h = {}", s.h());
                t_prev = s.t_end();
                x_prev = *s.x_end();
            },
        )
        .unwrap();
    assert_eq!(t_prev, 3.0);
    assert_eq!(sol.x, x_prev);
    assert!(sol.h_next > 0.0);
}

#[test]
fn stiff_decay_is_stability_limited() {
    // x' = −1000 (x − cos t): mildly stiff; explicit RK is stability-limited (the PI controller
    // keeps h near the stability boundary without a cascade of rejections), and the solution still
    // meets the tolerance.
    let mut sys = FnSystem(|t: f64, x: &Vector1<f64>| Vector1::new(-1000.0 * (x[0] - t.cos())));
    let sol = integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector1::new(0.0),
        1.0,
        &opts(1e-6, 1e-8),
        &mut no_observer,
    )
    .unwrap();
    let lambda: f64 = 1000.0;
    // Exact: x = λ(λ cos t + sin t)/(λ²+1) − λ²/(λ²+1) e^{−λt}.
    let exact = lambda * (lambda * 1f64.cos() + 1f64.sin()) / (lambda * lambda + 1.0);
    assert!((sol.x[0] - exact).abs() < 1e-5);
    // Stability bound of DOPRI5 is |hλ| ≈ 3.3, so at least ~300 steps are needed.
    assert!(sol.stats.accepted > 250, "{:?}", sol.stats);
    assert!(
        sol.stats.rejected < sol.stats.accepted / 5,
        "{:?}",
        sol.stats
    );
}

#[test]
fn too_large_initial_step_is_rejected_and_recovers() {
    let o = IntegratorOptions {
        h_initial: Some(5.0),
        ..opts(1e-10, 1e-10)
    };
    let sol = integrate(
        &mut oscillator(),
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        10.0,
        &o,
        &mut no_observer,
    )
    .unwrap();
    assert!(sol.stats.rejected >= 1, "{:?}", sol.stats);
    // No starting heuristic evaluation when h_initial is given.
    assert_eq!(
        sol.stats.rhs_evals,
        1 + 6 * (sol.stats.accepted + sol.stats.rejected)
    );
    assert!((sol.x - Vector2::new(10f64.cos(), -10f64.sin())).amax() < 1e-8);
}

#[test]
fn generic_dimension_and_system_by_reference() {
    // 6-D decoupled oscillators with different frequencies, passed as &mut dyn-free references.
    struct Six;
    impl OdeSystem<6> for Six {
        type Error = Infallible;
        fn rhs(&mut self, _t: f64, x: &SVector<f64, 6>) -> Result<SVector<f64, 6>, Infallible> {
            let mut d = SVector::<f64, 6>::zeros();
            for k in 0..3 {
                let w = (k + 1) as f64;
                d[2 * k] = x[2 * k + 1];
                d[2 * k + 1] = -w * w * x[2 * k];
            }
            Ok(d)
        }
    }
    let mut x0 = SVector::<f64, 6>::zeros();
    for k in 0..3 {
        x0[2 * k] = 1.0;
    }
    let mut six = Six;
    let sys: &mut Six = &mut six;
    let sol = integrate(
        &mut &mut *sys,
        &mut NoEvents,
        0.0,
        x0,
        5.0,
        &opts(1e-10, 1e-10),
        &mut no_observer,
    )
    .unwrap();
    for k in 0..3 {
        let w = (k + 1) as f64;
        assert!((sol.x[2 * k] - (w * 5.0).cos()).abs() < 1e-8);
    }
}
