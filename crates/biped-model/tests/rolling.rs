//! The second foot's rolling contact (docs/model.md, "The second foot's rolling contact"):
//! identities of [`Model::swing_rolling_jacobian`] and [`Model::swing_rolling_jdot_qdot`] that
//! do not need the oracle (which checks them against an independent derivation, tests/oracle).
//!
//! * the combined function gives the separate functions' values to the bit;
//! * J is the impact's E restricted to single support, `J = E·[I; J_base]`;
//! * J̇q̇ is d/dt of J(q(t)) q̇ along q(t) = q + t·q̇ (central differences);
//! * J q̇ is the velocity of the swing foot's material point at its contact point, with the
//!   foot's motion taken by central differences from points of the foot alone (its centre of
//!   curvature and a second point of the same rigid body), not from the rolling constraint;
//! * for q̇ in the null space of J (the swing foot rolls while the stance foot rolls too), that
//!   material velocity is zero and the contact point slides along the ground, not off it.
//!
//! Random states come from proptest with a fixed seed, so every run is the same.

use biped_model::{Compass, Human6, Model, RoundFoot, Subject, ThreeLink};
use nalgebra::{SMatrix, SVector, Vector2};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

const CASES: u32 = 256;
/// Central-difference step along q(t) = q + t·q̇ [s].
const H: f64 = 1e-5;
/// Agreement required of central differences, relative to the compared quantity's scale + 1:
/// truncation ~ H²·|d³p/dt³| and rounding ~ ε·|p|/H are both below 1e-9 here.
const FD_TOL: f64 = 1e-7;

/// A deterministic runner: fixed algorithm and seed.
fn runner() -> TestRunner {
    let config = Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[21; 32]))
}

fn vec_strategy<const N: usize>(bound: f64) -> impl Strategy<Value = SVector<f64, N>> {
    proptest::collection::vec(-bound..bound, N)
        .prop_map(|v| SVector::<f64, N>::from_column_slice(&v))
}

/// The swing foot as a rigid body, from the model's points only: the centre of its circle and,
/// for round feet, a second point fixed to the same body (its orientation is the direction
/// from the centre to that point). `None` for point feet, whose material point at the contact
/// is the foot point itself.
type FootPoints<const N: usize> = fn(&SVector<f64, N>) -> (Vector2<f64>, Option<Vector2<f64>>);

/// Velocity at (q, q̇) of the swing foot's material point at the contact point P = C − (0, R):
/// v_C + ω × (P − C), with v_C and ω by central differences of the foot's points along
/// q + t·q̇.
fn material_velocity<const N: usize>(
    foot: FootPoints<N>,
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
    contact: Vector2<f64>,
) -> Vector2<f64> {
    let (c_plus, q_plus) = foot(&(q + dq * H));
    let (c_minus, q_minus) = foot(&(q - dq * H));
    let v_c = (c_plus - c_minus) / (2.0 * H);
    match (q_plus, q_minus) {
        (Some(a_plus), Some(a_minus)) => {
            // The turn of the foot between the two samples, robust to wrapping.
            let (u, w) = (a_plus - c_plus, a_minus - c_minus);
            let turn = (w.x * u.y - w.y * u.x).atan2(w.dot(&u));
            let omega = turn / (2.0 * H);
            let (centre, _) = foot(q);
            let r = contact - centre;
            v_c + Vector2::new(-r.y, r.x) * omega
        }
        _ => v_c,
    }
}

fn check_rolling<M: Model<N, NE>, const N: usize, const NE: usize>(model: &M, foot: FootPoints<N>) {
    let mut run = runner();
    let strategy = (vec_strategy::<N>(1.2), vec_strategy::<N>(3.0));
    let rolled = std::cell::Cell::new(0usize);
    run.run(&strategy, |(q, dq)| {
        let point = model.swing_contact_point(&q);
        let rho = model.swing_rolling_constraint(&q);
        let j = model.swing_rolling_jacobian(&q);
        let jdq = model.swing_rolling_jdot_qdot(&q, &dq);

        // The combined function and the contact point: the separate values, to the bit.
        let (k_rho, k_j, k_jdq) = model.swing_rolling_kinematics(&q, &dq);
        prop_assert_eq!((k_rho, k_j, k_jdq), (rho, j, jdq));
        prop_assert_eq!(point, model.swing_foot_bottom(&q));
        // ρ_y = y(C) = R + the contact point's height.
        prop_assert!((rho.y - model.foot_radius() - point.y).abs() <= 1e-14 * (1.0 + rho.amax()));

        // J = E·[I; J_base]: the impact constraint with the base following the stance contact.
        let jb = model.stance_base_jacobian(&q);
        let t_map = SMatrix::<f64, NE, N>::from_fn(|i, k| {
            if i < N {
                if i == k { 1.0 } else { 0.0 }
            } else {
                jb[(i - N, k)]
            }
        });
        let reduced = model.swing_contact_jacobian(&q) * t_map;
        prop_assert!(
            (reduced - j).amax() <= 1e-13 * (1.0 + j.amax()),
            "J != E T: {}",
            (reduced - j).amax()
        );

        // J̇q̇ = d/dt [J(q + t q̇) q̇] at t = 0.
        let fd = (model.swing_rolling_jacobian(&(q + dq * H)) * dq
            - model.swing_rolling_jacobian(&(q - dq * H)) * dq)
            / (2.0 * H);
        let scale = 1.0 + jdq.amax() + (j * dq).amax();
        prop_assert!(
            (fd - jdq).amax() <= FD_TOL * scale,
            "J̇q̇ = {jdq} but d/dt(J q̇) = {fd}"
        );

        // J q̇ is the material velocity of the foot at its contact point.
        let v = material_velocity(foot, &q, &dq, point);
        prop_assert!(
            (v - j * dq).amax() <= FD_TOL * scale,
            "J q̇ = {} but the material velocity is {v}",
            j * dq
        );

        // q̇ in the null space of J: the swing foot rolls. Its material point at the contact
        // stands still, and the contact point moves along the ground only.
        if N > 2 {
            // Skip the nearly singular J of nearly coinciding legs (condition number above ~100).
            let jjt = j * j.transpose();
            if jjt.determinant() < 1e-4 * jjt.trace().powi(2) {
                return Ok(());
            }
            let inv = jjt.try_inverse().expect("J Jᵀ is well conditioned");
            let rolling = dq - j.transpose() * (inv * (j * dq));
            prop_assert!((j * rolling).amax() <= 1e-10 * (1.0 + j.amax() * dq.amax()));
            let v = material_velocity(foot, &q, &rolling, point);
            prop_assert!(
                v.amax() <= FD_TOL * (1.0 + j.amax() * rolling.amax()),
                "rolling q̇ = {rolling}: the contact's material velocity is {v}"
            );
            let slide = (model.swing_contact_point(&(q + rolling * H))
                - model.swing_contact_point(&(q - rolling * H)))
                / (2.0 * H);
            prop_assert!(slide.y.abs() <= FD_TOL * (1.0 + slide.x.abs()));
            // The test is not vacuous: the foot does move.
            if rolling.amax() > 0.1 * dq.amax() {
                rolled.set(rolled.get() + 1);
            }
        }
        Ok(())
    })
    .unwrap();
    let rolled = rolled.get();
    if N > 2 {
        assert!(
            rolled > CASES as usize / 2,
            "only {rolled} of {CASES} states had a substantial rolling velocity"
        );
    }
}

#[test]
fn compass_swing_rolling() {
    check_rolling(&Compass::default(), |q| {
        (Compass::default().swing_contact_point(q), None)
    });
}

#[test]
fn threelink_swing_rolling() {
    check_rolling(&ThreeLink::default(), |q| {
        (ThreeLink::default().swing_contact_point(q), None)
    });
}

#[test]
fn roundfoot_swing_rolling() {
    // The swing leg is one rigid body from the hip to its foot's arc.
    fn foot(q: &SVector<f64, 2>) -> (Vector2<f64>, Option<Vector2<f64>>) {
        let m = RoundFoot::default();
        let centre = m.swing_contact_point(q) + Vector2::new(0.0, m.foot_radius());
        (centre, Some(m.hip(q)))
    }
    check_rolling(&RoundFoot::default(), foot);
}

#[test]
fn human6_swing_rolling() {
    // The swing foot: its centre of curvature and its model ankle (x_f from the centre).
    fn foot(q: &SVector<f64, 6>) -> (Vector2<f64>, Option<Vector2<f64>>) {
        let points = Human6::for_subject(Subject::Average).skeleton(q);
        (points[6], Some(points[5]))
    }
    let model = Human6::for_subject(Subject::Average);
    assert!(
        model.params().ankle_offset > 0.0,
        "the ankle must be off the centre"
    );
    check_rolling(&model, foot);
}

/// On a slope and with the ankle offset turned off the foot axis (the offset angle enters the
/// swing foot's points but not the rolling constraint's R·φ).
#[test]
fn human6_swing_rolling_on_a_slope() {
    fn params() -> biped_model::Human6Params {
        let mut p = *Human6::for_subject(Subject::Fast).params();
        p.slope = 0.07;
        p.ankle_offset_angle = 0.6;
        p
    }
    fn foot(q: &SVector<f64, 6>) -> (Vector2<f64>, Option<Vector2<f64>>) {
        let points = Human6::new(params()).expect("valid parameters").skeleton(q);
        (points[6], Some(points[5]))
    }
    check_rolling(&Human6::new(params()).expect("valid parameters"), foot);
}
