//! The Python module `biped._biped` behind the package `biped` (docs/python.md): the models'
//! equations of motion on NumPy arrays of states, the subjects' gaits, walks, the Table I
//! study and the human-likeness measures, each calling the same library function as the
//! `biped` program, so the numbers are the same.
//!
//! Bad input is a Python `ValueError` carrying the library's message (the field and the
//! allowed range); nothing here panics on input.

mod convert;
mod device;
mod measures;
mod model;
mod sim;

use pyo3::prelude::*;

/// The compiled part of the `biped` package (use `import biped`).
#[pymodule]
fn _biped(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(sim::gait, m)?)?;
    m.add_function(wrap_pyfunction!(sim::walk, m)?)?;
    m.add_function(wrap_pyfunction!(sim::table1, m)?)?;
    m.add_function(wrap_pyfunction!(sim::human_likeness, m)?)?;
    m.add_function(wrap_pyfunction!(measures::summary, m)?)?;
    m.add_function(wrap_pyfunction!(measures::lag1_autocorrelation, m)?)?;
    m.add_function(wrap_pyfunction!(measures::dfa, m)?)?;
    m.add_function(wrap_pyfunction!(measures::dfa_box_sizes, m)?)?;
    m.add_function(wrap_pyfunction!(measures::dfa_min_len, m)?)?;
    m.add_function(wrap_pyfunction!(measures::strides, m)?)?;
    m.add_function(wrap_pyfunction!(measures::gait_measures, m)?)?;
    m.add_function(wrap_pyfunction!(measures::resample, m)?)?;
    m.add_function(wrap_pyfunction!(measures::cycle_variability, m)?)?;
    m.add_function(wrap_pyfunction!(measures::rms_difference, m)?)?;
    m.add_function(wrap_pyfunction!(measures::stance_reaction, m)?)?;
    m.add_function(wrap_pyfunction!(measures::stance_of_cycle, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
