//! The device's side of the loop, shared by every domain of a walk (docs/prosthesis.md, "The
//! closed loop"): the controller and its state, the leg's role, the sample clock, the torque
//! held between samples and the per-step records. Single support and double support each
//! have their own closed loop ([`crate::ProstheticLoop`], [`crate::ProstheticDoubleSupport`]),
//! both reading and sampling the one core, so a walk's device state runs through its domains.

use crate::controller::DeviceController;
use crate::execution::{Execution, ExecutionError, ProstheticError};
use crate::limits::DeviceLimits;
use crate::observation::{
    LegRole, Observation, Oracle, Torque, device_joints, flipped, leg_joints, shank_load,
};
use crate::record::DeviceStep;
use biped_model::{HumanModel, Model};
use nalgebra::{SVector, Vector2};
use std::collections::VecDeque;

/// The device of a walk: its controller, state, role, clock, held torque and records.
pub struct DeviceCore<'m, K: DeviceController> {
    model: &'m HumanModel,
    device: K,
    state: Option<K::State>,
    limits: DeviceLimits,
    execution: Execution,
    role: LegRole,
    steps_completed: usize,
    step_start: f64,
    next_sample: u64,
    held: Torque,
    pending: VecDeque<Torque>,
    current: DeviceStep,
    measure_ground_reaction: bool,
    /// One record per completed step.
    pub device_steps: Vec<DeviceStep>,
}

/// What a domain's closed loop gives the core at a sample: the prosthetic foot's and the
/// stance foot's ground forces under the torque held until then (when measured), and the
/// intact controller's torques on the prosthetic joints (for a controller that reads them).
pub(crate) struct SampleInputs {
    pub(crate) prosthetic_grf: Option<Vector2<f64>>,
    pub(crate) stance_grf: Option<Vector2<f64>>,
    pub(crate) intact_torque: Option<Torque>,
}

impl<'m, K: DeviceController> DeviceCore<'m, K> {
    /// `device` on the leg whose role in the first step is `first_role`, run as `execution`
    /// (checked: [`Execution::check`]) within `limits`.
    pub fn new(
        model: &'m HumanModel,
        device: K,
        first_role: LegRole,
        execution: Execution,
        limits: DeviceLimits,
    ) -> Result<Self, ExecutionError> {
        execution.check(&device)?;
        Ok(DeviceCore {
            model,
            device,
            state: None,
            limits,
            execution,
            role: first_role,
            steps_completed: 0,
            step_start: 0.0,
            next_sample: 0,
            held: Torque::default(),
            pending: VecDeque::new(),
            current: DeviceStep::new(first_role),
            measure_ground_reaction: false,
            device_steps: Vec::new(),
        })
    }

    /// With the stance foot's ground reaction measured at every sample for the records
    /// ([`DeviceStep::stance_grf_first_peak_bw`]).
    pub fn measuring_ground_reaction(mut self, measure: bool) -> Self {
        self.measure_ground_reaction = measure;
        self
    }

    /// The prosthetic leg's role in the current step.
    pub fn role(&self) -> LegRole {
        self.role
    }

    /// The record of the step under way (its samples so far).
    pub fn current_step(&self) -> &DeviceStep {
        &self.current
    }

    /// How the controller runs.
    pub fn execution(&self) -> Execution {
        self.execution
    }

    pub(crate) fn needs_oracle(&self) -> bool {
        self.device.needs_oracle()
    }

    /// Whether a sample needs the ground forces (the controller reads the load, or the
    /// records measure the stance foot's force).
    pub(crate) fn needs_forces(&self) -> bool {
        self.device.needs_load() || self.measure_ground_reaction
    }

    /// The torque held between samples.
    pub(crate) fn held(&self) -> Torque {
        self.held
    }

    /// The step time of the next sample (sampled mode).
    pub(crate) fn next_sample(&self) -> Option<f64> {
        match self.execution {
            Execution::Sampled { rate_hz, .. } => {
                Some(self.next_sample as f64 / rate_hz - self.step_start)
            }
            Execution::Continuous => None,
        }
    }

    /// Whether the walk's first sample (at t = 0) is still to be taken.
    pub(crate) fn first_sample_due(&self) -> bool {
        self.next_sample == 0 && matches!(self.execution, Execution::Sampled { .. })
    }

    /// The observation at (q, q̇) at step time `t`, the prosthetic foot's ground force `grf`
    /// where measured and the intact torques where computed.
    pub(crate) fn observe(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        grf: Option<Vector2<f64>>,
        intact_torque: Option<Torque>,
    ) -> Observation {
        let [knee, ankle, thigh] = leg_joints(self.role, q, dq);
        let load = grf.map(|f| shank_load(thigh.angle - knee.angle, &f));
        // The stance foot rolls: its contact point, under the centre of its arc, is the centre
        // of pressure.
        let cop = match self.role {
            LegRole::Stance => {
                let points = self.model.skeleton(q);
                Some(points[0].x - points[1].x)
            }
            LegRole::Swing => None,
        };
        Observation {
            t: self.step_start + t,
            t_in_step: t,
            step: self.steps_completed,
            role: self.role,
            knee,
            ankle,
            thigh,
            load,
            grf: grf.map(|f| [f.x, f.y]),
            cop,
            body_weight: self.model.total_mass() * self.model.gravity_field().norm(),
            body_mass: self.model.total_mass(),
            oracle: intact_torque.map(|intact_torque| Oracle {
                q: *q,
                dq: *dq,
                intact_torque,
            }),
        }
    }

    /// The torque applied at (q, q̇) at step time `t`: the held one (sampled), or the
    /// controller's at this state (continuous; `intact` gives the oracle's torques), saturated.
    pub(crate) fn applied(
        &self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        intact: impl FnOnce() -> Result<Option<Torque>, ProstheticError>,
    ) -> Result<Torque, ProstheticError> {
        let torque = match self.execution {
            Execution::Sampled { .. } => self.held,
            Execution::Continuous => {
                let obs = self.observe(t, q, dq, None, intact()?);
                let state = match &self.state {
                    Some(s) => s.clone(),
                    None => self.device.start(&obs),
                };
                self.limits.saturate(&self.device.torque(&state, &obs)).0
            }
        };
        if torque.is_finite() {
            Ok(torque)
        } else {
            Err(ProstheticError::NonFiniteTorque {
                controller: self.device.name().to_string(),
                step: self.steps_completed,
                t: self.step_start + t,
            })
        }
    }

    /// Call the controller at the sample at step time `t` and hold its torque (`inputs`:
    /// `None` when the forces or the oracle could not be evaluated, which the next evaluation
    /// reports through a non-finite torque).
    pub(crate) fn take_sample(
        &mut self,
        t: f64,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        inputs: Option<SampleInputs>,
    ) {
        let Execution::Sampled { rate_hz, latency } = self.execution else {
            return;
        };
        let dt = 1.0 / rate_hz;
        let Some(inputs) = inputs else {
            self.held = Torque {
                knee: f64::NAN,
                ankle: f64::NAN,
            };
            return;
        };
        if self.measure_ground_reaction
            && let Some(f) = inputs.stance_grf
        {
            let weight = self.model.total_mass() * self.model.gravity_field().norm();
            self.current.track_first_peak(f.y / weight);
        }
        let grf = inputs.prosthetic_grf.filter(|_| self.device.needs_load());
        let obs = self.observe(t, q, dq, grf, inputs.intact_torque);
        let state = self.state.get_or_insert_with(|| self.device.start(&obs));
        self.device.update(state, &obs);
        let commanded = self.device.torque(state, &obs);
        let mode = self.device.mode(state);
        let (torque, saturated) = self.limits.saturate(&commanded);
        self.pending.push_back(torque);
        let applied = if self.pending.len() > latency {
            self.pending.pop_front().unwrap_or_default()
        } else {
            Torque::default()
        };
        self.held = applied;
        self.current
            .record_sample(&self.limits, applied, &obs, saturated, mode, dt);
        self.next_sample += 1;
    }

    /// A step of `duration` ended: the records move on and the role flips.
    pub(crate) fn step_completed(&mut self, duration: f64) {
        self.role = flipped(self.role);
        let done = std::mem::replace(&mut self.current, DeviceStep::new(self.role));
        self.device_steps.push(done);
        self.steps_completed += 1;
        self.step_start += duration;
    }

    /// The device's records: every completed step's, then the failed step's when the walk fell
    /// (one more than completed steps, as the draws).
    pub fn into_steps(self, fell: bool) -> Vec<DeviceStep> {
        let mut steps = self.device_steps;
        if fell {
            steps.push(self.current);
        }
        steps
    }

    /// The prosthetic joints' coordinates in the current role.
    pub(crate) fn joints(&self) -> (usize, usize) {
        device_joints(self.role)
    }
}
