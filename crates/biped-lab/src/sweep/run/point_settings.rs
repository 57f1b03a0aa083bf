//! What a point sets: its walk, double-support and design settings, the recalibrated
//! magnitudes and variability models of its gaits; the options and files of a sweep.

use crate::LabError;
use crate::figures::Figures;
use crate::study::{Shard, fnv1a64};
use crate::sweep::config::Point;
use crate::sweep::settings::{self, Target};
use biped_control::human::design_settings::DesignSettings;
use biped_model::Subject;
use biped_variability::{VariabilityModel, Version};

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
