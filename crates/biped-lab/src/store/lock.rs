//! The lock that keeps two runs off one results folder: `DIR/.lock`, naming the process (its
//! PID and start time), its host and boot, and its scheduler job. A lock that is provably stale
//! is taken over on `--resume` (and said so); any other lock is refused.

use super::LOCK_FILE;
use crate::LabError;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The lock of a results folder: `DIR/.lock`, created exclusively and holding the process id,
/// its start time, the host, its boot, the scheduler's job and task where there is one, and the
/// time; removed when dropped (at the end of the run, also on errors and on SIGTERM / SIGINT).
#[derive(Debug)]
pub struct FolderLock {
    path: PathBuf,
    content: String,
}

/// The file that guards taking over a stale lock (two `--resume` at once take it over once).
pub(crate) const TAKEOVER_FILE: &str = ".lock.takeover";

fn host_name() -> String {
    ["/proc/sys/kernel/hostname", "/etc/hostname"]
        .iter()
        .find_map(|p| std::fs::read_to_string(p).ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// This boot of the machine (Linux: `/proc/sys/kernel/random/boot_id`).
fn boot_id() -> Option<String> {
    std::fs::read_to_string("/proc/sys/kernel/random/boot_id")
        .ok()
        .map(|b| b.trim().to_string())
        .filter(|b| !b.is_empty())
}

/// This process's PID namespace (Linux: the target of `/proc/self/ns/pid`), so that a PID is
/// only looked up in the namespace it was recorded in.
fn pid_namespace() -> Option<String> {
    std::fs::read_link("/proc/self/ns/pid")
        .ok()
        .map(|p| p.to_string_lossy().into_owned())
}

/// Process `pid`'s start time in clock ticks after boot (`/proc/PID/stat`, field 22); `None`
/// when no such process runs (or it is a zombie).
fn process_start(pid: &str) -> Option<String> {
    let stat = std::fs::read_to_string(Path::new("/proc").join(pid).join("stat")).ok()?;
    // The fields after the command name in parentheses start at field 3 (the state).
    let (_, rest) = stat.rsplit_once(')')?;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    if fields.first().is_some_and(|s| s.starts_with(['Z', 'X'])) {
        return None;
    }
    fields.get(22 - 3).map(|s| s.to_string())
}

/// The scheduler's job and task of this process (Slurm: `SLURM_JOB_ID`,
/// `SLURM_ARRAY_TASK_ID`).
fn scheduler_job() -> (Option<String>, Option<String>) {
    let var = |k: &str| std::env::var(k).ok().filter(|v| !v.trim().is_empty());
    (var("SLURM_JOB_ID"), var("SLURM_ARRAY_TASK_ID"))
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

/// The lock's text for this process running `command`.
fn lock_text(command: &str) -> String {
    let started = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let pid = std::process::id();
    let mut text = format!("pid {pid}\nhost {}\n", host_name());
    if let Some(b) = boot_id() {
        text.push_str(&format!("boot_id {b}\n"));
    }
    if let Some(ns) = pid_namespace() {
        text.push_str(&format!("pid_namespace {ns}\n"));
    }
    if let Some(t) = process_start("self") {
        text.push_str(&format!("process_start {t}\n"));
    }
    let (job, task) = scheduler_job();
    if let Some(j) = job {
        text.push_str(&format!("slurm_job_id {j}\n"));
    }
    if let Some(t) = task {
        text.push_str(&format!("slurm_array_task_id {t}\n"));
    }
    text.push_str(&format!(
        "started {}\nstarted_unix {started}\ncommand biped {command}\n",
        utc(started)
    ));
    text
}

/// The value of `key` in a lock's text.
fn field(text: &str, key: &str) -> Option<String> {
    text.lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix(' '))
        .map(str::trim)
        .map(String::from)
}

/// Why the lock with `text` is provably stale, or `None`: its host and boot are this one's
/// (and its PID namespace) and no process with its PID and start time runs; or it was taken by
/// this scheduler job (and task) — an earlier attempt of it, since the scheduler runs one at a
/// time — and is not held by a live process here.
pub fn stale_because(text: &str) -> Option<String> {
    let pid = field(text, "pid").filter(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    let same_machine = field(text, "host").is_some_and(|h| h == host_name())
        && field(text, "boot_id").is_some_and(|b| Some(b) == boot_id())
        && field(text, "pid_namespace").is_none_or(|n| Some(n) == pid_namespace());
    if same_machine && let Some(pid) = &pid {
        let recorded = field(text, "process_start");
        let now = process_start(pid);
        let alive = match (&recorded, &now) {
            (_, None) => false,
            (Some(r), Some(n)) => r == n,
            // No start time recorded: a process with that PID may be the holder.
            (None, Some(_)) => true,
        };
        if !alive {
            return Some(match now {
                None => format!("no process with PID {pid} runs on this host since its boot"),
                Some(_) => format!(
                    "PID {pid} is now another process (started at tick {}, the lock's at {})",
                    now.unwrap_or_default(),
                    recorded.unwrap_or_default()
                ),
            });
        }
        return None;
    }
    let (job, task) = scheduler_job();
    if let Some(job) = job
        && field(text, "slurm_job_id").as_ref() == Some(&job)
        && field(text, "slurm_array_task_id") == task
    {
        let task = task.map_or(String::new(), |t| format!(", task {t}"));
        return Some(format!(
            "it was taken by an earlier attempt of this Slurm job ({job}{task}), which runs one attempt at a time"
        ));
    }
    None
}

/// Create `path` exclusively with `content`, flushed; `Ok(false)`: it exists.
fn create(path: &Path, content: &str) -> Result<bool, LabError> {
    let werr = |e: std::io::Error| LabError::Write {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
    {
        Ok(mut f) => {
            if let Err(e) = f.write_all(content.as_bytes()).and_then(|()| f.sync_all()) {
                drop(f);
                let _ = std::fs::remove_file(path);
                return Err(werr(e));
            }
            Ok(true)
        }
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(false),
        Err(e) => Err(werr(e)),
    }
}

fn read_small(path: &Path) -> Option<String> {
    use std::io::Read as _;
    let f = std::fs::File::open(path).ok()?;
    let mut text = String::new();
    f.take(4096).read_to_string(&mut text).ok()?;
    Some(text)
}

impl FolderLock {
    /// Lock `dir` for `command` (`table1`, `merge`). When it is locked already, the error names
    /// the holder's process id and host and how to proceed if the lock is stale.
    pub fn acquire(dir: &Path, command: &str) -> Result<FolderLock, LabError> {
        Self::acquire_noting(dir, command, false, &|_| {})
    }

    /// [`FolderLock::acquire`]; with `takeover` (`--resume`) a lock that is provably stale
    /// ([`stale_because`]) is replaced by this one, and `note` says so. Two processes taking
    /// over the same stale lock at once: one of them gets it, the other is refused.
    pub fn acquire_noting(
        dir: &Path,
        command: &str,
        takeover: bool,
        note: &dyn Fn(&str),
    ) -> Result<FolderLock, LabError> {
        let path = dir.join(LOCK_FILE);
        let content = lock_text(command);
        for _ in 0..3 {
            if create(&path, &content)? {
                return Ok(FolderLock { path, content });
            }
            if !takeover {
                return Err(held(dir, &path));
            }
            let Some(old) = read_small(&path) else {
                continue; // gone meanwhile: try again
            };
            let Some(why) = stale_because(&old) else {
                return Err(held(dir, &path));
            };
            let guard = dir.join(TAKEOVER_FILE);
            if !create(&guard, &content)? {
                // Another process is taking it over now, or one was killed doing so.
                let Some(g) = read_small(&guard) else {
                    continue;
                };
                if stale_because(&g).is_some() && read_small(&guard).as_ref() == Some(&g) {
                    let _ = std::fs::remove_file(&guard);
                    continue;
                }
                return Err(held(dir, &guard));
            }
            let taken = (|| {
                // Still the lock judged stale (not one a faster process created since)?
                if read_small(&path).as_ref() != Some(&old) {
                    return Ok(false);
                }
                std::fs::remove_file(&path).map_err(|e| LabError::Write {
                    path: path.display().to_string(),
                    reason: format!("cannot remove the stale lock: {e}"),
                })?;
                create(&path, &content)
            })();
            let _ = std::fs::remove_file(&guard);
            if taken? {
                let holder = field(&old, "pid").map_or("unknown".into(), |p| format!("PID {p}"));
                let host = field(&old, "host").unwrap_or_else(|| "an unknown host".into());
                let since = field(&old, "started").map_or(String::new(), |s| format!(" since {s}"));
                note(&format!(
                    "--resume: took over the stale lock `{}` of {holder} on {host}{since}: {why}",
                    path.display()
                ));
                return Ok(FolderLock { path, content });
            }
        }
        Err(held(dir, &path))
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

/// Why `dir` is locked (the holder from `lock`), and what to do.
pub(crate) fn held(dir: &Path, lock: &Path) -> LabError {
    let text = read_small(lock).unwrap_or_default();
    let pid =
        field(&text, "pid").filter(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    let reason = match &pid {
        None => format!(
            "it is in use (`{}` exists but names no process): if no biped runs on it, remove `{}` and run again",
            lock.display(),
            lock.display()
        ),
        Some(pid) => {
            let host = field(&text, "host").unwrap_or_else(|| "an unknown host".into());
            let since = field(&text, "started").map_or(String::new(), |s| format!(" since {s}"));
            let command = field(&text, "command").map_or(String::new(), |c| format!(" (`{c}`)"));
            let mut r = format!(
                "it is in use by PID {pid} on host {host}{since}{command} (`{}`); two runs on one folder would mix their files",
                lock.display()
            );
            if let Some(why) = stale_because(&text) {
                r.push_str(&format!(
                    ". The lock is stale ({why}): --resume takes it over; or remove `{}` and run again",
                    lock.display()
                ));
            } else if host == host_name()
                && Path::new("/proc/self").exists()
                && process_start(pid).is_none()
            {
                // A lock without a boot id (an older biped): not provably stale.
                r.push_str(&format!(
                    ". No process with PID {pid} is running on this host: the lock is probably stale (left by a killed run, written by an older biped without its boot); remove `{}` and run again",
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
