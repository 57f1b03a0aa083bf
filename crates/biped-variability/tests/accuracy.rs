//! The walks' integration: accuracy at the default tolerance and the fast closed-loop path
//! against the reference path (docs/benchmarks.md, "Accuracy and cost").

use biped_control::human::gait::Gait;
use biped_control::human::walk::WALK_TOLERANCE;
use biped_model::Subject;
use biped_variability::walk::{WalkSettings, WalkSpec, study_stream, walk, walk_periodic};
use biped_variability::{VariabilityModel, Version};

fn durations(subject: Subject, sim: u64, settings: &WalkSettings, steps: usize) -> Vec<f64> {
    let f = Gait::bundled(subject).unwrap();
    let m = VariabilityModel::bundled(Version::V3).unwrap();
    let w = walk(
        &WalkSpec::new(&f, Some(&m), steps)
            .stream(2016, study_stream(subject, sim))
            .settings(*settings),
    );
    w.record.steps.iter().map(|s| s.duration).collect()
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "the same steps complete");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The bound: the first 40 steps of a version-3 walk (the default study's first
/// walk of the average subject) at the default tolerance within 1e-5 s of the same steps
/// at 1e-10.
#[test]
fn version3_step_durations_at_the_default_tolerance_are_within_1e_5_s() {
    let fine = WalkSettings {
        tolerance: 1e-10,
        ..WalkSettings::default()
    };
    let d = durations(Subject::Average, 0, &WalkSettings::default(), 40);
    let r = durations(Subject::Average, 0, &fine, 40);
    assert_eq!(d.len(), 40);
    let e = max_difference(&d, &r);
    assert!(e <= 1e-5, "max |ΔT| = {e:e} s");
}

/// The periodic walk at the default tolerance repeats T* (the fixture's, computed at 1e-10).
#[test]
fn the_periodic_step_duration_is_within_1e_5_s_of_the_fixture() {
    for subject in Subject::ALL {
        let f = Gait::bundled(subject).unwrap();
        let w = walk_periodic(&f, 40);
        assert_eq!(w.steps.len(), 40);
        for s in &w.steps {
            let e = (s.duration - f.step_period()).abs();
            assert!(e <= 1e-5, "{subject:?}: |T − T*| = {e:e} s");
        }
    }
}

/// The controller's joint solve for q̈ and the reference path (Cholesky of D, D⁻¹B, the
/// decoupling solve) give the same walk: at 1e-10 the step durations agree to 1e-8 s, and
/// at the default tolerance within the accuracy bound (1e-5 s).
#[test]
fn the_joint_solve_walks_like_the_reference_path() {
    for (tolerance, bound) in [(1e-10, 1e-8), (WALK_TOLERANCE, 1e-5)] {
        let fast = WalkSettings {
            tolerance,
            ..WalkSettings::default()
        };
        let reference = WalkSettings {
            reference_path: true,
            ..fast
        };
        for subject in [Subject::Slow, Subject::Fast] {
            let a = durations(subject, 1, &fast, 20);
            let b = durations(subject, 1, &reference, 20);
            let e = max_difference(&a, &b);
            assert!(
                e <= bound,
                "{subject:?} at {tolerance:e}: max |ΔT| = {e:e} s"
            );
        }
    }
}

/// Version 1 walks start off the constraint surface and fall within a few steps; without
/// contact checks they end by kinematic falls (touchdown behind, backwards) found by the
/// guard. With breakpoints (fast path) and in one integration per step (reference path) they
/// take the same steps and end the same way; none ends by a numerical failure.
#[test]
fn version1_walks_fall_alike_on_both_paths() {
    let f = Gait::bundled(Subject::Slow).unwrap();
    let m = VariabilityModel::bundled(Version::V1).unwrap();
    for sim in [3, 4, 6] {
        let fast = WalkSettings {
            tolerance: 1e-9,
            contact_checks: false,
            ..WalkSettings::default()
        };
        let reference = WalkSettings {
            reference_path: true,
            ..fast
        };
        let stream = study_stream(Subject::Slow, sim);
        let a = walk(
            &WalkSpec::new(&f, Some(&m), 30)
                .stream(2016, stream)
                .settings(fast),
        )
        .record;
        let b = walk(
            &WalkSpec::new(&f, Some(&m), 30)
                .stream(2016, stream)
                .settings(reference),
        )
        .record;
        assert_eq!(
            a.steps.len(),
            b.steps.len(),
            "sim {sim}: {:?} / {:?}",
            a.outcome,
            b.outcome
        );
        let reason = |o: &biped_control::human::walk::WalkOutcome| match o {
            biped_control::human::walk::WalkOutcome::Fell { reason, .. } => {
                reason.split(' ').next().unwrap_or("").to_string()
            }
            biped_control::human::walk::WalkOutcome::Completed => "completed".into(),
        };
        assert_eq!(reason(&a.outcome), reason(&b.outcome), "sim {sim}");
        assert!(
            !["step", "non-finite", "integration"].contains(&reason(&a.outcome).as_str()),
            "sim {sim}: {:?}",
            a.outcome
        );
        let e = max_difference(
            &a.steps.iter().map(|s| s.duration).collect::<Vec<_>>(),
            &b.steps.iter().map(|s| s.duration).collect::<Vec<_>>(),
        );
        assert!(e <= 1e-6, "sim {sim}: max |ΔT| = {e:e} s");
    }
}

/// Unrecorded walks let the integrator pass a step on its cubic interpolant while the events
/// stay clear of zero (`EventSpec::screen_margin`, docs/benchmarks.md); recorded walks have an
/// observer and sample every step on DOP853's dense output. The two must be the same walks to
/// the bit: every version, every subject, with and without the contact checks.
#[test]
fn unrecorded_walks_equal_recorded_ones_to_the_bit() {
    for version in [Version::V1, Version::V2, Version::V3] {
        let m = VariabilityModel::bundled(version).unwrap();
        for subject in Subject::ALL {
            let f = Gait::bundled(subject).unwrap();
            for contact_checks in [true, false] {
                let settings = WalkSettings {
                    contact_checks,
                    ..WalkSettings::default()
                };
                // Version 1 falls within a few steps: more of its walks, as cheap.
                let sims = if version == Version::V1 { 0..12 } else { 0..3 };
                for sim in sims {
                    let stream = study_stream(subject, sim);
                    let plain = walk(
                        &WalkSpec::new(&f, Some(&m), 60)
                            .stream(2016, stream)
                            .settings(settings),
                    );
                    let recorded = walk(
                        &WalkSpec::new(&f, Some(&m), 60)
                            .stream(2016, stream)
                            .settings(settings)
                            .recorded(),
                    );
                    // Compared through their printed form: a fall's time may be NaN, and
                    // floats print with every digit that distinguishes them.
                    assert_eq!(
                        format!("{:?} {:?}", plain.record, plain.draws),
                        format!("{:?} {:?}", recorded.record, recorded.draws),
                        "{version:?} {subject:?} sim {sim} contact checks {contact_checks}"
                    );
                }
            }
        }
    }
}
