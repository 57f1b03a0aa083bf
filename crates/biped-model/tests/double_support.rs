//! The double-support dynamics (`Model::double_support_dynamics`): both feet rolling without
//! slip. Checked against a dense solve of the reduced augmented system; against the extended
//! (floating-base) formulation with both feet's four contact rows, which shares none of the
//! reduced D, C, G; by the rolling constraint's acceleration; and along a short passive flow:
//! the constraint holds and the energy is conserved (rolling contact forces do no work).

use biped_model::{Human6, Model, Subject, ThreeLink};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use std::f64::consts::PI;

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

/// Points of [`periodic_partial`]'s rule: exact for trigonometric polynomials of degree ≤ 3.
const PERIODIC_POINTS: usize = 8;

/// ∂f/∂q_i at q for f 2π-periodic in q_i, by the periodic (trapezoidal) spectral rule on
/// K = [`PERIODIC_POINTS`] points of a full turn, f′(0) = Σ_{j=1}^{K−1} −½(−1)^j cot(jπ/K)
/// f(2πj/K): exact, to rounding, for trigonometric polynomials of degree below K/2, with no
/// step size. With the base point free, every extended quantity differentiated here (D_e, E,
/// J_base, the mass moment about the base) depends on q only through the sines and cosines of
/// the links' orientations, at most quadratically (products of two link directions), so the
/// rule is exact where finite differences would stop near 1e-8: against the hyper-dual
/// derivatives of `tests/oracle`, ∂D_e/∂q agrees to 1e-15 of D_e.
fn periodic_partial<const N: usize, const R: usize, const C: usize>(
    f: impl Fn(&SVector<f64, N>) -> SMatrix<f64, R, C>,
    q: &SVector<f64, N>,
    i: usize,
) -> SMatrix<f64, R, C> {
    (1..PERIODIC_POINTS).fold(SMatrix::zeros(), |acc, j| {
        let a = PI * j as f64 / PERIODIC_POINTS as f64;
        let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
        let mut shifted = *q;
        shifted[i] += 2.0 * a;
        acc + f(&shifted) * (-0.5 * sign / a.tan())
    })
}

/// The extended formulation over q_e = (q, x_b, y_b), from the model's extended quantities
/// alone: D_e q̈_e + C_e q̇_e + G_e = Γ_e + Eᵀλ with four contact rows E q̈_e + Ė q̇_e = 0, the
/// stance foot's [−J_base I] (its centre moves as the rolling says; the velocity of its material
/// contact point) and the second foot's `swing_contact_jacobian`, so that λ = (stance foot's
/// force, second foot's force), each (tangential, normal). Solved densely: (q̈_e, λ) and the
/// 2-norm condition number of the (NE + 4) system.
fn extended_double_support<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
    force: &SVector<f64, N>,
) -> (DVector<f64>, DVector<f64>, f64) {
    let dqe = model.extended_velocity(q, dq);
    let de = model.extended_mass_matrix(q);
    let dde: [SMatrix<f64, NE, NE>; N] =
        std::array::from_fn(|i| periodic_partial(|x| model.extended_mass_matrix(x), q, i));
    // C_e q̇_e from the Christoffel symbols, D_e a function of q alone:
    // (C_e q̇_e)_k = Σ_i ∂_i D_e[k, ·] q̇_e q̇_i − ½ q̇_eᵀ ∂_k D_e q̇_e.
    let mut bias = SVector::<f64, NE>::zeros();
    for i in 0..N {
        bias += dde[i] * dqe * dq[i];
        bias[i] -= 0.5 * dqe.dot(&(dde[i] * dqe));
    }
    // G_e = ∂V_e/∂q_e, V_e = −g·(M b + Σ mᵢ (pᵢ − base)): the mass moment with the base at b.
    let (mass, g) = (model.total_mass(), model.gravity_field());
    let about_base = |x: &SVector<f64, N>| model.mass_moment(x) - model.stance_base(x) * mass;
    for i in 0..N {
        bias[i] -= g.dot(&periodic_partial(about_base, q, i));
    }
    bias[N] -= mass * g.x;
    bias[N + 1] -= mass * g.y;

    let jb = model.stance_base_jacobian(q);
    let e_sw = model.swing_contact_jacobian(q);
    let mut e = DMatrix::<f64>::zeros(4, NE);
    for c in 0..N {
        e[(0, c)] = -jb[(0, c)];
        e[(1, c)] = -jb[(1, c)];
    }
    e[(0, N)] = 1.0;
    e[(1, N + 1)] = 1.0;
    for c in 0..NE {
        e[(2, c)] = e_sw[(0, c)];
        e[(3, c)] = e_sw[(1, c)];
    }
    // Ė q̇_e = Σ_i ∂_i E q̇_e q̇_i.
    let mut edot = DVector::<f64>::zeros(4);
    for i in 0..N {
        let djb = periodic_partial(|x| model.stance_base_jacobian(x), q, i) * dq * dq[i];
        let de_sw = periodic_partial(|x| model.swing_contact_jacobian(x), q, i) * dqe * dq[i];
        edot[0] -= djb.x;
        edot[1] -= djb.y;
        edot[2] += de_sw.x;
        edot[3] += de_sw.y;
    }

    let mut a = DMatrix::<f64>::zeros(NE + 4, NE + 4);
    let mut b = DVector::<f64>::zeros(NE + 4);
    for r in 0..NE {
        for c in 0..NE {
            a[(r, c)] = de[(r, c)];
        }
        for k in 0..4 {
            a[(r, NE + k)] = -e[(k, r)];
            a[(NE + k, r)] = e[(k, r)];
        }
        // Joint torques do no work on the base: Γ_e = (Γ, 0, 0).
        b[r] = if r < N { force[r] } else { 0.0 } - bias[r];
    }
    for k in 0..4 {
        b[NE + k] = -edot[k];
    }
    let sv = a.clone().singular_values();
    let x = a.lu().solve(&b).expect("regular extended system");
    (
        x.rows(0, NE).into_owned(),
        x.rows(NE, 4).into_owned(),
        sv.max() / sv.min(),
    )
}

/// Agreement required between the two formulations: 1e-10 relative, or κ·ε where the extended
/// system's condition number κ puts 1e-10 out of reach of any solve in f64. That happens only
/// near the point-footed walker's singular double support (both feet at one place, θ1 ≈ θ2),
/// which the model's `DOUBLE_SUPPORT_SINGULAR` still admits: over 50 000 of its random states κ
/// reached 3e14, the disagreement stayed below 0.04 κ ε, and 1e-10 was exceeded only where
/// κ > 1e8. Human6's κ stays below 5e5 and its disagreement below 5e-13 (100 000 states).
const EXTENDED_TOL: f64 = 1e-10;

/// Extended against reduced double support at random regular states, rolling (q̇ projected onto
/// the null space of the second foot's J), under joint torques Γ = B u. Errors are relative to
/// the magnitudes the solve cancels: q̈'s to the larger of q̈ and the single-support q̈ under the
/// same Γ, the forces' to the larger of the largest contact force and the weight. Returns the
/// worst relative errors of q̈, the second foot's and the stance foot's forces.
fn check_against_extended<M: Model<N, NE>, const N: usize, const NE: usize, const K: usize>(
    model: &M,
    input: &SMatrix<f64, N, K>,
    seed: u64,
) -> [f64; 3] {
    let mut rng = Lcg(seed);
    let (mut worst, mut checked) = ([0.0f64; 3], 0);
    let weight = model.total_mass() * model.gravity_field().norm();
    for k in 0..50 {
        let q = rng.vector::<N>(0.6);
        let v = rng.vector::<N>(2.0);
        let force = input * rng.vector::<K>(50.0);
        let j = model.swing_rolling_jacobian(&q);
        let jjt: SMatrix<f64, 2, 2> = j * j.transpose();
        let dq = v - j.transpose() * jjt.try_inverse().expect("J of full rank") * (j * v);
        let Some(ds) = model.double_support_dynamics(&q, &dq, &force) else {
            continue;
        };
        let (qdde, lambda, condition) = extended_double_support(model, &q, &dq, &force);
        let stance = model.ground_reaction(&q, &dq, &ds.qdd) - ds.second_foot_force;
        let free = model
            .forward_dynamics(&q, &dq, &force)
            .expect("D positive definite");
        let qdd_scale = ds.qdd.amax().max(free.amax());
        let force_scale = lambda.amax().max(weight);
        let rel = [
            (ds.qdd - qdde.rows(0, N)).amax() / qdd_scale,
            (ds.second_foot_force - lambda.rows(2, 2)).amax() / force_scale,
            (stance - lambda.rows(0, 2)).amax() / force_scale,
        ];
        let tol = EXTENDED_TOL.max(condition * f64::EPSILON);
        // Phrased as "within tolerance" so that a NaN fails too.
        assert!(
            rel.iter().all(|&r| r <= tol),
            "{} state {k}: relative errors (q̈, second foot, stance foot) {rel:?} > {tol:e} \
             (κ = {condition:e})\nq̈ {} vs {}\nsecond foot {} vs {}\nstance foot {} vs {}",
            M::NAME,
            ds.qdd,
            qdde.rows(0, N),
            ds.second_foot_force,
            lambda.rows(2, 2),
            stance,
            lambda.rows(0, 2)
        );
        for (w, r) in worst.iter_mut().zip(rel) {
            *w = w.max(r);
        }
        checked += 1;
    }
    assert!(checked > 40, "{}: {checked} regular states", M::NAME);
    worst
}

/// The reduced and the extended (floating-base, four contact rows) formulations give the same
/// q̈ and contact forces, the stance foot's being `ground_reaction` less the second foot's.
/// Run with `-- --nocapture` to see the worst relative errors.
#[test]
fn double_support_dynamics_match_the_extended_formulation() {
    let average = Human6::for_subject(Subject::Average);
    let slow = Human6::for_subject(Subject::Slow);
    let three = ThreeLink::default();
    for (name, worst) in [
        (
            "average",
            check_against_extended(&average, &average.input_matrix(), 11),
        ),
        (
            "slow",
            check_against_extended(&slow, &slow.input_matrix(), 12),
        ),
        (
            "threelink",
            check_against_extended(&three, &three.input_matrix(), 13),
        ),
    ] {
        eprintln!(
            "{name}: worst relative errors: q̈ {:.1e}, second foot {:.1e}, stance foot {:.1e}",
            worst[0], worst[1], worst[2]
        );
    }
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
