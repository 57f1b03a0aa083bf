//! The experiment harness behind the `biped` command-line program.
//!
//! Each command is a plain function from validated inputs to a serialisable report, so the
//! program only parses arguments and prints; everything here is usable from other crates too.

pub mod adult;
pub mod animate;
pub mod cycles;
pub mod dfa;
pub mod eom;
pub mod error;
pub mod figure;
pub mod gait;
pub mod human_likeness;
pub mod impact;
pub mod input;
pub mod limits;
pub mod passive;
pub mod store;
pub mod study;
pub mod sweep;
pub mod variability;

pub use error::LabError;
