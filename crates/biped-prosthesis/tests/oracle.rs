//! The plumbing's test: the intact controller's own torques on the prosthetic joints walk the
//! intact walk (docs/prosthesis.md, "How the loop is shown correct").

use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_prosthesis::{Bundled, Device, DeviceLimits, Execution, LegRole, walk};
use biped_variability::walk::study_stream;
use biped_variability::{VariabilityModel, Version, WalkSpec};

fn durations(w: &biped_variability::WalkResult) -> Vec<f64> {
    w.record.steps.iter().map(|s| s.duration).collect()
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "the same steps complete");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Continuous oracle, both legs, every subject, periodic and version 3 (seed 1, 100 steps):
/// the step durations of the intact walk within 1e-9 s (measured: 1e-14 periodic, 8e-12 s
/// version 3).
#[test]
fn the_continuous_oracle_walks_the_intact_walk() {
    let oracle = Bundled::load("oracle").unwrap();
    let v3 = VariabilityModel::bundled(Version::V3).unwrap();
    for subject in Subject::ALL {
        let gait = Gait::bundled(subject).unwrap();
        for variability in [None, Some(&v3)] {
            let spec = WalkSpec::new(&gait, variability, 100).stream(1, study_stream(subject, 0));
            let intact = biped_variability::walk(&spec);
            for first_role in [LegRole::Stance, LegRole::Swing] {
                let device = Device {
                    controller: &oracle,
                    execution: Execution::Continuous,
                    limits: DeviceLimits::NONE,
                    first_role,
                    measure_ground_reaction: false,
                };
                let w = walk(&spec, &device).unwrap();
                assert_eq!(w.walk.record.outcome, intact.record.outcome, "{subject:?}");
                let e = max_difference(&durations(&intact), &durations(&w.walk));
                assert!(
                    e <= 1e-9,
                    "{subject:?} {:?} {first_role:?}: max |ΔT| = {e:e} s",
                    variability.map(|m| m.version)
                );
            }
        }
    }
}

/// With a finite double support (the two-domain gaits), the continuous oracle, both legs,
/// every subject, periodic and version 3 (seed 1, 100 steps): the step durations of the intact
/// two-domain walk within 1e-9 s. In double support the human keeps its outputs on its own
/// joints and, with the prosthesis trailing, the intact rule for sharing the load: with the
/// intact torques on the device's joints the intact plan is the only solution.
#[test]
fn the_continuous_oracle_walks_the_intact_two_domain_walk() {
    use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
    use biped_variability::two_domain::{TwoDomainWalkSpec, walk_two_domain};
    let oracle = Bundled::load("oracle").unwrap();
    let v3 = biped_variability::Preset::DEFAULT
        .two_domain_model(Version::V3)
        .unwrap();
    for subject in Subject::ALL {
        let gait = TwoDomainGaitFixture::bundled(subject)
            .unwrap()
            .gait()
            .unwrap();
        for variability in [None, Some(&v3)] {
            let spec =
                TwoDomainWalkSpec::new(&gait, variability, 100).stream(1, study_stream(subject, 0));
            let intact = walk_two_domain(&spec);
            assert_eq!(intact.record.steps.len(), 100, "{subject:?}");
            for first_role in [LegRole::Stance, LegRole::Swing] {
                let device = Device {
                    controller: &oracle,
                    execution: Execution::Continuous,
                    limits: DeviceLimits::NONE,
                    first_role,
                    measure_ground_reaction: false,
                };
                let w = biped_prosthesis::walk_two_domain(&spec, &device).unwrap();
                assert_eq!(w.walk.record.outcome, intact.record.outcome, "{subject:?}");
                let e = max_difference(&durations(&intact), &durations(&w.walk));
                eprintln!(
                    "{subject:?} {:?} {first_role:?}: max |ΔT| = {e:e} s",
                    variability.map(|m| m.version)
                );
                assert!(
                    e <= 1e-9,
                    "{subject:?} {:?} {first_role:?}: max |ΔT| = {e:e} s",
                    variability.map(|m| m.version)
                );
            }
        }
    }
}
