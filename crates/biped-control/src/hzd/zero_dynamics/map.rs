//! The zero dynamics of a completed shape over one step, `z(s) = Φ(s) z⁺ + Ψ(s)`, its
//! Poincaré map and the integration of a step on it.

use super::barrier::EnergyBarrier;
use super::completion::complete;
use super::gait::{GaitError, GaitSample, GaitShape, SurfacePoint, ZERO_DYNAMICS_STEPS};
use super::surface::surface_point;
use crate::hzd::controller::Actuators;
use crate::hzd::linalg;
use biped_model::Model;
use nalgebra::SVector;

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
