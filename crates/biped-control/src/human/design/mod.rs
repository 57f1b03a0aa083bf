//! Design of the periodic gait of each subject (docs/variability.md "Periodic gaits", §7), and
//! its confirmation on the full-order model, written as a gait file ([`GaitFixture`]).
//!
//! **Optimiser.** The decision variables are the free Bézier coefficients α₂…α₅ of the five
//! outputs and θ⁻ (21 numbers); α₀, α₁ follow from hybrid invariance ([`crate::hzd::zero_dynamics::complete`]).
//! Every candidate is evaluated exactly and cheaply on the two-dimensional zero dynamics
//! ([`crate::hzd::zero_dynamics::analyse`]: ~1 ms), which gives existence, speed, period, stability, torques
//! and contact forces at once. The objective is a sum of squares — fit to the human reference,
//! speed and stride-period targets, torque², and smooth penalties for the constraints — so
//! Levenberg–Marquardt (Moré 1978) with a forward-difference Jacobian is the natural choice:
//! it exploits the least-squares structure (Gauss–Newton steps near the optimum, gradient
//! steps far away), needs no Hessian, and converges in tens of iterations where a blind search
//! would need thousands of evaluations. Constraints enter as penalty residuals that vanish
//! when satisfied; the final gait is checked against the hard constraints.

use crate::human::design_settings::DesignSettings;
use crate::human::fixture::GaitFixture;
use crate::human::gait::{COEFFS, HumanShape};
use crate::human::reference::{ReferenceSet, SpeedClass};
use crate::human::targets::SubjectTargets;
use crate::hzd::bezier::{Bezier, bernstein_basis};
use crate::hzd::controller::{Actuators, Controller, Feedback};
use crate::hzd::motion::MeanMotion;
use crate::hzd::phase::PhaseVariable;
use crate::hzd::zero_dynamics::{
    GaitError, GaitSample, GaitShape, ZERO_DYNAMICS_STEPS, ZeroDynamicsGait, analyse,
    solve_touchdown, surface_point, zero_dynamics,
};
use biped_hybrid::periodic::{PeriodicOptions, find_periodic_orbit};
use biped_model::{Human6, Model, Subject};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

pub mod heel_toe;
pub mod lm;
pub mod two_domain;

/// Decision variables: α₂…α₅ for five outputs and z⁺ = ṡ⁺² (the periodicity of z⁺ is a
/// residual, so every candidate can be evaluated even off the periodic orbit). θ⁻ is not free:
/// it is the hip progression at which the swing foot touches the ground with the actuated
/// joints at α₅ ([`crate::hzd::zero_dynamics::solve_touchdown`]), so the step ends at s = 1 exactly.
pub const VARIABLES: usize = 4 * 5 + 1;
/// Relative periodicity error of z⁺ that counts as one unit.
const PERIODICITY_TOLERANCE: f64 = 1e-4;
// Penalty scales: how much violation of each constraint counts as one unit of residual.
/// Smallest ṡ² along the step, as a fraction of z⁺, before the step counts as stalling.
const Z_MARGIN: f64 = 0.05;
/// ṡ² shortfall (fraction of z⁺) per unit.
const Z_SCALE: f64 = 0.01;
/// Swing-foot clearance shortfall per unit [m].
const CLEARANCE_SCALE: f64 = 0.002;
/// Normal-force shortfall per unit, as a fraction of body weight.
const NORMAL_SCALE: f64 = 0.02;
/// Excess friction ratio per unit.
const RATIO_SCALE: f64 = 0.01;
/// Friction ratio standing for "no contact force" (fails any friction limit).
const NO_CONTACT_RATIO: f64 = 10.0;
/// Downward lift-off velocity of the old stance foot per unit [m/s].
const LIFTOFF_SCALE: f64 = 0.01;
/// Push-off work shortfall per unit \[J/kg\].
const PUSH_OFF_SCALE: f64 = 0.005;
/// The push-off is the stance ankle's positive work from this phase to the step's end.
pub const PUSH_OFF_FROM: f64 = 0.8;

/// The stance ankle's positive work over s ≥ [`PUSH_OFF_FROM`] of a zero-dynamics step \[J\].
pub fn push_off_work(samples: &[GaitSample<6, 5>]) -> f64 {
    ankle_positive_work(samples, PUSH_OFF_FROM)
}

/// The stance ankle's positive work over s ≥ `from` of a zero-dynamics step \[J\] (trapezoids
/// of its positive power over the step's grid samples; output 3 is the stance ankle,
/// coordinate q5).
pub fn ankle_positive_work(samples: &[GaitSample<6, 5>], from: f64) -> f64 {
    let power = |g: &GaitSample<6, 5>| (g.u[3] * g.dq[4]).max(0.0);
    samples
        .windows(2)
        .filter(|w| w[0].s >= from)
        .map(|w| 0.5 * (power(&w[0]) + power(&w[1])) * (w[1].t - w[0].t))
        .sum()
}

/// Energy-margin excess per unit.
const MARGIN_SCALE: f64 = 0.01;
/// Restricted eigenvalue excess per unit.
const EIGENVALUE_SCALE: f64 = 0.01;

/// Why a design failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// The initial guess has no periodic orbit.
    #[error("initial guess has no gait: {0}")]
    InfeasibleStart(GaitError),
    /// The optimum violates a hard constraint.
    #[error("designed gait violates `{constraint}`: {value}")]
    Violated {
        /// Which constraint.
        constraint: &'static str,
        /// Its value.
        value: f64,
    },
}

/// The result of a design.
#[derive(Clone, Debug)]
pub struct DesignedGait {
    /// The gait on its zero dynamics.
    pub gait: ZeroDynamicsGait<6, 5, COEFFS>,
    /// RMS error of the hip and knee angles against the reference \[rad\].
    pub fit_rms: f64,
    /// Final sum of squares.
    pub cost: f64,
    /// LM iterations.
    pub iterations: usize,
    /// Speed \[m/s\].
    pub speed: f64,
    /// Step length \[m\].
    pub step_length: f64,
}

/// Gait-cycle targets in model coordinates at phase p of the first step: stance thigh (q1),
/// swing thigh absolute (q1 + q2), stance knee q3, swing knee q4, ankles q5, q6.
pub(crate) fn targets(reference: &ReferenceSet, class: SpeedClass, p: f64) -> [f64; 6] {
    let t = reference.step_targets(class, p);
    [
        t.stance_hip,
        t.swing_hip,
        t.stance_knee,
        t.swing_knee,
        t.stance_ankle,
        t.swing_ankle,
    ]
}

/// Initial shape: outputs fitted to the reference by linear least squares assuming s = p, θ⁻
/// from the fitted pre-impact configuration.
pub fn initial_shape<M: Model<6, 8>>(
    model: &M,
    reference: &ReferenceSet,
    class: SpeedClass,
) -> HumanShape {
    let m = 41;
    let mut basis = DMatrix::<f64>::zeros(m, COEFFS);
    let mut data = DMatrix::<f64>::zeros(m, 5);
    for i in 0..m {
        let p = i as f64 / (m - 1) as f64;
        let b = bernstein_basis::<COEFFS>(p);
        for (k, bk) in b.iter().enumerate() {
            basis[(i, k)] = *bk;
        }
        let t = targets(reference, class, p);
        // Outputs q2…q6: hip = swing thigh − stance thigh, knees, ankles.
        let y = [t[1] - t[0], t[2], t[3], t[4], t[5]];
        for (j, v) in y.iter().enumerate() {
            data[(i, j)] = *v;
        }
    }
    let coeffs = (basis.transpose() * &basis)
        .lu()
        .solve(&(basis.transpose() * data))
        .expect("Bernstein basis is well conditioned");
    let alpha = SMatrix::<f64, 5, COEFFS>::from_fn(|j, k| coeffs[(k, j)]);
    let motion = Bezier::from_matrix(&alpha);
    let t_end = targets(reference, class, 1.0);
    let q_minus = SVector::<f64, 6>::from_fn(|i, _| {
        if i == 0 {
            t_end[0]
        } else {
            alpha[(i - 1, COEFFS - 1)]
        }
    });
    let theta_minus = model.hip(&q_minus).x;
    GaitShape {
        motion,
        variable: PhaseVariable::HipProgression,
        theta_plus: 0.0,
        theta_minus,
    }
}

fn pack(shape: &HumanShape, z_plus: f64) -> DVector<f64> {
    let c = shape.motion.coefficients();
    let mut x = DVector::zeros(VARIABLES);
    for k in 2..COEFFS {
        for j in 0..5 {
            x[(k - 2) * 5 + j] = c[k][j];
        }
    }
    x[VARIABLES - 1] = z_plus;
    x
}

/// The shape of variables `x`, with θ⁻ at touchdown; `None` if no touchdown configuration.
fn unpack<M: Model<6, 8>>(model: &M, base: &HumanShape, x: &DVector<f64>) -> Option<HumanShape> {
    let mut shape = *base;
    let c = shape.motion.coefficients_mut();
    for k in 2..COEFFS {
        for j in 0..5 {
            c[k][j] = x[(k - 2) * 5 + j];
        }
    }
    let end = shape.motion.coefficients()[COEFFS - 1];
    let q_minus = solve_touchdown(model, &Actuators::human6(), &end, &guess_for(&shape))?;
    shape.theta_minus = shape.variable.theta(model, &q_minus);
    Some(shape)
}

/// The ground reaction (tangential, normal) \[N\] at the start of the step that follows a
/// touchdown `shift` late in phase: the step of `shape` is ended at s⁻ = 1 + `shift` on the mean
/// motion's constant-velocity extension, moving at ṡ⁻ = `ds_minus`, and the impact and
/// relabelling map gives the next step's start, where the mean-motion controller acts.
/// `q_minus` is the periodic pre-impact configuration (the Newton guess). `None` if that state
/// does not exist (no configuration, invalid impact, singular decoupling).
///
/// Why (docs/variability.md): with θ⁺ fixed, a late touchdown starts the next step at s⁺ > 0
/// with the body further over the new stance foot, and the normal force there falls steeply
/// with s⁺ (about −35 body weights per unit s⁺ on designs without this constraint), so the
/// variability's late touchdowns unloaded the stance foot.
pub fn late_touchdown_reaction<M: Model<6, 8>>(
    model: &M,
    shape: &HumanShape,
    q_minus: &SVector<f64, 6>,
    ds_minus: f64,
    shift: f64,
) -> Option<nalgebra::Vector2<f64>> {
    let actuators = Actuators::human6();
    let point = surface_point(model, &actuators, shape, 1.0 + shift, q_minus)?;
    let imp = biped_hybrid::impact(model, &point.q, &(point.dq_ds * ds_minus)).ok()?;
    let controller = Controller::new(
        model,
        MeanMotion::new(shape.motion),
        shape.phase(),
        actuators,
        Feedback::default(),
    );
    let state = controller.evaluate_at(&imp.q_plus, &imp.dq_plus).ok()?;
    Some(model.ground_reaction(&imp.q_plus, &imp.dq_plus, &state.qdd))
}

/// Penalty residual of a normal force `normal` below `fraction` of body `weight`.
fn normal_shortfall(fraction: f64, weight: f64, normal: f64) -> f64 {
    (fraction * weight - normal).max(0.0) / (NORMAL_SCALE * weight)
}

/// Penalty residual of friction use |tangential| / normal above the design margin (no contact
/// counts as [`NO_CONTACT_RATIO`]).
fn friction_excess(st: &DesignSettings, tangential: f64, normal: f64) -> f64 {
    let ratio = if normal > 0.0 {
        tangential.abs() / normal
    } else {
        NO_CONTACT_RATIO
    };
    (ratio - st.friction_margin * st.friction).max(0.0) / RATIO_SCALE
}

/// The design problem of one subject, on the round foot ([`Human6`]) or another six-link
/// model with the same coordinates (the heel-to-toe foot, [`biped_model::HeelToe`]).
pub struct Problem<'a, M: Model<6, 8> = Human6> {
    /// The model.
    pub model: &'a M,
    /// Targets.
    pub targets: SubjectTargets,
    /// Reference curves.
    pub reference: &'a ReferenceSet,
    /// Settings.
    pub settings: DesignSettings,
    actuators: Actuators<6, 5, 5>,
    base: HumanShape,
}

/// Newton guess for configurations of a shape: actuated joints at α₅, stance thigh vertical.
fn guess_for(shape: &HumanShape) -> SVector<f64, 6> {
    let end = shape.motion.coefficients()[COEFFS - 1];
    SVector::<f64, 6>::from_fn(|i, _| if i == 0 { 0.0 } else { end[i - 1] })
}

/// Residual value standing for "no gait here": infinite, so such trial steps are always
/// rejected.
const INFEASIBLE: f64 = f64::INFINITY;

impl<'a, M: Model<6, 8>> Problem<'a, M> {
    /// The problem for `model` with `targets`.
    pub fn new(
        model: &'a M,
        targets: SubjectTargets,
        reference: &'a ReferenceSet,
        settings: DesignSettings,
    ) -> Self {
        let base = initial_shape(model, reference, targets.speed_class);
        Problem {
            model,
            targets,
            reference,
            settings,
            actuators: Actuators::human6(),
            base,
        }
    }

    /// The gait of a shape on its zero dynamics.
    pub fn analyse(&self, shape: &HumanShape) -> Result<ZeroDynamicsGait<6, 5, COEFFS>, GaitError> {
        analyse(self.model, &self.actuators, shape, &guess_for(shape))
    }

    fn residual_len(&self) -> usize {
        let n = self.settings.samples;
        // periodicity, z > 0; fit: 4 hip/knee + 2 ankle per sample; speed; period; torque 5 per
        // sample; clearance, normal force, friction per sample; impact (3); stability (1);
        // late touchdown: normal force and friction (2); with a bound on it, the normal force's
        // excess per sample.
        let bound = if self.settings.max_normal_fraction.is_some() {
            n
        } else {
            0
        };
        let margin = usize::from(self.settings.max_energy_margin.is_some());
        let push_off = usize::from(self.settings.min_push_off_work.is_some());
        let pitch = if self.settings.foot_pitch_weight.is_some() {
            n
        } else {
            0
        };
        2 + n * 6 + 2 + n * 5 + n * 3 + 3 + 1 + 2 + bound + margin + push_off + pitch
    }

    /// The residual vector of design variables `x` (all zero-dynamics quantities evaluated from
    /// the candidate's own z⁺, periodic or not).
    pub fn residuals(&self, x: &DVector<f64>) -> DVector<f64> {
        let st = &self.settings;
        let mut r = DVector::<f64>::from_element(self.residual_len(), INFEASIBLE);
        let Some(shape) = unpack(self.model, &self.base, x) else {
            return r;
        };
        let z_plus = x[VARIABLES - 1];
        let guess = guess_for(&shape);
        let Ok(map) = zero_dynamics(self.model, &self.actuators, &shape, &guess) else {
            return r;
        };
        if !(z_plus > 0.0) {
            return r;
        }
        let step = map.step(self.model, &self.actuators, z_plus);
        let period = step.duration;
        let n = st.samples;
        let weight = self.model.total_mass() * self.model.gravity_field().norm();
        let pick =
            |i: usize| -> &GaitSample<6, 5> { &step.samples[i * ZERO_DYNAMICS_STEPS / (n - 1)] };
        let mut k = 0;
        let mut push = |r: &mut DVector<f64>, v: f64| {
            r[k] = v;
            k += 1;
        };
        push(
            &mut r,
            (map.poincare(z_plus) / z_plus - 1.0) / PERIODICITY_TOLERANCE,
        );
        push(
            &mut r,
            (Z_MARGIN * z_plus - step.z_min).max(0.0) / (Z_SCALE * z_plus),
        );
        for i in 0..n {
            let smp = pick(i);
            let tg = targets(self.reference, self.targets.speed_class, smp.t / period);
            let q = smp.q;
            let model_angles = [q[0], q[0] + q[1], q[2], q[3]];
            for j in 0..4 {
                push(&mut r, (model_angles[j] - tg[j]) / st.fit_scale);
            }
            push(&mut r, st.ankle_fit_weight * (q[4] - tg[4]) / st.fit_scale);
            push(&mut r, st.ankle_fit_weight * (q[5] - tg[5]) / st.fit_scale);
        }
        let speed = self.advance(&map.q_plus, &map.q_minus) / period;
        push(
            &mut r,
            (speed / self.targets.speed - 1.0) / st.speed_tolerance,
        );
        push(
            &mut r,
            (2.0 * period / self.targets.stride_period - 1.0) / st.period_tolerance,
        );
        let torque_w = 1.0 / (st.torque_scale * (n as f64).sqrt());
        for i in 0..n {
            let smp = pick(i);
            for j in 0..5 {
                push(&mut r, smp.u[j] * torque_w);
            }
        }
        for i in 0..n {
            let smp = pick(i);
            let clearance = if (0.15..=0.85).contains(&smp.s) {
                (st.clearance - smp.swing_height).max(0.0) / CLEARANCE_SCALE
            } else {
                match st.early_clearance_until {
                    // Rising at least linearly to the clearance from lift-off.
                    Some(until) if smp.s > 0.0 && smp.s < 0.15 => {
                        let needed = st.clearance * (smp.s / until).min(1.0);
                        (needed - smp.swing_height).max(0.0) / CLEARANCE_SCALE
                    }
                    _ => 0.0,
                }
            };
            push(&mut r, clearance);
            let f = smp.ground_reaction;
            push(
                &mut r,
                normal_shortfall(st.min_normal_fraction, weight, f.y),
            );
            push(&mut r, friction_excess(st, f.x, f.y));
        }
        let dq_minus = map.dq_minus_unit * step.z[ZERO_DYNAMICS_STEPS].max(0.0).sqrt();
        match biped_hybrid::impact(self.model, &map.q_minus, &dq_minus) {
            Ok(imp) => {
                let (ft, fnn) = (imp.impulse.x, imp.impulse.y);
                push(&mut r, (-fnn).max(0.0));
                push(&mut r, friction_excess(st, ft, fnn));
                push(
                    &mut r,
                    (-imp.old_stance_liftoff_velocity()).max(0.0) / LIFTOFF_SCALE,
                );
            }
            Err(_) => {
                for _ in 0..3 {
                    push(&mut r, INFEASIBLE);
                }
            }
        }
        push(
            &mut r,
            (map.eigenvalue() - st.max_eigenvalue).max(0.0) / EIGENVALUE_SCALE,
        );
        let (late_normal, late_friction) = {
            let ds_minus = step.z[ZERO_DYNAMICS_STEPS].max(0.0).sqrt();
            match late_touchdown_reaction(
                self.model,
                &map.shape,
                &map.q_minus,
                ds_minus,
                st.late_touchdown_shift,
            ) {
                Some(f) => (
                    normal_shortfall(st.late_touchdown_min_normal, weight, f.y),
                    friction_excess(st, f.x, f.y),
                ),
                None => (INFEASIBLE, INFEASIBLE),
            }
        };
        push(&mut r, late_normal);
        push(&mut r, late_friction);
        if let Some(max) = st.max_normal_fraction {
            for i in 0..n {
                let normal = pick(i).ground_reaction.y;
                push(
                    &mut r,
                    (normal - max * weight).max(0.0) / (NORMAL_SCALE * weight),
                );
            }
        }
        if let Some(max) = st.max_energy_margin {
            let margin = map.barrier().margin(z_plus, 0.0);
            push(&mut r, (margin - max).max(0.0) / MARGIN_SCALE);
        }
        if let Some(min) = st.min_push_off_work {
            let work = push_off_work(&step.samples) / self.model.total_mass();
            push(&mut r, (min - work).max(0.0) / PUSH_OFF_SCALE);
        }
        if let Some(weight) = st.foot_pitch_weight {
            for i in 0..n {
                let smp = pick(i);
                let tg = targets(self.reference, self.targets.speed_class, smp.t / period);
                let pitch = smp.q[0] + smp.q[2] + smp.q[4];
                push(
                    &mut r,
                    weight * (pitch - (tg[0] + tg[2] + tg[4])) / st.fit_scale,
                );
            }
        }
        r
    }

    /// Progression of the stance contact from one step's start to the next's.
    fn advance(&self, q_plus: &SVector<f64, 6>, q_minus: &SVector<f64, 6>) -> f64 {
        let m = self.model;
        m.stance_base(q_minus).x - m.stance_base(q_plus).x + m.swing_foot_bottom(q_minus).x
            - m.stance_base(q_minus).x
    }

    /// Minimise ½‖r‖² by Levenberg–Marquardt from the reference fit.
    pub fn solve(&self) -> Result<DesignedGait, DesignError> {
        self.solve_observed(&mut |_, _, _| {})
    }

    /// [`Self::solve`], reporting (iteration, cost, residuals) after every accepted step.
    pub fn solve_observed(
        &self,
        observe: &mut dyn FnMut(usize, f64, &DVector<f64>),
    ) -> Result<DesignedGait, DesignError> {
        let step_period = 0.5 * self.targets.stride_period;
        let x = pack(&self.base, (1.0 / step_period).powi(2));
        let start = unpack(self.model, &self.base, &x).ok_or(DesignError::InfeasibleStart(
            GaitError::Configuration { s: 1.0 },
        ))?;
        if let Err(e) = zero_dynamics(self.model, &self.actuators, &start, &guess_for(&start)) {
            return Err(DesignError::InfeasibleStart(e));
        }
        let fit = lm::minimise(
            &|x| self.residuals(x),
            x,
            self.settings.max_iterations,
            observe,
        );
        self.finish(&fit.x, fit.cost, fit.iterations)
    }

    fn finish(
        &self,
        x: &DVector<f64>,
        cost: f64,
        iterations: usize,
    ) -> Result<DesignedGait, DesignError> {
        let shape = unpack(self.model, &self.base, x).ok_or(DesignError::Violated {
            constraint: "touchdown",
            value: f64::NAN,
        })?;
        let gait = self.analyse(&shape).map_err(|_| DesignError::Violated {
            constraint: "existence",
            value: f64::NAN,
        })?;
        let mut sq = 0.0;
        let mut count = 0.0;
        for smp in &gait.samples {
            let tg = targets(
                self.reference,
                self.targets.speed_class,
                smp.t / gait.step_period,
            );
            let q = smp.q;
            for (m, t) in [q[0], q[0] + q[1], q[2], q[3]].iter().zip(tg) {
                sq += (m - t).powi(2);
                count += 1.0;
            }
        }
        let model = self.model;
        let step_length =
            model.swing_foot_bottom(&gait.q_minus).x - model.stance_base(&gait.q_minus).x;
        let advance =
            model.stance_base(&gait.q_minus).x - model.stance_base(&gait.q_plus).x + step_length;
        let speed = advance / gait.step_period;
        Ok(DesignedGait {
            fit_rms: (sq / count).sqrt(),
            cost,
            iterations,
            speed,
            step_length,
            gait,
        })
    }
}

/// The settings of the exploratory single-support gaits on the heel-to-toe foot
/// (docs/foot.md, "Gaits on the new foot"): the round foot's, with the ankle fitted at full
/// weight, the stance foot's pitch at twice a joint's weight, the speed and stride-period
/// tolerances loosened to 10 % (with an instantaneous double support and a physiological foot
/// the adults' speed and period are out of reach together: the progression of the adults'
/// double support, the trailing foot rolling over its toes, has no counterpart), the swing
/// toe's clearance required from lift-off on (reached by s = 0.1), and 400 iterations. Chosen by
/// hand in exploratory runs, not by a written objective (docs/foot.md, "What fixed these
/// settings"): the heel-to-toe gaits belong to no preset.
pub fn heel_toe_design_settings() -> DesignSettings {
    DesignSettings {
        ankle_fit_weight: 1.0,
        foot_pitch_weight: Some(2.0),
        early_clearance_until: Some(0.1),
        speed_tolerance: 0.1,
        period_tolerance: 0.1,
        max_iterations: 400,
        ..DesignSettings::default()
    }
}

/// Why a gait could not be designed and confirmed ([`design`], [`design_with`]).
#[derive(Debug, thiserror::Error)]
pub enum GaitDesignError {
    /// Design failed.
    #[error("design of the {subject} gait failed: {source}")]
    Design {
        /// Subject.
        subject: &'static str,
        /// Why.
        source: DesignError,
    },
    /// The full-order confirmation failed.
    #[error("full-order confirmation of the {subject} gait failed: {reason}")]
    Confirm {
        /// Subject.
        subject: &'static str,
        /// Why.
        reason: String,
    },
}

/// Integration tolerance of the full-order confirmation.
pub const CONFIRM_TOLERANCE: f64 = 1e-10;

/// Design the gait of `subject` and confirm it with the full-order Poincaré map.
pub fn design(subject: Subject) -> Result<GaitFixture, GaitDesignError> {
    design_with(subject, &DesignSettings::default())
}

/// [`design`] with other design settings (a sweep's point, docs/calibration.md).
pub fn design_with(
    subject: Subject,
    settings: &DesignSettings,
) -> Result<GaitFixture, GaitDesignError> {
    let name = subject.name();
    let model = Human6::for_subject(subject);
    let targets = SubjectTargets::for_subject(subject);
    let settings = *settings;
    let problem = Problem::new(&model, targets, settings.reference.set(), settings);
    let designed = problem.solve().map_err(|source| GaitDesignError::Design {
        subject: name,
        source,
    })?;
    let g = &designed.gait;
    let shape: GaitShape<6, 5, COEFFS> = g.shape;
    let mut fixture = GaitFixture {
        subject,
        params: *model.params(),
        target_speed: targets.speed,
        target_stride_period: targets.stride_period,
        alpha: (0..5)
            .map(|j| shape.motion.coefficients().iter().map(|c| c[j]).collect())
            .collect(),
        theta_plus: shape.theta_plus,
        theta_minus: shape.theta_minus,
        q_plus: g.q_plus.iter().copied().collect(),
        dq_plus: g.dq_plus.iter().copied().collect(),
        q_minus: g.q_minus.iter().copied().collect(),
        dq_minus: g.dq_minus.iter().copied().collect(),
        step_period: g.step_period,
        stride_period: 2.0 * g.step_period,
        speed: designed.speed,
        step_length: designed.step_length,
        restricted_eigenvalue: g.eigenvalue,
        eigenvalues: Vec::new(),
        fit_rms_deg: designed.fit_rms.to_degrees(),
        cost: designed.cost,
        iterations: designed.iterations,
        settings,
    };
    let mut controller = Controller::new(
        &model,
        MeanMotion::new(shape.motion),
        shape.phase(),
        Actuators::human6(),
        Feedback::default(),
    );
    let (q, dq) = (g.q_plus, g.dq_plus);
    let orbit =
        find_periodic_orbit::<_, _, 6, 8, 12>(&model, &mut controller, &q, &dq, &confirm_options())
            .map_err(|e| GaitDesignError::Confirm {
                subject: name,
                reason: e.to_string(),
            })?;
    fixture.eigenvalues = orbit.eigenvalues.clone();
    // The full-order fixed point refines the zero-dynamics one (they agree to the grid error).
    fixture.q_plus = orbit.q.iter().copied().collect();
    fixture.dq_plus = orbit.dq.iter().copied().collect();
    fixture.step_period = orbit.step_period();
    fixture.stride_period = 2.0 * orbit.step_period();
    fixture.speed = orbit.speed();
    fixture.step_length = orbit.step_length();
    fixture.q_minus = orbit.step.q_minus.iter().copied().collect();
    fixture.dq_minus = orbit.step.dq_minus.iter().copied().collect();
    Ok(fixture)
}

/// A gait designed on `model` (either foot) confirmed on the full-order model, as walks take
/// it: its fixed point, pre-impact state, period and speed from the full-order Poincaré map
/// (not a gait file: the heel-to-toe foot's gaits are designed where they are used,
/// docs/foot.md), and the fixed point's eigenvalues, largest first.
pub fn confirmed_gait(
    subject: Subject,
    model: biped_model::HumanModel,
    designed: &DesignedGait,
) -> Result<
    (
        crate::human::gait::Gait,
        Vec<biped_hybrid::periodic::Eigenvalue>,
    ),
    GaitDesignError,
> {
    use crate::human::gait::{Gait, GaitParts};
    let shape = designed.gait.shape;
    let orbit = {
        let mut controller = Controller::new(
            &model,
            MeanMotion::new(shape.motion),
            shape.phase(),
            Actuators::human6(),
            Feedback::default(),
        );
        find_periodic_orbit::<_, _, 6, 8, 12>(
            &model,
            &mut controller,
            &designed.gait.q_plus,
            &designed.gait.dq_plus,
            &confirm_options(),
        )
        .map_err(|e| GaitDesignError::Confirm {
            subject: subject.name(),
            reason: e.to_string(),
        })?
    };
    let gait = Gait::new(GaitParts {
        subject,
        shape,
        fixed_point: (orbit.q, orbit.dq),
        pre_impact: (orbit.step.q_minus, orbit.step.dq_minus),
        step_period: orbit.step_period(),
        speed: orbit.speed(),
        model,
    });
    Ok((gait, orbit.eigenvalues))
}

/// Options of the full-order fixed-point search for the human gaits.
pub fn confirm_options() -> PeriodicOptions {
    let mut o = PeriodicOptions::default();
    o.step.integrator.rtol = CONFIRM_TOLERANCE;
    o.step.integrator.atol = CONFIRM_TOLERANCE;
    // The residual is limited by the integration tolerance, not by Newton.
    o.tolerance = 1e-8;
    o
}
