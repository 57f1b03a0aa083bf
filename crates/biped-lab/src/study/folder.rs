//! A study's results folder: atomic writes, the lock that keeps two runs apart, which files are
//! the program's, and running, resuming, replacing and merging studies in folders.

use super::{
    Shard, StudyRecord, StudySpec, Table1Row, WalkLine, read_lines, read_record, run_appending,
    write_jsonl, write_results,
};
use crate::LabError;
use std::ffi::OsString;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// What a file system entry is, in words ("a folder", "a FIFO", …).
pub(crate) fn kind_of(m: &std::fs::Metadata) -> &'static str {
    let t = m.file_type();
    if t.is_dir() {
        return "a folder";
    }
    if t.is_symlink() {
        return "a symbolic link";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// Write `text` to `path` atomically; see [`write_atomic_with`].
pub fn write_atomic(path: &Path, text: impl AsRef<[u8]>) -> Result<(), LabError> {
    write_atomic_with(path, |w| w.write_all(text.as_ref()))
}

static TEMPORARY: AtomicU64 = AtomicU64::new(0);

/// Write what `fill` writes to `path` atomically: into a new temporary file of a unique name in
/// the same folder (`.{name}.{pid}.{counter}.tmp`, created exclusively, so no other file is
/// touched), flushed to disk, then renamed over `path`. On every error the temporary file is
/// removed and `path` is left as it was. A `path` that exists and is not a regular file (a
/// folder, a FIFO, a device) is refused and never replaced; a symbolic link to a regular file
/// is followed (the file it names is replaced, the link kept).
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), LabError> {
    let err = |p: &Path, reason: String| LabError::Write {
        path: p.display().to_string(),
        reason,
    };
    let target: PathBuf = match std::fs::metadata(path) {
        Ok(m) if m.is_file() => {
            let link = std::fs::symlink_metadata(path).is_ok_and(|l| l.file_type().is_symlink());
            if link {
                std::fs::canonicalize(path).map_err(|e| err(path, e.to_string()))?
            } else {
                path.to_path_buf()
            }
        }
        Ok(m) => {
            return Err(err(
                path,
                format!("it is {}, not a regular file: not replaced", kind_of(&m)),
            ));
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(path).is_ok() {
                return Err(err(
                    path,
                    "it is a symbolic link to nothing: not replaced".into(),
                ));
            }
            path.to_path_buf()
        }
        Err(e) => return Err(err(path, e.to_string())),
    };
    let name = target
        .file_name()
        .ok_or_else(|| err(path, "not a file name".into()))?;
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let (tmp, file) = {
        let mut attempt = 0;
        loop {
            let mut n = OsString::from(".");
            n.push(name);
            n.push(format!(
                ".{}.{}.tmp",
                std::process::id(),
                TEMPORARY.fetch_add(1, Ordering::Relaxed)
            ));
            let tmp = dir.join(n);
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&tmp)
            {
                Ok(f) => break (tmp, f),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => {
                    attempt += 1;
                }
                Err(e) => {
                    return Err(err(
                        path,
                        format!("cannot create a temporary file beside it: {e}"),
                    ));
                }
            }
        }
    };
    let written = (|| {
        let mut w = std::io::BufWriter::new(file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(err(path, e.to_string()));
    }
    if let Err(e) = std::fs::rename(&tmp, &target) {
        let _ = std::fs::remove_file(&tmp);
        return Err(err(path, e.to_string()));
    }
    Ok(())
}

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

/// The lock of a study folder: `DIR/.lock`, created exclusively and holding the process id, the
/// host and the start time; removed when dropped (at the end of the run, also on errors).
#[derive(Debug)]
pub struct FolderLock {
    path: PathBuf,
    content: String,
}

fn host_name() -> String {
    ["/proc/sys/kernel/hostname", "/etc/hostname"]
        .iter()
        .find_map(|p| std::fs::read_to_string(p).ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// `secs` since the Unix epoch as `YYYY-MM-DD hh:mm:ss UTC`.
fn utc(secs: u64) -> String {
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil from days (H. Hinnant's algorithm), for days since 1970-01-01.
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

impl FolderLock {
    /// Lock `dir` for `command` (`table1`, `merge`). When it is locked already, the error names
    /// the holder's process id and host and how to proceed if the lock is stale.
    pub fn acquire(dir: &Path, command: &str) -> Result<FolderLock, LabError> {
        let path = dir.join(LOCK_FILE);
        let started = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let content = format!(
            "pid {}\nhost {}\nstarted {}\nstarted_unix {started}\ncommand biped {command}\n",
            std::process::id(),
            host_name(),
            utc(started)
        );
        let werr = |e: std::io::Error| LabError::Write {
            path: path.display().to_string(),
            reason: e.to_string(),
        };
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(mut f) => {
                if let Err(e) = f.write_all(content.as_bytes()).and_then(|()| f.sync_all()) {
                    drop(f);
                    let _ = std::fs::remove_file(&path);
                    return Err(werr(e));
                }
                Ok(FolderLock { path, content })
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(held(dir, &path)),
            Err(e) => Err(werr(e)),
        }
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        // Only our own lock (never one another process created after removing ours).
        if std::fs::read_to_string(&self.path).is_ok_and(|t| t == self.content) {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Whether process `pid` runs on this host (Linux: `/proc/PID` exists and is not a zombie).
fn running(pid: &str) -> bool {
    match std::fs::read_to_string(Path::new("/proc").join(pid).join("stat")) {
        // The state follows the command name in parentheses.
        Ok(stat) => stat
            .rsplit_once(')')
            .is_none_or(|(_, rest)| !rest.trim_start().starts_with(['Z', 'X'])),
        Err(_) => Path::new("/proc").join(pid).exists(),
    }
}

/// Why `dir` is locked (the holder from `lock`), and what to do.
fn held(dir: &Path, lock: &Path) -> LabError {
    let mut text = String::new();
    if let Ok(f) = std::fs::File::open(lock) {
        use std::io::Read as _;
        let _ = f.take(4096).read_to_string(&mut text);
    }
    let field = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key)?.strip_prefix(' '))
            .map(str::trim)
            .map(String::from)
    };
    let pid = field("pid").filter(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    let host = field("host");
    let reason = match &pid {
        None => format!(
            "it is in use (`{}` exists but names no process): if no biped runs on it, remove `{}` and run again",
            lock.display(),
            lock.display()
        ),
        Some(pid) => {
            let host = host.unwrap_or_else(|| "an unknown host".into());
            let since = field("started").map_or(String::new(), |s| format!(" since {s}"));
            let command = field("command").map_or(String::new(), |c| format!(" (`{c}`)"));
            let here = host == host_name();
            let stale = here && Path::new("/proc/self").exists() && !running(pid);
            let mut r = format!(
                "it is in use by PID {pid} on host {host}{since}{command} (`{}`); two runs on one folder would mix their files",
                lock.display()
            );
            if stale {
                r.push_str(&format!(
                    ". No process with PID {pid} is running on this host: the lock is stale (left by a killed run); remove `{}` and run again",
                    lock.display()
                ));
            } else {
                r.push_str(&format!(
                    ". Wait for it to finish; if no biped process with PID {pid} is running on {host}, remove `{}` and run again",
                    lock.display()
                ));
            }
            r
        }
    };
    LabError::StudyFolder {
        path: dir.display().to_string(),
        reason,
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
    let appended = run_appending(spec, options.threads, shard, &done, &mut file, progress)?;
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
        pool.install(|| write_results(spec, &lines, out))?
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
    let rows = write_results(&spec, &lines, out)?;
    Ok(Merged { spec, rows })
}
