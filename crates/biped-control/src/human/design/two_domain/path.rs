//! The double support's kinematic path q(σ) and the Bézier fits of the design.

use crate::human::two_domain::{DS_JOINTS, DsMotion};
use crate::hzd::bezier::{Bezier, bernstein_basis};
use crate::hzd::linalg;
use biped_model::Model;
use nalgebra::{DMatrix, SMatrix, SVector, Vector2};

/// One point of the double support's path: q(σ) and q′ (q̈ comes from the controller).
#[derive(Clone, Copy, Debug)]
pub(super) struct PathPoint {
    pub(super) q: SVector<f64, 6>,
    pub(super) dq: SVector<f64, 6>,
}

/// The double support's path at σ: joint curves, hip progression and the trailing foot's
/// rolling (ρ(q) = ρ₀) by Newton from `guess`, then q′ from the same Jacobian.
pub(super) fn path_point<M: Model<6, 8>>(
    model: &M,
    motion: &DsMotion,
    rho0: &Vector2<f64>,
    sigma: f64,
    guess: &SVector<f64, 6>,
) -> Option<PathPoint> {
    let (h, dh, _) = motion.curves.eval_polynomial(sigma);
    let span = motion.theta_end - motion.theta_start;
    let theta = motion.theta_start + sigma * span;
    let jacobian = |q: &SVector<f64, 6>| {
        let jh = model.hip_jacobian(q);
        let jr = model.swing_rolling_jacobian(q);
        let mut a = SMatrix::<f64, 6, 6>::zeros();
        for (i, &k) in DS_JOINTS.iter().enumerate() {
            a[(i, k)] = 1.0;
        }
        for c in 0..6 {
            a[(3, c)] = jh[(0, c)];
            a[(4, c)] = jr[(0, c)];
            a[(5, c)] = jr[(1, c)];
        }
        a
    };
    let mut q = *guess;
    let mut converged = false;
    for _ in 0..30 {
        let rho = model.swing_rolling_constraint(&q);
        let r = SVector::<f64, 6>::from_fn(|i, _| match i {
            0..3 => q[DS_JOINTS[i]] - h[i],
            3 => model.hip(&q).x - theta,
            4 => rho.x - rho0.x,
            _ => rho.y - rho0.y,
        });
        if r.amax() < 1e-12 {
            converged = true;
            break;
        }
        q -= linalg::solve_vector(&jacobian(&q), &r, 1e-12)?;
        if !q.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    if !converged {
        return None;
    }
    let a = jacobian(&q);
    let rhs1 = SVector::<f64, 6>::from_fn(|i, _| match i {
        0..3 => dh[i],
        3 => span,
        _ => 0.0,
    });
    let dq = linalg::solve_vector(&a, &rhs1, 1e-12)?;
    Some(PathPoint { q, dq })
}

/// Linear least-squares Bézier fit of `values(p)` over p ∈ \[p0, p1\] (s linear in p).
pub(super) fn fit_curve<const M: usize, const K: usize>(
    p0: f64,
    p1: f64,
    values: &dyn Fn(f64) -> SVector<f64, M>,
) -> Bezier<M, K> {
    let m = 31;
    let mut basis = DMatrix::<f64>::zeros(m, K);
    let mut data = DMatrix::<f64>::zeros(m, M);
    for i in 0..m {
        let s = i as f64 / (m - 1) as f64;
        for (k, b) in bernstein_basis::<K>(s).iter().enumerate() {
            basis[(i, k)] = *b;
        }
        let v = values(p0 + s * (p1 - p0));
        for j in 0..M {
            data[(i, j)] = v[j];
        }
    }
    let c = (basis.transpose() * &basis)
        .lu()
        .solve(&(basis.transpose() * data))
        .expect("Bernstein basis is well conditioned");
    Bezier::from_matrix(&SMatrix::<f64, M, K>::from_fn(|j, k| c[(k, j)]))
}
