//! Tests of the integrator with both methods, Dormand–Prince 5(4) and 8(5,3): accuracy, order,
//! dense output, events, errors. Most tests run for every method in [`METHODS`].

use std::convert::Infallible;
use std::f64::consts::{FRAC_PI_2, PI};

use biped_hybrid::integrator::{
    DenseStep, Direction, EventSet, EventSpec, FnEvent, FnSystem, IntegrationError, Integrator,
    IntegratorOptions, MAX_EVENTS, Method, NoEvents, OdeSystem, integrate, no_observer,
};
use nalgebra::{SVector, Vector1, Vector2, Vector4};
use proptest::prelude::*;

const METHODS: [Method; 2] = [Method::DormandPrince54, Method::DormandPrince853];

fn opts(rtol: f64, atol: f64) -> IntegratorOptions {
    IntegratorOptions {
        rtol,
        atol,
        ..IntegratorOptions::default()
    }
}

/// Default options with the given method.
fn base(method: Method) -> IntegratorOptions {
    IntegratorOptions {
        method,
        ..IntegratorOptions::default()
    }
}

fn opts_m(method: Method, rtol: f64, atol: f64) -> IntegratorOptions {
    IntegratorOptions {
        method,
        ..opts(rtol, atol)
    }
}

/// Right-hand-side evaluations of the step attempts (without those at the start): DP5(4) costs 6
/// per attempt (FSAL); DOP853 11 per rejected step and 12 + 3 (dense output) per accepted one.
fn step_evals(method: Method, accepted: usize, rejected: usize) -> usize {
    match method {
        Method::DormandPrince54 => 6 * (accepted + rejected),
        Method::DormandPrince853 => 15 * accepted + 11 * rejected,
    }
}

// The problems (oscillator, projectile, Kepler, simplest walker) are the workspace's canonical
// ones (crates/biped-testkit).
use biped_testkit::ode::{G, oscillator, projectile, projectile_impact};

// ------------------------------------------------------------------------------------------
// Accuracy
// ------------------------------------------------------------------------------------------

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

// ------------------------------------------------------------------------------------------
// Order of convergence (fixed-step mode)
// ------------------------------------------------------------------------------------------

fn fixed_step_error(h: f64) -> (f64, usize) {
    // x' = x cos t, x(0) = 1: x = exp(sin t).
    let mut sys = FnSystem(|t: f64, x: &Vector1<f64>| x * t.cos());
    let o = IntegratorOptions {
        h_initial: Some(h),
        fixed_step: true,
        ..base(Method::DormandPrince54)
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

/// Fixed-step global error of DOP853 for `x' = f(t, x)` on `[0, t_end]` against `exact`.
fn dop853_fixed_step_error(f: fn(f64, f64) -> f64, x0: f64, t_end: f64, exact: f64, h: f64) -> f64 {
    let mut sys = FnSystem(move |t: f64, x: &Vector1<f64>| Vector1::new(f(t, x[0])));
    let o = IntegratorOptions {
        h_initial: Some(h),
        fixed_step: true,
        ..base(Method::DormandPrince853)
    };
    let sol = integrate(
        &mut sys,
        &mut NoEvents,
        0.0,
        Vector1::new(x0),
        t_end,
        &o,
        &mut no_observer,
    )
    .unwrap();
    assert_eq!(sol.t, t_end);
    assert_eq!(sol.stats.rejected, 0);
    // t_end is a multiple of every h used: no stretched or shortened last step.
    assert_eq!(sol.stats.accepted, (t_end / h).round() as usize, "h = {h}");
    // 1 (f at t0) + 15 per step.
    assert_eq!(sol.stats.rhs_evals, 1 + 15 * sol.stats.accepted);
    (sol.x[0] - exact).abs()
}

/// Observed orders `log(e_k / e_{k+1}) / log(h_k / h_{k+1})` between consecutive step sizes.
fn observed_orders(hs: &[f64], errs: &[f64]) -> Vec<f64> {
    (0..hs.len() - 1)
        .map(|k| (errs[k] / errs[k + 1]).ln() / (hs[k] / hs[k + 1]).ln())
        .collect()
}

#[test]
fn dop853_fixed_step_global_error_is_eighth_order() {
    // Autonomous and nonlinear: x' = x², x(0) = 0.4, x = 1/(2.5 − t), on [0, 1.2] (the pole at
    // t = 2.5 keeps the high derivatives large enough that rounding stays far below the error:
    // from ~2e-9 at h = 0.4 down to ~3e-14 at h = 0.1).
    let hs = [0.4, 0.3, 0.2, 0.15, 0.1];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| dop853_fixed_step_error(|_t, x| x * x, 0.4, 1.2, 1.0 / 1.3, h))
        .collect();
    // Non-autonomous (exercises the stage times t + c_i h): x' = 2x cos 2t, x = exp(sin 2t).
    let hs2 = [0.3, 0.2, 0.15, 0.1];
    let errs2: Vec<f64> = hs2
        .iter()
        .map(|&h| {
            dop853_fixed_step_error(
                |t, x| 2.0 * x * (2.0 * t).cos(),
                1.0,
                1.2,
                2.4f64.sin().exp(),
                h,
            )
        })
        .collect();
    eprintln!(
        "x' = x²: h {hs:?}, errors {errs:?}, orders {:.3?}",
        observed_orders(&hs, &errs)
    );
    eprintln!(
        "x' = 2x cos 2t: h {hs2:?}, errors {errs2:?}, orders {:.3?}",
        observed_orders(&hs2, &errs2)
    );
    for (hs, errs) in [(&hs[..], &errs), (&hs2[..], &errs2)] {
        assert!(
            errs.iter().all(|&e| e > 1e-14),
            "rounding level reached: {errs:?}"
        );
        for (k, order) in observed_orders(hs, errs).into_iter().enumerate() {
            assert!(
                (7.5..=8.5).contains(&order),
                "observed order {order} between h = {} (err {}) and h = {} (err {})",
                hs[k],
                errs[k],
                hs[k + 1],
                errs[k + 1]
            );
        }
    }
}

// ------------------------------------------------------------------------------------------
// Dense output
// ------------------------------------------------------------------------------------------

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

// ------------------------------------------------------------------------------------------
// Event location
// ------------------------------------------------------------------------------------------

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

// ------------------------------------------------------------------------------------------
// Controller behaviour
// ------------------------------------------------------------------------------------------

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
        assert_eq!(rec.with_rate, sol.stats.accepted, "{method:?}");
        assert_eq!(
            rec.worst, 0.0,
            "{method:?}: rate differs from f(t, x) by {}",
            rec.worst
        );
        // Only the start is evaluated without a rate (sample points call sample_values).
        assert_eq!(rec.plain, 1, "{method:?}");
    }
}
