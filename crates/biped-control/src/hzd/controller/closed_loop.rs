//! The controller as the closed loop of the hybrid integration, with its breakpoints in s.

use super::law::Controller;
use super::types::SingularDecoupling;
use crate::hzd::motion::CommandedMotion;
use crate::hzd::phase::PhaseVariable;
use biped_hybrid::closed_loop::ClosedLoop;
use biped_model::Model;
use nalgebra::{SVector, Vector2};

/// A breakpoint less than this far ahead in s is taken as passed (the integration stopped there).
pub const BREAKPOINT_MARGIN: f64 = 1e-6;

impl<Mo, C, const N: usize, const NE: usize, const NY: usize, const NU: usize> ClosedLoop<N>
    for Controller<'_, Mo, C, N, NE, NY, NU>
where
    Mo: Model<N, NE>,
    C: CommandedMotion<NY>,
{
    type Error = SingularDecoupling;

    fn acceleration(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        self.acceleration_by(self.path, q, dq)
    }

    fn acceleration_at(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        self.acceleration_by_at(self.path, t, q, dq)
    }

    fn breakpoint_phase_at(&self, q: &SVector<f64, N>, hip: &Vector2<f64>) -> f64 {
        // θ as PhaseVariable::theta computes it, from the hip already at hand.
        let theta = match self.phase.variable {
            PhaseVariable::HipProgression => hip.x,
            PhaseVariable::Linear(c) => c.dot(q),
        };
        self.phase.s_of_theta(theta)
    }

    fn next_breakpoint(&self, q: &SVector<f64, N>) -> Option<f64> {
        if self.reference_only {
            return None;
        }
        let b = self.motion.breakpoints();
        if b.iter().all(|x| x.is_infinite()) {
            return None;
        }
        let s = self
            .phase
            .s_of_theta(self.phase.variable.theta(self.model, q));
        // A breakpoint just passed (where the last integration stopped) is not the next one.
        let next = b
            .iter()
            .copied()
            .filter(|&x| x > s + BREAKPOINT_MARGIN)
            .fold(f64::INFINITY, f64::min);
        next.is_finite().then_some(next)
    }

    fn start_segment(&mut self, q: Option<&SVector<f64, N>>) {
        self.path = self.path();
        if self.reference_only {
            return;
        }
        let at = q.map(|q| {
            self.phase
                .s_of_theta(self.phase.variable.theta(self.model, q))
                + BREAKPOINT_MARGIN
        });
        self.motion.set_segment(at);
    }
}
