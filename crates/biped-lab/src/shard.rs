//! Which part of a study or a sweep a process runs ([`Shard`], `--shard i/n`): a leaf module,
//! so that the results store (`crate::store`) and the study (`crate::study`, which re-exports
//! it) both use it without depending on each other.

use crate::LabError;
use serde::{Deserialize, Serialize};

/// Which part of a study a process runs: walks with `index % count == part − 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based part.
    pub part: usize,
    /// Number of parts.
    pub count: usize,
}

/// A shard's text that is not `i/n` with 1 <= i <= n (the error of `Shard`'s `from_str`).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`--shard {text}`: expected i/n with 1 <= i <= n")]
pub struct ShardParseError {
    /// The text given.
    pub text: String,
}

impl std::str::FromStr for Shard {
    type Err = ShardParseError;
    fn from_str(text: &str) -> Result<Self, ShardParseError> {
        let bad = || ShardParseError {
            text: text.to_string(),
        };
        let (a, b) = text.split_once('/').ok_or_else(bad)?;
        let (part, count): (usize, usize) = (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        );
        let shard = Shard { part, count };
        shard.validate().map_err(|_| bad())?;
        Ok(shard)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.part, self.count)
    }
}

impl Shard {
    /// `1 <= part <= count`.
    pub fn validate(&self) -> Result<(), LabError> {
        if self.part == 0 || self.count == 0 || self.part > self.count {
            return Err(LabError::Usage(format!(
                "`--shard {}/{}`: expected i/n with 1 <= i <= n",
                self.part, self.count
            )));
        }
        Ok(())
    }

    /// Whether walk `index` belongs to this shard.
    pub fn contains(&self, index: u64) -> bool {
        index % self.count as u64 == (self.part as u64).wrapping_sub(1)
    }

    /// How many of the walks `0..total` belong to this shard.
    pub fn len_of(&self, total: u64) -> u64 {
        let first = (self.part as u64).saturating_sub(1);
        if first >= total || self.count == 0 {
            0
        } else {
            (total - first - 1) / self.count as u64 + 1
        }
    }
}
