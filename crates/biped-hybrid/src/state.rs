//! The state of a walker as the integrator sees it: x = (q, q̇) ∈ ℝ²ᴺ.

use nalgebra::SVector;

/// Split x = (q, q̇).
pub fn split<const N: usize, const D: usize>(
    x: &SVector<f64, D>,
) -> (SVector<f64, N>, SVector<f64, N>) {
    const { assert!(D == 2 * N, "the state is (q, q̇)") };
    (
        SVector::<f64, N>::from_fn(|i, _| x[i]),
        SVector::<f64, N>::from_fn(|i, _| x[N + i]),
    )
}

/// Join (q, q̇) into x.
pub fn join<const N: usize, const D: usize>(
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
) -> SVector<f64, D> {
    const { assert!(D == 2 * N, "the state is (q, q̇)") };
    SVector::<f64, D>::from_fn(|i, _| if i < N { q[i] } else { dq[i - N] })
}
