//! The Monte-Carlo study of Table I (method.md §5): versions × subjects × simulations × steps.
//!
//! Every walk has a global index in a fixed order (version, subject, simulation); its random
//! stream is (seed, subject, simulation) (`biped_variability::walk::study_stream`, shared by
//! the versions), so each walk's result depends on nothing else: not on the thread count, nor
//! on which other walks run, nor on its place in the study. Walks run in parallel (rayon) and are collected in
//! index order.

use crate::LabError;
use biped_control::design::HumanReference;
use biped_control::fixture::GaitFixture;
use biped_control::walk::{FallDirection, WalkOutcome};
use biped_model::Subject;
use biped_variability::VariabilityModel;
use biped_variability::walk::{WalkSettings, study_stream, walk_version_with};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// What to run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudySpec {
    /// Versions (1, 2, 3).
    pub versions: Vec<u8>,
    /// Subjects.
    pub subjects: Vec<Subject>,
    /// Simulations per version × subject (paper: 10).
    pub sims: usize,
    /// Steps per walk (paper: 100).
    pub steps: usize,
    /// Study seed.
    pub seed: u64,
    /// Whether stance-foot lift-off, slipping and invalid impacts count as falls (default: yes,
    /// method.md §5); see [`WalkSettings::contact_checks`].
    #[serde(default = "contact_checks_default")]
    pub contact_checks: bool,
}

fn contact_checks_default() -> bool {
    true
}

impl StudySpec {
    /// `""` normally; a note when the contact checks are off.
    pub fn contact_note(&self) -> &'static str {
        if self.contact_checks {
            ""
        } else {
            "; contact checks off (lift-off, slipping and invalid impacts are not falls)"
        }
    }

    /// How each walk of the study is simulated.
    pub fn walk_settings(&self) -> WalkSettings {
        WalkSettings {
            contact_checks: self.contact_checks,
            ..WalkSettings::default()
        }
    }

    /// The paper's study: 3 versions × 3 subjects × 10 simulations × 100 steps.
    pub fn paper(seed: u64) -> Self {
        StudySpec {
            versions: vec![1, 2, 3],
            subjects: Subject::ALL.to_vec(),
            sims: 10,
            steps: 100,
            seed,
            contact_checks: true,
        }
    }

    /// Check the ranges.
    pub fn validate(&self) -> Result<(), LabError> {
        if self.versions.is_empty() || self.versions.iter().any(|v| !(1..=3).contains(v)) {
            return Err(LabError::Usage(format!(
                "`versions` = {:?}: allowed 1, 2, 3",
                self.versions
            )));
        }
        if self.subjects.is_empty() {
            return Err(LabError::Usage(
                "`subjects`: at least one of slow, average, fast".into(),
            ));
        }
        if self.sims == 0 || self.steps == 0 {
            return Err(LabError::Usage(
                "`sims` and `steps` must be at least 1".into(),
            ));
        }
        Ok(())
    }

    /// The walks in index order: (index, version, subject, simulation).
    pub fn walks(&self) -> Vec<(u64, u8, Subject, usize)> {
        let mut out = Vec::new();
        let mut index = 0;
        for &v in &self.versions {
            for &s in &self.subjects {
                for sim in 0..self.sims {
                    out.push((index, v, s, sim));
                    index += 1;
                }
            }
        }
        out
    }
}

/// The record of one walk (one JSON line of `walks.jsonl`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WalkLine {
    /// Global index (the walk's place in the study's order).
    pub index: u64,
    /// Version.
    pub version: u8,
    /// Subject.
    pub subject: Subject,
    /// Simulation number within its version × subject (with the subject, the random stream).
    pub sim: usize,
    /// Steps completed.
    pub steps_completed: usize,
    /// Whether all steps were completed.
    pub completed: bool,
    /// Fall direction (`forward`, `backward`, `other`) when it fell.
    pub fall: Option<String>,
    /// What ended it.
    pub reason: Option<String>,
    /// Step durations \[s\].
    pub durations: Vec<f64>,
    /// Step speeds \[m/s\].
    pub speeds: Vec<f64>,
    /// For a walk that fell after at least one step: the last completed step, against the
    /// periodic gait (how walks fall, docs/reproduction.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub before_fall: Option<StepBeforeFall>,
}

/// The step completed just before a fall, relative to the subject's periodic gait.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepBeforeFall {
    /// Its duration over the periodic step period T*.
    pub duration_ratio: f64,
    /// Its speed over the periodic gait's speed.
    pub speed_ratio: f64,
    /// Its phase at touchdown s⁻ (1 on the periodic gait; above 1: landed late in phase).
    pub s_minus: f64,
}

impl StepBeforeFall {
    /// The context of a fall at step `fell_at` of `steps` (none when it fell in its first step).
    pub fn of(
        fixture: &GaitFixture,
        steps: &[biped_control::walk::StepRecord],
        fell: bool,
    ) -> Option<Self> {
        let last = steps.last().filter(|_| fell)?;
        Some(StepBeforeFall {
            duration_ratio: last.duration / fixture.step_period,
            speed_ratio: last.speed / fixture.speed,
            s_minus: last.s_minus,
        })
    }
}

/// One row of Table I.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table1Row {
    /// Version.
    pub version: u8,
    /// Subject.
    pub subject: Subject,
    /// Simulations.
    pub sims: usize,
    /// Walks that completed all steps.
    pub completed: usize,
    /// Steps before each fall.
    pub steps_before_fall: Vec<usize>,
    /// Falls by direction.
    pub falls: Falls,
    /// Completion-rate interval, per-step fall probability, mean steps to a fall.
    pub statistics: FallStatistics,
}

/// The Wilson score interval for `successes` out of `n` at normal quantile `z` (1.96: 95 %).
/// Unlike the normal approximation it stays inside [0, 1] and is sensible at 0/n and n/n —
/// the usual case for a completion rate of 10 simulations.
pub fn wilson_interval(successes: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (successes as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Fall statistics beyond the paper's table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FallStatistics {
    /// Completed / simulations.
    pub completion_rate: f64,
    /// 95 % Wilson interval of the completion rate.
    pub completion_rate_95: (f64, f64),
    /// Steps at risk: every step attempted (completed steps plus the falling ones).
    pub steps_at_risk: usize,
    /// Per-step fall probability (falls / steps at risk; constant-hazard estimate).
    pub fall_probability_per_step: f64,
    /// Its 95 % Wilson interval.
    pub fall_probability_per_step_95: (f64, f64),
    /// Mean number of steps to a fall (1/p) and its 95 % interval from the one above;
    /// infinite (JSON `null`) without falls.
    pub mean_steps_to_fall: f64,
    /// Its 95 % interval.
    pub mean_steps_to_fall_95: (f64, f64),
}

/// Normal quantile of a two-sided 95 % interval.
pub const Z_95: f64 = 1.959963984540054;

impl FallStatistics {
    fn of(completed: usize, sims: usize, falls: usize, steps_at_risk: usize) -> Self {
        let p = if steps_at_risk > 0 {
            falls as f64 / steps_at_risk as f64
        } else {
            0.0
        };
        let (lo, hi) = wilson_interval(falls, steps_at_risk, Z_95);
        FallStatistics {
            completion_rate: completed as f64 / sims.max(1) as f64,
            completion_rate_95: wilson_interval(completed, sims, Z_95),
            steps_at_risk,
            fall_probability_per_step: p,
            fall_probability_per_step_95: (lo, hi),
            mean_steps_to_fall: 1.0 / p,
            mean_steps_to_fall_95: (1.0 / hi, 1.0 / lo),
        }
    }
}

/// Falls by direction.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Falls {
    /// Forward.
    pub forward: usize,
    /// Backward.
    pub backward: usize,
    /// Other (unloading, slip, invalid impact, numerical).
    pub other: usize,
}

/// Which part of a study a process runs: walks with `index % count == part − 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based part.
    pub part: usize,
    /// Number of parts.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        let bad = || format!("`--shard {text}`: expected i/n with 1 <= i <= n");
        let (a, b) = text.split_once('/').ok_or_else(bad)?;
        let (part, count): (usize, usize) = (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        );
        if part == 0 || count == 0 || part > count {
            return Err(bad());
        }
        Ok(Shard { part, count })
    }
}

impl Shard {
    /// Whether walk `index` belongs to this shard.
    pub fn contains(&self, index: u64) -> bool {
        index % self.count as u64 == (self.part - 1) as u64
    }
}

/// Run the walks of `spec` that are in `shard` (all when `None`) and not in `done`, on
/// `threads` threads (0: all cores), calling `on_line` as each walk finishes (from worker
/// threads; in no particular order). Returns the new lines in index order.
pub fn run(
    spec: &StudySpec,
    threads: usize,
    shard: Option<Shard>,
    done: &std::collections::BTreeSet<u64>,
    on_line: &(dyn Fn(&WalkLine) + Sync),
) -> Result<Vec<WalkLine>, LabError> {
    spec.validate()?;
    let mut fixtures = Vec::new();
    for &s in &spec.subjects {
        fixtures.push((s, GaitFixture::bundled(s)?));
    }
    let mut models = Vec::new();
    for &v in &spec.versions {
        models.push((v, VariabilityModel::bundled(v)?));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| LabError::Usage(format!("thread pool: {e}")))?;
    let walks: Vec<_> = spec
        .walks()
        .into_iter()
        .filter(|w| shard.is_none_or(|s| s.contains(w.0)) && !done.contains(&w.0))
        .collect();
    let lines = pool.install(|| {
        walks
            .par_iter()
            .map(|&(index, version, subject, sim)| {
                let f = &fixtures
                    .iter()
                    .find(|(s, _)| *s == subject)
                    .expect("loaded")
                    .1;
                let m = &models
                    .iter()
                    .find(|(v, _)| *v == version)
                    .expect("loaded")
                    .1;
                let w = walk_version_with(
                    f,
                    m,
                    &spec.walk_settings(),
                    spec.steps,
                    spec.seed,
                    study_stream(subject, sim as u64),
                    None,
                );
                let (fall, reason) = match &w.record.outcome {
                    WalkOutcome::Completed => (None, None),
                    WalkOutcome::Fell {
                        direction, reason, ..
                    } => {
                        let d = match direction {
                            FallDirection::Forward => "forward",
                            FallDirection::Backward => "backward",
                            FallDirection::Other => "other",
                        };
                        (Some(d.to_string()), Some(reason.clone()))
                    }
                };
                let before_fall = StepBeforeFall::of(f, &w.record.steps, fall.is_some());
                let line = WalkLine {
                    index,
                    version,
                    subject,
                    sim,
                    steps_completed: w.record.steps.len(),
                    completed: fall.is_none(),
                    fall,
                    reason,
                    durations: w.record.steps.iter().map(|s| s.duration).collect(),
                    speeds: w.record.steps.iter().map(|s| s.speed).collect(),
                    before_fall,
                };
                on_line(&line);
                line
            })
            .collect::<Vec<_>>()
    });
    Ok(lines)
}

/// Aggregate walk lines into Table I rows (spec order).
pub fn table1(spec: &StudySpec, lines: &[WalkLine]) -> Vec<Table1Row> {
    let mut rows = Vec::new();
    for &version in &spec.versions {
        for &subject in &spec.subjects {
            let mine: Vec<&WalkLine> = lines
                .iter()
                .filter(|l| l.version == version && l.subject == subject)
                .collect();
            let mut falls = Falls::default();
            let mut steps_before_fall = Vec::new();
            for l in &mine {
                match l.fall.as_deref() {
                    None => {}
                    Some(d) => {
                        steps_before_fall.push(l.steps_completed);
                        match d {
                            "forward" => falls.forward += 1,
                            "backward" => falls.backward += 1,
                            _ => falls.other += 1,
                        }
                    }
                }
            }
            let completed = mine.iter().filter(|l| l.completed).count();
            let n_falls = steps_before_fall.len();
            let at_risk = mine.iter().map(|l| l.steps_completed).sum::<usize>() + n_falls;
            rows.push(Table1Row {
                version,
                subject,
                sims: mine.len(),
                completed,
                steps_before_fall,
                falls,
                statistics: FallStatistics::of(completed, mine.len(), n_falls, at_risk),
            });
        }
    }
    rows
}

/// Table I as Markdown.
pub fn table1_markdown(rows: &[Table1Row], spec: &StudySpec) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Table I: ability to walk {} steps without falling\n",
        spec.steps
    );
    let _ = writeln!(
        s,
        "seed {}, {} simulations per version and subject{}\n",
        spec.seed,
        spec.sims,
        spec.contact_note()
    );
    let _ = writeln!(
        s,
        "| version | subject | completed (95 % CI) | steps before each fall | forward | backward | other | falls per step (95 % CI) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for r in rows {
        let steps: Vec<String> = r.steps_before_fall.iter().map(|x| x.to_string()).collect();
        let st = &r.statistics;
        let _ = writeln!(
            s,
            "| {} | {} | {}/{} ({:.2}–{:.2}) | {} | {} | {} | {} | {:.4} ({:.4}–{:.4}) |",
            r.version,
            r.subject.name(),
            r.completed,
            r.sims,
            st.completion_rate_95.0,
            st.completion_rate_95.1,
            if steps.is_empty() {
                "–".into()
            } else {
                steps.join(", ")
            },
            r.falls.forward,
            r.falls.backward,
            r.falls.other,
            st.fall_probability_per_step,
            st.fall_probability_per_step_95.0,
            st.fall_probability_per_step_95.1
        );
    }
    s
}

/// Table I as CSV.
pub fn table1_csv(rows: &[Table1Row]) -> String {
    let mut s =
        String::from("version,subject,sims,completed,steps_before_fall,forward,backward,other\n");
    for r in rows {
        let steps: Vec<String> = r.steps_before_fall.iter().map(|x| x.to_string()).collect();
        let _ = writeln!(
            s,
            "{},{},{},{},\"{}\",{},{},{}",
            r.version,
            r.subject.name(),
            r.sims,
            r.completed,
            steps.join(";"),
            r.falls.forward,
            r.falls.backward,
            r.falls.other
        );
    }
    s
}

/// Write `text` to `path` atomically (temporary file, then rename).
pub fn write_atomic(path: &std::path::Path, text: impl AsRef<[u8]>) -> Result<(), LabError> {
    let err = |e: std::io::Error| LabError::Write {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(err)?;
    std::fs::rename(&tmp, path).map_err(err)
}

/// What a results folder records about its study (`study.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyRecord {
    /// The study.
    pub spec: StudySpec,
    /// The part this folder holds (`None`: all of it).
    pub shard: Option<Shard>,
}

/// Read and check `dir/walks.jsonl` against `record`: every line must parse (a truncated last
/// line — an interrupted write — is dropped), belong to the study and shard, and not repeat.
pub fn read_lines(dir: &std::path::Path, record: &StudyRecord) -> Result<Vec<WalkLine>, LabError> {
    let path = dir.join("walks.jsonl");
    let bad = |reason: String| LabError::ParamsFile {
        path: path.display().to_string(),
        reason,
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(bad(e.to_string())),
    };
    let expected: std::collections::BTreeMap<u64, (u8, Subject, usize)> = record
        .spec
        .walks()
        .into_iter()
        .map(|w| (w.0, (w.1, w.2, w.3)))
        .collect();
    let n = text.lines().count();
    let mut seen = std::collections::BTreeSet::new();
    let mut lines = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line: WalkLine = match serde_json::from_str(raw) {
            Ok(l) => l,
            Err(_) if i + 1 == n && !text.ends_with('\n') => break, // cut short by an interruption
            Err(e) => {
                return Err(bad(format!(
                    "line {}: not a walk record of this study: {e}",
                    i + 1
                )));
            }
        };
        match expected.get(&line.index) {
            Some(&(v, s, sim)) if v == line.version && s == line.subject && sim == line.sim => {}
            _ => {
                return Err(bad(format!(
                    "line {}: walk {} does not belong to this study",
                    i + 1,
                    line.index
                )));
            }
        }
        if record.shard.is_some_and(|sh| !sh.contains(line.index)) {
            return Err(bad(format!(
                "line {}: walk {} is not in this shard",
                i + 1,
                line.index
            )));
        }
        if !seen.insert(line.index) {
            return Err(bad(format!(
                "line {}: walk {} appears twice",
                i + 1,
                line.index
            )));
        }
        lines.push(line);
    }
    Ok(lines)
}

fn jsonl(lines: &[WalkLine]) -> String {
    let mut text = String::new();
    for l in lines {
        text.push_str(&serde_json::to_string(l).expect("walk line serialises"));
        text.push('\n');
    }
    text
}

/// Run the study (or one shard of it) into `out`: walk records are appended to
/// `walks.jsonl` as walks finish, so an interrupted run loses nothing and `resume` continues
/// it; at the end the file is rewritten in index order and, for a whole study, the tables and
/// the figure are written. Returns Table I (empty for a shard).
pub fn run_to_folder(
    spec: &StudySpec,
    threads: usize,
    out: &std::path::Path,
    shard: Option<Shard>,
    resume: bool,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Table1Row>, LabError> {
    spec.validate()?;
    let werr = |p: &std::path::Path, e: std::io::Error| LabError::Write {
        path: p.display().to_string(),
        reason: e.to_string(),
    };
    std::fs::create_dir_all(out).map_err(|e| werr(out, e))?;
    let record = StudyRecord {
        spec: spec.clone(),
        shard,
    };
    let study_path = out.join("study.json");
    let mut existing = Vec::new();
    if resume {
        let text = std::fs::read_to_string(&study_path).map_err(|e| {
            LabError::Usage(format!("--resume: no study in {}: {e}", out.display()))
        })?;
        let old: StudyRecord = serde_json::from_str(&text).map_err(|e| {
            LabError::Usage(format!(
                "--resume: {} is not a study record: {e}",
                study_path.display()
            ))
        })?;
        if old != record {
            return Err(LabError::Usage(format!(
                "--resume: {} holds a different study ({:?}); run with the same options or another --out",
                out.display(),
                old
            )));
        }
        existing = read_lines(out, &record)?;
        // Drop a cut-short last line before appending.
        write_atomic(&out.join("walks.jsonl"), jsonl(&existing))?;
    } else {
        write_atomic(&out.join("walks.jsonl"), "")?;
    }
    write_atomic(
        &study_path,
        &(serde_json::to_string_pretty(&record).expect("serialises") + "\n"),
    )?;
    let done: std::collections::BTreeSet<u64> = existing.iter().map(|l| l.index).collect();
    for _ in &existing {
        progress();
    }
    let path = out.join("walks.jsonl");
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&path)
        .map_err(|e| werr(&path, e))?;
    let file = std::sync::Mutex::new(std::io::BufWriter::new(file));
    let write_failed = std::sync::atomic::AtomicBool::new(false);
    let new = run(spec, threads, shard, &done, &|line| {
        use std::io::Write;
        let mut f = file.lock().expect("no panics while writing");
        let text = serde_json::to_string(line).expect("walk line serialises");
        if writeln!(f, "{text}").and_then(|_| f.flush()).is_err() {
            write_failed.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        progress();
    })?;
    drop(file);
    if write_failed.load(std::sync::atomic::Ordering::Relaxed) {
        return Err(LabError::Write {
            path: path.display().to_string(),
            reason: "appending a walk record failed".into(),
        });
    }
    let mut lines = existing;
    lines.extend(new);
    lines.sort_by_key(|l| l.index);
    write_atomic(&path, jsonl(&lines))?;
    if shard.is_some() {
        return Ok(Vec::new());
    }
    write_results(spec, &lines, out)
}

/// Combine shard folders into `out`: the same study in each, every walk exactly once.
pub fn merge(
    dirs: &[std::path::PathBuf],
    out: &std::path::Path,
) -> Result<Vec<Table1Row>, LabError> {
    let mut spec: Option<StudySpec> = None;
    let mut all: Vec<WalkLine> = Vec::new();
    for dir in dirs {
        let p = dir.join("study.json");
        let text = std::fs::read_to_string(&p)
            .map_err(|e| LabError::Usage(format!("merge: {}: {e}", p.display())))?;
        let record: StudyRecord = serde_json::from_str(&text).map_err(|e| {
            LabError::Usage(format!("merge: {} is not a study record: {e}", p.display()))
        })?;
        match &spec {
            None => spec = Some(record.spec.clone()),
            Some(s) if *s != record.spec => {
                return Err(LabError::Usage(format!(
                    "merge: {} holds a different study",
                    dir.display()
                )));
            }
            _ => {}
        }
        all.extend(read_lines(dir, &record)?);
    }
    let spec = spec.ok_or_else(|| LabError::Usage("merge: no folders given".into()))?;
    all.sort_by_key(|l| l.index);
    if let Some(w) = all.windows(2).find(|w| w[0].index == w[1].index) {
        return Err(LabError::Usage(format!(
            "merge: walk {} appears in two folders",
            w[0].index
        )));
    }
    let missing = spec.walks().len() - all.len();
    if missing > 0 {
        return Err(LabError::Usage(format!(
            "merge: {missing} walks of the study are missing (a shard not finished?)"
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| LabError::Write {
        path: out.display().to_string(),
        reason: e.to_string(),
    })?;
    let record = StudyRecord {
        spec: spec.clone(),
        shard: None,
    };
    write_atomic(
        &out.join("study.json"),
        &(serde_json::to_string_pretty(&record).expect("serialises") + "\n"),
    )?;
    write_atomic(&out.join("walks.jsonl"), jsonl(&all))?;
    write_results(&spec, &all, out)
}

/// The human-likeness of version 3 for each subject of a study with version 3: one long walk
/// each (simulation 0's stream with the study's seed, the default strides), as
/// `biped human-likeness`.
pub fn human_likeness_of_study(
    spec: &StudySpec,
) -> Result<Vec<crate::human_likeness::HumanLikeness>, LabError> {
    if !spec.versions.contains(&3) {
        return Ok(Vec::new());
    }
    spec.subjects
        .par_iter()
        .map(|&subject| {
            crate::human_likeness::run(&crate::human_likeness::HumanLikenessSpec {
                subject,
                version: 3,
                strides: crate::human_likeness::DEFAULT_STRIDES,
                seed: spec.seed,
                sim: 0,
                contact_checks: spec.contact_checks,
            })
        })
        .collect()
}

/// Tables I–III and Fig. 2 of a complete set of walk lines.
pub fn write_results(
    spec: &StudySpec,
    lines: &[WalkLine],
    out: &std::path::Path,
) -> Result<Vec<Table1Row>, LabError> {
    let rows = table1(spec, lines);
    write_atomic(&out.join("table1.md"), table1_markdown(&rows, spec))?;
    write_atomic(&out.join("table1.csv"), table1_csv(&rows))?;
    let json = serde_json::json!({ "spec": spec, "rows": rows });
    write_atomic(
        &out.join("table1.json"),
        &(serde_json::to_string_pretty(&json).expect("serialises") + "\n"),
    )?;
    write_atomic(&out.join("table2.md"), &table2_markdown()?)?;
    let t3 = table3(spec, lines)?;
    write_atomic(&out.join("table3.md"), table3_markdown(&t3))?;
    write_atomic(&out.join("table3.csv"), table3_csv(&t3))?;
    write_atomic(
        &out.join("table3.json"),
        &(serde_json::to_string_pretty(&t3).expect("serialises") + "\n"),
    )?;
    let human = human_likeness_of_study(spec)?;
    write_atomic(
        &out.join("human_likeness.json"),
        &(serde_json::to_string_pretty(&human).expect("serialises") + "\n"),
    )?;
    write_atomic(
        &out.join("report.md"),
        report_markdown(spec, &rows, &t3, &human, lines),
    )?;
    // Fig. 2 is at the average subject's speed (paper: 1.30 m/s), when it is in the study.
    if spec.versions.contains(&3) && spec.subjects.contains(&Subject::Average) {
        let fig = crate::figure::fig2(spec, Subject::Average)?;
        let svg = crate::figure::fig2_svg(&fig);
        write_atomic(&out.join("fig2.svg"), &svg)?;
        write_atomic(&out.join("fig2.png"), crate::figure::svg_to_png(&svg, 2.0)?)?;
        write_atomic(
            &out.join("fig2.json"),
            &(serde_json::to_string_pretty(&fig).expect("serialises") + "\n"),
        )?;
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_matches_known_values() {
        let close =
            |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-4 && (a.1 - b.1).abs() < 1e-4;
        assert!(
            close(wilson_interval(0, 10, Z_95), (0.0, 0.2775)),
            "{:?}",
            wilson_interval(0, 10, Z_95)
        );
        assert!(close(wilson_interval(10, 10, Z_95), (0.7225, 1.0)));
        assert!(close(wilson_interval(5, 10, Z_95), (0.2366, 0.7634)));
        assert_eq!(wilson_interval(0, 0, Z_95), (0.0, 1.0));
    }

    #[test]
    fn fall_statistics_count_steps_at_risk() {
        // Two walks: one falls during its 4th step (3 completed), one completes 10.
        let s = FallStatistics::of(1, 2, 1, 3 + 1 + 10);
        assert_eq!(s.steps_at_risk, 14);
        assert!((s.fall_probability_per_step - 1.0 / 14.0).abs() < 1e-15);
        assert!((s.mean_steps_to_fall - 14.0).abs() < 1e-12);
        assert!(s.mean_steps_to_fall_95.0 < 14.0 && s.mean_steps_to_fall_95.1 > 14.0);
        assert_eq!(s.completion_rate, 0.5);
    }
}

/// Table II: λ_P, λ_V per joint of versions 2 and 3 (from the variability models used).
pub fn table2_markdown() -> Result<String, LabError> {
    let mut s = String::from(
        "# Table II: correction polynomial constants\n\n| joint | version 2 λ_P | version 2 λ_V | version 3 λ_P | version 3 λ_V |\n|---|---|---|---|---|\n",
    );
    let (v2, v3) = (VariabilityModel::bundled(2)?, VariabilityModel::bundled(3)?);
    for (name, (a, b)) in biped_variability::model::JOINTS
        .iter()
        .zip(v2.joints().into_iter().zip(v3.joints()))
    {
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {} |",
            a.lambda_p, a.lambda_v, b.lambda_p, b.lambda_v
        );
    }
    Ok(s)
}

/// One row of Table III: mean ± SD of speed and stride period.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table3Row {
    /// Source: `adult: <name>` (fixtures/adult_reference.toml), `design target` (the subject's
    /// targets, fixtures/human_reference.toml), `periodic`, `version 3`.
    pub source: String,
    /// Subject (`null` for the adult sources, who are not one of the model's subjects).
    pub subject: Option<Subject>,
    /// Mean speed \[m/s\] (`null` where the source has none).
    pub speed_mean: Option<f64>,
    /// Stride-to-stride SD of the speed \[m/s\] (per step for the model; `null` where not
    /// available).
    pub speed_sd: Option<f64>,
    /// Mean stride period \[s\].
    pub stride_period_mean: f64,
    /// Stride-to-stride SD of the stride period \[s\] (`null` where not available).
    pub stride_period_sd: Option<f64>,
}

fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len().max(1) as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, v.sqrt())
}

/// Table III: the adult sources (`fixtures/adult_reference.toml`), then per subject its design
/// targets (`fixtures/human_reference.toml`), its periodic gait and its version-3 walks.
pub fn table3(spec: &StudySpec, lines: &[WalkLine]) -> Result<Vec<Table3Row>, LabError> {
    let mut rows: Vec<Table3Row> = crate::adult::AdultReference::bundled()
        .adult
        .iter()
        .map(|a| Table3Row {
            source: format!("adult: {}", a.name),
            subject: None,
            speed_mean: a.speed,
            speed_sd: a.speed_sd,
            stride_period_mean: a.stride_period,
            stride_period_sd: a.stride_period_sd,
        })
        .collect();
    let human = HumanReference::bundled();
    for &subject in &spec.subjects {
        let f = GaitFixture::bundled(subject)?;
        let h = human.subject(subject);
        rows.push(Table3Row {
            source: "design target".into(),
            subject: Some(subject),
            speed_mean: Some(h.speed),
            speed_sd: None,
            stride_period_mean: h.stride_period,
            stride_period_sd: None,
        });
        rows.push(Table3Row {
            source: "periodic".into(),
            subject: Some(subject),
            speed_mean: Some(f.speed),
            speed_sd: Some(0.0),
            stride_period_mean: f.stride_period,
            stride_period_sd: Some(0.0),
        });
        let mine: Vec<&WalkLine> = lines
            .iter()
            .filter(|l| l.version == 3 && l.subject == subject)
            .collect();
        let speeds: Vec<f64> = mine.iter().flat_map(|l| l.speeds.iter().copied()).collect();
        let strides: Vec<f64> = mine
            .iter()
            .flat_map(|l| {
                l.durations
                    .chunks_exact(2)
                    .map(|c| c[0] + c[1])
                    .collect::<Vec<_>>()
            })
            .collect();
        if !speeds.is_empty() && !strides.is_empty() {
            let (sm, ss) = mean_sd(&speeds);
            let (pm, ps) = mean_sd(&strides);
            rows.push(Table3Row {
                source: "version 3".into(),
                subject: Some(subject),
                speed_mean: Some(sm),
                speed_sd: Some(ss),
                stride_period_mean: pm,
                stride_period_sd: Some(ps),
            });
        }
    }
    Ok(rows)
}

/// Table III as Markdown.
pub fn table3_markdown(rows: &[Table3Row]) -> String {
    let fmt = |m: Option<f64>, sd: Option<f64>| match (m, sd) {
        (Some(m), Some(sd)) => format!("{m:.3} ± {sd:.3}"),
        (Some(m), None) => format!("{m:.3}"),
        (None, _) => "–".into(),
    };
    let mut s = String::from(
        "# Table III: temporal data (mean ± stride-to-stride SD)\n\n| subject | source | speed [m/s] | stride period [s] |\n|---|---|---|---|\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            r.subject.map_or("–", |x| x.name()),
            r.source,
            fmt(r.speed_mean, r.speed_sd),
            fmt(Some(r.stride_period_mean), r.stride_period_sd)
        );
    }
    s.push_str("\nAdults: real recordings (`fixtures/adult_reference.toml`, with sources: Dorschky et al. 2019 participant P01; Winter 1991 normal cadence, means only; two self-paced overground stride-interval series, no speed). Design target: the subject's reconstructed targets (`fixtures/human_reference.toml`), not data. Version 3: all completed steps of all walks (strides: consecutive step pairs; the model's speed SD is per step, Dorschky's per stride).\n");
    s
}

/// Table III as CSV (empty cells where a value is not available).
pub fn table3_csv(rows: &[Table3Row]) -> String {
    let cell = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
    let mut s =
        String::from("subject,source,speed_mean,speed_sd,stride_period_mean,stride_period_sd\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            r.subject.map_or("", |x| x.name()),
            r.source,
            cell(r.speed_mean),
            cell(r.speed_sd),
            r.stride_period_mean,
            cell(r.stride_period_sd),
        );
    }
    s
}

/// How the walks fell: the step before each fall against the periodic gait (Markdown).
pub fn falls_markdown(lines: &[WalkLine]) -> String {
    let fell: Vec<&WalkLine> = lines.iter().filter(|l| !l.completed).collect();
    let mut s = String::from("\n## How the walks fell\n\n");
    if fell.is_empty() {
        s.push_str("No walk fell.\n");
        return s;
    }
    s.push_str("The step completed just before each fall, against the subject's periodic gait (T*, its speed, and s⁻ = 1 at its touchdown).\n\n| version | falls | after ≥ 1 step | step before shorter than T* | faster than periodic | landed late (s⁻ > 1) | fast and late | slow and early (s⁻ < 1) |\n|---|---|---|---|---|---|---|---|\n");
    let mut versions: Vec<u8> = fell.iter().map(|l| l.version).collect();
    versions.dedup();
    for v in versions {
        let ctx: Vec<StepBeforeFall> = fell
            .iter()
            .filter(|l| l.version == v)
            .filter_map(|l| l.before_fall)
            .collect();
        let count = |f: &dyn Fn(&StepBeforeFall) -> bool| ctx.iter().filter(|c| f(c)).count();
        let _ = writeln!(
            s,
            "| {v} | {} | {} | {} | {} | {} | {} | {} |",
            fell.iter().filter(|l| l.version == v).count(),
            ctx.len(),
            count(&|c| c.duration_ratio < 1.0),
            count(&|c| c.speed_ratio > 1.0),
            count(&|c| c.s_minus > 1.0),
            count(&|c| c.speed_ratio > 1.0 && c.s_minus > 1.0),
            count(&|c| c.speed_ratio < 1.0 && c.s_minus < 1.0),
        );
    }
    s.push('\n');
    s.push_str("| version | subject | walk | fell in step | direction | why | step before: duration / T* | speed / periodic | s⁻ |\n|---|---|---|---|---|---|---|---|---|\n");
    for l in &fell {
        let (d, v, sm) = match l.before_fall {
            Some(c) => (
                format!("{:.3}", c.duration_ratio),
                format!("{:.3}", c.speed_ratio),
                format!("{:.4}", c.s_minus),
            ),
            None => ("–".into(), "–".into(), "–".into()),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {d} | {v} | {sm} |",
            l.version,
            l.subject.name(),
            l.index,
            l.steps_completed,
            l.fall.as_deref().unwrap_or("–"),
            l.reason.as_deref().unwrap_or("–"),
        );
    }
    s
}

/// `report.md`: each result beside the paper's statement, and whether they agree.
pub fn report_markdown(
    spec: &StudySpec,
    rows: &[Table1Row],
    t3: &[Table3Row],
    human: &[crate::human_likeness::HumanLikeness],
    lines: &[WalkLine],
) -> String {
    let mut s = String::from("# Reproduction report: Martin & Gregg (2016)\n\n");
    let _ = writeln!(
        s,
        "Study: versions {:?} × subjects {:?} × {} simulations × {} steps, seed {}{}.\n",
        spec.versions,
        spec.subjects.iter().map(|x| x.name()).collect::<Vec<_>>(),
        spec.sims,
        spec.steps,
        spec.seed,
        spec.contact_note()
    );
    s.push_str("| paper | here | agree |\n|---|---|---|\n");
    let of = |v: u8| rows.iter().filter(move |r| r.version == v);
    let verdict = |ok: bool| if ok { "yes" } else { "no" };
    // Of `n` cases `k` agree: all, some or none.
    let share = |k: usize, n: usize| {
        if k == n {
            "yes"
        } else if k > 0 {
            "partly"
        } else {
            "no"
        }
    };
    if of(1).next().is_some() {
        let all_fell = of(1).all(|r| r.completed == 0);
        let max_steps = of(1)
            .flat_map(|r| r.steps_before_fall.iter().copied())
            .max()
            .unwrap_or(0);
        let _ = writeln!(
            s,
            "| Version 1 always falls within ten steps | {} of {} walks fell; latest fall after {} steps | {} |",
            of(1).map(|r| r.sims - r.completed).sum::<usize>(),
            of(1).map(|r| r.sims).sum::<usize>(),
            max_steps,
            verdict(all_fell && max_steps < 10)
        );
    }
    let mean_steps = |v: u8| {
        let (n, total): (usize, usize) = of(v).fold((0, 0), |(n, t), r| {
            (n + r.sims, t + r.statistics.steps_at_risk)
        });
        total as f64 / n.max(1) as f64
    };
    if of(1).next().is_some() && of(2).next().is_some() {
        let (m1, m2) = (mean_steps(1), mean_steps(2));
        let back = of(2).map(|r| r.falls.backward).sum::<usize>();
        let forward = of(2).map(|r| r.falls.forward).sum::<usize>();
        let other = of(2).map(|r| r.falls.other).sum::<usize>();
        let falls = of(2).map(|r| r.sims - r.completed).sum::<usize>();
        let _ = writeln!(
            s,
            "| Version 2 walks far longer than version 1 | mean steps per walk {m2:.1} against {m1:.1} | {} |",
            verdict(m2 > 2.0 * m1)
        );
        let _ = writeln!(
            s,
            "| Version 2 still falls, mostly backwards | {falls} falls: {back} backward, {forward} forward, {other} other | {} |",
            if falls == 0 {
                "no"
            } else if 2 * back > falls {
                "yes"
            } else {
                "partly (falls, not mostly backwards)"
            }
        );
    }
    if of(3).next().is_some() {
        let done = of(3).map(|r| r.completed).sum::<usize>();
        let n = of(3).map(|r| r.sims).sum::<usize>();
        let _ = writeln!(
            s,
            "| Version 3 consistently walks {} steps | {done} of {n} walks completed | {} |",
            spec.steps,
            if done == n {
                "yes"
            } else if 10 * done >= 9 * n {
                "mostly (at least 90 %)"
            } else {
                "no"
            }
        );
    }
    let v3: Vec<&Table3Row> = t3.iter().filter(|r| r.source == "version 3").collect();
    if !v3.is_empty() {
        let find = |r: &Table3Row, source: &str| {
            t3.iter()
                .find(|p| p.source == source && p.subject == r.subject)
                .cloned()
        };
        let name = |r: &Table3Row| r.subject.map_or("–", |x| x.name());
        let mut slower_periodic = 0;
        let mut slower_target = 0;
        let mut longer = 0;
        let mut directions = Vec::new();
        for r in &v3 {
            let (Some(p), Some(t)) = (find(r, "periodic"), find(r, "design target")) else {
                continue;
            };
            let (v, vp, vt) = (
                r.speed_mean.unwrap_or(f64::NAN),
                p.speed_mean.unwrap_or(f64::NAN),
                t.speed_mean.unwrap_or(f64::NAN),
            );
            slower_periodic += usize::from(v < vp);
            slower_target += usize::from(v < vt);
            longer += usize::from(
                r.stride_period_mean > p.stride_period_mean
                    && r.stride_period_sd > p.stride_period_sd,
            );
            directions.push(format!(
                "{}: speed {:+.1} % against periodic, stride period {:+.1} %",
                name(r),
                100.0 * (v / vp - 1.0),
                100.0 * (r.stride_period_mean / p.stride_period_mean - 1.0)
            ));
        }
        let _ = writeln!(
            s,
            "| Simulated speed slower than the periodic gait | slower for {slower_periodic} of {} subjects ({}) | {} |",
            v3.len(),
            directions.join("; "),
            share(slower_periodic, v3.len())
        );
        let _ = writeln!(
            s,
            "| Simulated speed slower than experiment | slower than the design target (the stand-in for the paper's subject) for {slower_target} of {} subjects | {} |",
            v3.len(),
            share(slower_target, v3.len())
        );
        let _ = writeln!(
            s,
            "| Stride period somewhat longer, with a higher SD | longer and more variable for {longer} of {} subjects (table3.md) | {} |",
            v3.len(),
            share(longer, v3.len())
        );
        if let Some(range) = crate::adult::AdultReference::bundled().measure("speed_cv_percent")
            && let (Some(lo), Some(hi)) = (range.low, range.high)
        {
            let cvs: Vec<(String, f64)> = v3
                .iter()
                .filter_map(|r| Some((name(r).to_string(), 100.0 * r.speed_sd? / r.speed_mean?)))
                .collect();
            let ok = cvs.iter().filter(|(_, c)| (lo..=hi).contains(c)).count();
            let list: Vec<String> = cvs.iter().map(|(n, c)| format!("{n} {c:.1} %")).collect();
            let _ = writeln!(
                s,
                "| Speed variability similar to experiment | per-step speed CV {} against the adult {lo:.2}–{hi:.2} % ({}) | {} |",
                list.join(", "),
                range.source,
                share(ok, cvs.len())
            );
        }
    }
    if !human.is_empty() {
        s.push_str("\n## Human-likeness of version 3 against adults\n\n");
        s.push_str("One long walk per subject (`biped human-likeness --subject S --version 3 --seed <study seed>`: simulation 0's stream, 10 warm-up steps, then the strides); ranges and sources in `fixtures/adult_reference.toml`, measures defined in docs/human-likeness.md.\n");
        for h in human {
            let _ = writeln!(
                s,
                "\n### {} subject: {} strides{}\n",
                h.spec.subject.name(),
                h.strides_measured,
                match h.falls {
                    None => String::new(),
                    Some(k) => format!(" (fell at step {k}: measures of the completed part)"),
                }
            );
            s.push_str(&crate::human_likeness::measures_markdown(&h.measures));
            let judged = h.measures.iter().filter(|m| m.within.is_some()).count();
            let within = h.measures.iter().filter(|m| m.within == Some(true)).count();
            let _ = writeln!(
                s,
                "\n{within} of {judged} judged measures within the adult range."
            );
        }
    }
    s.push_str(&falls_markdown(lines));
    s.push_str("\nDetails: table1.md (with 95 % intervals), table2.md, table3.md, fig2.svg; how the model was built and why results differ: docs/variability.md and docs/reproduction.md in the repository.\n");
    s
}
