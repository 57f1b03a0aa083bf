//! A device controller written in Python (docs/python.md, "A controller in Python"): any object
//! with `reset(obs)` and `__call__(obs) -> (knee, ankle)`, called at every sample with the
//! observation as a small object of named fields, the GIL taken for the call only.
//!
//! A call that raises, or returns something that is not two finite numbers, is recorded (the
//! exception's type, message and traceback, the step and the time) and its torque is not a
//! number, so the walk ends there with a typed failure naming the controller; the walk's steps
//! before it are kept.

use biped_prosthesis::{DeviceController, Joint, LegRole, Observation, Torque};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use serde::Serialize;
use std::sync::{Arc, Mutex};

/// What went wrong in a Python controller.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct ControllerError {
    /// The exception's type (or `ValueError` for a bad return).
    pub(crate) kind: String,
    /// Its message.
    pub(crate) message: String,
    /// The formatted traceback (empty for a bad return).
    pub(crate) traceback: String,
    /// Steps completed before it.
    pub(crate) step: usize,
    /// Time since the walk began \[s\].
    pub(crate) t: f64,
}

/// A Python object as a device controller.
#[derive(Clone)]
pub(crate) struct PyController {
    object: Arc<Py<PyAny>>,
    name: String,
    /// The first failure, if any.
    pub(crate) error: Arc<Mutex<Option<ControllerError>>>,
}

const NOT_A_TORQUE: Torque = Torque {
    knee: f64::NAN,
    ankle: f64::NAN,
};

impl PyController {
    /// `object` as a controller: it needs a `reset` and to be callable.
    pub(crate) fn new(object: &Bound<'_, PyAny>) -> PyResult<Self> {
        if !object.is_callable() || !object.hasattr("reset")? {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "`prosthesis.controller`: a bundled controller's name, a controller file, or a Python object with reset(obs) and __call__(obs) -> (knee, ankle)",
            ));
        }
        let name = match object.getattr("name") {
            Ok(n) => n.extract::<String>().unwrap_or_default(),
            Err(_) => String::new(),
        };
        let name = if name.is_empty() {
            object.get_type().name()?.to_string()
        } else {
            name
        };
        Ok(PyController {
            object: Arc::new(object.clone().unbind()),
            name,
            error: Arc::new(Mutex::new(None)),
        })
    }

    fn failed(&self) -> bool {
        self.error.lock().map(|e| e.is_some()).unwrap_or(true)
    }

    fn record(&self, py: Python<'_>, e: Option<PyErr>, message: String, obs: &Observation) {
        let (kind, message, traceback) = match e {
            Some(e) => {
                let kind = e
                    .get_type(py)
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_else(|_| "Exception".into());
                let traceback = e
                    .traceback(py)
                    .and_then(|t| t.format().ok())
                    .unwrap_or_default();
                (kind, e.value(py).to_string(), traceback)
            }
            None => ("ValueError".to_string(), message, String::new()),
        };
        if let Ok(mut slot) = self.error.lock()
            && slot.is_none()
        {
            *slot = Some(ControllerError {
                kind,
                message,
                traceback,
                step: obs.step,
                t: obs.t,
            });
        }
    }

    /// Call `method` (or the object itself for `None`) with the observation.
    fn call<'py>(
        &self,
        py: Python<'py>,
        method: Option<&str>,
        obs: &Observation,
    ) -> PyResult<Bound<'py, PyAny>> {
        let o = observation(py, obs)?;
        let object = self.object.bind(py);
        match method {
            Some(m) => object.call_method1(m, (o,)),
            None => object.call1((o,)),
        }
    }
}

/// A joint's angle and rate as an object with `angle` and `velocity`.
fn joint<'py>(py: Python<'py>, j: &Joint) -> PyResult<Bound<'py, PyAny>> {
    let d = PyDict::new(py);
    d.set_item("angle", j.angle)?;
    d.set_item("velocity", j.velocity)?;
    namespace(py, &d)
}

fn namespace<'py>(py: Python<'py>, d: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    py.import("types")?
        .getattr("SimpleNamespace")?
        .call((), Some(d))
}

/// The observation as an object of named fields (SI units, biomechanical signs).
fn observation<'py>(py: Python<'py>, obs: &Observation) -> PyResult<Bound<'py, PyAny>> {
    let d = PyDict::new(py);
    d.set_item("t", obs.t)?;
    d.set_item("t_in_step", obs.t_in_step)?;
    d.set_item("step", obs.step)?;
    d.set_item(
        "role",
        match obs.role {
            LegRole::Stance => "stance",
            LegRole::Swing => "swing",
        },
    )?;
    d.set_item("knee", joint(py, &obs.knee)?)?;
    d.set_item("ankle", joint(py, &obs.ankle)?)?;
    d.set_item("thigh", joint(py, &obs.thigh)?)?;
    d.set_item("load", obs.load)?;
    d.set_item(
        "grf",
        obs.grf.map(|[x, y]| PyTuple::new(py, [x, y])).transpose()?,
    )?;
    d.set_item("cop", obs.cop)?;
    d.set_item("body_weight", obs.body_weight)?;
    d.set_item("body_mass", obs.body_mass)?;
    namespace(py, &d)
}

impl DeviceController for PyController {
    type State = ();
    fn name(&self) -> &str {
        &self.name
    }
    fn start(&self, first: &Observation) {
        Python::attach(|py| {
            if let Err(e) = self.call(py, Some("reset"), first) {
                self.record(py, Some(e), String::new(), first);
            }
        })
    }
    fn torque(&self, _state: &(), obs: &Observation) -> Torque {
        if self.failed() {
            return NOT_A_TORQUE;
        }
        Python::attach(|py| {
            let result = match self.call(py, None, obs) {
                Ok(r) => r,
                Err(e) => {
                    self.record(py, Some(e), String::new(), obs);
                    return NOT_A_TORQUE;
                }
            };
            match result.extract::<(f64, f64)>() {
                Ok((knee, ankle)) if knee.is_finite() && ankle.is_finite() => {
                    Torque { knee, ankle }
                }
                _ => {
                    let shown = result
                        .repr()
                        .map(|r| r.to_string())
                        .unwrap_or_else(|_| "?".into());
                    self.record(
                        py,
                        None,
                        format!(
                            "the controller returned {shown}: not two finite numbers (knee, ankle) in N·m"
                        ),
                        obs,
                    );
                    NOT_A_TORQUE
                }
            }
        })
    }
    fn is_stateless(&self) -> bool {
        false
    }
}
