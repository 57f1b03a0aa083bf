//! A Monte-Carlo study's output folder and its records: bounded counts, locking, refusing to
//! overwrite, checked and checksummed records on `--resume` and `merge`, atomic writes, clear
//! messages, and failing writes that stop the study and keep what was written.

use biped_lab::limits::MAX_THREADS;
use biped_lab::study::{
    self, FolderLock, MAX_SIMS, MAX_STEPS, Shard, StudySpec, WalkLine, run_appending,
    worker_threads, write_atomic, write_atomic_with,
};
use biped_model::Subject;
use biped_variability::Version;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

pub(crate) use super::biped;
pub(crate) use biped_testkit::cli::{ok, refused, stderr};

/// A fresh folder for one test.
pub(crate) fn base(name: &str) -> PathBuf {
    biped_testkit::cli::temp_dir(&format!("folder-{name}"))
}

pub(crate) fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A small study without version 3 (no figure, fast): 2 versions × 1 subject × 2 sims.
pub(crate) const SMALL: [&str; 11] = [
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

pub(crate) fn small(extra: &[&str]) -> Output {
    let mut a: Vec<&str> = SMALL.to_vec();
    a.extend_from_slice(extra);
    biped(&a)
}

pub(crate) fn small_spec(seed: u64) -> StudySpec {
    StudySpec {
        versions: vec![Version::V1, Version::V2],
        subjects: vec![Subject::Average],
        sims: 2,
        steps: 30,
        seed,
        contact_checks: true,
        tolerance: biped_control::human::walk::WALK_TOLERANCE,
        preset: biped_variability::Preset::DEFAULT,
        step_duration_multiple: None,
        double_support: false,
        clock: None,
        prosthesis: None,
    }
}

pub(crate) fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// Names in `dir`, sorted.
pub(crate) fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

pub(crate) fn temporaries(dir: &Path) -> Vec<String> {
    names(dir)
        .into_iter()
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

pub(crate) fn copy_dir(from: &Path, to: &Path) {
    let _ = std::fs::remove_dir_all(to);
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

/// FNV-1a 64, written out again here to pin the documented checksum.
pub(crate) fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// Replace the first `from` in line `n` (1-based) of `path` by `to`.
pub(crate) fn edit_line(path: &Path, n: usize, from: &str, to: &str) {
    let text = read(path);
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    assert!(lines[n - 1].contains(from), "{from} not in line {n}");
    lines[n - 1] = lines[n - 1].replacen(from, to, 1);
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

pub(crate) fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|h| h.trim().to_string())
        .unwrap_or_default()
}

/// Accepts `records` records (counted by flushes), then fails every write.
pub(crate) struct FailAfter {
    pub(crate) records: usize,
    pub(crate) bytes: Vec<u8>,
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

mod counts;
mod folder;
mod records;
mod writes;
