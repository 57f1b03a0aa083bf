//! SIGTERM and SIGINT stop a run cleanly: once one arrives no new walk (or sweep point)
//! starts, the walks running finish and their records are written, the run returns
//! [`LabError::Interrupted`] (its lock released on the way out) and the program exits with
//! 128 + the signal's number (143 for SIGTERM, 130 for SIGINT). A second signal ends the
//! program at once, with the same status.

use crate::LabError;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

struct Flags {
    any: Arc<AtomicBool>,
    which: Arc<AtomicUsize>,
}

static FLAGS: OnceLock<Flags> = OnceLock::new();

fn flags() -> &'static Flags {
    FLAGS.get_or_init(|| Flags {
        any: Arc::new(AtomicBool::new(false)),
        which: Arc::new(AtomicUsize::new(0)),
    })
}

/// Catch SIGTERM and SIGINT from now on (the program calls it once, when a study or a sweep
/// starts; other commands keep the default: a signal ends them at once).
pub fn install() -> Result<(), LabError> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let f = flags();
    for sig in [SIGTERM, SIGINT] {
        let err = |e: std::io::Error| LabError::Failed(format!("cannot catch signal {sig}: {e}"));
        // The second signal: the flag is set already, so exit at once.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&f.any))
            .map_err(err)?;
        signal_hook::flag::register_usize(sig, Arc::clone(&f.which), sig as usize).map_err(err)?;
        signal_hook::flag::register(sig, Arc::clone(&f.any)).map_err(err)?;
    }
    Ok(())
}

/// The signal that asked the run to stop (SIGTERM 15, SIGINT 2), if one did.
pub fn requested() -> Option<i32> {
    let f = flags();
    f.any
        .load(Ordering::SeqCst)
        .then(|| f.which.load(Ordering::SeqCst) as i32)
}

/// `Err(LabError::Interrupted)` when a signal asked the run to stop; `kept` says what was kept.
pub fn check(kept: impl FnOnce() -> String) -> Result<(), LabError> {
    match requested() {
        Some(signal) => Err(LabError::Interrupted {
            signal,
            kept: kept(),
        }),
        None => Ok(()),
    }
}
