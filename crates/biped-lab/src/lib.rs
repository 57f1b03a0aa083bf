//! The engine of the biped walking simulator's experiments: the Table I study, the results
//! store, the settings sweeps and their calibration, the human-likeness measures of a walk
//! against the adult reference, and the model inspections behind the `biped` program
//! (`biped-cli`), which only parses arguments, shows progress and prints. The Python package
//! (`biped-py`) calls the same functions.
//!
//! No command-line, progress-bar or rasteriser dependency: a long run reports through
//! [`progress::Progress`], figures are drawn as SVG by `biped-plot` and written as PNG only
//! with a renderer the caller gives ([`figures::Figures`]). SIGTERM and SIGINT stop a study or
//! a sweep cleanly once the caller has called [`store::signals::install`].
//!
//! Each command is a plain function from validated inputs to a serialisable report;
//! [`LabError::is_usage`] tells a refused request from a run that failed.

pub mod adult;
pub mod animate;
pub mod device;
pub mod dfa;
pub mod eom;
pub mod error;
pub mod figure;
pub mod figures;
pub mod gait;
pub mod hash;
pub mod human_likeness;
pub mod impact;
pub mod input;
pub mod limits;
pub mod passive;
pub mod progress;
pub mod prosthesis;
mod shard;
pub mod store;
pub mod strides;
pub mod study;
pub mod sweep;
pub mod two_domain;
pub mod variability;

pub use error::LabError;
pub use figures::Figures;
pub use progress::Progress;
