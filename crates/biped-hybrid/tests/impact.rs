//! The impact map's physics, for every model at random pre-impact states (seeded).

use biped_hybrid::{impact, project_velocity};
use biped_model::{Compass, HeelToe, Human6, Model, RoundFoot, Subject, ThreeLink};
use nalgebra::{SVector, Vector2};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn runner() -> TestRunner {
    let config = Config {
        cases: 256,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[11; 32]))
}

fn vec_strategy<const N: usize>(bound: f64) -> impl Strategy<Value = SVector<f64, N>> {
    proptest::collection::vec(-bound..bound, N)
        .prop_map(|v| SVector::<f64, N>::from_column_slice(&v))
}

fn check_impact<M: Model<N, NE>, const N: usize, const NE: usize>(model: &M) {
    runner()
        .run(
            &(vec_strategy::<N>(0.8), vec_strategy::<N>(3.0)),
            |(q, dq)| {
                let imp = impact(model, &q, &dq).expect("impact computes");
                let e = model.swing_contact_jacobian(&q);
                let de = model.extended_mass_matrix(&q);
                let scale = 1.0 + imp.dqe_minus.amax();
                // The new stance foot does not move (rolls) after impact.
                prop_assert!(
                    (e * imp.dqe_plus).amax() <= 1e-12 * scale,
                    "E q̇e+ = {}",
                    e * imp.dqe_plus
                );

                // Angular momentum about the impact point is conserved.
                let base = model.stance_base(&q);
                let contact = model.swing_foot_bottom(&q);
                let h_minus = model.extended_angular_momentum(&q, &base, &imp.dqe_minus, &contact);
                let h_plus = model.extended_angular_momentum(&q, &base, &imp.dqe_plus, &contact);
                prop_assert!(
                    (h_minus - h_plus).abs() <= 1e-10 * (1.0 + h_minus.abs()),
                    "H- {h_minus} H+ {h_plus}"
                );

                // Energy: the constrained model's T before and after (relabelled) agrees with the
                // extended model, never increases, and the loss is ½ Δq̇ᵀ D_e Δq̇.
                let t_minus = model.kinetic_energy(&q, &dq);
                let t_minus_e = 0.5 * (imp.dqe_minus.transpose() * de * imp.dqe_minus)[(0, 0)];
                prop_assert!((t_minus - t_minus_e).abs() <= 1e-10 * (1.0 + t_minus));
                let t_plus = model.kinetic_energy(&imp.q_plus, &imp.dq_plus);
                let t_plus_e = 0.5 * (imp.dqe_plus.transpose() * de * imp.dqe_plus)[(0, 0)];
                prop_assert!(
                    (t_plus - t_plus_e).abs() <= 1e-10 * (1.0 + t_minus),
                    "relabelled T+ {t_plus} vs {t_plus_e}"
                );
                prop_assert!(t_plus <= t_minus * (1.0 + 1e-12) + 1e-12);
                prop_assert!(
                    ((t_minus - t_plus) - imp.energy_loss).abs() <= 1e-10 * (1.0 + t_minus)
                );

                // The velocity map is a projection.
                let (twice, impulse2) = project_velocity(model, &q, &imp.dqe_plus).unwrap();
                prop_assert!((twice - imp.dqe_plus).amax() <= 1e-12 * scale);
                prop_assert!(impulse2.amax() <= 1e-10 * (1.0 + imp.impulse.amax()));

                // Relabelling twice is the identity.
                let s = model.relabel_matrix();
                prop_assert!((s * imp.q_plus - q).amax() <= 1e-15);
                Ok(())
            },
        )
        .unwrap();
}

#[test]
fn compass_impact() {
    check_impact(&Compass::default());
}

#[test]
fn roundfoot_impact() {
    check_impact(&RoundFoot::default());
}

#[test]
fn threelink_impact() {
    check_impact(&ThreeLink::default());
}

#[test]
fn human6_impact() {
    check_impact(&Human6::for_subject(Subject::Average));
}

#[test]
fn heel_toe_impact() {
    // Random states put either foot on any of its three arcs.
    check_impact(&HeelToe::for_subject(Subject::Average));
}

#[test]
fn compass_guard_and_momentum_at_known_states() {
    let model = Compass::default();
    let slope = model.params().slope;
    // The guard 2γ − θ_st − θ_sw is zero at (0.1 + γ, −0.1 + γ): the swing foot is on the ground.
    let q = SVector::<f64, 2>::new(0.1 + slope, -0.1 + slope);
    assert!(model.swing_foot_bottom(&q).y.abs() < 1e-15);
    assert!((2.0 * slope - q[0] - q[1]).abs() < 1e-15);
    // Angular momentum about the impact point is conserved at (0.2 + γ, −0.2 + γ, 2, −1).
    let q = SVector::<f64, 2>::new(0.2 + slope, -0.2 + slope);
    let dq = SVector::<f64, 2>::new(2.0, -1.0);
    let imp = impact(&model, &q, &dq).unwrap();
    let about = model.swing_foot_bottom(&q);
    let base = Vector2::zeros();
    let h_minus = model.extended_angular_momentum(&q, &base, &imp.dqe_minus, &about);
    let h_plus = model.extended_angular_momentum(&q, &base, &imp.dqe_plus, &about);
    assert!((h_minus - h_plus).abs() < 1e-12, "{h_minus} vs {h_plus}");
    assert!(imp.impulse.y > 0.0, "normal impulse {}", imp.impulse.y);
    // Legs swap.
    assert_eq!(imp.q_plus, SVector::<f64, 2>::new(q[1], q[0]));
}

#[test]
fn non_finite_state_is_an_error_not_a_panic() {
    let model = Human6::default();
    let mut q = SVector::<f64, 6>::zeros();
    q[2] = f64::NAN;
    assert!(impact(&model, &q, &SVector::zeros()).is_err());
}
