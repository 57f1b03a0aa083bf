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
    /// A gait file could not be read.
    #[error(transparent)]
    Fixture(#[from] biped_control::human::fixture::FixtureError),
    /// A gait could not be designed or confirmed.
    #[error(transparent)]
    Design(#[from] biped_control::human::design::GaitDesignError),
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
    /// A preset is unknown, or one of its files cannot be used.
    #[error(transparent)]
    Preset(#[from] biped_variability::PresetError),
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
    /// A request refused for what it says: an option that does not apply, a count or setting
    /// out of its range, options that do not go together.
    #[error("{0}")]
    Usage(String),
    /// A valid request that failed while it ran (a thread pool, a signal handler, a sweep
    /// folder without the points asked for, a walk with nothing to show).
    #[error("{0}")]
    Failed(String),
    /// A computed output is NaN or infinite: it is never printed as a result.
    #[error(
        "`{output}` is not finite ({value}): the input is too large for f64 arithmetic \
         (use smaller magnitudes)"
    )]
    NotFinite {
        /// Which output, with its position (`dq_plus[0]`, `mass_matrix[1][2]`).
        output: String,
        /// The value computed.
        value: f64,
    },
    /// Standard output was closed by its reader (a pipe into `head`): the program stops
    /// quietly with exit status 141 (128 + SIGPIPE), as a program killed by SIGPIPE would.
    #[error("standard output is closed")]
    ClosedOutput,
    /// A finite input so large that an output computed from it is not finite.
    #[error(
        "{input} is too large: `{output}` computed from it is not finite ({value}) in f64 \
         arithmetic; use a smaller value"
    )]
    InputTooLarge {
        /// The input, as its flag (`` `--dq` entry 0 (1e308) ``, `` `--params` field `m_hip` ``).
        input: String,
        /// The first output that is not finite (`coriolis[0][0]`).
        output: String,
        /// Its value.
        value: f64,
    },
    /// A finite input outside its documented range.
    #[error("{input} = {value:?} is out of range: allowed {allowed}")]
    OutOfRange {
        /// Which input, quoted, with its position (`` `slope` ``, `` `guess` entry 2 ``).
        input: String,
        /// The value given.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A study's walk records (`walks.jsonl`) cannot be used: unreadable, or a record that is
    /// not a consistent, unedited walk of the study.
    #[error("cannot use walk records `{path}`: {reason}")]
    WalkRecords {
        /// The file.
        path: String,
        /// Why, with the line.
        reason: String,
    },
    /// A study folder cannot be used as asked (in use, another study, not empty).
    #[error("study folder `{path}`: {reason}")]
    StudyFolder {
        /// The folder (or its file).
        path: String,
        /// Why, and how to proceed.
        reason: String,
    },
    /// A run stopped by SIGTERM or SIGINT: no new walk started, the records written are kept,
    /// the lock released. The program exits with 128 + the signal's number.
    #[error(
        "stopped by {}: {kept}; continue with --resume",
        signal_name(*signal)
    )]
    Interrupted {
        /// The signal's number.
        signal: i32,
        /// What was kept, in words.
        kept: String,
    },
}

impl LabError {
    /// Whether the request itself is refused for what it says, so that the caller must change
    /// it (the program exits with 2, as for the command line's own errors): a list of the wrong
    /// length or with an entry that is not a finite number, a value out of its range (counts,
    /// tolerances, slopes, guesses, model parameters, sweep axes and settings), a finite value
    /// too large for f64 arithmetic, an option that does not apply or options that do not go
    /// together, folders given to `merge` that are not parts of one run.
    ///
    /// Everything else is a failure of a valid request while it ran (the program exits with
    /// 1): a file that cannot be read, parsed or written (parameter files, sweep configs,
    /// recordings, gait and variability files, records), a results folder that cannot be used
    /// (in use, another run's, not empty without `--force`), records that do not check, a gait
    /// that cannot be designed or found, a walk or sweep with nothing to show — and the two
    /// stops that are not errors of the work: a closed output ([`LabError::ClosedOutput`]) and
    /// a signal ([`LabError::Interrupted`]).
    pub fn is_usage(&self) -> bool {
        match self {
            LabError::WrongLength { .. }
            | LabError::BadNumber { .. }
            | LabError::Params(_)
            | LabError::Usage(_)
            | LabError::NotFinite { .. }
            | LabError::InputTooLarge { .. }
            | LabError::OutOfRange { .. } => true,
            LabError::ParamsFile { .. }
            | LabError::NoGait(_)
            | LabError::Fixture(_)
            | LabError::Design(_)
            | LabError::Write { .. }
            | LabError::Variability(_)
            | LabError::Preset(_)
            | LabError::Read { .. }
            | LabError::Measure(_)
            | LabError::Failed(_)
            | LabError::ClosedOutput
            | LabError::WalkRecords { .. }
            | LabError::StudyFolder { .. }
            | LabError::Interrupted { .. } => false,
        }
    }
}

/// A signal's name, as a stopped run reports it.
pub fn signal_name(signal: i32) -> String {
    match signal {
        15 => "SIGTERM".into(),
        2 => "SIGINT".into(),
        n => format!("signal {n}"),
    }
}
