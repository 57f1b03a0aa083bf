//! Which commanded motion a walk follows: the designed periodic gait, or one of the paper's
//! three variability versions (Table I, docs/variability.md).

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The commanded motion of a walk. In files it is the number 0 (periodic), 1, 2 or 3, as the
/// study records and reports have always written it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(into = "u8", try_from = "u8")]
pub enum Version {
    /// The designed mean gait, without variability.
    Periodic,
    /// Version 1: variability without the correction polynomial.
    V1,
    /// Version 2: variability with the correction polynomial.
    V2,
    /// Version 3: version 2 with the reduced stance-ankle variability.
    V3,
}

/// A version that is not one of the allowed values.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("`{value}` is not a version: allowed {allowed}")]
pub struct VersionError {
    /// What was given.
    pub value: String,
    /// The allowed values, in words.
    pub allowed: &'static str,
}

impl Version {
    /// Every version, the periodic gait first.
    pub const ALL: [Version; 4] = [Version::Periodic, Version::V1, Version::V2, Version::V3];
    /// The paper's variability versions (those with a [`crate::VariabilityModel`]).
    pub const VARIABILITY: [Version; 3] = [Version::V1, Version::V2, Version::V3];

    /// The number written in files: 0 for the periodic gait, else 1, 2, 3.
    pub const fn number(self) -> u8 {
        match self {
            Version::Periodic => 0,
            Version::V1 => 1,
            Version::V2 => 2,
            Version::V3 => 3,
        }
    }

    /// Whether this is the periodic gait (no variability).
    pub const fn is_periodic(self) -> bool {
        matches!(self, Version::Periodic)
    }

    /// Parse a variability version, `1`, `2` or `3` (a study's `--versions`).
    pub fn parse_variability(text: &str) -> Result<Self, VersionError> {
        match text.parse() {
            Ok(v) if v != Version::Periodic => Ok(v),
            _ => Err(VersionError {
                value: text.to_string(),
                allowed: "1, 2, 3",
            }),
        }
    }
}

impl From<Version> for u8 {
    fn from(v: Version) -> u8 {
        v.number()
    }
}

impl TryFrom<u8> for Version {
    type Error = VersionError;

    fn try_from(n: u8) -> Result<Self, VersionError> {
        match n {
            0 => Ok(Version::Periodic),
            1 => Ok(Version::V1),
            2 => Ok(Version::V2),
            3 => Ok(Version::V3),
            n => Err(VersionError {
                value: n.to_string(),
                allowed: "0 (periodic), 1, 2, 3",
            }),
        }
    }
}

/// `periodic`, `1`, `2`, `3`: what [`FromStr`] reads.
impl fmt::Display for Version {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Version::Periodic => f.write_str("periodic"),
            v => write!(f, "{}", v.number()),
        }
    }
}

/// `periodic` (or `0`), `1`, `2`, `3`.
impl FromStr for Version {
    type Err = VersionError;

    fn from_str(text: &str) -> Result<Self, VersionError> {
        match text {
            "periodic" | "0" => Ok(Version::Periodic),
            "1" => Ok(Version::V1),
            "2" => Ok(Version::V2),
            "3" => Ok(Version::V3),
            _ => Err(VersionError {
                value: text.to_string(),
                allowed: "periodic, 1, 2, 3",
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn versions_are_numbers_in_files_and_names_in_text() {
        for v in Version::ALL {
            assert_eq!(serde_json::to_string(&v).unwrap(), v.number().to_string());
            assert_eq!(
                serde_json::from_str::<Version>(&v.number().to_string()).unwrap(),
                v
            );
            assert_eq!(v.to_string().parse::<Version>().unwrap(), v);
            assert_eq!(Version::try_from(v.number()).unwrap(), v);
        }
        assert_eq!(Version::Periodic.to_string(), "periodic");
        assert_eq!(Version::V3.to_string(), "3");
        assert!(serde_json::from_str::<Version>("4").is_err());
        assert_eq!(
            "9".parse::<Version>().unwrap_err().to_string(),
            "`9` is not a version: allowed periodic, 1, 2, 3"
        );
        assert_eq!(
            Version::parse_variability("periodic")
                .unwrap_err()
                .to_string(),
            "`periodic` is not a version: allowed 1, 2, 3"
        );
        assert_eq!(Version::parse_variability("2").unwrap(), Version::V2);
    }
}
