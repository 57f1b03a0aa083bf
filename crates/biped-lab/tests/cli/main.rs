//! The `biped` program end to end: output fields, and clear errors with a non-zero exit.

use std::process::{Command, Output};

pub(crate) fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped"))
        .args(args)
        .output()
        .expect("biped runs")
}

pub(crate) fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

mod model;
mod pipes;
mod presets;
mod signals;
mod study;
mod walks;
