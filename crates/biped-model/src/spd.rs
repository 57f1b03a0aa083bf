//! Cholesky factorisation of small fixed-size symmetric positive-definite matrices (the mass
//! matrix), with plain loops over compile-time sizes so the compiler unrolls them. The
//! closed-loop right-hand side factors D and solves with six right-hand sides at every
//! evaluation; nalgebra's generic factor and matrix solve cost about a quarter of a walk.
//! Also behind [`crate::Model::forward_dynamics`].

use nalgebra::{SMatrix, SVector};

/// D = L Lᵀ with L lower triangular; the reciprocals of L's diagonal are kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpdFactor<const N: usize> {
    /// L row by row (entries above the diagonal are zero).
    l: [[f64; N]; N],
    /// 1 / L_ii.
    inv_diag: [f64; N],
}

impl<const N: usize> SpdFactor<N> {
    /// Factor `a` (only its lower triangle is read); `None` unless every pivot is positive
    /// and finite.
    pub fn new(a: &SMatrix<f64, N, N>) -> Option<Self> {
        let mut l = [[0.0; N]; N];
        let mut inv_diag = [0.0; N];
        for j in 0..N {
            let mut d = a[(j, j)];
            for k in 0..j {
                d -= l[j][k] * l[j][k];
            }
            if !(d > 0.0 && d.is_finite()) {
                return None;
            }
            let ljj = d.sqrt();
            l[j][j] = ljj;
            inv_diag[j] = 1.0 / ljj;
            for i in j + 1..N {
                let mut s = a[(i, j)];
                for k in 0..j {
                    s -= l[i][k] * l[j][k];
                }
                l[i][j] = s * inv_diag[j];
            }
        }
        Some(SpdFactor { l, inv_diag })
    }

    /// x with D x = b.
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut y = [0.0; N];
        for i in 0..N {
            let mut s = b[i];
            for k in 0..i {
                s -= self.l[i][k] * y[k];
            }
            y[i] = s * self.inv_diag[i];
        }
        for i in (0..N).rev() {
            let mut s = y[i];
            for k in i + 1..N {
                s -= self.l[k][i] * y[k];
            }
            y[i] = s * self.inv_diag[i];
        }
        SVector::<f64, N>::from(y)
    }

    /// X with D X = B, column by column.
    pub fn solve_matrix<const M: usize>(&self, b: &SMatrix<f64, N, M>) -> SMatrix<f64, N, M> {
        let mut x = SMatrix::<f64, N, M>::zeros();
        for c in 0..M {
            x.set_column(c, &self.solve(&b.column(c).into_owned()));
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 128, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]
        #[test]
        fn agrees_with_nalgebra_and_solves(
            entries in proptest::collection::vec(-1.0f64..1.0, 36),
            rhs in proptest::collection::vec(-10.0f64..10.0, 6),
        ) {
            let g = SMatrix::<f64, 6, 6>::from_column_slice(&entries);
            let a = g * g.transpose() + SMatrix::<f64, 6, 6>::identity() * 0.1;
            let b = SVector::<f64, 6>::from_column_slice(&rhs);
            let f = SpdFactor::new(&a).unwrap();
            let x = f.solve(&b);
            prop_assert!((a * x - b).amax() < 1e-9 * (1.0 + b.amax()));
            let reference = a.cholesky().unwrap().solve(&b);
            prop_assert!((x - reference).amax() < 1e-9 * (1.0 + reference.amax()));
            let bm = SMatrix::<f64, 6, 2>::from_columns(&[b, b * 2.0]);
            let xm = f.solve_matrix(&bm);
            prop_assert!((a * xm - bm).amax() < 1e-8 * (1.0 + b.amax()));
        }
    }

    #[test]
    fn rejects_matrices_that_are_not_positive_definite() {
        let mut a = SMatrix::<f64, 3, 3>::identity();
        a[(2, 2)] = -1.0;
        assert!(SpdFactor::new(&a).is_none());
        a[(2, 2)] = f64::NAN;
        assert!(SpdFactor::new(&a).is_none());
        a[(2, 2)] = 0.0;
        assert!(SpdFactor::new(&a).is_none());
    }
}
