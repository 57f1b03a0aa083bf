//! Emission of straight-line Rust from the expression DAG.
//!
//! Within one function every node that is used more than once, and every trigonometric factor,
//! becomes a `let`; `sin` and `cos` of the same argument are computed together with
//! `sin_cos()`. Everything else is inlined. The traversal order depends only on the order of the
//! outputs and on node ids, so the text is deterministic.

use crate::sym::{Arena, Id, Node, Trig};
use std::collections::HashMap;
use std::fmt::Write;

/// One output of a function: the Rust place it is written to and its expression.
pub struct Output {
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
                let (s_used, c_used) = self.trig_args[&arg];
                let arg_text = self.expr(arg);
                let s_name = format!("s{arg}");
                let c_name = format!("c{arg}");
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
                let mut s = String::new();
                if !c.is_zero() {
                    s.push_str(&c.literal());
                }
                for (t, k) in ts {
                    let body = self.factor(t);
                    let (neg, mag) = (k.is_negative(), k.abs());
                    let term = if mag.is_one() {
                        body
                    } else {
                        format!("{} * {body}", mag.literal())
                    };
                    if s.is_empty() {
                        if neg {
                            s.push('-');
                        }
                        s.push_str(&term);
                    } else {
                        s.push_str(if neg { " - " } else { " + " });
                        s.push_str(&term);
                    }
                }
                s
            }
        };
        if self.needs_let(id) {
            let name = format!("x{id}");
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

    fn find_trig(&self, k: Trig, arg: Id) -> Option<Id> {
        self.a
            .lookup(&Node::Trig(k, arg))
            .filter(|i| self.uses.contains_key(i))
    }
}

/// The body of a function computing `outputs`: `let` lines, then one assignment per output
/// (`place = expr;`), zero outputs skipped (the caller starts from zeros).
pub fn body(a: &Arena, outputs: &[Output], indent: &str) -> String {
    let mut em = Emitter {
        a,
        uses: HashMap::new(),
        names: HashMap::new(),
        lines: Vec::new(),
        trig_args: HashMap::new(),
    };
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
    let mut s = String::new();
    for l in em.lines.iter().chain(assigns.iter()) {
        let _ = writeln!(s, "{indent}{l}");
    }
    s
}

/// A single scalar expression as a function body returning it.
pub fn scalar_body(a: &Arena, e: Id, indent: &str) -> String {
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
