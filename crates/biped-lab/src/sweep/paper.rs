//! The measures of the paper's own statements about its results (`fixtures/paper_objective.toml`,
//! docs/calibration.md "The paper objective"), computed from a point's pooled Table I walks and
//! its version-3 human-likeness walks.
//!
//! Every measure is one number per point (pooled over the seeds and, where the statement is
//! about all subjects, counted over them), named as the objective names it; a measure that has
//! nothing to measure (no falls to classify) is `None`.

use super::record::SubjectMeasures;
use crate::adult;
use crate::human_likeness::HumanLikeness;
use crate::study::{WalkLine, version3_temporal};
use biped_control::human::targets::HumanReference;
use biped_model::Subject;
use biped_variability::Version;
use std::collections::BTreeMap;

/// A fall counts as "within ten steps" when it completed fewer than this many steps.
pub const EARLY_FALL_STEPS: usize = 10;
/// Fig. 2's band: the adult mean ± this many of its between-subject SDs.
pub const FIG2_BAND_SDS: f64 = 2.0;

fn mean(x: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (s, n) = x
        .into_iter()
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| s / n as f64)
}

/// Dorschky P01's stride-period SD \[s\]: the experimental row of Table III with a stride SD at a
/// self-selected speed.
pub fn experimental_stride_sd() -> f64 {
    adult::AdultReference::bundled()
        .adult
        .iter()
        .find(|a| a.name.contains("Dorschky"))
        .and_then(|a| a.stride_period_sd)
        .expect("fixtures/adult_reference.toml has Dorschky P01's stride SD")
}

/// Growth of a fallen walk's magnitude coefficients: the mean of the largest |coefficient| of
/// its last two attempted steps over that of its first (`None` for a walk of fewer than three
/// attempted steps, which has no "before" to grow from).
fn growth(line: &WalkLine) -> Option<f64> {
    let m = &line.magnitudes;
    if m.len() < 3 || !(m[0] > 0.0) {
        return None;
    }
    Some(0.5 * (m[m.len() - 1] + m[m.len() - 2]) / m[0])
}

/// Fraction of the 101 cycle points where `model` (deg) lies inside `adult`'s mean ± 2 SD.
fn inside_band(model: &[f64], curve: &adult::AdultCurve) -> Option<f64> {
    if model.len() < 2 || curve.percent.len() < 2 {
        return None;
    }
    let n = model.len();
    let at = |p: f64, v: &[f64]| {
        let x = &curve.percent;
        let i = x.partition_point(|&a| a < p).clamp(1, x.len() - 1);
        let w = ((p - x[i - 1]) / (x[i] - x[i - 1])).clamp(0.0, 1.0);
        v[i - 1] * (1.0 - w) + v[i] * w
    };
    let inside = model
        .iter()
        .enumerate()
        .filter(|(k, y)| {
            let p = 100.0 * *k as f64 / (n - 1) as f64;
            let (m, sd) = (at(p, &curve.mean), at(p, &curve.sd));
            (**y - m).abs() <= FIG2_BAND_SDS * sd
        })
        .count();
    Some(inside as f64 / n as f64)
}

/// The paper measures of a point: `lines` are its Table I walks at every seed, `periodic` its
/// periodic gaits' speeds \[m/s\] (those walked: single- or two-domain), `average_walk` the
/// average subject's version-3 human-likeness walk (Fig. 2's subject).
/// The measures are named and explained in `fixtures/paper_objective.toml`.
pub fn measures(
    lines: &[WalkLine],
    periodic: &[(Subject, f64)],
    average_walk: Option<&HumanLikeness>,
) -> BTreeMap<String, Option<f64>> {
    let mut out = BTreeMap::new();
    let of = |v: Version| lines.iter().filter(move |l| l.version == v);
    let fraction = |v: Version| {
        let n = of(v).count();
        (n > 0).then(|| of(v).filter(|l| l.completed).count() as f64 / n as f64)
    };
    let falls = |v: Version| of(v).filter(|l| !l.completed).collect::<Vec<_>>();
    let share = |items: &[&WalkLine], pick: &dyn Fn(&WalkLine) -> bool| {
        (!items.is_empty())
            .then(|| items.iter().filter(|l| pick(l)).count() as f64 / items.len() as f64)
    };
    // Version 1.
    let v1_falls = falls(Version::V1);
    out.insert("v1_completed_fraction".into(), fraction(Version::V1));
    out.insert(
        "v1_falls_after_step_10_fraction".into(),
        share(&v1_falls, &|l| l.steps_completed >= EARLY_FALL_STEPS),
    );
    let mut growths: Vec<f64> = v1_falls.iter().filter_map(|l| growth(l)).collect();
    growths.sort_by(f64::total_cmp);
    out.insert(
        "v1_magnitude_growth_median".into(),
        (!growths.is_empty()).then(|| growths[growths.len() / 2]),
    );
    // Version 2 against version 1.
    let steps = |v: Version| mean(of(v).map(|l| l.steps_completed as f64));
    out.insert(
        "v2_to_v1_mean_steps_ratio".into(),
        match (steps(Version::V2), steps(Version::V1)) {
            (Some(a), Some(b)) if b > 0.0 => Some(a / b),
            _ => None,
        },
    );
    let v2_falls = falls(Version::V2);
    out.insert("v2_completed_fraction".into(), fraction(Version::V2));
    out.insert(
        "v2_backward_fall_share".into(),
        share(&v2_falls, &|l| l.fall.as_deref() == Some("backward")),
    );
    let after_a_step: Vec<&WalkLine> = v2_falls
        .iter()
        .copied()
        .filter(|l| l.before_fall.is_some())
        .collect();
    out.insert(
        "v2_slow_early_step_before_fall_share".into(),
        share(&after_a_step, &|l| {
            l.before_fall
                .as_ref()
                .is_some_and(|b| b.speed_ratio < 1.0 && b.s_minus < 1.0)
        }),
    );
    out.insert("v2_fall_margin_median".into(), {
        let mut m: Vec<f64> = v2_falls.iter().filter_map(|l| l.fall_margin).collect();
        m.sort_by(f64::total_cmp);
        (!m.is_empty()).then(|| m[m.len() / 2])
    });
    // Version 3 against the periodic gait, the design targets and experiment (Table III).
    out.insert("v3_completed_fraction".into(), fraction(Version::V3));
    let targets = HumanReference::bundled();
    let experiment_sd = experimental_stride_sd();
    let (mut slower, mut longer, mut more_variable, mut counted) = (0usize, 0usize, 0usize, 0usize);
    let mut speed_cvs = Vec::new();
    for &(subject, periodic_speed) in periodic {
        let Some(t) = version3_temporal(lines, subject) else {
            continue;
        };
        counted += 1;
        slower += usize::from(t.speed_mean < periodic_speed);
        longer += usize::from(t.stride_period_mean > targets.subject(subject).stride_period);
        more_variable += usize::from(t.stride_period_sd > experiment_sd);
        speed_cvs.push(100.0 * t.speed_sd / t.speed_mean);
    }
    let counted_or_none = |x: usize| (counted == periodic.len()).then_some(x as f64);
    out.insert(
        "v3_slower_than_periodic_subjects".into(),
        counted_or_none(slower),
    );
    out.insert(
        "v3_stride_longer_than_target_subjects".into(),
        counted_or_none(longer),
    );
    out.insert(
        "v3_stride_sd_above_experiment_subjects".into(),
        counted_or_none(more_variable),
    );
    let fold = |f: fn(f64, f64) -> f64, init: f64| {
        (speed_cvs.len() == periodic.len() && !speed_cvs.is_empty())
            .then(|| speed_cvs.iter().copied().fold(init, f))
    };
    out.insert(
        "v3_speed_cv_min_percent".into(),
        fold(f64::min, f64::INFINITY),
    );
    out.insert(
        "v3_speed_cv_max_percent".into(),
        fold(f64::max, f64::NEG_INFINITY),
    );
    // Fig. 2: the average subject's version-3 mean hip and knee against the adult population:
    // Winter's normal-cadence means ± 2 between-subject SDs (a model's mean curve against other
    // people's, so the between-subject spread is the scale; one adult's stride-to-stride SD
    // measures how one person repeats a stride, not how close two people's means are).
    let winter = adult::winter();
    let band = average_walk.and_then(|h| h.joints.as_ref()).and_then(|j| {
        let hip = inside_band(&j[0].mean, &winter.hip)?;
        let knee = inside_band(&j[1].mean, &winter.knee)?;
        Some(hip.min(knee))
    });
    out.insert("v3_fig2_hip_knee_inside_band_fraction".into(), band);
    out
}

/// The smallest completed fraction of the subjects' long version-3 walks (the adult objective's
/// hard criterion), reported beside the paper measures.
pub fn long_walk_completed_fraction(human: &[SubjectMeasures]) -> Option<f64> {
    human
        .iter()
        .map(|h| h.measures.get("completed_fraction").copied().flatten())
        .try_fold(f64::INFINITY, |m, v| v.map(|v| m.min(v)))
        .filter(|m| m.is_finite())
}
