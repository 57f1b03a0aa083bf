//! `biped calibrate --objective adult|paper --sweep DIR`: rank a finished sweep's points by one
//! written objective and report the choice. The adult objective
//! (`fixtures/calibration_objective.toml`) holds adult data only, and Table I is reported beside
//! its choice as it falls; the paper objective (`fixtures/paper_objective.toml`) holds the paper's
//! statements about its results, ties broken by the adult terms (docs/calibration.md).

use super::objective::{Objective, ObjectiveName, PaperObjective, PaperScore, Score};
use super::record::PointRecord;
use super::run::read_records;
use crate::LabError;
use biped_variability::Version;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The ranking of a sweep.
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    /// The objective that ranked it.
    pub objective: ObjectiveName,
    /// Points ranked best first by the adult objective (`--objective adult`), or each point's
    /// adult score in the paper ranking's order (`--objective paper`).
    pub ranking: Vec<Score>,
    /// Points ranked best first by the paper objective (`--objective paper` only).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub paper_ranking: Vec<PaperScore>,
    /// The chosen point's record.
    pub chosen: PointRecord,
}

/// Rank `records` by the paper objective (ties by the adult objective's terms).
pub fn rank_paper(
    paper: &PaperObjective,
    adult: &Objective,
    records: &[PointRecord],
) -> Vec<PaperScore> {
    let adult_scores = rank(adult, records);
    let scores = records
        .iter()
        .map(|r| {
            let a = adult_scores
                .iter()
                .find(|s| s.index == r.index)
                .expect("every record is scored")
                .clone();
            paper.score(&r.paper, a)
        })
        .collect();
    PaperObjective::rank(scores)
}

/// A point's version-3 measures by subject, as the objective reads them.
pub fn measures_of(r: &PointRecord) -> BTreeMap<String, BTreeMap<String, Option<f64>>> {
    r.human
        .iter()
        .map(|h| (h.subject.name().to_string(), h.measures.clone()))
        .collect()
}

/// Rank `records` by `objective`. A point whose design failed for a subject has no measures
/// for it: every criterion of that subject is a shortfall of 1.
pub fn rank(objective: &Objective, records: &[PointRecord]) -> Vec<Score> {
    let scores = records
        .iter()
        .map(|r| {
            let mut m = measures_of(r);
            for d in &r.designs {
                m.entry(d.subject.name().to_string()).or_default();
            }
            objective.score(r.index, &m)
        })
        .collect();
    Objective::rank(scores)
}

/// Read the sweep in `dir` and rank it by `objective`.
pub fn calibrate(dir: &Path, objective: ObjectiveName) -> Result<Calibration, LabError> {
    let (config, _) = super::run::read_config(dir)?;
    let records = read_records(dir, &config)?;
    if records.len() != config.point_count() {
        return Err(LabError::Failed(format!(
            "calibrate: {} holds {} of the sweep's {} points (unfinished, or one shard: merge the shards first)",
            dir.display(),
            records.len(),
            config.point_count()
        )));
    }
    let (ranking, paper_ranking) = match objective {
        ObjectiveName::Adult => (rank(Objective::bundled(), &records), Vec::new()),
        ObjectiveName::Paper => {
            if records.iter().all(|r| r.paper.is_empty()) {
                return Err(LabError::Failed(format!(
                    "calibrate --objective paper: {} has no paper measures (a sweep of an older version: run it again)",
                    dir.display()
                )));
            }
            let p = rank_paper(PaperObjective::bundled(), Objective::bundled(), &records);
            (p.iter().map(|s| s.adult.clone()).collect(), p)
        }
    };
    let best = ranking
        .first()
        .map(|s| s.index)
        .ok_or_else(|| LabError::Failed("calibrate: the sweep has no points".into()))?;
    let chosen = records
        .into_iter()
        .find(|r| r.index == best)
        .expect("ranked from these records");
    Ok(Calibration {
        objective,
        ranking,
        paper_ranking,
        chosen,
    })
}

/// Write the chosen point of the sweep in `sweep_dir` as a preset's files into `out`:
/// `gaits/{slow,average,fast}.json` (the point's designs) and `variability/version{1,2,3}.toml`
/// (the shipped models with the point's recalibration and variability settings), each variability
/// file headed by where it came from. Returns the files written.
pub fn export_chosen(
    sweep_dir: &Path,
    c: &Calibration,
    out: &Path,
) -> Result<Vec<std::path::PathBuf>, LabError> {
    use super::config::Point;
    use super::run::{design_settings, variability_model};
    use biped_control::human::fixture::GaitFixture;
    use biped_model::Subject;
    let r = &c.chosen;
    if r.designs.iter().any(|d| d.failure.is_some()) {
        return Err(LabError::Failed(format!(
            "calibrate --export: point {}'s design failed; nothing to export",
            r.index
        )));
    }
    let point = Point {
        index: r.index,
        values: r.values.clone(),
    };
    let (_, key) = design_settings(&point);
    let write = |path: std::path::PathBuf, text: String| -> Result<std::path::PathBuf, LabError> {
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| LabError::Write {
                path: parent.display().to_string(),
                reason: e.to_string(),
            })?;
        }
        crate::study::write_atomic(&path, text)?;
        Ok(path)
    };
    let mut written = Vec::new();
    for s in Subject::ALL {
        let f = if key == "bundled" {
            GaitFixture::bundled(s)?
        } else {
            GaitFixture::load(&sweep_dir.join("designs").join(&key), s)?
        };
        written.push(write(
            out.join("gaits").join(format!("{}.json", s.name())),
            f.to_json(),
        )?);
    }
    let settings: Vec<String> = r.values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    for v in Version::VARIABILITY {
        let m = variability_model(&point, v, r.recalibration)?;
        let body = toml::to_string(&m).map_err(|e| LabError::Failed(format!("export: {e}")))?;
        let header = format!(
            "# Variability model, version {v}, of the point chosen by `biped calibrate --objective {}`\n\
             # (sweep {}, point {}: {}). Generated by `biped calibrate --export`: the shipped\n\
             # adult model (fixtures/variability/version{v}.toml, which documents every field) with\n\
             # the magnitudes multiplied by the point's kinematic recalibration (hip, knee, ankle)\n\
             # {:?} and then the point's variability settings. Regenerate; do not edit by hand.\n\n",
            c.objective,
            r.sweep,
            r.index,
            settings.join(", "),
            r.recalibration.unwrap_or([1.0; 3]),
        );
        written.push(write(
            out.join("variability")
                .join(format!("version{}.toml", v.number())),
            header + &body,
        )?);
    }
    Ok(written)
}
