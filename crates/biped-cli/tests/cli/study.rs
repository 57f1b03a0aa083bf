//! The Table I study: threads, shards, merge, resume, the default study, contact checks, replays and subsets.

use super::*;

#[test]
fn table1_is_identical_on_one_and_two_threads_and_checks_its_input() {
    let base = std::env::temp_dir().join(format!("biped-table1-{}", std::process::id()));
    let run = |threads: &str, dir: &str| {
        let out = base.join(dir);
        let o = biped(&[
            "table1",
            "--sims",
            "3",
            "--steps",
            "12",
            "--seed",
            "5",
            "--versions",
            "1,3",
            "--subjects",
            "slow,fast",
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (
            std::fs::read_to_string(out.join("table1.json")).unwrap(),
            std::fs::read_to_string(out.join("walks.jsonl")).unwrap(),
        )
    };
    let (t1, w1) = run("1", "one");
    let csv = std::fs::read_to_string(base.join("one/table3.csv")).unwrap();
    assert!(csv.starts_with("subject,source,speed_mean"));
    // The four adult sources, then design target and periodic gait per subject (no version 3).
    assert_eq!(csv.lines().count(), 1 + 4 + 3 * 2, "{csv}");
    // The other tables are written beside it.
    let t3: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(base.join("one/table3.json")).unwrap())
            .unwrap();
    let sources: Vec<&str> = t3
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["source"].as_str().unwrap())
        .collect();
    assert!(
        sources.contains(&"adult: Dorschky P01")
            && sources.contains(&"design target")
            && sources.contains(&"periodic")
            && sources.contains(&"version 3"),
        "{sources:?}"
    );
    assert!(
        std::fs::read_to_string(base.join("one/table2.md"))
            .unwrap()
            .contains("0.88")
    );
    let (t2, w2) = run("2", "two");
    assert_eq!(t1, t2, "table1.json depends on the thread count");
    assert_eq!(w1, w2, "walks.jsonl depends on the thread count");
    let v: serde_json::Value = serde_json::from_str(&t1).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for key in [
        "version",
        "subject",
        "sims",
        "completed",
        "steps_before_fall",
        "falls",
    ] {
        assert!(rows[0].get(key).is_some(), "missing {key}");
    }
    // Version 1 falls early (the paper's first finding).
    let v1 = &rows[0];
    assert_eq!(v1["version"], 1);
    assert_eq!(v1["completed"], 0);
    assert!(
        v1["steps_before_fall"]
            .as_array()
            .unwrap()
            .iter()
            .all(|s| s.as_u64().unwrap() < 10)
    );
    assert_eq!(w1.lines().count(), 12);
    // Bad input: a clear error and a non-zero exit.
    for (args, needle) in [
        (vec!["table1", "--versions", "4"], "allowed 1, 2, 3"),
        (vec!["table1", "--subjects", "tall"], "slow, average, fast"),
        (vec!["table1", "--sims", "0"], "`--sims 0`: allowed 1 to"),
        (
            vec![
                "table1",
                "--sims",
                "1",
                "--steps",
                "1",
                "--out",
                "/proc/forbidden",
            ],
            "cannot write",
        ),
    ] {
        let o = biped(&args);
        assert!(!o.status.success(), "{args:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains(needle) && !e.contains("panicked"),
            "{args:?}: {e}"
        );
    }
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn shards_merge_and_resume_give_the_uninterrupted_results() {
    let base = std::env::temp_dir().join(format!("biped-shards-{}", std::process::id()));
    let dir = |d: &str| base.join(d).to_str().unwrap().to_string();
    let study = [
        "table1",
        "--sims",
        "2",
        "--steps",
        "10",
        "--seed",
        "11",
        "--versions",
        "1,2,3",
        "--subjects",
        "average",
    ];
    let run = |extra: &[&str]| {
        let mut args: Vec<&str> = study.to_vec();
        args.extend_from_slice(extra);
        let o = biped(&args);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    let whole = dir("whole");
    run(&["--out", &whole]);
    let reference = std::fs::read_to_string(base.join("whole/table1.json")).unwrap();
    // Two shards, merged.
    let (s1, s2, merged) = (dir("s1"), dir("s2"), dir("merged"));
    run(&["--shard", "1/2", "--out", &s1]);
    run(&["--shard", "2/2", "--out", &s2]);
    assert!(
        !base.join("s1/table1.json").exists(),
        "a shard writes no tables"
    );
    let o = biped(&["merge", &s1, &s2, "--out", &merged]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(base.join("merged/table1.json")).unwrap(),
        reference
    );
    assert_eq!(
        std::fs::read_to_string(base.join("merged/walks.jsonl")).unwrap(),
        std::fs::read_to_string(base.join("whole/walks.jsonl")).unwrap()
    );
    // Merging one shard alone is incomplete: an error, nothing written.
    let o = biped(&["merge", &s1, "--out", &dir("incomplete")]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("missing"));
    assert!(!base.join("incomplete/table1.json").exists());
    // An interrupted run (half the records, the last one cut short) resumes to the same result.
    let cut = dir("cut");
    run(&["--out", &cut]);
    let full = std::fs::read_to_string(base.join("cut/walks.jsonl")).unwrap();
    let lines: Vec<&str> = full.lines().collect();
    let mut partial = lines[..lines.len() / 2].join("\n");
    partial.push('\n');
    partial.push_str(&lines[lines.len() / 2][..20]);
    std::fs::write(base.join("cut/walks.jsonl"), partial).unwrap();
    std::fs::remove_file(base.join("cut/table1.json")).unwrap();
    run(&["--out", &cut, "--resume"]);
    assert_eq!(
        std::fs::read_to_string(base.join("cut/table1.json")).unwrap(),
        reference
    );
    assert_eq!(
        std::fs::read_to_string(base.join("cut/walks.jsonl")).unwrap(),
        full
    );
    // Resume with other options, a corrupt record, a foreign file: clear errors, files intact.
    let o = biped(&[
        "table1", "--sims", "3", "--steps", "10", "--seed", "11", "--out", &cut, "--resume",
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("different study"));
    let mut corrupt = full.clone();
    corrupt.insert_str(0, "{\"not\": \"a walk\"}\n");
    std::fs::write(base.join("cut/walks.jsonl"), &corrupt).unwrap();
    let mut args: Vec<&str> = study.to_vec();
    args.extend_from_slice(&["--out", &cut, "--resume"]);
    let o = biped(&args);
    assert!(
        !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("line 1"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(base.join("cut/walks.jsonl")).unwrap(),
        corrupt,
        "left intact"
    );
    std::fs::write(base.join("foreign.json"), "[1, 2, 3]").unwrap();
    std::fs::create_dir_all(base.join("foreign")).unwrap();
    std::fs::write(base.join("foreign/study.json"), "[1, 2, 3]").unwrap();
    let o = biped(&["merge", &dir("foreign"), "--out", &dir("m2")]);
    assert!(
        !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("not a study record")
    );
    // Shard syntax.
    for bad in ["3/2", "0/2", "x"] {
        let o = biped(&["table1", "--shard", bad]);
        assert!(
            !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("1 <= i <= n"),
            "{bad}"
        );
    }
    std::fs::remove_dir_all(&base).ok();
}

/// The default study (`biped table1`: seed 2016, 10 walks x 100 steps per cell) gives the
/// completions docs/reproduction.md reports. Table I is a validation, not a target: the settings
/// were chosen on adult data (docs/calibration.md), and this pins the result as it fell, so a
/// change to it is seen and the docs are refreshed with it. Version 1 (no correction) falls in
/// every walk, as in the paper.
#[test]
fn the_default_study_completes_what_the_docs_report() {
    let out = std::env::temp_dir().join(format!("biped-paper-{}", std::process::id()));
    let o = biped(&["table1", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("table1.json")).unwrap()).unwrap();
    let rows = t["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 9);
    // (version, subject, completed of 10), docs/reproduction.md.
    let documented = [
        (1, "slow", 0),
        (1, "average", 0),
        (1, "fast", 0),
        (2, "slow", 10),
        (2, "average", 10),
        (2, "fast", 10),
        (3, "slow", 10),
        (3, "average", 10),
        (3, "fast", 10),
    ];
    for (version, subject, completed) in documented {
        let r = rows
            .iter()
            .find(|r| r["version"] == version && r["subject"] == subject)
            .unwrap_or_else(|| panic!("row v{version} {subject}"));
        assert_eq!(r["sims"], 10, "{r}");
        assert_eq!(r["completed"], completed, "v{version} {subject}: {r}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn contact_checks_can_be_switched_off_and_are_part_of_the_study() {
    let base = std::env::temp_dir().join(format!("biped-contact-{}", std::process::id()));
    let dir = base.join("study");
    let args = |extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = [
            "table1",
            "--sims",
            "4",
            "--steps",
            "30",
            "--versions",
            "1",
            "--subjects",
            "fast",
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        a.push(dir.to_str().unwrap().to_string());
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let run = |extra: &[&str]| {
        let a = args(extra);
        biped(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let contact_falls = || {
        std::fs::read_to_string(dir.join("walks.jsonl"))
            .unwrap()
            .lines()
            .filter(|l| {
                let w: serde_json::Value = serde_json::from_str(l).unwrap();
                let reason = w["reason"].as_str().unwrap_or("");
                reason.contains("lifts off")
                    || reason.contains("slips")
                    || reason.contains("impact")
            })
            .count()
    };
    let o = run(&[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        contact_falls() > 0,
        "the checked study has contact falls to switch off"
    );
    let with: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("table1.json")).unwrap()).unwrap();
    assert_eq!(with["spec"]["contact_checks"], true);
    // Resuming with the other setting is a different study: refused, results kept.
    let o = run(&["--resume", "--no-contact-checks"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("different study"));
    let kept: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("table1.json")).unwrap()).unwrap();
    assert_eq!(kept, with);
    // Without contact checks no fall is a lift-off, slip or invalid impact.
    std::fs::remove_dir_all(&dir).unwrap();
    let o = run(&["--no-contact-checks"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(contact_falls(), 0);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("contact checks off"));
    let _ = std::fs::remove_dir_all(&base);
}

/// Any walk of a study replays alone: `biped walk --sim k` with the study's seed, subject and
/// version gives the durations recorded for that walk in `walks.jsonl`, bit for bit.
#[test]
fn a_study_walk_replays_alone() {
    let dir = std::env::temp_dir().join(format!("biped-replay-{}", std::process::id()));
    let o = biped(&[
        "table1",
        "--sims",
        "3",
        "--steps",
        "15",
        "--seed",
        "11",
        "--versions",
        "1,3",
        "--subjects",
        "average",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let lines = std::fs::read_to_string(dir.join("walks.jsonl")).unwrap();
    let mut checked = 0;
    for l in lines.lines() {
        let rec: serde_json::Value = serde_json::from_str(l).unwrap();
        let index = rec["sim"].as_u64().unwrap().to_string();
        let version = rec["version"].as_u64().unwrap().to_string();
        let w = json(&biped(&[
            "walk",
            "--subject",
            "average",
            "--version",
            &version,
            "--steps",
            "15",
            "--seed",
            "11",
            "--sim",
            &index,
            "--json",
        ]));
        assert_eq!(w["sim"].as_u64().unwrap().to_string(), index);
        let replayed: Vec<f64> = w["steps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["duration"].as_f64().unwrap())
            .collect();
        let recorded: Vec<f64> = rec["durations"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d.as_f64().unwrap())
            .collect();
        assert_eq!(replayed, recorded, "walk {index}");
        checked += 1;
    }
    assert_eq!(checked, 6);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A walk's random stream is what it is (seed, subject, simulation), not its place in the
/// study: a study of one cell gives the same walks as that cell of the full study, and the
/// versions share streams (common random numbers: the first draw of simulation k is the same
/// in every version that has the same distributions for it).
#[test]
fn a_subset_of_a_study_gives_the_same_walks() {
    let base = std::env::temp_dir().join(format!("biped-subset-{}", std::process::id()));
    let run = |name: &str, versions: &str, subjects: &str| -> Vec<serde_json::Value> {
        let out = base.join(name);
        let o = biped(&[
            "table1",
            "--sims",
            "2",
            "--steps",
            "12",
            "--seed",
            "5",
            "--versions",
            versions,
            "--subjects",
            subjects,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out.join("walks.jsonl"))
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    };
    let full = run("full", "1,2,3", "slow,average,fast");
    let part = run("part", "2", "fast");
    assert_eq!(part.len(), 2);
    for p in &part {
        let same = full
            .iter()
            .find(|f| {
                f["version"] == p["version"] && f["subject"] == p["subject"] && f["sim"] == p["sim"]
            })
            .unwrap();
        assert_eq!(same["durations"], p["durations"], "{}", p["sim"]);
        assert_ne!(
            same["index"], p["index"],
            "the index differs, the walk does not"
        );
    }
    std::fs::remove_dir_all(&base).ok();
}
