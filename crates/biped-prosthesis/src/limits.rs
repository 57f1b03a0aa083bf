//! The device's ratings: peak torque enforced (saturation before the joint), speed, continuous
//! torque and range reported (docs/prosthesis.md, "Limits").

use crate::observation::Torque;
use serde::Serialize;

/// A knee-ankle device's ratings, per joint \[knee, ankle\].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DeviceLimits {
    /// The set's name.
    pub name: &'static str,
    /// Peak torque \[N·m\]: the applied torque is clipped to ± this.
    pub peak_torque: [f64; 2],
    /// Continuous (stride-RMS) torque rating \[N·m\], reported against.
    pub continuous_torque: [f64; 2],
    /// Speed rating \[rad/s\], reported against.
    pub speed: [f64; 2],
    /// Range \[rad\], (min, max) in biomechanical signs (knee flexion +, ankle dorsiflexion +),
    /// reported against.
    pub range: [(f64, f64); 2],
}

impl DeviceLimits {
    /// No limits: every torque applied as commanded.
    pub const NONE: DeviceLimits = DeviceLimits {
        name: "none",
        peak_torque: [f64::INFINITY; 2],
        continuous_torque: [f64::INFINITY; 2],
        speed: [f64::INFINITY; 2],
        range: [(f64::NEG_INFINITY, f64::INFINITY); 2],
    };

    /// The Open-Source Leg's published ratings (Azocar et al., Nat. Biomed. Eng. 4:941, 2020,
    /// and the OSL specifications; docs/prosthesis.md): about 145 N·m peak and 29 N·m
    /// continuous at both joints, 6.13 rad/s, knee 0–120°, ankle ±30°.
    pub const OSL: DeviceLimits = DeviceLimits {
        name: "osl",
        peak_torque: [OSL_PEAK_TORQUE; 2],
        continuous_torque: [OSL_CONTINUOUS_TORQUE; 2],
        speed: [OSL_SPEED; 2],
        range: [
            (0.0, 120.0 * std::f64::consts::PI / 180.0),
            (
                -30.0 * std::f64::consts::PI / 180.0,
                30.0 * std::f64::consts::PI / 180.0,
            ),
        ],
    };

    /// A set by name (`none`, `osl`).
    pub fn named(name: &str) -> Option<DeviceLimits> {
        match name {
            "none" => Some(Self::NONE),
            "osl" => Some(Self::OSL),
            _ => None,
        }
    }

    /// `torque` clipped to the peak ratings, and whether either joint was clipped. A NaN stays
    /// NaN (the loop reports it).
    pub fn saturate(&self, torque: &Torque) -> (Torque, bool) {
        let clip = |t: f64, peak: f64| {
            if t > peak {
                (peak, true)
            } else if t < -peak {
                (-peak, true)
            } else {
                (t, false)
            }
        };
        let (knee, k) = clip(torque.knee, self.peak_torque[0]);
        let (ankle, a) = clip(torque.ankle, self.peak_torque[1]);
        (Torque { knee, ankle }, k || a)
    }
}

/// The OSL's peak torque \[N·m\].
pub const OSL_PEAK_TORQUE: f64 = 145.0;
/// The OSL's continuous torque \[N·m\].
pub const OSL_CONTINUOUS_TORQUE: f64 = 29.0;
/// The OSL's speed rating \[rad/s\].
pub const OSL_SPEED: f64 = 6.13;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation_clips_to_the_peak_and_says_so() {
        let l = DeviceLimits::OSL;
        let (t, s) = l.saturate(&Torque {
            knee: 200.0,
            ankle: -10.0,
        });
        assert_eq!((t.knee, t.ankle, s), (145.0, -10.0, true));
        let (t, s) = l.saturate(&Torque {
            knee: 3.0,
            ankle: -150.0,
        });
        assert_eq!((t.knee, t.ankle, s), (3.0, -145.0, true));
        let (t, s) = DeviceLimits::NONE.saturate(&Torque {
            knee: 1e9,
            ankle: -1e9,
        });
        assert_eq!((t.knee, t.ankle, s), (1e9, -1e9, false));
        assert!(
            l.saturate(&Torque {
                knee: f64::NAN,
                ankle: 0.0
            })
            .0
            .knee
            .is_nan()
        );
    }
}
