//! The device in double support (docs/prosthesis.md, "Double support"): both feet on the
//! ground, the human keeping those of the intact double support's outputs that are on its own
//! joints, the device's torque an exogenous force.
//!
//! With both feet rolling, `D q̈ + b = B u + F + Jᵀλ` and `J q̈ + J̇ q̇ = 0` (λ the trailing
//! foot's force, F the device's generalised force). The unknowns are q̈ (6), λ (2) and the
//! human's three torques: eleven. The equations are the dynamics (6), the rolling constraint
//! (2), the hip's commanded acceleration, and the human's joint outputs as the intact double
//! support commands them (q̈ₖ of its plan q̈*, [`HumanDoubleSupport::planned`]). With the
//! prosthesis in stance (the leading leg) two joint outputs are the human's and the system is
//! square; with the prosthesis trailing one is, and the last equation is the intact double
//! support's rule for sharing the load (the trailing foot's force parallel to the total), with
//! the total of its plan, so that it stays linear. With the intact torques as F (the oracle)
//! the plan itself solves all eleven: the intact walk.

use crate::closed_loop::HumanLoop;
use crate::controller::DeviceController;
use crate::core::{DeviceCore, SampleInputs};
use crate::execution::ProstheticError;
use crate::observation::{
    LegRole, Torque, device_joints, device_torque, generalised_force, human_joints,
};
use biped_control::hzd::double_support::{DoubleSupportController, DoubleSupportError};
use biped_hybrid::{ClosedLoop, ConstrainedLoop};
use biped_model::{HumanModel, Model};
use nalgebra::{SMatrix, SVector, Vector2};
use std::cell::RefCell;

/// The human side of double support: a double-support closed loop whose plan (its q̈) and
/// output joints the device's loop keeps where they are the human's.
pub trait HumanDoubleSupport: ConstrainedLoop<6, Error = DoubleSupportError> {
    /// The joints whose angles the intact double support's outputs hold.
    fn output_joints(&self) -> &[usize];
}

impl<const K: usize, T: biped_control::hzd::double_support::CurveTerms<3>> HumanDoubleSupport
    for DoubleSupportController<'_, HumanModel, 3, K, T>
{
    fn output_joints(&self) -> &[usize] {
        &self.motion.joints
    }
}

impl HumanDoubleSupport for biped_variability::two_domain::DrawingDoubleSupport<'_, '_, '_> {
    fn output_joints(&self) -> &[usize] {
        &self.controller.motion.joints
    }
}

/// q̈ and the trailing foot's force of the human-prosthesis double support at one state.
#[derive(Clone, Copy, Debug)]
struct Solved {
    qdd: SVector<f64, 6>,
    trailing: Vector2<f64>,
}

/// A device controller on one leg of the human's double support `H`, on the walk's
/// [`DeviceCore`].
pub struct ProstheticDoubleSupport<'m, 'c, H, K: DeviceController> {
    model: &'m HumanModel,
    /// The human's double support.
    pub human: H,
    core: &'c RefCell<DeviceCore<'m, K>>,
}

impl<'m, 'c, H: HumanDoubleSupport, K: DeviceController> ProstheticDoubleSupport<'m, 'c, H, K> {
    /// The device of `core` on the human double support `human`.
    pub fn new(model: &'m HumanModel, human: H, core: &'c RefCell<DeviceCore<'m, K>>) -> Self {
        ProstheticDoubleSupport { model, human, core }
    }

    /// The intact double support's torques on all five joints at (q, q̇): its plan's inverse
    /// dynamics with its trailing force.
    fn intact_torques(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 5>, DoubleSupportError> {
        let qdd = self.human.acceleration(q, dq)?;
        let lambda = self.human.trailing_force(q, dq, &qdd)?;
        let (d, bias) = self.model.dynamics(q, dq);
        let j = self.model.swing_rolling_jacobian(q);
        let gamma = d * qdd + bias - j.transpose() * lambda;
        Ok(SVector::<f64, 5>::from_fn(|i, _| gamma[i + 1]))
    }

    /// The oracle's torques on the prosthetic joints in `role`, for a controller that reads
    /// them.
    fn intact(
        &self,
        core: &DeviceCore<'m, K>,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<Option<Torque>, ProstheticError> {
        if !core.needs_oracle() {
            return Ok(None);
        }
        let u = self.intact_torques(q, dq)?;
        let (k, a) = core.joints();
        Ok(Some(device_torque(u[k - 1], u[a - 1])))
    }

    /// q̈ and the trailing force at (q, q̇) with the device applying `torque` in `role`.
    fn solve(
        &self,
        role: LegRole,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        torque: &Torque,
    ) -> Result<Solved, ProstheticError> {
        let (m, r) = self.system(role, q, dq, torque)?;
        let sigma = self.human.progress(q);
        let x = m
            .lu()
            .solve(&r)
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .ok_or(ProstheticError::Singular { s: sigma })?;
        Ok(Solved {
            qdd: SVector::<f64, 6>::from_fn(|i, _| x[i]),
            trailing: Vector2::new(x[6], x[7]),
        })
    }

    /// The eleven equations at (q, q̇) with the device applying `torque` in `role`.
    fn system(
        &self,
        role: LegRole,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        torque: &Torque,
    ) -> Result<(SMatrix<f64, 11, 11>, SVector<f64, 11>), ProstheticError> {
        let plan = self.human.acceleration(q, dq)?;
        let trig = self.model.joint_trig(q);
        let (d, bias) = self.model.dynamics_with(&trig, q, dq);
        let (_, j, j_dot) = self.model.swing_rolling_kinematics_with(&trig, q, dq);
        let (_, jh, _) = self.model.hip_kinematics_with(&trig, q, dq);
        let force = generalised_force(role, torque);
        let (k, a) = device_joints(role);
        let human_joints = human_joints(role);
        // Unknowns: q̈ (0–5), λ (6, 7), the human's torques (8–10).
        let mut m = SMatrix::<f64, 11, 11>::zeros();
        let mut r = SVector::<f64, 11>::zeros();
        for row in 0..6 {
            for c in 0..6 {
                m[(row, c)] = d[(row, c)];
            }
            m[(row, 6)] = -j[(0, row)];
            m[(row, 7)] = -j[(1, row)];
            r[row] = force[row] - bias[row];
        }
        for (c, &h) in human_joints.iter().enumerate() {
            m[(h, 8 + c)] = -1.0;
        }
        for row in 0..2 {
            for c in 0..6 {
                m[(6 + row, c)] = j[(row, c)];
            }
            r[6 + row] = -j_dot[row];
        }
        // The hip's commanded acceleration, as planned.
        for c in 0..6 {
            m[(8, c)] = jh[(0, c)];
        }
        r[8] = (jh * plan)[0];
        let mut row = 9;
        for &out in self.human.output_joints() {
            if out == k || out == a || row > 10 {
                continue;
            }
            m[(row, out)] = 1.0;
            r[row] = plan[out];
            row += 1;
        }
        if row == 10 {
            // The load shared as the intact double support shares it: λ ∥ the plan's total.
            let total = self.model.ground_reaction_with(&trig, q, dq, &plan);
            m[(10, 6)] = total.y;
            m[(10, 7)] = -total.x;
            r[10] = 0.0;
        }
        Ok((m, r))
    }

    fn solve_applied(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<Solved, ProstheticError> {
        let core = self.core.borrow();
        let torque = core.applied(0.0, q, dq, || self.intact(&core, q, dq))?;
        self.solve(core.role(), q, dq, &torque)
    }

    /// The sample's inputs: both feet's forces under the torque held until now, as far as the
    /// device needs them, and the oracle's torques.
    fn sample_inputs(
        &self,
        core: &DeviceCore<'m, K>,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Option<SampleInputs> {
        let solved = core
            .needs_forces()
            .then(|| self.solve(core.role(), q, dq, &core.held()).ok())
            .flatten();
        let forces = solved.map(|s| {
            let total = self.model.ground_reaction(q, dq, &s.qdd);
            (total - s.trailing, s.trailing)
        });
        let prosthetic_grf = forces.map(|(leading, trailing)| match core.role() {
            LegRole::Stance => leading,
            LegRole::Swing => trailing,
        });
        let intact_torque = self.intact(core, q, dq).ok()?;
        Some(SampleInputs {
            prosthetic_grf,
            stance_grf: forces.map(|(leading, _)| leading),
            intact_torque,
        })
    }

    fn take_sample(&mut self, t: f64, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) {
        let inputs = self.sample_inputs(&self.core.borrow(), q, dq);
        self.core.borrow_mut().take_sample(t, q, dq, inputs);
    }
}

impl<H: HumanDoubleSupport, K: DeviceController> ClosedLoop<6>
    for ProstheticDoubleSupport<'_, '_, H, K>
{
    type Error = ProstheticError;

    fn acceleration(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 6>, ProstheticError> {
        Ok(self.solve_applied(q, dq)?.qdd)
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

    /// The step's end is single support's to tell the device ([`crate::ProstheticLoop`]).
    fn step_completed(&mut self, duration: f64) {
        self.human.step_completed(duration);
    }
}

impl<H: HumanDoubleSupport, K: DeviceController> ConstrainedLoop<6>
    for ProstheticDoubleSupport<'_, '_, H, K>
{
    fn trailing_force(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        _qdd: &SVector<f64, 6>,
    ) -> Result<Vector2<f64>, ProstheticError> {
        Ok(self.solve_applied(q, dq)?.trailing)
    }

    fn motion(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<biped_hybrid::ConstrainedMotion<6>, ProstheticError> {
        let s = self.solve_applied(q, dq)?;
        Ok(biped_hybrid::ConstrainedMotion {
            qdd: s.qdd,
            trailing_force: s.trailing,
        })
    }

    fn progress(&self, q: &SVector<f64, 6>) -> f64 {
        self.human.progress(q)
    }
}

/// The human's single support in a two-domain cycle, as a [`HumanLoop`].
impl HumanLoop for biped_variability::two_domain::DrawingSingleSupport<'_, '_, '_> {
    fn output_law(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        trig: &biped_model::JointTrig<6>,
    ) -> Option<biped_control::hzd::controller::JointOutputLaw<6, 5>> {
        self.controller.output_law(t, q, dq, trig)
    }
    fn intact_torques(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 5>, biped_control::hzd::controller::SingularDecoupling> {
        self.controller.intact_torques(t, q, dq)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::OracleController;
    use crate::core::DeviceCore;
    use crate::execution::Execution;
    use crate::limits::DeviceLimits;
    use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
    use biped_model::Subject;

    /// With the intact double support's own torques on the device's joints, the solve is the
    /// intact plan (q̈ and the trailing force), in either role, along the periodic double
    /// support.
    #[test]
    fn the_intact_torques_give_the_intact_plan() {
        let gait = TwoDomainGaitFixture::bundled(Subject::Average)
            .unwrap()
            .gait()
            .unwrap();
        let model = &gait.model;
        for role in [LegRole::Stance, LegRole::Swing] {
            let core = RefCell::new(
                DeviceCore::new(
                    model,
                    OracleController,
                    role,
                    Execution::Continuous,
                    DeviceLimits::NONE,
                )
                .unwrap(),
            );
            let l = ProstheticDoubleSupport::new(model, gait.double_controller(), &core);
            let (q, dq) = (gait.q_plus, gait.dq_plus);
            let plan = ClosedLoop::acceleration(&l.human, &q, &dq).unwrap();
            let lambda = l.human.trailing_force(&q, &dq, &plan).unwrap();
            let u = l.intact_torques(&q, &dq).unwrap();
            let (k, a) = device_joints(role);
            let tau = device_torque(u[k - 1], u[a - 1]);
            let s = l.solve(role, &q, &dq, &tau).unwrap();
            let e = (s.qdd - plan).amax();
            let f = (s.trailing - lambda).amax();
            assert!(e < 1e-8 * plan.amax().max(1.0), "{role:?}: q̈ off by {e}");
            assert!(f < 1e-8 * lambda.amax().max(1.0), "{role:?}: λ off by {f}");
            // A torque one N·m off moves the solution, and by little.
            let off = Torque {
                knee: tau.knee + 1.0,
                ankle: tau.ankle,
            };
            let s1 = l.solve(role, &q, &dq, &off).unwrap();
            let total = model.ground_reaction(&q, &dq, &plan);
            eprintln!(
                "{role:?}: 1 N·m at the knee moves q̈ by {:e}, λ by {:?} (λ = {:?}, leading {:?})",
                (s1.qdd - plan).amax(),
                s1.trailing - lambda,
                lambda,
                total - lambda
            );
            assert!((s1.qdd - plan).amax() > 1e-3, "the device's torque acts");
            // The loop through the device: ∂q̈/∂τ (the solve) times the oracle's ∂τ/∂q̇ (its
            // velocity feedback), by finite differences; a torque held for T is stable only
            // for T ρ < 2 (ρ its spectral radius).
            let h = 1e-6;
            let mut dqdd_dtau = SMatrix::<f64, 6, 2>::zeros();
            for (c, dt) in [(1.0, 0.0), (0.0, 1.0)].iter().enumerate() {
                let t = Torque {
                    knee: tau.knee + dt.0 * h,
                    ankle: tau.ankle + dt.1 * h,
                };
                let sp = l.solve(role, &q, &dq, &t).unwrap();
                dqdd_dtau.set_column(c, &((sp.qdd - s.qdd) / h));
            }
            let mut dtau_ddq = SMatrix::<f64, 2, 6>::zeros();
            for i in 0..6 {
                let mut v = dq;
                v[i] += h;
                let up = l.intact_torques(&q, &v).unwrap();
                let t = device_torque(up[k - 1], up[a - 1]);
                dtau_ddq[(0, i)] = (t.knee - tau.knee) / h;
                dtau_ddq[(1, i)] = (t.ankle - tau.ankle) / h;
            }
            let loop_gain = dqdd_dtau * dtau_ddq;
            let rho = loop_gain
                .complex_eigenvalues()
                .iter()
                .map(|z| z.norm())
                .fold(0.0, f64::max);
            eprintln!("{role:?}: the held torque's velocity loop, spectral radius {rho:e} /s");
        }
    }

    /// The eleven equations determine the motion all along the periodic double support (the
    /// intact walk, which the continuous oracle walks), in either role: their smallest singular value relative to the
    /// largest, rows and columns scaled to unit size, stays far from zero (printed).
    #[test]
    fn the_double_support_system_along_the_periodic_double_support() {
        use biped_variability::two_domain::TwoDomainWalkSpec;
        let gait = TwoDomainGaitFixture::bundled(Subject::Average)
            .unwrap()
            .gait()
            .unwrap();
        let model = &gait.model;
        // The intact walk's first step (the continuous oracle walks it: tests/oracle.rs).
        let spec = TwoDomainWalkSpec::new(&gait, None, 1).recorded();
        let intact = biped_variability::two_domain::walk_two_domain(&spec);
        for role in [LegRole::Stance, LegRole::Swing] {
            let core = RefCell::new(
                DeviceCore::new(
                    model,
                    OracleController,
                    role,
                    Execution::Continuous,
                    DeviceLimits::NONE,
                )
                .unwrap(),
            );
            let l = ProstheticDoubleSupport::new(model, gait.double_controller(), &core);
            let tr = &intact.trajectories[0];
            let mut worst: f64 = f64::INFINITY;
            let mut line = String::new();
            for (i, t) in tr.t.iter().enumerate() {
                if *t > gait.double_support_duration {
                    break; // past the (nominal) lift-off: single support
                }
                let (q, dq) = (tr.q[i], tr.dq[i]);
                let u = l.intact_torques(&q, &dq).unwrap();
                let (k, a) = device_joints(role);
                let tau = device_torque(u[k - 1], u[a - 1]);
                let (mut m, _) = l.system(role, &q, &dq, &tau).unwrap();
                for r in 0..11 {
                    let n = m.row(r).norm();
                    m.row_mut(r).scale_mut(1.0 / n);
                }
                for c in 0..11 {
                    let n = m.column(c).norm();
                    m.column_mut(c).scale_mut(1.0 / n);
                }
                let sv = m.singular_values();
                let ratio = sv.min() / sv.max();
                worst = worst.min(ratio);
                if i % 2 == 0 {
                    line += &format!(" t={t:.3}:{ratio:.1e}");
                }
            }
            eprintln!("{role:?}: worst {worst:.1e};{line}");
            assert!(worst > 1e-7, "{role:?}: near-singular ({worst:e})");
        }
    }
}
