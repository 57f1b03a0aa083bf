//! Tunes the bundled `thigh-phase` and `osl-fsm-tuned` controllers for this model and writes
//! their files (docs/prosthesis.md, "Tuned controllers"): `cargo run --release -p
//! biped-prosthesis --example tune [OUT_DIR]` (default `fixtures/prosthesis`).
//!
//! 1. The oracle's walk of the average subject's periodic gait is recorded at 200 Hz (what the
//!    prosthetic leg's sensors read, and the intact torques on its knee and ankle).
//! 2. The free terms are fitted to it by least squares: the thigh-phase controller's reference
//!    angles and feedforward torques over its phase; the state machine's impedances in each of
//!    its states, for each candidate of the two transitions the grid varies.
//! 3. The gains the fit cannot fix (zero on the intact orbit) are chosen on a grid by the
//!    written objective, lexicographic: the most of the six walks (three subjects, the
//!    prosthesis first in stance and first in swing) completing 100 periodic steps at 200 Hz
//!    within the OSL's limits; then the largest least number of steps among them; then the
//!    most steps in all; then the smallest peak torque.

use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_prosthesis::{
    Device, DeviceController, LegRole, OslFsm, ThighPhase, Transitions, fit_fsm, fit_thigh_phase,
    intact_trace, walk,
};
use biped_variability::WalkSpec;
use std::path::PathBuf;

const STEPS: usize = 100;
const RATE_HZ: f64 = 200.0;
const HARMONICS: usize = 16;

/// Steps completed by each of the six walks, and the largest applied torque.
fn screen<K: DeviceController + Clone>(c: &K, gaits: &[Gait]) -> (Vec<usize>, f64) {
    let mut steps = Vec::new();
    let mut peak: f64 = 0.0;
    for gait in gaits {
        for role in [LegRole::Stance, LegRole::Swing] {
            let mut d = Device::new(c);
            d.first_role = role;
            let w = walk(&WalkSpec::new(gait, None, STEPS), &d).expect("a checked device");
            steps.push(w.walk.record.steps.len());
            for s in &w.device_steps {
                peak = peak.max(s.device_peak_torque_nm[0].max(s.device_peak_torque_nm[1]));
            }
        }
    }
    (steps, peak)
}

/// The objective's key: larger is better.
fn key(steps: &[usize], peak: f64) -> (usize, usize, usize, i64) {
    (
        steps.iter().filter(|&&n| n == STEPS).count(),
        steps.iter().copied().min().unwrap_or(0),
        steps.iter().sum(),
        -(peak * 1000.0) as i64,
    )
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("fixtures/prosthesis"));
    let gaits: Vec<Gait> = Subject::ALL
        .iter()
        .map(|&s| Gait::bundled(s).expect("bundled gait"))
        .collect();
    let trace = intact_trace(&WalkSpec::new(&gaits[1], None, 8), RATE_HZ).expect("the oracle");

    // The thigh phase-variable controller: stiffness and damping, the same at both joints.
    let mut best: Option<((usize, usize, usize, i64), ThighPhase, Vec<usize>, f64)> = None;
    for k in [0.0, 25.0, 50.0, 100.0, 200.0, 400.0, 800.0] {
        for b in [0.0, 1.0, 2.0, 3.0, 5.0, 10.0] {
            let c = fit_thigh_phase(&trace, HARMONICS, [k, b], [k, b]);
            let (steps, peak) = screen(&c, &gaits);
            println!("thigh-phase K {k:5.0} B {b:4.1}: steps {steps:?}, peak {peak:.0} N·m");
            let score = key(&steps, peak);
            if best.as_ref().is_none_or(|b| score > b.0) {
                best = Some((score, c, steps, peak));
            }
        }
    }
    let (_, phase, phase_steps, phase_peak) = best.expect("a grid");

    // The state machine: the published transitions, with the two that this model's stride may
    // need moved put on the grid too (the published values first): late stance on the ankle's
    // dorsiflexion (this model's stance ankle peaks at 30–33°), and early stance on the knee's
    // extension (this model's swing knee passes 30° a tenth of a second before the heel
    // strike; 0 turns it off). Each state's impedances fitted to the trace, their stiffness and
    // damping then scaled on the grid.
    let published = |late_stance_ankle_deg: f64, early_stance_knee_deg: f64| Transitions {
        late_stance_load_bw: 0.25,
        late_stance_ankle_deg,
        early_swing_load_bw: 0.15,
        late_swing_knee_deg: 50.0,
        late_swing_knee_velocity_deg_s: 3.0,
        early_stance_load_bw: 0.4,
        early_stance_knee_deg,
    };
    let mut best: Option<((usize, usize, usize, i64), OslFsm, Vec<usize>, f64)> = None;
    for ankle in [6.0, 10.0, 15.0, 20.0, 25.0] {
        for knee in [30.0, 0.0] {
            let fitted = fit_fsm(&trace, published(ankle, knee), 0.0);
            for mk in [0.5, 1.0, 2.0, 4.0] {
                for mb in [0.5, 1.0, 2.0, 4.0] {
                    let mut c = fitted.clone();
                    c.name = "osl-fsm-tuned".to_string();
                    for s in [
                        &mut c.early_stance,
                        &mut c.late_stance,
                        &mut c.early_swing,
                        &mut c.late_swing,
                    ] {
                        for z in [&mut s.knee, &mut s.ankle] {
                            z.stiffness_nm_per_rad *= mk;
                            z.damping_nm_s_per_rad *= mb;
                        }
                    }
                    let (steps, peak) = screen(&c, &gaits);
                    println!(
                        "osl-fsm-tuned ankle {ankle}° knee {knee}° K x{mk} B x{mb}: steps {steps:?}, peak {peak:.0} N·m"
                    );
                    let score = key(&steps, peak);
                    if best.as_ref().is_none_or(|b| score > b.0) {
                        best = Some((score, c, steps, peak));
                    }
                }
            }
        }
    }
    let (_, fsm, fsm_steps, fsm_peak) = best.expect("a grid");

    let header = |name: &str, steps: &[usize], peak: f64| {
        format!(
            "# The `{name}` device controller, written by `cargo run --release -p biped-prosthesis --example tune`\n\
             # (docs/prosthesis.md, \"Tuned controllers\"): fitted to the oracle's 200 Hz walk of the average subject's\n\
             # periodic gait, gains chosen on a grid by the written objective. Its screen when written (100 periodic\n\
             # steps at 200 Hz within the OSL's limits; slow, average, fast, each first in stance then in swing):\n\
             # steps {steps:?}, peak torque {peak:.0} N·m.\n"
        )
    };
    let text = format!(
        "{}controller = \"thigh-phase\"\n{}",
        header("thigh-phase", &phase_steps, phase_peak),
        toml::to_string(&phase).expect("serialisable")
    );
    std::fs::write(out.join("thigh-phase.toml"), text).expect("writable");
    let text = format!(
        "{}controller = \"osl-fsm\"\n{}",
        header("osl-fsm-tuned", &fsm_steps, fsm_peak),
        toml::to_string(&fsm).expect("serialisable")
    );
    std::fs::write(out.join("osl-fsm-tuned.toml"), text).expect("writable");
    println!("chosen thigh-phase: {phase_steps:?}; osl-fsm-tuned: {fsm_steps:?}");
}
