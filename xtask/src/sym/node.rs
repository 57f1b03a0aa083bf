//! The nodes of the expression DAG.

use super::rational::Q;

/// Index of a node in the [`Arena`](super::Arena).
pub(crate) type Id = u32;

/// Index of a symbol in the [`Arena`](super::Arena)'s symbol table.
pub(crate) type Sym = u32;

/// Which trigonometric function a factor is.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub(crate) enum Trig {
    Sin,
    Cos,
}

/// A node of the DAG. Sums and monomials are canonical (sorted, merged, no zero coefficients).
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub(crate) enum Node {
    Num(Q),
    Sym(Sym),
    /// `sin` or `cos` of a linear form (a node id), sign-normalised.
    Trig(Trig, Id),
    /// Product of powers of `Sym` and `Trig` nodes, sorted by id; at most one `Trig` factor,
    /// with exponent 1. Never a bare single factor with exponent 1.
    Mono(Vec<(Id, i32)>),
    /// `constant + Σ coef·term`, terms sorted by id, each term a `Sym`, `Trig` or `Mono` node.
    /// Never a bare single term with coefficient 1 and no constant.
    Sum(Q, Vec<(Id, Q)>),
}
