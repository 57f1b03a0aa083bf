//! Design one subject's two-domain periodic gait (double support, then single support),
//! confirm it on the full model and print what its cycle gives, from the library
//! (`biped gait design --double-support` writes the gait files):
//!
//! `cargo run --release -p biped-control --example design_double_support -- [SUBJECT]`

use biped_control::human::design::double_support::{
    DoubleSupportSettings, design_two_domain, two_domain_design_settings,
};
use biped_model::Subject;

fn main() {
    let subject: Subject = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "average".into())
        .parse()
        .expect("slow, average or fast");
    let started = std::time::Instant::now();
    let fixture = match design_two_domain(
        subject,
        &two_domain_design_settings(),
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
        "{subject}: {:.1} s; period {:.4} s, speed {:.4} m/s, double support {:.3} of the stride, \
         toe-off {:.1} %, per-leg peak {:.3} BW, valley {:.3} BW, total peak {:.3} BW, fit {:.2}°, \
         ankle {:.2}°, eigenvalue {:.3}",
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
    );
}
