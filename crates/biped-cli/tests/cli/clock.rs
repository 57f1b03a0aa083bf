//! `--clock phase|time` (docs/variability.md, "Clock"): what every version's variability model
//! runs its Fourier terms on, for `biped walk`, `biped table1` and `biped human-likeness`;
//! refused with a finite double support; part of a study's identity when not the default.

use super::biped;
use biped_testkit::cli::{json, ok, refused, stderr, temp_dir};

#[test]
fn the_variability_commands_list_clock_and_name_its_values() {
    for command in ["walk", "table1", "human-likeness"] {
        let help = String::from_utf8_lossy(&biped(&[command, "--help"]).stdout).into_owned();
        assert!(help.contains("--clock"), "`biped {command} --help`: {help}");
    }
    let out = biped(&[
        "walk",
        "--subject",
        "average",
        "--version",
        "3",
        "--clock",
        "tick",
    ]);
    refused(&out, &["tick", "phase", "time"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn double_support_refuses_the_time_clock_as_a_usage_error() {
    let dir = temp_dir("clock-double-support");
    let out_dir = dir.join("study");
    let cases: [Vec<&str>; 4] = [
        vec![
            "walk",
            "--subject",
            "average",
            "--double-support",
            "--clock",
            "time",
        ],
        vec![
            "walk",
            "--subject",
            "average",
            "--double-support",
            "--version",
            "3",
            "--clock",
            "time",
            "--steps",
            "2",
        ],
        vec![
            "human-likeness",
            "--double-support",
            "--clock",
            "time",
            "--strides",
            "1",
        ],
        vec![
            "table1",
            "--double-support",
            "--clock",
            "time",
            "--sims",
            "1",
            "--steps",
            "2",
            "--out",
            out_dir.to_str().unwrap(),
        ],
    ];
    for args in &cases {
        let out = biped(args);
        refused(&out, &["--clock", "phase"]);
        assert_eq!(out.status.code(), Some(2), "`biped {}`", args.join(" "));
    }
    assert!(!out_dir.join("walks.jsonl").exists(), "nothing was run");
    // The phase clock is the two-domain walk's own.
    ok(&biped(&[
        "walk",
        "--subject",
        "average",
        "--double-support",
        "--version",
        "3",
        "--clock",
        "phase",
        "--steps",
        "2",
    ]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_walk_runs_on_the_time_clock_and_phase_is_the_default() {
    let walk = |extra: &[&str]| {
        let mut args = vec![
            "walk",
            "--subject",
            "average",
            "--version",
            "3",
            "--steps",
            "5",
            "--json",
        ];
        args.extend_from_slice(extra);
        json(&biped(&args))
    };
    let time = walk(&["--clock", "time"]);
    assert_eq!(time["steps"].as_array().map(Vec::len), Some(5), "{time}");
    assert_eq!(walk(&["--clock", "phase"]), walk(&[]));
    assert_ne!(
        time["steps"],
        walk(&[])["steps"],
        "the clock changes the walk"
    );
}

#[test]
fn a_study_records_a_time_clock_and_resume_refuses_another() {
    let dir = temp_dir("clock-study");
    let out_dir = dir.join("study");
    let table1 = |extra: &[&str]| {
        let mut args = vec![
            "table1",
            "--sims",
            "1",
            "--steps",
            "3",
            "--versions",
            "3",
            "--subjects",
            "fast",
            "--out",
            out_dir.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        biped(&args)
    };
    // The default study and `--clock phase` are one study: it resumes.
    ok(&table1(&[]));
    let plain = std::fs::read_to_string(out_dir.join("table1.json")).unwrap();
    assert!(!plain.contains("clock"), "{plain}");
    ok(&table1(&["--resume", "--clock", "phase"]));
    // Another clock is another study.
    let out = table1(&["--resume", "--clock", "time"]);
    let e = refused(&out, &["different study", "--clock"]);
    assert_eq!(out.status.code(), Some(1), "{e}");
    std::fs::remove_dir_all(&out_dir).unwrap();
    ok(&table1(&["--clock", "time"]));
    let spec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("table1.json")).unwrap())
            .unwrap();
    assert_eq!(spec["spec"]["clock"], "time");
    let report = std::fs::read_to_string(out_dir.join("report.md")).unwrap();
    assert!(report.contains("time clock"), "{report}");
    let out = table1(&["--resume"]);
    refused(&out, &["different study"]);
    let _ = stderr(&out);
    let _ = std::fs::remove_dir_all(&dir);
}
