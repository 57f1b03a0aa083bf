//! Exact rational coefficients.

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
