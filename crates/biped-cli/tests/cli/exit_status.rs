//! The exit status (docs/usage.md, "Exit status"): 2 for a usage error (the command line
//! refused by clap, or a request the engine refuses for what it says), 1 for a run-time failure
//! of a valid request, 0 on success. The signals' statuses are in `signals.rs`, the closed
//! pipe's in `pipes.rs`.

use super::biped;
use biped_testkit::cli::{refused, temp_dir};

/// Assert that `args` are refused with `status` and every one of `needles` in stderr.
#[track_caller]
fn exits(status: i32, args: &[&str], needles: &[&str]) {
    let out = biped(args);
    let e = refused(&out, needles);
    assert_eq!(
        out.status.code(),
        Some(status),
        "`biped {}`: {e}",
        args.join(" ")
    );
}

#[test]
fn usage_errors_exit_with_2() {
    // The command line itself, refused by clap.
    exits(
        2,
        &["walk", "--subject", "average", "--no-such-flag"],
        &["--no-such-flag"],
    );
    exits(2, &["walk"], &["--subject"]);
    exits(2, &["walk", "--subject", "nobody"], &["nobody"]);
    exits(
        2,
        &["table1", "--resume", "--force"],
        &["--resume", "--force"],
    );
    // Values the engine refuses for what they are.
    exits(
        2,
        &["walk", "--subject", "average", "--steps", "0"],
        &["steps"],
    );
    exits(
        2,
        &["eom", "--model", "compass", "--q", "0.1", "--dq", "1,2"],
        &["`q` has 1 entries"],
    );
    exits(
        2,
        &["eom", "--model", "compass", "--q", "0.1,x", "--dq", "1,2"],
        &["`q` entry 1"],
    );
    exits(
        2,
        &["passive", "--model", "compass", "--slope", "1.2"],
        &["`slope`"],
    );
    let dir = temp_dir("exit-usage");
    let out = dir.join("study");
    exits(
        2,
        &[
            "table1",
            "--compare-presets",
            "--shard",
            "1/2",
            "--out",
            out.to_str().unwrap(),
        ],
        &["--compare-presets", "--shard"],
    );
    exits(
        2,
        &["table1", "--sims", "0", "--out", out.to_str().unwrap()],
        &["sims"],
    );
    assert!(!out.exists(), "nothing is written for a refused request");
}

#[test]
fn run_time_failures_exit_with_1() {
    let dir = temp_dir("exit-runtime");
    let missing = dir.join("missing.csv");
    exits(1, &["dfa", missing.to_str().unwrap()], &["missing.csv"]);
    let params = dir.join("missing.json");
    exits(
        1,
        &[
            "eom",
            "--model",
            "compass",
            "--q",
            "0.1,-0.2",
            "--dq",
            "1,2",
            "--params",
            params.to_str().unwrap(),
        ],
        &["missing.json"],
    );
    // A folder holding a file biped did not write: refused, with or without --force.
    let foreign = dir.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "mine").unwrap();
    for force in [false, true] {
        let mut args = vec!["table1", "--sims", "1", "--steps", "1", "--out"];
        args.push(foreign.to_str().unwrap());
        if force {
            args.push("--force");
        }
        exits(1, &args, &["notes.txt"]);
    }
    assert_eq!(
        std::fs::read_to_string(foreign.join("notes.txt")).unwrap(),
        "mine"
    );
    exits(
        1,
        &["calibrate", "--sweep", dir.to_str().unwrap()],
        &["sweep"],
    );
}

#[test]
fn success_and_help_exit_with_0_and_the_help_states_the_statuses() {
    let out = biped(&["--help"]);
    assert_eq!(out.status.code(), Some(0));
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("Exit status: 0 on success; 2 when"), "{help}");
    let out = biped(&["walk", "--subject", "average", "--steps", "2"]);
    assert_eq!(out.status.code(), Some(0));
}
