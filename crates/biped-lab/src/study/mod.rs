//! The Monte-Carlo study of Table I (docs/reproduction.md): versions × subjects × simulations × steps.
//!
//! Every walk has a global index in a fixed order (version, subject, simulation); its random
//! stream is (seed, subject, simulation) (`biped_variability::walk::study_stream`, shared by
//! the versions), so each walk's result depends on nothing else: not on the thread count, nor
//! on which other walks run, nor on its place in the study. Walks run in parallel (rayon) and
//! are collected in index order.
//!
//! - [`spec`](StudySpec): what a study is, its bounds ([`MAX_SIMS`], [`MAX_STEPS`]), its walks
//!   (computed from their index, never listed) and its identity;
//! - records ([`WalkLine`]): one checked line of `walks.jsonl` per walk;
//! - [`run`], [`run_appending`]: the walks, in parallel; [`run_recorded`]: also keeping what
//!   Fig. 2 reads of its walks ([`StudyWalks`]), so the figure does not walk them again;
//! - folders ([`run_study`], [`merge_into`], [`write_atomic`]): locking, refusing to overwrite,
//!   resuming, merging, atomic writes;
//! - tables and the report ([`table1`], [`write_results`]).
//!
//! The folder's files and the record format are described in docs/scaling.md.

mod compare;
mod folder;
mod records;
mod report;
mod run;
mod spec;
mod tables;

pub use crate::store::{FolderLock, LOCK_FILE, write_atomic, write_atomic_with};
pub use compare::*;
pub use folder::*;
pub use records::*;
pub use report::*;
pub use run::*;
pub use spec::*;
pub use tables::*;
