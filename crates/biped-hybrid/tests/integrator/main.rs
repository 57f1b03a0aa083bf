//! Tests of the integrator with both methods, Dormand–Prince 5(4) and 8(5,3): accuracy, order,
//! dense output, events, errors. Most tests run for every method in [`METHODS`].

use std::convert::Infallible;
use std::f64::consts::{FRAC_PI_2, PI};

use biped_hybrid::integrator::{
    DenseStep, Direction, EventSet, EventSpec, FnEvent, FnSystem, IntegrationError, Integrator,
    IntegratorOptions, MAX_EVENTS, Method, NoEvents, OdeSystem, integrate, no_observer,
};
use nalgebra::{SVector, Vector1, Vector2, Vector4};
use proptest::prelude::*;

pub(crate) const METHODS: [Method; 2] = [Method::DormandPrince54, Method::DormandPrince853];

pub(crate) fn opts(rtol: f64, atol: f64) -> IntegratorOptions {
    IntegratorOptions {
        rtol,
        atol,
        ..IntegratorOptions::default()
    }
}

/// Default options with the given method.
pub(crate) fn base(method: Method) -> IntegratorOptions {
    IntegratorOptions {
        method,
        ..IntegratorOptions::default()
    }
}

pub(crate) fn opts_m(method: Method, rtol: f64, atol: f64) -> IntegratorOptions {
    IntegratorOptions {
        method,
        ..opts(rtol, atol)
    }
}

/// Right-hand-side evaluations of the step attempts (without those at the start): DP5(4) costs 6
/// per attempt (FSAL); DOP853 11 per rejected step and 12 + 3 (dense output) per accepted one.
pub(crate) fn step_evals(method: Method, accepted: usize, rejected: usize) -> usize {
    match method {
        Method::DormandPrince54 => 6 * (accepted + rejected),
        Method::DormandPrince853 => 15 * accepted + 11 * rejected,
    }
}

// The problems (oscillator, projectile, Kepler, simplest walker) are the workspace's canonical
// ones (crates/biped-testkit).
use biped_testkit::ode::{G, oscillator, projectile, projectile_impact};

mod accuracy;
mod control;
mod dense;
mod errors;
mod events;
mod order;
