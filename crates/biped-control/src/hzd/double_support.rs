//! The controller of a finite double support (docs/control.md, "Double support").
//!
//! With both feet rolling the closed chain has N − 2 degrees of freedom and N − 1 actuators: it
//! is fully actuated, with one input to spare. Its outputs are one velocity output, the hip's
//! forward velocity against a commanded profile, `y₁ = ẋ_H − v_d(σ)` (relative degree 1), and
//! N − 3 joint-angle outputs against Bézier curves, `y₂ = H q − h(σ)` (relative degree 2), on
//! the phase σ = (x_H − θ₀)/(θ₁ − θ₀) that runs from the heel strike (θ₀) to the nominal
//! lift-off (θ₁), the same hip progression as single support's phase.
//!
//! **q̈ from the outputs.** The commanded `ẏ₁ = −k_v y₁` and `ÿ₂ = −K_P y₂ − K_D ẏ₂`, with the
//! trailing foot's rolling `J q̈ = −J̇ q̇`, are N linear equations in q̈: the closed loop's
//! acceleration needs no mass matrix.
//!
//! **The spare input** is fixed by a written rule on the contact forces: the horizontal force
//! is shared between the feet in proportion to their normal forces, `λ_t N = λ_n F_t` (λ the
//! trailing foot's force, F the total). Both feet then use the same fraction of friction,
//! `|F_t|/N`, the smallest largest fraction any split can give, and the trailing foot's
//! tangential force falls to zero with its normal force at lift-off. The null space of the
//! torques only moves an internal horizontal squeeze between the feet (the vertical split
//! follows from the motion), so this rule is the whole choice. With the total force known
//! from q̈, the unactuated row of `D q̈ + C q̇ + G = B u + Jᵀλ` and the rule give λ (2×2), and
//! the actuated rows give u.

use crate::hzd::bezier::Bezier;
use biped_hybrid::{ClosedLoop, ConstrainedLoop};
use biped_model::{JointTrig, Model};
use nalgebra::{SMatrix, SVector, Vector2};

/// The commanded motion of a double support: joint curves and the hip-velocity profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleSupportMotion<const NP: usize, const K: usize> {
    /// The joint-angle outputs' curves h(σ), designed on σ ∈ \[0, 1\] and evaluated as
    /// polynomials outside it: lift-off is where the trailing force vanishes, which may be a
    /// little past σ = 1, and the polynomial keeps the commanded acceleration continuous there
    /// (single support's constant-velocity extension would make it jump, and the contact forces
    /// with it).
    pub curves: Bezier<NP, K>,
    /// Which coordinates the joint outputs are (indices into q).
    pub joints: [usize; NP],
    /// Hip progression at the heel strike θ₀ (σ = 0) \[m\].
    pub theta_start: f64,
    /// Hip progression at the nominal lift-off θ₁ (σ = 1) \[m\].
    pub theta_end: f64,
    /// The hip's commanded forward velocity at σ = 0 and σ = 1 \[m/s\], linear in σ between
    /// (and held constant outside \[0, 1\]'s ends by the same line).
    pub speed: [f64; 2],
}

impl<const NP: usize, const K: usize> DoubleSupportMotion<NP, K> {
    /// σ at hip progression θ.
    pub fn sigma(&self, theta: f64) -> f64 {
        (theta - self.theta_start) / (self.theta_end - self.theta_start)
    }

    /// v_d(σ) and dv_d/dσ.
    pub fn commanded_speed(&self, sigma: f64) -> (f64, f64) {
        let slope = self.speed[1] - self.speed[0];
        (self.speed[0] + slope * sigma, slope)
    }
}

/// Terms added to the double support's joint curves, h(σ) + t(σ): a step's variability
/// (docs/double-support.md, "Variability"). (value, d/dσ, d²/dσ²) at σ.
pub trait CurveTerms<const NP: usize> {
    /// t(σ), t′(σ), t″(σ).
    fn eval(&self, sigma: f64) -> (SVector<f64, NP>, SVector<f64, NP>, SVector<f64, NP>);
}

/// No terms: the designed curves alone.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoTerms;

impl<const NP: usize> CurveTerms<NP> for NoTerms {
    fn eval(&self, _sigma: f64) -> (SVector<f64, NP>, SVector<f64, NP>, SVector<f64, NP>) {
        (SVector::zeros(), SVector::zeros(), SVector::zeros())
    }
}

/// Gains of the double-support outputs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DoubleSupportGains {
    /// ε of the joint outputs' PD law, K_P = 1/ε², K_D = 2/ε \[s\] (single support's default).
    pub epsilon: f64,
    /// The hip-velocity output's gain k_v \[1/s\]: a speed error decays as exp(−k_v t).
    pub speed_gain: f64,
}

/// The default hip-velocity gain k_v \[1/s\] (docs/control.md, "Double support"): a speed error
/// left at heel strike is reduced to about exp(−k_v T_DS) ≈ 0.3 over an adult double support
/// of 0.12 s.
pub const DEFAULT_SPEED_GAIN: f64 = 10.0;

/// The default ε of the double support's joint outputs \[s\] (docs/control.md, "Double
/// support"): of single support's 0.1 s and half of it, the larger at which every subject's
/// two-domain orbit is stable. At 0.1 s two of the three gaits designed with margins (leading
/// force 0.45 BW, descent 0.5; docs/double-support.md) had full-model eigenvalues above 1
/// (0.98, 1.40); at 0.05 s every design of the robustness grid has 0.12–0.28. (0.07 s was
/// walked, not confirmed.)
pub const DEFAULT_DOUBLE_SUPPORT_EPSILON: f64 = 0.05;

impl Default for DoubleSupportGains {
    fn default() -> Self {
        DoubleSupportGains {
            epsilon: DEFAULT_DOUBLE_SUPPORT_EPSILON,
            speed_gain: DEFAULT_SPEED_GAIN,
        }
    }
}

/// Smallest relative pivot of the output equations' solve: below it the outputs and the
/// constraint do not determine q̈ (the controller's [`crate::hzd::controller::SINGULAR_PIVOT`]).
const OUTPUT_PIVOT: f64 = crate::hzd::controller::SINGULAR_PIVOT;

/// Why the double-support controller could not act at a state.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DoubleSupportError {
    /// The outputs and the constraint do not determine q̈ (a closed-chain singularity).
    #[error("double-support outputs singular at sigma = {sigma}")]
    SingularOutputs {
        /// Phase σ.
        sigma: f64,
    },
    /// The contact forces are not determined by the rule (a degenerate contact geometry or no
    /// normal force at all).
    #[error("double-support contact forces undetermined at sigma = {sigma}")]
    SingularForces {
        /// Phase σ.
        sigma: f64,
    },
}

/// The controlled double support at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleSupportState<const N: usize, const NU: usize> {
    /// σ.
    pub sigma: f64,
    /// q̈.
    pub qdd: SVector<f64, N>,
    /// Joint torques u = (Γ₂ … Γ_N).
    pub u: SVector<f64, NU>,
    /// The ground's force on the trailing foot (tangential, normal) \[N\].
    pub trailing_force: Vector2<f64>,
    /// The total ground force (tangential, normal) \[N\].
    pub total_force: Vector2<f64>,
}

/// The double-support controller of model `M` (coordinates q1 … qN, actuators on q2 … qN),
/// its joint curves plus terms `T` ([`NoTerms`]: the designed curves alone).
#[derive(Clone, Debug)]
pub struct DoubleSupportController<'m, M, const NP: usize, const K: usize, T = NoTerms> {
    model: &'m M,
    /// The commanded motion.
    pub motion: DoubleSupportMotion<NP, K>,
    /// Its gains.
    pub gains: DoubleSupportGains,
    /// Terms added to the joint curves.
    pub terms: T,
}

impl<'m, M, const NP: usize, const K: usize> DoubleSupportController<'m, M, NP, K> {
    /// The controller.
    pub fn new(
        model: &'m M,
        motion: DoubleSupportMotion<NP, K>,
        gains: DoubleSupportGains,
    ) -> Self {
        DoubleSupportController {
            model,
            motion,
            gains,
            terms: NoTerms,
        }
    }
}

impl<'m, M, const NP: usize, const K: usize, T: CurveTerms<NP>>
    DoubleSupportController<'m, M, NP, K, T>
{
    /// The same controller with `terms` added to its joint curves.
    pub fn with_terms<U: CurveTerms<NP>>(
        self,
        terms: U,
    ) -> DoubleSupportController<'m, M, NP, K, U> {
        DoubleSupportController {
            model: self.model,
            motion: self.motion,
            gains: self.gains,
            terms,
        }
    }

    /// The model.
    pub fn model(&self) -> &'m M {
        self.model
    }

    /// The commanded joint angles h(σ) + t(σ) and their first two σ-derivatives.
    pub fn commanded(&self, sigma: f64) -> (SVector<f64, NP>, SVector<f64, NP>, SVector<f64, NP>) {
        let (h, dh, ddh) = self.motion.curves.eval_polynomial(sigma);
        let (t, dt, ddt) = self.terms.eval(sigma);
        (h + t, dh + dt, ddh + ddt)
    }

    /// The outputs (y₁, y₂) and ẏ₂ at (q, q̇), for tests and records.
    pub fn outputs<const N: usize, const NE: usize>(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> (f64, SVector<f64, NP>, SVector<f64, NP>)
    where
        M: Model<N, NE>,
    {
        let (hip, jh, _) = self.model.hip_kinematics(q, dq);
        let theta_dot = (jh * dq).x;
        let sigma = self.motion.sigma(hip.x);
        let sigma_dot = theta_dot / (self.motion.theta_end - self.motion.theta_start);
        let (h, dh, _) = self.commanded(sigma);
        let hq = SVector::<f64, NP>::from_fn(|i, _| q[self.motion.joints[i]]);
        let hdq = SVector::<f64, NP>::from_fn(|i, _| dq[self.motion.joints[i]]);
        let (v, _) = self.motion.commanded_speed(sigma);
        (theta_dot - v, hq - h, hdq - dh * sigma_dot)
    }

    /// q̈, the torques and the contact forces at (q, q̇). `NU` = N − 1 actuators.
    pub fn evaluate<const N: usize, const NE: usize, const NU: usize>(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<DoubleSupportState<N, NU>, DoubleSupportError>
    where
        M: Model<N, NE>,
    {
        const { assert!(NU + 1 == N, "actuators on q2 … qN") };
        let t = self.model.joint_trig(q);
        let (sigma, qdd) = self.acceleration_with::<N, NE>(&t, q, dq)?;
        let (d, bias) = self.model.dynamics_with(&t, q, dq);
        let gamma = d * qdd + bias;
        let j = self.model.swing_rolling_jacobian_with(&t, q);
        let total = self.model.ground_reaction_with(&t, q, dq, &qdd);
        let lambda = shared_friction(&j, gamma[0], &total, sigma)?;
        let generalised = gamma - j.transpose() * lambda;
        let u = SVector::<f64, NU>::from_fn(|i, _| generalised[i + 1]);
        Ok(DoubleSupportState {
            sigma,
            qdd,
            u,
            trailing_force: lambda,
            total_force: total,
        })
    }

    /// The trailing foot's force for the acceleration q̈ at (q, q̇): from the dynamics'
    /// unactuated row alone (no mass matrix).
    pub fn trailing_force_at<const N: usize, const NE: usize>(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> Result<Vector2<f64>, DoubleSupportError>
    where
        M: Model<N, NE>,
    {
        // Three model functions at one state: one set of sines and cosines.
        let t = self.model.joint_trig(q);
        let row = self.model.unactuated_row_and_hip_with(&t, q, dq);
        let gamma0 = (row.mass_row * qdd)[0] + row.bias;
        let j = self.model.swing_rolling_jacobian_with(&t, q);
        let total = self.model.ground_reaction_with(&t, q, dq, qdd);
        shared_friction(&j, gamma0, &total, self.motion.sigma(row.hip.x))
    }

    /// σ and the closed loop's q̈ at (q, q̇): the outputs' and the constraint's N equations.
    pub fn acceleration<const N: usize, const NE: usize>(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<(f64, SVector<f64, N>), DoubleSupportError>
    where
        M: Model<N, NE>,
    {
        self.acceleration_with::<N, NE>(&self.model.joint_trig(q), q, dq)
    }

    /// [`Self::acceleration`] with q's joint sines and cosines given (`Model::joint_trig`):
    /// the hip's and the rolling contact's kinematics share them.
    fn acceleration_with<const N: usize, const NE: usize>(
        &self,
        t: &JointTrig<N>,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<(f64, SVector<f64, N>), DoubleSupportError>
    where
        M: Model<N, NE>,
    {
        const {
            assert!(
                N == NP + 3,
                "N − 2 degrees of freedom: one velocity and N − 3 joint outputs"
            )
        };
        let m = &self.motion;
        let (hip, jh, jh_dot) = self.model.hip_kinematics_with(t, q, dq);
        let scale = 1.0 / (m.theta_end - m.theta_start);
        let theta_dot = (jh * dq).x;
        let sigma = m.sigma(hip.x);
        let sigma_dot = theta_dot * scale;
        let (v, dv) = m.commanded_speed(sigma);
        // ẍ_H commanded: v_d′ σ̇ − k_v (ẋ_H − v_d).
        let hip_acc = dv * sigma_dot - self.gains.speed_gain * (theta_dot - v);
        let sigma_ddot = hip_acc * scale;
        let (h, dh, ddh) = self.commanded(sigma);
        let eps = self.gains.epsilon;
        let (kp, kd) = (1.0 / (eps * eps), 2.0 / eps);
        let (_, j, j_dot) = self.model.swing_rolling_kinematics_with(t, q, dq);
        // The joint outputs fix their own coordinates' accelerations (their rows of the N
        // equations are unit rows): put those in, and solve the hip row and the two rolling
        // rows, 3 × 3, for the other three coordinates.
        let mut qdd = SVector::<f64, N>::zeros();
        let mut is_output = [false; N];
        for i in 0..NP {
            let k = m.joints[i];
            let y = q[k] - h[i];
            let dy = dq[k] - dh[i] * sigma_dot;
            qdd[k] = -kp * y - kd * dy + ddh[i] * sigma_dot * sigma_dot + dh[i] * sigma_ddot;
            is_output[k] = true;
        }
        let mut free = [0usize; 3];
        let mut n_free = 0;
        for (k, &out) in is_output.iter().enumerate() {
            if !out && n_free < 3 {
                free[n_free] = k;
                n_free += 1;
            }
        }
        let rows = [
            jh.row(0).into_owned(),
            j.row(0).into_owned(),
            j.row(1).into_owned(),
        ];
        let rhs = [hip_acc - jh_dot.x, -j_dot.x, -j_dot.y];
        let mut a = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for r in 0..3 {
            b[r] = rhs[r] - (rows[r] * qdd)[0];
            for (c, &k) in free.iter().enumerate() {
                a[r][c] = rows[r][k];
            }
        }
        let x = crate::hzd::linalg::solve_rows::<3>(a, b, OUTPUT_PIVOT)
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .ok_or(DoubleSupportError::SingularOutputs { sigma })?;
        for (c, &k) in free.iter().enumerate() {
            qdd[k] = x[c];
        }
        Ok((sigma, qdd))
    }
}

/// The trailing foot's force λ from the unactuated row Γ₀ = J₀₀ λ_t + J₁₀ λ_n and the rule
/// N λ_t − F_t λ_n = 0 (F the total ground force).
fn shared_friction<const N: usize>(
    j: &SMatrix<f64, 2, N>,
    gamma0: f64,
    total: &Vector2<f64>,
    sigma: f64,
) -> Result<Vector2<f64>, DoubleSupportError> {
    let (a11, a12, a21, a22) = (j[(0, 0)], j[(1, 0)], total.y, -total.x);
    let det = a11 * a22 - a12 * a21;
    let size = (a11 * a22).abs() + (a12 * a21).abs();
    if !(det.abs() > 1e-12 * size && det.is_finite()) {
        return Err(DoubleSupportError::SingularForces { sigma });
    }
    Ok(Vector2::new(gamma0 * a22 / det, -gamma0 * a21 / det))
}

impl<M: Model<6, 8>, const NP: usize, const K: usize, T: CurveTerms<NP>> ClosedLoop<6>
    for DoubleSupportController<'_, M, NP, K, T>
{
    type Error = DoubleSupportError;
    fn acceleration(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 6>, DoubleSupportError> {
        Ok(DoubleSupportController::acceleration::<6, 8>(self, q, dq)?.1)
    }
}

impl<M: Model<6, 8>, const NP: usize, const K: usize, T: CurveTerms<NP>> ConstrainedLoop<6>
    for DoubleSupportController<'_, M, NP, K, T>
{
    fn trailing_force(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        qdd: &SVector<f64, 6>,
    ) -> Result<Vector2<f64>, DoubleSupportError> {
        self.trailing_force_at::<6, 8>(q, dq, qdd)
    }
    fn progress(&self, q: &SVector<f64, 6>) -> f64 {
        self.motion.sigma(self.model.hip(q).x)
    }
}
