//! The controller type and the feedback law: outputs, decoupling, and the closed loop's q̈ by
//! each acceleration path.

use super::actuators::{Actuators, Feedback};
use super::types::{AccelerationPath, ControlState, OutputTerms, SingularDecoupling};
use crate::hzd::linalg;
use crate::hzd::motion::CommandedMotion;
use crate::hzd::phase::{Phase, PhaseKinematics, PhaseVariable};
use biped_hybrid::closed_loop::DynamicsAt;
use biped_model::Model;
use nalgebra::SVector;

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
    pub(super) reference_only: bool,
    /// [`Controller::path`] as of construction or the last start of an integration: the flow
    /// asks for q̈ thousands of times per step, the fields do not change in between.
    pub(super) path: AccelerationPath,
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
    pub(super) fn outputs(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> OutputTerms<N, NY> {
        let pk = self.phase.variable.kinematics(self.model, q, dq);
        self.outputs_with(t, q, dq, &pk, false)
    }

    /// [`Self::outputs`] with the phase variable's kinematics given (H0 applied in general).
    pub(super) fn outputs_terms_with(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        pk: &PhaseKinematics<N>,
    ) -> OutputTerms<N, NY> {
        self.outputs_with(t, q, dq, pk, false)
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
