//! The tuning of λ_P, λ_V (paper Table II) as a reproducible procedure.
//!
//! The paper hand-tuned λ "to keep the magnitude coefficients within their experimental ranges
//! while still allowing appropriate variability" (Sec. III-C), on gaits near the self-selected
//! speed. Written down as a criterion over a grid of (λ_P, λ_V), the same for every joint:
//!
//! 1. *within their ranges*: at most [`MAX_AT_LIMIT_FRACTION`] of all drawn magnitude
//!    coefficients sit at their range limit (where the generator clamps them). Too small a λ
//!    leaves the variability to absorb most of each start-of-step difference, which needs large
//!    coefficients: the growth of version 1;
//! 2. *appropriate variability*: among the admissible pairs, the one with the largest RMS
//!    magnitude coefficient, i.e. the most variability left to h_cV. Too large a λ leaves little.
//!
//! Completion of the walks is reported but is not part of the criterion: the paper's version 2,
//! tuned this way, still fell.

use crate::generator::StepDraw;
use crate::model::VariabilityModel;
use crate::walk::{WalkSpec, Walkable};
use biped_control::human::walk::WalkOutcome;
use serde::Serialize;

/// Largest admissible share of magnitude coefficients at their range limit (1 %).
pub const MAX_AT_LIMIT_FRACTION: f64 = 0.01;
/// The subject the procedure walks (the paper tuned on gaits near the self-selected speed).
pub const TUNING_SUBJECT: biped_model::Subject = biped_model::Subject::Average;
/// Walks per (λ_P, λ_V) pair.
pub const TUNING_WALKS: usize = 10;
/// Steps per walk (Table I's walk length).
pub const TUNING_STEPS: usize = 100;
/// Seed of the walks (the study's default seed).
pub const TUNING_SEED: u64 = 2016;
/// The λ_P values of the sweep.
pub const LAMBDA_P_GRID: [f64; 5] = [0.5, 0.6, 0.7, 0.8, 0.9];
/// The λ_V values of the sweep.
pub const LAMBDA_V_GRID: [f64; 5] = [0.5, 0.7, 0.8, 0.9, 0.95];

/// `model` with λ_P, λ_V set on every joint.
pub fn with_lambda(model: &VariabilityModel, lambda_p: f64, lambda_v: f64) -> VariabilityModel {
    let mut m = model.clone();
    for j in m.joints_mut() {
        j.lambda_p = lambda_p;
        j.lambda_v = lambda_v;
    }
    m
}

/// Magnitude coefficients of one draw: (how many, how many at their range limit, Σ c²).
pub fn coefficient_use(model: &VariabilityModel, draw: &StepDraw) -> (usize, usize, f64) {
    let (mut n, mut at_limit, mut sq) = (0, 0, 0.0);
    for (f, j) in draw.fourier.iter().zip(model.joints()) {
        let limit = j.range_limit(&model.magnitudes);
        for k in 0..f.order {
            for c in [f.a[k], f.b[k]] {
                n += 1;
                sq += c * c;
                if limit > 0.0 && c.abs() >= limit * (1.0 - 1e-12) {
                    at_limit += 1;
                }
            }
        }
    }
    (n, at_limit, sq)
}

/// The walks of one (λ_P, λ_V) pair.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LambdaTrial {
    /// λ_P on every joint.
    pub lambda_p: f64,
    /// λ_V on every joint.
    pub lambda_v: f64,
    /// Walks.
    pub walks: usize,
    /// Walks that completed.
    pub completed: usize,
    /// Steps taken over all walks.
    pub steps: usize,
    /// Magnitude coefficients drawn.
    pub coefficients: usize,
    /// Share of them at their range limit.
    pub at_limit_fraction: f64,
    /// RMS magnitude coefficient \[deg\].
    pub rms_coefficient_deg: f64,
}

impl LambdaTrial {
    /// Whether the trial meets criterion 1.
    pub fn admissible(&self) -> bool {
        self.at_limit_fraction <= MAX_AT_LIMIT_FRACTION
    }
}

/// Walk `sims` walks of `steps` steps (streams (seed, 0..sims)) with λ set on every joint of
/// `model` (a version with the correction polynomial), on a single-support or a two-domain gait.
/// The coefficients counted are those of the draws the generator clamps: every step's of a
/// single-support gait, every single support's of a two-domain gait (the double support's
/// first harmonics are set by continuity and not clamped, docs/double-support.md).
pub fn trial<G: Walkable>(
    gait: &G,
    model: &VariabilityModel,
    lambda_p: f64,
    lambda_v: f64,
    sims: usize,
    steps: usize,
    seed: u64,
) -> LambdaTrial {
    let m = with_lambda(model, lambda_p, lambda_v);
    let (mut completed, mut taken, mut n, mut at_limit, mut sq) = (0, 0, 0, 0, 0.0);
    for index in 0..sims as u64 {
        let w = G::walk(&WalkSpec::new(gait, Some(&m), steps).stream(seed, index));
        if w.record.outcome == WalkOutcome::Completed {
            completed += 1;
        }
        taken += w.record.steps.len();
        for d in &w.draws {
            let (dn, dl, dsq) = coefficient_use(&m, d);
            n += dn;
            at_limit += dl;
            sq += dsq;
        }
    }
    LambdaTrial {
        lambda_p,
        lambda_v,
        walks: sims,
        completed,
        steps: taken,
        coefficients: n,
        at_limit_fraction: at_limit as f64 / n.max(1) as f64,
        rms_coefficient_deg: (sq / n.max(1) as f64).sqrt().to_degrees(),
    }
}

/// Every (λ_P, λ_V) pair of the grid, λ_P-major ([`LAMBDA_P_GRID`] × [`LAMBDA_V_GRID`]).
pub fn lambda_grid() -> impl Iterator<Item = (f64, f64)> {
    LAMBDA_P_GRID
        .iter()
        .flat_map(|&p| LAMBDA_V_GRID.iter().map(move |&v| (p, v)))
}

/// [`trial`] of every pair of [`lambda_grid`] on `gait`, in order (one thread; the program runs
/// the pairs in parallel, with the same results).
pub fn sweep<G: Walkable>(
    gait: &G,
    model: &VariabilityModel,
    sims: usize,
    steps: usize,
    seed: u64,
) -> Vec<LambdaTrial> {
    lambda_grid()
        .map(|(p, v)| trial(gait, model, p, v, sims, steps, seed))
        .collect()
}

/// The pair the criterion chooses: admissible, with the largest RMS coefficient (ties: the
/// first in order). `None` if no pair is admissible.
pub fn choose(trials: &[LambdaTrial]) -> Option<&LambdaTrial> {
    trials.iter().filter(|t| t.admissible()).fold(
        None,
        |best: Option<&LambdaTrial>, t| match best {
            Some(b) if b.rms_coefficient_deg >= t.rms_coefficient_deg => Some(b),
            _ => Some(t),
        },
    )
}
