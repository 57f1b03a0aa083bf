//! The device-controller seam: what a prosthesis controller is to the walker
//! (docs/prosthesis.md, "Writing a controller").

use crate::observation::{Observation, Torque};

/// A powered knee-ankle prosthesis controller.
///
/// Its own state (a state machine's mode, timers, integrals, filters) is `State`, kept by the
/// closed loop outside the model's coordinates: the impact's relabelling of the legs never
/// touches it, and the leg's role in [`Observation::role`] says which leg it is on.
///
/// In sampled mode (as on hardware) the loop calls [`Self::update`] then [`Self::torque`] at
/// every sample and holds the torque until the next. In continuous mode it calls
/// [`Self::torque`] alone at every evaluation of the dynamics, with the state as
/// [`Self::start`] left it: only a controller with [`Self::is_stateless`] runs there.
pub trait DeviceController {
    /// The controller's own state.
    type State: Clone + std::fmt::Debug;

    /// Its name, for records and errors.
    fn name(&self) -> &str;

    /// The state at the walk's first observation.
    fn start(&self, first: &Observation) -> Self::State;

    /// Advance the state at a sample (mode changes, timers, integrals). Default: nothing.
    fn update(&self, _state: &mut Self::State, _obs: &Observation) {}

    /// The torque at `obs` in `state` (pure: continuous mode calls it at every right-hand side).
    fn torque(&self, state: &Self::State, obs: &Observation) -> Torque;

    /// The name of the state machine's current mode, if it has modes (records count visits).
    fn mode(&self, _state: &Self::State) -> Option<&'static str> {
        None
    }

    /// Whether the torque depends on the observation alone (no modes, timers or integrals):
    /// such a controller may run in continuous mode.
    fn is_stateless(&self) -> bool;

    /// Whether the controller reads [`Observation::load`] and [`Observation::grf`] (sampled
    /// mode): they cost one more evaluation of the dynamics at every sample, so a controller
    /// that does not read them says so and sees `None`. Default: it reads them.
    fn needs_load(&self) -> bool {
        true
    }

    /// Whether the controller reads [`Observation::oracle`] (the full state and the intact
    /// torques, computed only for it).
    fn needs_oracle(&self) -> bool {
        false
    }
}
