//! The results folder of any kind of run: what it holds, new / resume / force, append and
//! finish, and merge.

use super::{
    FolderLock, Kind, LOCK_FILE, MANIFEST_FILE, Record, held, kind_of_folder, manifest_text,
    read_config, read_records, write_atomic, write_atomic_with, write_jsonl,
};
use crate::LabError;
use crate::shard::Shard;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

/// The error of a folder that cannot be used as asked.
pub(crate) fn folder_error(dir: &Path, reason: String) -> LabError {
    LabError::StudyFolder {
        path: dir.display().to_string(),
        reason,
    }
}

fn is_temporary<K: Kind>(name: &str) -> bool {
    if K::OLD_TEMPORARY.contains(&name) {
        return true;
    }
    let Some(rest) = name.strip_prefix('.').and_then(|r| r.strip_suffix(".tmp")) else {
        return false;
    };
    K::FILES.iter().chain(&[MANIFEST_FILE]).any(|f| {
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

/// What a folder holds, by the view of kind `K`.
struct Contents {
    /// The configuration file is there.
    config: bool,
    /// The results are there (a finished run).
    finished: bool,
    /// Files the program writes (regular files or links).
    ours: Vec<PathBuf>,
    /// Temporary files of interrupted writes.
    temporary: Vec<PathBuf>,
    /// Everything else, by name.
    unknown: Vec<String>,
}

impl Contents {
    fn of<K: Kind>(dir: &Path) -> Result<Self, LabError> {
        let read = |e: std::io::Error| LabError::Read {
            path: dir.display().to_string(),
            reason: e.to_string(),
        };
        let mut c = Contents {
            config: false,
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
            if name == LOCK_FILE || name == super::lock::TAKEOVER_FILE {
                continue;
            }
            let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
            if is_dir && K::DIRS.contains(&name) {
                continue;
            }
            if !is_dir && (name == MANIFEST_FILE || K::FILES.contains(&name)) {
                c.config |= name == K::CONFIG_FILE;
                c.finished |= name == K::FINISHED_FILE;
                c.ours.push(entry.path());
            } else if !is_dir && is_temporary::<K>(name) {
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

    /// Remove the program's files (results first, the records, then the configuration and the
    /// manifest last) and temporary files.
    fn remove_ours<K: Kind>(&self) -> Result<usize, LabError> {
        let mut files: Vec<&PathBuf> = self.temporary.iter().chain(&self.ours).collect();
        files.sort_by_key(|p| {
            let is = |n: &str| p.file_name().is_some_and(|f| f == n);
            (is(MANIFEST_FILE), is(K::CONFIG_FILE), is(K::RECORDS_FILE))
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

    fn remove_temporary(&self) {
        for t in &self.temporary {
            let _ = std::fs::remove_file(t);
        }
    }
}

/// How a run uses its folder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Policy {
    /// A missing or empty folder only.
    New,
    /// Continue the run in the folder (the same options), keeping its checked records; a
    /// missing or empty folder starts it.
    Resume,
    /// Replace what the folder holds: the program's files are removed first; a folder with
    /// other files is refused all the same.
    Force,
}

impl Policy {
    /// The policy of `--resume` and `--force` (refused together).
    pub fn of_flags(resume: bool, force: bool) -> Result<Policy, LabError> {
        match (resume, force) {
            (true, true) => Err(LabError::Usage(
                "--resume keeps a run and --force replaces it: give one of them".into(),
            )),
            (true, false) => Ok(Policy::Resume),
            (false, true) => Ok(Policy::Force),
            (false, false) => Ok(Policy::New),
        }
    }
}

/// Refuse a folder that holds another kind of run (named by its manifest or its files).
fn refuse_other_kind<K: Kind>(dir: &Path) -> Result<(), LabError> {
    match kind_of_folder(dir)? {
        Some(other) if other != K::KIND => Err(folder_error(
            dir,
            format!(
                "it holds a {other}, not a {}: nothing was changed; choose another --out",
                K::KIND
            ),
        )),
        _ => Ok(()),
    }
}

/// Make `out` ready for a new run or merge: empty, or (with `force`) emptied of the program's
/// files; a folder holding anything else is refused (nothing removed). `resume`: whether to
/// suggest `--resume`.
fn clear_for_new<K: Kind>(
    out: &Path,
    c: &Contents,
    force: bool,
    resume: bool,
    note: &dyn Fn(&str),
) -> Result<(), LabError> {
    if c.is_empty() {
        return Ok(());
    }
    let noun = K::KIND;
    let holds = if c.config && c.finished {
        format!("it holds a finished {noun}")
    } else if c.config {
        format!("it holds an unfinished {noun} (or a shard)")
    } else if c.unknown.is_empty() {
        format!("it holds files of a {noun} but no `{}`", K::CONFIG_FILE)
    } else {
        format!("it is not a {noun} folder")
    };
    let continue_it = if c.config && resume {
        format!("continue the {noun} with --resume, ")
    } else {
        String::new()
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
    let n = c.remove_ours::<K>()?;
    note(&format!(
        "--force: removed {n} files of the previous {noun} in {}",
        out.display()
    ));
    Ok(())
}

fn create_dir(dir: &Path) -> Result<(), LabError> {
    std::fs::create_dir_all(dir).map_err(|e| LabError::Write {
        path: dir.display().to_string(),
        reason: e.to_string(),
    })
}

/// A locked results folder of kind `K`, ready for its records: its manifest and configuration
/// written, its records file holding the records kept. The lock goes when it is dropped.
#[derive(Debug)]
pub struct Folder<K: Kind> {
    dir: PathBuf,
    _lock: FolderLock,
    _kind: PhantomData<K>,
}

impl<K: Kind> Folder<K> {
    /// Open `dir` for `run` (or its `shard`) under `policy`, locked for `command`: returns the
    /// folder and the records kept (`Policy::Resume`, each checked). `note` receives remarks
    /// (starting on `--resume`, files removed, a stale lock taken over).
    pub fn open(
        dir: &Path,
        run: &K::Run,
        shard: Option<Shard>,
        policy: Policy,
        command: &str,
        note: &dyn Fn(&str),
    ) -> Result<(Folder<K>, Vec<K::Record>), LabError> {
        create_dir(dir)?;
        let lock = FolderLock::acquire_noting(dir, command, policy == Policy::Resume, note)?;
        refuse_other_kind::<K>(dir)?;
        let contents = Contents::of::<K>(dir)?;
        let noun = K::KIND;
        let mut kept = Vec::new();
        match policy {
            Policy::Resume if contents.config => {
                let (old_run, old_shard) = read_config::<K>(dir)?.ok_or_else(|| {
                    folder_error(dir, format!("--resume: `{}` disappeared", K::CONFIG_FILE))
                })?;
                let mine = format!("the folder's {noun}");
                let mut diffs = K::differences(&old_run, run, &mine, "this run");
                if old_shard != shard {
                    let part = |s: Option<Shard>| {
                        s.map_or(format!("the whole {noun}"), |s| format!("{s}"))
                    };
                    diffs.push(format!(
                        "`--shard`: {mine} has {}, this run {}",
                        part(old_shard),
                        part(shard)
                    ));
                }
                if old_run != *run || old_shard != shard {
                    if diffs.is_empty() {
                        diffs.push(format!("its `{}` differs", K::CONFIG_FILE));
                    }
                    return Err(folder_error(
                        dir,
                        format!(
                            "--resume: it holds a different {noun}: {}; run with the same options or another --out",
                            diffs.join("; ")
                        ),
                    ));
                }
                kept = read_records::<K>(dir, run, shard)?;
                contents.remove_temporary();
            }
            Policy::Resume if !(contents.ours.is_empty() && contents.unknown.is_empty()) => {
                // Never emptied: its records may be all that is left of a long run.
                let files: Vec<String> = contents
                    .ours
                    .iter()
                    .filter_map(|p| p.file_name())
                    .map(|n| format!("`{}`", n.to_string_lossy()))
                    .chain(contents.unknown.iter().map(|n| format!("`{n}`")))
                    .take(5)
                    .collect();
                return Err(folder_error(
                    dir,
                    format!(
                        "--resume: it holds no {noun} (no `{}`) but other files ({}); nothing was changed: choose another --out",
                        K::CONFIG_FILE,
                        files.join(", ")
                    ),
                ));
            }
            Policy::Resume => {
                // Empty, or only temporary files of a run killed while writing its first file.
                contents.remove_temporary();
                note(&format!(
                    "--resume: no {noun} in {} yet: starting it",
                    dir.display()
                ));
            }
            Policy::New | Policy::Force => {
                clear_for_new::<K>(dir, &contents, policy == Policy::Force, true, note)?;
            }
        }
        let folder = Folder {
            dir: dir.to_path_buf(),
            _lock: lock,
            _kind: PhantomData,
        };
        folder.write_head(run, shard)?;
        // The kept records only (drops a cut-short last line before appending).
        folder.rewrite(&kept)?;
        Ok((folder, kept))
    }

    fn write_head(&self, run: &K::Run, shard: Option<Shard>) -> Result<(), LabError> {
        write_atomic(&self.dir.join(MANIFEST_FILE), manifest_text(K::KIND))?;
        write_atomic(&self.dir.join(K::CONFIG_FILE), K::config_text(run, shard))
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// The records file.
    pub fn records_path(&self) -> PathBuf {
        self.dir.join(K::RECORDS_FILE)
    }

    /// The records file opened for appending (one whole line per record, each written and
    /// flushed at once, so a killed run loses at most the line it was writing).
    pub fn appender(&self) -> Result<std::fs::File, LabError> {
        let path = self.records_path();
        std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| LabError::Write {
                path: path.display().to_string(),
                reason: e.to_string(),
            })
    }

    /// Append one record to `file` ([`Folder::appender`]).
    pub fn append(&self, file: &mut std::fs::File, record: &K::Record) -> Result<(), LabError> {
        use std::io::Write as _;
        let line = serde_json::to_string(record).expect("record serialises") + "\n";
        file.write_all(line.as_bytes())
            .and_then(|()| file.flush())
            .map_err(|e| LabError::Write {
                path: self.records_path().display().to_string(),
                reason: format!("{e}; the records written so far are kept: continue with --resume"),
            })
    }

    /// Rewrite the records file with `records` (atomically).
    pub fn rewrite(&self, records: &[K::Record]) -> Result<(), LabError> {
        write_atomic_with(&self.records_path(), |w| write_jsonl(w, records))
    }

    /// Rewrite the records file with every record, in index order (the end of a run).
    pub fn finish(&self, records: &mut [K::Record]) -> Result<(), LabError> {
        records.sort_by_key(|r| r.index());
        self.rewrite(records)
    }

    /// Write one of the kind's files (atomically).
    pub fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> Result<(), LabError> {
        debug_assert!(
            K::FILES.contains(&name),
            "{name} is not a file of a {}",
            K::KIND
        );
        write_atomic(&self.dir.join(name), bytes)
    }
}

/// What [`merge`] read: the whole run and all its records, in index order, and the output
/// folder (locked, its manifest, configuration and records written) for the results.
#[derive(Debug)]
pub struct MergedRun<K: Kind> {
    /// The output folder.
    pub folder: Folder<K>,
    /// The run.
    pub run: K::Run,
    /// Every record, in index order.
    pub records: Vec<K::Record>,
}

/// Combine the shard folders `dirs` of one run of kind `K` into `out`: the same run in each,
/// every record checked, every record exactly once. Refused: no folder, a folder given twice,
/// `out` among the inputs (compared after resolving `.`, `..` and links), an input in use
/// (locked), an input of another kind or run, a record twice or missing, and a non-empty
/// `out` unless `force` (which removes only the program's files: a folder holding others is
/// refused all the same). `out` is locked while it is written.
pub fn merge<K: Kind>(
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    note: &dyn Fn(&str),
) -> Result<MergedRun<K>, LabError> {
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
    let noun = K::KIND;
    let mut run: Option<(K::Run, &PathBuf)> = None;
    let mut all: Vec<(K::Record, usize)> = Vec::new();
    for (k, dir) in dirs.iter().enumerate() {
        if dir.join(LOCK_FILE).exists() {
            return Err(held(dir, &dir.join(LOCK_FILE)));
        }
        match kind_of_folder(dir)? {
            Some(other) if other != noun => {
                return Err(usage(format!(
                    "`{}` holds a {other} and `{}` a {noun}: merge folders of one kind",
                    dir.display(),
                    dirs[0].display()
                )));
            }
            _ => {}
        }
        let (this, shard) = read_config::<K>(dir)?.ok_or_else(|| {
            folder_error(
                dir,
                format!("merge: no `{}`: not a {noun} folder", K::CONFIG_FILE),
            )
        })?;
        match &run {
            None => run = Some((this.clone(), dir)),
            Some((r, first)) if *r != this => {
                let mut diffs = K::differences(
                    r,
                    &this,
                    &format!("`{}`", first.display()),
                    &format!("`{}`", dir.display()),
                );
                if diffs.is_empty() {
                    diffs.push(format!("their `{}` differ", K::CONFIG_FILE));
                }
                return Err(usage(format!(
                    "`{}` holds a different {noun}: {}",
                    dir.display(),
                    diffs.join("; ")
                )));
            }
            _ => {}
        }
        all.extend(
            read_records::<K>(dir, &this, shard)?
                .into_iter()
                .map(|r| (r, k)),
        );
    }
    let (run, _) = run.expect("at least one folder");
    all.sort_by_key(|(r, _)| r.index());
    if let Some(w) = all.windows(2).find(|w| w[0].0.index() == w[1].0.index()) {
        return Err(usage(format!(
            "{} {} appears in two folders (`{}` and `{}`)",
            K::ITEM,
            w[0].0.index(),
            dirs[w[0].1].display(),
            dirs[w[1].1].display()
        )));
    }
    let total = K::count(&run);
    let missing = total.saturating_sub(all.len() as u64);
    if missing > 0 {
        let first = (0..total)
            .zip(
                all.iter()
                    .map(|(r, _)| r.index())
                    .chain(std::iter::repeat(u64::MAX)),
            )
            .find(|(i, have)| i != have)
            .map_or(0, |(i, _)| i);
        return Err(usage(format!(
            "{missing} of the {noun}'s {total} {item}s are missing, the first {item} {first} (a shard not finished?)",
            item = K::ITEM
        )));
    }
    let records: Vec<K::Record> = all.into_iter().map(|(r, _)| r).collect();
    create_dir(out)?;
    let lock = FolderLock::acquire(out, "merge")?;
    refuse_other_kind::<K>(out)?;
    clear_for_new::<K>(out, &Contents::of::<K>(out)?, force, false, note)?;
    let folder = Folder {
        dir: out.to_path_buf(),
        _lock: lock,
        _kind: PhantomData,
    };
    folder.write_head(&run, None)?;
    folder.rewrite(&records)?;
    Ok(MergedRun {
        folder,
        run,
        records,
    })
}
