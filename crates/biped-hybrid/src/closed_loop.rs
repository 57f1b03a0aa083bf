//! The closed loop of a domain: q̈(q, q̇) under whatever drives the walker (docs/hybrid.md,
//! "Closed loops").
//!
//! A controller computes its closed-loop acceleration by its own fastest correct route; the
//! engine and the recorded trajectories both ask for q̈ through [`ClosedLoop::acceleration`]
//! and nothing else, so there is one q̈ dispatch. Passive walking is the model's forward
//! dynamics ([`Passive`]).

use crate::domain::FlowError;
use crate::spd::SpdFactor;
use crate::state::{join, split};
use biped_model::Model;
use nalgebra::{SMatrix, SVector, Vector2};

/// The closed-loop acceleration of a walker and where along a step it is less smooth.
pub trait ClosedLoop<const N: usize> {
    /// Why q̈ could not be computed (e.g. a singular decoupling matrix).
    type Error: std::fmt::Display;

    /// q̈ at (q, q̇).
    fn acceleration(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, Self::Error>;

    /// q̈ at (q, q̇) at time `t` since the domain's cycle began: differs from
    /// [`Self::acceleration`] only for a closed loop that depends on time (variability defined
    /// in time, docs/variability.md "Clock"). The engine and the recorders ask for this one.
    fn acceleration_at(
        &self,
        _t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, Self::Error> {
        self.acceleration(q, dq)
    }

    /// Where along the step the right-hand side is less smooth than elsewhere (a kink of the
    /// commanded motion): the next value of [`Self::breakpoint_phase_at`] ahead of q at which
    /// the step should restart the integration (docs/benchmarks.md). `None` (the default): no
    /// breakpoints ahead, one integration for the rest of the step.
    fn next_breakpoint(&self, _q: &SVector<f64, N>) -> Option<f64> {
        None
    }

    /// The phase in which [`Self::next_breakpoint`] is measured (increasing along a step), at
    /// q with the hip's position at q given (the step's witnesses have it). Default: 0.
    fn breakpoint_phase_at(&self, _q: &SVector<f64, N>, _hip: &Vector2<f64>) -> f64 {
        0.0
    }

    /// An integration between breakpoints starts at `q` (`Some`): evaluate as the smooth
    /// continuation of the piece that holds q until the next call; `None`: the step is over,
    /// evaluate piece by piece again (docs/benchmarks.md). Default: ignored.
    fn start_segment(&mut self, _q: Option<&SVector<f64, N>>) {}

    /// Its domain is entered at (q, q̇) ([`crate::domain::Domain::enter`]): plan the motion
    /// from there (a per-domain variability draw). Default: nothing.
    fn enter(&mut self, _q: &SVector<f64, N>, _dq: &SVector<f64, N>) {}

    /// The next time after `t` (since the domain's cycle began) at which a sampled part of the
    /// closed loop acts (a device controller called at its rate): the engine stops the
    /// integration there, calls [`Self::sample`] and restarts, so the flow is smooth between
    /// samples. `None` (the default): nothing sampled.
    fn next_sample(&self, _t: f64) -> Option<f64> {
        None
    }

    /// The integration reached the sample time `t` from [`Self::next_sample`] at (q, q̇).
    /// Default: nothing.
    fn sample(&mut self, _t: f64, _q: &SVector<f64, N>, _dq: &SVector<f64, N>) {}

    /// The walking cycle this closed loop belongs to completed a step of `duration` \[s\]
    /// (the walker tells it after each step: the legs have been relabelled). Default: nothing.
    fn step_completed(&mut self, _duration: f64) {}
}

impl<L: ClosedLoop<N> + ?Sized, const N: usize> ClosedLoop<N> for &mut L {
    type Error = L::Error;
    fn acceleration(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, Self::Error> {
        (**self).acceleration(q, dq)
    }
    fn acceleration_at(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, Self::Error> {
        (**self).acceleration_at(t, q, dq)
    }
    fn next_breakpoint(&self, q: &SVector<f64, N>) -> Option<f64> {
        (**self).next_breakpoint(q)
    }
    fn breakpoint_phase_at(&self, q: &SVector<f64, N>, hip: &Vector2<f64>) -> f64 {
        (**self).breakpoint_phase_at(q, hip)
    }
    fn start_segment(&mut self, q: Option<&SVector<f64, N>>) {
        (**self).start_segment(q)
    }
    fn enter(&mut self, q: &SVector<f64, N>, dq: &SVector<f64, N>) {
        (**self).enter(q, dq)
    }
    fn next_sample(&self, t: f64) -> Option<f64> {
        (**self).next_sample(t)
    }
    fn sample(&mut self, t: f64, q: &SVector<f64, N>, dq: &SVector<f64, N>) {
        (**self).sample(t, q, dq)
    }
    fn step_completed(&mut self, duration: f64) {
        (**self).step_completed(duration)
    }
}

/// The open-loop dynamics at one state: `D(q)`, the bias `C q̇ + G`, and the Cholesky factor
/// of `D` (a controller's reference path, docs/control.md).
pub struct DynamicsAt<const N: usize> {
    /// D(q).
    pub mass_matrix: SMatrix<f64, N, N>,
    /// C(q, q̇) q̇ + G(q).
    pub bias: SVector<f64, N>,
    /// Cholesky factor of D.
    pub cholesky: SpdFactor<N>,
}

impl<const N: usize> DynamicsAt<N> {
    /// Evaluate the model at (q, q̇); `None` if D is not numerically positive definite.
    pub fn new<M: Model<N, NE>, const NE: usize>(
        model: &M,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Option<Self> {
        let (mass_matrix, bias) = model.dynamics(q, dq);
        let cholesky = SpdFactor::new(&mass_matrix)?;
        Some(DynamicsAt {
            mass_matrix,
            bias,
            cholesky,
        })
    }

    /// q̈ = D⁻¹(Γ − C q̇ − G).
    pub fn acceleration(&self, generalized_force: &SVector<f64, N>) -> SVector<f64, N> {
        self.cholesky.solve(&(generalized_force - self.bias))
    }
}

/// The mass matrix is not numerically positive definite (a non-physical state).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("mass matrix not positive definite")]
pub struct NotPositiveDefinite;

/// No actuation: passive walking, q̈ = D⁻¹(−C q̇ − G) ([`Model::forward_dynamics`]). `NE` is
/// the model's extended size (inferred from the model).
#[derive(Clone, Copy, Debug)]
pub struct Passive<'m, M, const NE: usize>(pub &'m M);

impl<M: Model<N, NE>, const N: usize, const NE: usize> ClosedLoop<N> for Passive<'_, M, NE> {
    type Error = NotPositiveDefinite;
    fn acceleration(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, NotPositiveDefinite> {
        self.0
            .forward_dynamics(q, dq, &SVector::zeros())
            .ok_or(NotPositiveDefinite)
    }
}

/// A closed loop as the integrator's system ẋ = (q̇, q̈) over x = (q, q̇), `D = 2N`: for
/// integrating a flow without witnesses or resets (diagnostics, tests).
/// `N` is the number of coordinates (inferred from the closed loop).
#[derive(Clone, Debug)]
pub struct Flow<L, const N: usize>(pub L);

impl<L: ClosedLoop<N>, const N: usize, const D: usize> crate::integrator::OdeSystem<D>
    for Flow<L, N>
{
    type Error = FlowError;
    fn rhs(&mut self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, FlowError> {
        let (q, dq) = split::<N, D>(x);
        let qdd = self.0.acceleration_at(t, &q, &dq).map_err(FlowError::of)?;
        Ok(join::<N, D>(&dq, &qdd))
    }
}
