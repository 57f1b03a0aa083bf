//! `biped impact`: the impact and relabelling map at one pre-impact state.

use crate::LabError;
use crate::eom::run_naming_input;
use crate::input::{check_finite, vector};
use biped_model::{Model, ModelName, ModelTask, Subject};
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

/// Friction coefficient used to judge the impact (docs/hybrid.md default).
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
    let report = ImpactReport {
        model: M::NAME,
        q_plus: imp.q_plus.iter().copied().collect(),
        dq_plus: imp.dq_plus.iter().copied().collect(),
        impulse: Impulse {
            tangential: imp.impulse.x,
            normal: imp.impulse.y,
        },
        energy_loss: imp.energy_loss,
        invalid_because: imp.validity(FRICTION).err().map(|e| e.to_string()),
    };
    report.check_finite()?;
    Ok(report)
}

impl ImpactReport {
    /// Every number of the report is finite; otherwise the error names the first output that
    /// is not (a NaN impact is not judged physical or not: it is no result).
    pub fn check_finite(&self) -> Result<(), LabError> {
        check_finite("q_plus", &self.q_plus)?;
        check_finite("dq_plus", &self.dq_plus)?;
        check_finite("impulse.tangential", &[self.impulse.tangential])?;
        check_finite("impulse.normal", &[self.impulse.normal])?;
        check_finite("energy_loss", &[self.energy_loss])
    }
}

struct ImpactTask<'a> {
    q: &'a [f64],
    dq: &'a [f64],
}

impl ModelTask for ImpactTask<'_> {
    type Output = Result<ImpactReport, LabError>;
    fn run<M: Model<N, NE>, const N: usize, const NE: usize>(
        self,
        model: &M,
    ) -> Result<ImpactReport, LabError> {
        report(model, self.q, self.dq)
    }
}

/// Apply the impact map of model `name` at the pre-impact state (q, q̇).
pub fn run(
    name: ModelName,
    q: &[f64],
    dq: &[f64],
    params: Option<&Path>,
    subject: Option<Subject>,
) -> Result<ImpactReport, LabError> {
    run_naming_input(name, q, dq, params, subject, |m, q, dq| {
        m.run(ImpactTask { q, dq })
    })
}
