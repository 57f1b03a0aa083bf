//! Gait shapes and periodic gaits on the zero dynamics, their samples, points of the constraint
//! surface, and why a set of parameters gives no gait.

use crate::hzd::bezier::Bezier;
use crate::hzd::phase::{Phase, PhaseVariable};
use nalgebra::SVector;

/// Why a set of gait parameters gives no periodic gait.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GaitError {
    /// The pre-impact configuration could not be solved for.
    #[error("no configuration satisfies the constraints at s = {s}")]
    Configuration {
        /// Phase.
        s: f64,
    },
    /// θ⁻ must exceed θ⁺.
    #[error("theta_minus {theta_minus} must exceed theta_plus {theta_plus}")]
    PhaseOrder {
        /// θ⁺.
        theta_plus: f64,
        /// θ⁻.
        theta_minus: f64,
    },
    /// The impact map failed.
    #[error("impact: {0}")]
    Impact(#[from] biped_hybrid::ImpactError),
    /// The zero dynamics are singular (∇θ-direction inertia vanishes).
    #[error("zero dynamics singular at s = {s}")]
    Singular {
        /// Phase.
        s: f64,
    },
    /// No positive fixed point of the restricted Poincaré map.
    #[error("no periodic orbit on the zero dynamics (z* = {z_star}, min z = {z_min})")]
    NoOrbit {
        /// The fixed point of the affine map.
        z_star: f64,
        /// Smallest ṡ² along the step.
        z_min: f64,
    },
}

/// Number of RK4 steps over s ∈ \[0, 1\] for the zero dynamics.
pub const ZERO_DYNAMICS_STEPS: usize = 200;

/// Newton iterations for configurations on the constraint surface.
pub(super) const NEWTON_ITERATIONS: usize = 30;

/// One point of the constraint surface: q_d(s) and its first two derivatives.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint<const N: usize> {
    /// s.
    pub s: f64,
    /// q_d(s).
    pub q: SVector<f64, N>,
    /// q_d′(s).
    pub dq_ds: SVector<f64, N>,
    /// q_d″(s).
    pub ddq_ds: SVector<f64, N>,
}

/// The data that define a gait: motion, phase variable and its range.
#[derive(Clone, Copy, Debug)]
pub struct GaitShape<const N: usize, const NU: usize, const K: usize> {
    /// Commanded motion h_cM (α₀, α₁ overwritten by [`complete`](super::complete)).
    pub motion: Bezier<NU, K>,
    /// Phase variable.
    pub variable: PhaseVariable<N>,
    /// θ⁺ (computed by [`complete`](super::complete)).
    pub theta_plus: f64,
    /// θ⁻ (a design variable).
    pub theta_minus: f64,
}

impl<const N: usize, const NU: usize, const K: usize> GaitShape<N, NU, K> {
    /// The phase variable with this shape's θ⁺, θ⁻.
    pub fn phase(&self) -> Phase<N> {
        Phase {
            variable: self.variable,
            theta_plus: self.theta_plus,
            theta_minus: self.theta_minus,
        }
    }
}

/// A gait with its analysis on the zero dynamics.
#[derive(Clone, Debug)]
pub struct ZeroDynamicsGait<const N: usize, const NU: usize, const K: usize> {
    /// The completed shape.
    pub shape: GaitShape<N, NU, K>,
    /// Post-impact state of the periodic orbit.
    pub q_plus: SVector<f64, N>,
    /// Post-impact velocity of the periodic orbit.
    pub dq_plus: SVector<f64, N>,
    /// Pre-impact configuration.
    pub q_minus: SVector<f64, N>,
    /// Pre-impact velocity of the periodic orbit.
    pub dq_minus: SVector<f64, N>,
    /// ṡ⁺/ṡ⁻ of the impact.
    pub delta: f64,
    /// z⁻ = Φ z⁺ + Ψ over the step.
    pub phi: f64,
    /// See `phi`.
    pub psi: f64,
    /// ṡ² at the start of the periodic step.
    pub z_star: f64,
    /// Eigenvalue of the restricted Poincaré map in z (and in ṡ): δ²Φ.
    pub eigenvalue: f64,
    /// Step period T* \[s\].
    pub step_period: f64,
    /// Samples along the periodic step (RK4 grid points, s = 0 … 1).
    pub samples: Vec<GaitSample<N, NU>>,
}

/// The state and forces at one point of the periodic step.
#[derive(Clone, Copy, Debug)]
pub struct GaitSample<const N: usize, const NU: usize> {
    /// s.
    pub s: f64,
    /// Time since impact \[s\].
    pub t: f64,
    /// q.
    pub q: SVector<f64, N>,
    /// q̇.
    pub dq: SVector<f64, N>,
    /// Joint torques.
    pub u: SVector<f64, NU>,
    /// Ground reaction (tangential, normal).
    pub ground_reaction: nalgebra::Vector2<f64>,
    /// Swing foot height.
    pub swing_height: f64,
}
