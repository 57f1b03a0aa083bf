//! The device of a walk or a study: how it is chosen and run (the `--prosthesis*` flags), and
//! how a study's walk ended with it (docs/prosthesis.md). A leaf the study and the walk report
//! both use.

use crate::error::LabError;
use biped_control::human::walk::WalkOutcome;
use biped_prosthesis::{Bundled, Device, DeviceLimits, Execution, LegRole};
use biped_variability::walk::WalkSpec;
use serde::{Deserialize, Serialize};

/// How the device of a walk or a study is chosen and run (the `--prosthesis*` flags). A study
/// keeps them in its spec (its identity: resume and merge refuse a folder of another device).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeviceOptions {
    /// A bundled controller's name or a controller file.
    pub controller: String,
    /// The sample rate \[Hz\]; `None`: continuous.
    pub rate_hz: Option<f64>,
    /// Latency \[samples\].
    pub latency: usize,
    /// The ratings' name (`osl`, `none`).
    pub limits: String,
    /// The prosthetic leg's role in the first step.
    pub first_role: LegRole,
    /// A fingerprint of the controller's parameters (a controller file's text), so that a
    /// study folder's identity changes with the file's content ([`Self::fingerprinted`]);
    /// empty until then.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub digest: String,
}

impl DeviceOptions {
    /// These options with [`Self::digest`] set: of a controller file, its text's hash; of a
    /// bundled controller, its name (its parameters are the program's).
    pub fn fingerprinted(mut self) -> Result<Self, LabError> {
        self.check()?;
        self.digest = if biped_prosthesis::BUNDLED_NAMES.contains(&self.controller.as_str()) {
            format!("bundled {}", self.controller)
        } else {
            let text = std::fs::read(&self.controller).map_err(|e| LabError::Read {
                path: self.controller.clone(),
                reason: e.to_string(),
            })?;
            format!("{:016x}", crate::hash::fnv1a64(&[&text]))
        };
        Ok(self)
    }

    /// One line naming the device and how it runs (a study's differences name it).
    pub fn describe(&self) -> String {
        let rate = self
            .rate_hz
            .map_or("continuous".to_string(), |r| format!("{r} Hz"));
        format!(
            "`{}` ({rate}, latency {}, limits {}, first in {}{})",
            self.controller,
            self.latency,
            self.limits,
            role_word(self.first_role),
            if self.digest.is_empty() {
                String::new()
            } else {
                format!(", {}", self.digest)
            }
        )
    }
    /// Whether the options can be run (the controller loads, the rate, latency and limits are
    /// in range): a usage error naming the flag otherwise.
    pub fn check(&self) -> Result<(), LabError> {
        self.resolve().map(|_| ())
    }

    /// Walk `spec` with the device these options describe.
    pub fn walk(&self, spec: &WalkSpec<'_>) -> Result<biped_prosthesis::DeviceWalk, LabError> {
        let (controller, execution, limits) = self.resolve()?;
        let d = self.device(&controller, execution, limits);
        biped_prosthesis::walk(spec, &d)
            .map_err(|e| LabError::Usage(format!("`--prosthesis-rate`: {e}")))
    }

    /// The device these options describe, with `controller` (from [`Self::resolve`]).
    pub(crate) fn device<'c>(
        &self,
        controller: &'c Bundled,
        execution: Execution,
        limits: DeviceLimits,
    ) -> Device<'c, Bundled> {
        Device {
            controller,
            execution,
            limits,
            first_role: self.first_role,
            measure_ground_reaction: false,
        }
    }

    /// The controller, its execution and its limits, checked (a usage error names the flag).
    pub(crate) fn resolve(&self) -> Result<(Bundled, Execution, DeviceLimits), LabError> {
        let controller = Bundled::load(&self.controller)
            .map_err(|e| LabError::Usage(format!("`--prosthesis`: {e}")))?;
        let execution = match self.rate_hz {
            Some(rate_hz) => Execution::Sampled {
                rate_hz,
                latency: self.latency,
            },
            None => Execution::Continuous,
        };
        let limits = DeviceLimits::named(&self.limits).ok_or_else(|| {
            LabError::Usage(format!(
                "`--prosthesis-limits {}`: allowed osl or none",
                self.limits
            ))
        })?;
        execution
            .check(&controller)
            .map_err(|e| LabError::Usage(format!("`--prosthesis-rate`: {e}")))?;
        Ok((controller, execution, limits))
    }
}

/// "stance" or "swing".
pub(crate) fn role_word(role: LegRole) -> &'static str {
    biped_prosthesis::role_name(role)
}

/// How a study's walk ended with the device (kept in its record, [`crate::study::WalkLine`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeviceOutcome {
    /// Whether it completed the study's steps.
    pub completed: bool,
    /// Steps completed.
    pub steps_completed: usize,
    /// What ended it: the failure kind, or the controller's or the loop's error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

impl DeviceOutcome {
    /// The outcome of a walk with the device.
    pub fn of(
        walk: Result<biped_prosthesis::DeviceWalk, biped_prosthesis::ExecutionError>,
    ) -> Self {
        match walk {
            Ok(w) => DeviceOutcome {
                completed: w.walk.record.outcome == WalkOutcome::Completed,
                steps_completed: w.walk.record.steps.len(),
                failure: match w.walk.record.outcome {
                    WalkOutcome::Completed => None,
                    WalkOutcome::Fell { failure, .. } => Some(format!("{failure:?}")),
                },
            },
            Err(e) => DeviceOutcome {
                completed: false,
                steps_completed: 0,
                failure: Some(e.to_string()),
            },
        }
    }
}
