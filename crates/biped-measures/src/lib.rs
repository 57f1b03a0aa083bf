//! Human-likeness measures of gait series, independent of any model.
//!
//! The simulator's gaits are judged by these measures; the crate depends on nothing else in
//! the workspace, so a lab can apply exactly the same measures, with exactly the same
//! definitions (box sizes, SD convention, warm-up, thresholds), to its own recordings and
//! compare like with like.
//!
//! * [`series`]: mean, sample SD, CV, lag-1 autocorrelation;
//! * [`dfa`](mod@dfa): detrended fluctuation analysis (DFA-1, boxes 16 … N/9) and its exponent α;
//! * [`strides`](mod@strides): steps → strides after a warm-up; the stride-time measures of a walk;
//! * [`intervals`]: reading a lab's stride-interval CSV file;
//! * [`gait_cycle`]: resampling to 0–100 % of the gait cycle, stride-to-stride joint-angle variability;
//! * [`grf`]: vertical ground reaction over stance (peak, mid-stance minimum, toe-off);
//! * [`error`]: the error type.
//!
//! Bad input (NaN, empty, too short, non-positive durations) is an error naming the input and
//! the allowed range, never a panic.
//!
//! ```
//! use biped_measures::{dfa, dfa_min_len};
//!
//! // A deterministic "noise" (a logistic map, chaotic and almost uncorrelated), 1000 values.
//! let mut v = 0.3_f64;
//! let x: Vec<f64> = (0..1000).map(|_| { v = 3.99 * v * (1.0 - v); v }).collect();
//! let d = dfa(&x)?;
//! assert_eq!(d.box_sizes.first(), Some(&16));
//! assert_eq!(d.box_sizes.last(), Some(&111)); // ⌊1000/9⌋
//! assert!(d.alpha > 0.2 && d.alpha < 0.8, "alpha = {}", d.alpha);
//! assert!(dfa(&x[..dfa_min_len() - 1]).is_err()); // too short for two box sizes
//! # Ok::<(), biped_measures::MeasureError>(())
//! ```

pub mod dfa;
pub mod error;
pub mod gait_cycle;
pub mod grf;
pub mod intervals;
pub mod series;
pub mod strides;

pub use dfa::{
    DFA_BOX_COUNT, DFA_MAX_BOX_DIVISOR, DFA_MIN_BOX, Dfa, dfa, dfa_box_sizes, dfa_min_len,
    dfa_with_box_sizes,
};
pub use error::MeasureError;
pub use gait_cycle::{
    CYCLE_SAMPLES, CycleVariability, cycle_variability, resample, rms_difference,
};
pub use grf::{MIDSTANCE, StanceReaction, TOE_OFF_THRESHOLD_BW, stance_of_cycle, stance_reaction};
pub use intervals::parse_stride_intervals;
pub use series::{Summary, lag1_autocorrelation, summary};
pub use strides::{GaitMeasures, WARM_UP_STEPS, gait_measures, stride_speeds, strides};
