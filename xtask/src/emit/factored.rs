//! Factored function bodies: outputs written as sums of parameter-only constants (read from
//! the table) times state monomials.

use super::emitter::{Emitter, JointTrig, Output};
use super::params::{ConstTable, ParamPoly, factor_output};
use super::sum::balanced_sum;
use crate::sym::{Arena, Id};
use std::collections::HashMap;

/// Like [`body`](super::body), but each output is written as Σ `k[i]` · (state monomial) with the
/// parameter-only coefficients `k[i]` taken from `table` (the function receives `k: &Constants`).
/// The expanded trigonometric polynomials repeat the same products of parameters in many
/// terms; collecting them by state monomial turns ~4 multiplications per term into one.
pub(crate) fn factored_body(
    a: &Arena,
    outputs: &[Output],
    indent: &str,
    table: &mut ConstTable,
    mut trig: JointTrig<'_>,
) -> String {
    let mut em = Emitter::new(a).with_joint_trig(&trig);
    em.table = Some(std::mem::take(table));
    let assigns = factored_assigns(&mut em, outputs);
    *table = em.table.take().expect("set above");
    em.record_joints(&mut trig);
    em.finish(&assigns, indent)
}

/// Some of the outputs of a [`factored_body`] (`keep`), followed by groups of `plain` outputs
/// each written as [`body`](super::body) writes them, in one function: they share their sines, cosines and
/// angle sums, and the parameters' own sines and cosines are read from `table`. Every kept
/// output is the same text as in the factored function computing all of them (the monomials
/// are bound as they are there), and every group's as in a function computing that group
/// alone (each group counts its own shared subexpressions, under its own names), so each
/// value is the same to the bit (given that a parameter's `sin()` and `cos()` equal its
/// `sin_cos()`; the model's tests check it).
pub(crate) fn subset_and_plain_body(
    a: &Arena,
    factored: &[Output],
    keep: &[bool],
    plain: &[&[Output]],
    indent: &str,
    table: &mut ConstTable,
    mut trig: JointTrig<'_>,
) -> String {
    let mut em = Emitter::new(a).with_joint_trig(&trig);
    em.table = Some(std::mem::take(table));
    em.param_trig = true;
    let mut assigns = factored_assigns_kept(&mut em, factored, keep);
    for (g, group) in plain.iter().enumerate() {
        let mut next = Emitter::new(a).with_joint_trig(&trig);
        em.record_joints(&mut trig);
        next.table = em.table.take();
        next.param_trig = true;
        next.prefix = format!("g{g}");
        next.angles = std::mem::take(&mut em.angles);
        next.lines = std::mem::take(&mut em.lines);
        em = next;
        for o in group.iter() {
            em.count(o.expr);
        }
        for o in group.iter() {
            if a.is_zero(o.expr) {
                continue;
            }
            let t = em.expr(o.expr);
            assigns.push(format!("{} = {t};", o.place));
        }
    }
    *table = em.table.take().expect("set above");
    em.record_joints(&mut trig);
    em.finish(&assigns, indent)
}

/// The assignments of [`factored_body`], interning into the emitter's table.
fn factored_assigns(em: &mut Emitter<'_>, outputs: &[Output]) -> Vec<String> {
    factored_assigns_kept(em, outputs, &vec![true; outputs.len()])
}

/// [`factored_assigns`] of the outputs with `keep`; the monomials shared by all the outputs
/// are bound as in the function computing all of them.
fn factored_assigns_kept(em: &mut Emitter<'_>, outputs: &[Output], keep: &[bool]) -> Vec<String> {
    let a = em.a;
    let factored: Vec<Vec<(Vec<(Id, i32)>, ParamPoly)>> =
        outputs.iter().map(|o| factor_output(a, o.expr)).collect();
    // Register the state factors (sin/cos pairing) and count state-monomial uses.
    let mut mono_uses: HashMap<Vec<(Id, i32)>, usize> = HashMap::new();
    for (groups, &kept) in factored.iter().zip(keep) {
        for (state, _) in groups {
            *mono_uses.entry(state.clone()).or_insert(0) += 1;
            if kept {
                for &(f, _) in state {
                    em.count(f);
                }
            }
        }
    }
    let mut mono_names: HashMap<Vec<(Id, i32)>, String> = HashMap::new();
    let mut assigns = Vec::new();
    for ((o, groups), &kept) in outputs.iter().zip(&factored).zip(keep) {
        if groups.is_empty() || !kept {
            continue;
        }
        let mut parts = Vec::new();
        for (state, poly) in groups {
            let coef = match poly.as_slice() {
                [(q, p)] if p.is_empty() => q.literal(),
                _ => format!(
                    "k.0[{}]",
                    em.table.as_mut().expect("a table").intern(poly.clone())
                ),
            };
            if state.is_empty() {
                parts.push(coef);
                continue;
            }
            let mono = if let Some(n) = mono_names.get(state) {
                n.clone()
            } else {
                let mut fs = Vec::new();
                for &(f, e) in state {
                    let t = em.factor(f);
                    match e {
                        1 => fs.push(t),
                        2 => fs.push(format!("{t} * {t}")),
                        e => fs.push(format!("{t}.powi({e})")),
                    }
                }
                let text = fs.join(" * ");
                if state.len() > 1 && mono_uses[state] > 1 {
                    let name = format!("m{}", mono_names.len());
                    em.lines.push(format!("let {name} = {text};"));
                    mono_names.insert(state.clone(), name.clone());
                    name
                } else {
                    text
                }
            };
            parts.push(format!("{coef} * {mono}"));
        }
        assigns.push(format!("{} = {};", o.place, balanced_sum(&parts)));
    }
    assigns
}
