//! The variability model (docs/variability.md "Variability", paper Sec. III-B, ref. \[5\]): what is
//! drawn at every step, from which distributions, how it is blended, and how much the
//! correction polynomial takes. Loaded from TOML (`fixtures/variability/version{1,2,3}.toml`)
//! and validated with errors that name the field and the allowed range.
//!
//! Ref. \[5\]'s numbers are not recoverable: every default is a reconstruction, documented in the
//! fixture files, and calibrated kinematically (see `calibrate`).

use crate::version::Version;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The five actuated joints, in output order (q2…q6).
pub const JOINTS: [&str; 5] = [
    "hip",
    "stance_knee",
    "swing_knee",
    "stance_ankle",
    "swing_ankle",
];

/// A normal distribution N(mean, sd²).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Normal {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (≥ 0).
    pub sd: f64,
}

/// Weights of the three sources a coefficient is blended from (sum to 1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Blend {
    /// Weight of the random draw.
    pub random: f64,
    /// Weight of the between-coefficient relationship (0 where the joint has none).
    pub relationship: f64,
    /// Weight of the value that satisfies hybrid invariance (paper eqs. 10, 11).
    pub invariance: f64,
}

/// One joint's variability.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointVariability {
    /// Fourier order K (paper eq. 9: 2 for the stance knee and ankle, 1 for the others).
    pub order: usize,
    /// Index (0–3) of the frequency distribution ω is drawn from.
    pub frequency: usize,
    /// Index (0–2) of the magnitude distribution the random a, b are drawn from.
    pub magnitude: usize,
    /// Scale of the random magnitudes (version 3 reduces the stance ankle's 12×).
    pub magnitude_scale: f64,
    /// Blend of the b (velocity) coefficients.
    pub blend_b: Blend,
    /// Blend of the a (position) coefficients.
    pub blend_a: Blend,
    /// Share of the start-of-step position difference the correction polynomial takes (λ_P).
    pub lambda_p: f64,
    /// Share of the start-of-step velocity difference the correction polynomial takes (λ_V).
    pub lambda_v: f64,
    /// Allowed range of every magnitude coefficient, in SDs of its (scaled) magnitude
    /// distribution: coefficients are clamped to ±range_sd·sd·magnitude_scale (paper Sec. III-D:
    /// version 3 reduces the stance ankle's *range* 12×).
    pub range_sd: f64,
}

impl JointVariability {
    /// The largest |magnitude coefficient| allowed: range_sd·(|mean| + sd)·magnitude_scale of the
    /// joint's magnitude distribution among `magnitudes` \[rad\].
    pub fn range_limit(&self, magnitudes: &[Normal; 3]) -> f64 {
        let m = magnitudes[self.magnitude];
        self.range_sd * (m.mean.abs() + m.sd) * self.magnitude_scale
    }
}

/// A linear relationship y = slope·x + intercept between magnitude coefficients.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Linear {
    /// Slope.
    pub slope: f64,
    /// Intercept \[rad\].
    pub intercept: f64,
}

/// The between-coefficient relationships of paper Sec. III-B.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Relationships {
    /// Stance knee coefficient from the hip coefficient of the same order (the stance hip is
    /// not encoded; the hip output stands for it).
    pub stance_knee_from_hip: Linear,
    /// Swing knee coefficient from the hip coefficient.
    pub swing_knee_from_hip: Linear,
    /// Stance ankle second-harmonic coefficient from its first.
    pub stance_ankle_second_from_first: Linear,
    /// Swing knee magnitude scale from its frequency: |mag| ≈ c0 + c1·ω + c2·ω² (scales the
    /// swing knee's random draw).
    pub swing_knee_magnitude_from_frequency: [f64; 3],
}

/// The whole model of one version.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariabilityModel {
    /// Version of Table I (1, 2 or 3; a file saying 0, the periodic gait, is refused).
    pub version: Version,
    /// Whether the correction polynomial is used (false for version 1).
    pub correction: bool,
    /// Phase where the correction polynomial joins the mean motion (paper: mid-step, 0.5).
    pub s_c: f64,
    /// What the Fourier terms run on (docs/variability.md, "Clock"): the phase rescaled to
    /// seconds (`phase`, the default) or the time since the step began (`time`). Written only
    /// when `time`, so phase models read and write as before.
    #[serde(default, skip_serializing_if = "Clock::is_phase")]
    pub clock: Clock,
    /// The four frequency distributions \[rad/s\].
    pub frequencies: [Normal; 4],
    /// The three magnitude distributions \[rad\].
    pub magnitudes: [Normal; 3],
    /// The joints, in output order hip, stance knee, swing knee, stance ankle, swing ankle.
    pub hip: JointVariability,
    /// See `hip`.
    pub stance_knee: JointVariability,
    /// See `hip`.
    pub swing_knee: JointVariability,
    /// See `hip`.
    pub stance_ankle: JointVariability,
    /// See `hip`.
    pub swing_ankle: JointVariability,
    /// Between-coefficient relationships.
    pub relationships: Relationships,
    /// A slow, persistent offset of the commanded posture (docs/variability.md,
    /// "Persistence"); `None`, the default: off, and not written, so models without it read
    /// and write as before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub persistence: Option<Persistence>,
}

/// The persistent offsets (docs/variability.md, "Persistence"): one value xₖ per step of a
/// long-memory source ([`crate::persistence::LongMemory`], unit variance, Hurst exponent
/// `hurst`) moves every joint's commanded motion by `offset[j]`·xₖ (one posture, moved
/// together), ramped in from the
/// step's start (value, slope and curvature zero there, so hybrid invariance is untouched) to
/// the model's `s_c` and held to touchdown.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Persistence {
    /// Hurst exponent H of the source (0.5: no memory; allowed 0.5 … 0.95).
    pub hurst: f64,
    /// Each joint's offset per unit of the source \[rad\] (its SD, with the sign that says which
    /// way it moves with the others), in output order hip, stance knee, swing knee, stance
    /// ankle, swing ankle (allowed −[`MAX_OFFSET`] … [`MAX_OFFSET`]).
    pub offset: [f64; 5],
    /// Speed regulation (docs/variability.md, "Speed regulated"): each joint's offset per unit
    /// of the step's relative phase-rate excess e = ṡ⁺/ṡ⁺₀ − 1 \[rad\], added to the persistent
    /// offset (ṡ⁺₀: the walk's first step's, on its periodic orbit). Zero (the default, not
    /// written): no regulation. Allowed −[`MAX_SPEED_CORRECTION`] … [`MAX_SPEED_CORRECTION`].
    #[serde(default, skip_serializing_if = "is_zero")]
    pub speed_correction: [f64; 5],
}

fn is_zero(x: &[f64; 5]) -> bool {
    x.iter().all(|v| *v == 0.0)
}

/// Largest |speed correction| \[rad per unit relative phase-rate excess\].
pub const MAX_SPEED_CORRECTION: f64 = 1.0;

/// Largest |offset| per unit of the source \[rad\] (about 3°; the adult settings use a fraction
/// of a degree).
pub const MAX_OFFSET: f64 = 0.05;

/// What a step's Fourier variability terms are a function of (docs/variability.md, "Clock").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Clock {
    /// τ = (s − s⁺)·T*: the phase rescaled to seconds, so the commanded motion depends on the
    /// state alone and the controller is time-invariant (the reconstruction's default).
    #[default]
    Phase,
    /// τ = t, the time since the step began: a slow step's terms run ahead of its phase, as a
    /// fit of the variability against time (the paper's ref. [5]) would have them. The
    /// correction polynomial stays a function of s.
    Time,
}

impl Clock {
    /// Whether this is [`Clock::Phase`].
    pub fn is_phase(&self) -> bool {
        *self == Clock::Phase
    }
}

/// A variability model that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A number is outside its range.
    #[error("variability model field `{field}` = {value}: allowed {allowed}")]
    OutOfRange {
        /// Dotted path of the field.
        field: String,
        /// Its value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// The file could not be read or parsed.
    #[error("variability model `{path}`: {reason}")]
    File {
        /// Path.
        path: String,
        /// Why.
        reason: String,
    },
}

fn check(field: String, value: f64, ok: bool, allowed: &'static str) -> Result<(), ModelError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            field,
            value,
            allowed,
        })
    }
}

/// The calibration group of each joint in output order: 0 the hip, 1 the knees, 2 the ankles
/// (magnitude multipliers come per group, docs/variability.md).
pub const MAGNITUDE_GROUPS: [usize; 5] = [0, 1, 1, 2, 2];

impl VariabilityModel {
    /// Multiply each joint's magnitude scale by its group's factor (hip, knees, ankles;
    /// [`MAGNITUDE_GROUPS`]).
    pub fn scale_magnitudes(&mut self, by: [f64; 3]) {
        for (joint, group) in self.joints_mut().into_iter().zip(MAGNITUDE_GROUPS) {
            joint.magnitude_scale *= by[group];
        }
    }

    /// The joints mutably, in output order.
    pub fn joints_mut(&mut self) -> [&mut JointVariability; 5] {
        [
            &mut self.hip,
            &mut self.stance_knee,
            &mut self.swing_knee,
            &mut self.stance_ankle,
            &mut self.swing_ankle,
        ]
    }

    /// The joints, in output order.
    pub fn joints(&self) -> [&JointVariability; 5] {
        [
            &self.hip,
            &self.stance_knee,
            &self.swing_knee,
            &self.stance_ankle,
            &self.swing_ankle,
        ]
    }

    /// Check every field against its allowed range.
    pub fn validate(&self) -> Result<(), ModelError> {
        check(
            "version".into(),
            f64::from(self.version.number()),
            !self.version.is_periodic(),
            "1, 2 or 3",
        )?;
        check(
            "s_c".into(),
            self.s_c,
            self.s_c > 0.0 && self.s_c < 1.0,
            "0 < s_c < 1",
        )?;
        for (i, n) in self.frequencies.iter().enumerate() {
            check(
                format!("frequencies[{i}].mean"),
                n.mean,
                n.mean > 0.0,
                "> 0 rad/s",
            )?;
            check(format!("frequencies[{i}].sd"), n.sd, n.sd >= 0.0, ">= 0")?;
        }
        for (i, n) in self.magnitudes.iter().enumerate() {
            check(format!("magnitudes[{i}].mean"), n.mean, true, "finite")?;
            check(format!("magnitudes[{i}].sd"), n.sd, n.sd >= 0.0, ">= 0")?;
        }
        // Hip and swing ankle have no relationship feeding them.
        let has_relationship = [false, true, true, true, false];
        for ((name, j), rel) in JOINTS.iter().zip(self.joints()).zip(has_relationship) {
            let f = |x: &str| format!("{name}.{x}");
            check(
                f("order"),
                j.order as f64,
                j.order == 1 || j.order == 2,
                "1 or 2",
            )?;
            check(
                f("frequency"),
                j.frequency as f64,
                j.frequency < 4,
                "0, 1, 2 or 3",
            )?;
            check(
                f("magnitude"),
                j.magnitude as f64,
                j.magnitude < 3,
                "0, 1 or 2",
            )?;
            check(
                f("magnitude_scale"),
                j.magnitude_scale,
                j.magnitude_scale >= 0.0,
                ">= 0",
            )?;
            check(
                f("lambda_p"),
                j.lambda_p,
                (0.0..=1.0).contains(&j.lambda_p),
                "0 <= lambda_p <= 1",
            )?;
            check(
                f("lambda_v"),
                j.lambda_v,
                (0.0..=1.0).contains(&j.lambda_v),
                "0 <= lambda_v <= 1",
            )?;
            check(f("range_sd"), j.range_sd, j.range_sd > 0.0, "> 0")?;
            for (which, b) in [("blend_a", &j.blend_a), ("blend_b", &j.blend_b)] {
                for (part, w) in [
                    ("random", b.random),
                    ("relationship", b.relationship),
                    ("invariance", b.invariance),
                ] {
                    check(
                        format!("{name}.{which}.{part}"),
                        w,
                        (0.0..=1.0).contains(&w),
                        "0 <= weight <= 1",
                    )?;
                }
                let sum = b.random + b.relationship + b.invariance;
                check(
                    format!("{name}.{which} (sum of weights)"),
                    sum,
                    (sum - 1.0).abs() < 1e-9,
                    "weights summing to 1",
                )?;
                if !rel {
                    check(
                        format!("{name}.{which}.relationship"),
                        b.relationship,
                        b.relationship == 0.0,
                        "0 (this joint has no relationship)",
                    )?;
                }
            }
        }
        let r = &self.relationships;
        for (name, l) in [
            ("relationships.stance_knee_from_hip", r.stance_knee_from_hip),
            ("relationships.swing_knee_from_hip", r.swing_knee_from_hip),
            (
                "relationships.stance_ankle_second_from_first",
                r.stance_ankle_second_from_first,
            ),
        ] {
            check(format!("{name}.slope"), l.slope, true, "finite")?;
            check(format!("{name}.intercept"), l.intercept, true, "finite")?;
        }
        if let Some(p) = &self.persistence {
            use crate::persistence::{MAX_HURST, MIN_HURST};
            check(
                "persistence.hurst".into(),
                p.hurst,
                (MIN_HURST..=MAX_HURST).contains(&p.hurst),
                "0.5 <= hurst <= 0.95",
            )?;
            for (name, o) in JOINTS.iter().zip(p.offset) {
                check(
                    format!("persistence.offset ({name})"),
                    o,
                    o.abs() <= MAX_OFFSET,
                    "-0.05 <= offset <= 0.05 rad",
                )?;
            }
            for (name, k) in JOINTS.iter().zip(p.speed_correction) {
                check(
                    format!("persistence.speed_correction ({name})"),
                    k,
                    k.abs() <= MAX_SPEED_CORRECTION,
                    "-1 <= speed_correction <= 1 rad",
                )?;
            }
        }
        for (i, c) in r.swing_knee_magnitude_from_frequency.iter().enumerate() {
            check(
                format!("relationships.swing_knee_magnitude_from_frequency[{i}]"),
                *c,
                true,
                "finite",
            )?;
        }
        Ok(())
    }

    /// Parse and validate TOML text.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ModelError> {
        let m: VariabilityModel = toml::from_str(text).map_err(|e| ModelError::File {
            path: origin.to_string(),
            reason: e.to_string(),
        })?;
        m.validate()?;
        Ok(m)
    }

    /// Read and validate a TOML file.
    pub fn load(path: &Path) -> Result<Self, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::File {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// The shipped default of a version (1, 2, 3), from `fixtures/variability/`.
    pub fn bundled(version: Version) -> Result<Self, ModelError> {
        let text = match version {
            Version::V1 => include_str!("../data/variability/version1.toml"),
            Version::V2 => include_str!("../data/variability/version2.toml"),
            Version::V3 => include_str!("../data/variability/version3.toml"),
            Version::Periodic => {
                return Err(ModelError::OutOfRange {
                    field: "version".into(),
                    value: 0.0,
                    allowed: "1, 2 or 3",
                });
            }
        };
        Self::from_toml(text, &format!("fixtures/variability/version{version}.toml"))
    }
}
