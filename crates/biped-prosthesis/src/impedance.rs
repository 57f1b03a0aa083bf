//! A joint's impedance, the element of the passive device and of every state of the OSL's
//! machine.

use crate::error::LoadError;
use serde::Deserialize;

/// A joint's impedance: τ = −K (θ − θ_eq) − B ω, biomechanical signs.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Impedance {
    /// K \[N·m/rad\].
    pub stiffness_nm_per_rad: f64,
    /// B \[N·m·s/rad\].
    pub damping_nm_s_per_rad: f64,
    /// θ_eq \[deg\].
    pub equilibrium_deg: f64,
}

impl Impedance {
    /// The torque at a joint angle and velocity (rad, rad/s).
    pub fn torque(&self, angle: f64, velocity: f64) -> f64 {
        -self.stiffness_nm_per_rad * (angle - self.equilibrium_deg.to_radians())
            - self.damping_nm_s_per_rad * velocity
    }

    pub(crate) fn check(&self, joint: &str) -> Result<(), LoadError> {
        let fields = [
            (
                "stiffness_nm_per_rad",
                self.stiffness_nm_per_rad,
                0.0,
                1.0e4,
            ),
            (
                "damping_nm_s_per_rad",
                self.damping_nm_s_per_rad,
                0.0,
                1.0e3,
            ),
            ("equilibrium_deg", self.equilibrium_deg, -90.0, 150.0),
        ];
        for (name, value, lo, hi) in fields {
            if !(value >= lo && value <= hi) {
                return Err(LoadError::OutOfRange {
                    field: format!("{joint}.{name}"),
                    value,
                    lo,
                    hi,
                });
            }
        }
        Ok(())
    }
}
