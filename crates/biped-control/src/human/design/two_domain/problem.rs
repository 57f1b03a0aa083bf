//! The two-domain design problem of one subject: its candidate's closed-form evaluation, its
//! residuals and their solution by continuation in the double support's length.

use super::path::*;
use super::*;
use crate::human::design::lm;
use crate::human::design_settings::DesignSettings;
use crate::human::design_settings::DoubleSupportSettings;
use crate::human::gait::{COEFFS, HumanShape};
use crate::human::reference::{DORSCHKY_P01_CSV, MeanSdTable, ReferenceSet};
use crate::human::targets::SubjectTargets;
use crate::human::two_domain::{DS_COEFFS, DS_JOINTS};
use crate::hzd::bezier::Bezier;
use crate::hzd::controller::Actuators;
use crate::hzd::double_support::{DoubleSupportController, DoubleSupportMotion};
use crate::hzd::linalg;
use crate::hzd::phase::PhaseVariable;
use crate::hzd::zero_dynamics::{
    GaitError, GaitShape, ZERO_DYNAMICS_STEPS, solve_touchdown, zero_dynamics_of_completed,
};
use biped_hybrid::impact::two_foot_impact;
use biped_model::{Human6, Model};
use nalgebra::{DVector, SMatrix, SVector, Vector2};

/// The start of a candidate's step ([`TwoDomainProblem::start_of`]).
struct Start {
    single: HumanShape,
    q_minus: SVector<f64, 6>,
    q_plus: SVector<f64, 6>,
    theta_hs: f64,
    theta_lo: f64,
    span_ss: f64,
    dq_minus_unit: SVector<f64, 6>,
    theta_dot_unit: f64,
    a0: SVector<f64, 3>,
    a1: SVector<f64, 3>,
}

/// The two-domain design problem of one subject, on the round foot ([`Human6`]) or another
/// six-link model with the same coordinates (the heel-to-toe foot).
pub struct TwoDomainProblem<'a, M: Model<6, 8> = Human6> {
    /// The model.
    pub model: &'a M,
    /// Targets.
    pub targets: SubjectTargets,
    /// Reference curves.
    pub reference: &'a ReferenceSet,
    /// Single support's settings (weights and limits shared with the one-domain design).
    pub settings: DesignSettings,
    /// Double support's settings.
    pub double: DoubleSupportSettings,
    actuators: Actuators<6, 5, 5>,
    base: HumanShape,
    grf_reference: Vec<f64>,
}

/// Impulse violation per unit \[N·s\].
const IMPULSE_SCALE: f64 = 0.01;
/// The heel strike's smallest leading normal impulse \[N·s\]: a definite impact.
const MIN_LEADING_IMPULSE: f64 = 0.05;

/// Stages of the continuation in the double support's length ([`TwoDomainProblem::solve`]).
const CONTINUATION_STAGES: usize = 6;

/// The initial guess's hip travel in double support \[m\].
const INITIAL_SPAN: f64 = 0.03;

/// Residual value standing for "no gait here".
const INFEASIBLE: f64 = f64::INFINITY;
/// Normal-force shortfall per unit, as a fraction of body weight.
const NORMAL_SCALE: f64 = 0.02;
/// Excess friction use per unit.
const RATIO_SCALE: f64 = 0.01;
/// Swing clearance shortfall per unit \[m\].
const CLEARANCE_SCALE: f64 = 0.002;
/// The approach's shortfall per unit \[m\]: tight, since a grazing touchdown moves with any
/// perturbation.
const APPROACH_SCALE: f64 = 0.0002;
/// The swing foot's approach to touchdown is checked from this phase of single support on.
const APPROACH_FROM: f64 = 0.85;
/// Single-support samples used by the residuals.
const SS_SAMPLES: usize = 17;
/// Double-support samples used by the residuals (σ = i/(n − 1)).
const DS_SAMPLES: usize = 21;

impl<'a, M: Model<6, 8>> TwoDomainProblem<'a, M> {
    /// The problem. Single support's initial curves are fitted to the reference over the part
    /// of the step after a double support of the target fraction.
    pub fn new(
        model: &'a M,
        targets: SubjectTargets,
        reference: &'a ReferenceSet,
        settings: DesignSettings,
        double: DoubleSupportSettings,
    ) -> Self {
        let class = targets.speed_class;
        let p_lo = 2.0 * double.fraction;
        let t = |p: f64| crate::human::design::targets(reference, class, p);
        let base_motion = fit_curve::<5, COEFFS>(p_lo, 1.0, &|p| {
            let g = t(p);
            SVector::<f64, 5>::new(g[1] - g[0], g[2], g[3], g[4], g[5])
        });
        let base = GaitShape {
            motion: base_motion,
            variable: PhaseVariable::HipProgression,
            theta_plus: 0.0,
            theta_minus: 0.0,
        };
        let table = MeanSdTable::parse(DORSCHKY_P01_CSV);
        TwoDomainProblem {
            model,
            targets,
            reference,
            settings,
            double,
            actuators: Actuators::human6(),
            base,
            grf_reference: table.column("grf_vertical_bw_mean"),
        }
    }

    /// P01's per-leg vertical force \[BW\] at `pct` of the gait cycle (linear, periodic).
    pub fn grf_reference(&self, pct: f64) -> f64 {
        let n = self.grf_reference.len() - 1; // 0 … 100 % in 1 % steps
        let x = pct.rem_euclid(100.0);
        let i = (x.floor() as usize).min(n - 1);
        let w = x - i as f64;
        self.grf_reference[i] * (1.0 - w) + self.grf_reference[i + 1] * w
    }

    /// The initial variables.
    pub fn initial(&self) -> DVector<f64> {
        let mut x = DVector::zeros(DS_VARIABLES);
        let c = self.base.motion.coefficients();
        for k in 2..COEFFS {
            for j in 0..5 {
                x[(k - 2) * 5 + j] = c[k][j];
            }
        }
        // A short double support along the post-impact direction (a straight line in the
        // joint outputs: feasible by continuity), which the fraction residual then lengthens.
        x[V_SPAN] = INITIAL_SPAN;
        x[V_SPEED] = self.targets.speed;
        if let Ok(start) = self.start_of(&x) {
            for k in 2..DS_COEFFS {
                let c = start.a0 + (start.a1 - start.a0) * k as f64;
                for j in 0..3 {
                    x[20 + (k - 2) * 3 + j] = c[j];
                }
            }
        }
        x
    }

    /// Steps 1 and 2 of the evaluation: single support's end, the heel strike and the double
    /// support's first two coefficients.
    fn start_of(&self, x: &DVector<f64>) -> Result<Start, TwoDomainError> {
        let model = self.model;
        let span_ds = x[V_SPAN];
        if !(span_ds > 0.005 && x[V_SPEED] > 0.05) {
            return Err(TwoDomainError::Infeasible("double support's span or speed"));
        }
        // 1. Single support's end.
        let mut single = self.base;
        {
            let c = single.motion.coefficients_mut();
            for k in 2..COEFFS {
                for j in 0..5 {
                    c[k][j] = x[(k - 2) * 5 + j];
                }
            }
        }
        let alpha = *single.motion.coefficients();
        let end = alpha[COEFFS - 1];
        let guess = SVector::<f64, 6>::from_fn(|i, _| if i == 0 { 0.0 } else { end[i - 1] });
        let q_minus = solve_touchdown(model, &self.actuators, &end, &guess)
            .ok_or(TwoDomainError::Infeasible("no touchdown configuration"))?;
        let theta_minus = model.hip(&q_minus).x;
        let q_plus = model.relabel_matrix() * q_minus;
        let theta_hs = model.hip(&q_plus).x;
        let theta_lo = theta_hs + span_ds;
        let span_ss = theta_minus - theta_lo;
        if !(span_ss > 0.05) {
            return Err(TwoDomainError::Infeasible("single support's span"));
        }
        single.theta_plus = theta_lo;
        single.theta_minus = theta_minus;
        // Pre-impact direction for ṡ = 1.
        let n = (COEFFS - 1) as f64;
        let dh1 = (alpha[COEFFS - 1] - alpha[COEFFS - 2]) * n;
        let grad = model.hip_jacobian(&q_minus);
        let a = SMatrix::<f64, 6, 6>::from_fn(|i, j| {
            if i < 5 {
                self.actuators.h0[(i, j)]
            } else {
                grad[(0, j)]
            }
        });
        let rhs = SVector::<f64, 6>::from_fn(|i, _| if i < 5 { dh1[i] } else { span_ss });
        let dq_minus_unit = linalg::solve_vector(&a, &rhs, 1e-12)
            .ok_or(TwoDomainError::Infeasible("pre-impact direction"))?;
        // 2. Heel strike, both feet kept down.
        let imp_unit = two_foot_impact(model, &q_minus, &dq_minus_unit)
            .map_err(|_| TwoDomainError::Infeasible("heel strike"))?;
        let theta_dot_unit = (model.hip_jacobian(&q_plus) * imp_unit.dq_plus).x;
        if !(theta_dot_unit > 0.0) {
            return Err(TwoDomainError::Infeasible(
                "hip moving back after heel strike",
            ));
        }
        let sigma_dot_unit = theta_dot_unit / span_ds;
        let a0 = SVector::<f64, 3>::from_fn(|i, _| q_plus[DS_JOINTS[i]]);
        let slope = SVector::<f64, 3>::from_fn(|i, _| imp_unit.dq_plus[DS_JOINTS[i]]);
        let k_ds = (DS_COEFFS - 1) as f64;
        Ok(Start {
            single,
            q_minus,
            q_plus,
            theta_hs,
            theta_lo,
            span_ss,
            dq_minus_unit,
            theta_dot_unit,
            a0,
            a1: a0 + slope / (k_ds * sigma_dot_unit),
        })
    }

    /// The gait of variables `x`.
    pub fn evaluate(&self, x: &DVector<f64>) -> Result<TwoDomainDesign, TwoDomainError> {
        let model = self.model;
        let span_ds = x[V_SPAN];
        let v_lo = x[V_SPEED];
        let Start {
            mut single,
            q_minus,
            q_plus,
            theta_hs,
            theta_lo,
            span_ss,
            dq_minus_unit,
            theta_dot_unit,
            a0,
            a1,
        } = self.start_of(x)?;
        let n = (COEFFS - 1) as f64;
        let mut coeffs = [a0; DS_COEFFS];
        coeffs[1] = a1;
        for k in 2..DS_COEFFS {
            coeffs[k] = SVector::<f64, 3>::from_fn(|j, _| x[20 + (k - 2) * 3 + j]);
        }
        let mut double = DoubleSupportMotion {
            curves: Bezier::from_coefficients(coeffs),
            joints: DS_JOINTS,
            theta_start: theta_hs,
            theta_end: theta_lo,
            speed: [0.0, v_lo],
        };
        // 3. The path.
        let rho0 = model.swing_rolling_constraint(&q_plus);
        let mut path = Vec::with_capacity(DS_GRID + 1);
        let mut g = q_plus;
        for i in 0..=DS_GRID {
            let sigma = i as f64 / DS_GRID as f64;
            let p = path_point(model, &double, &rho0, sigma, &g)
                .ok_or(TwoDomainError::Infeasible("double-support configuration"))?;
            g = p.q;
            path.push(p);
        }
        let lo = path[DS_GRID];
        let sigma_dot_lo = v_lo / span_ds;
        let q_lift_off = lo.q;
        let dq_lift_off = lo.dq * sigma_dot_lo;
        // 4. Single support from lift-off.
        let ds_lo = v_lo / span_ss;
        {
            let c = single.motion.coefficients_mut();
            c[0] = self.actuators.h0 * q_lift_off;
            c[1] = c[0] + self.actuators.h0 * dq_lift_off / (n * ds_lo);
        }
        let map = zero_dynamics_of_completed(model, &self.actuators, &single, &q_lift_off)?;
        let z_lo = ds_lo * ds_lo;
        let step = map.step(model, &self.actuators, z_lo);
        if !(step.z_min > 0.0) {
            return Err(TwoDomainError::Gait(GaitError::NoOrbit {
                z_star: z_lo,
                z_min: step.z_min,
            }));
        }
        let ds_minus = step.z[ZERO_DYNAMICS_STEPS].sqrt();
        let v_plus = theta_dot_unit * ds_minus;
        double.speed = [v_plus, v_lo];
        // The double support's duration: ∫ Δθ dσ / v(σ) for the linear v.
        // Time to reach σ at speed v(σ) on the linear profile: ∫ Δθ dσ / v(σ).
        let time_at = |sigma: f64, v: f64| {
            if (v_lo - v_plus).abs() > 1e-9 * v_plus {
                span_ds * (v / v_plus).ln() / (v_lo - v_plus)
            } else {
                sigma * span_ds / v_plus
            }
        };
        let t_ds = time_at(1.0, v_lo);
        // Samples: the double support's grid by the controller at its nominal states.
        let controller = DoubleSupportController::new(model, double, self.double.gains);
        let mut samples = Vec::with_capacity(DS_SAMPLES + SS_SAMPLES);
        for i in 0..DS_SAMPLES {
            let sigma = i as f64 / (DS_SAMPLES - 1) as f64;
            let p = &path[i * DS_GRID / (DS_SAMPLES - 1)];
            let (v, _) = double.commanded_speed(sigma);
            let dq = p.dq * (v / span_ds);
            let t = time_at(sigma, v);
            let state = controller
                .evaluate::<6, 8, 5>(&p.q, &dq)
                .map_err(|_| TwoDomainError::Infeasible("double-support controller"))?;
            samples.push(TwoDomainSample {
                t: if i == 0 { 0.0 } else { t },
                double_support: true,
                q: p.q,
                dq,
                u: state.u,
                stance_force: state.total_force - state.trailing_force,
                other_force: state.trailing_force,
                swing_height: 0.0,
            });
        }
        for j in 0..SS_SAMPLES {
            let smp = &step.samples[j * ZERO_DYNAMICS_STEPS / (SS_SAMPLES - 1)];
            samples.push(TwoDomainSample {
                t: t_ds + smp.t,
                double_support: false,
                q: smp.q,
                dq: smp.dq,
                u: smp.u,
                stance_force: smp.ground_reaction,
                other_force: Vector2::zeros(),
                swing_height: smp.swing_height,
            });
        }
        // The swing foot's approach: above the line from the clearance at s = 0.85 to zero at
        // s = 1, on every grid point of the zero dynamics (a grazing approach touches down
        // early between samples).
        let descent = (self.settings.clearance / (1.0 - APPROACH_FROM))
            .max(self.double.min_touchdown_descent);
        let approach = step
            .samples
            .iter()
            .filter(|g| (APPROACH_FROM..1.0).contains(&g.s))
            .map(|g| g.swing_height - descent * (1.0 - g.s))
            .fold(f64::INFINITY, f64::min);
        // Lift-off consistency: the released foot's vertical acceleration under single support.
        let qdd_lo = map.start_acceleration(z_lo);
        let (_, jr, jr_dot) = model.swing_rolling_kinematics(&q_lift_off, &dq_lift_off);
        let lift_off_acceleration = (jr * qdd_lo + jr_dot).y;
        let imp = two_foot_impact(model, &q_minus, &(dq_minus_unit * ds_minus))
            .map_err(|_| TwoDomainError::Infeasible("heel strike"))?;
        let period = t_ds + step.duration;
        let advance = model.swing_foot_bottom(&q_minus).x - model.stance_base(&q_plus).x;
        Ok(TwoDomainDesign {
            single,
            double,
            q_plus,
            dq_plus: imp.dq_plus,
            q_lift_off,
            dq_lift_off,
            q_minus,
            dq_minus: dq_minus_unit * ds_minus,
            double_support_duration: t_ds,
            single_support_duration: step.duration,
            speed: advance / period,
            impulses: (imp.leading_impulse, imp.trailing_impulse),
            lift_off_acceleration,
            approach_margin: approach,
            samples,
        })
    }

    /// Number of residuals.
    pub fn residual_len(&self) -> usize {
        let n = DS_SAMPLES + SS_SAMPLES;
        // fit 6, torque 5, contact 5 (normal, valley, friction, other normal, clearance), GRF 2,
        // peak 2 per sample; speed, period, fraction, lift-off force, lift-off acceleration,
        // impulses 3 (leading normal, trailing normal, trailing friction).
        n * (6 + 5 + 5 + 2 + 2) + 9
    }

    /// The residuals of variables `x`.
    pub fn residuals(&self, x: &DVector<f64>) -> DVector<f64> {
        self.residuals_towards(x, self.double.fraction, APPROACH_SCALE)
    }

    /// [`Self::residuals`] with the double support's fraction target `fraction` and the
    /// approach's scale `approach_scale` (the continuation of [`Self::solve`]).
    fn residuals_towards(
        &self,
        x: &DVector<f64>,
        fraction: f64,
        approach_scale: f64,
    ) -> DVector<f64> {
        let mut r = DVector::<f64>::from_element(self.residual_len(), INFEASIBLE);
        let Ok(gait) = self.evaluate(x) else {
            return r;
        };
        let st = &self.settings;
        let ds = &self.double;
        let weight = self.model.total_mass() * self.model.gravity_field().norm();
        let period = gait.step_period();
        let class = self.targets.speed_class;
        let friction = st.friction_margin * st.friction;
        let n = gait.samples.len() as f64;
        let torque_w = 1.0 / (st.torque_scale * n.sqrt());
        let mut k = 0;
        let mut push = |v: f64| {
            r[k] = v;
            k += 1;
        };
        for (i, smp) in gait.samples.iter().enumerate() {
            let p = smp.t / period;
            let tg = crate::human::design::targets(self.reference, class, p);
            let q = smp.q;
            let angles = [q[0], q[0] + q[1], q[2], q[3]];
            for j in 0..4 {
                push((angles[j] - tg[j]) / st.fit_scale);
            }
            push(st.ankle_fit_weight * (q[4] - tg[4]) / st.fit_scale);
            push(st.ankle_fit_weight * (q[5] - tg[5]) / st.fit_scale);
            for j in 0..5 {
                push(smp.u[j] * torque_w);
            }
            let (lead, other) = (smp.stance_force, smp.other_force);
            let min_lead = if smp.double_support {
                st.min_normal_fraction.max(ds.min_leading_force)
            } else {
                st.min_normal_fraction
            };
            push((min_lead * weight - lead.y).max(0.0) / (NORMAL_SCALE * weight));
            // Mid-stance: the valley between the two humps no lower than the adults'.
            let s_ss = (smp.t - gait.double_support_duration) / gait.single_support_duration;
            push(if !smp.double_support && (0.2..=0.8).contains(&s_ss) {
                (ds.min_valley * weight - lead.y).max(0.0) / (NORMAL_SCALE * weight)
            } else {
                0.0
            });
            let total = lead + other;
            let ratio = if total.y > 0.0 {
                total.x.abs() / total.y
            } else {
                10.0
            };
            push((ratio - friction).max(0.0) / RATIO_SCALE);
            // The trailing foot stays loaded until lift-off (its last sample is the lift-off).
            push(if smp.double_support && i + 1 < DS_SAMPLES {
                (-other.y).max(0.0) / (NORMAL_SCALE * weight)
            } else {
                0.0
            });
            let s = (smp.t - gait.double_support_duration) / gait.single_support_duration;
            push(if !smp.double_support && (0.15..=0.85).contains(&s) {
                (st.clearance - smp.swing_height).max(0.0) / CLEARANCE_SCALE
            } else {
                0.0
            });
            // Each leg's vertical force against P01: the stance leg at 50 p % of its cycle,
            // the trailing leg at 50 + 50 p %.
            push((lead.y / weight - self.grf_reference(50.0 * p)) / ds.grf_scale);
            push(if smp.double_support {
                (other.y / weight - self.grf_reference(50.0 + 50.0 * p)) / ds.grf_scale
            } else {
                0.0
            });
            let leg_peak = lead.y.max(other.y) / weight;
            push((leg_peak - ds.max_leg_force).max(0.0) / NORMAL_SCALE);
            push((total.y / weight - ds.max_total_force).max(0.0) / NORMAL_SCALE);
        }
        push((gait.speed / self.targets.speed - 1.0) / st.speed_tolerance);
        push((2.0 * period / self.targets.stride_period - 1.0) / st.period_tolerance);
        push((gait.double_support_fraction() - fraction) / ds.fraction_tolerance);
        let lift_off = gait.samples[DS_SAMPLES - 1].other_force.y;
        push(lift_off / (ds.lift_off_scale * weight));
        push((ds.min_lift_off_acceleration - gait.lift_off_acceleration).max(0.0) / 0.5);
        push((-gait.approach_margin).max(0.0) / approach_scale);
        let (lead_imp, trail_imp) = gait.impulses;
        // Both feet stay down at the heel strike (mode (a) of docs/double-support.md), with a
        // margin: each impulse inside its friction cone, the trailing one pressing.
        let cone = |p: Vector2<f64>| (p.x.abs() - friction * p.y.max(0.0)).max(0.0) / IMPULSE_SCALE;
        push(cone(lead_imp) + (MIN_LEADING_IMPULSE - lead_imp.y).max(0.0) / IMPULSE_SCALE);
        // The trailing foot may be pulled a little: half the runtime's tolerance, a margin.
        let pull = 0.5 * biped_hybrid::impact::trailing_pull_tolerance(self.model);
        push((-pull - trail_imp.y).max(0.0) / IMPULSE_SCALE);
        push(
            (trail_imp.x.abs() - friction * (trail_imp.y.max(0.0) + pull)).max(0.0) / IMPULSE_SCALE,
        );
        r
    }

    /// Minimise ½‖r‖² by Levenberg–Marquardt from the reference fit, reporting (iteration,
    /// cost) after every accepted step.
    pub fn solve(
        &self,
        observe: &mut dyn FnMut(usize, f64),
    ) -> Result<(TwoDomainDesign, DVector<f64>, f64), TwoDomainError> {
        let mut x = self.initial();
        self.evaluate(&x)?;
        // Continuation in the double support's length: from the short initial one to the
        // target in CONTINUATION_STAGES stages, each warm-started from the last, with the
        // approach to touchdown at the clearance's scale; then a last stage at the approach's
        // own, tight, scale.
        let start = self.evaluate(&x)?.double_support_fraction();
        let mut cost = f64::NAN;
        let mut done = 0;
        for stage in 1..=CONTINUATION_STAGES + 1 {
            let w = (stage as f64 / CONTINUATION_STAGES as f64).min(1.0);
            let fraction = start + (self.double.fraction - start) * w;
            let (iterations, approach) = if stage > CONTINUATION_STAGES {
                (self.settings.max_iterations, APPROACH_SCALE)
            } else if stage == CONTINUATION_STAGES {
                (self.settings.max_iterations, CLEARANCE_SCALE)
            } else {
                (
                    self.settings.max_iterations / CONTINUATION_STAGES,
                    CLEARANCE_SCALE,
                )
            };
            let fit = lm::minimise(
                &|x| self.residuals_towards(x, fraction, approach),
                x,
                iterations,
                &mut |i, c, _| observe(done + i, c),
            );
            done += fit.iterations;
            (x, cost) = (fit.x, fit.cost);
        }
        let gait = self.evaluate(&x)?;
        Ok((gait, x, cost))
    }
}
