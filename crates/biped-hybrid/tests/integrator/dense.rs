//! Dense output.

use super::order::observed_orders;
use super::*;

#[test]
fn dense_output_matches_exact_solution_between_steps() {
    for method in METHODS {
        let mut worst = 0.0f64;
        let mut steps = 0;
        let sol = integrate(
            &mut oscillator(),
            &mut NoEvents,
            0.0,
            Vector2::new(1.0, 0.0),
            10.0,
            &opts_m(method, 1e-10, 1e-10),
            &mut |s: &DenseStep<2>| {
                steps += 1;
                assert_eq!(s.method(), method);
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
        assert!(worst < 1e-8, "{method:?}: dense output error {worst}");
    }
}

#[test]
fn dense_output_is_exact_for_quartic_solutions() {
    // DP5(4): x' = t³ → x = t⁴/4; a 4th-order continuous extension reproduces it exactly, so this
    // pins down the d-coefficients. (A single step of h = 1.)
    let mut sys = FnSystem(|t: f64, _x: &Vector1<f64>| Vector1::new(t * t * t));
    let o = IntegratorOptions {
        h_initial: Some(1.0),
        fixed_step: true,
        ..base(Method::DormandPrince54)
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

#[test]
fn continuous_extensions_have_their_documented_order() {
    // Fixed steps on x' = 2x cos 2t; the interpolant of each step is compared with the exact
    // solution through the step's own start, so only the interpolation error is measured. Local
    // error O(h^(q+1)) for dense order q: 5 for DP5(4) (q = 4), 8 for DOP853 (q = 7).
    let hs = [0.4, 0.2, 0.1];
    for (method, q) in [
        (Method::DormandPrince54, 4.0),
        (Method::DormandPrince853, 7.0),
    ] {
        assert_eq!(f64::from(method.dense_order()), q);
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let o = IntegratorOptions {
                    h_initial: Some(h),
                    fixed_step: true,
                    ..base(method)
                };
                let mut sys = FnSystem(|t: f64, x: &Vector1<f64>| x * (2.0 * (2.0 * t).cos()));
                let mut worst = 0.0f64;
                integrate(
                    &mut sys,
                    &mut NoEvents,
                    0.0,
                    Vector1::new(1.0),
                    3.2,
                    &o,
                    &mut |s: &DenseStep<1>| {
                        let (t0, x0) = (s.t_start(), s.x_start()[0]);
                        for k in 1..40 {
                            let t = t0 + s.h() * k as f64 / 40.0;
                            let exact = x0 * ((2.0 * t).sin() - (2.0 * t0).sin()).exp();
                            worst = worst.max((s.eval(t)[0] - exact).abs());
                        }
                    },
                )
                .unwrap();
                worst
            })
            .collect();
        let orders = observed_orders(&hs, &errs);
        eprintln!("{method:?}: local interpolation errors {errs:?}, orders {orders:.3?}");
        for order in orders {
            assert!(
                (order - (q + 1.0)).abs() <= 0.5,
                "{method:?}: interpolation error order {order}, expected {}: {errs:?}",
                q + 1.0
            );
        }
    }
}

#[test]
fn dop853_dense_output_is_accurate_at_tight_tolerance() {
    // Oscillator at rtol = atol = 1e-11: interior points of every step within 1e-10 of the exact
    // solution (measured ~2e-11; the interpolant's own error is ~2 tol, the rest is global error).
    let o = opts_m(Method::DormandPrince853, 1e-11, 1e-11);
    let mut worst = 0.0f64;
    let mut steps = 0;
    let sol = integrate(
        &mut oscillator(),
        &mut NoEvents,
        0.0,
        Vector2::new(1.0, 0.0),
        10.0,
        &o,
        &mut |s: &DenseStep<2>| {
            steps += 1;
            assert_eq!(s.method(), Method::DormandPrince853);
            assert!((s.eval(s.t_start()) - s.x_start()).amax() < 1e-15);
            assert!((s.eval(s.t_end()) - s.x_end()).amax() < 1e-14);
            for k in 1..20 {
                let t = s.t_start() + (s.t_end() - s.t_start()) * k as f64 / 20.0;
                worst = worst.max((s.eval(t) - Vector2::new(t.cos(), -t.sin())).amax());
            }
        },
    )
    .unwrap();
    eprintln!("DOP853 dense output error at tol 1e-11: {worst:.3e} over {steps} steps");
    assert_eq!(steps, sol.stats.accepted);
    assert!(worst < 1e-10, "dense output error {worst}");
    // Steps are long (~0.25 time units), so this is not just interpolation over tiny steps.
    assert!(steps < 60, "{steps} steps");
}

#[test]
fn dop853_dense_output_is_exact_for_degree_seven_solutions() {
    // x' = t⁶ → x = t⁷/7: the 7th-order continuous extension reproduces it exactly, which pins
    // down the quadrature part of the d-coefficients (a single step of h = 1).
    let o = IntegratorOptions {
        h_initial: Some(1.0),
        fixed_step: true,
        ..base(Method::DormandPrince853)
    };
    let mut sys = FnSystem(|t: f64, _x: &Vector1<f64>| Vector1::new(t.powi(6)));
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
                worst = worst.max((s.eval(t)[0] - t.powi(7) / 7.0).abs());
            }
        },
    )
    .unwrap();
    assert!(worst < 1e-15, "degree-7 solution not reproduced: {worst}");

    // x' = t⁷ is beyond the interpolant's order: interior error visible, end point exact (order 8).
    // And the DP5(4) interpolant is not exact even for x' = t⁴.
    let mut sys = FnSystem(|t: f64, _x: &Vector1<f64>| Vector1::new(t.powi(7)));
    let mut interior = 0.0f64;
    let sol = integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector1::new(0.0),
        1.0,
        &o,
        &mut |s: &DenseStep<1>| {
            interior = (s.eval(0.5)[0] - 0.5f64.powi(8) / 8.0).abs();
        },
    )
    .unwrap();
    eprintln!(
        "DOP853, x' = t⁷: interior error {interior:.3e}, end error {:.3e}",
        (sol.x[0] - 0.125).abs()
    );
    assert!((sol.x[0] - 0.125).abs() < 1e-15);
    assert!(interior > 1e-8, "interior {interior}");
}
