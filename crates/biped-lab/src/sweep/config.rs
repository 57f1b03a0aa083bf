//! A sweep's configuration file and the points it expands to (docs/calibration.md).
//!
//! ```toml
//! seed = 1
//! sims = 4          # walks per version and subject at each point
//! steps = 30        # steps per walk
//! strides = 600     # strides of each subject's version-3 human-likeness walk (default 600)
//! long_walks = 3    # such walks per subject, of which the first is measured (default 1)
//! lhs_points = 10   # Latin-hypercube samples over the range axes (default 10)
//! [axes]
//! "design.max_restricted_eigenvalue" = [0.7, 0.9]            # a list: every value
//! "variability.magnitude_scale" = { low = 0.5, high = 1.5 }  # a range: sampled
//! ```
//!
//! List axes form a grid; range axes are sampled by a Latin hypercube of `lhs_points` points
//! (seeded by `seed`) at every grid point. Everything is checked before any work starts: an
//! unknown setting, an empty list, a range with low > high, a value outside the setting's
//! allowed range are each an error naming the axis.

use super::settings::{self, Setting};
use crate::LabError;
use biped_variability::Preset;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Values of one axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Axis {
    /// Every value in the list.
    List(Vec<f64>),
    /// Sampled uniformly in [low, high] by the Latin hypercube.
    Range {
        /// Low end.
        low: f64,
        /// High end.
        high: f64,
    },
}

/// Largest number of points a sweep may expand to.
pub const MAX_POINTS: usize = 10_000;
/// Largest `lhs_points`.
pub const MAX_LHS_POINTS: usize = 1_000;
/// Largest `sims` of a sweep point.
pub const MAX_SWEEP_SIMS: usize = 1_000;
/// Largest `steps` of a sweep point's walks.
pub const MAX_SWEEP_STEPS: usize = 10_000;
/// Largest number of `seeds` of a sweep point's Table I study.
pub const MAX_SEEDS: usize = 100;
/// Largest `long_walks` of a sweep point.
pub const MAX_LONG_WALKS: usize = 100;

fn default_long_walks() -> usize {
    1
}

fn is_one(v: &usize) -> bool {
    *v == 1
}

fn default_strides() -> usize {
    crate::human_likeness::DEFAULT_STRIDES
}

fn default_lhs_points() -> usize {
    10
}

/// A sweep's configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepConfig {
    /// Seed of the walks and of the Latin hypercube.
    pub seed: u64,
    /// Seeds of each point's Table I study, pooled (default: `seed` alone). The paper
    /// objective is evaluated over seeds 1–5 so that luck does not decide
    /// (docs/calibration.md).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub seeds: Vec<u64>,
    /// Walks per version and subject at each point.
    pub sims: usize,
    /// Steps per walk.
    pub steps: usize,
    /// Strides of each subject's version-3 human-likeness walk.
    #[serde(default = "default_strides")]
    pub strides: usize,
    /// Version-3 walks of `strides` strides per subject (simulations 0, 1, …; the measures are
    /// of the first, the completed fraction is the smallest of all): one walk that does not fall
    /// may be luck.
    #[serde(default = "default_long_walks", skip_serializing_if = "is_one")]
    pub long_walks: usize,
    /// Latin-hypercube samples over the range axes.
    #[serde(default = "default_lhs_points")]
    pub lhs_points: usize,
    /// The axis that colours the trade-off figure (default: the first by name).
    #[serde(default)]
    pub colour_by: Option<String>,
    /// The preset the points start from (default `adult`, the shipped fixtures): every point
    /// takes the preset's own sweep settings (its provenance's `settings`) where its axes do not
    /// set them (docs/calibration.md).
    #[serde(default, skip_serializing_if = "Preset::is_default")]
    pub preset: Preset,
    /// The axes by setting name.
    pub axes: BTreeMap<String, Axis>,
}

/// One point of a sweep: a value for every axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Position in the sweep (its record's index).
    pub index: usize,
    /// Setting name → value.
    pub values: BTreeMap<String, f64>,
}

fn bad(axis: &str, why: String) -> LabError {
    LabError::Usage(format!("sweep axis `{axis}`: {why}"))
}

impl SweepConfig {
    /// Parse and check a configuration file's text.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, LabError> {
        let c: SweepConfig = toml::from_str(text)
            .map_err(|e| LabError::Failed(format!("sweep config `{origin}`: {e}")))?;
        c.validate()?;
        Ok(c)
    }

    /// Check every field and axis (before any work).
    pub fn validate(&self) -> Result<(), LabError> {
        let field = |name: &str, v: usize, max: usize| {
            if (1..=max).contains(&v) {
                Ok(())
            } else {
                Err(LabError::Usage(format!(
                    "sweep config `{name}` = {v}: allowed 1 to {max}"
                )))
            }
        };
        field("sims", self.sims, MAX_SWEEP_SIMS)?;
        field("steps", self.steps, MAX_SWEEP_STEPS)?;
        field("strides", self.strides, crate::human_likeness::MAX_STRIDES)?;
        field("long_walks", self.long_walks, MAX_LONG_WALKS)?;
        field("lhs_points", self.lhs_points, MAX_LHS_POINTS)?;
        if self.seeds.len() > MAX_SEEDS {
            return Err(LabError::Usage(format!(
                "sweep config `seeds`: {} seeds, at most {MAX_SEEDS}",
                self.seeds.len()
            )));
        }
        if let Some((i, s)) = self
            .seeds
            .iter()
            .enumerate()
            .find(|(i, s)| self.seeds[..*i].contains(s))
        {
            return Err(LabError::Usage(format!(
                "sweep config `seeds`: seed {s} is given twice (position {i})"
            )));
        }
        if self.axes.is_empty() {
            return Err(LabError::Usage(
                "sweep config: `[axes]` names no setting".into(),
            ));
        }
        for (name, axis) in &self.axes {
            let s: &Setting = settings::find(name).ok_or_else(|| {
                let known: Vec<&str> = settings::SETTINGS.iter().map(|s| s.name).collect();
                bad(
                    name,
                    format!("unknown setting; known: {}", known.join(", ")),
                )
            })?;
            let in_range = |v: f64| v.is_finite() && s.min <= v && v <= s.max;
            match axis {
                Axis::List(values) => {
                    if values.is_empty() {
                        return Err(bad(name, "empty list".into()));
                    }
                    if let Some(v) = values.iter().find(|v| !in_range(**v)) {
                        return Err(bad(
                            name,
                            format!("value {v} outside the allowed {} to {}", s.min, s.max),
                        ));
                    }
                }
                Axis::Range { low, high } => {
                    if !(low <= high) {
                        return Err(bad(name, format!("range low {low} > high {high}")));
                    }
                    for v in [low, high] {
                        if !in_range(*v) {
                            return Err(bad(
                                name,
                                format!("value {v} outside the allowed {} to {}", s.min, s.max),
                            ));
                        }
                    }
                }
            }
        }
        for (name, v) in self.preset_settings()? {
            let s = settings::find(&name).ok_or_else(|| {
                LabError::Usage(format!(
                    "preset `{}`: its setting `{name}` is not a sweep setting",
                    self.preset
                ))
            })?;
            if !(v.is_finite() && s.min <= v && v <= s.max) {
                return Err(LabError::Usage(format!(
                    "preset `{}`: its setting `{name}` = {v} is outside the allowed {} to {}",
                    self.preset, s.min, s.max
                )));
            }
        }
        if let Some(c) = &self.colour_by
            && !self.axes.contains_key(c)
        {
            return Err(LabError::Usage(format!(
                "sweep config `colour_by` = `{c}`: not one of the axes"
            )));
        }
        let n = self.point_count();
        if n > MAX_POINTS {
            return Err(LabError::Usage(format!(
                "sweep config: {n} points, at most {MAX_POINTS}"
            )));
        }
        Ok(())
    }

    /// The sweep settings every point starts from: those of its preset.
    pub fn preset_settings(&self) -> Result<BTreeMap<String, f64>, LabError> {
        Ok(self.preset.provenance()?.settings)
    }

    /// The seeds of each point's Table I study: `seeds`, or `seed` alone.
    pub fn study_seeds(&self) -> Vec<u64> {
        if self.seeds.is_empty() {
            vec![self.seed]
        } else {
            self.seeds.clone()
        }
    }

    fn has_ranges(&self) -> bool {
        self.axes.values().any(|a| matches!(a, Axis::Range { .. }))
    }

    /// Points the sweep expands to (saturating).
    pub fn point_count(&self) -> usize {
        let grid = self
            .axes
            .values()
            .filter_map(|a| match a {
                Axis::List(v) => Some(v.len()),
                Axis::Range { .. } => None,
            })
            .fold(1usize, |a, b| a.saturating_mul(b));
        if self.has_ranges() {
            grid.saturating_mul(self.lhs_points)
        } else {
            grid
        }
    }

    /// The points, in a fixed order: the grid of list axes (the first axis by name slowest),
    /// and at each grid point the Latin-hypercube samples of the range axes.
    pub fn points(&self) -> Vec<Point> {
        let lists: Vec<(&String, &Vec<f64>)> = self
            .axes
            .iter()
            .filter_map(|(n, a)| match a {
                Axis::List(v) => Some((n, v)),
                Axis::Range { .. } => None,
            })
            .collect();
        let ranges: Vec<(&String, f64, f64)> = self
            .axes
            .iter()
            .filter_map(|(n, a)| match a {
                Axis::Range { low, high } => Some((n, *low, *high)),
                Axis::List(_) => None,
            })
            .collect();
        let grid: usize = lists.iter().map(|(_, v)| v.len()).product();
        // Checked by `validate`: a preset's settings are known and in range.
        let preset = self.preset_settings().unwrap_or_default();
        let samples = if ranges.is_empty() {
            1
        } else {
            self.lhs_points
        };
        // One Latin hypercube, reused at every grid point, so the grid's cells compare.
        let lhs = latin_hypercube(self.seed, ranges.len(), samples);
        let mut out = Vec::with_capacity(grid * samples);
        for g in 0..grid {
            let mut rest = g;
            let mut base = BTreeMap::new();
            for (name, values) in lists.iter().rev() {
                base.insert((*name).clone(), values[rest % values.len()]);
                rest /= values.len();
            }
            for row in &lhs {
                let mut values = base.clone();
                for ((name, low, high), u) in ranges.iter().zip(row) {
                    values.insert((*name).clone(), low + (high - low) * u);
                }
                for (name, v) in &preset {
                    values.entry(name.clone()).or_insert(*v);
                }
                out.push(Point {
                    index: out.len(),
                    values,
                });
            }
        }
        out
    }
}

/// `samples` points of a Latin hypercube in [0, 1]^`dims`: each dimension's range cut into
/// `samples` equal strata, one point in each, the strata of the dimensions paired by seeded
/// shuffles (ChaCha8 on `seed`, stream 1). With no dimensions, one empty point per sample.
pub fn latin_hypercube(seed: u64, dims: usize, samples: usize) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(dims);
    for _ in 0..dims {
        let mut strata: Vec<usize> = (0..samples).collect();
        // Fisher–Yates, written out so the order is fixed by this code alone.
        for i in (1..samples).rev() {
            let j = rng.random_range(0..=i);
            strata.swap(i, j);
        }
        columns.push(
            strata
                .into_iter()
                .map(|k| (k as f64 + rng.random::<f64>()) / samples as f64)
                .collect(),
        );
    }
    (0..samples)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const ISSUE_EXAMPLE: &str = r#"
seed = 1
sims = 4
steps = 30
[axes]
"design.max_restricted_eigenvalue" = [0.7, 0.9]
"variability.magnitude_scale" = [0.5, 1.0]
"#;

    #[test]
    fn the_example_expands_to_its_grid() {
        let c = SweepConfig::from_toml(ISSUE_EXAMPLE, "example").unwrap();
        let p = c.points();
        assert_eq!(p.len(), 4);
        let v = |i: usize, k: &str| p[i].values[k];
        assert_eq!(v(0, "design.max_restricted_eigenvalue"), 0.7);
        assert_eq!(v(0, "variability.magnitude_scale"), 0.5);
        assert_eq!(v(1, "variability.magnitude_scale"), 1.0);
        assert_eq!(v(2, "design.max_restricted_eigenvalue"), 0.9);
        assert_eq!(c.strides, 600);
    }

    #[test]
    fn ranges_are_a_latin_hypercube() {
        let c = SweepConfig::from_toml(
            "seed = 3\nsims = 1\nsteps = 1\nlhs_points = 8\n[axes]\n\"variability.magnitude_scale\" = { low = 0.5, high = 1.5 }\n\"variability.hip_scale\" = { low = 0.0, high = 2.0 }\n\"design.late_touchdown_shift\" = [0.0, 0.02]\n",
            "t",
        )
        .unwrap();
        let p = c.points();
        assert_eq!(p.len(), 16);
        // Each of the 8 strata of each range axis holds exactly one sample per grid point.
        for (name, low, high) in [
            ("variability.magnitude_scale", 0.5, 1.5),
            ("variability.hip_scale", 0.0, 2.0),
        ] {
            let mut strata: Vec<usize> = p[..8]
                .iter()
                .map(|x| ((x.values[name] - low) / (high - low) * 8.0) as usize)
                .collect();
            strata.sort();
            assert_eq!(strata, (0..8).collect::<Vec<_>>(), "{name}");
        }
        assert_eq!(c.points(), p, "seeded: the same points every time");
    }

    #[test]
    fn bad_configs_name_what_is_wrong() {
        let err = |text: &str| SweepConfig::from_toml(text, "t").unwrap_err().to_string();
        let head = "seed = 1\nsims = 2\nsteps = 3\n[axes]\n";
        assert!(
            err(&format!("{head}\"design.nonsense\" = [1.0]\n"))
                .contains("`design.nonsense`: unknown setting")
        );
        assert!(
            err(&format!("{head}\"variability.magnitude_scale\" = []\n")).contains("empty list")
        );
        assert!(
            err(&format!(
                "{head}\"variability.magnitude_scale\" = {{ low = 2.0, high = 1.0 }}\n"
            ))
            .contains("low 2 > high 1")
        );
        assert!(
            err(&format!(
                "{head}\"design.max_restricted_eigenvalue\" = [0.5, 1.5]\n"
            ))
            .contains("value 1.5 outside the allowed 0.3 to 0.99")
        );
        assert!(
            err("seed = 1\nsims = 0\nsteps = 3\n[axes]\n\"variability.s_c\" = [0.5]\n")
                .contains("`sims` = 0: allowed 1 to 1000")
        );
        assert!(err(head).contains("names no setting"));
        assert!(err("seed = 1\nsims = 1\nsteps = 1\nbogus = 2\n[axes]\n").contains("bogus"));
    }
}
