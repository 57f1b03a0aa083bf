//! The `biped` program end to end, in one test binary (the helpers that run it are
//! `biped_testkit::cli`): output fields, clear errors with a non-zero exit, study and sweep
//! folders, signals, pipes, presets and the reliability of every input.

use biped_testkit::cli;
use std::process::Output;

/// The program under test.
pub(crate) const BIPED: &str = env!("CARGO_BIN_EXE_biped");

/// Run `biped args`.
pub(crate) fn biped(args: &[&str]) -> Output {
    cli::run(BIPED, args)
}

pub(crate) use biped_testkit::cli::json;

mod clock;
mod double_support;
mod exit_status;
mod human_likeness;
mod model;
mod pipes;
mod presets;
mod prosthesis;
mod reliability_counts;
mod reliability_input;
mod signals;
mod study;
mod study_folder;
mod sweep;
mod walks;
