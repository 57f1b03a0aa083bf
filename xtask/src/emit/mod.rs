//! Emission of straight-line Rust from the expression DAG.
//!
//! Within one function every node that is used more than once, and every trigonometric factor,
//! becomes a `let`; `sin` and `cos` of a symbol are computed together with `sin_cos()`, and
//! those of sums of symbols (the chain's absolute angles) by angle addition from them.
//! Everything else is inlined. Sums are written as balanced trees (`balanced_sum`), so that
//! their additions do not wait for each other. The traversal order depends only on the order
//! of the outputs and on node ids, so the text is deterministic.

mod emitter;
mod factored;
mod params;
mod sum;

pub(crate) use emitter::{JointTrig, Output, body, body_with, scalar_body};
pub(crate) use factored::{factored_body, subset_and_plain_body};
pub(crate) use params::ConstTable;

#[cfg(test)]
mod tests;
