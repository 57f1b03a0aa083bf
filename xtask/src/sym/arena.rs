//! The hash-consed expression store: interning, and the decoding of nodes into working form
//! and their encoding back into canonical nodes.

use super::node::{Id, Node, Sym, Trig};
use super::rational::Q;
use std::collections::HashMap;

/// One term of a trigonometric polynomial in working (decoded) form.
#[derive(Clone, Debug)]
pub(super) struct Term {
    pub(super) coef: Q,
    /// Symbol node ids with exponents, sorted by id.
    pub(super) syms: Vec<(Id, i32)>,
    /// Optional trigonometric factor: function and argument node.
    pub(super) trig: Option<(Trig, Id)>,
}

/// The hash-consed expression store.
#[derive(Default)]
pub(crate) struct Arena {
    pub(super) nodes: Vec<Node>,
    pub(super) index: HashMap<Node, Id>,
    pub(super) symbols: Vec<String>,
    pub(super) symbol_nodes: HashMap<String, Id>,
    pub(super) diff_memo: HashMap<(Id, Id), Id>,
}

impl Arena {
    pub(crate) fn new() -> Arena {
        Arena::default()
    }

    pub(crate) fn node(&self, id: Id) -> &Node {
        &self.nodes[id as usize]
    }

    pub(crate) fn symbol_name(&self, s: Sym) -> &str {
        &self.symbols[s as usize]
    }

    pub(super) fn intern(&mut self, n: Node) -> Id {
        if let Some(&id) = self.index.get(&n) {
            return id;
        }
        let id = self.nodes.len() as Id;
        self.nodes.push(n.clone());
        self.index.insert(n, id);
        id
    }

    /// The symbol called `name` (created on first use).
    pub(crate) fn sym(&mut self, name: &str) -> Id {
        if let Some(&id) = self.symbol_nodes.get(name) {
            return id;
        }
        let s = self.symbols.len() as Sym;
        self.symbols.push(name.to_string());
        let id = self.intern(Node::Sym(s));
        self.symbol_nodes.insert(name.to_string(), id);
        id
    }

    pub(crate) fn num(&mut self, q: Q) -> Id {
        self.intern(Node::Num(q))
    }
    pub(crate) fn int(&mut self, n: i128) -> Id {
        self.num(Q::int(n))
    }
    pub(crate) fn zero(&mut self) -> Id {
        self.num(Q::ZERO)
    }
    pub(crate) fn one(&mut self) -> Id {
        self.num(Q::ONE)
    }

    /// The constant value of `id`, if it is a number.
    pub(crate) fn as_const(&self, id: Id) -> Option<Q> {
        match self.node(id) {
            Node::Num(q) => Some(*q),
            _ => None,
        }
    }

    pub(crate) fn is_zero(&self, id: Id) -> bool {
        self.as_const(id).is_some_and(Q::is_zero)
    }

    // ---- decoding into working form ------------------------------------------------------

    pub(super) fn decode(&self, id: Id) -> (Q, Vec<Term>) {
        match self.node(id) {
            Node::Num(q) => (*q, Vec::new()),
            Node::Sum(c, terms) => (
                *c,
                terms.iter().map(|&(t, k)| self.decode_term(t, k)).collect(),
            ),
            _ => (Q::ZERO, vec![self.decode_term(id, Q::ONE)]),
        }
    }

    pub(super) fn decode_term(&self, id: Id, coef: Q) -> Term {
        let mut t = Term {
            coef,
            syms: Vec::new(),
            trig: None,
        };
        let push = |f: Id, e: i32, t: &mut Term| match self.node(f) {
            Node::Sym(_) => t.syms.push((f, e)),
            Node::Trig(k, a) => {
                debug_assert_eq!(e, 1);
                t.trig = Some((*k, *a));
            }
            other => unreachable!("bad monomial factor {other:?}"),
        };
        match self.node(id) {
            Node::Mono(fs) => {
                for &(f, e) in fs {
                    push(f, e, &mut t);
                }
            }
            _ => push(id, 1, &mut t),
        }
        t
    }

    // ---- encoding back into canonical nodes ----------------------------------------------

    pub(super) fn encode_mono(&mut self, t: &Term) -> Option<Id> {
        let mut fs: Vec<(Id, i32)> = t.syms.clone();
        if let Some((k, a)) = t.trig {
            let trig = self.intern(Node::Trig(k, a));
            fs.push((trig, 1));
        }
        fs.sort_unstable();
        match fs.as_slice() {
            [] => None,
            [(f, 1)] => Some(*f),
            _ => Some(self.intern(Node::Mono(fs))),
        }
    }

    /// Canonicalise a constant plus a list of terms into a node.
    pub(super) fn encode(&mut self, mut c: Q, terms: Vec<Term>) -> Id {
        let mut acc: Vec<(Id, Q)> = Vec::with_capacity(terms.len());
        for t in terms {
            if t.coef.is_zero() {
                continue;
            }
            match self.encode_mono(&t) {
                None => c = c.add(t.coef),
                Some(m) => acc.push((m, t.coef)),
            }
        }
        acc.sort_unstable_by_key(|&(m, _)| m);
        let mut merged: Vec<(Id, Q)> = Vec::with_capacity(acc.len());
        for (m, k) in acc {
            match merged.last_mut() {
                Some((lm, lk)) if *lm == m => *lk = lk.add(k),
                _ => merged.push((m, k)),
            }
        }
        merged.retain(|(_, k)| !k.is_zero());
        match (c.is_zero(), merged.as_slice()) {
            (_, []) => self.num(c),
            (true, [(m, k)]) if k.is_one() => *m,
            _ => self.intern(Node::Sum(c, merged)),
        }
    }

    // ---- numeric evaluation (self-checks) --------------------------------------------------

    /// Evaluate with `value(symbol name)` (self-checks).
    #[cfg(test)]
    pub(crate) fn eval(&self, e: Id, value: &dyn Fn(&str) -> f64) -> f64 {
        match self.node(e) {
            Node::Num(q) => q.to_f64(),
            Node::Sym(s) => value(self.symbol_name(*s)),
            Node::Trig(Trig::Sin, a) => self.eval(*a, value).sin(),
            Node::Trig(Trig::Cos, a) => self.eval(*a, value).cos(),
            Node::Mono(fs) => fs
                .iter()
                .map(|&(f, x)| self.eval(f, value).powi(x))
                .product(),
            Node::Sum(c, ts) => {
                c.to_f64()
                    + ts.iter()
                        .map(|&(t, k)| k.to_f64() * self.eval(t, value))
                        .sum::<f64>()
            }
        }
    }

    /// The id of `n` if it is stored.
    pub(crate) fn lookup(&self, n: &Node) -> Option<Id> {
        self.index.get(n).copied()
    }

    /// Number of nodes stored.
    #[allow(dead_code)]
    pub(crate) fn len(&self) -> usize {
        self.nodes.len()
    }
}
