//! Conversions between Python and the Rust crates: errors, NumPy arrays of states, serde values.

use biped_lab::LabError;
use numpy::ndarray::{Array2, Array3, ArrayView1, ArrayView2};
use numpy::{
    AllowTypeChange, IntoPyArray, IxDyn, PyArray1, PyArray2, PyArrayLike, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::borrow::Cow;

/// Any array-like of floats (NumPy array of any dtype, list, tuple), converted by NumPy.
pub(crate) type FloatArray<'py> = PyArrayLike<'py, f64, IxDyn, AllowTypeChange>;

/// A library error as a Python exception carrying its message: bad input (a field out of range,
/// a wrong length, a non-finite number) is a `ValueError`; files that cannot be read or written
/// are an `OSError`.
pub(crate) fn lab_error(e: LabError) -> PyErr {
    match e {
        LabError::Read { .. }
        | LabError::Write { .. }
        | LabError::StudyFolder { .. }
        | LabError::WalkRecords { .. } => PyOSError::new_err(e.to_string()),
        e => PyValueError::new_err(e.to_string()),
    }
}

/// A `ValueError` with `message`.
pub(crate) fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// The values of an array in C order (borrowed when the array is contiguous).
pub(crate) fn values<'a>(a: &'a FloatArray<'_>) -> Cow<'a, [f64]> {
    // `as_slice` is memory order, which is C order only for a C-contiguous array (a Fortran
    // array is contiguous too); otherwise the logical (C) order is copied out.
    match a.as_slice() {
        Ok(s) if a.is_c_contiguous() => Cow::Borrowed(s),
        _ => Cow::Owned(a.as_array().iter().copied().collect()),
    }
}

/// States of a model with `n` coordinates: one state `(n,)` or `count` of them `(count, n)`.
pub(crate) struct States<'a> {
    /// The states, state after state.
    pub data: Cow<'a, [f64]>,
    /// Number of states.
    pub count: usize,
    /// Whether a single state was given (a 1-D array): results are then unbatched.
    pub single: bool,
}

/// Read argument `field` as states of model `model` with `n` coordinates; every entry finite.
pub(crate) fn states<'a>(
    field: &'static str,
    model: &'static str,
    n: usize,
    a: &'a FloatArray<'_>,
) -> PyResult<States<'a>> {
    let shape = a.shape();
    let (count, single) = match *shape {
        [len] if len == n => (1, true),
        [len] => {
            return Err(lab_error(LabError::WrongLength {
                field,
                model,
                expected: n,
                got: len,
            }));
        }
        [count, len] if len == n => (count, false),
        _ => {
            return Err(value_error(format!(
                "`{field}` has shape {} but model `{model}` needs ({n},) for one state or (count, {n}) for several",
                py_shape(shape)
            )));
        }
    };
    let data = values(a);
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        return Err(if single {
            lab_error(LabError::BadNumber {
                field,
                index: i,
                text: data[i].to_string(),
            })
        } else {
            value_error(format!(
                "`{field}[{}][{}]` is `{}`: expected a finite number",
                i / n,
                i % n,
                data[i]
            ))
        });
    }
    Ok(States {
        data,
        count,
        single,
    })
}

/// A shape as Python writes it: `(4, 6)`, `(5,)`, `()`.
pub(crate) fn py_shape(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Two arguments given for the same states must have the same shape.
pub(crate) fn same_count(field: &str, a: &States<'_>, other: &str, b: &States<'_>) -> PyResult<()> {
    if a.single != b.single || a.count != b.count {
        let shape = |s: &States<'_>| {
            if s.single {
                "one state".to_string()
            } else {
                format!("{} states", s.count)
            }
        };
        return Err(value_error(format!(
            "`{field}` has {} but `{other}` has {}: give them for the same states",
            shape(b),
            shape(a)
        )));
    }
    Ok(())
}

/// `rows × cols` matrices, one per state: `(rows, cols)` for a single state, else
/// `(count, rows, cols)`.
pub(crate) fn matrices<'py>(
    py: Python<'py>,
    single: bool,
    count: usize,
    rows: usize,
    cols: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    if single {
        let view = ArrayView2::from_shape((rows, cols), &data).map_err(shape_error)?;
        Ok(PyArray2::from_array(py, &view).into_any())
    } else {
        let a = Array3::from_shape_vec((count, rows, cols), data).map_err(shape_error)?;
        Ok(a.into_pyarray(py).into_any())
    }
}

/// Vectors of length `len`, one per state: `(len,)` for a single state, else `(count, len)`.
pub(crate) fn vectors<'py>(
    py: Python<'py>,
    single: bool,
    count: usize,
    len: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    if single {
        Ok(PyArray1::from_array(py, &ArrayView1::from(&data)).into_any())
    } else {
        let a = Array2::from_shape_vec((count, len), data).map_err(shape_error)?;
        Ok(a.into_pyarray(py).into_any())
    }
}

/// One number per state: a float for a single state, else an array `(count,)`.
pub(crate) fn scalars<'py>(
    py: Python<'py>,
    single: bool,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    if single {
        Ok(data[0].into_pyobject(py)?.into_any())
    } else {
        Ok(data.into_pyarray(py).into_any())
    }
}

fn shape_error(e: numpy::ndarray::ShapeError) -> PyErr {
    value_error(format!("internal shape error: {e}"))
}

/// A serialisable report as Python objects (dicts, lists, floats, ints, strings, `None`), the
/// same structure as the `biped` program's `--json` output (non-finite numbers are `None`, as
/// there).
pub(crate) fn to_python<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value)
        .map_err(|e| value_error(format!("cannot convert the result: {e}")))?;
    json_to_python(py, &v)
}

/// A JSON value as Python objects.
pub(crate) fn json_to_python<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let items = items
                .iter()
                .map(|x| json_to_python(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(map) => {
            let d = PyDict::new(py);
            for (k, x) in map {
                d.set_item(k, json_to_python(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A count argument `field` in `min..=max`, as the `biped` program checks its flags
/// (biped_lab::limits), named as the Python argument.
pub(crate) fn count(field: &str, value: i64, min: usize, max: usize) -> PyResult<usize> {
    match usize::try_from(value) {
        Ok(v) if (min..=max).contains(&v) => Ok(v),
        _ => Err(value_error(format!(
            "`{field}` = {value}: allowed {min} to {max}"
        ))),
    }
}

/// A subject by name (`slow`, `average`, `fast`).
pub(crate) fn subject(name: &str) -> PyResult<biped_model::Subject> {
    name.parse()
        .map_err(|e: String| value_error(format!("`subject`: {e}")))
}
