//! Commanded motions h_c(s) for the outputs y = H0 q − h_c(s) (paper eq. 4, 7).

use crate::hzd::bezier::Bezier;
use nalgebra::SVector;

/// h_c(s) with its first and second derivatives in s. Implemented by the mean Bézier motion
/// and, later, by the mean motion plus variability and correction terms.
pub trait CommandedMotion<const M: usize> {
    /// (h_c, ∂h_c/∂s, ∂²h_c/∂s²) at s.
    fn eval(&self, s: f64) -> (SVector<f64, M>, SVector<f64, M>, SVector<f64, M>);

    /// Values of s where h_c is less smooth than elsewhere (∂³h/∂s³ or ∂⁴h/∂s⁴ jumps), in any
    /// order, unused entries +∞: a step restarts its integration there (docs/benchmarks.md).
    /// Default: none.
    fn breakpoints(&self) -> [f64; BREAKPOINTS] {
        [f64::INFINITY; BREAKPOINTS]
    }

    /// Evaluate, until the next call, every piece of h_c as the smooth continuation of the
    /// piece that holds `at` (`Some`), or piece by piece at s itself (`None`, the default).
    /// A step integrates between breakpoints on one piece, so no stage sees a kink
    /// (docs/benchmarks.md). Default: ignored.
    fn set_segment(&mut self, _at: Option<f64>) {}

    /// The part of h_c that depends on the time t since the step began instead of on s
    /// (variability defined in time, docs/variability.md "Clock"): (δ, δ̇, δ̈) at t, so that the
    /// outputs are y = H0 q − h_c(s) − δ(t). `None` (the default): h_c depends on s alone, the
    /// controller is time-invariant.
    fn time_terms(&self, _t: f64) -> Option<Jet<M>> {
        None
    }

    /// Whether [`Self::time_terms`] can return `Some` at all: `false` (the default) lets the
    /// controller leave the time terms out of its hot path at compile time.
    const HAS_TIME_TERMS: bool = false;
}

/// Length of [`CommandedMotion::breakpoints`].
pub const BREAKPOINTS: usize = 4;

impl<const M: usize, const K: usize> CommandedMotion<M> for Bezier<M, K> {
    fn eval(&self, s: f64) -> (SVector<f64, M>, SVector<f64, M>, SVector<f64, M>) {
        Bezier::eval(self, s)
    }
}

impl<const M: usize, T: CommandedMotion<M> + ?Sized> CommandedMotion<M> for &T {
    fn eval(&self, s: f64) -> (SVector<f64, M>, SVector<f64, M>, SVector<f64, M>) {
        (**self).eval(s)
    }
    fn breakpoints(&self) -> [f64; BREAKPOINTS] {
        (**self).breakpoints()
    }
    fn time_terms(&self, t: f64) -> Option<Jet<M>> {
        (**self).time_terms(t)
    }
    const HAS_TIME_TERMS: bool = T::HAS_TIME_TERMS;
}

/// Width in s of the blend that carries the Bézier mean motion into its constant-velocity
/// extension (reconstruction; see [`MeanMotion`]).
pub const EXTENSION_BLEND: f64 = 0.05;

/// The mean motion h_cM as the controller uses it (paper eq. 8, docs/variability.md): the Bézier
/// polynomial on \[0, 1\], continued outside with constant velocity.
///
/// The paper switches to constant velocity at s = 1 (and, by symmetry, s = 0), which makes
/// ∂²h/∂s² jump there. Every step of the periodic gait ends exactly at s = 1 (and starts at
/// s = 0), so the integrator's steps would straddle the jump and its step-size control would
/// grind through it (about half of a step's work). Here ∂²h/∂s² is instead carried to zero over
/// `blend` in s by a cubic Hermite taper matching its value and slope at the end (so h is C³),
/// then the motion is exactly constant-velocity. Inside \[0, 1\] nothing changes; beyond, the
/// velocity settles at a value slightly different from b′(1): a change of the reconstructed
/// extension well below the variability it exists for. `blend = 0` is the paper's switch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeanMotion<const M: usize, const K: usize> {
    /// The Bézier polynomial.
    pub bezier: Bezier<M, K>,
    /// Width of the blend window in s (≥ 0).
    pub blend: f64,
    /// The piece evaluated while a step integrates between breakpoints
    /// ([`CommandedMotion::set_segment`]); `None`: piece by piece at s.
    pub segment: Option<f64>,
}

/// (value, first, second derivative) of an M-vector function.
pub type Jet<const M: usize> = (SVector<f64, M>, SVector<f64, M>, SVector<f64, M>);

impl<const M: usize, const K: usize> MeanMotion<M, K> {
    /// The mean motion with the default blend.
    pub fn new(bezier: Bezier<M, K>) -> Self {
        MeanMotion {
            bezier,
            blend: EXTENSION_BLEND,
            segment: None,
        }
    }

    /// Third derivative of the polynomial at s = 0 (`at_end` false) or s = 1.
    fn third(&self, at_end: bool) -> SVector<f64, M> {
        let a = self.bezier.coefficients();
        let n = K - 1;
        if n < 3 {
            return SVector::zeros();
        }
        let f = (n * (n - 1) * (n - 2)) as f64;
        if at_end {
            (a[n] - a[n - 1] * 3.0 + a[n - 2] * 3.0 - a[n - 3]) * f
        } else {
            (a[3] - a[2] * 3.0 + a[1] * 3.0 - a[0]) * f
        }
    }

    /// `u ≥ 0` beyond an end (`sign` = +1 past s = 1, −1 before s = 0), in the coordinate
    /// u = sign·(s − end): H″ = P(u) with P(0) = c, P′(0) = sign·e, P(w) = P′(w) = 0.
    /// On the piece (blend or constant velocity) that holds `u_at` (`u_at == u`: the piece of
    /// u itself).
    fn outside_on(
        &self,
        u: f64,
        u_at: f64,
        sign: f64,
        (v, d, c): Jet<M>,
        e: SVector<f64, M>,
    ) -> Jet<M> {
        let w = self.blend;
        if w <= 0.0 {
            return (v + d * (sign * u), d, SVector::zeros());
        }
        if u_at > w {
            // Constant velocity: the blend's end values, continued linearly.
            let (h, hp, _) = self.outside_on(w, w, sign, (v, d, c), e);
            return (h + hp * sign * (u - w), hp, SVector::zeros());
        }
        let es = e * (sign * w);
        let t = if u_at == u { (u / w).min(1.0) } else { u / w };
        // Hermite basis h00 = 2t³ − 3t² + 1, h10 = t³ − 2t² + t and their first two integrals.
        let (h00, h10) = (
            2.0 * t.powi(3) - 3.0 * t * t + 1.0,
            t.powi(3) - 2.0 * t * t + t,
        );
        let (i00, i10) = (
            t.powi(4) / 2.0 - t.powi(3) + t,
            t.powi(4) / 4.0 - 2.0 * t.powi(3) / 3.0 + t * t / 2.0,
        );
        let (j00, j10) = (
            t.powi(5) / 10.0 - t.powi(4) / 4.0 + t * t / 2.0,
            t.powi(5) / 20.0 - t.powi(4) / 6.0 + t.powi(3) / 6.0,
        );
        let hpp = c * h00 + es * h10;
        let hp = d * sign + (c * i00 + es * i10) * w;
        let reach = if u_at == u { u.min(w) } else { u };
        let h = v + d * (sign * reach) + (c * j00 + es * j10) * (w * w);
        (h, hp * sign, hpp)
    }

    /// h_c on the piece that holds `at` (the polynomial on \[0, 1\], the blends, the
    /// constant-velocity extensions), continued smoothly to `s` (docs/benchmarks.md). Equal to
    /// [`CommandedMotion::eval`] when `at == s`.
    pub fn eval_on(&self, s: f64, at: f64) -> Jet<M> {
        if at > 1.0 {
            self.outside_on(
                s - 1.0,
                at - 1.0,
                1.0,
                self.bezier.eval_polynomial(1.0),
                self.third(true),
            )
        } else if at < 0.0 {
            self.outside_on(
                -s,
                -at,
                -1.0,
                self.bezier.eval_polynomial(0.0),
                self.third(false),
            )
        } else {
            self.bezier.eval_polynomial(s)
        }
    }
}

/// The pieces join at s = 0 and s = 1 (h‴ jumps from the polynomial's to the blend's) and at
/// the blend's ends (h″ has a kink): the step restarts its integration there and evaluates each
/// piece's smooth continuation in between, as a variability step's motion does. A periodic
/// step ends at s = 1, so without this its last integration steps straddled the join and were
/// rejected three or four times in a row (docs/benchmarks.md).
impl<const M: usize, const K: usize> CommandedMotion<M> for MeanMotion<M, K> {
    fn set_segment(&mut self, at: Option<f64>) {
        self.segment = at;
    }

    fn breakpoints(&self) -> [f64; BREAKPOINTS] {
        let mut b = [f64::INFINITY; BREAKPOINTS];
        b[1] = 0.0;
        b[2] = 1.0;
        b[3] = 1.0 + self.blend;
        b
    }

    fn eval(&self, s: f64) -> Jet<M> {
        self.eval_on(s, self.segment.unwrap_or(s))
    }
}
