//! Step-size controller behaviour.

use super::*;

#[test]
fn step_bounds_are_respected_and_steps_tile_the_interval() {
    for method in METHODS {
        let o = IntegratorOptions {
            h_max: 0.07,
            ..opts_m(method, 1e-6, 1e-6)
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
}

#[test]
fn stiff_decay_is_stability_limited() {
    for method in METHODS {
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
            &opts_m(method, 1e-6, 1e-8),
            &mut no_observer,
        )
        .unwrap();
        let lambda: f64 = 1000.0;
        // Exact: x = λ(λ cos t + sin t)/(λ²+1) − λ²/(λ²+1) e^{−λt}.
        let exact = lambda * (lambda * 1f64.cos() + 1f64.sin()) / (lambda * lambda + 1.0);
        assert!((sol.x[0] - exact).abs() < 1e-5);
        // The real stability bound is |hλ| ≈ 3.3 for DOPRI5 (at least ~300 steps are needed) and
        // |hλ| ≈ 6.1 for DOP853 (at least ~165 steps).
        let min_steps = match method {
            Method::DormandPrince54 => 250,
            Method::DormandPrince853 => 150,
        };
        assert!(
            sol.stats.accepted > min_steps,
            "{method:?}: {:?}",
            sol.stats
        );
        assert!(
            sol.stats.rejected < sol.stats.accepted / 5,
            "{method:?}: {:?}",
            sol.stats
        );
    }
}

#[test]
fn too_large_initial_step_is_rejected_and_recovers() {
    for method in METHODS {
        let o = IntegratorOptions {
            h_initial: Some(5.0),
            ..opts_m(method, 1e-10, 1e-10)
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
        assert!(sol.stats.rejected >= 1, "{method:?}: {:?}", sol.stats);
        // No starting heuristic evaluation when h_initial is given.
        assert_eq!(
            sol.stats.rhs_evals,
            1 + step_evals(method, sol.stats.accepted, sol.stats.rejected),
            "{method:?}"
        );
        assert!((sol.x - Vector2::new(10f64.cos(), -10f64.sin())).amax() < 1e-8);
    }
}

#[test]
fn generic_dimension_and_system_by_reference() {
    for method in METHODS {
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
            &opts_m(method, 1e-10, 1e-10),
            &mut no_observer,
        )
        .unwrap();
        for k in 0..3 {
            let w = (k + 1) as f64;
            assert!((sol.x[2 * k] - (w * 5.0).cos()).abs() < 1e-8);
        }
    }
}

/// An end-point-only event is bracketed over the whole step and located exactly, and it is
/// merged in time order with sampled events; its expensive values are never asked for at the
/// interior sample points.
#[test]
fn endpoint_only_events_are_located_and_ordered() {
    use biped_hybrid::integrator::*;
    use nalgebra::SVector;
    struct Two {
        sample_calls_with_expensive: usize,
    }
    impl EventSet<1> for Two {
        fn len(&self) -> usize {
            2
        }
        fn values(&mut self, t: f64, _x: &SVector<f64, 1>, out: &mut [f64]) {
            out[0] = 0.7 - t; // end-point-only, crosses at 0.7
            out[1] = 0.9 - t; // sampled, crosses at 0.9
        }
        fn sample_values(&mut self, t: f64, _x: &SVector<f64, 1>, out: &mut [f64]) {
            self.sample_calls_with_expensive += 1;
            out[0] = f64::NAN; // must be ignored: the event is end-point-only
            out[1] = 0.9 - t;
        }
        fn spec(&self, i: usize) -> EventSpec {
            let s = EventSpec::terminal(Direction::Falling);
            if i == 0 { s.endpoints_only() } else { s }
        }
    }
    for method in [Method::DormandPrince54, Method::DormandPrince853] {
        let opts = IntegratorOptions {
            method,
            h_initial: Some(2.0),
            h_max: 2.0,
            ..Default::default()
        };
        let mut sys = FnSystem(|_t: f64, _x: &SVector<f64, 1>| SVector::<f64, 1>::new(1.0));
        let mut ev = Two {
            sample_calls_with_expensive: 0,
        };
        let sol = integrate(
            &mut sys,
            &mut ev,
            0.0,
            SVector::<f64, 1>::zeros(),
            2.0,
            &opts,
            &mut |_| {},
        );
        let hit = sol.expect("integrates").event.expect("an event fires");
        assert_eq!(
            hit.index, 0,
            "{method:?}: the earlier (end-point-only) event wins"
        );
        assert!(
            (hit.t - 0.7).abs() < 1e-10,
            "{method:?}: located at {}",
            hit.t
        );
        assert!(
            ev.sample_calls_with_expensive > 0,
            "interior samples went through sample_values"
        );
    }
}

/// At the end of every accepted step the events receive the integrator's own rate, which is
/// exactly f(t, x) there; `values` is then not called for that point.
#[test]
fn step_end_events_receive_the_exact_rate() {
    struct Recorder {
        with_rate: usize,
        plain: usize,
        worst: f64,
    }
    impl EventSet<2> for Recorder {
        fn len(&self) -> usize {
            1
        }
        fn values(&mut self, _t: f64, x: &Vector2<f64>, out: &mut [f64]) {
            self.plain += 1;
            out[0] = x[0] + 2.0; // never crosses
        }
        fn values_with_rate(
            &mut self,
            t: f64,
            x: &Vector2<f64>,
            rate: &Vector2<f64>,
            out: &mut [f64],
        ) {
            self.with_rate += 1;
            let exact = Vector2::new(x[1], -x[0] * (1.0 + 0.1 * t));
            self.worst = self.worst.max((rate - exact).amax());
            out[0] = x[0] + 2.0;
        }
        fn sample_values(&mut self, _t: f64, x: &Vector2<f64>, out: &mut [f64]) {
            out[0] = x[0] + 2.0;
        }
        fn spec(&self, _i: usize) -> EventSpec {
            EventSpec::terminal(Direction::Falling).endpoints_only()
        }
    }
    for method in METHODS {
        let mut sys =
            FnSystem(|t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0] * (1.0 + 0.1 * t)));
        let mut rec = Recorder {
            with_rate: 0,
            plain: 0,
            worst: 0.0,
        };
        let sol = integrate(
            &mut sys,
            &mut rec,
            0.0,
            Vector2::new(1.0, 0.0),
            5.0,
            &opts_m(method, 1e-9, 1e-9),
            &mut no_observer,
        )
        .unwrap();
        // The start and every step's end.
        assert_eq!(rec.with_rate, sol.stats.accepted + 1, "{method:?}");
        assert_eq!(
            rec.worst, 0.0,
            "{method:?}: rate differs from f(t, x) by {}",
            rec.worst
        );
        // Nothing is evaluated without a rate (sample points call sample_values).
        assert_eq!(rec.plain, 0, "{method:?}");
    }
}

/// Locating a sampled event goes through `sample_values` only: the expensive end-point-only
/// values (contact forces) are not computed at the root finder's points, and the crossing is
/// located as precisely as with the full values.
#[test]
fn locating_a_sampled_event_does_not_evaluate_the_end_point_only_ones() {
    struct Pair {
        plain: usize,
    }
    impl EventSet<2> for Pair {
        fn len(&self) -> usize {
            2
        }
        fn values(&mut self, t: f64, x: &Vector2<f64>, out: &mut [f64]) {
            self.plain += 1;
            self.sample_values(t, x, out);
            out[1] = x[0] + 2.0; // expensive, never crosses
        }
        fn values_with_rate(
            &mut self,
            t: f64,
            x: &Vector2<f64>,
            _rate: &Vector2<f64>,
            out: &mut [f64],
        ) {
            self.sample_values(t, x, out);
            out[1] = x[0] + 2.0; // cheap given the rate
        }
        fn sample_values(&mut self, _t: f64, x: &Vector2<f64>, out: &mut [f64]) {
            out[0] = x[0]; // cos t: falls through zero at π/2
            out[1] = f64::NAN; // not computed here
        }
        fn spec(&self, i: usize) -> EventSpec {
            let s = EventSpec::terminal(Direction::Falling);
            if i == 1 { s.endpoints_only() } else { s }
        }
    }
    for method in METHODS {
        let mut pair = Pair { plain: 0 };
        let o = IntegratorOptions {
            event_tolerance: 1e-12,
            ..opts_m(method, 1e-12, 1e-12)
        };
        let sol = integrate(
            &mut oscillator(),
            &mut pair,
            0.0,
            Vector2::new(1.0, 0.0),
            10.0,
            &o,
            &mut no_observer,
        )
        .unwrap();
        let hit = sol.event.expect("the sampled event fires");
        assert_eq!(hit.index, 0, "{method:?}");
        assert!(
            (hit.t - std::f64::consts::FRAC_PI_2).abs() < 2e-12,
            "{method:?}: located at {}",
            hit.t
        );
        assert_eq!(
            pair.plain, 0,
            "{method:?}: values called {} times",
            pair.plain
        );
    }
}
