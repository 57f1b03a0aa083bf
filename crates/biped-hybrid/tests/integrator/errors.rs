//! Errors: every way an integration can fail is typed and reported.

use super::*;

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
    for method in METHODS {
        let err = integrate(
            &mut FailsAfter(0.5),
            &mut NoEvents,
            0.0,
            Vector2::new(1.0, 0.0),
            2.0,
            &base(method),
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
}

#[test]
fn nan_yields_non_finite_error() {
    for method in METHODS {
        // NaN right-hand side from the start.
        let mut sys = FnSystem(|_t: f64, _x: &Vector2<f64>| Vector2::new(f64::NAN, 0.0));
        let err = integrate(
            &mut sys,
            &mut NoEvents,
            0.0,
            Vector2::new(1.0, 0.0),
            1.0,
            &base(method),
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
            &base(method),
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
            &base(method),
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
            ..base(method)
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
            &base(method),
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
            &base(method),
            &mut no_observer,
        )
        .unwrap_err();
        assert!(
            matches!(err, IntegrationError::NonFiniteEvent { index: 0, t } if t > 0.3),
            "{err:?}"
        );
    }
}

#[test]
fn impossible_tolerance_fails_cleanly() {
    for method in METHODS {
        // rtol = atol = 1e-300 cannot be met in floating point.
        let o = opts_m(method, 1e-300, 1e-300);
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

        // A user h_min above what the tolerance needs: underflow at h_min. (DOP853 meets 1e-14 on
        // the oscillator with h = 0.1, so it gets a larger one.)
        let h_min = match method {
            Method::DormandPrince54 => 0.1,
            Method::DormandPrince853 => 0.5,
        };
        let o = IntegratorOptions {
            h_min,
            h_initial: Some(h_min),
            ..opts_m(method, 1e-14, 1e-14)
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
            IntegrationError::StepUnderflow {
                h, h_min: floor, ..
            } => {
                assert_eq!(floor, h_min);
                assert!(h <= h_min);
            }
            other => panic!("expected StepUnderflow, got {other:?}"),
        }

        // Step budget.
        let o = IntegratorOptions {
            max_steps: 10,
            ..opts_m(method, 1e-10, 1e-10)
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
    for method in METHODS {
        let o = base(method);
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
}
