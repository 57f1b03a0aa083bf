//! The emitter: counts the uses of each node, names the shared ones and the trigonometric
//! factors, and writes an expression as Rust text; plain function bodies.

use super::params::{ConstTable, is_param_symbol};
use super::sum::balanced_sum;
use crate::sym::{Arena, Id, Node, Q, Trig};
use std::collections::{BTreeSet, HashMap};
use std::fmt::Write;

/// Where a function body takes the sines and cosines of the joint coordinates from.
pub(crate) enum JointTrig<'a> {
    /// It computes them itself (`q[i].sin_cos()`).
    Own,
    /// It reads them from the caller's `t: &JointTrig<N>` (`t.sin[i]`, `t.cos[i]`), recording
    /// which joints it reads, so that the function computing its own can compute only those.
    Shared(&'a mut BTreeSet<usize>),
}

/// One output of a function: the Rust place it is written to and its expression.
pub(crate) struct Output {
    pub place: String,
    pub expr: Id,
}

pub(super) struct Emitter<'a> {
    pub(super) a: &'a Arena,
    pub(super) uses: HashMap<Id, usize>,
    pub(super) names: HashMap<Id, String>,
    pub(super) lines: Vec<String>,
    /// Trigonometric arguments whose sine or cosine is used: arg -> (sin used, cos used).
    pub(super) trig_args: HashMap<Id, (bool, bool)>,
    /// Sine and cosine names of the angles built so far, keyed by their terms.
    pub(super) angles: HashMap<Vec<(Id, i8)>, (String, String)>,
    /// The parameter-only constants of a factored function (`k.0[i]`).
    pub(super) table: Option<ConstTable>,
    /// Read the sine and cosine of a parameter from `table` instead of computing them on
    /// every call.
    pub(super) param_trig: bool,
    /// Prefix of the names of shared subexpressions (several output groups in one function).
    pub(super) prefix: String,
    /// Read the joints' sines and cosines from `t` (a `JointTrig`) instead of computing them.
    pub(super) shared_trig: bool,
    /// The joints whose sine and cosine were read from `t`.
    pub(super) joints: BTreeSet<usize>,
}

/// The joint index `i` of the symbol `q[i]`, if `id` is one.
fn joint_index(a: &Arena, id: Id) -> Option<usize> {
    match a.node(id) {
        Node::Sym(s) => a
            .symbol_name(*s)
            .strip_prefix("q[")
            .and_then(|r| r.strip_suffix(']'))
            .and_then(|i| i.parse().ok()),
        _ => None,
    }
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
    pub(super) fn new(a: &'a Arena) -> Self {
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
            shared_trig: false,
            joints: BTreeSet::new(),
        }
    }

    /// Set where the joints' sines and cosines come from.
    pub(super) fn with_joint_trig(mut self, trig: &JointTrig<'_>) -> Self {
        self.shared_trig = matches!(trig, JointTrig::Shared(_));
        self
    }

    /// Hand the joints read from `t` to `trig`.
    pub(super) fn record_joints(&mut self, trig: &mut JointTrig<'_>) {
        if let JointTrig::Shared(used) = trig {
            used.extend(std::mem::take(&mut self.joints));
        }
    }

    /// The function body: the `let` lines emitted so far, then `assigns`, each indented.
    pub(super) fn finish(&self, assigns: &[String], indent: &str) -> String {
        let mut s = String::new();
        for l in self.lines.iter().chain(assigns) {
            let _ = writeln!(s, "{indent}{l}");
        }
        s
    }

    pub(super) fn count(&mut self, id: Id) {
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
    pub(super) fn expr(&mut self, id: Id) -> String {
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
                        "let ({s_name}, {c_name}) = crate::sin_cos({arg_text});"
                    ));
                } else if s_used {
                    self.lines
                        .push(format!("let {s_name} = crate::sin_cos({arg_text}).0;"));
                } else {
                    self.lines
                        .push(format!("let {c_name} = crate::sin_cos({arg_text}).1;"));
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
    pub(super) fn factor(&mut self, id: Id) -> String {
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
            [(v, 1)] if self.shared_trig && joint_index(self.a, v).is_some() => {
                let i = joint_index(self.a, v).expect("checked");
                self.joints.insert(i);
                format!("(t.sin[{i}], t.cos[{i}])")
            }
            [(v, 1)] => format!("crate::sin_cos({})", self.expr(v)),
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
    body_with(a, outputs, indent, JointTrig::Own, None)
}

/// [`body`] with the joints' sines and cosines from `trig`, and, with a `table`, the
/// parameters' own sines and cosines read from it (the function receives `k: &Constants`).
pub(crate) fn body_with(
    a: &Arena,
    outputs: &[Output],
    indent: &str,
    mut trig: JointTrig<'_>,
    mut table: Option<&mut ConstTable>,
) -> String {
    let mut em = Emitter::new(a).with_joint_trig(&trig);
    if let Some(t) = table.as_deref_mut() {
        em.table = Some(std::mem::take(t));
        em.param_trig = true;
    }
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
    if let Some(t) = table {
        *t = em.table.take().expect("set above");
    }
    em.record_joints(&mut trig);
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
