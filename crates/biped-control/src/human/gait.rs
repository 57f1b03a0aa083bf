//! A designed gait of the human model as walks use it: read once from its gait file
//! ([`crate::human::fixture::GaitFixture::gait`]) into fixed-size vectors, with its model, its Bézier
//! mean motion, its phase variable and its fixed point. Walks and controllers take this type,
//! so they depend neither on the file format nor on the design optimiser.

use crate::hzd::bezier::Bezier;
use crate::hzd::controller::{Actuators, Controller, Feedback};
use crate::hzd::motion::MeanMotion;
use crate::hzd::phase::{Phase, PhaseVariable};
use crate::hzd::zero_dynamics::{EnergyBarrier, GaitShape, zero_dynamics};
use biped_model::{HumanModel, Subject};
use nalgebra::{SMatrix, SVector};
use std::sync::OnceLock;

/// Bézier order of the mean motion (paper eq. 8).
pub const ORDER: usize = 5;
/// Coefficients per output.
pub const COEFFS: usize = ORDER + 1;
/// Number of coordinates of the human model (q1…q6).
pub const COORDINATES: usize = 6;
/// Number of outputs (q2…q6).
pub const OUTPUTS: usize = 5;
/// The shape of a human gait: mean motion, phase variable, θ⁺ and θ⁻.
pub type HumanShape = GaitShape<COORDINATES, OUTPUTS, COEFFS>;
/// The controller of a human gait under its mean motion.
pub type HumanController<'m, M = HumanModel> =
    Controller<'m, M, MeanMotion<OUTPUTS, COEFFS>, COORDINATES, 8, OUTPUTS, OUTPUTS>;

// The human model's actuators, beside its gait: the generic controller knows nothing of it.
impl Actuators<COORDINATES, OUTPUTS, OUTPUTS> {
    /// The human model: H0 = [0 I₅], B = [0; I₅] (paper eq. 1, 4).
    pub fn human6() -> Self {
        let b = SMatrix::<f64, COORDINATES, OUTPUTS>::from_fn(
            |i, j| if i == j + 1 { 1.0 } else { 0.0 },
        );
        let mut annihilator = SMatrix::<f64, 1, COORDINATES>::zeros();
        annihilator[0] = 1.0;
        Actuators::new(b.transpose(), b, annihilator)
    }
}

/// Energy margins below this are reported as it (a start with ṡ⁺ ≤ 0 has margin −∞: it is
/// already falling back).
pub const MARGIN_FLOOR: f64 = -10.0;

/// A periodic gait of the human model, built once from a checked gait file.
#[derive(Clone, Debug, PartialEq)]
pub struct Gait {
    subject: Subject,
    model: HumanModel,
    motion: Bezier<OUTPUTS, COEFFS>,
    phase: Phase<COORDINATES>,
    q_plus: SVector<f64, COORDINATES>,
    dq_plus: SVector<f64, COORDINATES>,
    q_minus: SVector<f64, COORDINATES>,
    dq_minus: SVector<f64, COORDINATES>,
    step_period: f64,
    speed: f64,
    /// The zero dynamics' potential barrier, computed on first use (about 1 ms).
    barrier: OnceLock<Option<EnergyBarrier>>,
}

/// The parts of a [`Gait`], for [`Gait::new`] (inside the crate only: every gait comes from a
/// checked gait file, [`crate::human::fixture::GaitFixture::gait`]).
#[derive(Clone, Debug)]
pub(crate) struct GaitParts {
    /// Which subject.
    pub(crate) subject: Subject,
    /// The model.
    pub(crate) model: HumanModel,
    /// The shape: mean motion h_cM, phase variable, θ⁺ < θ⁻.
    pub(crate) shape: HumanShape,
    /// Post-impact fixed point (q⁺, q̇⁺).
    pub(crate) fixed_point: (SVector<f64, COORDINATES>, SVector<f64, COORDINATES>),
    /// Pre-impact state (q⁻, q̇⁻) of the periodic step.
    pub(crate) pre_impact: (SVector<f64, COORDINATES>, SVector<f64, COORDINATES>),
    /// Step period T* \[s\].
    pub(crate) step_period: f64,
    /// Speed of the periodic gait \[m/s\].
    pub(crate) speed: f64,
}

impl Gait {
    /// The gait of `parts`, checked by the gait file's validation that read them.
    pub(crate) fn new(parts: GaitParts) -> Self {
        let GaitParts {
            subject,
            model,
            shape,
            fixed_point: (q_plus, dq_plus),
            pre_impact: (q_minus, dq_minus),
            step_period,
            speed,
        } = parts;
        Gait {
            subject,
            model,
            motion: shape.motion,
            phase: shape.phase(),
            q_plus,
            dq_plus,
            q_minus,
            dq_minus,
            step_period,
            speed,
            barrier: OnceLock::new(),
        }
    }

    /// The potential barrier of this gait's step on its zero dynamics (docs/control.md, "Energy
    /// margin"); `None` if the zero dynamics cannot be evaluated (a checked gait file always
    /// can).
    pub fn energy_barrier(&self) -> Option<&EnergyBarrier> {
        self.barrier
            .get_or_init(|| {
                zero_dynamics(
                    &self.model,
                    &Actuators::human6(),
                    &self.shape(),
                    &self.q_minus,
                )
                .ok()
                .map(|map| map.barrier())
            })
            .as_ref()
    }

    /// ṡ at the state (q, q̇) of this gait's model.
    pub fn ds_of(&self, q: &SVector<f64, COORDINATES>, dq: &SVector<f64, COORDINATES>) -> f64 {
        let phase = self.phase;
        phase.scale() * (phase.variable.kinematics(&self.model, q, dq).gradient * dq)[0]
    }

    /// The energy margin of a step that starts at (q⁺, q̇⁺), at least [`MARGIN_FLOOR`] (docs/control.md, "Energy margin"):
    /// the fraction of its starting zero-dynamics kinetic energy left at the top of the mean
    /// motion's potential barrier; 0 stalls, below 0 falls back. Measured on the mean motion's
    /// zero dynamics, so for a step with variability it is the margin its start state would
    /// have under the periodic gait's constraints.
    pub fn energy_margin_at(
        &self,
        q: &SVector<f64, COORDINATES>,
        dq: &SVector<f64, COORDINATES>,
    ) -> Option<f64> {
        let ds = self.ds_of(q, dq);
        let s = self.s_of(q);
        let z = if ds > 0.0 { ds * ds } else { 0.0 };
        self.energy_barrier()
            .map(|b| b.margin(z, s).max(MARGIN_FLOOR))
    }

    /// The periodic gait's energy margin (at its fixed point).
    pub fn energy_margin(&self) -> Option<f64> {
        self.energy_margin_at(&self.q_plus, &self.dq_plus)
    }

    /// Which subject.
    pub fn subject(&self) -> Subject {
        self.subject
    }

    /// The model of this gait.
    pub fn model(&self) -> &HumanModel {
        &self.model
    }

    /// The mean motion h_cM.
    pub fn motion(&self) -> Bezier<OUTPUTS, COEFFS> {
        self.motion
    }

    /// The phase variable with θ⁺, θ⁻.
    pub fn phase(&self) -> Phase<COORDINATES> {
        self.phase
    }

    /// The completed gait shape (mean motion and phase variable with θ⁺, θ⁻).
    pub fn shape(&self) -> HumanShape {
        GaitShape {
            motion: self.motion,
            variable: PhaseVariable::HipProgression,
            theta_plus: self.phase.theta_plus,
            theta_minus: self.phase.theta_minus,
        }
    }

    /// Post-impact fixed point (q⁺, q̇⁺).
    pub fn fixed_point(&self) -> (SVector<f64, COORDINATES>, SVector<f64, COORDINATES>) {
        (self.q_plus, self.dq_plus)
    }

    /// Pre-impact configuration q⁻ of the periodic step.
    pub fn q_minus(&self) -> SVector<f64, COORDINATES> {
        self.q_minus
    }

    /// Pre-impact velocity q̇⁻ of the periodic step.
    pub fn dq_minus(&self) -> SVector<f64, COORDINATES> {
        self.dq_minus
    }

    /// Step period T* \[s\].
    pub fn step_period(&self) -> f64 {
        self.step_period
    }

    /// Speed of the periodic gait \[m/s\].
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// ṡ just before the periodic touchdown.
    pub fn ds_minus(&self) -> f64 {
        self.ds_of(&self.q_minus, &self.dq_minus)
    }

    /// The phase s of configuration `q`.
    pub fn s_of(&self, q: &SVector<f64, COORDINATES>) -> f64 {
        self.phase
            .s_of_theta(self.phase.variable.theta(&self.model, q))
    }

    /// The controller of the periodic gait, on this gait's model.
    pub fn controller(&self) -> HumanController<'_> {
        Controller::new(
            &self.model,
            MeanMotion::new(self.motion),
            self.phase,
            Actuators::human6(),
            Feedback::default(),
        )
    }
}
