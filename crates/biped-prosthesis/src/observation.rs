//! What a device controller sees and what it returns, in SI units and biomechanical signs, read
//! from the model's coordinates through the prosthetic leg's role (docs/prosthesis.md, "The
//! seam").
//!
//! The model's joint coordinates (docs/model.md): q₀ the stance thigh's angle from the vertical,
//! q₁ the hip (swing thigh − stance thigh), q₂ / q₃ the stance / swing knee (−flexion), q₄ / q₅
//! the stance / swing ankle (+dorsiflexion). The impact relabels them at every touchdown; the
//! prosthetic leg's [`LegRole`] flips with it, so its sensors are always the same leg's.

pub use biped_control::human::reference::LegRole;
use nalgebra::{SVector, Vector2};

/// An angle and its rate \[rad, rad/s\].
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct Joint {
    /// Angle \[rad\].
    pub angle: f64,
    /// Angular velocity \[rad/s\].
    pub velocity: f64,
}

/// The full state, for controllers that are allowed it (the oracle): not available on hardware.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oracle {
    /// Model coordinates q.
    pub q: SVector<f64, 6>,
    /// Their rates q̇.
    pub dq: SVector<f64, 6>,
    /// The torques the intact human controller would apply to the prosthetic leg's knee and
    /// ankle at this state (biomechanical signs, N·m).
    pub intact_torque: Torque,
}

/// What the device's sensors read at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// Time since the walk began \[s\].
    pub t: f64,
    /// Time since the current step began (the last heel strike) \[s\].
    pub t_in_step: f64,
    /// Steps completed so far.
    pub step: usize,
    /// The prosthetic leg's role in the current step.
    pub role: LegRole,
    /// Knee: flexion + \[rad\].
    pub knee: Joint,
    /// Ankle: dorsiflexion + \[rad\].
    pub ankle: Joint,
    /// The prosthetic thigh's angle from the vertical: flexion (knee ahead of the hip) + \[rad\].
    pub thigh: Joint,
    /// The compressive force along the prosthetic shank (ankle to knee) \[N\]; `None` where
    /// it is not measured (continuous mode, whose torque must not depend on q̈, and a
    /// controller that does not read it, [`crate::DeviceController::needs_load`]).
    pub load: Option<f64>,
    /// The ground's force on the prosthetic foot, (forward, up) \[N\] (zero in the air); `None`
    /// as for `load`.
    pub grf: Option<[f64; 2]>,
    /// The prosthetic foot's centre of pressure, forward of its ankle along the ground \[m\]:
    /// the rolling foot's contact point, where the whole ground force acts, so the ground
    /// force's lever arm about the ankle. `None` in the air. (This model's foot arc is centred
    /// almost at the ankle: the value stays within about a centimetre of it.)
    pub cop: Option<f64>,
    /// The user's body weight \[N\] (a setting of the device, as on hardware: load thresholds
    /// are given in body weights).
    pub body_weight: f64,
    /// The user's body mass \[kg\] (a setting, as the weight: torques given per kilogram).
    pub body_mass: f64,
    /// The full state, only for a controller that asks for it ([`crate::DeviceController::needs_oracle`]).
    pub oracle: Option<Oracle>,
}

/// Torques a device applies \[N·m\]: knee flexion +, ankle dorsiflexion +.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct Torque {
    /// Knee torque, flexion + \[N·m\].
    pub knee: f64,
    /// Ankle torque, dorsiflexion + \[N·m\].
    pub ankle: f64,
}

impl Torque {
    /// Both torques finite.
    pub fn is_finite(&self) -> bool {
        self.knee.is_finite() && self.ankle.is_finite()
    }
}

/// The other role.
pub fn flipped(role: LegRole) -> LegRole {
    match role {
        LegRole::Stance => LegRole::Swing,
        LegRole::Swing => LegRole::Stance,
    }
}

/// The prosthetic leg's knee and ankle coordinates (indices into q) in `role`.
pub fn device_joints(role: LegRole) -> (usize, usize) {
    match role {
        LegRole::Stance => (2, 4),
        LegRole::Swing => (3, 5),
    }
}

/// The actuated joints the human keeps when the prosthetic leg is in `role`: every actuated
/// joint (q₁…q₅) but the device's knee and ankle.
pub fn human_joints(role: LegRole) -> [usize; 3] {
    match role {
        LegRole::Stance => [1, 3, 5],
        LegRole::Swing => [1, 2, 4],
    }
}

/// The generalised forces on q of a device torque in `role`: a knee flexion torque acts on
/// −q_knee (flexion is −q), an ankle dorsiflexion torque on +q_ankle (its power τ·ω is the
/// generalised force's times q̇ either way).
pub fn generalised_force(role: LegRole, torque: &Torque) -> SVector<f64, 6> {
    let (knee, ankle) = device_joints(role);
    let mut f = SVector::zeros();
    f[knee] = -torque.knee;
    f[ankle] = torque.ankle;
    f
}

/// A device torque from the generalised forces on the prosthetic knee and ankle coordinates
/// (the inverse of [`generalised_force`] on those joints, in either role).
pub fn device_torque(force_knee: f64, force_ankle: f64) -> Torque {
    Torque {
        knee: -force_knee,
        ankle: force_ankle,
    }
}

/// The prosthetic leg's knee, ankle and thigh in `role` at (q, q̇).
pub fn leg_joints(role: LegRole, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) -> [Joint; 3] {
    let (k, a) = device_joints(role);
    let (thigh, thigh_rate) = match role {
        LegRole::Stance => (q[0], dq[0]),
        LegRole::Swing => (q[0] + q[1], dq[0] + dq[1]),
    };
    [
        Joint {
            angle: -q[k],
            velocity: -dq[k],
        },
        Joint {
            angle: q[a],
            velocity: dq[a],
        },
        Joint {
            angle: thigh,
            velocity: thigh_rate,
        },
    ]
}

/// The compressive load along a shank whose angle from the vertical is `shank` (the thigh's
/// less the knee's flexion), under a ground force `grf` (forward, up) on its foot: the force's
/// component along the unit vector from the ankle to the knee, (−sin, cos) of the shank angle.
pub fn shank_load(shank: f64, grf: &Vector2<f64>) -> f64 {
    let (s, c) = shank.sin_cos();
    grf.y * c - grf.x * s
}
