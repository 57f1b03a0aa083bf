//! Human-like per-step variability of the commanded motion (Martin & Gregg 2016, Sec. III).
//!
//! * [`model`]: the variability model (distributions, relationships, blend, λ) from TOML;
//! * [`generator`]: per-step draws with hybrid invariance and the correction polynomial;
//! * [`persistence`]: the streaming long-memory noise source of the persistent offsets;
//! * [`spec`]: what a walk is ([`WalkSpec`]) and yields ([`WalkResult`]);
//! * [`walk_loop`]: the one walk loop every gait walks through;
//! * [`walk`]: walks of the single-support gait, periodic or versions 1, 2, 3;
//! * [`two_domain`]: walks of the two-domain gait (a finite double support);
//! * [`two_domain_magnitudes`]: the multipliers of their magnitudes;
//! * [`preset`]: named presets (`paper`, `adult`) of gaits, variability models and walk
//!   settings, with their provenance;
//! * [`calibrate`]: kinematic stride-to-stride SDs, for calibrating the defaults;
//! * [`tuning`]: the λ_P, λ_V procedure of Table II;
//! * [`version`]: which commanded motion a walk follows (periodic, versions 1–3).

pub mod calibrate;
pub mod generator;
pub mod model;
pub mod persistence;
pub mod preset;
pub mod spec;
pub mod tuning;
pub mod two_domain;
pub mod two_domain_magnitudes;
pub mod version;
pub mod walk;
pub mod walk_loop;

pub use model::{ModelError, VariabilityModel};
pub use preset::{Preset, PresetError};
pub use version::{Version, VersionError};
pub use walk::{WalkResult, WalkSettings, WalkSpec, walk};
