//! `biped gait design|show` and `biped walk`: the subjects' periodic gaits.

use crate::LabError;
use crate::progress::Progress;
use biped_control::human::fixture::GaitFixture;
use biped_control::human::walk::{StepTrajectory, WalkRecord};
use biped_hybrid::periodic::Eigenvalue;
use biped_model::Subject;
use biped_variability::{Preset, Version};
use serde::Serialize;
use std::path::Path;

/// Design the gaits of `subjects` and write `dir/<subject>.json` atomically (write, then
/// rename); `progress` receives a line per gait designed and advances per gait.
pub fn design(
    subjects: &[Subject],
    dir: &Path,
    progress: &dyn Progress,
) -> Result<Vec<GaitFixture>, LabError> {
    std::fs::create_dir_all(dir).map_err(|e| LabError::Write {
        path: dir.display().to_string(),
        reason: e.to_string(),
    })?;
    let mut out = Vec::new();
    for &subject in subjects {
        let start = std::time::Instant::now();
        let f = biped_control::human::design::design(subject)?;
        let path = dir.join(format!("{}.json", subject.name()));
        crate::study::write_atomic(&path, f.to_json())?;
        progress.note(&format!(
            "{}: speed {:.4} m/s, stride {:.4} s, fit {:.2} deg, |lambda|max {:.4}, {} iterations, {:.1} s -> {}",
            subject.name(),
            f.speed,
            f.stride_period,
            f.fit_rms_deg,
            f.eigenvalues.first().map_or(f64::NAN, Eigenvalue::modulus),
            f.iterations,
            start.elapsed().as_secs_f64(),
            path.display()
        ));
        progress.advance();
        out.push(f);
    }
    Ok(out)
}

/// The gait of `subject`: `dir/<subject>.json` (read at run time, every field checked) or the
/// bundled fixture compiled into the program.
pub fn load(subject: Subject, dir: Option<&Path>) -> Result<GaitFixture, LabError> {
    load_in(subject, dir, Preset::DEFAULT)
}

/// [`load`], the gait compiled into the program being `preset`'s (`dir`, when given, is read
/// instead).
pub fn load_in(
    subject: Subject,
    dir: Option<&Path>,
    preset: Preset,
) -> Result<GaitFixture, LabError> {
    Ok(match dir {
        Some(d) => GaitFixture::load(d, subject)?,
        None => preset.gait_fixture(subject)?,
    })
}

/// What `biped gait show` prints.
#[derive(Debug, Serialize)]
pub struct GaitReport {
    /// Subject.
    pub subject: Subject,
    /// Post-impact fixed point.
    pub fixed_point: FixedPoint,
    /// Speed \[m/s\].
    pub speed: f64,
    /// Stride period \[s\].
    pub stride_period: f64,
    /// Step period \[s\].
    pub step_period: f64,
    /// Step length \[m\].
    pub step_length: f64,
    /// Full-order Poincaré eigenvalues.
    pub eigenvalues: Vec<Eigenvalue>,
    /// Restricted (zero-dynamics) eigenvalue.
    pub restricted_eigenvalue: f64,
    /// Fit errors.
    pub fit_errors: FitErrors,
    /// Targets.
    pub target_speed: f64,
    /// Targets.
    pub target_stride_period: f64,
    /// θ⁺, θ⁻.
    pub theta: [f64; 2],
    /// Bézier coefficients, one row per output q2…q6.
    pub alpha: Vec<Vec<f64>>,
    /// Robustness to a late touchdown (design constraint): the normal force at the start of the
    /// step after a touchdown `late_touchdown_shift` late in phase \[body weights\] (`None` if
    /// that state does not exist).
    pub late_touchdown_normal: Option<f64>,
    /// The shift in phase of that touchdown.
    pub late_touchdown_shift: f64,
    /// Energy margin of the periodic step on its zero dynamics (docs/control.md, "Energy
    /// margin"): the fraction of the starting kinetic energy left at the top of the barrier.
    pub energy_margin: Option<f64>,
    /// Push-off: the stance ankle's positive work over the last fifth of the periodic step on
    /// its zero dynamics \[J/kg\] (the design bound `min_push_off_work`).
    pub push_off_work_j_per_kg: Option<f64>,
}

/// Post-impact state.
#[derive(Debug, Serialize)]
pub struct FixedPoint {
    /// q⁺.
    pub q: Vec<f64>,
    /// q̇⁺.
    pub dq: Vec<f64>,
}

/// Fit of the gait to its targets.
#[derive(Debug, Serialize)]
pub struct FitErrors {
    /// RMS hip and knee angle error against the reference \[deg\].
    pub hip_knee_rms_deg: f64,
    /// Relative speed error.
    pub speed_relative: f64,
    /// Relative stride-period error.
    pub stride_period_relative: f64,
}

/// Read a subject's gait.
pub fn show(subject: Subject, dir: Option<&Path>) -> Result<GaitReport, LabError> {
    let f = load(subject, dir)?;
    Ok(GaitReport {
        subject,
        fixed_point: FixedPoint {
            q: f.q_plus.clone(),
            dq: f.dq_plus.clone(),
        },
        speed: f.speed,
        stride_period: f.stride_period,
        step_period: f.step_period,
        step_length: f.step_length,
        eigenvalues: f.eigenvalues.clone(),
        restricted_eigenvalue: f.restricted_eigenvalue,
        fit_errors: FitErrors {
            hip_knee_rms_deg: f.fit_rms_deg,
            speed_relative: f.speed / f.target_speed - 1.0,
            stride_period_relative: f.stride_period / f.target_stride_period - 1.0,
        },
        target_speed: f.target_speed,
        target_stride_period: f.target_stride_period,
        theta: [f.theta_plus, f.theta_minus],
        alpha: f.alpha.clone(),
        late_touchdown_normal: late_touchdown_normal(&f),
        late_touchdown_shift: f.settings.late_touchdown_shift,
        energy_margin: f.gait().ok().and_then(|g| g.energy_margin()),
        push_off_work_j_per_kg: push_off(&f),
    })
}

/// The push-off work of `f`'s periodic step on its zero dynamics, per kilogram.
fn push_off(f: &GaitFixture) -> Option<f64> {
    use biped_model::Model;
    let g = f.gait().ok()?;
    let z = biped_control::hzd::zero_dynamics::analyse(
        g.model(),
        &biped_control::hzd::controller::Actuators::human6(),
        &g.shape(),
        &g.q_minus(),
    )
    .ok()?;
    Some(biped_control::human::design::push_off_work(&z.samples) / g.model().total_mass())
}

/// The normal force after a late touchdown of `f`'s design setting, in body weights.
fn late_touchdown_normal(f: &GaitFixture) -> Option<f64> {
    use biped_model::Model;
    let g = f.gait().ok()?;
    let model = g.model();
    let weight = model.total_mass() * model.gravity_field().norm();
    biped_control::human::design::late_touchdown_reaction(
        model,
        &g.shape(),
        &g.q_minus(),
        g.ds_minus(),
        f.settings.late_touchdown_shift,
    )
    .map(|r| r.y / weight)
}

/// A walk of the periodic gait.
#[derive(Debug, Serialize)]
pub struct WalkReport {
    /// Subject.
    pub subject: Subject,
    /// The preset walked (left out of the JSON at its default, `adult`).
    #[serde(skip_serializing_if = "Preset::is_default")]
    pub preset: Preset,
    /// `periodic`.
    pub version: &'static str,
    /// Steps requested.
    pub steps_requested: usize,
    /// The walk.
    #[serde(flatten)]
    pub walk: WalkRecord,
}

/// Walk the periodic gait of `subject` for `steps` steps at integration tolerance `tolerance`
/// (`biped walk --tolerance`, checked by [`crate::limits::tolerance`]) in `preset` (its gait
/// unless `dir` is given, and its step limit), also recording each completed step's trajectory
/// into `trajectories` if given (the Python package's `biped.walk(..., record=True)`,
/// docs/python.md); the steps are the same.
pub fn walk_periodic(
    subject: Subject,
    steps: usize,
    tolerance: f64,
    dir: Option<&Path>,
    preset: Preset,
    trajectories: Option<&mut Vec<StepTrajectory>>,
) -> Result<WalkReport, LabError> {
    let g = load_in(subject, dir, preset)?.gait()?;
    walk_periodic_on(&g, steps, tolerance, preset, trajectories)
}

/// [`walk_periodic`] of the gait `g` (a gait file's, or one designed on the spot:
/// [`heel_toe_gait`]).
pub fn walk_periodic_on(
    g: &biped_control::human::gait::Gait,
    steps: usize,
    tolerance: f64,
    preset: Preset,
    trajectories: Option<&mut Vec<StepTrajectory>>,
) -> Result<WalkReport, LabError> {
    let subject = g.subject();
    let settings = biped_variability::walk::WalkSettings {
        tolerance,
        ..preset.walk()?.apply(Default::default())
    }
    .for_periodic_gait();
    let mut request = biped_variability::walk::WalkSpec::new(g, None, steps).settings(settings);
    request.record_trajectories = trajectories.is_some();
    let mut w = biped_variability::walk::walk(&request);
    if let Some(list) = trajectories {
        list.append(&mut w.trajectories);
    }
    Ok(WalkReport {
        subject,
        preset,
        version: "periodic",
        steps_requested: steps,
        walk: w.record,
    })
}

/// One step of a walk with variability, as `biped walk --version 1|2|3` prints it.
#[derive(Debug, Serialize)]
pub struct VariableStep {
    /// Duration \[s\].
    pub duration: f64,
    /// Step length \[m\].
    pub length: f64,
    /// Speed \[m/s\].
    pub speed: f64,
    /// Phase at the start.
    pub s_plus: f64,
    /// Phase at touchdown.
    pub s_minus: f64,
    /// Energy margin of the step's start on the mean motion's zero dynamics (docs/control.md).
    pub energy_margin: f64,
    /// Largest |magnitude coefficient| drawn for the step \[rad\].
    pub max_magnitude: f64,
}

/// A walk of version 1, 2 or 3.
#[derive(Debug, Serialize)]
pub struct VariableWalkReport {
    /// Subject.
    pub subject: Subject,
    /// The preset walked (left out of the JSON at its default, `adult`).
    #[serde(skip_serializing_if = "Preset::is_default")]
    pub preset: Preset,
    /// Version.
    pub version: Version,
    /// Seed.
    pub seed: u64,
    /// Simulation number (with the subject, the random stream: `sim` in a study's
    /// `walks.jsonl`).
    pub sim: u64,
    /// Whether contact forces were checked.
    pub contact_checks: bool,
    /// Steps requested.
    pub steps_requested: usize,
    /// Completed steps.
    pub steps: Vec<VariableStep>,
    /// How it ended.
    pub outcome: biped_control::human::walk::WalkOutcome,
    /// Every attempted step's draw (s⁺, the Fourier terms ω, a, b and the correction
    /// polynomials), for inspection: one more than the completed steps when the walk fell.
    /// With a finite double support, each single support's draw (from its lift-off).
    pub draws: Vec<biped_variability::generator::StepDraw>,
    /// Walked with a finite double support (`--double-support`; left out of the JSON when not).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub double_support: bool,
    /// Each double support's draw (from its heel strike; empty without double support, and
    /// then left out).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub double_support_draws: Vec<biped_variability::generator::StepDraw>,
}

/// Walk `subject` with variability version `version` in `preset` (its model, its gait unless
/// `dir` is given, and its walk settings over `settings`: [`biped_variability::preset::PresetWalk::apply`]), random stream
/// (`seed`, `subject`, `sim`): the walk of simulation `sim` of this subject and version in a
/// study's `walks.jsonl`, with the study's seed, settings and preset, replays exactly.
/// Each completed step's trajectory goes into `trajectories` if given (the Python package's
/// `biped.walk(..., record=True)`, docs/python.md); the steps are the same. `clock` replaces
/// the model's clock (`biped walk --clock`; `None`: the model's own).
pub fn walk_variable(
    subject: Subject,
    version: Version,
    steps: usize,
    seed: u64,
    sim: u64,
    settings: &biped_variability::walk::WalkSettings,
    dir: Option<&Path>,
    preset: Preset,
    clock: Option<biped_variability::model::Clock>,
    trajectories: Option<&mut Vec<StepTrajectory>>,
) -> Result<VariableWalkReport, LabError> {
    let f = load_in(subject, dir, preset)?.gait()?;
    walk_variable_on(
        &f,
        version,
        steps,
        seed,
        sim,
        settings,
        preset,
        clock,
        trajectories,
    )
}

/// [`walk_variable`] of the gait `f` (a gait file's, or one designed on the spot:
/// [`heel_toe_gait`]), with `preset`'s variability model and walk settings.
#[allow(clippy::too_many_arguments)]
pub fn walk_variable_on(
    f: &biped_control::human::gait::Gait,
    version: Version,
    steps: usize,
    seed: u64,
    sim: u64,
    settings: &biped_variability::walk::WalkSettings,
    preset: Preset,
    clock: Option<biped_variability::model::Clock>,
    trajectories: Option<&mut Vec<StepTrajectory>>,
) -> Result<VariableWalkReport, LabError> {
    let subject = f.subject();
    let model = crate::variability::with_clock(preset.model(version)?, clock, false)?;
    let settings = preset.walk()?.apply(*settings);
    let mut request = biped_variability::walk::WalkSpec::new(f, Some(&model), steps)
        .stream(seed, biped_variability::walk::study_stream(subject, sim))
        .settings(settings);
    request.record_trajectories = trajectories.is_some();
    let mut w = biped_variability::walk::walk(&request);
    if let Some(list) = trajectories {
        list.append(&mut w.trajectories);
    }
    Ok(variable_report(
        subject, preset, version, seed, sim, &settings, steps, w, false,
    ))
}

/// Walk `subject`'s two-domain gait (`fixtures/gaits/double_support/`, docs/double-support.md)
/// with variability version `version`: as [`walk_variable`], with the preset's two-domain
/// variability model ([`Preset::two_domain_model`]), its walk settings and the same random
/// stream. `clock` (`--clock`) may only be the phase: a time clock is a usage error.
#[allow(clippy::too_many_arguments)]
pub fn walk_variable_double_support(
    subject: Subject,
    version: Version,
    steps: usize,
    seed: u64,
    sim: u64,
    settings: &biped_variability::walk::WalkSettings,
    preset: Preset,
    clock: Option<biped_variability::model::Clock>,
) -> Result<VariableWalkReport, LabError> {
    let gait = crate::two_domain::bundled_gait(subject)?;
    let model = crate::variability::with_clock(preset.two_domain_model(version)?, clock, true)?;
    let settings = preset.walk()?.apply(*settings);
    let request = biped_variability::two_domain::TwoDomainWalkSpec::new(&gait, Some(&model), steps)
        .stream(seed, biped_variability::walk::study_stream(subject, sim))
        .settings(settings);
    let w = biped_variability::two_domain::walk_two_domain(&request);
    Ok(variable_report(
        subject, preset, version, seed, sim, &settings, steps, w, true,
    ))
}

#[allow(clippy::too_many_arguments)]
fn variable_report(
    subject: Subject,
    preset: Preset,
    version: Version,
    seed: u64,
    sim: u64,
    settings: &biped_variability::walk::WalkSettings,
    steps: usize,
    w: biped_variability::walk::WalkResult,
    double_support: bool,
) -> VariableWalkReport {
    let steps_out = w
        .record
        .steps
        .iter()
        .zip(&w.draws)
        .map(|(s, d)| VariableStep {
            duration: s.duration,
            length: s.length,
            speed: s.speed,
            s_plus: s.s_plus,
            s_minus: s.s_minus,
            energy_margin: s.energy_margin,
            max_magnitude: d.max_magnitude(),
        })
        .collect();
    VariableWalkReport {
        subject,
        preset,
        version,
        seed,
        sim,
        contact_checks: settings.contact_checks,
        steps_requested: steps,
        steps: steps_out,
        outcome: w.record.outcome,
        draws: w.draws,
        double_support,
        double_support_draws: w.double_support_draws,
    }
}

/// What `biped gait show --foot heel-toe` prints: the subject's single-support gait on the
/// heel-to-toe foot, designed and confirmed on the spot (docs/foot.md, "Gaits on the new foot").
#[derive(Debug, Serialize)]
pub struct HeelToeGaitReport {
    /// Subject.
    pub subject: Subject,
    /// The foot (`heel-to-toe`).
    pub foot: biped_model::Foot,
    /// Post-impact fixed point.
    pub fixed_point: FixedPoint,
    /// Step length \[m\] on the zero dynamics.
    pub step_length: f64,
    /// What the foot does.
    #[serde(flatten)]
    pub stats: biped_control::human::design::heel_toe::HeelToeStats,
}

/// Design and confirm `subject`'s gait on the heel-to-toe foot (about 5 s).
pub fn show_heel_toe(subject: Subject) -> Result<HeelToeGaitReport, LabError> {
    let h = biped_control::human::design::heel_toe::heel_toe_gait(subject)?;
    let (q, dq) = h.gait.fixed_point();
    Ok(HeelToeGaitReport {
        subject,
        foot: biped_model::Foot::HeelToe,
        fixed_point: FixedPoint {
            q: q.iter().copied().collect(),
            dq: dq.iter().copied().collect(),
        },
        step_length: h.designed.step_length,
        stats: h.stats,
    })
}

/// `subject`'s single-support gait on the heel-to-toe foot, designed and confirmed on the spot
/// (about 5 s; docs/foot.md), as walks take it.
pub fn heel_toe_gait(subject: Subject) -> Result<biped_control::human::gait::Gait, LabError> {
    Ok(biped_control::human::design::heel_toe::heel_toe_gait(subject)?.gait)
}
