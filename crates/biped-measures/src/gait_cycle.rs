//! Stride-to-stride variability of a joint angle over the gait cycle (the biomechanics
//! convention: each stride resampled to 0, 1, …, 100 % of the cycle from heel strike, then the
//! SD across strides at each percent).

use crate::error::{MeasureError, check_finite, check_len};

/// Points per normalised cycle: 0, 1, …, 100 % of the gait cycle from heel strike.
pub const CYCLE_SAMPLES: usize = 101;

/// Checks that `t` increases strictly.
pub(crate) fn check_ascending(what: &'static str, t: &[f64]) -> Result<(), MeasureError> {
    match t.windows(2).position(|w| !(w[1] > w[0])) {
        Some(i) => Err(MeasureError::NotAscending { what, index: i + 1 }),
        None => Ok(()),
    }
}

/// Linear interpolation of the samples (`t` strictly ascending, ≥ 2 samples, all finite) at
/// `out.len()` equally spaced times from `t0` to `t1` inclusive (t0 < t1). Times outside
/// `t` take the first or the last sample (clamped, not extrapolated).
pub fn resample(
    t: &[f64],
    y: &[f64],
    t0: f64,
    t1: f64,
    out: &mut [f64],
) -> Result<(), MeasureError> {
    if y.len() != t.len() {
        return Err(MeasureError::LengthMismatch {
            what: "y",
            expected: t.len(),
            found: y.len(),
        });
    }
    check_len("t", t, 2)?;
    check_finite("t", t)?;
    check_finite("y", y)?;
    check_ascending("t", t)?;
    if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
        return Err(MeasureError::BadInterval {
            what: "resample t0..t1",
            start: t0,
            end: t1,
        });
    }
    if out.is_empty() {
        return Err(MeasureError::Empty { what: "out" });
    }
    let last = out.len().saturating_sub(1).max(1) as f64;
    let mut j = 0; // t[j] ≤ τ < t[j + 1] once τ is inside; times only increase.
    let end = t.len() - 1;
    for (k, o) in out.iter_mut().enumerate() {
        let tau = if k as f64 == last {
            t1
        } else {
            t0 + (t1 - t0) * (k as f64 / last)
        };
        *o = if tau <= t[0] {
            y[0]
        } else if tau >= t[end] {
            y[end]
        } else {
            while t[j + 1] <= tau {
                j += 1;
            }
            let w = (tau - t[j]) / (t[j + 1] - t[j]);
            y[j] + w * (y[j + 1] - y[j])
        };
    }
    Ok(())
}

/// Mean and SD across strides at each percent of the cycle.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CycleVariability {
    /// Number of strides.
    pub strides: usize,
    /// Mean curve (101 points).
    pub mean: Vec<f64>,
    /// Sample SD across strides at each point (divide by strides − 1).
    pub sd: Vec<f64>,
    /// Mean of `sd` over the 101 points: one number for the stride-to-stride variability.
    pub mean_sd: f64,
    /// Largest `sd`.
    pub max_sd: f64,
    /// Where the largest `sd` is \[% of cycle\] (the first such point on ties).
    pub max_sd_at_percent: f64,
}

/// Stride-to-stride variability of normalised strides (≥ 2 strides, all finite). A non-finite
/// value is reported at flat index stride·101 + point.
pub fn cycle_variability(
    strides: &[[f64; CYCLE_SAMPLES]],
) -> Result<CycleVariability, MeasureError> {
    const WHAT: &str = "strides";
    if strides.len() < 2 {
        return Err(MeasureError::TooShort {
            what: WHAT,
            len: strides.len(),
            min: 2,
        });
    }
    check_finite(WHAT, strides.as_flattened())?;
    let k = strides.len() as f64;
    let mut mean = vec![0.0; CYCLE_SAMPLES];
    let mut sd = vec![0.0; CYCLE_SAMPLES];
    for p in 0..CYCLE_SAMPLES {
        let m = strides.iter().map(|s| s[p]).sum::<f64>() / k;
        let ss: f64 = strides.iter().map(|s| (s[p] - m) * (s[p] - m)).sum();
        mean[p] = m;
        sd[p] = (ss / (k - 1.0)).sqrt();
    }
    if mean.iter().chain(&sd).any(|v| !v.is_finite()) {
        return Err(MeasureError::Overflow { what: WHAT });
    }
    let (imax, max_sd) =
        sd.iter().copied().enumerate().fold(
            (0, sd[0]),
            |best, (i, v)| if v > best.1 { (i, v) } else { best },
        );
    Ok(CycleVariability {
        strides: strides.len(),
        mean_sd: sd.iter().sum::<f64>() / CYCLE_SAMPLES as f64,
        max_sd,
        max_sd_at_percent: percent_of(imax),
        mean,
        sd,
    })
}

/// The percent of the cycle at point `i` of a normalised curve.
pub(crate) fn percent_of(i: usize) -> f64 {
    100.0 * i as f64 / (CYCLE_SAMPLES - 1) as f64
}

/// RMS difference sqrt(mean (aᵢ − bᵢ)²) of two curves of equal, non-zero length (all finite),
/// e.g. a model's mean joint angle against a reference. Scaled by the largest difference
/// first, so that it does not overflow for large finite values.
pub fn rms_difference(a: &[f64], b: &[f64]) -> Result<f64, MeasureError> {
    if a.is_empty() {
        return Err(MeasureError::Empty { what: "a" });
    }
    if b.len() != a.len() {
        return Err(MeasureError::LengthMismatch {
            what: "b",
            expected: a.len(),
            found: b.len(),
        });
    }
    check_finite("a", a)?;
    check_finite("b", b)?;
    let d = |(x, y): (&f64, &f64)| (x - y).abs();
    let scale = a.iter().zip(b).map(d).fold(0.0, f64::max);
    if scale == 0.0 {
        return Ok(0.0);
    }
    if !scale.is_finite() {
        return Err(MeasureError::Overflow { what: "a − b" });
    }
    let ms = a.iter().zip(b).map(|p| (d(p) / scale).powi(2)).sum::<f64>() / a.len() as f64;
    Ok(scale * ms.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resample_at_known_points() {
        let t = [0.0, 1.0, 3.0];
        let y = [0.0, 10.0, 30.0 - 10.0]; // slope 10 on [0, 1], 5 on [1, 3]
        let mut out = [0.0; 5];
        resample(&t, &y, -1.0, 3.0, &mut out).unwrap();
        // τ = −1 (clamped), 0, 1, 2, 3.
        assert_eq!(out, [0.0, 0.0, 10.0, 15.0, 20.0]);
        let mut out = [0.0; 3];
        resample(&t, &y, 0.5, 4.5, &mut out).unwrap();
        assert_eq!(out, [5.0, 17.5, 20.0]);
        let mut one = [0.0];
        resample(&t, &y, 2.0, 3.0, &mut one).unwrap();
        assert_eq!(one, [15.0]);
    }

    #[test]
    fn resample_errors() {
        let mut out = [0.0; 4];
        assert_eq!(
            resample(&[0.0, 1.0, 1.0], &[0.0; 3], 0.0, 1.0, &mut out),
            Err(MeasureError::NotAscending {
                what: "t",
                index: 2
            })
        );
        assert_eq!(
            resample(&[0.0, 1.0], &[0.0; 3], 0.0, 1.0, &mut out),
            Err(MeasureError::LengthMismatch {
                what: "y",
                expected: 2,
                found: 3
            })
        );
        assert!(matches!(
            resample(&[0.0, 1.0], &[0.0; 2], 1.0, 1.0, &mut out),
            Err(MeasureError::BadInterval { .. })
        ));
        assert_eq!(
            resample(&[0.0, 1.0], &[0.0, f64::NAN], 0.0, 1.0, &mut out),
            Err(MeasureError::NonFinite {
                what: "y",
                index: 1
            })
        );
        assert_eq!(
            resample(&[0.0, 1.0], &[0.0; 2], 0.0, 1.0, &mut []),
            Err(MeasureError::Empty { what: "out" })
        );
    }

    #[test]
    fn variability_of_three_strides() {
        // Strides c, c + 1, c + 2 except at 50 %, where they are 0, 0, 6.
        let mut s = [[0.0; CYCLE_SAMPLES]; 3];
        for (k, stride) in s.iter_mut().enumerate() {
            for (p, v) in stride.iter_mut().enumerate() {
                *v = p as f64 * 0.1 + k as f64;
            }
        }
        (s[0][50], s[1][50], s[2][50]) = (0.0, 0.0, 6.0);
        let v = cycle_variability(&s).unwrap();
        assert_eq!(v.strides, 3);
        assert!((v.mean[10] - 2.0).abs() < 1e-12);
        assert!((v.sd[10] - 1.0).abs() < 1e-12);
        // At 50 %: mean 2, deviations −2, −2, 4 → variance 24/2 = 12.
        assert!((v.mean[50] - 2.0).abs() < 1e-12);
        assert!((v.sd[50] - 12f64.sqrt()).abs() < 1e-12);
        assert!((v.mean_sd - (100.0 + 12f64.sqrt()) / 101.0).abs() < 1e-12);
        assert_eq!((v.max_sd, v.max_sd_at_percent), (v.sd[50], 50.0));
        assert_eq!(
            cycle_variability(&s[..1]),
            Err(MeasureError::TooShort {
                what: "strides",
                len: 1,
                min: 2
            })
        );
        s[2][7] = f64::INFINITY;
        assert_eq!(
            cycle_variability(&s),
            Err(MeasureError::NonFinite {
                what: "strides",
                index: 2 * CYCLE_SAMPLES + 7
            })
        );
    }

    #[test]
    fn rms() {
        assert!(
            (rms_difference(&[1.0, 2.0, 3.0, 4.0], &[1.0, 0.0, 3.0, 6.0]).unwrap() - 2f64.sqrt())
                .abs()
                < 1e-15
        );
        assert_eq!(rms_difference(&[2.0; 3], &[2.0; 3]), Ok(0.0));
        let big = rms_difference(&[1e300, -1e300], &[-1e300, 1e300]).unwrap();
        assert!((big / 2e300 - 1.0).abs() < 1e-15);
        assert_eq!(
            rms_difference(&[], &[]),
            Err(MeasureError::Empty { what: "a" })
        );
        assert!(matches!(
            rms_difference(&[1.0], &[1.0, 2.0]),
            Err(MeasureError::LengthMismatch { .. })
        ));
        assert_eq!(
            rms_difference(&[f64::MAX], &[-f64::MAX]),
            Err(MeasureError::Overflow { what: "a − b" })
        );
    }
}
