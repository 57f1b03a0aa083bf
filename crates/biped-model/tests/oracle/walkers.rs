//! The four models, written by hand from their verbal definitions (docs/model.md).

use super::*;

/// One rigid body: mass, moment of inertia about its centre of mass, the centre of mass and the
/// counter-clockwise orientation of the body (only its rate matters, through I·ω²).
pub(crate) struct Body<S> {
    pub(crate) mass: f64,
    pub(crate) inertia: f64,
    pub(crate) com: V2<S>,
    pub(crate) angle: S,
}

/// Everything the generated code exposes, as functions of the coordinates, in the ground frame.
pub(crate) struct Chain<S> {
    /// The stance foot's base point (toe, or arc centre for round feet).
    pub(crate) base: V2<S>,
    pub(crate) hip: V2<S>,
    /// The swing foot's lowest point (its y is the height above the ground).
    pub(crate) swing_bottom: V2<S>,
    /// The swing foot's contact constraint function whose Jacobian is E (tangential, normal).
    pub(crate) swing_contact: V2<S>,
    /// The centre of the swing foot's circle (the foot point for point feet), the swing foot's
    /// counter-clockwise orientation and its radius: the rigid body whose material point at
    /// the contact must stand still while the foot rolls.
    pub(crate) swing_center: V2<S>,
    pub(crate) swing_foot_angle: S,
    pub(crate) swing_radius: f64,
    pub(crate) bodies: Vec<Body<S>>,
}

/// A model's kinematics. `chain` builds every body from a given stance base point, so the same
/// code serves single support (base fixed by the stance contact, [`Pinned`]) and the impact
/// map's floating base ([`Floating`]).
pub(crate) trait Walker<const N: usize> {
    /// (g, slope γ): gravity is g·(sin γ, −cos γ) in the ground frame.
    fn gravity(&self) -> (f64, f64);
    /// Where the stance contact puts the base point in single support.
    fn stance_base<S: Scalar>(&self, q: &[S; N]) -> V2<S>;
    fn chain<S: Scalar>(&self, q: &[S; N], base: V2<S>) -> Chain<S>;
}

/// Leg direction of the walkers with world-vertical, clockwise-positive angles, in the ground
/// frame: the ground is tilted by γ, so the leg makes θ − γ with the ground's normal.
pub(crate) fn leg_dir<S: Scalar>(theta: S, slope: f64) -> V2<S> {
    let psi = theta - S::cst(slope);
    V2 {
        x: psi.sin(),
        y: psi.cos(),
    }
}

/// Counter-clockwise orientation of a leg at clockwise angle θ (offset irrelevant: only ω enters).
pub(crate) fn leg_angle<S: Scalar>(theta: S) -> S {
    -theta
}

pub(crate) fn point_mass<S: Scalar>(mass: f64, com: V2<S>) -> Body<S> {
    Body {
        mass,
        inertia: 0.0,
        com,
        angle: S::cst(0.0),
    }
}

/// Compass gait: toe at the origin; point masses on the legs and at the hip.
impl Walker<2> for CompassParams {
    fn gravity(&self) -> (f64, f64) {
        (self.g, self.slope)
    }
    fn stance_base<S: Scalar>(&self, _q: &[S; 2]) -> V2<S> {
        v2(0.0, 0.0)
    }
    fn chain<S: Scalar>(&self, q: &[S; 2], base: V2<S>) -> Chain<S> {
        let l = self.a + self.b;
        let u_st = leg_dir(q[0], self.slope);
        let u_sw = leg_dir(q[1], self.slope);
        let hip = base + u_st * l;
        let swing_foot = hip - u_sw * l;
        Chain {
            base,
            hip,
            swing_bottom: swing_foot,
            swing_contact: swing_foot,
            swing_center: swing_foot,
            swing_foot_angle: leg_angle(q[1]),
            swing_radius: 0.0,
            bodies: vec![
                point_mass(self.m_leg, base + u_st * self.a),
                point_mass(self.m_hip, hip),
                point_mass(self.m_leg, hip - u_sw * self.b),
            ],
        }
    }
}

/// Round-foot walker: the stance arc rolls, so its centre sits at height r and advances r·ψ.
impl Walker<2> for RoundfootParams {
    fn gravity(&self) -> (f64, f64) {
        (self.g, self.slope)
    }
    fn stance_base<S: Scalar>(&self, q: &[S; 2]) -> V2<S> {
        let psi = q[0] - S::cst(self.slope);
        V2 {
            x: psi * self.radius,
            y: S::cst(self.radius),
        }
    }
    fn chain<S: Scalar>(&self, q: &[S; 2], base: V2<S>) -> Chain<S> {
        let u_st = leg_dir(q[0], self.slope);
        let u_sw = leg_dir(q[1], self.slope);
        let hip = base + u_st * self.l;
        let swing_center = hip - u_sw * self.l;
        let psi_sw = q[1] - S::cst(self.slope);
        let leg = |theta: S, dir: V2<S>| Body {
            mass: self.m_leg,
            inertia: self.inertia,
            com: hip - dir * self.c,
            angle: leg_angle(theta),
        };
        Chain {
            base,
            hip,
            swing_bottom: swing_center - v2(0.0, self.radius),
            // The new stance foot must roll: its centre moves by −r·dψ along the ground.
            swing_contact: V2 {
                x: swing_center.x - psi_sw * self.radius,
                y: swing_center.y,
            },
            swing_center,
            swing_foot_angle: leg_angle(q[1]),
            swing_radius: self.radius,
            bodies: vec![
                leg(q[0], u_st),
                point_mass(self.m_hip, hip),
                leg(q[1], u_sw),
            ],
        }
    }
}

/// Three-link walker: point-foot legs with mid-leg masses, a hip mass and a torso mass.
impl Walker<3> for ThreelinkParams {
    fn gravity(&self) -> (f64, f64) {
        (self.g, self.slope)
    }
    fn stance_base<S: Scalar>(&self, _q: &[S; 3]) -> V2<S> {
        v2(0.0, 0.0)
    }
    fn chain<S: Scalar>(&self, q: &[S; 3], base: V2<S>) -> Chain<S> {
        let u1 = leg_dir(q[0], self.slope);
        let u2 = leg_dir(q[1], self.slope);
        let u3 = leg_dir(q[2], self.slope);
        let hip = base + u1 * self.r;
        let swing_foot = hip - u2 * self.r;
        Chain {
            base,
            hip,
            swing_bottom: swing_foot,
            swing_contact: swing_foot,
            swing_center: swing_foot,
            swing_foot_angle: leg_angle(q[1]),
            swing_radius: 0.0,
            bodies: vec![
                point_mass(self.m_leg, base + u1 * (0.5 * self.r)),
                point_mass(self.m_hip, hip),
                point_mass(self.m_leg, hip - u2 * (0.5 * self.r)),
                point_mass(self.m_torso, hip + u3 * self.l_torso),
            ],
        }
    }
}

/// Counter-clockwise unit vector of docs/model.md, e(a) = (−sin a, cos a).
pub(crate) fn e<S: Scalar>(a: S) -> V2<S> {
    V2 {
        x: -a.sin(),
        y: a.cos(),
    }
}

/// Absolute angle of the stance foot, φ_st = q1 + q3 + q5.
pub(crate) fn phi_st<S: Scalar>(q: &[S; 6]) -> S {
    q[0] + q[2] + q[4]
}

/// Six-link human model, docs/model.md: the point chain from the stance foot's centre of curvature.
impl Walker<6> for Human6Params {
    fn gravity(&self) -> (f64, f64) {
        (self.g, self.slope)
    }
    fn stance_base<S: Scalar>(&self, q: &[S; 6]) -> V2<S> {
        // Rolling without slip, with x0 = 0.
        V2 {
            x: phi_st(q) * (-self.radius),
            y: S::cst(self.radius),
        }
    }
    fn chain<S: Scalar>(&self, q: &[S; 6], base: V2<S>) -> Chain<S> {
        let beta = S::cst(self.ankle_offset_angle);
        let thigh_st = q[0];
        let shank_st = q[0] + q[2];
        let foot_st = phi_st(q);
        let thigh_sw = q[0] + q[1];
        let shank_sw = q[0] + q[1] + q[3];
        let foot_sw = shank_sw + q[5];

        let c_st = base;
        let a_st = c_st + e(foot_st + beta) * self.ankle_offset;
        let k_st = a_st + e(shank_st) * self.l_shank;
        let hip = k_st + e(thigh_st) * self.l_thigh;
        let k_sw = hip - e(thigh_sw) * self.l_thigh;
        let a_sw = k_sw - e(shank_sw) * self.l_shank;
        let c_sw = a_sw - e(foot_sw + beta) * self.ankle_offset;

        let body = |mass, inertia, com, angle| Body {
            mass,
            inertia,
            com,
            angle,
        };
        Chain {
            base,
            hip,
            swing_bottom: c_sw - v2(0.0, self.radius),
            // The new stance foot rolls: x(C) + R·φ stays constant while it rolls.
            swing_contact: V2 {
                x: c_sw.x + foot_sw * self.radius,
                y: c_sw.y,
            },
            swing_center: c_sw,
            swing_foot_angle: foot_sw,
            swing_radius: self.radius,
            bodies: vec![
                body(
                    self.m_foot,
                    self.i_foot,
                    a_st - e(foot_st) * self.foot_com_offset,
                    foot_st,
                ),
                body(
                    self.m_shank,
                    self.i_shank,
                    k_st - e(shank_st) * self.c_shank,
                    shank_st,
                ),
                body(
                    self.m_thigh,
                    self.i_thigh,
                    hip - e(thigh_st) * self.c_thigh,
                    thigh_st,
                ),
                body(
                    self.m_thigh,
                    self.i_thigh,
                    hip - e(thigh_sw) * self.c_thigh,
                    thigh_sw,
                ),
                body(
                    self.m_shank,
                    self.i_shank,
                    k_sw - e(shank_sw) * self.c_shank,
                    shank_sw,
                ),
                body(
                    self.m_foot,
                    self.i_foot,
                    a_sw - e(foot_sw) * self.foot_com_offset,
                    foot_sw,
                ),
                point_mass(self.m_hat, hip),
            ],
        }
    }
}
