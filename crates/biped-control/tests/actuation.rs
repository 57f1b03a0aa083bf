//! The controller for any actuation pattern (docs/control.md, "Any actuation pattern"): the
//! three-link walker of Westervelt et al. (2007) made fully actuated by a third actuator at the
//! stance foot (N = NU = 3) with the example's two outputs (NY = 2), so that one input is
//! redundant and is resolved by the weighted minimum norm. The under-actuated-by-one three-link
//! (NY = NU = 2) is tests/three_link.rs's, unchanged.
//!
//! The input matrix is `B = [B₃ | e₁]`: the three-link's two hip torques
//! ([`ThreeLink::input_matrix`]) and an ankle torque between the ground and the stance leg, which
//! in the absolute angles acts on θ1 alone. It is invertible, so the set of generalised forces
//! is that of `B = I₃` (the same actuation up to an invertible change of input coordinates);
//! this choice keeps the three-link's two torques as inputs, so that the limit of an expensive
//! ankle is the under-actuated controller itself (the oracle of the weights test).

use biped_control::hzd::controller::{
    AccelerationPath, Actuators, Controller, Feedback, InvalidWeight, SingularDecoupling,
};
use biped_control::hzd::motion::CommandedMotion;
use biped_control::hzd::three_link::{
    self, FEEDBACK, SwitchingAngleThreeLink, THETA1_D, ThreeLinkMotion, zero_dynamics_state,
};
use biped_hybrid::closed_loop::ClosedLoop;
use biped_hybrid::step;
use biped_model::{Model, ThreeLink};
use nalgebra::{SMatrix, SVector, Vector2, Vector3};

/// `[B₃ | e₁]`: hip torques (torso on stance leg, torso on swing leg) and the stance ankle.
fn full_input_matrix(model: &ThreeLink) -> SMatrix<f64, 3, 3> {
    let b3 = model.input_matrix();
    SMatrix::<f64, 3, 3>::from_fn(|i, j| {
        if j < 2 {
            b3[(i, j)]
        } else if i == 0 {
            1.0
        } else {
            0.0
        }
    })
}

/// The fully actuated three-link's actuators with `weights` (hips, hips, ankle): the example's
/// outputs, `B = [B₃ | e₁]`, and no unactuated direction.
fn full_actuators(model: &ThreeLink, weights: [f64; 3]) -> Actuators<3, 2, 3> {
    let outputs = three_link::actuators(model).h0;
    Actuators::new(outputs, full_input_matrix(model), SMatrix::zeros())
        .with_weights(Vector3::from(weights))
        .expect("valid weights")
}

/// The example's controller (motion, phase, feedback) on the fully actuated walker.
fn full_controller<'a, M: Model<3, 5>>(
    walker: &'a M,
    plant: &ThreeLink,
    weights: [f64; 3],
    feedback: Feedback,
) -> Controller<'a, M, ThreeLinkMotion, 3, 5, 2, 3> {
    Controller::new(
        walker,
        ThreeLinkMotion::default(),
        three_link::phase(THETA1_D),
        full_actuators(plant, weights),
        feedback,
    )
}

/// States off the constraint surface across the step: the zero dynamics at θ1 ∈ [−θ1d, θ1d]
/// with velocities and joints perturbed.
fn states() -> Vec<(SVector<f64, 3>, SVector<f64, 3>)> {
    let motion = ThreeLinkMotion::default();
    (0..7)
        .map(|i| {
            let a = i as f64;
            let theta1 = -THETA1_D + 2.0 * THETA1_D * a / 6.0;
            let (q, dq) = zero_dynamics_state(&motion, theta1, 1.2 + 0.1 * a);
            let dq_off = Vector3::new(0.05 * (a + 1.0).sin(), 0.2 * a.cos(), -0.15);
            let q_off = Vector3::new(0.0, 0.02 * a.sin(), -0.03 * (0.7 * a).cos());
            (q + q_off, dq + dq_off)
        })
        .collect()
}

/// The outputs' terms from their definition, independently of the controller: with θ = θ1
/// (∇θ = e₁ᵀ, ∇²θ = 0), s = (θ1 + θ1d)/(2θ1d), `ÿ = Ψ q̈ − h″ ṡ²` with Ψ = H0 − k h′ ∇θ.
struct OutputTerms {
    psi: SMatrix<f64, 2, 3>,
    /// −h″ ṡ²: ÿ = Ψ q̈ + this.
    drift: SVector<f64, 2>,
    y: SVector<f64, 2>,
    dy: SVector<f64, 2>,
}

fn output_terms(h0: &SMatrix<f64, 2, 3>, q: &SVector<f64, 3>, dq: &SVector<f64, 3>) -> OutputTerms {
    let k = 1.0 / (2.0 * THETA1_D);
    let (s, ds) = ((q[0] + THETA1_D) * k, dq[0] * k);
    let (h, dh, ddh) = ThreeLinkMotion::default().eval(s);
    let grad = SMatrix::<f64, 1, 3>::new(1.0, 0.0, 0.0);
    OutputTerms {
        psi: h0 - dh * grad * k,
        drift: -ddh * (ds * ds),
        y: h0 * q - h,
        dy: h0 * dq - dh * ds,
    }
}

/// v of a feedback, written out from its definition (Bhat & Bernstein 2000 for the example).
fn feedback_v(feedback: Feedback, y: &SVector<f64, 2>, dy: &SVector<f64, 2>) -> SVector<f64, 2> {
    match feedback {
        Feedback::Pd { epsilon } => -y / epsilon.powi(2) - dy * (2.0 / epsilon),
        Feedback::FiniteTime { epsilon, alpha } => SVector::<f64, 2>::from_fn(|i, _| {
            let x2 = epsilon * dy[i];
            let phi = y[i] + x2.signum() * x2.abs().powf(2.0 - alpha) / (2.0 - alpha);
            let psi = -x2.signum() * x2.abs().powf(alpha)
                - phi.signum() * phi.abs().powf(alpha / (2.0 - alpha));
            psi / epsilon.powi(2)
        }),
    }
}

// ---------------------------------------------------------------------------------------------
// The fully actuated toy

/// The over-actuated controller takes the reference path (no unactuated direction), and the
/// under-actuated three-link still its joint solve.
#[test]
fn paths_follow_the_actuation_pattern() {
    let walker = SwitchingAngleThreeLink::default();
    let full = full_controller(&walker, &walker.model, [1.0; 3], FEEDBACK);
    assert_eq!(full.path(), AccelerationPath::Reference);
    assert!(!Actuators::<3, 2, 3>::one_unactuated_direction());
    assert!(Actuators::<3, 2, 2>::one_unactuated_direction());
    assert_eq!(
        three_link::controller(&walker, &walker.model).path(),
        AccelerationPath::JointSolve
    );
    // A fast path asked of it is the reference path.
    let (q, dq) = states()[2];
    for path in [
        AccelerationPath::UnactuatedRow,
        AccelerationPath::JointSolve,
    ] {
        assert_eq!(
            full.acceleration_by(path, &q, &dq).unwrap(),
            full.acceleration_by(AccelerationPath::Reference, &q, &dq)
                .unwrap()
        );
    }
}

/// (a) The closed loop linearises the outputs: the torques give the controller's q̈ through the
/// plant's forward dynamics, and ÿ by central differences of ẏ along the closed-loop flow is v.
#[test]
fn feedback_torques_reproduce_the_acceleration_and_linearise_the_outputs() {
    let walker = SwitchingAngleThreeLink::default();
    let model = &walker.model;
    let b = full_input_matrix(model);
    for feedback in [FEEDBACK, Feedback::Pd { epsilon: 0.1 }] {
        for weights in [[1.0; 3], [0.5, 3.0, 20.0]] {
            let ctrl = full_controller(&walker, model, weights, feedback);
            for (k, (q, dq)) in states().into_iter().enumerate() {
                let c = ctrl.evaluate_at(&q, &dq).unwrap();
                let by_flow = ctrl.acceleration(&q, &dq).unwrap();
                assert!((by_flow - c.qdd).amax() < 1e-12 * (1.0 + by_flow.amax()));
                let qdd = model.forward_dynamics(&q, &dq, &(b * c.u)).unwrap();
                assert!(
                    (qdd - c.qdd).amax() < 1e-10 * (1.0 + qdd.amax()),
                    "state {k}: {qdd} vs {}",
                    c.qdd
                );
                let h = 1e-6;
                let dy_at = |q: SVector<f64, 3>, dq: SVector<f64, 3>| ctrl.output_state(&q, &dq).3;
                let ddy = (dy_at(q + dq * h, dq + c.qdd * h) - dy_at(q - dq * h, dq - c.qdd * h))
                    / (2.0 * h);
                let v = feedback_v(feedback, &c.y, &c.dy);
                assert!(
                    (ddy - v).amax() < 1e-5 * (1.0 + v.amax()),
                    "{feedback:?}, {weights:?}, state {k}: ÿ {ddy} vs v {v}"
                );
                assert!(ctrl.decoupling_condition(&q, &dq).is_finite());
            }
        }
    }
}

/// (b) u is the weighted minimum norm: the decoupling matrix is Ψ D⁻¹ B, A u = v − L_f²y to
/// rounding (L_f²y from its definition at u = 0), W u lies in the range of Aᵀ (orthogonal to the
/// null space of A), any u + n with A n = 0 costs more, and u is the KKT system's solution.
#[test]
fn torques_are_the_weighted_minimum_norm_solution() {
    let walker = SwitchingAngleThreeLink::default();
    let model = &walker.model;
    let b = full_input_matrix(model);
    let h0 = three_link::actuators(model).h0;
    for weights in [[1.0; 3], [1.0, 4.0, 0.25], [2.0, 0.5, 30.0]] {
        let ctrl = full_controller(&walker, model, weights, FEEDBACK);
        let w = SMatrix::<f64, 3, 3>::from_diagonal(&Vector3::from(weights));
        for (k, (q, dq)) in states().into_iter().enumerate() {
            let c = ctrl.evaluate_at(&q, &dq).unwrap();
            let t = output_terms(&h0, &q, &dq);
            assert!((t.y - c.y).amax() < 1e-14 && (t.dy - c.dy).amax() < 1e-13);
            let d = model.mass_matrix(&q);
            let a = t.psi * d.lu().solve(&b).unwrap();
            assert!(
                (a - c.decoupling).amax() < 1e-12 * a.amax(),
                "state {k}: A {a} vs {}",
                c.decoupling
            );
            let qdd0 = model.forward_dynamics(&q, &dq, &SVector::zeros()).unwrap();
            let lf2 = t.psi * qdd0 + t.drift;
            let r = feedback_v(FEEDBACK, &t.y, &t.dy) - lf2;
            let residual = (a * c.u - r).amax();
            assert!(
                residual < 1e-11 * (r.amax() + (a.abs() * c.u.abs()).amax()),
                "{weights:?}, state {k}: A u − (v − L_f²y) = {residual:e}"
            );
            // The null space of A (2 × 3, full rank) is spanned by the cross product of its rows.
            let rows = |i: usize| Vector3::new(a[(i, 0)], a[(i, 1)], a[(i, 2)]);
            let n = rows(0).cross(&rows(1)).normalize();
            assert!((a * n).amax() < 1e-12 * a.amax());
            let wu = w * c.u;
            assert!(
                n.dot(&wu).abs() < 1e-12 * wu.norm(),
                "{weights:?}, state {k}: nᵀW u = {:e}",
                n.dot(&wu)
            );
            let cost = |u: &Vector3<f64>| u.dot(&(w * u));
            for step in [1e-4, 1e-2, 1.0, 10.0] {
                for sign in [1.0, -1.0] {
                    let other = c.u + n * (sign * step * c.u.norm());
                    assert!(cost(&other) > cost(&c.u), "{weights:?}, state {k}, {step}");
                }
            }
            // The KKT system of min uᵀW u s.t. A u = r: [W Aᵀ; A 0] [u; λ] = [0; r].
            let kkt = SMatrix::<f64, 5, 5>::from_fn(|i, j| match (i < 3, j < 3) {
                (true, true) => w[(i, j)],
                (true, false) => a[(j - 3, i)],
                (false, true) => a[(i - 3, j)],
                (false, false) => 0.0,
            });
            let rhs = SVector::<f64, 5>::from_fn(|i, _| if i < 3 { 0.0 } else { r[i - 3] });
            let x = kkt.lu().solve(&rhs).unwrap();
            let u_kkt = Vector3::new(x[0], x[1], x[2]);
            assert!(
                (u_kkt - c.u).amax() < 1e-9 * (1.0 + u_kkt.amax()),
                "{weights:?}, state {k}: {} vs KKT {u_kkt}",
                c.u
            );
        }
    }
}

/// (c) The weights steer the split: as the ankle's weight grows (1, 1e3, 1e6) its torque goes
/// to zero and the hip torques converge to the under-actuated three-link controller's at the
/// same state, the errors shrinking monotonically.
#[test]
fn an_expensive_ankle_gives_the_under_actuated_torques() {
    let walker = SwitchingAngleThreeLink::default();
    let under = three_link::controller(&walker, &walker.model);
    for (k, (q, dq)) in states().into_iter().enumerate() {
        let oracle = under.evaluate_at(&q, &dq).unwrap().u;
        let scale = oracle.amax();
        let mut last: Option<(f64, f64)> = None;
        for ankle in [1.0, 1e3, 1e6] {
            let ctrl = full_controller(&walker, &walker.model, [1.0, 1.0, ankle], FEEDBACK);
            let u = ctrl.evaluate_at(&q, &dq).unwrap().u;
            let hips = Vector2::new(u[0], u[1]);
            let (ankle_torque, hip_error) = (u[2].abs(), (hips - oracle).amax());
            println!(
                "state {k}, ankle weight {ankle:e}: |u_ankle| = {ankle_torque:.3e}, \
                 hip error {hip_error:.3e} (|u| = {scale:.3e})"
            );
            if let Some((a0, e0)) = last {
                assert!(
                    ankle_torque < a0 && hip_error < e0,
                    "state {k}, weight {ankle:e}: not shrinking ({a0:e} → {ankle_torque:e}, \
                     {e0:e} → {hip_error:e})"
                );
            } else {
                // With equal weights the ankle does take a share.
                assert!(ankle_torque > 1e-3 * scale, "state {k}: {ankle_torque:e}");
            }
            last = Some((ankle_torque, hip_error));
        }
        let (ankle_torque, hip_error) = last.unwrap();
        assert!(
            ankle_torque < 1e-5 * scale && hip_error < 1e-5 * scale,
            "state {k}: ankle {ankle_torque:e}, hips {hip_error:e} off the oracle {oracle}"
        );
    }
}

/// (d) One full step of the over-actuated walker from the three-link's periodic orbit start
/// ends in touchdown at θ1 = θ1d; with an expensive ankle it is the under-actuated step.
#[test]
fn the_over_actuated_walker_takes_a_step() {
    let walker = SwitchingAngleThreeLink::default();
    let orbit = biped_testkit::gaits::three_link_orbit();
    let (q0, dq0) = (orbit.post_impact.q_vector(), orbit.post_impact.dq_vector());
    let opts = three_link::step_options();
    let mut under = three_link::controller(&walker, &walker.model);
    let reference = step::<_, _, 3, 5, 6>(&walker, &mut under, &q0, &dq0, &opts).unwrap();
    for ankle in [1.0, 1e6] {
        let mut ctrl = full_controller(&walker, &walker.model, [1.0, 1.0, ankle], FEEDBACK);
        let s = step::<_, _, 3, 5, 6>(&walker, &mut ctrl, &q0, &dq0, &opts)
            .unwrap_or_else(|e| panic!("ankle weight {ankle:e}: {e}"));
        println!(
            "ankle weight {ankle:e}: duration {} (under-actuated {}), θ̇1⁻ {} ({})",
            s.duration, reference.duration, s.dq_minus[0], reference.dq_minus[0]
        );
        assert!(s.duration > 0.0 && s.length > 0.0);
        assert!(
            (s.q_minus[0] - THETA1_D).abs() < 1e-9,
            "touchdown at {}",
            s.q_minus
        );
        // Touchdown on the constraint surface: the outputs have converged.
        let (_, _, y, _) = ctrl.output_state(&s.q_minus, &s.dq_minus);
        assert!(y.amax() < 1e-6, "y⁻ = {y}");
        if ankle > 1.0 {
            assert!((s.duration - reference.duration).abs() < 1e-5);
            assert!((s.dq_minus - reference.dq_minus).amax() < 1e-5);
        }
    }
}

/// A singular A W⁻¹Aᵀ (all three inputs acting on θ1 alone: rank one) is an error, not a panic.
#[test]
fn a_rank_deficient_decoupling_matrix_is_an_error() {
    let walker = SwitchingAngleThreeLink::default();
    let h0 = three_link::actuators(&walker.model).h0;
    let b = SMatrix::<f64, 3, 3>::from_fn(|i, _| if i == 0 { 1.0 } else { 0.0 });
    let ctrl = Controller::new(
        &walker,
        ThreeLinkMotion::default(),
        three_link::phase(THETA1_D),
        Actuators::new(h0, b, SMatrix::zeros()),
        FEEDBACK,
    );
    let (q, dq) = states()[3];
    let err = ctrl.evaluate_at(&q, &dq).unwrap_err();
    assert!(matches!(err, SingularDecoupling { s } if s.is_finite()));
    assert!(ctrl.acceleration(&q, &dq).is_err());
    assert_eq!(ctrl.decoupling_condition(&q, &dq), f64::INFINITY);
}

// ---------------------------------------------------------------------------------------------
// The setting

/// Weights default to one and are refused, with the field named, unless finite and positive.
#[test]
fn bad_weights_are_refused_with_the_field_named() {
    let model = ThreeLink::default();
    let base = Actuators::new(
        three_link::actuators(&model).h0,
        full_input_matrix(&model),
        SMatrix::zeros(),
    );
    assert_eq!(*base.weights(), Vector3::repeat(1.0));
    assert_eq!(
        *three_link::actuators(&model).weights(),
        Vector2::repeat(1.0)
    );
    let good = Vector3::new(0.5, 2.0, 1e6);
    assert_eq!(*base.with_weights(good).unwrap().weights(), good);
    for (weights, index) in [
        ([1.0, 0.0, 1.0], 1),
        ([-1.0, 1.0, 1.0], 0),
        ([1.0, 1.0, f64::NAN], 2),
        ([1.0, f64::INFINITY, 1.0], 1),
        ([1.0, 1.0, -0.0], 2),
    ] {
        let err: InvalidWeight = base.with_weights(Vector3::from(weights)).unwrap_err();
        assert_eq!(err.index, index, "{weights:?}");
        let bad = weights[index];
        assert!(err.value == bad || (err.value.is_nan() && bad.is_nan()));
        let message = err.to_string();
        assert!(
            message.contains(&format!("weights[{index}]")) && message.contains("> 0"),
            "{message}"
        );
    }
}
