//! One step of walking: the single-support domain, flowed until touchdown, then the impact map
//! (docs/hybrid.md).
//!
//! The flow is the closed loop's q̈ ([`ClosedLoop`]: a controller, or [`Passive`] forward
//! dynamics). Touchdown is the falling zero of the swing foot's height, armed only once the
//! foot has lifted (it starts on the ground); its reset is the impact map, which closes the
//! cycle. The other witnesses are typed failures ([`StepFailure`]) with the time they happened,
//! never a panic. [`step`] runs the [`SingleSupport`] domain as a one-domain [`crate::cycle`].

use crate::closed_loop::ClosedLoop;
pub use crate::closed_loop::{DynamicsAt, Passive};
use crate::cycle::{self, CycleOptions, OneDomain};
use crate::domain::{Crossing, Domain, Evaluation, FlowFailure, Witness};
use crate::impact::{Impact, ImpactError, InvalidImpact, impact, two_foot_impact};
use crate::integrator::{DenseStep, Direction, EventSpec, IntegratorOptions, Method, OptionsError};
use biped_model::Model;
use nalgebra::{SVector, Vector2};

/// Limits and tolerances of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOptions {
    /// Integrator tolerances and limits.
    pub integrator: IntegratorOptions,
    /// A step longer than this \[s\] is a failure.
    pub max_duration: f64,
    /// Friction coefficient μ for stance and impact (docs/hybrid.md default 0.8).
    pub friction: f64,
    /// The hip below this height \[m\] is a fall.
    pub min_hip_height: f64,
    /// Check the stance foot's ground reaction (lift-off, slip) along the step.
    pub check_ground_reaction: bool,
    /// Check that the impact is physical (normal impulse, friction, lift-off of the old stance).
    pub check_impact: bool,
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            // Walking runs at tight tolerances, where the 8th-order pair needs a third of the
            // right-hand-side evaluations of DP5(4) (docs/benchmarks.md).
            integrator: IntegratorOptions {
                method: Method::DormandPrince853,
                ..IntegratorOptions::default()
            },
            max_duration: 5.0,
            friction: 0.8,
            min_hip_height: 0.0,
            check_ground_reaction: true,
            check_impact: true,
        }
    }
}

/// How a step failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepFailure {
    /// The step options are invalid.
    #[error("invalid step options: {0}")]
    Options(#[from] OptionsError),
    /// The state became NaN or infinite.
    #[error("non-finite state at t = {t}")]
    NonFinite {
        /// Time.
        t: f64,
    },
    /// The adaptive step size fell below its minimum.
    #[error("step size underflow at t = {t}")]
    StepSizeUnderflow {
        /// Time.
        t: f64,
    },
    /// No touchdown within the step-duration limit.
    #[error("no touchdown within {max_duration} s")]
    TooLong {
        /// The limit.
        max_duration: f64,
    },
    /// The ground would have to pull the stance foot (F_normal ≤ 0).
    #[error("stance foot lifts off at t = {t}")]
    StanceLiftOff {
        /// Time.
        t: f64,
    },
    /// The stance foot would slip (|F_t| > μ F_n).
    #[error("stance foot slips at t = {t}")]
    StanceSlip {
        /// Time.
        t: f64,
    },
    /// The hip fell below its height limit.
    #[error("hip below its height limit at t = {t}")]
    HipTooLow {
        /// Time.
        t: f64,
    },
    /// Touchdown with the swing foot not ahead of the stance foot (a scuff, not a step).
    #[error("touchdown {length} m from the stance foot, not ahead of it, at t = {t}")]
    TouchdownBehind {
        /// Time.
        t: f64,
        /// Signed distance of the swing contact ahead of the stance contact.
        length: f64,
    },
    /// The hip moved backwards (falling back).
    #[error("falling backwards at t = {t}")]
    FellBackwards {
        /// Time.
        t: f64,
    },
    /// The actuation failed (e.g. a singular decoupling matrix).
    #[error("actuation failed at t = {t}: {reason}")]
    Actuation {
        /// Time.
        t: f64,
        /// Why.
        reason: String,
    },
    /// The impact could not be computed.
    #[error("impact failed: {0}")]
    Impact(#[from] ImpactError),
    /// The impact is not physical.
    #[error("invalid impact: {0}")]
    InvalidImpact(#[from] InvalidImpact),
    /// The integration failed in another way.
    #[error("integration failed: {0}")]
    Integration(String),
    /// In double support, the ground would have to pull the leading foot.
    #[error("leading foot unloaded in double support at t = {t}")]
    LeadingUnloaded {
        /// Time.
        t: f64,
    },
    /// In double support, a foot would slip (|F_t| > μ F_n).
    #[error("a foot slips in double support at t = {t}")]
    DoubleSupportSlip {
        /// Time.
        t: f64,
    },
    /// After lift-off the single-support torques would push the trailing foot into the ground.
    #[error("the trailing foot cannot leave the ground at t = {t}")]
    LiftOffFailed {
        /// Time.
        t: f64,
    },
    /// Double support lasted past its back-stop.
    #[error("double support too long at t = {t}")]
    DoubleSupportTooLong {
        /// Time.
        t: f64,
    },
}

/// A completed step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step<const N: usize, const NE: usize> {
    /// Duration of the single-support phase \[s\].
    pub duration: f64,
    /// State just before impact.
    pub q_minus: SVector<f64, N>,
    /// Velocities just before impact.
    pub dq_minus: SVector<f64, N>,
    /// The impact (post-impact state relabelled, impulse, energy loss).
    pub impact: Impact<N, NE>,
    /// Step length: horizontal distance between the two contact points at impact \[m\].
    pub length: f64,
    /// How far the stance contact point rolled during the step \[m\].
    pub contact_travel: f64,
    /// How far the stance contact moves from this step's start to the next's:
    /// `contact_travel + length` \[m\]. The walker's progression per step.
    pub advance: f64,
    /// Right-hand-side evaluations used.
    pub rhs_evals: usize,
    /// The integrator's work: accepted and rejected steps, evaluations (docs/benchmarks.md).
    pub stats: crate::integrator::Stats,
    /// Size of the integrator's first accepted step \[s\]: the next step of a walk starts with
    /// it ([`StepOptions::integrator`]'s `h_initial`) instead of the starting-step heuristic.
    pub first_step_size: f64,
}

/// What kind of failure a [`StepFailure`] is, without its data: the typed field of a record
/// (`walks.jsonl`'s `failure`, snake_case), from which a fall's direction is recomputed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// [`StepFailure::Options`].
    Options,
    /// [`StepFailure::NonFinite`].
    NonFinite,
    /// [`StepFailure::StepSizeUnderflow`].
    StepSizeUnderflow,
    /// [`StepFailure::TooLong`].
    TooLong,
    /// [`StepFailure::StanceLiftOff`].
    StanceLiftOff,
    /// [`StepFailure::StanceSlip`].
    StanceSlip,
    /// [`StepFailure::HipTooLow`].
    HipTooLow,
    /// [`StepFailure::TouchdownBehind`].
    TouchdownBehind,
    /// [`StepFailure::FellBackwards`].
    FellBackwards,
    /// [`StepFailure::Actuation`].
    Actuation,
    /// [`StepFailure::Impact`].
    Impact,
    /// [`StepFailure::InvalidImpact`].
    InvalidImpact,
    /// [`StepFailure::Integration`].
    Integration,
    /// [`StepFailure::LeadingUnloaded`].
    LeadingUnloaded,
    /// [`StepFailure::DoubleSupportSlip`].
    DoubleSupportSlip,
    /// [`StepFailure::LiftOffFailed`].
    LiftOffFailed,
    /// [`StepFailure::DoubleSupportTooLong`].
    DoubleSupportTooLong,
}

impl FailureKind {
    /// Every kind, in declaration order.
    pub const ALL: [FailureKind; 17] = [
        FailureKind::Options,
        FailureKind::NonFinite,
        FailureKind::StepSizeUnderflow,
        FailureKind::TooLong,
        FailureKind::StanceLiftOff,
        FailureKind::StanceSlip,
        FailureKind::HipTooLow,
        FailureKind::TouchdownBehind,
        FailureKind::FellBackwards,
        FailureKind::Actuation,
        FailureKind::Impact,
        FailureKind::InvalidImpact,
        FailureKind::Integration,
        FailureKind::LeadingUnloaded,
        FailureKind::DoubleSupportSlip,
        FailureKind::LiftOffFailed,
        FailureKind::DoubleSupportTooLong,
    ];

    /// The kind's name in records (snake_case: its serde name).
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::Options => "options",
            FailureKind::NonFinite => "non_finite",
            FailureKind::StepSizeUnderflow => "step_size_underflow",
            FailureKind::TooLong => "too_long",
            FailureKind::StanceLiftOff => "stance_lift_off",
            FailureKind::StanceSlip => "stance_slip",
            FailureKind::HipTooLow => "hip_too_low",
            FailureKind::TouchdownBehind => "touchdown_behind",
            FailureKind::FellBackwards => "fell_backwards",
            FailureKind::Actuation => "actuation",
            FailureKind::Impact => "impact",
            FailureKind::InvalidImpact => "invalid_impact",
            FailureKind::Integration => "integration",
            FailureKind::LeadingUnloaded => "leading_unloaded",
            FailureKind::DoubleSupportSlip => "double_support_slip",
            FailureKind::LiftOffFailed => "lift_off_failed",
            FailureKind::DoubleSupportTooLong => "double_support_too_long",
        }
    }
}

impl StepFailure {
    /// The failure's kind.
    pub fn kind(&self) -> FailureKind {
        match self {
            StepFailure::Options(_) => FailureKind::Options,
            StepFailure::NonFinite { .. } => FailureKind::NonFinite,
            StepFailure::StepSizeUnderflow { .. } => FailureKind::StepSizeUnderflow,
            StepFailure::TooLong { .. } => FailureKind::TooLong,
            StepFailure::StanceLiftOff { .. } => FailureKind::StanceLiftOff,
            StepFailure::StanceSlip { .. } => FailureKind::StanceSlip,
            StepFailure::HipTooLow { .. } => FailureKind::HipTooLow,
            StepFailure::TouchdownBehind { .. } => FailureKind::TouchdownBehind,
            StepFailure::FellBackwards { .. } => FailureKind::FellBackwards,
            StepFailure::Actuation { .. } => FailureKind::Actuation,
            StepFailure::Impact(_) => FailureKind::Impact,
            StepFailure::InvalidImpact(_) => FailureKind::InvalidImpact,
            StepFailure::Integration(_) => FailureKind::Integration,
            StepFailure::LeadingUnloaded { .. } => FailureKind::LeadingUnloaded,
            StepFailure::DoubleSupportSlip { .. } => FailureKind::DoubleSupportSlip,
            StepFailure::LiftOffFailed { .. } => FailureKind::LiftOffFailed,
            StepFailure::DoubleSupportTooLong { .. } => FailureKind::DoubleSupportTooLong,
        }
    }

    /// The failure's time since the step's start \[s\], where it has one (a step over its
    /// duration limit: the limit).
    pub fn time(&self) -> Option<f64> {
        match self {
            StepFailure::NonFinite { t }
            | StepFailure::StepSizeUnderflow { t }
            | StepFailure::StanceLiftOff { t }
            | StepFailure::StanceSlip { t }
            | StepFailure::HipTooLow { t }
            | StepFailure::FellBackwards { t }
            | StepFailure::TouchdownBehind { t, .. }
            | StepFailure::Actuation { t, .. }
            | StepFailure::LeadingUnloaded { t }
            | StepFailure::DoubleSupportSlip { t }
            | StepFailure::LiftOffFailed { t }
            | StepFailure::DoubleSupportTooLong { t } => Some(*t),
            StepFailure::TooLong { max_duration } => Some(*max_duration),
            _ => None,
        }
    }
}

impl From<FlowFailure> for StepFailure {
    fn from(f: FlowFailure) -> Self {
        match f {
            FlowFailure::Options(e) => StepFailure::Options(e),
            FlowFailure::Rhs { t, reason } => StepFailure::Actuation { t, reason },
            FlowFailure::NonFinite { t } => StepFailure::NonFinite { t },
            FlowFailure::StepSizeUnderflow { t } => StepFailure::StepSizeUnderflow { t },
            FlowFailure::TooLong { max_duration } => StepFailure::TooLong { max_duration },
            other @ FlowFailure::TooManySegments { .. } => {
                StepFailure::Integration(format!("{other:?}"))
            }
            FlowFailure::Other(reason) => StepFailure::Integration(reason),
        }
    }
}

/// The domains of a walking cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WalkingDomain {
    /// One foot on the ground, rolling; the other swings.
    SingleSupport,
    /// Both feet on the ground, rolling (docs/hybrid.md, "Double support").
    DoubleSupport,
}

impl WalkingDomain {
    /// The domain's name in records (snake_case).
    pub fn name(self) -> &'static str {
        match self {
            WalkingDomain::SingleSupport => "single_support",
            WalkingDomain::DoubleSupport => "double_support",
        }
    }
}

/// How far from zero the sampled witnesses must stay for a step's interior samples to be taken
/// on the integrator's cubic interpolant ([`EventSpec::screen_margin`]; nearer, the step is
/// sampled on DOP853's dense output). Measured errors of the cubic in the human walks, largest
/// over the study's walks (docs/benchmarks.md): touchdown guard 1e-4 m, hip height 4e-5 m, hip
/// velocity 8e-4 m/s, breakpoint phase 3e-5 ([`cycle::SCREEN_MARGIN_PHASE`]); the margins are
/// ten or more times those, and the tests `unobserved_steps_equal_observed_ones` (passive
/// walkers) and `unrecorded_walks_equal_recorded_ones_to_the_bit` (every variability version)
/// show the steps unchanged to the bit.
pub const SCREEN_MARGIN_GUARD: f64 = 1e-3;
/// The hip-height margin \[m\] (see [`SCREEN_MARGIN_GUARD`]).
pub const SCREEN_MARGIN_HIP_HEIGHT: f64 = 1e-3;
/// The hip-velocity margin \[m/s\] (see [`SCREEN_MARGIN_GUARD`]).
pub const SCREEN_MARGIN_HIP_VELOCITY: f64 = 1e-2;

/// The swing foot's contact point counts as at rest on the ground (just lifted off) when its
/// vertical velocity is below this \[m/s\]: lift-off leaves it at rounding level, a classical
/// impact at a lift-off velocity of order 0.1 m/s.
pub const LIFT_OFF_REST_VELOCITY: f64 = 1e-9;

/// The single-support witnesses, in order: touchdown, hip height, hip forward velocity, and
/// (with contact checks) the stance foot's normal force and friction margin.
const TOUCHDOWN: usize = 0;
const HIP_LOW: usize = 1;
const BACKWARDS: usize = 2;
const LIFT_OFF: usize = 3;
const SLIP: usize = 4;

fn witness_table(closes_cycle: Option<WalkingDomain>) -> [Witness<WalkingDomain, StepFailure>; 5] {
    let falling = EventSpec::terminal(Direction::Falling);
    let hip = hip_witnesses();
    [
        Witness {
            name: "touchdown",
            spec: falling
                .armed_when_positive()
                .screened_within(SCREEN_MARGIN_GUARD),
            crossing: Crossing::Transition { next: closes_cycle },
        },
        hip[0],
        hip[1],
        // Contact forces cost a full dynamics evaluation and cannot cross twice in a step.
        Witness {
            name: "stance foot unloaded",
            spec: falling.endpoints_only(),
            crossing: Crossing::Failure(|t| StepFailure::StanceLiftOff { t }),
        },
        Witness {
            name: "stance foot slipping",
            spec: falling.endpoints_only(),
            crossing: Crossing::Failure(|t| StepFailure::StanceSlip { t }),
        },
    ]
}

/// The falls every walking domain watches for: the hip too low, the hip moving backwards.
pub(crate) fn hip_witnesses() -> [Witness<WalkingDomain, StepFailure>; 2] {
    let falling = EventSpec::terminal(Direction::Falling);
    [
        Witness {
            name: "hip too low",
            spec: falling.screened_within(SCREEN_MARGIN_HIP_HEIGHT),
            crossing: Crossing::Failure(|t| StepFailure::HipTooLow { t }),
        },
        Witness {
            name: "hip moving backwards",
            spec: falling.screened_within(SCREEN_MARGIN_HIP_VELOCITY),
            crossing: Crossing::Failure(|t| StepFailure::FellBackwards { t }),
        },
    ]
}

/// What the touchdown's reset yields: the impact and where the feet were.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touchdown<const N: usize, const NE: usize> {
    /// The impact (post-impact state relabelled, impulse, energy loss).
    pub impact: Impact<N, NE>,
    /// Step length: horizontal distance between the two contact points at impact \[m\].
    pub length: f64,
    /// How far the stance contact point rolled during the domain \[m\].
    pub contact_travel: f64,
    /// With a finite double support ([`SingleSupport::with_double_support`]): the heel strike
    /// that keeps both feet down, when it is physical; `None`: the trailing foot lifts at the
    /// impact ([`Touchdown::impact`]) and single support follows at once.
    pub double_support: Option<crate::impact::TwoFootImpact<N>>,
}

/// The single-support domain of model `M` under closed loop `L`: state x = (q, q̇), `D = 2N`.
pub struct SingleSupport<'m, M, L, const N: usize, const NE: usize> {
    model: &'m M,
    /// The closed loop (a controller, [`Passive`], or `&mut` either).
    pub closed_loop: L,
    opts: StepOptions,
    witnesses: [Witness<WalkingDomain, StepFailure>; 5],
    /// Touchdown keeps both feet down where that is physical, and entry from rest checks the
    /// lift-off ([`SingleSupport::with_double_support`]).
    double_support: bool,
}

impl<'m, M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize>
    SingleSupport<'m, M, L, N, NE>
{
    /// Single support whose touchdown closes the cycle.
    pub fn new(model: &'m M, closed_loop: L, opts: StepOptions) -> Self {
        SingleSupport {
            model,
            closed_loop,
            opts,
            witnesses: witness_table(None),
            double_support: false,
        }
    }

    /// Single support in a walking cycle with a finite double support (docs/hybrid.md,
    /// "Double support"). Touchdown is the heel strike with both feet kept down
    /// ([`crate::impact::two_foot_impact`]); where its impulses are not physical (the trailing
    /// foot pulled by more than [`crate::impact::trailing_pull_tolerance`]), the classical
    /// impact applies (the trailing foot lifts at once). An entry with the swing foot
    /// at rest on the ground (after lift-off) needs the foot to accelerate upwards under this
    /// domain's closed loop ([`StepFailure::LiftOffFailed`]).
    pub fn with_double_support(mut self) -> Self {
        self.double_support = true;
        self
    }

    /// The model.
    pub fn model(&self) -> &'m M {
        self.model
    }

    /// q̈ at (q, q̇) at time `t` since the step began, or why not: the closed loop's.
    pub fn acceleration_at(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, String> {
        self.closed_loop
            .acceleration_at(t, q, dq)
            .map_err(|e| e.to_string())
    }

    /// The unloading and slip witnesses from the acceleration (`None`: the closed loop failed,
    /// NaN).
    fn contact_values(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        qdd: Option<&SVector<f64, N>>,
        out: &mut [f64],
    ) {
        let f = qdd
            .map(|a| self.model.ground_reaction(q, dq, a))
            .unwrap_or(Vector2::new(f64::NAN, f64::NAN));
        out[LIFT_OFF] = f.y;
        out[SLIP] = self.opts.friction * f.y - f.x.abs();
    }
}

impl<M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize, const D: usize> Domain<D>
    for SingleSupport<'_, M, L, N, NE>
{
    type Label = WalkingDomain;
    type Failure = StepFailure;
    type Reset = Touchdown<N, NE>;

    fn label(&self) -> WalkingDomain {
        WalkingDomain::SingleSupport
    }

    fn witnesses(&self) -> &[Witness<WalkingDomain, StepFailure>] {
        let count = if self.opts.check_ground_reaction {
            5
        } else {
            3
        };
        &self.witnesses[..count]
    }

    fn flow(&self, t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, String> {
        let (q, dq) = split::<N, D>(x);
        let qdd = self.acceleration_at(t, &q, &dq)?;
        Ok(join::<N, D>(&dq, &qdd))
    }

    fn witness_values(
        &self,
        t: f64,
        x: &SVector<f64, D>,
        evaluation: Evaluation<'_, D>,
        out: &mut [f64],
    ) -> f64 {
        let (q, dq) = split::<N, D>(x);
        // One pass over the kinematics for the guard, the hip and the phase (they share their
        // sines and cosines).
        let (hip, hip_jacobian, guard) = self.model.hip_and_guard(&q);
        out[TOUCHDOWN] = guard;
        out[HIP_LOW] = hip.y - self.opts.min_hip_height;
        out[BACKWARDS] = (hip_jacobian * dq).x;
        if self.opts.check_ground_reaction {
            match evaluation {
                // A failing closed loop gives NaN here; the integration then stops with an
                // error.
                Evaluation::Full => {
                    let qdd = self.closed_loop.acceleration_at(t, &q, &dq).ok();
                    self.contact_values(&q, &dq, qdd.as_ref(), out);
                }
                // At a step's end the integrator's rate holds q̈: no second evaluation.
                Evaluation::WithRate(rate) => {
                    let (_, qdd) = split::<N, D>(rate);
                    self.contact_values(&q, &dq, Some(&qdd), out);
                }
                // The contact witnesses are end-point-only.
                Evaluation::Sampled => {}
            }
        }
        self.closed_loop.breakpoint_phase_at(&q, &hip)
    }

    fn enter(&mut self, _t: f64, x: &SVector<f64, D>) {
        let (q, dq) = split::<N, D>(x);
        self.closed_loop.enter(&q, &dq);
    }

    fn check_entry(&self, t: f64, x: &SVector<f64, D>) -> Result<(), StepFailure> {
        // The backwards witness catches the hip's forward velocity falling through zero; a step
        // that starts moving backwards has already failed. Likewise the contact limits.
        let (q, dq) = split::<N, D>(x);
        if (self.model.hip_jacobian(&q) * dq).x <= 0.0 {
            return Err(StepFailure::FellBackwards { t });
        }
        if self.double_support {
            let (_, j, jdot_qdot) = self.model.swing_rolling_kinematics(&q, &dq);
            // At rest on the ground: the foot must accelerate upwards (a lift-off).
            if (j * dq).y.abs() <= LIFT_OFF_REST_VELOCITY {
                let qdd = self
                    .acceleration_at(t, &q, &dq)
                    .map_err(|reason| StepFailure::Actuation { t, reason })?;
                if (j * qdd + jdot_qdot).y < 0.0 {
                    return Err(StepFailure::LiftOffFailed { t });
                }
            }
        }
        if self.opts.check_ground_reaction {
            let mut g = [0.0; 5];
            Domain::<D>::witness_values(self, t, x, Evaluation::Full, &mut g);
            if !(g[LIFT_OFF] > 0.0) {
                return Err(StepFailure::StanceLiftOff { t });
            }
            if !(g[SLIP] >= 0.0) {
                return Err(StepFailure::StanceSlip { t });
            }
        }
        Ok(())
    }

    fn reset(
        &self,
        witness: usize,
        t: f64,
        x: &SVector<f64, D>,
        entry: &SVector<f64, D>,
    ) -> Result<(SVector<f64, D>, Touchdown<N, NE>), StepFailure> {
        debug_assert_eq!(witness, TOUCHDOWN, "touchdown is the only transition");
        let (q_minus, dq_minus) = split::<N, D>(x);
        let stance = self.model.stance_base(&q_minus);
        let swing = self.model.swing_foot_bottom(&q_minus);
        let length = swing.x - stance.x;
        if length <= 0.0 {
            return Err(StepFailure::TouchdownBehind { t, length });
        }
        let (q0, _) = split::<N, D>(entry);
        let contact_travel = stance.x - self.model.stance_base(&q0).x;
        let touchdown = |impact: Impact<N, NE>, double_support| Touchdown {
            impact,
            length,
            contact_travel,
            double_support,
        };
        if self.double_support {
            let both = two_foot_impact(self.model, &q_minus, &dq_minus)?;
            let kept = if self.opts.check_impact {
                both.validity(
                    self.opts.friction,
                    crate::impact::trailing_pull_tolerance(self.model),
                )
            } else {
                Ok(())
            };
            match kept {
                Ok(()) => {
                    let imp = both.as_impact(self.model, &q_minus, &dq_minus);
                    return Ok((
                        join::<N, D>(&imp.q_plus, &imp.dq_plus),
                        touchdown(imp, Some(both)),
                    ));
                }
                // The classical impact, where it is physical; otherwise both modes fail, and
                // the failure named is the double support's.
                Err(why) => {
                    let imp = impact(self.model, &q_minus, &dq_minus)?;
                    imp.validity(self.opts.friction).map_err(|_| why)?;
                    return Ok((
                        join::<N, D>(&imp.q_plus, &imp.dq_plus),
                        touchdown(imp, None),
                    ));
                }
            }
        }
        let imp = impact(self.model, &q_minus, &dq_minus)?;
        if self.opts.check_impact {
            imp.validity(self.opts.friction)?;
        }
        Ok((
            join::<N, D>(&imp.q_plus, &imp.dq_plus),
            touchdown(imp, None),
        ))
    }

    fn next_breakpoint(&self, x: &SVector<f64, D>) -> Option<f64> {
        let (q, _) = split::<N, D>(x);
        self.closed_loop.next_breakpoint(&q)
    }

    fn start_segment(&mut self, x: Option<&SVector<f64, D>>) {
        match x {
            Some(x) => {
                let (q, _) = split::<N, D>(x);
                self.closed_loop.start_segment(Some(&q));
            }
            None => self.closed_loop.start_segment(None),
        }
    }
}

/// Split x = (q, q̇).
pub fn split<const N: usize, const D: usize>(
    x: &SVector<f64, D>,
) -> (SVector<f64, N>, SVector<f64, N>) {
    const { assert!(D == 2 * N, "the state is (q, q̇)") };
    (
        SVector::<f64, N>::from_fn(|i, _| x[i]),
        SVector::<f64, N>::from_fn(|i, _| x[N + i]),
    )
}

/// Join (q, q̇) into x.
pub fn join<const N: usize, const D: usize>(
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
) -> SVector<f64, D> {
    const { assert!(D == 2 * N, "the state is (q, q̇)") };
    SVector::<f64, D>::from_fn(|i, _| if i < N { q[i] } else { dq[i - N] })
}

/// Simulate one step from the post-impact state `(q0, dq0)` (swing foot on the ground) until
/// touchdown and apply the impact map (docs/hybrid.md). `D` is the state dimension `2N`.
pub fn step<M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    closed_loop: &mut L,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
) -> Result<Step<N, NE>, StepFailure> {
    step_with::<M, L, N, NE, D>(model, closed_loop, q0, dq0, opts, None)
}

/// [`step`], calling `observer` with the dense output of every accepted integration step (the
/// last one cut at touchdown): for recording trajectories without allocation in the step.
/// The same step as [`step`]'s (test `unobserved_steps_equal_observed_ones`), which computes
/// DOP853's dense output only where the witnesses need it.
pub fn step_observed<
    M: Model<N, NE>,
    L: ClosedLoop<N>,
    const N: usize,
    const NE: usize,
    const D: usize,
>(
    model: &M,
    closed_loop: &mut L,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
    observer: &mut dyn FnMut(&DenseStep<D>),
) -> Result<Step<N, NE>, StepFailure> {
    step_with::<M, L, N, NE, D>(model, closed_loop, q0, dq0, opts, Some(observer))
}

fn step_with<M: Model<N, NE>, L: ClosedLoop<N>, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    closed_loop: &mut L,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
    observer: Option<&mut dyn FnMut(&DenseStep<D>)>,
) -> Result<Step<N, NE>, StepFailure> {
    let mut cycle = OneDomain(SingleSupport::new(model, closed_loop, *opts));
    let cycle_opts = CycleOptions {
        integrator: opts.integrator,
        max_duration: opts.max_duration,
    };
    let x0 = join::<N, D>(q0, dq0);
    let run = match observer {
        Some(observe) => {
            let mut labelled = |_: WalkingDomain, d: &DenseStep<D>| observe(d);
            cycle::step(
                &mut cycle,
                WalkingDomain::SingleSupport,
                &x0,
                &cycle_opts,
                Some(&mut labelled),
            )?
        }
        None => cycle::step(
            &mut cycle,
            WalkingDomain::SingleSupport,
            &x0,
            &cycle_opts,
            None,
        )?,
    };
    let touchdown = run.last();
    let (q_minus, dq_minus) = split::<N, D>(&touchdown.x_end);
    let Touchdown {
        impact,
        length,
        contact_travel,
        ..
    } = touchdown.reset;
    Ok(Step {
        duration: touchdown.start + touchdown.duration,
        q_minus,
        dq_minus,
        impact,
        length,
        contact_travel,
        advance: contact_travel + length,
        rhs_evals: run.stats.rhs_evals,
        stats: run.stats,
        first_step_size: run.first_step_size,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use biped_model::{Human6, Subject};

    /// The contact witnesses at a step's end from the integrator's rate equal those computed
    /// from the state alone (bit for bit: the rate is the same closed-loop evaluation).
    #[test]
    fn contact_values_from_the_rate_equal_those_from_the_state() {
        let model = Human6::for_subject(Subject::Average);
        let domain = SingleSupport::new(&model, Passive(&model), StepOptions::default());
        for k in 0..20 {
            let a = k as f64 * 0.37;
            let q = SVector::<f64, 6>::from_fn(|i, _| 0.3 * (a + i as f64).sin());
            let dq = SVector::<f64, 6>::from_fn(|i, _| (2.0 * a + i as f64).cos());
            let x = join::<6, 12>(&q, &dq);
            let qdd = domain.acceleration_at(0.0, &q, &dq).unwrap();
            let rate = join::<6, 12>(&dq, &qdd);
            let (mut plain, mut with_rate) = ([0.0; 5], [0.0; 5]);
            Domain::<12>::witness_values(&domain, 0.0, &x, Evaluation::Full, &mut plain);
            Domain::<12>::witness_values(
                &domain,
                0.0,
                &x,
                Evaluation::WithRate(&rate),
                &mut with_rate,
            );
            assert_eq!(plain, with_rate);
            assert!(plain.iter().all(|v| v.is_finite()));
        }
    }
}
