//! `biped passive`: the passive period-one gait of the compass or round-foot walker.

use crate::LabError;
use crate::input::check_finite;
use biped_hybrid::Passive;
use biped_hybrid::periodic::{Eigenvalue, PeriodicOptions, PeriodicOrbit, find_periodic_orbit};
use biped_model::{Compass, Model, RoundFoot};
use nalgebra::Vector2;
use serde::Serialize;

/// The passive walkers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PassiveModel {
    /// Compass gait (default slope 0.0525 rad).
    Compass,
    /// Round-foot walker (default slope 0.01 rad).
    Roundfoot,
}

/// Post-impact state of the fixed point.
#[derive(Debug, Serialize)]
pub struct FixedPoint {
    /// Coordinates.
    pub q: Vec<f64>,
    /// Velocities.
    pub dq: Vec<f64>,
}

/// A passive gait.
#[derive(Debug, Serialize)]
pub struct PassiveReport {
    /// Model name.
    pub model: &'static str,
    /// Ground slope \[rad\].
    pub slope: f64,
    /// Post-impact fixed point.
    pub fixed_point: FixedPoint,
    /// Step period \[s\].
    pub step_period: f64,
    /// Step length \[m\].
    pub step_length: f64,
    /// Mean speed along the slope \[m/s\].
    pub speed: f64,
    /// Kinetic energy lost at impact \[J\].
    pub energy_lost_at_impact: f64,
    /// Eigenvalues of the Poincaré map, largest modulus first.
    pub eigenvalues: Vec<Eigenvalue>,
    /// All eigenvalues inside the unit circle.
    pub stable: bool,
    /// Newton iterations (last continuation stage).
    pub iterations: usize,
    /// Final residual ‖P(x) − x‖∞.
    pub residual: f64,
}

/// Largest change of slope between continuation stages \[rad\].
pub const CONTINUATION_STEP: f64 = 0.005;

/// Post-impact guesses (θ_st − γ, θ_sw − γ, θ̇_st, θ̇_sw) at the default slopes, near the known
/// gaits; other slopes are reached by continuation from them.
/// Largest slope accepted \[rad\] (exclusive), as the models' parameter check: slopes steeper
/// than 45° are not walking.
pub const MAX_SLOPE: f64 = std::f64::consts::FRAC_PI_4;

/// Largest |angle| of a guess \[rad\] (exclusive): both legs point down from the hip.
pub const MAX_GUESS_ANGLE: f64 = std::f64::consts::FRAC_PI_2;

/// Largest |angular velocity| of a guess \[rad/s\]: the passive gaits turn at about 1 rad/s.
pub const MAX_GUESS_RATE: f64 = 100.0;

/// Check `--slope` and `--guess` against their ranges before anything is solved, echoing the
/// value given.
pub fn check_input(slope: Option<f64>, guess: Option<&[f64; 4]>) -> Result<(), LabError> {
    if let Some(s) = slope {
        if !(s > 0.0) {
            return Err(LabError::Usage(format!(
                "`slope` = {s:?}: passive walking needs a downhill slope, allowed 0 < slope < pi/4"
            )));
        }
        if !(s < MAX_SLOPE) {
            return Err(LabError::OutOfRange {
                input: "`slope`".into(),
                value: s,
                allowed: "0 < slope < pi/4 rad (0.785398)",
            });
        }
    }
    if let Some(g) = guess {
        const NAMES: [&str; 4] = ["theta_st", "theta_sw", "dtheta_st", "dtheta_sw"];
        for (i, (&v, name)) in g.iter().zip(NAMES).enumerate() {
            let (ok, allowed) = if i < 2 {
                (v.abs() < MAX_GUESS_ANGLE, "|angle| < pi/2 rad (1.570796)")
            } else {
                (v.abs() <= MAX_GUESS_RATE, "|angular velocity| <= 100 rad/s")
            };
            if !ok {
                return Err(LabError::OutOfRange {
                    input: format!("`guess` entry {i} ({name})"),
                    value: v,
                    allowed,
                });
            }
        }
    }
    Ok(())
}

const COMPASS_GUESS: [f64; 4] = [-0.27, 0.27, 1.1, 0.4];
const ROUNDFOOT_GUESS: [f64; 4] = [-0.15, 0.15, 0.4, -0.4];

fn solve<M: Model<2, 4>>(
    make: impl Fn(f64) -> Result<M, LabError>,
    default_slope: f64,
    slope: f64,
    guess: Option<[f64; 4]>,
    default_guess: [f64; 4],
) -> Result<(PeriodicOrbit<2, 4, 4>, M), LabError> {
    let opts = PeriodicOptions::default();
    let find = |model: &M, g: [f64; 4], s: f64| {
        let q = Vector2::new(g[0] + s, g[1] + s);
        let dq = Vector2::new(g[2], g[3]);
        find_periodic_orbit::<_, _, 2, 4, 4>(model, &mut Passive(model), &q, &dq, &opts)
            .map_err(|e| LabError::NoGait(format!("slope {s}: {e}")))
    };
    if let Some(g) = guess {
        // A user guess is absolute: (θ_st, θ_sw, θ̇_st, θ̇_sw).
        let model = make(slope)?;
        let orbit = find(&model, [g[0] - slope, g[1] - slope, g[2], g[3]], slope)?;
        return Ok((orbit, model));
    }
    // Continuation in slope from the default gait.
    let stages = ((slope - default_slope).abs() / CONTINUATION_STEP)
        .ceil()
        .max(0.0) as usize;
    let mut g = default_guess;
    let mut last = None;
    for k in 0..=stages {
        let s = if stages == 0 {
            slope
        } else {
            default_slope + (slope - default_slope) * k as f64 / stages as f64
        };
        let model = make(s)?;
        let orbit = find(&model, g, s)?;
        g = [orbit.q[0] - s, orbit.q[1] - s, orbit.dq[0], orbit.dq[1]];
        last = Some((orbit, model));
    }
    Ok(last.expect("at least one stage"))
}

/// Find the passive gait of `model` on `slope` (default: the model's), optionally from an
/// absolute post-impact `guess` (θ_st, θ_sw, θ̇_st, θ̇_sw).
pub fn run(
    model: PassiveModel,
    slope: Option<f64>,
    guess: Option<&[f64]>,
) -> Result<PassiveReport, LabError> {
    let guess = match guess {
        None => None,
        Some(g) => Some(<[f64; 4]>::try_from(g).map_err(|_| LabError::WrongLength {
            field: "guess",
            model: "passive walker",
            expected: 4,
            got: g.len(),
        })?),
    };
    check_input(slope, guess.as_ref())?;
    match model {
        PassiveModel::Compass => {
            let d = Compass::DEFAULT;
            let make = |s: f64| Ok(Compass::new(biped_model::CompassParams { slope: s, ..d })?);
            let (o, m) = solve(
                make,
                d.slope,
                slope.unwrap_or(d.slope),
                guess,
                COMPASS_GUESS,
            )?;
            report(&m, &o, m.params().slope)
        }
        PassiveModel::Roundfoot => {
            let d = RoundFoot::DEFAULT;
            let make = |s: f64| {
                Ok(RoundFoot::new(biped_model::RoundfootParams {
                    slope: s,
                    ..d
                })?)
            };
            let (o, m) = solve(
                make,
                d.slope,
                slope.unwrap_or(d.slope),
                guess,
                ROUNDFOOT_GUESS,
            )?;
            report(&m, &o, m.params().slope)
        }
    }
}

fn report<M: Model<2, 4>>(
    _m: &M,
    o: &PeriodicOrbit<2, 4, 4>,
    slope: f64,
) -> Result<PassiveReport, LabError> {
    let report = PassiveReport {
        model: M::NAME,
        slope,
        fixed_point: FixedPoint {
            q: o.q.iter().copied().collect(),
            dq: o.dq.iter().copied().collect(),
        },
        step_period: o.step_period(),
        step_length: o.step_length(),
        speed: o.speed(),
        energy_lost_at_impact: o.step.impact.energy_loss,
        eigenvalues: o.eigenvalues.clone(),
        stable: o.is_stable(),
        iterations: o.iterations,
        residual: o.residual,
    };
    report.check_finite()?;
    Ok(report)
}

impl PassiveReport {
    /// Every number of the report is finite; otherwise the error names the first output that
    /// is not.
    pub fn check_finite(&self) -> Result<(), LabError> {
        check_finite("slope", &[self.slope])?;
        check_finite("fixed_point.q", &self.fixed_point.q)?;
        check_finite("fixed_point.dq", &self.fixed_point.dq)?;
        check_finite("step_period", &[self.step_period])?;
        check_finite("step_length", &[self.step_length])?;
        check_finite("speed", &[self.speed])?;
        check_finite("energy_lost_at_impact", &[self.energy_lost_at_impact])?;
        for (i, e) in self.eigenvalues.iter().enumerate() {
            check_finite(&format!("eigenvalues[{i}].re"), &[e.re])?;
            check_finite(&format!("eigenvalues[{i}].im"), &[e.im])?;
        }
        check_finite("residual", &[self.residual])
    }
}
