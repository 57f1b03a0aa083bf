//! The passive reference walkers and their known gaits (docs/hybrid.md).

use biped_hybrid::Passive;
use biped_hybrid::periodic::{PeriodicOptions, PeriodicOrbit, find_periodic_orbit};
use biped_model::{Compass, Model, RoundFoot};
use nalgebra::{SVector, Vector2};

/// Post-impact start (θ_st, θ_sw), (θ̇_st, θ̇_sw) near the 3° compass gait of Goswami et al.
/// (1998) on `slope`: the legs 0.27 rad either side of the slope normal.
pub fn compass_guess(slope: f64) -> (SVector<f64, 2>, SVector<f64, 2>) {
    (
        Vector2::new(slope - 0.27, slope + 0.27),
        Vector2::new(1.1, 0.4),
    )
}

/// The period-one gait of `model` (a compass walker), found from [`compass_guess`].
///
/// # Panics
/// If there is none near the guess (the default compass has one; tests rely on it).
pub fn compass_orbit(model: &Compass) -> PeriodicOrbit<2, 4, 4> {
    let (q, dq) = compass_guess(model.params().slope);
    find_periodic_orbit::<_, _, 2, 4, 4>(
        model,
        &mut Passive(model),
        &q,
        &dq,
        &PeriodicOptions::default(),
    )
    .expect("the compass gait has a period-one orbit")
}

/// Post-impact start near the round-foot walker's gait on `slope`.
pub fn roundfoot_guess(slope: f64) -> (SVector<f64, 2>, SVector<f64, 2>) {
    (
        Vector2::new(slope - 0.15, slope + 0.15),
        Vector2::new(0.4, -0.4),
    )
}

/// The period-one gait of `model` (a round-foot walker), found from [`roundfoot_guess`].
///
/// # Panics
/// If there is none near the guess.
pub fn roundfoot_orbit(model: &RoundFoot) -> PeriodicOrbit<2, 4, 4> {
    let (q, dq) = roundfoot_guess(model.params().slope);
    find_periodic_orbit::<_, _, 2, 4, 4>(
        model,
        &mut Passive(model),
        &q,
        &dq,
        &PeriodicOptions::default(),
    )
    .expect("the round-foot walker has a period-one orbit")
}

/// Energy balance of a period-one passive gait on `slope`: gravity's work over one step's
/// progression minus what the impact dissipates (zero for a true orbit).
pub fn energy_imbalance<M: Model<2, 4>>(
    model: &M,
    orbit: &PeriodicOrbit<2, 4, 4>,
    slope: f64,
) -> f64 {
    let g = model.gravity_field().norm();
    model.total_mass() * g * orbit.step.advance * slope.sin() - orbit.step.impact.energy_loss
}
