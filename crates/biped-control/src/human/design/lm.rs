//! Levenberg–Marquardt (Moré 1978) for the gait design's small dense least-squares problem:
//! minimise ½‖r(x)‖² with a forward-difference Jacobian and Marquardt's diagonal scaling
//! (docs/control.md "Gait design"). Residuals may be infinite where the candidate has no gait:
//! such trial steps are rejected like any step that does not lower the cost.

use nalgebra::{DMatrix, DVector};

/// Trial steps per iteration before it gives up (λ grows ×4 after each rejected one).
const TRIALS: usize = 12;
/// A relative decrease of the cost below this ends the search (converged).
const RELATIVE_DECREASE: f64 = 1e-10;

/// Where the search ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Minimum {
    /// The variables.
    pub x: DVector<f64>,
    /// ‖r(x)‖².
    pub cost: f64,
    /// Iterations taken.
    pub iterations: usize,
}

/// Minimise ‖`residuals`(x)‖² from `x` in at most `max_iterations` iterations, reporting
/// (iteration, cost, residuals) at the start and after every accepted step.
pub fn minimise(
    residuals: &dyn Fn(&DVector<f64>) -> DVector<f64>,
    mut x: DVector<f64>,
    max_iterations: usize,
    observe: &mut dyn FnMut(usize, f64, &DVector<f64>),
) -> Minimum {
    let variables = x.len();
    let mut r = residuals(&x);
    let mut cost = r.norm_squared();
    observe(0, cost, &r);
    let mut lambda = 1e-2;
    let mut iterations = 0;
    for it in 0..max_iterations {
        iterations = it + 1;
        let j = jacobian(residuals, &x, &r);
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        let mut improved = false;
        for _ in 0..TRIALS {
            let mut a = jtj.clone();
            for d in 0..variables {
                a[(d, d)] += lambda * (jtj[(d, d)] + 1e-9);
            }
            let Some(step) = a.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let trial = &x + &step;
            let rt = residuals(&trial);
            let ct = rt.norm_squared();
            if ct.is_finite() && ct < cost {
                let rel = (cost - ct) / cost;
                x = trial;
                r = rt;
                cost = ct;
                lambda = (lambda / 3.0).max(1e-9);
                improved = true;
                observe(it, cost, &r);
                if rel < RELATIVE_DECREASE {
                    return Minimum {
                        x,
                        cost,
                        iterations,
                    };
                }
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    Minimum {
        x,
        cost,
        iterations,
    }
}

/// Forward-difference Jacobian of `residuals` at `x`, where they are `r`.
fn jacobian(
    residuals: &dyn Fn(&DVector<f64>) -> DVector<f64>,
    x: &DVector<f64>,
    r: &DVector<f64>,
) -> DMatrix<f64> {
    let mut j = DMatrix::<f64>::zeros(r.len(), x.len());
    for c in 0..x.len() {
        let h = 1e-6 * (1.0 + x[c].abs());
        let mut xp = x.clone();
        xp[c] += h;
        let rp = residuals(&xp);
        j.set_column(c, &((rp - r) / h));
    }
    j
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock as residuals (10(x₂ − x₁²), 1 − x₁): the minimum (1, 1) with cost 0.
    #[test]
    fn finds_the_minimum_of_rosenbrock() {
        let r = |x: &DVector<f64>| DVector::from_vec(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]);
        let mut reports = 0;
        let m = minimise(
            &r,
            DVector::from_vec(vec![-1.2, 1.0]),
            200,
            &mut |_, _, _| reports += 1,
        );
        assert!(
            (m.x[0] - 1.0).abs() < 1e-6 && (m.x[1] - 1.0).abs() < 1e-6,
            "{}",
            m.x
        );
        assert!(m.cost < 1e-12 && m.iterations < 200 && reports > 1);
    }

    /// Infinite residuals (no gait there) are rejected steps, not a failure.
    #[test]
    fn infinite_residuals_are_rejected_steps() {
        let r = |x: &DVector<f64>| {
            if x[0] < 0.5 {
                DVector::from_element(1, f64::INFINITY)
            } else {
                DVector::from_element(1, x[0] - 2.0)
            }
        };
        let m = minimise(&r, DVector::from_element(1, 1.0), 50, &mut |_, _, _| {});
        assert!((m.x[0] - 2.0).abs() < 1e-8, "{}", m.x);
    }
}
