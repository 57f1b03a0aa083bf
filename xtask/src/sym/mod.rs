//! A small symbolic engine for planar multibody mechanics.
//!
//! Every expression is kept in one canonical form, a *trigonometric polynomial*:
//!
//! ```text
//! e = c₀ + Σₖ cₖ · Πᵢ sᵢ^nᵢ · [sin|cos](Lₖ)        (at most one trigonometric factor per term)
//! ```
//!
//! with exact rational coefficients `cₖ`, symbols `sᵢ` (coordinates, velocities, parameters) and
//! trigonometric arguments `Lₖ` that are linear forms in the symbols. Products of two
//! trigonometric factors are rewritten with the product-to-sum identities, and the sign of every
//! argument is normalised (`cos(−L) = cos L`, `sin(−L) = −sin L`), so two expressions that are
//! equal as trigonometric polynomials are the *same* node: `sin a sin b + cos a cos b` becomes
//! `cos(a − b)` and terms that cancel vanish exactly. That is what makes the Christoffel symbols
//! collapse to the short closed forms of the textbooks.
//!
//! Nodes live in a hash-consed DAG ([`Arena`]): equal sub-expressions are stored once, which the
//! emitter turns into common-subexpression elimination. Differentiation is memoised per
//! `(node, symbol)`.

mod arena;
mod arith;
mod diff;
mod node;
mod rational;

pub(crate) use arena::Arena;
pub(crate) use node::{Id, Node, Trig};
pub(crate) use rational::Q;

#[cfg(test)]
mod tests;
