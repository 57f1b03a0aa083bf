//! The two objectives a sweep's points are ranked by (docs/calibration.md): the adult objective
//! (`fixtures/calibration_objective.toml`, adult human data only) and the paper objective
//! (`fixtures/paper_objective.toml`, the paper's own statements about its results).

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

/// Which objective ranks a sweep (`biped calibrate --objective`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectiveName {
    /// `fixtures/calibration_objective.toml`: adult human data only.
    Adult,
    /// `fixtures/paper_objective.toml`: the paper's statements, then the adult terms.
    Paper,
}

impl ObjectiveName {
    /// Every objective, as `--objective` spells them.
    pub const ALL: [ObjectiveName; 2] = [ObjectiveName::Paper, ObjectiveName::Adult];

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            ObjectiveName::Adult => "adult",
            ObjectiveName::Paper => "paper",
        }
    }

    /// Its fixture.
    pub fn fixture(self) -> &'static str {
        match self {
            ObjectiveName::Adult => "fixtures/calibration_objective.toml",
            ObjectiveName::Paper => "fixtures/paper_objective.toml",
        }
    }
}

/// A name that is no [`ObjectiveName`] (the error of its `from_str`).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown objective `{name}`: allowed paper, adult")]
pub struct UnknownObjective {
    /// The name given.
    pub name: String,
}

impl std::str::FromStr for ObjectiveName {
    type Err = UnknownObjective;

    fn from_str(s: &str) -> Result<Self, UnknownObjective> {
        ObjectiveName::ALL
            .into_iter()
            .find(|o| o.name() == s)
            .ok_or_else(|| UnknownObjective {
                name: s.to_string(),
            })
    }
}

impl std::fmt::Display for ObjectiveName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One of the paper's statements and the criterion that stands for it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperCriterion {
    /// The paper's words.
    pub statement: String,
    /// Measure name (a key of the sweep record's `paper`, `sweep/paper.rs`).
    pub measure: String,
    /// Low end.
    pub low: f64,
    /// High end.
    pub high: f64,
    /// Why this criterion stands for the statement.
    pub why: String,
}

impl PaperCriterion {
    fn as_range(&self) -> Criterion {
        Criterion {
            measure: self.measure.clone(),
            low: self.low,
            high: self.high,
            source: String::new(),
            hard: false,
        }
    }
}

/// The paper objective (`fixtures/paper_objective.toml`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperObjective {
    /// The statements, in the paper's order.
    pub criterion: Vec<PaperCriterion>,
}

/// How one point fares on the paper objective, with its adult score for the tie-break.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PaperScore {
    /// Point index.
    pub index: usize,
    /// Paper criteria missed.
    pub missed: usize,
    /// Sum of the paper criteria's shortfalls.
    pub shortfall: f64,
    /// Per criterion: (measure, value, met).
    pub details: Vec<(String, Option<f64>, bool)>,
    /// The point's adult score.
    pub adult: Score,
}

impl PaperObjective {
    /// The bundled objective.
    pub fn bundled() -> &'static PaperObjective {
        static DATA: OnceLock<PaperObjective> = OnceLock::new();
        DATA.get_or_init(|| {
            toml::from_str(include_str!("../../data/paper_objective.toml"))
                .expect("fixtures/paper_objective.toml parses")
        })
    }

    /// Score one point from its paper measures and its adult score.
    pub fn score(&self, measures: &BTreeMap<String, Option<f64>>, adult: Score) -> PaperScore {
        let mut s = PaperScore {
            index: adult.index,
            missed: 0,
            shortfall: 0.0,
            details: Vec::new(),
            adult,
        };
        for c in &self.criterion {
            let v = measures.get(&c.measure).copied().flatten();
            let d = c.as_range().shortfall(v);
            s.missed += usize::from(d > 0.0);
            s.shortfall += d;
            s.details.push((c.measure.clone(), v, d == 0.0));
        }
        s
    }

    /// Rank scores by the rule written in the fixture: fewest paper criteria missed, then the
    /// adult objective's terms in its order, then the paper shortfall, then the lower index.
    pub fn rank(mut scores: Vec<PaperScore>) -> Vec<PaperScore> {
        scores.sort_by(|a, b| {
            a.missed
                .cmp(&b.missed)
                .then(a.adult.hard_missed.cmp(&b.adult.hard_missed))
                .then(a.adult.missed.cmp(&b.adult.missed))
                .then(a.adult.shortfall.total_cmp(&b.adult.shortfall))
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
    fn the_paper_ranking_follows_its_written_rule_on_a_hand_made_table() {
        let o = PaperObjective {
            criterion: vec![
                PaperCriterion {
                    statement: "v2 falls often".into(),
                    measure: "v2".into(),
                    low: 0.1,
                    high: 0.8,
                    why: String::new(),
                },
                PaperCriterion {
                    statement: "v3 completes".into(),
                    measure: "v3".into(),
                    low: 0.98,
                    high: 1.0,
                    why: String::new(),
                },
            ],
        };
        let adult = |index: usize, hard: usize, missed: usize, shortfall: f64| Score {
            index,
            hard_missed: hard,
            missed,
            shortfall,
            details: Vec::new(),
        };
        let m = |v2: Option<f64>, v3: f64| {
            BTreeMap::from([("v2".to_string(), v2), ("v3".to_string(), Some(v3))])
        };
        let scores = vec![
            // 0: meets both, but far from the adults.
            o.score(&m(Some(0.5), 1.0), adult(0, 0, 5, 3.0)),
            // 1: meets both, closer to the adults: ranked first.
            o.score(&m(Some(0.3), 0.99), adult(1, 0, 2, 1.0)),
            // 2: misses one (v2 never falls), the most human-like of all.
            o.score(&m(Some(1.0), 1.0), adult(2, 0, 0, 0.0)),
            // 3: meets both but misses a hard adult criterion: after 0 and 1, before 2.
            o.score(&m(Some(0.5), 1.0), adult(3, 1, 0, 0.0)),
            // 4: a missing measure misses its criterion, like 2; further from the adults.
            o.score(&m(None, 1.0), adult(4, 0, 1, 0.5)),
            // 5: misses both.
            o.score(&m(Some(0.9), 0.5), adult(5, 0, 0, 0.0)),
        ];
        assert_eq!(scores[2].missed, 1);
        assert_eq!(scores[4].missed, 1);
        assert!((scores[4].shortfall - 1.0).abs() < 1e-12);
        let order: Vec<usize> = PaperObjective::rank(scores)
            .iter()
            .map(|s| s.index)
            .collect();
        assert_eq!(order, vec![1, 0, 3, 2, 4, 5]);
    }

    #[test]
    fn the_bundled_paper_objective_names_only_measures_the_sweep_computes() {
        let o = PaperObjective::bundled();
        assert!(o.criterion.len() >= 10);
        let computed = crate::sweep::paper::measures(&[], &[], None);
        for c in &o.criterion {
            assert!(c.low <= c.high, "{}", c.measure);
            assert!(
                !c.statement.is_empty() && !c.why.is_empty(),
                "{}",
                c.measure
            );
            assert!(
                computed.contains_key(&c.measure),
                "{} is not a measure of sweep/paper.rs",
                c.measure
            );
        }
        assert_eq!("paper".parse::<ObjectiveName>(), Ok(ObjectiveName::Paper));
        let e = "papers".parse::<ObjectiveName>().unwrap_err();
        assert!(e.to_string().contains("paper, adult"), "{e}");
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
