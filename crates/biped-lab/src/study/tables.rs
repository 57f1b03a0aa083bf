//! Table I, II and III: rows, statistics and their Markdown and CSV forms.

use super::{StudySpec, WalkLine};
use crate::LabError;
use biped_control::human::targets::HumanReference;
use biped_model::Subject;
use biped_variability::{Preset, Version};
use serde::Serialize;
use std::fmt::Write as _;

/// One row of Table I.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table1Row {
    /// Version.
    pub version: Version,
    /// Subject.
    pub subject: Subject,
    /// Simulations.
    pub sims: usize,
    /// Walks that completed all steps.
    pub completed: usize,
    /// Steps before each fall.
    pub steps_before_fall: Vec<usize>,
    /// Falls by direction.
    pub falls: Falls,
    /// Completion-rate interval, per-step fall probability, mean steps to a fall.
    pub statistics: FallStatistics,
}

/// The Wilson score interval for `successes` out of `n` at normal quantile `z` (1.96: 95 %).
/// Unlike the normal approximation it stays inside [0, 1] and is sensible at 0/n and n/n —
/// the usual case for a completion rate of 10 simulations.
pub fn wilson_interval(successes: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (successes as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Fall statistics beyond the paper's table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FallStatistics {
    /// Completed / simulations.
    pub completion_rate: f64,
    /// 95 % Wilson interval of the completion rate.
    pub completion_rate_95: (f64, f64),
    /// Steps at risk: every step attempted (completed steps plus the falling ones).
    pub steps_at_risk: usize,
    /// Per-step fall probability (falls / steps at risk; constant-hazard estimate).
    pub fall_probability_per_step: f64,
    /// Its 95 % Wilson interval.
    pub fall_probability_per_step_95: (f64, f64),
    /// Mean number of steps to a fall (1/p) and its 95 % interval from the one above;
    /// infinite (JSON `null`) without falls.
    pub mean_steps_to_fall: f64,
    /// Its 95 % interval.
    pub mean_steps_to_fall_95: (f64, f64),
}

/// Normal quantile of a two-sided 95 % interval.
pub const Z_95: f64 = 1.959963984540054;

impl FallStatistics {
    fn of(completed: usize, sims: usize, falls: usize, steps_at_risk: usize) -> Self {
        let p = if steps_at_risk > 0 {
            falls as f64 / steps_at_risk as f64
        } else {
            0.0
        };
        let (lo, hi) = wilson_interval(falls, steps_at_risk, Z_95);
        FallStatistics {
            completion_rate: completed as f64 / sims.max(1) as f64,
            completion_rate_95: wilson_interval(completed, sims, Z_95),
            steps_at_risk,
            fall_probability_per_step: p,
            fall_probability_per_step_95: (lo, hi),
            mean_steps_to_fall: 1.0 / p,
            mean_steps_to_fall_95: (1.0 / hi, 1.0 / lo),
        }
    }
}

/// Falls by direction.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Falls {
    /// Forward.
    pub forward: usize,
    /// Backward.
    pub backward: usize,
    /// Other (unloading, slip, invalid impact, numerical).
    pub other: usize,
}

/// Aggregate walk lines into Table I rows (spec order).
pub fn table1(spec: &StudySpec, lines: &[WalkLine]) -> Vec<Table1Row> {
    let mut rows = Vec::new();
    for &version in &spec.versions {
        for &subject in &spec.subjects {
            let mine: Vec<&WalkLine> = lines
                .iter()
                .filter(|l| l.version == version && l.subject == subject)
                .collect();
            let mut falls = Falls::default();
            let mut steps_before_fall = Vec::new();
            for l in &mine {
                match l.fall.as_deref() {
                    None => {}
                    Some(d) => {
                        steps_before_fall.push(l.steps_completed);
                        match d {
                            "forward" => falls.forward += 1,
                            "backward" => falls.backward += 1,
                            _ => falls.other += 1,
                        }
                    }
                }
            }
            let completed = mine.iter().filter(|l| l.completed).count();
            let n_falls = steps_before_fall.len();
            let at_risk = mine.iter().map(|l| l.steps_completed).sum::<usize>() + n_falls;
            rows.push(Table1Row {
                version,
                subject,
                sims: mine.len(),
                completed,
                steps_before_fall,
                falls,
                statistics: FallStatistics::of(completed, mine.len(), n_falls, at_risk),
            });
        }
    }
    rows
}

/// Table I as Markdown.
pub fn table1_markdown(rows: &[Table1Row], spec: &StudySpec) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Table I: ability to walk {} steps without falling\n",
        spec.steps
    );
    let _ = writeln!(
        s,
        "seed {}, {} simulations per version and subject{}{}\n",
        spec.seed,
        spec.sims,
        spec.contact_note(),
        spec.preset_note()
    );
    let _ = writeln!(
        s,
        "| version | subject | completed (95 % CI) | steps before each fall | forward | backward | other | falls per step (95 % CI) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for r in rows {
        let steps: Vec<String> = r.steps_before_fall.iter().map(|x| x.to_string()).collect();
        let st = &r.statistics;
        let _ = writeln!(
            s,
            "| {} | {} | {}/{} ({:.2}–{:.2}) | {} | {} | {} | {} | {:.4} ({:.4}–{:.4}) |",
            r.version,
            r.subject.name(),
            r.completed,
            r.sims,
            st.completion_rate_95.0,
            st.completion_rate_95.1,
            if steps.is_empty() {
                "–".into()
            } else {
                steps.join(", ")
            },
            r.falls.forward,
            r.falls.backward,
            r.falls.other,
            st.fall_probability_per_step,
            st.fall_probability_per_step_95.0,
            st.fall_probability_per_step_95.1
        );
    }
    s
}

/// Table I as CSV.
pub fn table1_csv(rows: &[Table1Row]) -> String {
    let mut s =
        String::from("version,subject,sims,completed,steps_before_fall,forward,backward,other\n");
    for r in rows {
        let steps: Vec<String> = r.steps_before_fall.iter().map(|x| x.to_string()).collect();
        let _ = writeln!(
            s,
            "{},{},{},{},\"{}\",{},{},{}",
            r.version,
            r.subject.name(),
            r.sims,
            r.completed,
            steps.join(";"),
            r.falls.forward,
            r.falls.backward,
            r.falls.other
        );
    }
    s
}
/// Table II: λ_P, λ_V per joint of versions 2 and 3 (from the variability models of
/// `preset`, those the study used).
pub fn table2_markdown(preset: Preset) -> Result<String, LabError> {
    let mut s = String::from(
        "# Table II: correction polynomial constants\n\n| joint | version 2 λ_P | version 2 λ_V | version 3 λ_P | version 3 λ_V |\n|---|---|---|---|---|\n",
    );
    let (v2, v3) = (preset.model(Version::V2)?, preset.model(Version::V3)?);
    for (name, (a, b)) in biped_variability::model::JOINTS
        .iter()
        .zip(v2.joints().into_iter().zip(v3.joints()))
    {
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {} |",
            a.lambda_p, a.lambda_v, b.lambda_p, b.lambda_v
        );
    }
    Ok(s)
}

/// One row of Table III: mean ± SD of speed and stride period.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table3Row {
    /// Source: `adult: <name>` (fixtures/adult_reference.toml), `design target` (the subject's
    /// targets, fixtures/human_reference.toml), `periodic`, `version 3`.
    pub source: String,
    /// Subject (`null` for the adult sources, who are not one of the model's subjects).
    pub subject: Option<Subject>,
    /// Mean speed \[m/s\] (`null` where the source has none).
    pub speed_mean: Option<f64>,
    /// Stride-to-stride SD of the speed \[m/s\] (per step for the model; `null` where not
    /// available).
    pub speed_sd: Option<f64>,
    /// Mean stride period \[s\].
    pub stride_period_mean: f64,
    /// Stride-to-stride SD of the stride period \[s\] (`null` where not available).
    pub stride_period_sd: Option<f64>,
}

fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len().max(1) as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, v.sqrt())
}

/// Version 3's temporal data of one subject over all its walks in `lines` (Table III's
/// "version 3" row): per-step speed and stride period (consecutive step pairs), mean and SD.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Temporal {
    /// Mean per-step speed \[m/s\].
    pub speed_mean: f64,
    /// Its SD.
    pub speed_sd: f64,
    /// Mean stride period \[s\].
    pub stride_period_mean: f64,
    /// Its SD.
    pub stride_period_sd: f64,
}

/// [`Temporal`] of `subject`'s version-3 walks (`None` without a completed stride).
pub fn version3_temporal(lines: &[WalkLine], subject: Subject) -> Option<Temporal> {
    let mine: Vec<&WalkLine> = lines
        .iter()
        .filter(|l| l.version == Version::V3 && l.subject == subject)
        .collect();
    let speeds: Vec<f64> = mine.iter().flat_map(|l| l.speeds.iter().copied()).collect();
    let strides: Vec<f64> = mine
        .iter()
        .flat_map(|l| l.durations.chunks_exact(2).map(|c| c[0] + c[1]))
        .collect();
    if speeds.is_empty() || strides.is_empty() {
        return None;
    }
    let (speed_mean, speed_sd) = mean_sd(&speeds);
    let (stride_period_mean, stride_period_sd) = mean_sd(&strides);
    Some(Temporal {
        speed_mean,
        speed_sd,
        stride_period_mean,
        stride_period_sd,
    })
}

/// Table III: the adult sources (`fixtures/adult_reference.toml`), then per subject its design
/// targets (`fixtures/human_reference.toml`), its periodic gait and its version-3 walks.
pub fn table3(spec: &StudySpec, lines: &[WalkLine]) -> Result<Vec<Table3Row>, LabError> {
    let mut rows: Vec<Table3Row> = crate::adult::AdultReference::bundled()
        .adult
        .iter()
        .map(|a| Table3Row {
            source: format!("adult: {}", a.name),
            subject: None,
            speed_mean: a.speed,
            speed_sd: a.speed_sd,
            stride_period_mean: a.stride_period,
            stride_period_sd: a.stride_period_sd,
        })
        .collect();
    let human = HumanReference::bundled();
    for &subject in &spec.subjects {
        // The periodic gait walked: the two-domain one with a finite double support.
        let (periodic_speed, periodic_stride) = if spec.double_support {
            let f = crate::two_domain::show(subject, None)?;
            (f.speed, f.stride_period)
        } else {
            let f = spec.preset.gait_fixture(subject)?;
            (f.speed, f.stride_period)
        };
        let h = human.subject(subject);
        rows.push(Table3Row {
            source: "design target".into(),
            subject: Some(subject),
            speed_mean: Some(h.speed),
            speed_sd: None,
            stride_period_mean: h.stride_period,
            stride_period_sd: None,
        });
        rows.push(Table3Row {
            source: "periodic".into(),
            subject: Some(subject),
            speed_mean: Some(periodic_speed),
            speed_sd: Some(0.0),
            stride_period_mean: periodic_stride,
            stride_period_sd: Some(0.0),
        });
        if let Some(t) = version3_temporal(lines, subject) {
            rows.push(Table3Row {
                source: "version 3".into(),
                subject: Some(subject),
                speed_mean: Some(t.speed_mean),
                speed_sd: Some(t.speed_sd),
                stride_period_mean: t.stride_period_mean,
                stride_period_sd: Some(t.stride_period_sd),
            });
        }
    }
    Ok(rows)
}

/// Table III as Markdown.
pub fn table3_markdown(rows: &[Table3Row]) -> String {
    let fmt = |m: Option<f64>, sd: Option<f64>| match (m, sd) {
        (Some(m), Some(sd)) => format!("{m:.3} ± {sd:.3}"),
        (Some(m), None) => format!("{m:.3}"),
        (None, _) => "–".into(),
    };
    let mut s = String::from(
        "# Table III: temporal data (mean ± stride-to-stride SD)\n\n| subject | source | speed [m/s] | stride period [s] |\n|---|---|---|---|\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            r.subject.map_or("–", |x| x.name()),
            r.source,
            fmt(r.speed_mean, r.speed_sd),
            fmt(Some(r.stride_period_mean), r.stride_period_sd)
        );
    }
    s.push_str("\nAdults: real recordings (`fixtures/adult_reference.toml`, with sources: Dorschky et al. 2019 participant P01; Winter 1991 normal cadence, means only; two self-paced overground stride-interval series, no speed). Design target: the subject's reconstructed targets (`fixtures/human_reference.toml`), not data. Version 3: all completed steps of all walks (strides: consecutive step pairs; the model's speed SD is per step, Dorschky's per stride).\n");
    s
}

/// Table III as CSV (empty cells where a value is not available).
pub fn table3_csv(rows: &[Table3Row]) -> String {
    let cell = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
    let mut s =
        String::from("subject,source,speed_mean,speed_sd,stride_period_mean,stride_period_sd\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            r.subject.map_or("", |x| x.name()),
            r.source,
            cell(r.speed_mean),
            cell(r.speed_sd),
            r.stride_period_mean,
            cell(r.stride_period_sd),
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_matches_known_values() {
        let close =
            |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-4 && (a.1 - b.1).abs() < 1e-4;
        assert!(
            close(wilson_interval(0, 10, Z_95), (0.0, 0.2775)),
            "{:?}",
            wilson_interval(0, 10, Z_95)
        );
        assert!(close(wilson_interval(10, 10, Z_95), (0.7225, 1.0)));
        assert!(close(wilson_interval(5, 10, Z_95), (0.2366, 0.7634)));
        assert_eq!(wilson_interval(0, 0, Z_95), (0.0, 1.0));
    }

    #[test]
    fn fall_statistics_count_steps_at_risk() {
        // Two walks: one falls during its 4th step (3 completed), one completes 10.
        let s = FallStatistics::of(1, 2, 1, 3 + 1 + 10);
        assert_eq!(s.steps_at_risk, 14);
        assert!((s.fall_probability_per_step - 1.0 / 14.0).abs() < 1e-15);
        assert!((s.mean_steps_to_fall - 14.0).abs() < 1e-12);
        assert!(s.mean_steps_to_fall_95.0 < 14.0 && s.mean_steps_to_fall_95.1 > 14.0);
        assert_eq!(s.completion_rate, 0.5);
    }
}
