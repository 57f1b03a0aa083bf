//! Table I on the heel-to-toe foot (docs/foot.md, "Table I on the new foot"): for each preset
//! (`paper`, `adult`), each subject and versions 1–3, the walks completing the preset's Table I
//! steps out of seeds 1–5 × 30 walks, and how the others fell (backward, forward, other), on
//! the round foot (the preset's gaits) and on the heel-to-toe foot (a single-support gait
//! designed here, `design::heel_toe::heel_toe_gait`, and confirmed on the full model; the
//! variability models are the preset's, calibrated on the round foot).
//!
//! Run: `cargo run --release -p biped-variability --example heel_toe_table1 -- [SIMS]`
//!
//! Walks run in parallel with rayon; each walk's stream is fixed by (seed, subject, sim), as in
//! a study (`study_stream`), so the counts do not depend on the thread count.

use biped_control::human::design::heel_toe;
use biped_control::human::gait::Gait;
use biped_control::human::walk::{FallDirection, WalkOutcome};
use biped_model::Subject;
use biped_variability::preset::Preset;
use biped_variability::spec::study_stream;
use biped_variability::walk::{WalkSpec, walk};
use biped_variability::{VariabilityModel, Version};
use rayon::prelude::*;

/// Seeds of the table.
const SEEDS: [u64; 5] = [1, 2, 3, 4, 5];

/// (completed, backward, forward, other) of `sims` walks per seed.
fn cell(
    gait: &Gait,
    model: &VariabilityModel,
    preset: Preset,
    subject: Subject,
    sims: u64,
    steps: usize,
) -> [usize; 4] {
    let settings = preset.walk_settings().expect("the preset's walk settings");
    let outcomes: Vec<WalkOutcome> = SEEDS
        .iter()
        .flat_map(|&seed| (0..sims).map(move |sim| (seed, sim)))
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|(seed, sim)| {
            let spec = WalkSpec::new(gait, Some(model), steps)
                .stream(seed, study_stream(subject, sim))
                .settings(settings);
            walk(&spec).record.outcome
        })
        .collect();
    let mut counts = [0; 4];
    for o in outcomes {
        let k = match o {
            WalkOutcome::Completed => 0,
            WalkOutcome::Fell { direction, .. } => match direction {
                FallDirection::Backward => 1,
                FallDirection::Forward => 2,
                FallDirection::Other => 3,
            },
        };
        counts[k] += 1;
    }
    counts
}

fn heel_toe_gait(subject: Subject) -> Gait {
    heel_toe::heel_toe_gait(subject)
        .expect("the heel-to-toe design converges")
        .gait
}

fn main() {
    let sims: u64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("a number of walks per seed"))
        .unwrap_or(30);
    let heel_toe: Vec<(Subject, Gait)> = Subject::ALL
        .iter()
        .map(|&s| (s, heel_toe_gait(s)))
        .collect();
    for (s, g) in &heel_toe {
        println!(
            "heel-to-toe {}: speed {:.3} m/s, step {:.3} s, energy margin {:.3}",
            s.name(),
            g.speed(),
            g.step_period(),
            g.energy_margin().unwrap_or(f64::NAN)
        );
    }
    // The periodic walk and the first falls' reasons (what "other" is).
    for (s, g) in &heel_toe {
        let periodic = walk(&WalkSpec::new(g, None, 100)).record;
        println!(
            "heel-to-toe {} without variability: {} steps, {:?}",
            s.name(),
            periodic.steps.len(),
            periodic.outcome
        );
        let model = Preset::Adult.model(Version::V3).expect("a model");
        for sim in 0..3 {
            let spec = WalkSpec::new(g, Some(&model), 100)
                .stream(1, study_stream(*s, sim))
                .settings(Preset::Adult.walk_settings().expect("settings"));
            let r = walk(&spec).record;
            if let WalkOutcome::Fell { step, reason, .. } = &r.outcome {
                println!("  adult v3 sim {sim}: fell at step {step}: {reason}");
            }
        }
    }
    println!(
        "walks completed / backward / forward / other falls, seeds 1-5 x {sims} ({} walks a cell)",
        SEEDS.len() as u64 * sims
    );
    for preset in [Preset::Paper, Preset::Adult] {
        let steps = preset.file().expect("the preset").documented.steps;
        println!("preset {preset:?}, {steps} steps:");
        for version in [Version::V1, Version::V2, Version::V3] {
            let model = preset.model(version).expect("the preset's model");
            for (subject, ht) in &heel_toe {
                let round = preset.gait(*subject).expect("the preset's gait");
                let r = cell(&round, &model, preset, *subject, sims, steps);
                let h = cell(ht, &model, preset, *subject, sims, steps);
                println!(
                    "  v{} {:<8} round {:>3} / {:>3} / {:>3} / {:>3}   heel-to-toe {:>3} / {:>3} / {:>3} / {:>3}",
                    u8::from(version),
                    subject.name(),
                    r[0],
                    r[1],
                    r[2],
                    r[3],
                    h[0],
                    h[1],
                    h[2],
                    h[3]
                );
            }
        }
    }
}
