//! Where the actuators act and what the outputs control ([`Actuators`]), and the stabilising
//! feedback on the outputs ([`Feedback`]).

use crate::hzd::linalg;
use nalgebra::{SMatrix, SVector};

/// Default ε of the PD gains \[s\] (docs/control.md, reconstruction).
pub const DEFAULT_EPSILON: f64 = 0.1;

/// A pivot of the decoupling matrix below this fraction of its largest entry is singular.
pub const SINGULAR_PIVOT: f64 = 1e-10;

/// Where the actuators act, which combinations of q the outputs control, and how a redundant
/// input is shared: N coordinates, NY outputs, NU ≥ NY inputs.
///
/// Built by [`Actuators::new`] (weights all one); [`Actuators::with_weights`] sets the
/// weights, refusing any that is not finite and positive, so every `Actuators` has valid ones.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuators<const N: usize, const NY: usize, const NU: usize> {
    /// H0: q ↦ controlled quantities (NY × N).
    pub h0: SMatrix<f64, NY, N>,
    /// B: torques ↦ generalised forces (N × NU).
    pub b: SMatrix<f64, N, NU>,
    /// A row with `annihilator · B = 0`: the unactuated direction of the dynamics, used by the
    /// fast acceleration paths and the zero dynamics, which are for one unactuated direction
    /// (NY = NU = N − 1); with no unactuated direction it is not used (zero will do).
    pub annihilator: SMatrix<f64, 1, N>,
    /// The diagonal of W > 0 in the weighted minimum-norm resolution of a redundant input
    /// (NU > NY): the controller minimises `Σ weights[i] u[i]²` subject to the outputs'
    /// linearisation. A larger weight makes input `i` dearer. Unused when NU = NY.
    pub(super) weights: SVector<f64, NU>,
}

/// An actuator weight that is not finite and positive ([`Actuators::with_weights`]).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("actuator weights[{index}] = {value} is out of range: allowed finite and > 0 (0 < w < ∞)")]
pub struct InvalidWeight {
    /// Index of the offending weight (the input it weighs).
    pub index: usize,
    /// Its value.
    pub value: f64,
}

impl<const N: usize, const NY: usize, const NU: usize> Actuators<N, NY, NU> {
    /// Actuators with outputs `h0`, input matrix `b` and unactuated direction `annihilator`,
    /// every input weighted one. Fewer inputs than outputs (NU < NY) does not compile: the
    /// outputs could not all be linearised.
    ///
    /// ```compile_fail,E0080
    /// use biped_control::hzd::controller::Actuators;
    /// use nalgebra::SMatrix;
    /// // Two outputs, one input.
    /// let _ = Actuators::<3, 2, 1>::new(SMatrix::zeros(), SMatrix::zeros(), SMatrix::zeros());
    /// ```
    pub fn new(
        h0: SMatrix<f64, NY, N>,
        b: SMatrix<f64, N, NU>,
        annihilator: SMatrix<f64, 1, N>,
    ) -> Self {
        const {
            assert!(
                NU >= NY,
                "Actuators: fewer inputs than outputs (NU < NY) cannot linearise every output"
            )
        };
        Actuators {
            h0,
            b,
            annihilator,
            weights: SVector::repeat(1.0),
        }
    }

    /// These actuators with the weights of the redundancy resolution set to `weights` (the
    /// diagonal of W); every weight must be finite and > 0, else the first that is not is
    /// named in the error.
    pub fn with_weights(mut self, weights: SVector<f64, NU>) -> Result<Self, InvalidWeight> {
        if let Some((index, &value)) = weights
            .iter()
            .enumerate()
            .find(|(_, w)| !(w.is_finite() && **w > 0.0))
        {
            return Err(InvalidWeight { index, value });
        }
        self.weights = weights;
        Ok(self)
    }

    /// The weights of the redundancy resolution (the diagonal of W; all one by default).
    pub fn weights(&self) -> &SVector<f64, NU> {
        &self.weights
    }

    /// One unactuated direction and as many inputs as outputs, NY = NU = N − 1: where the fast
    /// acceleration paths ([`AccelerationPath::UnactuatedRow`], [`AccelerationPath::JointSolve`])
    /// apply.
    ///
    /// [`AccelerationPath::UnactuatedRow`]: super::AccelerationPath::UnactuatedRow
    /// [`AccelerationPath::JointSolve`]: super::AccelerationPath::JointSolve
    pub const fn one_unactuated_direction() -> bool {
        NY == NU && N == NY + 1
    }

    /// H0 = [0 I] (the outputs are joints 1…NY) and the unactuated direction is coordinate 0,
    /// with NY = NU = N − 1: the structure of the human model, where the closed loop's q̈ has a
    /// closed form (docs/benchmarks.md).
    pub fn is_joint_space(&self) -> bool {
        Self::one_unactuated_direction()
            && (0..NY)
                .all(|i| (0..N).all(|c| self.h0[(i, c)] == if c == i + 1 { 1.0 } else { 0.0 }))
            && (0..N).all(|c| self.annihilator[c] == if c == 0 { 1.0 } else { 0.0 })
    }

    /// The inputs that give the outputs' second derivatives `rate` through the decoupling
    /// matrix `a` (NY × NU): `a⁻¹ rate` when NY = NU (the elimination of the square solve, so
    /// the under-actuated-by-one walks are as before), else the weighted minimum norm
    /// `W⁻¹aᵀ(a W⁻¹aᵀ)⁻¹ rate`. `None` if the square system is singular.
    pub(super) fn resolve(
        &self,
        a: &SMatrix<f64, NY, NU>,
        rate: &SVector<f64, NY>,
    ) -> Option<SVector<f64, NU>> {
        if NY == NU {
            let square = SMatrix::<f64, NY, NY>::from_fn(|i, j| a[(i, j)]);
            let u = linalg::solve_vector(&square, rate, SINGULAR_PIVOT)?;
            return Some(SVector::<f64, NU>::from_fn(|i, _| u[i]));
        }
        // W⁻¹Aᵀ (NU × NY), then the NY × NY system A W⁻¹Aᵀ λ = rate.
        let w_inv_at = SMatrix::<f64, NU, NY>::from_fn(|j, i| a[(i, j)] / self.weights[j]);
        let normal = a * w_inv_at;
        let lambda = linalg::solve_vector(&normal, rate, SINGULAR_PIVOT)?;
        Some(w_inv_at * lambda)
    }
}

/// The stabilising feedback v(y, ẏ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Feedback {
    /// v = −y/ε² − 2ẏ/ε (K_P = 1/ε², K_D = 2/ε).
    Pd {
        /// ε \[s\].
        epsilon: f64,
    },
    /// Bhat–Bernstein finite-time feedback (Westervelt et al. 2007, §6.4):
    /// φ = y + sign(εẏ)|εẏ|^(2−α)/(2−α), ψ = −sign(εẏ)|εẏ|^α − sign(φ)|φ|^(α/(2−α)), v = ψ/ε².
    FiniteTime {
        /// ε \[s\].
        epsilon: f64,
        /// α ∈ (0, 1).
        alpha: f64,
    },
}

impl Default for Feedback {
    fn default() -> Self {
        Feedback::Pd {
            epsilon: DEFAULT_EPSILON,
        }
    }
}

impl Feedback {
    /// The commanded output acceleration ÿ = v(y, ẏ).
    pub fn v<const M: usize>(&self, y: &SVector<f64, M>, dy: &SVector<f64, M>) -> SVector<f64, M> {
        match *self {
            Feedback::Pd { epsilon } => -y / (epsilon * epsilon) - dy * (2.0 / epsilon),
            Feedback::FiniteTime { epsilon, alpha } => SVector::<f64, M>::from_fn(|i, _| {
                let x1 = y[i];
                let x2 = epsilon * dy[i];
                let phi = x1 + x2.signum() * x2.abs().powf(2.0 - alpha) / (2.0 - alpha);
                let psi = -x2.signum() * x2.abs().powf(alpha)
                    - phi.signum() * phi.abs().powf(alpha / (2.0 - alpha));
                psi / (epsilon * epsilon)
            }),
        }
    }
}
