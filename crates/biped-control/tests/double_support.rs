//! A finite double support (docs/hybrid.md and docs/control.md, "Double support"): the heel
//! strike that keeps both feet down, and the double-support controller, on the human model
//! at the shipped gaits' heel strikes.
//!
//! Oracles: the impact against an independent solve over the extended coordinates with all
//! four contact constraints, and against the classical impact when the trailing constraint is
//! dropped; the angular-momentum balance about the leading contact; the controller's q̈ and
//! forces against the model's own constrained dynamics under the controller's torques; its
//! outputs' rates by finite differences; and the work–energy identity along a flow.

use biped_control::human::fixture::GaitFixture;
use biped_control::hzd::bezier::Bezier;
use biped_control::hzd::double_support::{
    DoubleSupportController, DoubleSupportGains, DoubleSupportMotion,
};
use biped_hybrid::{ConstrainedLoop, TwoFootImpact, impact, two_foot_impact};
use biped_model::{Human6, Model, Subject};
use nalgebra::{DMatrix, DVector, SVector};

type Q = SVector<f64, 6>;

/// The shipped gait's pre-impact state and its model.
fn pre_impact(subject: Subject) -> (Human6, Q, Q) {
    let gait = GaitFixture::bundled(subject).unwrap().gait().unwrap();
    let model = gait.model().as_round().expect("a round-foot gait").clone();
    (model, gait.q_minus(), gait.dq_minus())
}

/// The impact over q_e = (q, x_b, y_b) with the constraint rows `rows` (leading, then
/// optionally trailing) by a dense solve of [D_e −Eᵀ; E 0]: (q̇_e⁺, impulses).
fn extended_impact(
    model: &Human6,
    q: &Q,
    dq: &Q,
    with_trailing: bool,
) -> (DVector<f64>, DVector<f64>) {
    let de = model.extended_mass_matrix(q);
    let e_lead = model.swing_contact_jacobian(q);
    // The base point (stance foot's centre) rolls: q̇_b = J_base q̇, i.e. [−J_base  I] q̇_e = 0.
    let jb = model.stance_base_jacobian(q);
    let k = if with_trailing { 4 } else { 2 };
    let mut e = DMatrix::<f64>::zeros(k, 8);
    for c in 0..8 {
        e[(0, c)] = e_lead[(0, c)];
        e[(1, c)] = e_lead[(1, c)];
    }
    if with_trailing {
        for c in 0..6 {
            e[(2, c)] = -jb[(0, c)];
            e[(3, c)] = -jb[(1, c)];
        }
        e[(2, 6)] = 1.0;
        e[(3, 7)] = 1.0;
    }
    let dqe = model.extended_velocity(q, dq);
    let mut a = DMatrix::<f64>::zeros(8 + k, 8 + k);
    let mut b = DVector::<f64>::zeros(8 + k);
    for r in 0..8 {
        for c in 0..8 {
            a[(r, c)] = de[(r, c)];
        }
        for c in 0..k {
            a[(r, 8 + c)] = -e[(c, r)];
            a[(8 + c, r)] = e[(c, r)];
        }
        b[r] = (de * dqe)[r];
    }
    let x = a.lu().solve(&b).unwrap();
    (x.rows(0, 8).into_owned(), x.rows(8, k).into_owned())
}

fn heel_strike(subject: Subject) -> (Human6, Q, Q, TwoFootImpact<6>) {
    let (model, q, dq) = pre_impact(subject);
    let imp = two_foot_impact(&model, &q, &dq).unwrap();
    (model, q, dq, imp)
}

#[test]
fn two_foot_impact_agrees_with_the_four_constraint_solve() {
    for subject in Subject::ALL {
        let (model, q, dq, imp) = heel_strike(subject);
        let (dqe, impulses) = extended_impact(&model, &q, &dq, true);
        let s = model.relabel_matrix();
        let dq_after = s * imp.dq_plus;
        for i in 0..6 {
            assert!((dq_after[i] - dqe[i]).abs() < 1e-10, "{subject:?} q̇[{i}]");
        }
        // The base point (trailing foot's centre) stays at rest: no slip, no lift.
        let base = model.stance_base_jacobian(&q) * dq_after;
        assert!((dqe[6] - base.x).abs() < 1e-10 && (dqe[7] - base.y).abs() < 1e-10);
        for i in 0..2 {
            assert!(
                (impulses[i] - imp.leading_impulse[i]).abs() < 1e-9 * (1.0 + impulses[i].abs()),
                "{subject:?} leading impulse[{i}]: {} vs {}",
                impulses[i],
                imp.leading_impulse[i]
            );
        }
        // The trailing rows' multipliers are the forces on the base point; the trailing foot's
        // impulse at its contact point has the same linear part.
        for i in 0..2 {
            assert!(
                (impulses[2 + i] - imp.trailing_impulse[i]).abs()
                    < 1e-9 * (1.0 + impulses[2 + i].abs()),
                "{subject:?} trailing impulse[{i}]: {} vs {}",
                impulses[2 + i],
                imp.trailing_impulse[i]
            );
        }
    }
}

#[test]
fn dropping_the_trailing_constraint_gives_the_classical_impact() {
    for subject in Subject::ALL {
        let (model, q, dq) = pre_impact(subject);
        let classical = impact(&model, &q, &dq).unwrap();
        let (dqe, impulses) = extended_impact(&model, &q, &dq, false);
        for i in 0..8 {
            assert!(
                (classical.dqe_plus[i] - dqe[i]).abs() < 1e-10,
                "{subject:?} q̇_e[{i}]"
            );
        }
        for i in 0..2 {
            assert!((classical.impulse[i] - impulses[i]).abs() < 1e-9 * (1.0 + impulses[i].abs()));
        }
    }
}

#[test]
fn two_foot_impact_keeps_both_feet_still_and_balances_angular_momentum() {
    for subject in Subject::ALL {
        let (model, q, dq, imp) = heel_strike(subject);
        // After relabelling, the trailing foot is the "swing" foot: its contact point at rest.
        let j = model.swing_rolling_jacobian(&imp.q_plus);
        assert!((j * imp.dq_plus).amax() < 1e-10);
        // Carnot: the loss is the kinetic energy of the velocity jump, and positive.
        let loss = model.kinetic_energy(&q, &dq) - model.kinetic_energy(&imp.q_plus, &imp.dq_plus);
        assert!(
            (loss - imp.energy_loss).abs() < 1e-9 * loss.abs().max(1.0),
            "{loss} vs {}",
            imp.energy_loss
        );
        assert!(imp.energy_loss > 0.0);
        // Angular momentum about the leading contact jumps by the trailing impulse's moment.
        let dqe_minus = model.extended_velocity(&q, &dq);
        let dqe_plus = model.extended_velocity(&q, &(model.relabel_matrix() * imp.dq_plus));
        let base = model.stance_base(&q);
        let lead = model.swing_contact_point(&q);
        let trail = base - nalgebra::Vector2::new(0.0, model.foot_radius());
        let before = model.extended_angular_momentum(&q, &base, &dqe_minus, &lead);
        let after = model.extended_angular_momentum(&q, &base, &dqe_plus, &lead);
        let r = trail - lead;
        let moment = r.x * imp.trailing_impulse.y - r.y * imp.trailing_impulse.x;
        assert!(
            (after - before - moment).abs() < 1e-8 * before.abs().max(1.0),
            "{subject:?}: ΔL = {} vs moment {moment}",
            after - before
        );
    }
}

/// A double-support motion that starts on the post-impact state (its outputs and their rates
/// zero there), bends the leading knee and holds the hip's speed.
fn motion_at(model: &Human6, q: &Q, dq: &Q) -> DoubleSupportMotion<3, 4> {
    let joints = [2, 4, 5];
    let (hip, jh, _) = model.hip_kinematics(q, dq);
    let theta_dot = (jh * dq).x;
    let length = 0.08;
    let sigma_dot = theta_dot / length;
    let a0 = SVector::<f64, 3>::from_fn(|i, _| q[joints[i]]);
    let slope = SVector::<f64, 3>::from_fn(|i, _| dq[joints[i]] / sigma_dot);
    let a1 = a0 + slope / 3.0;
    let a3 = a0 + slope + SVector::<f64, 3>::new(0.1, -0.05, -0.2);
    let a2 = (a1 + a3) / 2.0;
    DoubleSupportMotion {
        curves: Bezier::from_coefficients([a0, a1, a2, a3]),
        joints,
        theta_start: hip.x,
        theta_end: hip.x + length,
        speed: [theta_dot, 0.9 * theta_dot],
    }
}

#[test]
fn controller_forces_agree_with_the_constrained_dynamics_under_its_torques() {
    for subject in Subject::ALL {
        let (model, _, _, imp) = heel_strike(subject);
        let motion = motion_at(&model, &imp.q_plus, &imp.dq_plus);
        let ctrl = DoubleSupportController::new(&model, motion, DoubleSupportGains::default());
        // Off the commanded motion too: a perturbed velocity inside the constraint.
        let j = model.swing_rolling_jacobian(&imp.q_plus);
        let kick = SVector::<f64, 6>::new(0.1, -0.2, 0.3, 0.1, -0.1, 0.2);
        let jjt = j * j.transpose();
        let inside = kick - j.transpose() * jjt.try_inverse().unwrap() * (j * kick);
        for dq in [imp.dq_plus, imp.dq_plus + inside] {
            let q = imp.q_plus;
            let state = ctrl.evaluate::<6, 8, 5>(&q, &dq).unwrap();
            let gamma =
                SVector::<f64, 6>::from_fn(|i, _| if i == 0 { 0.0 } else { state.u[i - 1] });
            let oracle = model.double_support_dynamics(&q, &dq, &gamma).unwrap();
            let scale = state.qdd.amax().max(1.0);
            assert!(
                (oracle.qdd - state.qdd).amax() < 1e-9 * scale,
                "{subject:?} q̈"
            );
            let f = oracle.second_foot_force;
            assert!(
                (f - state.trailing_force).amax() < 1e-7 * f.amax().max(1.0),
                "{subject:?} λ"
            );
            // The rule: both feet use the same fraction of friction.
            let lead = state.total_force - state.trailing_force;
            let (rt, rl) = (
                state.trailing_force.x / state.trailing_force.y,
                lead.x / lead.y,
            );
            assert!((rt - rl).abs() < 1e-9, "{subject:?}: ratios {rt} vs {rl}");
        }
    }
}

/// x = (q, q̇, W): the flow under the controller, W the actuators' work.
fn rate(
    ctrl: &DoubleSupportController<'_, Human6, 3, 4>,
    x: &SVector<f64, 13>,
) -> SVector<f64, 13> {
    let q = Q::from_fn(|i, _| x[i]);
    let dq = Q::from_fn(|i, _| x[6 + i]);
    let state = ctrl.evaluate::<6, 8, 5>(&q, &dq).unwrap();
    let power: f64 = (0..5).map(|i| state.u[i] * dq[i + 1]).sum();
    SVector::<f64, 13>::from_fn(|i, _| match i {
        0..6 => dq[i],
        6..12 => state.qdd[i - 6],
        _ => power,
    })
}

#[test]
fn a_controlled_double_support_keeps_its_contact_and_the_work_energy_identity() {
    for subject in Subject::ALL {
        let (model, _, _, imp) = heel_strike(subject);
        let motion = motion_at(&model, &imp.q_plus, &imp.dq_plus);
        let ctrl = DoubleSupportController::new(&model, motion, DoubleSupportGains::default());
        let rho0 = model.swing_rolling_constraint(&imp.q_plus);
        let e0 = model.energy(&imp.q_plus, &imp.dq_plus);
        let mut x = SVector::<f64, 13>::from_fn(|i, _| match i {
            0..6 => imp.q_plus[i],
            6..12 => imp.dq_plus[i - 6],
            _ => 0.0,
        });
        let h = 2e-4;
        for _ in 0..500 {
            let k1 = rate(&ctrl, &x);
            let k2 = rate(&ctrl, &(x + k1 * (h / 2.0)));
            let k3 = rate(&ctrl, &(x + k2 * (h / 2.0)));
            let k4 = rate(&ctrl, &(x + k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        let q = Q::from_fn(|i, _| x[i]);
        let dq = Q::from_fn(|i, _| x[6 + i]);
        let drift = (model.swing_rolling_constraint(&q) - rho0).amax();
        assert!(
            drift < 1e-9,
            "{subject:?}: the trailing foot moved {drift} m"
        );
        assert!((model.swing_rolling_jacobian(&q) * dq).amax() < 1e-9);
        // Rolling contacts do no work: the energy changes by the actuators' work alone.
        let e = model.energy(&q, &dq);
        assert!(
            (e - e0 - x[12]).abs() < 1e-7 * e0.abs(),
            "{subject:?}: ΔE = {}, work {}",
            e - e0,
            x[12]
        );
    }
}

#[test]
fn the_outputs_obey_their_commanded_rates() {
    let (model, _, _, imp) = heel_strike(Subject::Average);
    let mut motion = motion_at(&model, &imp.q_plus, &imp.dq_plus);
    // Start off the commanded motion: a speed error and joint errors.
    motion.speed = [motion.speed[0] * 1.05, motion.speed[1]];
    motion.curves.coefficients_mut()[0] += SVector::<f64, 3>::new(0.01, -0.01, 0.02);
    // Inside the curves' span (at σ = 0 their second derivative jumps to the extension's).
    motion.theta_start -= 0.02;
    motion.theta_end -= 0.02;
    let gains = DoubleSupportGains::default();
    let ctrl = DoubleSupportController::new(&model, motion, gains);
    let (q, dq) = (imp.q_plus, imp.dq_plus);
    let state = ctrl.evaluate::<6, 8, 5>(&q, &dq).unwrap();
    let (y1, y2, dy2) = ctrl.outputs::<6, 8>(&q, &dq);
    // Central differences along the flow's own tangent (q̇, q̈).
    let h = 1e-6;
    let at = |t: f64| {
        ctrl.outputs::<6, 8>(
            &(q + dq * t + state.qdd * (t * t / 2.0)),
            &(dq + state.qdd * t),
        )
    };
    let (p, m) = (at(h), at(-h));
    let dy1 = (p.0 - m.0) / (2.0 * h);
    let ddy2 = (p.2 - m.2) / (2.0 * h);
    assert!(
        (dy1 + gains.speed_gain * y1).abs() < 1e-5,
        "ẏ₁ = {dy1}, −k_v y₁ = {}",
        -gains.speed_gain * y1
    );
    let eps = gains.epsilon;
    let v = -y2 / (eps * eps) - dy2 * (2.0 / eps);
    assert!(
        (ddy2 - v).amax() < 1e-4 * v.amax().max(1.0),
        "ÿ₂ = {ddy2:?}, v = {v:?}"
    );
    assert!(
        y1.abs() > 0.01 && y2.amax() > 0.005,
        "the test starts off the motion"
    );
    assert!((ConstrainedLoop::progress(&ctrl, &q) - 0.25).abs() < 1e-12);
}

/// The designed two-domain gait of `Average` (about 10 s, once for the tests that share it).
fn designed_two_domain_gait(
    subject: Subject,
) -> (
    Human6,
    biped_control::human::design::two_domain::TwoDomainDesign,
) {
    use biped_control::human::design::two_domain::{
        DoubleSupportSettings, TwoDomainDesign, TwoDomainProblem,
    };
    use biped_control::human::reference::ReferenceSet;
    use biped_control::human::targets::SubjectTargets;
    use std::sync::OnceLock;
    static AVERAGE: OnceLock<(Human6, TwoDomainDesign)> = OnceLock::new();
    assert_eq!(subject, Subject::Average, "the shared design is Average's");
    AVERAGE
        .get_or_init(|| {
            let model = Human6::for_subject(subject);
            let gait = {
                let problem = TwoDomainProblem::new(
                    &model,
                    SubjectTargets::for_subject(subject),
                    ReferenceSet::dorschky_p01(),
                    biped_control::human::design::two_domain::two_domain_design_settings(),
                    DoubleSupportSettings::default(),
                );
                problem.solve(&mut |_, _| {}).unwrap().0
            };
            (model, gait)
        })
        .clone()
}

#[test]
fn a_designed_two_domain_cycle_runs_as_designed() {
    use biped_control::hzd::controller::{Actuators, Controller, Feedback};
    use biped_control::hzd::motion::MeanMotion;
    use biped_hybrid::{StepOptions, WalkingDomain};
    use biped_hybrid::{TwoDomainCycle, walking_step};
    let subject = Subject::Average;
    let (model, gait) = designed_two_domain_gait(subject);
    let double = DoubleSupportController::new(&model, gait.double, DoubleSupportGains::default());
    let single = Controller::new(
        &model,
        MeanMotion::new(gait.single.motion),
        gait.single.phase(),
        Actuators::human6(),
        Feedback::default(),
    );
    let opts = StepOptions::default();
    let mut cycle = TwoDomainCycle::new(&model, double, single, opts, 2.0);
    let step = walking_step::<_, _, 6, 8, 12>(
        &model,
        &mut cycle,
        WalkingDomain::DoubleSupport,
        &gait.q_plus,
        &gait.dq_plus,
        &opts,
        None,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    // The simulated cycle is the designed one: the design computes the double support in
    // closed form from its kinematic path and single support on its zero dynamics (RK4 on a
    // grid of 200, errors of order 1e-5); the simulation integrates the two closed loops and
    // finds lift-off as the trailing force's zero.
    let (ql, dql) = step.lift_off.expect("a double support");
    assert!(
        (step.double_support_duration - gait.double_support_duration).abs() < 1e-4,
        "double support {} s, designed {} s",
        step.double_support_duration,
        gait.double_support_duration
    );
    assert!(
        (ql - gait.q_lift_off).amax() < 1e-4,
        "lift-off configuration"
    );
    assert!((dql - gait.dq_lift_off).amax() < 1e-3, "lift-off velocity");
    assert!(
        (step.duration() - gait.step_period()).abs() < 1e-4,
        "period {} s, designed {} s",
        step.duration(),
        gait.step_period()
    );
    let hs = (step.q_minus - gait.q_minus).amax();
    assert!(hs < 1e-3, "heel-strike configuration off by {hs}");
    // The heel strike keeps both feet down: the design's trailing pull is within the runtime's
    // tolerance (the design aims at half of it, a soft target).
    let tolerance = biped_hybrid::impact::trailing_pull_tolerance(&model);
    assert!(gait.impulses.1.y >= -tolerance, "{:?}", gait.impulses);
    assert!(
        gait.impulses.0.y > 0.0,
        "a definite heel strike: {:?}",
        gait.impulses
    );
    let keeps = true;
    assert_eq!(
        step.next_domain() == WalkingDomain::DoubleSupport,
        keeps,
        "trailing impulse {:?}",
        gait.impulses.1
    );
}

#[test]
fn the_designed_two_domain_gait_has_a_stable_periodic_orbit_on_the_full_model() {
    use biped_control::hzd::controller::{Actuators, Controller, Feedback};
    use biped_control::hzd::motion::MeanMotion;
    use biped_hybrid::WalkingDomain;
    use biped_hybrid::periodic::{PeriodicOptions, fixed_point};
    use biped_hybrid::{TwoDomainCycle, walking_step};
    let (model, gait) = designed_two_domain_gait(Subject::Average);
    let double = DoubleSupportController::new(&model, gait.double, DoubleSupportGains::default());
    let single = Controller::new(
        &model,
        MeanMotion::new(gait.single.motion),
        gait.single.phase(),
        Actuators::human6(),
        Feedback::default(),
    );
    let popts = PeriodicOptions::default();
    let mut cycle = TwoDomainCycle::new(&model, double, single, popts.step, 2.0);
    let mut map = |x: &SVector<f64, 12>| {
        let q = Q::from_fn(|i, _| x[i]);
        let dq = Q::from_fn(|i, _| x[6 + i]);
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
        Ok((
            SVector::<f64, 12>::from_fn(|i, _| if i < 6 { qn[i] } else { dqn[i - 6] }),
            step,
        ))
    };
    let x0 = SVector::<f64, 12>::from_fn(|i, _| {
        if i < 6 {
            gait.q_plus[i]
        } else {
            gait.dq_plus[i - 6]
        }
    });
    let orbit = fixed_point(
        &mut map,
        &x0,
        popts.tolerance,
        popts.max_iterations,
        popts.fd_step,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let step = orbit.report;
    assert_eq!(step.next_domain(), WalkingDomain::DoubleSupport);
    // The full model's orbit is the design's, to the design's grid accuracy.
    assert!(
        (step.duration() / gait.step_period() - 1.0).abs() < 0.01,
        "period {} s, designed {} s",
        step.duration(),
        gait.step_period()
    );
    assert!(
        (step.double_support_duration / gait.double_support_duration - 1.0).abs() < 0.01,
        "double support {} s, designed {} s",
        step.double_support_duration,
        gait.double_support_duration
    );
    let radius = orbit.eigenvalues[0].modulus();
    assert!(radius < 1.0, "eigenvalues {:?}", orbit.eigenvalues);
    // From the fixed point every step repeats the periodic one.
    let (mut q, mut dq) = (
        Q::from_fn(|i, _| orbit.x[i]),
        Q::from_fn(|i, _| orbit.x[6 + i]),
    );
    for k in 0..20 {
        let s = walking_step::<_, _, 6, 8, 12>(
            &model,
            &mut cycle,
            WalkingDomain::DoubleSupport,
            &q,
            &dq,
            &popts.step,
            None,
        )
        .unwrap();
        assert!(
            (s.duration() - step.duration()).abs() < 1e-6,
            "step {k}: {} s",
            s.duration()
        );
        (q, dq) = s.next_state();
    }
}

#[test]
fn the_bundled_two_domain_gaits_walk_100_steps_at_their_period() {
    use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
    use biped_hybrid::StepOptions;
    for subject in Subject::ALL {
        let file = TwoDomainGaitFixture::bundled(subject).unwrap();
        let gait = file.gait().unwrap();
        let walk = gait.walk(100, &StepOptions::default());
        assert_eq!(walk.failure, None, "{subject:?}");
        assert_eq!(walk.steps.len(), 100);
        for (k, s) in walk.steps.iter().enumerate() {
            assert!(
                (s.duration() - file.step_period).abs() < 1e-6,
                "{subject:?} step {k}: {} s, periodic {} s",
                s.duration(),
                file.step_period
            );
            assert!(
                s.double_support_duration > 0.0,
                "{subject:?} step {k}: a double support"
            );
        }
        // What the file reports is what its gait does.
        assert!(
            (file.stats.double_support_fraction
                - walk.steps[0].double_support_duration / (2.0 * file.step_period))
                .abs()
                < 1e-6
        );
        assert!(file.restricted_eigenvalue < 1.0);
    }
}

#[test]
fn a_two_domain_gait_file_names_a_wrong_field() {
    use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
    let text = biped_control::human::fixture::two_domain::bundled_json(Subject::Average);
    let mut value: serde_json::Value = serde_json::from_str(text).unwrap();
    value["domains"] = serde_json::json!(["single_support"]);
    let error = TwoDomainGaitFixture::from_json(&value.to_string(), "test", Subject::Average)
        .unwrap_err()
        .to_string();
    assert!(error.contains("`domains`"), "{error}");
    let mut value: serde_json::Value = serde_json::from_str(text).unwrap();
    value["double_support"]["speed_gain"] = serde_json::json!(-1.0);
    let error = TwoDomainGaitFixture::from_json(&value.to_string(), "test", Subject::Average)
        .unwrap_err()
        .to_string();
    assert!(error.contains("double_support.speed_gain"), "{error}");
}

#[test]
fn the_recorded_ground_reactions_integrate_to_the_momentum_change() {
    use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
    use biped_hybrid::{StepOptions, WalkingDomain};
    let file = TwoDomainGaitFixture::bundled(Subject::Average).unwrap();
    let gait = file.gait().unwrap();
    let model = &gait.model;
    let samples = 20_000;
    let (walk, recorded) = gait.walk_recorded(2, &StepOptions::default(), samples);
    assert_eq!(walk.failure, None);
    for (step, trajectory) in walk.steps.iter().zip(&recorded) {
        let dt = step.duration() / samples as f64;
        // Left Riemann sum of both feet's forces: the force jumps at lift-off, so the error is
        // of order dt times the jump.
        let impulse: nalgebra::Vector2<f64> = trajectory
            .iter()
            .map(|s| (s.stance_force + s.other_force) * dt)
            .sum();
        let gravity = model.gravity_field() * (model.total_mass() * step.duration());
        let start = &trajectory[0];
        let p0 = model.mass_moment_jacobian(&start.q) * start.dq;
        let p1 = model.mass_moment_jacobian(&step.q_minus) * step.dq_minus;
        let change = p1 - p0;
        let scale = gravity.norm();
        assert!(
            (impulse + gravity - change).amax() < 1e-3 * scale,
            "∫F dt + M g T = {:?}, Δp = {:?}",
            impulse + gravity,
            change
        );
        // Both feet carry weight in double support, one in single support.
        let ds: Vec<_> = trajectory
            .iter()
            .filter(|s| s.domain == WalkingDomain::DoubleSupport)
            .collect();
        assert!(
            !ds.is_empty()
                && ds
                    .iter()
                    .all(|s| s.other_force.y >= -1e-6 && s.stance_force.y > 0.0)
        );
        assert!(
            trajectory
                .iter()
                .filter(|s| s.domain == WalkingDomain::SingleSupport)
                .all(|s| s.other_force == nalgebra::Vector2::zeros())
        );
    }
}

/// Standing still in double support: the torques that hold the posture against gravity, for any
/// horizontal squeeze between the feet. The vertical split follows the lever rule about the
/// centre of mass whatever the squeeze (the spare input only moves the squeeze, docs/double-
/// support.md), and the model's constrained dynamics under those torques keep q̈ = 0.
#[test]
fn standing_in_double_support_splits_the_weight_by_the_lever_rule() {
    for subject in Subject::ALL {
        let (model, _, _, imp) = heel_strike(subject);
        let q = imp.q_plus;
        let zero = Q::zeros();
        let g = model.gravity(&q);
        let j = model.swing_rolling_jacobian(&q);
        assert!(
            j[(0, 0)].abs() < 1e-12,
            "the squeeze has no moment about the stance contact"
        );
        let weight = model.total_mass() * model.gravity_field().norm();
        let com = model.mass_moment(&q).x / model.total_mass();
        let lead = model.stance_base(&q).x;
        let trail = model.swing_contact_point(&q).x;
        let lever = weight * (com - lead) / (trail - lead);
        for squeeze in [-50.0, 0.0, 50.0] {
            // Row 0 (unactuated): G₀ = J₀₀ λ_t + J₁₀ λ_n; the actuated rows give the torques.
            let lambda_n = (g[0] - j[(0, 0)] * squeeze) / j[(1, 0)];
            let lambda = nalgebra::Vector2::new(squeeze, lambda_n);
            let torques = g - j.transpose() * lambda;
            let gamma = Q::from_fn(|i, _| if i == 0 { 0.0 } else { torques[i] });
            let ds = model.double_support_dynamics(&q, &zero, &gamma).unwrap();
            assert!(ds.qdd.amax() < 1e-9, "{subject:?}: q̈ = {:?}", ds.qdd);
            assert!((ds.second_foot_force - lambda).amax() < 1e-7 * weight);
            assert!(
                (lambda_n - lever).abs() < 1e-9 * weight,
                "{subject:?}: trailing foot carries {lambda_n} N, lever rule {lever} N"
            );
            let total = model.ground_reaction(&q, &zero, &ds.qdd);
            assert!((total.y - weight).abs() < 1e-9 * weight && total.x.abs() < 1e-9 * weight);
        }
    }
}
