//! Atomic writes, and failing writes that stop the study and keep what was written.

use super::*;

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

/// 10. A write that fails stops the study: no walk starts after it, every record written is kept
///     whole, no temporary file is left, and `--resume` completes it to the uninterrupted result.
#[test]
fn a_failing_write_stops_the_study_and_keeps_the_records() {
    let spec = StudySpec {
        versions: vec![Version::V1, Version::V2],
        subjects: vec![Subject::Slow, Subject::Average],
        sims: 4,
        steps: 10,
        seed: 3,
        contact_checks: true,
        tolerance: biped_control::human::walk::WALK_TOLERANCE,
        preset: biped_variability::Preset::DEFAULT,
        step_duration_multiple: None,
        double_support: false,
        clock: None,
        prosthesis: None,
    };
    let none = BTreeSet::new();
    for threads in [1, 2] {
        let mut sink = FailAfter {
            records: 3,
            bytes: Vec::new(),
        };
        let r = run_appending(&spec, threads, None, &none, &mut sink, &|| {}, &|_| false).unwrap();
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
        let r = run_appending(&spec, 1, None, &none, &mut full, &|| {}, &|_| false).unwrap();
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
