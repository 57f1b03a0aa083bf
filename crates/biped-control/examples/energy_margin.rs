//! The push-off question (docs/foot.md, "Fall direction"): how does the next step's start
//! depend on when this step's touchdown comes? For a single-support gait designed on each foot
//! (the round foot with its objective, the heel-to-toe foot with
//! `heel_toe_design_settings`), the touchdown
//! is forced at phase s⁻ in [0.95, 1] on the periodic step's zero dynamics, the impact and
//! relabelling map gives the next step's start, and its kinetic energy T⁺ and energy margin are
//! printed relative to the periodic ones:
//!
//! `cargo run --release -p biped-control --example energy_margin -- [SUBJECT]`
//!
//! The paper's fall mechanism for version 2 needs an early touchdown to start the next step
//! with *less* energy (dT⁺/ds⁻ > 0); a step that starts with more speeds up and falls forward.

use biped_control::human::design::{Problem, heel_toe_design_settings};
use biped_control::human::design_settings::DesignSettings;
use biped_control::human::targets::SubjectTargets;
use biped_control::hzd::controller::Actuators;
use biped_control::hzd::zero_dynamics::ForcedTouchdowns;
use biped_model::{HeelToe, Human6, Model, Subject};

/// Phases of the forced touchdown.
const PHASES: [f64; 6] = [0.95, 0.96, 0.97, 0.98, 0.99, 1.0];

fn main() {
    let subject: Subject = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "average".into())
        .parse()
        .expect("slow, average or fast");
    let round = DesignSettings {
        max_iterations: 400,
        ..DesignSettings::default()
    };
    println!(
        "{}: next step's start after a touchdown forced at s⁻ (T⁺ and margin relative to s⁻ = 1)",
        subject.name()
    );
    report("round", &Human6::for_subject(subject), subject, &round);
    report(
        "heel-toe",
        &HeelToe::for_subject(subject),
        subject,
        &heel_toe_design_settings(),
    );
}

fn report<M: Model<6, 8>>(name: &str, model: &M, subject: Subject, settings: &DesignSettings) {
    let targets = SubjectTargets::for_subject(subject);
    let problem = Problem::new(model, targets, settings.reference.set(), *settings);
    let designed = match problem.solve() {
        Ok(d) => d,
        Err(e) => {
            println!("{name}: design failed: {e}");
            return;
        }
    };
    let g = &designed.gait;
    println!(
        "{name}: speed {:.3} m/s, step {:.3} s, restricted eigenvalue {:.3}",
        designed.speed, g.step_period, g.eigenvalue
    );
    let actuators = Actuators::human6();
    let Ok(forced) = ForcedTouchdowns::new(model, &actuators, &g.shape, &g.q_minus, g.z_star)
    else {
        println!("{name}: no zero dynamics");
        return;
    };
    let rows: Vec<_> = PHASES
        .iter()
        .map(|&s| (s, forced.at(s).map(|f| (f.kinetic_energy, f.margin))))
        .collect();
    let Some((_, Some((t_ref, m_ref)))) = rows.last().copied() else {
        println!("{name}: no nominal start");
        return;
    };
    for (s, r) in &rows {
        match r {
            Some((t, m)) => println!(
                "  s⁻ {s:.2}: T⁺ {:.4} of nominal, margin {m:.3} ({:+.3})",
                t / t_ref,
                m - m_ref
            ),
            None => println!("  s⁻ {s:.2}: no state"),
        }
    }
    // Relative slopes per unit s⁻ over [0.95, 1].
    if let (Some((t0, m0)), Some((t1, m1))) = (rows[0].1, rows[rows.len() - 1].1) {
        let ds = PHASES[PHASES.len() - 1] - PHASES[0];
        println!(
            "  d(T⁺/T⁺nom)/ds⁻ = {:+.2}, d(margin)/ds⁻ = {:+.2}",
            (t1 - t0) / t_ref / ds,
            (m1 - m0) / ds
        );
    }
}
