//! Atomic writes of a study's files (a unique temporary beside the target, then a rename), and
//! what a file system entry is.

use crate::LabError;
use std::ffi::OsString;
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
