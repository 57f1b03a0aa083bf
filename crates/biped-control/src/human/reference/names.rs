//! The speed classes, joints and the reference errors.

use super::{CSV_HEADER, SAMPLES};

use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// The five speed classes of Schwartz et al. (2008), by dimensionless walking speed.
/// `Free` is the self-selected speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum SpeedClass {
    /// Very slow walking.
    VerySlow,
    /// Slow walking.
    Slow,
    /// Self-selected speed.
    Free,
    /// Fast walking.
    Fast,
    /// Very fast walking.
    VeryFast,
}

impl SpeedClass {
    /// All classes, slowest first.
    pub const ALL: [SpeedClass; 5] = [
        SpeedClass::VerySlow,
        SpeedClass::Slow,
        SpeedClass::Free,
        SpeedClass::Fast,
        SpeedClass::VeryFast,
    ];

    /// The name used in the data (`VerySlow`, `Slow`, `Free`, `Fast`, `VeryFast`).
    pub fn name(self) -> &'static str {
        match self {
            SpeedClass::VerySlow => "VerySlow",
            SpeedClass::Slow => "Slow",
            SpeedClass::Free => "Free",
            SpeedClass::Fast => "Fast",
            SpeedClass::VeryFast => "VeryFast",
        }
    }

    pub(super) fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for SpeedClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a speed class or joint.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {kind} `{name}` (expected one of {expected})")]
pub struct ParseNameError {
    /// What was being parsed (`speed class`, `joint`).
    pub kind: &'static str,
    /// The offending text.
    pub name: String,
    /// The accepted names, in words.
    pub expected: &'static str,
}

impl FromStr for SpeedClass {
    type Err = ParseNameError;

    /// The data's names, case-insensitively (`Free`, `free`, `VERYSLOW`, …).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        SpeedClass::ALL
            .into_iter()
            .find(|c| c.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| ParseNameError {
                kind: "speed class",
                name: s.to_owned(),
                expected: "VerySlow, Slow, Free, Fast, VeryFast",
            })
    }
}

/// A sagittal-plane angle of the reference set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Joint {
    /// Hip flexion (+), thigh relative to pelvis.
    Hip,
    /// Knee flexion (+).
    Knee,
    /// Ankle dorsiflexion (+).
    Ankle,
    /// Pelvis anterior tilt (+), relative to the laboratory.
    Pelvis,
}

impl Joint {
    /// All joints.
    pub const ALL: [Joint; 4] = [Joint::Hip, Joint::Knee, Joint::Ankle, Joint::Pelvis];

    /// Short name (`Hip`, `Knee`, `Ankle`, `Pelvis`).
    pub fn name(self) -> &'static str {
        match self {
            Joint::Hip => "Hip",
            Joint::Knee => "Knee",
            Joint::Ankle => "Ankle",
            Joint::Pelvis => "Pelvis",
        }
    }

    /// The variable's name in the data (`HipAngles`, `KneeAngles`, `AnkleAngles`,
    /// `PelvisAngles`).
    pub fn variable(self) -> &'static str {
        match self {
            Joint::Hip => "HipAngles",
            Joint::Knee => "KneeAngles",
            Joint::Ankle => "AnkleAngles",
            Joint::Pelvis => "PelvisAngles",
        }
    }

    pub(super) fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Joint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Joint {
    type Err = ParseNameError;

    /// Short or data name, case-insensitively (`Hip`, `knee`, `AnkleAngles`, …).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s_trim = s.trim();
        Joint::ALL
            .into_iter()
            .find(|j| {
                j.name().eq_ignore_ascii_case(s_trim) || j.variable().eq_ignore_ascii_case(s_trim)
            })
            .ok_or_else(|| ParseNameError {
                kind: "joint",
                name: s.to_owned(),
                expected: "Hip, Knee, Ankle, Pelvis (or HipAngles, …)",
            })
    }
}

/// Errors reading the reference CSV; line numbers are 1-based, the header is line 1.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    /// The file could not be read.
    #[error("cannot read reference file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The first line is not [`CSV_HEADER`].
    #[error("line {line}: expected header `{CSV_HEADER}`, found `{found}`")]
    BadHeader {
        /// Line number.
        line: usize,
        /// The line as found.
        found: String,
    },
    /// A data line does not have five comma-separated fields.
    #[error("line {line}: expected 5 comma-separated fields, found {found}")]
    FieldCount {
        /// Line number.
        line: usize,
        /// Number of fields found.
        found: usize,
    },
    /// A numeric field does not parse, or is not finite.
    #[error("line {line}, field `{field}`: malformed number `{text}`")]
    MalformedNumber {
        /// Line number.
        line: usize,
        /// Column name (`gait_cycle_pct`, `mean_deg`, `sd_deg`).
        field: &'static str,
        /// The field as found.
        text: String,
    },
    /// The `speed_class` field is not a known class.
    #[error("line {line}, field `speed_class`: unknown speed class `{name}`")]
    UnknownClass {
        /// Line number.
        line: usize,
        /// The field as found.
        name: String,
    },
    /// The `variable` field is not one of the four sagittal angles.
    #[error("line {line}, field `variable`: unknown variable `{name}`")]
    UnknownVariable {
        /// Line number.
        line: usize,
        /// The field as found.
        name: String,
    },
    /// The percentage is not one of 0, 2, …, 100.
    #[error("line {line}, field `gait_cycle_pct`: {pct} is not one of 0, 2, …, 100")]
    BadPercent {
        /// Line number.
        line: usize,
        /// The value found.
        pct: f64,
    },
    /// A negative standard deviation.
    #[error("line {line}, field `sd_deg`: negative standard deviation {sd}")]
    NegativeSd {
        /// Line number.
        line: usize,
        /// The value found.
        sd: f64,
    },
    /// The same sample appears twice.
    #[error("line {line}: duplicate sample {class} {joint} at {pct} % (first on line {first})")]
    Duplicate {
        /// Line number of the repetition.
        line: usize,
        /// Line number of the first occurrence.
        first: usize,
        /// Speed class.
        class: SpeedClass,
        /// Joint.
        joint: Joint,
        /// Percentage of the gait cycle.
        pct: f64,
    },
    /// A curve is missing, entirely or in part.
    #[error(
        "missing curve {class} {joint}: {missing} of {SAMPLES} samples absent \
         (first missing at {first_missing_pct} %)"
    )]
    MissingCurve {
        /// Speed class.
        class: SpeedClass,
        /// Joint.
        joint: Joint,
        /// Number of absent samples.
        missing: usize,
        /// Percentage of the first absent sample.
        first_missing_pct: f64,
    },
}
