//! The one error type of the crate: every measure checks its input and says what is wrong.

/// Why a measure could not be computed. Each variant names the input (`what`) and the
/// condition it broke, with the allowed range where there is one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeasureError {
    /// Fewer values than the measure needs.
    #[error("`{what}`: {len} values, at least {min} needed")]
    TooShort {
        /// Which input.
        what: &'static str,
        /// How many values it has.
        len: usize,
        /// How many are needed.
        min: usize,
    },
    /// A NaN or infinite value.
    #[error("`{what}`: value at index {index} is not finite (must be a finite number)")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// 0-based index of the value.
        index: usize,
    },
    /// A value that must be > 0 (a duration, an interval) is ≤ 0.
    #[error("`{what}`: value at index {index} is not positive (must be > 0)")]
    NotPositive {
        /// Which input.
        what: &'static str,
        /// 0-based index of the value.
        index: usize,
    },
    /// Inputs that must pair up value by value have different lengths.
    #[error("`{what}`: {found} values, expected {expected} (one per value of the first input)")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// A line of a text file could not be read.
    #[error("line {line}: {message}")]
    Parse {
        /// 1-based line number.
        line: usize,
        /// What is wrong on it.
        message: String,
    },
    /// An input with no values at all.
    #[error("`{what}` is empty (at least one value needed)")]
    Empty {
        /// Which input.
        what: &'static str,
    },
    /// The requested column does not exist.
    #[error("column {column} requested, the file has {columns} (allowed 1..={columns})")]
    BadColumn {
        /// The 1-based column asked for.
        column: usize,
        /// How many columns the file has.
        columns: usize,
    },
    /// All values are equal, so a normalised measure (autocorrelation, DFA) is undefined.
    #[error("`{what}`: all values are equal (zero variance), the measure is undefined")]
    ZeroVariance {
        /// Which input.
        what: &'static str,
    },
    /// Sample times that must increase strictly do not.
    #[error("`{what}`: value at index {index} is not above the one before (must increase)")]
    NotAscending {
        /// Which input.
        what: &'static str,
        /// 0-based index of the first value out of order.
        index: usize,
    },
    /// An interval whose end is not after its start.
    #[error("`{what}`: interval {start}..{end} is empty or reversed (need finite start < end)")]
    BadInterval {
        /// Which interval.
        what: &'static str,
        /// Its start.
        start: f64,
        /// Its end.
        end: f64,
    },
    /// DFA found no fluctuation at all around the box trends at one box size (the profile is
    /// exactly linear in every box), so ln F(n) is undefined.
    #[error("DFA: zero fluctuation at box size {box_size} (F(n) must be > 0)")]
    ZeroFluctuation {
        /// The box size \[samples\].
        box_size: usize,
    },
    /// A DFA box size outside the allowed range.
    #[error("DFA box size {size} outside {min}..={max}")]
    BoxSize {
        /// The box size \[samples\].
        size: usize,
        /// Smallest allowed.
        min: usize,
        /// Largest allowed (the series length).
        max: usize,
    },
    /// The values are finite but so large that the result overflows `f64`.
    #[error("`{what}`: values too large, the result overflows f64")]
    Overflow {
        /// Which input.
        what: &'static str,
    },
    /// A curve never crosses the threshold where it must (e.g. no toe-off).
    #[error("`{what}`: no crossing below {threshold} after {from_percent} % of the cycle")]
    NoCrossing {
        /// Which curve.
        what: &'static str,
        /// The threshold.
        threshold: f64,
        /// Where the search started \[% of cycle\].
        from_percent: f64,
    },
}

/// Checks that every value is finite.
pub(crate) fn check_finite(what: &'static str, x: &[f64]) -> Result<(), MeasureError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(MeasureError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// Checks that there are at least `min` values.
pub(crate) fn check_len(what: &'static str, x: &[f64], min: usize) -> Result<(), MeasureError> {
    if x.len() < min {
        Err(MeasureError::TooShort {
            what,
            len: x.len(),
            min,
        })
    } else {
        Ok(())
    }
}
