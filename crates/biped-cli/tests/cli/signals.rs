//! A run killed (SIGKILL: a node failure, an out-of-memory kill) resumes with no manual step,
//! taking over its provably stale lock; SIGTERM and SIGINT stop a run cleanly (no new walk,
//! records whole, the lock released, exit 128 + signal). Both give the uninterrupted results
//! byte for byte, for studies and sweeps alike.

use super::BIPED;
use biped_testkit::cli::{self, ok};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn temp(name: &str) -> PathBuf {
    cli::temp_dir(&format!("signals-{name}"))
}

fn s(p: &Path) -> String {
    p.to_str().unwrap().to_string()
}

fn run(args: &[String], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(BIPED);
    c.args(args)
        .env_remove("SLURM_JOB_ID")
        .env_remove("SLURM_ARRAY_TASK_ID");
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("biped runs")
}

fn spawn(args: &[String]) -> Child {
    Command::new(BIPED)
        .args(args)
        .env_remove("SLURM_JOB_ID")
        .env_remove("SLURM_ARRAY_TASK_ID")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Wait until `file` holds at least `n` whole lines.
fn wait_for_lines(file: &Path, n: usize, child: &mut Child) {
    let t = Instant::now();
    loop {
        let lines = std::fs::read_to_string(file)
            .map(|t| t.matches('\n').count())
            .unwrap_or(0);
        if lines >= n {
            return;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before {n} records"
        );
        assert!(t.elapsed() < Duration::from_secs(120), "no records");
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// Every file of `dir` with its bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_type().unwrap().is_file())
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn signal(child: &Child, name: &str) {
    let st = Command::new("kill")
        .args([format!("-{name}"), child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
}

fn study_args(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "table1",
        "--sims",
        "24",
        "--steps",
        "200",
        "--seed",
        "5",
        "--threads",
        "1",
        "--out",
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    a.push(s(out));
    a.extend(extra.iter().map(|x| x.to_string()));
    a
}

#[test]
fn a_killed_or_stopped_study_resumes_to_the_uninterrupted_results() {
    let b = temp("study");
    let whole = b.join("whole");
    ok(&run(&study_args(&whole, &[]), &[]));
    // kill -9: the lock stays, and --resume takes it over (saying so) with no manual step.
    let killed = b.join("killed");
    let mut child = spawn(&study_args(&killed, &[]));
    wait_for_lines(&killed.join("walks.jsonl"), 5, &mut child);
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        killed.join(".lock").exists(),
        "a killed run leaves its lock"
    );
    assert!(
        !killed.join("table1.json").exists(),
        "killed before the end"
    );
    // Without --resume it is refused, said to be stale.
    let e = String::from_utf8_lossy(&run(&study_args(&killed, &[]), &[]).stderr).into_owned();
    assert!(
        e.contains("stale") && e.contains("--resume takes it over"),
        "{e}"
    );
    let e = ok(&run(&study_args(&killed, &["--resume"]), &[]));
    assert!(e.contains("took over the stale lock"), "{e}");
    assert!(!killed.join(".lock").exists());
    assert_eq!(files(&killed), files(&whole), "killed and resumed");
    // SIGTERM and SIGINT: no new walk, whole records, the lock released, 143 / 130.
    for (sig, code) in [("TERM", 143), ("INT", 130)] {
        let stopped = b.join(format!("stopped-{sig}"));
        let mut child = spawn(&study_args(&stopped, &[]));
        wait_for_lines(&stopped.join("walks.jsonl"), 5, &mut child);
        signal(&child, sig);
        let out = child.wait_with_output().unwrap();
        let e = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(out.status.code(), Some(code), "{e}");
        assert!(
            e.contains(&format!("stopped by SIG{sig}")) && e.contains("--resume"),
            "{e}"
        );
        assert!(!e.contains("panicked"), "{e}");
        assert!(!stopped.join(".lock").exists(), "the lock is released");
        let text = std::fs::read_to_string(stopped.join("walks.jsonl")).unwrap();
        assert!(text.ends_with('\n'), "whole records only");
        assert!(!stopped.join("table1.json").exists());
        let e = ok(&run(&study_args(&stopped, &["--resume"]), &[]));
        assert!(!e.contains("took over"), "{e}");
        assert_eq!(
            files(&stopped),
            files(&whole),
            "stopped by SIG{sig} and resumed"
        );
    }
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn a_killed_or_stopped_sweep_resumes_to_the_uninterrupted_results() {
    let b = temp("sweep");
    let cfg = b.join("sweep.toml");
    std::fs::write(
        &cfg,
        "seed = 5\nsims = 2\nsteps = 10\nstrides = 8\n[axes]\n\"variability.magnitude_scale\" = [0.25, 0.5, 0.75, 1.0, 1.25, 1.5]\n",
    )
    .unwrap();
    let args = |out: &Path, extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = vec![
            "sweep".into(),
            "--config".into(),
            s(&cfg),
            "--threads".into(),
            "1".into(),
            "--out".into(),
            s(out),
        ];
        a.extend(extra.iter().map(|x| x.to_string()));
        a
    };
    let whole = b.join("whole");
    ok(&run(&args(&whole, &[]), &[]));
    let killed = b.join("killed");
    let mut child = spawn(&args(&killed, &[]));
    wait_for_lines(&killed.join("sweep.jsonl"), 1, &mut child);
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(killed.join(".lock").exists());
    assert!(!killed.join("sweep.json").exists(), "killed before the end");
    let e = ok(&run(&args(&killed, &["--resume"]), &[]));
    assert!(e.contains("took over the stale lock"), "{e}");
    assert_eq!(files(&killed), files(&whole), "killed and resumed");
    let stopped = b.join("stopped");
    let mut child = spawn(&args(&stopped, &[]));
    wait_for_lines(&stopped.join("sweep.jsonl"), 1, &mut child);
    signal(&child, "TERM");
    let out = child.wait_with_output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(143), "{e}");
    assert!(e.contains("stopped by SIGTERM"), "{e}");
    assert!(!stopped.join(".lock").exists());
    assert!(!stopped.join("sweep.json").exists());
    ok(&run(&args(&stopped, &["--resume"]), &[]));
    assert_eq!(files(&stopped), files(&whole), "stopped and resumed");
    let _ = std::fs::remove_dir_all(&b);
}

/// This process's start time (`/proc/self/stat` field 22) and the boot id.
fn me() -> Option<(String, String)> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let start = rest.split_whitespace().nth(22 - 3)?.to_string();
    let boot = std::fs::read_to_string("/proc/sys/kernel/random/boot_id").ok()?;
    Some((start, boot.trim().to_string()))
}

/// A lock is taken over only when it is provably stale: the same scheduler job and task (an
/// earlier attempt, on any host), or this host and boot with no process of that PID and start
/// time. A live holder, another job, or an old lock without its boot is refused.
#[test]
fn only_a_provably_stale_lock_is_taken_over() {
    let b = temp("takeover");
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|h| h.trim().to_string())
        .unwrap_or_default();
    let small = |out: &Path| {
        let mut a: Vec<String> = [
            "table1",
            "--sims",
            "1",
            "--steps",
            "5",
            "--versions",
            "1",
            "--subjects",
            "average",
            "--resume",
            "--out",
        ]
        .iter()
        .map(|x| x.to_string())
        .collect();
        a.push(s(out));
        a
    };
    let d = b.join("d");
    std::fs::create_dir_all(&d).unwrap();
    let elsewhere = "pid 4242\nhost node-17\nboot_id 00000000-0000-0000-0000-000000000000\n\
                     slurm_job_id 77\nslurm_array_task_id 3\nstarted 2026-01-01 00:00:00 UTC\n\
                     command biped table1\n";
    // Another job, or another task of the array: refused, the lock kept.
    for env in [
        &[("SLURM_JOB_ID", "78"), ("SLURM_ARRAY_TASK_ID", "3")][..],
        &[("SLURM_JOB_ID", "77"), ("SLURM_ARRAY_TASK_ID", "4")][..],
        &[][..],
    ] {
        std::fs::write(d.join(".lock"), elsewhere).unwrap();
        let o = run(&small(&d), env);
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            !o.status.success() && e.contains("in use by PID 4242"),
            "{e}"
        );
        assert_eq!(std::fs::read_to_string(d.join(".lock")).unwrap(), elsewhere);
    }
    // The same job and task (a requeue, on another node): taken over.
    let e = ok(&run(
        &small(&d),
        &[("SLURM_JOB_ID", "77"), ("SLURM_ARRAY_TASK_ID", "3")],
    ));
    assert!(
        e.contains("took over the stale lock") && e.contains("Slurm job (77, task 3)"),
        "{e}"
    );
    assert!(!d.join(".lock").exists());
    if let Some((start, boot)) = me() {
        // Held by a live process (this test) with its start time: refused even on --resume.
        let live = format!(
            "pid {}\nhost {host}\nboot_id {boot}\nprocess_start {start}\ncommand biped table1\n",
            std::process::id()
        );
        std::fs::write(d.join(".lock"), &live).unwrap();
        let o = run(&small(&d), &[]);
        assert!(!o.status.success());
        assert_eq!(std::fs::read_to_string(d.join(".lock")).unwrap(), live);
        // The same PID with another start time (the PID reused): stale.
        let reused = live.replace(&format!("process_start {start}"), "process_start 1");
        std::fs::write(d.join(".lock"), &reused).unwrap();
        let e = ok(&run(&small(&d), &[]));
        assert!(e.contains("is now another process"), "{e}");
        // An old lock (no boot id) of a process that is gone: not provably stale, refused.
        let mut child = Command::new("true").spawn().unwrap();
        let gone = child.id();
        child.wait().unwrap();
        let old = format!("pid {gone}\nhost {host}\nstarted 0\n");
        std::fs::write(d.join(".lock"), &old).unwrap();
        let o = run(&small(&d), &[]);
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            !o.status.success() && e.contains("stale") && e.contains("remove"),
            "{e}"
        );
        assert_eq!(std::fs::read_to_string(d.join(".lock")).unwrap(), old);
    }
    let _ = std::fs::remove_dir_all(&b);
}

/// The block of `docs/scaling.md` that follows `after` (a fenced `sh` block).
fn doc_block(after: &str) -> String {
    let doc = include_str!("../../../../docs/scaling.md");
    let from = doc.find(after).expect("the heading") + after.len();
    let rest = &doc[from..];
    let start = rest.find("```sh\n").expect("a sh block") + 6;
    let end = start + rest[start..].find("```").unwrap();
    rest[start..end].to_string()
}

/// The Slurm recipe of docs/scaling.md, run as Slurm would run it (its variables set, in the
/// folder sbatch ran in), with a small study: every task, a requeue of a killed task (its lock
/// left), and the merge line, give the whole study's files.
#[test]
fn the_slurm_recipe_runs_as_written() {
    let b = temp("slurm");
    let script =
        doc_block("resubmissions:\n\n").replace("--sims 1000 --steps 300", "--sims 4 --steps 40");
    assert!(!script.contains("rm -f"), "{script}");
    std::fs::write(b.join("biped-shards.sh"), &script).unwrap();
    let bin = b.join("target/release");
    std::fs::create_dir_all(&bin).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_biped"), bin.join("biped")).unwrap();
    std::fs::create_dir_all(b.join("runs")).unwrap();
    let task = |i: u32, job: &str| {
        Command::new("bash")
            .arg(b.join("biped-shards.sh"))
            .current_dir(std::env::temp_dir()) // the script goes to SLURM_SUBMIT_DIR itself
            .env("SLURM_SUBMIT_DIR", &b)
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("SLURM_JOB_ID", job)
            .env("SLURM_CPUS_PER_TASK", "1")
            .env("SHARDS", "3")
            .output()
            .unwrap()
    };
    for i in 1..=3 {
        ok(&task(i, &format!("100{i}")));
    }
    // A requeued task 2: its earlier attempt killed on another node, its lock left.
    let shard2 = b.join("runs/shard-2");
    std::fs::write(
        shard2.join(".lock"),
        "pid 9\nhost node-9\nboot_id x\nslurm_job_id 1002\nslurm_array_task_id 2\n",
    )
    .unwrap();
    let e = ok(&task(2, "1002"));
    assert!(e.contains("took over the stale lock"), "{e}");
    let merge = doc_block("and once every task is done:\n\n");
    let o = Command::new("bash")
        .args(["-c", &merge])
        .current_dir(&b)
        .output()
        .unwrap();
    ok(&o);
    let whole = b.join("whole");
    ok(&run(
        &[
            "table1",
            "--sims",
            "4",
            "--steps",
            "40",
            "--seed",
            "7",
            "--out",
            &s(&whole),
        ]
        .map(String::from),
        &[],
    ));
    assert_eq!(files(&b.join("runs/merged")), files(&whole));
    let _ = std::fs::remove_dir_all(&b);
}
