//! ODE problems with exact solutions or invariants, for the integrator's tests and benches.

use biped_hybrid::integrator::{
    Direction, EventSpec, FnEvent, FnSystem, IntegratorOptions, Method, Solution, integrate,
    no_observer,
};
use nalgebra::{Vector2, Vector4};

/// x″ = −x as (x, v): exact solution x = x₀ cos t + v₀ sin t.
pub fn oscillator() -> FnSystem<impl FnMut(f64, &Vector2<f64>) -> Vector2<f64>> {
    FnSystem(|_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0]))
}

/// The exact oscillator state at `t` from (x₀, v₀).
pub fn oscillator_exact(x0: &Vector2<f64>, t: f64) -> Vector2<f64> {
    let (s, c) = t.sin_cos();
    Vector2::new(x0[0] * c + x0[1] * s, -x0[0] * s + x0[1] * c)
}

/// Gravity of the projectile problem \[m/s²\].
pub const G: f64 = 9.81;

/// Projectile height (y, v) under gravity [`G`].
pub fn projectile() -> FnSystem<impl FnMut(f64, &Vector2<f64>) -> Vector2<f64>> {
    FnSystem(|_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -G))
}

/// First positive root of y₀ + v₀ t − g t²/2: when the projectile hits the ground.
pub fn projectile_impact(y0: f64, v0: f64) -> f64 {
    (v0 + (v0 * v0 + 2.0 * G * y0).sqrt()) / G
}

/// Kepler problem (GM = 1), state (x, y, ẋ, ẏ).
pub fn kepler() -> FnSystem<impl FnMut(f64, &Vector4<f64>) -> Vector4<f64>> {
    FnSystem(|_t: f64, s: &Vector4<f64>| {
        let r3 = (s[0] * s[0] + s[1] * s[1]).powf(1.5);
        Vector4::new(s[2], s[3], -s[0] / r3, -s[1] / r3)
    })
}

/// The Kepler problem's invariants: energy and angular momentum.
pub fn kepler_invariants(s: &Vector4<f64>) -> (f64, f64) {
    let r = (s[0] * s[0] + s[1] * s[1]).sqrt();
    let energy = 0.5 * (s[2] * s[2] + s[3] * s[3]) - 1.0 / r;
    let ang = s[0] * s[3] - s[1] * s[2];
    (energy, ang)
}

/// Slope of the simplest walker (Garcia, Chatterjee, Ruina & Coleman 1998).
pub const SIMPLEST_WALKER_SLOPE: f64 = 0.009;

/// Simplest walking model, state (θ, φ, θ̇, φ̇): θ̈ = sin(θ − γ),
/// φ̈ = sin(θ − γ) + sin φ (θ̇² − cos(θ − γ)).
pub fn simplest_walker(_t: f64, s: &Vector4<f64>) -> Vector4<f64> {
    let g = SIMPLEST_WALKER_SLOPE;
    let (th, ph, dth, _dph) = (s[0], s[1], s[2], s[3]);
    let a = (th - g).sin();
    Vector4::new(s[2], s[3], a, a + ph.sin() * (dth * dth - (th - g).cos()))
}

/// Start of a step near its long-period gait: φ = 2θ (both feet on the ground).
pub fn simplest_walker_start() -> Vector4<f64> {
    let (th, dth): (f64, f64) = (0.2003, -0.1998);
    Vector4::new(th, 2.0 * th, dth, dth * (1.0 - (2.0 * th).cos()))
}

/// One step of the simplest walker until heelstrike (the guard φ − 2θ, rising, armed once
/// positive: it is zero at the start), with `method` at rtol = atol = `tol`.
///
/// # Panics
/// If the integration fails (it does not for tolerances the tests use).
pub fn simplest_walker_step(method: Method, tol: f64) -> Solution<4> {
    let mut heelstrike = FnEvent::new(
        EventSpec::terminal(Direction::Rising).armed_when_positive(),
        |_t: f64, s: &Vector4<f64>| s[1] - 2.0 * s[0],
    );
    let options = IntegratorOptions {
        method,
        rtol: tol,
        atol: tol,
        ..IntegratorOptions::default()
    };
    integrate(
        &mut FnSystem(simplest_walker),
        &mut heelstrike,
        0.0,
        simplest_walker_start(),
        20.0,
        &options,
        &mut no_observer,
    )
    .expect("the simplest walker's step integrates")
}
