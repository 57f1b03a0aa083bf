//! A study's results folder: which files are the program's, and running, resuming, replacing
//! and merging studies in folders, on the results store (`crate::store`).

use super::{Shard, StudyRecord, StudySpec, Table1Row, WalkLine, run_appending, write_results};
use crate::LabError;
use crate::figures::Figures;
use crate::progress::Progress;
use crate::store::{ConfigError, Folder, Kind, Policy};
use std::path::{Path, PathBuf};

/// The files a study run or a merge writes into its folder (and may remove with `--force`),
/// besides temporary files `.{one of these}.{pid}.{counter}.tmp` and the `.lock`.
pub const STUDY_FILES: [&str; 15] = [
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
    "prosthesis.json",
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

/// A study, as a kind of run of the results store.
#[derive(Clone, Copy, Debug)]
pub struct StudyKind;

impl Kind for StudyKind {
    const KIND: &'static str = "study";
    const CONFIG_FILE: &'static str = "study.json";
    const RECORDS_FILE: &'static str = "walks.jsonl";
    const FINISHED_FILE: &'static str = "table1.json";
    const FILES: &'static [&'static str] = &STUDY_FILES;
    const OLD_TEMPORARY: &'static [&'static str] = &OLD_TEMPORARY;
    const ITEM: &'static str = "walk";
    const RECORD_NOUN: &'static str = "walk record";
    type Run = StudySpec;
    type Record = WalkLine;

    fn config_text(spec: &StudySpec, shard: Option<Shard>) -> String {
        let record = StudyRecord {
            spec: spec.clone(),
            shard,
        };
        serde_json::to_string_pretty(&record).expect("serialises") + "\n"
    }

    fn parse_config(text: &str) -> Result<(StudySpec, Option<Shard>), ConfigError> {
        const WHAT: &str = "study record";
        let record: StudyRecord = serde_json::from_str(text)
            .map_err(|source| ConfigError::Parse { what: WHAT, source })?;
        record
            .spec
            .validate()
            .and_then(|()| record.shard.map_or(Ok(()), |s| s.validate()))
            .map_err(|e| ConfigError::Invalid {
                what: WHAT,
                reason: e.to_string(),
            })?;
        Ok((record.spec, record.shard))
    }

    fn differences(old: &StudySpec, new: &StudySpec, mine: &str, theirs: &str) -> Vec<String> {
        old.differences(new, mine, theirs)
    }

    fn count(spec: &StudySpec) -> u64 {
        spec.walk_count()
    }
}

/// How [`run_study`] uses its folder.
#[derive(Clone, Copy, Debug, Default)]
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
    /// The formats of the figure (SVG; PNG with a renderer).
    pub figures: Figures,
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

/// Run the study (or one shard of it) into `out`, locked (`out/.lock`) for the run: walk
/// records are appended to `walks.jsonl` as walks finish, so an interrupted run loses nothing and
/// `resume` continues it; at the end the file is rewritten in index order and, for a whole
/// study, the tables and the figure are written.
///
/// A folder that is not empty is refused unless `resume` (the same study: its records are
/// checked and kept) or `force` (the program's files are removed first; a folder with other
/// files is refused all the same). At the first write that fails no further walk starts, the
/// records written are kept and the error names the file. `progress` receives remarks
/// (starting on `--resume`, files removed) and advances per walk done (the walks kept first).
pub fn run_study(
    spec: &StudySpec,
    out: &Path,
    options: &StudyOptions,
    progress: &dyn Progress,
) -> Result<FolderRun, LabError> {
    spec.validate()?;
    crate::limits::count("threads", options.threads, 0, crate::limits::MAX_THREADS)?;
    let shard = options.shard;
    if let Some(s) = shard {
        s.validate()?;
    }
    let policy = Policy::of_flags(options.resume, options.force)?;
    let note = |n: &str| progress.note(n);
    let (folder, existing) = Folder::<StudyKind>::open(out, spec, shard, policy, "table1", &note)?;
    let walks_path = folder.records_path();
    let done: std::collections::BTreeSet<u64> = existing.iter().map(|l| l.index).collect();
    for _ in &existing {
        progress.advance();
    }
    let mut file = folder.appender()?;
    // Fig. 2's walks keep their stride cycles when this run writes the results (no shard).
    let record = |w: &super::Walk| shard.is_none() && super::is_fig2_walk(w);
    let appended = run_appending(
        spec,
        options.threads,
        shard,
        &done,
        &mut file,
        &|| progress.advance(),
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
    crate::store::signals::check(|| {
        format!(
            "{} records are kept in `{}` ({} new), and the lock is released",
            existing.len() as u64 + appended.written,
            walks_path.display(),
            appended.written
        )
    })?;
    let kept = existing.len() as u64;
    let ran = appended.lines.len() as u64;
    let cycles = appended.cycles;
    let mut lines = existing;
    lines.extend(appended.lines);
    folder.finish(&mut lines)?;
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
            .map_err(|e| LabError::Failed(format!("thread pool: {e}")))?;
        pool.install(|| write_results(spec, &lines, &cycles, out, options.figures))?
    };
    Ok(FolderRun {
        rows,
        walks: spec.walks().in_shard(shard).len(),
        ran,
        kept,
    })
}

/// What [`merge_into`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Merged {
    /// The study.
    pub spec: StudySpec,
    /// Table I.
    pub rows: Vec<Table1Row>,
}

/// Combine shard folders into `out`: the same study in each, every record checked, every walk
/// exactly once. Refused: a folder given twice, `out` among the inputs, an input in use (locked),
/// and a non-empty `out` unless `force` (as [`run_study`]). `out` is locked while it is written.
/// The figure is written in the formats of `figures`; `progress` receives remarks.
pub fn merge_into(
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    figures: Figures,
    progress: &dyn Progress,
) -> Result<Merged, LabError> {
    let merged = crate::store::merge::<StudyKind>(dirs, out, force, &|n| progress.note(n))?;
    let rows = write_results(
        &merged.run,
        &merged.records,
        &std::collections::BTreeMap::new(),
        out,
        figures,
    )?;
    Ok(Merged {
        spec: merged.run,
        rows,
    })
}
