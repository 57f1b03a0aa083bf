//! Designed periodic gaits as files: `fixtures/gaits/{slow,average,fast}.json`, written by
//! `cargo xtask design-gaits` and read by every later layer.

use crate::bezier::Bezier;
use crate::controller::{Actuators, Controller, Feedback};
use crate::design::{COEFFS, DesignError, DesignSettings, Problem, SubjectTargets};
use crate::gait::GaitShape;
use crate::motion::MeanMotion;
use crate::phase::{Phase, PhaseVariable};
use crate::reference::ReferenceSet;
use biped_hybrid::periodic::{Eigenvalue, PeriodicOptions, find_periodic_orbit};
use biped_model::generated::human6;
use biped_model::{Human6, Subject};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Folder of the committed gait fixtures.
pub fn default_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/gaits")
}

/// Integration tolerance of the full-order confirmation.
pub const CONFIRM_TOLERANCE: f64 = 1e-10;

/// A designed gait, everything needed to reproduce and check it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitFixture {
    /// Which subject.
    pub subject: Subject,
    /// Model parameters.
    pub params: human6::Params,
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

    /// Read `dir/<subject>.json`.
    pub fn load(dir: &Path, subject: Subject) -> Result<Self, FixtureError> {
        let path = dir.join(format!("{}.json", subject.name()));
        let err = |reason: String| FixtureError::File {
            path: path.display().to_string(),
            reason,
        };
        let text = std::fs::read_to_string(&path)
            .map_err(|e| err(format!("{e} (run `cargo xtask design-gaits`)")))?;
        let fixture: GaitFixture = serde_json::from_str(&text).map_err(|e| err(e.to_string()))?;
        if fixture.subject != subject {
            return Err(err(format!("holds the {} gait", fixture.subject.name())));
        }
        if fixture.alpha.len() != 5 || fixture.alpha.iter().any(|r| r.len() != COEFFS) {
            return Err(err("alpha must be 5 rows of 6 coefficients".into()));
        }
        for (name, v) in [("q_plus", &fixture.q_plus), ("dq_plus", &fixture.dq_plus)] {
            if v.len() != 6 {
                return Err(err(format!("{name} must have 6 entries")));
            }
        }
        Human6::new(fixture.params).map_err(|e| err(e.to_string()))?;
        Ok(fixture)
    }

    /// Read the committed fixture of `subject`.
    pub fn bundled(subject: Subject) -> Result<Self, FixtureError> {
        Self::load(&default_dir(), subject)
    }

    /// Deterministic JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("fixture serialises") + "\n"
    }
}

/// Design the gait of `subject` and confirm it with the full-order Poincaré map.
pub fn design(subject: Subject) -> Result<GaitFixture, FixtureError> {
    let name = subject.name();
    let model = Human6::for_subject(subject);
    let targets = SubjectTargets::for_subject(subject);
    let settings = DesignSettings::default();
    let problem = Problem::new(&model, targets, ReferenceSet::bundled(), settings);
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
