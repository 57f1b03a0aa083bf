//! Two-domain hybrid systems with closed-form solutions (`biped_testkit::cycles`), run by
//! [`cycle::step`] as it is: the engine runs any sequence of domains.
//!
//! * A ball that flies (ẍ = −g), sticks to the ground where it lands (a plastic impact), rests
//!   there for a dwell time T_d measured by a clock coordinate, and is launched again with
//!   velocity v₀, which closes the cycle. Flight time, impact velocity, the entry state handed
//!   to the reset, the dwell and the next start are all closed form; a ceiling witness is a
//!   typed failure at a closed-form time; the cycle is a fixed point of its Poincaré map.
//! * A bilinear oscillator: a soft spring (ω₁) for x > 0 and a stiff one (ω₂) for x < 0, one
//!   domain each. Started at x = 0 with velocity v₀ it takes half a period in each, π/ω₁ + π/ω₂
//!   in all, and comes back to (0, v₀): a transcendental closed form that checks the
//!   integration, the event location and the observer's dense output. With the stiff domain's
//!   witness leading back to the soft one, the cycle never closes and the engine stops it after
//!   [`MAX_SEGMENTS`] segments; a too short `max_duration` is [`FlowFailure::TooLong`].

use biped_hybrid::cycle::{self, CycleOptions, CycleRun, MAX_SEGMENTS};
use biped_hybrid::domain::FlowFailure;
use biped_hybrid::integrator::{DenseStep, IntegratorOptions};
use biped_testkit::cycles::*;
use nalgebra::{SVector, Vector2, Vector3};
use std::f64::consts::PI;

/// Tolerance on times and states against their closed forms.
const TOL: f64 = 1e-9;

/// Assert `|actual − expected| ≤ tol` with a message naming the quantity.
fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: {actual} vs {expected} (difference {:e}, tolerance {tol:e})",
        actual - expected
    );
}

/// Assert that two vectors agree component-wise to `tol`.
fn assert_vec_close<const D: usize>(
    actual: &SVector<f64, D>,
    expected: &SVector<f64, D>,
    tol: f64,
    what: &str,
) {
    assert!(
        (actual - expected).amax() <= tol,
        "{what}: {actual:?} vs {expected:?} (max difference {:e})",
        (actual - expected).amax()
    );
}

/// Check one ball cycle from (h0, u0, ·) against its closed form.
fn check_ball_cycle(run: &CycleRun<BallDomain, BallReset, 3>, h0: f64, u0: f64) {
    let segments: Vec<_> = run.segments().collect();
    let labels: Vec<_> = segments.iter().map(|s| (s.domain, s.witness)).collect();
    assert_eq!(
        labels,
        [
            (BallDomain::Flight, "ground contact"),
            (BallDomain::Stuck, "dwell over")
        ]
    );
    let (flight, stuck) = (segments[0], segments[1]);
    let t_flight = flight_time(h0, u0);
    let v_impact = -(u0 * u0 + 2.0 * G * h0).sqrt();

    assert_eq!(flight.start, 0.0);
    assert_close(flight.duration, t_flight, TOL, "flight time");
    assert_vec_close(
        &flight.x_end,
        &Vector3::new(0.0, v_impact, 0.0),
        TOL,
        "state at touchdown",
    );
    let BallReset::Impact { velocity, apex } = flight.reset else {
        panic!("the flight ends in an impact: {:?}", flight.reset);
    };
    assert_close(velocity, v_impact, TOL, "impact velocity");
    assert_close(
        apex,
        h0 + u0 * u0 / (2.0 * G),
        1e-15,
        "apex from the entry state",
    );

    assert_close(stuck.start, t_flight, TOL, "start of the dwell");
    assert_eq!(stuck.start, flight.start + flight.duration);
    assert_close(stuck.duration, DWELL, TOL, "dwell");
    assert_vec_close(
        &stuck.x_end,
        &Vector3::new(0.0, 0.0, DWELL),
        TOL,
        "state at the end of the dwell",
    );
    let BallReset::Launch { dwell } = stuck.reset else {
        panic!("the dwell ends in a launch: {:?}", stuck.reset);
    };
    assert_close(dwell, DWELL, TOL, "dwell from the clock");

    assert_eq!(run.last(), stuck);
    assert_close(run.duration(), t_flight + DWELL, TOL, "cycle duration");
    assert_eq!(run.x_next, Vector3::new(0.0, V0, 0.0));
    assert!(run.stats().accepted >= 2, "both domains integrated");
}

/// The ball's cycle from a drop that is not periodic, then five periodic cycles from its
/// `x_next`: segments, witnesses, durations, states and resets against the closed form.
#[test]
fn ball_cycle_matches_closed_form_and_repeats() {
    let mut ball = Ball::new(HIGH_CEILING);
    let opts = CycleOptions {
        integrator: IntegratorOptions::default(),
        max_duration: 10.0,
    };
    // Thrown up at 1 m/s from 0.5 m: not the periodic orbit; the launch makes it so.
    let (h0, u0) = (0.5, 1.0);
    let run = cycle::step(
        &mut ball,
        BallDomain::Flight,
        &Vector3::new(h0, u0, 0.0),
        &opts,
        None,
    )
    .expect("the first cycle closes");
    check_ball_cycle(&run, h0, u0);
    assert_close(
        run.duration(),
        (1.0 + (1.0 + 2.0 * G * 0.5_f64).sqrt()) / G + DWELL,
        TOL,
        "first cycle",
    );

    let mut x = run.x_next;
    for k in 0..5 {
        let run = cycle::step(&mut ball, BallDomain::Flight, &x, &opts, None)
            .unwrap_or_else(|e| panic!("periodic cycle {k}: {e:?}"));
        check_ball_cycle(&run, 0.0, V0);
        assert_close(run.duration(), 2.0 * V0 / G + DWELL, TOL, "period");
        assert_eq!(run.x_next, x, "cycle {k} returns to its start");
        x = run.x_next;
    }
}

/// A cycle may start in its second domain: from rest in "stuck", one segment closes it.
#[test]
fn ball_cycle_starts_in_any_domain() {
    let mut ball = Ball::new(HIGH_CEILING);
    let opts = CycleOptions {
        integrator: IntegratorOptions::default(),
        max_duration: 10.0,
    };
    let run = cycle::step(&mut ball, BallDomain::Stuck, &Vector3::zeros(), &opts, None)
        .expect("the dwell closes the cycle");
    let segments: Vec<_> = run.segments().map(|s| (s.domain, s.witness)).collect();
    assert_eq!(segments, [(BallDomain::Stuck, "dwell over")]);
    assert_close(run.duration(), DWELL, TOL, "dwell alone");
    assert_eq!(run.x_next, Vector3::new(0.0, V0, 0.0));

    // A moving ball cannot start in the stuck domain: its entry check fails, before any
    // integration.
    let moving = cycle::step(
        &mut ball,
        BallDomain::Stuck,
        &Vector3::new(0.0, 1.0, 0.0),
        &opts,
        None,
    );
    assert_eq!(moving.unwrap_err(), BallFailure::NotAtRest { t: 0.0 });
}

/// A ceiling below the apex: the "too high" witness fails the cycle at the closed-form time
/// h(t) = ceiling, during the flight of the second cycle as well as the first.
#[test]
fn ball_hitting_the_ceiling_is_a_typed_failure_at_its_time() {
    let ceiling = 0.3;
    let mut ball = Ball::new(ceiling);
    let opts = CycleOptions {
        integrator: IntegratorOptions::default(),
        max_duration: 10.0,
    };
    let expected = (V0 - (V0 * V0 - 2.0 * G * ceiling).sqrt()) / G;
    let failure = cycle::step(
        &mut ball,
        BallDomain::Flight,
        &Vector3::new(0.0, V0, 0.0),
        &opts,
        None,
    )
    .unwrap_err();
    let BallFailure::TooHigh { t } = failure else {
        panic!("expected the ceiling, got {failure:?}");
    };
    assert_close(t, expected, TOL, "time at the ceiling");

    // The ceiling also fails a cycle that starts in "stuck": there the flight is the next
    // cycle's (the launch closes the cycle), from its `x_next`, at the same time.
    let run = cycle::step(&mut ball, BallDomain::Stuck, &Vector3::zeros(), &opts, None)
        .expect("the dwell alone closes");
    let failure = cycle::step(&mut ball, BallDomain::Flight, &run.x_next, &opts, None).unwrap_err();
    let BallFailure::TooHigh { t } = failure else {
        panic!("expected the ceiling, got {failure:?}");
    };
    assert_close(t, expected, TOL, "time at the ceiling after a dwell");
}

/// A `max_duration` shorter than the cycle is [`FlowFailure::TooLong`], whichever domain it
/// falls in; invalid integrator options are [`FlowFailure::Options`].
#[test]
fn ball_flow_failures_convert_into_the_cycle_failure() {
    let mut ball = Ball::new(HIGH_CEILING);
    let x0 = Vector3::new(0.0, V0, 0.0);
    let period = 2.0 * V0 / G + DWELL;
    for max_duration in [0.5 * V0 / G, 2.0 * V0 / G + 0.5 * DWELL] {
        let opts = CycleOptions {
            integrator: IntegratorOptions::default(),
            max_duration,
        };
        let failure = cycle::step(&mut ball, BallDomain::Flight, &x0, &opts, None).unwrap_err();
        assert_eq!(
            failure,
            BallFailure::Flow(FlowFailure::TooLong { max_duration })
        );
    }
    // Just long enough: the cycle closes.
    let opts = CycleOptions {
        integrator: IntegratorOptions::default(),
        max_duration: period + 1e-6,
    };
    let run = cycle::step(&mut ball, BallDomain::Flight, &x0, &opts, None).expect("closes");
    assert_close(run.duration(), period, TOL, "period");

    let bad = CycleOptions {
        integrator: IntegratorOptions {
            rtol: -1.0,
            ..IntegratorOptions::default()
        },
        max_duration: 10.0,
    };
    let failure = cycle::step(&mut ball, BallDomain::Flight, &x0, &bad, None).unwrap_err();
    let BallFailure::Flow(FlowFailure::Options(e)) = failure else {
        panic!("expected invalid options, got {failure:?}");
    };
    assert_eq!(e.field, "rtol");
}

/// Half a period in each spring, checked five cycles in a row from each `x_next`, and the
/// observer's dense output against the closed form.
#[test]
fn bilinear_oscillator_matches_closed_form_and_repeats() {
    let mut spring = Bilinear::new(true, NO_LIMIT);
    let opts = tight(100.0);
    let (t_soft, t_stiff) = (PI / OMEGA_SOFT, PI / OMEGA_STIFF);
    let mut x = Vector2::new(0.0, SPEED);
    for k in 0..5 {
        let mut steps: Vec<(Spring, DenseStep<2>)> = Vec::new();
        let mut observe = |label: Spring, d: &DenseStep<2>| steps.push((label, *d));
        let run = cycle::step(&mut spring, Spring::Soft, &x, &opts, Some(&mut observe))
            .unwrap_or_else(|e| panic!("cycle {k}: {e:?}"));

        let segments: Vec<_> = run.segments().collect();
        let names: Vec<_> = segments.iter().map(|s| (s.domain, s.witness)).collect();
        assert_eq!(
            names,
            [
                (Spring::Soft, "soft to stiff"),
                (Spring::Stiff, "stiff to soft")
            ]
        );
        assert_close(segments[0].duration, t_soft, TOL, "soft half period");
        assert_close(segments[1].start, t_soft, TOL, "switch time");
        assert_close(segments[1].duration, t_stiff, TOL, "stiff half period");
        assert_vec_close(
            &segments[0].x_end,
            &Vector2::new(0.0, -SPEED),
            TOL,
            "state at the switch",
        );
        assert_vec_close(
            &segments[1].x_end,
            &Vector2::new(0.0, SPEED),
            TOL,
            "state at the end",
        );
        assert_close(run.duration(), t_soft + t_stiff, TOL, "period");
        assert_vec_close(&run.x_next, &Vector2::new(0.0, SPEED), TOL, "x_next");
        assert_eq!(
            run.x_next[0], 0.0,
            "the reset lands on the switching surface"
        );

        // The observer saw the soft steps, then the stiff ones, back to back from 0 to the
        // end of the cycle, each domain's last step cut at its crossing; the dense output
        // follows the closed form.
        let first_stiff = steps
            .iter()
            .position(|(l, _)| *l == Spring::Stiff)
            .expect("stiff steps");
        assert!(first_stiff > 0);
        assert!(
            steps[first_stiff..]
                .iter()
                .all(|(l, _)| *l == Spring::Stiff)
        );
        assert!(steps[first_stiff - 1].1.is_truncated());
        assert!(steps.last().unwrap().1.is_truncated());
        assert_eq!(steps[0].1.t_start(), 0.0);
        assert_eq!(steps[first_stiff].1.t_start(), segments[1].start);
        assert_eq!(steps.last().unwrap().1.t_end(), run.duration());
        for pair in steps.windows(2) {
            assert_eq!(pair[0].1.t_end(), pair[1].1.t_start(), "contiguous steps");
        }
        for (_, d) in &steps {
            let t = 0.5 * (d.t_start() + d.t_end());
            assert_vec_close(&d.eval(t), &oscillator_at(t), 1e-8, "dense output");
        }
        x = run.x_next;
    }
}

/// The soft spring's stretch limit below the amplitude SPEED/ω₁: the typed failure at
/// x(t) = limit, t = asin(limit ω₁ / SPEED)/ω₁.
#[test]
fn bilinear_oscillator_overstretched_at_its_time() {
    let limit = 0.5 * SPEED / OMEGA_SOFT;
    let mut spring = Bilinear::new(true, limit);
    let failure = cycle::step(
        &mut spring,
        Spring::Soft,
        &Vector2::new(0.0, SPEED),
        &tight(100.0),
        None,
    )
    .unwrap_err();
    let SpringFailure::Overstretched { t } = failure else {
        panic!("expected overstretched, got {failure:?}");
    };
    assert_close(t, (0.5_f64).asin() / OMEGA_SOFT, TOL, "time at the limit");
}

/// The stiff half leading back to the soft one: the cycle never closes, and the engine stops
/// it after [`MAX_SEGMENTS`] segments with [`FlowFailure::TooManySegments`], not at its
/// duration limit (which would take far more half periods).
#[test]
fn a_cycle_that_never_closes_is_too_many_segments() {
    let mut spring = Bilinear::new(false, NO_LIMIT);
    let max_duration = 100.0;
    assert!(max_duration > MAX_SEGMENTS as f64 * PI / OMEGA_SOFT);
    let mut labels = Vec::new();
    let mut observe = |label: Spring, _d: &DenseStep<2>| {
        if labels.last() != Some(&label) {
            labels.push(label);
        }
    };
    let failure = cycle::step(
        &mut spring,
        Spring::Soft,
        &Vector2::new(0.0, SPEED),
        &tight(max_duration),
        Some(&mut observe),
    )
    .unwrap_err();
    assert_eq!(
        failure,
        SpringFailure::Flow(FlowFailure::TooManySegments { max: MAX_SEGMENTS })
    );
    // It went back and forth MAX_SEGMENTS times.
    let expected: Vec<_> = (0..MAX_SEGMENTS)
        .map(|i| {
            if i % 2 == 0 {
                Spring::Soft
            } else {
                Spring::Stiff
            }
        })
        .collect();
    assert_eq!(labels, expected);
}

/// A `max_duration` that ends inside the second domain: [`FlowFailure::TooLong`].
#[test]
fn bilinear_oscillator_too_long() {
    let mut spring = Bilinear::new(true, NO_LIMIT);
    let max_duration = PI / OMEGA_SOFT + 0.5 * PI / OMEGA_STIFF;
    let failure = cycle::step(
        &mut spring,
        Spring::Soft,
        &Vector2::new(0.0, SPEED),
        &tight(max_duration),
        None,
    )
    .unwrap_err();
    assert_eq!(
        failure,
        SpringFailure::Flow(FlowFailure::TooLong { max_duration })
    );
}
