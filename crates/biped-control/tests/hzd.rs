//! The controller and the designed gaits, against the physics they promise.

use biped_control::human::design::confirm_options;
use biped_control::hzd::controller::{Actuators, Feedback};
use biped_control::hzd::zero_dynamics::{GaitShape, analyse};
use biped_hybrid::closed_loop::{DynamicsAt, Flow};
use biped_hybrid::integrator::{DenseStep, Direction, EventSpec, FnEvent, Integrator};
use biped_hybrid::periodic::poincare_map;
use biped_hybrid::{OneDomain, SingleSupport, Walker, WalkingDomain, join, split, step};
use biped_model::{Model, Subject};
use biped_testkit::gaits::fixture;
use nalgebra::SVector;

#[test]
fn fixtures_meet_their_targets_and_are_stable_fixed_points_of_the_current_code() {
    for subject in Subject::ALL {
        let f = fixture(subject);
        let g = f.gait().unwrap();
        assert!(
            (f.speed / f.target_speed - 1.0).abs() < 0.02,
            "{subject:?} speed {}",
            f.speed
        );
        assert!(
            (f.stride_period / f.target_stride_period - 1.0).abs() < 0.03,
            "{subject:?} stride {}",
            f.stride_period
        );
        assert!(
            f.eigenvalues.iter().all(|e| e.modulus() < 1.0),
            "{subject:?} unstable {:?}",
            f.eigenvalues
        );
        let model = g.model().clone();
        let mut c = g.controller();
        let x = join::<6, 12>(&g.fixed_point().0, &g.fixed_point().1);
        let (px, s) =
            poincare_map::<_, _, 6, 8, 12>(&model, &mut c, &x, &confirm_options().step).unwrap();
        assert!(
            (px - x).amax() < 1e-6,
            "{subject:?}: P(x*) - x* = {}",
            (px - x).amax()
        );
        assert!((s.duration - f.step_period).abs() < 1e-8);
    }
}

#[test]
fn outputs_stay_zero_along_the_periodic_step_and_after_impact() {
    let f = fixture(Subject::Average);
    let g = f.gait().unwrap();
    let model = g.model().clone();
    let controller = g.controller();
    // The exact periodic state on the zero dynamics (the fixture's full-order fixed point carries
    // the integration error, ~1e-8 in ẏ).
    let shape = GaitShape {
        motion: g.motion(),
        variable: g.phase().variable,
        theta_plus: f.theta_plus,
        theta_minus: f.theta_minus,
    };
    let zd = analyse(&model, &Actuators::human6(), &shape, &g.fixed_point().0).unwrap();
    let (q0, dq0) = (zd.q_plus, zd.dq_plus);
    let (_, _, y0, dy0) = controller.output_state(&q0, &dq0);
    assert!(
        y0.amax() < 1e-9 && dy0.amax() < 1e-9,
        "start off the manifold: {y0} {dy0}"
    );
    // Hybrid invariance: the impact of the on-manifold pre-impact state lands on the manifold.
    let imp = biped_hybrid::impact(&model, &zd.q_minus, &zd.dq_minus).unwrap();
    let (s_plus, _, y, dy) = controller.output_state(&imp.q_plus, &imp.dq_plus);
    assert!(s_plus.abs() < 1e-9, "s+ = {s_plus}");
    assert!(
        y.amax() < 1e-9 && dy.amax() < 1e-9,
        "post-impact outputs {y} {dy}"
    );
    let mut flow = Flow(controller.clone());
    let opts = confirm_options().step.integrator;
    let mut worst: f64 = 0.0;
    let mut guard = FnEvent::new(
        EventSpec::terminal(Direction::Falling).armed_when_positive(),
        |_t: f64, x: &SVector<f64, 12>| model.touchdown_guard(&split::<6, 12>(x).0),
    );
    let sol = Integrator::new(opts)
        .unwrap()
        .integrate(
            &mut flow,
            &mut guard,
            0.0,
            join::<6, 12>(&q0, &dq0),
            2.0,
            &mut |st: &DenseStep<12>| {
                for k in 0..=4 {
                    let t = st.t_start() + (st.t_end() - st.t_start()) * k as f64 / 4.0;
                    let (q, dq) = split::<6, 12>(&st.eval(t));
                    let (_, _, y, dy) = controller.output_state(&q, &dq);
                    worst = worst.max(y.amax()).max(dy.amax());
                }
            },
        )
        .unwrap();
    assert!(sol.event.is_some(), "no touchdown");
    assert!(worst < 1e-6, "outputs left zero by {worst}");
    // The simulated touchdown is the zero-dynamics one, to integration tolerance.
    let (qm, dqm) = split::<6, 12>(&sol.x);
    assert!((qm - zd.q_minus).amax() < 1e-7 && (dqm - zd.dq_minus).amax() < 1e-6);
}

#[test]
fn restricted_and_full_order_stability_agree() {
    for subject in Subject::ALL {
        let f = fixture(subject);
        let full = f.eigenvalues[0];
        assert!(
            full.im.abs() < 1e-9,
            "dominant eigenvalue is real on the zero dynamics"
        );
        let rel = (full.re - f.restricted_eigenvalue).abs() / f.restricted_eigenvalue;
        assert!(
            rel < 0.01,
            "{subject:?}: full-order {} vs restricted {}",
            full.re,
            f.restricted_eigenvalue
        );
    }
}

#[test]
fn a_perturbation_decays_at_the_rate_the_eigenvalues_predict() {
    let f = fixture(Subject::Average);
    let g = f.gait().unwrap();
    let model = g.model().clone();
    let mut c = g.controller();
    let (q, dq) = g.fixed_point();
    let star = join::<6, 12>(&q, &dq);
    // Perturb the speed along the periodic velocity (the slow, zero-dynamics direction).
    let mut x = join::<6, 12>(&q, &(dq * 1.01));
    let opts = confirm_options().step;
    let mut errors = Vec::new();
    for _ in 0..8 {
        x = poincare_map::<_, _, 6, 8, 12>(&model, &mut c, &x, &opts)
            .unwrap()
            .0;
        errors.push((x - star).norm());
    }
    let rate = (errors[7] / errors[3]).powf(0.25);
    let lambda = f.eigenvalues[0].modulus();
    assert!(
        (rate - lambda).abs() < 0.01,
        "observed rate {rate}, eigenvalue {lambda}"
    );
}

#[test]
fn feedback_torques_reproduce_the_acceleration_and_linearise_the_outputs() {
    let f = fixture(Subject::Fast);
    let g = f.gait().unwrap();
    let model = g.model().clone();
    let controller = g.controller();
    let (q0, dq0) = g.fixed_point();
    // Off the manifold: perturbed joints and velocities.
    let q = q0 + SVector::<f64, 6>::from([0.0, 0.02, -0.03, 0.01, 0.02, -0.01]);
    let dq = dq0 + SVector::<f64, 6>::from([0.05, -0.1, 0.1, 0.0, -0.05, 0.1]);
    let dynamics = DynamicsAt::new(&model, &q, &dq).unwrap();
    let c = controller.evaluate(&q, &dq, &dynamics).unwrap();
    let qdd = model
        .forward_dynamics(&q, &dq, &(model.input_matrix() * c.u))
        .unwrap();
    assert!(
        (qdd - c.qdd).amax() < 1e-9 * (1.0 + qdd.amax()),
        "{qdd} vs {}",
        c.qdd
    );
    // ÿ = v = −y/ε² − 2ẏ/ε: differentiate ẏ along the closed-loop flow.
    let Feedback::Pd { epsilon } = controller.feedback else {
        panic!("PD feedback")
    };
    let h = 1e-6;
    let dy_at = |q: SVector<f64, 6>, dq: SVector<f64, 6>| controller.output_state(&q, &dq).3;
    let ddy = (dy_at(q + dq * h, dq + c.qdd * h) - dy_at(q - dq * h, dq - c.qdd * h)) / (2.0 * h);
    let v = -c.y / (epsilon * epsilon) - c.dy * (2.0 / epsilon);
    assert!(
        (ddy - v).amax() < 1e-4 * (1.0 + v.amax()),
        "ÿ {ddy} vs v {v}"
    );
    assert!(controller.decoupling_condition(&q, &dq).is_finite());
}

/// The controller's acceleration paths agree off the manifold: the unactuated-row path (row 0
/// of the dynamics with the hip's kinematics, one 2 × 2 solve) gives the q̈ of the joint solve
/// from the full D and C q̇ + G to the bit, and the reference path's (Cholesky of D, D⁻¹B, the
/// decoupling solve) to rounding; the controller picks the row path, and a controller whose
/// phase variable is not the hip's progression does not.
#[test]
fn the_acceleration_paths_agree() {
    use biped_control::hzd::controller::AccelerationPath;
    use biped_control::hzd::phase::PhaseVariable;
    use biped_hybrid::closed_loop::ClosedLoop;
    for subject in Subject::ALL {
        let f = biped_testkit::gaits::gait(subject);
        let model = f.model();
        let mut controller = f.controller();
        assert_eq!(controller.path(), AccelerationPath::UnactuatedRow);
        let (q0, dq0) = f.fixed_point();
        for k in 0..10 {
            let a = k as f64;
            let q = q0 + SVector::<f64, 6>::from_fn(|i, _| 0.03 * (a + 1.7 * i as f64).sin());
            let dq = dq0 + SVector::<f64, 6>::from_fn(|i, _| 0.2 * (0.5 * a + i as f64).cos());
            let fast = controller
                .acceleration_by(AccelerationPath::UnactuatedRow, &q, &dq)
                .expect("regular");
            assert_eq!(fast, controller.acceleration(&q, &dq).unwrap());
            let full = controller
                .acceleration_by(AccelerationPath::JointSolve, &q, &dq)
                .expect("regular");
            assert_eq!(fast, full, "{subject:?}, state {k}");
            let dynamics = DynamicsAt::new(model, &q, &dq).unwrap();
            let reference = controller.evaluate(&q, &dq, &dynamics).unwrap().qdd;
            let by_reference = controller
                .acceleration_by(AccelerationPath::Reference, &q, &dq)
                .unwrap();
            for r in [reference, by_reference] {
                assert!(
                    (fast - r).amax() < 1e-9 * (1.0 + r.amax()),
                    "{subject:?}, state {k}: {fast} vs {r}"
                );
            }
        }
        controller.phase.variable =
            PhaseVariable::Linear(SVector::from([1.0, 0.5, 0.0, 0.0, 0.0, 0.0]));
        assert_eq!(controller.path(), AccelerationPath::JointSolve);
        assert_eq!(
            controller.clone().on_reference_path().path(),
            AccelerationPath::Reference
        );
    }
}

#[test]
fn the_periodic_walk_repeats_itself() {
    let f = fixture(Subject::Slow);
    let g = f.gait().unwrap();
    // Five steps on the one walker, single support alone under the designed controller.
    let opts = biped_control::human::walk::walk_options(&g);
    let (q0, dq0) = g.fixed_point();
    let cycle = OneDomain(SingleSupport::new(g.model(), g.controller(), opts));
    let mut walker = Walker::<_, _, 6, 8, 12>::new(
        g.model(),
        cycle,
        q0,
        dq0,
        WalkingDomain::SingleSupport,
        opts,
    );
    for _ in 0..5 {
        let q_start = *walker.state().0;
        let s = walker.step().expect("the periodic gait walks");
        let speed = (s.touchdown.contact_travel + s.touchdown.length) / s.duration();
        assert!((s.duration() - f.step_period).abs() < 1e-6);
        assert!((speed - f.speed).abs() < 1e-5);
        assert!(g.s_of(&q_start).abs() < 1e-6 && (g.s_of(&s.q_minus) - 1.0).abs() < 1e-6);
        assert_eq!(s.next_domain(), WalkingDomain::SingleSupport);
    }
    // And a walk pushed too hard falls, with a reason.
    let model = g.model().clone();
    let mut c = g.controller();
    let (q, dq) = g.fixed_point();
    let r = step::<_, _, 6, 8, 12>(
        &model,
        &mut c,
        &q,
        &(dq * 0.2),
        &biped_control::human::walk::walk_options(&g),
    );
    assert!(
        r.is_err(),
        "a step at a fifth of the speed should not complete: {r:?}"
    );
}

#[test]
fn mean_motion_extension_is_smooth_and_ends_at_constant_velocity() {
    use biped_control::hzd::motion::{CommandedMotion, EXTENSION_BLEND, MeanMotion};
    let f = fixture(Subject::Average);
    let g = f.gait().unwrap();
    let m = MeanMotion::new(g.motion());
    let b = g.motion();
    // Inside [0, 1] it is the Bézier polynomial.
    for s in [0.0, 0.3, 0.77, 1.0] {
        let (a, _, _) = m.eval(s);
        assert!((a - b.eval(s).0).amax() < 1e-15);
    }
    // Continuous value, slope and curvature across both ends and the blend's far edges: across
    // 2h a smooth curve moves by about 2h times its next derivative, so a jump is what exceeds
    // that (1.5x margin).
    let h = 1e-9;
    for s0 in [0.0, 1.0, -EXTENSION_BLEND, 1.0 + EXTENSION_BLEND] {
        let (l, r) = (m.eval(s0 - h), m.eval(s0 + h));
        let (dv, ds, dc) = ((l.0 - r.0).amax(), (l.1 - r.1).amax(), (l.2 - r.2).amax());
        assert!(
            dv <= 3.0 * h * l.1.amax() + 1e-12 && ds <= 3.0 * h * l.2.amax() + 1e-12 && dc < 1e-5,
            "jump at {s0}: {dv:e} {ds:e} {dc:e}"
        );
    }
    // Derivatives consistent with the values (central differences), inside the blend.
    for s in [1.02, -0.03, 1.2, -0.3] {
        let h = 1e-6;
        let (v, d, dd) = m.eval(s);
        let fd = (m.eval(s + h).0 - m.eval(s - h).0) / (2.0 * h);
        let fdd = (m.eval(s + h).1 - m.eval(s - h).1) / (2.0 * h);
        assert!(
            (fd - d).amax() < 1e-6 && (fdd - dd).amax() < 1e-4,
            "at {s}: {v}"
        );
    }
    // Beyond the blend: exactly constant velocity.
    let (_, d1, dd1) = m.eval(1.2);
    let (_, d2, dd2) = m.eval(1.7);
    assert!((d1 - d2).amax() < 1e-14 && dd1.amax() == 0.0 && dd2.amax() == 0.0);
}

#[test]
fn designs_keep_the_stance_foot_loaded_after_a_late_touchdown() {
    use biped_control::human::design::late_touchdown_reaction;
    use biped_control::human::design_settings::DesignSettings;
    let settings = DesignSettings::default();
    for subject in Subject::ALL {
        let f = fixture(subject);
        let g = f.gait().unwrap();
        let model = g.model().clone();
        let shape = g.shape();
        let q_minus = g.q_minus();
        let weight = model.total_mass() * model.gravity_field().norm();
        // With no shift the construction is the periodic touchdown: its reaction must be the
        // periodic start's, computed independently from the fixed point.
        let at_zero = late_touchdown_reaction(&model, &shape, &q_minus, g.ds_minus(), 0.0)
            .expect("periodic touchdown");
        let (q, dq) = g.fixed_point();
        let start = g.controller().evaluate_at(&q, &dq).unwrap();
        let periodic = model.ground_reaction(&q, &dq, &start.qdd);
        assert!(
            (at_zero - periodic).amax() < 1e-6 * weight,
            "{subject:?}: {at_zero:?} vs {periodic:?}"
        );
        // The design constraint holds at the optimum (penalties allow a small shortfall).
        let late = late_touchdown_reaction(
            &model,
            &shape,
            &q_minus,
            g.ds_minus(),
            settings.late_touchdown_shift,
        )
        .expect("late touchdown");
        assert!(
            late.y > 0.97 * settings.late_touchdown_min_normal * weight,
            "{subject:?}: normal force {} BW after a late touchdown",
            late.y / weight
        );
        assert!(late.x.abs() / late.y < settings.friction_margin * settings.friction * 1.02);
    }
}

/// The optional bound on the periodic step's normal force (`max_normal_fraction`,
/// docs/calibration.md) acts: the shipped design peaks near 2.2 BW at the end of stance, and a
/// design bounded to 1.6 BW stays within the penalty's few per cent of it over the whole step.
#[test]
fn a_normal_force_bound_caps_the_periodic_ground_reaction() {
    use biped_control::human::design::Problem;
    use biped_control::human::design_settings::DesignSettings;
    use biped_control::human::reference::ReferenceSet;
    use biped_control::human::targets::SubjectTargets;
    use biped_model::Human6;
    let subject = Subject::Average;
    let model = Human6::for_subject(subject);
    let weight = model.total_mass() * model.gravity_field().norm();
    let peak = |samples: &[biped_control::hzd::zero_dynamics::GaitSample<6, 5>]| {
        samples
            .iter()
            .map(|s| s.ground_reaction.y / weight)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let problem = |settings: DesignSettings| {
        let reference: &ReferenceSet = settings.reference.set();
        Problem::new(
            &model,
            SubjectTargets::for_subject(subject),
            reference,
            settings,
        )
    };
    let shipped = problem(DesignSettings::default())
        .analyse(&fixture(subject).gait().unwrap().shape())
        .expect("the shipped gait");
    let unbounded = peak(&shipped.samples);
    assert!(unbounded > 2.0, "the shipped gait peaks at {unbounded} BW");
    let bound = 1.6;
    let designed = problem(DesignSettings {
        max_normal_fraction: Some(bound),
        ..DesignSettings::default()
    })
    .solve()
    .expect("a bounded design");
    let bounded = peak(&designed.gait.samples);
    assert!(
        bounded < bound * 1.05,
        "bounded to {bound} BW, the design peaks at {bounded} BW"
    );
}
