//! Checked and checksummed records on `--resume` and `merge`, and the messages that name what differs.

use super::*;

/// 4. Every record carries its study and a checksum; edited, inconsistent or foreign records are
///    refused on `--resume` and in `merge`, naming the file, the line and what is wrong; a
///    record cut short at the end (an interrupted write) is dropped.
#[test]
fn edited_inconsistent_or_foreign_records_are_refused() {
    let b = base("records");
    let a = b.join("a");
    ok(&small(&["--out", s(&a)]));
    let spec = small_spec(11);
    let text = read(&a.join("walks.jsonl"));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4);
    for l in &lines {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        assert_eq!(v["study"], spec.id());
        assert_eq!(v["seed"], 11);
        // check = FNV-1a 64 of (the line without its check member, "\n", the study's JSON).
        let check = v["check"].as_str().unwrap();
        let bare = l.replace(&format!(",\"check\":\"{check}\""), "");
        let study_json = serde_json::to_string(&spec).unwrap();
        let expected = fnv1a64(format!("{bare}\n{study_json}").as_bytes());
        assert_eq!(check, format!("{expected:016x}"));
        assert!(
            l.ends_with(&format!("\"check\":\"{check}\"}}")),
            "check is last"
        );
    }
    // Where the edits go: a walk that completed 30 steps, one that fell after k ≥ 1 steps.
    let find = |pred: &dyn Fn(&serde_json::Value) -> bool| {
        lines
            .iter()
            .position(|l| pred(&serde_json::from_str(l).unwrap()))
            .unwrap()
            + 1
    };
    let completed = find(&|v| v["completed"] == true);
    let fell = find(&|v| v["completed"] == false && v["steps_completed"].as_u64().unwrap() > 0);
    let k = {
        let v: serde_json::Value = serde_json::from_str(lines[fell - 1]).unwrap();
        v["steps_completed"].as_u64().unwrap()
    };
    let d0 = {
        let v: serde_json::Value = serde_json::from_str(lines[completed - 1]).unwrap();
        v["durations"][0].to_string()
    };
    let d0_edited = format!("9{}", &d0[1..]);
    // A record of another study (seed 12), at line 1.
    let other = b.join("other");
    let mut a12: Vec<&str> = SMALL.to_vec();
    a12[6] = "12";
    a12.extend_from_slice(&["--out", s(&other)]);
    ok(&biped(&a12));
    let foreign_line = read(&other.join("walks.jsonl"))
        .lines()
        .next()
        .unwrap()
        .to_string();
    type Edit = Box<dyn Fn(&Path)>;
    let cases: Vec<(Edit, usize, &str)> = vec![
        (
            Box::new(move |p| {
                edit_line(
                    p,
                    completed,
                    "\"steps_completed\":30",
                    "\"steps_completed\":90",
                )
            }),
            completed,
            "`steps_completed` is 90, more than the study's 30 steps",
        ),
        (
            Box::new(move |p| {
                edit_line(
                    p,
                    fell,
                    &format!("\"steps_completed\":{k}"),
                    &format!("\"steps_completed\":{}", k + 1),
                )
            }),
            fell,
            "`durations` has",
        ),
        (
            Box::new(move |p| edit_line(p, completed, &format!("[{d0}"), &format!("[{d0_edited}"))),
            completed,
            "`check` does not match",
        ),
        (
            Box::new(move |p| edit_line(p, completed, "\"completed\":true", "\"completed\":false")),
            completed,
            "`completed`",
        ),
        (
            Box::new(|p| edit_line(p, 1, "\"index\":0,", "\"index\":99,")),
            1,
            "`index` 99 is outside the study",
        ),
        (
            Box::new(|p| edit_line(p, 2, "\"version\":1,", "\"version\":2,")),
            2,
            "but the record says version 2",
        ),
        (
            Box::new(move |p| {
                let t = read(p);
                let mut l: Vec<&str> = t.lines().collect();
                l[0] = &foreign_line;
                std::fs::write(p, l.join("\n") + "\n").unwrap();
            }),
            1,
            "belongs to another study",
        ),
        (
            Box::new(|p| edit_line(p, 3, "\"check\":\"", "\"check\":\"0")),
            3,
            "`check` does not match",
        ),
    ];
    for (i, (edit, line, needle)) in cases.iter().enumerate() {
        let c = b.join(format!("case{i}"));
        copy_dir(&a, &c);
        edit(&c.join("walks.jsonl"));
        let before = read(&c.join("walks.jsonl"));
        let at = format!("line {line}: ");
        let file = format!("{}", c.join("walks.jsonl").display());
        let e = refused(&small(&["--out", s(&c), "--resume"]), &[&file, &at, needle]);
        assert!(!e.contains("parameter file"), "{e}");
        assert_eq!(read(&c.join("walks.jsonl")), before, "left intact");
        assert!(!c.join(".lock").exists(), "the lock is released on errors");
        refused(
            &biped(&["merge", s(&c), "--out", s(&b.join(format!("m{i}")))]),
            &[&file, &at, needle],
        );
        assert!(!b.join(format!("m{i}/table1.json")).exists());
    }
    // Unedited: both accept it; a truncated last line is dropped and the walk run again.
    let c = b.join("cut");
    copy_dir(&a, &c);
    let cut = format!("{}\n{}", lines[..3].join("\n"), &lines[3][..40]);
    std::fs::write(c.join("walks.jsonl"), cut).unwrap();
    ok(&small(&["--out", s(&c), "--resume"]));
    assert_eq!(read(&c.join("walks.jsonl")), text);
    ok(&biped(&["merge", s(&c), "--out", s(&b.join("merged"))]));
    assert_eq!(read(&b.join("merged/walks.jsonl")), text);
    // The same checks in the library.
    let fresh = study::run(&spec, 1, None, &BTreeSet::new(), &|_| {}).unwrap();
    assert_eq!(fresh.len(), 4);
    let fell_line = fresh
        .iter()
        .find(|l| !l.completed && l.steps_completed > 0)
        .unwrap();
    let done_line = fresh.iter().find(|l| l.completed).unwrap();
    for l in &fresh {
        l.verify(&spec, None).unwrap();
    }
    let bad = |l: &WalkLine, f: &dyn Fn(&mut WalkLine), needle: &str| {
        let mut m = l.clone();
        f(&mut m);
        let e = m.verify(&spec, None).unwrap_err();
        assert!(e.to_string().contains(needle), "`{needle}` not in: {e}");
    };
    bad(
        done_line,
        &|m| m.steps_completed = 31,
        "more than the study's 30",
    );
    bad(
        fell_line,
        &|m| m.speeds.pop().map_or((), drop),
        "`speeds` has",
    );
    bad(
        fell_line,
        &|m| m.durations.pop().map_or((), drop),
        "`durations` has",
    );
    bad(done_line, &|m| m.completed = false, "`completed`");
    bad(
        fell_line,
        &|m| m.fall = Some("sideways".into()),
        "`fall` is `sideways`",
    );
    bad(fell_line, &|m| m.reason = None, "`reason`");
    bad(fell_line, &|m| m.before_fall = None, "`before_fall`");
    bad(
        done_line,
        &|m| m.durations[3] = f64::NAN,
        "`durations[3]` is NaN",
    );
    bad(
        done_line,
        &|m| m.durations[3] += 1.0,
        "`check` does not match",
    );
    bad(done_line, &|m| m.seed = 12, "another study");
    bad(done_line, &|m| m.sim = 1 - m.sim, "but the record says");
    bad(done_line, &|m| m.check.clear(), "no `study` or `check`");
    let mut sealed = done_line.clone();
    sealed.durations[3] += 1.0;
    sealed.seal(&spec);
    sealed.verify(&spec, None).unwrap();
    let half = Shard { part: 2, count: 2 };
    let e = fresh[0].verify(&spec, Some(half)).unwrap_err();
    assert!(e.to_string().contains("not in shard 2/2"), "{e}");
    let _ = std::fs::remove_dir_all(&b);
}

/// 9. Messages: each differing field with both values, the records' file named, the number of
///    walks a shard ran.
#[test]
fn messages_name_the_fields_the_file_and_the_walks_run() {
    let b = base("messages");
    let d = b.join("d");
    ok(&small(&["--out", s(&d)]));
    let mut other: Vec<&str> = SMALL.to_vec();
    other[2] = "3";
    other[6] = "12";
    other.extend_from_slice(&["--out", s(&d), "--resume", "--no-contact-checks"]);
    let e = refused(
        &biped(&other),
        &[
            "different study",
            "`--seed`: the folder's study has 11, this run 12",
            "`--sims`: the folder's study has 2, this run 3",
            "`--no-contact-checks`: the folder's study has contact checks on, this run contact checks off",
        ],
    );
    assert!(
        !e.contains("StudyRecord") && !e.contains("StudySpec"),
        "{e}"
    );
    assert!(!e.contains("--steps"), "only the fields that differ: {e}");
    // A shard: the walks it ran, not the study's.
    let sh = b.join("shard");
    let o = small(&["--shard", "1/3", "--out", s(&sh)]);
    ok(&o);
    let e = stderr(&o);
    assert!(e.contains("shard 1/3: 2 of its 4 walks"), "{e}");
    assert!(e.contains("ran 2 walks"), "{e}");
    let o = small(&["--shard", "1/3", "--out", s(&sh), "--resume"]);
    ok(&o);
    assert!(
        stderr(&o).contains("ran 0 walks") && stderr(&o).contains("2 kept"),
        "{}",
        stderr(&o)
    );
    // merge names both folders and the field.
    let sh2 = b.join("shard2");
    let mut a: Vec<&str> = SMALL.to_vec();
    a[4] = "31";
    a.extend_from_slice(&["--shard", "2/3", "--out", s(&sh2)]);
    ok(&biped(&a));
    refused(
        &biped(&["merge", s(&sh), s(&sh2), "--out", s(&b.join("m"))]),
        &["different study", "`--steps`", "has 30", "31"],
    );
    let _ = std::fs::remove_dir_all(&b);
}

/// Fig. 2 reads the stride cycles the study's own walks kept: the same figure as walking them
/// again, and recording changes no walk's record.
#[test]
fn fig2_reuses_the_walks_the_study_recorded() {
    use biped_lab::figure::{Fig2Walks, fig2, fig2_with};
    use biped_lab::study::{StudyInputs, is_fig2_walk, run_recorded, run_with};
    use std::sync::atomic::AtomicBool;
    let spec = StudySpec {
        versions: vec![Version::V1, Version::V3],
        subjects: vec![Subject::Average],
        sims: 2,
        steps: 30,
        ..StudySpec::paper(7)
    };
    let inputs = StudyInputs::bundled(&spec).unwrap();
    let (none, stop) = (BTreeSet::new(), AtomicBool::new(false));
    let walks = run_recorded(
        &spec,
        &inputs,
        2,
        None,
        &none,
        &stop,
        &|_| {},
        &is_fig2_walk,
    )
    .unwrap();
    let plain = run_with(&spec, &inputs, 2, None, &none, &stop, &|_| {}).unwrap();
    assert_eq!(walks.lines, plain);
    // Only version 3's walks recorded: indices 2 and 3.
    assert_eq!(walks.cycles.keys().copied().collect::<Vec<_>>(), vec![2, 3]);
    let fig2_walks = Fig2Walks {
        subject: Subject::Average,
        sims: vec![0, 1],
        steps: spec.steps,
        seed: spec.seed,
        settings: spec.walk_settings().unwrap(),
        preset: spec.preset,
    };
    let walked = [(0, &walks.cycles[&2]), (1, &walks.cycles[&3])].into();
    let reused = serde_json::to_string(&fig2_with(&fig2_walks, &walked).unwrap()).unwrap();
    let again = serde_json::to_string(&fig2(&fig2_walks).unwrap()).unwrap();
    assert_eq!(reused, again);
    // Half recorded (a resumed study): the other half is walked.
    let half = [(1, &walks.cycles[&3])].into();
    let mixed = serde_json::to_string(&fig2_with(&fig2_walks, &half).unwrap()).unwrap();
    assert_eq!(mixed, again);
}
