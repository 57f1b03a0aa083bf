//! The mapping between the model's angles and the biomechanics convention (the module
//! documentation of `reference` has the table).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Which model angle the reference hip curve is compared with (a named reconstruction choice).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum HipMeasure {
    /// The reference hip flexion is the model thigh's angle from the vertical (docs/control.md;
    /// the default).
    #[default]
    HipFlexion,
    /// Hip flexion minus anterior pelvic tilt (the thigh's angle from the vertical in the
    /// laboratory): an alternative for a model without a pelvis.
    ThighFromVertical,
}

/// Sign and neutral offset of the model ankle relative to biomechanical dorsiflexion:
/// dorsiflexion = `sign` · (q5 − `neutral_rad`) (stance), same with q6 (swing).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AnkleConvention {
    /// +1: a counter-clockwise foot rotation (toe up, walking toward +x) is dorsiflexion;
    /// must be ±1.
    pub sign: f64,
    /// Model ankle angle \[rad\] that counts as 0° dorsiflexion.
    pub neutral_rad: f64,
}

impl AnkleConvention {
    /// dorsiflexion = q5 / q6, zero at q = 0 (foot axis along the shank, docs/model.md chain with
    /// the default ankle-offset direction along the foot axis).
    pub const DEFAULT: AnkleConvention = AnkleConvention {
        sign: 1.0,
        neutral_rad: 0.0,
    };
}

impl Default for AnkleConvention {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Options of [`ReferenceSet::step_targets_with`](super::ReferenceSet::step_targets_with); the defaults follow docs/control.md.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TargetOptions {
    /// What the hip curve stands for in the model.
    pub hip: HipMeasure,
    /// Model ankle convention.
    pub ankle: AnkleConvention,
}

/// The role of a leg during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LegRole {
    /// The leg on the ground (q1, q3, q5).
    Stance,
    /// The leg in the air (q1 + q2, q4, q6).
    Swing,
}

/// Sagittal joint angles of one leg in the biomechanics convention \[deg\]: hip flexion +, knee
/// flexion +, ankle dorsiflexion +.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointAngles {
    /// Hip flexion \[deg\] (for the model: thigh angle from the vertical, knee ahead of hip +).
    pub hip_deg: f64,
    /// Knee flexion \[deg\].
    pub knee_deg: f64,
    /// Ankle dorsiflexion \[deg\] (model ankle, not physiological).
    pub ankle_deg: f64,
}

/// Reference targets for one instant of a step, in radians and the model's sign convention.
///
/// Means from [`ReferenceSet::step_targets`](super::ReferenceSet::step_targets); SDs (all non-negative) from
/// [`ReferenceSet::step_target_sds`](super::ReferenceSet::step_target_sds).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepTargets {
    /// Stance thigh angle from the vertical, target for q1.
    pub stance_hip: f64,
    /// Stance knee, target for q3 (= −knee flexion).
    pub stance_knee: f64,
    /// Swing thigh angle from the vertical, target for q1 + q2.
    pub swing_hip: f64,
    /// Swing knee, target for q4 (= −knee flexion).
    pub swing_knee: f64,
    /// Stance ankle, target for q5.
    pub stance_ankle: f64,
    /// Swing ankle, target for q6.
    pub swing_ankle: f64,
}

impl StepTargets {
    /// The configuration with these targets: q = (q1, q2 = swing hip − stance hip, q3, q4, q5,
    /// q6). Meaningful for means, not for SDs.
    pub fn to_q(&self) -> SVector<f64, 6> {
        SVector::from([
            self.stance_hip,
            self.swing_hip - self.stance_hip,
            self.stance_knee,
            self.swing_knee,
            self.stance_ankle,
            self.swing_ankle,
        ])
    }

    /// The targets of the controlled outputs H0 q = (q2, q3, q4, q5, q6) (docs/control.md), the
    /// data for a least-squares fit of the Bézier coefficients (docs/control.md).
    pub fn outputs(&self) -> SVector<f64, 5> {
        self.to_q().fixed_rows::<5>(1).into_owned()
    }
}

/// Gait-cycle percentage of the leg in `role` at step phase `p` (fraction of the step), for
/// the leg whose impact is 0 %: stance → 50 p, swing → 50 + 50 p. Not wrapped.
pub fn cycle_pct(role: LegRole, p: f64) -> f64 {
    match role {
        LegRole::Stance => 50.0 * p,
        LegRole::Swing => 50.0 + 50.0 * p,
    }
}

/// Joint angles of the leg in `role` for the model configuration `q` (docs/control.md; see the
/// [module documentation](super)): hip = q1 / q1 + q2, knee = −q3 / −q4, ankle = q5 / q6, in
/// degrees.
pub fn model_to_biomechanics(q: &SVector<f64, 6>, role: LegRole) -> JointAngles {
    model_to_biomechanics_with(q, role, &AnkleConvention::DEFAULT)
}

/// [`model_to_biomechanics`] with an explicit ankle convention.
pub fn model_to_biomechanics_with(
    q: &SVector<f64, 6>,
    role: LegRole,
    ankle: &AnkleConvention,
) -> JointAngles {
    let (hip, knee, foot) = match role {
        LegRole::Stance => (q[0], -q[2], q[4]),
        LegRole::Swing => (q[0] + q[1], -q[3], q[5]),
    };
    JointAngles {
        hip_deg: hip.to_degrees(),
        knee_deg: knee.to_degrees(),
        ankle_deg: (ankle.sign * (foot - ankle.neutral_rad)).to_degrees(),
    }
}

/// The configuration whose stance and swing legs have the given joint angles: the inverse of
/// [`model_to_biomechanics`] for both roles. Exact for hip and knee (q1…q4); the ankle part
/// (q5, q6) inverts the chosen [`AnkleConvention::DEFAULT`], which is a convention rather than
/// a physiological correspondence.
pub fn biomechanics_to_model(stance: &JointAngles, swing: &JointAngles) -> SVector<f64, 6> {
    biomechanics_to_model_with(stance, swing, &AnkleConvention::DEFAULT)
}

/// [`biomechanics_to_model`] with an explicit ankle convention.
pub fn biomechanics_to_model_with(
    stance: &JointAngles,
    swing: &JointAngles,
    ankle: &AnkleConvention,
) -> SVector<f64, 6> {
    let q1 = stance.hip_deg.to_radians();
    let foot = |deg: f64| deg.to_radians() / ankle.sign + ankle.neutral_rad;
    SVector::from([
        q1,
        swing.hip_deg.to_radians() - q1,
        -stance.knee_deg.to_radians(),
        -swing.knee_deg.to_radians(),
        foot(stance.ankle_deg),
        foot(swing.ankle_deg),
    ])
}
