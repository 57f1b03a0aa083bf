//! Differentiation, memoised per `(node, symbol)`.

use super::arena::Arena;
use super::node::{Id, Node, Trig};

impl Arena {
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
}
