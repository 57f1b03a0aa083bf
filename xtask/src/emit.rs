//! Emission of straight-line Rust from the expression DAG.
//!
//! Within one function every node that is used more than once, and every trigonometric factor,
//! becomes a `let`; `sin` and `cos` of a symbol are computed together with `sin_cos()`, and
//! those of sums of symbols (the chain's absolute angles) by angle addition from them.
//! Everything else is inlined. Sums are written as balanced trees (`balanced_sum`), so that
//! their additions do not wait for each other. The traversal order depends only on the order
//! of the outputs and on node ids, so the text is deterministic.

use crate::sym::{Arena, Id, Node, Q, Trig};
use std::collections::HashMap;
use std::fmt::Write;

/// One output of a function: the Rust place it is written to and its expression.
pub(crate) struct Output {
    pub place: String,
    pub expr: Id,
}

struct Emitter<'a> {
    a: &'a Arena,
    uses: HashMap<Id, usize>,
    names: HashMap<Id, String>,
    lines: Vec<String>,
    /// Trigonometric arguments whose sine or cosine is used: arg -> (sin used, cos used).
    trig_args: HashMap<Id, (bool, bool)>,
    /// Sine and cosine names of the angles built so far, keyed by their terms.
    angles: HashMap<Vec<(Id, i8)>, (String, String)>,
    /// The parameter-only constants of a factored function (`k.0[i]`).
    table: Option<ConstTable>,
    /// Read the sine and cosine of a parameter from `table` instead of computing them on
    /// every call.
    param_trig: bool,
    /// Prefix of the names of shared subexpressions (several output groups in one function).
    prefix: String,
}

fn children(n: &Node) -> Vec<Id> {
    match n {
        Node::Num(_) | Node::Sym(_) => vec![],
        Node::Trig(_, a) => vec![*a],
        Node::Mono(fs) => fs.iter().map(|&(f, _)| f).collect(),
        Node::Sum(_, ts) => ts.iter().map(|&(t, _)| t).collect(),
    }
}

impl<'a> Emitter<'a> {
    fn new(a: &'a Arena) -> Self {
        Emitter {
            a,
            uses: HashMap::new(),
            names: HashMap::new(),
            lines: Vec::new(),
            trig_args: HashMap::new(),
            angles: HashMap::new(),
            table: None,
            param_trig: false,
            prefix: String::new(),
        }
    }

    /// The function body: the `let` lines emitted so far, then `assigns`, each indented.
    fn finish(&self, assigns: &[String], indent: &str) -> String {
        let mut s = String::new();
        for l in self.lines.iter().chain(assigns) {
            let _ = writeln!(s, "{indent}{l}");
        }
        s
    }

    fn count(&mut self, id: Id) {
        let c = self.uses.entry(id).or_insert(0);
        *c += 1;
        if *c > 1 {
            return;
        }
        let node = self.a.node(id).clone();
        if let Node::Trig(k, arg) = node {
            let e = self.trig_args.entry(arg).or_insert((false, false));
            match k {
                Trig::Sin => e.0 = true,
                Trig::Cos => e.1 = true,
            }
        }
        for ch in children(&node) {
            self.count(ch);
        }
    }

    fn needs_let(&self, id: Id) -> bool {
        match self.a.node(id) {
            Node::Num(_) | Node::Sym(_) => false,
            Node::Trig(..) => true,
            _ => self.uses.get(&id).copied().unwrap_or(0) > 1,
        }
    }

    /// The Rust text for `id`, emitting `let`s for its shared parts first.
    fn expr(&mut self, id: Id) -> String {
        if let Some(n) = self.names.get(&id) {
            return n.clone();
        }
        let text = match self.a.node(id).clone() {
            Node::Num(q) => q.literal(),
            Node::Sym(s) => self.a.symbol_name(s).to_string(),
            Node::Trig(k, arg) => {
                if let Some(terms) = self.angle_terms(arg) {
                    let (s_name, c_name) = self.angle(&terms);
                    if let Some(i) = self.find_trig(Trig::Sin, arg) {
                        self.names.insert(i, s_name.clone());
                    }
                    if let Some(i) = self.find_trig(Trig::Cos, arg) {
                        self.names.insert(i, c_name.clone());
                    }
                    return if k == Trig::Sin { s_name } else { c_name };
                }
                let (s_used, c_used) = self.trig_args[&arg];
                let arg_text = self.expr(arg);
                let s_name = format!("{}s{arg}", self.prefix);
                let c_name = format!("{}c{arg}", self.prefix);
                if s_used && c_used {
                    self.lines.push(format!(
                        "let ({s_name}, {c_name}) = ({arg_text}).sin_cos();"
                    ));
                } else if s_used {
                    self.lines
                        .push(format!("let {s_name} = ({arg_text}).sin();"));
                } else {
                    self.lines
                        .push(format!("let {c_name} = ({arg_text}).cos();"));
                }
                let sin_id = self.find_trig(Trig::Sin, arg);
                let cos_id = self.find_trig(Trig::Cos, arg);
                if let Some(i) = sin_id {
                    self.names.insert(i, s_name.clone());
                }
                if let Some(i) = cos_id {
                    self.names.insert(i, c_name.clone());
                }
                return if k == Trig::Sin { s_name } else { c_name };
            }
            Node::Mono(fs) => {
                let mut parts = Vec::new();
                for (f, e) in fs {
                    let t = self.expr(f);
                    match e {
                        1 => parts.push(t),
                        2 => parts.push(format!("{t} * {t}")),
                        e if e > 0 => parts.push(format!("{t}.powi({e})")),
                        e => parts.push(format!("{t}.powi({e})")),
                    }
                }
                parts.join(" * ")
            }
            Node::Sum(c, ts) => {
                let mut parts = Vec::new();
                if !c.is_zero() {
                    parts.push(c.literal());
                }
                for (t, k) in ts {
                    let body = self.factor(t);
                    let (neg, mag) = (k.is_negative(), k.abs());
                    let term = if mag.is_one() {
                        body
                    } else {
                        format!("{} * {body}", mag.literal())
                    };
                    // a + (−b) is a − b to the bit: negation is exact.
                    parts.push(if neg { format!("-{term}") } else { term });
                }
                balanced_sum(&parts)
            }
        };
        if self.needs_let(id) {
            let name = format!("{}x{id}", self.prefix);
            self.lines.push(format!("let {name} = {text};"));
            self.names.insert(id, name.clone());
            name
        } else {
            text
        }
    }

    /// Like [`Self::expr`], parenthesised where it is a sum used as a factor.
    fn factor(&mut self, id: Id) -> String {
        let t = self.expr(id);
        if matches!(self.a.node(id), Node::Sum(..)) && !self.names.contains_key(&id) {
            format!("({t})")
        } else {
            t
        }
    }

    /// The argument as terms ±v or ±2v of symbols with no constant, if it is of that form.
    fn angle_terms(&self, arg: Id) -> Option<Vec<(Id, i8)>> {
        match self.a.node(arg) {
            Node::Sym(_) => Some(vec![(arg, 1)]),
            Node::Sum(c, ts) if c.is_zero() => ts
                .iter()
                .map(|&(t, k)| {
                    let sign = if k.is_negative() { -1 } else { 1 };
                    let mag = k.abs();
                    let m = if mag.is_one() {
                        1
                    } else if mag == Q::int(2) {
                        2
                    } else {
                        return None;
                    };
                    matches!(self.a.node(t), Node::Sym(_)).then_some((t, sign * m))
                })
                .collect(),
            _ => None,
        }
    }

    /// Names of sin and cos of Σ k·v over `terms`, emitting what is missing.
    fn angle(&mut self, terms: &[(Id, i8)]) -> (String, String) {
        if let Some(sc) = self.angles.get(terms) {
            return sc.clone();
        }
        let value = match *terms {
            [(v, 1)] if self.param_trig && is_param_symbol(self.a, v) => {
                let name = self.expr(v);
                let table = self.table.as_mut().expect("a table with param_trig");
                let i = table.intern_text(format!("{name}.sin()"));
                let j = table.intern_text(format!("{name}.cos()"));
                format!("(k.0[{i}], k.0[{j}])")
            }
            [(v, 1)] => format!("({}).sin_cos()", self.expr(v)),
            [(v, -1)] => {
                let (s, c) = self.angle(&[(v, 1)]);
                format!("(-{s}, {c})")
            }
            [(v, 2)] => {
                let (s, c) = self.angle(&[(v, 1)]);
                format!("(2.0 * {s} * {c}, {c} * {c} - {s} * {s})")
            }
            [(v, -2)] => {
                let (s, c) = self.angle(&[(v, 2)]);
                format!("(-{s}, {c})")
            }
            _ => {
                let (last, prefix) = terms.split_last().expect("non-empty angle");
                let (sp, cp) = self.angle(prefix);
                let (sl, cl) = self.angle(std::slice::from_ref(last));
                format!("({sp} * {cl} + {cp} * {sl}, {cp} * {cl} - {sp} * {sl})")
            }
        };
        let n = self.angles.len();
        let (s_name, c_name) = (format!("sa{n}"), format!("ca{n}"));
        self.lines
            .push(format!("let ({s_name}, {c_name}) = {value};"));
        self.angles
            .insert(terms.to_vec(), (s_name.clone(), c_name.clone()));
        (s_name, c_name)
    }

    fn find_trig(&self, k: Trig, arg: Id) -> Option<Id> {
        self.a
            .lookup(&Node::Trig(k, arg))
            .filter(|i| self.uses.contains_key(i))
    }
}

/// The body of a function computing `outputs`: `let` lines, then one assignment per output
/// (`place = expr;`), zero outputs skipped (the caller starts from zeros).
pub(crate) fn body(a: &Arena, outputs: &[Output], indent: &str) -> String {
    let mut em = Emitter::new(a);
    for o in outputs {
        em.count(o.expr);
    }
    let mut assigns = Vec::new();
    for o in outputs {
        if a.is_zero(o.expr) {
            continue;
        }
        let t = em.expr(o.expr);
        assigns.push(format!("{} = {t};", o.place));
    }
    em.finish(&assigns, indent)
}

/// A single scalar expression as a function body returning it.
pub(crate) fn scalar_body(a: &Arena, e: Id, indent: &str) -> String {
    let mut s = body(
        a,
        &[Output {
            place: "let value".into(),
            expr: e,
        }],
        indent,
    );
    if a.is_zero(e) {
        let _ = writeln!(s, "{indent}let value = 0.0;");
    }
    let _ = writeln!(s, "{indent}value");
    s
}

/// One term of an output split by what it depends on: rational coefficient, parameter-only
/// factors, state factors (each sorted by id, with exponents).
type SplitTerm = (Q, Vec<(Id, i32)>, Vec<(Id, i32)>);

/// A polynomial in the parameters: Σ coefficient · Π factors, canonical (sorted, merged).
type ParamPoly = Vec<(Q, Vec<(Id, i32)>)>;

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
    fn intern(&mut self, poly: ParamPoly) -> usize {
        if let Some(&i) = self.index.get(&poly) {
            return i;
        }
        self.entries.push(ConstEntry::Poly(poly.clone()));
        self.index.insert(poly, self.entries.len() - 1);
        self.entries.len() - 1
    }

    fn intern_text(&mut self, text: String) -> usize {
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
fn is_param_symbol(a: &Arena, id: Id) -> bool {
    matches!(a.node(id), Node::Sym(s) if a.symbol_name(*s).starts_with("p."))
}

/// Whether `id` (a symbol or a trigonometric factor) depends on the parameters only.
fn is_param_factor(a: &Arena, id: Id) -> bool {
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
fn linear_text(a: &Arena, id: Id) -> String {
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
fn param_factor_text(a: &Arena, id: Id) -> String {
    match a.node(id) {
        Node::Sym(s) => a.symbol_name(*s).to_string(),
        Node::Trig(Trig::Sin, arg) => format!("{}.sin()", linear_text(a, *arg)),
        Node::Trig(Trig::Cos, arg) => format!("{}.cos()", linear_text(a, *arg)),
        _ => unreachable!("parameter factors are symbols or trigonometric factors"),
    }
}

/// `coef · id` split into terms by dependence.
fn split_terms(a: &Arena, id: Id, coef: Q, out: &mut Vec<SplitTerm>) {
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
fn factor_output(a: &Arena, e: Id) -> Vec<(Vec<(Id, i32)>, ParamPoly)> {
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

/// Like [`body`], but each output is written as Σ `k[i]` · (state monomial) with the
/// parameter-only coefficients `k[i]` taken from `table` (the function receives `k: &Constants`).
/// The expanded trigonometric polynomials repeat the same products of parameters in many
/// terms; collecting them by state monomial turns ~4 multiplications per term into one.
pub(crate) fn factored_body(
    a: &Arena,
    outputs: &[Output],
    indent: &str,
    table: &mut ConstTable,
) -> String {
    let mut em = Emitter::new(a);
    em.table = Some(std::mem::take(table));
    let assigns = factored_assigns(&mut em, outputs);
    *table = em.table.take().expect("set above");
    em.finish(&assigns, indent)
}

/// Some of the outputs of a [`factored_body`] (`keep`), followed by groups of `plain` outputs
/// each written as [`body`] writes them, in one function: they share their sines, cosines and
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
) -> String {
    let mut em = Emitter::new(a);
    em.table = Some(std::mem::take(table));
    em.param_trig = true;
    let mut assigns = factored_assigns_kept(&mut em, factored, keep);
    for (g, group) in plain.iter().enumerate() {
        let mut next = Emitter::new(a);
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

/// `parts` summed as a balanced tree, `(a + b) + (c + d)`, instead of left to right: the
/// additions of a long sum then do not wait for each other (a chain of n dependent additions
/// costs n times the latency of one; the tree, log₂ n), and the rounding error grows with
/// log₂ n instead of n.
fn balanced_sum(parts: &[String]) -> String {
    match parts {
        [] => "0.0".to_string(),
        [one] => one.clone(),
        [a, b] => match b.strip_prefix('-') {
            Some(b) => format!("{a} - {b}"),
            None => format!("{a} + {b}"),
        },
        _ => {
            let (left, right) = parts.split_at(parts.len().div_ceil(2));
            format!("({}) + ({})", balanced_sum(left), balanced_sum(right))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sum is split in halves down to pairs: every term once, in order, nested log₂ n deep,
    /// a negative term subtracted.
    #[test]
    fn sums_are_balanced_trees() {
        let parts: Vec<String> = (0..7).map(|i| format!("t{i}")).collect();
        assert_eq!(
            balanced_sum(&parts),
            "((t0 + t1) + (t2 + t3)) + ((t4 + t5) + (t6))"
        );
        let signed = ["a".to_string(), "-b".to_string()];
        assert_eq!(balanced_sum(&signed), "a - b");
        assert_eq!(balanced_sum(&["x".to_string()]), "x");
        let long: Vec<String> = (0..130).map(|i| format!("t{i}")).collect();
        let text = balanced_sum(&long);
        let (mut depth, mut deepest) = (0, 0);
        for c in text.chars() {
            match c {
                '(' => depth += 1,
                ')' => depth -= 1,
                _ => {}
            }
            deepest = deepest.max(depth);
        }
        assert_eq!(deepest, 7, "130 terms nest ⌈log₂ 130⌉ − 1 deep");
        for i in 0..130 {
            assert_eq!(
                text.matches(&format!("t{i})")).count() + text.matches(&format!("t{i} ")).count(),
                1
            );
        }
    }

    /// p.a·p.b·cos q + 2·p.a·p.b·cos q + p.c·cos(p.d)·dq + p.c becomes
    /// k0·cos q + k1·dq + k2 with k0 = 3·p.a·p.b, k1 = p.c·cos(p.d), k2 = p.c.
    #[test]
    fn factored_terms_group_by_state_monomial() {
        let mut a = Arena::new();
        let (pa, pb, pc, pd) = (a.sym("p.a"), a.sym("p.b"), a.sym("p.c"), a.sym("p.d"));
        let (q, dq) = (a.sym("q[0]"), a.sym("dq[0]"));
        let cq = a.cos(q);
        let ab = a.mul(pa, pb);
        let t1 = a.mul(ab, cq);
        let t2 = a.scale(Q::int(2), t1);
        let cd = a.cos(pd);
        let ccd = a.mul(pc, cd);
        let t3 = a.mul(ccd, dq);
        let e12 = a.add(t1, t2);
        let e123 = a.add(e12, t3);
        let e = a.add(e123, pc);
        let groups = factor_output(&a, e);
        assert_eq!(
            groups.len(),
            3,
            "{:?}",
            groups.iter().map(|g| &g.0).collect::<Vec<_>>()
        );
        let coef = |state: Vec<(Id, i32)>| -> ParamPoly {
            groups
                .iter()
                .find(|g| g.0 == state)
                .expect("group")
                .1
                .clone()
        };
        let mut ab_f = vec![(pa, 1), (pb, 1)];
        ab_f.sort();
        assert_eq!(coef(vec![(cq, 1)]), vec![(Q::int(3), ab_f)]);
        let mut c_f = vec![(pc, 1), (cd, 1)];
        c_f.sort();
        assert_eq!(coef(vec![(dq, 1)]), vec![(Q::int(1), c_f)]);
        assert_eq!(coef(vec![]), vec![(Q::int(1), vec![(pc, 1)])]);
        // Emitted: three products, the constant table holds the three polynomials.
        let mut table = ConstTable::default();
        let text = factored_body(
            &a,
            &[Output {
                place: "x".into(),
                expr: e,
            }],
            "",
            &mut table,
        );
        assert_eq!(table.len(), 3, "{text}");
        assert_eq!(text.matches("k.0[").count(), 3, "{text}");
    }
}
