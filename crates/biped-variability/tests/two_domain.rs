//! Walks with a finite double support and variability (`biped_variability::two_domain`,
//! docs/double-support.md, "Variability"): the periodic gait without draws, replay, the double
//! support's draw starting on the state, and the bundled gaits' version 3 walking.

use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
use biped_control::human::walk::WalkOutcome;
use biped_hybrid::double_support::ConstrainedLoop;
use biped_model::Subject;
use biped_variability::generator::Generator;
use biped_variability::two_domain::{
    DoubleSupportTerms, DrawingDoubleSupport, TwoDomainWalkSpec, walk_two_domain,
};
use biped_variability::walk::study_stream;
use biped_variability::{Preset, VariabilityModel, Version, WalkSettings};
use nalgebra::SVector;
use std::cell::RefCell;

fn gait(subject: Subject) -> biped_control::human::two_domain::DoubleSupportGait {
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
