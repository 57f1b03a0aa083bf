//! Configurations on the constraint surface `H0 q = h_c(s)`: Newton solves, the touchdown,
//! and q_d(s) with its derivatives.

use super::gait::{GaitShape, NEWTON_ITERATIONS, SurfacePoint};
use crate::hzd::controller::Actuators;
use crate::hzd::linalg;
use crate::hzd::phase::PhaseVariable;
use biped_model::Model;
use nalgebra::{SMatrix, SVector};

/// A: the stacked Jacobian [H0; ∇θ] of the surface equations.
pub(super) fn surface_jacobian<const N: usize, const NU: usize>(
    h0: &SMatrix<f64, NU, N>,
    grad: &SMatrix<f64, 1, N>,
) -> SMatrix<f64, N, N> {
    SMatrix::<f64, N, N>::from_fn(|i, j| if i < NU { h0[(i, j)] } else { grad[j] })
}

/// Solve H0 q = target, θ(q) = theta by Newton from `guess`.
pub fn solve_configuration<M: Model<N, NE>, const N: usize, const NE: usize, const NU: usize>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    variable: &PhaseVariable<N>,
    target: &SVector<f64, NU>,
    theta: f64,
    guess: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let mut q = *guess;
    let zero = SVector::<f64, N>::zeros();
    for _ in 0..NEWTON_ITERATIONS {
        let pk = variable.kinematics(model, &q, &zero);
        let r_act = actuators.h0 * q - target;
        let r_th = pk.theta - theta;
        let r = SVector::<f64, N>::from_fn(|i, _| if i < NU { r_act[i] } else { r_th });
        if r.amax() < 1e-13 {
            return Some(q);
        }
        let a = surface_jacobian(&actuators.h0, &pk.gradient);
        q -= linalg::solve_vector(&a, &r, 1e-12)?;
        if !q.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// The pre-impact configuration of a motion ending at `alpha_end`: H0 q = α_end with the swing
/// foot on the ground (touchdown at s = 1 exactly). Returns q⁻; θ⁻ = θ(q⁻).
pub fn solve_touchdown<M: Model<N, NE>, const N: usize, const NE: usize, const NU: usize>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    alpha_end: &SVector<f64, NU>,
    guess: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let mut q = *guess;
    for _ in 0..NEWTON_ITERATIONS {
        let r_act = actuators.h0 * q - alpha_end;
        let r_h = model.swing_foot_bottom(&q).y;
        let r = SVector::<f64, N>::from_fn(|i, _| if i < NU { r_act[i] } else { r_h });
        if r.amax() < 1e-13 {
            return Some(q);
        }
        let grad = model.swing_foot_bottom_jacobian(&q).row(1).into_owned();
        let a = surface_jacobian(&actuators.h0, &grad);
        q -= linalg::solve_vector(&a, &r, 1e-12)?;
        if !q.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// q_d(s), q_d′, q_d″ on the surface of a completed shape.
pub fn surface_point<
    M: Model<N, NE>,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    shape: &GaitShape<N, NU, K>,
    s: f64,
    guess: &SVector<f64, N>,
) -> Option<SurfacePoint<N>> {
    let dtheta = shape.theta_minus - shape.theta_plus;
    let (h, dh, ddh) = shape.motion.eval(s);
    let q = solve_configuration(
        model,
        actuators,
        &shape.variable,
        &h,
        shape.theta_plus + s * dtheta,
        guess,
    )?;
    let pk = shape.variable.kinematics(model, &q, &SVector::zeros());
    let a = surface_jacobian(&actuators.h0, &pk.gradient);
    let rhs1 = SVector::<f64, N>::from_fn(|i, _| if i < NU { dh[i] } else { dtheta });
    let dq_ds = linalg::solve_vector(&a, &rhs1, 1e-12)?;
    let curv = shape.variable.kinematics(model, &q, &dq_ds).curvature;
    let rhs2 = SVector::<f64, N>::from_fn(|i, _| if i < NU { ddh[i] } else { -curv });
    let ddq_ds = linalg::solve_vector(&a, &rhs2, 1e-12)?;
    Some(SurfacePoint {
        s,
        q,
        dq_ds,
        ddq_ds,
    })
}
