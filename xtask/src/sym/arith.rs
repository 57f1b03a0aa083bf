//! Arithmetic on expressions: sums, scaling, expanded products with product-to-sum rewriting
//! of trigonometric pairs, and sign-normalised sines and cosines.

use super::arena::{Arena, Term};
use super::node::{Id, Node, Trig};
use super::rational::Q;

impl Arena {
    // ---- arithmetic ------------------------------------------------------------------------

    pub(crate) fn add(&mut self, a: Id, b: Id) -> Id {
        let (ca, mut ta) = self.decode(a);
        let (cb, tb) = self.decode(b);
        ta.extend(tb);
        self.encode(ca.add(cb), ta)
    }

    pub(crate) fn sum(&mut self, items: &[Id]) -> Id {
        let mut c = Q::ZERO;
        let mut all = Vec::new();
        for &i in items {
            let (ci, ti) = self.decode(i);
            c = c.add(ci);
            all.extend(ti);
        }
        self.encode(c, all)
    }

    pub(crate) fn scale(&mut self, k: Q, a: Id) -> Id {
        let (c, mut t) = self.decode(a);
        for term in &mut t {
            term.coef = term.coef.mul(k);
        }
        self.encode(c.mul(k), t)
    }

    pub(crate) fn neg(&mut self, a: Id) -> Id {
        self.scale(Q::int(-1), a)
    }

    pub(crate) fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// Product, fully expanded, with product-to-sum rewriting of trigonometric pairs.
    pub(crate) fn mul(&mut self, a: Id, b: Id) -> Id {
        let (ca, ta) = self.decode(a);
        let (cb, tb) = self.decode(b);
        let mut out: Vec<Term> = Vec::new();
        let c = ca.mul(cb);
        if !cb.is_zero() {
            out.extend(ta.iter().cloned().map(|mut t| {
                t.coef = t.coef.mul(cb);
                t
            }));
        }
        if !ca.is_zero() {
            out.extend(tb.iter().cloned().map(|mut t| {
                t.coef = t.coef.mul(ca);
                t
            }));
        }
        for x in &ta {
            for y in &tb {
                self.mul_terms(x, y, &mut out);
            }
        }
        self.encode(c, out)
    }

    pub(crate) fn product(&mut self, items: &[Id]) -> Id {
        let mut acc = self.one();
        for &i in items {
            acc = self.mul(acc, i);
        }
        acc
    }

    fn mul_terms(&mut self, x: &Term, y: &Term, out: &mut Vec<Term>) {
        let coef = x.coef.mul(y.coef);
        let mut syms = x.syms.clone();
        for &(s, e) in &y.syms {
            match syms.iter_mut().find(|(t, _)| *t == s) {
                Some((_, te)) => *te += e,
                None => syms.push((s, e)),
            }
        }
        syms.retain(|&(_, e)| e != 0);
        syms.sort_unstable();
        match (x.trig, y.trig) {
            (None, t) | (t, None) => out.push(Term {
                coef,
                syms,
                trig: t,
            }),
            (Some((k1, a1)), Some((k2, a2))) => {
                // Product-to-sum: every term keeps at most one trigonometric factor.
                let plus = self.add(a1, a2);
                let minus = self.sub(a1, a2);
                let half = coef.mul(Q::HALF);
                let parts: [(Trig, Id, Q); 2] = match (k1, k2) {
                    // sin a sin b = ½[cos(a−b) − cos(a+b)]
                    (Trig::Sin, Trig::Sin) => {
                        [(Trig::Cos, minus, half), (Trig::Cos, plus, half.neg())]
                    }
                    // cos a cos b = ½[cos(a−b) + cos(a+b)]
                    (Trig::Cos, Trig::Cos) => [(Trig::Cos, minus, half), (Trig::Cos, plus, half)],
                    // sin a cos b = ½[sin(a+b) + sin(a−b)]
                    (Trig::Sin, Trig::Cos) => [(Trig::Sin, plus, half), (Trig::Sin, minus, half)],
                    // cos a sin b = ½[sin(a+b) − sin(a−b)]
                    (Trig::Cos, Trig::Sin) => {
                        [(Trig::Sin, plus, half), (Trig::Sin, minus, half.neg())]
                    }
                };
                for (k, arg, c) in parts {
                    let (sign, value) = self.trig_value(k, arg);
                    match value {
                        TrigValue::Const(v) => out.push(Term {
                            coef: c.mul(sign).mul(v),
                            syms: syms.clone(),
                            trig: None,
                        }),
                        TrigValue::Factor(k, a) => out.push(Term {
                            coef: c.mul(sign),
                            syms: syms.clone(),
                            trig: Some((k, a)),
                        }),
                    }
                }
            }
        }
    }

    /// Evaluate `k(arg)` into a sign and either a constant (argument zero) or a normalised factor.
    fn trig_value(&mut self, k: Trig, arg: Id) -> (Q, TrigValue) {
        let (c, terms) = self.decode(arg);
        assert!(
            terms
                .iter()
                .all(|t| t.trig.is_none() && t.syms.len() == 1 && t.syms[0].1 == 1),
            "trigonometric arguments must be linear forms in the symbols"
        );
        if terms.is_empty() {
            assert!(
                c.is_zero(),
                "trigonometric functions of non-zero constants are not supported"
            );
            return match k {
                Trig::Sin => (Q::ONE, TrigValue::Const(Q::ZERO)),
                Trig::Cos => (Q::ONE, TrigValue::Const(Q::ONE)),
            };
        }
        // Sign normalisation: the term with the smallest node id gets a positive coefficient.
        let lead = terms
            .iter()
            .min_by_key(|t| t.syms[0].0)
            .map(|t| t.coef)
            .unwrap_or(Q::ONE);
        if lead.is_negative() {
            let flipped = self.neg(arg);
            let sign = if k == Trig::Sin { Q::int(-1) } else { Q::ONE };
            (sign, TrigValue::Factor(k, flipped))
        } else {
            (Q::ONE, TrigValue::Factor(k, arg))
        }
    }

    pub(crate) fn trig(&mut self, k: Trig, arg: Id) -> Id {
        let (sign, v) = self.trig_value(k, arg);
        match v {
            TrigValue::Const(c) => self.num(sign.mul(c)),
            TrigValue::Factor(k, a) => {
                let t = self.intern(Node::Trig(k, a));
                self.scale(sign, t)
            }
        }
    }
    pub(crate) fn sin(&mut self, arg: Id) -> Id {
        self.trig(Trig::Sin, arg)
    }
    pub(crate) fn cos(&mut self, arg: Id) -> Id {
        self.trig(Trig::Cos, arg)
    }
}

enum TrigValue {
    Const(Q),
    Factor(Trig, Id),
}
