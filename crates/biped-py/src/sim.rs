//! Gaits, walks, the Table I study and the human-likeness walk: the same library functions the
//! `biped` program calls (crates/biped-lab), so the results are the same numbers.

use crate::convert::{count, lab_error, subject, to_python, value_error};
use biped_control::human::walk::{StepRecord, StepTrajectory, WalkOutcome};
use biped_lab::gait::{self as lab_gait, VariableStep};
use biped_lab::limits;
use biped_lab::study::{self, StudySpec};
use biped_variability::walk::WalkSettings;
use biped_variability::{Preset, Version};
use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray1};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyInt, PyList, PyString};
use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Most steps of a walk whose trajectory is recorded: about 100 samples of 16 numbers per step,
/// so 20,000 steps keep about 250 MB (the human-likeness walks record at most 10,010).
const MAX_RECORDED_STEPS: usize = 20_000;

/// `version`: `"periodic"` or 0 is the designed mean gait; 1, 2, 3 the variability versions.
fn version(v: &Bound<'_, PyAny>) -> PyResult<Version> {
    let bad = || value_error(format!("`version` = {v}: allowed \"periodic\", 0, 1, 2, 3"));
    if let Ok(s) = v.cast::<PyString>() {
        return s.to_str()?.parse().map_err(|_| bad());
    }
    if v.is_instance_of::<PyInt>() && !v.is_instance_of::<pyo3::types::PyBool>() {
        return match v.extract::<u8>() {
            Ok(x) => Version::try_from(x).map_err(|_| bad()),
            _ => Err(bad()),
        };
    }
    Err(bad())
}

/// The preset named `name` (`paper`, `adult`); any other name is a ValueError naming the
/// allowed values.
fn preset(name: &str) -> PyResult<Preset> {
    name.parse::<Preset>()
        .map_err(|e| value_error(format!("`preset`: {e}")))
}

/// A preset's file that cannot be used, as a ValueError.
fn preset_error(e: biped_variability::PresetError) -> PyErr {
    value_error(e.to_string())
}

/// A non-negative integer argument that fits 64 bits (seeds, walk numbers).
fn u64_arg(field: &str, v: &Bound<'_, PyAny>) -> PyResult<u64> {
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(value_error(format!(
            "`{field}` must be an integer, got {v}"
        )));
    }
    v.extract::<u64>().map_err(|_| {
        value_error(format!(
            "`{field}` = {v}: allowed integers 0 to 18446744073709551615"
        ))
    })
}

/// The periodic gait of `subject` (what `biped gait show --json` prints), with NumPy arrays;
/// with `double_support`, the two-domain gait's file (`biped gait show --double-support
/// --json`) as a dict.
#[pyfunction]
#[pyo3(signature = (subject, double_support=false))]
pub(crate) fn gait<'py>(
    py: Python<'py>,
    subject: &str,
    double_support: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let s = crate::convert::subject(subject)?;
    if double_support {
        let f = biped_lab::two_domain::show(s, None).map_err(lab_error)?;
        return to_python(py, &f);
    }
    let r = lab_gait::show(s, None).map_err(lab_error)?;
    let d = PyDict::new(py);
    d.set_item("subject", s.name())?;
    d.set_item("step_period", r.step_period)?;
    d.set_item("t_star", r.step_period)?;
    d.set_item("stride_period", r.stride_period)?;
    d.set_item("speed", r.speed)?;
    d.set_item("step_length", r.step_length)?;
    d.set_item("q_plus", PyArray1::from_slice(py, &r.fixed_point.q))?;
    d.set_item("dq_plus", PyArray1::from_slice(py, &r.fixed_point.dq))?;
    d.set_item("theta_plus", r.theta[0])?;
    d.set_item("theta_minus", r.theta[1])?;
    let cols = r.alpha.first().map_or(0, Vec::len);
    if r.alpha.iter().any(|row| row.len() != cols) {
        return Err(value_error("the gait's Bézier coefficients are ragged"));
    }
    let alpha = Array2::from_shape_vec(
        (r.alpha.len(), cols),
        r.alpha.iter().flatten().copied().collect(),
    )
    .map_err(|e| value_error(e.to_string()))?;
    d.set_item("alpha", alpha.into_pyarray(py))?;
    d.set_item("restricted_eigenvalue", r.restricted_eigenvalue)?;
    let eig: Vec<Complex64> = r
        .eigenvalues
        .iter()
        .map(|e| Complex64::new(e.re, e.im))
        .collect();
    d.set_item("eigenvalues", eig.into_pyarray(py))?;
    d.set_item("fit_errors", to_python(py, &r.fit_errors)?)?;
    d.set_item("target_speed", r.target_speed)?;
    d.set_item("target_stride_period", r.target_stride_period)?;
    d.set_item("late_touchdown_normal", r.late_touchdown_normal)?;
    d.set_item("late_touchdown_shift", r.late_touchdown_shift)?;
    Ok(d.into_any())
}

/// A periodic walk of the two-domain gait (`biped walk --double-support --json`), per step as
/// NumPy arrays; with `record`, the trajectory with both feet's ground reactions.
fn walk_double_support<'py>(
    py: Python<'py>,
    s: biped_model::Subject,
    steps: usize,
    record: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let mut traj = Vec::new();
    let r = py
        .detach(|| {
            biped_lab::two_domain::walk(
                s,
                steps,
                biped_control::human::walk::WALK_TOLERANCE,
                None,
                record.then_some(&mut traj),
            )
        })
        .map_err(lab_error)?;
    let d = PyDict::new(py);
    d.set_item("subject", s.name())?;
    d.set_item("version", "periodic")?;
    d.set_item("double_support", true)?;
    d.set_item("steps_requested", steps)?;
    d.set_item("periodic_step", r.periodic_step)?;
    type Step = biped_lab::two_domain::TwoDomainWalkStep;
    let col = |f: fn(&Step) -> f64| PyArray1::from_iter(py, r.steps.iter().map(f));
    d.set_item("duration", col(|x| x.duration))?;
    d.set_item("double_support_duration", col(|x| x.double_support))?;
    d.set_item("single_support_duration", col(|x| x.single_support))?;
    d.set_item("advance", col(|x| x.advance))?;
    d.set_item("speed", col(|x| x.speed))?;
    d.set_item("outcome", to_python(py, &r.outcome)?)?;
    d.set_item(
        "completed",
        matches!(
            r.outcome,
            biped_lab::two_domain::TwoDomainWalkOutcome::Completed
        ),
    )?;
    d.set_item("steps_completed", r.steps.len())?;
    if record {
        let (mut t, mut step, mut domain) = (Vec::new(), Vec::new(), Vec::new());
        let (mut q, mut dq, mut stance, mut other) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut start = 0.0;
        for (k, samples) in traj.iter().enumerate() {
            for smp in samples {
                t.push(start + smp.t);
                step.push(k as i64);
                domain.push(smp.domain.name());
                q.extend(smp.q.iter().copied());
                dq.extend(smp.dq.iter().copied());
                stance.extend([smp.stance_force.x, smp.stance_force.y]);
                other.extend([smp.other_force.x, smp.other_force.y]);
            }
            start += r.steps.get(k).map_or(0.0, |x| x.duration);
        }
        let shape = |v: Vec<f64>, w: usize| {
            Array2::from_shape_vec((v.len() / w, w), v).map_err(|e| value_error(e.to_string()))
        };
        d.set_item("t", t.into_pyarray(py))?;
        d.set_item("step", step.into_pyarray(py))?;
        d.set_item("domain", PyList::new(py, domain)?)?;
        d.set_item("q", shape(q, 6)?.into_pyarray(py))?;
        d.set_item("dq", shape(dq, 6)?.into_pyarray(py))?;
        d.set_item("force_stance", shape(stance, 2)?.into_pyarray(py))?;
        d.set_item("force_other", shape(other, 2)?.into_pyarray(py))?;
    }
    Ok(d)
}

/// Per-step columns of a walk into `d`.
fn put_steps<'py>(py: Python<'py>, d: &Bound<'py, PyDict>, steps: &[StepRecord]) -> PyResult<()> {
    let col = |f: fn(&StepRecord) -> f64| PyArray1::from_iter(py, steps.iter().map(f));
    d.set_item("duration", col(|s| s.duration))?;
    d.set_item("length", col(|s| s.length))?;
    d.set_item("speed", col(|s| s.speed))?;
    d.set_item("s_plus", col(|s| s.s_plus))?;
    d.set_item("s_minus", col(|s| s.s_minus))?;
    d.set_item("energy_margin", col(|s| s.energy_margin))?;
    Ok(())
}

fn put_outcome<'py>(
    py: Python<'py>,
    d: &Bound<'py, PyDict>,
    outcome: &WalkOutcome,
    steps: usize,
) -> PyResult<()> {
    d.set_item("outcome", to_python(py, outcome)?)?;
    d.set_item("completed", matches!(outcome, WalkOutcome::Completed))?;
    d.set_item("steps_completed", steps)?;
    Ok(())
}

/// The recorded trajectory, all steps one after another: `t` from the walk's start, `step` the
/// step of each sample, `q`, `dq` `(samples, 6)`, the stance foot's ground reaction
/// `(samples, 2)` and the swing foot's height.
fn put_trajectory<'py>(
    py: Python<'py>,
    d: &Bound<'py, PyDict>,
    traj: &[StepTrajectory],
    durations: &[f64],
) -> PyResult<()> {
    let samples: usize = traj.iter().map(|s| s.t.len()).sum();
    let mut t = Vec::with_capacity(samples);
    let mut step = Vec::with_capacity(samples);
    let mut q = Vec::with_capacity(samples * 6);
    let mut dq = Vec::with_capacity(samples * 6);
    let mut grf = Vec::with_capacity(samples * 2);
    let mut swing = Vec::with_capacity(samples);
    let mut start = 0.0;
    for (k, s) in traj.iter().enumerate() {
        t.extend(s.t.iter().map(|x| start + x));
        step.extend(std::iter::repeat_n(k as i64, s.t.len()));
        q.extend(s.q.iter().flat_map(|v| v.iter().copied()));
        dq.extend(s.dq.iter().flat_map(|v| v.iter().copied()));
        grf.extend(s.ground_reaction.iter().flat_map(|v| [v.x, v.y]));
        swing.extend_from_slice(&s.swing_height);
        start += durations.get(k).copied().unwrap_or(0.0);
    }
    let shape = |v: Vec<f64>, w: usize| {
        Array2::from_shape_vec((v.len() / w, w), v).map_err(|e| value_error(e.to_string()))
    };
    d.set_item("t", t.into_pyarray(py))?;
    d.set_item("step", step.into_pyarray(py))?;
    d.set_item("q", shape(q, 6)?.into_pyarray(py))?;
    d.set_item("dq", shape(dq, 6)?.into_pyarray(py))?;
    d.set_item("ground_reaction", shape(grf, 2)?.into_pyarray(py))?;
    d.set_item("swing_height", swing.into_pyarray(py))?;
    Ok(())
}

/// A walk of `subject` (what `biped walk --json` prints), per step as NumPy arrays.
#[pyfunction]
#[pyo3(signature = (subject, version=None, seed=None, steps=100, walk=None, record=false, contact_checks=true, preset="adult", double_support=false, prosthesis=None))]
pub(crate) fn walk<'py>(
    py: Python<'py>,
    subject: &str,
    version: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    steps: i64,
    walk: Option<&Bound<'py, PyAny>>,
    record: bool,
    contact_checks: bool,
    preset: &str,
    double_support: bool,
    prosthesis: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = crate::convert::subject(subject)?;
    let preset = self::preset(preset)?;
    let v = version
        .map(self::version)
        .transpose()?
        .unwrap_or(Version::Periodic);
    if let Some(device) = prosthesis {
        if record {
            return Err(value_error(
                "`record` with `prosthesis`: not recorded yet".to_string(),
            ));
        }
        let seed = seed
            .map(|x| u64_arg("seed", x))
            .transpose()?
            .unwrap_or(2016);
        let sim = walk.map(|x| u64_arg("walk", x)).transpose()?.unwrap_or(0);
        let steps = count("steps", steps, 1, limits::MAX_WALK_STEPS)?;
        let settings = WalkSettings {
            contact_checks,
            ..Default::default()
        };
        let stream = WalkStream {
            subject: s,
            version: v,
            steps,
            seed,
            sim,
            settings,
            preset,
            double_support,
        };
        if let Some(python) = python_controller(device)? {
            return python_walk(py, &stream, device, python);
        }
        let device = device_options(device)?;
        let r = py
            .detach(|| {
                biped_lab::prosthesis::walk(
                    s,
                    v,
                    steps,
                    seed,
                    sim,
                    &stream.settings,
                    None,
                    preset,
                    &device,
                    double_support,
                )
            })
            .map_err(lab_error)?;
        return prosthesis_walk(py, &r);
    }
    if double_support && v.is_periodic() {
        let steps = if record {
            count("steps", steps, 1, MAX_RECORDED_STEPS)?
        } else {
            count("steps", steps, 1, limits::MAX_WALK_STEPS)?
        };
        return walk_double_support(py, s, steps, record);
    }
    let seed = seed
        .map(|x| u64_arg("seed", x))
        .transpose()?
        .unwrap_or(2016);
    let sim = walk.map(|x| u64_arg("walk", x)).transpose()?.unwrap_or(0);
    let steps = if record {
        count("steps", steps, 1, MAX_RECORDED_STEPS).map_err(|e| {
            value_error(format!(
                "{e} with record=True (each step keeps about 100 samples of the state)"
            ))
        })?
    } else {
        count("steps", steps, 1, limits::MAX_WALK_STEPS)?
    };
    let mut traj = Vec::new();
    let d = PyDict::new(py);
    d.set_item("subject", s.name())?;
    if v.is_periodic() {
        let r = py
            .detach(|| {
                lab_gait::walk_periodic(
                    s,
                    steps,
                    biped_control::human::walk::WALK_TOLERANCE,
                    None,
                    preset,
                    record.then_some(&mut traj),
                )
            })
            .map_err(lab_error)?;
        d.set_item("version", "periodic")?;
        d.set_item("steps_requested", steps)?;
        put_steps(py, &d, &r.walk.steps)?;
        put_outcome(py, &d, &r.walk.outcome, r.walk.steps.len())?;
        if record {
            let durations: Vec<f64> = r.walk.steps.iter().map(|x| x.duration).collect();
            put_trajectory(py, &d, &traj, &durations)?;
        }
    } else {
        let settings = WalkSettings {
            contact_checks,
            ..Default::default()
        };
        if double_support && record {
            return Err(value_error(
                "`record` with `double_support` and a variability version: not recorded yet (the periodic two-domain walk records)".to_string(),
            ));
        }
        let r = py
            .detach(|| {
                if double_support {
                    lab_gait::walk_variable_double_support(
                        s, v, steps, seed, sim, &settings, preset, None,
                    )
                } else {
                    lab_gait::walk_variable(
                        s,
                        v,
                        steps,
                        seed,
                        sim,
                        &settings,
                        None,
                        preset,
                        None,
                        record.then_some(&mut traj),
                    )
                }
            })
            .map_err(lab_error)?;
        d.set_item("version", v.number())?;
        d.set_item("seed", seed)?;
        d.set_item("walk", sim)?;
        d.set_item("contact_checks", r.contact_checks)?;
        d.set_item("steps_requested", steps)?;
        let records: Vec<StepRecord> = r
            .steps
            .iter()
            .map(|x: &VariableStep| StepRecord {
                duration: x.duration,
                length: x.length,
                speed: x.speed,
                s_plus: x.s_plus,
                s_minus: x.s_minus,
                energy_margin: x.energy_margin,
            })
            .collect();
        put_steps(py, &d, &records)?;
        d.set_item(
            "max_magnitude",
            PyArray1::from_iter(py, r.steps.iter().map(|x| x.max_magnitude)),
        )?;
        put_outcome(py, &d, &r.outcome, r.steps.len())?;
        d.set_item("draws", to_python(py, &r.draws)?)?;
        if r.double_support {
            d.set_item("double_support", true)?;
            d.set_item(
                "double_support_draws",
                to_python(py, &r.double_support_draws)?,
            )?;
        }
        if record {
            let durations: Vec<f64> = records.iter().map(|x| x.duration).collect();
            put_trajectory(py, &d, &traj, &durations)?;
        }
    }
    Ok(d)
}

/// The Table I study (what `biped table1` runs; no files written): `(spec, rows, walks)` as
/// Python objects, the rows as in its `table1.json`. The GIL is released while the walks run,
/// and Ctrl-C stops the study (KeyboardInterrupt) once the walks under way have finished.
#[pyfunction]
#[pyo3(signature = (sims=10, steps=100, seed=None, versions=None, subjects=None, threads=None, contact_checks=true, preset="adult", double_support=false, prosthesis=None))]
pub(crate) fn table1<'py>(
    py: Python<'py>,
    sims: i64,
    steps: i64,
    seed: Option<&Bound<'py, PyAny>>,
    versions: Option<Vec<i64>>,
    subjects: Option<Vec<String>>,
    threads: Option<i64>,
    contact_checks: bool,
    preset: &str,
    double_support: bool,
    prosthesis: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    if let Some(d) = prosthesis
        && python_controller(d)?.is_some()
    {
        return Err(value_error(
            "`prosthesis.controller`: a controller written in Python runs in biped.walk; a study takes a bundled controller or a file".to_string(),
        ));
    }
    let device = prosthesis
        .map(|d| device_options(d)?.fingerprinted().map_err(lab_error))
        .transpose()?;
    let preset = self::preset(preset)?;
    let sims = count("sims", sims, 1, study::MAX_SIMS)?;
    let steps = count("steps", steps, 1, study::MAX_STEPS)?;
    let seed = seed
        .map(|x| u64_arg("seed", x))
        .transpose()?
        .unwrap_or(2016);
    let threads = count("threads", threads.unwrap_or(0), 0, limits::MAX_THREADS)?;
    let versions = match versions {
        None => Version::VARIABILITY.to_vec(),
        Some(v) => v
            .iter()
            .map(
                |&x| match u8::try_from(x).ok().and_then(|n| Version::try_from(n).ok()) {
                    Some(v) if !v.is_periodic() => Ok(v),
                    _ => Err(value_error(format!(
                        "`versions`: {x} is not a version: allowed 1, 2, 3"
                    ))),
                },
            )
            .collect::<PyResult<Vec<Version>>>()?,
    };
    let subjects = match subjects {
        None => biped_model::Subject::ALL.to_vec(),
        Some(v) => v.iter().map(|x| subject(x)).collect::<PyResult<Vec<_>>>()?,
    };
    let spec = StudySpec {
        versions,
        subjects,
        sims,
        steps,
        seed,
        contact_checks: contact_checks && preset.walk().map_err(preset_error)?.contact_checks,
        tolerance: biped_control::human::walk::WALK_TOLERANCE,
        preset,
        step_duration_multiple: None,
        double_support,
        clock: None,
        prosthesis: device,
    };
    spec.validate().map_err(lab_error)?;
    let lines = interruptible(py, |stop| {
        study::run_until(&spec, threads, None, &BTreeSet::new(), stop, &|_| {})
    })?
    .map_err(lab_error)?;
    let rows = study::table1(&spec, &lines);
    let paired = biped_lab::prosthesis::paired_from_lines(&spec, &lines);
    PyList::new(
        py,
        [
            to_python(py, &spec)?,
            to_python(py, &rows)?,
            to_python(py, &lines)?,
            to_python(py, &paired)?,
        ],
    )
}

/// A `biped.Prosthesis` whose controller is a Python object (not a name or a file).
fn python_controller(obj: &Bound<'_, PyAny>) -> PyResult<Option<crate::device::PyController>> {
    if obj.extract::<String>().is_ok() {
        return Ok(None);
    }
    let Ok(controller) = obj.getattr("controller") else {
        return Ok(None);
    };
    if controller.extract::<String>().is_ok() {
        return Ok(None);
    }
    crate::device::PyController::new(&controller).map(Some)
}

/// A walk with a controller written in Python: sampled only, its failure in the record.
/// A device walk's subject, version, stream, steps and settings.
struct WalkStream {
    subject: biped_model::Subject,
    version: Version,
    steps: usize,
    seed: u64,
    sim: u64,
    settings: WalkSettings,
    preset: Preset,
    double_support: bool,
}

fn python_walk<'py>(
    py: Python<'py>,
    w: &WalkStream,
    options: &Bound<'py, PyAny>,
    controller: crate::device::PyController,
) -> PyResult<Bound<'py, PyDict>> {
    // The fields checked as for a bundled controller (`zero` stands in for it: the checks of
    // the rate, latency and limits do not depend on which).
    let checked = device_fields(options, "zero".to_string())?;
    if checked.rate_hz.is_none() {
        return Err(value_error(
            "`prosthesis.rate_hz` = None: a controller written in Python runs sampled only"
                .to_string(),
        ));
    }
    checked.check().map_err(lab_error)?;
    let limits = biped_prosthesis::DeviceLimits::named(&checked.limits)
        .ok_or_else(|| value_error("`prosthesis.limits`: allowed osl or none".to_string()))?;
    let execution = biped_prosthesis::Execution::Sampled {
        rate_hz: checked.rate_hz.unwrap_or(biped_prosthesis::DEFAULT_RATE_HZ),
        latency: checked.latency,
    };
    let device = biped_prosthesis::Device {
        controller: &controller,
        execution,
        limits,
        first_role: checked.first_role,
        measure_ground_reaction: true,
    };
    let walked = py
        .detach(|| {
            biped_lab::prosthesis::walk_with(
                w.subject,
                w.version,
                w.steps,
                w.seed,
                w.sim,
                &w.settings,
                None,
                w.preset,
                &device,
                w.double_support,
            )
        })
        .map_err(lab_error)?;
    let r = biped_lab::prosthesis::report(
        w.subject, w.version, w.seed, w.sim, w.steps, &device, walked,
    );
    let d = prosthesis_walk(py, &r)?;
    let error = controller.error.lock().ok().and_then(|e| e.clone());
    d.set_item("controller_error", to_python(py, &error)?)?;
    Ok(d)
}

/// The device options a `prosthesis` argument gives: a bundled controller's name or a
/// controller file (the defaults: 200 Hz, no latency, the OSL's limits, first in stance), or a
/// `biped.Prosthesis` (its `controller`, `rate_hz` (None: continuous), `latency`, `limits`,
/// `leg`, `mass`).
fn device_options(obj: &Bound<'_, PyAny>) -> PyResult<biped_lab::prosthesis::DeviceOptions> {
    let d = if let Ok(name) = obj.extract::<String>() {
        biped_lab::prosthesis::DeviceOptions {
            controller: name,
            rate_hz: Some(biped_prosthesis::DEFAULT_RATE_HZ),
            latency: 0,
            limits: "osl".to_string(),
            first_role: biped_prosthesis::LegRole::Stance,
            digest: String::new(),
        }
    } else {
        let controller = obj.getattr("controller").map_err(|_| {
            value_error(
                "`prosthesis`: a bundled controller's name, a controller file, or a biped.Prosthesis"
                    .to_string(),
            )
        })?;
        let name = controller.extract::<String>().map_err(|_| {
            value_error(
                "`prosthesis.controller`: a bundled controller's name or a controller file"
                    .to_string(),
            )
        })?;
        device_fields(obj, name)?
    };
    d.check().map_err(lab_error)?;
    Ok(d)
}

/// A `biped.Prosthesis`'s fields (rate, latency, limits, leg, mass) for `controller`, unchecked.
fn device_fields(
    obj: &Bound<'_, PyAny>,
    controller: String,
) -> PyResult<biped_lab::prosthesis::DeviceOptions> {
    let rate = obj.getattr("rate_hz")?;
    let rate_hz = if rate.is_none() {
        None
    } else {
        Some(rate.extract::<f64>().map_err(|_| {
            value_error("`prosthesis.rate_hz`: a rate in Hz, or None (continuous)".to_string())
        })?)
    };
    let latency = usize::try_from(obj.getattr("latency")?.extract::<i64>()?)
        .map_err(|_| value_error("`prosthesis.latency`: allowed 0 to 1000 samples".to_string()))?;
    let first_role = match obj.getattr("leg")?.extract::<String>()?.as_str() {
        "stance" => biped_prosthesis::LegRole::Stance,
        "swing" => biped_prosthesis::LegRole::Swing,
        other => {
            return Err(value_error(format!(
                "`prosthesis.leg` = {other:?}: allowed \"stance\" or \"swing\""
            )));
        }
    };
    let mass = obj.getattr("mass")?.extract::<String>()?;
    if mass != "intact" {
        return Err(value_error(format!(
            "`prosthesis.mass` = {mass:?}: allowed \"intact\" (the prosthetic leg's own mass is not built yet)"
        )));
    }
    Ok(biped_lab::prosthesis::DeviceOptions {
        controller,
        rate_hz,
        latency,
        limits: obj.getattr("limits")?.extract::<String>()?,
        first_role,
        digest: String::new(),
    })
}

/// A walk with a device (what `biped walk --prosthesis --json` prints), with the per-step
/// duration, length and speed and the prosthetic leg's role also as NumPy arrays.
fn prosthesis_walk<'py>(
    py: Python<'py>,
    r: &biped_lab::prosthesis::ProsthesisWalkReport,
) -> PyResult<Bound<'py, PyDict>> {
    let d = to_python(py, r)?.cast_into::<PyDict>()?;
    d.set_item(
        "duration",
        PyArray1::from_iter(py, r.steps.iter().map(|s| s.duration)),
    )?;
    d.set_item(
        "length",
        PyArray1::from_iter(py, r.steps.iter().map(|s| s.length)),
    )?;
    d.set_item(
        "speed",
        PyArray1::from_iter(py, r.steps.iter().map(|s| s.speed)),
    )?;
    d.set_item(
        "prosthesis_role",
        r.steps
            .iter()
            .map(|s| s.device.prosthesis_role)
            .collect::<Vec<_>>(),
    )?;
    d.set_item("steps_completed", r.steps.len())?;
    d.set_item(
        "completed",
        r.outcome == biped_control::human::walk::WalkOutcome::Completed,
    )?;
    Ok(d)
}

/// Run `work` on another thread without the GIL, checking for Python signals (Ctrl-C) every
/// few milliseconds: on one, `stop` is set (no further walk starts, those under way finish) and
/// the signal's exception is raised.
fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send,
) -> PyResult<T> {
    let stop = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let handle = scope.spawn(|| work(&stop));
        loop {
            py.detach(|| {
                let start = Instant::now();
                while !handle.is_finished() && start.elapsed() < Duration::from_millis(50) {
                    std::thread::sleep(Duration::from_millis(2));
                }
            });
            if handle.is_finished() {
                return handle
                    .join()
                    .map_err(|_| PyRuntimeError::new_err("the study's thread panicked"));
            }
            if let Err(e) = py.check_signals() {
                stop.store(true, Ordering::SeqCst);
                // The walks under way finish; their result is dropped.
                let _ = py.detach(|| handle.join());
                return Err(e);
            }
        }
    })
}

/// One long walk measured against adult walking (what `biped human-likeness --json` prints).
#[pyfunction]
#[pyo3(signature = (subject="average", version=None, strides=600, seed=None, walk=None, contact_checks=true, preset="adult", double_support=false))]
pub(crate) fn human_likeness<'py>(
    py: Python<'py>,
    subject: &str,
    version: Option<&Bound<'py, PyAny>>,
    strides: i64,
    seed: Option<&Bound<'py, PyAny>>,
    walk: Option<&Bound<'py, PyAny>>,
    contact_checks: bool,
    preset: &str,
    double_support: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let preset = self::preset(preset)?;
    let spec = biped_lab::human_likeness::HumanLikenessSpec {
        subject: crate::convert::subject(subject)?,
        version: version
            .map(self::version)
            .transpose()?
            .unwrap_or(Version::V3),
        strides: count(
            "strides",
            strides,
            1,
            biped_lab::human_likeness::MAX_STRIDES,
        )?,
        seed: seed
            .map(|x| u64_arg("seed", x))
            .transpose()?
            .unwrap_or(2016),
        sim: walk.map(|x| u64_arg("walk", x)).transpose()?.unwrap_or(0),
        contact_checks: contact_checks && preset.walk().map_err(preset_error)?.contact_checks,
        preset,
        double_support,
        clock: None,
        persistence: None,
    };
    let r = py
        .detach(|| biped_lab::human_likeness::run(&spec))
        .map_err(lab_error)?;
    to_python(py, &r)
}
