//! Periodic gaits with a finite double support (docs/double-support.md, "Gait design").
//!
//! A step runs from heel strike to heel strike: double support (both feet rolling, the
//! [`DoubleSupportController`]'s outputs) until the trailing foot's normal force reaches zero,
//! then single support on its zero dynamics. Each candidate is evaluated in closed form, in
//! this order, with no fixed-point iteration:
//!
//! 1. the single support's last coefficient α₅ puts the swing foot on the ground: q⁻, θ⁻;
//! 2. the heel strike with both feet kept down maps the pre-impact direction (α₄, α₅) to the
//!    post-impact one; the double support's curves start there (α₀, α₁: hybrid invariance of
//!    the double support's outputs);
//! 3. the double support's path is kinematic: its three joint curves, the hip progression
//!    σ ↦ θ₀ + σ Δθ and the trailing foot's rolling fix q(σ); its speed profile is the line from
//!    the post-impact hip speed v⁺ to the lift-off speed v_LO (a design variable);
//! 4. single support starts on the lift-off state (its α₀, α₁), and its zero dynamics from
//!    ṡ = v_LO/(θ⁻ − θ_LO) give ṡ⁻, hence v⁺ = θ̇⁺ ṡ⁻: the orbit closes by construction.
//!
//! The residuals are those of the single-support design (fit, speed, stride period, torques,
//! contact and clearance limits) plus the double support's: its duration against the adult
//! fraction, the trailing foot's normal force reaching zero at lift-off and positive before,
//! both feet inside friction, the heel strike's trailing impulse non-negative, the lift-off
//! consistent (the released foot accelerates upwards), and each leg's vertical ground reaction
//! against Dorschky P01's curve.

//!
//! The problem ([`problem`]: its variables, its candidate's closed-form evaluation and its
//! residuals, solved by continuation) lives beside the kinematic path of the double support
//! ([`path`]); this module holds what the design yields and its confirmation on the full model
//! ([`design_two_domain`]).

mod path;
mod problem;

pub use problem::TwoDomainProblem;

use crate::human::design_settings::DesignSettings;
pub use crate::human::design_settings::DoubleSupportSettings;
use crate::human::gait::{COEFFS, HumanShape};
use crate::human::reference::ReferenceSet;
use crate::human::reference::SpeedClass;
use crate::human::targets::SubjectTargets;
use crate::human::two_domain::{CycleSample, CycleStats, DS_COEFFS, DS_JOINTS, DsMotion};
use crate::hzd::zero_dynamics::GaitError;
use biped_hybrid::WalkingStep;
use biped_model::{Human6, Model};
use nalgebra::{SVector, Vector2};

/// Decision variables: single support's α₂…α₅ (20), the double support's α₂ … (3 per
/// coefficient), its hip travel Δθ_DS and the lift-off hip speed v_LO.
pub const DS_VARIABLES: usize = 20 + 3 * (DS_COEFFS - 2) + 2;
/// Where the double support's hip travel and lift-off speed are among the variables.
const V_SPAN: usize = DS_VARIABLES - 2;
const V_SPEED: usize = DS_VARIABLES - 1;
/// Grid of the double support's path (σ = i/n).
pub const DS_GRID: usize = 40;

/// One sample of a two-domain step.
#[derive(Clone, Copy, Debug)]
pub struct TwoDomainSample {
    /// Time since heel strike \[s\].
    pub t: f64,
    /// In double support.
    pub double_support: bool,
    /// q.
    pub q: SVector<f64, 6>,
    /// q̇.
    pub dq: SVector<f64, 6>,
    /// Joint torques.
    pub u: SVector<f64, 5>,
    /// Ground force on the stance (leading) foot (tangential, normal) \[N\].
    pub stance_force: Vector2<f64>,
    /// Ground force on the other foot (zero in single support) \[N\].
    pub other_force: Vector2<f64>,
    /// Swing foot height (single support) \[m\].
    pub swing_height: f64,
}

/// A periodic two-domain gait.
#[derive(Clone, Debug)]
pub struct TwoDomainDesign {
    /// Single support's shape: θ⁺ is the lift-off's hip progression.
    pub single: HumanShape,
    /// Double support's motion.
    pub double: DsMotion,
    /// Post-heel-strike state (the cycle's start).
    pub q_plus: SVector<f64, 6>,
    /// Its velocity.
    pub dq_plus: SVector<f64, 6>,
    /// Lift-off state.
    pub q_lift_off: SVector<f64, 6>,
    /// Its velocity.
    pub dq_lift_off: SVector<f64, 6>,
    /// Pre-heel-strike state.
    pub q_minus: SVector<f64, 6>,
    /// Its velocity.
    pub dq_minus: SVector<f64, 6>,
    /// Double support's duration \[s\].
    pub double_support_duration: f64,
    /// Single support's duration \[s\].
    pub single_support_duration: f64,
    /// Speed \[m/s\].
    pub speed: f64,
    /// Heel strike's impulses on the leading and the trailing foot \[N·s\].
    pub impulses: (Vector2<f64>, Vector2<f64>),
    /// The released foot's vertical acceleration at lift-off under single support \[m/s²\].
    pub lift_off_acceleration: f64,
    /// The swing foot's smallest height above its approach line to touchdown \[m\].
    pub approach_margin: f64,
    /// Samples: the double support's grid, then single support's.
    pub samples: Vec<TwoDomainSample>,
}

impl TwoDomainDesign {
    /// Step period \[s\].
    pub fn step_period(&self) -> f64 {
        self.double_support_duration + self.single_support_duration
    }
    /// Each double support's fraction of the stride.
    pub fn double_support_fraction(&self) -> f64 {
        self.double_support_duration / (2.0 * self.step_period())
    }
}

/// Why a candidate has no two-domain gait.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TwoDomainError {
    /// Single support's zero dynamics.
    #[error("single support: {0}")]
    Gait(#[from] GaitError),
    /// A geometric or dynamic step failed.
    #[error("{0}")]
    Infeasible(&'static str),
}

/// Why a two-domain gait could not be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TwoDomainDesignError {
    /// The design found no gait.
    #[error("{subject}: two-domain design failed: {source}")]
    Design {
        /// Subject name.
        subject: &'static str,
        /// Why.
        source: TwoDomainError,
    },
    /// The full model has no periodic orbit near the design.
    #[error("{subject}: no full-model periodic orbit near the two-domain design: {reason}")]
    Confirm {
        /// Subject name.
        subject: &'static str,
        /// Why.
        reason: String,
    },
}

/// A two-domain gait designed and confirmed on the full model ([`design_two_domain_on`]).
#[derive(Clone, Debug)]
pub struct ConfirmedTwoDomain<M> {
    /// The gait at its full-order fixed point.
    pub gait: crate::human::two_domain::TwoDomainGait<M>,
    /// One step of it from the fixed point.
    pub step: WalkingStep<6, 8>,
    /// The fixed point's eigenvalues, largest first.
    pub eigenvalues: Vec<biped_hybrid::periodic::Eigenvalue>,
    /// Its cycle's statistics against the reference.
    pub stats: CycleStats,
    /// The design's final cost.
    pub cost: f64,
}

/// Design the two-domain gait of `subject` on `model` (the round foot's [`Human6`] or another
/// six-link model, such as the heel-to-toe foot) and confirm it on the full model: its fixed
/// point (Newton on the two-domain Poincaré map), its eigenvalues, and its cycle's ground
/// reaction and fit.
pub fn design_two_domain_on<M: Model<6, 8>>(
    subject: biped_model::Subject,
    model: M,
    settings: &DesignSettings,
    double: &DoubleSupportSettings,
) -> Result<ConfirmedTwoDomain<M>, TwoDomainDesignError> {
    use crate::human::two_domain::TwoDomainGait;
    use biped_hybrid::WalkingDomain;
    use biped_hybrid::periodic::fixed_point;
    use biped_hybrid::walking_step;
    let name = subject.name();
    let targets = SubjectTargets::for_subject(subject);
    let reference = settings.reference.set();
    let problem = TwoDomainProblem::new(&model, targets, reference, *settings, *double);
    let (designed, _, cost) =
        problem
            .solve(&mut |_, _| {})
            .map_err(|source| TwoDomainDesignError::Design {
                subject: name,
                source,
            })?;
    let mut gait = TwoDomainGait {
        subject,
        model: model.clone(),
        single: designed.single,
        double: designed.double,
        gains: double.gains,
        q_plus: designed.q_plus,
        dq_plus: designed.dq_plus,
        step_period: designed.step_period(),
        double_support_duration: designed.double_support_duration,
        speed: designed.speed,
    };
    let confirm = |reason: String| TwoDomainDesignError::Confirm {
        subject: name,
        reason,
    };
    let popts = super::confirm_options();
    let orbit = {
        let mut cycle = gait.cycle(popts.step);
        let mut map = |x: &SVector<f64, 12>| {
            let q = SVector::<f64, 6>::from_fn(|i, _| x[i]);
            let dq = SVector::<f64, 6>::from_fn(|i, _| x[6 + i]);
            let step = walking_step::<_, _, 6, 8, 12>(
                &model,
                &mut cycle,
                WalkingDomain::DoubleSupport,
                &q,
                &dq,
                &popts.step,
                None,
            )?;
            let (qn, dqn) = step.next_state();
            let next = SVector::<f64, 12>::from_fn(|i, _| if i < 6 { qn[i] } else { dqn[i - 6] });
            Ok((next, step))
        };
        let x0 = SVector::<f64, 12>::from_fn(|i, _| {
            if i < 6 {
                designed.q_plus[i]
            } else {
                designed.dq_plus[i - 6]
            }
        });
        fixed_point(
            &mut map,
            &x0,
            popts.tolerance,
            popts.max_iterations,
            popts.fd_step,
        )
        .map_err(|e| confirm(e.to_string()))?
    };
    let step = orbit.report;
    if step.next_domain() != WalkingDomain::DoubleSupport {
        return Err(confirm(
            "the heel strike does not keep both feet down".to_string(),
        ));
    }
    gait.q_plus = SVector::<f64, 6>::from_fn(|i, _| orbit.x[i]);
    gait.dq_plus = SVector::<f64, 6>::from_fn(|i, _| orbit.x[6 + i]);
    gait.step_period = step.duration();
    gait.double_support_duration = step.double_support_duration;
    gait.speed = step.speed();
    let (sampled, samples) = gait
        .sample_cycle(CYCLE_SAMPLES, &popts.step)
        .map_err(|e| confirm(e.to_string()))?;
    let stats = cycle_stats(&model, &sampled, &samples, reference, targets.speed_class);
    Ok(ConfirmedTwoDomain {
        gait,
        step,
        eigenvalues: orbit.eigenvalues,
        stats,
        cost,
    })
}

/// Design the two-domain gait of `subject` and confirm it on the full model: its fixed point
/// (Newton on the two-domain Poincaré map), its eigenvalues, and its cycle's ground reaction
/// and fit, written as a gait file.
pub fn design_two_domain(
    subject: biped_model::Subject,
    settings: &DesignSettings,
    double: &DoubleSupportSettings,
) -> Result<crate::human::fixture::two_domain::TwoDomainGaitFixture, TwoDomainDesignError> {
    use crate::human::fixture::two_domain::{
        DOMAINS, DoubleSupportFile, SingleSupportFile, TwoDomainGaitFixture,
    };
    let model = Human6::for_subject(subject);
    let ConfirmedTwoDomain {
        gait,
        step,
        eigenvalues,
        stats,
        cost,
    } = design_two_domain_on(subject, model.clone(), settings, double)?;
    let targets = SubjectTargets::for_subject(subject);
    let matrix = |get: &dyn Fn(usize, usize) -> f64, r: usize, c: usize| -> Vec<Vec<f64>> {
        (0..r)
            .map(|j| (0..c).map(|k| get(j, k)).collect())
            .collect()
    };
    let ss = gait.single.motion.coefficients();
    let dsc = gait.double.curves.coefficients();
    let list = |v: &SVector<f64, 6>| v.iter().copied().collect::<Vec<f64>>();
    Ok(TwoDomainGaitFixture {
        subject,
        params: *model.params(),
        target_speed: targets.speed,
        target_stride_period: targets.stride_period,
        domains: DOMAINS.iter().map(|d| d.to_string()).collect(),
        double_support: DoubleSupportFile {
            joints: DS_JOINTS.to_vec(),
            alpha: matrix(&|j, k| dsc[k][j], DS_JOINTS.len(), DS_COEFFS),
            theta_start: gait.double.theta_start,
            theta_end: gait.double.theta_end,
            speed: gait.double.speed,
            speed_gain: gait.gains.speed_gain,
            epsilon: gait.gains.epsilon,
        },
        single_support: SingleSupportFile {
            alpha: matrix(&|j, k| ss[k][j], 5, COEFFS),
            theta_plus: gait.single.theta_plus,
            theta_minus: gait.single.theta_minus,
        },
        q_plus: list(&gait.q_plus),
        dq_plus: list(&gait.dq_plus),
        q_minus: list(&step.q_minus),
        dq_minus: list(&step.dq_minus),
        step_period: step.duration(),
        stride_period: 2.0 * step.duration(),
        double_support_duration: step.double_support_duration,
        speed: step.speed(),
        stats,
        restricted_eigenvalue: eigenvalues.first().map_or(f64::NAN, |e| e.modulus()),
        eigenvalues,
        cost,
        iterations: 0,
        settings: *settings,
        double_support_settings: *double,
    })
}

/// Samples of the confirmed cycle for its statistics (equal times over a step).
pub const CYCLE_SAMPLES: usize = 200;

/// The design settings of the two-domain gaits: the single-support design's, with the ankle's
/// fit weighted 0.5 (double support is where the trailing ankle's push-off is made: at 0.2 its
/// fit was 18° RMS, at 0.5 it is 6–7°, at 1.0 3.6° with the hip and knee 1.3° worse) and 300
/// iterations (the continuation's stages share them).
pub fn two_domain_design_settings() -> DesignSettings {
    DesignSettings {
        ankle_fit_weight: 0.5,
        max_iterations: 300,
        ..DesignSettings::default()
    }
}

/// The statistics of a sampled cycle (equal times over one step, [`TwoDomainGait::sample_cycle`])
/// against the reference curves `reference` of class `class`.
pub fn cycle_stats<M: Model<6, 8>>(
    model: &M,
    step: &WalkingStep<6, 8>,
    samples: &[CycleSample],
    reference: &ReferenceSet,
    class: SpeedClass,
) -> CycleStats {
    let weight = model.total_mass() * model.gravity_field().norm();
    let period = step.duration();
    let stance: Vec<f64> = samples.iter().map(|s| s.stance_force.y / weight).collect();
    let other: Vec<f64> = samples.iter().map(|s| s.other_force.y / weight).collect();
    let total = stance
        .iter()
        .zip(&other)
        .map(|(a, b)| a + b)
        .fold(f64::NEG_INFINITY, f64::max);
    // One leg over the stride: stance in this step, trailing in the next one's double support.
    let leg_peak = stance
        .iter()
        .chain(&other)
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let half = samples.len() / 2;
    let argmax = |range: std::ops::Range<usize>| {
        range
            .clone()
            .max_by(|&a, &b| stance[a].total_cmp(&stance[b]))
            .unwrap_or(range.start)
    };
    let (first, second) = (argmax(0..half), argmax(half..samples.len()));
    let valley = stance[first..=second]
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let (mut fit, mut ankle) = (0.0, 0.0);
    for s in samples {
        let t = crate::human::design::targets(reference, class, s.t / period);
        let q = s.q;
        let angles = [q[0], q[0] + q[1], q[2], q[3]];
        fit += (0..4).map(|j| (angles[j] - t[j]).powi(2)).sum::<f64>();
        ankle += (q[4] - t[4]).powi(2) + (q[5] - t[5]).powi(2);
    }
    let n = samples.len() as f64;
    CycleStats {
        double_support_fraction: step.double_support_duration / (2.0 * period),
        toe_off_percent: 50.0 + 50.0 * step.double_support_duration / period,
        grf_peak_per_leg_bw: leg_peak,
        grf_valley_per_leg_bw: valley,
        grf_peak_total_bw: total,
        fit_rms_deg: (fit / (4.0 * n)).sqrt().to_degrees(),
        ankle_fit_rms_deg: (ankle / (2.0 * n)).sqrt().to_degrees(),
    }
}
