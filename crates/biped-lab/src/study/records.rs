//! Walk records (`walks.jsonl`): one JSON line per walk, each carrying its study's identity and a
//! checksum, and the checks that every record read back (on `--resume`, in `merge`) passes.

use super::{Shard, StudySpec, fnv1a64};
use crate::store::RecordError;
use biped_control::human::gait::Gait;
use biped_control::human::walk::FallDirection;
use biped_hybrid::FailureKind;
use biped_model::Subject;
use biped_variability::Version;
use serde::{Deserialize, Serialize};

/// The record of one walk (one JSON line of `walks.jsonl`).
///
/// Besides the walk, each record names its study (`study`, `seed`) and ends with `check`, a
/// checksum (see [`WalkLine::checksum`]); a record read back must pass [`WalkLine::verify`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkLine {
    /// Global index (the walk's place in the study's order).
    pub index: u64,
    /// Version.
    pub version: Version,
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
    /// What kind of failure ended it (snake_case, `biped_hybrid::FailureKind`), from which
    /// `fall` follows; absent from records written before it existed, which still read.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<FailureKind>,
    /// Step durations \[s\].
    pub durations: Vec<f64>,
    /// Step speeds \[m/s\].
    pub speeds: Vec<f64>,
    /// Energy margin of each completed step's start on the mean motion's zero dynamics
    /// (docs/control.md, "Energy margin"): 0 stalls, below 0 falls back (`null` where it could
    /// not be evaluated).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub margins: Vec<Option<f64>>,
    /// Largest |magnitude coefficient| of each attempted step's draw \[rad\] (one more than
    /// the completed steps when the walk fell): the paper's "uncontrolled growth".
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub magnitudes: Vec<f64>,
    /// For a walk that fell: the energy margin at the start of the step that failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fall_margin: Option<f64>,
    /// For a walk that fell after at least one step: the last completed step, against the
    /// periodic gait (how walks fall, docs/reproduction.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub before_fall: Option<StepBeforeFall>,
    /// With a device on one leg ([`StudySpec::prosthesis`]): how the same stream's walk with
    /// the device ended. Absent from the records of studies without one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub device: Option<crate::device::DeviceOutcome>,
    /// The study's identity ([`StudySpec::id`]).
    #[serde(default)]
    pub study: String,
    /// The study's seed.
    #[serde(default)]
    pub seed: u64,
    /// Checksum of the record and its study ([`WalkLine::checksum`]); last on the line.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub check: String,
}

impl WalkLine {
    /// The record's canonical JSON: the line as written (fields in declaration order, no
    /// spaces, numbers in their shortest round-trip form) without its `check` member.
    pub fn canonical_json(&self) -> String {
        let mut bare = self.clone();
        bare.check.clear();
        serde_json::to_string(&bare).expect("a walk record serialises")
    }

    /// The checksum: 16 hex digits of the 64-bit FNV-1a hash of the record's
    /// [`canonical_json`](Self::canonical_json), a newline, and the study's
    /// [`StudySpec::canonical_json`] (seed, steps, versions, subjects, sims, contact checks).
    pub fn checksum(&self, spec: &StudySpec) -> String {
        let record = self.canonical_json();
        let study = spec.canonical_json();
        format!(
            "{:016x}",
            fnv1a64(&[record.as_bytes(), b"\n", study.as_bytes()])
        )
    }

    /// Give the record its study's identity and its checksum.
    pub fn seal(&mut self, spec: &StudySpec) {
        self.study = spec.id();
        self.seed = spec.seed;
        self.check = self.checksum(spec);
    }

    /// Check that the record is a walk of `spec` (and of `shard`), consistent in itself and
    /// unedited; the error says what is wrong, naming the field.
    pub fn verify(&self, spec: &StudySpec, shard: Option<Shard>) -> Result<(), RecordError> {
        if self.study.is_empty() || self.check.is_empty() {
            return Err(RecordError(
                "the record has no `study` or `check` (written by an older biped?): run the study again"
                    .into(),
            ));
        }
        if self.study != spec.id() || self.seed != spec.seed {
            return Err(RecordError(format!(
                "the record belongs to another study (`study` {}, `seed` {}); this one is study {}, seed {}",
                self.study,
                self.seed,
                spec.id(),
                spec.seed
            )));
        }
        let Some((_, version, subject, sim)) = spec.walk(self.index) else {
            return Err(RecordError(format!(
                "`index` {} is outside the study (walks 0 to {})",
                self.index,
                spec.walk_count().saturating_sub(1)
            )));
        };
        if (version, subject, sim) != (self.version, self.subject, self.sim) {
            return Err(RecordError(format!(
                "walk {} is version {version}, subject {}, sim {sim} in this study, but the record says version {}, subject {}, sim {}",
                self.index,
                subject.name(),
                self.version,
                self.subject.name(),
                self.sim
            )));
        }
        if let Some(s) = shard
            && !s.contains(self.index)
        {
            return Err(RecordError(format!(
                "walk {} is not in shard {s}",
                self.index
            )));
        }
        if self.steps_completed > spec.steps {
            return Err(RecordError(format!(
                "`steps_completed` is {}, more than the study's {} steps",
                self.steps_completed, spec.steps
            )));
        }
        for (name, n) in [
            ("durations", self.durations.len()),
            ("speeds", self.speeds.len()),
        ] {
            if n != self.steps_completed {
                return Err(RecordError(format!(
                    "`steps_completed` is {} but `{name}` has {n} entries",
                    self.steps_completed
                )));
            }
        }
        let all_steps = self.steps_completed == spec.steps;
        if self.completed != (all_steps && self.fall.is_none()) {
            return Err(RecordError(format!(
                "`completed` is {} with {} of {} steps and `fall` {}",
                self.completed,
                self.steps_completed,
                spec.steps,
                self.fall.as_deref().unwrap_or("null")
            )));
        }
        match self.fall.as_deref() {
            None | Some("forward" | "backward" | "other") => {}
            Some(other) => {
                return Err(RecordError(format!(
                    "`fall` is `{other}`: allowed forward, backward, other or null"
                )));
            }
        }
        if self.completed == self.fall.is_some() || self.fall.is_some() != self.reason.is_some() {
            return Err(RecordError(
                "`completed`, `fall` and `reason` disagree (a walk either completes, or falls with a direction and a reason)"
                    .into(),
            ));
        }
        if let Some(kind) = self.failure {
            let direction = FallDirection::of(kind).name();
            if self.fall.as_deref() != Some(direction) {
                return Err(RecordError(format!(
                    "`failure` is `{}`, which is a {direction} fall, but `fall` is {}",
                    kind.name(),
                    self.fall.as_deref().unwrap_or("null")
                )));
            }
        }
        if self.before_fall.is_some() != (self.fall.is_some() && self.steps_completed > 0) {
            return Err(RecordError(
                "`before_fall` is given exactly for the walks that fell after at least one step"
                    .into(),
            ));
        }
        let numbers = self
            .durations
            .iter()
            .enumerate()
            .map(|(i, v)| (format!("durations[{i}]"), *v))
            .chain(
                self.speeds
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (format!("speeds[{i}]"), *v)),
            )
            .chain(self.before_fall.iter().flat_map(|b| {
                [
                    ("before_fall.duration_ratio".to_string(), b.duration_ratio),
                    ("before_fall.speed_ratio".to_string(), b.speed_ratio),
                    ("before_fall.s_minus".to_string(), b.s_minus),
                ]
            }));
        for (name, v) in numbers {
            if !v.is_finite() {
                return Err(RecordError(format!("`{name}` is {v}: not a finite number")));
            }
        }
        if self.check != self.checksum(spec) {
            return Err(RecordError(
                "`check` does not match the record: it was edited or corrupted after it was written"
                    .into(),
            ));
        }
        Ok(())
    }
}

/// The step completed just before a fall, relative to the subject's periodic gait.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
        gait: &Gait,
        steps: &[biped_control::human::walk::StepRecord],
        fell: bool,
    ) -> Option<Self> {
        Self::of_periodic((gait.step_period(), gait.speed()), steps, fell)
    }

    /// [`Self::of`] against a periodic step of (period \[s\], speed \[m/s\]).
    pub fn of_periodic(
        (step_period, speed): (f64, f64),
        steps: &[biped_control::human::walk::StepRecord],
        fell: bool,
    ) -> Option<Self> {
        let last = steps.last().filter(|_| fell)?;
        Some(StepBeforeFall {
            duration_ratio: last.duration / step_period,
            speed_ratio: last.speed / speed,
            s_minus: last.s_minus,
        })
    }
}

/// What a results folder records about its study (`study.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyRecord {
    /// The study.
    pub spec: StudySpec,
    /// The part this folder holds (`None`: all of it).
    pub shard: Option<Shard>,
}

impl StudyRecord {
    /// How `other` differs (each field with both values; see [`StudySpec::differences`]).
    pub fn differences(&self, other: &StudyRecord, mine: &str, theirs: &str) -> Vec<String> {
        let mut out = self.spec.differences(&other.spec, mine, theirs);
        if self.shard != other.shard {
            let part = |s: Option<Shard>| s.map_or("the whole study".into(), |s| format!("{s}"));
            out.push(format!(
                "`--shard`: {mine} has {}, {theirs} {}",
                part(self.shard),
                part(other.shard)
            ));
        }
        out
    }
}

impl crate::store::Record for WalkLine {
    type Run = StudySpec;
    fn index(&self) -> u64 {
        self.index
    }
    fn seal(&mut self, spec: &StudySpec) {
        WalkLine::seal(self, spec);
    }
    fn verify(&self, spec: &StudySpec, shard: Option<Shard>) -> Result<(), RecordError> {
        WalkLine::verify(self, spec, shard)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> StudySpec {
        StudySpec {
            versions: vec![Version::V1],
            subjects: vec![Subject::Average],
            sims: 3,
            steps: 20,
            seed: 5,
            contact_checks: true,
            tolerance: biped_control::human::walk::WALK_TOLERANCE,
            preset: biped_variability::Preset::DEFAULT,
            step_duration_multiple: None,
            double_support: false,
            clock: None,
            prosthesis: None,
        }
    }

    /// The typed `failure` of a fall gives its direction (Table I recomputed from the
    /// records); a record without it (written before it existed) still verifies, with the
    /// canonical form it had; a `failure` that contradicts `fall` is refused, naming both.
    #[test]
    fn the_typed_failure_gives_the_fall_and_old_records_still_read() {
        let spec = spec();
        let lines = super::super::run(&spec, 1, None, &Default::default(), &|_| {}).unwrap();
        let fell: Vec<&WalkLine> = lines.iter().filter(|l| !l.completed).collect();
        assert!(!fell.is_empty(), "version 1 falls");
        for line in &fell {
            let kind = line.failure.expect("a fall has its kind");
            let direction = FallDirection::of(kind).name();
            assert_eq!(line.fall.as_deref(), Some(direction));
            assert!(line.verify(&spec, None).is_ok());
            assert!(line.canonical_json().contains("\"failure\":\""));
            // As written before the field existed.
            let mut old = (*line).clone();
            old.failure = None;
            old.seal(&spec);
            assert!(!old.canonical_json().contains("failure"));
            assert_eq!(old.verify(&spec, None), Ok(()));
            let reread: WalkLine = serde_json::from_str(&old.canonical_json()).unwrap();
            assert_eq!(reread.failure, None);
            // A kind of another direction.
            let mut wrong = (*line).clone();
            wrong.failure = Some(if direction == "backward" {
                FailureKind::HipTooLow
            } else {
                FailureKind::FellBackwards
            });
            wrong.seal(&spec);
            let e = wrong.verify(&spec, None).unwrap_err();
            assert!(e.0.contains("`failure`") && e.0.contains("`fall`"), "{e}");
        }
        for line in lines.iter().filter(|l| l.completed) {
            assert_eq!(line.failure, None);
        }
    }
}
