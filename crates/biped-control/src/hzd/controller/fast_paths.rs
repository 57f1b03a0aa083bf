//! The fast acceleration paths for one unactuated direction: one joint solve, and the closed
//! form of H0 = [0 I] (docs/benchmarks.md).

use super::actuators::SINGULAR_PIVOT;
use super::law::Controller;
use super::types::{JointOutputLaw, OutputTerms, SingularDecoupling};
use crate::hzd::linalg;
use crate::hzd::motion::CommandedMotion;
use biped_model::Model;
use nalgebra::{SMatrix, SVector};

impl<Mo, C, const N: usize, const NE: usize, const NY: usize, const NU: usize>
    Controller<'_, Mo, C, N, NE, NY, NU>
where
    Mo: Model<N, NE>,
    C: CommandedMotion<NY>,
{
    /// The closed-loop q̈ by one joint solve, for one unactuated direction (NY = NU = N − 1,
    /// docs/benchmarks.md): the unactuated row of the dynamics, `a (D q̈ + C q̇ + G) = 0` with
    /// `a B = 0`, and the outputs' `ÿ = Ψ q̈ − h_c″ ṡ² − k h_c′ q̇ᵀ∇²θ q̇ = v` are N equations in
    /// q̈: `[a D; Ψ] q̈ = [−a (C q̇ + G); v + h_c″ ṡ² + k h_c′ q̇ᵀ∇²θ q̇]`. The same q̈ as
    /// [`Self::evaluate`] (to rounding; tested) without the Cholesky factor of D, D⁻¹B and the
    /// 5 × 5 decoupling solve. The system is singular exactly when L_gL_f y is.
    pub(super) fn joint_acceleration(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        mass_matrix: &SMatrix<f64, N, N>,
        bias: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        let o = self.outputs(t, q, dq);
        let k = self.phase.scale();
        let w = o.commanded_rate(&self.feedback.v(&o.y, &o.dy), k);
        if self.actuators.is_joint_space() {
            let row = mass_matrix.row(0).into_owned();
            return self.joint_space_acceleration(&o, &row, bias[0], &w, k);
        }
        let (s, dh, grad) = (o.s, o.dh, o.gradient);
        let a = &self.actuators.annihilator;
        let mut m = [[0.0; N]; N];
        let mut r = [0.0; N];
        let unactuated = a * mass_matrix;
        for c in 0..N {
            m[0][c] = unactuated[c];
        }
        r[0] = -(a * bias)[0];
        for i in 0..NY {
            let dhi = dh[i] * k;
            for c in 0..N {
                m[i + 1][c] = self.actuators.h0[(i, c)] - dhi * grad[c];
            }
            r[i + 1] = w[i];
        }
        linalg::solve_rows(m, r, SINGULAR_PIVOT)
            .map(SVector::<f64, N>::from)
            .ok_or(SingularDecoupling { s })
    }

    /// The outputs' law at (q, q̇) at time `t` since the step began, for joint-space outputs
    /// (H0 = [0 I], [`super::Actuators::is_joint_space`]; `None` otherwise): the same w and c
    /// the closed loop's own q̈ is solved with.
    pub fn joint_output_law(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Option<JointOutputLaw<N, NY>> {
        self.joint_output_law_with(t, q, dq, &self.model.joint_trig(q))
    }

    /// [`Self::joint_output_law`] with q's joint sines and cosines given (`Model::joint_trig`,
    /// shared with the dynamics a caller evaluates at the same q).
    pub fn joint_output_law_with(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        trig: &biped_model::JointTrig<N>,
    ) -> Option<JointOutputLaw<N, NY>> {
        if !self.actuators.is_joint_space() || N != NY + 1 {
            return None;
        }
        let pk = match self.phase.variable {
            crate::hzd::phase::PhaseVariable::HipProgression => {
                let (hip, jacobian, jdot_qdot) = self.model.hip_kinematics_with(trig, q, dq);
                crate::hzd::phase::PhaseKinematics {
                    theta: hip.x,
                    gradient: jacobian.row(0).into_owned(),
                    curvature: jdot_qdot.x,
                }
            }
            _ => self.phase.variable.kinematics(self.model, q, dq),
        };
        let o = self.outputs_terms_with(t, q, dq, &pk);
        let k = self.phase.scale();
        let w = o.commanded_rate(&self.feedback.v(&o.y, &o.dy), k);
        Some(JointOutputLaw {
            s: o.s,
            w,
            c: o.dh * k,
            gradient: o.gradient,
        })
    }

    /// [`Self::joint_acceleration`] for H0 = [0 I] and the unactuated row 0 (the human model),
    /// from that row of D (`mass_row`) and of C q̇ + G (`bias`):
    /// Ψ = H0 − c ∇θ with c = k h_c′ is the identity plus a rank-one term, so with σ = ∇θ q̈
    /// the outputs give q̈ⱼ = wⱼ₋₁ + cⱼ₋₁ σ (j ≥ 1), and the unactuated row and σ's own
    /// definition leave a 2 × 2 system in (q̈₀, σ) (docs/benchmarks.md):
    ///
    /// ```text
    /// [ −g₀   1 − Σ gⱼcⱼ₋₁  ] [q̈₀]   [ Σ gⱼwⱼ₋₁            ]
    /// [ D₀₀   Σ D₀ⱼcⱼ₋₁     ] [σ ] = [ −b₀ − Σ D₀ⱼwⱼ₋₁     ]
    /// ```
    pub(super) fn joint_space_acceleration(
        &self,
        outputs: &OutputTerms<N, NY>,
        mass_row: &SMatrix<f64, 1, N>,
        bias: f64,
        w: &SVector<f64, NY>,
        k: f64,
    ) -> Result<SVector<f64, N>, SingularDecoupling> {
        let (s, dh, grad) = (outputs.s, &outputs.dh, &outputs.gradient);
        let (mut a12, mut r1, mut a22, mut r2) = (1.0, 0.0, 0.0, -bias);
        for j in 1..N {
            let c = k * dh[j - 1];
            a12 -= grad[j] * c;
            r1 += grad[j] * w[j - 1];
            a22 += mass_row[j] * c;
            r2 -= mass_row[j] * w[j - 1];
        }
        let (a11, a21) = (-grad[0], mass_row[0]);
        let det = a11 * a22 - a12 * a21;
        let size = (a11 * a22).abs() + (a12 * a21).abs();
        if !(det.abs() > SINGULAR_PIVOT * size && det.is_finite()) {
            return Err(SingularDecoupling { s });
        }
        let x0 = (r1 * a22 - a12 * r2) / det;
        let sigma = (a11 * r2 - r1 * a21) / det;
        let mut qdd = SVector::<f64, N>::zeros();
        qdd[0] = x0;
        for j in 1..N {
            qdd[j] = w[j - 1] + k * dh[j - 1] * sigma;
        }
        Ok(qdd)
    }
}
