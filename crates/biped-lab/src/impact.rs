//! `biped impact`: the impact and relabelling map at one pre-impact state.

use crate::LabError;
use crate::eom::ModelName;
use crate::input::{read_params, vector};
use biped_model::{Compass, Human6, Model, RoundFoot, Subject, ThreeLink};
use serde::Serialize;
use std::path::Path;

/// The impulse on the new stance foot.
#[derive(Debug, Serialize)]
pub struct Impulse {
    /// Along the ground \[N·s\].
    pub tangential: f64,
    /// Normal to the ground \[N·s\].
    pub normal: f64,
}

/// Post-impact state and impulse.
#[derive(Debug, Serialize)]
pub struct ImpactReport {
    /// Model name.
    pub model: &'static str,
    /// Post-impact coordinates (relabelled).
    pub q_plus: Vec<f64>,
    /// Post-impact velocities (relabelled).
    pub dq_plus: Vec<f64>,
    /// Impulse on the new stance foot.
    pub impulse: Impulse,
    /// Kinetic energy lost \[J\].
    pub energy_loss: f64,
    /// `null` when physical, otherwise why not (friction μ = 0.8).
    pub invalid_because: Option<String>,
}

/// Friction coefficient used to judge the impact (method.md §2 default).
pub const FRICTION: f64 = 0.8;

fn report<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    q: &[f64],
    dq: &[f64],
) -> Result<ImpactReport, LabError> {
    let q = vector::<N>("q", M::NAME, q)?;
    let dq = vector::<N>("dq", M::NAME, dq)?;
    let imp = biped_hybrid::impact(model, &q, &dq)
        .map_err(|e| LabError::Usage(format!("impact at this state: {e}")))?;
    Ok(ImpactReport {
        model: M::NAME,
        q_plus: imp.q_plus.iter().copied().collect(),
        dq_plus: imp.dq_plus.iter().copied().collect(),
        impulse: Impulse {
            tangential: imp.impulse.x,
            normal: imp.impulse.y,
        },
        energy_loss: imp.energy_loss,
        invalid_because: imp.validity(FRICTION).err().map(|e| e.to_string()),
    })
}

/// Apply the impact map of model `name` at the pre-impact state (q, q̇).
pub fn run(
    name: ModelName,
    q: &[f64],
    dq: &[f64],
    params: Option<&Path>,
    subject: Option<Subject>,
) -> Result<ImpactReport, LabError> {
    crate::eom::check_subject(name, params, subject)?;
    match name {
        ModelName::Human6 => {
            let model = match params {
                Some(path) => Human6::new(read_params(path)?)?,
                None => Human6::for_subject(subject.unwrap_or(Subject::Average)),
            };
            report(&model, q, dq)
        }
        ModelName::Compass => {
            let model = params
                .map(read_params)
                .transpose()?
                .map(Compass::new)
                .transpose()?;
            report(&model.unwrap_or_default(), q, dq)
        }
        ModelName::Roundfoot => {
            let model = params
                .map(read_params)
                .transpose()?
                .map(RoundFoot::new)
                .transpose()?;
            report(&model.unwrap_or_default(), q, dq)
        }
        ModelName::Threelink => {
            let model = params
                .map(read_params)
                .transpose()?
                .map(ThreeLink::new)
                .transpose()?;
            report(&model.unwrap_or_default(), q, dq)
        }
    }
}
