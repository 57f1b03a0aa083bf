//! The persistent offsets measured on long walks (docs/variability.md, "Persistence"): version 3
//! of the adult preset, every subject, seeds 1–3 × simulations 0–2, 600 strides, as
//! `biped human-likeness` measures them; medians per subject of stride time, length and speed
//! α and lag-1, stride-time CV, hip and knee SDs, and the falls.
//!
//! ```text
//! cargo run --release -p biped-lab --example persistence_sweep -- [--double-support] \
//!     [--hurst H] [--offset HIP,STANCE_KNEE,SWING_KNEE,STANCE_ANKLE,SWING_ANKLE]
//!     [--speed HIP,STANCE_KNEE,...] [--strides N] [--preset paper|adult] [--table1]
//! ```
//! Without `--hurst` the walks have no persistence (the shipped model). With `--table1`, instead:
//! Table I's version-2 and version-3 cells of the preset (default adult), walks of 100 steps at seeds 1–5 × simulations 0–29 per subject, on
//! the streams a study gives them, counted as completed.

use biped_lab::human_likeness::{
    HumanLikeness, HumanLikenessSpec, run_double_support_with, run_with,
};
use biped_model::Subject;
use biped_variability::model::Persistence;
use biped_variability::{Preset, Version};

fn value(h: &HumanLikeness, name: &str) -> f64 {
    h.measures
        .iter()
        .find(|m| m.name == name)
        .and_then(|m| m.model)
        .unwrap_or(f64::NAN)
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    let n = x.len();
    if n % 2 == 1 {
        x[n / 2]
    } else {
        0.5 * (x[n / 2 - 1] + x[n / 2])
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .map(|i| args[i + 1].clone())
    };
    let double_support = args.iter().any(|a| a == "--double-support");
    let strides: usize = flag("--strides").map_or(600, |s| s.parse().unwrap());
    let persistence = flag("--hurst").map(|h| {
        let sd: Vec<f64> = flag("--offset")
            .unwrap_or_else(|| "0.004,0,0,0,0".into())
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        let speed: Vec<f64> = flag("--speed")
            .unwrap_or_else(|| "0,0,0,0,0".into())
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        Persistence {
            hurst: h.parse().unwrap(),
            offset: sd.try_into().expect("five offsets"),
            speed_correction: speed.try_into().expect("five speed corrections"),
        }
    });
    let preset: Preset = flag("--preset").map_or(Preset::Adult, |p| p.parse().unwrap());
    if args.iter().any(|a| a == "--table1") {
        for version in [Version::V2, Version::V3] {
            table1(preset, version, persistence);
        }
        return;
    }
    println!("persistence {persistence:?}, double support {double_support}, {strides} strides");
    println!(
        "| subject | time α | time lag-1 | length α | length lag-1 | speed α | speed lag-1 | time CV % | hip SD | knee SD | falls |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for subject in Subject::ALL {
        let mut model = if double_support {
            preset.two_domain_model(Version::V3).unwrap()
        } else {
            preset.model(Version::V3).unwrap()
        };
        model.persistence = persistence;
        model.validate().unwrap();
        let mut rows: Vec<HumanLikeness> = Vec::new();
        for seed in 1..=3 {
            for sim in 0..3 {
                let spec = HumanLikenessSpec {
                    subject,
                    version: Version::V3,
                    strides,
                    seed,
                    sim,
                    contact_checks: true,
                    preset,
                    double_support,
                    clock: None,
                    // Set on the model itself above.
                    persistence: None,
                };
                let h = if double_support {
                    let g = biped_lab::two_domain::bundled_gait(subject).unwrap();
                    run_double_support_with(&g, Some(&model), &spec).unwrap()
                } else {
                    let g = preset.gait(subject).unwrap();
                    run_with(&g, Some(&model), &spec).unwrap()
                };
                if let Some(step) = h.falls {
                    eprintln!(
                        "{} seed {seed} sim {sim}: fell at step {step}: {}",
                        subject.name(),
                        h.fall_reason.clone().unwrap_or_default()
                    );
                }
                rows.push(h);
            }
        }
        let m = |name: &str| median(rows.iter().map(|h| value(h, name)).collect());
        let falls = rows.iter().filter(|h| h.falls.is_some()).count();
        println!(
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} | {:.2} | {falls}/{} |",
            subject.name(),
            m("stride_time_dfa_alpha"),
            m("stride_time_lag1"),
            m("stride_length_dfa_alpha"),
            m("stride_length_lag1"),
            m("stride_speed_dfa_alpha"),
            m("stride_speed_lag1"),
            m("stride_time_cv_percent"),
            m("hip_sd_deg"),
            m("knee_sd_deg"),
            rows.len()
        );
    }
}

/// Table I's cell of `version` with `persistence`: walks that complete 100 steps, per subject.
fn table1(preset: Preset, version: Version, persistence: Option<Persistence>) {
    use biped_variability::walk::{WalkSettings, WalkSpec, study_stream, walk};
    let settings = preset.walk().unwrap().apply(WalkSettings::default());
    println!(
        "persistence {persistence:?}: Table I of the {} preset, version {version}, seeds 1-5 x 30 walks x 100 steps",
        preset.name()
    );
    let mut all = (0, 0);
    for subject in Subject::ALL {
        let gait = preset.gait(subject).unwrap();
        let mut model = preset.model(version).unwrap();
        model.persistence = persistence;
        let mut done = 0;
        for seed in 1..=5 {
            for sim in 0..30 {
                let spec = WalkSpec::new(&gait, Some(&model), 100)
                    .stream(seed, study_stream(subject, sim))
                    .settings(settings);
                if walk(&spec).record.steps.len() == 100 {
                    done += 1;
                }
            }
        }
        println!("{}: {done}/150", subject.name());
        all = (all.0 + done, all.1 + 150);
    }
    println!(
        "all: {}/{} ({:.1} %)",
        all.0,
        all.1,
        100.0 * all.0 as f64 / all.1 as f64
    );
}
