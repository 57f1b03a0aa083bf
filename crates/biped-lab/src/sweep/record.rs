//! The sweep's record: one line of `sweep.jsonl` per point ([`PointRecord`]), its parts, and
//! its seal. Written by [`super::run`], read by the outputs, the paper's measures and the
//! calibration.

use super::config::SweepConfig;
use crate::store::RecordError;
use crate::study::{Shard, fnv1a64};
use biped_model::Subject;
use biped_variability::Version;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How the gait design of one subject at a point came out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignOutcome {
    /// Subject.
    pub subject: Subject,
    /// Why the design failed (`null`: it succeeded).
    pub failure: Option<String>,
    /// Hip/knee/ankle fit to the reference curves, RMS \[deg\].
    pub fit_rms_deg: Option<f64>,
    /// Largest restricted-Poincaré eigenvalue of the periodic gait.
    pub restricted_eigenvalue: Option<f64>,
    /// Periodic gait's speed \[m/s\].
    pub speed: Option<f64>,
    /// Periodic gait's stride period \[s\].
    pub stride_period: Option<f64>,
    /// Periodic gait's peak vertical ground reaction in stance \[BW\].
    pub grf_peak_bw: Option<f64>,
}

impl DesignOutcome {
    /// The outcome of a design that failed for `reason`.
    pub fn failed(subject: Subject, reason: String) -> Self {
        DesignOutcome {
            subject,
            failure: Some(reason),
            fit_rms_deg: None,
            restricted_eigenvalue: None,
            speed: None,
            stride_period: None,
            grf_peak_bw: None,
        }
    }
}

/// One version × subject cell of the point's Table I.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Version.
    pub version: Version,
    /// Subject.
    pub subject: Subject,
    /// Walks.
    pub sims: usize,
    /// Walks that completed.
    pub completed: usize,
    /// Per-step fall probability.
    pub fall_probability_per_step: f64,
    /// Its 95 % Wilson interval.
    pub fall_probability_per_step_95: (f64, f64),
    /// Falls by direction: forward, backward, other (Table I's columns).
    #[serde(default)]
    pub falls: [usize; 3],
    /// Falls by what ended them: the record's typed `failure` (snake_case,
    /// `biped_hybrid::FailureKind`), or for records without it [`failure_kind`] of the
    /// walk's reason.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub reasons: BTreeMap<String, usize>,
}

/// What ended a walk, without its numbers: the reason's words up to its first number or
/// ` at t` (`stance foot slips`, `touchdown`, `no touchdown within`, `falling backwards`, …).
pub fn failure_kind(reason: &str) -> String {
    let cut = reason
        .find(|c: char| c.is_ascii_digit() || c == '-')
        .unwrap_or(reason.len())
        .min(reason.find(" at t").unwrap_or(reason.len()));
    reason[..cut].trim().to_string()
}

/// One subject's version-3 human-likeness walk at the point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SubjectMeasures {
    /// Subject.
    pub subject: Subject,
    /// `null`, or the step at which the walk fell.
    pub falls: Option<usize>,
    /// Strides measured.
    pub strides_measured: usize,
    /// Measure name → value (`biped human-likeness`'s names, plus `completed_fraction`,
    /// `stride_time_target_error_percent`, `speed_target_error_percent`).
    pub measures: BTreeMap<String, Option<f64>>,
}

/// One point's record (a line of `sweep.jsonl`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointRecord {
    /// Point index.
    pub index: usize,
    /// Its settings.
    pub values: BTreeMap<String, f64>,
    /// Hash of its design settings (`bundled`: the shipped gaits).
    pub design: String,
    /// The three subjects' designs.
    pub designs: Vec<DesignOutcome>,
    /// The multipliers (hip, knee, ankle) of the shipped magnitudes that the kinematic
    /// calibration gives on the point's gaits, applied to every version before the point's
    /// variability settings: a point is evaluated as it would ship (about 1 on the bundled
    /// gaits, whose magnitudes hold their calibration; none when a design failed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recalibration: Option<[f64; 3]>,
    /// Table I (empty when a design failed).
    pub cells: Vec<Cell>,
    /// Completion rate per version, pooled over the subjects.
    pub completion: BTreeMap<Version, f64>,
    /// Table I's separation of the versions: min(c₂ − c₁, c₃ − c₂) of the pooled completion
    /// rates; positive when version 1 < version 2 < version 3, 0.5 at most.
    pub separation: Option<f64>,
    /// Version 3's human-likeness per subject.
    pub human: Vec<SubjectMeasures>,
    /// The measures of the paper's statements about its results (`sweep/paper.rs`,
    /// `fixtures/paper_objective.toml`), over every seed's walks.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub paper: BTreeMap<String, Option<f64>>,
    /// Identity of the sweep (hash of its config).
    pub sweep: String,
    /// Checksum of this record with the sweep's identity.
    pub check: String,
}

/// The sweep's identity: a hash of its canonical configuration.
pub fn sweep_id(config: &SweepConfig) -> String {
    let c = serde_json::to_string(config).expect("config serialises");
    format!("{:016x}", fnv1a64(&[c.as_bytes()]))
}

impl PointRecord {
    fn canonical(&self) -> String {
        let mut r = self.clone();
        r.check = String::new();
        serde_json::to_string(&r).expect("record serialises")
    }

    /// Set identity and checksum.
    pub fn seal(&mut self, config: &SweepConfig) {
        self.sweep = sweep_id(config);
        self.check = format!(
            "{:016x}",
            fnv1a64(&[self.canonical().as_bytes(), sweep_id(config).as_bytes()])
        );
    }

    /// Whether the record belongs to `config` and is unedited.
    pub fn verify(&self, config: &SweepConfig) -> Result<(), RecordError> {
        if self.sweep != sweep_id(config) {
            return Err(RecordError(format!(
                "record of another sweep ({})",
                self.sweep
            )));
        }
        let expected = format!(
            "{:016x}",
            fnv1a64(&[self.canonical().as_bytes(), self.sweep.as_bytes()])
        );
        if self.check != expected {
            return Err(RecordError(
                "checksum does not match: the record was edited".into(),
            ));
        }
        Ok(())
    }
}

impl crate::store::Record for PointRecord {
    type Run = SweepConfig;
    fn index(&self) -> u64 {
        self.index as u64
    }
    fn seal(&mut self, config: &SweepConfig) {
        PointRecord::seal(self, config);
    }
    fn verify(&self, config: &SweepConfig, shard: Option<Shard>) -> Result<(), RecordError> {
        PointRecord::verify(self, config)?;
        if self.index >= config.point_count() {
            return Err(RecordError(format!(
                "point {} is not in this sweep",
                self.index
            )));
        }
        if let Some(s) = shard
            && !s.contains(self.index as u64)
        {
            return Err(RecordError(format!(
                "point {} is not in shard {s}",
                self.index
            )));
        }
        Ok(())
    }
}
