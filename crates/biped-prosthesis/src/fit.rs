//! Fitting a controller's curves and impedances to the intact walk (docs/prosthesis.md,
//! "Tuned controllers"): the oracle's walk is recorded at its samples (what the device's
//! sensors would read and the torques the intact human applies to that leg), and a
//! controller's free terms are fitted to it by linear least squares. The tuning objective
//! then chooses the gains the fit cannot (they are zero on the intact orbit).

use crate::closed_loop::{Execution, ExecutionError};
use crate::controller::DeviceController;
use crate::controllers::OracleController;
use crate::fsm::{FsmMode, OslFsm, StateImpedance, Transitions};
use crate::impedance::Impedance;
use crate::limits::DeviceLimits;
use crate::observation::{LegRole, Observation, Torque};
use crate::phase::{Cosine, Fourier, PhaseEstimator, PhaseJoint, ThighPhase, part_of_stride};
use crate::walk::{Device, walk};
use biped_variability::WalkSpec;
use nalgebra::{DMatrix, DVector};
use std::cell::RefCell;
use std::f64::consts::TAU;
use std::rc::Rc;

/// One sample of the intact walk: what the prosthetic leg's sensors read and the intact
/// human's torques on its knee and ankle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceSample {
    /// The observation (load and ground force included).
    pub obs: Observation,
    /// The intact torques (biomechanical signs, N·m).
    pub torque: Torque,
}

/// The oracle, recording every sample it sees.
#[derive(Clone)]
struct Recording(Rc<RefCell<Vec<TraceSample>>>);

impl DeviceController for Recording {
    type State = ();
    fn name(&self) -> &str {
        "oracle"
    }
    fn start(&self, _first: &Observation) {}
    fn update(&self, _state: &mut (), obs: &Observation) {
        let torque = OracleController.torque(&(), obs);
        self.0.borrow_mut().push(TraceSample { obs: *obs, torque });
    }
    fn torque(&self, _state: &(), obs: &Observation) -> Torque {
        OracleController.torque(&(), obs)
    }
    fn is_stateless(&self) -> bool {
        false
    }
    fn needs_oracle(&self) -> bool {
        true
    }
}

/// The prosthetic leg's samples over `spec`'s walk with the oracle sampled at `rate_hz`
/// (no limits), the leg in stance in the first step.
pub fn intact_trace(spec: &WalkSpec<'_>, rate_hz: f64) -> Result<Vec<TraceSample>, ExecutionError> {
    let rec = Recording(Rc::new(RefCell::new(Vec::new())));
    let device = Device {
        controller: &rec,
        execution: Execution::Sampled {
            rate_hz,
            latency: 0,
        },
        limits: DeviceLimits::NONE,
        first_role: LegRole::Stance,
        measure_ground_reaction: false,
    };
    walk(spec, &device)?;
    Ok(rec.0.take())
}

/// Least squares: the x minimising |A x − b| (by SVD, so a rank-deficient fit still answers).
fn least_squares(rows: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let n = rows.first().map_or(0, Vec::len);
    let a = DMatrix::from_fn(rows.len(), n, |i, j| rows[i][j]);
    let b = DVector::from_column_slice(b);
    a.svd(true, true)
        .solve(&b, 1e-12)
        .map(|x| x.iter().copied().collect())
        .unwrap_or_else(|_| vec![0.0; n])
}

/// The thigh phase-variable controller fitted to `trace` (which starts at the prosthetic heel
/// strike): the phase estimator's nominal stride is the trace's last stride, and the knee's and
/// ankle's reference angles and feedforward torques are the least-squares Fourier series, with
/// `harmonics` harmonics, of the trace's angles and torques over the estimator's phase. With
/// the gains given (`[K, B]` per joint) the controller applies the intact torques, as far as
/// the series and the phase reproduce them, wherever the walk is on the intact orbit.
pub fn fit_thigh_phase(
    trace: &[TraceSample],
    harmonics: usize,
    knee_gains: [f64; 2],
    ankle_gains: [f64; 2],
) -> ThighPhase {
    let mass = trace.first().map_or(1.0, |s| s.obs.body_mass);
    // A first guess of the stride from the thigh's range and the strides' times.
    let thigh: Vec<f64> = trace.iter().map(|s| s.obs.thigh.angle).collect();
    let (lo, hi) = thigh
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let strikes: Vec<f64> = trace
        .windows(2)
        .filter(|w| w[0].obs.role == LegRole::Swing && w[1].obs.role == LegRole::Stance)
        .map(|w| w[1].obs.t)
        .collect();
    let stride = match strikes.as_slice() {
        [.., a, b] => b - a,
        [a] => *a,
        [] => 1.0,
    };
    let half = 0.5 * (hi - lo);
    let joint = |gains: [f64; 2]| PhaseJoint {
        stiffness_nm_per_rad: gains[0],
        damping_nm_s_per_rad: gains[1],
        angle_deg: Fourier::default(),
        stance_torque_nm_per_kg: Cosine::default(),
        swing_torque_nm_per_kg: Cosine::default(),
    };
    let mut c = ThighPhase {
        stride_time_s: stride,
        phase: PhaseEstimator {
            thigh_mid_deg: (0.5 * (hi + lo)).to_degrees(),
            thigh_half_range_deg: half.to_degrees(),
            integral_half_range_deg_s: (half * stride / TAU).to_degrees(),
            turns_per_stride: 1.0,
            thigh_at_toe_off_deg: lo.to_degrees(),
            stance_fraction: 0.6,
            circle_at_toe_off: 0.6,
            adapt: true,
        },
        knee: joint(knee_gains),
        ankle: joint(ankle_gains),
    };
    // Run the estimator over the trace twice, the second time from the stride the first
    // measured; the samples after the first stride are fitted.
    let mut state = c.start(&trace[0].obs);
    for s in trace {
        c.update(&mut state, &s.obs);
    }
    let adapted = state.estimator();
    c.stride_time_s = adapted.1;
    c.phase = adapted.0;
    let mut state = c.start(&trace[0].obs);
    let mut phases = Vec::with_capacity(trace.len());
    for s in trace {
        c.update(&mut state, &s.obs);
        phases.push((
            state.p,
            part_of_stride(s.obs.role, state.p, state.stance_fraction).1,
        ));
    }
    let first_stride_end = strikes.first().copied().unwrap_or(0.0);
    let used = |role: Option<LegRole>| -> Vec<usize> {
        (0..trace.len())
            .filter(|&i| trace[i].obs.t >= first_stride_end)
            .filter(|&i| role.is_none_or(|r| trace[i].obs.role == r))
            .collect()
    };
    let fit = |f: &dyn Fn(&TraceSample) -> f64| {
        let used = used(None);
        let rows: Vec<Vec<f64>> = used
            .iter()
            .map(|&i| Fourier::basis(phases[i].0, harmonics))
            .collect();
        let b: Vec<f64> = used.iter().map(|&i| f(&trace[i])).collect();
        Fourier::from_coefficients(&least_squares(&rows, &b))
    };
    let fit_part = |role: LegRole, f: &dyn Fn(&TraceSample) -> f64| {
        let used = used(Some(role));
        let rows: Vec<Vec<f64>> = used
            .iter()
            .map(|&i| Cosine::basis(phases[i].1, 2 * harmonics + 1))
            .collect();
        let b: Vec<f64> = used.iter().map(|&i| f(&trace[i])).collect();
        Cosine {
            coefficients: least_squares(&rows, &b),
        }
    };
    c.knee.angle_deg = fit(&|s| s.obs.knee.angle.to_degrees());
    c.ankle.angle_deg = fit(&|s| s.obs.ankle.angle.to_degrees());
    for role in [LegRole::Stance, LegRole::Swing] {
        let knee = fit_part(role, &|s| s.torque.knee / mass);
        let ankle = fit_part(role, &|s| s.torque.ankle / mass);
        match role {
            LegRole::Stance => {
                c.knee.stance_torque_nm_per_kg = knee;
                c.ankle.stance_torque_nm_per_kg = ankle;
            }
            LegRole::Swing => {
                c.knee.swing_torque_nm_per_kg = knee;
                c.ankle.swing_torque_nm_per_kg = ankle;
            }
        }
    }
    let adapted = state.estimator();
    c.stride_time_s = adapted.1;
    c.phase = PhaseEstimator {
        adapt: true,
        ..adapted.0
    };
    c
}

/// The four-state machine with `transitions` and `min_time_in_state_s`, its impedances in each
/// state the least-squares fit of τ = −K (θ − θ_eq) − B ω to the intact torques over the
/// trace's samples in that state (the states as the machine itself visits them on the trace).
/// K and B are kept non-negative (a negative one is refitted at zero), θ_eq within its range.
pub fn fit_fsm(
    trace: &[TraceSample],
    transitions: Transitions,
    min_time_in_state_s: f64,
) -> OslFsm {
    let free = Impedance {
        stiffness_nm_per_rad: 0.0,
        damping_nm_s_per_rad: 0.0,
        equilibrium_deg: 0.0,
    };
    let both = StateImpedance {
        knee: free,
        ankle: free,
    };
    let mut m = OslFsm {
        name: "osl-fsm-fitted".to_string(),
        min_time_in_state_s,
        early_stance: both,
        late_stance: both,
        early_swing: both,
        late_swing: both,
        transitions,
    };
    let mut state = m.start(&trace[0].obs);
    let modes: Vec<FsmMode> = trace
        .iter()
        .map(|s| {
            m.update(&mut state, &s.obs);
            state.mode
        })
        .collect();
    for mode in [
        FsmMode::EarlyStance,
        FsmMode::LateStance,
        FsmMode::EarlySwing,
        FsmMode::LateSwing,
    ] {
        let samples: Vec<&TraceSample> = trace
            .iter()
            .zip(&modes)
            .filter(|(_, m)| **m == mode)
            .map(|(s, _)| s)
            .collect();
        let knee = fit_impedance(
            &samples
                .iter()
                .map(|s| (s.obs.knee.angle, s.obs.knee.velocity, s.torque.knee))
                .collect::<Vec<_>>(),
        );
        let ankle = fit_impedance(
            &samples
                .iter()
                .map(|s| (s.obs.ankle.angle, s.obs.ankle.velocity, s.torque.ankle))
                .collect::<Vec<_>>(),
        );
        *m.impedance_mut(mode) = StateImpedance { knee, ankle };
    }
    m
}

/// τ = −K (θ − θ_eq) − B ω fitted to (θ, ω, τ) samples, K, B ≥ 0.
fn fit_impedance(samples: &[(f64, f64, f64)]) -> Impedance {
    if samples.len() < 3 {
        return Impedance {
            stiffness_nm_per_rad: 0.0,
            damping_nm_s_per_rad: 0.0,
            equilibrium_deg: 0.0,
        };
    }
    // Unknowns (K, K θ_eq, B) with columns (−θ, 1, −ω); a negative K or B is refitted at zero.
    let solve = |use_k: bool, use_b: bool| {
        let rows: Vec<Vec<f64>> = samples
            .iter()
            .map(|&(th, w, _)| {
                let mut r = Vec::new();
                if use_k {
                    r.push(-th);
                    r.push(1.0);
                }
                if use_b {
                    r.push(-w);
                }
                r
            })
            .collect();
        let b: Vec<f64> = samples.iter().map(|s| s.2).collect();
        if rows[0].is_empty() {
            return (0.0, 0.0, 0.0);
        }
        let x = least_squares(&rows, &b);
        let (k, c) = if use_k { (x[0], x[1]) } else { (0.0, 0.0) };
        let bb = if use_b { x[x.len() - 1] } else { 0.0 };
        (k, c, bb)
    };
    let mut fit = solve(true, true);
    if fit.0 < 0.0 || fit.2 < 0.0 {
        fit = solve(fit.0 >= 0.0, fit.2 >= 0.0);
        if fit.0 < 0.0 || fit.2 < 0.0 {
            fit = solve(fit.0 >= 0.0 && fit.2 < 0.0, fit.2 >= 0.0 && fit.0 < 0.0);
        }
    }
    let (k, c, b) = (fit.0.max(0.0), fit.1, fit.2.max(0.0));
    let equilibrium = if k > 1e-9 { (c / k).to_degrees() } else { 0.0 };
    Impedance {
        stiffness_nm_per_rad: k.min(1.0e4),
        damping_nm_s_per_rad: b.min(1.0e3),
        equilibrium_deg: equilibrium.clamp(-90.0, 150.0),
    }
}
