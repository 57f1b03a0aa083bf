//! Forward-mode hyper-dual numbers: exact first and mixed second derivatives.

use super::*;

/// `re + e1·ε1 + e2·ε2 + e12·ε1ε2` with ε1² = ε2² = 0. Seeding ε1 along one input direction and
/// ε2 along another yields, for any smooth f built from these operations, the value, both
/// directional derivatives and the mixed second derivative exactly (to rounding).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HyperDual {
    pub(crate) re: f64,
    pub(crate) e1: f64,
    pub(crate) e2: f64,
    pub(crate) e12: f64,
}

impl Add for HyperDual {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        HyperDual {
            re: self.re + o.re,
            e1: self.e1 + o.e1,
            e2: self.e2 + o.e2,
            e12: self.e12 + o.e12,
        }
    }
}

impl Sub for HyperDual {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl Neg for HyperDual {
    type Output = Self;
    fn neg(self) -> Self {
        HyperDual {
            re: -self.re,
            e1: -self.e1,
            e2: -self.e2,
            e12: -self.e12,
        }
    }
}

impl Mul for HyperDual {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        HyperDual {
            re: self.re * o.re,
            e1: self.re * o.e1 + self.e1 * o.re,
            e2: self.re * o.e2 + self.e2 * o.re,
            e12: self.re * o.e12 + self.e1 * o.e2 + self.e2 * o.e1 + self.e12 * o.re,
        }
    }
}

impl Mul<f64> for HyperDual {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        HyperDual {
            re: self.re * k,
            e1: self.e1 * k,
            e2: self.e2 * k,
            e12: self.e12 * k,
        }
    }
}

impl HyperDual {
    /// f(x) for f with value f0, slope f1 and curvature f2 at x.re: the chain rule to second
    /// order, f(x)_12 = f′·x_12 + f″·x_1·x_2.
    pub(crate) fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        HyperDual {
            re: f0,
            e1: f1 * self.e1,
            e2: f1 * self.e2,
            e12: f1 * self.e12 + f2 * self.e1 * self.e2,
        }
    }
}

/// The arithmetic the kinematics needs; implemented by `f64` (plain values) and [`HyperDual`].
pub(crate) trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Neg<Output = Self>
{
    fn cst(v: f64) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
}

impl Scalar for f64 {
    fn cst(v: f64) -> Self {
        v
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
}

impl Scalar for HyperDual {
    fn cst(v: f64) -> Self {
        HyperDual {
            re: v,
            e1: 0.0,
            e2: 0.0,
            e12: 0.0,
        }
    }
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c, -s)
    }
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s, -c)
    }
}

/// A planar vector over any scalar.
#[derive(Clone, Copy, Debug)]
pub(crate) struct V2<S> {
    pub(crate) x: S,
    pub(crate) y: S,
}

impl<S: Scalar> Add for V2<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        V2 {
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
}

impl<S: Scalar> Sub for V2<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        V2 {
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
}

impl<S: Scalar> Mul<f64> for V2<S> {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        V2 {
            x: self.x * k,
            y: self.y * k,
        }
    }
}

pub(crate) fn v2<S: Scalar>(x: f64, y: f64) -> V2<S> {
    V2 {
        x: S::cst(x),
        y: S::cst(y),
    }
}
