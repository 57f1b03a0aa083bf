//! Kinematic calibration (docs/variability.md; as the variability's source, ref. \[5\], did): generate
//! many multi-step joint-angle curves from the commanded motion alone, without the dynamics —
//! continuity of angle and velocity enforced across steps through the relabelling — and
//! measure the stride-to-stride SD over the gait cycle of each joint.

use crate::generator::{Generator, StartDifference, StepMotion};
use crate::model::{MAGNITUDE_GROUPS, VariabilityModel};
use biped_control::human::gait::{COEFFS, Gait, OUTPUTS};
use biped_control::human::two_domain::TwoDomainGait;
use biped_control::hzd::bezier::Bezier;
use biped_control::hzd::motion::{CommandedMotion, MeanMotion};
use nalgebra::SVector;
use serde::Serialize;

/// Points per step on the s grid (one gait cycle is two steps).
pub const POINTS_PER_STEP: usize = 26;

/// Human stride-to-stride SD ranges this calibration aims at \[deg\] (docs/variability.md,
/// reconstruction from typical adult values): hip and knee 1.5–2.5°, ankle 1.5–2°.
pub const HUMAN_SD_DEG: [(&str, f64, f64); 3] =
    [("hip", 1.5, 2.5), ("knee", 1.5, 2.5), ("ankle", 1.5, 2.0)];

/// The measured variability of one joint.
#[derive(Clone, Debug, Serialize)]
pub struct JointSd {
    /// Joint (hip, knee, ankle).
    pub joint: &'static str,
    /// Mean over the gait cycle of the stride-to-stride SD \[deg\].
    pub mean_sd_deg: f64,
    /// Largest SD over the cycle \[deg\].
    pub max_sd_deg: f64,
    /// Human range \[deg\].
    pub human_range_deg: (f64, f64),
}

/// Relabel the five outputs at a step change: hip → −hip, knees swap, ankles swap.
fn relabel(y: &SVector<f64, 5>) -> SVector<f64, 5> {
    SVector::<f64, 5>::new(-y[0], y[2], y[1], y[4], y[3])
}

/// What the calibration reads of a gait: the commanded curves of the domain that carries the
/// per-step variability, and that domain's nominal duration T* (the draws' time scale).
#[derive(Clone, Copy, Debug)]
pub struct CommandedSteps {
    /// The mean motion h_cM of single support.
    pub motion: Bezier<OUTPUTS, COEFFS>,
    /// Its nominal duration \[s\].
    pub t_star: f64,
}

impl From<&Gait> for CommandedSteps {
    /// A single-support gait: its curves over the whole step.
    fn from(gait: &Gait) -> Self {
        CommandedSteps {
            motion: gait.motion(),
            t_star: gait.step_period(),
        }
    }
}

impl From<&TwoDomainGait> for CommandedSteps {
    /// A two-domain gait: its single support's curves and duration, on which its walks draw the
    /// generator's terms as a single-support gait's do over the whole step (the double support's
    /// draws are continuous extensions of the same terms, docs/double-support.md).
    fn from(gait: &TwoDomainGait) -> Self {
        CommandedSteps {
            motion: gait.single.motion,
            t_star: gait.step_period - gait.double_support_duration,
        }
    }
}

/// Stride-to-stride SDs of hip (swing half: the hip output q2), knee and ankle of one leg over
/// `strides` kinematic strides of `gait`'s commanded curves.
pub fn measure(
    gait: impl Into<CommandedSteps>,
    model: &VariabilityModel,
    strides: usize,
    seed: u64,
) -> Vec<JointSd> {
    let CommandedSteps { motion, t_star } = gait.into();
    let mean = MeanMotion::new(motion);
    let mut generator = Generator::new(model, t_star, seed, 0);
    let (h0, dh0, _) = mean.eval(0.0);
    // Outputs and slopes at the start of the current step; the periodic start has Δ = 0.
    let (mut y_start, mut dy_start) = (h0, dh0);
    let n = POINTS_PER_STEP;
    // curves[joint][stride][point]: one leg's knee and ankle over a cycle, hip over swing.
    let mut knee = vec![vec![0.0; 2 * n]; strides];
    let mut ankle = vec![vec![0.0; 2 * n]; strides];
    let mut hip = vec![vec![0.0; n]; strides];
    let warmup = 10;
    for step in 0..2 * (strides + warmup) {
        // Kinematically the phase runs at its nominal rate 1/T*, where the two clocks give
        // the same draw and curves (docs/variability.md, "Clock").
        let diff = StartDifference {
            s_plus: 0.0,
            position: y_start - h0,
            velocity: dy_start - dh0,
            phase_rate: 1.0 / t_star,
        };
        let draw = generator.draw(&diff);
        let motion = StepMotion::new(mean, draw, t_star);
        let stride = step / 2;
        let stance = step % 2 == 0; // leg A is the stance leg on even steps
        if stride >= warmup {
            let k = stride - warmup;
            for i in 0..n {
                let s = i as f64 / (n - 1) as f64;
                let (y, _, _) = motion.eval(s);
                let col = if stance { i } else { n + i };
                // Knee flexion is −q3 (stance) / −q4 (swing); ankle q5 / q6.
                knee[k][col] = -(if stance { y[1] } else { y[2] });
                ankle[k][col] = if stance { y[3] } else { y[4] };
                if !stance {
                    hip[k][i] = y[0];
                }
            }
        }
        let (y_end, dy_end, _) = motion.eval(1.0);
        y_start = relabel(&y_end);
        dy_start = relabel(&dy_end);
    }
    let sd_stats = |curves: &Vec<Vec<f64>>| {
        let points = curves[0].len();
        let mut sds = Vec::with_capacity(points);
        for p in 0..points {
            let m = curves.iter().map(|c| c[p]).sum::<f64>() / strides as f64;
            let var = curves.iter().map(|c| (c[p] - m).powi(2)).sum::<f64>()
                / (strides as f64 - 1.0).max(1.0);
            sds.push(var.sqrt().to_degrees());
        }
        let mean = sds.iter().sum::<f64>() / points as f64;
        let max = sds.iter().copied().fold(0.0, f64::max);
        (mean, max)
    };
    let mut out = Vec::new();
    for ((name, lo, hi), curves) in HUMAN_SD_DEG.iter().zip([&hip, &knee, &ankle]) {
        let (mean_sd_deg, max_sd_deg) = sd_stats(curves);
        out.push(JointSd {
            joint: name,
            mean_sd_deg,
            max_sd_deg,
            human_range_deg: (*lo, *hi),
        });
    }
    out
}

/// SD targets of the calibration \[deg\] (hip, knee, ankle): the middle of the human ranges
/// ([`HUMAN_SD_DEG`]).
pub const TARGET_SD_DEG: [f64; 3] = [2.0, 2.0, 1.75];
/// Per-joint emphasis (hip, knee, ankle): the shipped magnitudes are the calibrated ones times
/// these. Chosen by the calibration objective on adult data (docs/calibration.md, sweep 10): the
/// correction keeps only part of version 1's variability, and with the calibrated hip version
/// 3's stride-to-stride hip SD is further below the adult's; 1.3 ranks first among the points
/// whose version-3 walks all walk their 600 strides (1.6 falls in some).
pub const MAGNITUDE_EMPHASIS: [f64; 3] = [1.3, 1.0, 1.0];
/// Strides the shipped calibration measures (after 10 warm-up strides).
pub const CALIBRATION_STRIDES: usize = 400;
/// Seed of the shipped calibration's draws.
pub const CALIBRATION_SEED: u64 = 1;
/// Subject whose mean motion carries the shipped calibration's curves.
pub const CALIBRATION_SUBJECT: biped_model::Subject = biped_model::Subject::Average;

/// Per-joint magnitude multipliers (hip, knee, ankle) that bring the kinematic SDs of `model`,
/// with its magnitudes divided by [`MAGNITUDE_EMPHASIS`], to [`TARGET_SD_DEG`], by fixed-point
/// iteration of `scale ← scale · target/measured` (SDs are close to proportional to the
/// magnitudes). Returns the multipliers (factors of `model`'s magnitudes, emphasis kept) and the
/// final table (of the model without the emphasis). The paper's source calibrated its
/// generator without the correction polynomial (version 1); calibrate that version and apply
/// the multipliers to all three.
pub fn calibrate(
    gait: impl Into<CommandedSteps>,
    model: &VariabilityModel,
    strides: usize,
    seed: u64,
    iterations: usize,
) -> ([f64; 3], Vec<JointSd>) {
    let mut m = model.clone();
    for (joint, group) in m.joints_mut().into_iter().zip(MAGNITUDE_GROUPS) {
        joint.magnitude_scale /= MAGNITUDE_EMPHASIS[group];
    }
    let mut total = [1.0; 3];
    let gait: CommandedSteps = gait.into();
    let mut table = measure(gait, &m, strides, seed);
    for _ in 0..iterations {
        let factors: Vec<f64> = table
            .iter()
            .zip(TARGET_SD_DEG)
            .map(|(j, t)| {
                if j.mean_sd_deg > 0.0 {
                    t / j.mean_sd_deg
                } else {
                    1.0
                }
            })
            .collect();
        m.scale_magnitudes([factors[0], factors[1], factors[2]]);
        for (t, f) in total.iter_mut().zip(&factors) {
            *t *= f;
        }
        table = measure(gait, &m, strides, seed);
    }
    (total, table)
}
