//! Running the `biped` program from a test: a command line, its JSON, a refusal and a fresh
//! folder. A library cannot name the program itself, so every function takes its path, which
//! Cargo gives the caller's integration tests as `env!("CARGO_BIN_EXE_biped")`.

use std::ffi::OsStr;
use std::path::PathBuf;
use std::process::{Command, Output};

/// Run the program at `exe` with `args` and wait for it, capturing its output.
pub fn run<A: AsRef<OsStr>>(exe: &str, args: &[A]) -> Output {
    Command::new(exe).args(args).output().expect("biped runs")
}

/// What the run wrote to stderr.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Assert that the run succeeded (the message shows its stderr) and return its stderr.
#[track_caller]
pub fn ok(out: &Output) -> String {
    let e = stderr(out);
    assert!(out.status.success(), "failed: {e}");
    e
}

/// Assert that the run succeeded and parse its stdout as JSON (`--json`).
#[track_caller]
pub fn json(out: &Output) -> serde_json::Value {
    ok(out);
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// Assert that the run was refused with a clear message: a non-zero exit, no panic, and every
/// one of `needles` in stderr. Returns the stderr.
#[track_caller]
pub fn refused(out: &Output, needles: &[&str]) -> String {
    let e = stderr(out);
    assert!(!out.status.success(), "should have failed: {e}");
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "`{n}` not in: {e}");
    }
    e
}

/// A fresh empty folder `biped-{name}-{pid}` in the system's temporary folder (an earlier one
/// of the same name is removed first). Names must be unique within a test binary.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("biped-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}
