//! `biped variability calibrate` and `biped variability tune`: the kinematic calibration of the
//! variability magnitudes and the λ procedure of Table II, as tables.

use crate::LabError;
use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_variability::calibrate::{CommandedSteps, JointSd, TARGET_SD_DEG, calibrate, measure};
use biped_variability::tuning::{LambdaTrial, choose, lambda_grid, trial};
use biped_variability::walk::Walkable;
use biped_variability::{VariabilityModel, Version};
use rayon::prelude::*;
use serde::Serialize;

/// The kinematic stride-to-stride SDs of the shipped versions, and the multipliers that would
/// bring version 1 to the targets (1.000 when the shipped calibration holds).
#[derive(Debug, Serialize)]
pub struct CalibrationReport {
    /// Subject whose mean motion carries the curves.
    pub subject: Subject,
    /// Whether the curves are the two-domain gait's single support (docs/double-support.md).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub double_support: bool,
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

/// Measure the shipped versions of `subject` over `strides` strides with `seed`, on the bundled
/// single-support gait or, with `double_support`, on the bundled two-domain gait's single
/// support.
pub fn calibration(
    subject: Subject,
    strides: usize,
    seed: u64,
    double_support: bool,
) -> Result<CalibrationReport, LabError> {
    if strides < 2 {
        return Err(LabError::Usage(format!(
            "`--strides {strides}`: at least 2 strides are needed for an SD"
        )));
    }
    let f: CommandedSteps = if double_support {
        (&crate::two_domain::bundled_gait(subject)?).into()
    } else {
        (&Gait::bundled(subject)?).into()
    };
    let mut versions = Vec::new();
    for v in Version::VARIABILITY {
        versions.push((v, measure(f, &VariabilityModel::bundled(v)?, strides, seed)));
    }
    let (multipliers, _) = calibrate(
        f,
        &VariabilityModel::bundled(Version::V1)?,
        strides,
        seed,
        3,
    );
    Ok(CalibrationReport {
        subject,
        double_support,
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
    /// Whether it walks the two-domain gait (docs/double-support.md).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub double_support: bool,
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
/// results do not depend on it), on the bundled single-support gait or, with
/// `double_support`, the bundled two-domain gait.
pub fn tuning(
    subject: Subject,
    sims: usize,
    steps: usize,
    seed: u64,
    threads: usize,
    double_support: bool,
) -> Result<TuningReport, LabError> {
    if sims == 0 || steps == 0 {
        return Err(LabError::Usage(format!(
            "`--sims {sims}`, `--steps {steps}`: both must be at least 1"
        )));
    }
    let trials = if double_support {
        tuning_on(
            &crate::two_domain::bundled_gait(subject)?,
            sims,
            steps,
            seed,
            threads,
        )?
    } else {
        tuning_on(&Gait::bundled(subject)?, sims, steps, seed, threads)?
    };
    let chosen = choose(&trials).cloned();
    Ok(TuningReport {
        subject,
        double_support,
        sims,
        steps,
        seed,
        trials,
        chosen,
    })
}

/// Every pair of the λ grid walked on `f`.
fn tuning_on<G: Walkable + Sync>(
    f: &G,
    sims: usize,
    steps: usize,
    seed: u64,
    threads: usize,
) -> Result<Vec<LambdaTrial>, LabError> {
    let model = VariabilityModel::bundled(Version::V2)?;
    let pairs: Vec<(f64, f64)> = lambda_grid().collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| LabError::Failed(format!("thread pool: {e}")))?;
    let trials: Vec<LambdaTrial> = pool.install(|| {
        pairs
            .par_iter()
            .map(|&(p, v)| trial(f, &model, p, v, sims, steps, seed))
            .collect()
    });
    Ok(trials)
}

/// `model` with its Fourier terms on `clock` (`--clock`, docs/variability.md "Clock"; `None`:
/// the model's own clock). A walk with a finite double support (`double_support`) runs on the
/// phase only ([`biped_variability::two_domain::check_clock`]): a time clock asked for there is
/// a usage error naming `--clock`.
pub fn with_clock(
    mut model: VariabilityModel,
    clock: Option<biped_variability::model::Clock>,
    double_support: bool,
) -> Result<VariabilityModel, LabError> {
    if let Some(c) = clock {
        model.clock = c;
        if double_support {
            biped_variability::two_domain::check_clock(&model).map_err(|e| {
                LabError::Usage(format!(
                    "`--clock {}` with `--double-support`: {e}",
                    clock_name(c)
                ))
            })?;
        }
    }
    Ok(model)
}

/// Refuse `--clock` `clock` for a walk with a finite double support unless it is the phase
/// (the refusal of [`with_clock`], for walks without a variability model too).
pub fn check_clock_flag(
    clock: Option<biped_variability::model::Clock>,
    double_support: bool,
) -> Result<(), LabError> {
    match clock {
        Some(c) if double_support && !c.is_phase() => {
            let model = biped_variability::Preset::DEFAULT.model(Version::V1)?;
            with_clock(model, Some(c), true).map(|_| ())
        }
        _ => Ok(()),
    }
}

/// The `--clock` value of `clock`: `phase` or `time`.
pub fn clock_name(clock: biped_variability::model::Clock) -> &'static str {
    match clock {
        biped_variability::model::Clock::Phase => "phase",
        biped_variability::model::Clock::Time => "time",
    }
}

/// The clock a study over `versions` of `preset` records for `--clock clock`: `None` when
/// none is given or every version's model already runs on it (so that `--clock phase` is the
/// default study, with the default study's identity), else `Some(clock)`.
pub fn clock_override(
    preset: biped_variability::Preset,
    versions: &[Version],
    clock: Option<biped_variability::model::Clock>,
) -> Result<Option<biped_variability::model::Clock>, LabError> {
    let Some(c) = clock else {
        return Ok(None);
    };
    for &v in versions.iter().filter(|v| !v.is_periodic()) {
        if preset.model(v)?.clock != c {
            return Ok(Some(c));
        }
    }
    Ok(None)
}
