//! Periodic hybrid invariance: completing a gait shape through the impact map.

use super::gait::{GaitError, GaitShape};
use super::surface::{solve_configuration, surface_jacobian};
use crate::hzd::bezier::Bezier;
use crate::hzd::controller::Actuators;
use crate::hzd::linalg;
use biped_model::Model;
use nalgebra::SVector;

/// Impose periodic hybrid invariance (docs/variability.md): from α₄, α₅ (the last two
/// coefficients) and θ⁻, find q⁻, θ⁺ and set α₀ = H0 q⁺, α₁ = α₀ + H0 q̇⁺/(n ṡ⁺).
///
/// Returns the completed shape, q⁻, the unit pre-impact velocity (ṡ⁻ = 1), the post-impact
/// state for it, and δ = ṡ⁺/ṡ⁻.
#[allow(clippy::type_complexity)]
pub fn complete<
    M: Model<N, NE>,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    shape: &GaitShape<N, NU, K>,
    guess: &SVector<f64, N>,
) -> Result<
    (
        GaitShape<N, NU, K>,
        SVector<f64, N>,
        SVector<f64, N>,
        SVector<f64, N>,
        SVector<f64, N>,
        f64,
    ),
    GaitError,
> {
    let n = (K - 1) as f64;
    let alpha = *shape.motion.coefficients();
    let q_minus = solve_configuration(
        model,
        actuators,
        &shape.variable,
        &alpha[K - 1],
        shape.theta_minus,
        guess,
    )
    .ok_or(GaitError::Configuration { s: 1.0 })?;
    let relabel = model.relabel_matrix();
    let q_plus = relabel * q_minus;
    let theta_plus = shape.variable.theta(model, &q_plus);
    if !(shape.theta_minus > theta_plus) {
        return Err(GaitError::PhaseOrder {
            theta_plus,
            theta_minus: shape.theta_minus,
        });
    }
    let k = 1.0 / (shape.theta_minus - theta_plus);
    let grad_minus = shape
        .variable
        .kinematics(model, &q_minus, &SVector::zeros())
        .gradient;
    let a = surface_jacobian(&actuators.h0, &grad_minus);
    let dh1 = (alpha[K - 1] - alpha[K - 2]) * n;
    let rhs = SVector::<f64, N>::from_fn(|i, _| if i < NU { dh1[i] } else { 1.0 / k });
    let dq_minus =
        linalg::solve_vector(&a, &rhs, 1e-12).ok_or(GaitError::Configuration { s: 1.0 })?;
    let imp = biped_hybrid::impact(model, &q_minus, &dq_minus)?;
    let grad_plus = shape
        .variable
        .kinematics(model, &imp.q_plus, &SVector::zeros())
        .gradient;
    let delta = k * (grad_plus * imp.dq_plus)[0];
    let mut completed = *shape;
    let mut coeffs = alpha;
    coeffs[0] = actuators.h0 * imp.q_plus;
    coeffs[1] = coeffs[0] + actuators.h0 * imp.dq_plus / (n * delta);
    completed.motion = Bezier::from_coefficients(coeffs);
    completed.theta_plus = theta_plus;
    Ok((completed, q_minus, dq_minus, imp.q_plus, imp.dq_plus, delta))
}
