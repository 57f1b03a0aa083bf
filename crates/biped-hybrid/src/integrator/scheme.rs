//! What a Runge–Kutta method supplies to the driver: the [`Scheme`] trait, the trial result of a
//! step, the dense-output coefficients and the cubic Hermite part both continuous extensions share.

use super::options::{IntegratorOptions, Method};
use super::results::{DenseStep, Stats};

use nalgebra::SVector;

/// The result of the trial stages of one step.
pub(crate) struct Trial<const D: usize, K> {
    /// The propagated solution at `t + h`.
    pub(crate) x_new: SVector<f64, D>,
    /// Scaled error norm (accept when `≤ 1`); 0 in fixed-step mode.
    pub(crate) err: f64,
    /// Whether the solution and the error estimate are finite.
    pub(crate) finite: bool,
    /// Stage derivatives kept for [`Scheme::complete`].
    pub(crate) k: K,
}

/// Dense-output coefficient vectors `r0…r7` of a [`DenseStep`].
pub(crate) type DenseCoeffs<const D: usize> = [SVector<f64, D>; 8];

/// The method-specific part of a step.
pub(crate) trait Scheme<const D: usize> {
    /// The method implemented.
    const METHOD: Method;
    /// `(α0, α1)`: the controller exponent of `err` is `α0 − α1 β`.
    const EXPONENT: (f64, f64);
    /// Stage derivatives the completion needs besides `k1`.
    type Stages;

    /// [`DenseStep::eval`] of a step of this method, without the dispatch on the method.
    fn eval(dense: &DenseStep<D>, t: f64) -> SVector<f64, D>;

    /// Evaluate the stages of a step of size `h` from `(t, x)` with `k1 = f(t, x)` (ending at
    /// `t_new`, which is `t + h` up to rounding), the solution and, unless in fixed-step mode,
    /// the error estimate.
    fn trial<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t: f64,
        t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        o: &IntegratorOptions,
    ) -> Result<Trial<D, Self::Stages>, Er>;

    /// Whether the dense output needs evaluations of its own ([`Scheme::complete_dense`]).
    const DENSE_NEEDS_STAGES: bool;

    /// Complete a step accepted by the error test: the derivative at the new point (the first
    /// stage of the next step) and the dense-output coefficients, of which, when
    /// [`Scheme::DENSE_NEEDS_STAGES`], only the cubic Hermite part `r0…r3` (the rest zero: the
    /// cubic Hermite interpolant of the end points and their derivatives); `None` if a value
    /// needed for them is not finite.
    fn complete_end<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        trial: &Trial<D, Self::Stages>,
    ) -> Result<Option<(SVector<f64, D>, DenseCoeffs<D>)>, Er>;

    /// The rest of the dense-output coefficients (`r4…r7`) into `r`, after
    /// [`Scheme::complete_end`] gave `k_new` and `r0…r3`; `false` if a value needed for them is
    /// not finite. Nothing to do when not [`Scheme::DENSE_NEEDS_STAGES`].
    #[allow(clippy::too_many_arguments)]
    fn complete_dense<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        trial: &Trial<D, Self::Stages>,
        k_new: &SVector<f64, D>,
        r: &mut DenseCoeffs<D>,
    ) -> Result<bool, Er>;
}

/// The cubic Hermite part of both methods' continuous extensions in Hairer's form
/// ([`DenseStep`]): `r0 = x`, `r1 = x_new − x`, `r2 = h f − r1`, `r3 = r1 − h f_new − r2`, and
/// the method's own coefficients `r4…r7` zero (the cubic Hermite interpolant itself).
#[inline(always)]
pub(crate) fn hermite<const D: usize>(
    x: &SVector<f64, D>,
    x_new: &SVector<f64, D>,
    k1: &SVector<f64, D>,
    k_new: &SVector<f64, D>,
    h: f64,
) -> DenseCoeffs<D> {
    let ydiff = x_new - x;
    let bspl = k1 * h - ydiff;
    let zero = SVector::<f64, D>::zeros();
    let r3 = ydiff - k_new * h - bspl;
    [*x, ydiff, bspl, r3, zero, zero, zero, zero]
}
