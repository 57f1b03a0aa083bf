//! The robustness grid that first fixed the two-domain gaits' margins (docs/double-support.md,
//! "Variability"): for each leading-force margin and touchdown descent, design the three
//! subjects' two-domain gaits and walk versions 1–3 (30 walks × 100 steps per version and
//! subject, seed 1, contact checks on, the adult preset's models). Prints one row per point.
//!
//! `cargo run --release -p biped-variability --example double_support_robustness`

use biped_control::human::design::two_domain::{
    DoubleSupportSettings, design_two_domain, two_domain_design_settings,
};
use biped_control::human::walk::WalkOutcome;
use biped_model::Subject;
use biped_variability::two_domain::{TwoDomainWalkSpec, walk_two_domain};
use biped_variability::walk::study_stream;
use biped_variability::{Preset, Version};

/// Leading-force margins \[BW\] of the grid.
const LEADING: [f64; 2] = [0.35, 0.45];
/// Touchdown descents \[m per unit s\] of the grid.
const DESCENT: [f64; 3] = [0.4, 0.5, 0.6];
/// Walks per version and subject.
const SIMS: u64 = 30;

fn main() {
    let models: Vec<_> = Version::VARIABILITY
        .iter()
        .map(|&v| Preset::Adult.model(v).expect("bundled models"))
        .collect();
    println!(
        "| leading margin (BW) | descent (m/unit s) | subject | fit (°) | ankle (°) | valley (BW) | eigenvalue | v1 | v2 | v3 |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for &lead in &LEADING {
        for &descent in &DESCENT {
            let double = DoubleSupportSettings {
                min_leading_force: lead,
                min_touchdown_descent: descent,
                ..DoubleSupportSettings::default()
            };
            let designed: Vec<_> = std::thread::scope(|scope| {
                let handles: Vec<_> = Subject::ALL
                    .iter()
                    .map(|&s| {
                        scope.spawn(move || {
                            design_two_domain(s, &two_domain_design_settings(), &double)
                        })
                    })
                    .collect();
                handles.into_iter().map(|h| h.join().unwrap()).collect()
            });
            for (subject, fixture) in Subject::ALL.iter().zip(designed) {
                let fixture = match fixture {
                    Ok(f) => f,
                    Err(e) => {
                        println!("| {lead} | {descent} | {} | {e} |", subject.name());
                        continue;
                    }
                };
                let gait = fixture.gait().expect("a designed gait loads");
                let completed: Vec<String> = models
                    .iter()
                    .map(|m| {
                        let done = (0..SIMS)
                            .filter(|&sim| {
                                let spec = TwoDomainWalkSpec::new(&gait, Some(m), 100)
                                    .stream(1, study_stream(*subject, sim));
                                walk_two_domain(&spec).record.outcome == WalkOutcome::Completed
                            })
                            .count();
                        format!("{done}/{SIMS}")
                    })
                    .collect();
                let s = &fixture.stats;
                println!(
                    "| {lead} | {descent} | {} | {:.2} | {:.2} | {:.3} | {:.3} | {} |",
                    subject.name(),
                    s.fit_rms_deg,
                    s.ankle_fit_rms_deg,
                    s.grf_valley_per_leg_bw,
                    fixture.restricted_eigenvalue,
                    completed.join(" | ")
                );
            }
        }
    }
}
