//! Parameter validation, the three subjects, and Winter's anthropometry for the human model.

use crate::generated::human6;

/// A parameter outside the range the model allows.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A field is NaN or infinite.
    #[error("{model} parameter `{field}` must be finite, got {value}")]
    NotFinite {
        /// Model name.
        model: &'static str,
        /// Field name.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A field is outside its allowed range.
    #[error("{model} parameter `{field}` = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// Model name.
        model: &'static str,
        /// Field name.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
}

/// The allowed range of one parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Range {
    /// `> 0`.
    Positive,
    /// `≥ 0`.
    NonNegative,
    /// `|x| < π/4`: slopes steeper than 45° are not walking.
    Slope,
    /// `|x| ≤ π`.
    Angle,
}

impl Range {
    /// Whether the finite value `v` is in the range.
    pub fn allows(self, v: f64) -> bool {
        match self {
            Range::Positive => v > 0.0,
            Range::NonNegative => v >= 0.0,
            Range::Slope => v.abs() < std::f64::consts::FRAC_PI_4,
            Range::Angle => v.abs() <= std::f64::consts::PI,
        }
    }
    /// The range in words, as errors state it.
    pub fn words(self) -> &'static str {
        match self {
            Range::Positive => "> 0",
            Range::NonNegative => ">= 0",
            Range::Slope => "|slope| < pi/4 rad",
            Range::Angle => "|angle| <= pi rad",
        }
    }
}

/// One parameter of a model as its description states it (generated: `CompassParams::SPECS`
/// and the like, in field order).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// Field name.
    pub name: &'static str,
    /// Allowed range, checked by the model's `new`.
    pub range: Range,
    /// Meaning and unit.
    pub doc: &'static str,
    /// A span of physically typical values for tests that draw random parameter sets where
    /// scaling the default would not do (a zero default hides the terms the parameter enters);
    /// `None`: scale the default.
    pub typical: Option<(f64, f64)>,
}

/// Check each `(field, value, range)`; the first violation is reported.
pub(crate) fn check(
    model: &'static str,
    fields: &[(&'static str, f64, Range)],
) -> Result<(), ParamError> {
    for &(field, value, range) in fields {
        check_field(model, field, value, range)?;
    }
    Ok(())
}

/// Check each value against the spec of its field (`values` in the order of `specs`); the first
/// violation is reported. Generated parameter structs validate through this.
pub(crate) fn check_specs(
    model: &'static str,
    specs: &[ParamSpec],
    values: &[f64],
) -> Result<(), ParamError> {
    for (spec, &value) in specs.iter().zip(values) {
        check_field(model, spec.name, value, spec.range)?;
    }
    Ok(())
}

fn check_field(
    model: &'static str,
    field: &'static str,
    value: f64,
    range: Range,
) -> Result<(), ParamError> {
    if !value.is_finite() {
        return Err(ParamError::NotFinite {
            model,
            field,
            value,
        });
    }
    if !range.allows(value) {
        return Err(ParamError::OutOfRange {
            model,
            field,
            value,
            allowed: range.words(),
        });
    }
    Ok(())
}

/// One of the three subjects of the paper (docs/model.md; heights and masses are a
/// reconstruction: the paper used a slower, an about-average and a faster subject of its ref. \[5\]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Subject {
    /// h = 1.70 m, m = 65 kg.
    Slow,
    /// h = 1.75 m, m = 70 kg.
    Average,
    /// h = 1.81 m, m = 73 kg.
    Fast,
}

impl Subject {
    /// All subjects, slow to fast.
    pub const ALL: [Subject; 3] = [Subject::Slow, Subject::Average, Subject::Fast];

    /// Body height \[m\] (reconstruction, docs/model.md).
    pub fn height(self) -> f64 {
        match self {
            Subject::Slow => 1.70,
            Subject::Average => 1.75,
            Subject::Fast => 1.81,
        }
    }

    /// Body mass \[kg\] (reconstruction, docs/model.md).
    pub fn mass(self) -> f64 {
        match self {
            Subject::Slow => 65.0,
            Subject::Average => 70.0,
            Subject::Fast => 73.0,
        }
    }

    /// Lower-case name (`slow`, `average`, `fast`).
    pub fn name(self) -> &'static str {
        match self {
            Subject::Slow => "slow",
            Subject::Average => "average",
            Subject::Fast => "fast",
        }
    }
}

impl std::fmt::Display for Subject {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Subject {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "slow" => Ok(Subject::Slow),
            "average" => Ok(Subject::Average),
            "fast" => Ok(Subject::Fast),
            _ => Err(format!(
                "unknown subject `{s}`: allowed slow, average, fast"
            )),
        }
    }
}

/// Winter (2009) segment fractions used by the human model (docs/model.md, "Parameters").
pub(crate) mod winter {
    /// Thigh mass / body mass.
    pub(crate) const THIGH_MASS: f64 = 0.100;
    /// Shank mass / body mass.
    pub(crate) const SHANK_MASS: f64 = 0.0465;
    /// Foot mass / body mass.
    pub(crate) const FOOT_MASS: f64 = 0.0145;
    /// Thigh length / body height.
    pub(crate) const THIGH_LENGTH: f64 = 0.245;
    /// Thigh centre of mass from the hip / thigh length.
    pub(crate) const THIGH_COM: f64 = 0.433;
    /// Thigh radius of gyration about its centre of mass / thigh length.
    pub(crate) const THIGH_GYRATION: f64 = 0.323;
    /// Knee height / body height; the model shank runs from the knee to the model ankle,
    /// `KNEE_HEIGHT·h − R`.
    pub(crate) const KNEE_HEIGHT: f64 = 0.285;
    /// Physiological shank length / body height (reference for the shank's COM and gyration).
    pub(crate) const SHANK_LENGTH: f64 = 0.246;
    /// Shank centre of mass from the knee / physiological shank length.
    pub(crate) const SHANK_COM: f64 = 0.433;
    /// Shank radius of gyration about its centre of mass / physiological shank length.
    pub(crate) const SHANK_GYRATION: f64 = 0.302;
    /// Foot length / body height (reference for the foot's gyration).
    pub(crate) const FOOT_LENGTH: f64 = 0.152;
    /// Foot radius of gyration about its centre of mass / foot length.
    pub(crate) const FOOT_GYRATION: f64 = 0.475;
}

/// Foot geometry of the author's code for a 1.81 m subject, scaled with height (docs/model.md).
pub(crate) mod foot {
    /// Height of the subject the author's foot numbers belong to \[m\].
    pub(crate) const REFERENCE_HEIGHT: f64 = 1.81;
    /// Foot radius R for the reference subject \[m\] (author code).
    pub(crate) const REFERENCE_RADIUS: f64 = 0.26245;
    /// Ankle offset x_f for the reference subject \[m\] (author code).
    pub(crate) const REFERENCE_ANKLE_OFFSET: f64 = 0.0158;
    /// Direction of the ankle offset relative to the foot axis \[rad\] (reconstruction: along it).
    pub(crate) const ANKLE_OFFSET_ANGLE: f64 = 0.0;
    /// Foot centre of mass below the model ankle \[m\] (reconstruction: at the ankle point).
    pub(crate) const COM_OFFSET: f64 = 0.0;
}

/// Standard gravity \[m/s²\] (docs/model.md).
pub(crate) const GRAVITY: f64 = 9.81;

/// Human-model parameters for body height `h` \[m\] and mass `m` \[kg\] from Winter's tables.
pub(crate) fn human6_from_anthropometry(h: f64, m: f64) -> human6::Params {
    use winter::*;
    let radius = foot::REFERENCE_RADIUS / foot::REFERENCE_HEIGHT * h;
    let l_thigh = THIGH_LENGTH * h;
    let shank_ref = SHANK_LENGTH * h;
    let m_thigh = THIGH_MASS * m;
    let m_shank = SHANK_MASS * m;
    let m_foot = FOOT_MASS * m;
    human6::Params {
        m_hat: m - 2.0 * (m_thigh + m_shank + m_foot),
        m_thigh,
        m_shank,
        m_foot,
        l_thigh,
        l_shank: KNEE_HEIGHT * h - radius,
        c_thigh: THIGH_COM * l_thigh,
        c_shank: SHANK_COM * shank_ref,
        i_thigh: m_thigh * (THIGH_GYRATION * l_thigh).powi(2),
        i_shank: m_shank * (SHANK_GYRATION * shank_ref).powi(2),
        i_foot: m_foot * (FOOT_GYRATION * FOOT_LENGTH * h).powi(2),
        radius,
        ankle_offset: foot::REFERENCE_ANKLE_OFFSET / foot::REFERENCE_HEIGHT * h,
        ankle_offset_angle: foot::ANKLE_OFFSET_ANGLE,
        foot_com_offset: foot::COM_OFFSET,
        g: GRAVITY,
        slope: 0.0,
    }
}
