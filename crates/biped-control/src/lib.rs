//! Hybrid-zero-dynamics control of the bipeds (docs/control.md, docs/variability.md).
//!
//! * [`bezier`]: Bézier curves of any order with derivatives and the constant-velocity
//!   extension outside \[0, 1\] (paper eq. 8);
//! * [`phase`]: the phase variable θ(q) and s (docs/control.md);
//! * [`motion`]: commanded motions h_c(s) (paper eq. 7);
//! * [`controller`]: outputs and feedback linearisation (paper eqs. 4–6);
//! * [`gait`]: periodic hybrid invariance and the zero dynamics (docs/variability.md, §7);
//! * [`design`]: the optimisation that designs each subject's periodic gait;
//! * [`human_gait`]: a designed gait read once from its file, as walks take it;
//! * [`fixture`]: designed gaits as files (`fixtures/gaits/`);
//! * [`reference`](mod@reference): the human reference curves (Schwartz et al. 2008) in model coordinates;
//! * [`three_link`]: the three-link walker of Westervelt et al. (2007) under the same controller;
//! * [`walk`]: multi-step walks and how they end (docs/reproduction.md);
//! * [`linalg`]: small allocation-free solves.

pub mod bezier;
pub mod controller;
pub mod design;
pub mod fixture;
pub mod gait;
pub mod human_gait;
pub mod linalg;
pub mod motion;
pub mod phase;
pub mod reference;
pub mod three_link;
pub mod walk;
