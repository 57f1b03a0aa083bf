//! One step of walking: single-support flow until touchdown, then the impact map.
//!
//! The flow is `q̈ = D⁻¹(Γ − C q̇ − G)` with `Γ` from an [`Actuation`] (zero for passive
//! walkers, the feedback law for controlled ones). Touchdown is the falling zero of the swing
//! foot's height, armed only once the foot has lifted (it starts on the ground). Every way a
//! step can fail is a typed [`StepFailure`] with the time it happened, never a panic.

use crate::impact::{Impact, ImpactError, InvalidImpact, impact};
use crate::integrator::{
    Direction, EventSet, EventSpec, IntegrationError, Integrator, IntegratorOptions, Method,
    OdeSystem, OptionsError,
};
use crate::spd::SpdFactor;
use biped_model::{Model, RowAndHip};
use nalgebra::{SMatrix, SVector, Vector2};

/// Generalised forces acting in single support.
pub trait Actuation<const N: usize> {
    /// Why the forces could not be computed (e.g. a singular decoupling matrix).
    type Error: std::fmt::Display;
    /// Γ(q, q̇), given the open-loop dynamics at that state (computed once per evaluation and
    /// shared, so a feedback-linearising controller does not recompute D and its factor).
    fn generalized_force(
        &mut self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        dynamics: &DynamicsAt<N>,
    ) -> Result<SVector<f64, N>, Self::Error>;

    /// The closed-loop q̈ straight from `D(q)` and `C q̇ + G`, for an actuation that can compute
    /// it without the Cholesky factor of D and the separate solves (the feedback-linearising
    /// controller: one joint solve, docs/benchmarks.md). `None` (the default): the flow uses
    /// [`Self::generalized_force`] and `D⁻¹(Γ − C q̇ − G)`, the reference path.
    fn closed_loop_acceleration(
        &mut self,
        _q: &SVector<f64, N>,
        _dq: &SVector<f64, N>,
        _mass_matrix: &SMatrix<f64, N, N>,
        _bias: &SVector<f64, N>,
    ) -> Option<Result<SVector<f64, N>, Self::Error>> {
        None
    }

    /// Whether [`Self::closed_loop_acceleration_from_row`] gives q̈: the flow then evaluates
    /// only [`Model::unactuated_row_and_hip`] instead of the full dynamics. Asked once per
    /// [`Flow`]: the answer must not change while the flow is in use. Default: no.
    fn uses_unactuated_row(&self) -> bool {
        false
    }

    /// The closed-loop q̈ from row 0 of `D` and of `C q̇ + G` and the hip's kinematics, for an
    /// actuation whose unactuated direction is q₀ and whose phase variable is the hip's
    /// progression (docs/benchmarks.md). Called only when [`Self::uses_unactuated_row`] is true;
    /// `None` (the default): use [`Self::closed_loop_acceleration`].
    fn closed_loop_acceleration_from_row(
        &mut self,
        _q: &SVector<f64, N>,
        _dq: &SVector<f64, N>,
        _terms: &RowAndHip<N>,
    ) -> Option<Result<SVector<f64, N>, Self::Error>> {
        None
    }

    /// Where along the step the right-hand side is less smooth than elsewhere (a kink of the
    /// commanded motion): the next value of [`Self::breakpoint_phase`] ahead of q at which
    /// the step should restart the integration (docs/benchmarks.md). `None` (the default): no
    /// breakpoints ahead, one integration for the rest of the step.
    fn next_breakpoint(&self, _q: &SVector<f64, N>) -> Option<f64> {
        None
    }

    /// The phase function of q in which [`Self::next_breakpoint`] is measured (increasing
    /// along a step). Default: 0.
    fn breakpoint_phase(&self, _q: &SVector<f64, N>) -> f64 {
        0.0
    }

    /// [`Self::breakpoint_phase`] given the hip's position at q as well (the step's events
    /// have it): must equal it. Default: [`Self::breakpoint_phase`].
    fn breakpoint_phase_at(&self, q: &SVector<f64, N>, _hip: &Vector2<f64>) -> f64 {
        self.breakpoint_phase(q)
    }

    /// An integration between breakpoints starts at `q` (`Some`): evaluate the forces as the
    /// smooth continuation of the piece that holds q until the next call; `None`: the step is
    /// over, evaluate piece by piece again (docs/benchmarks.md). Default: ignored.
    fn start_segment(&mut self, _q: Option<&SVector<f64, N>>) {}
}

/// Most restarts of the integration at breakpoints in one step.
pub const MAX_BREAKPOINTS: usize = 8;

/// An actuation restricted to its [`Actuation::generalized_force`]: the flow then always takes
/// the reference path `q̈ = D⁻¹(Γ − C q̇ − G)` (Cholesky factor of D) in one integration per step,
/// without breakpoints (docs/benchmarks.md). Tests compare walks through it with the fast path.
#[derive(Clone, Debug)]
pub struct ReferencePath<A>(pub A);

impl<A: Actuation<N>, const N: usize> Actuation<N> for ReferencePath<A> {
    type Error = A::Error;
    fn generalized_force(
        &mut self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        dynamics: &DynamicsAt<N>,
    ) -> Result<SVector<f64, N>, Self::Error> {
        self.0.generalized_force(q, dq, dynamics)
    }
}

/// The open-loop dynamics at one state: `D(q)`, the bias `C q̇ + G`, and the Cholesky factor
/// of `D`.
pub struct DynamicsAt<const N: usize> {
    /// D(q).
    pub mass_matrix: SMatrix<f64, N, N>,
    /// C(q, q̇) q̇ + G(q).
    pub bias: SVector<f64, N>,
    /// Cholesky factor of D.
    pub cholesky: SpdFactor<N>,
}

impl<const N: usize> DynamicsAt<N> {
    /// Evaluate the model at (q, q̇); `None` if D is not numerically positive definite.
    pub fn new<M: Model<N, NE>, const NE: usize>(
        model: &M,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Option<Self> {
        let (mass_matrix, bias) = model.dynamics(q, dq);
        let cholesky = SpdFactor::new(&mass_matrix)?;
        Some(DynamicsAt {
            mass_matrix,
            bias,
            cholesky,
        })
    }

    /// q̈ = D⁻¹(Γ − C q̇ − G).
    pub fn acceleration(&self, generalized_force: &SVector<f64, N>) -> SVector<f64, N> {
        self.cholesky.solve(&(generalized_force - self.bias))
    }
}

/// No actuation: passive walking.
#[derive(Clone, Copy, Debug, Default)]
pub struct Passive;

impl<const N: usize> Actuation<N> for Passive {
    type Error = std::convert::Infallible;
    fn generalized_force(
        &mut self,
        _q: &SVector<f64, N>,
        _dq: &SVector<f64, N>,
        _dynamics: &DynamicsAt<N>,
    ) -> Result<SVector<f64, N>, Self::Error> {
        Ok(SVector::zeros())
    }
}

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

/// Events of a step, in order: touchdown, hip height, hip forward velocity, normal force,
/// friction margin.
const TOUCHDOWN: usize = 0;
const HIP_LOW: usize = 1;
const BACKWARDS: usize = 2;
const LIFT_OFF: usize = 3;
const SLIP: usize = 4;

/// How far from zero the sampled events must stay for a step's interior samples to be taken on
/// the integrator's cubic interpolant ([`EventSpec::screen_margin`]; nearer, the step is
/// sampled on DOP853's dense output). Measured errors of the cubic in the human walks, largest
/// over the study's walks (docs/benchmarks.md): touchdown guard 1e-4 m, hip height 4e-5 m, hip
/// velocity 8e-4 m/s, breakpoint phase 3e-5; the margins are ten or more times those, and the
/// tests `unobserved_steps_equal_observed_ones` (passive walkers) and
/// `unrecorded_walks_equal_recorded_ones_to_the_bit` (every variability version) show the
/// steps unchanged to the bit.
pub const SCREEN_MARGIN_GUARD: f64 = 1e-3;
/// The hip-height margin \[m\] (see [`SCREEN_MARGIN_GUARD`]).
pub const SCREEN_MARGIN_HIP_HEIGHT: f64 = 1e-3;
/// The hip-velocity margin \[m/s\] (see [`SCREEN_MARGIN_GUARD`]).
pub const SCREEN_MARGIN_HIP_VELOCITY: f64 = 1e-2;
/// The breakpoint-phase margin (see [`SCREEN_MARGIN_GUARD`]).
pub const SCREEN_MARGIN_PHASE: f64 = 1e-3;

/// The single-support flow: state x = (q, q̇), `D = 2N`. The actuation sits in a `RefCell`
/// because the guard set evaluates the same forces (for the ground reaction); the integrator
/// never calls the two re-entrantly.
pub struct Flow<'a, M, A, const N: usize, const NE: usize> {
    model: &'a M,
    actuation: &'a std::cell::RefCell<A>,
    /// [`Actuation::uses_unactuated_row`], asked once (it does not change along a flow).
    unactuated_row: bool,
}

impl<'a, M: Model<N, NE>, A: Actuation<N>, const N: usize, const NE: usize> Flow<'a, M, A, N, NE> {
    /// The flow of `model` under `actuation`.
    pub fn new(model: &'a M, actuation: &'a std::cell::RefCell<A>) -> Self {
        let unactuated_row = actuation.borrow().uses_unactuated_row();
        Flow {
            model,
            actuation,
            unactuated_row,
        }
    }

    /// q̈ at (q, q̇), or why not.
    pub fn acceleration(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, String> {
        if self.unactuated_row {
            let terms = self.model.unactuated_row_and_hip(q, dq);
            if let Some(qdd) = self
                .actuation
                .borrow_mut()
                .closed_loop_acceleration_from_row(q, dq, &terms)
            {
                return qdd.map_err(|e| e.to_string());
            }
        }
        let (mass_matrix, bias) = self.model.dynamics(q, dq);
        if let Some(qdd) =
            self.actuation
                .borrow_mut()
                .closed_loop_acceleration(q, dq, &mass_matrix, &bias)
        {
            return qdd.map_err(|e| e.to_string());
        }
        let cholesky = SpdFactor::new(&mass_matrix)
            .ok_or_else(|| "mass matrix not positive definite".to_string())?;
        let dynamics = DynamicsAt {
            mass_matrix,
            bias,
            cholesky,
        };
        let force = self
            .actuation
            .borrow_mut()
            .generalized_force(q, dq, &dynamics)
            .map_err(|e| e.to_string())?;
        Ok(dynamics.acceleration(&force))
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

impl<M: Model<N, NE>, A: Actuation<N>, const N: usize, const NE: usize, const D: usize> OdeSystem<D>
    for Flow<'_, M, A, N, NE>
{
    type Error = String;
    fn rhs(&mut self, _t: f64, x: &SVector<f64, D>) -> Result<SVector<f64, D>, String> {
        let (q, dq) = split::<N, D>(x);
        let qdd = self.acceleration(&q, &dq)?;
        Ok(join::<N, D>(&dq, &qdd))
    }
}

struct StepEvents<'a, M, A, const N: usize, const NE: usize> {
    flow: Flow<'a, M, A, N, NE>,
    opts: StepOptions,
    /// The next breakpoint (phase value) and whether there is one.
    breakpoint: Option<f64>,
}

impl<M: Model<N, NE>, A: Actuation<N>, const N: usize, const NE: usize>
    StepEvents<'_, M, A, N, NE>
{
    /// Index of the breakpoint event: after the contact events when they are checked.
    fn break_index(&self) -> usize {
        if self.opts.check_ground_reaction {
            5
        } else {
            3
        }
    }

    /// The lift-off and slip values from the acceleration (`None`: the actuation failed, NaN).
    fn contact_values(
        &self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        qdd: Option<&SVector<f64, N>>,
        out: &mut [f64],
    ) {
        let f = qdd
            .map(|a| self.flow.model.ground_reaction(q, dq, a))
            .unwrap_or(Vector2::new(f64::NAN, f64::NAN));
        out[LIFT_OFF] = f.y;
        out[SLIP] = self.opts.friction * f.y - f.x.abs();
    }
}

impl<M: Model<N, NE>, A: Actuation<N>, const N: usize, const NE: usize, const D: usize> EventSet<D>
    for StepEvents<'_, M, A, N, NE>
{
    fn len(&self) -> usize {
        self.break_index() + 1
    }
    fn values(&mut self, t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        self.sample_values(t, x, out);
        if self.opts.check_ground_reaction {
            let (q, dq) = split::<N, D>(x);
            // A failing actuation gives NaN here; the integration then stops with an error.
            let qdd = self.flow.acceleration(&q, &dq).ok();
            self.contact_values(&q, &dq, qdd.as_ref(), out);
        }
    }
    fn values_with_rate(
        &mut self,
        t: f64,
        x: &SVector<f64, D>,
        rate: &SVector<f64, D>,
        out: &mut [f64],
    ) {
        // At a step's end the integrator's rate holds q̈: no second closed-loop evaluation.
        self.sample_values(t, x, out);
        if self.opts.check_ground_reaction {
            let (q, dq) = split::<N, D>(x);
            let (_, qdd) = split::<N, D>(rate);
            self.contact_values(&q, &dq, Some(&qdd), out);
        }
    }
    fn sample_values(&mut self, _t: f64, x: &SVector<f64, D>, out: &mut [f64]) {
        // The touchdown guard (scuffing) and the cheap kinematic limits. The contact-force
        // events are end-point-only: the integrator ignores their entries at sample points.
        let (q, dq) = split::<N, D>(x);
        // One pass over the kinematics for all four (they share their sines and cosines).
        let (hip, hip_jacobian, guard) = self.flow.model.hip_and_guard(&q);
        out[TOUCHDOWN] = guard;
        out[HIP_LOW] = hip.y - self.opts.min_hip_height;
        out[BACKWARDS] = (hip_jacobian * dq).x;
        // The distance in phase to the next breakpoint (falls through zero there).
        out[self.break_index()] = match self.breakpoint {
            Some(b) => b - self.flow.actuation.borrow().breakpoint_phase_at(&q, &hip),
            None => 1.0,
        };
    }
    fn spec(&self, i: usize) -> EventSpec {
        let falling = EventSpec::terminal(Direction::Falling);
        if i == self.break_index() {
            return falling.screened_within(SCREEN_MARGIN_PHASE);
        }
        match i {
            TOUCHDOWN => falling
                .armed_when_positive()
                .screened_within(SCREEN_MARGIN_GUARD),
            HIP_LOW => falling.screened_within(SCREEN_MARGIN_HIP_HEIGHT),
            BACKWARDS => falling.screened_within(SCREEN_MARGIN_HIP_VELOCITY),
            // Contact forces cost a full dynamics evaluation and cannot cross twice in a step.
            _ => falling.endpoints_only(),
        }
    }
}

/// Simulate one step from the post-impact state `(q0, dq0)` (swing foot on the ground) until
/// touchdown and apply the impact map (docs/hybrid.md). `D` is the state dimension `2N`.
pub fn step<M: Model<N, NE>, A: Actuation<N>, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    actuation: &mut A,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
) -> Result<Step<N, NE>, StepFailure> {
    step_with::<M, A, N, NE, D>(model, actuation, q0, dq0, opts, None)
}

/// [`step`], calling `observer` with the dense output of every accepted integration step (the
/// last one cut at touchdown): for recording trajectories without allocation in the step.
/// The same step as [`step`]'s (test `unobserved_steps_equal_observed_ones`), which computes
/// DOP853's dense output only where the events need it.
pub fn step_observed<
    M: Model<N, NE>,
    A: Actuation<N>,
    const N: usize,
    const NE: usize,
    const D: usize,
>(
    model: &M,
    actuation: &mut A,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
    observer: &mut dyn FnMut(&crate::integrator::DenseStep<D>),
) -> Result<Step<N, NE>, StepFailure> {
    step_with::<M, A, N, NE, D>(model, actuation, q0, dq0, opts, Some(observer))
}

fn step_with<M: Model<N, NE>, A: Actuation<N>, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    actuation: &mut A,
    q0: &SVector<f64, N>,
    dq0: &SVector<f64, N>,
    opts: &StepOptions,
    mut observer: Option<&mut dyn FnMut(&crate::integrator::DenseStep<D>)>,
) -> Result<Step<N, NE>, StepFailure> {
    let integrator = Integrator::new(opts.integrator)?;
    // The backwards event catches the hip's forward velocity falling through zero; a step that
    // starts moving backwards has already failed.
    if (model.hip_jacobian(q0) * dq0).x <= 0.0 {
        return Err(StepFailure::FellBackwards { t: 0.0 });
    }
    // Borrow the caller's actuation through a RefCell for the duration of the step.
    let cell = std::cell::RefCell::new(ActuationRef(actuation));
    let mut sys = Flow::new(model, &cell);
    let mut events = StepEvents {
        flow: Flow::new(model, &cell),
        opts: *opts,
        breakpoint: None,
    };
    let x0 = join::<N, D>(q0, dq0);
    // Likewise the contact limits are falling-crossing events: check them at the start.
    if opts.check_ground_reaction {
        let mut g = [0.0; 6];
        EventSet::<D>::values(&mut events, 0.0, &x0, &mut g);
        if !(g[LIFT_OFF] > 0.0) {
            return Err(StepFailure::StanceLiftOff { t: 0.0 });
        }
        if !(g[SLIP] >= 0.0) {
            return Err(StepFailure::StanceSlip { t: 0.0 });
        }
    }
    // The integration restarts at each breakpoint of the actuation (a kink of the commanded
    // motion), so that no integration step straddles one: the step-size control would otherwise
    // reject several steps there (docs/benchmarks.md).
    let (mut t, mut x) = (0.0, x0);
    let mut integrator = integrator;
    let mut spent = crate::integrator::Stats::default();
    let mut first_step_size = 0.0;
    for restart in 0..=MAX_BREAKPOINTS {
        let (q, _) = split::<N, D>(&x);
        events.breakpoint = if restart < MAX_BREAKPOINTS {
            cell.borrow().next_breakpoint(&q)
        } else {
            None
        };
        cell.borrow_mut().start_segment(Some(&q));
        let mut solution = match observer.as_deref_mut() {
            Some(observer) => {
                integrator.integrate(&mut sys, &mut events, t, x, opts.max_duration, observer)
            }
            None => integrator.integrate_unobserved(&mut sys, &mut events, t, x, opts.max_duration),
        };
        if let Ok(sol) = &mut solution {
            if restart == 0 {
                first_step_size = sol.h_first;
            }
            add_stats(&mut sol.stats, &spent);
            if let Some(hit) = sol.event
                && events.breakpoint.is_some()
                && hit.index == events.break_index()
            {
                spent = sol.stats;
                (t, x) = (hit.t, hit.x);
                let mut o = opts.integrator;
                o.h_initial = Some(sol.h_next);
                integrator = Integrator::new(o)?;
                continue;
            }
        }
        cell.borrow_mut().start_segment(None);
        return finish(model, solution, opts, q0, first_step_size);
    }
    unreachable!("the last pass has no breakpoint")
}

fn add_stats(total: &mut crate::integrator::Stats, earlier: &crate::integrator::Stats) {
    total.accepted += earlier.accepted;
    total.rejected += earlier.rejected;
    total.rhs_evals += earlier.rhs_evals;
    total.event_evals += earlier.event_evals;
}

/// `&mut A` as an [`Actuation`].
struct ActuationRef<'a, A>(&'a mut A);

impl<A: Actuation<N>, const N: usize> Actuation<N> for ActuationRef<'_, A> {
    type Error = A::Error;
    fn generalized_force(
        &mut self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        dynamics: &DynamicsAt<N>,
    ) -> Result<SVector<f64, N>, Self::Error> {
        self.0.generalized_force(q, dq, dynamics)
    }
    fn closed_loop_acceleration(
        &mut self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        mass_matrix: &SMatrix<f64, N, N>,
        bias: &SVector<f64, N>,
    ) -> Option<Result<SVector<f64, N>, Self::Error>> {
        self.0.closed_loop_acceleration(q, dq, mass_matrix, bias)
    }
    fn uses_unactuated_row(&self) -> bool {
        self.0.uses_unactuated_row()
    }
    fn closed_loop_acceleration_from_row(
        &mut self,
        q: &SVector<f64, N>,
        dq: &SVector<f64, N>,
        terms: &RowAndHip<N>,
    ) -> Option<Result<SVector<f64, N>, Self::Error>> {
        self.0.closed_loop_acceleration_from_row(q, dq, terms)
    }
    fn next_breakpoint(&self, q: &SVector<f64, N>) -> Option<f64> {
        self.0.next_breakpoint(q)
    }
    fn breakpoint_phase(&self, q: &SVector<f64, N>) -> f64 {
        self.0.breakpoint_phase(q)
    }
    fn breakpoint_phase_at(&self, q: &SVector<f64, N>, hip: &Vector2<f64>) -> f64 {
        self.0.breakpoint_phase_at(q, hip)
    }
    fn start_segment(&mut self, q: Option<&SVector<f64, N>>) {
        self.0.start_segment(q)
    }
}

fn finish<M: Model<N, NE>, const N: usize, const NE: usize, const D: usize>(
    model: &M,
    solution: Result<crate::integrator::Solution<D>, IntegrationError<String>>,
    opts: &StepOptions,
    q0: &SVector<f64, N>,
    first_step_size: f64,
) -> Result<Step<N, NE>, StepFailure> {
    let sol = solution.map_err(|e| match e {
        IntegrationError::Rhs { t, source } => StepFailure::Actuation { t, reason: source },
        IntegrationError::NonFinite { t } => StepFailure::NonFinite { t },
        IntegrationError::StepUnderflow { t, .. } => StepFailure::StepSizeUnderflow { t },
        other => StepFailure::Integration(other.to_string()),
    })?;
    let Some(hit) = sol.event else {
        return Err(StepFailure::TooLong {
            max_duration: opts.max_duration,
        });
    };
    let t = hit.t;
    match hit.index {
        TOUCHDOWN => {}
        HIP_LOW => return Err(StepFailure::HipTooLow { t }),
        BACKWARDS => return Err(StepFailure::FellBackwards { t }),
        LIFT_OFF => return Err(StepFailure::StanceLiftOff { t }),
        _ => return Err(StepFailure::StanceSlip { t }),
    }
    let (q_minus, dq_minus) = split::<N, D>(&hit.x);
    let stance = model.stance_base(&q_minus);
    let swing = model.swing_foot_bottom(&q_minus);
    let length = swing.x - stance.x;
    if length <= 0.0 {
        return Err(StepFailure::TouchdownBehind { t, length });
    }
    let imp = impact(model, &q_minus, &dq_minus)?;
    if opts.check_impact {
        imp.validity(opts.friction)?;
    }
    let contact_travel = stance.x - model.stance_base(q0).x;
    Ok(Step {
        duration: t,
        q_minus,
        dq_minus,
        impact: imp,
        length,
        contact_travel,
        advance: contact_travel + length,
        rhs_evals: sol.stats.rhs_evals,
        stats: sol.stats,
        first_step_size,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use biped_model::{Human6, Subject};
    use std::cell::RefCell;

    /// The contact values at a step's end from the integrator's rate equal those computed from
    /// the state alone (bit for bit: the rate is the same closed-loop evaluation).
    #[test]
    fn contact_values_from_the_rate_equal_those_from_the_state() {
        let model = Human6::for_subject(Subject::Average);
        let actuation = RefCell::new(Passive);
        let mut events = StepEvents {
            flow: Flow::new(&model, &actuation),
            opts: StepOptions::default(),
            breakpoint: None,
        };
        for k in 0..20 {
            let a = k as f64 * 0.37;
            let q = SVector::<f64, 6>::from_fn(|i, _| 0.3 * (a + i as f64).sin());
            let dq = SVector::<f64, 6>::from_fn(|i, _| (2.0 * a + i as f64).cos());
            let x = join::<6, 12>(&q, &dq);
            let qdd = events.flow.acceleration(&q, &dq).unwrap();
            let rate = join::<6, 12>(&dq, &qdd);
            let (mut plain, mut with_rate) = ([0.0; 6], [0.0; 6]);
            EventSet::<12>::values(&mut events, 0.0, &x, &mut plain);
            events.values_with_rate(0.0, &x, &rate, &mut with_rate);
            assert_eq!(plain, with_rate);
            assert!(plain.iter().all(|v| v.is_finite()));
        }
    }
}
