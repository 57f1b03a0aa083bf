//! Commanded motions h_c(s) for the outputs y = H0 q − h_c(s) (paper eq. 4, 7).

use crate::bezier::Bezier;
use nalgebra::SVector;

/// h_c(s) with its first and second derivatives in s. Implemented by the mean Bézier motion
/// and, later, by the mean motion plus variability and correction terms.
pub trait CommandedMotion<const M: usize> {
    /// (h_c, ∂h_c/∂s, ∂²h_c/∂s²) at s.
    fn eval(&self, s: f64) -> (SVector<f64, M>, SVector<f64, M>, SVector<f64, M>);
}

impl<const M: usize, const K: usize> CommandedMotion<M> for Bezier<M, K> {
    fn eval(&self, s: f64) -> (SVector<f64, M>, SVector<f64, M>, SVector<f64, M>) {
        Bezier::eval(self, s)
    }
}

impl<const M: usize, T: CommandedMotion<M> + ?Sized> CommandedMotion<M> for &T {
    fn eval(&self, s: f64) -> (SVector<f64, M>, SVector<f64, M>, SVector<f64, M>) {
        (**self).eval(s)
    }
}
