//! The virtual-constraint controller: outputs `y = H0 q − h_c(s)` zeroed by feedback
//! linearisation (paper eqs. 4–6, docs/control.md).
//!
//! With `q̈ = D⁻¹(B u − C q̇ − G)`, `ṡ = k ∇θ q̇` and `s̈ = k(∇θ q̈ + q̇ᵀ∇²θ q̇)`, `k = 1/(θ⁻ − θ⁺)`:
//!
//! ```text
//! ÿ = Ψ q̈ − h_c″ ṡ² − k h_c′ q̇ᵀ∇²θ q̇,      Ψ = H0 − k h_c′ ∇θ
//!   = L_gL_f y · u + L_f² y,                L_gL_f y = Ψ D⁻¹ B,
//!                                           L_f² y = −Ψ D⁻¹(C q̇ + G) − h_c″ ṡ² − k h_c′ q̇ᵀ∇²θ q̇
//! u = (L_gL_f y)⁻¹ (v − L_f² y)                         (NY = NU)
//! u = W⁻¹Aᵀ(A W⁻¹Aᵀ)⁻¹ (v − L_f² y),  A = L_gL_f y      (NU > NY)
//! ```
//!
//! and `v` a stabilising feedback on (y, ẏ). The NY outputs and the NU inputs need not be as
//! many (docs/control.md, "Any actuation pattern"): with as many inputs as outputs the square
//! decoupling matrix is solved directly; with more inputs than outputs (over-actuated, or fully
//! actuated with fewer outputs than coordinates) the redundant input is resolved by the
//! weighted minimum norm, the `u` minimising `uᵀW u` subject to `A u = v − L_f² y`, with
//! `W = diag(weights)` a setting of the [`Actuators`]. Fewer inputs than outputs does not
//! compile. A singular decoupling matrix (or `A W⁻¹Aᵀ`) is an error of that evaluation (a
//! failed walk), never a panic.

use crate::hzd::linalg;
use crate::hzd::motion::CommandedMotion;
use crate::hzd::phase::{Phase, PhaseKinematics, PhaseVariable};
use biped_hybrid::closed_loop::{ClosedLoop, DynamicsAt};
use biped_model::Model;
use nalgebra::{SMatrix, SVector, Vector2};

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
    weights: SVector<f64, NU>,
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
    fn resolve(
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

/// The feedback-linearising controller for a commanded motion `C`.
#[derive(Clone, Debug)]
///
/// N coordinates, NE extended coordinates of the model, NY outputs (`C` commands NY
/// quantities), NU ≥ NY inputs.
pub struct Controller<'m, Mo, C, const N: usize, const NE: usize, const NY: usize, const NU: usize>
{
    /// The plant.
    pub model: &'m Mo,
    /// Commanded motion h_c(s).
    pub motion: C,
    /// Phase variable.
    pub phase: Phase<N>,
    /// Actuators and outputs.
    pub actuators: Actuators<N, NY, NU>,
    /// Stabilising feedback.
    pub feedback: Feedback,
    /// Always take [`AccelerationPath::Reference`], in one integration per step without
    /// breakpoints ([`Controller::on_reference_path`]).
    reference_only: bool,
    /// [`Controller::path`] as of construction or the last start of an integration: the flow
    /// asks for q̈ thousands of times per step, the fields do not change in between.
    path: AccelerationPath,
}

impl<'m, Mo, C, const N: usize, const NE: usize, const NY: usize, const NU: usize>
    Controller<'m, Mo, C, N, NE, NY, NU>
where
    Mo: Model<N, NE>,
    C: CommandedMotion<NY>,
{
    /// The controller of `motion` on `model`.
    pub fn new(
        model: &'m Mo,
        motion: C,
        phase: Phase<N>,
        actuators: Actuators<N, NY, NU>,
        feedback: Feedback,
    ) -> Self {
        const {
            assert!(
                NU >= NY,
                "Controller: fewer inputs than outputs (NU < NY) cannot linearise every output"
            )
        };
        let mut c = Controller {
            model,
            motion,
            phase,
            actuators,
            feedback,
            reference_only: false,
            path: AccelerationPath::Reference,
        };
        c.path = c.path();
        c
    }

    /// This controller on [`AccelerationPath::Reference`] only, without breakpoints (tests
    /// compare walks through it with the fast paths, docs/benchmarks.md).
    pub fn on_reference_path(mut self) -> Self {
        self.reference_only = true;
        self.path = AccelerationPath::Reference;
        self
    }

    /// The fastest [`AccelerationPath`] that applies to the current fields: the fast paths need
    /// one unactuated direction, NY = NU = N − 1 ([`Actuators::one_unactuated_direction`]);
    /// any other actuation pattern takes [`AccelerationPath::Reference`].
    pub fn path(&self) -> AccelerationPath {
        if self.reference_only || !Actuators::<N, NY, NU>::one_unactuated_direction() {
            AccelerationPath::Reference
        } else if self.actuators.is_joint_space()
            && self.phase.variable == PhaseVariable::HipProgression
        {
            AccelerationPath::UnactuatedRow
        } else {
            AccelerationPath::JointSolve
        }
    }

    /// The closed loop's q̈ at (q, q̇) by `path` (which must apply: [`AccelerationPath::JointSolve`]
    /// and [`AccelerationPath::UnactuatedRow`] need one unactuated direction, the latter also
    /// H0 = [0 I] and the hip's progression as phase). A fast path asked of a controller whose
    /// dimensions are not NY = NU = N − 1 is taken as [`AccelerationPath::Reference`].
    ///
    /// A motion with time terms ([`CommandedMotion::time_terms`]) is evaluated at step time 0:
    /// use [`Self::acceleration_by_at`].
    pub fn acceleration_by(
        &self,
        path: AccelerationPath,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        self.acceleration_by_at(path, 0.0, q, dq)
    }

    /// [`Self::acceleration_by`] at time `t` since the step began (it matters only for a motion
    /// with time terms).
    pub fn acceleration_by_at(
        &self,
        path: AccelerationPath,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        let path = if Actuators::<N, NY, NU>::one_unactuated_direction() {
            path
        } else {
            AccelerationPath::Reference
        };
        match path {
            AccelerationPath::UnactuatedRow => {
                let terms = self.model.unactuated_row_and_hip(q, dq);
                // The phase variable's kinematics as PhaseVariable::kinematics takes them from
                // the hip.
                let pk = PhaseKinematics {
                    theta: terms.hip.x,
                    gradient: terms.hip_jacobian.row(0).into_owned(),
                    curvature: terms.hip_jdot_qdot.x,
                };
                let o = self.outputs_with(t, q, dq, &pk, true);
                let k = self.phase.scale();
                let w = o.commanded_rate(&self.feedback.v(&o.y, &o.dy), k);
                self.joint_space_acceleration(&o, &terms.mass_row, terms.bias, &w, k)
            }
            AccelerationPath::JointSolve => {
                let (mass_matrix, bias) = self.model.dynamics(q, dq);
                self.joint_acceleration(t, q, dq, &mass_matrix, &bias)
            }
            AccelerationPath::Reference => {
                let dynamics =
                    DynamicsAt::new(self.model, q, dq).ok_or(SingularDecoupling { s: f64::NAN })?;
                let c = self.evaluate_in_time(t, q, dq, &dynamics)?;
                Ok(dynamics.acceleration(&(self.actuators.b * c.u)))
            }
        }
    }

    /// s, ṡ, y, ẏ at (q, q̇), with what their second derivative needs.
    fn outputs(&self, t: f64, q: &SVector<f64, N>, dq: &SVector<f64, N>) -> OutputTerms<N, NY> {
        let pk = self.phase.variable.kinematics(self.model, q, dq);
        self.outputs_with(t, q, dq, &pk, false)
    }

    /// [`Self::outputs`] with the phase variable's kinematics given; `joint_space`: the
    /// actuators are [`Actuators::is_joint_space`], so H0 q is q₁…q_NY itself.
    fn outputs_with(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        pk: &PhaseKinematics<N>,
        joint_space: bool,
    ) -> OutputTerms<N, NY> {
        let k = self.phase.scale();
        let s = self.phase.s_of_theta(pk.theta);
        let ds = k * (pk.gradient * dq)[0];
        let (h, dh, ddh) = self.motion.eval(s);
        let (h0q, h0dq) = if joint_space && N == NY + 1 {
            // The product with H0 = [0 I] without its 0 · qⱼ terms (the same values).
            (
                SVector::<f64, NY>::from_fn(|i, _| q[i + 1]),
                SVector::<f64, NY>::from_fn(|i, _| dq[i + 1]),
            )
        } else {
            (self.actuators.h0 * q, self.actuators.h0 * dq)
        };
        let (mut y, mut dy) = (h0q - h, h0dq - dh * ds);
        // y = H0 q − h_c(s) − δ(t): δ adds δ̇ to ẏ's subtrahend and δ̈ to what ÿ = v needs.
        let time_terms = if C::HAS_TIME_TERMS {
            self.motion.time_terms(t)
        } else {
            None
        };
        let time_acceleration = match time_terms {
            Some((d, dd, ddd)) => {
                y -= d;
                dy -= dd;
                ddd
            }
            None => SVector::zeros(),
        };
        OutputTerms {
            s,
            ds,
            y,
            dy,
            dh,
            ddh,
            time_acceleration,
            gradient: pk.gradient,
            curvature: pk.curvature,
        }
    }

    /// Outputs only: (s, ṡ, y, ẏ).
    pub fn output_state(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> (f64, f64, SVector<f64, NY>, SVector<f64, NY>) {
        self.output_state_at(0.0, q, dq)
    }

    /// [`Self::output_state`] at time `t` since the step began (a motion with time terms).
    pub fn output_state_at(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> (f64, f64, SVector<f64, NY>, SVector<f64, NY>) {
        let o = self.outputs(t, q, dq);
        (o.s, o.ds, o.y, o.dy)
    }

    /// The full evaluation of the feedback law at (q, q̇) given the open-loop dynamics there:
    /// `u` solves the decoupling system (NY = NU) or is its weighted minimum-norm solution
    /// (NU > NY, [`Actuators::with_weights`]).
    ///
    /// A motion with time terms is evaluated at step time 0: use [`Self::evaluate_in_time`].
    pub fn evaluate(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        dynamics: &DynamicsAt<N>,
    ) -> Result<ControlState<N, NY, NU>, SingularDecoupling> {
        self.evaluate_in_time(0.0, q, dq, dynamics)
    }

    /// [`Self::evaluate`] at time `t` since the step began.
    pub fn evaluate_in_time(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        dynamics: &DynamicsAt<N>,
    ) -> Result<ControlState<N, NY, NU>, SingularDecoupling> {
        let OutputTerms {
            s,
            ds,
            y,
            dy,
            dh,
            ddh,
            time_acceleration,
            gradient: grad,
            curvature,
        } = self.outputs(t, q, dq);
        let k = self.phase.scale();
        let psi = self.actuators.h0 - dh * grad * k;
        let x = dynamics.cholesky.solve_matrix(&self.actuators.b); // D⁻¹B
        let z = dynamics.cholesky.solve(&dynamics.bias); // D⁻¹(Cq̇ + G)
        let decoupling = psi * x;
        let lf2 = -(psi * z) - ddh * (ds * ds) - dh * (k * curvature) - time_acceleration;
        let v = self.feedback.v(&y, &dy);
        let u = self
            .actuators
            .resolve(&decoupling, &(v - lf2))
            .ok_or(SingularDecoupling { s })?;
        let qdd = x * u - z;
        Ok(ControlState {
            s,
            ds,
            y,
            dy,
            u,
            decoupling,
            qdd,
        })
    }

    /// [`Self::evaluate`] computing the dynamics itself (for diagnostics along a trajectory).
    pub fn evaluate_at(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<ControlState<N, NY, NU>, SingularDecoupling> {
        let dynamics =
            DynamicsAt::new(self.model, q, dq).ok_or(SingularDecoupling { s: f64::NAN })?;
        self.evaluate(q, dq, &dynamics)
    }

    /// 2-norm condition number of the decoupling matrix at (q, q̇).
    pub fn decoupling_condition(&self, q: &SVector<f64, N>, dq: &SVector<f64, N>) -> f64 {
        match self.evaluate_at(q, dq) {
            Ok(c) => linalg::condition_number(&c.decoupling),
            Err(_) => f64::INFINITY,
        }
    }
}

impl<Mo, C, const N: usize, const NE: usize, const NY: usize, const NU: usize> ClosedLoop<N>
    for Controller<'_, Mo, C, N, NE, NY, NU>
where
    Mo: Model<N, NE>,
    C: CommandedMotion<NY>,
{
    type Error = SingularDecoupling;

    fn acceleration(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        self.acceleration_by(self.path, q, dq)
    }

    fn acceleration_at(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        self.acceleration_by_at(self.path, t, q, dq)
    }

    fn breakpoint_phase_at(&self, q: &SVector<f64, N>, hip: &Vector2<f64>) -> f64 {
        // θ as PhaseVariable::theta computes it, from the hip already at hand.
        let theta = match self.phase.variable {
            PhaseVariable::HipProgression => hip.x,
            PhaseVariable::Linear(c) => c.dot(q),
        };
        self.phase.s_of_theta(theta)
    }

    fn next_breakpoint(&self, q: &SVector<f64, N>) -> Option<f64> {
        if self.reference_only {
            return None;
        }
        let b = self.motion.breakpoints();
        if b.iter().all(|x| x.is_infinite()) {
            return None;
        }
        let s = self
            .phase
            .s_of_theta(self.phase.variable.theta(self.model, q));
        // A breakpoint just passed (where the last integration stopped) is not the next one.
        let next = b
            .iter()
            .copied()
            .filter(|&x| x > s + BREAKPOINT_MARGIN)
            .fold(f64::INFINITY, f64::min);
        next.is_finite().then_some(next)
    }

    fn start_segment(&mut self, q: Option<&SVector<f64, N>>) {
        self.path = self.path();
        if self.reference_only {
            return;
        }
        let at = q.map(|q| {
            self.phase
                .s_of_theta(self.phase.variable.theta(self.model, q))
                + BREAKPOINT_MARGIN
        });
        self.motion.set_segment(at);
    }
}

/// The outputs at one state and what their second derivative needs: ÿ = Ψ q̈ − h_c″ ṡ² −
/// k h_c′ q̇ᵀ∇²θ q̇ with Ψ = H0 − k h_c′ ∇θ.
struct OutputTerms<const N: usize, const NY: usize> {
    s: f64,
    ds: f64,
    y: SVector<f64, NY>,
    dy: SVector<f64, NY>,
    /// h_c′(s), h_c″(s).
    dh: SVector<f64, NY>,
    ddh: SVector<f64, NY>,
    /// δ̈(t) of the motion's time terms (zero without).
    time_acceleration: SVector<f64, NY>,
    /// ∇θ and q̇ᵀ∇²θ q̇ of the phase variable.
    gradient: SMatrix<f64, 1, N>,
    curvature: f64,
}

impl<const N: usize, const NY: usize> OutputTerms<N, NY> {
    /// What Ψ q̈ must equal for ÿ = v: v + h_c″ ṡ² + k h_c′ q̇ᵀ∇²θ q̇ + δ̈ (`k`: the phase's scale).
    fn commanded_rate(&self, v: &SVector<f64, NY>, k: f64) -> SVector<f64, NY> {
        v + self.ddh * (self.ds * self.ds) + self.dh * (k * self.curvature) + self.time_acceleration
    }
}

/// A breakpoint less than this far ahead in s is taken as passed (the integration stopped there).
pub const BREAKPOINT_MARGIN: f64 = 1e-6;

impl<Mo, C, const N: usize, const NE: usize, const NY: usize, const NU: usize>
    Controller<'_, Mo, C, N, NE, NY, NU>
where
    Mo: Model<N, NE>,
    C: CommandedMotion<NY>,
{
    /// The closed-loop q̈ by one joint solve, for one unactuated direction (NY = NU = N − 1,
    /// docs/benchmarks.md): the unactuated row of the dynamics, `a (D q̈ + C q̇ + G) = 0` with
    /// `a B = 0`, and the outputs' `ÿ = Ψ q̈ − h_c″ ṡ² − k h_c′ q̇ᵀ∇²θ q̇ = v` are N equations in
    /// q̈: `[a D; Ψ] q̈ = [−a (C q̇ + G); v + h_c″ ṡ² + k h_c′ q̇ᵀ∇²θ q̇]`. The same q̈ as
    /// [`Self::evaluate`] (to rounding; tested) without the Cholesky factor of D, D⁻¹B and the
    /// 5 × 5 decoupling solve. The system is singular exactly when L_gL_f y is.
    fn joint_acceleration(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        mass_matrix: &SMatrix<f64, N, N>,
        bias: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        let o = self.outputs(t, q, dq);
        let k = self.phase.scale();
        let w = o.commanded_rate(&self.feedback.v(&o.y, &o.dy), k);
        if self.actuators.is_joint_space() {
            let row = mass_matrix.row(0).into_owned();
            return self.joint_space_acceleration(&o, &row, bias[0], &w, k);
        }
        let (s, dh, grad) = (o.s, o.dh, o.gradient);
        let a = &self.actuators.annihilator;
        let mut m = [[0.0; N]; N];
        let mut r = [0.0; N];
        let unactuated = a * mass_matrix;
        for c in 0..N {
            m[0][c] = unactuated[c];
        }
        r[0] = -(a * bias)[0];
        for i in 0..NY {
            let dhi = dh[i] * k;
            for c in 0..N {
                m[i + 1][c] = self.actuators.h0[(i, c)] - dhi * grad[c];
            }
            r[i + 1] = w[i];
        }
        linalg::solve_rows(m, r, SINGULAR_PIVOT)
            .map(SVector::<f64, N>::from)
            .ok_or(SingularDecoupling { s })
    }

    /// [`Self::joint_acceleration`] for H0 = [0 I] and the unactuated row 0 (the human model),
    /// from that row of D (`mass_row`) and of C q̇ + G (`bias`):
    /// Ψ = H0 − c ∇θ with c = k h_c′ is the identity plus a rank-one term, so with σ = ∇θ q̈
    /// the outputs give q̈ⱼ = wⱼ₋₁ + cⱼ₋₁ σ (j ≥ 1), and the unactuated row and σ's own
    /// definition leave a 2 × 2 system in (q̈₀, σ) (docs/benchmarks.md):
    ///
    /// ```text
    /// [ −g₀   1 − Σ gⱼcⱼ₋₁  ] [q̈₀]   [ Σ gⱼwⱼ₋₁            ]
    /// [ D₀₀   Σ D₀ⱼcⱼ₋₁     ] [σ ] = [ −b₀ − Σ D₀ⱼwⱼ₋₁     ]
    /// ```
    fn joint_space_acceleration(
        &self,
        outputs: &OutputTerms<N, NY>,
        mass_row: &SMatrix<f64, 1, N>,
        bias: f64,
        w: &SVector<f64, NY>,
        k: f64,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        let (s, dh, grad) = (outputs.s, &outputs.dh, &outputs.gradient);
        let (mut a12, mut r1, mut a22, mut r2) = (1.0, 0.0, 0.0, -bias);
        for j in 1..N {
            let c = k * dh[j - 1];
            a12 -= grad[j] * c;
            r1 += grad[j] * w[j - 1];
            a22 += mass_row[j] * c;
            r2 -= mass_row[j] * w[j - 1];
        }
        let (a11, a21) = (-grad[0], mass_row[0]);
        let det = a11 * a22 - a12 * a21;
        let size = (a11 * a22).abs() + (a12 * a21).abs();
        if !(det.abs() > SINGULAR_PIVOT * size && det.is_finite()) {
            return Err(SingularDecoupling { s });
        }
        let x0 = (r1 * a22 - a12 * r2) / det;
        let sigma = (a11 * r2 - r1 * a21) / det;
        let mut qdd = SVector::<f64, N>::zeros();
        qdd[0] = x0;
        for j in 1..N {
            qdd[j] = w[j - 1] + k * dh[j - 1] * sigma;
        }
        Ok(qdd)
    }
}
