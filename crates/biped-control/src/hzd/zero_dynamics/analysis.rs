//! The periodic orbit of a gait shape on the zero dynamics.

use super::gait::{GaitError, GaitShape, ZERO_DYNAMICS_STEPS, ZeroDynamicsGait};
use super::map::zero_dynamics;
use crate::hzd::controller::Actuators;
use biped_model::Model;
use nalgebra::SVector;

/// Complete the shape and find its periodic orbit on the zero dynamics.
pub fn analyse<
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
) -> Result<ZeroDynamicsGait<N, NU, K>, GaitError> {
    let map = zero_dynamics(model, actuators, shape, guess)?;
    let z_star = map.fixed_point();
    if !(z_star > 0.0 && z_star.is_finite()) {
        return Err(GaitError::NoOrbit {
            z_star,
            z_min: f64::NAN,
        });
    }
    let step = map.step(model, actuators, z_star);
    if !(step.z_min > 0.0) {
        return Err(GaitError::NoOrbit {
            z_star,
            z_min: step.z_min,
        });
    }
    let ds_plus = z_star.sqrt();
    let ds_minus = step.z[ZERO_DYNAMICS_STEPS].sqrt();
    Ok(ZeroDynamicsGait {
        shape: map.shape,
        q_plus: map.q_plus,
        dq_plus: map.dq_plus_unit * (ds_plus / map.delta),
        q_minus: map.q_minus,
        dq_minus: map.dq_minus_unit * ds_minus,
        delta: map.delta,
        phi: map.phi,
        psi: map.psi,
        z_star,
        eigenvalue: map.eigenvalue(),
        step_period: step.duration,
        samples: step.samples,
    })
}
