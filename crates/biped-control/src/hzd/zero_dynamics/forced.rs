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

use super::barrier::EnergyBarrier;
use super::gait::{GaitError, GaitShape, ZERO_DYNAMICS_STEPS};
use super::map::zero_dynamics;
use super::surface::surface_point;
use crate::hzd::controller::Actuators;
use biped_model::Model;
use nalgebra::SVector;

/// The next step's start after a touchdown forced at phase s⁻ ([`ForcedTouchdowns::at`]).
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

/// Touchdowns forced on one periodic gait: its zero dynamics, its periodic step and its energy
/// barrier computed once ([`ForcedTouchdowns::new`]), each forced phase then one surface point
/// and one impact ([`ForcedTouchdowns::at`]).
pub struct ForcedTouchdowns<'a, M, const N: usize, const NU: usize, const K: usize> {
    model: &'a M,
    actuators: &'a Actuators<N, NU, NU>,
    shape: &'a GaitShape<N, NU, K>,
    q_minus: SVector<f64, N>,
    /// ṡ² of the periodic step on the zero-dynamics grid.
    z: Vec<f64>,
    barrier: EnergyBarrier,
}

impl<'a, M, const N: usize, const NU: usize, const K: usize> ForcedTouchdowns<'a, M, N, NU, K> {
    /// The periodic step of `shape` (pre-impact configuration near `q_minus`, fixed point
    /// z* = `z_star`), or why its zero dynamics do not exist.
    pub fn new<const NE: usize>(
        model: &'a M,
        actuators: &'a Actuators<N, NU, NU>,
        shape: &'a GaitShape<N, NU, K>,
        q_minus: &SVector<f64, N>,
        z_star: f64,
    ) -> Result<Self, GaitError>
    where
        M: Model<N, NE>,
    {
        let map = zero_dynamics(model, actuators, shape, q_minus)?;
        let z = map.step(model, actuators, z_star).z;
        Ok(ForcedTouchdowns {
            model,
            actuators,
            shape,
            q_minus: *q_minus,
            z,
            barrier: map.barrier(),
        })
    }

    /// The next step's start when the periodic step ends at phase `s_minus` ∈ (0, 1] instead of
    /// 1; `None` where that state does not exist (no configuration on the surface, no valid
    /// impact).
    pub fn at<const NE: usize>(&self, s_minus: f64) -> Option<ForcedTouchdown>
    where
        M: Model<N, NE>,
    {
        if !(s_minus > 0.0 && s_minus <= 1.0) {
            return None;
        }
        let (model, shape) = (self.model, self.shape);
        // ṡ² at s⁻, linear between the step's grid points.
        let n = ZERO_DYNAMICS_STEPS as f64;
        let x = s_minus * n;
        let i = (x.floor() as usize).min(ZERO_DYNAMICS_STEPS - 1);
        let w = x - i as f64;
        let z = self.z[i] * (1.0 - w) + self.z[i + 1] * w;
        let point = surface_point(model, self.actuators, shape, s_minus, &self.q_minus)?;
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
            margin: self.barrier.margin(z_plus, s_plus),
        })
    }
}
