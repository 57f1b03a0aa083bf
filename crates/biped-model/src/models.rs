//! What the models add by hand to their generated types (`crate::generated`: the parameter
//! struct, its validation, the type and its `impl Model`, all from the model description in
//! `xtask/src/models.rs`): the knee-less walkers' touchdown guard, input matrices, and the human
//! model's anthropometry.

use crate::generated::human6;
use crate::params::{ParamError, Range, Subject, check, human6_from_anthropometry};
use nalgebra::{SMatrix, SVector, Vector2};

pub use crate::generated::compass::Compass;
pub use crate::generated::human6::Human6;
pub use crate::generated::human6_arcs::Human6Arcs;
pub use crate::generated::roundfoot::RoundFoot;
pub use crate::generated::threelink::ThreeLink;

/// The guard of knee-less walkers: `2γ − θ_st − θ_sw = −(ψ_st + ψ_sw)` once the swing leg is
/// ahead (θ_sw < θ_st), a positive constant before (see [`crate::Model::touchdown_guard`]). It
/// falls through zero when the legs are symmetric about the ground normal with the swing foot in
/// front.
pub(crate) fn leg_symmetry_guard(theta_st: f64, theta_sw: f64, slope: f64) -> f64 {
    /// Value while the swing leg is still behind: positive, so the guard stays armed.
    const BEHIND: f64 = 1.0;
    if theta_sw < theta_st {
        2.0 * slope - theta_st - theta_sw
    } else {
        BEHIND
    }
}

impl ThreeLink {
    /// Input matrix B of the two actuators (torso–stance leg, torso–swing leg):
    /// Γ = B u, with the reaction of each torque on the torso.
    pub fn input_matrix(&self) -> SMatrix<f64, 3, 2> {
        SMatrix::<f64, 3, 2>::new(-1.0, 0.0, 0.0, -1.0, 1.0, 1.0)
    }
}

impl Human6 {
    /// Parameters from Winter's anthropometry for body height `h` \[m\] and mass `m` \[kg\].
    pub fn from_anthropometry(height: f64, mass: f64) -> Result<Self, ParamError> {
        check(
            "human6",
            &[
                ("height", height, Range::Positive),
                ("mass", mass, Range::Positive),
            ],
        )?;
        Human6::new(human6_from_anthropometry(height, mass))
    }

    /// The model of one of the paper's three subjects.
    pub fn for_subject(subject: Subject) -> Self {
        Human6::from_valid(human6_from_anthropometry(subject.height(), subject.mass()))
    }

    /// The skeleton's points in the ground frame: stance foot centre, stance ankle, stance
    /// knee, hip, swing knee, swing ankle, swing foot centre (for drawings and animations).
    pub fn skeleton(&self, q: &SVector<f64, 6>) -> [Vector2<f64>; 7] {
        let p = self.params();
        [
            human6::stance_center(p, q),
            human6::stance_ankle(p, q),
            human6::stance_knee(p, q),
            human6::hip(p, q),
            human6::swing_knee(p, q),
            human6::swing_ankle(p, q),
            human6::swing_center(p, q),
        ]
    }

    /// Input matrix B = [0; I₅]: torques at q2…q6, none at the unactuated q1.
    pub fn input_matrix(&self) -> SMatrix<f64, 6, 5> {
        SMatrix::<f64, 6, 5>::from_fn(|i, j| if i == j + 1 { 1.0 } else { 0.0 })
    }
}

impl Default for Human6 {
    /// The average subject.
    fn default() -> Self {
        Human6::for_subject(Subject::Average)
    }
}
