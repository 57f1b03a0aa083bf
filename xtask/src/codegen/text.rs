//! Small pieces of generated text shared by the model's functions: type names, zero
//! initialisers, and a matrix's or a Jacobian's entries as outputs.

use crate::emit::Output;
use crate::sym::Id;
use std::fmt::Write;

/// `SMatrix<f64, r, c>`.
pub(super) fn mat(r: usize, c: usize) -> String {
    format!("SMatrix<f64, {r}, {c}>")
}

/// A zero `r × c` matrix.
pub(super) fn zeros(r: usize, c: usize) -> String {
    format!("SMatrix::<f64, {r}, {c}>::zeros()")
}

/// Every entry of `m` as an output into `name[(i, j)]` (the upper triangle only if
/// `symmetric`: [`mirror`] fills the rest).
pub(super) fn matrix_outputs(m: &[Vec<Id>], name: &str, symmetric: bool) -> Vec<Output> {
    let mut o = Vec::new();
    for (i, row) in m.iter().enumerate() {
        for (j, &e) in row.iter().enumerate() {
            if symmetric && j < i {
                continue;
            }
            o.push(Output {
                place: format!("{name}[({i}, {j})]"),
                expr: e,
            });
        }
    }
    o
}

/// The lines copying the upper triangle of the `n × n` matrix `name` to its lower one.
pub(super) fn mirror(n: usize, name: &str) -> String {
    let mut t = String::new();
    for i in 0..n {
        for j in 0..i {
            let _ = writeln!(t, "    {name}[({i}, {j})] = {name}[({j}, {i})];");
        }
    }
    t
}

/// A 2 × N Jacobian (columns of [row 0, row 1]) as outputs into `name[(row, col)]`.
pub(super) fn jacobian_outputs(name: &str, jac: &[[Id; 2]]) -> Vec<Output> {
    let mut o = Vec::new();
    for (col, e) in jac.iter().enumerate() {
        for (row, &x) in e.iter().enumerate() {
            o.push(Output {
                place: format!("{name}[({row}, {col})]"),
                expr: x,
            });
        }
    }
    o
}

/// A 2-vector as outputs into `name[0]`, `name[1]`.
pub(super) fn vector_outputs(name: &str, v: [Id; 2]) -> Vec<Output> {
    (0..2)
        .map(|i| Output {
            place: format!("{name}[{i}]"),
            expr: v[i],
        })
        .collect()
}

/// A point's position, Jacobian and J̇q̇ as the outputs of its `_kinematics` function
/// (`r`, `j`, `b`), in that order.
pub(super) fn kinematics_outputs(position: [Id; 2], jac: &[[Id; 2]], jdq: [Id; 2]) -> Vec<Output> {
    let mut o = vector_outputs("r", position);
    o.extend(jacobian_outputs("j", jac));
    o.extend(vector_outputs("b", jdq));
    o
}
