//! A custom Monte-Carlo experiment with the library, the way a study of one's own would start.
//! Version 3 differs from version 2 in two ways at the stance ankle: its magnitude range is
//! reduced 12× and its λ_P, λ_V are raised to 0.88, 0.95. Which of the two makes the walker
//! robust? Each change is applied alone to version 2 and the walks completing 100 steps are
//! counted. Walks run in parallel with rayon; each walk's random stream is fixed by (seed, walk
//! index), so the numbers do not depend on the thread count.
//!
//! Run: `cargo run --release -p biped-variability --example custom_experiment`

use biped_control::human::gait::Gait;
use biped_control::human::walk::WalkOutcome;
use biped_model::Subject;
use biped_variability::walk::{WalkSpec, walk};
use biped_variability::{VariabilityModel, Version};
use rayon::prelude::*;

/// Walks of `model` (out of `walks`) that complete `steps` steps.
fn completed(gait: &Gait, model: &VariabilityModel, walks: u64, steps: usize) -> usize {
    model.validate().expect("a valid model");
    (0..walks)
        .into_par_iter()
        .filter(|&i| {
            walk(&WalkSpec::new(gait, Some(model), steps).stream(7, i))
                .record
                .outcome
                == WalkOutcome::Completed
        })
        .count()
}

fn main() {
    let gait = Gait::bundled(Subject::Average).expect("bundled gait");
    let v2 = VariabilityModel::bundled(Version::V2).expect("bundled variability model");
    let v3 = VariabilityModel::bundled(Version::V3).expect("bundled variability model");
    let (walks, steps) = (30, 100);
    let mut range_only = v2.clone();
    range_only.stance_ankle.magnitude_scale = v3.stance_ankle.magnitude_scale;
    let mut lambda_only = v2.clone();
    lambda_only.stance_ankle.lambda_p = v3.stance_ankle.lambda_p;
    lambda_only.stance_ankle.lambda_v = v3.stance_ankle.lambda_v;
    println!("average subject, walks completing {steps} steps out of {walks}:");
    for (name, model) in [
        ("version 2", &v2),
        ("version 2 + stance-ankle range / 12", &range_only),
        ("version 2 + stance-ankle lambda 0.88 / 0.95", &lambda_only),
        ("version 3 (both)", &v3),
    ] {
        println!("  {name:<45} {}", completed(&gait, model, walks, steps));
    }
}
