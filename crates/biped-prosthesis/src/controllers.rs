//! The stateless bundled device controllers: the oracle, free joints and a spring-damper
//! (docs/prosthesis.md, "Bundled controllers").

use crate::controller::DeviceController;
use crate::impedance::Impedance;
use crate::observation::{Observation, Torque};
use serde::Deserialize;

/// The intact human controller's own torques on the prosthetic joints: with them the walker
/// must walk exactly as the intact one (the plumbing's test).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OracleController;

impl DeviceController for OracleController {
    type State = ();
    fn name(&self) -> &str {
        "oracle"
    }
    fn start(&self, _first: &Observation) {}
    fn torque(&self, _state: &(), obs: &Observation) -> Torque {
        // The loop computes the oracle for a controller that needs it; a missing one is NaN,
        // which the loop reports as a failure of this controller.
        obs.oracle.map_or(
            Torque {
                knee: f64::NAN,
                ankle: f64::NAN,
            },
            |o| o.intact_torque,
        )
    }
    fn is_stateless(&self) -> bool {
        true
    }
    fn needs_load(&self) -> bool {
        false
    }
    fn needs_oracle(&self) -> bool {
        true
    }
}

/// No torque: free joints.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ZeroController;

impl DeviceController for ZeroController {
    type State = ();
    fn name(&self) -> &str {
        "zero"
    }
    fn start(&self, _first: &Observation) {}
    fn torque(&self, _state: &(), _obs: &Observation) -> Torque {
        Torque::default()
    }
    fn is_stateless(&self) -> bool {
        true
    }
    fn needs_load(&self) -> bool {
        false
    }
}

/// A spring-damper at each joint (the bundled `passive`: the OSL's early-stance impedance).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct PassiveController {
    /// The knee's impedance.
    pub knee: Impedance,
    /// The ankle's impedance.
    pub ankle: Impedance,
}

impl DeviceController for PassiveController {
    type State = ();
    fn name(&self) -> &str {
        "passive"
    }
    fn start(&self, _first: &Observation) {}
    fn torque(&self, _state: &(), obs: &Observation) -> Torque {
        Torque {
            knee: self.knee.torque(obs.knee.angle, obs.knee.velocity),
            ankle: self.ankle.torque(obs.ankle.angle, obs.ankle.velocity),
        }
    }
    fn is_stateless(&self) -> bool {
        true
    }
    fn needs_load(&self) -> bool {
        false
    }
}
