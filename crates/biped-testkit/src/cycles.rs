//! Two-domain hybrid systems with closed-form solutions, for testing the cycle engine
//! ([`biped_hybrid::cycle::step`]) with no change to it (docs/hybrid.md, "Domains and cycles").
//!
//! * [`Ball`]: a ball that flies (ẍ = −g), sticks to the ground where it lands (a plastic
//!   impact), rests there for a dwell time [`DWELL`] measured by a clock coordinate, and is
//!   launched again with velocity [`V0`], which closes the cycle. Flight time
//!   ([`flight_time`]), impact velocity, the entry state handed to the reset, the dwell and the
//!   next start are all closed form; a ceiling witness is a typed failure at a closed-form time.
//! * [`Bilinear`]: an oscillator with a soft spring ([`OMEGA_SOFT`]) for x > 0 and a stiff one
//!   ([`OMEGA_STIFF`]) for x < 0, one domain each. Started at x = 0 with velocity [`SPEED`] it
//!   takes half a period in each and comes back to its start ([`oscillator_at`]); with the stiff
//!   half leading back to the soft one the cycle never closes.

use biped_hybrid::cycle::{Cycle, CycleOptions};
use biped_hybrid::domain::{Crossing, Domain, Evaluation, FlowError, FlowFailure, Witness};
use biped_hybrid::integrator::{Direction, EventSpec, IntegratorOptions, Method};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::PI;

/// Gravity \[m/s²\].
pub const G: f64 = 9.81;
/// Launch velocity of the ball \[m/s\].
pub const V0: f64 = 3.0;
/// Time the ball rests on the ground \[s\].
pub const DWELL: f64 = 0.25;
/// A ceiling above the periodic flight's apex V0²/(2g) ≈ 0.459 m \[m\].
pub const HIGH_CEILING: f64 = 1.0;

/// Tight tolerances, so that the transcendental closed forms hold to [`TOL`].
pub fn tight(max_duration: f64) -> CycleOptions {
    CycleOptions {
        integrator: IntegratorOptions {
            method: Method::DormandPrince853,
            rtol: 1e-12,
            atol: 1e-13,
            ..IntegratorOptions::default()
        },
        max_duration,
    }
}

// ---------------------------------------------------------------------------------------------
// The ball: flight, then stuck to the ground
// ---------------------------------------------------------------------------------------------

/// The ball's domains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BallDomain {
    /// In the air: ḣ = v, v̇ = −g.
    Flight,
    /// On the ground, at rest, while the clock runs.
    Stuck,
}

/// How the ball's cycle fails.
#[derive(Debug, PartialEq)]
pub enum BallFailure {
    /// The ball reached the ceiling at time `t`.
    TooHigh {
        /// Time \[s\].
        t: f64,
    },
    /// The stuck domain was entered with the ball off the ground or moving.
    NotAtRest {
        /// Time \[s\].
        t: f64,
    },
    /// The flow failed.
    Flow(FlowFailure),
}

impl From<FlowFailure> for BallFailure {
    fn from(f: FlowFailure) -> Self {
        BallFailure::Flow(f)
    }
}

/// What the ball's resets yield.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BallReset {
    /// The plastic impact at touchdown.
    Impact {
        /// Velocity just before the impact \[m/s\].
        velocity: f64,
        /// Apex of the flight, h + v²/(2g) of the state the flight was entered with \[m\].
        apex: f64,
    },
    /// The launch that ends the dwell.
    Launch {
        /// Time spent on the ground, from the clock \[s\].
        dwell: f64,
    },
}

/// Index of the ceiling witness in [`Flight`]'s list.
pub const TOO_HIGH: usize = 0;
/// Index of the ground-contact witness in [`Flight`]'s list (second, so that the engine has to
/// take the crossing from the witness, not from its position).
pub const CONTACT: usize = 1;

/// The flight domain over (height, velocity, clock).
pub struct Flight {
    /// Height of the ceiling \[m\].
    pub(crate) ceiling: f64,
    /// "too high" (a failure), then "ground contact" (to [`BallDomain::Stuck`]).
    pub(crate) witnesses: [Witness<BallDomain, BallFailure>; 2],
}

impl Flight {
    /// Flight under a ceiling at height `ceiling`.
    pub fn new(ceiling: f64) -> Self {
        Flight {
            ceiling,
            witnesses: [
                Witness {
                    name: "too high",
                    spec: EventSpec::terminal(Direction::Falling),
                    crossing: Crossing::Failure(|t| BallFailure::TooHigh { t }),
                },
                Witness {
                    name: "ground contact",
                    spec: EventSpec::terminal(Direction::Falling).armed_when_positive(),
                    crossing: Crossing::Transition {
                        next: Some(BallDomain::Stuck),
                    },
                },
            ],
        }
    }
}

impl Domain<3> for Flight {
    type Label = BallDomain;
    type Failure = BallFailure;
    type Reset = BallReset;

    fn label(&self) -> BallDomain {
        BallDomain::Flight
    }

    fn witnesses(&self) -> &[Witness<BallDomain, BallFailure>] {
        &self.witnesses
    }

    fn flow(&self, _t: f64, x: &Vector3<f64>) -> Result<Vector3<f64>, FlowError> {
        Ok(Vector3::new(x[1], -G, 0.0))
    }

    fn witness_values(
        &self,
        _t: f64,
        x: &Vector3<f64>,
        _evaluation: Evaluation<'_, 3>,
        out: &mut [f64],
    ) -> f64 {
        out[TOO_HIGH] = self.ceiling - x[0];
        out[CONTACT] = x[0];
        0.0
    }

    fn reset(
        &self,
        witness: usize,
        _t: f64,
        x: &Vector3<f64>,
        entry: &Vector3<f64>,
    ) -> Result<(Vector3<f64>, BallReset), BallFailure> {
        assert_eq!(witness, CONTACT, "only the ground contact is a transition");
        let reset = BallReset::Impact {
            velocity: x[1],
            apex: entry[0] + entry[1] * entry[1] / (2.0 * G),
        };
        // Plastic impact: on the ground, at rest; the dwell clock starts.
        Ok((Vector3::zeros(), reset))
    }
}

/// The stuck domain over (height, velocity, clock): the ball rests while the clock runs.
pub struct Stuck {
    /// "dwell over" (closes the cycle).
    pub(crate) witnesses: [Witness<BallDomain, BallFailure>; 1],
}

impl Default for Stuck {
    fn default() -> Self {
        Stuck::new()
    }
}

impl Stuck {
    /// The stuck domain, closing the cycle when the dwell is over.
    pub fn new() -> Self {
        Stuck {
            witnesses: [Witness {
                name: "dwell over",
                spec: EventSpec::terminal(Direction::Falling),
                crossing: Crossing::Transition { next: None },
            }],
        }
    }
}

impl Domain<3> for Stuck {
    type Label = BallDomain;
    type Failure = BallFailure;
    type Reset = BallReset;

    fn label(&self) -> BallDomain {
        BallDomain::Stuck
    }

    fn witnesses(&self) -> &[Witness<BallDomain, BallFailure>] {
        &self.witnesses
    }

    fn flow(&self, _t: f64, _x: &Vector3<f64>) -> Result<Vector3<f64>, FlowError> {
        Ok(Vector3::new(0.0, 0.0, 1.0))
    }

    fn witness_values(
        &self,
        _t: f64,
        x: &Vector3<f64>,
        _evaluation: Evaluation<'_, 3>,
        out: &mut [f64],
    ) -> f64 {
        out[0] = DWELL - x[2];
        0.0
    }

    fn check_entry(&self, t: f64, x: &Vector3<f64>) -> Result<(), BallFailure> {
        if x[0] != 0.0 || x[1] != 0.0 {
            return Err(BallFailure::NotAtRest { t });
        }
        Ok(())
    }

    fn reset(
        &self,
        witness: usize,
        _t: f64,
        x: &Vector3<f64>,
        _entry: &Vector3<f64>,
    ) -> Result<(Vector3<f64>, BallReset), BallFailure> {
        assert_eq!(witness, 0);
        Ok((
            Vector3::new(0.0, V0, 0.0),
            BallReset::Launch { dwell: x[2] },
        ))
    }
}

/// The ball's two domains.
pub struct Ball {
    /// In the air.
    pub(crate) flight: Flight,
    /// On the ground.
    pub(crate) stuck: Stuck,
}

impl Ball {
    /// The ball under a ceiling at height `ceiling`.
    pub fn new(ceiling: f64) -> Self {
        Ball {
            flight: Flight::new(ceiling),
            stuck: Stuck::new(),
        }
    }
}

impl Cycle<3> for Ball {
    type Label = BallDomain;
    type Failure = BallFailure;
    type Reset = BallReset;

    fn domain(
        &mut self,
        label: BallDomain,
    ) -> &mut dyn Domain<3, Label = BallDomain, Failure = BallFailure, Reset = BallReset> {
        match label {
            BallDomain::Flight => &mut self.flight,
            BallDomain::Stuck => &mut self.stuck,
        }
    }
}

/// Flight time from height `h0` with upward velocity `u0` down to the ground.
pub fn flight_time(h0: f64, u0: f64) -> f64 {
    (u0 + (u0 * u0 + 2.0 * G * h0).sqrt()) / G
}

// ---------------------------------------------------------------------------------------------
// The bilinear oscillator: a soft spring for x > 0, a stiff one for x < 0
// ---------------------------------------------------------------------------------------------

/// Angular frequency of the soft spring \[rad/s\].
pub const OMEGA_SOFT: f64 = 2.0;
/// Angular frequency of the stiff spring \[rad/s\].
pub const OMEGA_STIFF: f64 = 5.0;
/// Velocity at x = 0 \[m/s\].
pub const SPEED: f64 = 1.5;

/// A stretch limit the soft spring never reaches (finite: a witness's value must be) \[m\].
pub const NO_LIMIT: f64 = 1e6;

/// The oscillator's domains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spring {
    /// x ≥ 0: ẍ = −ω₁² x.
    Soft,
    /// x ≤ 0: ẍ = −ω₂² x.
    Stiff,
}

/// How the oscillator's cycle fails.
#[derive(Debug, PartialEq)]
pub enum SpringFailure {
    /// The soft spring stretched beyond its limit at time `t`.
    Overstretched {
        /// Time \[s\].
        t: f64,
    },
    /// The flow failed.
    Flow(FlowFailure),
}

impl From<FlowFailure> for SpringFailure {
    fn from(f: FlowFailure) -> Self {
        SpringFailure::Flow(f)
    }
}

/// One half of the oscillator over (x, v).
pub struct Half {
    /// Which half.
    label: Spring,
    /// Its angular frequency \[rad/s\].
    omega: f64,
    /// Largest x the spring takes (the soft half's "overstretched" witness) \[m\].
    max_stretch: f64,
    /// The crossing of x = 0 (to the other half, or closing the cycle), then, in the soft
    /// half, "overstretched".
    pub(crate) witnesses: [Witness<Spring, SpringFailure>; 2],
}

impl Half {
    /// The soft half, ending at x falling through 0 into the stiff half.
    pub fn soft(max_stretch: f64) -> Self {
        Half {
            label: Spring::Soft,
            omega: OMEGA_SOFT,
            max_stretch,
            witnesses: [
                Witness {
                    name: "soft to stiff",
                    spec: EventSpec::terminal(Direction::Falling).armed_when_positive(),
                    crossing: Crossing::Transition {
                        next: Some(Spring::Stiff),
                    },
                },
                Witness {
                    name: "overstretched",
                    spec: EventSpec::terminal(Direction::Falling),
                    crossing: Crossing::Failure(|t| SpringFailure::Overstretched { t }),
                },
            ],
        }
    }

    /// The stiff half, ending at x rising through 0: the cycle closes there, or (`closes`
    /// false) goes on in the soft half.
    pub fn stiff(closes: bool) -> Self {
        Half {
            label: Spring::Stiff,
            omega: OMEGA_STIFF,
            max_stretch: NO_LIMIT,
            witnesses: [
                Witness {
                    name: "stiff to soft",
                    spec: EventSpec::terminal(Direction::Falling).armed_when_positive(),
                    crossing: Crossing::Transition {
                        next: if closes { None } else { Some(Spring::Soft) },
                    },
                },
                // Unused placeholder, never listed by `witnesses()`.
                Witness {
                    name: "none",
                    spec: EventSpec::terminal(Direction::Falling),
                    crossing: Crossing::Transition { next: None },
                },
            ],
        }
    }

    /// The sign of x inside this half.
    fn side(&self) -> f64 {
        match self.label {
            Spring::Soft => 1.0,
            Spring::Stiff => -1.0,
        }
    }
}

impl Domain<2> for Half {
    type Label = Spring;
    type Failure = SpringFailure;
    type Reset = ();

    fn label(&self) -> Spring {
        self.label
    }

    fn witnesses(&self) -> &[Witness<Spring, SpringFailure>] {
        match self.label {
            Spring::Soft => &self.witnesses,
            Spring::Stiff => &self.witnesses[..1],
        }
    }

    fn flow(&self, _t: f64, x: &Vector2<f64>) -> Result<Vector2<f64>, FlowError> {
        Ok(Vector2::new(x[1], -self.omega * self.omega * x[0]))
    }

    fn witness_values(
        &self,
        _t: f64,
        x: &Vector2<f64>,
        _evaluation: Evaluation<'_, 2>,
        out: &mut [f64],
    ) -> f64 {
        out[0] = self.side() * x[0];
        if self.label == Spring::Soft {
            out[1] = self.max_stretch - x[0];
        }
        0.0
    }

    fn reset(
        &self,
        witness: usize,
        _t: f64,
        x: &Vector2<f64>,
        _entry: &Vector2<f64>,
    ) -> Result<(Vector2<f64>, ()), SpringFailure> {
        assert_eq!(witness, 0);
        // Onto the switching surface x = 0 (the crossing is located to within the event
        // tolerance past it), velocity unchanged.
        Ok((Vector2::new(0.0, x[1]), ()))
    }
}

/// The oscillator's two halves.
pub struct Bilinear {
    /// x ≥ 0.
    pub(crate) soft: Half,
    /// x ≤ 0.
    pub(crate) stiff: Half,
}

impl Bilinear {
    /// The oscillator; `closes`: whether the stiff half's crossing closes the cycle.
    pub fn new(closes: bool, max_stretch: f64) -> Self {
        Bilinear {
            soft: Half::soft(max_stretch),
            stiff: Half::stiff(closes),
        }
    }
}

impl Cycle<2> for Bilinear {
    type Label = Spring;
    type Failure = SpringFailure;
    type Reset = ();

    fn domain(
        &mut self,
        label: Spring,
    ) -> &mut dyn Domain<2, Label = Spring, Failure = SpringFailure, Reset = ()> {
        match label {
            Spring::Soft => &mut self.soft,
            Spring::Stiff => &mut self.stiff,
        }
    }
}

/// The closed-form state at time `t` of the cycle from (0, SPEED).
pub fn oscillator_at(t: f64) -> Vector2<f64> {
    let t_soft = PI / OMEGA_SOFT;
    if t <= t_soft {
        let w = OMEGA_SOFT;
        Vector2::new(SPEED / w * (w * t).sin(), SPEED * (w * t).cos())
    } else {
        let (w, s) = (OMEGA_STIFF, t - t_soft);
        Vector2::new(-SPEED / w * (w * s).sin(), -SPEED * (w * s).cos())
    }
}
