//! Scratch probe: completions of N walks for a variability file, gait folder and ε.
use biped_control::controller::Feedback;
use biped_control::fixture::GaitFixture;
use biped_control::walk::WalkOutcome;
use biped_model::Subject;
use biped_variability::model::VariabilityModel;
use biped_variability::walk::walk_version_with;
use std::path::Path;

fn main() {
    let var = std::env::var("VAR").unwrap_or("fixtures/variability/version3.toml".into());
    let gaits = std::env::var("GAITS").unwrap_or("fixtures/gaits".into());
    let eps: f64 = std::env::var("EPS")
        .map(|e| e.parse().unwrap())
        .unwrap_or(0.1);
    let sims: u64 = std::env::var("SIMS")
        .map(|e| e.parse().unwrap())
        .unwrap_or(10);
    let steps: usize = std::env::var("STEPS")
        .map(|e| e.parse().unwrap())
        .unwrap_or(100);
    let verbose = std::env::var("V").is_ok();
    let model = VariabilityModel::load(Path::new(&var)).unwrap();
    for subject in [Subject::Slow, Subject::Average, Subject::Fast] {
        let f = GaitFixture::load(Path::new(&gaits), subject).unwrap();
        let mut done = 0;
        let mut falls = Vec::new();
        for i in 0..sims {
            let w = walk_version_with(
                &f,
                &model,
                Feedback::Pd { epsilon: eps },
                steps,
                2016,
                i,
                None,
            );
            match &w.record.outcome {
                WalkOutcome::Completed => done += 1,
                WalkOutcome::Fell { step, reason, .. } => {
                    falls.push(*step);
                    if verbose {
                        let last = w.record.steps.last();
                        println!(
                            "  walk {i} fell at {step}: {reason}; last s- {:?}",
                            last.map(|s| s.s_minus)
                        );
                    }
                }
            }
        }
        println!("{subject:?}: {done}/{sims} complete, falls at {falls:?}");
    }
}
