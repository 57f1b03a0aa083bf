//! A powered knee-ankle prosthesis on one leg of the variable human walker (docs/prosthesis.md).
//!
//! The paper built its model for "preliminary testing of a powered above-knee prosthesis to
//! check that the proposed prosthesis controller does not destabilize the human-prosthesis
//! system". This crate is that screen's seam: a [`DeviceController`] sees a typed
//! [`Observation`] of its own leg (SI units, biomechanical signs, read through the leg's
//! [`LegRole`], which flips at every step) and returns a [`Torque`]; the [`ProstheticLoop`]
//! keeps the human's outputs on the hip and the intact leg with the intact gait's commanded
//! motion (versions 1–3 included) and applies the device's torque, saturated to its
//! [`DeviceLimits`], as an exogenous generalised force, sampled as on hardware or continuously
//! ([`Execution`]). [`walk()`] walks it through the project's one walker.
//!
//! ```no_run
//! use biped_control::human::gait::Gait;
//! use biped_model::Subject;
//! use biped_prosthesis::{Bundled, Device, walk};
//! use biped_variability::WalkSpec;
//!
//! let gait = Gait::bundled(Subject::Average).unwrap();
//! let controller = Bundled::load("passive").unwrap();
//! let w = walk(&WalkSpec::new(&gait, None, 20), &Device::new(&controller)).unwrap();
//! println!("{:?} after {} steps", w.walk.record.outcome, w.walk.record.steps.len());
//! ```

mod bundled;
mod closed_loop;
mod controller;
mod controllers;
mod core;
mod double_support;
mod error;
mod execution;
mod fit;
mod fsm;
mod impedance;
mod limits;
mod observation;
mod phase;
mod record;
mod walk;

pub use bundled::{BUNDLED_NAMES, Bundled, BundledState};
pub use closed_loop::{
    DEFAULT_RATE_HZ, DeviceStep, Execution, ExecutionError, HumanLoop, MAX_LATENCY,
    ProstheticError, ProstheticLoop, RATE_RANGE_HZ, role_name,
};
pub use controller::DeviceController;
pub use controllers::{OracleController, PassiveController, ZeroController};
pub use core::DeviceCore;
pub use double_support::{HumanDoubleSupport, ProstheticDoubleSupport};
pub use error::LoadError;
pub use fit::{TraceSample, fit_fsm, fit_thigh_phase, intact_trace};
pub use fsm::{FsmMode, FsmState, OslFsm, StateImpedance, Transitions};
pub use impedance::Impedance;
pub use limits::{DeviceLimits, OSL_CONTINUOUS_TORQUE, OSL_PEAK_TORQUE, OSL_SPEED};
pub use observation::{
    Joint, LegRole, Observation, Oracle, Torque, device_joints, device_torque, flipped,
    generalised_force, human_joints, leg_joints, shank_load,
};
pub use phase::{
    Cosine, Fourier, MAX_HARMONICS, PhaseEstimator, PhaseJoint, PhaseState, ThighPhase,
    part_of_stride,
};
pub use walk::{Device, DeviceWalk, SAMPLED_METHOD, walk, walk_two_domain};
