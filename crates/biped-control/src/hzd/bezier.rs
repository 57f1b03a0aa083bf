//! Vector-valued Bézier curves in the phase variable s: the mean commanded motion h_cM(s) of
//! Martin & Gregg (2016), paper eq. 8 (docs/variability.md).
//!
//! # The curve
//!
//! A Bézier curve of order n with M outputs is
//!
//! ```text
//! b(s) = Σ_{k=0..n} α_k · C(n, k) · s^k · (1 − s)^(n − k),      0 ≤ s ≤ 1,
//! ```
//!
//! with coefficients (control points) α_k ∈ ℝᴹ. In the paper n = 5 and M = 5 (one output per
//! actuated joint q2…q6), so α is a 5 × 6 matrix whose k-th column is α_k.
//!
//! **Coefficient convention, bluntly:** `coefficients()[k]` is α_k, the k-th control point, with
//! k counted from the start of the step. Hence
//!
//! * b(0) = α₀ and b(1) = αₙ;
//! * b′(0) = n (α₁ − α₀) and b′(1) = n (αₙ − αₙ₋₁) (derivatives with respect to s);
//! * b″(0) = n (n − 1) (α₂ − 2α₁ + α₀) and b″(1) = n (n − 1) (αₙ − 2αₙ₋₁ + αₙ₋₂).
//!
//! # Hybrid invariance fixes α₀ and α₁
//!
//! For a periodic gait the first two coefficients are not free (docs/variability.md, standard HZD,
//! Westervelt et al. 2003): with the impact and relabelling map Δ, S the relabelling matrix,
//! H0 = [0 I₅] and θ the phase quantity (s = (θ − θ⁺)/(θ⁻ − θ⁺)),
//!
//! ```text
//! α₀ = H0 · S · q⁻,                                 (position: y(q⁺) = 0)
//! α₁ = α₀ + (θ⁻ − θ⁺) / n · H0 q̇⁺ / θ̇⁺,              (velocity: ẏ(q⁺, q̇⁺) = 0)
//! ```
//!
//! where q⁻ is the pre-impact configuration on the constraint surface (its actuated part is
//! H0 q⁻ = αₙ, the unactuated q1⁻ follows from θ⁻) and q̇⁺ the post-impact velocity, obtained
//! from αₙ, αₙ₋₁ (the pre-impact slope) through the impact map. In the paper n = 5, hence its
//! "/5". This module only evaluates curves; the invariance conditions are imposed by the
//! gait-design code.
//!
//! # Outside \[0, 1\]
//!
//! With variability on, the actual s at impact differs from 0 and 1 (docs/control.md: θ⁺, θ⁻ are
//! those of the periodic gait and are not reset). The paper continues the curve "with constant
//! velocity" for s > 1, and we do so, by symmetry, for s < 0 (docs/variability.md):
//!
//! ```text
//! s > 1:  b(1) + b′(1)(s − 1),   b′(1),   0
//! s < 0:  b(0) + b′(0) s,        b′(0),   0
//! ```
//!
//! The extension is C¹ at both ends (value and slope continuous); the second derivative jumps
//! to zero. [`Bezier::eval`] applies it; [`Bezier::eval_polynomial`] does not.
//!
//! # Numerics and allocation
//!
//! Evaluation is by de Casteljau's algorithm (repeated convex combinations, numerically stable
//! for s ∈ \[0, 1\]); the first and second derivatives come out of the same pass, from the last
//! two and three intermediate points. The order is a const generic (`K = n + 1` coefficients),
//! so nothing is allocated: evaluation runs inside the controller on every right-hand-side call.

use nalgebra::{SMatrix, SVector};

/// A Bézier curve in s with `M` outputs and `K` coefficients (order n = K − 1), paper eq. 8.
///
/// See the [module documentation](self) for the coefficient convention, the derivative
/// identities at the end points and the extension outside \[0, 1\].
///
/// ```
/// use biped_control::hzd::bezier::Bezier;
/// use nalgebra::Vector1;
///
/// // Coefficients evenly spaced on a line (α_k = k / n) give b(s) = s.
/// let b = Bezier::<1, 4>::from_coefficients([0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(Vector1::new));
/// let (v, d, dd) = b.eval(0.25);
/// assert!((v[0] - 0.25).abs() < 1e-15 && (d[0] - 1.0).abs() < 1e-14 && dd[0].abs() < 1e-13);
/// // Constant velocity beyond the end.
/// assert!((b.eval(1.5).0[0] - 1.5).abs() < 1e-14);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bezier<const M: usize, const K: usize> {
    coefficients: [SVector<f64, M>; K],
}

/// The paper's order: a fifth-order curve (six coefficients) with `M` outputs (paper eq. 8).
pub type Bezier5<const M: usize> = Bezier<M, 6>;

/// Value, first and second derivative with respect to s, in that order.
pub type Eval<const M: usize> = (SVector<f64, M>, SVector<f64, M>, SVector<f64, M>);

impl<const M: usize, const K: usize> Bezier<M, K> {
    /// Curve with control points `coefficients[k] = α_k` (k = 0 at the start of the step).
    ///
    /// `K` must be at least 1 (checked at compile time).
    pub fn from_coefficients(coefficients: [SVector<f64, M>; K]) -> Self {
        const { assert!(K >= 1, "a Bézier curve needs at least one coefficient") };
        Self { coefficients }
    }

    /// Curve whose k-th coefficient is the k-th column of `alpha` (the paper's M × (n+1) α).
    pub fn from_matrix(alpha: &SMatrix<f64, M, K>) -> Self {
        Self::from_coefficients(std::array::from_fn(|k| alpha.column(k).into_owned()))
    }

    /// The coefficients as the paper's M × (n+1) matrix α (column k is α_k).
    pub fn to_matrix(&self) -> SMatrix<f64, M, K> {
        SMatrix::from_fn(|i, k| self.coefficients[k][i])
    }

    /// The control points α₀ … αₙ.
    pub fn coefficients(&self) -> &[SVector<f64, M>; K] {
        &self.coefficients
    }

    /// Mutable access to the control points (for optimisers and for imposing α₀, α₁).
    pub fn coefficients_mut(&mut self) -> &mut [SVector<f64, M>; K] {
        &mut self.coefficients
    }

    /// The order n = K − 1 (5 in the paper).
    pub const fn order(&self) -> usize {
        K - 1
    }

    /// Value, d/ds and d²/ds² with the constant-velocity extension outside \[0, 1\]
    /// (docs/variability.md): the polynomial inside, `b(1) + b′(1)(s − 1)`, `b′(1)`, 0 for s > 1 and
    /// `b(0) + b′(0) s`, `b′(0)`, 0 for s < 0. A NaN `s` gives NaN values.
    pub fn eval(&self, s: f64) -> Eval<M> {
        if s > 1.0 {
            let (v, d) = self.end();
            (v + d * (s - 1.0), d, SVector::zeros())
        } else if s < 0.0 {
            let (v, d) = self.start();
            (v + d * s, d, SVector::zeros())
        } else {
            self.eval_polynomial(s)
        }
    }

    /// Value, d/ds and d²/ds² of the Bézier polynomial itself, for any s (no extension).
    ///
    /// De Casteljau: the points of level r are convex combinations of those of level r − 1;
    /// with three points left, b″ = n(n−1)(p₂ − 2p₁ + p₀); with two, b′ = n(p₁ − p₀).
    /// Stable for s ∈ \[0, 1\]; outside it the combinations are no longer convex.
    pub fn eval_polynomial(&self, s: f64) -> Eval<M> {
        let n = K - 1;
        let t = 1.0 - s;
        let mut p = self.coefficients;
        let mut d1 = SVector::zeros();
        let mut d2 = SVector::zeros();
        let mut len = K;
        loop {
            if len == 3 {
                d2 = (p[2] - p[1] * 2.0 + p[0]) * ((n * (n - 1)) as f64);
            }
            if len == 2 {
                d1 = (p[1] - p[0]) * (n as f64);
            }
            if len <= 1 {
                break;
            }
            // (1 − s) a + s b, not a + s (b − a): exact at s = 0 and s = 1.
            for i in 0..len - 1 {
                p[i] = p[i] * t + p[i + 1] * s;
            }
            len -= 1;
        }
        (p[0], d1, d2)
    }

    /// b(0) = α₀ and b′(0) = n (α₁ − α₀).
    pub fn start(&self) -> (SVector<f64, M>, SVector<f64, M>) {
        let c = &self.coefficients;
        if K == 1 {
            (c[0], SVector::zeros())
        } else {
            (c[0], (c[1] - c[0]) * ((K - 1) as f64))
        }
    }

    /// b(1) = αₙ and b′(1) = n (αₙ − αₙ₋₁).
    pub fn end(&self) -> (SVector<f64, M>, SVector<f64, M>) {
        let c = &self.coefficients;
        if K == 1 {
            (c[0], SVector::zeros())
        } else {
            (c[K - 1], (c[K - 1] - c[K - 2]) * ((K - 1) as f64))
        }
    }
}

/// The Bernstein basis of order n = K − 1 at s: `[C(n,k) s^k (1 − s)^(n−k)]` for k = 0…n.
///
/// `Σ_k basis[k] · α_k` is [`Bezier::eval_polynomial`]'s value, so a row of these values per
/// sample is the design matrix of a linear least-squares fit of the coefficients to data
/// (docs/control.md, step 1). Computed by the de Casteljau-style recursion
/// B_k^j = (1 − s) B_k^{j−1} + s B_{k−1}^{j−1}, which is stable and sums to 1 up to rounding.
/// No extension is applied outside \[0, 1\].
pub fn bernstein_basis<const K: usize>(s: f64) -> [f64; K] {
    const { assert!(K >= 1, "a Bernstein basis needs at least one function") };
    let t = 1.0 - s;
    let mut b = [0.0; K];
    b[0] = 1.0;
    for j in 1..K {
        for k in (1..=j).rev() {
            b[k] = t * b[k] + s * b[k - 1];
        }
        b[0] *= t;
    }
    b
}
