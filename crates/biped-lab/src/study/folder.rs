//! A study's results folder: which files are the program's, and running, resuming, replacing
//! and merging studies in folders (atomic writes in `atomic.rs`, the lock in `lock.rs`).

use super::atomic::{write_atomic, write_atomic_with};
use super::lock::{FolderLock, held};
use super::{
    Shard, StudyRecord, StudySpec, Table1Row, WalkLine, read_lines, read_record, run_appending,
    write_jsonl, write_results,
};
use crate::LabError;
use std::path::{Path, PathBuf};

/// The files a study run or a merge writes into its folder (and may remove with `--force`),
/// besides temporary files `.{one of these}.{pid}.{counter}.tmp` and the `.lock`.
pub const STUDY_FILES: [&str; 14] = [
    "study.json",
    "walks.jsonl",
    "table1.md",
    "table1.csv",
    "table1.json",
    "table2.md",
    "table3.md",
    "table3.csv",
    "table3.json",
    "human_likeness.json",
    "report.md",
    "fig2.svg",
    "fig2.png",
    "fig2.json",
];

/// Temporary files of earlier versions of the program (`name.tmp` beside each file).
const OLD_TEMPORARY: [&str; 8] = [
    "study.tmp",
    "walks.tmp",
    "table1.tmp",
    "table2.tmp",
    "table3.tmp",
    "human_likeness.tmp",
    "report.tmp",
    "fig2.tmp",
];

/// The lock file of a study folder.
pub const LOCK_FILE: &str = ".lock";

fn is_temporary(name: &str) -> bool {
    if OLD_TEMPORARY.contains(&name) {
        return true;
    }
    let Some(rest) = name.strip_prefix('.').and_then(|r| r.strip_suffix(".tmp")) else {
        return false;
    };
    STUDY_FILES.iter().any(|f| {
        rest.strip_prefix(f)
            .and_then(|r| r.strip_prefix('.'))
            .and_then(|r| r.split_once('.'))
            .is_some_and(|(pid, n)| {
                !pid.is_empty()
                    && !n.is_empty()
                    && pid.bytes().all(|b| b.is_ascii_digit())
                    && n.bytes().all(|b| b.is_ascii_digit())
            })
    })
}

/// What a folder holds, by the program's view of it.
struct Contents {
    /// `study.json` is there.
    study: bool,
    /// `table1.json` is there (a finished study).
    finished: bool,
    /// Files the program writes (regular files or links).
    ours: Vec<PathBuf>,
    /// Temporary files of interrupted writes.
    temporary: Vec<PathBuf>,
    /// Everything else, by name.
    unknown: Vec<String>,
}

impl Contents {
    fn of(dir: &Path) -> Result<Self, LabError> {
        let read = |e: std::io::Error| LabError::Read {
            path: dir.display().to_string(),
            reason: e.to_string(),
        };
        let mut c = Contents {
            study: false,
            finished: false,
            ours: Vec::new(),
            temporary: Vec::new(),
            unknown: Vec::new(),
        };
        for entry in std::fs::read_dir(dir).map_err(read)? {
            let entry = entry.map_err(read)?;
            let name = entry.file_name();
            let Some(name) = name.to_str() else {
                c.unknown.push(name.to_string_lossy().into_owned());
                continue;
            };
            if name == LOCK_FILE {
                continue;
            }
            let not_dir = entry.file_type().is_ok_and(|t| !t.is_dir());
            if not_dir && STUDY_FILES.contains(&name) {
                c.study |= name == "study.json";
                c.finished |= name == "table1.json";
                c.ours.push(entry.path());
            } else if not_dir && is_temporary(name) {
                c.temporary.push(entry.path());
            } else {
                c.unknown.push(name.to_string());
            }
        }
        c.unknown.sort();
        Ok(c)
    }

    fn is_empty(&self) -> bool {
        self.ours.is_empty() && self.temporary.is_empty() && self.unknown.is_empty()
    }

    fn unknown_list(&self) -> String {
        let mut names: Vec<String> = self
            .unknown
            .iter()
            .take(5)
            .map(|n| format!("`{n}`"))
            .collect();
        if self.unknown.len() > 5 {
            names.push(format!("and {} more", self.unknown.len() - 5));
        }
        names.join(", ")
    }

    /// Remove the program's files (results first, `study.json` last) and temporary files.
    fn remove_ours(&self) -> Result<usize, LabError> {
        let mut files: Vec<&PathBuf> = self.temporary.iter().chain(&self.ours).collect();
        files.sort_by_key(|p| {
            (
                p.file_name().is_some_and(|n| n == "study.json"),
                p.file_name().is_some_and(|n| n == "walks.jsonl"),
            )
        });
        for p in &files {
            match std::fs::remove_file(p) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => {
                    return Err(LabError::Write {
                        path: p.display().to_string(),
                        reason: format!("cannot remove it: {e}"),
                    });
                }
            }
        }
        Ok(files.len())
    }
}

/// How [`run_study`] uses its folder.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StudyOptions {
    /// Worker threads (0: all cores; at most [`crate::limits::MAX_THREADS`]).
    pub threads: usize,
    /// Run only this part of the walks.
    pub shard: Option<Shard>,
    /// Continue the study in the folder (the same options), keeping its finished walks; a
    /// missing or empty folder starts the study.
    pub resume: bool,
    /// Replace what the folder holds when it is not empty: the program's files are removed
    /// first; a folder with other files is refused all the same.
    pub force: bool,
}

/// What [`run_study`] did.
#[derive(Clone, Debug, PartialEq)]
pub struct FolderRun {
    /// Table I (empty for a shard).
    pub rows: Vec<Table1Row>,
    /// Walks of the study (or of the shard).
    pub walks: u64,
    /// Walks run now.
    pub ran: u64,
    /// Walks kept from the folder (`--resume`).
    pub kept: u64,
}

fn folder_error(dir: &Path, reason: String) -> LabError {
    LabError::StudyFolder {
        path: dir.display().to_string(),
        reason,
    }
}

/// Make `out` ready for a new study or merge: empty, or (with `force`) emptied of the program's
/// files; a folder holding anything else is refused (nothing removed). `resume`: whether to
/// suggest `--resume` (`table1`).
fn clear_for_new(
    out: &Path,
    c: &Contents,
    force: bool,
    resume: bool,
    note: &dyn Fn(&str),
) -> Result<(), LabError> {
    if c.is_empty() {
        return Ok(());
    }
    let holds = if c.study && c.finished {
        "it holds a finished study"
    } else if c.study {
        "it holds an unfinished study (or a shard)"
    } else if c.unknown.is_empty() {
        "it holds files of a study but no `study.json`"
    } else {
        "it is not a study folder"
    };
    let continue_it = if c.study && resume {
        "continue the study with --resume, "
    } else {
        ""
    };
    if !c.unknown.is_empty() {
        return Err(folder_error(
            out,
            format!(
                "{holds} and holds files biped did not write ({}): biped replaces only a folder that holds nothing but its own files, so nothing was changed (with or without --force); {continue_it}move the other files away or choose another --out",
                c.unknown_list()
            ),
        ));
    }
    if !force {
        return Err(folder_error(
            out,
            format!(
                "{holds}: not replaced; {continue_it}replace it with --force, or choose another --out"
            ),
        ));
    }
    let n = c.remove_ours()?;
    note(&format!(
        "--force: removed {n} files of the previous study in {}",
        out.display()
    ));
    Ok(())
}

/// Run the study (or one shard of it) into `out`, locked (`out/.lock`) for the run: walk
/// records are appended to `walks.jsonl` as walks finish, so an interrupted run loses nothing and
/// `resume` continues it; at the end the file is rewritten in index order and, for a whole
/// study, the tables and the figure are written.
///
/// A folder that is not empty is refused unless `resume` (the same study: its records are
/// checked and kept) or `force` (the program's files are removed first; a folder with other
/// files is refused all the same). At the first write that fails no further walk starts, the
/// records written are kept and the error names the file. `note` receives remarks (starting on
/// `--resume`, files removed); `progress` is called per walk done.
pub fn run_study(
    spec: &StudySpec,
    out: &Path,
    options: &StudyOptions,
    note: &dyn Fn(&str),
    progress: &(dyn Fn() + Sync),
) -> Result<FolderRun, LabError> {
    spec.validate()?;
    crate::limits::count("threads", options.threads, 0, crate::limits::MAX_THREADS)?;
    let shard = options.shard;
    if let Some(s) = shard {
        s.validate()?;
    }
    if options.resume && options.force {
        return Err(LabError::Usage(
            "--resume keeps a study and --force replaces it: give one of them".into(),
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| LabError::Write {
        path: out.display().to_string(),
        reason: e.to_string(),
    })?;
    let _lock = FolderLock::acquire(out, "table1")?;
    let contents = Contents::of(out)?;
    let record = StudyRecord {
        spec: spec.clone(),
        shard,
    };
    let walks_path = out.join("walks.jsonl");
    let mut existing = Vec::new();
    if options.resume && contents.study {
        let old = read_record(out)?
            .ok_or_else(|| folder_error(out, "--resume: `study.json` disappeared".into()))?;
        if old != record {
            let diffs = old.differences(&record, "the folder's study", "this run");
            return Err(folder_error(
                out,
                format!(
                    "--resume: it holds a different study: {}; run with the same options or another --out",
                    diffs.join("; ")
                ),
            ));
        }
        existing = read_lines(out, &record)?;
        for t in &contents.temporary {
            let _ = std::fs::remove_file(t);
        }
    } else if options.resume && !(contents.ours.is_empty() && contents.unknown.is_empty()) {
        let files: Vec<String> = contents
            .ours
            .iter()
            .filter_map(|p| p.file_name())
            .map(|n| format!("`{}`", n.to_string_lossy()))
            .chain(contents.unknown.iter().map(|n| format!("`{n}`")))
            .take(5)
            .collect();
        return Err(folder_error(
            out,
            format!(
                "--resume: it holds no study (no `study.json`) but other files ({}); choose another --out",
                files.join(", ")
            ),
        ));
    } else if options.resume {
        // Empty, or only temporary files of a run killed while writing its first file.
        for t in &contents.temporary {
            let _ = std::fs::remove_file(t);
        }
        note(&format!(
            "--resume: no study in {} yet: starting it",
            out.display()
        ));
    } else {
        clear_for_new(out, &contents, options.force, true, note)?;
    }
    write_atomic(
        &out.join("study.json"),
        serde_json::to_string_pretty(&record).expect("serialises") + "\n",
    )?;
    // The kept records only (drops a cut-short last line before appending).
    write_atomic_with(&walks_path, |w| write_jsonl(w, &existing))?;
    let done: std::collections::BTreeSet<u64> = existing.iter().map(|l| l.index).collect();
    for _ in &existing {
        progress();
    }
    let mut file = std::fs::OpenOptions::new()
        .append(true)
        .open(&walks_path)
        .map_err(|e| LabError::Write {
            path: walks_path.display().to_string(),
            reason: e.to_string(),
        })?;
    // Fig. 2's walks keep their stride cycles when this run writes the results (no shard).
    let record = |w: &super::Walk| shard.is_none() && super::is_fig2_walk(w);
    let appended = run_appending(
        spec,
        options.threads,
        shard,
        &done,
        &mut file,
        progress,
        &record,
    )?;
    drop(file);
    if let Some(e) = appended.failed {
        return Err(LabError::Write {
            path: walks_path.display().to_string(),
            reason: format!(
                "{e}; the run stopped there: {} records are kept in the file ({} new), so free the space and continue with --resume",
                existing.len() as u64 + appended.written,
                appended.written
            ),
        });
    }
    let kept = existing.len() as u64;
    let ran = appended.lines.len() as u64;
    let cycles = appended.cycles;
    let mut lines = existing;
    lines.extend(appended.lines);
    lines.sort_by_key(|l| l.index);
    write_atomic_with(&walks_path, |w| write_jsonl(w, &lines))?;
    let rows = if shard.is_some() {
        Vec::new()
    } else {
        // The report's own walks (Fig. 2, human-likeness) keep to `--threads` too.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(super::worker_threads(
                options.threads,
                spec.subjects.len() as u64,
            ))
            .build()
            .map_err(|e| LabError::Usage(format!("thread pool: {e}")))?;
        pool.install(|| write_results(spec, &lines, &cycles, out))?
    };
    Ok(FolderRun {
        rows,
        walks: spec.walks().in_shard(shard).len(),
        ran,
        kept,
    })
}

/// [`run_study`] without `force` (a non-empty folder is refused unless `resume`) and without
/// notes. Returns Table I (empty for a shard).
pub fn run_to_folder(
    spec: &StudySpec,
    threads: usize,
    out: &Path,
    shard: Option<Shard>,
    resume: bool,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Table1Row>, LabError> {
    let options = StudyOptions {
        threads,
        shard,
        resume,
        force: false,
    };
    Ok(run_study(spec, out, &options, &|_| {}, progress)?.rows)
}

/// What [`merge_into`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Merged {
    /// The study.
    pub spec: StudySpec,
    /// Table I.
    pub rows: Vec<Table1Row>,
}

/// Combine shard folders into `out` (see [`merge_into`]); a non-empty `out` is refused.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Vec<Table1Row>, LabError> {
    Ok(merge_into(dirs, out, false, &|_| {})?.rows)
}

/// Combine shard folders into `out`: the same study in each, every record checked, every walk
/// exactly once. Refused: a folder given twice, `out` among the inputs, an input in use (locked),
/// and a non-empty `out` unless `force` (as [`run_study`]). `out` is locked while it is written.
pub fn merge_into(
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    note: &dyn Fn(&str),
) -> Result<Merged, LabError> {
    let usage = |m: String| LabError::Usage(format!("merge: {m}"));
    if dirs.is_empty() {
        return Err(usage("no folders given".into()));
    }
    let mut canonical: Vec<PathBuf> = Vec::new();
    for dir in dirs {
        let c = std::fs::canonicalize(dir).map_err(|e| LabError::Read {
            path: dir.display().to_string(),
            reason: e.to_string(),
        })?;
        if let Some(i) = canonical.iter().position(|p| *p == c) {
            return Err(usage(format!(
                "`{}` and `{}` are the same folder",
                dirs[i].display(),
                dir.display()
            )));
        }
        canonical.push(c);
    }
    if let Ok(o) = std::fs::canonicalize(out)
        && let Some(i) = canonical.iter().position(|p| *p == o)
    {
        return Err(usage(format!(
            "the output `{}` is the input `{}`: merge into a new folder",
            out.display(),
            dirs[i].display()
        )));
    }
    let mut spec: Option<(StudySpec, &PathBuf)> = None;
    let mut all: Vec<(WalkLine, usize)> = Vec::new();
    for (k, dir) in dirs.iter().enumerate() {
        if dir.join(LOCK_FILE).exists() {
            return Err(held(dir, &dir.join(LOCK_FILE)));
        }
        let record = read_record(dir)?.ok_or_else(|| {
            folder_error(dir, "merge: no `study.json`: not a study folder".into())
        })?;
        match &spec {
            None => spec = Some((record.spec.clone(), dir)),
            Some((s, first)) if *s != record.spec => {
                let diffs = s.differences(
                    &record.spec,
                    &format!("`{}`", first.display()),
                    &format!("`{}`", dir.display()),
                );
                return Err(usage(format!(
                    "`{}` holds a different study: {}",
                    dir.display(),
                    diffs.join("; ")
                )));
            }
            _ => {}
        }
        all.extend(read_lines(dir, &record)?.into_iter().map(|l| (l, k)));
    }
    let (spec, _) = spec.expect("at least one folder");
    all.sort_by_key(|(l, _)| l.index);
    if let Some(w) = all.windows(2).find(|w| w[0].0.index == w[1].0.index) {
        return Err(usage(format!(
            "walk {} appears in two folders (`{}` and `{}`)",
            w[0].0.index,
            dirs[w[0].1].display(),
            dirs[w[1].1].display()
        )));
    }
    let total = spec.walk_count();
    let missing = total - all.len() as u64;
    if missing > 0 {
        let first = (0..total)
            .zip(
                all.iter()
                    .map(|(l, _)| l.index)
                    .chain(std::iter::repeat(u64::MAX)),
            )
            .find(|(i, have)| i != have)
            .map_or(0, |(i, _)| i);
        return Err(usage(format!(
            "{missing} of the study's {total} walks are missing, the first walk {first} (a shard not finished?)"
        )));
    }
    let lines: Vec<WalkLine> = all.into_iter().map(|(l, _)| l).collect();
    std::fs::create_dir_all(out).map_err(|e| LabError::Write {
        path: out.display().to_string(),
        reason: e.to_string(),
    })?;
    let _lock = FolderLock::acquire(out, "merge")?;
    clear_for_new(out, &Contents::of(out)?, force, false, note)?;
    let record = StudyRecord {
        spec: spec.clone(),
        shard: None,
    };
    write_atomic(
        &out.join("study.json"),
        serde_json::to_string_pretty(&record).expect("serialises") + "\n",
    )?;
    write_atomic_with(&out.join("walks.jsonl"), |w| write_jsonl(w, &lines))?;
    let rows = write_results(&spec, &lines, &std::collections::BTreeMap::new(), out)?;
    Ok(Merged { spec, rows })
}
