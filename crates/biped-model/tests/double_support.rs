//! The double-support dynamics (`Model::double_support_dynamics`): both feet rolling without
//! slip. Checked against an independent solve of the full augmented system, the rolling
//! constraint's acceleration, and along a short passive flow: the constraint holds and the
//! energy is conserved (rolling contact forces do no work).

use biped_model::{Human6, Model, Subject, ThreeLink};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// A small deterministic generator in [−1, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn vector<const N: usize>(&mut self, scale: f64) -> SVector<f64, N> {
        SVector::<f64, N>::from_fn(|_, _| scale * self.next())
    }
}

/// [D −Jᵀ; J 0][q̈; λ] = [Γ − C q̇ − G; −J̇ q̇] by dense LU: the oracle.
fn augmented<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
    force: &SVector<f64, N>,
) -> (DVector<f64>, DVector<f64>) {
    let (d, h) = model.dynamics(q, dq);
    let j = model.swing_rolling_jacobian(q);
    let jd = model.swing_rolling_jdot_qdot(q, dq);
    let mut a = DMatrix::<f64>::zeros(N + 2, N + 2);
    let mut b = DVector::<f64>::zeros(N + 2);
    for r in 0..N {
        for c in 0..N {
            a[(r, c)] = d[(r, c)];
        }
        for k in 0..2 {
            a[(r, N + k)] = -j[(k, r)];
            a[(N + k, r)] = j[(k, r)];
        }
        b[r] = force[r] - h[r];
    }
    b[N] = -jd.x;
    b[N + 1] = -jd.y;
    let x = a.lu().solve(&b).expect("regular augmented system");
    (x.rows(0, N).into_owned(), x.rows(N, 2).into_owned())
}

fn check_against_oracle<M: Model<N, NE>, const N: usize, const NE: usize>(model: &M, seed: u64) {
    let mut rng = Lcg(seed);
    let mut checked = 0;
    for k in 0..200 {
        let q = rng.vector::<N>(0.6);
        let dq = rng.vector::<N>(2.0);
        let force = rng.vector::<N>(50.0);
        let Some(ds) = model.double_support_dynamics(&q, &dq, &force) else {
            continue;
        };
        let (qdd, lambda) = augmented(model, &q, &dq, &force);
        let scale = 1.0 + qdd.amax();
        for i in 0..N {
            assert!(
                (ds.qdd[i] - qdd[i]).abs() < 1e-8 * scale,
                "{} state {k}: q̈[{i}] {} vs {}",
                M::NAME,
                ds.qdd[i],
                qdd[i]
            );
        }
        let fscale = 1.0 + lambda.amax();
        for i in 0..2 {
            assert!(
                (ds.second_foot_force[i] - lambda[i]).abs() < 1e-8 * fscale,
                "{} state {k}: λ[{i}] {} vs {}",
                M::NAME,
                ds.second_foot_force[i],
                lambda[i]
            );
        }
        // The second foot keeps rolling: J q̈ + J̇ q̇ = 0.
        let c = model.swing_rolling_jacobian(&q) * ds.qdd + model.swing_rolling_jdot_qdot(&q, &dq);
        assert!(
            c.amax() < 1e-8 * scale,
            "{} state {k}: J q̈ + J̇ q̇ = {c}",
            M::NAME
        );
        checked += 1;
    }
    assert!(checked > 150, "{}: {checked} regular states", M::NAME);
}

/// The Schur-complement solve equals the dense augmented solve, and the constraint holds.
#[test]
fn double_support_dynamics_match_the_augmented_system() {
    check_against_oracle(&Human6::for_subject(Subject::Average), 1);
    check_against_oracle(&Human6::for_subject(Subject::Slow), 2);
    check_against_oracle(&ThreeLink::default(), 3);
}

/// A passive flow in double support from a rolling start (q̇ in the null space of J): the
/// rolling constraint stays where it was and the energy is conserved, to the integration's
/// accuracy (RK4, h = 1e-4 s, 0.05 s).
#[test]
fn a_passive_double_support_flow_keeps_its_contacts_and_its_energy() {
    let model = Human6::for_subject(Subject::Average);
    let q0 = SVector::<f64, 6>::from([0.25, -0.1, 0.05, -0.4, 0.3, 0.1]);
    let j = model.swing_rolling_jacobian(&q0);
    // Project a velocity onto the null space of J: q̇ − Jᵀ(J Jᵀ)⁻¹ J q̇.
    let v = SVector::<f64, 6>::from([-0.8, 0.6, 0.2, 0.4, -0.3, 0.2]);
    let jjt: SMatrix<f64, 2, 2> = j * j.transpose();
    let dq0 = v - j.transpose() * jjt.try_inverse().unwrap() * (j * v);
    assert!((j * dq0).amax() < 1e-12);
    let zero = SVector::<f64, 6>::zeros();
    let acc = |q: &SVector<f64, 6>, dq: &SVector<f64, 6>| {
        model
            .double_support_dynamics(q, dq, &zero)
            .expect("regular")
            .qdd
    };
    let (mut q, mut dq) = (q0, dq0);
    let (rho0, e0) = (model.swing_rolling_constraint(&q0), model.energy(&q0, &dq0));
    let h = 1e-4;
    for _ in 0..500 {
        let (k1q, k1v) = (dq, acc(&q, &dq));
        let (k2q, k2v) = (
            dq + k1v * (h / 2.0),
            acc(&(q + k1q * (h / 2.0)), &(dq + k1v * (h / 2.0))),
        );
        let (k3q, k3v) = (
            dq + k2v * (h / 2.0),
            acc(&(q + k2q * (h / 2.0)), &(dq + k2v * (h / 2.0))),
        );
        let (k4q, k4v) = (dq + k3v * h, acc(&(q + k3q * h), &(dq + k3v * h)));
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
        dq += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
    }
    let drift = (model.swing_rolling_constraint(&q) - rho0).amax();
    assert!(drift < 1e-9, "rolling constraint drifted by {drift:e} m");
    let de = (model.energy(&q, &dq) - e0).abs();
    assert!(de < 1e-8 * e0.abs().max(1.0), "energy changed by {de:e} J");
    // And it moved: the test is not of a walker at rest.
    assert!((q - q0).amax() > 1e-3, "{}", (q - q0).amax());
}
