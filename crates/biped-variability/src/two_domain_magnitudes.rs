//! The two-domain walks' magnitudes (`fixtures/variability/double_support.toml`,
//! docs/double-support.md, "The adult point"): every walk with a finite double support takes its
//! preset's variability models with the hip's and both knees' magnitude scales multiplied by
//! these factors. They were chosen by the adult objective over a sweep of the two-domain walks,
//! whose provenance the file names; a sweep's two-domain points start from the preset's models
//! without them, so that the chosen point's walks are the shipped ones.

use crate::model::{ModelError, VariabilityModel};
use serde::{Deserialize, Serialize};

/// Where the multipliers came from.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MagnitudesProvenance {
    /// The objective that ranked the sweep: `adult` (`fixtures/calibration_objective.toml`).
    pub objective: String,
    /// The sweep config (in the repository).
    pub sweep: String,
    /// The chosen point's index in that sweep.
    pub point: usize,
}

/// The multipliers of the two-domain walks' magnitude scales.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TwoDomainMagnitudes {
    /// Multiplier of the hip's magnitude scale, every version.
    pub hip_scale: f64,
    /// Multiplier of both knees' magnitude scales, every version.
    pub knee_scale: f64,
    /// Where they came from.
    pub provenance: MagnitudesProvenance,
}

/// Largest multiplier (the sweep settings' range).
pub const MAX_SCALE: f64 = 4.0;

impl TwoDomainMagnitudes {
    /// The shipped file.
    pub fn bundled() -> Result<Self, ModelError> {
        Self::from_toml(
            include_str!("../data/variability/double_support.toml"),
            "fixtures/variability/double_support.toml",
        )
    }

    /// Parse and check `text` (named `path` in errors).
    pub fn from_toml(text: &str, path: &str) -> Result<Self, ModelError> {
        let m: TwoDomainMagnitudes = toml::from_str(text).map_err(|e| ModelError::File {
            path: path.into(),
            reason: e.to_string(),
        })?;
        for (field, value) in [("hip_scale", m.hip_scale), ("knee_scale", m.knee_scale)] {
            if !(value > 0.0 && value <= MAX_SCALE) {
                return Err(ModelError::OutOfRange {
                    field: field.into(),
                    value,
                    allowed: "0 < scale <= 4",
                });
            }
        }
        if m.provenance.objective != "adult" {
            return Err(ModelError::File {
                path: path.into(),
                reason: format!(
                    "`provenance.objective` = `{}`: allowed `adult`",
                    m.provenance.objective
                ),
            });
        }
        Ok(m)
    }

    /// `model` with its hip and knee magnitude scales multiplied (as the sweep settings
    /// `variability.hip_scale` and `variability.knee_scale` do).
    pub fn apply(&self, model: &VariabilityModel) -> VariabilityModel {
        let mut m = model.clone();
        let joints = m.joints_mut();
        joints[0].magnitude_scale *= self.hip_scale;
        for k in [1, 2] {
            joints[k].magnitude_scale *= self.knee_scale;
        }
        m
    }
}
