//! The human-prosthesis closed loop (docs/prosthesis.md, "The closed loop"): the human keeps
//! its outputs on the hip and the intact leg's knee and ankle, with the intact gait's commanded
//! motion; the device's torque on the prosthetic knee and ankle is an exogenous generalised
//! force, and the human's three torques follow from the dynamics.
//!
//! With `D q̈ + b = B u + F` (F the device's generalised force) and the outputs' law
//! `q̈ⱼ = wⱼ₋₁ + cⱼ₋₁ σ`, `σ = ∇θ·q̈` on the human's joints ([`JointOutputLaw`]), the unknowns
//! are q̈₀, the prosthetic knee's and ankle's q̈ and σ, and the equations the phase's definition,
//! the unactuated row and the two prosthetic rows of the dynamics: one 4 × 4 solve.

use crate::controller::DeviceController;
use crate::core::{DeviceCore, SampleInputs};
pub use crate::execution::{
    DEFAULT_RATE_HZ, Execution, ExecutionError, MAX_LATENCY, ProstheticError, RATE_RANGE_HZ,
};
use crate::observation::{
    LegRole, Torque, device_joints, device_torque, generalised_force, human_joints,
};
pub use crate::record::{DeviceStep, role_name};
use biped_control::hzd::controller::{
    Controller, JointOutputLaw, SINGULAR_PIVOT, SingularDecoupling,
};
use biped_control::hzd::linalg::solve_rows;
use biped_control::hzd::motion::CommandedMotion;
use biped_hybrid::ClosedLoop;
use biped_hybrid::closed_loop::DynamicsAt;
use biped_model::{HumanModel, JointTrig, Model};
use nalgebra::{SVector, Vector2};
use std::cell::RefCell;

/// The human side of the loop: a closed loop whose controller's outputs can be kept on some
/// joints ([`Controller::joint_output_law`]) and whose torques the oracle reads.
pub trait HumanLoop: ClosedLoop<6, Error = SingularDecoupling> {
    /// The outputs' law at (q, q̇) at step time `t`, with q's sines and cosines `trig`.
    fn output_law(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        trig: &JointTrig<6>,
    ) -> Option<JointOutputLaw<6, 5>>;
    /// The intact controller's five joint torques at (q, q̇) at step time `t`.
    fn intact_torques(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 5>, SingularDecoupling>;
}

impl<C: CommandedMotion<5>> HumanLoop for Controller<'_, HumanModel, C, 6, 8, 5, 5> {
    fn output_law(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        trig: &JointTrig<6>,
    ) -> Option<JointOutputLaw<6, 5>> {
        self.joint_output_law_with(t, q, dq, trig)
    }
    fn intact_torques(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 5>, SingularDecoupling> {
        let dynamics =
            DynamicsAt::new(self.model, q, dq).ok_or(SingularDecoupling { s: f64::NAN })?;
        Ok(self.evaluate_in_time(t, q, dq, &dynamics)?.u)
    }
}

impl HumanLoop for biped_variability::walk::DrawingStep<'_, '_> {
    fn output_law(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        trig: &JointTrig<6>,
    ) -> Option<JointOutputLaw<6, 5>> {
        self.controller.output_law(t, q, dq, trig)
    }
    fn intact_torques(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 5>, SingularDecoupling> {
        self.controller.intact_torques(t, q, dq)
    }
}

/// A device controller on one leg of the human closed loop `H` in single support, on the
/// walk's [`DeviceCore`].
pub struct ProstheticLoop<'m, 'c, H, K: DeviceController> {
    model: &'m HumanModel,
    /// The human's closed loop (its controller keeps the hip and the intact leg).
    pub human: H,
    core: &'c RefCell<DeviceCore<'m, K>>,
}

impl<'m, 'c, H: HumanLoop, K: DeviceController> ProstheticLoop<'m, 'c, H, K> {
    /// The device of `core` on the human loop `human`.
    pub fn new(model: &'m HumanModel, human: H, core: &'c RefCell<DeviceCore<'m, K>>) -> Self {
        ProstheticLoop { model, human, core }
    }

    /// The intact controller's torques on the prosthetic joints at (q, q̇), for a controller
    /// that reads them.
    fn intact(
        &self,
        core: &DeviceCore<'m, K>,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<Option<Torque>, ProstheticError> {
        if !core.needs_oracle() {
            return Ok(None);
        }
        let u = self.human.intact_torques(t, q, dq)?;
        let (k, a) = core.joints();
        Ok(Some(device_torque(u[k - 1], u[a - 1])))
    }

    /// q̈ at (q, q̇) at step time `t` with the device applying `torque` in `role`.
    fn acceleration_with(
        &self,
        role: LegRole,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        torque: &Torque,
    ) -> Result<SVector<f64, 6>, ProstheticError> {
        // One set of sines and cosines for the outputs' law and the dynamics.
        let trig = self.model.joint_trig(q);
        let law = self
            .human
            .output_law(t, q, dq, &trig)
            .ok_or(SingularDecoupling { s: f64::NAN })?;
        let (d, bias) = self.model.dynamics_with(&trig, q, dq);
        let force = generalised_force(role, torque);
        let (k, a) = device_joints(role);
        let unknowns = [0, k, a];
        // The human's output joints: every actuated joint but the device's.
        let outputs = human_joints(role);
        let g = &law.gradient;
        let mut m = [[0.0; 4]; 4];
        let mut r = [0.0; 4];
        // Row 0: σ's definition, Σ gᵢ q̈ᵢ − σ = 0.
        for (c, &i) in unknowns.iter().enumerate() {
            m[0][c] = g[i];
        }
        m[0][3] = -1.0;
        for &j in &outputs {
            m[0][3] += g[j] * law.c[j - 1];
            r[0] -= g[j] * law.w[j - 1];
        }
        // Rows 1–3: the dynamics' rows of q₀ and the device's joints.
        for (row, &i) in unknowns.iter().enumerate() {
            for (c, &col) in unknowns.iter().enumerate() {
                m[row + 1][c] = d[(i, col)];
            }
            r[row + 1] = force[i] - bias[i];
            for &j in &outputs {
                m[row + 1][3] += d[(i, j)] * law.c[j - 1];
                r[row + 1] -= d[(i, j)] * law.w[j - 1];
            }
        }
        let x = solve_rows::<4>(m, r, SINGULAR_PIVOT)
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .ok_or(ProstheticError::Singular { s: law.s })?;
        let mut qdd = SVector::<f64, 6>::zeros();
        for (c, &i) in unknowns.iter().enumerate() {
            qdd[i] = x[c];
        }
        for &j in &outputs {
            qdd[j] = law.w[j - 1] + law.c[j - 1] * x[3];
        }
        Ok(qdd)
    }

    /// The sample's inputs at step time `t`: the forces under the torque held until now (as a
    /// load cell reads them) and the oracle's torques, as far as the device needs them.
    fn sample_inputs(
        &self,
        core: &DeviceCore<'m, K>,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Option<SampleInputs> {
        let qdd = core
            .needs_forces()
            .then(|| {
                self.acceleration_with(core.role(), t, q, dq, &core.held())
                    .ok()
            })
            .flatten();
        let stance_grf = qdd.map(|a| self.model.ground_reaction(q, dq, &a));
        let prosthetic_grf = stance_grf.map(|f| match core.role() {
            LegRole::Stance => f,
            LegRole::Swing => Vector2::zeros(),
        });
        let intact_torque = self.intact(core, t, q, dq).ok()?;
        Some(SampleInputs {
            prosthetic_grf,
            stance_grf,
            intact_torque,
        })
    }

    fn take_sample(&mut self, t: f64, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) {
        let inputs = self.sample_inputs(&self.core.borrow(), t, q, dq);
        self.core.borrow_mut().take_sample(t, q, dq, inputs);
    }
}

impl<H: HumanLoop, K: DeviceController> ClosedLoop<6> for ProstheticLoop<'_, '_, H, K> {
    type Error = ProstheticError;

    fn acceleration(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 6>, ProstheticError> {
        self.acceleration_at(0.0, q, dq)
    }

    fn acceleration_at(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 6>, ProstheticError> {
        let core = self.core.borrow();
        let torque = core.applied(t, q, dq, || self.intact(&core, t, q, dq))?;
        self.acceleration_with(core.role(), t, q, dq, &torque)
    }

    fn next_breakpoint(&self, q: &SVector<f64, 6>) -> Option<f64> {
        self.human.next_breakpoint(q)
    }

    fn breakpoint_phase_at(&self, q: &SVector<f64, 6>, hip: &Vector2<f64>) -> f64 {
        self.human.breakpoint_phase_at(q, hip)
    }

    fn start_segment(&mut self, q: Option<&SVector<f64, 6>>) {
        self.human.start_segment(q)
    }

    fn enter(&mut self, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) {
        self.human.enter(q, dq);
        // The walk's first sample is at t = 0, where the first integration starts.
        if self.core.borrow().first_sample_due() {
            self.take_sample(0.0, q, dq);
        }
    }

    fn next_sample(&self, _t: f64) -> Option<f64> {
        self.core.borrow().next_sample()
    }

    fn sample(&mut self, t: f64, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) {
        self.take_sample(t, q, dq);
    }

    /// Single support ends every step (at the heel strike), in either cycle: its loop moves the
    /// device's records and role on.
    fn step_completed(&mut self, duration: f64) {
        self.human.step_completed(duration);
        self.core.borrow_mut().step_completed(duration);
    }
}
