//! The human application of the [`crate::hzd`] pieces: the six-link human model's gaits
//! (docs/control.md, docs/reproduction.md).
//!
//! * [`reference`](mod@reference): the human reference curves (Schwartz et al. 2008, Winter,
//!   Dorschky P01) in model coordinates;
//! * [`targets`]: each subject's design targets and the healthy-adult stride-time CV
//!   (`fixtures/human_reference.toml`), read by the design and by Table III;
//! * [`design_settings`]: the weights and limits of a design, recorded in its gait file;
//! * [`design`]: the design problem of each subject's periodic gait, with its
//!   Levenberg–Marquardt solver in [`design::lm`];
//! * [`fixture`]: designed gaits as files (`fixtures/gaits/`), checked field by field;
//! * [`gait`]: a gait file read once into fixed-size form, as walks and controllers take it;
//! * [`walk`]: multi-step walks and how they end (docs/reproduction.md);
//! * [`two_domain`]: gaits with a finite double support, their walks and their cycle's ground
//!   reaction (docs/double-support.md).
//!
//! Walks depend on [`gait`] only, not on the design or the file format.

pub mod design;
pub mod design_settings;
pub mod fixture;
pub mod gait;
pub mod reference;
pub mod targets;
pub mod two_domain;
pub mod walk;
