//! Errors of the results store's checks: a record, a configuration file, a file read.

/// Why a record does not belong to its run, or is not consistent or unedited (the error of
/// [`Record::verify`](super::Record::verify)): what is wrong, in words naming the field.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct RecordError(pub String);

/// Why a run's configuration file cannot be used (the error of
/// [`Kind::parse_config`](super::Kind::parse_config)).
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The text is not JSON of the configuration's shape.
    #[error("not a {what}: {source}")]
    Parse {
        /// What the file should be (`study record`, `sweep's config`).
        what: &'static str,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// The configuration is out of its ranges, or a field has the wrong form.
    #[error("not a {what}: {reason}")]
    Invalid {
        /// What the file should be.
        what: &'static str,
        /// Why, in words.
        reason: String,
    },
}

/// Why a file of a results folder could not be read ([`super::read_regular`]).
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The system's error.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A FIFO, device or folder, refused without reading it.
    #[error("{0}, not a regular file")]
    NotRegular(&'static str),
}
