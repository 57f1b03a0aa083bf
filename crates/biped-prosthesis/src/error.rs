//! Why a device controller could not be loaded.

/// Why a controller could not be loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// Neither a bundled name nor a readable file.
    #[error(
        "`{0}` is neither a bundled prosthesis controller (oracle, zero, passive, osl-fsm, osl-fsm-tuned, thigh-phase) nor a readable file: {1}"
    )]
    Unknown(String, String),
    /// The file is not a controller file (unknown or missing key, wrong type).
    #[error("prosthesis controller file {file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// What the parser said (it names the key).
        message: String,
    },
    /// A parameter outside its range.
    #[error("prosthesis controller parameter `{field}` = {value}: allowed {lo} to {hi}")]
    OutOfRange {
        /// The field, `joint.name`.
        field: String,
        /// Its value.
        value: f64,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
}
