//! Properties of the variability generator and the correction polynomial (seeded proptest).

use biped_control::human::gait::Gait;
use biped_control::hzd::motion::{CommandedMotion, MeanMotion};
use biped_model::Subject;
use biped_testkit::gaits::gait;
use biped_variability::generator::{Correction, Generator, StepMotion};
use biped_variability::walk::{WalkSpec, start_difference, walk};
use biped_variability::{VariabilityModel, Version};
use nalgebra::SVector;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[5; 32]))
}

#[test]
fn correction_polynomial_meets_its_five_conditions() {
    runner(256)
        .run(
            &(-0.2..0.2f64, -2.0..2.0f64, -0.1..0.3f64, 0.4..0.7f64),
            |(p, v, s_plus, s_c)| {
                let c = Correction::solve(p, v, s_plus, s_c);
                let (v0, d0, _) = c.eval(s_plus);
                prop_assert!(
                    (v0 - p).abs() < 1e-12 && (d0 - v).abs() < 1e-11,
                    "start: {v0} {d0}"
                );
                // Zero value, slope and curvature where it joins the mean motion.
                let e = 1e-9;
                let (vc, dc, ddc) = c.eval(s_c - e);
                prop_assert!(
                    vc.abs() < 1e-12 && dc.abs() < 1e-8 && ddc.abs() < 1e-5,
                    "join: {vc} {dc} {ddc}"
                );
                prop_assert_eq!(c.eval(s_c + e), (0.0, 0.0, 0.0));
                // λ = 0 makes it vanish.
                let z = Correction::solve(0.0, 0.0, s_plus, s_c);
                prop_assert!(z.c.iter().all(|x| *x == 0.0));
                Ok(())
            },
        )
        .unwrap();
}

/// A span that is not finite, or too short, gets no correction (a state that already failed
/// numerically must fail as a reported outcome later, not panic here); the shortest span
/// allowed still solves.
#[test]
fn a_correction_over_a_span_that_is_not_finite_or_too_short_is_zero() {
    use biped_variability::generator::MIN_CORRECTION_SPAN;
    for (s_plus, s_c) in [
        (f64::NAN, 0.5),
        (0.0, f64::NAN),
        (0.0, f64::INFINITY),
        (f64::NEG_INFINITY, 0.5),
        (0.2, 0.2 + 0.5 * MIN_CORRECTION_SPAN),
    ] {
        assert_eq!(Correction::solve(0.1, 1.0, s_plus, s_c), Correction::ZERO);
    }
    let c = Correction::solve(0.1, 1.0, 0.2, 0.2 + MIN_CORRECTION_SPAN);
    let (v0, d0, _) = c.eval(0.2);
    assert!(
        (v0 - 0.1).abs() < 1e-12 && (d0 - 1.0).abs() < 1e-6,
        "{v0} {d0}"
    );
}

/// Perturbed post-impact states of the average gait.
fn perturbed(f: &Gait) -> impl Strategy<Value = (SVector<f64, 6>, SVector<f64, 6>)> {
    let (q, dq) = f.fixed_point();
    (
        proptest::collection::vec(-0.03..0.03f64, 6),
        proptest::collection::vec(-0.3..0.3f64, 6),
    )
        .prop_map(move |(a, b)| {
            (
                q + SVector::<f64, 6>::from_column_slice(&a),
                dq + SVector::<f64, 6>::from_column_slice(&b),
            )
        })
}

fn with_invariance_only(mut m: VariabilityModel) -> VariabilityModel {
    for j in [
        &mut m.hip,
        &mut m.stance_knee,
        &mut m.swing_knee,
        &mut m.stance_ankle,
        &mut m.swing_ankle,
    ] {
        for b in [&mut j.blend_a, &mut j.blend_b] {
            b.random = 0.0;
            b.relationship = 0.0;
            b.invariance = 1.0;
        }
        j.range_sd = 1e9; // no clamping
    }
    m
}

fn outputs_after_draw(
    f: &Gait,
    m: &VariabilityModel,
    q: &SVector<f64, 6>,
    dq: &SVector<f64, 6>,
    seed: u64,
) -> (f64, f64) {
    let model = f.model().clone();
    let mean = MeanMotion::new(f.motion());
    let diff = start_difference(&model, f, &mean, q, dq);
    let draw = Generator::new(m, f.step_period(), seed, 0).draw(&diff);
    let c = f.controller();
    let motion = StepMotion::new(mean, draw, f.step_period());
    let phase = c.phase;
    let controller = biped_control::hzd::controller::Controller::new(
        &model,
        motion,
        phase,
        c.actuators,
        c.feedback,
    );
    let (_, _, y, dy) = controller.output_state(q, dq);
    (y.amax(), dy.amax())
}

#[test]
fn full_invariance_weight_or_full_correction_gives_zero_outputs_at_the_start() {
    let f = gait(Subject::Average);
    // All blend weight on hybrid invariance (with and without correction).
    for version in [Version::V1, Version::V2] {
        let m = with_invariance_only(VariabilityModel::bundled(version).unwrap());
        runner(64)
            .run(&(perturbed(f), 0u64..1000), |((q, dq), seed)| {
                let (y, dy) = outputs_after_draw(f, &m, &q, &dq, seed);
                prop_assert!(y < 1e-9 && dy < 1e-9, "v{version}: y {y} dy {dy}");
                Ok(())
            })
            .unwrap();
    }
    // λ_P = λ_V = 1: the correction alone enforces invariance, whatever the blend.
    let mut m = VariabilityModel::bundled(Version::V2).unwrap();
    for j in [
        &mut m.hip,
        &mut m.stance_knee,
        &mut m.swing_knee,
        &mut m.stance_ankle,
        &mut m.swing_ankle,
    ] {
        j.lambda_p = 1.0;
        j.lambda_v = 1.0;
    }
    // The random parts still add; with λ = 1 the targets are zero, so only random/relationship
    // terms remain: zero them too by giving them no weight of their own.
    let m = with_invariance_only(m);
    runner(64)
        .run(&(perturbed(f), 0u64..1000), |((q, dq), seed)| {
            let (y, dy) = outputs_after_draw(f, &m, &q, &dq, seed);
            prop_assert!(y < 1e-9 && dy < 1e-9, "λ = 1: y {y} dy {dy}");
            Ok(())
        })
        .unwrap();
}

#[test]
fn with_partial_lambda_the_variability_covers_the_rest_of_the_difference() {
    let f = gait(Subject::Average);
    let mut m = with_invariance_only(VariabilityModel::bundled(Version::V2).unwrap());
    m.hip.lambda_p = 0.3;
    m.hip.lambda_v = 0.6;
    let model = f.model().clone();
    let mean = MeanMotion::new(f.motion());
    runner(64)
        .run(&(perturbed(f), 0u64..1000), |((q, dq), seed)| {
            let diff = start_difference(&model, f, &mean, &q, &dq);
            let draw = Generator::new(&m, f.step_period(), seed, 0).draw(&diff);
            let (v, d, _) = draw.fourier[0].eval(diff.s_plus, diff.s_plus, f.step_period());
            prop_assert!((v - 0.7 * diff.position[0]).abs() < 1e-12);
            prop_assert!(
                (d - 0.4 * diff.velocity[0]).abs() < 1e-10 * (1.0 + diff.velocity[0].abs())
            );
            let (cv, cd, _) = draw.correction[0].eval(diff.s_plus);
            prop_assert!((cv - 0.3 * diff.position[0]).abs() < 1e-12);
            prop_assert!(
                (cd - 0.6 * diff.velocity[0]).abs() < 1e-10 * (1.0 + diff.velocity[0].abs())
            );
            Ok(())
        })
        .unwrap();
}

#[test]
fn commanded_motion_is_continuous_at_s_c() {
    let f = gait(Subject::Fast);
    let m = VariabilityModel::bundled(Version::V2).unwrap();
    let model = f.model().clone();
    let mean = MeanMotion::new(f.motion());
    let (q, dq) = f.fixed_point();
    let diff = start_difference(&model, f, &mean, &(q * 1.01), &(dq * 0.97));
    let draw = Generator::new(&m, f.step_period(), 7, 3).draw(&diff);
    let motion = StepMotion::new(mean, draw, f.step_period());
    // Across s_c the change is what the slope (curvature) accounts for: no jump.
    let e = 1e-9;
    let (l, r) = (motion.eval(m.s_c - e), motion.eval(m.s_c + e));
    let value_jump = (r.0 - l.0 - (l.1 + r.1) * e).amax();
    let slope_jump = (r.1 - l.1 - (l.2 + r.2) * e).amax();
    assert!(
        value_jump < 1e-13 && slope_jump < 1e-10,
        "h or h' jumps at s_c: {value_jump} {slope_jump} (s+ {})",
        diff.s_plus
    );
}

#[test]
fn version3_stance_ankle_stays_in_its_reduced_range() {
    let f = gait(Subject::Average);
    let m = VariabilityModel::bundled(Version::V3).unwrap();
    let j = m.stance_ankle;
    let limit = j.range_sd * m.magnitudes[j.magnitude].sd * j.magnitude_scale;
    // Version 3: the stance ankle's range is version 2's reduced 12×, with λ 0.88 / 0.95.
    let v2 = VariabilityModel::bundled(Version::V2).unwrap().stance_ankle;
    assert!(
        (j.magnitude_scale * 12.0 / v2.magnitude_scale - 1.0).abs() < 1e-4,
        "{} vs {}",
        j.magnitude_scale,
        v2.magnitude_scale
    );
    assert!(j.lambda_p == 0.88 && j.lambda_v == 0.95);
    let model = f.model().clone();
    let mean = MeanMotion::new(f.motion());
    runner(128)
        .run(&(perturbed(f), 0u64..10_000), |((q, dq), seed)| {
            let diff = start_difference(&model, f, &mean, &q, &dq);
            let draw = Generator::new(&m, f.step_period(), seed, 1).draw(&diff);
            let ankle = draw.fourier[3];
            prop_assert!(
                ankle.max_magnitude() <= limit * (1.0 + 1e-12),
                "{} > {limit}",
                ankle.max_magnitude()
            );
            Ok(())
        })
        .unwrap();
}

#[test]
fn walks_are_reproducible_and_independent_of_their_batch() {
    let f = gait(Subject::Slow);
    let m = VariabilityModel::bundled(Version::V2).unwrap();
    let a = walk(&WalkSpec::new(f, Some(&m), 12).stream(42, 2));
    let b = walk(&WalkSpec::new(f, Some(&m), 12).stream(42, 2));
    assert_eq!(
        format!("{:?}", a.record),
        format!("{:?}", b.record),
        "same seed, same walk"
    );
    assert_eq!(a.draws, b.draws);
    // Inside a batch (walks 0..4 in order) walk 2 is the same walk.
    let batch: Vec<_> = (0..4)
        .map(|w| walk(&WalkSpec::new(f, Some(&m), 12).stream(42, w)))
        .collect();
    assert_eq!(batch[2].draws, a.draws);
    // Different streams differ.
    assert_ne!(batch[1].draws, a.draws);
}

#[test]
fn bad_models_name_the_field_and_range() {
    let text = include_str!("../../../fixtures/variability/version2.toml");
    let bad = text.replacen("lambda_p = 0.5", "lambda_p = 1.5", 1);
    assert_ne!(bad, text, "the test edits the file");
    let e = VariabilityModel::from_toml(&bad, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("lambda_p") && e.contains("0 <= lambda_p <= 1"),
        "{e}"
    );
    let bad = text.replacen("order = 1", "order = 3", 1);
    let e = VariabilityModel::from_toml(&bad, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("hip.order") && e.contains("1 or 2"), "{e}");
    let bad = text.replace("version = 2", "version = 2\nunknown_field = 1");
    assert!(
        VariabilityModel::from_toml(&bad, "bad.toml")
            .unwrap_err()
            .to_string()
            .contains("unknown")
    );
    for v in Version::VARIABILITY {
        assert_eq!(VariabilityModel::bundled(v).unwrap().version, v);
    }
    assert!(VariabilityModel::bundled(Version::Periodic).is_err());
    for v in [0, 4] {
        let bad = text.replace("version = 2", &format!("version = {v}"));
        let e = VariabilityModel::from_toml(&bad, "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("version") && e.contains("1, 2"), "{e}");
    }
}

#[test]
fn kinematic_sd_follows_the_magnitudes() {
    use biped_variability::calibrate::measure;
    let f = gait(Subject::Average);
    let mut m = VariabilityModel::bundled(Version::V1).unwrap();
    // Random draws only, no clamping: the SD is proportional to the magnitude scale.
    for j in [
        &mut m.hip,
        &mut m.stance_knee,
        &mut m.swing_knee,
        &mut m.stance_ankle,
        &mut m.swing_ankle,
    ] {
        for b in [&mut j.blend_a, &mut j.blend_b] {
            b.random = 1.0;
            b.relationship = 0.0;
            b.invariance = 0.0;
        }
        j.range_sd = 1e9;
    }
    let base = measure(f, &m, 200, 3);
    let mut doubled = m.clone();
    for j in [
        &mut doubled.hip,
        &mut doubled.stance_knee,
        &mut doubled.swing_knee,
        &mut doubled.stance_ankle,
        &mut doubled.swing_ankle,
    ] {
        j.magnitude_scale *= 2.0;
    }
    let twice = measure(f, &doubled, 200, 3);
    for (a, b) in base.iter().zip(&twice) {
        assert!(a.mean_sd_deg > 0.1, "{} has no variability", a.joint);
        assert!(
            (b.mean_sd_deg / a.mean_sd_deg - 2.0).abs() < 1e-9,
            "{}: {} vs {}",
            a.joint,
            a.mean_sd_deg,
            b.mean_sd_deg
        );
    }
    // No magnitudes, no variability.
    let mut zero = m.clone();
    for j in [
        &mut zero.hip,
        &mut zero.stance_knee,
        &mut zero.swing_knee,
        &mut zero.stance_ankle,
        &mut zero.swing_ankle,
    ] {
        j.magnitude_scale = 0.0;
    }
    assert!(
        measure(f, &zero, 50, 3)
            .iter()
            .all(|j| j.mean_sd_deg < 1e-12)
    );
}

#[test]
fn the_shipped_magnitudes_hold_their_kinematic_calibration() {
    use biped_variability::calibrate::{
        CALIBRATION_SEED, CALIBRATION_STRIDES, CALIBRATION_SUBJECT, TARGET_SD_DEG, calibrate,
    };
    let f = Gait::bundled(CALIBRATION_SUBJECT).unwrap();
    let (multipliers, table) = calibrate(
        &f,
        &VariabilityModel::bundled(Version::V1).unwrap(),
        CALIBRATION_STRIDES,
        CALIBRATION_SEED,
        1,
    );
    for (m, j) in multipliers.iter().zip(&table) {
        assert!((m - 1.0).abs() < 0.01, "{}: multiplier {m}", j.joint);
    }
    for (j, t) in table.iter().zip(TARGET_SD_DEG) {
        assert!(
            (j.mean_sd_deg - t).abs() < 0.03,
            "{}: {}",
            j.joint,
            j.mean_sd_deg
        );
    }
}

#[test]
fn the_lambda_criterion_prefers_variability_within_the_ranges() {
    use biped_variability::tuning::{LambdaTrial, choose};
    let t = |p: f64, v: f64, at: f64, rms: f64| LambdaTrial {
        lambda_p: p,
        lambda_v: v,
        walks: 1,
        completed: 0,
        steps: 1,
        coefficients: 100,
        at_limit_fraction: at,
        rms_coefficient_deg: rms,
    };
    let trials = [
        t(0.5, 0.5, 0.2, 2.0),
        t(0.5, 0.9, 0.005, 0.7),
        t(0.9, 0.95, 0.0, 0.5),
    ];
    assert_eq!(choose(&trials).unwrap().lambda_v, 0.9);
    assert!(choose(&trials[..1]).is_none());
}

/// Table II is what the written procedure chooses (average subject, 10 walks × 100 steps per
/// pair, seed 2016; about 7 s in release).
#[test]
fn the_shipped_lambdas_are_the_procedures_lambda_p_and_the_calibrations_lambda_v() {
    use biped_variability::tuning::{
        TUNING_SEED, TUNING_STEPS, TUNING_SUBJECT, TUNING_WALKS, choose, sweep,
    };
    let f = Gait::bundled(TUNING_SUBJECT).unwrap();
    let v2 = VariabilityModel::bundled(Version::V2).unwrap();
    let trials = sweep(&f, &v2, TUNING_WALKS, TUNING_STEPS, TUNING_SEED);
    let chosen = choose(&trials).expect("an admissible pair");
    // On the calibrated gaits the procedure chooses λ_V = 0.8, with which version 3 falls
    // before its 600 strides; the calibration objective on adult data chooses λ_V = 0.95
    // (docs/calibration.md, sweeps 9 and 10). The docs report both: this pins them.
    assert_eq!((chosen.lambda_p, chosen.lambda_v), (0.5, 0.8));
    let shipped = (chosen.lambda_p, 0.95);
    for (name, j) in biped_variability::model::JOINTS.iter().zip(v2.joints()) {
        assert_eq!((j.lambda_p, j.lambda_v), shipped, "{name}");
    }
    // Version 3 keeps them except at the stance ankle (paper: 0.88, 0.95).
    let v3 = VariabilityModel::bundled(Version::V3).unwrap();
    for (k, j) in v3.joints().iter().enumerate() {
        let expect = if k == 3 { (0.88, 0.95) } else { shipped };
        assert_eq!((j.lambda_p, j.lambda_v), expect);
    }
}

#[test]
fn the_feedback_of_a_walk_can_be_chosen() {
    use biped_control::hzd::controller::Feedback;
    use biped_variability::walk::WalkSettings;
    let f = gait(Subject::Average);
    let m = VariabilityModel::bundled(Version::V3).unwrap();
    let default = walk(&WalkSpec::new(f, Some(&m), 6).stream(9, 1));
    let same = walk(
        &WalkSpec::new(f, Some(&m), 6)
            .stream(9, 1)
            .settings(WalkSettings::default()),
    );
    assert_eq!(
        format!("{:?}", default.record),
        format!("{:?}", same.record)
    );
    let settings = WalkSettings {
        feedback: Feedback::Pd { epsilon: 0.2 },
        ..WalkSettings::default()
    };
    let soft = walk(
        &WalkSpec::new(f, Some(&m), 6)
            .stream(9, 1)
            .settings(settings),
    );
    assert_eq!(
        soft.draws[0], default.draws[0],
        "the first draw does not depend on the feedback"
    );
    assert_ne!(
        soft.record.steps[0].duration, default.record.steps[0].duration,
        "a softer feedback changes the motion"
    );
}
