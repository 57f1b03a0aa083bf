//! Design one subject's periodic single-support gait on the heel-to-toe foot (docs/foot.md)
//! with the round foot's written design objective under `heel_toe_design_settings`, confirm it on the full model and print what
//! the foot does: the fits against Dorschky P01, where the stance foot is on each arc (heel-off),
//! the stance ankle's extremes and push-off work, the fixed point's eigenvalues:
//!
//! `cargo run --release -p biped-control --example design_heel_toe -- [SUBJECT] [double] [KEY=VALUE ...]`
//!
//! With `double`, the two-domain gait (a finite double support, docs/double-support.md) with
//! the two-domain design's settings.
//!
//! Each `KEY=VALUE` overrides one design setting: `ankle_fit_weight`, `fit_scale_deg`,
//! `torque_scale`, `max_eigenvalue`, `min_push_off_work` \[J/kg\], `max_iterations`, `foot_pitch_weight`, `speed_tolerance`, `period_tolerance`, `early_clearance_until`, and of the
//! sole (docs/foot.md): `heel_radius`, `mid_radius`, `toe_radius`, `flat_contact_forward` \[m\],
//! `heel_junction_deg`, `toe_junction_deg`, `flat_pitch_deg`.

use biped_control::human::design::heel_toe::{HeelToeGait, heel_toe_gait_on};
use biped_control::human::design::two_domain::{
    ConfirmedTwoDomain, DoubleSupportSettings, design_two_domain_on, two_domain_design_settings,
};
use biped_control::human::design::{confirm_options, heel_toe_design_settings};
use biped_control::human::design_settings::DesignSettings;
use biped_control::human::targets::SubjectTargets;
use biped_model::{Arc, HeelToe, SoleDesign, Subject};

fn main() {
    let mut args = std::env::args().skip(1);
    let subject: Subject = args
        .next()
        .unwrap_or_else(|| "average".into())
        .parse()
        .expect("slow, average or fast");
    let mut args = args.peekable();
    let double = args.next_if(|a| a == "double").is_some();
    let mut settings = if double {
        two_domain_design_settings()
    } else {
        heel_toe_design_settings()
    };
    let rest: Vec<String> = args.collect();
    let mut sole = SoleDesign::for_height(subject.height());
    for arg in rest {
        let Some((key, value)) = arg.split_once('=') else {
            eprintln!("`{arg}`: expected KEY=VALUE");
            std::process::exit(2);
        };
        let Ok(v) = value.parse::<f64>() else {
            eprintln!("`{arg}`: the value is not a number");
            std::process::exit(2);
        };
        match key {
            "ankle_fit_weight" => settings.ankle_fit_weight = v,
            "fit_scale_deg" => settings.fit_scale = v.to_radians(),
            "torque_scale" => settings.torque_scale = v,
            "max_eigenvalue" => settings.max_eigenvalue = v,
            "min_push_off_work" => settings.min_push_off_work = Some(v),
            "max_iterations" => settings.max_iterations = v as usize,
            "foot_pitch_weight" => settings.foot_pitch_weight = Some(v),
            "speed_tolerance" => settings.speed_tolerance = v,
            "early_clearance_until" => settings.early_clearance_until = Some(v),
            "period_tolerance" => settings.period_tolerance = v,
            "heel_radius" => sole.heel_radius = v,
            "mid_radius" => sole.mid_radius = v,
            "toe_radius" => sole.toe_radius = v,
            "heel_junction_deg" => sole.heel_junction = v.to_radians(),
            "toe_junction_deg" => sole.toe_junction = v.to_radians(),
            "flat_pitch_deg" => sole.flat_pitch = v.to_radians(),
            "flat_contact_forward" => sole.flat_contact_forward = v,
            _ => {
                eprintln!("`{key}`: unknown setting");
                std::process::exit(2);
            }
        }
    }
    let model = HeelToe::with_design(subject.height(), subject.mass(), &sole).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    if double {
        two_domain(subject, model, &settings);
        return;
    }
    let started = std::time::Instant::now();
    let flat = model.sole().heel_junction() - sole.heel_junction;
    let HeelToeGait {
        gait,
        designed,
        stats: t,
    } = heel_toe_gait_on(subject, model, &settings).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1);
    });
    println!(
        "{}: designed and confirmed in {:.1} s, {} iterations, cost {:.3}",
        subject.name(),
        started.elapsed().as_secs_f64(),
        designed.iterations,
        designed.cost
    );
    println!(
        "speed {:.4} m/s (target {:.4}), stride period {:.4} s (target {:.4}), step length {:.4} m",
        t.speed, t.target_speed, t.stride_period, t.target_stride_period, designed.step_length
    );
    // The stance foot's pitch from flat, model against the reference, every 5 % of the cycle
    // (one step = the stance half of a stride in the instantaneous double support).
    let g = &designed.gait;
    let targets = SubjectTargets::for_subject(subject);
    let reference = settings.reference.set();
    let mut schedule = Vec::new();
    for k in 0..=10 {
        let p = k as f64 / 10.0;
        let smp = &g.samples[((g.samples.len() - 1) as f64 * p).round() as usize];
        let tg = reference
            .step_targets(targets.speed_class, smp.t / g.step_period)
            .to_q();
        let pitch = HeelToe::stance_pitch(&smp.q) - flat;
        let adult = tg[0] + tg[2] + tg[4] - flat;
        schedule.push(format!(
            "{:.0}%: {:+.1}/{:+.1}",
            50.0 * smp.t / g.step_period,
            pitch.to_degrees(),
            adult.to_degrees()
        ));
    }
    println!(
        "stance foot pitch from flat, model/adult [deg]: {}",
        schedule.join(", ")
    );
    let pct = |p: Option<f64>| p.map_or("never".to_string(), |p| format!("{p:.0}"));
    println!(
        "fit RMS: hip/knee {:.2} deg, ankles {:.2} deg (P01)",
        t.fit_rms_deg, t.ankle_fit_rms_deg
    );
    println!(
        "stance foot: flat from {} %, heel-off {} % of the cycle; stance ankle {:.1} deg at {:.0} %, {:.1} deg at {:.0} %",
        pct(t.flat_from_percent),
        pct(t.heel_off_percent),
        t.ankle_peak_dorsiflexion_deg,
        t.ankle_peak_dorsiflexion_percent,
        t.ankle_peak_plantarflexion_deg,
        t.ankle_peak_plantarflexion_percent
    );
    println!(
        "stance ankle positive work {:.3} J/kg per step; restricted eigenvalue {:.3}; full-order step {:.4} s, largest |eigenvalue| {:.3}",
        t.ankle_positive_work_j_per_kg,
        t.restricted_eigenvalue,
        gait.step_period(),
        t.spectral_radius
    );
}

/// Design and confirm the two-domain gait on the heel-to-toe foot and print its cycle.
fn two_domain(subject: Subject, model: HeelToe, settings: &DesignSettings) {
    let started = std::time::Instant::now();
    let confirmed = design_two_domain_on(
        subject,
        model.clone(),
        settings,
        &DoubleSupportSettings::default(),
    );
    let ConfirmedTwoDomain {
        gait,
        step,
        eigenvalues,
        stats,
        cost,
    } = match confirmed {
        Ok(c) => c,
        Err(e) => {
            eprintln!("two-domain design failed: {e}");
            std::process::exit(1);
        }
    };
    let targets = SubjectTargets::for_subject(subject);
    println!(
        "{} (two domains): designed and confirmed in {:.1} s, cost {cost:.3}",
        subject.name(),
        started.elapsed().as_secs_f64()
    );
    println!(
        "speed {:.4} m/s (target {:.4}), stride period {:.4} s (target {:.4}), double support {:.1} % of the cycle",
        step.speed(),
        targets.speed,
        2.0 * step.duration(),
        targets.stride_period,
        100.0 * stats.double_support_fraction
    );
    println!(
        "fit RMS: hip/knee {:.2} deg, ankles {:.2} deg; toe-off {:.1} %; GRF per leg peak {:.2} BW, valley {:.2} BW",
        stats.fit_rms_deg,
        stats.ankle_fit_rms_deg,
        stats.toe_off_percent,
        stats.grf_peak_per_leg_bw,
        stats.grf_valley_per_leg_bw
    );
    println!(
        "largest |eigenvalue| {:.3}",
        eigenvalues.first().map_or(f64::NAN, |e| e.modulus())
    );
    // One leg over a stride: stance in this step (0-50 %), trailing in the next double support.
    let opts = confirm_options().step;
    if let Ok((_, samples)) = gait.sample_cycle(200, &opts) {
        let period = step.duration();
        let mut heel_off = None;
        let (mut min_a, mut min_at) = (f64::MAX, 0.0);
        for s in &samples {
            let pct = 50.0 * s.t / period;
            let stance_arc = model.arcs(&s.q).0;
            if stance_arc == Arc::Toe && heel_off.is_none() && pct > 10.0 {
                heel_off = Some(pct);
            }
            // The trailing ankle in double support is the next step's q6 (50-62 %).
            let (a, at) = if s.domain == biped_hybrid::WalkingDomain::DoubleSupport {
                (s.q[5].to_degrees(), 50.0 + pct)
            } else {
                (s.q[4].to_degrees(), pct)
            };
            if a < min_a {
                (min_a, min_at) = (a, at);
            }
        }
        println!(
            "stance foot heel-off {} %; ankle's deepest plantarflexion {min_a:.1} deg at {min_at:.0} %",
            heel_off.map_or("never".into(), |p| format!("{p:.0}"))
        );
    }
}
