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
use std::fmt::Write as _;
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
        return Err(LabError::Usage(format!(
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
                return Err(LabError::Usage(format!(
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
        .ok_or_else(|| LabError::Usage("calibrate: the sweep has no points".into()))?;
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

/// The ranking as text: the best points, then the choice with its settings and Table I.
pub fn render(c: &Calibration) -> String {
    if c.objective == ObjectiveName::Paper {
        return render_paper(c);
    }
    let mut s = String::from(
        "Calibration objective: fixtures/calibration_objective.toml (adult data only; Table I is not in it)\nrank | point | hard missed | criteria missed | shortfall\n",
    );
    for (k, sc) in c.ranking.iter().take(10).enumerate() {
        let _ = writeln!(
            s,
            "{:>4} | {:>5} | {:>11} | {:>15} | {:.3}",
            k + 1,
            sc.index,
            sc.hard_missed,
            sc.missed,
            sc.shortfall
        );
    }
    let r = &c.chosen;
    let _ = writeln!(s, "\nchosen: point {}", r.index);
    for (k, v) in &r.values {
        let _ = writeln!(s, "  {k} = {v}");
    }
    if let Some(best) = c.ranking.first() {
        let missed: Vec<String> = best
            .details
            .iter()
            .filter(|d| !d.3)
            .map(|d| {
                format!(
                    "{} {} = {}",
                    d.0,
                    d.1,
                    d.2.map_or("none".into(), |v| format!("{v:.4}"))
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "  criteria missed: {}",
            if missed.is_empty() {
                "none".into()
            } else {
                missed.join("; ")
            }
        );
    }
    let _ = writeln!(
        s,
        "  Table I as it falls (completed, pooled over the subjects): version 1 {:.2}, version 2 {:.2}, version 3 {:.2}; separation {}",
        r.completion.get(&Version::V1).copied().unwrap_or(f64::NAN),
        r.completion.get(&Version::V2).copied().unwrap_or(f64::NAN),
        r.completion.get(&Version::V3).copied().unwrap_or(f64::NAN),
        r.separation.map_or("–".into(), |x| format!("{x:.2}"))
    );
    s
}

/// The paper ranking as text: the best points, then the choice with every statement's measure.
fn render_paper(c: &Calibration) -> String {
    let mut s = String::from(
        "Paper objective: fixtures/paper_objective.toml (the paper's statements; ties by the adult objective)\nrank | point | paper missed | adult hard missed | adult missed | adult shortfall | paper shortfall\n",
    );
    for (k, sc) in c.paper_ranking.iter().take(10).enumerate() {
        let _ = writeln!(
            s,
            "{:>4} | {:>5} | {:>12} | {:>17} | {:>12} | {:>15.3} | {:.3}",
            k + 1,
            sc.index,
            sc.missed,
            sc.adult.hard_missed,
            sc.adult.missed,
            sc.adult.shortfall,
            sc.shortfall
        );
    }
    let r = &c.chosen;
    let _ = writeln!(s, "\nchosen: point {}", r.index);
    for (k, v) in &r.values {
        let _ = writeln!(s, "  {k} = {v}");
    }
    if let Some(best) = c.paper_ranking.first() {
        let o = PaperObjective::bundled();
        for ((measure, value, met), crit) in best.details.iter().zip(&o.criterion) {
            let _ = writeln!(
                s,
                "  {} {measure} = {} (wanted {} to {})",
                if *met { "met   " } else { "MISSED" },
                value.map_or("none".into(), |v| format!("{v:.4}")),
                crit.low,
                crit.high
            );
        }
    }
    s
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
        return Err(LabError::Usage(format!(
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
        let body = toml::to_string(&m).map_err(|e| LabError::Usage(format!("export: {e}")))?;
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
