//! Errors of the harness: each names the offending input and what is allowed.

use biped_model::ParamError;

/// Everything that can go wrong between the command line and a result.
#[derive(Debug, thiserror::Error)]
pub enum LabError {
    /// A vector argument has the wrong number of entries.
    #[error("`{field}` has {got} entries but model `{model}` needs {expected}")]
    WrongLength {
        /// Argument name.
        field: &'static str,
        /// Model name.
        model: &'static str,
        /// Entries needed.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// A number could not be parsed or is not finite.
    #[error("`{field}` entry {index} is `{text}`: expected a finite number")]
    BadNumber {
        /// Argument name.
        field: &'static str,
        /// Zero-based position in the list.
        index: usize,
        /// What was given.
        text: String,
    },
    /// A parameter file could not be read or parsed.
    #[error("cannot use parameter file `{path}`: {reason}")]
    ParamsFile {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// Parameters outside their allowed ranges.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// No periodic gait could be found.
    #[error("no periodic gait found: {0}")]
    NoGait(String),
    /// A gait fixture could not be designed or read.
    #[error(transparent)]
    Fixture(#[from] biped_control::fixture::FixtureError),
    /// Writing a result.
    #[error("cannot write `{path}`: {reason}")]
    Write {
        /// Path.
        path: String,
        /// Why.
        reason: String,
    },
    /// A variability model could not be read or is out of range.
    #[error(transparent)]
    Variability(#[from] biped_variability::ModelError),
    /// A file could not be read.
    #[error("cannot read `{path}`: {reason}")]
    Read {
        /// Path.
        path: String,
        /// Why.
        reason: String,
    },
    /// A series could not be measured (too short, not finite, a bad line).
    #[error(transparent)]
    Measure(#[from] biped_measures::MeasureError),
    /// An option that does not apply to the chosen model.
    #[error("{0}")]
    Usage(String),
}
