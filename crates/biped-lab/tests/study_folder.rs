//! A Monte-Carlo study's output folder and its records: bounded counts, locking, refusing to
//! overwrite, checked and checksummed records on `--resume` and `merge`, atomic writes, clear
//! messages, and failing writes that stop the study and keep what was written.

use biped_lab::limits::MAX_THREADS;
use biped_lab::study::{
    self, FolderLock, MAX_SIMS, MAX_STEPS, Shard, StudySpec, WalkLine, run_appending,
    worker_threads, write_atomic, write_atomic_with,
};
use biped_model::Subject;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped"))
        .args(args)
        .output()
        .expect("biped runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", stderr(o));
}

/// Fails with a clear message (no panic) containing every needle.
fn refused(o: &Output, needles: &[&str]) -> String {
    let e = stderr(o);
    assert!(!o.status.success(), "should have failed: {e}");
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "`{n}` not in: {e}");
    }
    e
}

/// A fresh folder for one test.
fn base(name: &str) -> PathBuf {
    let b = std::env::temp_dir().join(format!("biped-folder-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&b);
    std::fs::create_dir_all(&b).unwrap();
    b
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A small study without version 3 (no figure, fast): 2 versions × 1 subject × 2 sims.
const SMALL: [&str; 11] = [
    "table1",
    "--sims",
    "2",
    "--steps",
    "30",
    "--seed",
    "11",
    "--versions",
    "1,2",
    "--subjects",
    "average",
];

fn small(extra: &[&str]) -> Output {
    let mut a: Vec<&str> = SMALL.to_vec();
    a.extend_from_slice(extra);
    biped(&a)
}

fn small_spec(seed: u64) -> StudySpec {
    StudySpec {
        versions: vec![1, 2],
        subjects: vec![Subject::Average],
        sims: 2,
        steps: 30,
        seed,
        contact_checks: true,
        tolerance: biped_control::walk::WALK_TOLERANCE,
    }
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// Names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn temporaries(dir: &Path) -> Vec<String> {
    names(dir)
        .into_iter()
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

fn copy_dir(from: &Path, to: &Path) {
    let _ = std::fs::remove_dir_all(to);
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

/// 1. Counts: bounded, zero refused, named; refused at once, before any folder exists; the
///    walks of a study are computed, never listed.
#[test]
fn study_counts_are_bounded_and_the_walks_are_never_listed() {
    let b = base("counts");
    let out = b.join("never");
    let start = Instant::now();
    for (args, needle) in [
        (
            vec!["--sims", "1000000000000"],
            format!("`--sims 1000000000000`: allowed 1 to {MAX_SIMS}"),
        ),
        (
            vec!["--steps", "18446744073709551615"],
            format!("`--steps 18446744073709551615`: allowed 1 to {MAX_STEPS}"),
        ),
        (vec!["--sims", "0"], "`--sims 0`: allowed 1 to".to_string()),
        (
            vec!["--steps", "0"],
            "`--steps 0`: allowed 1 to".to_string(),
        ),
    ] {
        let mut a = vec!["table1", "--out", s(&out)];
        a.extend(args);
        refused(&biped(&a), &[&needle]);
    }
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "not refused at once"
    );
    assert!(!out.exists(), "a refused study creates no folder");
    // The bounds are the documented ones.
    let help = String::from_utf8_lossy(&biped(&["table1", "--help"]).stdout).into_owned();
    for needle in [
        format!("1 to {MAX_SIMS}"),
        format!("1 to {MAX_STEPS}"),
        format!("at most {MAX_THREADS}"),
        "--force".to_string(),
    ] {
        assert!(help.contains(&needle), "`{needle}` not in --help: {help}");
    }
    // The largest study: its walks are computed from their index, instantly.
    let huge = StudySpec {
        sims: MAX_SIMS,
        ..StudySpec::paper(1)
    };
    huge.validate().unwrap();
    let t = Instant::now();
    let n = 9 * MAX_SIMS as u64;
    assert_eq!(huge.walks().len(), n);
    assert_eq!(
        huge.walks().get(n - 1),
        Some((n - 1, 3, Subject::Fast, MAX_SIMS - 1))
    );
    assert_eq!(huge.walk(n), None);
    assert_eq!(
        huge.walks().get(MAX_SIMS as u64 + 5),
        Some((MAX_SIMS as u64 + 5, 1, Subject::Average, 5))
    );
    let sh = Shard {
        part: 3,
        count: 1000,
    };
    assert_eq!(huge.walks().in_shard(Some(sh)).len(), n / 1000);
    assert!(t.elapsed() < Duration::from_secs(1));
    // A small study: the index order is versions, then subjects, then simulations.
    let spec = StudySpec {
        versions: vec![3, 1],
        subjects: vec![Subject::Fast, Subject::Slow],
        sims: 3,
        ..StudySpec::paper(1)
    };
    let mut expected = Vec::new();
    for &v in &spec.versions {
        for &su in &spec.subjects {
            for sim in 0..spec.sims {
                expected.push((expected.len() as u64, v, su, sim));
            }
        }
    }
    assert_eq!(spec.walks().into_iter().collect::<Vec<_>>(), expected);
    for count in 1..=15 {
        for part in 1..=count {
            let sh = Shard { part, count };
            let mine: Vec<_> = expected
                .iter()
                .copied()
                .filter(|w| sh.contains(w.0))
                .collect();
            let walks = spec.walks().in_shard(Some(sh));
            assert_eq!(walks.len(), mine.len() as u64, "{sh}");
            assert_eq!(walks.iter().collect::<Vec<_>>(), mine, "{sh}");
        }
    }
    let _ = std::fs::remove_dir_all(&b);
}

/// 2. Threads: bounded, refused at once above the bound, never more than the walks.
#[test]
fn threads_are_bounded_and_never_more_than_the_walks() {
    let b = base("threads");
    let out = b.join("never");
    let start = Instant::now();
    refused(
        &biped(&["table1", "--threads", "10000", "--out", s(&out)]),
        &["`--threads 10000`: allowed 0 to 1024"],
    );
    assert!(start.elapsed() < Duration::from_secs(10));
    assert!(!out.exists());
    assert_eq!(worker_threads(1024, 3), 3);
    assert_eq!(worker_threads(8, 100), 8);
    assert_eq!(worker_threads(4, 0), 1);
    assert_eq!(worker_threads(0, 1), 1);
    assert!(worker_threads(0, u64::MAX) <= MAX_THREADS);
    assert!(worker_threads(0, u64::MAX) >= 1);
    // The bound itself is allowed and runs one walk on one thread.
    let one = b.join("one");
    ok(&biped(&[
        "table1",
        "--sims",
        "1",
        "--steps",
        "3",
        "--versions",
        "1",
        "--subjects",
        "slow",
        "--threads",
        "1024",
        "--out",
        s(&one),
    ]));
    assert_eq!(read(&one.join("walks.jsonl")).lines().count(), 1);
    let _ = std::fs::remove_dir_all(&b);
}

/// 3. A version or subject given twice is refused, naming the field.
#[test]
fn repeated_versions_or_subjects_are_refused() {
    let b = base("repeats");
    let out = b.join("never");
    refused(
        &biped(&["table1", "--versions", "1,1", "--out", s(&out)]),
        &["`--versions 1,1`", "version 1 is given twice"],
    );
    refused(
        &biped(&["table1", "--subjects", "average,average", "--out", s(&out)]),
        &["`--subjects average,average`", "average is given twice"],
    );
    assert!(!out.exists());
    let mut spec = StudySpec::paper(1);
    spec.versions = vec![1, 2, 1];
    assert!(
        spec.validate()
            .unwrap_err()
            .to_string()
            .contains("--versions")
    );
    spec.versions = vec![2];
    spec.subjects = vec![Subject::Fast, Subject::Slow, Subject::Fast];
    assert!(
        spec.validate()
            .unwrap_err()
            .to_string()
            .contains("--subjects")
    );
    let _ = std::fs::remove_dir_all(&b);
}

/// FNV-1a 64, written out again here to pin the documented checksum.
fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// Replace the first `from` in line `n` (1-based) of `path` by `to`.
fn edit_line(path: &Path, n: usize, from: &str, to: &str) {
    let text = read(path);
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    assert!(lines[n - 1].contains(from), "{from} not in line {n}");
    lines[n - 1] = lines[n - 1].replacen(from, to, 1);
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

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
        assert!(e.contains(needle), "`{needle}` not in: {e}");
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
    assert!(e.contains("not in shard 2/2"), "{e}");
    let _ = std::fs::remove_dir_all(&b);
}

fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|h| h.trim().to_string())
        .unwrap_or_default()
}

/// 5. A folder is locked while a study runs or a merge writes it: a second run is refused with
///    the holder's PID and how to proceed; the lock goes at the end, also after an error.
#[test]
fn a_folder_in_use_is_refused_and_the_lock_is_released() {
    let b = base("lock");
    let d = b.join("d");
    std::fs::create_dir_all(&d).unwrap();
    // Held by a live process (this test).
    let me = std::process::id();
    let lock = format!(
        "pid {me}\nhost {}\nstarted 0\ncommand biped table1\n",
        host()
    );
    std::fs::write(d.join(".lock"), &lock).unwrap();
    let e = refused(
        &small(&["--out", s(&d)]),
        &[&format!("in use by PID {me}"), ".lock", "remove"],
    );
    assert!(!e.contains("stale"), "{e}");
    assert_eq!(names(&d), vec![".lock"], "nothing written");
    assert_eq!(read(&d.join(".lock")), lock, "another's lock is kept");
    // A merge output or input that is locked.
    let whole = b.join("whole");
    ok(&small(&["--out", s(&whole)]));
    assert!(!whole.join(".lock").exists(), "released at the end");
    refused(
        &biped(&["merge", s(&whole), "--out", s(&d)]),
        &[&format!("in use by PID {me}")],
    );
    std::fs::write(whole.join(".lock"), &lock).unwrap();
    refused(
        &biped(&["merge", s(&whole), "--out", s(&b.join("m"))]),
        &[&format!("in use by PID {me}")],
    );
    std::fs::remove_file(whole.join(".lock")).unwrap();
    // A lock whose process is gone (on Linux, from /proc): said to be stale.
    if Path::new("/proc/self").exists() {
        let mut child = Command::new("true").spawn().unwrap();
        let gone = child.id();
        child.wait().unwrap();
        std::fs::write(
            d.join(".lock"),
            format!("pid {gone}\nhost {}\nstarted 0\n", host()),
        )
        .unwrap();
        refused(
            &small(&["--out", s(&d)]),
            &[&format!("PID {gone}"), "stale", "remove"],
        );
    }
    std::fs::remove_file(d.join(".lock")).unwrap();
    // Released after an error too (a resume with other options).
    refused(
        &biped(&["table1", "--sims", "3", "--out", s(&whole), "--resume"]),
        &["different study"],
    );
    assert!(!whole.join(".lock").exists());
    // The library's lock.
    let l = FolderLock::acquire(&d, "test").unwrap();
    let e = FolderLock::acquire(&d, "test").unwrap_err().to_string();
    assert!(e.contains(&format!("PID {me}")), "{e}");
    drop(l);
    assert!(!d.join(".lock").exists());
    drop(FolderLock::acquire(&d, "test").unwrap());
    // Two runs at once: the second is refused naming the first one's PID.
    let busy = b.join("busy");
    let long = [
        "table1",
        "--sims",
        "100",
        "--steps",
        "2000",
        "--versions",
        "3",
        "--subjects",
        "average",
        "--threads",
        "1",
        "--out",
        s(&busy),
    ];
    let mut first = Command::new(env!("CARGO_BIN_EXE_biped"))
        .args(long)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t = Instant::now();
    while !busy.join(".lock").exists() && t.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(5));
    }
    let second = biped(&long);
    let still_running = first.try_wait().unwrap().is_none();
    first.kill().ok();
    first.wait().unwrap();
    assert!(
        still_running,
        "the first run (100 walks of up to 2000 steps) ended too early"
    );
    refused(
        &second,
        &[&format!("in use by PID {}", first.id()), ".lock"],
    );
    if Path::new("/proc/self").exists() {
        // Killed: its lock is left and now stale.
        refused(&biped(&long), &[&format!("PID {}", first.id()), "stale"]);
    }
    let _ = std::fs::remove_dir_all(&b);
}

/// 6. A non-empty folder is replaced only with `--force`, which removes the program's own
///    files first (nothing stale remains) and never touches other files; `--resume` on a
///    missing or empty folder starts the study.
#[test]
fn a_non_empty_folder_is_replaced_only_with_force() {
    let b = base("force");
    let d = b.join("d");
    // A finished study with a figure (version 3, average subject).
    let fig = [
        "table1",
        "--sims",
        "1",
        "--steps",
        "12",
        "--versions",
        "3",
        "--subjects",
        "average",
        "--out",
        s(&d),
    ];
    ok(&biped(&fig));
    assert!(d.join("fig2.svg").exists());
    let walks = read(&d.join("walks.jsonl"));
    refused(
        &small(&["--out", s(&d)]),
        &["finished study", "--resume", "--force"],
    );
    assert_eq!(read(&d.join("walks.jsonl")), walks, "not replaced");
    // Unfinished.
    std::fs::remove_file(d.join("table1.json")).unwrap();
    refused(&small(&["--out", s(&d)]), &["unfinished study"]);
    // --force: the old study's files go, the new study's come.
    let o = small(&["--out", s(&d), "--force"]);
    ok(&o);
    assert!(stderr(&o).contains("--force: removed"), "{}", stderr(&o));
    for stale in ["fig2.svg", "fig2.png", "fig2.json"] {
        assert!(!d.join(stale).exists(), "{stale} of the old study remains");
    }
    let fresh = b.join("fresh");
    ok(&small(&["--out", s(&fresh)]));
    assert_eq!(names(&d), names(&fresh));
    assert_eq!(
        read(&d.join("walks.jsonl")),
        read(&fresh.join("walks.jsonl"))
    );
    // Files biped did not write: refused with and without --force, nothing removed.
    std::fs::write(d.join("notes.txt"), "mine").unwrap();
    for extra in [&[][..], &["--force"][..]] {
        let mut a = vec!["--out", s(&d)];
        a.extend_from_slice(extra);
        refused(&small(&a), &["`notes.txt`", "nothing was changed"]);
        assert_eq!(read(&d.join("notes.txt")), "mine");
        assert!(d.join("table1.json").exists());
    }
    let other = b.join("other");
    std::fs::create_dir_all(other.join("sub")).unwrap();
    refused(&small(&["--out", s(&other), "--force"]), &["`sub`"]);
    assert!(other.join("sub").is_dir());
    // But --resume of the study beside them is fine.
    ok(&small(&["--out", s(&d), "--resume"]));
    // --resume on a missing or an empty folder starts the study.
    let missing = b.join("missing");
    let o = small(&["--out", s(&missing), "--resume"]);
    ok(&o);
    assert!(stderr(&o).contains("starting it"), "{}", stderr(&o));
    let empty = b.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    ok(&small(&["--out", s(&empty), "--resume"]));
    for f in ["walks.jsonl", "table1.json"] {
        assert_eq!(read(&missing.join(f)), read(&fresh.join(f)), "{f}");
        assert_eq!(read(&empty.join(f)), read(&fresh.join(f)), "{f}");
    }
    // Or a folder left by a run killed while writing its first file.
    let killed = b.join("killed");
    std::fs::create_dir_all(&killed).unwrap();
    std::fs::write(killed.join(".study.json.4242.0.tmp"), "{").unwrap();
    ok(&small(&["--out", s(&killed), "--resume"]));
    assert_eq!(names(&killed), names(&fresh));
    // --resume on a folder with other files but no study is refused.
    refused(
        &small(&["--out", s(&other), "--resume"]),
        &["no `study.json`"],
    );
    // --resume and --force together make no sense.
    assert!(
        !small(&["--out", s(&d), "--resume", "--force"])
            .status
            .success()
    );
    // merge: the same rules for its output.
    let (s1, s2) = (b.join("s1"), b.join("s2"));
    ok(&small(&["--shard", "1/2", "--out", s(&s1)]));
    ok(&small(&["--shard", "2/2", "--out", s(&s2)]));
    refused(
        &biped(&["merge", s(&s1), s(&s2), "--out", s(&fresh)]),
        &["finished study", "--force"],
    );
    ok(&biped(&[
        "merge",
        s(&s1),
        s(&s2),
        "--out",
        s(&fresh),
        "--force",
    ]));
    refused(
        &biped(&["merge", s(&s1), s(&s2), "--out", s(&d), "--force"]),
        &["`notes.txt`"],
    );
    let _ = std::fs::remove_dir_all(&b);
}

/// 7. `merge` refuses an output that is one of its inputs (however spelled) and an input given
///    twice.
#[test]
fn merge_refuses_its_output_among_its_inputs() {
    let b = base("merge");
    let (s1, s2) = (b.join("s1"), b.join("s2"));
    ok(&small(&["--shard", "1/2", "--out", s(&s1)]));
    ok(&small(&["--shard", "2/2", "--out", s(&s2)]));
    let before = names(&s1);
    let walks = read(&s1.join("walks.jsonl"));
    let dotted = s1.join(".");
    let link = b.join("link");
    #[cfg(unix)]
    std::os::unix::fs::symlink(&s1, &link).unwrap();
    #[cfg(not(unix))]
    let link = s1.clone();
    for out in [&s1, &dotted, &link] {
        refused(
            &biped(&["merge", s(&s1), s(&s2), "--out", s(out)]),
            &["is the input", "new folder"],
        );
    }
    assert_eq!(names(&s1), before);
    assert_eq!(read(&s1.join("walks.jsonl")), walks);
    refused(
        &biped(&["merge", s(&s1), s(&dotted), "--out", s(&b.join("m"))]),
        &["are the same folder"],
    );
    ok(&biped(&["merge", s(&s1), s(&s2), "--out", s(&b.join("m"))]));
    let _ = std::fs::remove_dir_all(&b);
}

/// 8. Atomic writes: a unique temporary in the same folder, removed on errors; a target that is
///    not a regular file is refused and left alone.
#[test]
fn atomic_writes_use_unique_temporaries_and_refuse_special_files() {
    let b = base("atomic");
    // `animate` leaves an unrelated `walk.tmp` alone.
    std::fs::write(b.join("walk.tmp"), "precious").unwrap();
    ok(&biped(&[
        "animate",
        "--steps",
        "2",
        "--out",
        s(&b.join("walk.svg")),
    ]));
    assert_eq!(read(&b.join("walk.tmp")), "precious");
    assert_eq!(names(&b), vec!["walk.svg", "walk.tmp"]);
    // A folder is refused, and not replaced.
    let dir = b.join("dir");
    std::fs::create_dir_all(dir.join("inside")).unwrap();
    let e = write_atomic(&dir, "x").unwrap_err().to_string();
    assert!(e.contains("a folder, not a regular file"), "{e}");
    assert!(dir.join("inside").is_dir());
    refused(
        &biped(&["animate", "--steps", "2", "--out", s(&dir)]),
        &["not a regular file"],
    );
    // A FIFO is refused without opening it (no hang).
    let fifo = b.join("fifo");
    if Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        let e = write_atomic(&fifo, "x").unwrap_err().to_string();
        assert!(e.contains("a FIFO, not a regular file"), "{e}");
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
        }
        std::fs::remove_file(&fifo).unwrap();
    }
    // A failing write leaves the old file and no temporary.
    let target = b.join("t.json");
    write_atomic(&target, "old").unwrap();
    let e = write_atomic_with(&target, |w| {
        w.write_all(b"half")?;
        Err(std::io::Error::other("injected failure"))
    })
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("injected failure") && e.contains("t.json"),
        "{e}"
    );
    assert_eq!(read(&target), "old");
    assert!(
        temporaries(&b).iter().all(|n| n == "walk.tmp"),
        "{:?}",
        names(&b)
    );
    // Many writers of one file at once: each its own temporary, all succeed.
    std::thread::scope(|sc| {
        for t in 0..8 {
            let target = &target;
            sc.spawn(move || {
                for k in 0..25 {
                    write_atomic(target, format!("{t}-{k}")).unwrap();
                }
            });
        }
    });
    assert!(read(&target).ends_with("-24"));
    assert_eq!(temporaries(&b), vec!["walk.tmp"]);
    // A link to a file: the file is replaced, the link kept.
    #[cfg(unix)]
    {
        let link = b.join("link.json");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_atomic(&link, "through").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(read(&target), "through");
    }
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

/// Accepts `records` records (counted by flushes), then fails every write.
struct FailAfter {
    records: usize,
    bytes: Vec<u8>,
}

impl std::io::Write for FailAfter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.records == 0 {
            return Err(std::io::Error::other("injected: disk full"));
        }
        self.bytes.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.records = self.records.saturating_sub(1);
        Ok(())
    }
}

/// 10. A write that fails stops the study: no walk starts after it, every record written is kept
///     whole, no temporary file is left, and `--resume` completes it to the uninterrupted result.
#[test]
fn a_failing_write_stops_the_study_and_keeps_the_records() {
    let spec = StudySpec {
        versions: vec![1, 2],
        subjects: vec![Subject::Slow, Subject::Average],
        sims: 4,
        steps: 10,
        seed: 3,
        contact_checks: true,
        tolerance: biped_control::walk::WALK_TOLERANCE,
    };
    let none = BTreeSet::new();
    for threads in [1, 2] {
        let mut sink = FailAfter {
            records: 3,
            bytes: Vec::new(),
        };
        let r = run_appending(&spec, threads, None, &none, &mut sink, &|| {}).unwrap();
        assert_eq!(r.written, 3);
        assert!(r.failed.unwrap().to_string().contains("injected"));
        assert!(
            r.lines.len() <= 3 + threads && (r.lines.len() as u64) < spec.walk_count(),
            "{threads} threads: {} walks ran after the failure",
            r.lines.len()
        );
        let text = String::from_utf8(sink.bytes).unwrap();
        assert_eq!(text.lines().count(), 3);
        for l in text.lines() {
            let w: WalkLine = serde_json::from_str(l).unwrap();
            w.verify(&spec, None).unwrap();
        }
    }
    // A real full disk: /dev/full.
    if let Ok(mut full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let r = run_appending(&spec, 1, None, &none, &mut full, &|| {}).unwrap();
        assert_eq!(r.written, 0);
        assert_eq!(r.failed.unwrap().kind(), std::io::ErrorKind::StorageFull);
        assert_eq!(r.lines.len(), 1, "one walk ran, then the study stopped");
    }
    let b = base("full");
    // `walks.jsonl` that is a device is refused on --resume, at once (never read).
    #[cfg(unix)]
    if Path::new("/dev/full").exists() {
        let d = b.join("dev");
        ok(&small(&["--out", s(&d)]));
        std::fs::remove_file(d.join("walks.jsonl")).unwrap();
        std::os::unix::fs::symlink("/dev/full", d.join("walks.jsonl")).unwrap();
        let t = Instant::now();
        refused(
            &small(&["--out", s(&d), "--resume"]),
            &["walks.jsonl", "a device, not a regular file"],
        );
        assert!(t.elapsed() < Duration::from_secs(10));
    }
    // The program under a file-size limit (as a full disk: writes fail with EFBIG).
    let sh = Path::new("/bin/sh");
    if cfg!(target_os = "linux") && sh.exists() {
        let limited = |blocks: u32, args: &[&str]| {
            Command::new(sh)
                .arg("-c")
                .arg(format!(
                    "trap '' XFSZ; ulimit -f {blocks}; exec \"$0\" \"$@\""
                ))
                .arg(env!("CARGO_BIN_EXE_biped"))
                .args(args)
                .output()
                .unwrap()
        };
        let whole = b.join("whole");
        ok(&small(&["--out", s(&whole)]));
        let reference = read(&whole.join("walks.jsonl"));
        // The records: half of them fit.
        let d = b.join("d");
        let mut a: Vec<&str> = SMALL.to_vec();
        a.extend_from_slice(&["--threads", "1", "--out", s(&d)]);
        // Half the records' size, in 512-byte blocks.
        let o = limited((reference.len() / 1024).max(1) as u32, &a);
        refused(&o, &["walks.jsonl", "File too large", "--resume"]);
        let kept = read(&d.join("walks.jsonl"));
        let whole_lines: Vec<&str> = kept
            .split_inclusive('\n')
            .filter(|l| l.ends_with('\n'))
            .collect();
        assert!(
            !whole_lines.is_empty() && whole_lines.len() < 4,
            "{}",
            whole_lines.len()
        );
        for l in &whole_lines {
            assert!(reference.contains(*l), "a kept record differs");
        }
        assert!(temporaries(&d).is_empty(), "{:?}", names(&d));
        assert!(!d.join(".lock").exists());
        ok(&small(&["--out", s(&d), "--resume"]));
        assert_eq!(read(&d.join("walks.jsonl")), reference);
        assert_eq!(
            read(&d.join("table1.json")),
            read(&whole.join("table1.json"))
        );
        // The results: the figure and reports do not fit in 32 KiB; the temporaries go.
        let f = b.join("f");
        let fig = [
            "table1",
            "--sims",
            "1",
            "--steps",
            "12",
            "--versions",
            "3",
            "--subjects",
            "average",
            "--out",
            s(&f),
        ];
        let o = limited(64, &fig);
        refused(&o, &["File too large"]);
        assert!(temporaries(&f).is_empty(), "{:?}", names(&f));
        assert!(!f.join(".lock").exists());
        let mut resume = fig.to_vec();
        resume.push("--resume");
        ok(&biped(&resume));
        assert!(f.join("fig2.png").exists());
    }
    let _ = std::fs::remove_dir_all(&b);
}
