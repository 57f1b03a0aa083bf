//! `biped.Model`: the equations of motion of the four models (docs/model.md), one state or many.

use crate::convert::{
    FloatArray, States, lab_error, matrices, same_count, scalars, states, to_python, value_error,
    vectors,
};
use biped_lab::LabError;
use biped_lab::input::check_finite;
use biped_model::{AnyModel, Compass, Human6, Model as _, RoundFoot, Subject, ThreeLink};
use nalgebra::SVector;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// Above this many states a vectorised call releases the GIL while it computes.
const DETACH_STATES: usize = 64;

/// Runs `$body` with `$m` bound to the concrete model (a macro rather than a
/// `biped_model::ModelTask`, so each method's body stays one expression).
macro_rules! with_model {
    ($self:expr, $m:ident => $body:expr) => {
        match &$self.inner {
            AnyModel::Human6($m) => $body,
            AnyModel::Compass($m) => $body,
            AnyModel::RoundFoot($m) => $body,
            AnyModel::ThreeLink($m) => $body,
        }
    };
}

/// A planar biped model: `D(q) q̈ + C(q, q̇) q̇ + G(q) = Γ` (docs/model.md).
///
/// `Model(name, subject=None, params=None)`: `name` is `human6`, `compass`, `roundfoot` or
/// `threelink`; `subject` (`slow`, `average`, `fast`; human6 only, default `average`) chooses
/// the human model's anthropometry; `params` is a dict of parameters that replace the defaults
/// (the subject's for human6), each checked against its allowed range.
///
/// Every method takes one state (`q` of shape `(N,)`) or many (`(n, N)`, one state per row)
/// and returns accordingly.
#[pyclass(frozen, module = "biped._biped", name = "Model")]
pub struct Model {
    inner: AnyModel,
}

/// `params` replacing fields of `base`: unknown names, non-numbers and non-finite values are
/// refused with the field named; the ranges are checked by the model's constructor.
fn overlay<P: Serialize + DeserializeOwned>(
    model: &str,
    base: &P,
    params: &Bound<'_, PyDict>,
) -> PyResult<P> {
    let mut value = serde_json::to_value(base).map_err(|e| value_error(e.to_string()))?;
    let fields = value
        .as_object_mut()
        .ok_or_else(|| value_error("parameters are not a struct"))?;
    for (key, v) in params.iter() {
        let key: String = key
            .cast::<PyString>()
            .map_err(|_| value_error("`params`: keys must be parameter names (strings)"))?
            .to_string();
        if !fields.contains_key(&key) {
            let allowed: Vec<&str> = fields.keys().map(String::as_str).collect();
            return Err(value_error(format!(
                "`params`: {model} has no parameter `{key}`: allowed {}",
                allowed.join(", ")
            )));
        }
        let x: f64 = if v.is_instance_of::<PyBool>() {
            None
        } else {
            v.extract::<f64>().ok()
        }
        .ok_or_else(|| {
            value_error(format!(
                "{model} parameter `{key}` is {}: expected a finite number",
                v.get_type()
                    .name()
                    .map_or_else(|_| "not a number".into(), |n| format!("a {n}"))
            ))
        })?;
        let number = serde_json::Number::from_f64(x).ok_or_else(|| {
            value_error(format!("{model} parameter `{key}` must be finite, got {x}"))
        })?;
        fields.insert(key, serde_json::Value::Number(number));
    }
    serde_json::from_value(value).map_err(|e| value_error(format!("`params`: {e}")))
}

fn build(
    name: &str,
    subj: Option<Subject>,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<AnyModel> {
    if subj.is_some() && name != "human6" {
        return Err(value_error("`subject` applies to the human6 model only"));
    }
    let params_err = |e: biped_model::ParamError| lab_error(LabError::Params(e));
    Ok(match name {
        "human6" => {
            let base = Human6::for_subject(subj.unwrap_or(Subject::Average));
            match params {
                None => AnyModel::Human6(base),
                Some(p) => AnyModel::Human6(
                    Human6::new(overlay(name, base.params(), p)?).map_err(params_err)?,
                ),
            }
        }
        "compass" => AnyModel::Compass(match params {
            None => Compass::default(),
            Some(p) => {
                Compass::new(overlay(name, Compass::default().params(), p)?).map_err(params_err)?
            }
        }),
        "roundfoot" => AnyModel::RoundFoot(match params {
            None => RoundFoot::default(),
            Some(p) => RoundFoot::new(overlay(name, RoundFoot::default().params(), p)?)
                .map_err(params_err)?,
        }),
        "threelink" => AnyModel::ThreeLink(match params {
            None => ThreeLink::default(),
            Some(p) => ThreeLink::new(overlay(name, ThreeLink::default().params(), p)?)
                .map_err(params_err)?,
        }),
        other => {
            return Err(value_error(format!(
                "`name`: unknown model `{other}`: allowed human6, compass, roundfoot, threelink"
            )));
        }
    })
}

/// Evaluate `f` on every state, writing `width` outputs per state; the outputs must be finite
/// (a finite but huge input overflows), else the error names `output` and the state.
fn each_state<const N: usize>(
    py: Python<'_>,
    output: &str,
    inputs: &[&States<'_>],
    width: usize,
    f: impl Fn(&[SVector<f64, N>; 3], &mut [f64]) -> Result<(), StateError> + Send + Sync,
) -> PyResult<Vec<f64>> {
    let count = inputs[0].count;
    let single = inputs[0].single;
    let slices: Vec<&[f64]> = inputs.iter().map(|s| &*s.data).collect();
    let run = || -> Result<Vec<f64>, StateError> {
        let mut out = vec![0.0; count * width];
        let mut x = [SVector::<f64, N>::zeros(); 3];
        for (k, chunk) in out.chunks_exact_mut(width.max(1)).enumerate() {
            for (j, s) in slices.iter().enumerate() {
                x[j] = SVector::<f64, N>::from_column_slice(&s[k * N..(k + 1) * N]);
            }
            f(&x, chunk).map_err(|e| {
                if single {
                    e
                } else {
                    StateError::At {
                        k,
                        source: Box::new(e),
                    }
                }
            })?;
            if !chunk.iter().all(|v| v.is_finite()) {
                let name = if single {
                    output.to_string()
                } else {
                    format!("{output}[{k}]")
                };
                return Err(StateError::NotFinite(check_finite(&name, chunk).err()));
            }
        }
        Ok(out)
    };
    let result = if count > DETACH_STATES {
        py.detach(run)
    } else {
        run()
    };
    result.map_err(|e| value_error(e.to_string()))
}

/// Row-major entries of a fixed-size matrix into `out`.
fn put_matrix<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>, out: &mut [f64]) {
    for i in 0..R {
        for j in 0..C {
            out[i * C + j] = m[(i, j)];
        }
    }
}

/// Why a state could not be evaluated; its text (with the state's index among several) is the
/// `ValueError`'s message.
#[derive(Debug, thiserror::Error)]
enum StateError {
    /// D(q) is not positive definite.
    #[error("the mass matrix D(q) is not positive definite (a non-physical state)")]
    NotPositiveDefinite,
    /// An output that is not finite: the first, named (none named: empty text).
    #[error("{}", .0.as_ref().map_or_else(String::new, |e| e.to_string()))]
    NotFinite(#[source] Option<LabError>),
    /// The error of state `k` of several.
    #[error("state {k}: {source}")]
    At {
        /// The state's index.
        k: usize,
        /// Its error.
        #[source]
        source: Box<StateError>,
    },
}

#[pymethods]
impl Model {
    #[new]
    #[pyo3(signature = (name, subject=None, params=None))]
    fn new(
        name: &str,
        subject: Option<&str>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let subj = subject.map(crate::convert::subject).transpose()?;
        Ok(Model {
            inner: build(name, subj, params)?,
        })
    }

    /// The model's name (`human6`, `compass`, `roundfoot`, `threelink`).
    #[getter]
    fn name(&self) -> &'static str {
        with_model!(self, m => model_name(m))
    }

    /// Number of coordinates N.
    #[getter]
    fn dof(&self) -> usize {
        with_model!(self, m => coordinates(m).len())
    }

    /// Names of the coordinates, in order.
    #[getter]
    fn coordinates(&self) -> Vec<&'static str> {
        with_model!(self, m => coordinates(m))
    }

    /// The parameters as a dict (every field of the model's parameter struct).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, m => to_python(py, m.params()))
    }

    /// Total mass [kg].
    #[getter]
    fn total_mass(&self) -> f64 {
        with_model!(self, m => m.total_mass())
    }

    fn __repr__(&self) -> String {
        with_model!(self, m => format!("Model('{}')", model_name(m)))
    }

    /// `(D, bias)`: the mass matrix D(q) and C(q, q̇) q̇ + G(q), computed together.
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        q: FloatArray<'py>,
        dq: FloatArray<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        with_model!(self, m => dynamics(py, m, &q, &dq))
    }

    /// The mass matrix D(q).
    fn mass_matrix<'py>(&self, py: Python<'py>, q: FloatArray<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, m => mass_matrix(py, m, &q))
    }

    /// The Coriolis matrix C(q, q̇) (Christoffel form).
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        q: FloatArray<'py>,
        dq: FloatArray<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, m => coriolis(py, m, &q, &dq))
    }

    /// The gravity vector G(q) = ∂V/∂q.
    fn gravity<'py>(&self, py: Python<'py>, q: FloatArray<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, m => gravity(py, m, &q))
    }

    /// q̈ = D⁻¹(Γ − C q̇ − G) for generalised forces `u` = Γ (N entries per state; default 0).
    #[pyo3(signature = (q, dq, u=None))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: FloatArray<'py>,
        dq: FloatArray<'py>,
        u: Option<FloatArray<'py>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, m => forward_dynamics(py, m, &q, &dq, u.as_ref()))
    }

    /// Total mechanical energy ½ q̇ᵀ D q̇ + V(q) [J].
    fn energy<'py>(
        &self,
        py: Python<'py>,
        q: FloatArray<'py>,
        dq: FloatArray<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, m => energy(py, m, &q, &dq, Energy::Total))
    }

    /// Kinetic energy ½ q̇ᵀ D q̇ [J].
    fn kinetic_energy<'py>(
        &self,
        py: Python<'py>,
        q: FloatArray<'py>,
        dq: FloatArray<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, m => energy(py, m, &q, &dq, Energy::Kinetic))
    }

    /// Potential energy V(q) [J].
    fn potential_energy<'py>(
        &self,
        py: Python<'py>,
        q: FloatArray<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, m => energy(py, m, &q, &q, Energy::Potential))
    }

    /// Hip position (x, y) [m] in the ground frame.
    fn hip<'py>(&self, py: Python<'py>, q: FloatArray<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, m => hip(py, m, &q))
    }
}

fn model_name<M: biped_model::Model<N, NE>, const N: usize, const NE: usize>(
    _: &M,
) -> &'static str {
    M::NAME
}

fn coordinates<M: biped_model::Model<N, NE>, const N: usize, const NE: usize>(
    _: &M,
) -> Vec<&'static str> {
    M::COORDINATES.to_vec()
}

fn dynamics<'py, M: biped_model::Model<N, NE>, const N: usize, const NE: usize>(
    py: Python<'py>,
    m: &M,
    q: &FloatArray<'py>,
    dq: &FloatArray<'py>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let q = states("q", M::NAME, N, q)?;
    let dq = states("dq", M::NAME, N, dq)?;
    same_count("dq", &q, "q", &dq)?;
    let (n, single) = (q.count, q.single);
    let (qs, dqs) = (&*q.data, &*dq.data);
    // The hot path of the vectorised call: D and the bias written straight into their arrays.
    let run = || -> Result<(Vec<f64>, Vec<f64>), StateError> {
        let mut d = Vec::with_capacity(n * N * N);
        let mut h = Vec::with_capacity(n * N);
        for k in 0..n {
            let x = SVector::<f64, N>::from_column_slice(&qs[k * N..(k + 1) * N]);
            let v = SVector::<f64, N>::from_column_slice(&dqs[k * N..(k + 1) * N]);
            let (dm, hv) = m.dynamics(&x, &v);
            for i in 0..N {
                for j in 0..N {
                    d.push(dm[(i, j)]);
                }
            }
            h.extend_from_slice(hv.as_slice());
            if !d[k * N * N..]
                .iter()
                .chain(&h[k * N..])
                .all(|a| a.is_finite())
            {
                let at = |name: &str| {
                    if single {
                        name.to_string()
                    } else {
                        format!("{name}[{k}]")
                    }
                };
                let e = check_finite(&at("mass_matrix"), &d[k * N * N..])
                    .and_then(|()| check_finite(&at("bias"), &h[k * N..]));
                return Err(StateError::NotFinite(e.err()));
            }
        }
        Ok((d, h))
    };
    let (d, h) = if n > DETACH_STATES {
        py.detach(run)
    } else {
        run()
    }
    .map_err(|e| value_error(e.to_string()))?;
    Ok((
        matrices(py, single, n, N, N, d)?,
        vectors(py, single, n, N, h)?,
    ))
}

fn mass_matrix<'py, M: biped_model::Model<N, NE>, const N: usize, const NE: usize>(
    py: Python<'py>,
    m: &M,
    q: &FloatArray<'py>,
) -> PyResult<Bound<'py, PyAny>> {
    let q = states("q", M::NAME, N, q)?;
    let out = each_state::<N>(py, "mass_matrix", &[&q], N * N, |x, out| {
        put_matrix(&m.mass_matrix(&x[0]), out);
        Ok(())
    })?;
    matrices(py, q.single, q.count, N, N, out)
}

fn coriolis<'py, M: biped_model::Model<N, NE>, const N: usize, const NE: usize>(
    py: Python<'py>,
    m: &M,
    q: &FloatArray<'py>,
    dq: &FloatArray<'py>,
) -> PyResult<Bound<'py, PyAny>> {
    let q = states("q", M::NAME, N, q)?;
    let dq = states("dq", M::NAME, N, dq)?;
    same_count("dq", &q, "q", &dq)?;
    let out = each_state::<N>(py, "coriolis", &[&q, &dq], N * N, |x, out| {
        put_matrix(&m.coriolis_matrix(&x[0], &x[1]), out);
        Ok(())
    })?;
    matrices(py, q.single, q.count, N, N, out)
}

fn gravity<'py, M: biped_model::Model<N, NE>, const N: usize, const NE: usize>(
    py: Python<'py>,
    m: &M,
    q: &FloatArray<'py>,
) -> PyResult<Bound<'py, PyAny>> {
    let q = states("q", M::NAME, N, q)?;
    let out = each_state::<N>(py, "gravity", &[&q], N, |x, out| {
        out.copy_from_slice(m.gravity(&x[0]).as_slice());
        Ok(())
    })?;
    vectors(py, q.single, q.count, N, out)
}

fn forward_dynamics<'py, M: biped_model::Model<N, NE>, const N: usize, const NE: usize>(
    py: Python<'py>,
    m: &M,
    q: &FloatArray<'py>,
    dq: &FloatArray<'py>,
    u: Option<&FloatArray<'py>>,
) -> PyResult<Bound<'py, PyAny>> {
    let q = states("q", M::NAME, N, q)?;
    let dq = states("dq", M::NAME, N, dq)?;
    same_count("dq", &q, "q", &dq)?;
    let out = match u {
        None => each_state::<N>(py, "forward_dynamics", &[&q, &dq], N, |x, out| {
            let a = m
                .forward_dynamics(&x[0], &x[1], &SVector::zeros())
                .ok_or(StateError::NotPositiveDefinite)?;
            out.copy_from_slice(a.as_slice());
            Ok(())
        })?,
        Some(u) => {
            let u = states("u", M::NAME, N, u)?;
            same_count("u", &q, "q", &u)?;
            each_state::<N>(py, "forward_dynamics", &[&q, &dq, &u], N, |x, out| {
                let a = m
                    .forward_dynamics(&x[0], &x[1], &x[2])
                    .ok_or(StateError::NotPositiveDefinite)?;
                out.copy_from_slice(a.as_slice());
                Ok(())
            })?
        }
    };
    vectors(py, q.single, q.count, N, out)
}

#[derive(Clone, Copy)]
enum Energy {
    Total,
    Kinetic,
    Potential,
}

fn energy<'py, M: biped_model::Model<N, NE>, const N: usize, const NE: usize>(
    py: Python<'py>,
    m: &M,
    q: &FloatArray<'py>,
    dq: &FloatArray<'py>,
    which: Energy,
) -> PyResult<Bound<'py, PyAny>> {
    let q = states("q", M::NAME, N, q)?;
    let dq = match which {
        Energy::Potential => None,
        _ => {
            let dq = states("dq", M::NAME, N, dq)?;
            same_count("dq", &q, "q", &dq)?;
            Some(dq)
        }
    };
    let mut inputs = vec![&q];
    inputs.extend(dq.as_ref());
    let name = match which {
        Energy::Total => "energy",
        Energy::Kinetic => "kinetic_energy",
        Energy::Potential => "potential_energy",
    };
    let out = each_state::<N>(py, name, &inputs, 1, |x, out| {
        out[0] = match which {
            Energy::Total => m.energy(&x[0], &x[1]),
            Energy::Kinetic => m.kinetic_energy(&x[0], &x[1]),
            Energy::Potential => m.potential_energy(&x[0]),
        };
        Ok(())
    })?;
    scalars(py, q.single, out)
}

fn hip<'py, M: biped_model::Model<N, NE>, const N: usize, const NE: usize>(
    py: Python<'py>,
    m: &M,
    q: &FloatArray<'py>,
) -> PyResult<Bound<'py, PyAny>> {
    let q = states("q", M::NAME, N, q)?;
    let out = each_state::<N>(py, "hip", &[&q], 2, |x, out| {
        out.copy_from_slice(m.hip(&x[0]).as_slice());
        Ok(())
    })?;
    vectors(py, q.single, q.count, 2, out)
}
