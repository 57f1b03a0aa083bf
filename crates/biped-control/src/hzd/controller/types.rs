//! What the controller computes at one state, which acceleration path it takes, and its error.

use nalgebra::{SMatrix, SVector};

/// The decoupling matrix (with more inputs than outputs, `A W⁻¹Aᵀ`) is singular at this state.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("decoupling matrix L_gL_f y is singular at s = {s}")]
pub struct SingularDecoupling {
    /// Phase where it happened.
    pub s: f64,
}

/// Everything the controller computes at one state.
#[derive(Clone, Copy, Debug)]
pub struct ControlState<const N: usize, const NY: usize, const NU: usize> {
    /// Phase s.
    pub s: f64,
    /// ṡ.
    pub ds: f64,
    /// Outputs y.
    pub y: SVector<f64, NY>,
    /// ẏ.
    pub dy: SVector<f64, NY>,
    /// Joint torques u.
    pub u: SVector<f64, NU>,
    /// L_gL_f y (NY × NU).
    pub decoupling: SMatrix<f64, NY, NU>,
    /// q̈ under u.
    pub qdd: SVector<f64, N>,
}

/// How the controller computes the closed loop's q̈ (docs/benchmarks.md). All give the same q̈
/// to rounding (test `hzd::the_acceleration_paths_agree`); the controller picks the fastest that
/// applies ([`Controller::path`]).
///
/// [`Controller::path`]: super::Controller::path
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AccelerationPath {
    /// One unactuated direction q₀ (NY = NU = N − 1), outputs H0 = [0 I] and the hip's
    /// progression as phase: row 0 of the dynamics with the hip's kinematics and one 2 × 2 solve.
    UnactuatedRow,
    /// One unactuated direction (NY = NU = N − 1): the unactuated row of the full dynamics and
    /// the outputs, one N × N solve.
    JointSolve,
    /// `q̈ = D⁻¹(B u − C q̇ − G)` with the Cholesky factor of D, `u` from the decoupling solve
    /// (or the weighted minimum norm with more inputs than outputs): any actuation pattern.
    Reference,
}

/// The outputs at one state and what their second derivative needs: ÿ = Ψ q̈ − h_c″ ṡ² −
/// k h_c′ q̇ᵀ∇²θ q̇ with Ψ = H0 − k h_c′ ∇θ.
pub(super) struct OutputTerms<const N: usize, const NY: usize> {
    pub(super) s: f64,
    pub(super) ds: f64,
    pub(super) y: SVector<f64, NY>,
    pub(super) dy: SVector<f64, NY>,
    /// h_c′(s), h_c″(s).
    pub(super) dh: SVector<f64, NY>,
    pub(super) ddh: SVector<f64, NY>,
    /// δ̈(t) of the motion's time terms (zero without).
    pub(super) time_acceleration: SVector<f64, NY>,
    /// ∇θ and q̇ᵀ∇²θ q̇ of the phase variable.
    pub(super) gradient: SMatrix<f64, 1, N>,
    pub(super) curvature: f64,
}

impl<const N: usize, const NY: usize> OutputTerms<N, NY> {
    /// What Ψ q̈ must equal for ÿ = v: v + h_c″ ṡ² + k h_c′ q̇ᵀ∇²θ q̇ + δ̈ (`k`: the phase's scale).
    pub(super) fn commanded_rate(&self, v: &SVector<f64, NY>, k: f64) -> SVector<f64, NY> {
        v + self.ddh * (self.ds * self.ds) + self.dh * (k * self.curvature) + self.time_acceleration
    }
}

/// What a joint-space controller's outputs ask of q̈ at one state (H0 = [0 I]): each output
/// joint's `q̈ⱼ = wⱼ₋₁ + cⱼ₋₁ σ` (j ≥ 1) with `σ = ∇θ · q̈`, whatever drives the other
/// coordinates. A closed loop that leaves some joints to another torque source (a prosthesis's
/// device) keeps the outputs of the rest with it ([`super::Controller::joint_output_law`]).
#[derive(Clone, Copy, Debug)]
pub struct JointOutputLaw<const N: usize, const NY: usize> {
    /// Phase s.
    pub s: f64,
    /// w: the commanded q̈ of each output joint when σ = 0.
    pub w: SVector<f64, NY>,
    /// c = k h_c′(s): how each output joint's q̈ follows σ.
    pub c: SVector<f64, NY>,
    /// ∇θ, the phase variable's gradient.
    pub gradient: SMatrix<f64, 1, N>,
}
