//! Periodic gaits on the hybrid zero dynamics (docs/variability.md, §7).
//!
//! A gait is a Bézier commanded motion whose first two coefficients follow from the last two
//! through the impact map (periodic hybrid invariance), plus θ⁻. On the constraint surface
//! `H0 q = h_c(s)` the closed loop is two-dimensional; with `z = ṡ²` its dynamics
//! `s̈ = a₁(s) ṡ² + a₂(s)` become the *linear* equation `dz/ds = 2a₁(s) z + 2a₂(s)`, so one
//! integration over s ∈ \[0, 1\] gives `z⁻ = Φ z⁺ + Ψ`. With the impact `ṡ⁺ = δ ṡ⁻`, the restricted
//! Poincaré map is `z ↦ δ²(Φ z + Ψ)`: a fixed point `z* = δ²Ψ/(1 − δ²Φ)` exists when it and
//! z(s) along the step are positive, and is exponentially stable iff `δ²Φ < 1` (Westervelt et
//! al. 2007, Thm. 5.3, in these coordinates).
//!
//! The zero dynamics here are for one unactuated direction: as many inputs as outputs,
//! NU = N − 1 ([`Actuators<N, NU, NU>`](Actuators)).

use crate::hzd::bezier::Bezier;
use crate::hzd::controller::Actuators;
use crate::hzd::linalg;
use crate::hzd::phase::{Phase, PhaseVariable};
use biped_model::Model;
use nalgebra::{SMatrix, SVector};

/// Why a set of gait parameters gives no periodic gait.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GaitError {
    /// The pre-impact configuration could not be solved for.
    #[error("no configuration satisfies the constraints at s = {s}")]
    Configuration {
        /// Phase.
        s: f64,
    },
    /// θ⁻ must exceed θ⁺.
    #[error("theta_minus {theta_minus} must exceed theta_plus {theta_plus}")]
    PhaseOrder {
        /// θ⁺.
        theta_plus: f64,
        /// θ⁻.
        theta_minus: f64,
    },
    /// The impact map failed.
    #[error("impact: {0}")]
    Impact(#[from] biped_hybrid::ImpactError),
    /// The zero dynamics are singular (∇θ-direction inertia vanishes).
    #[error("zero dynamics singular at s = {s}")]
    Singular {
        /// Phase.
        s: f64,
    },
    /// No positive fixed point of the restricted Poincaré map.
    #[error("no periodic orbit on the zero dynamics (z* = {z_star}, min z = {z_min})")]
    NoOrbit {
        /// The fixed point of the affine map.
        z_star: f64,
        /// Smallest ṡ² along the step.
        z_min: f64,
    },
}

/// Number of RK4 steps over s ∈ \[0, 1\] for the zero dynamics.
pub const ZERO_DYNAMICS_STEPS: usize = 200;

/// Newton iterations for configurations on the constraint surface.
const NEWTON_ITERATIONS: usize = 30;

/// One point of the constraint surface: q_d(s) and its first two derivatives.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint<const N: usize> {
    /// s.
    pub s: f64,
    /// q_d(s).
    pub q: SVector<f64, N>,
    /// q_d′(s).
    pub dq_ds: SVector<f64, N>,
    /// q_d″(s).
    pub ddq_ds: SVector<f64, N>,
}

/// The data that define a gait: motion, phase variable and its range.
#[derive(Clone, Copy, Debug)]
pub struct GaitShape<const N: usize, const NU: usize, const K: usize> {
    /// Commanded motion h_cM (α₀, α₁ overwritten by [`complete`]).
    pub motion: Bezier<NU, K>,
    /// Phase variable.
    pub variable: PhaseVariable<N>,
    /// θ⁺ (computed by [`complete`]).
    pub theta_plus: f64,
    /// θ⁻ (a design variable).
    pub theta_minus: f64,
}

impl<const N: usize, const NU: usize, const K: usize> GaitShape<N, NU, K> {
    /// The phase variable with this shape's θ⁺, θ⁻.
    pub fn phase(&self) -> Phase<N> {
        Phase {
            variable: self.variable,
            theta_plus: self.theta_plus,
            theta_minus: self.theta_minus,
        }
    }
}

/// A gait with its analysis on the zero dynamics.
#[derive(Clone, Debug)]
pub struct ZeroDynamicsGait<const N: usize, const NU: usize, const K: usize> {
    /// The completed shape.
    pub shape: GaitShape<N, NU, K>,
    /// Post-impact state of the periodic orbit.
    pub q_plus: SVector<f64, N>,
    /// Post-impact velocity of the periodic orbit.
    pub dq_plus: SVector<f64, N>,
    /// Pre-impact configuration.
    pub q_minus: SVector<f64, N>,
    /// Pre-impact velocity of the periodic orbit.
    pub dq_minus: SVector<f64, N>,
    /// ṡ⁺/ṡ⁻ of the impact.
    pub delta: f64,
    /// z⁻ = Φ z⁺ + Ψ over the step.
    pub phi: f64,
    /// See `phi`.
    pub psi: f64,
    /// ṡ² at the start of the periodic step.
    pub z_star: f64,
    /// Eigenvalue of the restricted Poincaré map in z (and in ṡ): δ²Φ.
    pub eigenvalue: f64,
    /// Step period T* \[s\].
    pub step_period: f64,
    /// Samples along the periodic step (RK4 grid points, s = 0 … 1).
    pub samples: Vec<GaitSample<N, NU>>,
}

/// The state and forces at one point of the periodic step.
#[derive(Clone, Copy, Debug)]
pub struct GaitSample<const N: usize, const NU: usize> {
    /// s.
    pub s: f64,
    /// Time since impact \[s\].
    pub t: f64,
    /// q.
    pub q: SVector<f64, N>,
    /// q̇.
    pub dq: SVector<f64, N>,
    /// Joint torques.
    pub u: SVector<f64, NU>,
    /// Ground reaction (tangential, normal).
    pub ground_reaction: nalgebra::Vector2<f64>,
    /// Swing foot height.
    pub swing_height: f64,
}

/// A: the stacked Jacobian [H0; ∇θ] of the surface equations.
fn surface_jacobian<const N: usize, const NU: usize>(
    h0: &SMatrix<f64, NU, N>,
    grad: &SMatrix<f64, 1, N>,
) -> SMatrix<f64, N, N> {
    SMatrix::<f64, N, N>::from_fn(|i, j| if i < NU { h0[(i, j)] } else { grad[j] })
}

/// Solve H0 q = target, θ(q) = theta by Newton from `guess`.
pub fn solve_configuration<M: Model<N, NE>, const N: usize, const NE: usize, const NU: usize>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    variable: &PhaseVariable<N>,
    target: &SVector<f64, NU>,
    theta: f64,
    guess: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let mut q = *guess;
    let zero = SVector::<f64, N>::zeros();
    for _ in 0..NEWTON_ITERATIONS {
        let pk = variable.kinematics(model, &q, &zero);
        let r_act = actuators.h0 * q - target;
        let r_th = pk.theta - theta;
        let r = SVector::<f64, N>::from_fn(|i, _| if i < NU { r_act[i] } else { r_th });
        if r.amax() < 1e-13 {
            return Some(q);
        }
        let a = surface_jacobian(&actuators.h0, &pk.gradient);
        q -= linalg::solve_vector(&a, &r, 1e-12)?;
        if !q.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// The pre-impact configuration of a motion ending at `alpha_end`: H0 q = α_end with the swing
/// foot on the ground (touchdown at s = 1 exactly). Returns q⁻; θ⁻ = θ(q⁻).
pub fn solve_touchdown<M: Model<N, NE>, const N: usize, const NE: usize, const NU: usize>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    alpha_end: &SVector<f64, NU>,
    guess: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let mut q = *guess;
    for _ in 0..NEWTON_ITERATIONS {
        let r_act = actuators.h0 * q - alpha_end;
        let r_h = model.swing_foot_bottom(&q).y;
        let r = SVector::<f64, N>::from_fn(|i, _| if i < NU { r_act[i] } else { r_h });
        if r.amax() < 1e-13 {
            return Some(q);
        }
        let grad = model.swing_foot_bottom_jacobian(&q).row(1).into_owned();
        let a = surface_jacobian(&actuators.h0, &grad);
        q -= linalg::solve_vector(&a, &r, 1e-12)?;
        if !q.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// q_d(s), q_d′, q_d″ on the surface of a completed shape.
pub fn surface_point<
    M: Model<N, NE>,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    shape: &GaitShape<N, NU, K>,
    s: f64,
    guess: &SVector<f64, N>,
) -> Option<SurfacePoint<N>> {
    let dtheta = shape.theta_minus - shape.theta_plus;
    let (h, dh, ddh) = shape.motion.eval(s);
    let q = solve_configuration(
        model,
        actuators,
        &shape.variable,
        &h,
        shape.theta_plus + s * dtheta,
        guess,
    )?;
    let pk = shape.variable.kinematics(model, &q, &SVector::zeros());
    let a = surface_jacobian(&actuators.h0, &pk.gradient);
    let rhs1 = SVector::<f64, N>::from_fn(|i, _| if i < NU { dh[i] } else { dtheta });
    let dq_ds = linalg::solve_vector(&a, &rhs1, 1e-12)?;
    let curv = shape.variable.kinematics(model, &q, &dq_ds).curvature;
    let rhs2 = SVector::<f64, N>::from_fn(|i, _| if i < NU { ddh[i] } else { -curv });
    let ddq_ds = linalg::solve_vector(&a, &rhs2, 1e-12)?;
    Some(SurfacePoint {
        s,
        q,
        dq_ds,
        ddq_ds,
    })
}

/// Impose periodic hybrid invariance (docs/variability.md): from α₄, α₅ (the last two
/// coefficients) and θ⁻, find q⁻, θ⁺ and set α₀ = H0 q⁺, α₁ = α₀ + H0 q̇⁺/(n ṡ⁺).
///
/// Returns the completed shape, q⁻, the unit pre-impact velocity (ṡ⁻ = 1), the post-impact
/// state for it, and δ = ṡ⁺/ṡ⁻.
#[allow(clippy::type_complexity)]
pub fn complete<
    M: Model<N, NE>,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    shape: &GaitShape<N, NU, K>,
    guess: &SVector<f64, N>,
) -> Result<
    (
        GaitShape<N, NU, K>,
        SVector<f64, N>,
        SVector<f64, N>,
        SVector<f64, N>,
        SVector<f64, N>,
        f64,
    ),
    GaitError,
> {
    let n = (K - 1) as f64;
    let alpha = *shape.motion.coefficients();
    let q_minus = solve_configuration(
        model,
        actuators,
        &shape.variable,
        &alpha[K - 1],
        shape.theta_minus,
        guess,
    )
    .ok_or(GaitError::Configuration { s: 1.0 })?;
    let relabel = model.relabel_matrix();
    let q_plus = relabel * q_minus;
    let theta_plus = shape.variable.theta(model, &q_plus);
    if !(shape.theta_minus > theta_plus) {
        return Err(GaitError::PhaseOrder {
            theta_plus,
            theta_minus: shape.theta_minus,
        });
    }
    let k = 1.0 / (shape.theta_minus - theta_plus);
    let grad_minus = shape
        .variable
        .kinematics(model, &q_minus, &SVector::zeros())
        .gradient;
    let a = surface_jacobian(&actuators.h0, &grad_minus);
    let dh1 = (alpha[K - 1] - alpha[K - 2]) * n;
    let rhs = SVector::<f64, N>::from_fn(|i, _| if i < NU { dh1[i] } else { 1.0 / k });
    let dq_minus =
        linalg::solve_vector(&a, &rhs, 1e-12).ok_or(GaitError::Configuration { s: 1.0 })?;
    let imp = biped_hybrid::impact(model, &q_minus, &dq_minus)?;
    let grad_plus = shape
        .variable
        .kinematics(model, &imp.q_plus, &SVector::zeros())
        .gradient;
    let delta = k * (grad_plus * imp.dq_plus)[0];
    let mut completed = *shape;
    let mut coeffs = alpha;
    coeffs[0] = actuators.h0 * imp.q_plus;
    coeffs[1] = coeffs[0] + actuators.h0 * imp.dq_plus / (n * delta);
    completed.motion = Bezier::from_coefficients(coeffs);
    completed.theta_plus = theta_plus;
    Ok((completed, q_minus, dq_minus, imp.q_plus, imp.dq_plus, delta))
}

/// The zero dynamics of a completed shape over one step: `z(s) = Φ(s) z⁺ + Ψ(s)`.
#[derive(Clone, Debug)]
pub struct ZeroDynamicsMap<const N: usize, const NU: usize, const K: usize> {
    /// The completed shape.
    pub shape: GaitShape<N, NU, K>,
    /// Pre-impact configuration (s = 1).
    pub q_minus: SVector<f64, N>,
    /// Pre-impact velocity for ṡ⁻ = 1.
    pub dq_minus_unit: SVector<f64, N>,
    /// Post-impact configuration.
    pub q_plus: SVector<f64, N>,
    /// Post-impact velocity for ṡ⁻ = 1.
    pub dq_plus_unit: SVector<f64, N>,
    /// ṡ⁺/ṡ⁻ of the impact.
    pub delta: f64,
    /// Φ(1).
    pub phi: f64,
    /// Ψ(1).
    pub psi: f64,
    points: Vec<SurfacePoint<N>>,
    coeff: Vec<(f64, f64)>,
    phi_s: Vec<f64>,
    psi_s: Vec<f64>,
}

/// The zero-dynamics trajectory of one step from a given ṡ⁺².
#[derive(Clone, Debug)]
pub struct ZeroDynamicsStep<const N: usize, const NU: usize> {
    /// ṡ² at the grid points s = 0, 1/n, …, 1.
    pub z: Vec<f64>,
    /// Smallest ṡ² along the step (grid and midpoints).
    pub z_min: f64,
    /// Step duration (with ṡ² floored at a small positive value where it is not positive).
    pub duration: f64,
    /// State, torques and contact forces at the grid points.
    pub samples: Vec<GaitSample<N, NU>>,
}

/// Floor of ṡ² in the time integral when a candidate step would not complete.
const Z_FLOOR: f64 = 1e-6;

/// Complete the shape (hybrid invariance) and integrate its zero dynamics.
pub fn zero_dynamics<
    M: Model<N, NE>,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    shape: &GaitShape<N, NU, K>,
    guess: &SVector<f64, N>,
) -> Result<ZeroDynamicsMap<N, NU, K>, GaitError> {
    let (shape, q_minus, dq_minus_unit, q_plus, dq_plus_unit, delta) =
        complete(model, actuators, shape, guess)?;
    let tables = surface_tables(model, actuators, &shape, &q_plus)?;
    Ok(ZeroDynamicsMap::of(
        shape,
        (q_plus, dq_plus_unit),
        (q_minus, dq_minus_unit),
        delta,
        tables,
    ))
}

/// The surface points and the zero dynamics' coefficient tables of a completed shape: the
/// points on a grid with midpoints, (a₁, a₂) there, and Φ(s), Ψ(s) on the grid.
fn surface_tables<
    M: Model<N, NE>,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    shape: &GaitShape<N, NU, K>,
    start_guess: &SVector<f64, N>,
) -> Result<SurfaceTables<N>, GaitError> {
    // Coefficients a₁(s), a₂(s) of s̈ = a₁ ṡ² + a₂ on a grid with midpoints (RK4).
    let n = ZERO_DYNAMICS_STEPS;
    let h = 1.0 / n as f64;
    let mut points = Vec::with_capacity(2 * n + 1);
    let mut coeff = Vec::with_capacity(2 * n + 1);
    let mut guess_q = *start_guess;
    let row = actuators.annihilator;
    for i in 0..=2 * n {
        let s = i as f64 * h / 2.0;
        let p = surface_point(model, actuators, shape, s, &guess_q)
            .ok_or(GaitError::Configuration { s })?;
        guess_q = p.q;
        let d = model.mass_matrix(&p.q);
        let c = model.coriolis_matrix(&p.q, &p.dq_ds);
        let g = model.gravity(&p.q);
        let inertia = (row * d * p.dq_ds)[0];
        if inertia.abs() < 1e-12 {
            return Err(GaitError::Singular { s });
        }
        let a1 = -(row * (d * p.ddq_ds + c * p.dq_ds))[0] / inertia;
        let a2 = -(row * g)[0] / inertia;
        points.push(p);
        coeff.push((a1, a2));
    }
    // z(s) = Φ(s) z⁺ + Ψ(s): integrate the homogeneous and particular parts together.
    let f = |(a1, a2): (f64, f64), phi: f64, psi: f64| (2.0 * a1 * phi, 2.0 * a1 * psi + 2.0 * a2);
    let mut phi_s = vec![1.0; n + 1];
    let mut psi_s = vec![0.0; n + 1];
    for i in 0..n {
        let (c0, cm, c1) = (coeff[2 * i], coeff[2 * i + 1], coeff[2 * i + 2]);
        let (p0, s0) = (phi_s[i], psi_s[i]);
        let k1 = f(c0, p0, s0);
        let k2 = f(cm, p0 + 0.5 * h * k1.0, s0 + 0.5 * h * k1.1);
        let k3 = f(cm, p0 + 0.5 * h * k2.0, s0 + 0.5 * h * k2.1);
        let k4 = f(c1, p0 + h * k3.0, s0 + h * k3.1);
        phi_s[i + 1] = p0 + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        psi_s[i + 1] = s0 + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
    Ok((points, coeff, phi_s, psi_s))
}

/// The zero dynamics of a shape completed elsewhere (α₀, α₁ and θ⁺ set by the caller: after a
/// double support, from the lift-off state). The map's `q_plus`, `dq_plus_unit` are the surface
/// at s = 0 (for ṡ = 1), `q_minus`, `dq_minus_unit` at s = 1, and `delta` is 1: it has no
/// impact of its own.
pub fn zero_dynamics_of_completed<
    M: Model<N, NE>,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    shape: &GaitShape<N, NU, K>,
    start_guess: &SVector<f64, N>,
) -> Result<ZeroDynamicsMap<N, NU, K>, GaitError> {
    let tables = surface_tables(model, actuators, shape, start_guess)?;
    let points = &tables.0;
    let (first, last) = (points[0], points[2 * ZERO_DYNAMICS_STEPS]);
    Ok(ZeroDynamicsMap::of(
        *shape,
        (first.q, first.dq_ds),
        (last.q, last.dq_ds),
        1.0,
        tables,
    ))
}

/// A surface's points, the coefficients (a₁, a₂) there, Φ(s) and Ψ(s) ([`surface_tables`]).
type SurfaceTables<const N: usize> = (Vec<SurfacePoint<N>>, Vec<(f64, f64)>, Vec<f64>, Vec<f64>);

impl<const N: usize, const NU: usize, const K: usize> ZeroDynamicsMap<N, NU, K> {
    /// The map of `shape` with its start (s = 0) and end (s = 1) for ṡ = 1, δ and its tables.
    fn of(
        shape: GaitShape<N, NU, K>,
        (q_plus, dq_plus_unit): (SVector<f64, N>, SVector<f64, N>),
        (q_minus, dq_minus_unit): (SVector<f64, N>, SVector<f64, N>),
        delta: f64,
        (points, coeff, phi_s, psi_s): SurfaceTables<N>,
    ) -> Self {
        let n = ZERO_DYNAMICS_STEPS;
        ZeroDynamicsMap {
            shape,
            q_minus,
            dq_minus_unit,
            q_plus,
            dq_plus_unit,
            delta,
            phi: phi_s[n],
            psi: psi_s[n],
            points,
            coeff,
            phi_s,
            psi_s,
        }
    }

    /// q̈ on the surface at s = 0 for ṡ² = `z`: q_d′ s̈ + q_d″ ṡ², s̈ = a₁ z + a₂.
    pub fn start_acceleration(&self, z: f64) -> SVector<f64, N> {
        let (p, (a1, a2)) = (&self.points[0], self.coeff[0]);
        p.dq_ds * (a1 * z + a2) + p.ddq_ds * z
    }

    /// The step's potential barrier in the zero dynamics ([`EnergyBarrier`]).
    pub fn barrier(&self) -> EnergyBarrier {
        EnergyBarrier::from_tables(&self.phi_s, &self.psi_s)
    }

    /// The restricted Poincaré map z⁺ ↦ δ²(Φ z⁺ + Ψ).
    pub fn poincare(&self, z_plus: f64) -> f64 {
        self.delta * self.delta * (self.phi * z_plus + self.psi)
    }

    /// Its slope δ²Φ: the eigenvalue of the restricted map.
    pub fn eigenvalue(&self) -> f64 {
        self.delta * self.delta * self.phi
    }

    /// The fixed point z* = δ²Ψ/(1 − δ²Φ) (may be negative or infinite: then no orbit).
    pub fn fixed_point(&self) -> f64 {
        let d2 = self.delta * self.delta;
        d2 * self.psi / (1.0 - d2 * self.phi)
    }

    /// Smallest ṡ² along the step from z⁺ at the grid points.
    pub fn z_min(&self, z_plus: f64) -> f64 {
        self.phi_s
            .iter()
            .zip(&self.psi_s)
            .map(|(p, s)| p * z_plus + s)
            .fold(f64::INFINITY, f64::min)
    }

    /// The step from ṡ⁺² = `z_plus`: z(s) and t(s) by RK4 on the grid, and the state, torques
    /// and ground reaction at the grid points.
    pub fn step<M: Model<N, NE>, const NE: usize>(
        &self,
        model: &M,
        actuators: &Actuators<N, NU, NU>,
        z_plus: f64,
    ) -> ZeroDynamicsStep<N, NU> {
        let n = ZERO_DYNAMICS_STEPS;
        let h = 1.0 / n as f64;
        let g =
            |(a1, a2): (f64, f64), z: f64| (2.0 * a1 * z + 2.0 * a2, 1.0 / z.max(Z_FLOOR).sqrt());
        let coeff = &self.coeff;
        let mut z = vec![z_plus; n + 1];
        let mut t = vec![0.0; n + 1];
        let mut z_min = z_plus;
        for i in 0..n {
            let (c0, cm, c1) = (coeff[2 * i], coeff[2 * i + 1], coeff[2 * i + 2]);
            let k1 = g(c0, z[i]);
            let k2 = g(cm, z[i] + 0.5 * h * k1.0);
            let k3 = g(cm, z[i] + 0.5 * h * k2.0);
            let k4 = g(c1, z[i] + h * k3.0);
            z[i + 1] = z[i] + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            t[i + 1] = t[i] + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            z_min = z_min.min(z[i + 1]).min(z[i] + 0.5 * h * k2.0);
        }
        let b = actuators.b;
        let btb = b.transpose() * b;
        let samples = (0..=n)
            .map(|i| {
                let p = &self.points[2 * i];
                let (a1, a2) = coeff[2 * i];
                let zi = z[i].max(0.0);
                let dq = p.dq_ds * zi.sqrt();
                let qdd = p.dq_ds * (a1 * zi + a2) + p.ddq_ds * zi;
                let (d, bias) = model.dynamics(&p.q, &dq);
                let gamma = d * qdd + bias;
                let u = linalg::solve_vector(&btb, &(b.transpose() * gamma), 1e-12)
                    .unwrap_or(SVector::repeat(f64::NAN));
                GaitSample {
                    s: p.s,
                    t: t[i],
                    q: p.q,
                    dq,
                    u,
                    ground_reaction: model.ground_reaction(&p.q, &dq, &qdd),
                    swing_height: model.swing_foot_bottom(&p.q).y,
                }
            })
            .collect();
        ZeroDynamicsStep {
            duration: t[n],
            z,
            z_min,
            samples,
        }
    }
}

/// The potential barrier a step must climb on the zero dynamics (docs/control.md, "Energy
/// margin").
///
/// From phase s⁺ with ṡ⁺² = z⁺ the zero dynamics give `z(s) = Φ(s, s⁺) z⁺ + Ψ(s, s⁺)` with
/// `Φ(s, s⁺) = Φ(s)/Φ(s⁺)` and `Ψ(s, s⁺) = Ψ(s) − Φ(s, s⁺) Ψ(s⁺)`. Φ is positive, so the step
/// reaches s = 1 (ṡ never falls to zero: no backward fall) iff
/// `z⁺ > z_c(s⁺) = Φ(s⁺) · max_{s ≥ s⁺} (r(s) − r(s⁺))` with `r = −Ψ/Φ`. Since the zero
/// dynamics' kinetic energy at fixed s is proportional to ṡ², the **energy margin**
/// `1 − z_c(s⁺)/z⁺` is the fraction of the step's starting kinetic energy left at its hardest
/// point: 1 with no barrier, 0 at stalling, negative for a step that falls back.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyBarrier {
    /// Φ(s) on the grid s = i/n.
    phi: Vec<f64>,
    /// r(s) = −Ψ(s)/Φ(s) on the grid.
    r: Vec<f64>,
    /// max_{s_j ≥ s_i} r(s_j): the suffix maxima of r.
    r_ahead: Vec<f64>,
}

impl EnergyBarrier {
    fn from_tables(phi: &[f64], psi: &[f64]) -> Self {
        let r: Vec<f64> = phi.iter().zip(psi).map(|(p, q)| -q / p).collect();
        let mut r_ahead = r.clone();
        for i in (0..r.len().saturating_sub(1)).rev() {
            r_ahead[i] = r_ahead[i].max(r_ahead[i + 1]);
        }
        EnergyBarrier {
            phi: phi.to_vec(),
            r,
            r_ahead,
        }
    }

    /// Grid index and weight for linear interpolation at s, clamped to [0, 1]: a step that
    /// starts before s = 0 (an early touchdown) is measured from s = 0.
    fn bracket(&self, s: f64) -> (usize, f64) {
        let n = self.phi.len() - 1;
        let x = (s.clamp(0.0, 1.0) * n as f64).min(n as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(1));
        (i, x - i as f64)
    }

    /// The smallest ṡ⁺² with which a step starting at phase `s_plus` reaches s = 1 (0 when the
    /// step has no barrier ahead).
    pub fn critical_z(&self, s_plus: f64) -> f64 {
        let (i, w) = self.bracket(s_plus);
        let lerp = |v: &[f64]| v[i] * (1.0 - w) + v[(i + 1).min(v.len() - 1)] * w;
        let (phi, r) = (lerp(&self.phi), lerp(&self.r));
        let ahead = self.r_ahead[(i + 1).min(self.r.len() - 1)].max(r);
        (phi * (ahead - r)).max(0.0)
    }

    /// The energy margin `1 − z_c(s⁺)/z⁺` of a step starting at `s_plus` with ṡ⁺² = `z_plus`
    /// (−∞ for z⁺ ≤ 0).
    pub fn margin(&self, z_plus: f64, s_plus: f64) -> f64 {
        if !(z_plus > 0.0) {
            return f64::NEG_INFINITY;
        }
        1.0 - self.critical_z(s_plus) / z_plus
    }
}

/// Complete the shape and find its periodic orbit on the zero dynamics.
pub fn analyse<
    M: Model<N, NE>,
    const N: usize,
    const NE: usize,
    const NU: usize,
    const K: usize,
>(
    model: &M,
    actuators: &Actuators<N, NU, NU>,
    shape: &GaitShape<N, NU, K>,
    guess: &SVector<f64, N>,
) -> Result<ZeroDynamicsGait<N, NU, K>, GaitError> {
    let map = zero_dynamics(model, actuators, shape, guess)?;
    let z_star = map.fixed_point();
    if !(z_star > 0.0 && z_star.is_finite()) {
        return Err(GaitError::NoOrbit {
            z_star,
            z_min: f64::NAN,
        });
    }
    let step = map.step(model, actuators, z_star);
    if !(step.z_min > 0.0) {
        return Err(GaitError::NoOrbit {
            z_star,
            z_min: step.z_min,
        });
    }
    let ds_plus = z_star.sqrt();
    let ds_minus = step.z[ZERO_DYNAMICS_STEPS].sqrt();
    Ok(ZeroDynamicsGait {
        shape: map.shape,
        q_plus: map.q_plus,
        dq_plus: map.dq_plus_unit * (ds_plus / map.delta),
        q_minus: map.q_minus,
        dq_minus: map.dq_minus_unit * ds_minus,
        delta: map.delta,
        phi: map.phi,
        psi: map.psi,
        z_star,
        eigenvalue: map.eigenvalue(),
        step_period: step.duration,
        samples: step.samples,
    })
}
