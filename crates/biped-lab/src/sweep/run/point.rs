//! One point of a sweep: its gaits designed, Table I and the human-likeness walks run, its
//! record.

use super::designs::{
    DesignedGait, TwoDomainDesign, design_outcome, gait, two_domain_gait, two_domain_outcome,
};
use super::point_settings::{
    design_settings, double_support_choice, recalibration, variability_model, walk_settings,
};
use crate::LabError;
use crate::human_likeness::{self, HumanLikeness, HumanLikenessSpec};
use crate::study::{StudyInputs, StudySpec, run_all, table1};
use crate::sweep::config::{Point, SweepConfig};
use crate::sweep::record::{Cell, DesignOutcome, PointRecord, SubjectMeasures, failure_kind};
use biped_control::human::gait::Gait;
use biped_control::human::targets::HumanReference;
use biped_control::human::two_domain::TwoDomainGait;
use biped_model::Subject;
use biped_variability::Version;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Compute one point's record.
pub fn run_point(
    config: &SweepConfig,
    point: &Point,
    threads: usize,
    cache: Option<&Path>,
) -> Result<PointRecord, LabError> {
    let (d, key) = design_settings(point);
    let designed: Vec<(Subject, DesignedGait)> = Subject::ALL
        .par_iter()
        .map(|&s| (s, gait(s, &d, &key, cache)))
        .collect();
    let choice = double_support_choice(point);
    let two_domain: Vec<(Subject, TwoDomainDesign)> = if choice.finite {
        Subject::ALL
            .par_iter()
            .map(|&s| (s, two_domain_gait(s, &choice, cache)))
            .collect()
    } else {
        Vec::new()
    };
    // The walked gaits' outcomes: the two-domain ones with a finite double support.
    let designs: Vec<DesignOutcome> = if choice.finite {
        two_domain
            .iter()
            .map(|(s, r)| two_domain_outcome(*s, r))
            .collect()
    } else {
        designed
            .par_iter()
            .map(|(s, r)| design_outcome(*s, r))
            .collect()
    };
    let mut record = PointRecord {
        index: point.index,
        values: point.values.clone(),
        design: key.clone(),
        designs,
        recalibration: None,
        cells: Vec::new(),
        completion: BTreeMap::new(),
        separation: None,
        human: Vec::new(),
        paper: BTreeMap::new(),
        sweep: String::new(),
        check: String::new(),
    };
    if designed.iter().any(|(_, r)| r.is_err()) || two_domain.iter().any(|(_, r)| r.is_err()) {
        record.seal(config);
        return Ok(record);
    }
    let two_domain: Vec<(Subject, TwoDomainGait)> = two_domain
        .into_iter()
        .map(|(s, r)| (s, r.expect("checked above").1))
        .collect();
    let gaits: Vec<(Subject, Gait)> = designed
        .into_iter()
        .map(|(s, r)| Ok((s, r.expect("checked above").gait()?)))
        .collect::<Result<_, LabError>>()?;
    record.recalibration = Some(if choice.finite && choice.recalibrate {
        recalibration(&two_domain)?
    } else {
        recalibration(&gaits)?
    });
    let mut models = Vec::new();
    for v in Version::VARIABILITY {
        models.push((v, variability_model(point, v, record.recalibration)?));
    }
    let walk = walk_settings(point);
    let spec_at = |seed: u64| StudySpec {
        versions: Version::VARIABILITY.to_vec(),
        subjects: Subject::ALL.to_vec(),
        sims: config.sims,
        steps: config.steps,
        seed,
        contact_checks: walk.contact_checks,
        tolerance: biped_control::human::walk::WALK_TOLERANCE,
        preset: biped_variability::Preset::DEFAULT,
        step_duration_multiple: Some(walk.step_duration_multiple)
            .filter(|m| *m != biped_control::human::walk::STEP_DURATION_MULTIPLE),
        double_support: choice.finite,
        clock: None,
        prosthesis: None,
    };
    let inputs = StudyInputs {
        gaits: gaits.clone(),
        models: models.clone(),
        two_domain: two_domain.clone(),
    };
    // Every seed's study, pooled: the walks of one seed are those of `biped table1 --seed`.
    let mut lines = Vec::new();
    for seed in config.study_seeds() {
        lines.extend(run_all(&spec_at(seed), &inputs, threads)?);
    }
    let spec = spec_at(config.seed);
    let rows = table1(&spec, &lines);
    for r in &rows {
        record.cells.push(Cell {
            version: r.version,
            subject: r.subject,
            sims: r.sims,
            completed: r.completed,
            fall_probability_per_step: r.statistics.fall_probability_per_step,
            fall_probability_per_step_95: r.statistics.fall_probability_per_step_95,
            falls: [r.falls.forward, r.falls.backward, r.falls.other],
            reasons: lines
                .iter()
                .filter(|l| l.version == r.version && l.subject == r.subject)
                .filter_map(|l| match (l.failure, l.reason.as_deref()) {
                    (Some(kind), _) => Some(kind.name().to_string()),
                    // Records from before the typed field: the reason's words.
                    (None, reason) => reason.map(failure_kind),
                })
                .fold(BTreeMap::new(), |mut m, kind| {
                    *m.entry(kind).or_insert(0) += 1;
                    m
                }),
        });
    }
    for v in Version::VARIABILITY {
        let (done, n) = rows
            .iter()
            .filter(|r| r.version == v)
            .fold((0, 0), |(a, b), r| (a + r.completed, b + r.sims));
        record.completion.insert(v, done as f64 / n.max(1) as f64);
    }
    let c = |v: Version| record.completion[&v];
    record.separation =
        Some((c(Version::V2) - c(Version::V1)).min(c(Version::V3) - c(Version::V2)));
    let human = HumanReference::bundled();
    let v3 = &models
        .iter()
        .find(|(v, _)| *v == Version::V3)
        .expect("version 3")
        .1;
    // Every long walk of every subject, in parallel: simulations 0, 1, … of `long_walks`; the
    // first is measured, the others count their completed strides.
    let walks = config.long_walks;
    let long: Vec<Result<HumanLikeness, LabError>> = (0..gaits.len() * walks)
        .into_par_iter()
        .map(|i| {
            let (subject, f) = &gaits[i / walks];
            let spec = HumanLikenessSpec {
                subject: *subject,
                version: Version::V3,
                strides: config.strides,
                seed: config.seed,
                sim: (i % walks) as u64,
                contact_checks: walk.contact_checks,
                preset: biped_variability::Preset::DEFAULT,
                double_support: choice.finite,
                clock: None,
                persistence: None,
            };
            match two_domain.iter().find(|(s, _)| s == subject) {
                Some((_, g)) => human_likeness::run_double_support_with(g, Some(v3), &spec),
                None => human_likeness::run_with(f, Some(v3), &spec),
            }
        })
        .collect();
    let mut long = long.into_iter();
    let mut average_walk = None;
    for (subject, _) in &gaits {
        let mut these: Vec<_> = long.by_ref().take(walks).collect();
        if *subject == Subject::Average
            && let Some(Ok(first)) = these.first()
        {
            average_walk = Some(first.clone());
        }
        record
            .human
            .push(subject_measures(config, human, *subject, these.drain(..))?);
    }
    let periodic: Vec<(Subject, f64)> = if choice.finite {
        two_domain.iter().map(|(s, g)| (*s, g.speed)).collect()
    } else {
        gaits.iter().map(|(s, g)| (*s, g.speed())).collect()
    };
    record.paper = crate::sweep::paper::measures(&lines, &periodic, average_walk.as_ref());
    record.seal(config);
    Ok(record)
}

/// One subject's record from its long walks (the first measured, all counted).
fn subject_measures(
    config: &SweepConfig,
    human: &HumanReference,
    subject: Subject,
    mut walks: impl Iterator<Item = Result<HumanLikeness, LabError>>,
) -> Result<SubjectMeasures, LabError> {
    let h = walks.next().expect("long_walks >= 1 (checked)")?;
    let (mut fewest, mut without_fall) = (h.strides_measured, usize::from(h.falls.is_none()));
    for other in walks {
        let other = other?;
        fewest = fewest.min(other.strides_measured);
        without_fall += usize::from(other.falls.is_none());
    }
    let mut measures: BTreeMap<String, Option<f64>> = h
        .measures
        .iter()
        .map(|m| (m.name.to_string(), m.model))
        .collect();
    let target = human.subject(subject);
    let get = |n: &str| measures.get(n).copied().flatten();
    let stride = get("stride_time_mean_s").map(|m| 100.0 * (m / target.stride_period - 1.0));
    let speed = get("speed_mean_m_s").map(|m| 100.0 * (m / target.speed - 1.0));
    measures.insert(
        "completed_fraction".into(),
        Some(fewest as f64 / config.strides as f64),
    );
    if config.long_walks > 1 {
        measures.insert("long_walks_without_fall".into(), Some(without_fall as f64));
    }
    measures.insert("stride_time_target_error_percent".into(), stride);
    measures.insert("speed_target_error_percent".into(), speed);
    Ok(SubjectMeasures {
        subject,
        falls: h.falls,
        strides_measured: h.strides_measured,
        measures,
    })
}
