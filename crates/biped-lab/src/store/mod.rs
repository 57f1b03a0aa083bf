//! One results store for every kind of run (studies, sweeps): a folder of checked records and
//! the files made from them (docs/scaling.md, "The results folder").
//!
//! A kind of run ([`Kind`]) names its files, its configuration file and its record type
//! ([`Record`]: an index, a seal and a check). The folder type ([`Folder`]) does the rest, the
//! same for every kind:
//!
//! - `manifest.json`, naming the kind of run (`biped merge` reads it; a folder written before
//!   it existed is recognised by its configuration file, [`kind_of_folder`]);
//! - the lock (`lock.rs`: a provably stale lock is taken over on `--resume`), atomic writes
//!   (`atomic.rs`), and stopping cleanly on SIGTERM and SIGINT (`signals.rs`);
//! - new, resume and force ([`Policy`]): a folder is replaced only when it holds nothing but
//!   the program's own files, a resumed run keeps every checked record and drops a line cut
//!   short at the end, and a folder whose configuration file is gone is refused, not emptied;
//! - append and finish (the records rewritten in index order);
//! - merge ([`merge`]) with its refusals: an input given twice, the output among the inputs,
//!   an input in use, a different run, a record twice or missing, a non-empty output without
//!   `--force`, and an output holding files the program did not write.

mod atomic;
mod error;
mod folder;
mod lock;
pub mod signals;

pub(crate) use atomic::kind_of;
pub use atomic::{write_atomic, write_atomic_with};
pub use error::{ConfigError, ReadError, RecordError};
pub(crate) use folder::folder_error;
pub use folder::{Folder, MergedRun, Policy, merge};
pub(crate) use lock::held;
pub use lock::{FolderLock, stale_because};

use crate::LabError;
use crate::shard::Shard;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::Path;

/// The lock file of a results folder.
pub const LOCK_FILE: &str = ".lock";

/// The manifest of a results folder: `{"kind": "study", "format": 1}`.
pub const MANIFEST_FILE: &str = "manifest.json";

/// The version of the folder layout that [`MANIFEST_FILE`] records.
pub const FORMAT: u32 = 1;

/// One record of a run (a line of its records file): its place in the run, and the checksum
/// that ties it to its run.
pub trait Record: Serialize + DeserializeOwned + Send {
    /// What the record belongs to (a study's spec, a sweep's config).
    type Run;
    /// Its place in the run (walk index, point index).
    fn index(&self) -> u64;
    /// Give it the run's identity and its checksum.
    fn seal(&mut self, run: &Self::Run);
    /// Check that it belongs to `run` (and to `shard`), is consistent and unedited; the error
    /// says what is wrong.
    fn verify(&self, run: &Self::Run, shard: Option<Shard>) -> Result<(), RecordError>;
}

/// A kind of run stored in a results folder.
pub trait Kind {
    /// The kind's name in the manifest (`study`, `sweep`).
    const KIND: &'static str;
    /// The configuration file (`study.json`, `sweep_config.json`).
    const CONFIG_FILE: &'static str;
    /// The records file (`walks.jsonl`, `sweep.jsonl`).
    const RECORDS_FILE: &'static str;
    /// A file present only when the run's results were written (`table1.json`, `sweep.json`).
    const FINISHED_FILE: &'static str;
    /// Every file the kind writes into its folder (configuration, records, results), besides
    /// the manifest, the lock and temporary files.
    const FILES: &'static [&'static str];
    /// Subfolders the kind keeps (caches): never removed, and not counted as contents.
    const DIRS: &'static [&'static str] = &[];
    /// Temporary files of earlier versions of the program.
    const OLD_TEMPORARY: &'static [&'static str] = &[];
    /// One record, in words (`walk`, `point`).
    const ITEM: &'static str;
    /// The records file's record, in words (`walk record`, `sweep record`).
    const RECORD_NOUN: &'static str;
    /// What a run is (the part shared by its shards).
    type Run: Clone + PartialEq;
    /// Its records.
    type Record: Record<Run = Self::Run>;
    /// The configuration file's text for `run` and `shard`.
    fn config_text(run: &Self::Run, shard: Option<Shard>) -> String;
    /// Read the configuration file's text (checked).
    fn parse_config(text: &str) -> Result<(Self::Run, Option<Shard>), ConfigError>;
    /// How `new` differs from `old`, each as "`flag`: {mine} has …, {theirs} …".
    fn differences(old: &Self::Run, new: &Self::Run, mine: &str, theirs: &str) -> Vec<String>;
    /// The number of records of a whole run.
    fn count(run: &Self::Run) -> u64;
}

/// The kinds of run the program writes, with their configuration files (for folders written
/// before the manifest).
pub const KINDS: [(&str, &str); 2] = [("study", "study.json"), ("sweep", "sweep_config.json")];

#[derive(Serialize, serde::Deserialize)]
struct Manifest {
    #[serde(default)]
    kind: Option<String>,
    #[serde(default)]
    format: Option<u32>,
}

/// The manifest's text for `kind`.
pub(crate) fn manifest_text(kind: &str) -> String {
    let m = Manifest {
        kind: Some(kind.to_string()),
        format: Some(FORMAT),
    };
    serde_json::to_string_pretty(&m).expect("manifest serialises") + "\n"
}

/// The kind of run that `dir` holds: its manifest's `kind` or, in a folder without one (or a
/// manifest without the field, written before it), the kind whose configuration file is there.
/// `None`: no run of any kind.
pub fn kind_of_folder(dir: &Path) -> Result<Option<&'static str>, LabError> {
    let path = dir.join(MANIFEST_FILE);
    let bad = |reason: String| LabError::StudyFolder {
        path: path.display().to_string(),
        reason,
    };
    if let Some(text) = read_regular(&path).map_err(|e| bad(e.to_string()))? {
        let m: Manifest =
            serde_json::from_str(&text).map_err(|e| bad(format!("not a biped manifest: {e}")))?;
        if let Some(f) = m.format
            && f > FORMAT
        {
            return Err(bad(format!(
                "folder format {f}, newer than this biped's {FORMAT}: use a newer biped"
            )));
        }
        if let Some(kind) = m.kind {
            return KINDS
                .iter()
                .find(|(k, _)| *k == kind)
                .map(|(k, _)| Some(*k))
                .ok_or_else(|| {
                    bad(format!(
                        "`kind` is `{kind}`: this biped knows {}",
                        KINDS.map(|(k, _)| format!("`{k}`")).join(", ")
                    ))
                });
        }
    }
    Ok(KINDS
        .iter()
        .find(|(_, config)| dir.join(config).is_file())
        .map(|(k, _)| *k))
}

/// The text of `path` if it is a regular file (`None` when it does not exist); a FIFO, device
/// or folder is refused without reading it.
pub(crate) fn read_regular(path: &Path) -> Result<Option<String>, ReadError> {
    match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(ReadError::Io(e)),
        Ok(m) if !m.is_file() => {
            return Err(ReadError::NotRegular(kind_of(&m)));
        }
        Ok(_) => {}
    }
    Ok(Some(std::fs::read_to_string(path)?))
}

/// Read `dir`'s configuration file (`None` when there is none) and check it.
pub fn read_config<K: Kind>(dir: &Path) -> Result<Option<(K::Run, Option<Shard>)>, LabError> {
    let path = dir.join(K::CONFIG_FILE);
    let bad = |reason: String| LabError::StudyFolder {
        path: path.display().to_string(),
        reason,
    };
    let Some(text) = read_regular(&path).map_err(|e| bad(e.to_string()))? else {
        return Ok(None);
    };
    K::parse_config(&text)
        .map(Some)
        .map_err(|e| bad(e.to_string()))
}

/// Read and check `dir`'s records file against `run` and `shard`: every line must parse (a
/// last line cut short — an interrupted write — is dropped), pass [`Record::verify`] and not
/// repeat. Errors name the file, the line and what is wrong.
pub fn read_records<K: Kind>(
    dir: &Path,
    run: &K::Run,
    shard: Option<Shard>,
) -> Result<Vec<K::Record>, LabError> {
    let path = dir.join(K::RECORDS_FILE);
    let bad = |reason: String| LabError::WalkRecords {
        path: path.display().to_string(),
        reason,
    };
    let text = match read_regular(&path) {
        Ok(None) => return Ok(Vec::new()),
        Ok(Some(t)) => t,
        Err(e) => return Err(bad(e.to_string())),
    };
    let n = text.lines().count();
    let mut seen = std::collections::BTreeSet::new();
    let mut records = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let record: K::Record = match serde_json::from_str(raw) {
            Ok(r) => r,
            Err(_) if i + 1 == n && !text.ends_with('\n') => break, // cut short by an interruption
            Err(e) => {
                return Err(bad(format!(
                    "line {}: not a {} of this {}: {e}",
                    i + 1,
                    K::RECORD_NOUN,
                    K::KIND
                )));
            }
        };
        record
            .verify(run, shard)
            .map_err(|why| bad(format!("line {}: {why}", i + 1)))?;
        if !seen.insert(record.index()) {
            return Err(bad(format!(
                "line {}: {} {} appears twice",
                i + 1,
                K::ITEM,
                record.index()
            )));
        }
        records.push(record);
    }
    Ok(records)
}

/// Write `records` as JSON lines to `w`.
pub fn write_jsonl<R: Serialize>(w: &mut dyn std::io::Write, records: &[R]) -> std::io::Result<()> {
    for r in records {
        serde_json::to_writer(&mut *w, r)?;
        w.write_all(b"\n")?;
    }
    Ok(())
}
