//! Dormand–Prince 5(4), `DOPRI5`: its tableau, error estimate and continuous extension.

use super::norm::{all_finite, error_norm};
use super::options::{IntegratorOptions, Method};
use super::results::{DenseStep, Stats};
use super::scheme::{DenseCoeffs, Scheme, Trial, hermite};

use nalgebra::SVector;

// ---------------------------------------------------------------------------------------------
// Dormand–Prince 5(4) coefficients (Dormand & Prince 1980; HNW I, Table II.5.2).
// ---------------------------------------------------------------------------------------------

pub(crate) const C2: f64 = 1.0 / 5.0;
pub(crate) const C3: f64 = 3.0 / 10.0;
pub(crate) const C4: f64 = 4.0 / 5.0;
pub(crate) const C5: f64 = 8.0 / 9.0;

pub(crate) const A21: f64 = 1.0 / 5.0;
pub(crate) const A31: f64 = 3.0 / 40.0;
pub(crate) const A32: f64 = 9.0 / 40.0;
pub(crate) const A41: f64 = 44.0 / 45.0;
pub(crate) const A42: f64 = -56.0 / 15.0;
pub(crate) const A43: f64 = 32.0 / 9.0;
pub(crate) const A51: f64 = 19372.0 / 6561.0;
pub(crate) const A52: f64 = -25360.0 / 2187.0;
pub(crate) const A53: f64 = 64448.0 / 6561.0;
pub(crate) const A54: f64 = -212.0 / 729.0;
pub(crate) const A61: f64 = 9017.0 / 3168.0;
pub(crate) const A62: f64 = -355.0 / 33.0;
pub(crate) const A63: f64 = 46732.0 / 5247.0;
pub(crate) const A64: f64 = 49.0 / 176.0;
pub(crate) const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights = last row of A (FSAL); b2 = b7 = 0.
pub(crate) const B1: f64 = 35.0 / 384.0;
pub(crate) const B3: f64 = 500.0 / 1113.0;
pub(crate) const B4: f64 = 125.0 / 192.0;
pub(crate) const B5: f64 = -2187.0 / 6784.0;
pub(crate) const B6: f64 = 11.0 / 84.0;
// Error weights b_i − b̂_i (5th minus embedded 4th order); e2 = 0.
pub(crate) const E1: f64 = 71.0 / 57600.0;
pub(crate) const E3: f64 = -71.0 / 16695.0;
pub(crate) const E4: f64 = 71.0 / 1920.0;
pub(crate) const E5: f64 = -17253.0 / 339200.0;
pub(crate) const E6: f64 = 22.0 / 525.0;
pub(crate) const E7: f64 = -1.0 / 40.0;
// Dense output (HNW I §II.6; Hairer's DOPRI5, d2 = 0).
pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
pub(crate) const D7: f64 = 69997945.0 / 29380423.0;

/// Dormand–Prince 5(4), `DOPRI5`.
pub(crate) struct Dp54;

impl<const D: usize> Scheme<D> for Dp54 {
    const METHOD: Method = Method::DormandPrince54;
    const EXPONENT: (f64, f64) = (0.2, 0.75);
    /// `k3…k7` (`k2` has zero weight in the solution, the error and the dense output).
    type Stages = [SVector<f64, D>; 5];

    #[inline(always)]
    fn eval(dense: &DenseStep<D>, t: f64) -> SVector<f64, D> {
        dense.eval_dp54(t)
    }

    #[inline(always)]
    fn trial<Er>(
        rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        stats: &mut Stats,
        t: f64,
        t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        o: &IntegratorOptions,
    ) -> Result<Trial<D, Self::Stages>, Er> {
        let k2 = rhs(stats, t + C2 * h, &(x + k1 * (A21 * h)))?;
        let k3 = rhs(stats, t + C3 * h, &(x + (k1 * A31 + k2 * A32) * h))?;
        let k4 = rhs(
            stats,
            t + C4 * h,
            &(x + (k1 * A41 + k2 * A42 + k3 * A43) * h),
        )?;
        let k5 = rhs(
            stats,
            t + C5 * h,
            &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
        )?;
        let k6 = rhs(
            stats,
            t_new,
            &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
        )?;
        let x_new = x + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
        // FSAL: the 7th stage is f at the new point, needed by the error estimate.
        let k7 = rhs(stats, t_new, &x_new)?;
        let mut finite = all_finite(&x_new) && all_finite(&k7);
        let mut err = 0.0;
        if !o.fixed_step {
            let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
            if finite && all_finite(&e) {
                err = error_norm(&e, x, &x_new, o.atol, o.rtol);
            } else {
                finite = false;
            }
        }
        Ok(Trial {
            x_new,
            err,
            finite,
            k: [k3, k4, k5, k6, k7],
        })
    }

    const DENSE_NEEDS_STAGES: bool = false;

    #[inline(always)]
    fn complete_end<Er>(
        _rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        _stats: &mut Stats,
        _t_new: f64,
        h: f64,
        x: &SVector<f64, D>,
        k1: &SVector<f64, D>,
        trial: &Trial<D, Self::Stages>,
    ) -> Result<Option<(SVector<f64, D>, DenseCoeffs<D>)>, Er> {
        let [k3, k4, k5, k6, k7] = &trial.k;
        let mut r = hermite(x, &trial.x_new, k1, k7, h);
        r[4] = (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h;
        Ok(Some((*k7, r)))
    }

    #[inline(always)]
    fn complete_dense<Er>(
        _rhs: &mut impl FnMut(&mut Stats, f64, &SVector<f64, D>) -> Result<SVector<f64, D>, Er>,
        _stats: &mut Stats,
        _t: f64,
        _h: f64,
        _x: &SVector<f64, D>,
        _k1: &SVector<f64, D>,
        _trial: &Trial<D, Self::Stages>,
        _k_new: &SVector<f64, D>,
        _r: &mut DenseCoeffs<D>,
    ) -> Result<bool, Er> {
        Ok(true) // the 4th-order extension uses the step's own stages
    }
}
