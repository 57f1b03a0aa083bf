//! Accuracy: errors tied to the tolerance, invariants.

use super::*;

#[test]
fn harmonic_oscillator_error_tied_to_tolerance() {
    for method in METHODS {
        for (tol, bound) in [(1e-6, 1e-4), (1e-8, 1e-6), (1e-10, 1e-8)] {
            let sol = integrate(
                &mut oscillator(),
                &mut NoEvents,
                0.0,
                Vector2::new(1.0, 0.0),
                10.0,
                &opts_m(method, tol, tol),
                &mut no_observer,
            )
            .unwrap();
            assert_eq!(sol.t, 10.0);
            assert!(sol.event.is_none());
            let err = (sol.x - Vector2::new(10f64.cos(), -10f64.sin())).amax();
            assert!(err < bound, "{method:?} tol {tol}: error {err} >= {bound}");
            // And the tolerance is not absurdly over-satisfied (the controller does work).
            assert!(
                err > tol * 1e-3,
                "{method:?} tol {tol}: error {err} suspiciously small"
            );
            // Bookkeeping: f(x0), one for the starting heuristic, then per attempt (see step_evals).
            let s = sol.stats;
            assert_eq!(
                s.rhs_evals,
                2 + step_evals(method, s.accepted, s.rejected),
                "{method:?}"
            );
        }
    }
}

#[test]
fn tighter_tolerance_takes_more_steps_and_is_more_accurate() {
    for method in METHODS {
        let mut prev = (0usize, f64::INFINITY);
        for tol in [1e-4, 1e-6, 1e-8, 1e-10, 1e-12] {
            let sol = integrate(
                &mut oscillator(),
                &mut NoEvents,
                0.0,
                Vector2::new(1.0, 0.0),
                10.0,
                &opts_m(method, tol, tol),
                &mut no_observer,
            )
            .unwrap();
            let err = (sol.x - Vector2::new(10f64.cos(), -10f64.sin())).amax();
            assert!(sol.stats.accepted > prev.0, "{method:?} tol {tol}");
            assert!(err < prev.1, "{method:?} tol {tol}: {err} >= {}", prev.1);
            prev = (sol.stats.accepted, err);
        }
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
    for method in METHODS {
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
            &opts_m(method, 1e-12, 1e-12),
            &mut |step: &DenseStep<4>| {
                let (en, l) = kepler_invariants(step.x_end());
                worst.0 = worst.0.max((en - e0).abs());
                worst.1 = worst.1.max((l - l0).abs());
            },
        )
        .unwrap();
        assert!(worst.0 < 1e-9, "{method:?}: energy drift {}", worst.0);
        assert!(
            worst.1 < 1e-9,
            "{method:?}: angular momentum drift {}",
            worst.1
        );
        let dpos = ((sol.x[0] - s0[0]).powi(2) + (sol.x[1] - s0[1]).powi(2)).sqrt();
        assert!(dpos < 1e-8, "{method:?}: orbit does not close: {dpos}");
        assert!((sol.x - s0).amax() < 1e-8);
    }
}

#[test]
fn dop853_needs_fewer_rhs_evaluations_than_dp54_at_tight_tolerance() {
    // One period of the e = 0.5 Kepler orbit at rtol = atol = 1e-10 (dense output included in
    // DOP853's count), and the result is at least as accurate.
    let e: f64 = 0.5;
    let s0 = Vector4::new(1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt());
    let run = |method| {
        integrate(
            &mut Kepler,
            &mut NoEvents,
            0.0,
            s0,
            2.0 * PI,
            &opts_m(method, 1e-10, 1e-10),
            &mut no_observer,
        )
        .unwrap()
    };
    let (dp54, dop853) = (run(Method::DormandPrince54), run(Method::DormandPrince853));
    let (err54, err853) = ((dp54.x - s0).amax(), (dop853.x - s0).amax());
    eprintln!(
        "Kepler at 1e-10: DP5(4) {:?} error {err54:.3e}; DOP853 {:?} error {err853:.3e}",
        dp54.stats, dop853.stats
    );
    for s in [&dp54, &dop853] {
        assert!((s.x - s0).amax() < 1e-7);
    }
    assert_eq!(
        dop853.stats.rhs_evals,
        2 + step_evals(
            Method::DormandPrince853,
            dop853.stats.accepted,
            dop853.stats.rejected
        )
    );
    // Measured 660 vs 1088 evaluations (38 + 8 rejected vs 181 steps).
    assert!(
        dop853.stats.rhs_evals * 4 < dp54.stats.rhs_evals * 3,
        "DOP853 {:?} vs DP5(4) {:?}",
        dop853.stats,
        dp54.stats
    );
    assert!(dop853.stats.accepted * 3 < dp54.stats.accepted);
}
