//! The phase variable (docs/control.md): horizontal hip progression θ(q) = x(H), rolling
//! included, normalised to s = (θ − θ⁺)/(θ⁻ − θ⁺); or the linearised θ = c·q of the author's
//! code. θ⁺ and θ⁻ are fixed by the periodic gait, so with variability s⁺ ≠ 0 and s⁻ ≠ 1.

use biped_model::Model;
use nalgebra::{SMatrix, SVector};

/// Which function of q is the phase variable.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum PhaseVariable<const N: usize> {
    /// x(H): the hip's horizontal position in the ground frame (exact, with rolling).
    HipProgression,
    /// c·q, a linear combination of the coordinates.
    Linear(#[serde(with = "serde_vector")] SVector<f64, N>),
}

/// The phase variable with its normalisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phase<const N: usize> {
    /// θ(q).
    pub variable: PhaseVariable<N>,
    /// θ at the start of the periodic step.
    pub theta_plus: f64,
    /// θ at the end of the periodic step.
    pub theta_minus: f64,
}

/// θ, ∇θ and q̇ᵀ∇²θ q̇ at one state.
#[derive(Clone, Copy, Debug)]
pub struct PhaseKinematics<const N: usize> {
    /// θ(q).
    pub theta: f64,
    /// ∇θ(q) as a row.
    pub gradient: SMatrix<f64, 1, N>,
    /// q̇ᵀ ∇²θ(q) q̇.
    pub curvature: f64,
}

impl<const N: usize> PhaseVariable<N> {
    /// θ(q).
    pub fn theta<M: Model<N, NE>, const NE: usize>(&self, model: &M, q: &SVector<f64, N>) -> f64 {
        match self {
            PhaseVariable::HipProgression => model.hip(q).x,
            PhaseVariable::Linear(c) => c.dot(q),
        }
    }

    /// θ, ∇θ and q̇ᵀ∇²θ q̇.
    pub fn kinematics<M: Model<N, NE>, const NE: usize>(
        &self,
        model: &M,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> PhaseKinematics<N> {
        match self {
            PhaseVariable::HipProgression => {
                let (hip, jacobian, jdq) = model.hip_kinematics(q, dq);
                PhaseKinematics {
                    theta: hip.x,
                    gradient: jacobian.row(0).into_owned(),
                    curvature: jdq.x,
                }
            }
            PhaseVariable::Linear(c) => PhaseKinematics {
                theta: c.dot(q),
                gradient: c.transpose(),
                curvature: 0.0,
            },
        }
    }
}

impl<const N: usize> Phase<N> {
    /// dθ ↦ ds scale, 1/(θ⁻ − θ⁺).
    pub fn scale(&self) -> f64 {
        1.0 / (self.theta_minus - self.theta_plus)
    }
    /// s(θ).
    pub fn s_of_theta(&self, theta: f64) -> f64 {
        (theta - self.theta_plus) * self.scale()
    }
}

/// Serialise an `SVector` as a plain list.
mod serde_vector {
    use nalgebra::SVector;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub(super) fn serialize<S: Serializer, const N: usize>(
        v: &SVector<f64, N>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        v.as_slice().serialize(s)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<SVector<f64, N>, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        if v.len() != N {
            return Err(serde::de::Error::invalid_length(
                v.len(),
                &"one entry per coordinate",
            ));
        }
        Ok(SVector::<f64, N>::from_column_slice(&v))
    }
}
