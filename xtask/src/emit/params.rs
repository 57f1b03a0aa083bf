//! Parameter-only factors: the split of an output's terms by what they depend on, and the
//! table of parameter-only constants of the factored functions.

use crate::sym::{Arena, Id, Node, Q, Trig};
use std::collections::HashMap;
use std::fmt::Write;

/// One term of an output split by what it depends on: rational coefficient, parameter-only
/// factors, state factors (each sorted by id, with exponents).
pub(super) type SplitTerm = (Q, Vec<(Id, i32)>, Vec<(Id, i32)>);

/// A polynomial in the parameters: Σ coefficient · Π factors, canonical (sorted, merged).
pub(super) type ParamPoly = Vec<(Q, Vec<(Id, i32)>)>;

/// The parameter-only coefficients of a model's factored functions: computed once per parameter
/// set (`constants(p)`), read by index in the hot path.
#[derive(Default)]
pub(crate) struct ConstTable {
    entries: Vec<ConstEntry>,
    index: HashMap<ParamPoly, usize>,
    text_index: HashMap<String, usize>,
}

/// One constant: a polynomial in the parameters, or a parameter expression's text (the sine or
/// cosine of a parameter angle).
enum ConstEntry {
    Poly(ParamPoly),
    Text(String),
}

impl ConstTable {
    pub(super) fn intern(&mut self, poly: ParamPoly) -> usize {
        if let Some(&i) = self.index.get(&poly) {
            return i;
        }
        self.entries.push(ConstEntry::Poly(poly.clone()));
        self.index.insert(poly, self.entries.len() - 1);
        self.entries.len() - 1
    }

    pub(super) fn intern_text(&mut self, text: String) -> usize {
        if let Some(&i) = self.text_index.get(&text) {
            return i;
        }
        self.entries.push(ConstEntry::Text(text.clone()));
        self.text_index.insert(text, self.entries.len() - 1);
        self.entries.len() - 1
    }

    /// Number of constants.
    pub(crate) fn len(&self) -> usize {
        self.entries.len()
    }

    /// The body of `constants(p)`: one array entry per constant.
    pub(crate) fn body(&self, a: &Arena, indent: &str) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{indent}Constants([");
        for (i, entry) in self.entries.iter().enumerate() {
            let poly = match entry {
                ConstEntry::Poly(poly) => poly,
                ConstEntry::Text(text) => {
                    let _ = writeln!(s, "{indent}    /* {i} */ {text},");
                    continue;
                }
            };
            let terms: Vec<String> = poly
                .iter()
                .map(|(q, fs)| {
                    let mut parts = vec![q.literal()];
                    for &(f, e) in fs {
                        let t = param_factor_text(a, f);
                        parts.push(if e == 1 { t } else { format!("{t}.powi({e})") });
                    }
                    parts.join(" * ")
                })
                .collect();
            let _ = writeln!(s, "{indent}    /* {i} */ {},", terms.join(" + "));
        }
        let _ = writeln!(s, "{indent}])");
        s
    }
}

/// Parameters are the symbols named `p.<field>`, as the model descriptions write them.
pub(super) fn is_param_symbol(a: &Arena, id: Id) -> bool {
    matches!(a.node(id), Node::Sym(s) if a.symbol_name(*s).starts_with("p."))
}

/// Whether `id` (a symbol or a trigonometric factor) depends on the parameters only.
pub(super) fn is_param_factor(a: &Arena, id: Id) -> bool {
    match a.node(id) {
        Node::Sym(_) => is_param_symbol(a, id),
        Node::Trig(_, arg) => match a.node(*arg) {
            Node::Sym(_) => is_param_symbol(a, *arg),
            Node::Sum(_, ts) => ts.iter().all(|&(t, _)| is_param_symbol(a, t)),
            _ => false,
        },
        _ => false,
    }
}

/// Text of a linear form of symbols (a trigonometric argument).
pub(super) fn linear_text(a: &Arena, id: Id) -> String {
    match a.node(id) {
        Node::Sym(s) => a.symbol_name(*s).to_string(),
        Node::Sum(c, ts) => {
            let mut parts = Vec::new();
            if !c.is_zero() {
                parts.push(c.literal());
            }
            for &(t, k) in ts {
                let name = linear_text(a, t);
                parts.push(if k.is_one() {
                    name
                } else {
                    format!("{} * {name}", k.literal())
                });
            }
            format!("({})", parts.join(" + "))
        }
        Node::Num(q) => q.literal(),
        _ => unreachable!("trigonometric arguments are linear forms"),
    }
}

/// Text of a parameter-only factor (computed once per parameter set: no sharing needed).
pub(super) fn param_factor_text(a: &Arena, id: Id) -> String {
    match a.node(id) {
        Node::Sym(s) => a.symbol_name(*s).to_string(),
        Node::Trig(Trig::Sin, arg) => format!("{}.sin()", linear_text(a, *arg)),
        Node::Trig(Trig::Cos, arg) => format!("{}.cos()", linear_text(a, *arg)),
        _ => unreachable!("parameter factors are symbols or trigonometric factors"),
    }
}

/// `coef · id` split into terms by dependence.
pub(super) fn split_terms(a: &Arena, id: Id, coef: Q, out: &mut Vec<SplitTerm>) {
    let factor = |f: Id, e: i32, params: &mut Vec<(Id, i32)>, state: &mut Vec<(Id, i32)>| {
        if is_param_factor(a, f) {
            params.push((f, e));
        } else {
            state.push((f, e));
        }
    };
    match a.node(id) {
        Node::Num(q) => out.push((coef.mul(*q), vec![], vec![])),
        Node::Sym(_) | Node::Trig(..) => {
            let (mut p, mut s) = (vec![], vec![]);
            factor(id, 1, &mut p, &mut s);
            out.push((coef, p, s));
        }
        Node::Mono(fs) => {
            let (mut p, mut s) = (vec![], vec![]);
            for &(f, e) in fs {
                factor(f, e, &mut p, &mut s);
            }
            out.push((coef, p, s));
        }
        Node::Sum(c, ts) => {
            if !c.is_zero() {
                out.push((coef.mul(*c), vec![], vec![]));
            }
            for &(t, k) in ts {
                split_terms(a, t, coef.mul(k), out);
            }
        }
    }
}

/// An output as Σ (parameter polynomial) · (state monomial), state monomials in first-seen order.
pub(super) fn factor_output(a: &Arena, e: Id) -> Vec<(Vec<(Id, i32)>, ParamPoly)> {
    let mut terms = Vec::new();
    split_terms(a, e, Q::ONE, &mut terms);
    let mut groups: Vec<(Vec<(Id, i32)>, ParamPoly)> = Vec::new();
    let mut at: HashMap<Vec<(Id, i32)>, usize> = HashMap::new();
    for (q, p, s) in terms {
        let i = *at.entry(s.clone()).or_insert_with(|| {
            groups.push((s, Vec::new()));
            groups.len() - 1
        });
        groups[i].1.push((q, p));
    }
    for (_, poly) in &mut groups {
        poly.sort_by(|x, y| x.1.cmp(&y.1));
        let mut merged: ParamPoly = Vec::new();
        for (q, p) in poly.drain(..) {
            match merged.last_mut() {
                Some(last) if last.1 == p => last.0 = last.0.add(q),
                _ => merged.push((q, p)),
            }
        }
        merged.retain(|(q, _)| !q.is_zero());
        *poly = merged;
    }
    groups.retain(|(_, poly)| !poly.is_empty());
    groups
}
