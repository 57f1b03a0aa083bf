//! The three-link walker with torso of Westervelt et al. (2007), controlled by the generic
//! [`Controller`]: an example of the controller's generality beyond the human model.
//!
//! The example is the one of Westervelt, Grizzle, Chevallereau, Choi & Morris (2007),
//! *Feedback Control of Dynamic Bipedal Robot Locomotion*, §6.6 and its accompanying MATLAB
//! code, itself taken from Grizzle, Abba & Plestan (2001), *Asymptotically stable walking for
//! biped robots*, IEEE TAC 46(1). The plant is [`ThreeLink::default()`] (r = 1, m = 5, M_H = 15,
//! M_T = 10, L = 0.5, g = 9.8, level ground): absolute angles θ1 (stance leg), θ2 (swing leg),
//! θ3 (torso), from the world vertical, clockwise positive. The outputs are
//!
//! ```text
//! y1 = θ3 − (a01 + a11 θ1 + a21 θ1² + a31 θ1³)
//! y2 = θ2 + θ1 − (a02 + a12 θ1 + a22 θ1² + a32 θ1³)(θ1 − θ1d)(θ1 + θ1d)
//! ```
//!
//! with θ1d = π/8 and the coefficients [`COEFFICIENTS`]; the impact happens when θ1 increases
//! through θ1d, and the outputs are driven to zero by the Bhat & Bernstein (2000) finite-time
//! feedback (*Finite-time stability of continuous autonomous systems*, SIAM J. Control Optim.
//! 38(3)) with ε = 0.1, α = 0.9 ([`Feedback::FiniteTime`], Westervelt et al. 2007 §6.4).
//!
//! Everything is expressed with the generic machinery, which is the point of the example:
//!
//! * `H0 = [[0, 0, 1], [1, 1, 0]]` picks the controlled quantities θ3 and θ1 + θ2, `B` is
//!   [`ThreeLink::input_matrix`] and the annihilator `(1, 1, 1)` spans its left null space
//!   (both torques react on the torso, so they cancel in the sum of the three equations: the
//!   angular momentum about the stance foot is unactuated) — see [`actuators`];
//! * the phase variable is [`PhaseVariable::Linear`] with c = (1, 0, 0), θ⁺ = −θ1d, θ⁻ = θ1d, so
//!   s = (θ1 + θ1d)/(2θ1d) runs from 0 to 1 over a step (after impact the legs swap and
//!   θ1⁺ = θ2⁻ = −θ1d) — see [`phase`]. c = (1, 0, 0) rather than (−1, 0, 0) because the stance
//!   leg rotates forward (θ1 increases) during a step, and the controller's s must increase;
//! * the polynomials become a [`CommandedMotion`] in s, [`ThreeLinkMotion`], by the change of
//!   variable θ1 = θ⁺ + s(θ⁻ − θ⁺), so that `H0 q − h(s)` is exactly (y1, y2).
//!
//! # The switching surface: the one departure from the library, confined to this example
//!
//! The model's [`Model::touchdown_guard`] for knee-less walkers is
//! the leg symmetry `−(θ1 + θ2)`, armed once the swing leg is in front (θ2 < θ1), falling through
//! zero. On y2 = 0 its zero set is indeed θ1 = ±θ1d, but with the book's coefficients the
//! polynomial `a02 + … + a32 θ1³` is negative on the whole step (−2.27 at θ1 = 0, −0.40 at
//! θ1 = θ1d), so `θ1 + θ2 > 0` for −θ1d < θ1 < θ1d: the guard is *negative* whenever it is armed
//! and reaches zero from below at θ1 = θ1d, which a falling-crossing detector does not see (it
//! fires instead at the jump from "behind" to "in front", where the two legs coincide). In other
//! words the book's swing foot is slightly below the ground over the second half of the step —
//! the book's model ignores swing-foot/ground contact and switches on θ1 = θ1d (its event
//! `th1d − x(1)`, decreasing). [`SwitchingAngleThreeLink`] therefore wraps the model and
//! replaces only the guard by `θ1d − θ1`; on the orbit (y2 = 0 at impact) the legs are then
//! symmetric at impact, exactly where the model's guard has its zero.
//!
//! The book's example does not consider friction or unilateral contact, but no relaxation of
//! the library's physical checks is needed: [`step_options`] keeps the checks of the stance
//! ground reaction and of the impact (μ = 0.8), and they pass along the transient and on the
//! orbit.
//!
//! # Eigenvalues
//!
//! The finite-time feedback uses |x|^α with α < 1, so the closed-loop vector field is not
//! Lipschitz at y = 0 and the Poincaré map need not be smooth there. On this orbit the
//! post-impact state is off the constraint surface (the impact does not preserve y1 = 0:
//! y1⁺ ≈ −0.042 rad) and the outputs reach zero, to integrator tolerance, about 0.81 s into the
//! 1.12 s step; every nearby trajectory therefore ends the step on the zero dynamics, and the
//! full-order map is effectively one-dimensional: its Jacobian has rank one. One eigenvalue is
//! the restricted (zero-dynamics) Poincaré map's multiplier, the other five are ≈ 0 up to
//! finite-difference noise (≤ 1e-6). The central differences of [`find_periodic_orbit`] with its
//! default `fd_step` = 1e-6 are then adequate — the perturbed trajectories settle like the
//! nominal one — and the Newton refinement converges, so the eigenvalues reported are those of
//! its Jacobian at the fixed point (no fallback was needed). The tests check the dominant one
//! against the contraction ratio of the simulated transient.
//!
//! # What this gives (recorded by the tests, not asserted)
//!
//! From the book's initial condition the walk converges to a period-one gait with θ̇1⁻ ≈ 1.5499
//! rad/s (the book's θ̇1⁻ = 1.55 is within 1e-4 of it), step period ≈ 1.1216 s, step length
//! 2 r sin θ1d ≈ 0.765 m, speed ≈ 0.682 m/s, and multiplier ≈ 0.577. The stance foot stays loaded
//! and inside the μ = 0.8 friction cone, and the impact impulse ratio is ≈ 0.60.

use crate::hzd::controller::{Actuators, Controller, Feedback};
use crate::hzd::motion::CommandedMotion;
use crate::hzd::phase::{Phase, PhaseVariable};
use biped_hybrid::periodic::{Eigenvalue, PeriodicError, PeriodicOptions, find_periodic_orbit};
use biped_hybrid::{ImpactError, impact};
use biped_hybrid::{StepFailure, StepOptions, join, split, step};
use biped_model::{Model, ThreeLink};
use nalgebra::{SMatrix, SVector, Vector2};

/// θ1d = π/8: the stance-leg angle at impact (Westervelt et al. 2007, `th1d`).
pub const THETA1_D: f64 = std::f64::consts::FRAC_PI_8;

/// (a01, a11, a21, a31, a02, a12, a22, a32) of the outputs (Grizzle et al. 2001; Westervelt et
/// al. 2007, `walker_main`).
pub const COEFFICIENTS: [f64; 8] = [0.512, 0.073, 0.035, -0.819, -2.27, 3.26, 3.11, 1.89];

/// θ̇1⁻ of the initial condition on the zero dynamics (Westervelt et al. 2007, `omega_1`).
pub const OMEGA1_MINUS: f64 = 1.55;

/// ε of the finite-time feedback \[s\] (Westervelt et al. 2007, `epsilon`).
pub const EPSILON: f64 = 0.1;

/// α of the finite-time feedback (Westervelt et al. 2007, `alpha`).
pub const ALPHA: f64 = 0.9;

/// The feedback of the example: Bhat & Bernstein (2000) with ε = 0.1, α = 0.9.
pub const FEEDBACK: Feedback = Feedback::FiniteTime {
    epsilon: EPSILON,
    alpha: ALPHA,
};

/// Steps simulated from the initial condition before the Newton refinement, by default.
///
/// The transient contracts by ≈ 0.58 per step, so 20 steps bring the change between successive
/// post-impact states to ≈ 1e-9 from the book's initial condition: well inside Newton's basin,
/// yet not below its 1e-10 tolerance, so that [`find_periodic_orbit`] still does the final
/// refinement (with 30 steps the transient alone converges to ≈ 1e-11).
pub const DEFAULT_STEPS: usize = 20;

/// `H0`, `B` and the annihilator of the three-link walker.
///
/// `H0 q = (θ3, θ1 + θ2)`: the torso angle and the leg "scissor" sum, which vanishes when the
/// legs are symmetric about the vertical (the two quantities the book's outputs regulate).
/// `B` is [`ThreeLink::input_matrix`]; the annihilator is `(1, 1, 1)`.
pub fn actuators(model: &ThreeLink) -> Actuators<3, 2, 2> {
    #[rustfmt::skip]
    let h0 = SMatrix::<f64, 2, 3>::new(
        0.0, 0.0, 1.0,
        1.0, 1.0, 0.0,
    );
    Actuators::new(
        h0,
        model.input_matrix(),
        SMatrix::<f64, 1, 3>::new(1.0, 1.0, 1.0),
    )
}

/// The phase variable θ = θ1 (c = (1, 0, 0)) with θ⁺ = −θ1d, θ⁻ = θ1d.
pub fn phase(theta1_d: f64) -> Phase<3> {
    Phase {
        variable: PhaseVariable::Linear(SVector::<f64, 3>::new(1.0, 0.0, 0.0)),
        theta_plus: -theta1_d,
        theta_minus: theta1_d,
    }
}

/// The book's outputs as a commanded motion in s:
/// `h(s) = (p1(θ1), p2(θ1)(θ1 − θ1d)(θ1 + θ1d))`, θ1 = θ⁺ + s(θ⁻ − θ⁺), with
/// `p1 = a01 + a11 θ1 + a21 θ1² + a31 θ1³` and `p2 = a02 + a12 θ1 + a22 θ1² + a32 θ1³`.
///
/// Outside \[0, 1\] the same polynomials are evaluated (the transient may overshoot θ1d before
/// the impact is detected, and the impact is on θ1, not on s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThreeLinkMotion {
    /// (a01, a11, a21, a31, a02, a12, a22, a32).
    pub a: [f64; 8],
    /// θ1d, the stance-leg angle at impact.
    pub theta1_d: f64,
    /// θ⁺ of the phase (θ1 at s = 0).
    pub theta_plus: f64,
    /// θ⁻ of the phase (θ1 at s = 1).
    pub theta_minus: f64,
}

impl Default for ThreeLinkMotion {
    /// The book's example: [`COEFFICIENTS`], θ1d = π/8, θ⁺ = −θ1d, θ⁻ = θ1d.
    fn default() -> Self {
        ThreeLinkMotion::new(COEFFICIENTS, THETA1_D)
    }
}

impl ThreeLinkMotion {
    /// The motion for coefficients `a` and switching angle θ1d, on the phase of [`phase`].
    pub fn new(a: [f64; 8], theta1_d: f64) -> Self {
        ThreeLinkMotion {
            a,
            theta1_d,
            theta_plus: -theta1_d,
            theta_minus: theta1_d,
        }
    }

    /// θ1 at phase s.
    pub fn theta1(&self, s: f64) -> f64 {
        self.theta_plus + s * (self.theta_minus - self.theta_plus)
    }

    /// (h, dh/dθ1, d²h/dθ1²) as functions of θ1.
    pub fn eval_theta1(&self, th: f64) -> (SVector<f64, 2>, SVector<f64, 2>, SVector<f64, 2>) {
        let a = &self.a;
        let cubic = |c: &[f64]| {
            (
                c[0] + th * (c[1] + th * (c[2] + th * c[3])),
                c[1] + th * (2.0 * c[2] + th * 3.0 * c[3]),
                2.0 * c[2] + 6.0 * c[3] * th,
            )
        };
        let (p1, dp1, ddp1) = cubic(&a[0..4]);
        let (p2, dp2, ddp2) = cubic(&a[4..8]);
        // w = (θ1 − θ1d)(θ1 + θ1d) = θ1² − θ1d².
        let w = th * th - self.theta1_d * self.theta1_d;
        let dw = 2.0 * th;
        let ddw = 2.0;
        (
            SVector::<f64, 2>::new(p1, p2 * w),
            SVector::<f64, 2>::new(dp1, dp2 * w + p2 * dw),
            SVector::<f64, 2>::new(ddp1, ddp2 * w + 2.0 * dp2 * dw + p2 * ddw),
        )
    }
}

impl CommandedMotion<2> for ThreeLinkMotion {
    /// Chain rule with dθ1/ds = θ⁻ − θ⁺ (constant).
    fn eval(&self, s: f64) -> (SVector<f64, 2>, SVector<f64, 2>, SVector<f64, 2>) {
        let k = self.theta_minus - self.theta_plus;
        let (h, dh, ddh) = self.eval_theta1(self.theta1(s));
        (h, dh * k, ddh * (k * k))
    }
}

/// [`ThreeLink`] with the book's switching surface: the touchdown guard is `θ1d − θ1` (falling
/// when θ1 increases through θ1d) instead of the leg symmetry `−(θ1 + θ2)`. Everything else is
/// the wrapped model's. See the module documentation for why.
#[derive(Clone, Debug, PartialEq)]
pub struct SwitchingAngleThreeLink {
    /// The plant.
    pub model: ThreeLink,
    /// θ1d.
    pub theta1_d: f64,
}

impl Default for SwitchingAngleThreeLink {
    fn default() -> Self {
        SwitchingAngleThreeLink {
            model: ThreeLink::default(),
            theta1_d: THETA1_D,
        }
    }
}

impl Model<3, 5> for SwitchingAngleThreeLink {
    const NAME: &'static str = "threelink-switching-angle";
    const COORDINATES: [&'static str; 3] = <ThreeLink as Model<3, 5>>::COORDINATES;

    fn mass_matrix(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 3, 3> {
        self.model.mass_matrix(q)
    }
    fn coriolis_matrix(&self, q: &SVector<f64, 3>, dq: &SVector<f64, 3>) -> SMatrix<f64, 3, 3> {
        self.model.coriolis_matrix(q, dq)
    }
    fn gravity(&self, q: &SVector<f64, 3>) -> SVector<f64, 3> {
        self.model.gravity(q)
    }
    #[inline]
    fn dynamics(
        &self,
        q: &SVector<f64, 3>,
        dq: &SVector<f64, 3>,
    ) -> (SMatrix<f64, 3, 3>, SVector<f64, 3>) {
        self.model.dynamics(q, dq)
    }
    fn kinetic_energy(&self, q: &SVector<f64, 3>, dq: &SVector<f64, 3>) -> f64 {
        self.model.kinetic_energy(q, dq)
    }
    fn potential_energy(&self, q: &SVector<f64, 3>) -> f64 {
        self.model.potential_energy(q)
    }
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }
    fn hip(&self, q: &SVector<f64, 3>) -> Vector2<f64> {
        self.model.hip(q)
    }
    fn hip_jacobian(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 2, 3> {
        self.model.hip_jacobian(q)
    }
    fn hip_jdot_qdot(&self, q: &SVector<f64, 3>, dq: &SVector<f64, 3>) -> Vector2<f64> {
        self.model.hip_jdot_qdot(q, dq)
    }
    fn hip_kinematics(
        &self,
        q: &SVector<f64, 3>,
        dq: &SVector<f64, 3>,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 3>, Vector2<f64>) {
        self.model.hip_kinematics(q, dq)
    }
    fn stance_base(&self, q: &SVector<f64, 3>) -> Vector2<f64> {
        self.model.stance_base(q)
    }
    fn stance_base_jacobian(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 2, 3> {
        self.model.stance_base_jacobian(q)
    }
    fn swing_foot_bottom(&self, q: &SVector<f64, 3>) -> Vector2<f64> {
        self.model.swing_foot_bottom(q)
    }
    fn swing_foot_bottom_jacobian(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 2, 3> {
        self.model.swing_foot_bottom_jacobian(q)
    }
    fn swing_rolling_constraint(&self, q: &SVector<f64, 3>) -> Vector2<f64> {
        self.model.swing_rolling_constraint(q)
    }
    fn swing_rolling_jacobian(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 2, 3> {
        self.model.swing_rolling_jacobian(q)
    }
    fn swing_rolling_jdot_qdot(&self, q: &SVector<f64, 3>, dq: &SVector<f64, 3>) -> Vector2<f64> {
        self.model.swing_rolling_jdot_qdot(q, dq)
    }
    fn swing_rolling_kinematics(
        &self,
        q: &SVector<f64, 3>,
        dq: &SVector<f64, 3>,
    ) -> (Vector2<f64>, SMatrix<f64, 2, 3>, Vector2<f64>) {
        self.model.swing_rolling_kinematics(q, dq)
    }
    fn mass_moment(&self, q: &SVector<f64, 3>) -> Vector2<f64> {
        self.model.mass_moment(q)
    }
    fn mass_moment_jacobian(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 2, 3> {
        self.model.mass_moment_jacobian(q)
    }
    fn mass_moment_jdot_qdot(&self, q: &SVector<f64, 3>, dq: &SVector<f64, 3>) -> Vector2<f64> {
        self.model.mass_moment_jdot_qdot(q, dq)
    }
    fn extended_mass_matrix(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 5, 5> {
        self.model.extended_mass_matrix(q)
    }
    fn swing_contact_jacobian(&self, q: &SVector<f64, 3>) -> SMatrix<f64, 2, 5> {
        self.model.swing_contact_jacobian(q)
    }
    fn extended_angular_momentum(
        &self,
        q: &SVector<f64, 3>,
        base: &Vector2<f64>,
        dqe: &SVector<f64, 5>,
        about: &Vector2<f64>,
    ) -> f64 {
        self.model.extended_angular_momentum(q, base, dqe, about)
    }
    /// `θ1d − θ1`: positive after impact (θ1 = −θ1d), falling through zero at θ1 = θ1d.
    fn touchdown_guard(&self, q: &SVector<f64, 3>) -> f64 {
        self.theta1_d - q[0]
    }
    fn gravity_field(&self) -> Vector2<f64> {
        self.model.gravity_field()
    }
    fn foot_radius(&self) -> f64 {
        self.model.foot_radius()
    }
    fn relabel_matrix(&self) -> SMatrix<f64, 3, 3> {
        self.model.relabel_matrix()
    }
}

/// The closed loop of the example on `model`: [`ThreeLinkMotion::default`], [`phase`],
/// [`actuators`] and [`FEEDBACK`].
pub fn controller<'a, M: Model<3, 5>>(
    model: &'a M,
    plant: &ThreeLink,
) -> Controller<'a, M, ThreeLinkMotion, 3, 5, 2, 2> {
    Controller::new(
        model,
        ThreeLinkMotion::default(),
        phase(THETA1_D),
        actuators(plant),
        FEEDBACK,
    )
}

/// The state on the zero dynamics (y = 0, ẏ = 0) at stance angle θ1 with stance velocity θ̇1:
/// `θ3 = h1`, `θ2 = h2 − θ1`, `θ̇3 = h1′ ṡ`, `θ̇2 = h2′ ṡ − θ̇1` with `ṡ = θ̇1/(θ⁻ − θ⁺)`
/// (Westervelt et al. 2007, `sigma_three_link` at θ1 = θ1d).
pub fn zero_dynamics_state(
    motion: &ThreeLinkMotion,
    theta1: f64,
    dtheta1: f64,
) -> (SVector<f64, 3>, SVector<f64, 3>) {
    let k = 1.0 / (motion.theta_minus - motion.theta_plus);
    let s = (theta1 - motion.theta_plus) * k;
    let ds = dtheta1 * k;
    let (h, dh, _) = motion.eval(s);
    let q = SVector::<f64, 3>::new(theta1, h[1] - theta1, h[0]);
    let dq = SVector::<f64, 3>::new(dtheta1, dh[1] * ds - dtheta1, dh[0] * ds);
    (q, dq)
}

/// The book's initial condition: the pre-impact state on the zero dynamics with θ1⁻ = θ1d and
/// θ̇1⁻ = [`OMEGA1_MINUS`] (so θ2⁻ = −θ1d).
pub fn initial_pre_impact() -> (SVector<f64, 3>, SVector<f64, 3>) {
    zero_dynamics_state(&ThreeLinkMotion::default(), THETA1_D, OMEGA1_MINUS)
}

/// Step options of the example: the library's defaults with tight integrator tolerances (those
/// of [`PeriodicOptions::default`], rtol = atol = 1e-12, so that the Newton refinement and the
/// finite-difference Jacobian see a clean map).
///
/// The ground-reaction and impact checks (μ = 0.8) are kept on — no relaxation is needed: along
/// the transient and on the orbit the stance foot stays loaded and inside the friction cone, the
/// impact impulse ratio is ≈ 0.60 and the old stance foot lifts off, although Westervelt et al.
/// do not consider friction. (Set `check_ground_reaction` / `check_impact` to `false` to
/// reproduce the book's frictionless setting for other coefficients.) The one departure from the
/// library's model is the switching surface, [`SwitchingAngleThreeLink`].
pub fn step_options() -> StepOptions {
    PeriodicOptions::default().step
}

/// A state (q, q̇) as plain arrays.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct State {
    /// Coordinates (θ1, θ2, θ3) \[rad\].
    pub q: [f64; 3],
    /// Velocities \[rad/s\].
    pub dq: [f64; 3],
}

impl State {
    fn new(q: &SVector<f64, 3>, dq: &SVector<f64, 3>) -> Self {
        State {
            q: [q[0], q[1], q[2]],
            dq: [dq[0], dq[1], dq[2]],
        }
    }
    /// q as a vector.
    pub fn q_vector(&self) -> SVector<f64, 3> {
        SVector::<f64, 3>::from(self.q)
    }
    /// q̇ as a vector.
    pub fn dq_vector(&self) -> SVector<f64, 3> {
        SVector::<f64, 3>::from(self.dq)
    }
}

/// One step of the transient from the book's initial condition.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TransientStep {
    /// Duration of the step \[s\].
    pub duration: f64,
    /// θ̇1 just before its impact \[rad/s\].
    pub omega1_minus: f64,
    /// ‖x⁺ₖ₊₁ − x⁺ₖ‖∞ between this step's post-impact state and the previous one.
    pub post_impact_change: f64,
}

/// The period-one orbit of the example.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ThreeLinkResult {
    /// The state just before impact.
    pub pre_impact: State,
    /// The state just after impact (relabelled): the fixed point of the Poincaré map.
    pub post_impact: State,
    /// Duration of a step \[s\].
    pub step_period: f64,
    /// Step length \[m\].
    pub step_length: f64,
    /// Progression per step over its duration \[m/s\] ([`biped_hybrid::Step::advance`]).
    pub speed: f64,
    /// Eigenvalues of the full-order (6 × 6) Poincaré map's Jacobian, largest modulus first.
    pub eigenvalues: Vec<Eigenvalue>,
    /// ‖P(x*) − x*‖∞ at the returned fixed point.
    pub residual: f64,
    /// Newton iterations used (0 when the transient had already converged).
    pub newton_iterations: usize,
    /// The simulated steps before refinement.
    pub transient: Vec<TransientStep>,
    /// Impact impulse (tangential, normal) on the orbit \[N·s\].
    pub impact_impulse: [f64; 2],
}

impl ThreeLinkResult {
    /// Largest eigenvalue modulus.
    pub fn spectral_radius(&self) -> f64 {
        self.eigenvalues
            .first()
            .map_or(f64::NAN, Eigenvalue::modulus)
    }
}

/// Why the example did not produce an orbit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ThreeLinkError {
    /// The initial impact failed.
    #[error("initial impact: {0}")]
    Impact(#[from] ImpactError),
    /// A step of the transient failed.
    #[error("transient step {step}: {failure}")]
    Step {
        /// Index of the step (0-based).
        step: usize,
        /// How it failed.
        failure: StepFailure,
    },
    /// The Newton refinement of the periodic orbit failed.
    #[error("periodic orbit: {0}")]
    Periodic(#[from] PeriodicError),
    /// No steps were requested.
    #[error("at least one transient step is needed")]
    NoSteps,
}

/// Simulate `steps` steps from the book's initial condition ([`initial_pre_impact`] through the
/// impact map), then refine the period-one orbit with [`find_periodic_orbit`] (state dimension
/// D = 6) from the last post-impact state and report it.
///
/// The plant is [`SwitchingAngleThreeLink::default`], the controller [`controller`], the steps
/// use [`step_options`]. Fails with a typed [`ThreeLinkError`] if a step of the transient or
/// the refinement fails.
pub fn run(steps: usize) -> Result<ThreeLinkResult, ThreeLinkError> {
    run_from(OMEGA1_MINUS, steps)
}

/// [`run`] from the pre-impact state on the zero dynamics with θ1⁻ = θ1d and θ̇1⁻ =
/// `omega1_minus` (the book's initial condition for [`OMEGA1_MINUS`]).
pub fn run_from(omega1_minus: f64, steps: usize) -> Result<ThreeLinkResult, ThreeLinkError> {
    if steps == 0 {
        return Err(ThreeLinkError::NoSteps);
    }
    let walker = SwitchingAngleThreeLink::default();
    let mut ctrl = controller(&walker, &walker.model);
    let opts = step_options();

    let (q0, dq0) = zero_dynamics_state(&ThreeLinkMotion::default(), THETA1_D, omega1_minus);
    let first = impact(&walker, &q0, &dq0)?;
    let mut x: SVector<f64, 6> = join::<3, 6>(&first.q_plus, &first.dq_plus);
    let mut transient = Vec::new();
    for k in 0..steps {
        let (q, dq) = split::<3, 6>(&x);
        let s = step::<_, _, 3, 5, 6>(&walker, &mut ctrl, &q, &dq, &opts)
            .map_err(|failure| ThreeLinkError::Step { step: k, failure })?;
        let next = join::<3, 6>(&s.impact.q_plus, &s.impact.dq_plus);
        transient.push(TransientStep {
            duration: s.duration,
            omega1_minus: s.dq_minus[0],
            post_impact_change: (next - x).amax(),
        });
        x = next;
    }
    let (q, dq) = split::<3, 6>(&x);

    let popts = PeriodicOptions {
        step: opts,
        ..PeriodicOptions::default()
    };
    let orbit = find_periodic_orbit::<_, _, 3, 5, 6>(&walker, &mut ctrl, &q, &dq, &popts)?;
    Ok(ThreeLinkResult {
        pre_impact: State::new(&orbit.step.q_minus, &orbit.step.dq_minus),
        post_impact: State::new(&orbit.q, &orbit.dq),
        step_period: orbit.step_period(),
        step_length: orbit.step_length(),
        speed: orbit.speed(),
        eigenvalues: orbit.eigenvalues.clone(),
        residual: orbit.residual,
        newton_iterations: orbit.iterations,
        transient,
        impact_impulse: [orbit.step.impact.impulse.x, orbit.step.impact.impulse.y],
    })
}
