//! What the device did over one step, read at its samples (docs/prosthesis.md, "Commands").

use crate::limits::DeviceLimits;
use crate::observation::{LegRole, Observation, Torque};
use serde::Serialize;

/// What the device did over one step (sampled mode: read at its samples).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DeviceStep {
    /// The prosthetic leg's role in the step.
    pub prosthesis_role: &'static str,
    /// Largest |applied torque| \[N·m\], \[knee, ankle\].
    pub device_peak_torque_nm: [f64; 2],
    /// Largest |joint speed| \[rad/s\], \[knee, ankle\].
    pub device_peak_speed_rad_s: [f64; 2],
    /// Net work of the applied torques, Σ τ ω Δt over the samples \[J\].
    pub device_net_work_j: f64,
    /// Time the commanded torque was clipped to the peak \[s\].
    pub time_saturated_s: f64,
    /// Σ τ² Δt per joint, for the stride-RMS torque \[N²·m²·s\].
    pub torque_squared_time: [f64; 2],
    /// Whether a joint left the limits' range.
    pub range_exceeded: bool,
    /// The state machine's modes in the order visited (consecutive repeats merged).
    pub modes: Vec<&'static str>,
    /// Samples taken in the step.
    pub samples: usize,
    /// The stance foot's vertical ground force at its first peak in the step, the first local
    /// maximum over the samples \[body weights\] (when the walk measures it:
    /// [`crate::Device::measure_ground_reaction`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stance_grf_first_peak_bw: Option<f64>,
    /// Whether the first peak has passed (the force fell after it).
    #[serde(skip)]
    first_peak_passed: bool,
}

impl DeviceStep {
    pub(crate) fn new(role: LegRole) -> Self {
        DeviceStep {
            prosthesis_role: role_name(role),
            device_peak_torque_nm: [0.0; 2],
            device_peak_speed_rad_s: [0.0; 2],
            device_net_work_j: 0.0,
            time_saturated_s: 0.0,
            torque_squared_time: [0.0; 2],
            range_exceeded: false,
            modes: Vec::new(),
            samples: 0,
            stance_grf_first_peak_bw: None,
            first_peak_passed: false,
        }
    }

    /// A sample: the applied torque `applied`, what the sensors read, whether the command
    /// was clipped and the controller's mode.
    pub(crate) fn record_sample(
        &mut self,
        limits: &DeviceLimits,
        applied: Torque,
        obs: &Observation,
        saturated: bool,
        mode: Option<&'static str>,
        dt: f64,
    ) {
        self.samples += 1;
        for (i, (tau, joint)) in [(applied.knee, obs.knee), (applied.ankle, obs.ankle)]
            .into_iter()
            .enumerate()
        {
            self.device_peak_torque_nm[i] = self.device_peak_torque_nm[i].max(tau.abs());
            self.device_peak_speed_rad_s[i] =
                self.device_peak_speed_rad_s[i].max(joint.velocity.abs());
            self.device_net_work_j += tau * joint.velocity * dt;
            self.torque_squared_time[i] += tau * tau * dt;
            let (lo, hi) = limits.range[i];
            if !(joint.angle >= lo && joint.angle <= hi) {
                self.range_exceeded = true;
            }
        }
        if saturated {
            self.time_saturated_s += dt;
        }
        if let Some(m) = mode
            && self.modes.last() != Some(&m)
        {
            self.modes.push(m);
        }
    }

    /// Take the stance foot's vertical force `fy` \[BW\] at a sample into the first peak.
    pub(crate) fn track_first_peak(&mut self, fy: f64) {
        if self.first_peak_passed || !fy.is_finite() {
            return;
        }
        match self.stance_grf_first_peak_bw {
            Some(peak) if fy < peak => self.first_peak_passed = true,
            _ => self.stance_grf_first_peak_bw = Some(fy),
        }
    }
}

/// "stance" or "swing".
pub fn role_name(role: LegRole) -> &'static str {
    match role {
        LegRole::Stance => "stance",
        LegRole::Swing => "swing",
    }
}
