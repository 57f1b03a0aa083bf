//! Equations of motion of planar bipeds, generated from a symbolic derivation.
//!
//! Four models share one interface, [`Model`]:
//!
//! | model | coordinates | feet | source |
//! |---|---|---|---|
//! | [`Human6`] | q1…q6 (docs/model.md) | rolling circular arcs | Martin & Gregg (2016) |
//! | [`Compass`] | θ_st, θ_sw | points | Goswami et al. (1998) |
//! | [`RoundFoot`] | θ_st, θ_sw | rolling circular arcs | passive round-foot walker |
//! | [`ThreeLink`] | θ1, θ2, θ3 | points | Westervelt et al. (2007) |
//!
//! Every model is `D(q) q̈ + C(q, q̇) q̇ + G(q) = Γ` in single support, with the stance contact
//! (pinned or rolling without slip) eliminated. The functions in [`generated`] are emitted by
//! `cargo xtask codegen` from the model descriptions in `xtask/src/models.rs`; they take the
//! parameter struct, so one generated file serves every parameter set. Positions are in a
//! frame aligned with the ground (x forward, y up from the ground); a slope γ enters only as a
//! rotated gravity vector g·(sin γ, −cos γ).
//!
//! ```
//! use biped_model::{Human6, Model, Subject};
//! use nalgebra::SVector;
//!
//! let model = Human6::for_subject(Subject::Average);
//! let q = SVector::<f64, 6>::from([0.2, -0.4, 0.0, -0.3, 0.0, 0.1]);
//! let dq = SVector::<f64, 6>::from([-1.0, 2.0, 0.0, 0.5, 0.0, 0.0]);
//! let qdd = model.forward_dynamics(&q, &dq, &SVector::zeros()).expect("D is positive definite");
//! assert!(qdd.iter().all(|a| a.is_finite()));
//! ```

pub mod generated;
mod models;
mod params;
pub mod spd;

pub use models::{Compass, Human6, RoundFoot, ThreeLink};
pub use params::{ParamError, Subject};

use nalgebra::{SMatrix, SVector, Vector2};

/// The interface every planar biped model offers (`N` coordinates, `NE = N + 2` extended ones).
///
/// Angles are in radians, lengths in metres, time in seconds. The *base point* is the stance
/// foot's reference: the contact point for point feet, the centre of curvature for round feet.
pub trait Model<const N: usize, const NE: usize>: Clone + Send + Sync {
    /// Short name used on the command line (`human6`, `compass`, …).
    const NAME: &'static str;
    /// Names of the coordinates, in order.
    const COORDINATES: [&'static str; N];

    /// Mass matrix D(q).
    fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N>;
    /// Coriolis matrix C(q, q̇) (Christoffel form: Ḋ − 2C is skew-symmetric).
    fn coriolis_matrix(&self, q: &SVector<f64, N>, dq: &SVector<f64, N>) -> SMatrix<f64, N, N>;
    /// Gravity vector G(q) = ∂V/∂q.
    fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N>;
    /// D(q) and the bias C(q, q̇) q̇ + G(q), computed together: the hot path.
    fn dynamics(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SVector<f64, N>);
    /// Kinetic energy ½ q̇ᵀ D q̇.
    fn kinetic_energy(&self, q: &SVector<f64, N>, dq: &SVector<f64, N>) -> f64;
    /// Potential energy (zero at ground level in the world's vertical).
    fn potential_energy(&self, q: &SVector<f64, N>) -> f64;
    /// Total mass.
    fn total_mass(&self) -> f64;

    /// Hip position, Jacobian and J̇q̇.
    fn hip(&self, q: &SVector<f64, N>) -> Vector2<f64>;
    /// ∂(hip)/∂q.
    fn hip_jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 2, N>;
    /// J̇q̇ of the hip.
    fn hip_jdot_qdot(&self, q: &SVector<f64, N>, dq: &SVector<f64, N>) -> Vector2<f64>;
    /// Hip position, Jacobian and J̇q̇ computed together (they share their trigonometry).
    fn hip_kinematics(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> (Vector2<f64>, SMatrix<f64, 2, N>, Vector2<f64>);
    /// The stance foot's base point (position follows from q: pinned or rolling).
    fn stance_base(&self, q: &SVector<f64, N>) -> Vector2<f64>;
    /// ∂(stance base)/∂q.
    fn stance_base_jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 2, N>;
    /// The swing foot's lowest point: its y is the height above ground (the guard).
    fn swing_foot_bottom(&self, q: &SVector<f64, N>) -> Vector2<f64>;
    /// ∂(swing foot lowest point)/∂q.
    fn swing_foot_bottom_jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 2, N>;
    /// First mass moment Σ mᵢ pᵢ (total mass × centre of mass).
    fn mass_moment(&self, q: &SVector<f64, N>) -> Vector2<f64>;
    /// ∂(mass moment)/∂q.
    fn mass_moment_jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 2, N>;
    /// J̇q̇ of the mass moment.
    fn mass_moment_jdot_qdot(&self, q: &SVector<f64, N>, dq: &SVector<f64, N>) -> Vector2<f64>;

    /// Extended mass matrix D_e(q) over q_e = (q, x_b, y_b).
    fn extended_mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, NE, NE>;
    /// Jacobian E(q) of the swing foot's contact constraint over q_e (tangential, normal rows).
    fn swing_contact_jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 2, NE>;
    /// Angular momentum of the whole biped about `about`, from (q, base position, q̇_e).
    fn extended_angular_momentum(
        &self,
        q: &SVector<f64, N>,
        base: &Vector2<f64>,
        dqe: &SVector<f64, NE>,
        about: &Vector2<f64>,
    ) -> f64;

    /// The touchdown guard: falls through zero when the swing foot strikes the ground.
    ///
    /// For models with knees it is the swing foot's height. Knee-less walkers (compass,
    /// round foot, three-link) cannot clear the ground at mid-stance — their swing foot grazes
    /// it as the legs pass — so, as is conventional, their guard is the leg symmetry
    /// `2γ − θ_st − θ_sw` (zero when the legs are symmetric about the ground normal), active
    /// only once the swing leg is in front (`θ_sw < θ_st`) and positive before.
    fn touchdown_guard(&self, q: &SVector<f64, N>) -> f64;
    /// Gravitational acceleration in the ground frame, g·(sin γ, −cos γ).
    fn gravity_field(&self) -> Vector2<f64>;
    /// Radius of the circular feet (0 for point feet).
    fn foot_radius(&self) -> f64;
    /// The relabelling matrix S (swap the legs' roles at impact); S² = I.
    fn relabel_matrix(&self) -> SMatrix<f64, N, N>;

    /// q̈ = D⁻¹(Γ − C q̇ − G) for generalised forces Γ, by Cholesky ([`spd::SpdFactor`]);
    /// `None` if D is not numerically positive definite (a non-physical state).
    fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        generalized_force: &SVector<f64, N>,
    ) -> Option<SVector<f64, N>> {
        let (d, h) = self.dynamics(q, dq);
        let chol = spd::SpdFactor::new(&d)?;
        Some(chol.solve(&(generalized_force - h)))
    }

    /// Ground reaction force on the stance foot (tangential, normal) for the acceleration q̈:
    /// the rate of change of linear momentum minus gravity, `J_m q̈ + J̇_m q̇ − M g`.
    fn ground_reaction(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> Vector2<f64> {
        self.mass_moment_jacobian(q) * qdd + self.mass_moment_jdot_qdot(q, dq)
            - self.gravity_field() * self.total_mass()
    }

    /// Total mechanical energy.
    fn energy(&self, q: &SVector<f64, N>, dq: &SVector<f64, N>) -> f64 {
        self.kinetic_energy(q, dq) + self.potential_energy(q)
    }

    /// Extended velocity (q̇, ẋ_b, ẏ_b) of a single-support state: the base point moves as the
    /// stance contact constraint says (still for point feet, rolling for round feet).
    fn extended_velocity(&self, q: &SVector<f64, N>, dq: &SVector<f64, N>) -> SVector<f64, NE> {
        let vb = self.stance_base_jacobian(q) * dq;
        SVector::<f64, NE>::from_fn(|i, _| if i < N { dq[i] } else { vb[i - N] })
    }
}
