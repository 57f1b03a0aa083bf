//! Upper bounds of the program's counts, and the one check that enforces them.
//!
//! Every count a user gives is bounded, so that a typo (`--steps 18446744073709551615`) is a
//! clear error instead of an attempt to allocate or to run for years, and zero is refused where
//! it would mean nothing was done. The bounds are generous for science: a million steps of one
//! walk is about six minutes on one core.

use crate::LabError;

/// Steps of one walk (`biped walk --steps`).
pub const MAX_WALK_STEPS: usize = 1_000_000;
/// Steps of an animation (`biped animate --steps`): the SVG grows with every frame.
pub const MAX_ANIMATION_STEPS: usize = 1_000;
/// Transient steps of the three-link example (`biped example three-link --steps`).
pub const MAX_EXAMPLE_STEPS: usize = 10_000;
/// Strides of the kinematic calibration (`biped variability calibrate --strides`): it keeps
/// every stride's curves, about 800 bytes each.
pub const MAX_CALIBRATION_STRIDES: usize = 1_000_000;
/// Walks per λ pair and steps per walk of `biped variability tune`.
pub const MAX_TUNING_WALKS: usize = 100_000;
/// Steps per walk of `biped variability tune`.
pub const MAX_TUNING_STEPS: usize = 100_000;

/// Worker threads (`--threads`; 0 means all cores).
pub const MAX_THREADS: usize = 1024;

/// `value` of `--flag` must lie in `min..=max`.
pub fn count(flag: &str, value: usize, min: usize, max: usize) -> Result<usize, LabError> {
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(LabError::Usage(format!(
            "`--{flag} {value}`: allowed {min} to {max}"
        )))
    }
}

/// Integration tolerance of walks (`--tolerance`, relative and absolute): the allowed range.
pub const TOLERANCE_RANGE: (f64, f64) = biped_control::human::walk::TOLERANCE_RANGE;

/// `value` of `--flag` must be a finite tolerance in [`TOLERANCE_RANGE`] (NaN, zero and negative
/// values are refused with the range).
pub fn tolerance(flag: &str, value: f64) -> Result<f64, LabError> {
    let (min, max) = TOLERANCE_RANGE;
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(LabError::Usage(format!(
            "`--{flag} {value}`: allowed {min:e} to {max:e}"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_outside_their_range_name_the_flag_and_the_range() {
        assert_eq!(count("steps", 5, 1, 10).unwrap(), 5);
        let e = count("steps", 0, 1, 10).unwrap_err().to_string();
        assert_eq!(e, "`--steps 0`: allowed 1 to 10");
        let e = count("sims", usize::MAX, 1, 10).unwrap_err().to_string();
        assert!(e.contains("--sims 18446744073709551615") && e.contains("1 to 10"));
    }

    #[test]
    fn tolerances_outside_their_range_name_the_flag_and_the_range() {
        assert_eq!(tolerance("tolerance", 1e-6).unwrap(), 1e-6);
        assert_eq!(tolerance("tolerance", 1e-10).unwrap(), 1e-10);
        for bad in [0.0, -1e-6, f64::NAN, f64::INFINITY, 0.5, 1e-20] {
            let e = tolerance("tolerance", bad).unwrap_err().to_string();
            assert!(
                e.contains("--tolerance") && e.contains("1e-13 to 1e-2"),
                "{e}"
            );
        }
    }
}
