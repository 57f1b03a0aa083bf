//! From per-step series to strides, and the stride-time measures of a walk.

use crate::dfa::{Dfa, dfa, dfa_min_len};
use crate::error::{MeasureError, check_finite};
use crate::series::{Summary, lag1_autocorrelation, summary};

/// Steps discarded at the start of a walk by default: the transient from the initial
/// condition (gait initiation in a lab) is not steady walking.
pub const WARM_UP_STEPS: usize = 10;

/// Stride times from step times: skip `warm_up` steps, then add consecutive non-overlapping
/// pairs (a stride is two steps, heel strike to heel strike of the same foot). An odd last
/// step is dropped. Fewer steps than `warm_up` give no strides.
pub fn strides(step_durations: &[f64], warm_up: usize) -> Vec<f64> {
    step_durations
        .get(warm_up..)
        .unwrap_or(&[])
        .chunks_exact(2)
        .map(|p| p[0] + p[1])
        .collect()
}

/// Stride speeds from per-step durations and speeds, over the same strides as [`strides`]:
/// each stride's progression (Σ speed·duration of its two steps) over its time.
pub fn stride_speeds(step_durations: &[f64], step_speeds: &[f64], warm_up: usize) -> Vec<f64> {
    let d = step_durations.get(warm_up..).unwrap_or(&[]);
    let v = step_speeds.get(warm_up..).unwrap_or(&[]);
    d.chunks_exact(2)
        .zip(v.chunks_exact(2))
        .map(|(d, v)| (v[0] * d[0] + v[1] * d[1]) / (d[0] + d[1]))
        .collect()
}

/// The stride-time and step measures of one walk.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct GaitMeasures {
    /// Steps used: after the warm-up, those that make up full strides (2·`strides`).
    pub steps: usize,
    /// Strides used.
    pub strides: usize,
    /// Stride time \[s\].
    pub stride_time: Summary,
    /// Step time \[s\] over the steps used.
    pub step_time: Summary,
    /// Step length over the steps used, in the unit given.
    pub step_length: Summary,
    /// Per-step speed over the steps used, in the unit given.
    pub speed: Summary,
    /// Lag-1 autocorrelation of stride time; `None` when all strides are equal.
    pub stride_time_lag1: Option<f64>,
    /// DFA of stride time; `None` when there are fewer strides than [`dfa_min_len`] or all are
    /// equal.
    pub stride_time_dfa: Option<Dfa>,
    /// Stride length (the sum of its two steps' lengths), in the unit given.
    pub stride_length: Summary,
    /// Lag-1 autocorrelation of stride length (`None` as for stride time).
    pub stride_length_lag1: Option<f64>,
    /// DFA of stride length (`None` as for stride time).
    pub stride_length_dfa: Option<Dfa>,
    /// Stride speed ([`stride_speeds`]), in the unit given.
    pub stride_speed: Summary,
    /// Lag-1 autocorrelation of stride speed (`None` as for stride time).
    pub stride_speed_lag1: Option<f64>,
    /// DFA of stride speed (`None` as for stride time).
    pub stride_speed_dfa: Option<Dfa>,
}

/// Lag-1 autocorrelation and DFA of a stride series: `None` for a series without variability
/// (a periodic gait's), and no DFA for one shorter than [`dfa_min_len`].
fn correlations(what: &'static str, x: &[f64]) -> Result<(Option<f64>, Option<Dfa>), MeasureError> {
    // A walk without stride-to-stride variability (a periodic gait) has its means and a CV of
    // zero, but no correlation and no fractal exponent: those are `None`, not an error.
    let lag1 = match lag1_autocorrelation(what, x) {
        Ok(r) => Some(r),
        Err(MeasureError::ZeroVariance { .. }) => None,
        Err(e) => return Err(e),
    };
    let fluctuations = if x.len() >= dfa_min_len() {
        match dfa(x) {
            Ok(d) => Some(d),
            Err(MeasureError::ZeroVariance { .. }) => None,
            Err(e) => return Err(e),
        }
    } else {
        None
    };
    Ok((lag1, fluctuations))
}

/// Stride-time and step measures of a walk given per step: duration \[s\], length, speed.
///
/// The three slices must have one value per step. The first `warm_up` steps are skipped and
/// then only the steps that belong to a full stride are used, so that the step statistics and
/// the stride statistics describe the same part of the walk; only those values are checked
/// (durations finite and > 0, the others finite; error indices refer to the given slices).
/// Needs ≥ 3 strides. A walk whose strides are all equal (a periodic gait) has CVs of zero and
/// no lag-1 autocorrelation or DFA (`None`).
pub fn gait_measures(
    durations: &[f64],
    lengths: &[f64],
    speeds: &[f64],
    warm_up: usize,
) -> Result<GaitMeasures, MeasureError> {
    for (what, x) in [("step lengths", lengths), ("step speeds", speeds)] {
        if x.len() != durations.len() {
            return Err(MeasureError::LengthMismatch {
                what,
                expected: durations.len(),
                found: x.len(),
            });
        }
    }
    let n_strides = durations.len().saturating_sub(warm_up) / 2;
    if n_strides < 3 {
        return Err(MeasureError::TooShort {
            what: "strides after warm-up",
            len: n_strides,
            min: 3,
        });
    }
    let used = warm_up..warm_up + 2 * n_strides;
    let offset = |e: MeasureError| match e {
        MeasureError::NonFinite { what, index } => MeasureError::NonFinite {
            what,
            index: index + warm_up,
        },
        e => e,
    };
    let (d, l, v) = (
        &durations[used.clone()],
        &lengths[used.clone()],
        &speeds[used],
    );
    check_finite("step durations", d).map_err(offset)?;
    if let Some(i) = d.iter().position(|x| !(*x > 0.0)) {
        return Err(MeasureError::NotPositive {
            what: "step durations",
            index: i + warm_up,
        });
    }
    check_finite("step lengths", l).map_err(offset)?;
    check_finite("step speeds", v).map_err(offset)?;

    let stride = strides(durations, warm_up);
    let (stride_time_lag1, stride_time_dfa) = correlations("stride times", &stride)?;
    let length = strides(lengths, warm_up);
    let (stride_length_lag1, stride_length_dfa) = correlations("stride lengths", &length)?;
    let speed = stride_speeds(durations, speeds, warm_up);
    let (stride_speed_lag1, stride_speed_dfa) = correlations("stride speeds", &speed)?;
    Ok(GaitMeasures {
        steps: d.len(),
        strides: stride.len(),
        stride_time: summary("stride times", &stride)?,
        step_time: summary("step durations", d)?,
        step_length: summary("step lengths", l)?,
        speed: summary("step speeds", v)?,
        stride_time_lag1,
        stride_time_dfa,
        stride_length: summary("stride lengths", &length)?,
        stride_length_lag1,
        stride_length_dfa,
        stride_speed: summary("stride speeds", &speed)?,
        stride_speed_lag1,
        stride_speed_dfa,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strides_skip_warm_up_and_drop_odd_step() {
        let steps = [9.0, 9.0, 0.5, 0.6, 0.55, 0.45, 0.7];
        assert_eq!(strides(&steps, 2), vec![1.1, 1.0]);
        assert_eq!(strides(&steps, 3), vec![0.6 + 0.55, 0.45 + 0.7]);
        assert!(strides(&steps, 7).is_empty());
        assert!(strides(&steps, 100).is_empty());
    }

    #[test]
    fn measures_use_only_full_strides_after_warm_up() {
        // 2 warm-up steps, 7 steps after: 3 strides, the 7th step (and its 99s) dropped.
        let d = [5.0, 5.0, 0.5, 0.5, 0.6, 0.6, 0.4, 0.4, 99.0];
        let l = [9.0, 9.0, 0.7, 0.7, 0.8, 0.8, 0.6, 0.6, 99.0];
        let v = [9.0, 9.0, 1.0, 1.0, 1.2, 1.2, 0.9, 0.9, 99.0];
        let g = gait_measures(&d, &l, &v, 2).unwrap();
        assert_eq!((g.steps, g.strides), (6, 3));
        assert!((g.stride_time.mean - 1.0).abs() < 1e-15);
        // Strides 1.0, 1.2, 0.8: sd = sqrt((0 + 0.04 + 0.04)/2) = 0.2.
        assert!((g.stride_time.sd - 0.2).abs() < 1e-15);
        assert!((g.step_time.mean - 0.5).abs() < 1e-15);
        assert!((g.step_length.mean - 4.2 / 6.0).abs() < 1e-15);
        assert!((g.speed.mean - 6.2 / 6.0).abs() < 1e-15);
        // Deviations 0, 0.2, −0.2: r₁ = (0·0.2 + 0.2·(−0.2)) / 0.08 = −0.5.
        assert!((g.stride_time_lag1.unwrap() + 0.5).abs() < 1e-12);
        assert_eq!(g.stride_time_dfa, None);
        // Stride lengths 1.4, 1.6, 1.2 (mean 1.4, r₁ −0.5); stride speeds (1.0·0.5 + 1.0·0.5)/1.0
        // = 1.0, 1.2, 0.9.
        assert!((g.stride_length.mean - 1.4).abs() < 1e-15);
        assert!((g.stride_length_lag1.unwrap() + 0.5).abs() < 1e-12);
        assert!((g.stride_speed.mean - 3.1 / 3.0).abs() < 1e-15);
        assert_eq!(g.stride_speed.n, 3);
        assert_eq!((g.stride_length_dfa, g.stride_speed_dfa), (None, None));
    }

    #[test]
    fn stride_speed_is_progression_over_time() {
        // Steps of 0.4 s at 1 m/s and 0.6 s at 2 m/s: 1.6 m in 1 s, not the mean speed 1.5.
        let v = stride_speeds(&[9.0, 0.4, 0.6, 0.5], &[9.0, 1.0, 2.0, 1.0], 1);
        assert_eq!(v, vec![1.6]);
        assert!(stride_speeds(&[0.5], &[1.0], 3).is_empty());
    }

    #[test]
    fn dfa_is_computed_when_long_enough() {
        let d: Vec<f64> = (0..2 * 160)
            .map(|i| 0.5 + 0.01 * ((i * 37 % 11) as f64))
            .collect();
        let g = gait_measures(&d, &d, &d, 0).unwrap();
        assert_eq!(g.stride_time_dfa.map(|x| x.n), Some(160));
        assert_eq!(g.stride_length_dfa.map(|x| x.n), Some(160));
        assert_eq!(g.stride_speed_dfa.map(|x| x.n), Some(160));
        // Equal strides, long enough for DFA: zero CV, no correlation, no DFA.
        let e = [0.5; 2 * 160];
        let g = gait_measures(&e, &e, &e, 0).unwrap();
        assert_eq!(g.stride_time.cv_percent, 0.0);
        assert_eq!((g.stride_time_lag1, g.stride_time_dfa), (None, None));
        assert_eq!((g.stride_speed_lag1, g.stride_speed_dfa), (None, None));
    }

    #[test]
    fn errors() {
        let d = [0.5; 10];
        assert_eq!(
            gait_measures(&d, &d[..9], &d, 0),
            Err(MeasureError::LengthMismatch {
                what: "step lengths",
                expected: 10,
                found: 9
            })
        );
        assert_eq!(
            gait_measures(&d, &d, &d, 5),
            Err(MeasureError::TooShort {
                what: "strides after warm-up",
                len: 2,
                min: 3
            })
        );
        let mut bad = d;
        bad[4] = 0.0;
        assert_eq!(
            gait_measures(&bad, &d, &d, 2),
            Err(MeasureError::NotPositive {
                what: "step durations",
                index: 4
            })
        );
        bad[4] = f64::NAN;
        assert_eq!(
            gait_measures(&d, &d, &bad, 2),
            Err(MeasureError::NonFinite {
                what: "step speeds",
                index: 4
            })
        );
        // A NaN in the warm-up is not looked at.
        let mut warm = d;
        warm[1] = f64::NAN;
        assert!(gait_measures(&warm, &d, &d, 2).is_ok());
    }
}
