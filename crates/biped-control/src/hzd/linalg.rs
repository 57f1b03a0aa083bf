//! Small dense solves for const-generic sizes (nalgebra's fixed-size LU needs dimension bounds
//! that generic code cannot state), allocation-free.

use nalgebra::{SMatrix, SVector};

/// Solve `A X = B` by Gaussian elimination with partial pivoting. `None` if a pivot is below
/// `tolerance · max|A|` (numerically singular).
pub fn solve<const M: usize, const K: usize>(
    a: &SMatrix<f64, M, M>,
    b: &SMatrix<f64, M, K>,
    tolerance: f64,
) -> Option<SMatrix<f64, M, K>> {
    let mut a = *a;
    let mut x = *b;
    let scale = a.amax();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    for col in 0..M {
        let (mut pivot_row, mut best) = (col, a[(col, col)].abs());
        for r in col + 1..M {
            if a[(r, col)].abs() > best {
                best = a[(r, col)].abs();
                pivot_row = r;
            }
        }
        if best <= tolerance * scale {
            return None;
        }
        a.swap_rows(col, pivot_row);
        x.swap_rows(col, pivot_row);
        for r in col + 1..M {
            let f = a[(r, col)] / a[(col, col)];
            if f != 0.0 {
                for c in col..M {
                    a[(r, c)] -= f * a[(col, c)];
                }
                for c in 0..K {
                    x[(r, c)] -= f * x[(col, c)];
                }
            }
        }
    }
    for col in (0..M).rev() {
        for c in 0..K {
            let mut v = x[(col, c)];
            for j in col + 1..M {
                v -= a[(col, j)] * x[(j, c)];
            }
            x[(col, c)] = v / a[(col, col)];
        }
    }
    Some(x)
}

/// Solve `A x = b` for one right-hand side.
pub fn solve_vector<const M: usize>(
    a: &SMatrix<f64, M, M>,
    b: &SVector<f64, M>,
    tolerance: f64,
) -> Option<SVector<f64, M>> {
    solve::<M, 1>(a, b, tolerance)
}

/// Solve `A x = b` for one right-hand side, `A` given by rows, by Gaussian elimination with
/// partial pivoting on plain arrays (the closed loop's joint solve, docs/benchmarks.md). `None`
/// if a pivot is below `tolerance · max|A|`.
pub fn solve_rows<const M: usize>(
    mut a: [[f64; M]; M],
    mut b: [f64; M],
    tolerance: f64,
) -> Option<[f64; M]> {
    let mut scale = 0.0_f64;
    for x in a.iter().flatten() {
        if !x.is_finite() {
            return None;
        }
        scale = scale.max(x.abs());
    }
    if scale == 0.0 {
        return None;
    }
    for col in 0..M {
        let (mut pivot_row, mut best) = (col, a[col][col].abs());
        for (r, row) in a.iter().enumerate().skip(col + 1) {
            if row[col].abs() > best {
                best = row[col].abs();
                pivot_row = r;
            }
        }
        if !(best > tolerance * scale) {
            return None;
        }
        a.swap(col, pivot_row);
        b.swap(col, pivot_row);
        let inv = 1.0 / a[col][col];
        for r in col + 1..M {
            let f = a[r][col] * inv;
            for c in col + 1..M {
                a[r][c] -= f * a[col][c];
            }
            b[r] -= f * b[col];
        }
    }
    for col in (0..M).rev() {
        let mut v = b[col];
        for j in col + 1..M {
            v -= a[col][j] * b[j];
        }
        b[col] = v / a[col][col];
    }
    Some(b)
}

/// 2-norm condition number of a small matrix (singular values by faer; off the hot path).
pub fn condition_number<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>) -> f64 {
    let m = faer::Mat::<f64>::from_fn(R, C, |i, j| a[(i, j)]);
    match m.singular_values() {
        Ok(sv) => {
            let max = sv.iter().copied().fold(0.0_f64, f64::max);
            let min = sv.iter().copied().fold(f64::INFINITY, f64::min);
            if min > 0.0 { max / min } else { f64::INFINITY }
        }
        Err(_) => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_detects_singularity() {
        let a = SMatrix::<f64, 3, 3>::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let x = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        let b = a * x;
        let got = solve_vector(&a, &b, 1e-14).unwrap();
        assert!((got - x).amax() < 1e-14);
        let singular = SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 4.0);
        assert!(solve_vector(&singular, &SVector::<f64, 2>::new(1.0, 1.0), 1e-12).is_none());
        let rows = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        let got = solve_rows(rows, [b[0], b[1], b[2]], 1e-14).unwrap();
        assert!((SVector::<f64, 3>::from(got) - x).amax() < 1e-14);
        assert!(solve_rows([[1.0, 2.0], [2.0, 4.0]], [1.0, 1.0], 1e-12).is_none());
        assert!(solve_rows([[f64::NAN, 0.0], [0.0, 1.0]], [1.0, 1.0], 1e-12).is_none());
        let c = condition_number(&SMatrix::<f64, 2, 2>::new(1.0, 0.0, 0.0, 1e-3));
        assert!((c - 1e3).abs() < 1e-9);
    }
}
