//! Walks with a finite double support and variability (`biped_variability::two_domain`,
//! docs/double-support.md, "Variability"): the periodic gait without draws, replay, the double
//! support's draw starting on the state, and the bundled gaits' version 3 walking.

use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
use biped_control::human::walk::WalkOutcome;
use biped_hybrid::ClosedLoop;
use biped_model::Subject;
use biped_variability::generator::Generator;
use biped_variability::two_domain::{
    DoubleSupportTerms, DrawingDoubleSupport, TwoDomainWalkSpec, walk_two_domain,
};
use biped_variability::walk::study_stream;
use biped_variability::{Preset, VariabilityModel, Version, WalkSettings};
use nalgebra::SVector;
use std::cell::RefCell;

fn gait(subject: Subject) -> biped_control::human::two_domain::TwoDomainGait {
    TwoDomainGaitFixture::bundled(subject)
        .unwrap()
        .gait()
        .unwrap()
}

fn model(version: Version) -> VariabilityModel {
    Preset::Adult.model(version).unwrap()
}

/// Without draws the walk is the periodic gait; with every magnitude zero, versions 2 and 3
/// only continue the state (the correction and hybrid invariance, nothing random in a and b),
/// and the walk stays on the periodic step. (Version 1 is not: its single support absorbs
/// only the invariance weight, 0.7, of the lift-off state's difference, and the rest, left to
/// the feedback, grows from step to step even without random magnitudes.)
#[test]
fn without_random_magnitudes_a_two_domain_walk_is_the_periodic_gait() {
    let g = gait(Subject::Average);
    let tight = WalkSettings {
        tolerance: 1e-10,
        ..WalkSettings::default()
    };
    let periodic = walk_two_domain(&TwoDomainWalkSpec::new(&g, None, 30).settings(tight));
    assert_eq!(periodic.record.outcome, WalkOutcome::Completed);
    assert!(periodic.draws.is_empty() && periodic.double_support_draws.is_empty());
    for s in &periodic.record.steps {
        assert!((s.duration - g.step_period).abs() < 1e-6, "{}", s.duration);
    }
    for version in [Version::V2, Version::V3] {
        let mut m = model(version);
        for d in m.magnitudes.iter_mut() {
            d.mean = 0.0;
            d.sd = 0.0;
        }
        let spec = TwoDomainWalkSpec::new(&g, Some(&m), 30)
            .stream(3, 7)
            .settings(tight);
        let w = walk_two_domain(&spec);
        assert_eq!(w.record.outcome, WalkOutcome::Completed, "{version}");
        assert_eq!(w.draws.len(), 30);
        assert_eq!(w.double_support_draws.len(), 30);
        for (s, p) in w.record.steps.iter().zip(&periodic.record.steps) {
            assert!((s.duration - p.duration).abs() < 1e-5, "{version}");
        }
    }
}

/// A walk is a function of (seed, stream): the same twice, bit for bit; another stream
/// another walk.
#[test]
fn a_two_domain_walk_replays_bit_identically() {
    let g = gait(Subject::Slow);
    let m = model(Version::V3);
    let spec = TwoDomainWalkSpec::new(&g, Some(&m), 20).stream(1, study_stream(Subject::Slow, 4));
    let (a, b) = (walk_two_domain(&spec), walk_two_domain(&spec));
    // Debug strings: the steps' energy margins are NaN (not defined with double support).
    assert_eq!(format!("{:?}", a.record), format!("{:?}", b.record));
    assert_eq!(a.draws, b.draws);
    assert_eq!(a.double_support_draws, b.double_support_draws);
    let other = walk_two_domain(&spec.stream(1, study_stream(Subject::Slow, 5)));
    assert_ne!(a.draws, other.draws);
}

/// The double support's draw makes its commanded joint curves start on the heel strike's
/// state, position and velocity (the commanded function is continuous there), for versions 1
/// (Fourier terms alone) and 2 (with the correction), at perturbed post-impact states.
#[test]
fn the_double_support_draw_starts_on_the_state() {
    let g = gait(Subject::Fast);
    for version in [Version::V1, Version::V2] {
        let m = model(version);
        let generator = RefCell::new(Generator::new(&m, 0.4, 9, 2));
        let mut drawing = DrawingDoubleSupport::new(
            g.double_controller()
                .with_terms(DoubleSupportTerms::none(g.double_support_duration)),
            &generator,
        );
        for k in 0..5 {
            let f = k as f64 - 2.0;
            let dq_shift = SVector::<f64, 6>::from([0.0, 0.0, 0.3 * f, -0.2 * f, 0.0, 0.25 * f]);
            let q_shift = SVector::<f64, 6>::from([0.0, 0.0, 0.01 * f, 0.008 * f, 0.0, -0.01 * f]);
            let (q, dq) = (g.q_plus + q_shift, g.dq_plus + dq_shift);
            let before = drawing.controller.outputs::<6, 8>(&q, &dq);
            drawing.enter(&q, &dq);
            let (_, y, dy) = drawing.controller.outputs::<6, 8>(&q, &dq);
            assert!(
                y.amax() < 1e-12 && dy.amax() < 1e-9,
                "{version} state {k}: y {y}, dy {dy} (before the draw {})",
                before.1
            );
            if f != 0.0 {
                assert!(before.1.amax() > 1e-3, "the perturbation is seen");
            }
        }
        assert_eq!(drawing.draws.len(), 5);
    }
}

/// The bundled two-domain gaits' version 3 walks 100 steps (the robustness their margins were
/// chosen for: 30 of 30 walks per subject at seed 1, docs/double-support.md).
#[test]
fn version_3_walks_on_the_bundled_two_domain_gaits() {
    let m = model(Version::V3);
    for subject in Subject::ALL {
        let g = gait(subject);
        for sim in 0..4 {
            let spec =
                TwoDomainWalkSpec::new(&g, Some(&m), 100).stream(1, study_stream(subject, sim));
            let w = walk_two_domain(&spec);
            assert_eq!(
                w.record.outcome,
                WalkOutcome::Completed,
                "{subject:?} {sim}"
            );
        }
    }
}

/// The kinematic calibration on a two-domain gait reads its single support: those curves and
/// their nominal duration, which the walks' single-support draws use. Recalibrated there, the
/// magnitudes reach the calibration's targets, and they are the multipliers
/// docs/double-support.md reports ("The magnitudes and λ on the two-domain gaits").
#[test]
fn the_kinematic_calibration_on_a_two_domain_gait_reads_its_single_support() {
    use biped_variability::calibrate::{
        CALIBRATION_SEED, CALIBRATION_STRIDES, CALIBRATION_SUBJECT, CommandedSteps, TARGET_SD_DEG,
        calibrate,
    };
    let g = gait(CALIBRATION_SUBJECT);
    let steps = CommandedSteps::from(&g);
    assert_eq!(steps.motion, g.single.motion);
    assert_eq!(steps.t_star, g.step_period - g.double_support_duration);
    assert!(steps.t_star < 0.8 * g.step_period && steps.t_star > 0.7 * g.step_period);
    let v1 = VariabilityModel::bundled(Version::V1).unwrap();
    let (multipliers, table) = calibrate(&g, &v1, CALIBRATION_STRIDES, CALIBRATION_SEED, 3);
    for (j, t) in table.iter().zip(TARGET_SD_DEG) {
        assert!(
            (j.mean_sd_deg - t).abs() < 0.03,
            "{}: {}",
            j.joint,
            j.mean_sd_deg
        );
    }
    for (m, documented) in multipliers.iter().zip([1.041, 0.487, 1.586]) {
        assert!((m - documented).abs() < 0.005, "{m} against {documented}");
    }
}

/// The λ procedure of Table II walked on the two-domain gait (version 2, average subject,
/// 10 walks × 100 steps per pair, seed 2016) keeps the shipped λ_P and admits λ_V from 0.9 on,
/// where on the single-support gaits it admits 0.8: the double support's correction leaves less
/// of each difference to the single support's draw, and more of version 2's walks complete at
/// the large λ_V (docs/double-support.md).
#[test]
fn the_lambda_procedure_on_the_two_domain_gait_keeps_the_shipped_lambda_p() {
    use biped_variability::tuning::{
        TUNING_SEED, TUNING_STEPS, TUNING_SUBJECT, TUNING_WALKS, choose, sweep,
    };
    let g = gait(TUNING_SUBJECT);
    let v2 = VariabilityModel::bundled(Version::V2).unwrap();
    let trials = sweep(&g, &v2, TUNING_WALKS, TUNING_STEPS, TUNING_SEED);
    let chosen = choose(&trials).expect("an admissible pair");
    assert_eq!((chosen.lambda_p, chosen.lambda_v), (0.5, 0.9));
    assert!(v2.joints().iter().all(|j| j.lambda_p == chosen.lambda_p));
    // Every pair below λ_V = 0.9 leaves more than 1 % of its coefficients at their limits.
    for t in trials.iter().filter(|t| t.lambda_v < 0.85) {
        assert!(!t.admissible(), "{t:?}");
    }
}

/// At lift-off single support's closed loop carries the double support's ground force (plus
/// the designed gait's own difference there), whatever the draws: the force is continuous and
/// the stance foot is not jolted into slipping (`LiftOffMatch`, docs/double-support.md,
/// "Variability"). Without the match the same draws jump by tens of newtons.
#[test]
fn the_stance_force_is_continuous_at_lift_off() {
    use biped_control::human::walk::StepTrajectory;
    use biped_control::hzd::controller::{Actuators, Controller, Feedback};
    use biped_control::hzd::motion::MeanMotion;
    use biped_hybrid::ClosedLoop;
    use biped_hybrid::StepOptions;
    use biped_model::Model;
    use biped_variability::generator::{StepDraw, StepMotion};
    use biped_variability::two_domain::{
        DrawingSingleSupport, LiftOffMatch, LiftOffMotion, designed_lift_off_gap,
    };
    use std::cell::Cell;
    let g = gait(Subject::Average);
    let m = model(Version::V3);
    // Lift-off states of a version-3 walk (its recorded steps' first single-support samples are
    // lift-offs).
    let w = walk_two_domain(
        &TwoDomainWalkSpec::new(&g, Some(&m), 12)
            .stream(2016, study_stream(Subject::Average, 0))
            .recorded(),
    );
    let lift_offs: Vec<(SVector<f64, 6>, SVector<f64, 6>)> = w
        .trajectories
        .iter()
        .map(|t: &StepTrajectory| {
            let i =
                t.t.iter()
                    .position(|&x| x >= t.double_support_duration)
                    .unwrap();
            (t.q[i], t.dq[i])
        })
        .collect();
    assert!(lift_offs.len() >= 10);
    let opts = StepOptions::default();
    let gap = designed_lift_off_gap(&g, &opts);
    // The design's own jump at lift-off, as documented: 0.6 N normal, 27 N tangential.
    assert!(
        (gap.y + 0.63).abs() < 0.05 && (gap.x + 27.4).abs() < 0.5,
        "the design's own difference: {gap}"
    );
    let t_single = g.step_period - g.double_support_duration;
    let generator = RefCell::new(Generator::new(&m, t_single, 5, 3));
    let handoff = Cell::new(None);
    let none = DoubleSupportTerms::none(g.double_support_duration);
    let mut double = DrawingDoubleSupport::new(g.double_controller().with_terms(none), &generator)
        .handing_off_to(&handoff);
    let single_controller = || {
        Controller::new(
            &g.model,
            LiftOffMotion {
                step: StepMotion::new(MeanMotion::new(g.single.motion), StepDraw::NONE, t_single),
                matching: LiftOffMatch::NONE,
            },
            g.single.phase(),
            Actuators::human6(),
            Feedback::default(),
        )
    };
    let mut matched = DrawingSingleSupport::new(single_controller(), &generator)
        .after_double_support(g.double_controller().with_terms(none), &handoff, gap);
    let mut largest_jump_unmatched: f64 = 0.0;
    for (q, dq) in &lift_offs {
        // The double support of this step draws at its (perturbed) heel strike; its terms are
        // handed over at lift-off.
        double.enter(&g.q_plus, &g.dq_plus);
        let ds_force =
            g.model
                .ground_reaction(q, dq, &ClosedLoop::acceleration(&double, q, dq).unwrap());
        matched.enter(q, dq);
        let ss_force = g
            .model
            .ground_reaction(q, dq, &matched.acceleration(q, dq).unwrap());
        assert!(
            (ss_force - (ds_force + gap)).norm() < 1e-6,
            "{ss_force} against {ds_force} + {gap}"
        );
        // The same draw without the match.
        let mut plain = single_controller();
        plain.motion.step.draw = *matched.draws.last().unwrap();
        let plain_force = g
            .model
            .ground_reaction(q, dq, &plain.acceleration(q, dq).unwrap());
        largest_jump_unmatched = largest_jump_unmatched.max((plain_force - ds_force).norm());
    }
    assert!(largest_jump_unmatched > 20.0, "{largest_jump_unmatched}");
}
