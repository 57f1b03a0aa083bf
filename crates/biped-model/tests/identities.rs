//! Physics identities and published closed forms that the generated equations must satisfy.
//!
//! Random states come from proptest with a fixed seed (see `config`), so every run is the same.

use biped_model::{Arc, Compass, HeelToe, Human6, Model, RoundFoot, Subject, ThreeLink};
use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

const CASES: u32 = 256;

/// A deterministic runner: fixed algorithm and seed.
fn runner() -> TestRunner {
    let config = Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]))
}

fn vec_strategy<const N: usize>(bound: f64) -> impl Strategy<Value = SVector<f64, N>> {
    proptest::collection::vec(-bound..bound, N)
        .prop_map(|v| SVector::<f64, N>::from_column_slice(&v))
}

/// Relative closeness with a floor of `scale`.
fn close(a: f64, b: f64, tol: f64, scale: f64) -> bool {
    (a - b).abs() <= tol * (scale + a.abs().max(b.abs()))
}

/// Every identity of this file for one model, at random states.
fn check_identities<M: Model<N, NE>, const N: usize, const NE: usize>(model: &M) {
    check_identities_with(model, true);
}

/// [`check_identities`]; with `bitwise` false the combined and shared-trigonometry forms are
/// held to 1e-13 relative instead of the bit. The generator's plain and table forms multiply
/// parameters in different orders; for the shipped parameter sets (ankle-offset angle and foot
/// centre-of-mass offsets zero) they round alike, for the heel-to-toe foot's arcs they do not
/// (docs/foot.md, "Tests"). A walk uses one form throughout, so it is reproducible either way.
fn check_identities_with<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    bitwise: bool,
) {
    let mut run = runner();
    let strategy = (
        vec_strategy::<N>(1.2),
        vec_strategy::<N>(3.0),
        vec_strategy::<N>(1.0),
    );
    run.run(&strategy, |(q, dq, x)| {
        if !bitwise {
            combined_forms_agree(model, &q, &dq, &x)?;
            return mechanics(model, &q, &dq, &x);
        }
        // The hot path's combined functions give the separate functions' values to the bit
        // (the step's fast path relies on it: docs/benchmarks.md).
        let (dyn_d, dyn_h) = model.dynamics(&q, &dq);
        let (hip, hip_j, hip_b) = model.hip_kinematics(&q, &dq);
        let row = model.unactuated_row_and_hip(&q, &dq);
        prop_assert_eq!(row.mass_row, dyn_d.row(0).into_owned());
        prop_assert_eq!(row.bias.to_bits(), dyn_h[0].to_bits());
        prop_assert_eq!(
            (row.hip, row.hip_jacobian, row.hip_jdot_qdot),
            (hip, hip_j, hip_b)
        );
        prop_assert_eq!(row.hip, model.hip(&q));
        prop_assert_eq!(row.hip_jacobian, model.hip_jacobian(&q));
        let (g_hip, g_jac, guard) = model.hip_and_guard(&q);
        prop_assert_eq!((g_hip, g_jac), (model.hip(&q), model.hip_jacobian(&q)));
        prop_assert_eq!(guard.to_bits(), model.touchdown_guard(&q).to_bits());
        let reaction = model.mass_moment_jacobian(&q) * x + model.mass_moment_jdot_qdot(&q, &dq)
            - model.gravity_field() * model.total_mass();
        prop_assert_eq!(model.ground_reaction(&q, &dq, &x), reaction);

        // The shared-trigonometry forms give the plain forms' values to the bit.
        let t = model.joint_trig(&q);
        prop_assert_eq!(model.dynamics_with(&t, &q, &dq), (dyn_d, dyn_h));
        let row_with = model.unactuated_row_and_hip_with(&t, &q, &dq);
        prop_assert_eq!(
            (row_with.mass_row, row_with.bias.to_bits(), row_with.hip),
            (row.mass_row, row.bias.to_bits(), row.hip)
        );
        prop_assert_eq!(
            (row_with.hip_jacobian, row_with.hip_jdot_qdot),
            (row.hip_jacobian, row.hip_jdot_qdot)
        );
        prop_assert_eq!(model.hip_kinematics_with(&t, &q, &dq), (hip, hip_j, hip_b));
        let (w_hip, w_jac, w_guard) = model.hip_and_guard_with(&t, &q);
        prop_assert_eq!((w_hip, w_jac), (g_hip, g_jac));
        prop_assert_eq!(w_guard.to_bits(), guard.to_bits());
        prop_assert_eq!(
            model.swing_rolling_kinematics_with(&t, &q, &dq),
            model.swing_rolling_kinematics(&q, &dq)
        );
        prop_assert_eq!(
            model.swing_rolling_jacobian_with(&t, &q),
            model.swing_rolling_jacobian(&q)
        );
        prop_assert_eq!(model.ground_reaction_with(&t, &q, &dq, &x), reaction);

        mechanics(model, &q, &dq, &x)
    })
    .unwrap();
    relabelling(model);
}

/// The combined and shared-trigonometry forms equal the plain ones to 1e-13 relative.
fn combined_forms_agree<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
    x: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    fn near<const R: usize, const C: usize>(
        a: &SMatrix<f64, R, C>,
        b: &SMatrix<f64, R, C>,
    ) -> bool {
        (a - b).amax() <= 1e-13 * (1.0 + b.amax())
    }
    let (d, h) = model.dynamics(q, dq);
    let t = model.joint_trig(q);
    let (dw, hw) = model.dynamics_with(&t, q, dq);
    prop_assert!(near(&d, &dw) && near(&h, &hw));
    let row = model.unactuated_row_and_hip_with(&t, q, dq);
    prop_assert!(near(&row.mass_row, &d.row(0).into_owned()));
    prop_assert!((row.bias - h[0]).abs() <= 1e-13 * (1.0 + h[0].abs()));
    let (hip, hj, hb) = model.hip_kinematics(q, dq);
    prop_assert!(near(&row.hip, &hip) && near(&row.hip_jacobian, &hj));
    prop_assert!(near(&row.hip_jdot_qdot, &hb));
    prop_assert!(near(&model.hip(q), &hip) && near(&model.hip_jacobian(q), &hj));
    let (g_hip, g_jac, guard) = model.hip_and_guard_with(&t, q);
    prop_assert!(near(&g_hip, &hip) && near(&g_jac, &hj));
    prop_assert!((guard - model.touchdown_guard(q)).abs() <= 1e-13);
    let (r, j, b) = model.swing_rolling_kinematics(q, dq);
    let (rw, jw, bw) = model.swing_rolling_kinematics_with(&t, q, dq);
    prop_assert!(near(&r, &rw) && near(&j, &jw) && near(&b, &bw));
    prop_assert!(near(&model.swing_rolling_jacobian(q), &j));
    let reaction = model.ground_reaction(q, dq, x);
    prop_assert!(near(&model.ground_reaction_with(&t, q, dq, x), &reaction));
    Ok(())
}

/// D, C, G, T, V and the extended model: the mechanics' identities at one state.
fn mechanics<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
    x: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let (q, dq, x) = (*q, *dq, *x);
    {
        let d = model.mass_matrix(&q);
        // D symmetric positive definite.
        prop_assert!(
            (d - d.transpose()).amax() <= 1e-12 * d.amax(),
            "D not symmetric: {d}"
        );
        // Cholesky succeeds exactly for symmetric positive definite matrices.
        let chol = d.cholesky();
        prop_assert!(chol.is_some(), "D not positive definite: {d}");
        prop_assert!(chol.unwrap().l().diagonal().min() > 0.0);

        // G = ∂V/∂q (central differences).
        let g = model.gravity(&q);
        let h = 1e-6;
        for k in 0..N {
            let mut qp = q;
            let mut qm = q;
            qp[k] += h;
            qm[k] -= h;
            let fd = (model.potential_energy(&qp) - model.potential_energy(&qm)) / (2.0 * h);
            prop_assert!(
                close(g[k], fd, 1e-7, g.amax()),
                "G[{k}] = {} but dV/dq = {fd}",
                g[k]
            );
        }

        // xᵀ(Ḋ − 2C)x = 0, Ḋ = d/dt D(q + t q̇) by central differences.
        let ddot =
            (model.mass_matrix(&(q + dq * h)) - model.mass_matrix(&(q - dq * h))) / (2.0 * h);
        let c = model.coriolis_matrix(&q, &dq);
        let skew = (x.transpose() * (ddot - c * 2.0) * x)[(0, 0)];
        // Central differences of D carry rounding error ~ ε·|D|/h ≈ 1e-10·|D|.
        let fd_noise = 1e-8 * (1.0 + d.amax() * (1.0 + dq.amax())) * x.norm_squared();
        prop_assert!(
            skew.abs() <= fd_noise,
            "x'(Ddot - 2C)x = {skew} (noise {fd_noise})"
        );
        // Equivalently C + Cᵀ = Ḋ, entry by entry.
        prop_assert!((c + c.transpose() - ddot).amax() <= fd_noise / x.norm_squared().max(1e-3));

        // dynamics() agrees with the separate pieces.
        let (d2, bias) = model.dynamics(&q, &dq);
        prop_assert!((d2 - d).amax() <= 1e-12 * d.amax());
        let bias_ref = c * dq + g;
        prop_assert!((bias - bias_ref).amax() <= 1e-10 * (1.0 + bias_ref.amax()));

        // Kinetic energy is ½ q̇ᵀ D q̇.
        let t = 0.5 * (dq.transpose() * d * dq)[(0, 0)];
        prop_assert!(close(model.kinetic_energy(&q, &dq), t, 1e-12, 1.0));

        // Passive flow conserves energy: dE/dt = ∇E · f(x) = 0 (central difference along f).
        let qdd = model
            .forward_dynamics(&q, &dq, &SVector::zeros())
            .expect("D is positive definite");
        let e_plus = model.energy(&(q + dq * h), &(dq + qdd * h));
        let e_minus = model.energy(&(q - dq * h), &(dq - qdd * h));
        let de_dt = (e_plus - e_minus) / (2.0 * h);
        let power_scale = (dq.transpose() * d * qdd)[(0, 0)].abs() + (g.dot(&dq)).abs();
        prop_assert!(
            de_dt.abs() <= 1e-6 * (1.0 + power_scale),
            "dE/dt = {de_dt} (scale {power_scale})"
        );

        // The rolling/pinned model is the extended model restricted by the stance constraint:
        // D = Tᵀ D_e T with T = [I; J_base].
        let jb = model.stance_base_jacobian(&q);
        let t_map = SMatrix::<f64, NE, N>::from_fn(|i, j| {
            if i < N {
                if i == j { 1.0 } else { 0.0 }
            } else {
                jb[(i - N, j)]
            }
        });
        let de = model.extended_mass_matrix(&q);
        let reduced = t_map.transpose() * de * t_map;
        prop_assert!(
            (reduced - d).amax() <= 1e-10 * d.amax(),
            "D != T'D_eT: {}",
            (reduced - d).amax()
        );
    }
    Ok(())
}

/// Relabelling twice is the identity.
fn relabelling<M: Model<N, NE>, const N: usize, const NE: usize>(model: &M) {
    let s = model.relabel_matrix();
    assert_eq!(s * s, SMatrix::<f64, N, N>::identity());
}

#[test]
fn compass_identities() {
    check_identities(&Compass::default());
}

#[test]
fn roundfoot_identities() {
    check_identities(&RoundFoot::default());
}

#[test]
fn threelink_identities() {
    check_identities(&ThreeLink::default());
}

#[test]
fn human6_identities() {
    for s in Subject::ALL {
        check_identities(&Human6::for_subject(s));
    }
    // On a slope too: the gravity terms' angle then enters the combined functions' table.
    let mut p = *Human6::for_subject(Subject::Average).params();
    p.slope = 0.07;
    check_identities(&Human6::new(p).expect("valid parameters"));
}

#[test]
fn heel_toe_identities() {
    // The model as a whole (its pieces chosen by the feet's pitches) and every piece alone.
    for s in Subject::ALL {
        check_identities_with(&HeelToe::for_subject(s), false);
    }
    let model = HeelToe::default();
    for stance in Arc::ALL {
        for swing in Arc::ALL {
            check_identities_with(model.piece(stance, swing), false);
        }
    }
}

#[test]
fn compass_closed_form() {
    let mut p = Compass::DEFAULT;
    p.slope = 0.0;
    let model = Compass::new(p).unwrap();
    let (mh, m, a, b, g) = (p.m_hip, p.m_leg, p.a, p.b, p.g);
    let l = a + b;
    runner()
        .run(
            &(vec_strategy::<2>(1.2), vec_strategy::<2>(3.0)),
            |(q, dq)| {
                let (st, sw) = (q[0], q[1]);
                let m12 = -m * l * b * (st - sw).cos();
                let mref =
                    SMatrix::<f64, 2, 2>::new((mh + m) * l * l + m * a * a, m12, m12, m * b * b);
                let s = m * l * b * (st - sw).sin();
                let cref = SMatrix::<f64, 2, 2>::new(0.0, -s * dq[1], s * dq[0], 0.0);
                // M q̈ + C q̇ = τ_g, so G = −τ_g.
                let tau_g = SVector::<f64, 2>::new(
                    (mh * l + m * a + m * l) * g * st.sin(),
                    -m * b * g * sw.sin(),
                );
                prop_assert!((model.mass_matrix(&q) - mref).amax() < 1e-12);
                prop_assert!((model.coriolis_matrix(&q, &dq) - cref).amax() < 1e-12);
                prop_assert!((model.gravity(&q) + tau_g).amax() < 1e-11);
                // Hip = toe + l (sin θ_st, cos θ_st).
                let hip = model.hip(&q);
                prop_assert!(
                    (hip.x - l * st.sin()).abs() < 1e-14 && (hip.y - l * st.cos()).abs() < 1e-14
                );
                Ok(())
            },
        )
        .unwrap();
}

#[test]
fn threelink_closed_form() {
    let model = ThreeLink::default();
    let p = *model.params();
    let (r, m, mh, mt, l, g) = (p.r, p.m_leg, p.m_hip, p.m_torso, p.l_torso, p.g);
    runner()
        .run(&vec_strategy::<3>(1.2), |q| {
            let (t1, t2, t3) = (q[0], q[1], q[2]);
            let d = model.mass_matrix(&q);
            let expect = [
                ((0, 0), (1.25 * m + mh + mt) * r * r),
                ((0, 1), -0.5 * m * r * r * (t1 - t2).cos()),
                ((0, 2), mt * r * l * (t1 - t3).cos()),
                ((1, 1), 0.25 * m * r * r),
                ((1, 2), 0.0),
                ((2, 2), mt * l * l),
            ];
            for ((i, j), v) in expect {
                prop_assert!(
                    (d[(i, j)] - v).abs() < 1e-12,
                    "D[{i}{j}] = {} expected {v}",
                    d[(i, j)]
                );
            }
            // Westervelt's G with the sign of D q̈ + C q̇ + G = B u.
            let gref = SVector::<f64, 3>::new(
                -(1.5 * m + mh + mt) * r * g * t1.sin(),
                0.5 * m * r * g * t2.sin(),
                -mt * l * g * t3.sin(),
            );
            prop_assert!(
                (model.gravity(&q) - gref).amax() < 1e-11,
                "G = {} expected {gref}",
                model.gravity(&q)
            );
            Ok(())
        })
        .unwrap();
}

/// A standing human (all angles zero) has the subject's mass and the centre-of-mass height
/// that the point chain of docs/model.md gives by hand.
#[test]
fn human6_standing_mass_and_com() {
    for subject in Subject::ALL {
        let model = Human6::for_subject(subject);
        let p = *model.params();
        assert!((model.total_mass() - subject.mass()).abs() < 1e-12);
        let ankle = p.radius + p.ankle_offset;
        let knee = ankle + p.l_shank;
        let hip = knee + p.l_thigh;
        let moment = 2.0 * p.m_foot * ankle
            + 2.0 * p.m_shank * (knee - p.c_shank)
            + 2.0 * p.m_thigh * (hip - p.c_thigh)
            + p.m_hat * hip;
        let q = SVector::<f64, 6>::zeros();
        let mm = model.mass_moment(&q);
        assert!(
            mm.x.abs() < 1e-12,
            "standing COM not above the contact: {}",
            mm.x
        );
        assert!(
            (mm.y - moment).abs() < 1e-12,
            "COM moment {} expected {moment}",
            mm.y
        );
        assert!((model.hip(&q).y - hip).abs() < 1e-12);
        // Leg length about knee height + thigh: 0.285 h + 0.245 h + x_f.
        let h = subject.height();
        assert!((hip - (0.53 * h + p.ankle_offset)).abs() < 1e-12);
        // Both feet on the ground.
        assert!(model.swing_foot_bottom(&q).y.abs() < 1e-12);
    }
}

/// With foot radius and ankle offset zero the model is a chain pinned at the stance ankle:
/// the ankle does not move and D is the pinned block of the extended mass matrix.
#[test]
fn human6_without_foot_is_a_pinned_chain() {
    let mut p = *Human6::for_subject(Subject::Fast).params();
    p.radius = 0.0;
    p.ankle_offset = 0.0;
    let model = Human6::new(p).unwrap();
    runner()
        .run(
            &(vec_strategy::<6>(1.2), vec_strategy::<6>(3.0)),
            |(q, _dq)| {
                prop_assert!(model.stance_base(&q).amax() == 0.0);
                prop_assert!(model.stance_base_jacobian(&q).amax() == 0.0);
                let d = model.mass_matrix(&q);
                let de = model.extended_mass_matrix(&q);
                prop_assert!((de.fixed_view::<6, 6>(0, 0) - d).amax() <= 1e-12 * d.amax());
                // The hip is at L_s e(q1 + q3) + L_t e(q1) from the pinned ankle.
                let e = |a: f64| nalgebra::Vector2::new(-a.sin(), a.cos());
                let hip = e(q[0] + q[2]) * p.l_shank + e(q[0]) * p.l_thigh;
                prop_assert!((model.hip(&q) - hip).amax() < 1e-12);
                Ok(())
            },
        )
        .unwrap();
}

#[test]
fn bad_parameters_are_rejected_with_the_field_name() {
    let mut p = Compass::DEFAULT;
    p.m_leg = -1.0;
    let err = Compass::new(p).unwrap_err().to_string();
    assert!(err.contains("m_leg") && err.contains("> 0"), "{err}");
    let mut p = *Human6::default().params();
    p.radius = f64::NAN;
    let err = Human6::new(p).unwrap_err().to_string();
    assert!(err.contains("radius") && err.contains("finite"), "{err}");
    let mut p = RoundFoot::DEFAULT;
    p.slope = 1.0;
    assert!(RoundFoot::new(p).unwrap_err().to_string().contains("slope"));
    assert!(
        Human6::from_anthropometry(-1.7, 70.0)
            .unwrap_err()
            .to_string()
            .contains("height")
    );
    let p: biped_model::Human6Params = *Human6::default().params();
    assert!(Human6::new(p).is_ok());
}
