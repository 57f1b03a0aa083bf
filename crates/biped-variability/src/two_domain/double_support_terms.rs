//! Double support's variability: the Fourier terms and corrections of its three joint
//! outputs, drawn at every heel strike (docs/double-support.md, "Variability").

use crate::generator::{Correction, Fourier, Generator, StartDifference, StepDraw};
use biped_control::human::two_domain::{DS_COEFFS, DS_JOINTS};
use biped_control::hzd::controller::BREAKPOINT_MARGIN;
use biped_control::hzd::double_support::{CurveTerms, DoubleSupportController, DoubleSupportError};
use biped_hybrid::{ClosedLoop, ConstrainedLoop};
use biped_model::{HumanModel, Model};
use nalgebra::{SVector, Vector2};
use std::cell::{Cell, RefCell};

/// The variability model's joints (hip, stance knee, swing knee, stance ankle, swing ankle) that
/// the double support's outputs are, in the order of [`DS_JOINTS`] (q3, q4, q6).
pub const DOUBLE_SUPPORT_MODEL_JOINTS: [usize; 3] = [1, 2, 4];
/// Where a double support's correction polynomial joins the designed curve: lift-off.
pub const DOUBLE_SUPPORT_CORRECTION_END: f64 = 1.0;

/// A double support's variability terms: the Fourier terms and corrections of its three joint
/// outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleSupportTerms {
    /// σ at heel strike.
    pub sigma_plus: f64,
    /// The nominal double support's duration T_DS* \[s\].
    pub t_star: f64,
    /// Fourier terms, in the order of [`DS_JOINTS`].
    pub fourier: [Fourier; 3],
    /// Corrections, likewise.
    pub correction: [Correction; 3],
    /// The piece the corrections are evaluated on while the double support integrates
    /// between breakpoints (σ just past the segment's start; `None`: piece by piece at σ), as
    /// single support's [`crate::generator::StepMotion::segment`].
    pub segment: Option<f64>,
}

impl DoubleSupportTerms {
    /// No terms (before the first draw).
    pub fn none(t_star: f64) -> Self {
        DoubleSupportTerms {
            sigma_plus: 0.0,
            t_star,
            fourier: [Fourier::ZERO; 3],
            correction: [Correction::ZERO; 3],
            segment: None,
        }
    }

    /// The double support's part of a draw on the variability model's five joints.
    pub fn of(draw: &StepDraw, t_star: f64) -> Self {
        let pick = DOUBLE_SUPPORT_MODEL_JOINTS;
        DoubleSupportTerms {
            sigma_plus: draw.s_plus,
            t_star,
            fourier: pick.map(|j| draw.fourier[j]),
            correction: pick.map(|j| draw.correction[j]),
            segment: None,
        }
    }

    /// The end σ_c of the corrections (where the drawn curve has a kink: each correction is
    /// C² there), if any correction is drawn.
    pub fn correction_end(&self) -> Option<f64> {
        Correction::end_of(&self.correction)
    }
}

impl CurveTerms<3> for DoubleSupportTerms {
    fn eval(&self, sigma: f64) -> (SVector<f64, 3>, SVector<f64, 3>, SVector<f64, 3>) {
        let (mut v, mut d, mut dd) = (SVector::zeros(), SVector::zeros(), SVector::zeros());
        for i in 0..3 {
            let (fv, fd, fdd) = self.fourier[i].eval(sigma, self.sigma_plus, self.t_star);
            let (cv, cd, cdd) = self.correction[i].eval_on(sigma, self.segment.unwrap_or(sigma));
            v[i] = fv + cv;
            d[i] = fd + cd;
            dd[i] = fdd + cdd;
        }
        (v, d, dd)
    }
}

/// The double support's controller with variability terms.
pub type VariableDoubleSupport<'m> =
    DoubleSupportController<'m, HumanModel, 3, DS_COEFFS, DoubleSupportTerms>;

/// Double support's closed loop drawing its terms at every heel strike.
pub struct DrawingDoubleSupport<'m, 'r, 'v> {
    /// The controller (its terms are this double support's draw).
    pub controller: VariableDoubleSupport<'m>,
    generator: &'r RefCell<Generator<'v>>,
    /// Where this double support's terms are handed to the single support that follows it at
    /// lift-off ([`DrawingSingleSupport::after_double_support`]).
    handoff: Option<&'r Cell<Option<DoubleSupportTerms>>>,
    /// Every draw, in order.
    pub draws: Vec<StepDraw>,
}

impl<'m, 'r, 'v> DrawingDoubleSupport<'m, 'r, 'v> {
    /// The closed loop of `controller` drawing from `generator`.
    pub fn new(
        controller: VariableDoubleSupport<'m>,
        generator: &'r RefCell<Generator<'v>>,
    ) -> Self {
        DrawingDoubleSupport {
            controller,
            generator,
            handoff: None,
            draws: Vec::new(),
        }
    }

    /// The same closed loop, handing each double support's terms to `handoff` when it is
    /// entered (for the single support that follows it).
    pub fn handing_off_to(mut self, handoff: &'r Cell<Option<DoubleSupportTerms>>) -> Self {
        self.handoff = Some(handoff);
        self
    }

    /// σ at q.
    fn sigma(&self, q: &SVector<f64, 6>) -> f64 {
        self.controller
            .motion
            .sigma(self.controller.model().hip(q).x)
    }

    /// The difference of (q, q̇) from the designed curves at σ⁺, on the model's five joints
    /// (zero on the hip and the stance ankle, which are not outputs here).
    fn start_difference(&self, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) -> StartDifference {
        let model = self.controller.model();
        let motion = &self.controller.motion;
        let (hip, jh, _) = model.hip_kinematics(q, dq);
        let sigma = motion.sigma(hip.x);
        let sigma_dot = (jh * dq).x / (motion.theta_end - motion.theta_start);
        // A double support that starts moving backwards fails at once; keep this finite.
        let sigma_dot = if sigma_dot.abs() > 1e-9 {
            sigma_dot
        } else {
            1e-9
        };
        let (h, dh, _) = motion.curves.eval_polynomial(sigma);
        let (mut position, mut velocity) = (SVector::zeros(), SVector::zeros());
        for (i, &j) in DOUBLE_SUPPORT_MODEL_JOINTS.iter().enumerate() {
            let k = DS_JOINTS[i];
            position[j] = q[k] - h[i];
            velocity[j] = dq[k] / sigma_dot - dh[i];
        }
        StartDifference {
            s_plus: sigma,
            position,
            velocity,
            phase_rate: sigma_dot,
        }
    }
}

impl ConstrainedLoop<6> for DrawingDoubleSupport<'_, '_, '_> {
    fn trailing_force(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
        qdd: &SVector<f64, 6>,
    ) -> Result<Vector2<f64>, DoubleSupportError> {
        ConstrainedLoop::trailing_force(&self.controller, q, dq, qdd)
    }
    fn progress(&self, q: &SVector<f64, 6>) -> f64 {
        ConstrainedLoop::progress(&self.controller, q)
    }
}

impl ClosedLoop<6> for DrawingDoubleSupport<'_, '_, '_> {
    type Error = DoubleSupportError;
    fn acceleration(
        &self,
        q: &SVector<f64, 6>,
        dq: &SVector<f64, 6>,
    ) -> Result<SVector<f64, 6>, DoubleSupportError> {
        ClosedLoop::acceleration(&self.controller, q, dq)
    }
    /// The corrections' end σ_c, when it is ahead: the engine restarts the integration there,
    /// so that no step straddles the corrections' kink (docs/benchmarks.md: four or five
    /// rejected steps at every double support's end without it).
    fn next_breakpoint(&self, q: &SVector<f64, 6>) -> Option<f64> {
        let end = self.controller.terms.correction_end()?;
        (end > self.sigma(q) + BREAKPOINT_MARGIN).then_some(end)
    }
    fn breakpoint_phase_at(&self, _q: &SVector<f64, 6>, hip: &Vector2<f64>) -> f64 {
        self.controller.motion.sigma(hip.x)
    }
    fn start_segment(&mut self, q: Option<&SVector<f64, 6>>) {
        let at = q.map(|q| self.sigma(q) + BREAKPOINT_MARGIN);
        self.controller.terms.segment = at;
    }
    fn enter(&mut self, q: &SVector<f64, 6>, dq: &SVector<f64, 6>) {
        let diff = self.start_difference(q, dq);
        let t_star = self.controller.terms.t_star;
        let draw =
            self.generator
                .borrow_mut()
                .draw_on(&diff, t_star, DOUBLE_SUPPORT_CORRECTION_END, true);
        self.controller.terms = DoubleSupportTerms::of(&draw, t_star);
        if let Some(handoff) = self.handoff {
            handoff.set(Some(self.controller.terms));
        }
        self.draws.push(draw);
    }
}
