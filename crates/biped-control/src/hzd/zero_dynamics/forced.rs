//! A touchdown forced early: what the next step starts with (docs/foot.md, "Fall direction").
//!
//! The paper explains version 2's backward falls by push-off lost when a step ends early: "if a
//! step ends too soon, the following step begins with much less kinetic energy than usual". On
//! a periodic gait's zero dynamics this is measurable directly: end the step at phase s⁻ < 1
//! (the state on the constraint surface at s⁻, moving with the periodic step's ṡ(s⁻)), apply the
//! impact and relabelling map, and read the next step's start: its kinetic energy, its phase and
//! phase rate, and its energy margin ([`EnergyBarrier::margin`]). A foot whose early touchdowns
//! start the next step with *more* energy speeds a perturbed walker up (forward falls); one
//! whose early touchdowns start it with less slows it down (backward falls).

use super::gait::{GaitShape, ZERO_DYNAMICS_STEPS};
use super::map::zero_dynamics;
use super::surface::surface_point;
use crate::hzd::controller::Actuators;
use biped_model::Model;
use nalgebra::SVector;

/// The next step's start after a touchdown forced at phase s⁻ ([`forced_touchdown`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForcedTouchdown {
    /// The forced touchdown's phase s⁻.
    pub s_minus: f64,
    /// Kinetic energy just after the impact \[J\].
    pub kinetic_energy: f64,
    /// The next step's starting phase s⁺ (0 for the periodic touchdown).
    pub s_plus: f64,
    /// Its phase rate squared, z⁺ = ṡ⁺² \[1/s²\].
    pub z_plus: f64,
    /// Its energy margin on the periodic gait's zero dynamics (1 − z_c(s⁺)/z⁺).
    pub margin: f64,
}

/// The next step's start when the periodic step of `shape` (pre-impact configuration near
/// `q_minus`, fixed point z* = `z_star`) ends at phase `s_minus` ∈ (0, 1] instead of 1; `None`
/// where that state does not exist (no configuration on the surface, no valid impact).
pub fn forced_touchdown<
    M: Model<N, NE>,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    shape: &GaitShape<N, NU, K>,
    q_minus: &SVector<f64, N>,
    z_star: f64,
    s_minus: f64,
) -> Option<ForcedTouchdown> {
    if !(s_minus > 0.0 && s_minus <= 1.0) {
        return None;
    }
    let map = zero_dynamics(model, actuators, shape, q_minus).ok()?;
    let step = map.step(model, actuators, z_star);
    // ṡ² at s⁻, linear between the step's grid points.
    let n = ZERO_DYNAMICS_STEPS as f64;
    let x = s_minus * n;
    let i = (x.floor() as usize).min(ZERO_DYNAMICS_STEPS - 1);
    let w = x - i as f64;
    let z = step.z[i] * (1.0 - w) + step.z[i + 1] * w;
    let point = surface_point(model, actuators, shape, s_minus, q_minus)?;
    let imp = biped_hybrid::impact(model, &point.q, &(point.dq_ds * z.max(0.0).sqrt())).ok()?;
    let span = shape.theta_minus - shape.theta_plus;
    let pk = shape.variable.kinematics(model, &imp.q_plus, &imp.dq_plus);
    let s_plus = (pk.theta - shape.theta_plus) / span;
    let z_plus = ((pk.gradient * imp.dq_plus)[(0, 0)] / span).powi(2);
    Some(ForcedTouchdown {
        s_minus,
        kinetic_energy: model.kinetic_energy(&imp.q_plus, &imp.dq_plus),
        s_plus,
        z_plus,
        margin: map.barrier().margin(z_plus, s_plus),
    })
}
