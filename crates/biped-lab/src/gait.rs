//! `biped gait design|show` and `biped walk`: the subjects' periodic gaits.

use crate::LabError;
use biped_control::fixture::{self, GaitFixture};
use biped_control::walk::{WalkRecord, walk_periodic};
use biped_hybrid::periodic::Eigenvalue;
use biped_model::Subject;
use serde::Serialize;
use std::path::Path;

/// Design the gaits of `subjects` and write `dir/<subject>.json` atomically (write, then rename).
pub fn design(
    subjects: &[Subject],
    dir: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<GaitFixture>, LabError> {
    std::fs::create_dir_all(dir).map_err(|e| LabError::Write {
        path: dir.display().to_string(),
        reason: e.to_string(),
    })?;
    let mut out = Vec::new();
    for &subject in subjects {
        let start = std::time::Instant::now();
        let f = fixture::design(subject)?;
        let path = dir.join(format!("{}.json", subject.name()));
        let tmp = dir.join(format!(".{}.json.tmp", subject.name()));
        let werr = |e: std::io::Error| LabError::Write {
            path: path.display().to_string(),
            reason: e.to_string(),
        };
        std::fs::write(&tmp, f.to_json()).map_err(werr)?;
        std::fs::rename(&tmp, &path).map_err(werr)?;
        progress(&format!(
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
        out.push(f);
    }
    Ok(out)
}

/// What `biped gait show` prints.
#[derive(Debug, Serialize)]
pub struct GaitReport {
    /// Subject.
    pub subject: Subject,
    /// Post-impact fixed point.
    pub fixed_point: FixedPoint,
    /// Speed [m/s].
    pub speed: f64,
    /// Stride period [s].
    pub stride_period: f64,
    /// Step period [s].
    pub step_period: f64,
    /// Step length [m].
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
    /// RMS hip and knee angle error against the reference [deg].
    pub hip_knee_rms_deg: f64,
    /// Relative speed error.
    pub speed_relative: f64,
    /// Relative stride-period error.
    pub stride_period_relative: f64,
}

/// Read a subject's gait.
pub fn show(subject: Subject, dir: Option<&Path>) -> Result<GaitReport, LabError> {
    let f = match dir {
        Some(d) => GaitFixture::load(d, subject)?,
        None => GaitFixture::bundled(subject)?,
    };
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
    })
}

/// A walk of the periodic gait.
#[derive(Debug, Serialize)]
pub struct WalkReport {
    /// Subject.
    pub subject: Subject,
    /// `periodic`.
    pub version: &'static str,
    /// Steps requested.
    pub steps_requested: usize,
    /// The walk.
    #[serde(flatten)]
    pub walk: WalkRecord,
}

/// Walk the periodic gait of `subject` for `steps` steps.
pub fn walk(subject: Subject, steps: usize, dir: Option<&Path>) -> Result<WalkReport, LabError> {
    let f = match dir {
        Some(d) => GaitFixture::load(d, subject)?,
        None => GaitFixture::bundled(subject)?,
    };
    Ok(WalkReport {
        subject,
        version: "periodic",
        steps_requested: steps,
        walk: walk_periodic(&f, steps),
    })
}
