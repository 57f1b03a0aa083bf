//! Tests of the Bézier curves of paper eq. 8 (docs/variability.md).
//!
//! Independent checks: central finite differences for the derivatives, the direct Bernstein
//! sum with binomial coefficients (not de Casteljau) for the values, degree elevation and
//! curves with known closed forms.

use biped_control::hzd::bezier::{Bezier, Bezier5, bernstein_basis};
use nalgebra::{SMatrix, SVector, Vector1, Vector3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// Seeded, no regression files: the same cases on every run.
fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 200,
        rng_seed: RngSeed::Fixed(0xB1E2_2016),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn curve<const K: usize>(c: &[f64]) -> Bezier<3, K> {
    assert_eq!(c.len(), 3 * K);
    Bezier::from_coefficients(std::array::from_fn(|k| {
        Vector3::new(c[3 * k], c[3 * k + 1], c[3 * k + 2])
    }))
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// Σ α_k C(n,k) s^k (1−s)^(n−k), written out: independent of de Casteljau.
fn direct<const M: usize, const K: usize>(b: &Bezier<M, K>, s: f64) -> SVector<f64, M> {
    let n = K - 1;
    b.coefficients()
        .iter()
        .enumerate()
        .map(|(k, a)| a * (binomial(n, k) * s.powi(k as i32) * (1.0 - s).powi((n - k) as i32)))
        .sum()
}

fn max_abs<const M: usize>(v: &SVector<f64, M>) -> f64 {
    v.amax()
}

/// Central differences: of the value for b′, of the (already checked) b′ for b″.
fn check_derivatives<const K: usize>(c: &[f64], s: f64) -> Result<(), TestCaseError> {
    let b = curve::<K>(c);
    let h = 1e-5;
    let (_, d, dd) = b.eval(s);
    let (vp, dp, _) = b.eval(s + h);
    let (vm, dm, _) = b.eval(s - h);
    let fd1 = (vp - vm) / (2.0 * h);
    let fd2 = (dp - dm) / (2.0 * h);
    prop_assert!(
        max_abs(&(d - fd1)) < 2e-6,
        "order {}: b' {d} vs FD {fd1}",
        K - 1
    );
    prop_assert!(
        max_abs(&(dd - fd2)) < 2e-5,
        "order {}: b'' {dd} vs FD {fd2}",
        K - 1
    );
    Ok(())
}

fn check_end_points<const K: usize>(c: &[f64]) -> Result<(), TestCaseError> {
    let b = curve::<K>(c);
    let a = b.coefficients();
    let n = (K - 1) as f64;
    let (v0, d0, dd0) = b.eval(0.0);
    let (v1, d1, dd1) = b.eval(1.0);
    let tol = 1e-12;
    prop_assert!(max_abs(&(v0 - a[0])) < tol);
    prop_assert!(max_abs(&(v1 - a[K - 1])) < tol);
    prop_assert!(max_abs(&(d0 - (a[1] - a[0]) * n)) < tol);
    prop_assert!(max_abs(&(d1 - (a[K - 1] - a[K - 2]) * n)) < tol);
    let s2 = n * (n - 1.0);
    prop_assert!(max_abs(&(dd0 - (a[2] - a[1] * 2.0 + a[0]) * s2)) < 1e-11);
    prop_assert!(max_abs(&(dd1 - (a[K - 1] - a[K - 2] * 2.0 + a[K - 3]) * s2)) < 1e-11);
    prop_assert_eq!(b.start(), (v0, d0));
    prop_assert_eq!(b.end(), (v1, d1));
    Ok(())
}

/// C¹ at both ends and linear beyond them.
fn check_extension<const K: usize>(c: &[f64], h: f64) -> Result<(), TestCaseError> {
    let b = curve::<K>(c);
    let tol = 1e-12;
    for (edge, dir) in [(1.0, 1.0), (0.0, -1.0)] {
        let (v_edge, d_edge, _) = b.eval(edge);
        let s = edge + dir * h;
        let (v, d, dd) = b.eval(s);
        // Second derivative is zero and the slope is that of the polynomial at the edge.
        prop_assert_eq!(dd, SVector::<f64, 3>::zeros());
        prop_assert!(max_abs(&(d - d_edge)) < tol, "slope jump at s = {edge}");
        // The line through (s, v) with slope d passes through the polynomial's end value.
        prop_assert!(
            max_abs(&(v - d * (s - edge) - v_edge)) < tol * (1.0 + h),
            "value jump at s = {edge}"
        );
        // Just inside, the polynomial's slope approaches the same value (left/right limits).
        let (_, d_in, _) = b.eval(edge - dir * 1e-9);
        prop_assert!(max_abs(&(d_in - d)) < 1e-5);
        // Linear beyond the edge: the value at 1.5 h is the mean of those at h and 2 h.
        let (v_far, _, _) = b.eval(edge + dir * 2.0 * h);
        let (v_mid, _, _) = b.eval(edge + dir * 1.5 * h);
        prop_assert!(max_abs(&(v_mid - (v + v_far) / 2.0)) < 1e-12 * (1.0 + max_abs(&v_far)));
    }
    Ok(())
}

fn check_basis<const K: usize>(c: &[f64], s: f64) -> Result<(), TestCaseError> {
    let b = curve::<K>(c);
    let basis = bernstein_basis::<K>(s);
    let sum: f64 = basis.iter().sum();
    prop_assert!((sum - 1.0).abs() < 1e-14, "Σ basis = {sum}");
    if (0.0..=1.0).contains(&s) {
        prop_assert!(basis.iter().all(|&x| x >= 0.0));
    }
    let n = K - 1;
    for (k, &x) in basis.iter().enumerate() {
        let exact = binomial(n, k) * s.powi(k as i32) * (1.0 - s).powi((n - k) as i32);
        prop_assert!(
            (x - exact).abs() < 1e-13,
            "B_{k}^{n}({s}) = {x}, expected {exact}"
        );
    }
    let from_basis: SVector<f64, 3> = b.coefficients().iter().zip(basis).map(|(a, w)| a * w).sum();
    prop_assert!(max_abs(&(from_basis - b.eval_polynomial(s).0)) < 1e-13);
    Ok(())
}

fn check_direct<const K: usize>(c: &[f64], s: f64) -> Result<(), TestCaseError> {
    let b = curve::<K>(c);
    let v = b.eval(s).0;
    let w = direct(&b, s);
    prop_assert!(max_abs(&(v - w)) < 1e-13, "de Casteljau {v} vs direct {w}");
    Ok(())
}

/// Degree elevation: β_k = k/(n+1) α_{k−1} + (1 − k/(n+1)) α_k is the same curve.
fn check_elevation<const K: usize, const K1: usize>(
    c: &[f64],
    s: f64,
) -> Result<(), TestCaseError> {
    assert_eq!(K1, K + 1);
    let b = curve::<K>(c);
    let a = b.coefficients();
    let n1 = K as f64;
    let e = Bezier::<3, K1>::from_coefficients(std::array::from_fn(|k| {
        let w = k as f64 / n1;
        let prev = if k == 0 { Vector3::zeros() } else { a[k - 1] };
        let cur = if k == K { Vector3::zeros() } else { a[k] };
        prev * w + cur * (1.0 - w)
    }));
    for sv in [s, -s - 0.1, 1.0 + s] {
        let (v, d, dd) = b.eval(sv);
        let (ve, de, dde) = e.eval(sv);
        prop_assert!(max_abs(&(v - ve)) < 1e-12);
        prop_assert!(max_abs(&(d - de)) < 1e-11);
        prop_assert!(max_abs(&(dd - dde)) < 1e-10);
    }
    Ok(())
}

const COEF: std::ops::Range<f64> = -2.0..2.0;

proptest! {
    #![proptest_config(config())]

    #[test]
    fn derivatives_match_finite_differences(
        c3 in prop::collection::vec(COEF, 12),
        c5 in prop::collection::vec(COEF, 18),
        c7 in prop::collection::vec(COEF, 24),
        s in 0.001f64..0.999,
    ) {
        check_derivatives::<4>(&c3, s)?;
        check_derivatives::<6>(&c5, s)?;
        check_derivatives::<8>(&c7, s)?;
    }

    #[test]
    fn end_point_identities(
        c3 in prop::collection::vec(COEF, 12),
        c5 in prop::collection::vec(COEF, 18),
        c7 in prop::collection::vec(COEF, 24),
    ) {
        check_end_points::<4>(&c3)?;
        check_end_points::<6>(&c5)?;
        check_end_points::<8>(&c7)?;
    }

    #[test]
    fn extension_is_c1_and_linear(
        c3 in prop::collection::vec(COEF, 12),
        c5 in prop::collection::vec(COEF, 18),
        c7 in prop::collection::vec(COEF, 24),
        h in 1e-6f64..3.0,
    ) {
        check_extension::<4>(&c3, h)?;
        check_extension::<6>(&c5, h)?;
        check_extension::<8>(&c7, h)?;
    }

    #[test]
    fn extension_derivatives_match_finite_differences(
        c5 in prop::collection::vec(COEF, 18),
        s in 1.001f64..4.0,
    ) {
        let b = curve::<6>(&c5);
        for sv in [s, 1.0 - s] {
            let h = 1e-4;
            let (_, d, dd) = b.eval(sv);
            let fd = (b.eval(sv + h).0 - b.eval(sv - h).0) / (2.0 * h);
            prop_assert!(max_abs(&(d - fd)) < 1e-9);
            prop_assert_eq!(dd, Vector3::zeros());
        }
    }

    #[test]
    fn bernstein_basis_partition_and_reproduction(
        c3 in prop::collection::vec(COEF, 12),
        c5 in prop::collection::vec(COEF, 18),
        c7 in prop::collection::vec(COEF, 24),
        s in -0.2f64..1.2,
    ) {
        check_basis::<4>(&c3, s)?;
        check_basis::<6>(&c5, s)?;
        check_basis::<8>(&c7, s)?;
    }

    #[test]
    fn de_casteljau_matches_direct_sum(
        c3 in prop::collection::vec(COEF, 12),
        c5 in prop::collection::vec(COEF, 18),
        c7 in prop::collection::vec(COEF, 24),
        s in 0.0f64..=1.0,
    ) {
        check_direct::<4>(&c3, s)?;
        check_direct::<6>(&c5, s)?;
        check_direct::<8>(&c7, s)?;
    }

    #[test]
    fn degree_elevation_gives_the_same_curve(
        c3 in prop::collection::vec(COEF, 12),
        c5 in prop::collection::vec(COEF, 18),
        s in 0.0f64..=1.0,
    ) {
        check_elevation::<4, 5>(&c3, s)?;
        check_elevation::<6, 7>(&c5, s)?;
    }
}

/// α_k = k/n on a line: b(s) = s, b′ = 1, b″ = 0 inside; and b(s) = s beyond (slope 1).
fn check_line<const K: usize>() {
    let n = (K - 1) as f64;
    let b = Bezier::<1, K>::from_coefficients(std::array::from_fn(|k| Vector1::new(k as f64 / n)));
    assert_eq!(b.order(), K - 1);
    for i in -20..=30 {
        let s = i as f64 / 10.0;
        let (v, d, dd) = b.eval(s);
        assert!((v[0] - s).abs() < 1e-14, "order {n}: b({s}) = {}", v[0]);
        assert!((d[0] - 1.0).abs() < 1e-13, "order {n}: b'({s}) = {}", d[0]);
        assert!(dd[0].abs() < 1e-12, "order {n}: b''({s}) = {}", dd[0]);
    }
}

#[test]
fn coefficients_on_a_line_give_identity() {
    check_line::<2>();
    check_line::<4>();
    check_line::<6>();
    check_line::<8>();
}

#[test]
fn known_monomials() {
    // α = (0, 0, 1): s², 2s, 2.  α = (0, 0, 0, 1): s³, 3s², 6s.
    let sq = Bezier::<1, 3>::from_coefficients([0.0, 0.0, 1.0].map(Vector1::new));
    let cube = Bezier::<1, 4>::from_coefficients([0.0, 0.0, 0.0, 1.0].map(Vector1::new));
    for i in 0..=10 {
        let s = i as f64 / 10.0;
        let (v, d, dd) = sq.eval(s);
        assert!((v[0] - s * s).abs() < 1e-15 && (d[0] - 2.0 * s).abs() < 1e-14);
        assert!((dd[0] - 2.0).abs() < 1e-14);
        let (v, d, dd) = cube.eval(s);
        assert!((v[0] - s.powi(3)).abs() < 1e-15 && (d[0] - 3.0 * s * s).abs() < 1e-14);
        assert!((dd[0] - 6.0 * s).abs() < 1e-13);
    }
    // Beyond the end: tangent line of s² at 1 is 1 + 2(s − 1); at 0 it is 0.
    assert!((sq.eval(1.5).0[0] - 2.0).abs() < 1e-15);
    assert_eq!(sq.eval(-0.7).0[0], 0.0);
    assert!((sq.eval_polynomial(1.5).0[0] - 2.25).abs() < 1e-14);
}

#[test]
fn low_orders() {
    let c = Bezier::<2, 1>::from_coefficients([SVector::from([3.0, -1.0])]);
    assert_eq!(c.order(), 0);
    for s in [-1.0, 0.0, 0.3, 1.0, 2.0] {
        assert_eq!(
            c.eval(s),
            (
                SVector::from([3.0, -1.0]),
                SVector::zeros(),
                SVector::zeros()
            )
        );
    }
    assert_eq!(bernstein_basis::<1>(0.4), [1.0]);
    let l = Bezier::<1, 2>::from_coefficients([Vector1::new(1.0), Vector1::new(4.0)]);
    let (v, d, dd) = l.eval(0.5);
    assert_eq!((v[0], d[0], dd[0]), (2.5, 3.0, 0.0));
}

#[test]
fn matrix_round_trip_and_columns() {
    let alpha = SMatrix::<f64, 5, 6>::from_fn(|i, k| (i * 10 + k) as f64);
    let b = Bezier5::<5>::from_matrix(&alpha);
    assert_eq!(b.order(), 5);
    assert_eq!(b.to_matrix(), alpha);
    for k in 0..6 {
        assert_eq!(b.coefficients()[k], alpha.column(k).into_owned());
    }
    let mut m = b;
    m.coefficients_mut()[0] = SVector::zeros();
    assert_eq!(m.eval(0.0).0, SVector::<f64, 5>::zeros());
    assert_ne!(m, b);
}

#[test]
fn nan_propagates() {
    let b = Bezier5::<1>::from_coefficients([0.0, 0.1, 0.4, 0.2, 0.9, 1.0].map(Vector1::new));
    let (v, d, dd) = b.eval(f64::NAN);
    assert!(v[0].is_nan() && d[0].is_nan() && dd[0].is_nan());
}

#[test]
fn exact_end_values_without_rounding() {
    // (1 − s) a + s b is exact at s = 1: the end value is the last coefficient bit for bit.
    let c = [0.1, 0.7, -0.3, 0.123456789, 1.0 / 3.0, std::f64::consts::PI].map(Vector1::new);
    let b = Bezier5::<1>::from_coefficients(c);
    assert_eq!(b.eval(1.0).0, c[5]);
    assert_eq!(b.eval(0.0).0, c[0]);
}
