//! Designed periodic gaits as files: `fixtures/gaits/{slow,average,fast}.json`, written by
//! `cargo xtask design-gaits` and read by every later layer.

use crate::bezier::Bezier;
use crate::controller::{Actuators, Controller, Feedback};
use crate::design::{COEFFS, DesignError, DesignSettings, Problem, SubjectTargets};
use crate::gait::GaitShape;
use crate::motion::MeanMotion;
use crate::phase::{Phase, PhaseVariable};
use biped_hybrid::periodic::{Eigenvalue, PeriodicOptions, find_periodic_orbit};
use biped_model::{Human6, Subject};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The committed gait fixture of `subject` (`fixtures/gaits/<subject>.json`), compiled into the
/// program so that it needs no files at run time: the bytes `cargo xtask design-gaits` wrote.
pub fn bundled_json(subject: Subject) -> &'static str {
    match subject {
        Subject::Slow => include_str!("../data/gaits/slow.json"),
        Subject::Average => include_str!("../data/gaits/average.json"),
        Subject::Fast => include_str!("../data/gaits/fast.json"),
    }
}

/// Number of coordinates of the human model (length of `q_plus`, `dq_plus`, `q_minus`,
/// `dq_minus`).
pub const COORDINATES: usize = 6;

/// Number of outputs (rows of `alpha`: q2…q6).
pub const OUTPUTS: usize = 5;

/// Number of full-order Poincaré eigenvalues (the state q, q̇ has 12 entries).
pub const EIGENVALUES: usize = 12;

/// Largest |Bézier coefficient| a gait file may hold \[rad\]: the coefficients are control
/// points of joint angles (the committed gaits stay within 2.1 rad).
pub const MAX_COEFFICIENT: f64 = std::f64::consts::TAU;

/// Largest |θ⁺|, |θ⁻| (hip progression from the stance foot) a gait file may hold \[m\]: a step
/// is shorter than two leg lengths.
pub const MAX_THETA: f64 = 2.0;

/// Longest step period a gait file may hold \[s\] (a human step lasts about 0.5 s; the walk
/// ends a step that lasts a few periods).
pub const MAX_STEP_PERIOD: f64 = 10.0;

/// Integration tolerance of the full-order confirmation.
pub const CONFIRM_TOLERANCE: f64 = 1e-10;

/// A designed gait, everything needed to reproduce and check it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitFixture {
    /// Which subject.
    pub subject: Subject,
    /// Model parameters.
    pub params: biped_model::Human6Params,
    /// Target speed \[m/s\].
    pub target_speed: f64,
    /// Target stride period \[s\].
    pub target_stride_period: f64,
    /// Bézier coefficients α: `alpha[j][k]` is coefficient k of output j (q2…q6).
    pub alpha: Vec<Vec<f64>>,
    /// θ⁺ (hip progression at the start of the step) \[m\].
    pub theta_plus: f64,
    /// θ⁻ \[m\].
    pub theta_minus: f64,
    /// Post-impact fixed point q⁺.
    pub q_plus: Vec<f64>,
    /// Post-impact fixed point q̇⁺.
    pub dq_plus: Vec<f64>,
    /// Pre-impact state q⁻.
    pub q_minus: Vec<f64>,
    /// Pre-impact state q̇⁻.
    pub dq_minus: Vec<f64>,
    /// Step period T* \[s\].
    pub step_period: f64,
    /// Stride period 2T* \[s\].
    pub stride_period: f64,
    /// Speed \[m/s\].
    pub speed: f64,
    /// Step length (contact to contact at impact) \[m\].
    pub step_length: f64,
    /// Eigenvalue of the restricted Poincaré map on the zero dynamics.
    pub restricted_eigenvalue: f64,
    /// Eigenvalues of the full-order Poincaré map (ε = 0.1 s), largest modulus first.
    pub eigenvalues: Vec<Eigenvalue>,
    /// RMS error of hip and knee angles against the reference \[deg\].
    pub fit_rms_deg: f64,
    /// Final least-squares cost of the design.
    pub cost: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// The design settings used.
    pub settings: DesignSettings,
}

/// Why a fixture could not be produced or read.
#[derive(Debug, thiserror::Error)]
pub enum FixtureError {
    /// Design failed.
    #[error("design of the {subject} gait failed: {source}")]
    Design {
        /// Subject.
        subject: &'static str,
        /// Why.
        source: DesignError,
    },
    /// The full-order confirmation failed.
    #[error("full-order confirmation of the {subject} gait failed: {reason}")]
    Confirm {
        /// Subject.
        subject: &'static str,
        /// Why.
        reason: String,
    },
    /// Reading or parsing the file.
    #[error("gait fixture `{path}`: {reason}")]
    File {
        /// Path.
        path: String,
        /// Why.
        reason: String,
    },
    /// A field of the file is missing, of the wrong type or shape, or out of its range.
    #[error("gait fixture `{path}`: {error}")]
    Field {
        /// Path.
        path: String,
        /// Which field and why.
        error: FieldError,
    },
}

/// One field of a gait fixture that cannot be used.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("field `{field}` {problem}")]
pub struct FieldError {
    /// Dotted path of the field, with positions (`q_minus`, `alpha[2][3]`, `params.m_hat`).
    pub field: String,
    /// What is wrong and what is allowed, in words (`has 2 entries: expected 6`).
    pub problem: String,
}

fn bad(field: impl Into<String>, problem: impl Into<String>) -> FieldError {
    FieldError {
        field: field.into(),
        problem: problem.into(),
    }
}

/// `v` is finite and `ok`; `allowed` says what is.
fn in_range(field: &str, v: f64, ok: bool, allowed: &str) -> Result<(), FieldError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(bad(field, format!("= {v:?}: allowed {allowed}")))
    }
}

fn finite(field: &str, v: f64) -> Result<(), FieldError> {
    in_range(field, v, true, "a finite number")
}

fn positive(field: &str, v: f64, unit: &str) -> Result<(), FieldError> {
    in_range(field, v, v > 0.0, &format!("> 0 {unit}"))
}

/// Exactly `len` entries, each finite and `ok`.
fn entries(
    field: &str,
    v: &[f64],
    len: usize,
    ok: impl Fn(f64) -> bool,
    allowed: &str,
) -> Result<(), FieldError> {
    if v.len() != len {
        return Err(bad(
            field,
            format!("has {} entries: expected {len} ({allowed})", v.len()),
        ));
    }
    for (i, &x) in v.iter().enumerate() {
        in_range(&format!("{field}[{i}]"), x, ok(x), allowed)?;
    }
    Ok(())
}

/// The JSON type each field must have, to name the field when the file does not parse.
#[derive(Clone, Copy, Debug)]
enum Kind {
    Number,
    Count,
    Subject,
    Numbers,
    Rows,
    Eigenvalues,
    Params,
    Settings,
}

/// Every field of [`GaitFixture`] in declaration order, with its JSON type.
const FIELDS: [(&str, Kind); 21] = [
    ("subject", Kind::Subject),
    ("params", Kind::Params),
    ("target_speed", Kind::Number),
    ("target_stride_period", Kind::Number),
    ("alpha", Kind::Rows),
    ("theta_plus", Kind::Number),
    ("theta_minus", Kind::Number),
    ("q_plus", Kind::Numbers),
    ("dq_plus", Kind::Numbers),
    ("q_minus", Kind::Numbers),
    ("dq_minus", Kind::Numbers),
    ("step_period", Kind::Number),
    ("stride_period", Kind::Number),
    ("speed", Kind::Number),
    ("step_length", Kind::Number),
    ("restricted_eigenvalue", Kind::Number),
    ("eigenvalues", Kind::Eigenvalues),
    ("fit_rms_deg", Kind::Number),
    ("cost", Kind::Number),
    ("iterations", Kind::Count),
    ("settings", Kind::Settings),
];

/// What a JSON value is, in words (`null`, `a string`, `= -1.5`).
fn describe(v: &serde_json::Value) -> String {
    use serde_json::Value;
    match v {
        Value::Null => "is null".into(),
        Value::Bool(b) => format!("is the boolean {b}"),
        Value::Number(n) => format!("= {n}"),
        Value::String(t) => format!("is the string {t:?}"),
        Value::Array(a) => format!("is an array of {} entries", a.len()),
        Value::Object(_) => "is an object".into(),
    }
}

fn expect_number(field: &str, v: &serde_json::Value) -> Result<(), FieldError> {
    if v.is_number() {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("{}: expected a finite number", describe(v)),
        ))
    }
}

fn expect_array<'v>(
    field: &str,
    v: &'v serde_json::Value,
    what: &str,
) -> Result<&'v Vec<serde_json::Value>, FieldError> {
    v.as_array().ok_or_else(|| {
        bad(
            field,
            format!("{}: expected an array of {what}", describe(v)),
        )
    })
}

fn expect_object<'v>(
    field: &str,
    v: &'v serde_json::Value,
) -> Result<&'v serde_json::Map<String, serde_json::Value>, FieldError> {
    v.as_object()
        .ok_or_else(|| bad(field, format!("{}: expected an object", describe(v))))
}

/// The fields of an object of numbers (`template`: a serialised default), each present and a
/// number, whole where the template's is; `exact`: no other fields allowed.
fn check_numbers_object(
    field: &str,
    v: &serde_json::Value,
    template: &serde_json::Value,
    exact: bool,
) -> Result<(), FieldError> {
    let obj = expect_object(field, v)?;
    let template = template
        .as_object()
        .expect("a struct serialises to an object");
    for (name, t) in template {
        let path = format!("{field}.{name}");
        match obj.get(name) {
            None => return Err(bad(path, "is missing")),
            Some(x) if t.is_u64() && !x.is_u64() => {
                return Err(bad(
                    path,
                    format!("{}: expected a whole number >= 0", describe(x)),
                ));
            }
            Some(x) => expect_number(&path, x)?,
        }
    }
    if exact && let Some(name) = obj.keys().find(|k| !template.contains_key(*k)) {
        return Err(bad(
            format!("{field}.{name}"),
            format!(
                "is not a field: expected only {}",
                template.keys().cloned().collect::<Vec<_>>().join(", ")
            ),
        ));
    }
    Ok(())
}

fn check_kind(field: &str, v: &serde_json::Value, kind: Kind) -> Result<(), FieldError> {
    match kind {
        Kind::Number => expect_number(field, v),
        Kind::Count => {
            if v.is_u64() {
                Ok(())
            } else {
                Err(bad(
                    field,
                    format!("{}: expected a whole number >= 0", describe(v)),
                ))
            }
        }
        Kind::Subject => match v.as_str().map(str::parse::<Subject>) {
            Some(Ok(_)) => Ok(()),
            _ => Err(bad(
                field,
                format!("{}: allowed \"slow\", \"average\", \"fast\"", describe(v)),
            )),
        },
        Kind::Numbers => {
            for (i, x) in expect_array(field, v, "numbers")?.iter().enumerate() {
                expect_number(&format!("{field}[{i}]"), x)?;
            }
            Ok(())
        }
        Kind::Rows => {
            for (i, row) in expect_array(field, v, "rows")?.iter().enumerate() {
                let name = format!("{field}[{i}]");
                for (j, x) in expect_array(&name, row, "numbers")?.iter().enumerate() {
                    expect_number(&format!("{name}[{j}]"), x)?;
                }
            }
            Ok(())
        }
        Kind::Eigenvalues => {
            let template = serde_json::json!({ "re": 0.0, "im": 0.0 });
            for (i, e) in expect_array(field, v, "{re, im} objects")?
                .iter()
                .enumerate()
            {
                check_numbers_object(&format!("{field}[{i}]"), e, &template, false)?;
            }
            Ok(())
        }
        Kind::Params => {
            let template = serde_json::to_value(Human6::for_subject(Subject::Average).params())
                .expect("parameters serialise");
            check_numbers_object(field, v, &template, true)
        }
        Kind::Settings => {
            let mut template =
                serde_json::to_value(DesignSettings::default()).expect("settings serialise");
            // `reference` is a name, not a number, and optional (gait files from before it
            // existed fit the default curves): checked on its own.
            template
                .as_object_mut()
                .expect("settings are an object")
                .remove("reference");
            let mut numbers = v.clone();
            if let Some(obj) = numbers.as_object_mut()
                && let Some(r) = obj.remove("reference")
                && serde_json::from_value::<crate::design::ReferenceCurves>(r.clone()).is_err()
            {
                return Err(bad(
                    "settings.reference",
                    format!("is {r}: allowed \"schwartz\" or \"winter\""),
                ));
            }
            check_numbers_object(field, &numbers, &template, false)
        }
    }
}

/// Name the field of `text` that made it fail to parse as a [`GaitFixture`] (`None` if the text
/// is not JSON, or the field cannot be found: serde's message is used then).
fn diagnose(text: &str) -> Option<FieldError> {
    let value: serde_json::Value = serde_json::from_str(text).ok()?;
    let obj = value.as_object()?;
    for (name, kind) in FIELDS {
        let result = match obj.get(name) {
            None => Err(bad(name, "is missing")),
            Some(v) => check_kind(name, v, kind),
        };
        if let Err(e) = result {
            return Some(e);
        }
    }
    None
}

/// serde's message, with the text of the line it points at (which names the field in a
/// pretty-printed file).
fn parse_message(text: &str, e: &serde_json::Error) -> String {
    let line = text
        .lines()
        .nth(e.line().saturating_sub(1))
        .map(str::trim)
        .filter(|l| e.line() > 0 && !l.is_empty() && l.len() <= 120);
    match line {
        Some(l) => format!("{e} (`{l}`)"),
        None => e.to_string(),
    }
}

impl GaitFixture {
    /// The model of this gait.
    pub fn model(&self) -> Human6 {
        Human6::new(self.params).expect("fixture parameters were validated when designed")
    }

    /// The mean motion h_cM.
    pub fn motion(&self) -> Bezier<5, COEFFS> {
        Bezier::from_matrix(&SMatrix::<f64, 5, COEFFS>::from_fn(|j, k| self.alpha[j][k]))
    }

    /// The phase variable with θ⁺, θ⁻.
    pub fn phase(&self) -> Phase<6> {
        self.shape().phase()
    }

    /// The completed gait shape (mean motion and phase variable with θ⁺, θ⁻).
    pub fn shape(&self) -> crate::design::HumanShape {
        crate::gait::GaitShape {
            motion: self.motion(),
            variable: PhaseVariable::HipProgression,
            theta_plus: self.theta_plus,
            theta_minus: self.theta_minus,
        }
    }

    /// ṡ just before the periodic touchdown.
    pub fn ds_minus(&self) -> f64 {
        let model = self.model();
        let phase = self.phase();
        let q = SVector::<f64, 6>::from_column_slice(&self.q_minus);
        let dq = SVector::<f64, 6>::from_column_slice(&self.dq_minus);
        phase.scale() * (phase.variable.kinematics(&model, &q, &dq).gradient * dq)[0]
    }

    /// The controller of the periodic gait for `model`.
    pub fn controller<'m>(
        &self,
        model: &'m Human6,
    ) -> Controller<'m, Human6, MeanMotion<5, COEFFS>, 6, 8, 5> {
        Controller {
            model,
            motion: MeanMotion::new(self.motion()),
            phase: self.phase(),
            actuators: Actuators::human6(),
            feedback: Feedback::default(),
        }
    }

    /// Post-impact fixed point.
    pub fn fixed_point(&self) -> (SVector<f64, 6>, SVector<f64, 6>) {
        (
            SVector::from_column_slice(&self.q_plus),
            SVector::from_column_slice(&self.dq_plus),
        )
    }

    /// Read `dir/<subject>.json` and check every field ([`GaitFixture::from_json`]).
    pub fn load(dir: &Path, subject: Subject) -> Result<Self, FixtureError> {
        let path = dir.join(format!("{}.json", subject.name()));
        let text = std::fs::read_to_string(&path).map_err(|e| FixtureError::File {
            path: path.display().to_string(),
            reason: format!("{e} (run `cargo xtask design-gaits`)"),
        })?;
        Self::from_json(&text, &path.display().to_string(), subject)
    }

    /// The committed fixture of `subject`, compiled into the program ([`bundled_json`]).
    pub fn bundled(subject: Subject) -> Result<Self, FixtureError> {
        Self::from_json(
            bundled_json(subject),
            &format!("fixtures/gaits/{}.json (bundled)", subject.name()),
            subject,
        )
    }

    /// Parse the gait of `subject` from JSON text read from `origin` (named in errors) and check
    /// every field ([`GaitFixture::validate`]): a missing field, a value of the wrong type, a
    /// vector of the wrong length or a value out of range is an error naming the field.
    pub fn from_json(text: &str, origin: &str, subject: Subject) -> Result<Self, FixtureError> {
        let field = |error: FieldError| FixtureError::Field {
            path: origin.to_string(),
            error,
        };
        let fixture: GaitFixture =
            serde_json::from_str(text).map_err(|e| match diagnose(text) {
                Some(error) => field(error),
                None => FixtureError::File {
                    path: origin.to_string(),
                    reason: parse_message(text, &e),
                },
            })?;
        if fixture.subject != subject {
            return Err(field(bad(
                "subject",
                format!(
                    "is {:?}: expected {:?} (the file of the {subject} gait)",
                    fixture.subject.name(),
                    subject.name()
                ),
            )));
        }
        fixture.validate().map_err(field)?;
        Ok(fixture)
    }

    /// Check every field: vector lengths and finiteness, positive durations, speeds and lengths,
    /// θ⁻ > θ⁺, the model parameters' ranges, the settings' ranges. The first problem is
    /// reported, naming the field and what is allowed.
    pub fn validate(&self) -> Result<(), FieldError> {
        use biped_model::ParamError;
        Human6::new(self.params).map_err(|e| match e {
            ParamError::NotFinite { field, value, .. } => bad(
                format!("params.{field}"),
                format!("= {value:?}: allowed a finite number"),
            ),
            ParamError::OutOfRange {
                field,
                value,
                allowed,
                ..
            } => bad(
                format!("params.{field}"),
                format!("= {value:?}: allowed {allowed}"),
            ),
        })?;
        positive("target_speed", self.target_speed, "m/s")?;
        positive("target_stride_period", self.target_stride_period, "s")?;
        if self.alpha.len() != OUTPUTS {
            return Err(bad(
                "alpha",
                format!(
                    "has {} rows: expected {OUTPUTS} rows (q2..q6) of {COEFFS} coefficients",
                    self.alpha.len()
                ),
            ));
        }
        for (j, row) in self.alpha.iter().enumerate() {
            entries(
                &format!("alpha[{j}]"),
                row,
                COEFFS,
                |x| x.abs() <= MAX_COEFFICIENT,
                "Bezier coefficients with |alpha| <= 2 pi rad",
            )?;
        }
        in_range(
            "theta_plus",
            self.theta_plus,
            self.theta_plus.abs() <= MAX_THETA,
            "|theta_plus| <= 2 m",
        )?;
        in_range(
            "theta_minus",
            self.theta_minus,
            self.theta_minus > self.theta_plus && self.theta_minus.abs() <= MAX_THETA,
            &format!("theta_plus = {:?} < theta_minus <= 2 m", self.theta_plus),
        )?;
        let angle = |x: f64| x.abs() <= std::f64::consts::PI;
        let angles = "angles with |q| <= pi rad";
        let rates = "finite velocities [rad/s]";
        entries("q_plus", &self.q_plus, COORDINATES, angle, angles)?;
        entries("dq_plus", &self.dq_plus, COORDINATES, |_| true, rates)?;
        entries("q_minus", &self.q_minus, COORDINATES, angle, angles)?;
        entries("dq_minus", &self.dq_minus, COORDINATES, |_| true, rates)?;
        in_range(
            "step_period",
            self.step_period,
            self.step_period > 0.0 && self.step_period <= MAX_STEP_PERIOD,
            "0 < step_period <= 10 s",
        )?;
        in_range(
            "stride_period",
            self.stride_period,
            (self.stride_period - 2.0 * self.step_period).abs() <= 1e-9 * self.stride_period,
            &format!(
                "2 x step_period = {:?} s (a stride is two steps)",
                2.0 * self.step_period
            ),
        )?;
        positive("speed", self.speed, "m/s")?;
        positive("step_length", self.step_length, "m")?;
        finite("restricted_eigenvalue", self.restricted_eigenvalue)?;
        if self.eigenvalues.len() != EIGENVALUES {
            return Err(bad(
                "eigenvalues",
                format!(
                    "has {} entries: expected {EIGENVALUES} (one per state q, dq)",
                    self.eigenvalues.len()
                ),
            ));
        }
        for (i, e) in self.eigenvalues.iter().enumerate() {
            finite(&format!("eigenvalues[{i}].re"), e.re)?;
            finite(&format!("eigenvalues[{i}].im"), e.im)?;
        }
        in_range(
            "fit_rms_deg",
            self.fit_rms_deg,
            self.fit_rms_deg >= 0.0,
            ">= 0 deg",
        )?;
        in_range("cost", self.cost, self.cost >= 0.0, ">= 0")?;
        validate_settings(&self.settings)
    }

    /// Deterministic JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("fixture serialises") + "\n"
    }
}

/// The design settings' ranges (`settings.<field>`).
fn validate_settings(st: &DesignSettings) -> Result<(), FieldError> {
    let f = |name: &str| format!("settings.{name}");
    positive(&f("fit_scale"), st.fit_scale, "rad")?;
    positive(&f("speed_tolerance"), st.speed_tolerance, "")?;
    positive(&f("period_tolerance"), st.period_tolerance, "")?;
    positive(&f("torque_scale"), st.torque_scale, "N m")?;
    in_range(
        &f("ankle_fit_weight"),
        st.ankle_fit_weight,
        st.ankle_fit_weight >= 0.0,
        ">= 0",
    )?;
    in_range(&f("clearance"), st.clearance, st.clearance >= 0.0, ">= 0 m")?;
    positive(&f("friction"), st.friction, "")?;
    in_range(
        &f("friction_margin"),
        st.friction_margin,
        st.friction_margin > 0.0 && st.friction_margin <= 1.0,
        "0 < friction_margin <= 1",
    )?;
    in_range(
        &f("min_normal_fraction"),
        st.min_normal_fraction,
        (0.0..=1.0).contains(&st.min_normal_fraction),
        "0 <= min_normal_fraction <= 1",
    )?;
    in_range(
        &f("max_eigenvalue"),
        st.max_eigenvalue,
        st.max_eigenvalue > 0.0 && st.max_eigenvalue <= 1.0,
        "0 < max_eigenvalue <= 1",
    )?;
    in_range(
        &f("late_touchdown_shift"),
        st.late_touchdown_shift,
        (0.0..=0.5).contains(&st.late_touchdown_shift),
        "0 <= late_touchdown_shift <= 0.5",
    )?;
    in_range(
        &f("late_touchdown_min_normal"),
        st.late_touchdown_min_normal,
        st.late_touchdown_min_normal >= 0.0,
        ">= 0",
    )?;
    if let Some(max) = st.max_normal_fraction {
        in_range(
            &f("max_normal_fraction"),
            max,
            max > st.min_normal_fraction,
            "> min_normal_fraction",
        )?;
    }
    if st.max_iterations == 0 {
        return Err(bad(f("max_iterations"), "= 0: allowed >= 1"));
    }
    if st.samples < 2 {
        return Err(bad(f("samples"), format!("= {}: allowed >= 2", st.samples)));
    }
    Ok(())
}

/// Design the gait of `subject` and confirm it with the full-order Poincaré map.
pub fn design(subject: Subject) -> Result<GaitFixture, FixtureError> {
    design_with(subject, &DesignSettings::default())
}

/// [`design`] with other design settings (a sweep's point, docs/calibration.md).
pub fn design_with(
    subject: Subject,
    settings: &DesignSettings,
) -> Result<GaitFixture, FixtureError> {
    let name = subject.name();
    let model = Human6::for_subject(subject);
    let targets = SubjectTargets::for_subject(subject);
    let settings = *settings;
    let problem = Problem::new(&model, targets, settings.reference.set(), settings);
    let designed = problem.solve().map_err(|source| FixtureError::Design {
        subject: name,
        source,
    })?;
    let g = &designed.gait;
    let shape: GaitShape<6, 5, COEFFS> = g.shape;
    let mut fixture = GaitFixture {
        subject,
        params: *model.params(),
        target_speed: targets.speed,
        target_stride_period: targets.stride_period,
        alpha: (0..5)
            .map(|j| shape.motion.coefficients().iter().map(|c| c[j]).collect())
            .collect(),
        theta_plus: shape.theta_plus,
        theta_minus: shape.theta_minus,
        q_plus: g.q_plus.iter().copied().collect(),
        dq_plus: g.dq_plus.iter().copied().collect(),
        q_minus: g.q_minus.iter().copied().collect(),
        dq_minus: g.dq_minus.iter().copied().collect(),
        step_period: g.step_period,
        stride_period: 2.0 * g.step_period,
        speed: designed.speed,
        step_length: designed.step_length,
        restricted_eigenvalue: g.eigenvalue,
        eigenvalues: Vec::new(),
        fit_rms_deg: designed.fit_rms.to_degrees(),
        cost: designed.cost,
        iterations: designed.iterations,
        settings,
    };
    let mut controller = fixture.controller(&model);
    let (q, dq) = fixture.fixed_point();
    let orbit =
        find_periodic_orbit::<_, _, 6, 8, 12>(&model, &mut controller, &q, &dq, &confirm_options())
            .map_err(|e| FixtureError::Confirm {
                subject: name,
                reason: e.to_string(),
            })?;
    fixture.eigenvalues = orbit.eigenvalues.clone();
    // The full-order fixed point refines the zero-dynamics one (they agree to the grid error).
    fixture.q_plus = orbit.q.iter().copied().collect();
    fixture.dq_plus = orbit.dq.iter().copied().collect();
    fixture.step_period = orbit.step_period();
    fixture.stride_period = 2.0 * orbit.step_period();
    fixture.speed = orbit.speed();
    fixture.step_length = orbit.step_length();
    fixture.q_minus = orbit.step.q_minus.iter().copied().collect();
    fixture.dq_minus = orbit.step.dq_minus.iter().copied().collect();
    Ok(fixture)
}

/// Options of the full-order fixed-point search for the human gaits.
pub fn confirm_options() -> PeriodicOptions {
    let mut o = PeriodicOptions::default();
    o.step.integrator.rtol = CONFIRM_TOLERANCE;
    o.step.integrator.atol = CONFIRM_TOLERANCE;
    // The residual is limited by the integration tolerance, not by Newton.
    o.tolerance = 1e-8;
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn average() -> GaitFixture {
        GaitFixture::bundled(Subject::Average).unwrap()
    }

    #[test]
    fn the_bundled_gaits_are_the_committed_files_and_pass_every_check() {
        for subject in Subject::ALL {
            let f = GaitFixture::bundled(subject).unwrap();
            assert_eq!(f.subject, subject);
            let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/gaits");
            let path = dir.join(format!("{}.json", subject.name()));
            assert_eq!(
                bundled_json(subject),
                std::fs::read_to_string(path).unwrap()
            );
            assert_eq!(GaitFixture::load(&dir, subject).unwrap(), f);
        }
    }

    #[test]
    fn the_field_list_is_the_struct() {
        let v = serde_json::to_value(average()).unwrap();
        let mut keys: Vec<&String> = v.as_object().unwrap().keys().collect();
        keys.sort_unstable();
        let mut fields: Vec<&str> = FIELDS.iter().map(|(n, _)| *n).collect();
        fields.sort_unstable();
        assert_eq!(keys, fields);
        assert_eq!(diagnose(bundled_json(Subject::Average)), None);
    }

    fn problem(change: impl Fn(&mut GaitFixture)) -> FieldError {
        let mut f = average();
        change(&mut f);
        f.validate().unwrap_err()
    }

    #[test]
    fn validate_names_the_field_and_what_is_allowed() {
        let e = problem(|f| f.dq_minus.truncate(2));
        assert_eq!(
            e.to_string(),
            "field `dq_minus` has 2 entries: expected 6 (finite velocities [rad/s])"
        );
        let e = problem(|f| f.dq_plus[4] = f64::NAN);
        assert_eq!(e.field, "dq_plus[4]");
        let e = problem(|f| f.step_period = -1.0);
        assert_eq!(
            e.to_string(),
            "field `step_period` = -1.0: allowed 0 < step_period <= 10 s"
        );
        let e = problem(|f| f.step_period = f64::INFINITY);
        assert_eq!(e.field, "step_period");
        let e = problem(|f| f.params.m_thigh = 0.0);
        assert_eq!(e.field, "params.m_thigh");
        let e = problem(|f| f.alpha[1].push(0.0));
        assert_eq!(e.field, "alpha[1]");
        let e = problem(|f| f.eigenvalues[11].im = f64::NAN);
        assert_eq!(e.field, "eigenvalues[11].im");
        let e = problem(|f| f.settings.late_touchdown_shift = 0.9);
        assert_eq!(e.field, "settings.late_touchdown_shift");
        let e = problem(|f| f.settings.samples = 1);
        assert_eq!(e.to_string(), "field `settings.samples` = 1: allowed >= 2");
        let e = problem(|f| f.target_speed = 0.0);
        assert_eq!(e.field, "target_speed");
    }

    #[test]
    fn a_file_that_does_not_parse_names_its_field() {
        let mut v: serde_json::Value = serde_json::from_str(bundled_json(Subject::Fast)).unwrap();
        v["settings"]["max_iterations"] = serde_json::json!("many");
        let text = serde_json::to_string(&v).unwrap();
        let e = GaitFixture::from_json(&text, "x.json", Subject::Fast).unwrap_err();
        assert_eq!(
            e.to_string(),
            "gait fixture `x.json`: field `settings.max_iterations` is the string \"many\": \
             expected a whole number >= 0"
        );
        let e = GaitFixture::from_json(bundled_json(Subject::Fast), "x.json", Subject::Slow)
            .unwrap_err();
        assert!(
            e.to_string()
                .contains("field `subject` is \"fast\": expected \"slow\""),
            "{e}"
        );
    }
}
