//! Vertical ground reaction force over stance, in body weights (BW): the double-hump curve of
//! human walking (two peaks ≈ 1.1–1.2 BW, a mid-stance dip ≈ 0.7–0.8 BW).

use crate::error::{MeasureError, check_finite, check_len};
use crate::gait_cycle::{CYCLE_SAMPLES, check_ascending, percent_of, resample, rms_difference};

/// The part of stance (fraction of stance) where the mid-stance minimum is sought: the
/// ends of stance go to zero in humans, so the minimum over all of stance would be that zero.
pub const MIDSTANCE: (f64, f64) = (0.2, 0.8);

/// Force below which the foot counts as off the ground \[BW\]: 2 % BW is ≈ 14 N for 70 kg,
/// the 10–20 N contact threshold usual with force plates, above their noise floor yet far below
/// any loaded-stance value.
pub const TOE_OFF_THRESHOLD_BW: f64 = 0.02;

/// Toe-off is sought only after this point of the cycle \[%\]: adult walking toe-off is at
/// ≈ 60 %, and anything before 40 % (e.g. a dip at loading) is not toe-off.
const TOE_OFF_SEARCH_FROM_PERCENT: f64 = 40.0;

/// Key values of one stance-phase vertical ground reaction curve.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StanceReaction {
    /// Largest force \[BW\].
    pub peak_bw: f64,
    /// Where it is \[% of stance\] (the first such point on ties).
    pub peak_at_percent: f64,
    /// Smallest force within [`MIDSTANCE`] \[BW\].
    pub midstance_min_bw: f64,
    /// RMS difference from the reference curve \[BW\], if one is given.
    pub rms_difference_bw: Option<f64>,
}

/// Peak, mid-stance minimum and (optionally) RMS difference from `reference` of a stance curve
/// given at 0, 1, …, 100 % of stance (all finite).
pub fn stance_reaction(
    stance: &[f64; CYCLE_SAMPLES],
    reference: Option<&[f64; CYCLE_SAMPLES]>,
) -> Result<StanceReaction, MeasureError> {
    check_finite("stance", stance)?;
    let (ipk, peak_bw) = stance
        .iter()
        .copied()
        .enumerate()
        .fold((0, stance[0]), |b, (i, v)| if v > b.1 { (i, v) } else { b });
    let last = (CYCLE_SAMPLES - 1) as f64;
    // Tolerance: 0.2·100 may not be exactly 20 in floating point.
    let lo = (MIDSTANCE.0 * last - 1e-9).ceil() as usize;
    let hi = (MIDSTANCE.1 * last + 1e-9).floor() as usize;
    let midstance_min_bw = stance[lo..=hi]
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let rms_difference_bw = match reference {
        Some(r) => {
            check_finite("reference", r)?;
            Some(rms_difference(stance, r)?)
        }
        None => None,
    };
    Ok(StanceReaction {
        peak_bw,
        peak_at_percent: percent_of(ipk),
        midstance_min_bw,
        rms_difference_bw,
    })
}

/// The stance part of a whole-cycle curve, resampled to 0, 1, …, 100 % of stance.
///
/// `cycle_percent` (strictly ascending, % of the gait cycle from heel strike) and `grf_bw` are
/// one foot's force over a cycle, ≈ 0 after toe-off, as in an adult's walk. Toe-off is the
/// first downward crossing of `threshold_bw` after 40 % of the cycle, its time interpolated
/// linearly between the two samples around it; the curve from 0 % to toe-off is then resampled
/// (clamped at 0 % if the samples start later). `NoCrossing` if there is none.
pub fn stance_of_cycle(
    cycle_percent: &[f64],
    grf_bw: &[f64],
    threshold_bw: f64,
) -> Result<[f64; CYCLE_SAMPLES], MeasureError> {
    if grf_bw.len() != cycle_percent.len() {
        return Err(MeasureError::LengthMismatch {
            what: "grf_bw",
            expected: cycle_percent.len(),
            found: grf_bw.len(),
        });
    }
    check_len("cycle_percent", cycle_percent, 2)?;
    check_finite("cycle_percent", cycle_percent)?;
    check_finite("grf_bw", grf_bw)?;
    check_finite("threshold_bw", &[threshold_bw])?;
    check_ascending("cycle_percent", cycle_percent)?;
    let (t, g) = (cycle_percent, grf_bw);
    let toe_off = (1..t.len())
        .filter(|&i| {
            t[i] > TOE_OFF_SEARCH_FROM_PERCENT && g[i - 1] >= threshold_bw && g[i] < threshold_bw
        })
        .map(|i| t[i - 1] + (threshold_bw - g[i - 1]) / (g[i] - g[i - 1]) * (t[i] - t[i - 1]))
        .find(|&tc| tc >= TOE_OFF_SEARCH_FROM_PERCENT)
        .ok_or(MeasureError::NoCrossing {
            what: "grf_bw",
            threshold: threshold_bw,
            from_percent: TOE_OFF_SEARCH_FROM_PERCENT,
        })?;
    let mut out = [0.0; CYCLE_SAMPLES];
    resample(t, g, 0.0, toe_off, &mut out)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle() {
        // Rises 0 → 1.2 BW at 30 % of stance, falls back to 0 at 100 %.
        let mut s = [0.0; CYCLE_SAMPLES];
        for (i, v) in s.iter_mut().enumerate() {
            let p = i as f64;
            *v = if p <= 30.0 {
                1.2 * p / 30.0
            } else {
                1.2 * (100.0 - p) / 70.0
            };
        }
        let r = stance_reaction(&s, None).unwrap();
        assert_eq!((r.peak_bw, r.peak_at_percent), (1.2, 30.0));
        // Mid-stance window 20..=80 %: the minimum is at 80 %, 1.2·20/70.
        assert!((r.midstance_min_bw - 1.2 * 20.0 / 70.0).abs() < 1e-15);
        assert_eq!(r.rms_difference_bw, None);
        let shifted = s.map(|v| v + 0.1);
        let r = stance_reaction(&s, Some(&shifted)).unwrap();
        assert!((r.rms_difference_bw.unwrap() - 0.1).abs() < 1e-12);
        let mut bad = s;
        bad[3] = f64::NAN;
        assert_eq!(
            stance_reaction(&s, Some(&bad)),
            Err(MeasureError::NonFinite {
                what: "reference",
                index: 3
            })
        );
    }

    #[test]
    fn stance_from_a_cycle_with_known_toe_off() {
        // Samples every 2 %; force 1 − p/62 up to 62 %, zero after: crosses 0.02 BW at
        // p = 62·0.98 = 60.76 %. A dip to 0 at 10 % must not count as toe-off.
        let t: Vec<f64> = (0..=50).map(|i| 2.0 * i as f64).collect();
        let g: Vec<f64> = t
            .iter()
            .map(|&p| {
                if p == 10.0 {
                    0.0
                } else {
                    (1.0 - p / 62.0).max(0.0)
                }
            })
            .collect();
        let s = stance_of_cycle(&t, &g, TOE_OFF_THRESHOLD_BW).unwrap();
        let toe = 62.0 * 0.98;
        // The line is sampled at 60 % and 62 %, so the crossing is found exactly.
        assert!((s[100] - 0.02).abs() < 1e-12);
        // Stance point 50 is cycle time toe/2 = 30.38 %, on the straight part.
        assert!((s[50] - (1.0 - toe / 2.0 / 62.0)).abs() < 1e-12);
        assert_eq!(s[0], 1.0);
        let flat = vec![1.0; t.len()];
        assert!(matches!(
            stance_of_cycle(&t, &flat, TOE_OFF_THRESHOLD_BW),
            Err(MeasureError::NoCrossing { .. })
        ));
        assert!(matches!(
            stance_of_cycle(&t, &g[1..], TOE_OFF_THRESHOLD_BW),
            Err(MeasureError::LengthMismatch { .. })
        ));
    }
}
