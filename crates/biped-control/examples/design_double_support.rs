//! Design one subject's two-domain periodic gait (double support, then single support),
//! confirm it on the full model and print what its cycle gives, from the library
//! (`biped gait design --double-support` writes the gait files):
//!
//! `cargo run --release -p biped-control --example design_double_support -- [SUBJECT] [KEY=VALUE ...]`
//!
//! Each `KEY=VALUE` overrides one design setting, so that what a bound costs the fit can be
//! measured (docs/double-support.md, "What the fit costs"): `max_leg_force`,
//! `max_total_force`, `min_valley`, `min_leading_force`, `min_touchdown_descent`,
//! `min_lift_off_acceleration`, `grf_scale` (double support's settings), `fit_scale_deg`,
//! `ankle_fit_weight`, `torque_scale`, `max_eigenvalue` (the design's).

use biped_control::human::design::two_domain::{
    DoubleSupportSettings, design_two_domain, two_domain_design_settings,
};
use biped_model::Subject;

fn main() {
    let mut args = std::env::args().skip(1);
    let subject: Subject = args
        .next()
        .unwrap_or_else(|| "average".into())
        .parse()
        .expect("slow, average or fast");
    let mut settings = two_domain_design_settings();
    let mut double = DoubleSupportSettings::default();
    for arg in args {
        let Some((key, value)) = arg.split_once('=') else {
            eprintln!("`{arg}`: expected KEY=VALUE");
            std::process::exit(2);
        };
        let Ok(v) = value.parse::<f64>() else {
            eprintln!("`{arg}`: the value is not a number");
            std::process::exit(2);
        };
        match key {
            "max_leg_force" => double.max_leg_force = v,
            "max_total_force" => double.max_total_force = v,
            "min_valley" => double.min_valley = v,
            "min_leading_force" => double.min_leading_force = v,
            "min_touchdown_descent" => double.min_touchdown_descent = v,
            "min_lift_off_acceleration" => double.min_lift_off_acceleration = v,
            "grf_scale" => double.grf_scale = v,
            "fit_scale_deg" => settings.fit_scale = v.to_radians(),
            "ankle_fit_weight" => settings.ankle_fit_weight = v,
            "torque_scale" => settings.torque_scale = v,
            "max_eigenvalue" => settings.max_eigenvalue = v,
            _ => {
                eprintln!("unknown setting `{key}` (see the example's header for the keys)");
                std::process::exit(2);
            }
        }
    }
    let started = std::time::Instant::now();
    let fixture = match design_two_domain(subject, &settings, &double) {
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
