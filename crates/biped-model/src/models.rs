//! The four models: validated parameters, defaults, and the [`Model`] interface over the
//! generated functions.

use crate::generated::{compass, human6, roundfoot, threelink};
use crate::params::{ParamError, Range, Subject, check, human6_from_anthropometry};
use crate::{Model, RowAndHip};
use nalgebra::{SMatrix, SVector, Vector2};

/// Implements [`Model`] by delegating to a generated module.
macro_rules! delegate_model {
    ($ty:ident, $module:ident, $n:literal, $ne:literal, $name:literal, $coords:expr,
     base: $base:ident, swing: $swing:ident, radius: |$sp:ident| $radius:expr,
     guard: |$gs:ident, $gq:ident, $gw:ident| $guard:expr,
     relabel: $relabel:expr) => {
        impl Model<$n, $ne> for $ty {
            const NAME: &'static str = $name;
            const COORDINATES: [&'static str; $n] = $coords;

            fn mass_matrix(&self, q: &SVector<f64, $n>) -> SMatrix<f64, $n, $n> {
                $module::mass_matrix(&self.params, q)
            }
            fn coriolis_matrix(
                &self,
                q: &SVector<f64, $n>,
                dq: &SVector<f64, $n>,
            ) -> SMatrix<f64, $n, $n> {
                $module::coriolis_matrix(&self.params, q, dq)
            }
            fn gravity(&self, q: &SVector<f64, $n>) -> SVector<f64, $n> {
                $module::gravity_vector(&self.params, q)
            }
            #[inline]
            fn dynamics(
                &self,
                q: &SVector<f64, $n>,
                dq: &SVector<f64, $n>,
            ) -> (SMatrix<f64, $n, $n>, SVector<f64, $n>) {
                $module::dynamics(&self.params, &self.constants, q, dq)
            }
            fn kinetic_energy(&self, q: &SVector<f64, $n>, dq: &SVector<f64, $n>) -> f64 {
                $module::kinetic_energy(&self.params, q, dq)
            }
            fn potential_energy(&self, q: &SVector<f64, $n>) -> f64 {
                $module::potential_energy(&self.params, q)
            }
            fn total_mass(&self) -> f64 {
                $module::total_mass(&self.params)
            }
            fn hip(&self, q: &SVector<f64, $n>) -> Vector2<f64> {
                $module::hip(&self.params, q)
            }
            fn hip_jacobian(&self, q: &SVector<f64, $n>) -> SMatrix<f64, 2, $n> {
                $module::hip_jacobian(&self.params, q)
            }
            fn hip_jdot_qdot(&self, q: &SVector<f64, $n>, dq: &SVector<f64, $n>) -> Vector2<f64> {
                $module::hip_jdot_qdot(&self.params, q, dq)
            }
            fn hip_kinematics(
                &self,
                q: &SVector<f64, $n>,
                dq: &SVector<f64, $n>,
            ) -> (Vector2<f64>, SMatrix<f64, 2, $n>, Vector2<f64>) {
                $module::hip_kinematics(&self.params, q, dq)
            }
            fn stance_base(&self, q: &SVector<f64, $n>) -> Vector2<f64> {
                $module::$base(&self.params, q)
            }
            fn stance_base_jacobian(&self, q: &SVector<f64, $n>) -> SMatrix<f64, 2, $n> {
                paste_jacobian!($module, $base)(&self.params, q)
            }
            fn swing_foot_bottom(&self, q: &SVector<f64, $n>) -> Vector2<f64> {
                $module::$swing(&self.params, q)
            }
            fn swing_foot_bottom_jacobian(&self, q: &SVector<f64, $n>) -> SMatrix<f64, 2, $n> {
                paste_jacobian!($module, $swing)(&self.params, q)
            }
            fn mass_moment(&self, q: &SVector<f64, $n>) -> Vector2<f64> {
                $module::mass_moment(&self.params, q)
            }
            fn mass_moment_jacobian(&self, q: &SVector<f64, $n>) -> SMatrix<f64, 2, $n> {
                $module::mass_moment_jacobian(&self.params, q)
            }
            fn mass_moment_jdot_qdot(
                &self,
                q: &SVector<f64, $n>,
                dq: &SVector<f64, $n>,
            ) -> Vector2<f64> {
                $module::mass_moment_jdot_qdot(&self.params, q, dq)
            }
            fn extended_mass_matrix(&self, q: &SVector<f64, $n>) -> SMatrix<f64, $ne, $ne> {
                $module::extended_mass_matrix(&self.params, q)
            }
            fn swing_contact_jacobian(&self, q: &SVector<f64, $n>) -> SMatrix<f64, 2, $ne> {
                $module::swing_contact_jacobian(&self.params, q)
            }
            fn extended_angular_momentum(
                &self,
                q: &SVector<f64, $n>,
                base: &Vector2<f64>,
                dqe: &SVector<f64, $ne>,
                about: &Vector2<f64>,
            ) -> f64 {
                $module::extended_angular_momentum(&self.params, q, base, dqe, about)
            }
            fn touchdown_guard(&self, $gq: &SVector<f64, $n>) -> f64 {
                let $gs = self;
                let $gw = $module::$swing(&self.params, $gq);
                $guard
            }
            #[inline]
            fn unactuated_row_and_hip(
                &self,
                q: &SVector<f64, $n>,
                dq: &SVector<f64, $n>,
            ) -> RowAndHip<$n> {
                let (mass_row, bias, hip, hip_jacobian, hip_jdot_qdot) =
                    $module::unactuated_row_and_hip(&self.params, &self.constants, q, dq);
                RowAndHip {
                    mass_row,
                    bias,
                    hip,
                    hip_jacobian,
                    hip_jdot_qdot,
                }
            }
            fn ground_reaction(
                &self,
                q: &SVector<f64, $n>,
                dq: &SVector<f64, $n>,
                qdd: &SVector<f64, $n>,
            ) -> Vector2<f64> {
                // The Jacobian and J̇q̇ in one pass (shared sines and cosines, the same values).
                let (jacobian, jdq) =
                    $module::mass_moment_rate(&self.params, &self.constants, q, dq);
                jacobian * qdd + jdq - self.gravity_field() * self.total_mass()
            }
            #[inline]
            fn hip_and_guard(
                &self,
                $gq: &SVector<f64, $n>,
            ) -> (Vector2<f64>, SMatrix<f64, 2, $n>, f64) {
                let $gs = self;
                let (hip, jacobian, $gw) =
                    $module::hip_and_swing(&self.params, &self.constants, $gq);
                (hip, jacobian, $guard)
            }
            fn gravity_field(&self) -> Vector2<f64> {
                let p = &self.params;
                Vector2::new(p.g * p.slope.sin(), -p.g * p.slope.cos())
            }
            fn foot_radius(&self) -> f64 {
                let $sp = &self.params;
                $radius
            }
            fn relabel_matrix(&self) -> SMatrix<f64, $n, $n> {
                $relabel
            }
        }
    };
}

/// `module::name_jacobian`, spelled out per base/swing point (no proc-macro dependency).
macro_rules! paste_jacobian {
    ($m:ident, hip) => {
        $m::hip_jacobian
    };
    ($m:ident, stance_foot) => {
        $m::stance_foot_jacobian
    };
    ($m:ident, stance_center) => {
        $m::stance_center_jacobian
    };
    ($m:ident, swing_foot) => {
        $m::swing_foot_jacobian
    };
    ($m:ident, swing_foot_bottom) => {
        $m::swing_foot_bottom_jacobian
    };
}

/// The guard of knee-less walkers: `2γ − θ_st − θ_sw = −(ψ_st + ψ_sw)` once the swing leg is
/// ahead (θ_sw < θ_st), a positive constant before (see [`Model::touchdown_guard`]). It falls
/// through zero when the legs are symmetric about the ground normal with the swing foot in front.
fn leg_symmetry_guard(theta_st: f64, theta_sw: f64, slope: f64) -> f64 {
    /// Value while the swing leg is still behind: positive, so the guard stays armed.
    const BEHIND: f64 = 1.0;
    if theta_sw < theta_st {
        2.0 * slope - theta_st - theta_sw
    } else {
        BEHIND
    }
}

/// The swap of two leg angles (compass and round-foot walkers).
fn swap2() -> SMatrix<f64, 2, 2> {
    SMatrix::<f64, 2, 2>::new(0.0, 1.0, 1.0, 0.0)
}

// ---- compass ----------------------------------------------------------------------------------

/// The passive compass gait (point feet, two point-mass legs, hip mass).
#[derive(Clone, Debug, PartialEq)]
pub struct Compass {
    params: compass::Params,
    /// Parameter-only coefficients of the generated `dynamics` (computed once).
    constants: compass::Constants,
}

impl Compass {
    /// Default parameters of the issue/literature: m_h = 10, m = 5, a = b = 0.5, g = 9.81,
    /// slope 0.0525 rad.
    pub const DEFAULT: compass::Params = compass::Params {
        m_hip: 10.0,
        m_leg: 5.0,
        a: 0.5,
        b: 0.5,
        g: 9.81,
        slope: 0.0525,
    };

    /// A model with validated parameters.
    pub fn new(params: compass::Params) -> Result<Self, ParamError> {
        // Ranges from the model description (xtask/src/models.rs), generated.
        compass::validate(&params)?;
        Ok(Compass {
            constants: compass::constants(&params),
            params,
        })
    }
    /// The parameters.
    pub fn params(&self) -> &compass::Params {
        &self.params
    }
}

impl Default for Compass {
    fn default() -> Self {
        Compass {
            params: Self::DEFAULT,
            constants: compass::constants(&Self::DEFAULT),
        }
    }
}

delegate_model!(Compass, compass, 2, 4, "compass", ["theta_st", "theta_sw"],
    base: stance_foot, swing: swing_foot, radius: |_p| 0.0,
    guard: |s, q, _swing| leg_symmetry_guard(q[0], q[1], s.params.slope), relabel: swap2());

// ---- round foot -------------------------------------------------------------------------------

/// A passive walker with circular feet rolling without slip.
#[derive(Clone, Debug, PartialEq)]
pub struct RoundFoot {
    params: roundfoot::Params,
    /// Parameter-only coefficients of the generated `dynamics` (computed once).
    constants: roundfoot::Constants,
}

impl RoundFoot {
    /// Defaults: M = 1, m = 0.5, c = 0.5, I = 0.02, l = 1, r = 0.2, g = 1, slope 0.01.
    pub const DEFAULT: roundfoot::Params = roundfoot::Params {
        m_hip: 1.0,
        m_leg: 0.5,
        c: 0.5,
        inertia: 0.02,
        l: 1.0,
        radius: 0.2,
        g: 1.0,
        slope: 0.01,
    };

    /// A model with validated parameters.
    pub fn new(params: roundfoot::Params) -> Result<Self, ParamError> {
        // Ranges from the model description (xtask/src/models.rs), generated.
        roundfoot::validate(&params)?;
        Ok(RoundFoot {
            constants: roundfoot::constants(&params),
            params,
        })
    }
    /// The parameters.
    pub fn params(&self) -> &roundfoot::Params {
        &self.params
    }
}

impl Default for RoundFoot {
    fn default() -> Self {
        RoundFoot {
            params: Self::DEFAULT,
            constants: roundfoot::constants(&Self::DEFAULT),
        }
    }
}

delegate_model!(RoundFoot, roundfoot, 2, 4, "roundfoot", ["theta_st", "theta_sw"],
    base: stance_center, swing: swing_foot_bottom, radius: |p| p.radius,
    guard: |s, q, _swing| leg_symmetry_guard(q[0], q[1], s.params.slope), relabel: swap2());

// ---- three-link -------------------------------------------------------------------------------

/// The three-link walker with torso of Westervelt et al. (2007).
#[derive(Clone, Debug, PartialEq)]
pub struct ThreeLink {
    params: threelink::Params,
    /// Parameter-only coefficients of the generated `dynamics` (computed once).
    constants: threelink::Constants,
}

impl ThreeLink {
    /// Defaults: r = 1, m = 5, M_H = 15, M_T = 10, L = 0.5, g = 9.8, level ground.
    pub const DEFAULT: threelink::Params = threelink::Params {
        r: 1.0,
        m_leg: 5.0,
        m_hip: 15.0,
        m_torso: 10.0,
        l_torso: 0.5,
        g: 9.8,
        slope: 0.0,
    };

    /// A model with validated parameters.
    pub fn new(params: threelink::Params) -> Result<Self, ParamError> {
        // Ranges from the model description (xtask/src/models.rs), generated.
        threelink::validate(&params)?;
        Ok(ThreeLink {
            constants: threelink::constants(&params),
            params,
        })
    }
    /// The parameters.
    pub fn params(&self) -> &threelink::Params {
        &self.params
    }
    /// Input matrix B of the two actuators (torso–stance leg, torso–swing leg):
    /// Γ = B u, with the reaction of each torque on the torso.
    pub fn input_matrix(&self) -> SMatrix<f64, 3, 2> {
        SMatrix::<f64, 3, 2>::new(-1.0, 0.0, 0.0, -1.0, 1.0, 1.0)
    }
}

impl Default for ThreeLink {
    fn default() -> Self {
        ThreeLink {
            params: Self::DEFAULT,
            constants: threelink::constants(&Self::DEFAULT),
        }
    }
}

delegate_model!(ThreeLink, threelink, 3, 5, "threelink", ["theta1", "theta2", "theta3"],
    base: stance_foot, swing: swing_foot, radius: |_p| 0.0,
    guard: |s, q, _swing| leg_symmetry_guard(q[0], q[1], s.params.slope),
    relabel: SMatrix::<f64, 3, 3>::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0));

// ---- human six-link ---------------------------------------------------------------------------

/// The six-link human model of Martin & Gregg (2016) with rolling circular feet (docs/model.md).
#[derive(Clone, Debug, PartialEq)]
pub struct Human6 {
    params: human6::Params,
    /// Parameter-only coefficients of the generated `dynamics` (computed once).
    constants: human6::Constants,
}

impl Human6 {
    /// A model with validated parameters.
    pub fn new(params: human6::Params) -> Result<Self, ParamError> {
        // Ranges from the model description (xtask/src/models.rs), generated.
        human6::validate(&params)?;
        Ok(Human6 {
            constants: human6::constants(&params),
            params,
        })
    }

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
        let params = human6_from_anthropometry(subject.height(), subject.mass());
        Human6 {
            constants: human6::constants(&params),
            params,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &human6::Params {
        &self.params
    }

    /// The skeleton's points in the ground frame: stance foot centre, stance ankle, stance
    /// knee, hip, swing knee, swing ankle, swing foot centre (for drawings and animations).
    pub fn skeleton(&self, q: &SVector<f64, 6>) -> [Vector2<f64>; 7] {
        let p = &self.params;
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

/// S of docs/hybrid.md: q1⁺ = q1 + q2, q2⁺ = −q2, q3 ↔ q4, q5 ↔ q6.
fn human6_relabel() -> SMatrix<f64, 6, 6> {
    #[rustfmt::skip]
    let s = SMatrix::<f64, 6, 6>::from_row_slice(&[
        1.0, 1.0, 0.0, 0.0, 0.0, 0.0,
        0.0, -1.0, 0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
    ]);
    s
}

delegate_model!(Human6, human6, 6, 8, "human6", ["q1", "q2", "q3", "q4", "q5", "q6"],
    base: stance_center, swing: swing_foot_bottom, radius: |p| p.radius,
    guard: |_s, _q, swing| swing.y, relabel: human6_relabel());
