//! `biped variability calibrate` and `biped variability tune`: the kinematic calibration of the
//! variability magnitudes and the λ procedure of Table II, as tables.

use crate::LabError;
use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_variability::calibrate::{JointSd, TARGET_SD_DEG, calibrate, measure};
use biped_variability::tuning::{LAMBDA_P_GRID, LAMBDA_V_GRID, LambdaTrial, choose, trial};
use biped_variability::{VariabilityModel, Version};
use rayon::prelude::*;
use serde::Serialize;

/// The kinematic stride-to-stride SDs of the shipped versions, and the multipliers that would
/// bring version 1 to the targets (1.000 when the shipped calibration holds).
#[derive(Debug, Serialize)]
pub struct CalibrationReport {
    /// Subject whose mean motion carries the curves.
    pub subject: Subject,
    /// Strides measured (after 10 warm-up strides).
    pub strides: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// Target SDs (hip, knee, ankle) \[deg\].
    pub target_sd_deg: [f64; 3],
    /// Per version (1, 2, 3): the SDs of hip, knee, ankle.
    pub versions: Vec<(Version, Vec<JointSd>)>,
    /// Multipliers of the hip, knee and ankle magnitudes that bring version 1 to the targets.
    pub multipliers: [f64; 3],
}

/// Measure the shipped versions of `subject` over `strides` strides with `seed`.
pub fn calibration(
    subject: Subject,
    strides: usize,
    seed: u64,
) -> Result<CalibrationReport, LabError> {
    if strides < 2 {
        return Err(LabError::Usage(format!(
            "`--strides {strides}`: at least 2 strides are needed for an SD"
        )));
    }
    let f = Gait::bundled(subject)?;
    let mut versions = Vec::new();
    for v in Version::VARIABILITY {
        versions.push((
            v,
            measure(&f, &VariabilityModel::bundled(v)?, strides, seed),
        ));
    }
    let (multipliers, _) = calibrate(
        &f,
        &VariabilityModel::bundled(Version::V1)?,
        strides,
        seed,
        3,
    );
    Ok(CalibrationReport {
        subject,
        strides,
        seed,
        target_sd_deg: TARGET_SD_DEG,
        versions,
        multipliers,
    })
}

/// The λ sweep of Table II and the pair its criterion chooses.
#[derive(Debug, Serialize)]
pub struct TuningReport {
    /// Subject the sweep walks.
    pub subject: Subject,
    /// Walks per pair.
    pub sims: usize,
    /// Steps per walk.
    pub steps: usize,
    /// Seed.
    pub seed: u64,
    /// Every pair of the grid.
    pub trials: Vec<LambdaTrial>,
    /// The chosen pair, if any is admissible.
    pub chosen: Option<LambdaTrial>,
}

/// Sweep the λ grid on version 2 of `subject` (walks in parallel on `threads`, 0 = all cores;
/// results do not depend on it).
pub fn tuning(
    subject: Subject,
    sims: usize,
    steps: usize,
    seed: u64,
    threads: usize,
) -> Result<TuningReport, LabError> {
    if sims == 0 || steps == 0 {
        return Err(LabError::Usage(format!(
            "`--sims {sims}`, `--steps {steps}`: both must be at least 1"
        )));
    }
    let f = Gait::bundled(subject)?;
    let model = VariabilityModel::bundled(Version::V2)?;
    let pairs: Vec<(f64, f64)> = LAMBDA_P_GRID
        .iter()
        .flat_map(|&p| LAMBDA_V_GRID.iter().map(move |&v| (p, v)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| LabError::Failed(format!("thread pool: {e}")))?;
    let trials: Vec<LambdaTrial> = pool.install(|| {
        pairs
            .par_iter()
            .map(|&(p, v)| trial(&f, &model, p, v, sims, steps, seed))
            .collect()
    });
    let chosen = choose(&trials).cloned();
    Ok(TuningReport {
        subject,
        sims,
        steps,
        seed,
        trials,
        chosen,
    })
}
