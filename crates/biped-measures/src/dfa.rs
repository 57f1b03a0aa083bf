//! Detrended fluctuation analysis (DFA-1) of a series: the scaling exponent α of stride-time
//! fluctuations, the classic measure of their long-range correlation (Hausdorff et al. 1995).
//!
//! The variant is pinned down exactly, because α depends on it (chiefly on the box-size range,
//! a single box size more or less moves α of a 600-stride series by ~0.01). The range is the
//! default of the UNO Nonlinear Analysis Core's workshop `dfa.m`: 16 … N/9, 18 log-spaced sizes
//! (Damouras et al. 2010).
//!
//! 1. profile y = cumulative sum of (x − mean x);
//! 2. box sizes nₖ = ⌊10^(log₁₀16 + k·(log₁₀(N/9) − log₁₀16)/17)⌋, k = 0..17, duplicates removed;
//! 3. for each n, ⌊N/n⌋ non-overlapping boxes laid from the start and ⌊N/n⌋ more laid from
//!    the end (aligned to the last sample), so that no part of the series is left out;
//! 4. in each box a least-squares line against the sample index is fitted to y;
//! 5. F(n) = sqrt(mean squared residual over all points of all those boxes);
//! 6. α = least-squares slope of ln F(n) against ln n.
//!
//! White noise gives α ≈ 0.5, 1/f noise α ≈ 1, a random walk α ≈ 1.5; fractional Gaussian noise
//! of Hurst exponent H gives α ≈ H. Healthy adults walk at α ≈ 0.75–1.
//!
//! `fixtures/nonan-stride-intervals/summary_computed.csv` (α = 0.943, 0.957) was computed with
//! the same layout but the largest box ⌊N/9⌋ and a floor without tolerance, which made S206's
//! largest box 64 (10^(log₁₀ 65) = 64.99999999999999). [`dfa_with_box_sizes`] with those sizes
//! reproduces it; [`dfa`] gives 0.931 and 0.949 for the two series.

use std::sync::OnceLock;

use crate::error::{MeasureError, check_finite};
use crate::series::{mean, sum_sq_dev};

/// Smallest box \[samples\]: below ~16 points the linear detrending biases F(n).
pub const DFA_MIN_BOX: usize = 16;
/// Number of log-spaced box sizes before duplicates are removed.
pub const DFA_BOX_COUNT: usize = 18;
/// Largest box = N/9: at least 9 boxes per layout, so F(n) is still averaged over enough boxes
/// (Damouras et al. 2010).
pub const DFA_MAX_BOX_DIVISOR: f64 = 9.0;

/// How the input is named in errors.
const WHAT: &str = "dfa series";

/// The result of a DFA.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Dfa {
    /// Length of the series.
    pub n: usize,
    /// Scaling exponent α: slope of ln F(n) against ln n.
    pub alpha: f64,
    /// Box sizes n \[samples\], ascending.
    pub box_sizes: Vec<usize>,
    /// F(n) for each box size, in the units of the series.
    pub fluctuations: Vec<f64>,
}

/// The distinct box sizes for a series of `len` samples, ascending; none if len/9 < 16.
fn box_sizes_iter(len: usize) -> impl Iterator<Item = usize> {
    let hi = len as f64 / DFA_MAX_BOX_DIVISOR;
    let valid = hi >= DFA_MIN_BOX as f64;
    let (l0, l1) = ((DFA_MIN_BOX as f64).log10(), hi.log10());
    let steps = (DFA_BOX_COUNT - 1) as f64;
    let mut last = 0;
    (0..if valid { DFA_BOX_COUNT } else { 0 }).filter_map(move |k| {
        let v = 10f64.powf(l0 + k as f64 * (l1 - l0) / steps);
        // 10^(log₁₀ m) is often a hair below the integer m (10^(log₁₀ 65) = 64.99999999999999,
        // and 10^(log₁₀ 16) can come out as 15.999… on some libms), and a bare floor would then
        // give m − 1: a box below the minimum at k = 0, or one short of N/9 at k = 17, and sizes
        // that depend on the platform's `pow`. The tolerance is far above that rounding (a few
        // ulp); only an exact value within 1e-9 below an integer would be read differently.
        let n = (v + 1e-9_f64.max(v * 1e-12)).floor() as usize;
        (n != last).then(|| {
            last = n;
            n
        })
    })
}

/// The distinct box sizes DFA uses for a series of `n` samples, ascending (see the module doc).
/// Empty when n/9 < 16, i.e. there is no valid range.
pub fn dfa_box_sizes(n: usize) -> Vec<usize> {
    box_sizes_iter(n).collect()
}

/// The shortest series with at least two distinct box sizes, so that α is a slope: 153
/// (153/9 = 17, the first N/9 whose floor passes 16).
pub fn dfa_min_len() -> usize {
    static MIN: OnceLock<usize> = OnceLock::new();
    *MIN.get_or_init(|| {
        (1..)
            .find(|&n| box_sizes_iter(n).nth(1).is_some())
            .unwrap_or(usize::MAX)
    })
}

/// Residual sum of squares of the least-squares line through `seg` against its index 0..n−1.
///
/// Closed form with centred index t − t̄ (so Σ(t − t̄)² = n(n² − 1)/12) and centred values,
/// then a second pass for the residuals themselves: no cancellation between large sums.
fn box_rss(seg: &[f64]) -> f64 {
    let n = seg.len() as f64;
    let tc = (n - 1.0) / 2.0;
    let stt = n * (n * n - 1.0) / 12.0;
    let ym = seg.iter().sum::<f64>() / n;
    let sty: f64 = seg
        .iter()
        .enumerate()
        .map(|(t, y)| (t as f64 - tc) * (y - ym))
        .sum();
    let b = sty / stt;
    seg.iter()
        .enumerate()
        .map(|(t, y)| {
            let r = y - ym - b * (t as f64 - tc);
            r * r
        })
        .sum()
}

/// F(n): RMS residual over the forward and the backward boxes of size `n`.
fn fluctuation(y: &[f64], n: usize) -> f64 {
    let boxes = y.len() / n;
    let offset = y.len() - boxes * n;
    let forward: f64 = y.chunks_exact(n).map(box_rss).sum();
    let backward: f64 = y[offset..].chunks_exact(n).map(box_rss).sum();
    ((forward + backward) / (2 * boxes * n) as f64).sqrt()
}

/// DFA-1 of `x` (see the module doc for the exact definition).
///
/// Errors: a non-finite value, fewer than [`dfa_min_len`] values, all values equal, or values
/// so large that the profile overflows.
pub fn dfa(x: &[f64]) -> Result<Dfa, MeasureError> {
    check_finite(WHAT, x)?;
    let min = dfa_min_len();
    if x.len() < min {
        return Err(MeasureError::TooShort {
            what: WHAT,
            len: x.len(),
            min,
        });
    }
    dfa_with_box_sizes(x, &dfa_box_sizes(x.len()))
}

/// DFA-1 of `x` with box sizes of one's own choosing (steps 1 and 3–6 of the module doc), e.g.
/// to compare with a study that used another range. Not the measure the model is judged by:
/// that is [`dfa`].
///
/// `box_sizes` must increase strictly, have at least two entries, and lie in 3..=N (a line
/// through fewer than 3 points leaves no residual).
pub fn dfa_with_box_sizes(x: &[f64], box_sizes: &[usize]) -> Result<Dfa, MeasureError> {
    check_finite(WHAT, x)?;
    if box_sizes.len() < 2 {
        return Err(MeasureError::TooShort {
            what: "box_sizes",
            len: box_sizes.len(),
            min: 2,
        });
    }
    if let Some(i) = box_sizes.windows(2).position(|w| w[1] <= w[0]) {
        return Err(MeasureError::NotAscending {
            what: "box_sizes",
            index: i + 1,
        });
    }
    if let Some(&size) = box_sizes.iter().find(|&&n| n < 3 || n > x.len()) {
        return Err(MeasureError::BoxSize {
            size,
            min: 3,
            max: x.len(),
        });
    }
    let m = mean(WHAT, x)?;
    if sum_sq_dev(WHAT, x, m)? == 0.0 {
        return Err(MeasureError::ZeroVariance { what: WHAT });
    }
    // The one buffer: the profile.
    let mut acc = 0.0;
    let y: Vec<f64> = x
        .iter()
        .map(|v| {
            acc += v - m;
            acc
        })
        .collect();
    if y.iter().any(|v| !v.is_finite()) {
        return Err(MeasureError::Overflow { what: WHAT });
    }
    let fluctuations: Vec<f64> = box_sizes.iter().map(|&n| fluctuation(&y, n)).collect();
    if let Some(i) = fluctuations
        .iter()
        .position(|f| !(*f > 0.0) || !f.is_finite())
    {
        return Err(if fluctuations[i] == 0.0 {
            MeasureError::ZeroFluctuation {
                box_size: box_sizes[i],
            }
        } else {
            MeasureError::Overflow { what: WHAT }
        });
    }
    Ok(Dfa {
        n: x.len(),
        alpha: log_log_slope(box_sizes, &fluctuations),
        box_sizes: box_sizes.to_vec(),
        fluctuations,
    })
}

/// Least-squares slope of ln f against ln n (at least two distinct n, all f > 0).
fn log_log_slope(n: &[usize], f: &[f64]) -> f64 {
    let k = n.len() as f64;
    let mx = n.iter().map(|&v| (v as f64).ln()).sum::<f64>() / k;
    let my = f.iter().map(|v| v.ln()).sum::<f64>() / k;
    let (sxy, sxx) = n.iter().zip(f).fold((0.0, 0.0), |(sxy, sxx), (&v, w)| {
        let dx = (v as f64).ln() - mx;
        (sxy + dx * (w.ln() - my), sxx + dx * dx)
    });
    sxy / sxx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_len_is_153() {
        assert_eq!(dfa_min_len(), 153);
        assert_eq!(dfa_box_sizes(152), vec![16]);
        assert_eq!(dfa_box_sizes(153), vec![16, 17]);
        assert!(dfa_box_sizes(143).is_empty());
        assert_eq!(dfa_box_sizes(144), vec![16]);
    }

    #[test]
    fn box_sizes_of_the_fixtures() {
        // Computed independently as ⌊16·(N/144)^(k/17)⌋ in 50-digit decimal arithmetic (no
        // interior value is within 0.008 of an integer, so the floors are unambiguous).
        assert_eq!(
            dfa_box_sizes(589),
            vec![
                16, 17, 18, 20, 22, 24, 26, 28, 31, 33, 36, 39, 43, 46, 51, 55, 60, 65
            ]
        );
        assert_eq!(
            dfa_box_sizes(652),
            vec![
                16, 17, 19, 20, 22, 24, 27, 29, 32, 35, 38, 42, 46, 50, 55, 60, 66, 72
            ]
        );
        // Starts at 16, not 15 (the floating-point trap), ends at ⌊4096/9⌋ = 455.
        assert_eq!(
            dfa_box_sizes(4096),
            vec![
                16, 19, 23, 28, 35, 42, 52, 63, 77, 94, 114, 139, 170, 207, 252, 306, 373, 455
            ]
        );
    }

    #[test]
    fn box_sizes_end_exactly_at_16_and_n_over_9() {
        // 10^(log₁₀ 65) = 64.99999999999999: without the tolerance N = 585 would end at 64.
        assert_eq!(dfa_box_sizes(585).last(), Some(&65));
        for n in 144..20_000 {
            let s = dfa_box_sizes(n);
            assert_eq!(s[0], DFA_MIN_BOX, "N = {n}");
            assert_eq!(*s.last().unwrap(), n / 9, "N = {n}");
            assert!(s.windows(2).all(|w| w[0] < w[1]), "N = {n}");
            assert!(s.len() <= DFA_BOX_COUNT);
        }
    }

    #[test]
    fn custom_box_sizes_are_checked() {
        let x: Vec<f64> = (0..200).map(|i| ((i * 37) % 11) as f64).collect();
        assert!(dfa_with_box_sizes(&x, &[4, 8, 16]).is_ok());
        assert_eq!(
            dfa_with_box_sizes(&x, &[16]),
            Err(MeasureError::TooShort {
                what: "box_sizes",
                len: 1,
                min: 2
            })
        );
        assert_eq!(
            dfa_with_box_sizes(&x, &[8, 8, 16]),
            Err(MeasureError::NotAscending {
                what: "box_sizes",
                index: 1
            })
        );
        assert_eq!(
            dfa_with_box_sizes(&x, &[2, 8]),
            Err(MeasureError::BoxSize {
                size: 2,
                min: 3,
                max: 200
            })
        );
        assert_eq!(
            dfa_with_box_sizes(&x, &[8, 201]),
            Err(MeasureError::BoxSize {
                size: 201,
                min: 3,
                max: 200
            })
        );
        // Same as `dfa` with its own sizes.
        assert_eq!(dfa_with_box_sizes(&x, &dfa_box_sizes(200)), dfa(&x));
    }

    #[test]
    fn box_rss_of_a_line_is_zero_and_of_a_parabola_is_known() {
        let line: Vec<f64> = (0..20).map(|t| 3.0 - 0.5 * t as f64).collect();
        assert!(box_rss(&line) < 1e-24);
        // y = t² on t = 0, 1, 2: the fit is y = 2t − 1/3, residuals 1/3, −2/3, 1/3 → RSS 2/3.
        assert!((box_rss(&[0.0, 1.0, 4.0]) - 2.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn errors() {
        assert_eq!(
            dfa(&[1.0; 100]),
            Err(MeasureError::TooShort {
                what: "dfa series",
                len: 100,
                min: 153
            })
        );
        assert_eq!(
            dfa(&[2.0; 200]),
            Err(MeasureError::ZeroVariance { what: "dfa series" })
        );
        let mut x: Vec<f64> = (0..200).map(|i| (i % 7) as f64).collect();
        x[150] = f64::NAN;
        assert_eq!(
            dfa(&x),
            Err(MeasureError::NonFinite {
                what: "dfa series",
                index: 150
            })
        );
        assert!(dfa(&[]).is_err());
    }
}
