//! The workspace's canonical test problems, in one place (the way diffsol shares its test
//! problems across solvers): a dev-dependency of the tests and benches of every layer, never of a
//! library.
//!
//! * [`cycles`]: two-domain hybrid systems with closed-form solutions (a ball with a sticking
//!   phase, a bilinear oscillator), run by the cycle engine as it is;
//! * [`walkers`]: the passive reference walkers with their known gaits (starts near the published
//!   period-one orbits, and the orbits themselves);
//! * [`gaits`]: the controlled ones, the human model's three designed gaits and the three-link
//!   walker's orbit, built once per test binary;
//! * [`ode`]: ordinary differential equations with exact solutions or invariants (the harmonic
//!   oscillator, a projectile, the Kepler problem) and the simplest walking model of Garcia et
//!   al. (1998) with its heelstrike guard;
//! * [`invariance`]: the hybrid-invariance properties (single support, the variability, the
//!   two-domain cycle) as functions a test calls on its own case, with proptest strategies
//!   for the human model's;
//! * [`cli`]: running the `biped` program in a test (its output, its JSON, a refusal, a fresh
//!   folder), for the one CLI test binary of `biped-lab`.

pub mod cli;
pub mod cycles;
pub mod gaits;
pub mod invariance;
pub mod ode;
pub mod walkers;
