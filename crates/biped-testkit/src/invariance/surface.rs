//! Single support's hybrid invariance (docs/control.md, "Hybrid invariance"): the impact of the
//! constraint surface's pre-impact state lands on the surface, and the restricted Poincaré
//! map's fixed point is the full-order map's.

use super::violation::{
    Checked, CliModel, InvarianceViolation, eom_command, impact_command, within,
};
use biped_control::hzd::controller::{Actuators, Controller, Feedback};
use biped_control::hzd::motion::MeanMotion;
use biped_control::hzd::zero_dynamics::{
    GaitShape, solve_touchdown, surface_point, zero_dynamics_of_completed,
};
use biped_hybrid::{StepOptions, join, step};
use biped_model::Model;
use nalgebra::SVector;

/// The outputs y = H0 q − h(s) just after the impact \[rad\]: they are zero on the surface, and
/// what is left is the rounding of the solves that put q⁻ on it (Newton to 1e-13 in the
/// residual) and of the impact's linear algebra, 1e-14–1e-12 measured; 1e-9 is the bound.
pub const OUTPUT_TOLERANCE: f64 = 1e-9;
/// The outputs' rates ẏ = H0 q̇ − h′(s) ṡ just after the impact \[rad/s\]: linear in ṡ⁻ (the
/// impact is linear in the velocity), so rounding only, at every admissible ṡ⁻.
pub const RATE_TOLERANCE: f64 = 1e-9;
/// The phase s⁺ of the post-impact state: θ⁺ is θ(S q⁻) by construction, so s⁺ = 0 to rounding.
pub const PHASE_TOLERANCE: f64 = 1e-9;
/// The full-order Poincaré map at the restricted map's fixed point, `‖P(x*) − x*‖∞` (state
/// units: rad and rad/s). What is left is the zero dynamics' own error (RK4 over
/// `ZERO_DYNAMICS_STEPS` = 200 steps in s) and the full model's integration
/// ([`FULL_ORDER_TOLERANCE`]); the worst of 255 random gaits with an orbit measured 1.8e-8, and
/// 1e-6 leaves a margin of 50.
pub const FIXED_POINT_TOLERANCE: f64 = 1e-6;
/// Integration tolerance (relative and absolute) of the full-order step.
pub const FULL_ORDER_TOLERANCE: f64 = 1e-11;

/// One case of single support's invariance: a completed gait shape (α₀, α₁, θ⁺ set by a
/// completion, [`biped_control::hzd::zero_dynamics::complete`] or a candidate of one's own) on
/// a model, and the pre-impact phase rate ṡ⁻ \[1/s\].
#[derive(Clone, Copy, Debug)]
pub struct SurfaceCase<'a, M, const N: usize, const NU: usize, const K: usize> {
    /// The model.
    pub model: &'a M,
    /// Its actuation (outputs H0, inputs B, the unactuated direction).
    pub actuators: &'a Actuators<N, NU, NU>,
    /// The completed shape; θ⁻ is the touchdown's θ(q⁻).
    pub shape: GaitShape<N, NU, K>,
    /// A configuration near the touchdown (the shipped gait's q⁻), for the Newton solves.
    pub guess: SVector<f64, N>,
    /// ṡ⁻ > 0.
    pub ds_minus: f64,
}

impl<M, const N: usize, const NU: usize, const K: usize> SurfaceCase<'_, M, N, NU, K> {
    fn describe(&self) -> String {
        let rows: Vec<String> = self
            .shape
            .motion
            .coefficients()
            .iter()
            .enumerate()
            .map(|(k, a)| format!("alpha{k} = [{}]", super::violation::csv(a)))
            .collect();
        format!(
            "{}; theta+ = {:?}, theta- = {:?}, ds- = {:?}",
            rows.join(", "),
            self.shape.theta_plus,
            self.shape.theta_minus,
            self.ds_minus
        )
    }

    fn unevaluable(
        &self,
        property: &'static str,
        reason: impl Into<String>,
    ) -> InvarianceViolation {
        InvarianceViolation::Unevaluable {
            property,
            reason: reason.into(),
            case: self.describe(),
            reproduce: Vec::new(),
        }
    }
}

/// The surface's pre-impact state for ṡ⁻: q⁻ from α₅ with the swing foot on the ground
/// ([`solve_touchdown`]), q̇⁻ = q_d′(1) ṡ⁻ on the surface.
fn pre_impact<M: Model<N, NE>, const N: usize, const NE: usize, const NU: usize, const K: usize>(
    case: &SurfaceCase<'_, M, N, NU, K>,
    property: &'static str,
) -> Result<(SVector<f64, N>, SVector<f64, N>), InvarianceViolation> {
    let alpha = case.shape.motion.coefficients();
    let q_minus = solve_touchdown(case.model, case.actuators, &alpha[K - 1], &case.guess)
        .ok_or_else(|| case.unevaluable(property, "no touchdown configuration for alpha5"))?;
    let p = surface_point(case.model, case.actuators, &case.shape, 1.0, &q_minus)
        .ok_or_else(|| case.unevaluable(property, "no surface point at s = 1"))?;
    Ok((p.q, p.dq_ds * case.ds_minus))
}

/// Property: the impact of the surface's pre-impact state lands on the surface. With q⁻ solved
/// from α₅ and q̇⁻ on the surface for `case.ds_minus`, the post-impact outputs and their rates
/// are zero ([`OUTPUT_TOLERANCE`], [`RATE_TOLERANCE`]) and the phase is s⁺ = 0
/// ([`PHASE_TOLERANCE`]). Returns the largest of the three errors.
pub fn impact_lands_on_the_surface<
    M: Model<N, NE> + CliModel,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    case: &SurfaceCase<'_, M, N, NU, K>,
) -> Result<Checked, InvarianceViolation> {
    const PROPERTY: &str = "impact lands on the surface";
    let (q_minus, dq_minus) = pre_impact(case, PROPERTY)?;
    let imp = biped_hybrid::impact(case.model, &q_minus, &dq_minus)
        .map_err(|e| case.unevaluable(PROPERTY, format!("impact: {e}")))?;
    let controller = Controller::new(
        case.model,
        case.shape.motion,
        case.shape.phase(),
        *case.actuators,
        Feedback::default(),
    );
    let (s_plus, _, y, dy) = controller.output_state(&imp.q_plus, &imp.dq_plus);
    let reproduce = || {
        vec![
            impact_command(case.model, &q_minus, &dq_minus),
            eom_command(case.model, &imp.q_plus, &imp.dq_plus),
        ]
    };
    let exceeded = |quantity: &str| {
        let case_text = case.describe();
        let reproduce = reproduce();
        let quantity = quantity.to_string();
        move |error, tolerance| InvarianceViolation::Exceeded {
            property: PROPERTY,
            quantity,
            error,
            tolerance,
            case: case_text,
            reproduce,
        }
    };
    let a = within(
        y.amax(),
        OUTPUT_TOLERANCE,
        exceeded("max |y| after the impact"),
    )?;
    let b = within(
        dy.amax(),
        RATE_TOLERANCE,
        exceeded("max |dy/dt| after the impact"),
    )?;
    let c = within(s_plus.abs(), PHASE_TOLERANCE, exceeded("|s+|"))?;
    let worst = [a, b, c]
        .iter()
        .filter_map(|c| c.error())
        .fold(0.0, f64::max);
    Ok(Checked::Held {
        error: worst,
        tolerance: OUTPUT_TOLERANCE.max(RATE_TOLERANCE).max(PHASE_TOLERANCE),
    })
}

/// Property: where the restricted Poincaré map `z ↦ δ²(Φz + Ψ)` of the case's shape has a
/// fixed point z* (positive, with ṡ² > 0 along the step), the full model's step from the
/// surface state at z* under the feedback-linearising controller returns to it:
/// `‖P(x*) − x*‖∞ ≤` [`FIXED_POINT_TOLERANCE`]. The full-order map's fixed point is then x* to
/// that accuracy divided by `1 − ρ` (ρ its spectral radius, below 1 near a stable orbit).
/// δ, Φ and Ψ are computed here from the case's shape, its impact and its surface, not taken
/// from a completion. `NotApplicable` where no restricted fixed point exists. The step runs
/// without contact checks (`opts`' other limits apply).
pub fn restricted_fixed_point_is_the_full_orders<
    M: Model<N, NE> + CliModel,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
    const D: usize,
>(
    case: &SurfaceCase<'_, M, N, NU, K>,
    opts: &StepOptions,
) -> Result<Checked, InvarianceViolation> {
    const PROPERTY: &str = "restricted fixed point is the full order's";
    let unit = SurfaceCase {
        ds_minus: 1.0,
        ..*case
    };
    let (q_minus, dq_minus_unit) = pre_impact(&unit, PROPERTY)?;
    let imp = biped_hybrid::impact(case.model, &q_minus, &dq_minus_unit)
        .map_err(|e| case.unevaluable(PROPERTY, format!("impact: {e}")))?;
    let phase = case.shape.phase();
    let pk = phase
        .variable
        .kinematics(case.model, &imp.q_plus, &imp.dq_plus);
    let delta = phase.scale() * (pk.gradient * imp.dq_plus)[0];
    let map = zero_dynamics_of_completed(case.model, case.actuators, &case.shape, &imp.q_plus)
        .map_err(|e| case.unevaluable(PROPERTY, format!("zero dynamics: {e}")))?;
    let d2 = delta * delta;
    let z_star = d2 * map.psi / (1.0 - d2 * map.phi);
    if !(z_star > 0.0 && z_star.is_finite() && map.z_min(z_star) > 0.0) {
        return Ok(Checked::NotApplicable("no restricted fixed point"));
    }
    let dq_star = imp.dq_plus * (z_star.sqrt() / delta);
    let x_star = join::<N, D>(&imp.q_plus, &dq_star);
    let mut controller = Controller::new(
        case.model,
        MeanMotion::new(case.shape.motion),
        phase,
        *case.actuators,
        Feedback::default(),
    );
    let mut full = *opts;
    full.integrator.rtol = FULL_ORDER_TOLERANCE;
    full.integrator.atol = FULL_ORDER_TOLERANCE;
    full.check_ground_reaction = false;
    full.check_impact = false;
    let reproduce = vec![
        eom_command(case.model, &imp.q_plus, &dq_star),
        impact_command(
            case.model,
            &q_minus,
            &(dq_minus_unit * (z_star.sqrt() / delta)),
        ),
    ];
    let s = step::<M, _, N, NE, D>(case.model, &mut controller, &imp.q_plus, &dq_star, &full)
        .map_err(|f| InvarianceViolation::Unevaluable {
            property: PROPERTY,
            reason: format!("the full-order step from the restricted fixed point failed: {f}"),
            case: case.describe(),
            reproduce: reproduce.clone(),
        })?;
    let residual = (join::<N, D>(&s.impact.q_plus, &s.impact.dq_plus) - x_star).amax();
    within(residual, FIXED_POINT_TOLERANCE, |error, tolerance| {
        InvarianceViolation::Exceeded {
            property: PROPERTY,
            quantity: format!("max |P(x*) - x*| (z* = {z_star:?})"),
            error,
            tolerance,
            case: case.describe(),
            reproduce,
        }
    })
}
