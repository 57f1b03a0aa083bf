//! Output into a closed pipe (`biped … --json | head -c1`) ends quietly with status 141
//! (128 + SIGPIPE, what a shell reports for a program ended by SIGPIPE), never a panic.

use std::process::{Command, Stdio};

/// Run `biped args` with its stdout a pipe whose reader is gone before anything is written.
fn into_closed_pipe(args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(super::BIPED)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader closes at once, as `head -c0` would
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_closed_pipe_ends_quietly_with_status_141() {
    let dir = std::env::temp_dir().join(format!("biped-pipes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("strides.csv");
    let series: String = (0..300)
        .map(|i| format!("{}\n", 1.0 + 0.01 * ((i * 37 % 17) as f64)))
        .collect();
    std::fs::write(&file, series).unwrap();
    let f = file.to_str().unwrap();
    for args in [
        &["dfa", f, "--json"][..],
        &["dfa", f][..],
        &[
            "eom", "--model", "compass", "--q", "0.1,-0.2", "--dq", "1,2", "--json",
        ][..],
        &[
            "walk",
            "--subject",
            "average",
            "--version",
            "3",
            "--steps",
            "20",
            "--json",
        ][..],
        &[
            "walk",
            "--subject",
            "average",
            "--version",
            "3",
            "--steps",
            "20",
        ][..],
    ] {
        // 0 only when the whole output fit in the pipe while another test's child briefly
        // held its reader (inherited between fork and exec in this multi-threaded binary).
        let (code, err) = into_closed_pipe(args);
        assert!(matches!(code, Some(141 | 0)), "{args:?}: {code:?} {err}");
        assert!(err.is_empty(), "{args:?}: quiet, but: {err}");
    }
    // 3 MB of output cannot fit: always 141.
    let (code, err) = into_closed_pipe(&[
        "walk",
        "--subject",
        "average",
        "--version",
        "3",
        "--steps",
        "1000",
        "--json",
    ]);
    assert_eq!(code, Some(141), "{err}");
    assert!(err.is_empty(), "quiet, but: {err}");
    // Through a shell, as a user types it.
    let sh = format!(
        "'{}' dfa '{f}' --json | head -c1 >/dev/null; echo ${{PIPESTATUS[0]}}",
        env!("CARGO_BIN_EXE_biped")
    );
    let o = Command::new("bash").args(["-c", &sh]).output().unwrap();
    let status = String::from_utf8_lossy(&o.stdout).trim().to_string();
    assert!(status == "0" || status == "141", "status {status}");
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
    std::fs::remove_dir_all(&dir).ok();
}
