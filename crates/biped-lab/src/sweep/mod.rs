//! `biped sweep` and `biped calibrate`: studies over a space of settings, and the choice of
//! settings by an objective written from adult human data alone (docs/calibration.md).

pub mod calibrate;
pub mod config;
pub mod objective;
pub mod output;
pub mod paper;
pub mod record;
pub mod run;
pub mod settings;
