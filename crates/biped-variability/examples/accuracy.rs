//! Error against cost of the walks' integration (docs/benchmarks.md, "Accuracy and cost"):
//! for each method and tolerance, the largest difference of the first 40 step durations of
//! version-3 walks from the same walks at tolerance 1e-10 (DOP853), and the time per step.
//!
//! `cargo run --release -p biped-variability --example accuracy [SIMS] [REPEATS]`: SIMS walks of
//! each subject (default 10); the time per step is the fastest of REPEATS runs (default 1), for
//! a shared machine, in this thread's CPU time where Linux reports it (`/proc/thread-self/schedstat`),
//! else in wall-clock time.

use biped_control::human::gait::Gait;
use biped_hybrid::integrator::Method;
use biped_model::Subject;
use biped_variability::walk::{WalkSettings, WalkSpec, study_stream, walk};
use biped_variability::{VariabilityModel, Version};
use std::time::Instant;

/// This thread's CPU time \[s\] (Linux), or the wall clock's.
fn now(wall: &Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|t| t.split_whitespace().next()?.parse::<f64>().ok())
        .map(|ns| ns * 1e-9)
        .unwrap_or_else(|| wall.elapsed().as_secs_f64())
}

fn durations(
    f: &Gait,
    m: &VariabilityModel,
    s: &WalkSettings,
    subject: Subject,
    sim: u64,
) -> Vec<f64> {
    let w = walk(
        &WalkSpec::new(f, Some(m), 40)
            .stream(2016, study_stream(subject, sim))
            .settings(*s),
    );
    w.record.steps.iter().map(|x| x.duration).collect()
}

fn main() {
    let model = VariabilityModel::bundled(Version::V3).expect("model");
    let sims: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10);
    let repeats: usize = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1)
        .max(1);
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
            let (mut err, mut n, mut per_step) = (0.0_f64, 0usize, f64::INFINITY);
            for _ in 0..repeats {
                (err, n) = (0.0, 0);
                let mut k = 0;
                let wall = Instant::now();
                let t0 = now(&wall);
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
                per_step = per_step.min((now(&wall) - t0) / n.max(1) as f64 * 1e6);
            }
            println!("| {method:?} | {tol:e} | {err:.2e} | {n} | {per_step:.0} |");
        }
    }
}
