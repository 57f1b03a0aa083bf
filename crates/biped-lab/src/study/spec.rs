//! What a study is: its spec and bounds, its walks in index order (computed, never listed), the
//! shards it splits into, and its identity (the short hash every walk record carries).

use crate::LabError;
pub use crate::hash::fnv1a64;
use crate::limits;
use crate::shard::Shard;
use biped_control::human::walk::WALK_TOLERANCE;
use biped_model::Subject;
use biped_variability::model::Clock;
use biped_variability::walk::{MAX_SIMULATIONS, WalkSettings};
use biped_variability::{Preset, Version};
use serde::{Deserialize, Serialize};

/// Most simulations per version × subject (`biped table1 --sims`): a million is 9 million walks
/// for the full study, far beyond any Monte-Carlo estimate of a fall rate.
pub const MAX_SIMS: usize = 1_000_000;
/// Most steps per walk (`biped table1 --steps`); each step is kept in the walk's record.
pub const MAX_STEPS: usize = 100_000;
const _: () = assert!((MAX_SIMS as u64) <= MAX_SIMULATIONS);

/// What to run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudySpec {
    /// Versions (1, 2, 3), each once.
    pub versions: Vec<Version>,
    /// Subjects, each once.
    pub subjects: Vec<Subject>,
    /// Simulations per version × subject (paper: 10; 1 to [`MAX_SIMS`]).
    pub sims: usize,
    /// Steps per walk (paper: 100; 1 to [`MAX_STEPS`]).
    pub steps: usize,
    /// Study seed.
    pub seed: u64,
    /// Whether stance-foot lift-off, slipping and invalid impacts count as falls (default: yes,
    /// docs/reproduction.md); see [`WalkSettings::contact_checks`].
    #[serde(default = "contact_checks_default")]
    pub contact_checks: bool,
    /// Integration tolerance of the walks (`biped table1 --tolerance`, default
    /// [`WALK_TOLERANCE`], docs/benchmarks.md). Left out of the canonical JSON at its default,
    /// so that the default study keeps its identity.
    #[serde(
        default = "tolerance_default",
        skip_serializing_if = "is_default_tolerance"
    )]
    pub tolerance: f64,
    /// The preset whose gaits, variability models and walk settings the walks use
    /// (`biped table1 --preset`, docs/presets.md; default [`Preset::DEFAULT`], `adult`). Left
    /// out of the canonical JSON at its default, so that the default study keeps its identity;
    /// a study folder of another preset is another study (resume and merge refuse it).
    #[serde(default, skip_serializing_if = "Preset::is_default")]
    pub preset: Preset,
    /// A step-duration limit in multiples of T* that replaces the preset's (a sweep's
    /// `walk.step_duration_multiple`, docs/calibration.md); `None`: the preset's. Left out of
    /// the canonical JSON when `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_duration_multiple: Option<f64>,
    /// Walk the two-domain gaits, with a finite double support (`biped table1
    /// --double-support`, docs/double-support.md): the bundled `fixtures/gaits/double_support/`
    /// with the preset's variability models and walk settings. Left out of the canonical JSON
    /// when off, so that the default study keeps its identity.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub double_support: bool,
    /// What every version's variability model runs its Fourier terms on (`biped table1
    /// --clock`, docs/variability.md "Clock"); `None`: each model's own (phase in the shipped
    /// presets). Left out of the canonical JSON when `None`, so that the default study keeps
    /// its identity; a study of another clock is another study (resume and merge refuse it).
    /// A finite double support runs on the phase only: `Some(Clock::Time)` with it is refused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clock: Option<Clock>,
    /// A device on one leg (`biped table1 --prosthesis`, docs/prosthesis.md): every walk runs
    /// once intact and once with the device on the same stream, its record holds both outcomes
    /// and the results add `prosthesis.json`. Left out of the canonical JSON when `None`; a
    /// study of another device is another study (resume and merge refuse it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prosthesis: Option<crate::device::DeviceOptions>,
}

use biped_variability::preset::STEP_DURATION_MULTIPLE_RANGE;

fn contact_checks_default() -> bool {
    true
}

fn tolerance_default() -> f64 {
    WALK_TOLERANCE
}

fn is_default_tolerance(t: &f64) -> bool {
    *t == WALK_TOLERANCE
}

/// One walk of a study: (index, version, subject, simulation).
pub type Walk = (u64, Version, Subject, usize);

impl StudySpec {
    /// `""` normally; a note when the contact checks are off.
    pub fn contact_note(&self) -> &'static str {
        if self.contact_checks {
            ""
        } else {
            "; contact checks off (lift-off, slipping and invalid impacts are not falls)"
        }
    }

    /// `""` for the default preset and clock; a note naming the preset and the clock
    /// otherwise (tables and report).
    pub fn preset_note(&self) -> String {
        let mut note = String::new();
        if !self.preset.is_default() {
            note = format!("; preset {} (docs/presets.md)", self.preset);
        }
        if let Some(c) = self.clock {
            note += &format!(
                "; variability on the {} clock (docs/variability.md, \"Clock\")",
                crate::variability::clock_name(c)
            );
        }
        note
    }

    /// How each walk of the study is simulated: its contact checks and tolerance, with the
    /// preset's walk settings (a preset without contact checks turns them off; its step limit).
    pub fn walk_settings(&self) -> Result<WalkSettings, LabError> {
        let mut w = self.preset.walk()?.apply(WalkSettings {
            contact_checks: self.contact_checks,
            tolerance: self.tolerance,
            ..WalkSettings::default()
        });
        if let Some(m) = self.step_duration_multiple {
            w.step_duration_multiple = m;
        }
        Ok(w)
    }

    /// The paper's study design: 3 versions × 3 subjects × 10 simulations × 100 steps, with the
    /// default preset ([`Preset::DEFAULT`]; `cargo xtask reproduce-table-1` runs it with
    /// [`Preset::Paper`]).
    pub fn paper(seed: u64) -> Self {
        StudySpec {
            versions: Version::VARIABILITY.to_vec(),
            subjects: Subject::ALL.to_vec(),
            sims: 10,
            steps: 100,
            seed,
            contact_checks: true,
            tolerance: WALK_TOLERANCE,
            preset: Preset::DEFAULT,
            step_duration_multiple: None,
            double_support: false,
            clock: None,
            prosthesis: None,
        }
    }

    /// Check the ranges: versions among 1, 2, 3 and subjects each given once, `sims` in
    /// 1..=[`MAX_SIMS`], `steps` in 1..=[`MAX_STEPS`]. Errors name the `biped table1` flag.
    pub fn validate(&self) -> Result<(), LabError> {
        let versions = list(&self.versions, |v| v.to_string());
        if self.versions.is_empty() {
            return Err(LabError::Usage(
                "`--versions`: at least one of 1, 2, 3".into(),
            ));
        }
        if self.versions.iter().any(|v| v.is_periodic()) {
            return Err(LabError::Usage(format!(
                "`--versions {versions}`: allowed 1, 2, 3"
            )));
        }
        if let Some(v) = first_repeat(&self.versions) {
            return Err(LabError::Usage(format!(
                "`--versions {versions}`: version {v} is given twice (each version once)"
            )));
        }
        let subjects = list(&self.subjects, |s| s.name().to_string());
        if self.subjects.is_empty() {
            return Err(LabError::Usage(
                "`--subjects`: at least one of slow, average, fast".into(),
            ));
        }
        if let Some(s) = first_repeat(&self.subjects) {
            return Err(LabError::Usage(format!(
                "`--subjects {subjects}`: subject {} is given twice (each subject once)",
                s.name()
            )));
        }
        limits::count("sims", self.sims, 1, MAX_SIMS)?;
        limits::count("steps", self.steps, 1, MAX_STEPS)?;
        limits::tolerance("tolerance", self.tolerance)?;
        let (lo, hi) = STEP_DURATION_MULTIPLE_RANGE;
        if let Some(m) = self.step_duration_multiple
            && !(lo..=hi).contains(&m)
        {
            return Err(LabError::Usage(format!(
                "`step_duration_multiple` = {m}: allowed {lo} to {hi}"
            )));
        }
        crate::variability::check_clock_flag(self.clock, self.double_support)?;
        if let Some(d) = &self.prosthesis {
            d.check()?;
        }
        Ok(())
    }

    /// The walks in index order (computed from the index, not listed: any size is free).
    pub fn walks(&self) -> Walks<'_> {
        Walks {
            spec: self,
            shard: None,
        }
    }

    /// Number of walks: versions × subjects × sims.
    pub fn walk_count(&self) -> u64 {
        (self.versions.len() as u64)
            .saturating_mul(self.subjects.len() as u64)
            .saturating_mul(self.sims as u64)
    }

    /// Walk `index` (`None` outside the study): index = (version position × subjects +
    /// subject position) × sims + sim.
    pub fn walk(&self, index: u64) -> Option<Walk> {
        if index >= self.walk_count() {
            return None;
        }
        let sims = self.sims as u64;
        let cell = index / sims;
        let subjects = self.subjects.len() as u64;
        Some((
            index,
            self.versions[(cell / subjects) as usize],
            self.subjects[(cell % subjects) as usize],
            (index % sims) as usize,
        ))
    }

    /// The study's canonical JSON (its fields in declaration order, no spaces): what its
    /// identity and the checksums of its records are computed from.
    pub fn canonical_json(&self) -> String {
        serde_json::to_string(self).expect("a study spec serialises")
    }

    /// The study's identity: 16 hex digits of the 64-bit FNV-1a hash of
    /// [`canonical_json`](Self::canonical_json). Every walk record carries it (`study`), so a
    /// record cannot be adopted by another study (another seed, steps, versions, …).
    pub fn id(&self) -> String {
        format!("{:016x}", fnv1a64(&[self.canonical_json().as_bytes()]))
    }

    /// How `other` differs from this study, one entry per field, with the flag and both values:
    /// "`--seed`: {mine} has 11, {theirs} 12".
    pub fn differences(&self, other: &StudySpec, mine: &str, theirs: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut field = |flag: &str, a: String, b: String| {
            if a != b {
                out.push(format!("`{flag}`: {mine} has {a}, {theirs} {b}"));
            }
        };
        let versions = |s: &StudySpec| list(&s.versions, |v| v.to_string());
        let subjects = |s: &StudySpec| list(&s.subjects, |x| x.name().to_string());
        field("--versions", versions(self), versions(other));
        field("--subjects", subjects(self), subjects(other));
        field("--sims", self.sims.to_string(), other.sims.to_string());
        field("--steps", self.steps.to_string(), other.steps.to_string());
        field("--seed", self.seed.to_string(), other.seed.to_string());
        let checks = |s: &StudySpec| {
            if s.contact_checks {
                "contact checks on".to_string()
            } else {
                "contact checks off".to_string()
            }
        };
        field("--no-contact-checks", checks(self), checks(other));
        field(
            "--preset",
            self.preset.name().to_string(),
            other.preset.name().to_string(),
        );
        let limit = |s: &StudySpec| {
            s.step_duration_multiple
                .map_or("the preset's step limit".to_string(), |m| format!("{m} T*"))
        };
        field("step_duration_multiple", limit(self), limit(other));
        let model = |s: &StudySpec| {
            if s.double_support {
                "double support".to_string()
            } else {
                "instantaneous double support".to_string()
            }
        };
        field("--double-support", model(self), model(other));
        let clock = |s: &StudySpec| {
            s.clock.map_or("each model's own clock".to_string(), |c| {
                crate::variability::clock_name(c).to_string()
            })
        };
        field("--clock", clock(self), clock(other));
        let device = |s: &StudySpec| {
            s.prosthesis
                .as_ref()
                .map_or("no prosthesis".to_string(), |d| d.describe())
        };
        field("--prosthesis", device(self), device(other));
        out
    }
}

fn list<T>(items: &[T], name: impl Fn(&T) -> String) -> String {
    items.iter().map(name).collect::<Vec<_>>().join(",")
}

fn first_repeat<T: PartialEq + Copy>(items: &[T]) -> Option<T> {
    items
        .iter()
        .enumerate()
        .find(|(i, x)| items[..*i].contains(x))
        .map(|(_, x)| *x)
}

/// The walks of a study (or of one shard of it) in index order, computed from their place:
/// nothing is allocated whatever the study's size.
#[derive(Clone, Copy, Debug)]
pub struct Walks<'a> {
    spec: &'a StudySpec,
    shard: Option<Shard>,
}

impl<'a> Walks<'a> {
    /// Only the walks of `shard` (all when `None`).
    pub fn in_shard(self, shard: Option<Shard>) -> Self {
        Walks { shard, ..self }
    }

    /// How many walks.
    pub fn len(&self) -> u64 {
        let total = self.spec.walk_count();
        match self.shard {
            None => total,
            Some(s) => s.len_of(total),
        }
    }

    /// Whether there are none (a shard of a study smaller than its number of parts).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `k`-th walk (0-based) of this list.
    pub fn get(&self, k: u64) -> Option<Walk> {
        if k >= self.len() {
            return None;
        }
        let index = match self.shard {
            None => k,
            Some(s) => (s.part as u64 - 1) + k * s.count as u64,
        };
        self.spec.walk(index)
    }

    /// Iterate over the walks.
    pub fn iter(&self) -> WalksIter<'a> {
        WalksIter {
            walks: *self,
            next: 0,
        }
    }
}

impl<'a> IntoIterator for Walks<'a> {
    type Item = Walk;
    type IntoIter = WalksIter<'a>;
    fn into_iter(self) -> WalksIter<'a> {
        self.iter()
    }
}

/// Iterator over [`Walks`].
#[derive(Clone, Debug)]
pub struct WalksIter<'a> {
    walks: Walks<'a>,
    next: u64,
}

impl Iterator for WalksIter<'_> {
    type Item = Walk;
    fn next(&mut self) -> Option<Walk> {
        let w = self.walks.get(self.next)?;
        self.next += 1;
        Some(w)
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.walks.len().saturating_sub(self.next);
        let n = usize::try_from(left).unwrap_or(usize::MAX);
        (n, usize::try_from(left).ok())
    }
}
