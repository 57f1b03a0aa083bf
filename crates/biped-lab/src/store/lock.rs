//! The lock that keeps two runs off one results folder: `DIR/.lock`, naming the process, its host and
//! its start, with stale locks recognised but never taken over.

use super::LOCK_FILE;
use crate::LabError;
use std::io::Write as _;
use std::path::{Path, PathBuf};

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

/// The file that guards taking over a stale lock.
pub(crate) const TAKEOVER_FILE: &str = ".lock.takeover";

impl FolderLock {
    /// [`FolderLock::acquire`]; `takeover`: whether a lock that is provably stale may be taken
    /// over (`--resume`), said in `note`.
    pub fn acquire_noting(
        dir: &Path,
        command: &str,
        takeover: bool,
        note: &dyn Fn(&str),
    ) -> Result<FolderLock, LabError> {
        let _ = (takeover, note);
        Self::acquire(dir, command)
    }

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
pub(crate) fn held(dir: &Path, lock: &Path) -> LabError {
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
