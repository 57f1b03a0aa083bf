//! Design the two-domain periodic gait (double support, then single support) of one subject
//! and print what it gives: `cargo run --release -p biped-control --example
//! design_double_support -- average`.

use biped_control::human::design::double_support::{DoubleSupportSettings, TwoDomainProblem};
use biped_control::human::design_settings::DesignSettings;
use biped_control::human::reference::ReferenceSet;
use biped_control::human::targets::SubjectTargets;
use biped_model::{Human6, Model, Subject};

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "average".into());
    let subject: Subject = name.parse().expect("slow, average or fast");
    let model = Human6::for_subject(subject);
    let problem = TwoDomainProblem::new(
        &model,
        SubjectTargets::for_subject(subject),
        ReferenceSet::dorschky_p01(),
        DesignSettings::default(),
        {
            let mut d = DoubleSupportSettings::default();
            let env = |k: &str, v: f64| {
                std::env::var(k)
                    .ok()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(v)
            };
            d.fraction_tolerance = env("FRACTION_TOL", d.fraction_tolerance);
            d.lift_off_scale = env("LIFT_OFF_SCALE", d.lift_off_scale);
            d.grf_scale = env("GRF_SCALE", d.grf_scale);
            d.fraction = env("FRACTION", d.fraction);
            d
        },
    );
    let x0 = problem.initial();
    match problem.evaluate(&x0) {
        Ok(g) => {
            println!(
                "initial: period {:.3} s, DS fraction {:.3}, speed {:.3}",
                g.step_period(),
                g.double_support_fraction(),
                g.speed
            );
            for s in g.samples.iter().take(10) {
                println!(
                    "  t {:.4} lead {:.3} other {:.3}",
                    s.t,
                    s.stance_force.y / (model.total_mass() * 9.81),
                    s.other_force.y / (model.total_mass() * 9.81)
                );
            }
            if std::env::var("ONLY_INITIAL").is_ok() {
                return;
            }
        }
        Err(e) => println!("initial guess infeasible: {e}"),
    }
    let r0 = problem.residuals(&x0);
    println!("initial cost {:.3e}", r0.norm_squared());
    let (gait, x, cost) = problem
        .solve(&mut |i, c| {
            if i % 10 == 0 {
                eprintln!("iteration {i}: cost {c:.4e}");
            }
        })
        .expect("a gait");
    let w = model.total_mass() * 9.81;
    println!(
        "cost {cost:.4e}: period {:.4} s, speed {:.4} m/s, DS fraction {:.4}, lift-off accel {:.3}",
        gait.step_period(),
        gait.speed,
        gait.double_support_fraction(),
        gait.lift_off_acceleration
    );
    println!(
        "impulses lead {:?} trail {:?}",
        gait.impulses.0.as_slice(),
        gait.impulses.1.as_slice()
    );
    let r = problem.residuals(&x);
    let names = [
        "fit hip/knee",
        "fit hip/knee",
        "fit hip/knee",
        "fit hip/knee",
        "fit ankle",
        "fit ankle",
        "torque",
        "torque",
        "torque",
        "torque",
        "torque",
        "normal",
        "friction",
        "trailing normal",
        "clearance",
        "grf stance",
        "grf other",
        "leg peak",
        "total peak",
    ];
    let mut groups = std::collections::BTreeMap::<&str, f64>::new();
    let per = names.len();
    let samples = gait.samples.len();
    for i in 0..samples * per {
        *groups.entry(names[i % per]).or_default() += r[i] * r[i];
    }
    let globals = [
        "speed",
        "period",
        "fraction",
        "lift-off force",
        "lift-off accel",
        "lead impulse",
        "trail impulse",
        "trail impulse friction",
    ];
    for (j, g) in globals.iter().enumerate() {
        groups.insert(g, r[samples * per + j].powi(2));
    }
    for (g, v) in &groups {
        println!("{g:>24}: {v:.3e}");
    }
    for s in &gait.samples {
        println!(
            "t {:.3} {} lead {:.3} other {:.3} BW h {:.4} q {:?}",
            s.t,
            if s.double_support { "DS" } else { "SS" },
            s.stance_force.y / w,
            s.other_force.y / w,
            s.swing_height,
            s.q.iter()
                .map(|v| (v.to_degrees() * 10.0).round() / 10.0)
                .collect::<Vec<_>>()
        );
    }
}
