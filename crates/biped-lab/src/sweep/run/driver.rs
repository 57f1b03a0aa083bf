//! Running a sweep into its folder, writing its outputs, and merging shard folders.

use super::kind::SweepKind;
use super::point::run_point;
use super::point_settings::{SweepOptions, variability_model};
use crate::LabError;
use crate::figures::Figures;
use crate::progress::Progress;
use crate::study::write_atomic;
use crate::sweep::config::SweepConfig;
use crate::sweep::record::PointRecord;
use biped_variability::Version;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Run `config` into `out`; returns every record of the folder, in point order. `progress`
/// receives remarks (starting on `--resume`, files removed, a stale lock taken over) and
/// advances per point run.
pub fn run_sweep(
    config: &SweepConfig,
    out: &Path,
    opts: &SweepOptions,
    progress: &dyn Progress,
) -> Result<Vec<PointRecord>, LabError> {
    config.validate()?;
    if let Some(s) = opts.shard {
        s.validate()?;
    }
    let policy = crate::store::Policy::of_flags(opts.resume, opts.force)?;
    // Every point's variability models are checked before any work (a product of scales may
    // leave a model's allowed ranges even when each axis is within its own).
    for point in config.points() {
        for v in Version::VARIABILITY {
            variability_model(&point, v, None)?;
        }
    }
    let (folder, existing) =
        crate::store::Folder::<SweepKind>::open(out, config, opts.shard, policy, "sweep", &|n| {
            progress.note(n)
        })?;
    let mut file = folder.appender()?;
    let done: BTreeSet<usize> = existing.iter().map(|r| r.index).collect();
    let cache = out.join("designs");
    let mut all = existing;
    for point in config.points() {
        if done.contains(&point.index)
            || opts.shard.is_some_and(|s| !s.contains(point.index as u64))
        {
            continue;
        }
        let records = folder.records_path();
        let kept = |n: usize| {
            format!(
                "{n} records are kept in `{}`, and the lock is released",
                records.display()
            )
        };
        crate::store::signals::check(|| kept(all.len()))?;
        let r = match run_point(config, &point, opts.threads, Some(&cache)) {
            // Stopped in the point's walks: the point is run again on --resume.
            Err(LabError::Interrupted { signal, .. }) => {
                return Err(LabError::Interrupted {
                    signal,
                    kept: kept(all.len()),
                });
            }
            r => r?,
        };
        folder.append(&mut file, &r)?;
        progress.advance();
        all.push(r);
    }
    drop(file);
    folder.finish(&mut all)?;
    if opts.shard.is_none() {
        write_outputs(config, &all, out, opts.figures)?;
    }
    Ok(all)
}

/// Write `sweep.json`, `sweep.csv` and the figures of a complete sweep (in the formats of
/// `figures`).
pub fn write_outputs(
    config: &SweepConfig,
    records: &[PointRecord],
    out: &Path,
    figures: Figures,
) -> Result<(), LabError> {
    let json = serde_json::json!({ "config": config, "points": records });
    write_atomic(
        &out.join("sweep.json"),
        serde_json::to_string_pretty(&json).expect("serialises") + "\n",
    )?;
    write_atomic(
        &out.join("sweep.csv"),
        crate::sweep::output::csv(config, records),
    )?;
    figures.write(
        out,
        "tradeoff",
        &crate::sweep::output::tradeoff_svg(config, records),
    )?;
    if crate::sweep::output::is_dose_response(config) {
        write_atomic(
            &out.join("dose_response.md"),
            crate::sweep::output::dose_response_markdown(config, records),
        )?;
        figures.write(
            out,
            "dose_response",
            &crate::sweep::output::dose_response_svg(records),
        )?;
    }
    Ok(())
}

/// Combine shard folders of one sweep into `out`, with the refusals of the results store
/// ([`crate::store::merge`]): a non-empty `out` is replaced only with `force`. The figures are
/// written in the formats of `figures`; `progress` receives remarks.
pub fn merge_sweeps(
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    figures: Figures,
    progress: &dyn Progress,
) -> Result<Vec<PointRecord>, LabError> {
    let merged = crate::store::merge::<SweepKind>(dirs, out, force, &|n| progress.note(n))?;
    write_outputs(&merged.run, &merged.records, out, figures)?;
    Ok(merged.records)
}
