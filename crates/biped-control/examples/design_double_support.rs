//! Design the two-domain periodic gaits (double support, then single support), confirm them on
//! the full model and print what their cycles give; with `--out DIR`, write their gait files
//! to `DIR/double_support/` (`biped gait design --double-support` does the same):
//!
//! `cargo run --release -p biped-control --example design_double_support -- [SUBJECT] [--out DIR]`

use biped_control::human::design::double_support::{DoubleSupportSettings, design_two_domain};
use biped_control::human::design_settings::DesignSettings;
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
        let fixture = match design_two_domain(
            subject,
            &DesignSettings::default(),
            &DoubleSupportSettings::default(),
        ) {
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
