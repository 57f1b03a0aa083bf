//! A periodic gait with a finite double support, as walks use it (docs/double-support.md): its
//! two controllers, its walking cycle, walks of it, and its cycle sampled on the full model
//! with each foot's ground reaction and the statistics gait files report.

use crate::human::gait::{HumanController, HumanShape};
use crate::hzd::controller::{Actuators, Controller, Feedback};
use crate::hzd::double_support::{
    DoubleSupportController, DoubleSupportGains, DoubleSupportMotion,
};
use crate::hzd::motion::MeanMotion;
use biped_hybrid::integrator::DenseStep;
use biped_hybrid::{ClosedLoop, TwoDomainCycle, Walker, WalkingStep, walking_step};
use biped_hybrid::{StepFailure, StepOptions, WalkingDomain, split};
use biped_model::{HumanModel, Model, Subject};
use nalgebra::{SVector, Vector2};

/// Coefficients of the double support's joint curves (quintic Bézier, as single support's:
/// the cubic fitted the hip and knee 0.3° worse).
pub const DS_COEFFS: usize = 6;
/// The double support's joint outputs: both knees (q3 leading, q4 trailing) and the trailing
/// ankle q6 (its push-off); the leading ankle and the trailing hip follow from the closed chain.
/// The trailing knee as an output fits the early swing's knee flexion (with the leading ankle
/// instead, the swing knee lagged the adult's by 20° after lift-off).
pub const DS_JOINTS: [usize; 3] = [2, 3, 5];
/// The double support's commanded motion.
pub type DsMotion = DoubleSupportMotion<3, DS_COEFFS>;

/// The double-support controller of a human gait.
pub type HumanDoubleSupportController<'m, M = HumanModel> =
    DoubleSupportController<'m, M, 3, DS_COEFFS>;

/// The two-domain walking cycle of a human gait under its designed controllers.
pub type HumanCycle<'m, M = HumanModel> =
    TwoDomainCycle<'m, M, HumanDoubleSupportController<'m, M>, HumanController<'m, M>, 6, 8>;

/// A periodic two-domain gait of the human model.
#[derive(Clone, Debug)]
pub struct TwoDomainGait<M = HumanModel> {
    /// Which subject.
    pub subject: Subject,
    /// The model.
    pub model: M,
    /// Single support's shape (θ⁺ at lift-off).
    pub single: HumanShape,
    /// Double support's commanded motion.
    pub double: DsMotion,
    /// Double support's gains.
    pub gains: DoubleSupportGains,
    /// The full model's fixed point just after heel strike.
    pub q_plus: SVector<f64, 6>,
    /// Its velocity.
    pub dq_plus: SVector<f64, 6>,
    /// Step period \[s\].
    pub step_period: f64,
    /// Double support's duration \[s\].
    pub double_support_duration: f64,
    /// The periodic gait's speed \[m/s\].
    pub speed: f64,
}

/// A walk of a two-domain gait.
#[derive(Clone, Debug, PartialEq)]
pub struct TwoDomainWalk {
    /// The completed steps.
    pub steps: Vec<WalkingStep<6, 8>>,
    /// How the walk ended early, if it did.
    pub failure: Option<StepFailure>,
}

/// One sample of a cycle on the full model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleSample {
    /// Time since heel strike \[s\].
    pub t: f64,
    /// The domain.
    pub domain: WalkingDomain,
    /// q.
    pub q: SVector<f64, 6>,
    /// q̇.
    pub dq: SVector<f64, 6>,
    /// Ground force on the stance (leading) foot (tangential, normal) \[N\].
    pub stance_force: Vector2<f64>,
    /// Ground force on the other (trailing) foot; zero in single support \[N\].
    pub other_force: Vector2<f64>,
}

/// What a two-domain gait file reports about its cycle (docs/double-support.md).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CycleStats {
    /// Each double support as a fraction of the stride.
    pub double_support_fraction: f64,
    /// Toe-off (the trailing foot's lift-off) in per cent of that leg's gait cycle.
    pub toe_off_percent: f64,
    /// Largest vertical force on one leg over the stride \[BW\].
    pub grf_peak_per_leg_bw: f64,
    /// Smallest vertical force on the stance leg between its two peaks \[BW\].
    pub grf_valley_per_leg_bw: f64,
    /// Largest total vertical force \[BW\].
    pub grf_peak_total_bw: f64,
    /// RMS of the hip and knee angles against the reference \[deg\].
    pub fit_rms_deg: f64,
    /// RMS of the ankle angles against the reference \[deg\].
    pub ankle_fit_rms_deg: f64,
}

impl<M: Model<6, 8>> TwoDomainGait<M> {
    /// The double-support controller.
    pub fn double_controller(&self) -> HumanDoubleSupportController<'_, M> {
        DoubleSupportController::new(&self.model, self.double, self.gains)
    }

    /// The single-support controller.
    pub fn single_controller(&self) -> HumanController<'_, M> {
        Controller::new(
            &self.model,
            MeanMotion::new(self.single.motion),
            self.single.phase(),
            Actuators::human6(),
            Feedback::default(),
        )
    }

    /// The walking cycle, with the back-stop at [`biped_hybrid::DEFAULT_MAX_PROGRESS`].
    pub fn cycle(&self, opts: StepOptions) -> HumanCycle<'_, M> {
        TwoDomainCycle::new(
            &self.model,
            self.double_controller(),
            self.single_controller(),
            opts,
            biped_hybrid::DEFAULT_MAX_PROGRESS,
        )
    }

    /// Walk `steps` steps from the fixed point; a failure ends the walk and is reported with
    /// the steps before it.
    pub fn walk(&self, steps: usize, opts: &StepOptions) -> TwoDomainWalk {
        self.walk_with(steps, opts, None).0
    }

    /// [`Self::walk`], each step sampled at `samples` equal times as [`Self::sample_cycle`]
    /// does: the trajectories with each foot's ground reaction.
    pub fn walk_recorded(
        &self,
        steps: usize,
        opts: &StepOptions,
        samples: usize,
    ) -> (TwoDomainWalk, Vec<Vec<CycleSample>>) {
        self.walk_with(steps, opts, Some(samples))
    }

    /// Steps on the one walker ([`Walker`]: each step starts where the last ended, in the
    /// domain its heel strike leads to, integrating with the last step's first step size);
    /// sampled when `samples` is given.
    fn walk_with(
        &self,
        steps: usize,
        opts: &StepOptions,
        samples: Option<usize>,
    ) -> (TwoDomainWalk, Vec<Vec<CycleSample>>) {
        let mut walker = Walker::<_, _, 6, 8, 12>::new(
            &self.model,
            self.cycle(*opts),
            self.q_plus,
            self.dq_plus,
            WalkingDomain::DoubleSupport,
            *opts,
        );
        let mut done = Vec::with_capacity(steps);
        let mut recorded = Vec::new();
        let mut failure = None;
        for _ in 0..steps {
            let result = match samples {
                Some(n) => {
                    let mut dense: Vec<(WalkingDomain, DenseStep<12>)> = Vec::new();
                    walker
                        .step_observed(&mut |label, d| dense.push((label, *d)))
                        .and_then(|step| {
                            let sampled = self.sample(&walker.cycle, &step, &dense, n)?;
                            recorded.push(sampled);
                            Ok(step)
                        })
                }
                None => walker.step(),
            };
            match result {
                Ok(step) => done.push(step),
                Err(f) => {
                    failure = Some(f);
                    break;
                }
            }
        }
        let walk = TwoDomainWalk {
            steps: done,
            failure,
        };
        (walk, recorded)
    }

    /// The cycle from the fixed point sampled at `samples` equal times over the step
    /// (heel strike included, the next one excluded), with both feet's forces.
    pub fn sample_cycle(
        &self,
        samples: usize,
        opts: &StepOptions,
    ) -> Result<(WalkingStep<6, 8>, Vec<CycleSample>), StepFailure> {
        let mut cycle = self.cycle(*opts);
        self.recorded_step(
            &mut cycle,
            WalkingDomain::DoubleSupport,
            &self.q_plus,
            &self.dq_plus,
            opts,
            samples,
        )
    }

    /// One cycle from (q, q̇) in `start`, sampled at `samples` equal times.
    fn recorded_step(
        &self,
        cycle: &mut HumanCycle<'_, M>,
        start: WalkingDomain,
        q0: &SVector<f64, 6>,
        dq0: &SVector<f64, 6>,
        opts: &StepOptions,
        samples: usize,
    ) -> Result<(WalkingStep<6, 8>, Vec<CycleSample>), StepFailure> {
        let mut dense: Vec<(WalkingDomain, DenseStep<12>)> = Vec::new();
        let mut observe = |label: WalkingDomain, d: &DenseStep<12>| dense.push((label, *d));
        let step = walking_step::<_, _, 6, 8, 12>(
            &self.model,
            cycle,
            start,
            q0,
            dq0,
            opts,
            Some(&mut observe),
        )?;
        let out = self.sample(cycle, &step, &dense, samples)?;
        Ok((step, out))
    }

    /// A completed cycle's dense output `dense` sampled at `samples` equal times, with both
    /// feet's forces under `cycle`'s closed loops.
    fn sample(
        &self,
        cycle: &HumanCycle<'_, M>,
        step: &WalkingStep<6, 8>,
        dense: &[(WalkingDomain, DenseStep<12>)],
        samples: usize,
    ) -> Result<Vec<CycleSample>, StepFailure> {
        let period = step.duration();
        let double = &cycle.double_support().closed_loop;
        let single = &cycle.single_support().closed_loop;
        let mut out = Vec::with_capacity(samples);
        let mut k = 0;
        for i in 0..samples {
            let t = period * i as f64 / samples as f64;
            while k + 1 < dense.len() && dense[k].1.t_end() < t {
                k += 1;
            }
            let (domain, d) = dense[k];
            let (q, dq) = split::<6, 12>(&d.eval(t.clamp(d.t_start(), d.t_end())));
            let actuation = |reason: String| StepFailure::Actuation { t, reason };
            let (stance_force, other_force) = match domain {
                WalkingDomain::DoubleSupport => {
                    let st = double
                        .evaluate::<6, 8, 5>(&q, &dq)
                        .map_err(|e| actuation(e.to_string()))?;
                    (st.total_force - st.trailing_force, st.trailing_force)
                }
                WalkingDomain::SingleSupport => {
                    let qdd = single
                        .acceleration(&q, &dq)
                        .map_err(|e| actuation(e.to_string()))?;
                    (self.model.ground_reaction(&q, &dq, &qdd), Vector2::zeros())
                }
            };
            out.push(CycleSample {
                t,
                domain,
                q,
                dq,
                stance_force,
                other_force,
            });
        }
        Ok(out)
    }
}
