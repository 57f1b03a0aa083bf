//! Order of convergence in fixed-step mode.

use super::*;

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
pub(crate) fn observed_orders(hs: &[f64], errs: &[f64]) -> Vec<f64> {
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
