//! Running a sweep (docs/calibration.md): every point designs the gaits it needs (shared by the
//! points with the same design settings, cached in `designs/`), runs the Table I study and the
//! version-3 human-likeness walks of all three subjects, and appends one checked record to
//! `sweep.jsonl`. Deterministic (a point's record depends on the config and the point only),
//! resumable, shardable, locked like a study folder.

mod designs;
mod driver;
mod kind;
mod point;
mod point_settings;

pub use driver::{merge_sweeps, run_sweep, write_outputs};
pub use kind::{SweepKind, read_config, read_records};
pub use point::run_point;
pub use point_settings::{
    PERIODIC_GRF_STRIDES, SWEEP_FILES, SweepOptions, design_settings, double_support_choice,
    recalibration, variability_model, walk_settings,
};
