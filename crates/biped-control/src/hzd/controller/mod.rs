//! The virtual-constraint controller: outputs `y = H0 q − h_c(s)` zeroed by feedback
//! linearisation (paper eqs. 4–6, docs/control.md).
//!
//! With `q̈ = D⁻¹(B u − C q̇ − G)`, `ṡ = k ∇θ q̇` and `s̈ = k(∇θ q̈ + q̇ᵀ∇²θ q̇)`, `k = 1/(θ⁻ − θ⁺)`:
//!
//! ```text
//! ÿ = Ψ q̈ − h_c″ ṡ² − k h_c′ q̇ᵀ∇²θ q̇,      Ψ = H0 − k h_c′ ∇θ
//!   = L_gL_f y · u + L_f² y,                L_gL_f y = Ψ D⁻¹ B,
//!                                           L_f² y = −Ψ D⁻¹(C q̇ + G) − h_c″ ṡ² − k h_c′ q̇ᵀ∇²θ q̇
//! u = (L_gL_f y)⁻¹ (v − L_f² y)                         (NY = NU)
//! u = W⁻¹Aᵀ(A W⁻¹Aᵀ)⁻¹ (v − L_f² y),  A = L_gL_f y      (NU > NY)
//! ```
//!
//! and `v` a stabilising feedback on (y, ẏ). The NY outputs and the NU inputs need not be as
//! many (docs/control.md, "Any actuation pattern"): with as many inputs as outputs the square
//! decoupling matrix is solved directly; with more inputs than outputs (over-actuated, or fully
//! actuated with fewer outputs than coordinates) the redundant input is resolved by the
//! weighted minimum norm, the `u` minimising `uᵀW u` subject to `A u = v − L_f² y`, with
//! `W = diag(weights)` a setting of the [`Actuators`]. Fewer inputs than outputs does not
//! compile. A singular decoupling matrix (or `A W⁻¹Aᵀ`) is an error of that evaluation (a
//! failed walk), never a panic.

mod actuators;
mod closed_loop;
mod fast_paths;
mod law;
mod types;

pub use actuators::{Actuators, DEFAULT_EPSILON, Feedback, InvalidWeight, SINGULAR_PIVOT};
pub use closed_loop::BREAKPOINT_MARGIN;
pub use law::Controller;
pub use types::{AccelerationPath, ControlState, JointOutputLaw, SingularDecoupling};
