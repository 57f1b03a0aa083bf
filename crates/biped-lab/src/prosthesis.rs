//! A device on one leg (docs/prosthesis.md): `biped walk --prosthesis` and the paired study of
//! `biped table1 --prosthesis`, the same random streams with and without the device.

use crate::error::LabError;
use crate::gait::load_in;
use crate::study::{Z_95, wilson_interval};
use biped_control::human::walk::WalkOutcome;
use biped_model::Subject;
use biped_prosthesis::{
    Bundled, Device, DeviceController, DeviceLimits, DeviceStep, Execution, LegRole,
};
use biped_variability::walk::{WalkSettings, WalkSpec, study_stream};
use biped_variability::{Preset, Version};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// How the device of a walk or a study is chosen and run (the `--prosthesis*` flags). A study
/// keeps them in its spec (its identity: resume and merge refuse a folder of another device).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeviceOptions {
    /// A bundled controller's name or a controller file.
    pub controller: String,
    /// The sample rate \[Hz\]; `None`: continuous.
    pub rate_hz: Option<f64>,
    /// Latency \[samples\].
    pub latency: usize,
    /// The ratings' name (`osl`, `none`).
    pub limits: String,
    /// The prosthetic leg's role in the first step.
    pub first_role: LegRole,
    /// A fingerprint of the controller's parameters (a controller file's text), so that a
    /// study folder's identity changes with the file's content ([`Self::fingerprinted`]);
    /// empty until then.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub digest: String,
}

impl DeviceOptions {
    /// These options with [`Self::digest`] set: of a controller file, its text's hash; of a
    /// bundled controller, its name (its parameters are the program's).
    pub fn fingerprinted(mut self) -> Result<Self, LabError> {
        self.check()?;
        self.digest = if biped_prosthesis::BUNDLED_NAMES.contains(&self.controller.as_str()) {
            format!("bundled {}", self.controller)
        } else {
            let text = std::fs::read(&self.controller).map_err(|e| LabError::Read {
                path: self.controller.clone(),
                reason: e.to_string(),
            })?;
            format!("{:016x}", crate::study::fnv1a64(&[&text]))
        };
        Ok(self)
    }

    /// One line naming the device and how it runs (a study's differences name it).
    pub fn describe(&self) -> String {
        let rate = self
            .rate_hz
            .map_or("continuous".to_string(), |r| format!("{r} Hz"));
        format!(
            "`{}` ({rate}, latency {}, limits {}, first in {}{})",
            self.controller,
            self.latency,
            self.limits,
            crate::prosthesis::role_word(self.first_role),
            if self.digest.is_empty() {
                String::new()
            } else {
                format!(", {}", self.digest)
            }
        )
    }
    /// Whether the options can be run (the controller loads, the rate, latency and limits are
    /// in range): a usage error naming the flag otherwise.
    pub fn check(&self) -> Result<(), LabError> {
        self.resolve().map(|_| ())
    }

    /// Walk `spec` with the device these options describe.
    pub fn walk(&self, spec: &WalkSpec<'_>) -> Result<biped_prosthesis::DeviceWalk, LabError> {
        let (controller, execution, limits) = self.resolve()?;
        let d = self.device(&controller, execution, limits);
        biped_prosthesis::walk(spec, &d)
            .map_err(|e| LabError::Usage(format!("`--prosthesis-rate`: {e}")))
    }

    /// The device these options describe, with `controller` (from [`Self::resolve`]).
    pub(crate) fn device<'c>(
        &self,
        controller: &'c Bundled,
        execution: Execution,
        limits: DeviceLimits,
    ) -> Device<'c, Bundled> {
        Device {
            controller,
            execution,
            limits,
            first_role: self.first_role,
            measure_ground_reaction: false,
        }
    }

    /// The controller, its execution and its limits, checked (a usage error names the flag).
    pub(crate) fn resolve(&self) -> Result<(Bundled, Execution, DeviceLimits), LabError> {
        let controller = Bundled::load(&self.controller)
            .map_err(|e| LabError::Usage(format!("`--prosthesis`: {e}")))?;
        let execution = match self.rate_hz {
            Some(rate_hz) => Execution::Sampled {
                rate_hz,
                latency: self.latency,
            },
            None => Execution::Continuous,
        };
        let limits = DeviceLimits::named(&self.limits).ok_or_else(|| {
            LabError::Usage(format!(
                "`--prosthesis-limits {}`: allowed osl or none",
                self.limits
            ))
        })?;
        execution
            .check(&controller)
            .map_err(|e| LabError::Usage(format!("`--prosthesis-rate`: {e}")))?;
        Ok((controller, execution, limits))
    }
}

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
    let settings = preset.walk()?.apply(*settings);
    let mut d = device.device(&controller, execution, limits);
    // A single walk's report includes the ground reaction's first peaks.
    d.measure_ground_reaction = true;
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
        biped_prosthesis::walk_two_domain(&spec, &d)
    } else {
        let gait = load_in(subject, dir, preset)?.gait()?;
        let model = match version {
            Version::Periodic => None,
            v => Some(preset.model(v)?),
        };
        let spec = WalkSpec::new(&gait, model.as_ref(), steps)
            .stream(seed, stream)
            .settings(settings);
        biped_prosthesis::walk(&spec, &d)
    };
    let w = walked.map_err(|e| LabError::Usage(format!("`--prosthesis-rate`: {e}")))?;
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
        / device.rate_hz.unwrap_or(f64::INFINITY);
    let rms = |i: usize| {
        let sq: f64 = steps_out
            .iter()
            .map(|s| s.device.torque_squared_time[i])
            .sum();
        if time > 0.0 { (sq / time).sqrt() } else { 0.0 }
    };
    let rms_torque_nm = [rms(0), rms(1)];
    Ok(ProsthesisWalkReport {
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
    })
}

/// One cell of the paired study: the same streams with and without the device.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PairedCell {
    /// Subject.
    pub subject: Subject,
    /// Version.
    pub version: Version,
    /// Walks (pairs).
    pub sims: usize,
    /// Intact walks completed, with the Wilson 95 % interval of the rate.
    pub intact_completed: usize,
    /// Its interval.
    pub intact_completed_95: (f64, f64),
    /// Walks with the device completed.
    pub device_completed: usize,
    /// Its interval.
    pub device_completed_95: (f64, f64),
    /// Both completed.
    pub both: usize,
    /// Only the intact walk completed.
    pub only_intact: usize,
    /// Only the walk with the device completed.
    pub only_device: usize,
    /// Neither.
    pub neither: usize,
    /// Exact two-sided McNemar p of the discordant pairs.
    pub mcnemar_p: f64,
    /// How the walks with the device ended, by failure kind (counts).
    pub device_failures: std::collections::BTreeMap<String, usize>,
}

/// `biped table1 --prosthesis`'s `prosthesis.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PairedStudy {
    /// The controller.
    pub controller: String,
    /// The sample rate \[Hz\] (`None`: continuous).
    pub rate_hz: Option<f64>,
    /// Latency \[samples\].
    pub latency: usize,
    /// The ratings.
    pub limits: String,
    /// Seed.
    pub seed: u64,
    /// Steps a walk must complete.
    pub steps: usize,
    /// One per subject × version.
    pub cells: Vec<PairedCell>,
}

/// "stance" or "swing".
pub(crate) fn role_word(role: LegRole) -> &'static str {
    biped_prosthesis::role_name(role)
}

/// How a study's walk ended with the device (kept in its record, [`crate::study::WalkLine`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeviceOutcome {
    /// Whether it completed the study's steps.
    pub completed: bool,
    /// Steps completed.
    pub steps_completed: usize,
    /// What ended it: the failure kind, or the controller's or the loop's error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

impl DeviceOutcome {
    /// The outcome of a walk with the device.
    pub fn of(
        walk: Result<biped_prosthesis::DeviceWalk, biped_prosthesis::ExecutionError>,
    ) -> Self {
        match walk {
            Ok(w) => DeviceOutcome {
                completed: w.walk.record.outcome == WalkOutcome::Completed,
                steps_completed: w.walk.record.steps.len(),
                failure: match w.walk.record.outcome {
                    WalkOutcome::Completed => None,
                    WalkOutcome::Fell { failure, .. } => Some(format!("{failure:?}")),
                },
            },
            Err(e) => DeviceOutcome {
                completed: false,
                steps_completed: 0,
                failure: Some(e.to_string()),
            },
        }
    }
}

/// A paired cell from its pairs (intact completed, with the device completed, the device's
/// failure).
fn cell(subject: Subject, version: Version, pairs: &[(bool, bool, Option<String>)]) -> PairedCell {
    let count =
        |f: fn(&(bool, bool, Option<String>)) -> bool| pairs.iter().filter(|p| f(p)).count();
    let both = count(|p| p.0 && p.1);
    let only_intact = count(|p| p.0 && !p.1);
    let only_device = count(|p| !p.0 && p.1);
    let neither = count(|p| !p.0 && !p.1);
    let mut failures = std::collections::BTreeMap::new();
    for k in pairs.iter().filter_map(|p| p.2.clone()) {
        *failures.entry(k).or_insert(0) += 1;
    }
    let sims = pairs.len();
    let intact_completed = both + only_intact;
    let device_completed = both + only_device;
    PairedCell {
        subject,
        version,
        sims,
        intact_completed,
        intact_completed_95: wilson_interval(intact_completed, sims, Z_95),
        device_completed,
        device_completed_95: wilson_interval(device_completed, sims, Z_95),
        both,
        only_intact,
        only_device,
        neither,
        mcnemar_p: mcnemar_exact(only_intact, only_device),
        device_failures: failures,
    }
}

/// The paired study of a study with a device, from its walks' records (each holds the intact
/// walk's outcome and the device's on the same stream): `None` for a study without a device.
pub fn paired_from_lines(
    spec: &crate::study::StudySpec,
    lines: &[crate::study::WalkLine],
) -> Option<PairedStudy> {
    let device = spec.prosthesis.as_ref()?;
    let controller = Bundled::load(&device.controller)
        .map(|c| c.name().to_string())
        .unwrap_or_else(|_| device.controller.clone());
    let mut cells = Vec::new();
    for &subject in &spec.subjects {
        for &version in &spec.versions {
            let pairs: Vec<(bool, bool, Option<String>)> = lines
                .iter()
                .filter(|l| l.subject == subject && l.version == version)
                .map(|l| {
                    let d = l.device.as_ref();
                    (
                        l.completed,
                        d.is_some_and(|d| d.completed),
                        d.and_then(|d| d.failure.clone())
                            .or_else(|| d.is_none().then(|| "not walked".to_string())),
                    )
                })
                .collect();
            cells.push(cell(subject, version, &pairs));
        }
    }
    Some(PairedStudy {
        controller,
        rate_hz: device.rate_hz,
        latency: device.latency,
        limits: device.limits.clone(),
        seed: spec.seed,
        steps: spec.steps,
        cells,
    })
}

/// The exact two-sided McNemar p for discordant counts `b` and `c`: twice the binomial(b + c,
/// ½) tail at min(b, c), at most 1 (1 with no discordant pairs).
pub fn mcnemar_exact(b: usize, c: usize) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    let k = b.min(c);
    // Σ_{i ≤ k} C(n, i) / 2ⁿ, in logs so that large n stay finite.
    let ln_half_n = -(n as f64) * std::f64::consts::LN_2;
    let mut ln_c = 0.0; // ln C(n, 0)
    let mut tail = 0.0;
    for i in 0..=k {
        if i > 0 {
            ln_c += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        tail += (ln_c + ln_half_n).exp();
    }
    (2.0 * tail).min(1.0)
}

/// The paired study a study folder holds (`prosthesis.json`), if it has one.
pub fn read_paired(dir: &Path) -> Result<Option<PairedStudy>, LabError> {
    let path = dir.join("prosthesis.json");
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).map_err(|e| LabError::Read {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| LabError::Read {
            path: path.display().to_string(),
            reason: e.to_string(),
        })
}

/// The section of `report.md`: the paired table, per subject and version.
pub fn report_section(p: &PairedStudy) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let rate = p
        .rate_hz
        .map_or("continuous".to_string(), |r| format!("{r} Hz"));
    let _ = writeln!(
        s,
        "\n## With the prosthesis `{}` ({rate}, latency {}, limits {})\n",
        p.controller, p.latency, p.limits
    );
    let _ = writeln!(
        s,
        "The same random streams with and without the device on one leg (docs/prosthesis.md): \
         walks completing {} steps, the paired table and the exact McNemar p of the discordant \
         pairs.\n",
        p.steps
    );
    s.push_str("| subject | version | intact | with device | both | only intact | only device | neither | McNemar p | device falls |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for c in &p.cells {
        let falls = c
            .device_failures
            .iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            s,
            "| {} | {} | {}/{} | {}/{} | {} | {} | {} | {} | {:.4} | {} |",
            c.subject.name(),
            c.version,
            c.intact_completed,
            c.sims,
            c.device_completed,
            c.sims,
            c.both,
            c.only_intact,
            c.only_device,
            c.neither,
            c.mcnemar_p,
            falls
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mcnemar_exact_matches_the_binomial_tail() {
        assert_eq!(mcnemar_exact(0, 0), 1.0);
        // b = 0, c = 5: 2 · (1/32) = 0.0625.
        assert!((mcnemar_exact(0, 5) - 0.0625).abs() < 1e-15);
        assert!((mcnemar_exact(5, 0) - 0.0625).abs() < 1e-15);
        // b = 1, c = 9: 2 · (1 + 10) / 1024.
        assert!((mcnemar_exact(1, 9) - 22.0 / 1024.0).abs() < 1e-15);
        assert_eq!(mcnemar_exact(3, 3), 1.0);
        // Large counts stay finite and symmetric.
        let p = mcnemar_exact(400, 600);
        assert!(p > 0.0 && p < 1e-9 && p == mcnemar_exact(600, 400));
    }

    #[test]
    fn the_symmetry_index_is_zero_for_equal_legs_and_signed() {
        assert_eq!(symmetry_index(0.5, 0.5), 0.0);
        assert!(symmetry_index(0.6, 0.5) > 0.0);
        assert!((symmetry_index(0.6, 0.4) - 40.0).abs() < 1e-12);
    }
}
