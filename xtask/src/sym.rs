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

use std::collections::HashMap;
use std::fmt;

/// An exact rational number `num/den`, `den > 0`, in lowest terms.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Q {
    num: i128,
    den: i128,
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Q {
    pub(crate) const ZERO: Q = Q { num: 0, den: 1 };
    pub(crate) const ONE: Q = Q { num: 1, den: 1 };
    pub(crate) const HALF: Q = Q { num: 1, den: 2 };

    /// `num/den`; panics on a zero denominator (a bug in a model description).
    pub(crate) fn new(num: i128, den: i128) -> Q {
        assert!(den != 0, "rational with zero denominator");
        let g = gcd(num, den).max(1);
        let s = if den < 0 { -1 } else { 1 };
        Q {
            num: s * num / g,
            den: s * den / g,
        }
    }
    pub(crate) fn int(n: i128) -> Q {
        Q { num: n, den: 1 }
    }
    pub(crate) fn is_zero(self) -> bool {
        self.num == 0
    }
    pub(crate) fn is_one(self) -> bool {
        self.num == 1 && self.den == 1
    }
    pub(crate) fn is_negative(self) -> bool {
        self.num < 0
    }
    pub(crate) fn neg(self) -> Q {
        Q {
            num: -self.num,
            den: self.den,
        }
    }
    pub(crate) fn abs(self) -> Q {
        Q {
            num: self.num.abs(),
            den: self.den,
        }
    }
    pub(crate) fn add(self, o: Q) -> Q {
        let num = self
            .num
            .checked_mul(o.den)
            .and_then(|a| o.num.checked_mul(self.den).and_then(|b| a.checked_add(b)))
            .expect("rational overflow");
        Q::new(num, self.den.checked_mul(o.den).expect("rational overflow"))
    }
    pub(crate) fn mul(self, o: Q) -> Q {
        // Cross-reduce first to keep numbers small.
        let g1 = gcd(self.num, o.den).max(1);
        let g2 = gcd(o.num, self.den).max(1);
        let num = (self.num / g1)
            .checked_mul(o.num / g2)
            .expect("rational overflow");
        let den = (self.den / g2)
            .checked_mul(o.den / g1)
            .expect("rational overflow");
        Q::new(num, den)
    }
    pub(crate) fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }
    /// The coefficient as a Rust `f64` literal that round-trips exactly where possible.
    pub(crate) fn literal(self) -> String {
        if self.den == 1 {
            format!("{}.0", self.num)
        } else {
            let v = self.to_f64();
            let s = format!("{v:?}");
            if s.contains('.') || s.contains('e') {
                s
            } else {
                format!("{s}.0")
            }
        }
    }
}

impl fmt::Debug for Q {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// Index of a node in the [`Arena`].
pub(crate) type Id = u32;

/// Index of a symbol in the [`Arena`]'s symbol table.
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

/// One term of a trigonometric polynomial in working (decoded) form.
#[derive(Clone, Debug)]
struct Term {
    coef: Q,
    /// Symbol node ids with exponents, sorted by id.
    syms: Vec<(Id, i32)>,
    /// Optional trigonometric factor: function and argument node.
    trig: Option<(Trig, Id)>,
}

/// The hash-consed expression store.
#[derive(Default)]
pub(crate) struct Arena {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    symbols: Vec<String>,
    symbol_nodes: HashMap<String, Id>,
    diff_memo: HashMap<(Id, Id), Id>,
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

    fn intern(&mut self, n: Node) -> Id {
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

    fn decode(&self, id: Id) -> (Q, Vec<Term>) {
        match self.node(id) {
            Node::Num(q) => (*q, Vec::new()),
            Node::Sum(c, terms) => (
                *c,
                terms.iter().map(|&(t, k)| self.decode_term(t, k)).collect(),
            ),
            _ => (Q::ZERO, vec![self.decode_term(id, Q::ONE)]),
        }
    }

    fn decode_term(&self, id: Id, coef: Q) -> Term {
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

    fn encode_mono(&mut self, t: &Term) -> Option<Id> {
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
    fn encode(&mut self, mut c: Q, terms: Vec<Term>) -> Id {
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

    // ---- differentiation -------------------------------------------------------------------

    /// ∂e/∂s for a symbol node `s`, memoised.
    pub(crate) fn diff(&mut self, e: Id, s: Id) -> Id {
        if let Some(&d) = self.diff_memo.get(&(e, s)) {
            return d;
        }
        let d = match self.node(e).clone() {
            Node::Num(_) => self.zero(),
            Node::Sym(_) => {
                if e == s {
                    self.one()
                } else {
                    self.zero()
                }
            }
            Node::Trig(k, a) => {
                let da = self.diff(a, s);
                if self.is_zero(da) {
                    self.zero()
                } else {
                    let f = match k {
                        Trig::Sin => self.cos(a),
                        Trig::Cos => {
                            let sn = self.sin(a);
                            self.neg(sn)
                        }
                    };
                    self.mul(f, da)
                }
            }
            Node::Mono(fs) => {
                let mut parts = Vec::new();
                for (i, &(f, ex)) in fs.iter().enumerate() {
                    let df = self.diff(f, s);
                    if self.is_zero(df) {
                        continue;
                    }
                    let mut rest = Vec::with_capacity(fs.len());
                    for (j, &(g, eg)) in fs.iter().enumerate() {
                        let exp = if i == j { eg - 1 } else { eg };
                        rest.push(self.pow(g, exp));
                    }
                    rest.push(df);
                    rest.push(self.int(ex as i128));
                    parts.push(self.product(&rest));
                }
                self.sum(&parts)
            }
            Node::Sum(_, terms) => {
                let mut parts = Vec::new();
                for (t, k) in terms {
                    let dt = self.diff(t, s);
                    parts.push(self.scale(k, dt));
                }
                self.sum(&parts)
            }
        };
        self.diff_memo.insert((e, s), d);
        d
    }

    /// `f^e` for a symbol or trigonometric factor (trigonometric powers go through products).
    fn pow(&mut self, f: Id, e: i32) -> Id {
        match e {
            0 => self.one(),
            1 => f,
            _ => match self.node(f) {
                Node::Sym(_) => self.intern(Node::Mono(vec![(f, e)])),
                _ => {
                    assert!(
                        e > 0,
                        "negative powers of trigonometric factors are not supported"
                    );
                    let mut acc = f;
                    for _ in 1..e {
                        acc = self.mul(acc, f);
                    }
                    acc
                }
            },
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

enum TrigValue {
    Const(Q),
    Factor(Trig, Id),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rationals_reduce() {
        assert_eq!(Q::new(2, -4), Q::new(-1, 2));
        assert_eq!(Q::new(1, 3).add(Q::new(1, 6)), Q::HALF);
        assert_eq!(Q::new(2, 3).mul(Q::new(3, 4)), Q::HALF);
        assert_eq!(Q::HALF.literal(), "0.5");
        assert_eq!(Q::int(-3).literal(), "-3.0");
    }

    #[test]
    fn hash_consing_shares_equal_expressions() {
        let mut a = Arena::new();
        let x = a.sym("x");
        let y = a.sym("y");
        let e1 = a.add(x, y);
        let e2 = a.add(y, x);
        assert_eq!(e1, e2);
        let p1 = a.mul(e1, x);
        let p2 = a.mul(x, e2);
        assert_eq!(p1, p2);
    }

    #[test]
    fn trig_identities_collapse() {
        let mut a = Arena::new();
        let x = a.sym("x");
        let y = a.sym("y");
        let (sx, cx, sy, cy) = (a.sin(x), a.cos(x), a.sin(y), a.cos(y));
        // sin x sin y + cos x cos y = cos(x − y)
        let l = {
            let p = a.mul(sx, sy);
            let q = a.mul(cx, cy);
            a.add(p, q)
        };
        let xmy = a.sub(x, y);
        let r = a.cos(xmy);
        assert_eq!(l, r);
        // sin² + cos² = 1
        let s2 = a.mul(sx, sx);
        let c2 = a.mul(cx, cx);
        let one = a.add(s2, c2);
        assert_eq!(a.as_const(one), Some(Q::ONE));
        // sin(−x) = −sin x
        let mx = a.neg(x);
        let smx = a.sin(mx);
        let nsx = a.neg(sx);
        assert_eq!(smx, nsx);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let mut a = Arena::new();
        let x = a.sym("x");
        let y = a.sym("y");
        let xy = a.add(x, y);
        let s = a.sin(xy);
        let c = a.cos(x);
        let x2 = a.mul(x, x);
        let e = {
            let t = a.mul(s, c);
            let t = a.mul(t, x2);
            a.add(t, y)
        };
        let de = a.diff(e, x);
        let f = |a: &Arena, id: Id, xv: f64| a.eval(id, &|n: &str| if n == "x" { xv } else { 0.7 });
        let x0 = 0.3;
        let h = 1e-6;
        let fd = (f(&a, e, x0 + h) - f(&a, e, x0 - h)) / (2.0 * h);
        assert!(
            (f(&a, de, x0) - fd).abs() < 1e-8,
            "{} vs {}",
            f(&a, de, x0),
            fd
        );
        // memoised: same id twice
        assert_eq!(a.diff(e, x), de);
    }
}
