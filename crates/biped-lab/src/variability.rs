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

/// The calibration as a Markdown table.
pub fn render_calibration(r: &CalibrationReport) -> String {
    let mut out = format!(
        "Kinematic stride-to-stride SD (mean over the gait cycle), {:?} subject, {} strides, seed {}\n\n\
         | version | hip [deg] | knee [deg] | ankle [deg] |\n|---|---|---|---|\n",
        r.subject, r.strides, r.seed
    );
    for (v, sds) in &r.versions {
        let cells: Vec<String> = sds
            .iter()
            .map(|j| format!("{:.2}", j.mean_sd_deg))
            .collect();
        out += &format!("| {v} | {} |\n", cells.join(" | "));
    }
    if let Some((_, sds)) = r.versions.first() {
        let ranges: Vec<String> = sds
            .iter()
            .map(|j| format!("{}–{}", j.human_range_deg.0, j.human_range_deg.1))
            .collect();
        out += &format!("| human | {} |\n", ranges.join(" | "));
    }
    let t = r.target_sd_deg;
    let e = biped_variability::calibrate::MAGNITUDE_EMPHASIS;
    out += &format!(
        "\nTargets {:.2} / {:.2} / {:.2} deg for version 1 with its magnitudes divided by the emphasis \
         (hip {:.2}, knees {:.2}, ankles {:.2}: the shipped magnitudes are the calibrated ones times it). \
         Multipliers of the magnitudes that reach them: hip {:.3}, knees {:.3}, ankles {:.3} \
         (1.000: the shipped calibration holds).\n",
        t[0], t[1], t[2], e[0], e[1], e[2], r.multipliers[0], r.multipliers[1], r.multipliers[2]
    );
    out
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
        .map_err(|e| LabError::Usage(format!("thread pool: {e}")))?;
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

/// The sweep as a Markdown table.
pub fn render_tuning(r: &TuningReport) -> String {
    let mut out = format!(
        "λ sweep (version 2, the same λ on every joint), {:?} subject, {} walks x {} steps, seed {}\n\
         Criterion: at most {:.0} % of magnitude coefficients at their range limit; among those, \
         the largest RMS coefficient.\n\n\
         | λ_P | λ_V | at range limit | RMS coefficient [deg] | completed | steps | admissible |\n\
         |---|---|---|---|---|---|---|\n",
        r.subject,
        r.sims,
        r.steps,
        r.seed,
        100.0 * biped_variability::tuning::MAX_AT_LIMIT_FRACTION
    );
    for t in &r.trials {
        out += &format!(
            "| {} | {} | {:.2} % | {:.3} | {}/{} | {} | {} |\n",
            t.lambda_p,
            t.lambda_v,
            100.0 * t.at_limit_fraction,
            t.rms_coefficient_deg,
            t.completed,
            t.walks,
            t.steps,
            if t.admissible() { "yes" } else { "no" }
        );
    }
    match &r.chosen {
        Some(t) => out += &format!("\nChosen: λ_P = {}, λ_V = {}\n", t.lambda_p, t.lambda_v),
        None => out += "\nNo pair of the grid is admissible.\n",
    }
    out
}
