//! Running a sweep (docs/calibration.md): every point designs the gaits it needs (shared by the
//! points with the same design settings, cached in `designs/`), runs the Table I study and the
//! version-3 human-likeness walks of all three subjects, and appends one checked record to
//! `sweep.jsonl`. Deterministic (a point's record depends on the config and the point only),
//! resumable, shardable, locked like a study folder.

use super::config::{Point, SweepConfig};
use super::record::{Cell, DesignOutcome, PointRecord, SubjectMeasures, failure_kind};
use super::settings::{self, Target};
use crate::LabError;
use crate::figures::Figures;
use crate::human_likeness::{self, HumanLikeness, HumanLikenessSpec};
use crate::progress::Progress;
use crate::study::{Shard, StudyInputs, StudySpec, fnv1a64, run_all, table1, write_atomic};
use biped_control::human::design::two_domain::{design_two_domain, two_domain_design_settings};
use biped_control::human::design_settings::DesignSettings;
use biped_control::human::fixture::GaitFixture;
use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
use biped_control::human::gait::Gait;
use biped_control::human::targets::HumanReference;
use biped_control::human::two_domain::DoubleSupportGait;
use biped_model::Subject;
use biped_variability::{VariabilityModel, Version};
use rayon::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Strides of the periodic walk whose mean stance reaction gives a design's ground-reaction
/// peak: the periodic gait repeats itself, so a few strides after the warm-up suffice.
pub const PERIODIC_GRF_STRIDES: usize = 20;

/// Options of a sweep run.
#[derive(Clone, Copy, Debug, Default)]
pub struct SweepOptions {
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// Run only this part of the points.
    pub shard: Option<Shard>,
    /// Continue `out`.
    pub resume: bool,
    /// Replace a sweep in `out`.
    pub force: bool,
    /// The formats of the figures (SVG; PNG with a renderer).
    pub figures: Figures,
}

/// The files a sweep writes.
pub const SWEEP_FILES: [&str; 9] = [
    "sweep_config.json",
    "sweep.jsonl",
    "sweep.json",
    "sweep.csv",
    "tradeoff.svg",
    "tradeoff.png",
    "dose_response.md",
    "dose_response.svg",
    "dose_response.png",
];

/// The walk settings of a point.
pub fn walk_settings(point: &Point) -> biped_variability::walk::WalkSettings {
    let mut w = biped_variability::walk::WalkSettings::default();
    for (name, v) in &point.values {
        if let Some(settings::Setting {
            target: Target::Walk(apply),
            ..
        }) = settings::find(name)
        {
            apply(&mut w, *v);
        }
    }
    w
}

/// How a point models double support ([`settings::DoubleSupportChoice`]).
pub fn double_support_choice(point: &Point) -> settings::DoubleSupportChoice {
    let mut c = settings::DoubleSupportChoice::default();
    for (name, v) in &point.values {
        if let Some(settings::Setting {
            target: Target::DoubleSupport(apply),
            ..
        }) = settings::find(name)
        {
            apply(&mut c, *v);
        }
    }
    c
}

/// The two-domain gait of `subject` for a point's double support: the bundled one, or designed
/// with its design settings (cached under `cache/double_support-<hash>/` when a cache is
/// given), with the point's speed gain.
fn two_domain_gait(
    subject: Subject,
    choice: &settings::DoubleSupportChoice,
    cache: Option<&Path>,
) -> Result<(TwoDomainGaitFixture, DoubleSupportGait), String> {
    let fixture = match choice.design() {
        None => TwoDomainGaitFixture::bundled(subject).map_err(|e| e.to_string())?,
        Some(double) => {
            let text = serde_json::to_string(&double).expect("settings serialise");
            let key = format!("{:016x}", fnv1a64(&[text.as_bytes()]));
            let dir = cache.map(|c| c.join(format!("double_support-{key}")));
            let cached = dir.as_ref().and_then(|d| {
                TwoDomainGaitFixture::load(d, subject)
                    .ok()
                    .filter(|f| f.double_support_settings == double)
            });
            match cached {
                Some(f) => f,
                None => {
                    let f = design_two_domain(subject, &two_domain_design_settings(), &double)
                        .map_err(|e| e.to_string())?;
                    if let Some(d) = dir {
                        let d = d.join("double_support");
                        // A cache that cannot be written only costs time.
                        if std::fs::create_dir_all(&d).is_ok() {
                            let text =
                                serde_json::to_string_pretty(&f).expect("a gait file serialises");
                            let _ = write_atomic(
                                &d.join(format!("{}.json", subject.name())),
                                text + "\n",
                            );
                        }
                    }
                    f
                }
            }
        }
    };
    let mut gait = fixture.gait().map_err(|e| e.to_string())?;
    if let Some(k) = choice.speed_gain {
        gait.gains.speed_gain = k;
    }
    Ok((fixture, gait))
}

/// The design settings of a point and their hash (`bundled` when they are the shipped ones).
pub fn design_settings(point: &Point) -> (DesignSettings, String) {
    let mut d = DesignSettings::default();
    for (name, v) in &point.values {
        if let Some(settings::Setting {
            target: Target::Design(apply),
            ..
        }) = settings::find(name)
        {
            apply(&mut d, *v);
        }
    }
    let key = if d == DesignSettings::default() {
        "bundled".to_string()
    } else {
        let text = serde_json::to_string(&d).expect("settings serialise");
        format!("{:016x}", fnv1a64(&[text.as_bytes()]))
    };
    (d, key)
}

/// Iterations of the kinematic calibration on a new design (as `biped variability calibrate`).
const RECALIBRATION_ITERATIONS: usize = 3;

/// The multipliers of the shipped magnitudes (hip, knee, ankle) that the kinematic calibration
/// (docs/variability.md) gives on a point's walked gaits (with a finite double support, the
/// two-domain gaits' single support: docs/double-support.md): the procedure that is rerun
/// whenever the gaits are redesigned, so a point is evaluated as it would ship.
pub fn recalibration<G>(gaits: &[(Subject, G)]) -> Result<[f64; 3], LabError>
where
    for<'g> &'g G: Into<biped_variability::calibrate::CommandedSteps>,
{
    use biped_variability::calibrate::{
        CALIBRATION_SEED, CALIBRATION_STRIDES, CALIBRATION_SUBJECT, calibrate,
    };
    let f = gaits
        .iter()
        .find(|(s, _)| *s == CALIBRATION_SUBJECT)
        .map(|(_, f)| f)
        .ok_or_else(|| LabError::Failed("the calibration subject's gait is missing".into()))?;
    let (multipliers, _) = calibrate(
        f,
        &VariabilityModel::bundled(Version::V1)?,
        CALIBRATION_STRIDES,
        CALIBRATION_SEED,
        RECALIBRATION_ITERATIONS,
    );
    Ok(multipliers)
}

/// The variability model of `version` at a point, with the magnitudes first multiplied by
/// `recalibration` (hip, knee, ankle).
pub fn variability_model(
    point: &Point,
    version: Version,
    recalibration: Option<[f64; 3]>,
) -> Result<VariabilityModel, LabError> {
    let mut m = VariabilityModel::bundled(version)?;
    if let Some(by) = recalibration {
        m.scale_magnitudes(by);
    }
    for (name, v) in &point.values {
        if let Some(settings::Setting {
            target: Target::Variability(apply),
            ..
        }) = settings::find(name)
        {
            apply(version, &mut m, *v);
        }
    }
    m.validate().map_err(|e| {
        LabError::Usage(format!(
            "sweep point {}: version {version}'s model is out of range: {e}",
            point.index
        ))
    })?;
    Ok(m)
}

/// The gait of `subject` for design settings `d` with key `key`: the bundled one, the cached
/// one in `cache`, or a new design (written to the cache).
fn gait(
    subject: Subject,
    d: &DesignSettings,
    key: &str,
    cache: Option<&Path>,
) -> Result<GaitFixture, String> {
    if key == "bundled" {
        return GaitFixture::bundled(subject).map_err(|e| e.to_string());
    }
    if let Some(dir) = cache {
        let dir = dir.join(key);
        if dir.join(format!("{}.json", subject.name())).is_file()
            && let Ok(f) = GaitFixture::load(&dir, subject)
            && f.settings == *d
        {
            return Ok(f);
        }
    }
    let f = biped_control::human::design::design_with(subject, d).map_err(|e| e.to_string())?;
    if let Some(dir) = cache {
        let dir = dir.join(key);
        // A cache that cannot be written only costs time: the design is still used.
        if std::fs::create_dir_all(&dir).is_ok() {
            let _ = write_atomic(&dir.join(format!("{}.json", subject.name())), f.to_json());
        }
    }
    Ok(f)
}

/// A two-domain gait's outcome: its file's fit, eigenvalue (at its own speed gain), speed,
/// stride and per-leg peak ground reaction.
fn two_domain_outcome(
    subject: Subject,
    r: &Result<(TwoDomainGaitFixture, DoubleSupportGait), String>,
) -> DesignOutcome {
    match r {
        Err(e) => DesignOutcome::failed(subject, e.clone()),
        Ok((f, _)) => DesignOutcome {
            subject,
            failure: None,
            fit_rms_deg: Some(f.stats.fit_rms_deg),
            restricted_eigenvalue: Some(f.restricted_eigenvalue),
            speed: Some(f.speed),
            stride_period: Some(f.stride_period),
            grf_peak_bw: Some(f.stats.grf_peak_per_leg_bw),
        },
    }
}

fn design_outcome(subject: Subject, r: &Result<GaitFixture, String>) -> DesignOutcome {
    match r {
        Err(e) => DesignOutcome::failed(subject, e.clone()),
        Ok(f) => {
            let spec = HumanLikenessSpec {
                subject,
                version: Version::Periodic,
                strides: PERIODIC_GRF_STRIDES,
                seed: 0,
                sim: 0,
                contact_checks: true,
                preset: biped_variability::Preset::DEFAULT,
                double_support: false,
                clock: None,
            };
            let grf = f
                .gait()
                .ok()
                .and_then(|g| human_likeness::run_with(&g, None, &spec).ok())
                .and_then(|h| h.stance_reaction.map(|r| r.peak_bw));
            DesignOutcome {
                subject,
                failure: None,
                fit_rms_deg: Some(f.fit_rms_deg),
                restricted_eigenvalue: Some(f.restricted_eigenvalue),
                speed: Some(f.speed),
                stride_period: Some(f.stride_period),
                grf_peak_bw: grf,
            }
        }
    }
}

/// Compute one point's record.
pub fn run_point(
    config: &SweepConfig,
    point: &Point,
    threads: usize,
    cache: Option<&Path>,
) -> Result<PointRecord, LabError> {
    let (d, key) = design_settings(point);
    let designed: Vec<(Subject, Result<GaitFixture, String>)> = Subject::ALL
        .par_iter()
        .map(|&s| (s, gait(s, &d, &key, cache)))
        .collect();
    let choice = double_support_choice(point);
    let two_domain: Vec<(
        Subject,
        Result<(TwoDomainGaitFixture, DoubleSupportGait), String>,
    )> = if choice.finite {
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
    let two_domain: Vec<(Subject, DoubleSupportGait)> = two_domain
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
    record.paper = super::paper::measures(&lines, &periodic, average_walk.as_ref());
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

/// A sweep, as a kind of run of the results store (`crate::store`).
#[derive(Clone, Copy, Debug)]
pub struct SweepKind;

impl crate::store::Kind for SweepKind {
    const KIND: &'static str = "sweep";
    const CONFIG_FILE: &'static str = "sweep_config.json";
    const RECORDS_FILE: &'static str = "sweep.jsonl";
    const FINISHED_FILE: &'static str = "sweep.json";
    const FILES: &'static [&'static str] = &SWEEP_FILES;
    const DIRS: &'static [&'static str] = &["designs"];
    const ITEM: &'static str = "point";
    const RECORD_NOUN: &'static str = "sweep record";
    type Run = SweepConfig;
    type Record = PointRecord;

    fn config_text(config: &SweepConfig, shard: Option<Shard>) -> String {
        let v = serde_json::json!({ "config": config, "shard": shard.map(|s| s.to_string()) });
        serde_json::to_string_pretty(&v).expect("serialises") + "\n"
    }

    fn parse_config(text: &str) -> Result<(SweepConfig, Option<Shard>), String> {
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| format!("not a sweep's config: {e}"))?;
        let config: SweepConfig = serde_json::from_value(v["config"].clone())
            .map_err(|e| format!("not a sweep's config: {e}"))?;
        config
            .validate()
            .map_err(|e| format!("not a sweep's config: {e}"))?;
        let shard = match &v["shard"] {
            serde_json::Value::Null => None,
            serde_json::Value::String(t) => Some(
                t.parse::<Shard>()
                    .map_err(|e| format!("not a sweep's config: {e}"))?,
            ),
            other => return Err(format!("not a sweep's config: `shard` is {other}")),
        };
        Ok((config, shard))
    }

    fn differences(old: &SweepConfig, new: &SweepConfig, mine: &str, theirs: &str) -> Vec<String> {
        let (o, n) = (serde_json::json!(old), serde_json::json!(new));
        let (Some(o), Some(n)) = (o.as_object(), n.as_object()) else {
            return Vec::new();
        };
        let mut keys: Vec<&String> = o.keys().chain(n.keys()).collect();
        keys.sort();
        keys.dedup();
        keys.into_iter()
            .filter(|k| o.get(*k) != n.get(*k))
            .map(|k| {
                let show = |v: Option<&serde_json::Value>| {
                    v.map_or("nothing".to_string(), |v| v.to_string())
                };
                format!(
                    "`{k}`: {mine} has {}, {theirs} {}",
                    show(o.get(k)),
                    show(n.get(k))
                )
            })
            .collect()
    }

    fn count(config: &SweepConfig) -> u64 {
        config.point_count() as u64
    }
}

/// Read the checked records of `dir/sweep.jsonl` (a cut-short last line is dropped).
pub fn read_records(dir: &Path, config: &SweepConfig) -> Result<Vec<PointRecord>, LabError> {
    crate::store::read_records::<SweepKind>(dir, config, None)
}

/// Read `dir/sweep_config.json`: the sweep and the shard the folder holds.
pub fn read_config(dir: &Path) -> Result<(SweepConfig, Option<Shard>), LabError> {
    crate::store::read_config::<SweepKind>(dir)?.ok_or_else(|| {
        crate::store::folder_error(dir, "no `sweep_config.json`: not a sweep folder".into())
    })
}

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
    write_atomic(&out.join("sweep.csv"), super::output::csv(config, records))?;
    figures.write(
        out,
        "tradeoff",
        &super::output::tradeoff_svg(config, records),
    )?;
    if super::output::is_dose_response(config) {
        write_atomic(
            &out.join("dose_response.md"),
            super::output::dose_response_markdown(config, records),
        )?;
        figures.write(
            out,
            "dose_response",
            &super::output::dose_response_svg(records),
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
