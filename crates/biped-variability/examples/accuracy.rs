//! Error against cost of the walks' integration (docs/benchmarks.md, "Accuracy and cost"):
//! for each method and tolerance, the largest difference of the first 40 step durations of
//! version-3 walks from the same walks at tolerance 1e-10 (DOP853), and the time per step.
//!
//! `cargo run --release -p biped-variability --example accuracy`

use biped_control::human::gait::Gait;
use biped_hybrid::integrator::Method;
use biped_model::Subject;
use biped_variability::walk::{WalkSettings, study_stream, walk_version_with};
use biped_variability::{VariabilityModel, Version};
use std::time::Instant;

fn durations(
    f: &Gait,
    m: &VariabilityModel,
    s: &WalkSettings,
    subject: Subject,
    sim: u64,
) -> Vec<f64> {
    let w = walk_version_with(f, m, s, 40, 2016, study_stream(subject, sim), None);
    w.record.steps.iter().map(|x| x.duration).collect()
}

fn main() {
    let model = VariabilityModel::bundled(Version::V3).expect("model");
    let sims: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10);
    let subjects = [Subject::Slow, Subject::Average, Subject::Fast];
    let fixtures: Vec<_> = subjects
        .iter()
        .map(|&s| Gait::bundled(s).expect("fixture"))
        .collect();
    let reference_settings = WalkSettings {
        tolerance: 1e-10,
        method: Method::DormandPrince853,
        ..WalkSettings::default()
    };
    let mut reference = Vec::new();
    for (i, &su) in subjects.iter().enumerate() {
        for sim in 0..sims {
            reference.push(durations(
                &fixtures[i],
                &model,
                &reference_settings,
                su,
                sim,
            ));
        }
    }
    println!(
        "| method | tolerance | max |ΔT| over the first 40 steps [s] | steps compared | time per step [µs] |"
    );
    println!("|---|---|---|---|---|");
    for method in [Method::DormandPrince853, Method::DormandPrince54] {
        for tol in [1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7, 1e-8] {
            let s = WalkSettings {
                tolerance: tol,
                method,
                ..WalkSettings::default()
            };
            let mut err = 0.0_f64;
            let mut n = 0usize;
            let mut k = 0;
            let t0 = Instant::now();
            for (i, &su) in subjects.iter().enumerate() {
                for sim in 0..sims {
                    let d = durations(&fixtures[i], &model, &s, su, sim);
                    let r = &reference[k];
                    k += 1;
                    let common = d.len().min(r.len());
                    if d.len() != r.len() {
                        err = f64::INFINITY;
                    }
                    for j in 0..common {
                        err = err.max((d[j] - r[j]).abs());
                    }
                    n += d.len();
                }
            }
            let per_step = t0.elapsed().as_secs_f64() / n.max(1) as f64 * 1e6;
            println!("| {method:?} | {tol:e} | {err:.2e} | {n} | {per_step:.0} |");
        }
    }
}
