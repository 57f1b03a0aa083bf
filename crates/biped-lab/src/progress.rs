//! What a long run tells its caller while it runs: remarks for the user (a resumed run's kept
//! records, files removed with `--force`, a stale lock taken over, a gait designed) and each
//! piece of work done (a walk, a sweep point). The program shows them on stderr with a progress
//! bar; a library caller implements [`Progress`] its own way or passes [`Silent`].

/// The observer of a run ([`crate::study::run_study`], [`crate::study::merge_into`],
/// [`crate::sweep::run::run_sweep`], [`crate::sweep::run::merge_sweeps`],
/// [`crate::gait::design`]). Called from the run's worker threads, hence `Sync`.
pub trait Progress: Sync {
    /// A remark for the user, one line without its `note:` prefix.
    fn note(&self, message: &str);
    /// One more piece of work done: a walk of a study (also each walk kept on `--resume`,
    /// counted when the run starts) or a point of a sweep.
    fn advance(&self) {}
}

/// A run observed by no one.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Progress for Silent {
    fn note(&self, _message: &str) {}
}
