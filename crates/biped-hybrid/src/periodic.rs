//! Periodic orbits: the Poincaré map at the post-impact section, its fixed point and stability.
//!
//! `P(x⁺) = Δ(φ(T(x⁺), x⁺))`: flow one step from a post-impact state, apply the impact map. A
//! period-one gait is a fixed point `P(x*) = x*`, found by Newton's method on `P(x) − x` with a
//! central-difference Jacobian (each column costs two steps; the map is smooth away from
//! grazing). Its eigenvalues (computed with faer) decide exponential stability: all inside the
//! unit circle. One eigenvalue is ≈ 0 — the direction across the section, which the map
//! collapses — and is reported like the others.

use crate::closed_loop::ClosedLoop;
use crate::failure::StepFailure;
use crate::options::StepOptions;
use crate::state::{join, split};
use crate::step::{Step, step};
use biped_model::Model;
use nalgebra::{SMatrix, SVector};

/// Largest change of any state entry in one Newton iteration.
const MAX_NEWTON_STEP: f64 = 0.5;

/// Halvings of a Newton step before giving up.
const MAX_BACKTRACKS: usize = 12;

/// Options of the fixed-point search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicOptions {
    /// Options of every simulated step.
    pub step: StepOptions,
    /// Converged when `‖P(x) − x‖∞` is below this.
    pub tolerance: f64,
    /// Newton iterations at most.
    pub max_iterations: usize,
    /// Relative central-difference step for the Jacobian (scaled by `1 + |xᵢ|`).
    pub fd_step: f64,
}

impl Default for PeriodicOptions {
    fn default() -> Self {
        let mut step = StepOptions::default();
        step.integrator.rtol = 1e-12;
        step.integrator.atol = 1e-12;
        step.integrator.event_tolerance = 1e-13;
        PeriodicOptions {
            step,
            tolerance: 1e-10,
            max_iterations: 30,
            fd_step: 1e-6,
        }
    }
}

/// Why no periodic orbit was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PeriodicError {
    /// A step of the search failed (the guess or an iterate does not walk).
    #[error("a step failed during the search at iteration {iteration}: {failure}")]
    Step {
        /// Newton iteration.
        iteration: usize,
        /// How the step failed.
        failure: StepFailure,
    },
    /// `DP − I` is singular.
    #[error("Newton system singular at iteration {iteration}")]
    Singular {
        /// Newton iteration.
        iteration: usize,
    },
    /// No convergence.
    #[error("no convergence after {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// Last residual.
        residual: f64,
    },
}

/// An eigenvalue of the Poincaré map's Jacobian.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Eigenvalue {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Eigenvalue {
    /// |λ|.
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// A period-one gait.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit<const N: usize, const NE: usize, const D: usize> {
    /// Post-impact coordinates of the fixed point.
    pub q: SVector<f64, N>,
    /// Post-impact velocities of the fixed point.
    pub dq: SVector<f64, N>,
    /// The step from the fixed point.
    pub step: Step<N, NE>,
    /// Jacobian of the Poincaré map at the fixed point.
    pub jacobian: SMatrix<f64, D, D>,
    /// Its eigenvalues, largest modulus first.
    pub eigenvalues: Vec<Eigenvalue>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final residual ‖P(x) − x‖∞.
    pub residual: f64,
}

impl<const N: usize, const NE: usize, const D: usize> PeriodicOrbit<N, NE, D> {
    /// Step period T* \[s\].
    pub fn step_period(&self) -> f64 {
        self.step.duration
    }
    /// Step length \[m\].
    pub fn step_length(&self) -> f64 {
        self.step.length
    }
    /// Mean speed: progression per step over its duration \[m/s\].
    pub fn speed(&self) -> f64 {
        self.step.advance / self.step.duration
    }
    /// Largest eigenvalue modulus.
    pub fn spectral_radius(&self) -> f64 {
        self.eigenvalues.first().map_or(0.0, Eigenvalue::modulus)
    }
    /// Exponentially stable: every eigenvalue inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.spectral_radius() < 1.0
    }
}

/// One application of the Poincaré map to the post-impact state `x = (q, q̇)`.
pub fn poincare_map<M, A, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    actuation: &mut A,
    x: &SVector<f64, D>,
    opts: &StepOptions,
) -> Result<(SVector<f64, D>, Step<N, NE>), StepFailure>
where
    M: Model<N, NE>,
    A: ClosedLoop<N>,
{
    let (q, dq) = split::<N, D>(x);
    let s = step::<M, A, N, NE, D>(model, actuation, &q, &dq, opts)?;
    Ok((join::<N, D>(&s.impact.q_plus, &s.impact.dq_plus), s))
}

/// Central-difference Jacobian of the Poincaré map at `x`.
pub fn poincare_jacobian<M, A, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    actuation: &mut A,
    x: &SVector<f64, D>,
    opts: &StepOptions,
    fd_step: f64,
) -> Result<SMatrix<f64, D, D>, StepFailure>
where
    M: Model<N, NE>,
    A: ClosedLoop<N>,
{
    let mut map = |x: &SVector<f64, D>| poincare_map::<M, A, N, NE, D>(model, actuation, x, opts);
    map_jacobian(&mut map, x, fd_step)
}

/// Eigenvalues of a small real matrix, largest modulus first (faer's real Schur form).
pub fn eigenvalues<const D: usize>(m: &SMatrix<f64, D, D>) -> Vec<Eigenvalue> {
    let mat = faer::Mat::<f64>::from_fn(D, D, |i, j| m[(i, j)]);
    let mut ev: Vec<Eigenvalue> = match mat.eigenvalues() {
        Ok(values) => values
            .iter()
            .map(|c| Eigenvalue { re: c.re, im: c.im })
            .collect(),
        Err(_) => vec![
            Eigenvalue {
                re: f64::NAN,
                im: f64::NAN
            };
            D
        ],
    };
    ev.sort_by(|a, b| b.modulus().total_cmp(&a.modulus()));
    ev
}

/// A fixed point of a map, its Jacobian and eigenvalues ([`fixed_point`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FixedPoint<S, const D: usize> {
    /// The fixed point.
    pub x: SVector<f64, D>,
    /// What the map reported at it (its step).
    pub report: S,
    /// Jacobian of the map at the fixed point (central differences).
    pub jacobian: SMatrix<f64, D, D>,
    /// Its eigenvalues, largest modulus first.
    pub eigenvalues: Vec<Eigenvalue>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final residual ‖P(x) − x‖∞.
    pub residual: f64,
}

/// Central-difference Jacobian of `map` at `x`.
pub fn map_jacobian<S, const D: usize>(
    map: &mut dyn FnMut(&SVector<f64, D>) -> Result<(SVector<f64, D>, S), StepFailure>,
    x: &SVector<f64, D>,
    fd_step: f64,
) -> Result<SMatrix<f64, D, D>, StepFailure> {
    let mut j = SMatrix::<f64, D, D>::zeros();
    for k in 0..D {
        let h = fd_step * (1.0 + x[k].abs());
        let mut xp = *x;
        let mut xm = *x;
        xp[k] += h;
        xm[k] -= h;
        let (pp, _) = map(&xp)?;
        let (pm, _) = map(&xm)?;
        j.set_column(k, &((pp - pm) / (2.0 * h)));
    }
    Ok(j)
}

/// The fixed point of a Poincaré map `map` (any hybrid cycle's) near `x0`, by Newton's method
/// on `P(x) − x` with a central-difference Jacobian and backtracking.
pub fn fixed_point<S, const D: usize>(
    map: &mut dyn FnMut(&SVector<f64, D>) -> Result<(SVector<f64, D>, S), StepFailure>,
    x0: &SVector<f64, D>,
    tolerance: f64,
    max_iterations: usize,
    fd_step: f64,
) -> Result<FixedPoint<S, D>, PeriodicError> {
    let mut x = *x0;
    let fail0 = |failure| PeriodicError::Step {
        iteration: 0,
        failure,
    };
    let (mut px, mut s) = map(&x).map_err(fail0)?;
    let mut residual = (px - x).amax();
    for iteration in 0..max_iterations {
        let fail = |failure| PeriodicError::Step { iteration, failure };
        if residual < tolerance {
            let jacobian = map_jacobian(map, &x, fd_step).map_err(fail)?;
            return Ok(FixedPoint {
                x,
                report: s,
                eigenvalues: eigenvalues(&jacobian),
                jacobian,
                iterations: iteration,
                residual,
            });
        }
        let r = px - x;
        let j = map_jacobian(map, &x, fd_step).map_err(fail)?;
        // (DP − I) δ = −r; dynamic LU: off the hot path, and generic fixed-size LU needs
        // dimension bounds const generics cannot state.
        let newton = nalgebra::DMatrix::<f64>::from_fn(D, D, |a, b| {
            j[(a, b)] - if a == b { 1.0 } else { 0.0 }
        });
        let rhs = nalgebra::DVector::<f64>::from_fn(D, |a, _| -r[a]);
        let delta = newton
            .lu()
            .solve(&rhs)
            .ok_or(PeriodicError::Singular { iteration })?;
        let delta = SVector::<f64, D>::from_fn(|a, _| delta[a]);
        // Backtracking: halve the Newton step until the map still walks and the residual falls.
        let mut scale = (MAX_NEWTON_STEP / delta.amax()).min(1.0_f64);
        let mut last_failure = None;
        let mut accepted = false;
        for _ in 0..MAX_BACKTRACKS {
            let trial = x + delta * scale;
            match map(&trial) {
                Ok((p_trial, s_trial)) if (p_trial - trial).amax() < residual => {
                    x = trial;
                    px = p_trial;
                    s = s_trial;
                    residual = (px - x).amax();
                    accepted = true;
                    break;
                }
                Ok(_) => {}
                Err(failure) => last_failure = Some(failure),
            }
            scale *= 0.5;
        }
        if !accepted {
            return Err(match last_failure {
                Some(failure) => PeriodicError::Step { iteration, failure },
                None => PeriodicError::NoConvergence {
                    iterations: iteration,
                    residual,
                },
            });
        }
    }
    Err(PeriodicError::NoConvergence {
        iterations: max_iterations,
        residual,
    })
}

/// Find the period-one gait near the post-impact guess `(q, q̇)` by Newton's method.
pub fn find_periodic_orbit<M, A, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    actuation: &mut A,
    q_guess: &SVector<f64, N>,
    dq_guess: &SVector<f64, N>,
    opts: &PeriodicOptions,
) -> Result<PeriodicOrbit<N, NE, D>, PeriodicError>
where
    M: Model<N, NE>,
    A: ClosedLoop<N>,
{
    let mut map =
        |x: &SVector<f64, D>| poincare_map::<M, A, N, NE, D>(model, actuation, x, &opts.step);
    let found = fixed_point(
        &mut map,
        &join::<N, D>(q_guess, dq_guess),
        opts.tolerance,
        opts.max_iterations,
        opts.fd_step,
    )?;
    let (q, dq) = split::<N, D>(&found.x);
    Ok(PeriodicOrbit {
        q,
        dq,
        step: found.report,
        jacobian: found.jacobian,
        eigenvalues: found.eigenvalues,
        iterations: found.iterations,
        residual: found.residual,
    })
}
