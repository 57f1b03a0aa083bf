//! A device on one leg (docs/prosthesis.md): `biped walk --prosthesis`'s report. The device's
//! options and outcome are [`crate::device`]'s, the paired study of `biped table1
//! --prosthesis` the study's ([`crate::study::paired`]); both are re-exported here.

pub use crate::device::{DeviceOptions, DeviceOutcome};
pub use crate::study::paired::{
    PairedCell, PairedStudy, mcnemar_exact, paired_from_lines, read_paired, report_section,
};

use crate::error::LabError;
use crate::gait::load_in;
use biped_control::human::walk::WalkOutcome;
use biped_model::Subject;
use biped_prosthesis::{Device, DeviceController, DeviceStep, DeviceWalk, Execution};
use biped_variability::walk::{WalkSettings, WalkSpec, study_stream};
use biped_variability::{Preset, Version};
use serde::Serialize;
use std::path::Path;

/// One step of a walk with a device.
#[derive(Clone, Debug, Serialize)]
pub struct ProsthesisStep {
    /// Duration \[s\].
    pub duration: f64,
    /// Length \[m\].
    pub length: f64,
    /// Speed \[m/s\].
    pub speed: f64,
    /// What the device did.
    #[serde(flatten)]
    pub device: DeviceStep,
}

/// Symmetry indices SI = 100 (I − P) / ((I + P) / 2) of a walk's means, I over the steps with
/// the intact leg in stance, P with the prosthetic leg in stance \[%\].
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Symmetry {
    /// Of step time.
    pub step_time: f64,
    /// Of step length.
    pub step_length: f64,
    /// Of stance time: a leg's stance is the step it stands on, so with the instantaneous
    /// double support it is the step time's.
    pub stance_time: f64,
    /// Of the stance foot's first peak of vertical ground force (sampled walks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grf_first_peak: Option<f64>,
}

/// The stance foot's first peak of vertical ground force \[body weights\], the mean over a
/// walk's steps with each leg in stance.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct FirstPeakByLeg {
    /// With the intact leg in stance.
    pub intact: f64,
    /// With the prosthetic leg in stance.
    pub prosthetic: f64,
}

/// `biped walk --prosthesis`.
#[derive(Clone, Debug, Serialize)]
pub struct ProsthesisWalkReport {
    /// Subject.
    pub subject: Subject,
    /// Version.
    pub version: Version,
    /// Seed and simulation (the walk's stream, as an intact walk's).
    pub seed: u64,
    /// Simulation number.
    pub sim: u64,
    /// The controller.
    pub controller: String,
    /// How it ran.
    pub execution: Execution,
    /// Its ratings.
    pub limits: &'static str,
    /// Steps requested.
    pub steps_requested: usize,
    /// Completed steps.
    pub steps: Vec<ProsthesisStep>,
    /// The failed step's device record, when the walk fell.
    pub failed_step: Option<DeviceStep>,
    /// How it ended.
    pub outcome: WalkOutcome,
    /// Symmetry of the completed steps (none with fewer than two).
    pub symmetry: Option<Symmetry>,
    /// The RMS of the applied torque over the completed steps \[N·m\], \[knee, ankle\]
    /// (sampled mode; zero continuous), against the limits' continuous rating.
    pub rms_torque_nm: [f64; 2],
    /// The limits' continuous rating \[N·m\], \[knee, ankle\].
    pub continuous_rating_nm: [f64; 2],
    /// The stance foot's first peak of vertical ground force by leg (sampled walks).
    pub grf_first_peak_bw: Option<FirstPeakByLeg>,
}

/// SI of means `intact` and `prosthetic`.
pub fn symmetry_index(intact: f64, prosthetic: f64) -> f64 {
    100.0 * (intact - prosthetic) / (0.5 * (intact + prosthetic))
}

fn symmetry(steps: &[ProsthesisStep]) -> Option<Symmetry> {
    let mean = |stance: &str, f: fn(&ProsthesisStep) -> f64| {
        let v: Vec<f64> = steps
            .iter()
            .filter(|s| s.device.prosthesis_role == stance)
            .map(f)
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let si =
        |f: fn(&ProsthesisStep) -> f64| Some(symmetry_index(mean("swing", f)?, mean("stance", f)?));
    let peaks = first_peaks(steps);
    Some(Symmetry {
        step_time: si(|s| s.duration)?,
        step_length: si(|s| s.length)?,
        stance_time: si(|s| s.duration)?,
        grf_first_peak: peaks.map(|p| symmetry_index(p.intact, p.prosthetic)),
    })
}

/// The first peaks' means by leg, where every step measured one.
fn first_peaks(steps: &[ProsthesisStep]) -> Option<FirstPeakByLeg> {
    let mean = |stance: &str| -> Option<f64> {
        let v: Option<Vec<f64>> = steps
            .iter()
            .filter(|s| s.device.prosthesis_role == stance)
            .map(|s| s.device.stance_grf_first_peak_bw)
            .collect();
        let v = v?;
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    Some(FirstPeakByLeg {
        intact: mean("swing")?,
        prosthetic: mean("stance")?,
    })
}

/// The walk of `subject`, `version` (periodic or 1–3), stream (`seed`, `sim`), with `device`.
#[allow(clippy::too_many_arguments)]
pub fn walk(
    subject: Subject,
    version: Version,
    steps: usize,
    seed: u64,
    sim: u64,
    settings: &WalkSettings,
    dir: Option<&Path>,
    preset: Preset,
    device: &DeviceOptions,
    double_support: bool,
) -> Result<ProsthesisWalkReport, LabError> {
    let (controller, execution, limits) = device.resolve()?;
    let mut d = device.device(&controller, execution, limits);
    // A single walk's report includes the ground reaction's first peaks.
    d.measure_ground_reaction = true;
    let w = walk_with(
        subject,
        version,
        steps,
        seed,
        sim,
        settings,
        dir,
        preset,
        &d,
        double_support,
    )?;
    Ok(report(subject, version, seed, sim, steps, &d, w))
}

/// The walk of [`walk`] with any controller (one written in Rust, or in Python by
/// `biped-py`): the device walk itself.
#[allow(clippy::too_many_arguments)]
pub fn walk_with<K: DeviceController + Clone>(
    subject: Subject,
    version: Version,
    steps: usize,
    seed: u64,
    sim: u64,
    settings: &WalkSettings,
    dir: Option<&Path>,
    preset: Preset,
    d: &Device<'_, K>,
    double_support: bool,
) -> Result<DeviceWalk, LabError> {
    let settings = preset.walk()?.apply(*settings);
    let stream = study_stream(subject, sim);
    let walked = if double_support {
        if dir.is_some() {
            return Err(LabError::Usage(
                "`--gaits` with `--double-support --prosthesis`: the walks use the bundled two-domain gaits".into(),
            ));
        }
        let gait = crate::two_domain::bundled_gait(subject)?;
        let model = match version {
            Version::Periodic => None,
            v => Some(preset.two_domain_model(v)?),
        };
        let spec =
            biped_variability::two_domain::TwoDomainWalkSpec::new(&gait, model.as_ref(), steps)
                .stream(seed, stream)
                .settings(settings);
        biped_prosthesis::walk_two_domain(&spec, d)
    } else {
        let gait = load_in(subject, dir, preset)?.gait()?;
        let model = match version {
            Version::Periodic => None,
            v => Some(preset.model(v)?),
        };
        let spec = WalkSpec::new(&gait, model.as_ref(), steps)
            .stream(seed, stream)
            .settings(settings);
        biped_prosthesis::walk(&spec, d)
    };
    walked.map_err(|e| LabError::Usage(format!("`--prosthesis-rate`: {e}")))
}

/// The report of a walk `w` with the device `d`.
pub fn report<K: DeviceController>(
    subject: Subject,
    version: Version,
    seed: u64,
    sim: u64,
    steps: usize,
    d: &Device<'_, K>,
    w: DeviceWalk,
) -> ProsthesisWalkReport {
    let limits = d.limits;
    let rate_hz = match d.execution {
        Execution::Sampled { rate_hz, .. } => Some(rate_hz),
        Execution::Continuous => None,
    };
    let mut device_steps = w.device_steps.into_iter();
    let steps_out: Vec<ProsthesisStep> = w
        .walk
        .record
        .steps
        .iter()
        .zip(device_steps.by_ref())
        .map(|(s, d)| ProsthesisStep {
            duration: s.duration,
            length: s.length,
            speed: s.speed,
            device: d,
        })
        .collect();
    let time: f64 = steps_out
        .iter()
        .map(|s| s.device.samples as f64)
        .sum::<f64>()
        / rate_hz.unwrap_or(f64::INFINITY);
    let rms = |i: usize| {
        let sq: f64 = steps_out
            .iter()
            .map(|s| s.device.torque_squared_time[i])
            .sum();
        if time > 0.0 { (sq / time).sqrt() } else { 0.0 }
    };
    let rms_torque_nm = [rms(0), rms(1)];
    ProsthesisWalkReport {
        rms_torque_nm,
        continuous_rating_nm: limits.continuous_torque,
        subject,
        version,
        seed,
        sim,
        controller: w.controller,
        execution: w.execution,
        limits: w.limits,
        steps_requested: steps,
        symmetry: symmetry(&steps_out),
        grf_first_peak_bw: first_peaks(&steps_out),
        steps: steps_out,
        failed_step: device_steps.next(),
        outcome: w.walk.record.outcome,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_symmetry_index_is_zero_for_equal_legs_and_signed() {
        assert_eq!(symmetry_index(0.5, 0.5), 0.0);
        assert!(symmetry_index(0.6, 0.5) > 0.0);
        assert!((symmetry_index(0.6, 0.4) - 40.0).abs() < 1e-12);
    }
}
