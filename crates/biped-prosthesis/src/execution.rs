//! How a device controller is run (sampled or continuous), and why a device could not be run
//! or its loop could not give q̈: the leaf every loop module uses.

use crate::controller::DeviceController;
use biped_control::hzd::controller::SingularDecoupling;
use serde::Serialize;

/// How the device controller is run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum Execution {
    /// As on hardware: called every 1/`rate_hz` s from the walk's start, its torque applied
    /// `latency` samples later and held between samples; the integration restarts at every
    /// sample.
    Sampled {
        /// Sample rate \[Hz\].
        rate_hz: f64,
        /// Delay of the torque, in samples.
        latency: usize,
    },
    /// The torque at every evaluation of the dynamics (exact; stateless controllers only).
    Continuous,
}

/// The default sample rate \[Hz\] (the Open-Source Leg's control loop, docs/prosthesis.md).
pub const DEFAULT_RATE_HZ: f64 = 200.0;
/// Allowed sample rates \[Hz\].
pub const RATE_RANGE_HZ: (f64, f64) = (1.0, 100_000.0);
/// The largest latency \[samples\].
pub const MAX_LATENCY: usize = 1000;

/// Why a device could not be run as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExecutionError {
    /// The rate is outside its range.
    #[error("prosthesis rate {0} Hz: allowed 1 to 100000 Hz, or `continuous`")]
    Rate(f64),
    /// The latency is too long.
    #[error("prosthesis latency {0} samples: allowed 0 to 1000")]
    Latency(usize),
    /// A controller with state in continuous mode.
    #[error("prosthesis controller `{0}` has modes or state: it runs sampled only")]
    ContinuousNeedsStateless(String),
}

impl Execution {
    /// Checked against its ranges and against `controller`.
    pub fn check<K: DeviceController>(&self, controller: &K) -> Result<(), ExecutionError> {
        match *self {
            Execution::Sampled { rate_hz, latency } => {
                if !(rate_hz >= RATE_RANGE_HZ.0 && rate_hz <= RATE_RANGE_HZ.1) {
                    return Err(ExecutionError::Rate(rate_hz));
                }
                if latency > MAX_LATENCY {
                    return Err(ExecutionError::Latency(latency));
                }
                Ok(())
            }
            Execution::Continuous if !controller.is_stateless() => Err(
                ExecutionError::ContinuousNeedsStateless(controller.name().to_string()),
            ),
            Execution::Continuous => Ok(()),
        }
    }
}

/// Why the human-prosthesis closed loop could not give q̈.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProstheticError {
    /// The human's outputs (its decoupling) are singular.
    #[error(transparent)]
    Human(#[from] SingularDecoupling),
    /// The human's double support could not be evaluated.
    #[error(transparent)]
    DoubleSupport(#[from] biped_control::hzd::double_support::DoubleSupportError),
    /// The device controller returned a torque that is not finite.
    #[error(
        "prosthesis controller `{controller}` returned a non-finite torque at step {step}, t = {t} s"
    )]
    NonFiniteTorque {
        /// The controller's name.
        controller: String,
        /// Steps completed before.
        step: usize,
        /// Time since the walk began \[s\].
        t: f64,
    },
    /// The outputs, the unactuated row and the device's rows do not determine q̈.
    #[error("human-prosthesis closed loop singular at s = {s}")]
    Singular {
        /// Phase.
        s: f64,
    },
}
