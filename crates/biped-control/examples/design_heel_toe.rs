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

use biped_control::human::design::two_domain::{
    ConfirmedTwoDomain, DoubleSupportSettings, design_two_domain_on, two_domain_design_settings,
};
use biped_control::human::design::{Problem, confirm_options, heel_toe_design_settings};
use biped_control::human::design_settings::DesignSettings;
use biped_control::human::targets::SubjectTargets;
use biped_control::hzd::controller::{Actuators, Controller, Feedback};
use biped_control::hzd::motion::MeanMotion;
use biped_hybrid::periodic::find_periodic_orbit;
use biped_model::{Arc, HeelToe, Model, SoleDesign, Subject};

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
    let targets = SubjectTargets::for_subject(subject);
    let reference = settings.reference.set();
    let problem = Problem::new(&model, targets, reference, settings);
    let started = std::time::Instant::now();
    let mut last = nalgebra::DVector::<f64>::zeros(0);
    let designed = problem
        .solve_observed(&mut |i, cost, r| {
            eprintln!("iteration {i}: cost {cost:.4}");
            last = r.clone();
        })
        .unwrap_or_else(|e| {
            eprintln!("design failed: {e}");
            std::process::exit(1);
        });
    let g = &designed.gait;
    // Where the cost is, by residual group (the layout of Problem::residuals).
    let n = settings.samples;
    let groups = [
        ("periodicity, stall", 2),
        ("fit", 6 * n),
        ("speed, period", 2),
        ("torque", 5 * n),
        ("clearance, normal, friction", 3 * n),
        ("impact", 3),
        ("eigenvalue", 1),
        ("late touchdown", 2),
    ];
    let mut at = 0;
    let mut parts = Vec::new();
    for (name, len) in groups {
        if at + len <= last.len() {
            let sq: f64 = last.rows(at, len).iter().map(|v| v * v).sum();
            parts.push(format!("{name} {:.1}", 0.5 * sq));
        }
        at += len;
    }
    println!("cost by group: {}", parts.join(", "));
    println!(
        "{}: designed in {:.1} s, {} iterations, cost {:.3}",
        subject.name(),
        started.elapsed().as_secs_f64(),
        designed.iterations,
        designed.cost
    );
    println!(
        "speed {:.4} m/s (target {:.4}), stride period {:.4} s (target {:.4}), step length {:.4} m",
        designed.speed,
        targets.speed,
        2.0 * g.step_period,
        targets.stride_period,
        designed.step_length
    );
    // Fits and the stance foot's arcs along the step (one step = the stance half of a stride
    // in the instantaneous double support: gait-cycle % = 50 · t / T).
    let (mut hip_knee, mut ankle, mut count) = (0.0, 0.0, 0.0);
    let mut heel_off = None;
    let mut flat_from = None;
    let (mut min_ankle, mut min_at, mut max_ankle, mut max_at) = (f64::MAX, 0.0, f64::MIN, 0.0);
    let mut work = 0.0;
    for w in g.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let power = |s: &biped_control::hzd::zero_dynamics::GaitSample<6, 5>| s.u[3] * s.dq[4];
        work += (0.5 * (power(a) + power(b)) * (b.t - a.t)).max(0.0);
    }
    for smp in &g.samples {
        let p = smp.t / g.step_period;
        let tg = reference.step_targets(targets.speed_class, p).to_q();
        let q = smp.q;
        for (m, t) in [
            (q[0], tg[0]),
            (q[0] + q[1], tg[0] + tg[1]),
            (q[2], tg[2]),
            (q[3], tg[3]),
        ] {
            hip_knee += (m - t).powi(2);
        }
        ankle += (q[4] - tg[4]).powi(2) + (q[5] - tg[5]).powi(2);
        count += 1.0;
        let pct = 50.0 * p;
        let arc = model.arcs(&q).0;
        if arc == Arc::Mid && flat_from.is_none() {
            flat_from = Some(pct);
        }
        if arc == Arc::Toe && heel_off.is_none() {
            heel_off = Some(pct);
        }
        let a = q[4].to_degrees();
        if a < min_ankle {
            (min_ankle, min_at) = (a, pct);
        }
        if a > max_ankle {
            (max_ankle, max_at) = (a, pct);
        }
    }
    // The stance foot's pitch from flat, model against the reference, every 5 % of the cycle.
    let flat = model.sole().heel_junction() - sole.heel_junction;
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
    println!(
        "fit RMS: hip/knee {:.2} deg, ankles {:.2} deg (P01)",
        (hip_knee / (4.0 * count)).sqrt().to_degrees(),
        (ankle / (2.0 * count)).sqrt().to_degrees()
    );
    println!(
        "stance foot: flat from {} %, heel-off {} % of the cycle; stance ankle {max_ankle:.1} deg at {max_at:.0} %, {min_ankle:.1} deg at {min_at:.0} %",
        flat_from.map_or("never".into(), |p| format!("{p:.0}")),
        heel_off.map_or("never".into(), |p| format!("{p:.0}")),
    );
    println!(
        "stance ankle positive work {:.3} J/kg per step; restricted eigenvalue {:.3}",
        work / model.total_mass(),
        g.eigenvalue
    );
    let shape = g.shape;
    let mut controller = Controller::new(
        &model,
        MeanMotion::new(shape.motion),
        shape.phase(),
        Actuators::human6(),
        Feedback::default(),
    );
    match find_periodic_orbit::<_, _, 6, 8, 12>(
        &model,
        &mut controller,
        &g.q_plus,
        &g.dq_plus,
        &confirm_options(),
    ) {
        Ok(orbit) => println!(
            "full-order fixed point: speed {:.4} m/s, step {:.4} s, largest |eigenvalue| {:.3}",
            orbit.speed(),
            orbit.step_period(),
            orbit.spectral_radius()
        ),
        Err(e) => println!("full-order confirmation failed: {e}"),
    }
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
