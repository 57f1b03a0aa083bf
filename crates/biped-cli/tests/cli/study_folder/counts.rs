//! Bounded counts and threads, repeated versions or subjects.

use super::*;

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
        Some((n - 1, Version::V3, Subject::Fast, MAX_SIMS - 1))
    );
    assert_eq!(huge.walk(n), None);
    assert_eq!(
        huge.walks().get(MAX_SIMS as u64 + 5),
        Some((MAX_SIMS as u64 + 5, Version::V1, Subject::Average, 5))
    );
    let sh = Shard {
        part: 3,
        count: 1000,
    };
    assert_eq!(huge.walks().in_shard(Some(sh)).len(), n / 1000);
    assert!(t.elapsed() < Duration::from_secs(1));
    // A small study: the index order is versions, then subjects, then simulations.
    let spec = StudySpec {
        versions: vec![Version::V3, Version::V1],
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
    spec.versions = vec![Version::V1, Version::V2, Version::V1];
    assert!(
        spec.validate()
            .unwrap_err()
            .to_string()
            .contains("--versions")
    );
    spec.versions = vec![Version::V2];
    spec.subjects = vec![Subject::Fast, Subject::Slow, Subject::Fast];
    assert!(
        spec.validate()
            .unwrap_err()
            .to_string()
            .contains("--subjects")
    );
    let _ = std::fs::remove_dir_all(&b);
}
