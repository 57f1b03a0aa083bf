//! The human model with either foot (docs/foot.md): the round foot of Martin & Gregg (2016)
//! ([`Human6`], the default) or the heel-to-toe foot ([`HeelToe`]), chosen at run time.
//!
//! [`HumanModel`] forwards every function of [`Model`] to the foot it holds, the defaulted ones
//! too, so a walk on `HumanModel::Round(m)` is the walk on `m` to the bit.

use crate::params::Subject;
use crate::{HeelToe, Human6, JointTrig, Model, RowAndHip};
use nalgebra::{SMatrix, SVector, Vector2};

/// Which foot the human model stands on.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Foot {
    /// One rolling arc about (almost) the ankle: the paper's model (docs/model.md).
    #[default]
    Round,
    /// Heel rocker, near-flat mid arc and forefoot rocker, the ankle at its physiological
    /// height (docs/foot.md).
    HeelToe,
}

impl Foot {
    /// Every foot.
    pub const ALL: [Foot; 2] = [Foot::Round, Foot::HeelToe];

    /// The foot's name on the command line and in files (`round`, `heel-toe`).
    pub fn name(self) -> &'static str {
        match self {
            Foot::Round => "round",
            Foot::HeelToe => "heel-toe",
        }
    }
}

/// A foot name that is not one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown foot `{0}`: allowed round, heel-toe")]
pub struct UnknownFoot(pub String);

impl std::str::FromStr for Foot {
    type Err = UnknownFoot;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Foot::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| UnknownFoot(s.to_string()))
    }
}

impl std::fmt::Display for Foot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The six-link human model on either foot.
// The round foot is the walks' hot path and stays inline; a model is held once per gait.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum HumanModel {
    /// The round foot.
    Round(Human6),
    /// The heel-to-toe foot (boxed: its nine pieces are large, and the round foot's walks keep
    /// their model inline).
    HeelToe(Box<HeelToe>),
}

impl HumanModel {
    /// A subject's model on `foot` (Winter's anthropometry; each foot's own geometry).
    pub fn for_subject_on(subject: Subject, foot: Foot) -> Self {
        match foot {
            Foot::Round => HumanModel::Round(Human6::for_subject(subject)),
            Foot::HeelToe => HumanModel::HeelToe(Box::new(HeelToe::for_subject(subject))),
        }
    }

    /// Which foot.
    pub fn foot(&self) -> Foot {
        match self {
            HumanModel::Round(_) => Foot::Round,
            HumanModel::HeelToe(_) => Foot::HeelToe,
        }
    }

    /// The round-foot model, if that is the foot.
    pub fn as_round(&self) -> Option<&Human6> {
        match self {
            HumanModel::Round(m) => Some(m),
            HumanModel::HeelToe(_) => None,
        }
    }

    /// The heel-to-toe model, if that is the foot.
    pub fn as_heel_toe(&self) -> Option<&HeelToe> {
        match self {
            HumanModel::HeelToe(m) => Some(m.as_ref()),
            HumanModel::Round(_) => None,
        }
    }

    /// The skeleton's points in the ground frame: stance foot centre, stance ankle, stance
    /// knee, hip, swing knee, swing ankle, swing foot centre ([`Human6::skeleton`],
    /// [`HeelToe::skeleton`]).
    pub fn skeleton(&self, q: &SVector<f64, 6>) -> [Vector2<f64>; 7] {
        match self {
            HumanModel::Round(m) => m.skeleton(q),
            HumanModel::HeelToe(m) => m.skeleton(q),
        }
    }

    /// Input matrix B = [0; I₅].
    pub fn input_matrix(&self) -> SMatrix<f64, 6, 5> {
        match self {
            HumanModel::Round(m) => m.input_matrix(),
            HumanModel::HeelToe(m) => m.input_matrix(),
        }
    }
}

impl From<Human6> for HumanModel {
    fn from(m: Human6) -> Self {
        HumanModel::Round(m)
    }
}

impl From<HeelToe> for HumanModel {
    fn from(m: HeelToe) -> Self {
        HumanModel::HeelToe(Box::new(m))
    }
}

type Q = SVector<f64, 6>;

/// `match self { Round(m) => m.f(args), HeelToe(m) => m.f(args) }`.
macro_rules! each {
    ($self:ident, $m:ident => $e:expr) => {
        match $self {
            HumanModel::Round($m) => $e,
            HumanModel::HeelToe($m) => $e,
        }
    };
}

impl Model<6, 8> for HumanModel {
    const NAME: &'static str = "human6";
    const COORDINATES: [&'static str; 6] = ["q1", "q2", "q3", "q4", "q5", "q6"];

    fn mass_matrix(&self, q: &Q) -> SMatrix<f64, 6, 6> {
        each!(self, m => m.mass_matrix(q))
    }
    fn coriolis_matrix(&self, q: &Q, dq: &Q) -> SMatrix<f64, 6, 6> {
        each!(self, m => m.coriolis_matrix(q, dq))
    }
    fn gravity(&self, q: &Q) -> Q {
        each!(self, m => m.gravity(q))
    }
    #[inline]
    fn dynamics(&self, q: &Q, dq: &Q) -> (SMatrix<f64, 6, 6>, Q) {
        each!(self, m => m.dynamics(q, dq))
    }
    fn kinetic_energy(&self, q: &Q, dq: &Q) -> f64 {
        each!(self, m => m.kinetic_energy(q, dq))
    }
    fn potential_energy(&self, q: &Q) -> f64 {
        each!(self, m => m.potential_energy(q))
    }
    fn total_mass(&self) -> f64 {
        each!(self, m => m.total_mass())
    }
    fn hip(&self, q: &Q) -> Vector2<f64> {
        each!(self, m => m.hip(q))
    }
    fn hip_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        each!(self, m => m.hip_jacobian(q))
    }
    fn hip_jdot_qdot(&self, q: &Q, dq: &Q) -> Vector2<f64> {
        each!(self, m => m.hip_jdot_qdot(q, dq))
    }
    fn hip_kinematics(&self, q: &Q, dq: &Q) -> (Vector2<f64>, SMatrix<f64, 2, 6>, Vector2<f64>) {
        each!(self, m => m.hip_kinematics(q, dq))
    }
    fn stance_base(&self, q: &Q) -> Vector2<f64> {
        each!(self, m => m.stance_base(q))
    }
    fn stance_base_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        each!(self, m => m.stance_base_jacobian(q))
    }
    #[inline]
    fn unactuated_row_and_hip(&self, q: &Q, dq: &Q) -> RowAndHip<6> {
        each!(self, m => m.unactuated_row_and_hip(q, dq))
    }
    #[inline]
    fn hip_and_guard(&self, q: &Q) -> (Vector2<f64>, SMatrix<f64, 2, 6>, f64) {
        each!(self, m => m.hip_and_guard(q))
    }
    #[inline]
    fn joint_trig(&self, q: &Q) -> JointTrig<6> {
        each!(self, m => m.joint_trig(q))
    }
    #[inline]
    fn dynamics_with(&self, t: &JointTrig<6>, q: &Q, dq: &Q) -> (SMatrix<f64, 6, 6>, Q) {
        each!(self, m => m.dynamics_with(t, q, dq))
    }
    #[inline]
    fn unactuated_row_and_hip_with(&self, t: &JointTrig<6>, q: &Q, dq: &Q) -> RowAndHip<6> {
        each!(self, m => m.unactuated_row_and_hip_with(t, q, dq))
    }
    #[inline]
    fn hip_kinematics_with(
        &self,
        t: &JointTrig<6>,
        q: &Q,
        dq: &Q,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 6>, Vector2<f64>) {
        each!(self, m => m.hip_kinematics_with(t, q, dq))
    }
    #[inline]
    fn hip_and_guard_with(
        &self,
        t: &JointTrig<6>,
        q: &Q,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 6>, f64) {
        each!(self, m => m.hip_and_guard_with(t, q))
    }
    #[inline]
    fn swing_rolling_kinematics_with(
        &self,
        t: &JointTrig<6>,
        q: &Q,
        dq: &Q,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 6>, Vector2<f64>) {
        each!(self, m => m.swing_rolling_kinematics_with(t, q, dq))
    }
    #[inline]
    fn swing_rolling_jacobian_with(&self, t: &JointTrig<6>, q: &Q) -> SMatrix<f64, 2, 6> {
        each!(self, m => m.swing_rolling_jacobian_with(t, q))
    }
    #[inline]
    fn ground_reaction_with(&self, t: &JointTrig<6>, q: &Q, dq: &Q, qdd: &Q) -> Vector2<f64> {
        each!(self, m => m.ground_reaction_with(t, q, dq, qdd))
    }
    fn swing_foot_bottom(&self, q: &Q) -> Vector2<f64> {
        each!(self, m => m.swing_foot_bottom(q))
    }
    fn swing_foot_bottom_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        each!(self, m => m.swing_foot_bottom_jacobian(q))
    }
    fn swing_contact_point(&self, q: &Q) -> Vector2<f64> {
        each!(self, m => m.swing_contact_point(q))
    }
    fn swing_rolling_constraint(&self, q: &Q) -> Vector2<f64> {
        each!(self, m => m.swing_rolling_constraint(q))
    }
    fn swing_rolling_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        each!(self, m => m.swing_rolling_jacobian(q))
    }
    fn swing_rolling_jdot_qdot(&self, q: &Q, dq: &Q) -> Vector2<f64> {
        each!(self, m => m.swing_rolling_jdot_qdot(q, dq))
    }
    fn swing_rolling_kinematics(
        &self,
        q: &Q,
        dq: &Q,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 6>, Vector2<f64>) {
        each!(self, m => m.swing_rolling_kinematics(q, dq))
    }
    fn mass_moment(&self, q: &Q) -> Vector2<f64> {
        each!(self, m => m.mass_moment(q))
    }
    fn mass_moment_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        each!(self, m => m.mass_moment_jacobian(q))
    }
    fn mass_moment_jdot_qdot(&self, q: &Q, dq: &Q) -> Vector2<f64> {
        each!(self, m => m.mass_moment_jdot_qdot(q, dq))
    }
    fn extended_mass_matrix(&self, q: &Q) -> SMatrix<f64, 8, 8> {
        each!(self, m => m.extended_mass_matrix(q))
    }
    fn swing_contact_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 8> {
        each!(self, m => m.swing_contact_jacobian(q))
    }
    fn extended_angular_momentum(
        &self,
        q: &Q,
        base: &Vector2<f64>,
        dqe: &SVector<f64, 8>,
        about: &Vector2<f64>,
    ) -> f64 {
        each!(self, m => m.extended_angular_momentum(q, base, dqe, about))
    }
    fn touchdown_guard(&self, q: &Q) -> f64 {
        each!(self, m => m.touchdown_guard(q))
    }
    fn gravity_field(&self) -> Vector2<f64> {
        each!(self, m => m.gravity_field())
    }
    fn foot_radius(&self) -> f64 {
        each!(self, m => m.foot_radius())
    }
    fn relabel_matrix(&self) -> SMatrix<f64, 6, 6> {
        each!(self, m => m.relabel_matrix())
    }
    fn forward_dynamics(&self, q: &Q, dq: &Q, generalized_force: &Q) -> Option<Q> {
        each!(self, m => m.forward_dynamics(q, dq, generalized_force))
    }
    fn double_support_dynamics(
        &self,
        q: &Q,
        dq: &Q,
        generalized_force: &Q,
    ) -> Option<crate::DoubleSupportDynamics<6>> {
        each!(self, m => m.double_support_dynamics(q, dq, generalized_force))
    }
    fn ground_reaction(&self, q: &Q, dq: &Q, qdd: &Q) -> Vector2<f64> {
        each!(self, m => m.ground_reaction(q, dq, qdd))
    }
    fn energy(&self, q: &Q, dq: &Q) -> f64 {
        each!(self, m => m.energy(q, dq))
    }
    fn extended_velocity(&self, q: &Q, dq: &Q) -> SVector<f64, 8> {
        each!(self, m => m.extended_velocity(q, dq))
    }
}
