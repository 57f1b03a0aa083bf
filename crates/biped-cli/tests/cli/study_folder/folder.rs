//! The folder: its lock, replacing it only with `--force`, and `merge` refusing its output among its inputs.

use super::*;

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

/// 8. The results store's manifest names the kind of run; `--resume` on a folder whose
///    `study.json` is gone keeps its records (refused, nothing changed); folders written before
///    the manifest still resume and merge; a merged study is not replaced without `--force`.
#[test]
fn the_store_keeps_records_without_their_config_and_reads_old_folders() {
    let b = base("store");
    let whole = b.join("whole");
    ok(&small(&["--out", s(&whole)]));
    let manifest = read(&whole.join("manifest.json"));
    assert_eq!(manifest, "{\n  \"kind\": \"study\",\n  \"format\": 1\n}\n");
    // No `study.json`: --resume refuses and keeps `walks.jsonl`.
    let lost = b.join("lost");
    std::fs::create_dir_all(&lost).unwrap();
    std::fs::copy(whole.join("walks.jsonl"), lost.join("walks.jsonl")).unwrap();
    let walks = read(&lost.join("walks.jsonl"));
    refused(
        &small(&["--out", s(&lost), "--resume"]),
        &["no `study.json`", "`walks.jsonl`", "nothing was changed"],
    );
    assert_eq!(names(&lost), vec!["walks.jsonl"]);
    assert_eq!(read(&lost.join("walks.jsonl")), walks);
    // Shards written before the manifest (none in them): resumed and merged as studies.
    let (s1, s2) = (b.join("s1"), b.join("s2"));
    ok(&small(&["--shard", "1/2", "--out", s(&s1)]));
    ok(&small(&["--shard", "2/2", "--out", s(&s2)]));
    std::fs::remove_file(s1.join("manifest.json")).unwrap();
    std::fs::remove_file(s2.join("manifest.json")).unwrap();
    ok(&small(&["--shard", "1/2", "--out", s(&s1), "--resume"]));
    assert!(s1.join("manifest.json").exists(), "written on resume");
    std::fs::remove_file(s1.join("manifest.json")).unwrap();
    // A manifest without the field (inferred as without a manifest).
    std::fs::write(s2.join("manifest.json"), "{}\n").unwrap();
    let m = b.join("m");
    ok(&biped(&["merge", s(&s1), s(&s2), "--out", s(&m)]));
    assert_eq!(
        read(&m.join("walks.jsonl")),
        read(&whole.join("walks.jsonl"))
    );
    assert_eq!(read(&m.join("table1.md")), read(&whole.join("table1.md")));
    // Over the merged study: refused without --force, nothing changed.
    let before = read(&m.join("walks.jsonl"));
    refused(
        &biped(&["merge", s(&s1), s(&s2), "--out", s(&m)]),
        &["finished study", "--force"],
    );
    assert_eq!(read(&m.join("walks.jsonl")), before);
    // A manifest of an unknown kind or a newer format is refused, naming the file.
    std::fs::write(s2.join("manifest.json"), "{\"kind\":\"dance\"}\n").unwrap();
    refused(
        &biped(&["merge", s(&s1), s(&s2), "--out", s(&b.join("m2"))]),
        &["manifest.json", "`dance`"],
    );
    std::fs::write(
        s2.join("manifest.json"),
        "{\"kind\":\"study\",\"format\":9}\n",
    )
    .unwrap();
    refused(
        &biped(&["merge", s(&s1), s(&s2), "--out", s(&b.join("m2"))]),
        &["manifest.json", "newer"],
    );
    let _ = std::fs::remove_dir_all(&b);
}
