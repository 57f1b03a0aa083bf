//! The closed loop of double support: a [`ClosedLoop`] that also gives the trailing foot's
//! ground force and how far through its double support the walker is (docs/hybrid.md, "Double
//! support").

use crate::closed_loop::ClosedLoop;
use biped_model::Model;
use nalgebra::{SVector, Vector2};

/// q̈ and the trailing foot's force at one double-support state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstrainedMotion<const N: usize> {
    /// q̈, with `J q̈ + J̇ q̇ = 0`.
    pub qdd: SVector<f64, N>,
    /// The ground's force on the trailing foot at its contact point (tangential, normal) \[N\].
    pub trailing_force: Vector2<f64>,
}

/// The closed loop of double support: a [`ClosedLoop`] (its q̈, both feet rolling, is all the
/// flow needs; its [`ClosedLoop::enter`] plans at the heel strike) with what the closed chain
/// adds, the trailing foot's force and the progress through the double support.
pub trait ConstrainedLoop<const N: usize>: ClosedLoop<N> {
    /// The trailing foot's force at (q, q̇) moving with acceleration q̈ (the closed loop's own,
    /// from [`ClosedLoop::acceleration`]): what the witnesses need at a step's end.
    fn trailing_force(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> Result<Vector2<f64>, Self::Error>;

    /// q̈ and the trailing foot's force at (q, q̇).
    fn motion(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<ConstrainedMotion<N>, Self::Error> {
        let qdd = self.acceleration(q, dq)?;
        let trailing_force = self.trailing_force(q, dq, &qdd)?;
        Ok(ConstrainedMotion {
            qdd,
            trailing_force,
        })
    }

    /// How far through its double support the walker is at q: 0 at the nominal heel strike,
    /// 1 at the nominal lift-off (the back-stop is a limit on it). Default: 0 (no back-stop).
    fn progress(&self, _q: &SVector<f64, N>) -> f64 {
        0.0
    }
}

impl<L: ConstrainedLoop<N> + ?Sized, const N: usize> ConstrainedLoop<N> for &mut L {
    fn trailing_force(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> Result<Vector2<f64>, Self::Error> {
        (**self).trailing_force(q, dq, qdd)
    }
    fn motion(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<ConstrainedMotion<N>, Self::Error> {
        (**self).motion(q, dq)
    }
    fn progress(&self, q: &SVector<f64, N>) -> f64 {
        (**self).progress(q)
    }
}

/// No actuation in double support ([`Model::double_support_dynamics`] with Γ = 0): for tests.
#[derive(Clone, Copy, Debug)]
pub struct PassiveDoubleSupport<'m, M, const NE: usize>(pub &'m M);

/// The double-support dynamics could not be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("double-support dynamics singular (mass matrix or the contacts' coupling)")]
pub struct SingularDoubleSupport;

impl<M: Model<N, NE>, const N: usize, const NE: usize> ClosedLoop<N>
    for PassiveDoubleSupport<'_, M, NE>
{
    type Error = SingularDoubleSupport;
    fn acceleration(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SingularDoubleSupport> {
        Ok(self.motion(q, dq)?.qdd)
    }
}

impl<M: Model<N, NE>, const N: usize, const NE: usize> ConstrainedLoop<N>
    for PassiveDoubleSupport<'_, M, NE>
{
    /// The passive loop's own q̈ is implied (its argument is not needed).
    fn trailing_force(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        _qdd: &SVector<f64, N>,
    ) -> Result<Vector2<f64>, SingularDoubleSupport> {
        Ok(self.motion(q, dq)?.trailing_force)
    }
    fn motion(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<ConstrainedMotion<N>, SingularDoubleSupport> {
        let ds = self
            .0
            .double_support_dynamics(q, dq, &SVector::zeros())
            .ok_or(SingularDoubleSupport)?;
        Ok(ConstrainedMotion {
            qdd: ds.qdd,
            trailing_force: ds.second_foot_force,
        })
    }
}
