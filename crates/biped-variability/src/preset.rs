//! Named presets (docs/presets.md): a named set of fixtures, one gait file per subject and one
//! variability model per version, with the settings of its walks and where it came from.
//!
//! Two presets ship, each described by a file of `fixtures/presets/` (compiled into the crate,
//! so that a program needs no files at run time):
//!
//! * [`Preset::Adult`] (`adult.toml`, the default): the settings the adult-data calibration
//!   objective chose, whose files are the shipped `fixtures/gaits/` and `fixtures/variability/`;
//! * [`Preset::Paper`] (`paper.toml`): the settings the paper objective chose, with its own
//!   files under `fixtures/presets/paper/`.
//!
//! A preset's file names its gait and variability files by their path relative to `fixtures/`;
//! only the files compiled into the crate ([`EMBEDDED_FILES`]) can be named. Every field is
//! checked, and an error names the field and what is allowed.
//!
//! The preset lives here, not in `biped-control`, because it combines the gaits of that crate
//! with the variability models of this one (docs/architecture.md).

use crate::model::{ModelError, VariabilityModel};
use crate::version::Version;
use crate::walk::WalkSettings;
use biped_control::human::fixture::{FixtureError, GaitFixture, bundled_json};
use biped_control::human::gait::Gait;
use biped_model::Subject;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A named preset of fixtures and walk settings. Written by its name (`paper`, `adult`) in files
/// and on the command line.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// The settings chosen by the paper objective (`fixtures/presets/paper.toml`): what
    /// `cargo xtask reproduce-table-1` runs.
    Paper,
    /// The settings chosen on adult human data (`fixtures/presets/adult.toml`): the shipped
    /// fixtures, and the default everywhere else.
    #[default]
    Adult,
}

/// The allowed preset names, in words (as errors print them).
pub const PRESET_NAMES: &str = "paper, adult";

/// Smallest and largest step-duration limit, in multiples of T*, of a preset and of a study
/// (inclusive): below 1.2 a slightly slow step of human-like variability would already fail, and
/// a limit beyond 20 T* (about 10 s) no longer tells a stalled walker from a slow step.
pub const STEP_DURATION_MULTIPLE_RANGE: (f64, f64) = (1.2, 20.0);

/// Why a preset or one of its files cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// A name that is not a preset.
    #[error("unknown preset `{name}`: allowed {PRESET_NAMES}")]
    Unknown {
        /// What was given.
        name: String,
    },
    /// The preset's file could not be parsed (TOML syntax, a missing or unknown field).
    #[error("preset file `{path}`: {reason}")]
    File {
        /// The file, relative to `fixtures/`.
        path: String,
        /// Why.
        reason: String,
    },
    /// A field of the preset's file holds a value that is not allowed.
    #[error("preset file `{path}`: field `{field}` = {value}: allowed {allowed}")]
    Field {
        /// The file, relative to `fixtures/`.
        path: String,
        /// Dotted path of the field (`walk.step_duration_multiple`).
        field: String,
        /// Its value, as written.
        value: String,
        /// What is allowed, in words.
        allowed: String,
    },
    /// A gait file of the preset cannot be used.
    #[error("preset `{preset}`: {source}")]
    Gait {
        /// The preset.
        preset: &'static str,
        /// Why.
        source: FixtureError,
    },
    /// A variability model of the preset cannot be used.
    #[error("preset `{preset}`: {source}")]
    Model {
        /// The preset.
        preset: &'static str,
        /// Why.
        source: ModelError,
    },
}

/// What a preset's file holds (`fixtures/presets/<name>.toml`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetFile {
    /// The preset's name (`paper`, `adult`): the file's own name.
    pub name: String,
    /// What the preset is, in one line.
    pub summary: String,
    /// Where its settings came from.
    pub provenance: Provenance,
    /// The gait file of each subject.
    pub gaits: PresetGaits,
    /// The variability model of each version.
    pub variability: PresetVariability,
    /// How its walks are simulated.
    pub walk: PresetWalk,
    /// Its Table I at one seed, as documented (a test reproduces it).
    pub documented: DocumentedTable1,
}

/// A preset's Table I at one seed (`biped table1 --preset NAME --seed S --sims N`): walks that
/// completed 100 steps per subject (slow, average, fast) for each version. Recorded so that a
/// test can check that the preset's files still give it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DocumentedTable1 {
    /// Study seed.
    pub seed: u64,
    /// Walks per version and subject.
    pub sims: usize,
    /// Steps per walk.
    pub steps: usize,
    /// Version 1's completed walks: slow, average, fast.
    pub version1: [usize; 3],
    /// Version 2's.
    pub version2: [usize; 3],
    /// Version 3's.
    pub version3: [usize; 3],
}

/// Where a preset's settings came from: the objective and the sweep whose ranking chose them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// The objective that ranked the sweep: `adult` (`fixtures/calibration_objective.toml`) or
    /// `paper` (`fixtures/paper_objective.toml`).
    pub objective: String,
    /// The sweep configuration whose ranking chose the settings, relative to the workspace
    /// (`docs/sweeps/robust.toml`).
    pub sweep: String,
    /// The chosen point's index in that sweep (its `index` column in the sweep's CSV).
    pub point: u64,
    /// What fixed each setting, in words.
    pub notes: String,
    /// The chosen point's sweep settings (`biped sweep`'s setting names, docs/calibration.md)
    /// over the adult preset's: a sweep with this preset starts every point from them
    /// (`preset` in a sweep config). Empty for the adult preset, the baseline.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub settings: std::collections::BTreeMap<String, f64>,
}

/// The allowed values of [`Provenance::objective`] with their files, relative to the
/// workspace.
pub const OBJECTIVES: [(&str, &str); 2] = [
    ("adult", "fixtures/calibration_objective.toml"),
    ("paper", "fixtures/paper_objective.toml"),
];

impl Provenance {
    /// The objective's file, relative to the workspace (`None` for an objective not among
    /// [`OBJECTIVES`], which a checked file never holds).
    pub fn objective_file(&self) -> Option<&'static str> {
        OBJECTIVES
            .iter()
            .find(|(name, _)| *name == self.objective)
            .map(|(_, file)| *file)
    }
}

/// The gait file of each subject, relative to `fixtures/`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetGaits {
    /// The slow subject's.
    pub slow: String,
    /// The average subject's.
    pub average: String,
    /// The fast subject's.
    pub fast: String,
}

impl PresetGaits {
    /// The file of `subject`.
    pub fn of(&self, subject: Subject) -> &str {
        match subject {
            Subject::Slow => &self.slow,
            Subject::Average => &self.average,
            Subject::Fast => &self.fast,
        }
    }
}

/// The variability model of each version, relative to `fixtures/`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetVariability {
    /// Version 1's.
    pub version1: String,
    /// Version 2's.
    pub version2: String,
    /// Version 3's.
    pub version3: String,
}

impl PresetVariability {
    /// The file of `version` (`None` for the periodic gait, which has no model).
    pub fn of(&self, version: Version) -> Option<&str> {
        match version {
            Version::Periodic => None,
            Version::V1 => Some(&self.version1),
            Version::V2 => Some(&self.version2),
            Version::V3 => Some(&self.version3),
        }
    }
}

/// How a preset's walks are simulated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetWalk {
    /// Whether stance-foot lift-off, slipping and invalid impacts count as falls
    /// ([`WalkSettings::contact_checks`]; false acts as `--no-contact-checks`).
    pub contact_checks: bool,
    /// A step longer than this multiple of T* is a failure
    /// ([`WalkSettings::step_duration_multiple`]; in [`STEP_DURATION_MULTIPLE_RANGE`]).
    pub step_duration_multiple: f64,
}

impl PresetWalk {
    /// `settings` with this preset's walk settings: contact checks on only when both have
    /// them on (a preset without them acts as `--no-contact-checks`), and its step limit.
    pub fn apply(&self, settings: WalkSettings) -> WalkSettings {
        WalkSettings {
            contact_checks: settings.contact_checks && self.contact_checks,
            step_duration_multiple: self.step_duration_multiple,
            ..settings
        }
    }
}

/// The data files a preset may name (relative to `fixtures/`), each compiled into the crate:
/// the shipped gaits (through `biped-control`) and variability models, and the paper preset's
/// own.
pub const EMBEDDED_FILES: [&str; 12] = [
    "gaits/slow.json",
    "gaits/average.json",
    "gaits/fast.json",
    "variability/version1.toml",
    "variability/version2.toml",
    "variability/version3.toml",
    "presets/paper/gaits/slow.json",
    "presets/paper/gaits/average.json",
    "presets/paper/gaits/fast.json",
    "presets/paper/variability/version1.toml",
    "presets/paper/variability/version2.toml",
    "presets/paper/variability/version3.toml",
];

/// The compiled-in text of the data file at `path` (relative to `fixtures/`, one of
/// [`EMBEDDED_FILES`]); `None` for any other path.
pub fn embedded_file(path: &str) -> Option<&'static str> {
    Some(match path {
        "gaits/slow.json" => bundled_json(Subject::Slow),
        "gaits/average.json" => bundled_json(Subject::Average),
        "gaits/fast.json" => bundled_json(Subject::Fast),
        "variability/version1.toml" => include_str!("../data/variability/version1.toml"),
        "variability/version2.toml" => include_str!("../data/variability/version2.toml"),
        "variability/version3.toml" => include_str!("../data/variability/version3.toml"),
        "presets/paper/gaits/slow.json" => include_str!("../data/presets/paper/gaits/slow.json"),
        "presets/paper/gaits/average.json" => {
            include_str!("../data/presets/paper/gaits/average.json")
        }
        "presets/paper/gaits/fast.json" => include_str!("../data/presets/paper/gaits/fast.json"),
        "presets/paper/variability/version1.toml" => {
            include_str!("../data/presets/paper/variability/version1.toml")
        }
        "presets/paper/variability/version2.toml" => {
            include_str!("../data/presets/paper/variability/version2.toml")
        }
        "presets/paper/variability/version3.toml" => {
            include_str!("../data/presets/paper/variability/version3.toml")
        }
        _ => return None,
    })
}

impl Preset {
    /// Every preset, in the order errors list them.
    pub const ALL: [Preset; 2] = [Preset::Paper, Preset::Adult];

    /// The preset of every command but `cargo xtask reproduce-table-1` (which runs
    /// [`Preset::Paper`]).
    pub const DEFAULT: Preset = Preset::Adult;

    /// Its name: `paper`, `adult`.
    pub const fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Adult => "adult",
        }
    }

    /// Whether this is [`Preset::DEFAULT`] (left out of a study's identity, so that the
    /// default study keeps its identity).
    pub fn is_default(&self) -> bool {
        *self == Preset::DEFAULT
    }

    /// Its file, relative to `fixtures/` (`presets/adult.toml`).
    pub fn path(self) -> String {
        format!("presets/{}.toml", self.name())
    }

    /// The text of its file, compiled into the crate.
    pub fn file_text(self) -> &'static str {
        match self {
            Preset::Paper => include_str!("../data/presets/paper.toml"),
            Preset::Adult => include_str!("../data/presets/adult.toml"),
        }
    }

    /// Its file, parsed and every field checked ([`PresetFile::from_toml`]).
    pub fn file(self) -> Result<PresetFile, PresetError> {
        PresetFile::from_toml(self.file_text(), &self.path(), self)
    }

    /// Where its settings came from.
    pub fn provenance(self) -> Result<Provenance, PresetError> {
        Ok(self.file()?.provenance)
    }

    /// Its walk settings.
    pub fn walk(self) -> Result<PresetWalk, PresetError> {
        Ok(self.file()?.walk)
    }

    /// The default [`WalkSettings`] with this preset's walk settings ([`PresetWalk::apply`]).
    pub fn walk_settings(self) -> Result<WalkSettings, PresetError> {
        Ok(self.walk()?.apply(WalkSettings::default()))
    }

    /// The gait file of `subject`, every field checked.
    pub fn gait_fixture(self, subject: Subject) -> Result<GaitFixture, PresetError> {
        let file = self.file()?;
        let path = file.gaits.of(subject);
        let text = embedded_file(path).ok_or_else(|| unembedded(self, "gaits", subject.name()))?;
        GaitFixture::from_json(text, &format!("fixtures/{path}"), subject).map_err(|source| {
            PresetError::Gait {
                preset: self.name(),
                source,
            }
        })
    }

    /// The gait of `subject`, read once into a [`Gait`].
    pub fn gait(self, subject: Subject) -> Result<Gait, PresetError> {
        self.gait_fixture(subject)?
            .gait()
            .map_err(|source| PresetError::Gait {
                preset: self.name(),
                source,
            })
    }

    /// The variability model of `version` for walks with a finite double support: [`Self::model`]
    /// with the two-domain multipliers of `fixtures/variability/double_support.toml`
    /// ([`crate::two_domain_magnitudes`]).
    pub fn two_domain_model(self, version: Version) -> Result<VariabilityModel, PresetError> {
        let model = self.model(version)?;
        let scales =
            crate::two_domain_magnitudes::TwoDomainMagnitudes::bundled().map_err(|source| {
                PresetError::Model {
                    preset: self.name(),
                    source,
                }
            })?;
        crate::two_domain::check_clock(&model).map_err(|source| PresetError::Model {
            preset: self.name(),
            source,
        })?;
        Ok(scales.apply(&model))
    }

    /// The variability model of `version` (1, 2, 3; the periodic gait has none and is an
    /// error naming the allowed versions).
    pub fn model(self, version: Version) -> Result<VariabilityModel, PresetError> {
        let file = self.file()?;
        let model_error = |source| PresetError::Model {
            preset: self.name(),
            source,
        };
        let Some(path) = file.variability.of(version) else {
            return Err(model_error(ModelError::OutOfRange {
                field: "version".into(),
                value: 0.0,
                allowed: "1, 2 or 3",
            }));
        };
        let text = embedded_file(path)
            .ok_or_else(|| unembedded(self, "variability", &format!("version{version}")))?;
        let model =
            VariabilityModel::from_toml(text, &format!("fixtures/{path}")).map_err(model_error)?;
        if model.version != version {
            return Err(PresetError::Field {
                path: self.path(),
                field: format!("variability.version{version}"),
                value: format!("\"{path}\" (a model of version {})", model.version),
                allowed: format!("a model of version {version}"),
            });
        }
        Ok(model)
    }
}

/// The error of a file that is not compiled in (a checked preset file never names one).
fn unembedded(preset: Preset, table: &str, key: &str) -> PresetError {
    PresetError::Field {
        path: preset.path(),
        field: format!("{table}.{key}"),
        value: "a file that is not embedded".into(),
        allowed: EMBEDDED_FILES.join(", "),
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Preset {
    type Err = PresetError;

    /// `paper` or `adult`; anything else is [`PresetError::Unknown`], naming the allowed
    /// values.
    fn from_str(text: &str) -> Result<Self, PresetError> {
        Preset::ALL
            .into_iter()
            .find(|p| p.name() == text)
            .ok_or_else(|| PresetError::Unknown {
                name: text.to_string(),
            })
    }
}

impl PresetFile {
    /// Parse the file of `preset` from TOML `text` read from `path` (named in errors) and check
    /// every field ([`PresetFile::validate`]).
    pub fn from_toml(text: &str, path: &str, preset: Preset) -> Result<Self, PresetError> {
        let file: PresetFile = toml::from_str(text).map_err(|e| PresetError::File {
            path: path.to_string(),
            reason: e.to_string(),
        })?;
        file.validate(path, preset)?;
        Ok(file)
    }

    /// Check every field: the name is `preset`'s, the summary one non-empty line, the
    /// objective one of [`OBJECTIVES`], the sweep a `.toml` path, every data file one of
    /// [`EMBEDDED_FILES`] of its kind, the step limit in [`STEP_DURATION_MULTIPLE_RANGE`].
    pub fn validate(&self, path: &str, preset: Preset) -> Result<(), PresetError> {
        let field = |name: &str, value: &str, allowed: String| PresetError::Field {
            path: path.to_string(),
            field: name.to_string(),
            value: format!("{value:?}"),
            allowed,
        };
        if self.name != preset.name() {
            return Err(field(
                "name",
                &self.name,
                format!("\"{}\" (the file of the {preset} preset)", preset.name()),
            ));
        }
        if self.summary.trim().is_empty() || self.summary.contains('\n') {
            return Err(field("summary", &self.summary, "one non-empty line".into()));
        }
        let p = &self.provenance;
        if p.objective_file().is_none() {
            let allowed = OBJECTIVES
                .iter()
                .map(|(name, file)| format!("\"{name}\" ({file})"))
                .collect::<Vec<_>>()
                .join(" or ");
            return Err(field("provenance.objective", &p.objective, allowed));
        }
        if !p.sweep.ends_with(".toml") || p.sweep.trim() != p.sweep || p.sweep.len() <= 5 {
            return Err(field(
                "provenance.sweep",
                &p.sweep,
                "the path of a sweep configuration (`docs/sweeps/NAME.toml`)".into(),
            ));
        }
        if p.notes.trim().is_empty() {
            return Err(field(
                "provenance.notes",
                &p.notes,
                "what fixed each setting, in words (not empty)".into(),
            ));
        }
        let kind = |suffix: &str| {
            EMBEDDED_FILES
                .iter()
                .filter(|f| f.ends_with(suffix))
                .copied()
                .collect::<Vec<_>>()
                .join(", ")
        };
        for subject in Subject::ALL {
            let file = self.gaits.of(subject);
            let wanted = format!("{}.json", subject.name());
            let ok = embedded_file(file).is_some() && file.rsplit('/').next() == Some(&wanted);
            if !ok {
                return Err(field(
                    &format!("gaits.{}", subject.name()),
                    file,
                    kind(&format!("/{wanted}")),
                ));
            }
        }
        for version in Version::VARIABILITY {
            let file = self.variability.of(version).unwrap_or_default();
            let wanted = format!("version{version}.toml");
            let ok = embedded_file(file).is_some() && file.rsplit('/').next() == Some(&wanted);
            if !ok {
                return Err(field(
                    &format!("variability.version{version}"),
                    file,
                    kind(&format!("/{wanted}")),
                ));
            }
        }
        let m = self.walk.step_duration_multiple;
        let (low, high) = STEP_DURATION_MULTIPLE_RANGE;
        if !(m.is_finite() && (low..=high).contains(&m)) {
            return Err(PresetError::Field {
                path: path.to_string(),
                field: "walk.step_duration_multiple".into(),
                value: m.to_string(),
                allowed: format!("{low} <= step_duration_multiple <= {high}"),
            });
        }
        Ok(())
    }
}
