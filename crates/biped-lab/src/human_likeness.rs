//! `biped human-likeness`: one long walk of a subject, measured as a gait lab measures an adult
//! and set beside the adult reference (docs/human-likeness.md, `fixtures/adult_reference.toml`).
//!
//! The measures themselves are model-independent and live in `biped-measures`; this module
//! walks the model, puts its strides on the gait cycle ([`crate::cycles`]) and compares.

use crate::LabError;
use crate::adult::{self, AdultReference};
use crate::strides::{StrideCycles, stride_cycles};
use biped_control::human::gait::Gait;
use biped_control::human::walk::{StepRecord, StepTrajectory, WalkOutcome};
use biped_measures::{
    CYCLE_SAMPLES, CycleVariability, GaitMeasures, StanceReaction, TOE_OFF_THRESHOLD_BW,
    WARM_UP_STEPS, cycle_variability, gait_measures, stance_of_cycle, stance_reaction,
};
use biped_model::{Model, Subject};
use biped_variability::walk::{WalkSettings, WalkSpec, walk};
use biped_variability::{Preset, VariabilityModel, Version};
use serde::Serialize;
use std::fmt::Write as _;

/// Strides measured by default: about 12 minutes of walking, like the adult series.
pub const DEFAULT_STRIDES: usize = 600;
/// Stride-time SD below which a walk has no stride-to-stride variability to analyse \[s\]: the
/// walks' integration resolves step durations to about 1e-6 s (docs/benchmarks.md), so a
/// periodic walk's strides differ by numerical noise only, whose correlation and DFA α mean
/// nothing about gait.
pub const STRIDE_NOISE_FLOOR_S: f64 = 1e-5;
/// Largest `--strides`: a walk's trajectories are kept in memory (about 40 kB per stride).
pub const MAX_STRIDES: usize = 5000;

/// What to walk and measure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HumanLikenessSpec {
    /// Subject.
    pub subject: Subject,
    /// The periodic gait or a variability version (written 0, 1, 2, 3).
    pub version: Version,
    /// Strides measured after the warm-up.
    pub strides: usize,
    /// Seed of the variability draws.
    pub seed: u64,
    /// Simulation number: with the subject, the walk's random stream (as `biped walk --sim`;
    /// a study's version-3 walk with this `sim` starts with the same draws).
    pub sim: u64,
    /// Whether stance-foot lift-off, slipping and invalid impacts are falls.
    pub contact_checks: bool,
    /// The preset whose gait, variability model and walk settings the walk uses (docs/presets.md;
    /// left out of the JSON at its default, `adult`, so that the default report is unchanged).
    #[serde(skip_serializing_if = "Preset::is_default")]
    pub preset: Preset,
    /// Walk the two-domain gait, with a finite double support (`--double-support`,
    /// docs/double-support.md; left out of the JSON when off).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub double_support: bool,
    /// What the variability model's Fourier terms run on (`--clock`, docs/variability.md
    /// "Clock"); `None`: the model's own. Left out of the JSON when `None`; the time clock is
    /// refused with a finite double support.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clock: Option<biped_variability::model::Clock>,
    /// Persistent offsets for the variability model (`--persistence FILE`, docs/variability.md
    /// "Persistence"); `None`: the model's own (the shipped models have none). Left out of the
    /// JSON when `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub persistence: Option<biped_variability::model::Persistence>,
}

impl HumanLikenessSpec {
    /// Steps walked: the warm-up and two per stride.
    pub fn steps(&self) -> usize {
        WARM_UP_STEPS + 2 * self.strides
    }

    /// Check the ranges.
    pub fn validate(&self) -> Result<(), LabError> {
        if !(1..=MAX_STRIDES).contains(&self.strides) {
            return Err(LabError::Usage(format!(
                "`strides` = {}: allowed 1 to {MAX_STRIDES}",
                self.strides
            )));
        }
        if self.sim >= biped_variability::walk::MAX_SIMULATIONS {
            return Err(LabError::Usage(format!(
                "`sim` = {}: allowed 0 to {}",
                self.sim,
                biped_variability::walk::MAX_SIMULATIONS - 1
            )));
        }
        crate::variability::check_clock_flag(self.clock, self.double_support)?;
        Ok(())
    }
}

/// One measure beside its adult reference.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeasureRow {
    /// Name (stable, for scripts).
    pub name: &'static str,
    /// What it is, with its unit.
    pub description: &'static str,
    /// The model's value (`null` where it cannot be computed: see the report's notes).
    pub model: Option<f64>,
    /// Adult range, low end (`null`: no adult reference).
    pub reference_low: Option<f64>,
    /// Adult range, high end.
    pub reference_high: Option<f64>,
    /// How the range was made (span, band, published, none).
    pub rule: String,
    /// The adult values and their sources.
    pub source: String,
    /// Whether the model's value lies in the adult range (`null` without either).
    pub within: Option<bool>,
}

/// Everything measured on one walk.
#[derive(Clone, Debug, Serialize)]
pub struct HumanLikeness {
    /// What was walked.
    pub spec: HumanLikenessSpec,
    /// `periodic`, `1`, `2`, `3`.
    pub version: String,
    /// Warm-up steps skipped.
    pub warm_up_steps: usize,
    /// Steps requested (warm-up plus two per stride).
    pub steps_requested: usize,
    /// Steps completed.
    pub steps_completed: usize,
    /// `null`, or the (zero-based) step at which the walk fell: the measures are then of the
    /// completed part.
    pub falls: Option<usize>,
    /// Why it fell.
    pub fall_reason: Option<String>,
    /// Strides measured.
    pub strides_measured: usize,
    /// The measures beside the adult reference.
    pub measures: Vec<MeasureRow>,
    /// Why some measures are missing.
    pub notes: Vec<String>,
    /// Temporal measures in full (stride, step, length, speed; DFA with its box sizes).
    pub gait: Option<GaitMeasures>,
    /// Stride-to-stride variability of hip, knee, ankle over the cycle.
    pub joints: Option<[CycleVariability; 3]>,
    /// The mean stance ground reaction's landmarks.
    pub stance_reaction: Option<StanceReaction>,
}

/// Walk `spec` with its trajectories recorded (the gait and model of its preset).
pub fn simulate(
    spec: &HumanLikenessSpec,
) -> Result<(Gait, Vec<StepRecord>, WalkOutcome, Vec<StepTrajectory>), LabError> {
    spec.validate()?;
    let f = spec.preset.gait(spec.subject)?;
    let model = match spec.version {
        Version::Periodic => None,
        v => Some(with_persistence(
            crate::variability::with_clock(spec.preset.model(v)?, spec.clock, false)?,
            spec.persistence,
        )?),
    };
    let (steps, outcome, traj) = simulate_with(&f, model.as_ref(), spec)?;
    Ok((f, steps, outcome, traj))
}

/// Walk `spec` on the gait `f` with the variability `model` (`None`: the periodic gait), with
/// its trajectories recorded (a sweep's point). The walk settings are `spec`'s preset's.
pub fn simulate_with(
    f: &Gait,
    model: Option<&VariabilityModel>,
    spec: &HumanLikenessSpec,
) -> Result<(Vec<StepRecord>, WalkOutcome, Vec<StepTrajectory>), LabError> {
    spec.validate()?;
    let settings = spec.preset.walk()?.apply(WalkSettings {
        contact_checks: spec.contact_checks,
        ..WalkSettings::default()
    });
    let request = match model {
        None => WalkSpec::new(f, None, spec.steps()).settings(settings.for_periodic_gait()),
        Some(model) => WalkSpec::new(f, Some(model), spec.steps())
            .stream(
                spec.seed,
                biped_variability::walk::study_stream(spec.subject, spec.sim),
            )
            .settings(settings),
    };
    let w = walk(&request.recorded());
    let (record, traj) = (w.record, w.trajectories);
    Ok((record.steps, record.outcome, traj))
}

/// The adult stance reaction of Dorschky P01 on 0–100 % of stance.
fn adult_stance(gait: &adult::AdultGait) -> [f64; CYCLE_SAMPLES] {
    let c = &gait.grf_vertical;
    stance_of_cycle(&c.percent, &c.mean, TOE_OFF_THRESHOLD_BW)
        .expect("the adult curves have a toe-off")
}

/// The mean of curves point by point.
fn mean_curve(curves: &[[f64; CYCLE_SAMPLES]]) -> [f64; CYCLE_SAMPLES] {
    let mut m = [0.0; CYCLE_SAMPLES];
    for c in curves {
        for (a, b) in m.iter_mut().zip(c) {
            *a += b / curves.len() as f64;
        }
    }
    m
}

/// The names and descriptions of the measures, in the order they are reported.
pub const MEASURES: [(&str, &str); 22] = [
    ("stride_time_mean_s", "stride time, mean [s]"),
    ("stride_time_cv_percent", "stride time, CV [%]"),
    (
        "stride_time_dfa_alpha",
        "stride time, DFA alpha (boxes 16..N/9)",
    ),
    ("stride_time_lag1", "stride time, lag-1 autocorrelation"),
    (
        "stride_length_dfa_alpha",
        "stride length, DFA alpha (boxes 16..N/9)",
    ),
    ("stride_length_lag1", "stride length, lag-1 autocorrelation"),
    (
        "stride_speed_dfa_alpha",
        "stride speed, DFA alpha (boxes 16..N/9)",
    ),
    ("stride_speed_lag1", "stride speed, lag-1 autocorrelation"),
    ("step_time_cv_percent", "step time, CV [%]"),
    ("step_length_cv_percent", "step length, CV [%]"),
    ("speed_mean_m_s", "speed per step, mean [m/s]"),
    ("speed_cv_percent", "speed per step, CV [%]"),
    (
        "hip_sd_deg",
        "hip flexion, stride-to-stride SD, mean over cycle [deg]",
    ),
    (
        "knee_sd_deg",
        "knee flexion, stride-to-stride SD, mean over cycle [deg]",
    ),
    (
        "ankle_sd_deg",
        "ankle dorsiflexion, stride-to-stride SD, mean over cycle [deg]",
    ),
    (
        "hip_sd_max_deg",
        "hip flexion, stride-to-stride SD, largest [deg]",
    ),
    (
        "knee_sd_max_deg",
        "knee flexion, stride-to-stride SD, largest [deg]",
    ),
    (
        "ankle_sd_max_deg",
        "ankle dorsiflexion, stride-to-stride SD, largest [deg]",
    ),
    (
        "grf_peak_bw",
        "vertical ground reaction in stance, peak of the mean [BW]",
    ),
    (
        "grf_midstance_min_bw",
        "vertical ground reaction, minimum over 20-80 % of stance [BW]",
    ),
    (
        "grf_rms_difference_bw",
        "vertical ground reaction, RMS difference to Dorschky P01 [BW]",
    ),
    (
        "min_foot_clearance_m",
        "swing foot clearance, mean of the mid-swing minima [m]",
    ),
];

/// Measure a walk's completed steps and trajectories (of `model`) against the adult reference.
pub fn measure<M: Model<6, 8>>(
    model: &M,
    spec: &HumanLikenessSpec,
    steps: &[StepRecord],
    outcome: &WalkOutcome,
    trajectories: &[StepTrajectory],
) -> HumanLikeness {
    let mut notes = Vec::new();
    let durations: Vec<f64> = steps.iter().map(|s| s.duration).collect();
    let lengths: Vec<f64> = steps.iter().map(|s| s.length).collect();
    let speeds: Vec<f64> = steps.iter().map(|s| s.speed).collect();
    let gait = match gait_measures(&durations, &lengths, &speeds, WARM_UP_STEPS) {
        Ok(g) => {
            if g.stride_time_dfa.is_none() {
                notes.push(format!(
                    "DFA alpha needs at least {} strides; {} measured",
                    biped_measures::dfa_min_len(),
                    g.strides
                ));
            }
            Some(g)
        }
        Err(e) => {
            notes.push(format!("temporal measures: {e}"));
            None
        }
    };
    let body_weight = model.total_mass() * model.gravity_field().norm();
    let cycles: StrideCycles = stride_cycles(steps, trajectories, WARM_UP_STEPS, body_weight);
    let joints = match (
        cycle_variability(&cycles.angles[0]),
        cycle_variability(&cycles.angles[1]),
        cycle_variability(&cycles.angles[2]),
    ) {
        (Ok(h), Ok(k), Ok(a)) => Some([h, k, a]),
        (Err(e), ..) | (_, Err(e), _) | (.., Err(e)) => {
            notes.push(format!("joint variability: {e}"));
            None
        }
    };
    let reference_stance = adult_stance(adult::dorschky_p01());
    let reaction = if cycles.is_empty() {
        None
    } else {
        match stance_reaction(&mean_curve(&cycles.stance_grf), Some(&reference_stance)) {
            Ok(r) => Some(r),
            Err(e) => {
                notes.push(format!("ground reaction: {e}"));
                None
            }
        }
    };
    let clearance = (!cycles.clearance.is_empty())
        .then(|| cycles.clearance.iter().sum::<f64>() / cycles.clearance.len() as f64);
    let noise_only = gait
        .as_ref()
        .is_some_and(|g| g.stride_time.sd < STRIDE_NOISE_FLOOR_S);
    if noise_only {
        notes.push(format!(
            "the strides vary by less than {STRIDE_NOISE_FLOOR_S} s (integration noise): no lag-1 autocorrelation or DFA alpha"
        ));
    }
    let lag1 = gait
        .as_ref()
        .and_then(|g| g.stride_time_lag1)
        .filter(|_| !noise_only);
    // The length and speed series of a walk whose strides vary by integration noise only are
    // that noise too: no correlations either.
    let correlation = |pick: fn(&GaitMeasures) -> Option<f64>| {
        gait.as_ref().and_then(pick).filter(|_| !noise_only)
    };
    let values: [Option<f64>; 22] = [
        gait.as_ref().map(|g| g.stride_time.mean),
        gait.as_ref().map(|g| g.stride_time.cv_percent),
        correlation(|g| g.stride_time_dfa.as_ref().map(|d| d.alpha)),
        lag1,
        correlation(|g| g.stride_length_dfa.as_ref().map(|d| d.alpha)),
        correlation(|g| g.stride_length_lag1),
        correlation(|g| g.stride_speed_dfa.as_ref().map(|d| d.alpha)),
        correlation(|g| g.stride_speed_lag1),
        gait.as_ref().map(|g| g.step_time.cv_percent),
        gait.as_ref().map(|g| g.step_length.cv_percent),
        gait.as_ref().map(|g| g.speed.mean),
        gait.as_ref().map(|g| g.speed.cv_percent),
        joints.as_ref().map(|j| j[0].mean_sd),
        joints.as_ref().map(|j| j[1].mean_sd),
        joints.as_ref().map(|j| j[2].mean_sd),
        joints.as_ref().map(|j| j[0].max_sd),
        joints.as_ref().map(|j| j[1].max_sd),
        joints.as_ref().map(|j| j[2].max_sd),
        reaction.map(|r| r.peak_bw),
        reaction.map(|r| r.midstance_min_bw),
        reaction.and_then(|r| r.rms_difference_bw),
        clearance,
    ];
    let reference = AdultReference::bundled();
    let measures = MEASURES
        .iter()
        .zip(values)
        .map(|(&(name, description), model)| {
            let r = reference
                .measure(name)
                .expect("every measure has an entry in fixtures/adult_reference.toml");
            // A non-finite value is a failure to measure, never a number to judge.
            let model = model.filter(|v| v.is_finite());
            let within = match (model, r.low, r.high) {
                (Some(v), Some(lo), Some(hi)) => Some(lo <= v && v <= hi),
                _ => None,
            };
            MeasureRow {
                name,
                description,
                model,
                reference_low: r.low,
                reference_high: r.high,
                rule: r.rule.clone(),
                source: r.source.clone(),
                within,
            }
        })
        .collect();
    let (falls, fall_reason) = match outcome {
        WalkOutcome::Completed => (None, None),
        WalkOutcome::Fell { step, reason, .. } => {
            notes.insert(
                0,
                format!(
                    "the walk fell at step {step} of {}: the measures are of the {} completed steps",
                    spec.steps(),
                    steps.len()
                ),
            );
            (Some(*step), Some(reason.clone()))
        }
    };
    HumanLikeness {
        spec: *spec,
        version: spec.version.to_string(),
        warm_up_steps: WARM_UP_STEPS,
        steps_requested: spec.steps(),
        steps_completed: steps.len(),
        falls,
        fall_reason,
        strides_measured: gait.as_ref().map_or(0, |g| g.strides),
        measures,
        notes,
        gait,
        joints,
        stance_reaction: reaction,
    }
}

/// Walk and measure.
pub fn run(spec: &HumanLikenessSpec) -> Result<HumanLikeness, LabError> {
    if spec.double_support {
        return run_double_support(spec);
    }
    let (f, steps, outcome, traj) = simulate(spec)?;
    Ok(measure(f.model(), spec, &steps, &outcome, &traj))
}

/// [`run`] on the subject's two-domain gait (`fixtures/gaits/double_support/`) with the
/// preset's two-domain variability model (`Preset::two_domain_model`) and walk settings: each leg's stance runs from its heel strike to
/// its lift-off in the next step's double support.
fn run_double_support(spec: &HumanLikenessSpec) -> Result<HumanLikeness, LabError> {
    let gait = crate::two_domain::bundled_gait(spec.subject)?;
    let model = match spec.version {
        Version::Periodic => None,
        v => Some(with_persistence(
            crate::variability::with_clock(spec.preset.two_domain_model(v)?, spec.clock, true)?,
            spec.persistence,
        )?),
    };
    run_double_support_with(&gait, model.as_ref(), spec)
}

/// `model` with `persistence` if given, checked (an error names the `persistence.` field).
fn with_persistence(
    mut model: VariabilityModel,
    persistence: Option<biped_variability::model::Persistence>,
) -> Result<VariabilityModel, LabError> {
    if persistence.is_some() {
        model.persistence = persistence;
        model.validate()?;
    }
    Ok(model)
}

/// Read persistent offsets from a TOML file with the fields of
/// `biped_variability::model::Persistence` (`hurst`, `offset`, optionally `speed_correction`;
/// e.g. `fixtures/variability/persistence_candidate.toml`), checked as a model's would be.
pub fn read_persistence(
    path: &std::path::Path,
) -> Result<biped_variability::model::Persistence, LabError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| LabError::Read {
        path: shown.clone(),
        reason: e.to_string(),
    })?;
    let p: biped_variability::model::Persistence =
        toml::from_str(&text).map_err(|e| LabError::Read {
            path: shown,
            reason: e.to_string(),
        })?;
    let mut m = VariabilityModel::bundled(Version::V3)?;
    m.persistence = Some(p);
    m.validate()?;
    Ok(p)
}

/// [`run_double_support`] on a given two-domain gait and variability model (a sweep's point).
pub fn run_double_support_with(
    gait: &biped_control::human::two_domain::TwoDomainGait,
    model: Option<&VariabilityModel>,
    spec: &HumanLikenessSpec,
) -> Result<HumanLikeness, LabError> {
    spec.validate()?;
    let settings = spec.preset.walk()?.apply(WalkSettings {
        contact_checks: spec.contact_checks,
        ..WalkSettings::default()
    });
    let request = biped_variability::two_domain::TwoDomainWalkSpec::new(gait, model, spec.steps())
        .stream(
            spec.seed,
            biped_variability::walk::study_stream(spec.subject, spec.sim),
        )
        .settings(settings)
        .recorded();
    let w = biped_variability::two_domain::walk_two_domain(&request);
    Ok(measure(
        &gait.model,
        spec,
        &w.record.steps,
        &w.record.outcome,
        &w.trajectories,
    ))
}

/// Walk and measure on a given gait and model (a sweep's point).
pub fn run_with(
    f: &Gait,
    model: Option<&VariabilityModel>,
    spec: &HumanLikenessSpec,
) -> Result<HumanLikeness, LabError> {
    let (steps, outcome, traj) = simulate_with(f, model, spec)?;
    Ok(measure(f.model(), spec, &steps, &outcome, &traj))
}

/// A value for a table: 4 significant digits, `–` where missing.
pub fn cell(v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(0.0) => "0".into(),
        Some(x) => {
            let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
            format!("{x:.digits$}")
        }
    }
}

/// The measures as a Markdown table (measure | model | adult reference | source | within?).
pub fn measures_markdown(rows: &[MeasureRow]) -> String {
    let mut s = String::from(
        "| measure | model | adult reference (range) | source | within? |\n|---|---|---|---|---|\n",
    );
    for r in rows {
        let range = match (r.reference_low, r.reference_high) {
            (Some(lo), Some(hi)) => format!("{} – {} ({})", cell(Some(lo)), cell(Some(hi)), r.rule),
            _ => "none".into(),
        };
        let within = match r.within {
            Some(true) => "yes",
            Some(false) => "**no**",
            None => "–",
        };
        let _ = writeln!(
            s,
            "| {} | {} | {range} | {} | {within} |",
            r.description,
            cell(r.model),
            r.source
        );
    }
    s
}
