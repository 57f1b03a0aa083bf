//! Running the walks of a study in parallel, and appending their records as they finish.

use super::{Shard, StepBeforeFall, StudySpec, Walk, WalkLine};
use crate::LabError;
use crate::device::DeviceOutcome;
use crate::figure::{WalkCycles, walk_cycles};
use crate::limits;
use biped_control::human::gait::Gait;
use biped_control::human::two_domain::TwoDomainGait;
use biped_control::human::walk::WalkOutcome;
use biped_model::Subject;
use biped_variability::two_domain::{TwoDomainWalkSpec, walk_two_domain};
use biped_variability::walk::{WalkSpec, study_stream, walk as run_walk};
use biped_variability::{VariabilityModel, Version};
use rayon::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// How many worker threads run `walks` walks when `threads` are asked for (0: all cores, or
/// `RAYON_NUM_THREADS`): never more than the walks (at least 1), nor [`limits::MAX_THREADS`].
pub fn worker_threads(threads: usize, walks: u64) -> usize {
    let asked = if threads > 0 {
        threads
    } else {
        std::env::var("RAYON_NUM_THREADS")
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
            .filter(|&n| n > 0)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    };
    let walks = usize::try_from(walks.max(1)).unwrap_or(usize::MAX);
    asked.min(walks).min(limits::MAX_THREADS)
}

/// Run the walks of `spec` that are in `shard` (all when `None`) and not in `done`, on
/// `threads` threads (0: all cores; at most [`limits::MAX_THREADS`]), calling `on_line` as each
/// walk finishes (from worker threads; in no particular order). Returns the new lines in index
/// order.
pub fn run(
    spec: &StudySpec,
    threads: usize,
    shard: Option<Shard>,
    done: &BTreeSet<u64>,
    on_line: &(dyn Fn(&WalkLine) + Sync),
) -> Result<Vec<WalkLine>, LabError> {
    run_until(spec, threads, shard, done, &AtomicBool::new(false), on_line)
}

/// What a study's walks walk: a gait per subject and a variability model per version.
#[derive(Clone, Debug)]
pub struct StudyInputs {
    /// The gait of each subject.
    pub gaits: Vec<(Subject, Gait)>,
    /// The variability model of each version.
    pub models: Vec<(Version, VariabilityModel)>,
    /// The two-domain gait of each subject, for a study with a finite double support
    /// ([`StudySpec::double_support`]; empty otherwise).
    pub two_domain: Vec<(Subject, TwoDomainGait)>,
}

impl StudyInputs {
    /// The gaits and models of `spec`'s subjects and versions in `spec`'s preset (compiled
    /// into the program; the default preset's are the shipped `fixtures/gaits/` and
    /// `fixtures/variability/`).
    pub fn bundled(spec: &StudySpec) -> Result<Self, LabError> {
        let mut gaits = Vec::new();
        for &s in &spec.subjects {
            gaits.push((s, spec.preset.gait(s)?));
        }
        // Walks with a finite double support take the two-domain multipliers of the
        // magnitudes (`fixtures/variability/double_support.toml`).
        let mut models = Vec::new();
        for &v in &spec.versions {
            let model = if spec.double_support {
                spec.preset.two_domain_model(v)?
            } else {
                spec.preset.model(v)?
            };
            // `--clock` overrides every version's clock (`StudySpec::clock`).
            let model = crate::variability::with_clock(model, spec.clock, spec.double_support)?;
            models.push((v, model));
        }
        let mut two_domain = Vec::new();
        if spec.double_support {
            for &s in &spec.subjects {
                two_domain.push((s, crate::two_domain::bundled_gait(s)?));
            }
        }
        Ok(StudyInputs {
            gaits,
            models,
            two_domain,
        })
    }
}

/// [`run`], except that no walk starts once `stop` is set (the walks under way finish); the
/// lines of the walks that ran, in index order.
pub fn run_until(
    spec: &StudySpec,
    threads: usize,
    shard: Option<Shard>,
    done: &BTreeSet<u64>,
    stop: &AtomicBool,
    on_line: &(dyn Fn(&WalkLine) + Sync),
) -> Result<Vec<WalkLine>, LabError> {
    spec.validate()?;
    run_with(
        spec,
        &StudyInputs::bundled(spec)?,
        threads,
        shard,
        done,
        stop,
        on_line,
    )
}

/// Every walk of `spec` on `inputs`, uninterrupted and unobserved (a sweep's point, the preset
/// comparison): [`run_with`] without a shard, finished walks, stop flag or callback.
pub fn run_all(
    spec: &StudySpec,
    inputs: &StudyInputs,
    threads: usize,
) -> Result<Vec<WalkLine>, LabError> {
    let lines = run_with(
        spec,
        inputs,
        threads,
        None,
        &BTreeSet::new(),
        &AtomicBool::new(false),
        &|_| {},
    )?;
    // Stopped by a signal: the walks are not all there, so nothing is made of them.
    crate::store::signals::check(|| "the walks of this run are not kept".into())?;
    Ok(lines)
}

/// [`run_until`] with the gaits and models given (a sweep's point), not the bundled ones.
/// Every subject and version of `spec` must be in `inputs`.
pub fn run_with(
    spec: &StudySpec,
    inputs: &StudyInputs,
    threads: usize,
    shard: Option<Shard>,
    done: &BTreeSet<u64>,
    stop: &AtomicBool,
    on_line: &(dyn Fn(&WalkLine) + Sync),
) -> Result<Vec<WalkLine>, LabError> {
    let walks = run_recorded(spec, inputs, threads, shard, done, stop, on_line, &|_| {
        false
    })?;
    Ok(walks.lines)
}

/// The walks a study ran: their lines and, for those that recorded, what Fig. 2 reads of them.
#[derive(Clone, Debug, Default)]
pub struct StudyWalks {
    /// The lines of the walks that ran, in index order.
    pub lines: Vec<WalkLine>,
    /// The stride cycles of the walks `record` chose, by walk index (empty when none did).
    pub cycles: BTreeMap<u64, WalkCycles>,
}

/// The walks of a study's Fig. 2 ([`crate::figure`]): version 3 of the average subject.
pub fn is_fig2_walk(walk: &Walk) -> bool {
    walk.1 == Version::V3 && walk.2 == Subject::Average
}

/// [`run_with`], also keeping the stride cycles of the walks for which `record` is true
/// (opt-in: a walk that does not record keeps nothing beyond its line), so that the figure of
/// the study reads them instead of walking them again.
pub fn run_recorded(
    spec: &StudySpec,
    inputs: &StudyInputs,
    threads: usize,
    shard: Option<Shard>,
    done: &BTreeSet<u64>,
    stop: &AtomicBool,
    on_line: &(dyn Fn(&WalkLine) + Sync),
    record: &(dyn Fn(&Walk) -> bool + Sync),
) -> Result<StudyWalks, LabError> {
    spec.validate()?;
    limits::count("threads", threads, 0, limits::MAX_THREADS)?;
    if let Some(s) = shard {
        s.validate()?;
    }
    let (gaits, models) = (&inputs.gaits, &inputs.models);
    if spec.double_support {
        for (_, model) in models {
            biped_variability::two_domain::check_clock(model)?;
        }
    }
    if let Some(s) = spec
        .subjects
        .iter()
        .find(|s| !gaits.iter().any(|(x, _)| x == *s))
    {
        return Err(LabError::Usage(format!(
            "no gait given for subject {}",
            s.name()
        )));
    }
    if let Some(v) = spec
        .versions
        .iter()
        .find(|v| !models.iter().any(|(x, _)| x == *v))
    {
        return Err(LabError::Usage(format!(
            "no variability model given for version {v}"
        )));
    }
    let walks = spec.walks().in_shard(shard);
    let already = done
        .iter()
        .filter(|&&i| i < spec.walk_count() && shard.is_none_or(|s| s.contains(i)))
        .count() as u64;
    let to_run = walks.len().saturating_sub(already);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(worker_threads(threads, to_run))
        .build()
        .map_err(|e| LabError::Failed(format!("thread pool: {e}")))?;
    let count = usize::try_from(walks.len()).map_err(|_| {
        LabError::Usage("the study has more walks than this machine can count".into())
    })?;
    let settings = spec.walk_settings()?;
    // With a device: the controller loaded once, each walk run again with it on its stream.
    let device = spec
        .prosthesis
        .as_ref()
        .map(|d| d.resolve().map(|r| (d, r)))
        .transpose()?;
    let ran = pool.install(|| {
        (0..count)
            .into_par_iter()
            .filter_map(|k| {
                let walk = walks.get(k as u64)?;
                let (index, version, subject, sim) = walk;
                if done.contains(&index)
                    || stop.load(Ordering::SeqCst)
                    || crate::store::signals::requested().is_some()
                {
                    return None;
                }
                let f = &gaits.iter().find(|(s, _)| *s == subject)?.1;
                let m = &models.iter().find(|(v, _)| *v == version)?.1;
                let stream = study_stream(subject, sim as u64);
                // With a finite double support: no stride cycles (Fig. 2 is of the
                // single-support model), and the periodic step of the two-domain gait.
                let mut outcome = None;
                let (mut w, cycles, periodic) = if spec.double_support {
                    let g = &inputs.two_domain.iter().find(|(s, _)| *s == subject)?.1;
                    let request = TwoDomainWalkSpec::new(g, Some(m), spec.steps)
                        .stream(spec.seed, stream)
                        .settings(settings);
                    if let Some((options, (controller, execution, limits))) = &device {
                        let d = options.device(controller, *execution, *limits);
                        outcome = Some(DeviceOutcome::of(biped_prosthesis::walk_two_domain(
                            &request, &d,
                        )));
                    }
                    let w = walk_two_domain(&request);
                    let step = g.step_period;
                    (w, None, (step, g.speed))
                } else {
                    let recording = record(&walk);
                    let mut request = WalkSpec::new(f, Some(m), spec.steps)
                        .stream(spec.seed, stream)
                        .settings(settings);
                    if let Some((options, (controller, execution, limits))) = &device {
                        let d = options.device(controller, *execution, *limits);
                        outcome = Some(DeviceOutcome::of(biped_prosthesis::walk(&request, &d)));
                    }
                    request.record_trajectories = recording;
                    let w = run_walk(&request);
                    let cycles =
                        recording.then(|| walk_cycles(f, &w.record.steps, &w.trajectories));
                    (w, cycles, (f.step_period(), f.speed()))
                };
                w.trajectories = Vec::new();
                let (fall, reason, failure, fall_margin) = match &w.record.outcome {
                    WalkOutcome::Completed => (None, None, None, None),
                    WalkOutcome::Fell {
                        direction,
                        failure,
                        reason,
                        energy_margin,
                        ..
                    } => (
                        Some(direction.name().to_string()),
                        Some(reason.clone()),
                        Some(*failure),
                        Some(*energy_margin).filter(|m| m.is_finite()),
                    ),
                };
                let before_fall =
                    StepBeforeFall::of_periodic(periodic, &w.record.steps, fall.is_some());
                let mut line = WalkLine {
                    index,
                    version,
                    subject,
                    sim,
                    steps_completed: w.record.steps.len(),
                    completed: fall.is_none(),
                    fall,
                    reason,
                    failure,
                    durations: w.record.steps.iter().map(|s| s.duration).collect(),
                    speeds: w.record.steps.iter().map(|s| s.speed).collect(),
                    margins: w
                        .record
                        .steps
                        .iter()
                        .map(|s| Some(s.energy_margin).filter(|m| m.is_finite()))
                        .collect(),
                    magnitudes: w.draws.iter().map(|d| d.max_magnitude()).collect(),
                    fall_margin,
                    before_fall,
                    device: outcome,
                    study: String::new(),
                    seed: 0,
                    check: String::new(),
                };
                line.seal(spec);
                on_line(&line);
                Some((line, cycles))
            })
            .collect::<Vec<_>>()
    });
    let mut out = StudyWalks::default();
    for (line, cycles) in ran {
        if let Some(c) = cycles {
            out.cycles.insert(line.index, c);
        }
        out.lines.push(line);
    }
    Ok(out)
}

/// What [`run_appending`] did.
#[derive(Debug)]
pub struct Appended {
    /// The lines of the walks that ran, in index order (also the one whose record could not be
    /// written, if a write failed).
    pub lines: Vec<WalkLine>,
    /// The stride cycles of the walks that recorded ([`StudyWalks::cycles`]).
    pub cycles: BTreeMap<u64, WalkCycles>,
    /// Records written to the sink, each a whole line.
    pub written: u64,
    /// The first write that failed: no walk started after it and nothing more was written.
    pub failed: Option<std::io::Error>,
}

/// [`run`], appending each record to `sink` as its walk finishes (one JSON line, then a flush).
/// At the first write that fails, no further walk starts and nothing more is written (so the
/// sink holds whole records, at most followed by one cut short), and the error is returned in
/// [`Appended::failed`]. `progress` is called for each record written. The walks for which
/// `record` is true keep their stride cycles ([`run_recorded`]).
pub fn run_appending(
    spec: &StudySpec,
    threads: usize,
    shard: Option<Shard>,
    done: &BTreeSet<u64>,
    sink: &mut (dyn std::io::Write + Send),
    progress: &(dyn Fn() + Sync),
    record: &(dyn Fn(&Walk) -> bool + Sync),
) -> Result<Appended, LabError> {
    spec.validate()?;
    let inputs = StudyInputs::bundled(spec)?;
    let stop = AtomicBool::new(false);
    let written = AtomicU64::new(0);
    let sink = Mutex::new((sink, None::<std::io::Error>));
    let on_line = |line: &WalkLine| {
        let mut text = serde_json::to_string(line).expect("walk line serialises");
        text.push('\n');
        let mut guard = sink.lock().unwrap_or_else(|p| p.into_inner());
        let (w, failed) = &mut *guard;
        if failed.is_some() {
            return;
        }
        match w.write_all(text.as_bytes()).and_then(|()| w.flush()) {
            Ok(()) => {
                written.fetch_add(1, Ordering::SeqCst);
                drop(guard);
                progress();
            }
            Err(e) => {
                *failed = Some(e);
                stop.store(true, Ordering::SeqCst);
            }
        }
    };
    let walks = run_recorded(spec, &inputs, threads, shard, done, &stop, &on_line, record)?;
    let failed = sink.into_inner().unwrap_or_else(|p| p.into_inner()).1;
    Ok(Appended {
        lines: walks.lines,
        cycles: walks.cycles,
        written: written.into_inner(),
        failed,
    })
}
