//! Plain statistics of a series: mean, sample SD, CV, lag-1 autocorrelation.

use crate::error::{MeasureError, check_finite, check_len};

/// Mean, sample SD and coefficient of variation of a series.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Number of values.
    pub n: usize,
    /// Mean m = Σx/n.
    pub mean: f64,
    /// Sample SD sqrt(Σ(x − m)²/(n − 1)): the unbiased-variance convention gait papers use.
    pub sd: f64,
    /// CV = 100·sd/|mean| \[%\]: variability relative to the size of the value, so that it does
    /// not depend on the unit. 0 when sd = 0; +∞ when mean = 0 and sd > 0.
    pub cv_percent: f64,
}

/// Mean of finite values, `Overflow` if the sum leaves `f64`.
pub(crate) fn mean(what: &'static str, x: &[f64]) -> Result<f64, MeasureError> {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    if m.is_finite() {
        Ok(m)
    } else {
        Err(MeasureError::Overflow { what })
    }
}

/// Σ(x − m)², two-pass (mean first) so that a large mean does not cancel the spread.
pub(crate) fn sum_sq_dev(what: &'static str, x: &[f64], m: f64) -> Result<f64, MeasureError> {
    let s: f64 = x.iter().map(|v| (v - m) * (v - m)).sum();
    if s.is_finite() {
        Ok(s)
    } else {
        Err(MeasureError::Overflow { what })
    }
}

/// Summary of `x` (n ≥ 2, all finite). `what` names the series in errors.
pub fn summary(what: &'static str, x: &[f64]) -> Result<Summary, MeasureError> {
    check_len(what, x, 2)?;
    check_finite(what, x)?;
    let m = mean(what, x)?;
    let sd = (sum_sq_dev(what, x, m)? / (x.len() - 1) as f64).sqrt();
    let cv_percent = if sd == 0.0 { 0.0 } else { 100.0 * sd / m.abs() };
    Ok(Summary {
        n: x.len(),
        mean: m,
        sd,
        cv_percent,
    })
}

/// Lag-1 autocorrelation r₁ = Σ_{i<n−1}(xᵢ − m)(xᵢ₊₁ − m) / Σ(xᵢ − m)² (n ≥ 3, all finite).
///
/// The usual estimator (the same denominator at every lag), so |r₁| ≤ 1. It tells whether a
/// long stride tends to be followed by a long one (r₁ > 0) or corrected by a short one (r₁ < 0).
/// A constant series has no defined correlation: `ZeroVariance`.
pub fn lag1_autocorrelation(what: &'static str, x: &[f64]) -> Result<f64, MeasureError> {
    check_len(what, x, 3)?;
    check_finite(what, x)?;
    let m = mean(what, x)?;
    let den = sum_sq_dev(what, x, m)?;
    if den == 0.0 {
        return Err(MeasureError::ZeroVariance { what });
    }
    let num: f64 = x.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum();
    if !num.is_finite() {
        return Err(MeasureError::Overflow { what });
    }
    Ok(num / den)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_of_one_to_four() {
        let s = summary("x", &[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(s.n, 4);
        assert_eq!(s.mean, 2.5);
        assert!((s.sd - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((s.cv_percent - 100.0 * (5.0f64 / 3.0).sqrt() / 2.5).abs() < 1e-12);
    }

    #[test]
    fn constant_series_has_zero_cv_and_no_autocorrelation() {
        let s = summary("x", &[3.0; 5]).unwrap();
        assert_eq!((s.sd, s.cv_percent), (0.0, 0.0));
        assert_eq!(
            lag1_autocorrelation("x", &[3.0; 5]),
            Err(MeasureError::ZeroVariance { what: "x" })
        );
    }

    #[test]
    fn lag1_of_alternating_series() {
        // ±1 alternating, n = 6: m = 0, Σx² = 6, Σ xᵢxᵢ₊₁ = −5, so r₁ = −5/6 exactly.
        let x = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
        assert!((lag1_autocorrelation("x", &x).unwrap() + 5.0 / 6.0).abs() < 1e-15);
        // Long alternating series: r₁ = −(n − 1)/n → −1.
        let y: Vec<f64> = (0..1000)
            .map(|i| if i % 2 == 0 { 2.0 } else { 1.0 })
            .collect();
        assert!((lag1_autocorrelation("y", &y).unwrap() + 0.999).abs() < 1e-12);
    }

    #[test]
    fn lag1_of_a_ramp() {
        // x = 0..4: m = 2, deviations −2..2, Σd² = 10, Σdᵢdᵢ₊₁ = (−2)(−1) + (−1)·0 + 0·1 + 1·2
        // = 4, so r₁ = 0.4.
        let r = lag1_autocorrelation("x", &[0.0, 1.0, 2.0, 3.0, 4.0]).unwrap();
        assert!((r - 0.4).abs() < 1e-15);
    }

    #[test]
    fn bad_input() {
        assert_eq!(
            summary("x", &[1.0]),
            Err(MeasureError::TooShort {
                what: "x",
                len: 1,
                min: 2
            })
        );
        assert_eq!(
            summary("x", &[1.0, f64::NAN]),
            Err(MeasureError::NonFinite {
                what: "x",
                index: 1
            })
        );
        assert_eq!(
            lag1_autocorrelation("x", &[1.0, 2.0]),
            Err(MeasureError::TooShort {
                what: "x",
                len: 2,
                min: 3
            })
        );
        assert_eq!(
            summary("x", &[f64::MAX, f64::MAX]),
            Err(MeasureError::Overflow { what: "x" })
        );
    }
}
