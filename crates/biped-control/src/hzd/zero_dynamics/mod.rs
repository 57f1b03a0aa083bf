//! Periodic gaits on the hybrid zero dynamics (docs/variability.md, §7).
//!
//! A gait is a Bézier commanded motion whose first two coefficients follow from the last two
//! through the impact map (periodic hybrid invariance), plus θ⁻. On the constraint surface
//! `H0 q = h_c(s)` the closed loop is two-dimensional; with `z = ṡ²` its dynamics
//! `s̈ = a₁(s) ṡ² + a₂(s)` become the *linear* equation `dz/ds = 2a₁(s) z + 2a₂(s)`, so one
//! integration over s ∈ \[0, 1\] gives `z⁻ = Φ z⁺ + Ψ`. With the impact `ṡ⁺ = δ ṡ⁻`, the restricted
//! Poincaré map is `z ↦ δ²(Φ z + Ψ)`: a fixed point `z* = δ²Ψ/(1 − δ²Φ)` exists when it and
//! z(s) along the step are positive, and is exponentially stable iff `δ²Φ < 1` (Westervelt et
//! al. 2007, Thm. 5.3, in these coordinates).
//!
//! The zero dynamics here are for one unactuated direction: as many inputs as outputs,
//! NU = N − 1 ([`Actuators<N, NU, NU>`](crate::hzd::controller::Actuators)).

mod analysis;
mod barrier;
mod completion;
mod forced;
mod gait;
mod map;
mod surface;

pub use analysis::analyse;
pub use barrier::EnergyBarrier;
pub use completion::complete;
pub use forced::{ForcedTouchdown, ForcedTouchdowns};
pub use gait::{
    GaitError, GaitSample, GaitShape, SurfacePoint, ZERO_DYNAMICS_STEPS, ZeroDynamicsGait,
};
pub use map::{ZeroDynamicsMap, ZeroDynamicsStep, zero_dynamics, zero_dynamics_of_completed};
pub use surface::{solve_configuration, solve_touchdown, surface_point};
