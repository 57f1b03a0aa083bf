//! `biped eom`: the equations of motion of a model at one state.

use crate::LabError;
use crate::input::{check_finite, check_finite_rows, read_params, vector};
use biped_model::{
    AnyModel, Compass, Human6, Model, ModelName, ModelTask, RoundFoot, Subject, ThreeLink,
};
use serde::Serialize;
use std::path::Path;

/// D, C, G and the energies at one state.
#[derive(Debug, Serialize)]
pub struct EomReport {
    /// Model name.
    pub model: &'static str,
    /// Coordinate names.
    pub coordinates: Vec<&'static str>,
    /// q.
    pub q: Vec<f64>,
    /// q̇.
    pub dq: Vec<f64>,
    /// D(q), row by row.
    pub mass_matrix: Vec<Vec<f64>>,
    /// C(q, q̇), row by row.
    pub coriolis: Vec<Vec<f64>>,
    /// G(q).
    pub gravity: Vec<f64>,
    /// ½ q̇ᵀ D q̇.
    pub kinetic_energy: f64,
    /// V(q).
    pub potential_energy: f64,
    /// q̈ under zero generalised force.
    pub passive_acceleration: Option<Vec<f64>>,
    /// Hip position.
    pub hip: [f64; 2],
}

fn rows<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect()
}

fn report<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    q: &[f64],
    dq: &[f64],
) -> Result<EomReport, LabError> {
    let q = vector::<N>("q", M::NAME, q)?;
    let dq = vector::<N>("dq", M::NAME, dq)?;
    let hip = model.hip(&q);
    let report = EomReport {
        model: M::NAME,
        coordinates: M::COORDINATES.to_vec(),
        q: q.iter().copied().collect(),
        dq: dq.iter().copied().collect(),
        mass_matrix: rows(&model.mass_matrix(&q)),
        coriolis: rows(&model.coriolis_matrix(&q, &dq)),
        gravity: model.gravity(&q).iter().copied().collect(),
        kinetic_energy: model.kinetic_energy(&q, &dq),
        potential_energy: model.potential_energy(&q),
        passive_acceleration: model
            .forward_dynamics(&q, &dq, &nalgebra::SVector::zeros())
            .map(|a| a.iter().copied().collect()),
        hip: [hip.x, hip.y],
    };
    report.check_finite()?;
    Ok(report)
}

impl EomReport {
    /// Every number of the report is finite; otherwise the error names the first output that
    /// is not (a finite but huge input, e.g. q̇ = 1e308 or a mass of 1e308, overflows).
    pub fn check_finite(&self) -> Result<(), LabError> {
        check_finite("q", &self.q)?;
        check_finite("dq", &self.dq)?;
        check_finite_rows("mass_matrix", &self.mass_matrix)?;
        check_finite_rows("coriolis", &self.coriolis)?;
        check_finite("gravity", &self.gravity)?;
        check_finite("kinetic_energy", &[self.kinetic_energy])?;
        check_finite("potential_energy", &[self.potential_energy])?;
        if let Some(a) = &self.passive_acceleration {
            check_finite("passive_acceleration", a)?;
        }
        check_finite("hip", &self.hip)
    }
}

/// Model `name` from `params` (JSON) or its defaults (`subject` chooses the human model's
/// subject).
pub fn build_model(
    name: ModelName,
    params: Option<&Path>,
    subject: Option<Subject>,
) -> Result<AnyModel, LabError> {
    check_subject(name, params, subject)?;
    Ok(match params {
        None => AnyModel::default_of(name, subject),
        Some(path) => match name {
            ModelName::Human6 => AnyModel::Human6(Human6::new(read_params(path)?)?),
            ModelName::Compass => AnyModel::Compass(Compass::new(read_params(path)?)?),
            ModelName::Roundfoot => AnyModel::RoundFoot(RoundFoot::new(read_params(path)?)?),
            ModelName::Threelink => AnyModel::ThreeLink(ThreeLink::new(read_params(path)?)?),
        },
    })
}

/// Build model `name` from `params` (JSON) or its defaults (`subject` chooses the human
/// model's subject) and run `task` on it.
pub fn with_model<T: ModelTask<Output = Result<O, LabError>>, O>(
    name: ModelName,
    params: Option<&Path>,
    subject: Option<Subject>,
    task: T,
) -> Result<O, LabError> {
    build_model(name, params, subject)?.run(task)
}

/// A model's parameters as a JSON object.
fn params_value(m: &AnyModel) -> serde_json::Value {
    match m {
        AnyModel::Human6(m) => serde_json::to_value(m.params()),
        AnyModel::Compass(m) => serde_json::to_value(m.params()),
        AnyModel::RoundFoot(m) => serde_json::to_value(m.params()),
        AnyModel::ThreeLink(m) => serde_json::to_value(m.params()),
    }
    .expect("parameters serialise")
}

/// Model `name` with the parameters `values` (a JSON object), if they are valid.
fn model_with(name: ModelName, values: serde_json::Value) -> Option<AnyModel> {
    Some(match name {
        ModelName::Human6 => {
            AnyModel::Human6(Human6::new(serde_json::from_value(values).ok()?).ok()?)
        }
        ModelName::Compass => {
            AnyModel::Compass(Compass::new(serde_json::from_value(values).ok()?).ok()?)
        }
        ModelName::Roundfoot => {
            AnyModel::RoundFoot(RoundFoot::new(serde_json::from_value(values).ok()?).ok()?)
        }
        ModelName::Threelink => {
            AnyModel::ThreeLink(ThreeLink::new(serde_json::from_value(values).ok()?).ok()?)
        }
    })
}

/// Run `eval` on model `name` at (q, q̇). When an output is not finite although every input is
/// (a finite but absurd input such as q̇ = 1e308 or a mass of 1e308 overflows), the error names
/// the input that caused it: the first entry of `--dq` or `--q`, or field of `--params`, that
/// alone gives finite outputs when it is set to 0 (to its default for a parameter); else the
/// flag whose whole value does; else all of them.
pub fn run_naming_input<O>(
    name: ModelName,
    q: &[f64],
    dq: &[f64],
    params: Option<&Path>,
    subject: Option<Subject>,
    eval: impl Fn(&AnyModel, &[f64], &[f64]) -> Result<O, LabError>,
) -> Result<O, LabError> {
    let model = build_model(name, params, subject)?;
    let (output, value) = match eval(&model, q, dq) {
        Err(LabError::NotFinite { output, value }) => (output, value),
        r => return r,
    };
    let fine = |m: &AnyModel, q: &[f64], dq: &[f64]| {
        !matches!(eval(m, q, dq), Err(LabError::NotFinite { .. }))
    };
    let entry = |flag: &str, v: &[f64], with: &dyn Fn(&[f64]) -> bool| {
        (0..v.len()).find_map(|k| {
            let mut w = v.to_vec();
            w[k] = 0.0;
            (v[k] != 0.0 && with(&w)).then(|| format!("`--{flag}` entry {k} ({:e})", v[k]))
        })
    };
    let param = || -> Option<String> {
        let path = params?;
        let mine = params_value(&model);
        let defaults = params_value(&AnyModel::default_of(name, None));
        let (m, d) = (mine.as_object()?, defaults.as_object()?);
        m.iter().find_map(|(k, v)| {
            let default = d.get(k)?;
            if v == default {
                return None;
            }
            let mut changed = mine.clone();
            changed[k] = default.clone();
            let other = model_with(name, changed)?;
            fine(&other, q, dq)
                .then(|| format!("`--params` field `{k}` ({v}, in `{}`)", path.display()))
        })
    };
    let zeros = |v: &[f64]| vec![0.0; v.len()];
    let input = entry("dq", dq, &|w| fine(&model, q, w))
        .or_else(|| entry("q", q, &|w| fine(&model, w, dq)))
        .or_else(param)
        .or_else(|| fine(&model, q, &zeros(dq)).then(|| "`--dq`".to_string()))
        .or_else(|| fine(&model, &zeros(q), dq).then(|| "`--q`".to_string()))
        .or_else(|| {
            let defaults = AnyModel::default_of(name, None);
            (params.is_some() && fine(&defaults, q, dq)).then(|| "`--params`".to_string())
        })
        .unwrap_or_else(|| "the inputs together (`--q`, `--dq`, `--params`)".to_string());
    Err(LabError::InputTooLarge {
        input,
        output,
        value,
    })
}

struct EomTask<'a> {
    q: &'a [f64],
    dq: &'a [f64],
}

impl ModelTask for EomTask<'_> {
    type Output = Result<EomReport, LabError>;
    fn run<M: Model<N, NE>, const N: usize, const NE: usize>(
        self,
        model: &M,
    ) -> Result<EomReport, LabError> {
        report(model, self.q, self.dq)
    }
}

/// Evaluate model `name` at (q, q̇), with parameters from `params` (JSON) or the defaults
/// (`subject` chooses the human model's subject).
pub fn run(
    name: ModelName,
    q: &[f64],
    dq: &[f64],
    params: Option<&Path>,
    subject: Option<Subject>,
) -> Result<EomReport, LabError> {
    run_naming_input(name, q, dq, params, subject, |m, q, dq| {
        m.run(EomTask { q, dq })
    })
}

/// `--subject` applies only to the human model without a parameter file.
pub fn check_subject(
    name: ModelName,
    params: Option<&Path>,
    subject: Option<Subject>,
) -> Result<(), LabError> {
    if subject.is_some() && (name != ModelName::Human6 || params.is_some()) {
        return Err(LabError::Usage(
            "`--subject` applies to the human6 model without `--params`".into(),
        ));
    }
    Ok(())
}
