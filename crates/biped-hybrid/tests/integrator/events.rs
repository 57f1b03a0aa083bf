//! Event location.

use super::*;

#[test]
fn cosine_falling_zero_located_at_half_pi() {
    for method in METHODS {
        let o = IntegratorOptions {
            event_tolerance: 1e-12,
            ..opts_m(method, 1e-12, 1e-12)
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
            "{method:?}: t = {}, off by {}",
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
}

#[test]
fn projectile_ground_hit_located_to_tolerance() {
    for method in METHODS {
        for tol in [1e-6, 1e-9, 1e-12] {
            let o = IntegratorOptions {
                event_tolerance: tol,
                ..base(method)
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
                "{method:?} tol {tol}: t {} before root {exact}",
                hit.t
            );
            assert!(
                hit.t - exact <= tol + 1e-14,
                "{method:?} tol {tol}: t {} vs {exact}",
                hit.t
            );
            assert!(hit.x[0] < 0.0 && hit.x[0] > -(G * exact + 3.0) * (tol + 1e-14));
        }
    }
}

#[test]
fn root_finder_converges_superlinearly() {
    for method in METHODS {
        // With no interior samples, event evaluations = 1 (at t0) + 1 per accepted step + the root
        // finder's iterations. Bisection alone would need ~log2(h / 1e-12) ≈ 40 of them (Illinois takes ~10); regula falsi
        // without the Illinois modification stalls on the convex parabola.
        for (y0, v0) in [(1.0, 3.0), (10.0, -2.0), (0.5, 0.0)] {
            let o = IntegratorOptions {
                event_samples: 0,
                event_tolerance: 1e-12,
                ..base(method)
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
            assert!(
                iterations <= 15,
                "{method:?}: {iterations} root-finder iterations"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn projectile_impacts_located(y0 in 0.01f64..10.0, v0 in -5.0f64..5.0, samples in 0usize..10, m in 0usize..2) {
        let o = IntegratorOptions { event_samples: samples, ..base(METHODS[m]) };
        let mut ground = FnEvent::new(EventSpec::terminal(Direction::Falling), |_t, x: &Vector2<f64>| x[0]);
        let sol = integrate(&mut projectile(), &mut ground, 0.0, Vector2::new(y0, v0), 100.0, &o, &mut no_observer).unwrap();
        let hit = sol.event.unwrap();
        let exact = projectile_impact(y0, v0);
        prop_assert!(hit.t >= exact - 1e-13 && hit.t - exact <= 1e-12 + 1e-13, "{:?}: t {} exact {}", METHODS[m], hit.t, exact);
    }
}

/// The simplest walker's step until heelstrike (crates/biped-testkit) at rtol = atol = 1e-10.
fn simplest_walker_step(method: Method) -> biped_hybrid::integrator::Solution<4> {
    biped_testkit::ode::simplest_walker_step(method, 1e-10)
}

#[test]
fn both_methods_locate_the_same_heelstrike() {
    // A nonlinear guard with a scuff (falling crossing at mid-stance, ignored by the direction)
    // and an armed rising crossing at heelstrike: both methods must find the same event.
    let a = simplest_walker_step(Method::DormandPrince54);
    let b = simplest_walker_step(Method::DormandPrince853);
    let (ha, hb) = (a.event.unwrap(), b.event.unwrap());
    eprintln!(
        "heelstrike: DP5(4) t = {:.12} {:?}; DOP853 t = {:.12} {:?}",
        ha.t, a.stats, hb.t, b.stats
    );
    assert!(ha.x[0] < -0.1 && hb.x[0] < -0.1, "fired before heelstrike");
    assert!((ha.t - hb.t).abs() < 1e-8, "{} vs {}", ha.t, hb.t);
    assert!((ha.x - hb.x).amax() < 1e-8, "{} vs {}", ha.x, hb.x);
    // The guard holds at both located states (past the crossing by at most event_tolerance).
    for h in [ha, hb] {
        let g = h.x[1] - 2.0 * h.x[0];
        assert!(g > 0.0 && g < 1e-10, "guard {g}");
    }
    assert!(b.stats.accepted * 3 < a.stats.accepted);
}

#[test]
fn method_defaults_to_dp54() {
    assert_eq!(IntegratorOptions::default().method, Method::DormandPrince54);
    assert_eq!(Method::default(), Method::DormandPrince54);
    assert_eq!(
        (
            Method::DormandPrince54.order(),
            Method::DormandPrince853.order()
        ),
        (5, 8)
    );
    // Options with DOP853 validate like any others.
    let o = base(Method::DormandPrince853);
    assert_eq!(o.validate(), Ok(()));
    assert_eq!(Integrator::new(o).unwrap().options().method, o.method);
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
    for method in METHODS {
        // Swing-foot-like height: 0 at t0, positive, then back through 0 at t = π.
        let falling_armed = EventSpec::terminal(Direction::Falling).armed_when_positive();
        let mut ev = TimeEvents {
            g: [|t: f64| t.sin()],
            spec: [falling_armed],
            fired: vec![],
        };
        let sol = run_time_events(&mut ev, 10.0, &base(method));
        assert!((sol.event.unwrap().t - PI).abs() < 1e-11);

        // Starts at 0, dips *below* first (foot scuffing right after the start), then lifts and lands at
        // t = 2: g = −t(t−1)(t−2). Without arming this fires at t0; with arming only at t = 2.
        let g: fn(f64) -> f64 = |t| -t * (t - 1.0) * (t - 2.0);
        let mut ev = TimeEvents {
            g: [g],
            spec: [falling_armed],
            fired: vec![],
        };
        let sol = run_time_events(&mut ev, 10.0, &base(method));
        let hit = sol.event.expect("fires at the landing");
        assert!((hit.t - 2.0).abs() < 1e-11, "t = {}", hit.t);
        assert_eq!(ev.fired, vec![(0, hit.t)]);

        let mut ev = TimeEvents {
            g: [g],
            spec: [EventSpec::terminal(Direction::Falling)],
            fired: vec![],
        };
        let sol = run_time_events(&mut ev, 10.0, &base(method));
        let hit = sol
            .event
            .expect("unarmed semantics: leaving g = 0 downwards is a crossing");
        assert!(hit.t <= 1e-11, "t = {}", hit.t);
    }
}

#[test]
fn never_armed_event_never_fires() {
    for method in METHODS {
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
            ..base(method)
        };
        let sol = run_time_events(&mut ev, 3.0, &o);
        assert!(sol.event.is_none());
        assert_eq!(sol.t, 3.0);
        assert!(ev.fired.is_empty());
        assert_eq!(sol.event_counts, [0; MAX_EVENTS]);
    }
}

#[test]
fn scuff_within_one_step_is_detected() {
    for method in METHODS {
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
            ..base(method)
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
}

#[test]
fn scuff_with_automatic_step_is_detected() {
    for method in METHODS {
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
            &base(method),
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
}

#[test]
fn direction_filtering() {
    for method in METHODS {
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
            let sol = run_time_events(&mut ev, 3.0, &base(method));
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
        assert!(run_time_events(&mut ev, 3.0, &base(method)).event.is_none());
    }
}

#[test]
fn earliest_event_wins_and_non_terminal_events_are_reported() {
    for method in METHODS {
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
            ..base(method)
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
}

#[test]
fn non_terminal_events_repeat_and_arming_resets() {
    for method in METHODS {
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
            ..base(method)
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
}

/// `integrate_unobserved` passes a DOP853 step on its cubic interpolant while every sampled
/// event stays its `screen_margin` from zero, else samples it on the dense output: the same
/// solution, events and counts as `integrate` to the bit, with fewer evaluations; an event
/// without a margin keeps the dense output on every step.
#[test]
fn unobserved_integration_screens_on_the_cubic_with_the_same_result() {
    for method in METHODS {
        for margin in [1e-3, f64::INFINITY] {
            // Non-terminal crossings of cos t + 0.3 (both ways) and shallow dips of
            // cos t + 1 − 1e-5 below zero near t = π, 3π, …, until the terminal t = 20.
            let run = |observed: bool| {
                let spec = |s: EventSpec| s.screened_within(margin);
                let mut ev = StateEvents([
                    (
                        spec(EventSpec::non_terminal(Direction::Either)),
                        |_t, x: &Vector2<f64>| x[0] + 0.3,
                    ),
                    (
                        spec(EventSpec::non_terminal(Direction::Either)),
                        |_t, x: &Vector2<f64>| x[0] + 1.0 - 1e-5,
                    ),
                    (
                        spec(EventSpec::terminal(Direction::Falling)),
                        |t, _x: &Vector2<f64>| 20.0 - t,
                    ),
                ]);
                let o = base(method);
                let integrator = Integrator::new(o).unwrap();
                let x0 = Vector2::new(1.0, 0.0);
                if observed {
                    integrator
                        .integrate(&mut oscillator(), &mut ev, 0.0, x0, 30.0, &mut no_observer)
                        .unwrap()
                } else {
                    integrator
                        .integrate_unobserved(&mut oscillator(), &mut ev, 0.0, x0, 30.0)
                        .unwrap()
                }
            };
            let (seen, unseen) = (run(true), run(false));
            assert_eq!(seen.t, unseen.t, "{method:?} margin {margin}");
            assert_eq!(seen.x, unseen.x);
            assert_eq!(seen.event, unseen.event);
            assert_eq!(seen.event_counts, unseen.event_counts);
            assert_eq!(seen.stats.accepted, unseen.stats.accepted);
            assert!(seen.event_counts[0] >= 6, "{:?}", seen.event_counts);
            let saves = method == Method::DormandPrince853 && margin.is_finite();
            if saves {
                assert!(unseen.stats.rhs_evals < seen.stats.rhs_evals);
            } else {
                assert_eq!(unseen.stats.rhs_evals, seen.stats.rhs_evals);
            }
        }
    }
}

/// Events given as plain functions of (t, x).
struct StateEvents<const N: usize>([(EventSpec, fn(f64, &Vector2<f64>) -> f64); N]);

impl<const N: usize> EventSet<2> for StateEvents<N> {
    fn len(&self) -> usize {
        N
    }
    fn values(&mut self, t: f64, x: &Vector2<f64>, out: &mut [f64]) {
        for (o, (_, g)) in out.iter_mut().zip(&self.0) {
            *o = g(t, x);
        }
    }
    fn spec(&self, i: usize) -> EventSpec {
        self.0[i].0
    }
}
