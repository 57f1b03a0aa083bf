//! Gaits with a finite double support (docs/double-support.md): their design into gait files,
//! what a file says, periodic walks, the constrained dynamics at one state (`biped eom
//! --double-support`), and the figure of the vertical ground reaction over the stride.

use crate::LabError;
use crate::figures::Figures;
use crate::input::{check_finite, vector};
use crate::progress::Progress;
use biped_control::human::design::two_domain::{
    DoubleSupportSettings, design_two_domain, two_domain_design_settings,
};
use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
use biped_control::human::reference::{DORSCHKY_P01_CSV, MeanSdTable, WINTER_CSV};
use biped_control::human::two_domain::{CycleSample, TwoDomainGait};
use biped_control::human::walk::FallDirection;
use biped_hybrid::{FailureKind, StepOptions};
use biped_model::{AnyModel, Model, Subject};
use biped_plot::{Axis, Figure, Fill, Key, Legend, Panel, Stroke, TickFormat};
use serde::Serialize;
use std::path::Path;

/// Design the two-domain gaits of `subjects` into `dir/double_support/` (about 13 s each).
pub fn design(
    subjects: &[Subject],
    dir: &Path,
    progress: &dyn Progress,
) -> Result<Vec<TwoDomainGaitFixture>, LabError> {
    let folder = dir.join("double_support");
    std::fs::create_dir_all(&folder).map_err(|e| LabError::Write {
        path: folder.display().to_string(),
        reason: e.to_string(),
    })?;
    let mut out = Vec::new();
    for &subject in subjects {
        let start = std::time::Instant::now();
        let f = design_two_domain(
            subject,
            &two_domain_design_settings(),
            &DoubleSupportSettings::default(),
        )
        .map_err(|e| LabError::Failed(e.to_string()))?;
        let path = folder.join(format!("{}.json", subject.name()));
        let text = serde_json::to_string_pretty(&f).expect("a gait file serialises") + "\n";
        crate::store::write_atomic(&path, text)?;
        progress.note(&format!(
            "{}: double support {:.3} of the stride, per-leg peak {:.2} BW, fit {:.2}°, eigenvalue {:.3} ({:.1} s) -> {}",
            subject.name(),
            f.stats.double_support_fraction,
            f.stats.grf_peak_per_leg_bw,
            f.stats.fit_rms_deg,
            f.restricted_eigenvalue,
            start.elapsed().as_secs_f64(),
            path.display()
        ));
        out.push(f);
    }
    Ok(out)
}

/// The bundled two-domain gait of `subject` (`fixtures/gaits/double_support/`), ready to walk.
pub fn bundled_gait(subject: Subject) -> Result<TwoDomainGait, LabError> {
    Ok(TwoDomainGaitFixture::bundled(subject)?.gait()?)
}

/// The two-domain gait file of `subject`: from `dir/double_support/` or the bundled one.
pub fn show(subject: Subject, dir: Option<&Path>) -> Result<TwoDomainGaitFixture, LabError> {
    Ok(match dir {
        Some(dir) => TwoDomainGaitFixture::load(dir, subject)?,
        None => TwoDomainGaitFixture::bundled(subject)?,
    })
}

/// One step of a two-domain walk.
#[derive(Clone, Debug, Serialize)]
pub struct TwoDomainWalkStep {
    /// Step duration, heel strike to heel strike \[s\].
    pub duration: f64,
    /// Its double support \[s\].
    pub double_support: f64,
    /// Its single support \[s\].
    pub single_support: f64,
    /// Progression over the step \[m\].
    pub advance: f64,
    /// Mean speed \[m/s\].
    pub speed: f64,
}

/// How a two-domain walk ended.
#[derive(Clone, Debug, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TwoDomainWalkOutcome {
    /// Every requested step.
    Completed,
    /// A step failed.
    Fell {
        /// Zero-based index of the failed step.
        step: usize,
        /// Its kind.
        failure: FailureKind,
        /// The direction of the fall.
        direction: FallDirection,
        /// What happened.
        reason: String,
    },
}

/// A periodic walk of a two-domain gait (`biped walk --double-support`).
#[derive(Clone, Debug, Serialize)]
pub struct TwoDomainWalkReport {
    /// Subject.
    pub subject: Subject,
    /// The gait's periodic step \[s\].
    pub periodic_step: f64,
    /// Steps asked for.
    pub steps_requested: usize,
    /// The steps.
    pub steps: Vec<TwoDomainWalkStep>,
    /// How it ended.
    pub outcome: TwoDomainWalkOutcome,
}

/// Walk the periodic two-domain gait of `subject` for `steps` steps at integration tolerance
/// `tolerance`; with `trajectories`, each step's samples (100 per step) with both feet's forces.
pub fn walk(
    subject: Subject,
    steps: usize,
    tolerance: f64,
    dir: Option<&Path>,
    trajectories: Option<&mut Vec<Vec<CycleSample>>>,
) -> Result<TwoDomainWalkReport, LabError> {
    let file = show(subject, dir)?;
    let gait = file.gait()?;
    let mut opts = StepOptions::default();
    opts.integrator.rtol = tolerance;
    opts.integrator.atol = tolerance;
    let walked = match trajectories {
        Some(out) => {
            let (w, recorded) = gait.walk_recorded(steps, &opts, TRAJECTORY_SAMPLES);
            *out = recorded;
            w
        }
        None => gait.walk(steps, &opts),
    };
    let records = walked
        .steps
        .iter()
        .map(|s| TwoDomainWalkStep {
            duration: s.duration(),
            double_support: s.double_support_duration,
            single_support: s.single_support_duration,
            advance: s.advance,
            speed: s.speed(),
        })
        .collect::<Vec<_>>();
    let outcome = match walked.failure {
        None => TwoDomainWalkOutcome::Completed,
        Some(f) => TwoDomainWalkOutcome::Fell {
            step: records.len(),
            failure: f.kind(),
            direction: FallDirection::of(f.kind()),
            reason: f.to_string(),
        },
    };
    Ok(TwoDomainWalkReport {
        subject,
        periodic_step: file.step_period,
        steps_requested: steps,
        steps: records,
        outcome,
    })
}

/// Samples per step of a recorded two-domain walk.
pub const TRAJECTORY_SAMPLES: usize = 100;

/// The constrained dynamics of the human model with both feet on the ground at one state
/// (`biped eom --double-support`).
#[derive(Clone, Debug, Serialize)]
pub struct DoubleSupportEom {
    /// Model name.
    pub model: &'static str,
    /// q.
    pub q: Vec<f64>,
    /// q̇.
    pub dq: Vec<f64>,
    /// Joint torques u = (Γ₂ … Γ₆) \[N·m\].
    pub u: Vec<f64>,
    /// q̈ with both feet rolling without slip.
    pub qdd: Vec<f64>,
    /// The ground's force on the stance foot, (tangential, normal) \[N\].
    pub force_stance: [f64; 2],
    /// The ground's force on the other foot, (tangential, normal) \[N\].
    pub force_other: [f64; 2],
}

/// [`DoubleSupportEom`] at (q, q̇) under torques `u` (default zero) for the human model of
/// `subject` or of `params`. An output that overflows names the input that caused it.
pub fn eom(
    q: &[f64],
    dq: &[f64],
    u: Option<&[f64]>,
    params: Option<&Path>,
    subject: Option<Subject>,
) -> Result<DoubleSupportEom, LabError> {
    let torques = match u {
        Some(u) => vector::<5>("u", "human6", u)?,
        None => nalgebra::SVector::<f64, 5>::zeros(),
    };
    crate::eom::run_naming_input(
        biped_model::ModelName::Human6,
        q,
        dq,
        params,
        subject,
        |model, q, dq| {
            let AnyModel::Human6(model) = model else {
                return Err(LabError::Usage(
                    "`--double-support` is for `--model human6`".to_string(),
                ));
            };
            let q = vector::<6>("q", "human6", q)?;
            let dq = vector::<6>("dq", "human6", dq)?;
            let gamma =
                nalgebra::SVector::<f64, 6>::from_fn(
                    |i, _| if i == 0 { 0.0 } else { torques[i - 1] },
                );
            let ds = model.double_support_dynamics(&q, &dq, &gamma).ok_or_else(|| {
                LabError::Failed(
                    "the double-support dynamics are singular at this state (mass matrix or the two contacts' coupling)"
                        .to_string(),
                )
            })?;
            let total = model.ground_reaction(&q, &dq, &ds.qdd);
            let stance = total - ds.second_foot_force;
            let r = DoubleSupportEom {
                model: "human6",
                q: q.iter().copied().collect(),
                dq: dq.iter().copied().collect(),
                u: torques.iter().copied().collect(),
                qdd: ds.qdd.iter().copied().collect(),
                force_stance: [stance.x, stance.y],
                force_other: [ds.second_foot_force.x, ds.second_foot_force.y],
            };
            check_finite("qdd", &r.qdd)?;
            check_finite("force_stance", &r.force_stance)?;
            check_finite("force_other", &r.force_other)?;
            Ok(r)
        },
    )
}

/// The vertical ground reaction over the stride of the two-domain gait of `subject`, per leg
/// and in total, against Winter's and Dorschky P01's per-leg mean ± SD, written as
/// `dir/{stem}.svg` (and PNG by `figures`).
pub fn grf_figure(
    subject: Subject,
    gaits: Option<&Path>,
    dir: &Path,
    stem: &str,
    figures: Figures,
) -> Result<(), LabError> {
    let file = show(subject, gaits)?;
    let gait = file.gait()?;
    let (step, samples) = gait
        .sample_cycle(200, &StepOptions::default())
        .map_err(|e| LabError::Failed(format!("the periodic cycle: {e}")))?;
    let weight = gait.model.total_mass() * gait.model.gravity_field().norm();
    let period = step.duration();
    // One leg over the stride: its stance (this step), then its trailing double support and
    // swing (the next step, by symmetry the other foot's forces of this one).
    let leg: Vec<(f64, f64)> = samples
        .iter()
        .map(|s| (50.0 * s.t / period, s.stance_force.y / weight))
        .chain(
            samples
                .iter()
                .map(|s| (50.0 + 50.0 * s.t / period, s.other_force.y / weight)),
        )
        .collect();
    let total: Vec<(f64, f64)> = samples
        .iter()
        .map(|s| {
            (
                50.0 * s.t / period,
                (s.stance_force.y + s.other_force.y) / weight,
            )
        })
        .chain(samples.iter().map(|s| {
            (
                50.0 + 50.0 * s.t / period,
                (s.stance_force.y + s.other_force.y) / weight,
            )
        }))
        .collect();
    let adult = |csv: &str| {
        let t = MeanSdTable::parse(csv);
        let (pct, mean, sd) = (
            t.column("gait_cycle_pct"),
            t.column("grf_vertical_bw_mean"),
            t.column("grf_vertical_bw_sd"),
        );
        (0..pct.len())
            .map(|i| (pct[i], mean[i], sd[i]))
            .collect::<Vec<_>>()
    };
    let (winter, p01) = (adult(WINTER_CSV), adult(DORSCHKY_P01_CSV));
    let (w, h) = (760.0, 420.0);
    let mut figure = Figure::new(w, h + 120.0);
    let mut panel = Panel::new(
        60.0,
        40.0,
        w - 80.0,
        h - 60.0,
        Axis::linear("gait cycle [%] (heel strike of this leg at 0)", 0.0, 100.0)
            .ticks_every(10.0)
            .format(TickFormat::Decimals(0)),
        Axis::linear("vertical ground reaction [body weights]", 0.0, 1.6)
            .ticks_every(0.2)
            .grid()
            .format(TickFormat::Decimals(1)),
    )
    .title(format!(
        "{} subject, two-domain gait: double support {:.1} % of the stride each, toe-off at {:.1} %",
        subject.name(),
        100.0 * file.stats.double_support_fraction,
        file.stats.toe_off_percent
    ));
    let (c_winter, c_p01, c_leg, c_total) = ("#555555", "#d62728", "#1f77b4", "#2ca02c");
    for (data, colour) in [(&winter, c_winter), (&p01, c_p01)] {
        panel.band(
            data.iter().map(|&(p, m, s)| (p, m - s, m + s)),
            Fill::new(colour, 0.15),
        );
        panel.line(
            data.iter().map(|&(p, m, _)| (p, m)),
            Stroke::new(colour, 1.5),
        );
    }
    panel.line(total, Stroke::new(c_total, 1.5).dashed("6 4"));
    panel.line(leg, Stroke::new(c_leg, 2.5));
    figure.panel(panel);
    let mut legend = Legend::new(60.0, h + 30.0)
        .columns(2, 330.0)
        .row_height(22.0);
    legend.entry(Key::Line(Stroke::new(c_leg, 2.5)), "model, one leg");
    legend.entry(
        Key::Line(Stroke::new(c_total, 1.5).dashed("6 4")),
        "model, both legs together",
    );
    legend.entry(
        Key::Patch(Fill::new(c_p01, 0.4)),
        "adult (Dorschky et al. 2019, P01): mean ± SD",
    );
    legend.entry(
        Key::Patch(Fill::new(c_winter, 0.4)),
        "adults (Winter 1991): mean ± SD",
    );
    figure.legend(legend);
    std::fs::create_dir_all(dir).map_err(|e| LabError::Write {
        path: dir.display().to_string(),
        reason: e.to_string(),
    })?;
    figures.write(dir, stem, &figure.to_svg())
}
