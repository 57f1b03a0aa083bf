//! The six-link human model on a heel-to-toe foot (docs/foot.md): each foot a rigid body whose
//! sole is three tangent arcs ([`Sole`]), the ankle at its physiological height.
//!
//! In every configuration the stance foot touches the ground on one arc and the swing foot's
//! lowest point is on one arc, both read from the feet's pitches; there the model *is* the
//! generated [`Human6Arcs`] with those two arcs, its positions moved along the ground by the
//! stance arc's [`Sole::roll_offset`] so that the contact point is the rolled one, `−s(φ)`. The
//! nine pieces (stance arc × swing arc) are built once. A junction is crossed with q and q̇
//! unchanged (the arcs are tangent): positions, velocities and D are continuous there, q̈ jumps
//! with the curvature. No hidden state: every function is a function of (q, q̇) alone.

use crate::generated::human6_arcs::{self, Human6Arcs};
use crate::params::{ParamError, Subject, human6_from_anthropometry, winter};
use crate::sole::{Arc, Sole, SoleDesign};
use crate::{JointTrig, Model, RowAndHip};
use nalgebra::{SMatrix, SVector, Vector2};

/// The foot's centre of mass is this fraction of the way from the ankle to the metatarsal
/// heads (the forefoot arc's centre): Winter's foot segment, ankle to the head of the second
/// metatarsal, has its centre of mass at its middle.
pub const FOOT_COM_FRACTION: f64 = 0.5;

type Q = SVector<f64, 6>;

/// The six-link human model on a heel-to-toe foot.
#[derive(Clone, Debug, PartialEq)]
pub struct HeelToe {
    sole: Sole,
    body: human6_arcs::Params,
    /// `pieces[stance arc][swing arc]`.
    pieces: [[Human6Arcs; 3]; 3],
    offsets: [f64; 3],
}

/// Distance and direction (human6's ankle offset convention: ankle = C + x_f·e(φ + β)) of the
/// ankle, the foot frame's origin, from an arc centred at `center`.
fn ankle_from(center: Vector2<f64>) -> (f64, f64) {
    (center.norm(), center.x.atan2(-center.y))
}

impl HeelToe {
    /// The model with segments, foot mass and inertia, foot centre of mass, gravity and slope
    /// from `body` (its six arc fields are ignored: each piece sets its own) on sole `sole`.
    pub fn new(body: human6_arcs::Params, sole: Sole) -> Result<Self, ParamError> {
        let mut template = body;
        let arc = sole.arc(Arc::Mid);
        let (offset, angle) = ankle_from(arc.center);
        template.stance_radius = arc.radius;
        template.swing_radius = arc.radius;
        template.stance_ankle_offset = offset;
        template.swing_ankle_offset = offset;
        template.stance_ankle_offset_angle = angle;
        template.swing_ankle_offset_angle = angle;
        let piece = |stance: Arc, swing: Arc| {
            let (s, w) = (sole.arc(stance), sole.arc(swing));
            let (so, sa) = ankle_from(s.center);
            let (wo, wa) = ankle_from(w.center);
            Human6Arcs::new(human6_arcs::Params {
                stance_radius: s.radius,
                stance_ankle_offset: so,
                stance_ankle_offset_angle: sa,
                swing_radius: w.radius,
                swing_ankle_offset: wo,
                swing_ankle_offset_angle: wa,
                ..template
            })
        };
        let row = |stance: Arc| -> Result<[Human6Arcs; 3], ParamError> {
            Ok([
                piece(stance, Arc::Heel)?,
                piece(stance, Arc::Mid)?,
                piece(stance, Arc::Toe)?,
            ])
        };
        Ok(HeelToe {
            pieces: [row(Arc::Heel)?, row(Arc::Mid)?, row(Arc::Toe)?],
            offsets: Arc::ALL.map(|a| sole.roll_offset(a)),
            sole,
            body: template,
        })
    }

    /// Winter's anthropometry for body height `height` \[m\] and mass `mass` \[kg\] on the
    /// reference sole ([`SoleDesign::for_height`]): the shank is the physiological one (knee
    /// to ankle, 0.246 h), the ankle 0.039 h above the flat sole, the foot's centre of mass
    /// [`FOOT_COM_FRACTION`] of the way to the metatarsal heads.
    pub fn from_anthropometry(height: f64, mass: f64) -> Result<Self, ParamError> {
        crate::params::check(
            "human6_heel_toe",
            &[
                ("height", height, crate::Range::Positive),
                ("mass", mass, crate::Range::Positive),
            ],
        )?;
        Self::with_design(height, mass, &SoleDesign::for_height(height))
    }

    /// Winter's anthropometry for `height` and `mass` on the sole `design`.
    pub fn with_design(height: f64, mass: f64, design: &SoleDesign) -> Result<Self, ParamError> {
        let sole = Sole::new(design)?;
        let round = human6_from_anthropometry(height, mass);
        let metatarsal_heads = sole.arc(Arc::Toe).center;
        let body = human6_arcs::Params {
            m_hat: round.m_hat,
            m_thigh: round.m_thigh,
            m_shank: round.m_shank,
            m_foot: round.m_foot,
            l_thigh: round.l_thigh,
            l_shank: winter::SHANK_LENGTH * height,
            c_thigh: round.c_thigh,
            c_shank: round.c_shank,
            i_thigh: round.i_thigh,
            i_shank: round.i_shank,
            i_foot: round.i_foot,
            foot_com_forward: (FOOT_COM_FRACTION * metatarsal_heads.x).max(0.0),
            foot_com_below: (-FOOT_COM_FRACTION * metatarsal_heads.y).max(0.0),
            g: round.g,
            slope: round.slope,
            stance_radius: 0.0,
            stance_ankle_offset: 0.0,
            stance_ankle_offset_angle: 0.0,
            swing_radius: 0.0,
            swing_ankle_offset: 0.0,
            swing_ankle_offset_angle: 0.0,
        };
        Self::new(body, sole)
    }

    /// One of the paper's three subjects on the reference sole.
    pub fn for_subject(subject: Subject) -> Self {
        Self::from_anthropometry(subject.height(), subject.mass())
            .expect("the subjects' anthropometry is valid")
    }

    /// Today's round foot of `round` described as a heel-to-toe foot: one circle cut at the
    /// junction pitches, the same body (the regression case, docs/foot.md).
    pub fn round_equivalent(
        round: &crate::Human6,
        heel_junction: f64,
        toe_junction: f64,
    ) -> Result<Self, ParamError> {
        let p = round.params();
        let center =
            -p.ankle_offset * Vector2::new(-p.ankle_offset_angle.sin(), p.ankle_offset_angle.cos());
        let sole = Sole::single_arc(p.radius, center, heel_junction, toe_junction);
        let body = human6_arcs::Params {
            m_hat: p.m_hat,
            m_thigh: p.m_thigh,
            m_shank: p.m_shank,
            m_foot: p.m_foot,
            l_thigh: p.l_thigh,
            l_shank: p.l_shank,
            c_thigh: p.c_thigh,
            c_shank: p.c_shank,
            i_thigh: p.i_thigh,
            i_shank: p.i_shank,
            i_foot: p.i_foot,
            foot_com_forward: 0.0,
            foot_com_below: p.foot_com_offset,
            g: p.g,
            slope: p.slope,
            stance_radius: p.radius,
            stance_ankle_offset: p.ankle_offset,
            stance_ankle_offset_angle: p.ankle_offset_angle,
            swing_radius: p.radius,
            swing_ankle_offset: p.ankle_offset,
            swing_ankle_offset_angle: p.ankle_offset_angle,
        };
        Self::new(body, sole)
    }

    /// The sole.
    pub fn sole(&self) -> &Sole {
        &self.sole
    }

    /// The body's parameters (the arc fields: the mid arc's).
    pub fn body(&self) -> &human6_arcs::Params {
        &self.body
    }

    /// The stance foot's absolute angle φ_st = q1 + q3 + q5 (toe up positive) \[rad\].
    #[inline]
    pub fn stance_pitch(q: &Q) -> f64 {
        q[0] + q[2] + q[4]
    }

    /// The swing foot's absolute angle φ_sw = q1 + q2 + q4 + q6 \[rad\].
    #[inline]
    pub fn swing_pitch(q: &Q) -> f64 {
        q[0] + q[1] + q[3] + q[5]
    }

    /// The stance foot's arc in contact and the swing foot's lowest arc at `q`.
    #[inline]
    pub fn arcs(&self, q: &Q) -> (Arc, Arc) {
        (
            self.sole.arc_at(Self::stance_pitch(q)),
            self.sole.arc_at(Self::swing_pitch(q)),
        )
    }

    /// The piece at `q` and the stance arc's offset along the ground.
    #[inline]
    fn at(&self, q: &Q) -> (&Human6Arcs, f64) {
        let (stance, swing) = self.arcs(q);
        (
            &self.pieces[stance as usize][swing as usize],
            self.offsets[stance as usize],
        )
    }

    /// The piece with stance arc `stance` and swing arc `swing` (a [`Human6Arcs`], whose
    /// positions are relative to its own stance centre `(−r·φ_st, r)`).
    pub fn piece(&self, stance: Arc, swing: Arc) -> &Human6Arcs {
        &self.pieces[stance as usize][swing as usize]
    }

    /// The skeleton's points in the ground frame: stance arc centre, stance ankle, stance
    /// knee, hip, swing knee, swing ankle, swing arc centre (for drawings and animations).
    pub fn skeleton(&self, q: &Q) -> [Vector2<f64>; 7] {
        let (piece, offset) = self.at(q);
        let p = piece.params();
        let shift = Vector2::new(offset, 0.0);
        [
            human6_arcs::stance_center(p, q) + shift,
            human6_arcs::stance_ankle(p, q) + shift,
            human6_arcs::stance_knee(p, q) + shift,
            human6_arcs::hip(p, q) + shift,
            human6_arcs::swing_knee(p, q) + shift,
            human6_arcs::swing_ankle(p, q) + shift,
            human6_arcs::swing_center(p, q) + shift,
        ]
    }

    /// The stance foot's contact point on the ground, `(−s(φ_st), 0)` \[m\].
    pub fn stance_contact(&self, q: &Q) -> Vector2<f64> {
        Vector2::new(-self.sole.rolled(Self::stance_pitch(q)), 0.0)
    }

    /// Input matrix B = [0; I₅]: torques at q2…q6, none at the unactuated q1.
    pub fn input_matrix(&self) -> SMatrix<f64, 6, 5> {
        SMatrix::<f64, 6, 5>::from_fn(|i, j| if i == j + 1 { 1.0 } else { 0.0 })
    }

    /// The piece at `q` and the swing constraint's shift there: `ρ` of the piece plus it is
    /// continuous across the swing foot's junctions (`x(P) + s(φ_sw)`, `y(C) + R_m − r_j`).
    #[inline]
    fn at_rolling(&self, q: &Q) -> (&Human6Arcs, Vector2<f64>) {
        let (stance, swing) = self.arcs(q);
        let mid = self.sole.arc(Arc::Mid).radius;
        let shift = Vector2::new(
            self.offsets[stance as usize] - self.offsets[swing as usize],
            mid - self.sole.arc(swing).radius,
        );
        (&self.pieces[stance as usize][swing as usize], shift)
    }
}

impl Default for HeelToe {
    /// The average subject on the reference sole.
    fn default() -> Self {
        HeelToe::for_subject(Subject::Average)
    }
}

fn shifted(v: Vector2<f64>, offset: f64) -> Vector2<f64> {
    Vector2::new(v.x + offset, v.y)
}

impl Model<6, 8> for HeelToe {
    const NAME: &'static str = "human6_heel_toe";
    const COORDINATES: [&'static str; 6] = ["q1", "q2", "q3", "q4", "q5", "q6"];

    fn mass_matrix(&self, q: &Q) -> SMatrix<f64, 6, 6> {
        self.at(q).0.mass_matrix(q)
    }
    fn coriolis_matrix(&self, q: &Q, dq: &Q) -> SMatrix<f64, 6, 6> {
        self.at(q).0.coriolis_matrix(q, dq)
    }
    fn gravity(&self, q: &Q) -> Q {
        self.at(q).0.gravity(q)
    }
    #[inline]
    fn dynamics(&self, q: &Q, dq: &Q) -> (SMatrix<f64, 6, 6>, Q) {
        self.at(q).0.dynamics(q, dq)
    }
    fn kinetic_energy(&self, q: &Q, dq: &Q) -> f64 {
        self.at(q).0.kinetic_energy(q, dq)
    }
    fn potential_energy(&self, q: &Q) -> f64 {
        self.at(q).0.potential_energy(q)
    }
    fn total_mass(&self) -> f64 {
        self.pieces[1][1].total_mass()
    }
    fn hip(&self, q: &Q) -> Vector2<f64> {
        let (piece, offset) = self.at(q);
        shifted(piece.hip(q), offset)
    }
    fn hip_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        self.at(q).0.hip_jacobian(q)
    }
    fn hip_jdot_qdot(&self, q: &Q, dq: &Q) -> Vector2<f64> {
        self.at(q).0.hip_jdot_qdot(q, dq)
    }
    fn hip_kinematics(&self, q: &Q, dq: &Q) -> (Vector2<f64>, SMatrix<f64, 2, 6>, Vector2<f64>) {
        let (piece, offset) = self.at(q);
        let (hip, j, jdq) = piece.hip_kinematics(q, dq);
        (shifted(hip, offset), j, jdq)
    }
    fn stance_base(&self, q: &Q) -> Vector2<f64> {
        let (piece, offset) = self.at(q);
        shifted(piece.stance_base(q), offset)
    }
    fn stance_base_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        self.at(q).0.stance_base_jacobian(q)
    }
    #[inline]
    fn unactuated_row_and_hip(&self, q: &Q, dq: &Q) -> RowAndHip<6> {
        let (piece, offset) = self.at(q);
        let mut r = piece.unactuated_row_and_hip(q, dq);
        r.hip = shifted(r.hip, offset);
        r
    }
    #[inline]
    fn hip_and_guard(&self, q: &Q) -> (Vector2<f64>, SMatrix<f64, 2, 6>, f64) {
        let (piece, offset) = self.at(q);
        let (hip, j, guard) = piece.hip_and_guard(q);
        (shifted(hip, offset), j, guard)
    }
    #[inline]
    fn dynamics_with(&self, t: &JointTrig<6>, q: &Q, dq: &Q) -> (SMatrix<f64, 6, 6>, Q) {
        self.at(q).0.dynamics_with(t, q, dq)
    }
    #[inline]
    fn unactuated_row_and_hip_with(&self, t: &JointTrig<6>, q: &Q, dq: &Q) -> RowAndHip<6> {
        let (piece, offset) = self.at(q);
        let mut r = piece.unactuated_row_and_hip_with(t, q, dq);
        r.hip = shifted(r.hip, offset);
        r
    }
    #[inline]
    fn hip_kinematics_with(
        &self,
        t: &JointTrig<6>,
        q: &Q,
        dq: &Q,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 6>, Vector2<f64>) {
        let (piece, offset) = self.at(q);
        let (hip, j, jdq) = piece.hip_kinematics_with(t, q, dq);
        (shifted(hip, offset), j, jdq)
    }
    #[inline]
    fn hip_and_guard_with(
        &self,
        t: &JointTrig<6>,
        q: &Q,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 6>, f64) {
        let (piece, offset) = self.at(q);
        let (hip, j, guard) = piece.hip_and_guard_with(t, q);
        (shifted(hip, offset), j, guard)
    }
    #[inline]
    fn swing_rolling_kinematics_with(
        &self,
        t: &JointTrig<6>,
        q: &Q,
        dq: &Q,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 6>, Vector2<f64>) {
        let (piece, shift) = self.at_rolling(q);
        let (rho, j, jdq) = piece.swing_rolling_kinematics_with(t, q, dq);
        (rho + shift, j, jdq)
    }
    #[inline]
    fn swing_rolling_jacobian_with(&self, t: &JointTrig<6>, q: &Q) -> SMatrix<f64, 2, 6> {
        self.at(q).0.swing_rolling_jacobian_with(t, q)
    }
    fn ground_reaction_with(&self, t: &JointTrig<6>, q: &Q, dq: &Q, qdd: &Q) -> Vector2<f64> {
        self.at(q).0.ground_reaction_with(t, q, dq, qdd)
    }
    fn swing_foot_bottom(&self, q: &Q) -> Vector2<f64> {
        let (piece, offset) = self.at(q);
        shifted(piece.swing_foot_bottom(q), offset)
    }
    fn swing_foot_bottom_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        self.at(q).0.swing_foot_bottom_jacobian(q)
    }
    fn swing_rolling_constraint(&self, q: &Q) -> Vector2<f64> {
        let (piece, shift) = self.at_rolling(q);
        piece.swing_rolling_constraint(q) + shift
    }
    fn swing_rolling_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        self.at(q).0.swing_rolling_jacobian(q)
    }
    fn swing_rolling_jdot_qdot(&self, q: &Q, dq: &Q) -> Vector2<f64> {
        self.at(q).0.swing_rolling_jdot_qdot(q, dq)
    }
    fn swing_rolling_kinematics(
        &self,
        q: &Q,
        dq: &Q,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 6>, Vector2<f64>) {
        let (piece, shift) = self.at_rolling(q);
        let (rho, j, jdq) = piece.swing_rolling_kinematics(q, dq);
        (rho + shift, j, jdq)
    }
    fn mass_moment(&self, q: &Q) -> Vector2<f64> {
        let (piece, offset) = self.at(q);
        shifted(piece.mass_moment(q), offset * piece.total_mass())
    }
    fn mass_moment_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 6> {
        self.at(q).0.mass_moment_jacobian(q)
    }
    fn mass_moment_jdot_qdot(&self, q: &Q, dq: &Q) -> Vector2<f64> {
        self.at(q).0.mass_moment_jdot_qdot(q, dq)
    }
    fn extended_mass_matrix(&self, q: &Q) -> SMatrix<f64, 8, 8> {
        self.at(q).0.extended_mass_matrix(q)
    }
    fn swing_contact_jacobian(&self, q: &Q) -> SMatrix<f64, 2, 8> {
        self.at(q).0.swing_contact_jacobian(q)
    }
    fn extended_angular_momentum(
        &self,
        q: &Q,
        base: &Vector2<f64>,
        dqe: &SVector<f64, 8>,
        about: &Vector2<f64>,
    ) -> f64 {
        self.at(q).0.extended_angular_momentum(q, base, dqe, about)
    }
    fn touchdown_guard(&self, q: &Q) -> f64 {
        self.at(q).0.touchdown_guard(q)
    }
    fn gravity_field(&self) -> Vector2<f64> {
        self.pieces[1][1].gravity_field()
    }
    fn foot_radius(&self) -> f64 {
        self.sole.arc(Arc::Mid).radius
    }
    fn relabel_matrix(&self) -> SMatrix<f64, 6, 6> {
        self.pieces[1][1].relabel_matrix()
    }
    fn ground_reaction(&self, q: &Q, dq: &Q, qdd: &Q) -> Vector2<f64> {
        self.at(q).0.ground_reaction(q, dq, qdd)
    }
}
