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
pub mod paired;
mod records;
mod report;
mod run;
mod spec;
mod tables;

pub use crate::shard::{Shard, ShardParseError};
pub use crate::store::{FolderLock, LOCK_FILE, write_atomic, write_atomic_with};
pub use compare::{compare_double_support, compare_presets};
pub use folder::{FolderRun, Merged, STUDY_FILES, StudyKind, StudyOptions, merge_into, run_study};
pub use records::{StepBeforeFall, StudyRecord, WalkLine};
pub use report::{falls_markdown, human_likeness_of_study, report_markdown, write_results};
pub use run::{
    Appended, StudyInputs, StudyWalks, is_fig2_walk, run, run_all, run_appending, run_recorded,
    run_until, run_with, worker_threads,
};
pub use spec::{MAX_SIMS, MAX_STEPS, StudySpec, Walk, Walks, WalksIter, fnv1a64};
pub use tables::{
    FallStatistics, Falls, Table1Row, Table3Row, Temporal, Z_95, table1, table1_csv,
    table1_markdown, table2_markdown, table3, table3_csv, table3_markdown, version3_temporal,
    wilson_interval,
};
