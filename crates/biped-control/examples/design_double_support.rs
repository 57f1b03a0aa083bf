//! Design the two-domain periodic gaits (double support, then single support), confirm them on
//! the full model and print what their cycles give; with `--out DIR`, write their gait files
//! to `DIR/double_support/` (`biped gait design --double-support` does the same):
//!
//! `cargo run --release -p biped-control --example design_double_support -- [SUBJECT] [--out DIR]`

use biped_control::human::design::double_support::{
    DoubleSupportSettings, design_two_domain, two_domain_design_settings,
};
use biped_model::Subject;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = args
        .iter()
        .position(|a| a == "--out")
        .map(|i| std::path::PathBuf::from(&args[i + 1]));
    let subjects: Vec<Subject> = match args.first().filter(|a| !a.starts_with("--")) {
        Some(name) => vec![name.parse().expect("slow, average or fast")],
        None => Subject::ALL.to_vec(),
    };
    for subject in subjects {
        let started = std::time::Instant::now();
        // Overrides for experiments: DESIGN_<FIELD>=value.
        let env = |k: &str, v: f64| {
            std::env::var(format!("DESIGN_{k}"))
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(v)
        };
        let mut settings = two_domain_design_settings();
        settings.ankle_fit_weight = env("ANKLE_FIT_WEIGHT", settings.ankle_fit_weight);
        settings.torque_scale = env("TORQUE_SCALE", settings.torque_scale);
        settings.fit_scale = env("FIT_SCALE_DEG", settings.fit_scale.to_degrees()).to_radians();
        settings.max_iterations = env("MAX_ITERATIONS", settings.max_iterations as f64) as usize;
        let mut double = DoubleSupportSettings::default();
        double.grf_scale = env("GRF_SCALE", double.grf_scale);
        let fixture = match design_two_domain(subject, &settings, &double) {
            Ok(f) => f,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        };
        let s = &fixture.stats;
        println!(
            "{subject}: {:.1} s; period {:.4} s, speed {:.4} m/s, double support {:.3} of the stride, toe-off {:.1} %, \
             per-leg peak {:.3} BW, valley {:.3} BW, total peak {:.3} BW, fit {:.2}°, ankle {:.2}°, eigenvalue {:.3}, cost {:.1}",
            started.elapsed().as_secs_f64(),
            fixture.step_period,
            fixture.speed,
            s.double_support_fraction,
            s.toe_off_percent,
            s.grf_peak_per_leg_bw,
            s.grf_valley_per_leg_bw,
            s.grf_peak_total_bw,
            s.fit_rms_deg,
            s.ankle_fit_rms_deg,
            fixture.restricted_eigenvalue,
            fixture.cost,
        );
        if std::env::var("DEBUG_FIT").is_ok() {
            use biped_control::human::reference::ReferenceSet;
            let gait = fixture.gait().unwrap();
            let (_, samples) = gait
                .sample_cycle(20, &biped_hybrid::step::StepOptions::default())
                .unwrap();
            let reference = ReferenceSet::dorschky_p01();
            let class =
                biped_control::human::targets::SubjectTargets::for_subject(subject).speed_class;
            for smp in &samples {
                let p = smp.t / fixture.step_period;
                let t = reference.step_targets(class, p);
                let q = smp.q;
                println!(
                    "p {:.2} {:?}: err st hip {:+.1} sw hip {:+.1} st knee {:+.1} sw knee {:+.1} st ank {:+.1} sw ank {:+.1}",
                    p,
                    smp.domain,
                    (q[0] - t.stance_hip).to_degrees(),
                    (q[0] + q[1] - t.swing_hip).to_degrees(),
                    (q[2] - t.stance_knee).to_degrees(),
                    (q[3] - t.swing_knee).to_degrees(),
                    (q[4] - t.stance_ankle).to_degrees(),
                    (q[5] - t.swing_ankle).to_degrees()
                );
            }
        }
        if let Some(dir) = &out {
            let dir = dir.join("double_support");
            std::fs::create_dir_all(&dir).expect("create the output folder");
            let path = dir.join(format!("{}.json", subject.name()));
            let text = serde_json::to_string_pretty(&fixture).expect("a gait file serialises");
            std::fs::write(&path, text + "\n").expect("write the gait file");
            println!("wrote {}", path.display());
        }
    }
}
