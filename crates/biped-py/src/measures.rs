//! The human-likeness measures (crate biped-measures, docs/human-likeness.md) on any series.

use crate::convert::{FloatArray, count, py_shape, to_python, value_error, values};
use biped_measures::{self as m, CYCLE_SAMPLES, MeasureError};
use numpy::{IntoPyArray, PyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;

fn err(e: MeasureError) -> PyErr {
    value_error(e.to_string())
}

/// A 1-D series `field`.
fn series(field: &str, a: &FloatArray<'_>) -> PyResult<Vec<f64>> {
    if a.ndim() != 1 {
        return Err(value_error(format!(
            "`{field}` has shape {}: expected a 1-D series",
            py_shape(a.shape())
        )));
    }
    Ok(values(a).into_owned())
}

/// A curve of exactly 101 points (0, 1, …, 100 %).
fn curve(field: &str, a: &FloatArray<'_>) -> PyResult<[f64; CYCLE_SAMPLES]> {
    let x = series(field, a)?;
    <[f64; CYCLE_SAMPLES]>::try_from(x.as_slice()).map_err(|_| {
        value_error(format!(
            "`{field}` has {} values: expected {CYCLE_SAMPLES} (0, 1, …, 100 %)",
            x.len()
        ))
    })
}

/// Mean, sample SD and CV [%] of `x` (n ≥ 2, all finite).
#[pyfunction]
pub(crate) fn summary<'py>(py: Python<'py>, x: FloatArray<'py>) -> PyResult<Bound<'py, PyAny>> {
    to_python(py, &m::summary("x", &series("x", &x)?).map_err(err)?)
}

/// Lag-1 autocorrelation of `x` (n ≥ 3, all finite, not constant).
#[pyfunction]
pub(crate) fn lag1_autocorrelation(x: FloatArray<'_>) -> PyResult<f64> {
    m::lag1_autocorrelation("x", &series("x", &x)?).map_err(err)
}

/// DFA-1 of `x`: `{n, alpha, box_sizes, fluctuations}` (boxes 16 … N/9, or `box_sizes`).
#[pyfunction]
#[pyo3(signature = (x, box_sizes=None))]
pub(crate) fn dfa<'py>(
    py: Python<'py>,
    x: FloatArray<'py>,
    box_sizes: Option<Vec<i64>>,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let x = series("x", &x)?;
    let r = match box_sizes {
        None => m::dfa(&x),
        Some(b) => {
            let b = b
                .iter()
                .map(|&n| count("box_sizes", n, 0, usize::MAX))
                .collect::<PyResult<Vec<usize>>>()?;
            m::dfa_with_box_sizes(&x, &b)
        }
    }
    .map_err(err)?;
    let d = pyo3::types::PyDict::new(py);
    d.set_item("n", r.n)?;
    d.set_item("alpha", r.alpha)?;
    let sizes: Vec<i64> = r.box_sizes.iter().map(|&n| n as i64).collect();
    d.set_item("box_sizes", sizes.into_pyarray(py))?;
    d.set_item("fluctuations", r.fluctuations.into_pyarray(py))?;
    Ok(d)
}

/// The box sizes DFA uses for a series of `n` values (empty when n/9 < 16).
#[pyfunction]
pub(crate) fn dfa_box_sizes(n: i64) -> PyResult<Vec<usize>> {
    Ok(m::dfa_box_sizes(count("n", n, 0, usize::MAX)?))
}

/// The shortest series DFA accepts (two box sizes at least).
#[pyfunction]
pub(crate) fn dfa_min_len() -> usize {
    m::dfa_min_len()
}

/// Stride times from step times: skip `warm_up` steps, then add consecutive pairs.
#[pyfunction]
#[pyo3(signature = (step_durations, warm_up=10))]
pub(crate) fn strides<'py>(
    py: Python<'py>,
    step_durations: FloatArray<'py>,
    warm_up: i64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let d = series("step_durations", &step_durations)?;
    let w = count("warm_up", warm_up, 0, usize::MAX)?;
    Ok(m::strides(&d, w).into_pyarray(py))
}

/// Stride-time and step measures of a walk given per step (duration [s], length, speed).
#[pyfunction]
#[pyo3(signature = (durations, lengths, speeds, warm_up=10))]
pub(crate) fn gait_measures<'py>(
    py: Python<'py>,
    durations: FloatArray<'py>,
    lengths: FloatArray<'py>,
    speeds: FloatArray<'py>,
    warm_up: i64,
) -> PyResult<Bound<'py, PyAny>> {
    let r = m::gait_measures(
        &series("durations", &durations)?,
        &series("lengths", &lengths)?,
        &series("speeds", &speeds)?,
        count("warm_up", warm_up, 0, usize::MAX)?,
    )
    .map_err(err)?;
    to_python(py, &r)
}

/// Linear interpolation of (t, y) at `n` equally spaced times from `t0` to `t1` (clamped).
#[pyfunction]
#[pyo3(signature = (t, y, t0, t1, n=101))]
pub(crate) fn resample<'py>(
    py: Python<'py>,
    t: FloatArray<'py>,
    y: FloatArray<'py>,
    t0: f64,
    t1: f64,
    n: i64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let mut out = vec![0.0; count("n", n, 1, 10_000_000)?];
    m::resample(&series("t", &t)?, &series("y", &y)?, t0, t1, &mut out).map_err(err)?;
    Ok(out.into_pyarray(py))
}

/// Stride-to-stride variability of normalised strides `(k, 101)`: mean and SD at each percent.
#[pyfunction]
pub(crate) fn cycle_variability<'py>(
    py: Python<'py>,
    strides: FloatArray<'py>,
) -> PyResult<Bound<'py, PyAny>> {
    let shape = strides.shape().to_vec();
    if shape.len() != 2 || shape[1] != CYCLE_SAMPLES {
        return Err(value_error(format!(
            "`strides` has shape {}: expected (strides, {CYCLE_SAMPLES})",
            py_shape(&shape)
        )));
    }
    let flat = values(&strides);
    let rows: Vec<[f64; CYCLE_SAMPLES]> = flat
        .chunks_exact(CYCLE_SAMPLES)
        .map(|c| <[f64; CYCLE_SAMPLES]>::try_from(c).unwrap_or([f64::NAN; CYCLE_SAMPLES]))
        .collect();
    to_python(py, &m::cycle_variability(&rows).map_err(err)?)
}

/// RMS difference of two curves of equal length.
#[pyfunction]
pub(crate) fn rms_difference(a: FloatArray<'_>, b: FloatArray<'_>) -> PyResult<f64> {
    m::rms_difference(&series("a", &a)?, &series("b", &b)?).map_err(err)
}

/// Peak, mid-stance minimum and RMS difference from `reference` of a stance curve (101 points).
#[pyfunction]
#[pyo3(signature = (stance, reference=None))]
pub(crate) fn stance_reaction<'py>(
    py: Python<'py>,
    stance: FloatArray<'py>,
    reference: Option<FloatArray<'py>>,
) -> PyResult<Bound<'py, PyAny>> {
    let s = curve("stance", &stance)?;
    let r = reference.map(|r| curve("reference", &r)).transpose()?;
    to_python(py, &m::stance_reaction(&s, r.as_ref()).map_err(err)?)
}

// The default above is written out so that Python's signature shows it; it is the library's.
const _: () = assert!(m::TOE_OFF_THRESHOLD_BW == 0.02);

/// The stance part of a whole-cycle force curve, resampled to 0, 1, …, 100 % of stance.
#[pyfunction]
#[pyo3(signature = (cycle_percent, grf_bw, threshold_bw=0.02))]
pub(crate) fn stance_of_cycle<'py>(
    py: Python<'py>,
    cycle_percent: FloatArray<'py>,
    grf_bw: FloatArray<'py>,
    threshold_bw: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let r = m::stance_of_cycle(
        &series("cycle_percent", &cycle_percent)?,
        &series("grf_bw", &grf_bw)?,
        threshold_bw,
    )
    .map_err(err)?;
    Ok(r.to_vec().into_pyarray(py))
}
