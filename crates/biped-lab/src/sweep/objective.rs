//! The calibration objective (`fixtures/calibration_objective.toml`, docs/calibration.md) and
//! the ranking of a sweep's points by it.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::OnceLock;

/// One criterion: a measure of each subject's version-3 walk must lie in [low, high].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Criterion {
    /// Measure name (as in the sweep record's `human[].measures`).
    pub measure: String,
    /// Low end.
    pub low: f64,
    /// High end.
    pub high: f64,
    /// Where the range comes from.
    pub source: String,
    /// A hard criterion is ranked before all others (a point that misses fewer hard criteria
    /// is better whatever else).
    #[serde(default)]
    pub hard: bool,
}

/// The objective.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Objective {
    /// The criteria.
    pub criterion: Vec<Criterion>,
}

/// How one point fares.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Score {
    /// Point index.
    pub index: usize,
    /// Hard criteria missed, over all subjects.
    pub hard_missed: usize,
    /// Criteria missed, over all subjects.
    pub missed: usize,
    /// Sum of the shortfalls.
    pub shortfall: f64,
    /// Per subject and criterion: (subject, measure, value, met).
    pub details: Vec<(String, String, Option<f64>, bool)>,
}

impl Criterion {
    /// Shortfall of `value`: 0 inside the range, else the distance to the nearer bound over the
    /// range's width (its width is taken as 1 % of the bound's size, at least 1e-9, for a
    /// one-point range); 1 for a missing value.
    pub fn shortfall(&self, value: Option<f64>) -> f64 {
        let Some(v) = value.filter(|v| v.is_finite()) else {
            return 1.0;
        };
        let width = (self.high - self.low).max(0.01 * self.high.abs()).max(1e-9);
        if v < self.low {
            (self.low - v) / width
        } else if v > self.high {
            (v - self.high) / width
        } else {
            0.0
        }
    }
}

impl Objective {
    /// The bundled objective.
    pub fn bundled() -> &'static Objective {
        static DATA: OnceLock<Objective> = OnceLock::new();
        DATA.get_or_init(|| {
            toml::from_str(include_str!("../../data/calibration_objective.toml"))
                .expect("fixtures/calibration_objective.toml parses")
        })
    }

    /// Score one point from its subjects' measures (subject name → measure name → value).
    pub fn score(
        &self,
        index: usize,
        subjects: &BTreeMap<String, BTreeMap<String, Option<f64>>>,
    ) -> Score {
        let mut s = Score {
            index,
            hard_missed: 0,
            missed: 0,
            shortfall: 0.0,
            details: Vec::new(),
        };
        for (subject, measures) in subjects {
            for c in &self.criterion {
                let v = measures.get(&c.measure).copied().flatten();
                let d = c.shortfall(v);
                s.missed += usize::from(d > 0.0);
                s.hard_missed += usize::from(d > 0.0 && c.hard);
                s.shortfall += d;
                s.details
                    .push((subject.clone(), c.measure.clone(), v, d == 0.0));
            }
        }
        s
    }

    /// Rank scores: fewest hard criteria missed, then fewest missed, then smallest shortfall,
    /// then lowest index.
    pub fn rank(mut scores: Vec<Score>) -> Vec<Score> {
        scores.sort_by(|a, b| {
            a.hard_missed
                .cmp(&b.hard_missed)
                .then(a.missed.cmp(&b.missed))
                .then(a.shortfall.total_cmp(&b.shortfall))
                .then(a.index.cmp(&b.index))
        });
        scores
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(
        values: &[(&str, &[(&str, Option<f64>)])],
    ) -> BTreeMap<String, BTreeMap<String, Option<f64>>> {
        values
            .iter()
            .map(|(s, m)| {
                (
                    s.to_string(),
                    m.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
                )
            })
            .collect()
    }

    #[test]
    fn ranking_follows_the_written_rule_on_a_hand_made_table() {
        let o = Objective {
            criterion: vec![
                Criterion {
                    measure: "cv".into(),
                    low: 1.0,
                    high: 3.0,
                    source: String::new(),
                    hard: false,
                },
                Criterion {
                    measure: "done".into(),
                    low: 1.0,
                    high: 1.0,
                    source: String::new(),
                    hard: true,
                },
            ],
        };
        // 0: both subjects meet both; 1: one cv far off; 2: one cv a little off; 3: same as 2.
        // 4: a subject fell before any stride (missing cv). 5: a fall (hard) but every cv in
        // range: ranked after all points without a fall, even 1 with its far-off cv.
        let scores = vec![
            o.score(
                0,
                &point(&[
                    ("a", &[("cv", Some(2.0)), ("done", Some(1.0))]),
                    ("b", &[("cv", Some(1.5)), ("done", Some(1.0))]),
                ]),
            ),
            o.score(
                1,
                &point(&[
                    ("a", &[("cv", Some(12.0)), ("done", Some(1.0))]),
                    ("b", &[("cv", Some(1.5)), ("done", Some(1.0))]),
                ]),
            ),
            o.score(
                2,
                &point(&[
                    ("a", &[("cv", Some(3.5)), ("done", Some(1.0))]),
                    ("b", &[("cv", Some(1.5)), ("done", Some(1.0))]),
                ]),
            ),
            o.score(
                3,
                &point(&[
                    ("a", &[("cv", Some(3.5)), ("done", Some(1.0))]),
                    ("b", &[("cv", Some(1.5)), ("done", Some(1.0))]),
                ]),
            ),
            o.score(
                4,
                &point(&[
                    ("a", &[("cv", None), ("done", Some(0.2))]),
                    ("b", &[("cv", Some(1.5)), ("done", Some(1.0))]),
                ]),
            ),
            o.score(
                5,
                &point(&[
                    ("a", &[("cv", Some(2.0)), ("done", Some(0.9))]),
                    ("b", &[("cv", Some(1.5)), ("done", Some(1.0))]),
                ]),
            ),
        ];
        assert_eq!(scores[1].missed, 1);
        assert!((scores[1].shortfall - 4.5).abs() < 1e-12);
        assert!((scores[2].shortfall - 0.25).abs() < 1e-12);
        // 4 misses two criteria: cv (missing → 1) and done (0.8 below a one-point range).
        assert_eq!(scores[4].missed, 2);
        let order: Vec<usize> = Objective::rank(scores).iter().map(|s| s.index).collect();
        assert_eq!(order, vec![0, 2, 3, 1, 5, 4]);
    }

    #[test]
    fn the_bundled_objective_leaves_table_1_out_and_matches_the_adult_reference() {
        let o = Objective::bundled();
        assert!(o.criterion.iter().all(|c| c.low <= c.high));
        let names: Vec<&str> = o.criterion.iter().map(|c| c.measure.as_str()).collect();
        assert!(
            !names
                .iter()
                .any(|n| n.contains("table") || n.contains("completion_rate"))
        );
        let adult = crate::adult::AdultReference::bundled();
        for n in ["stride_time_cv_percent", "speed_cv_percent"] {
            let (a, c) = (
                adult.measure(n).unwrap(),
                o.criterion.iter().find(|c| c.measure == n).unwrap(),
            );
            assert_eq!((a.low.unwrap(), a.high.unwrap()), (c.low, c.high), "{n}");
        }
        // Hip and knee: ±30 % of Dorschky P01's mean stride-to-stride SD.
        let d = crate::adult::dorschky_p01();
        for (n, sd) in [("hip_sd_deg", &d.hip.sd), ("knee_sd_deg", &d.knee.sd)] {
            let m = sd.iter().sum::<f64>() / sd.len() as f64;
            let c = o.criterion.iter().find(|c| c.measure == n).unwrap();
            assert!(
                (c.low - 0.7 * m).abs() < 1e-3 && (c.high - 1.3 * m).abs() < 1e-3,
                "{n}"
            );
        }
    }
}
