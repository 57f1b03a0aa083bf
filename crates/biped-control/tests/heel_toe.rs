//! Gaits on the heel-to-toe foot and the forced-touchdown diagnostic (docs/foot.md):
//!
//! * the single-support design on the heel-to-toe foot gives a gait whose full-order fixed
//!   point exists and is stable, with the heel-off and the ankle fit where the design put them;
//! * a touchdown forced at s⁻ = 1 is the periodic gait's own impact (the diagnostic's oracle);
//! * the diagnostic's answer to the push-off question: an early touchdown starts the round
//!   foot's next step with more kinetic energy, the heel-to-toe foot's with less.
//!
//! Each gait is designed once per test binary.

use biped_control::human::design::heel_toe::{HeelToeGait, heel_toe_gait};
use biped_control::human::design::{DesignedGait, Problem};
use biped_control::human::design_settings::DesignSettings;
use biped_control::human::targets::SubjectTargets;
use biped_control::hzd::controller::Actuators;
use biped_control::hzd::zero_dynamics::ForcedTouchdowns;
use biped_model::{Arc, HeelToe, Human6, Model, Subject};
use std::sync::OnceLock;

fn design<M: Model<6, 8>>(model: &M, settings: DesignSettings) -> DesignedGait {
    let targets = SubjectTargets::for_subject(Subject::Average);
    Problem::new(model, targets, settings.reference.set(), settings)
        .solve()
        .expect("the design converges")
}

fn heel_toe() -> &'static HeelToeGait {
    static GAIT: OnceLock<HeelToeGait> = OnceLock::new();
    GAIT.get_or_init(|| heel_toe_gait(Subject::Average).expect("designed and confirmed"))
}

/// The heel-to-toe gait's model.
fn heel_toe_model() -> &'static HeelToe {
    heel_toe()
        .gait
        .model()
        .as_heel_toe()
        .expect("a heel-to-toe gait")
}

fn round() -> &'static (Human6, DesignedGait) {
    static GAIT: OnceLock<(Human6, DesignedGait)> = OnceLock::new();
    GAIT.get_or_init(|| {
        let model = Human6::for_subject(Subject::Average);
        let gait = design(&model, DesignSettings::default());
        (model, gait)
    })
}

#[test]
fn the_heel_toe_gait_is_periodic_and_stable_on_the_full_model() {
    // `heel_toe_gait` confirms the design on the full model (a full-order fixed point).
    let (h, model) = (heel_toe(), heel_toe_model());
    let (designed, g) = (&h.designed, &h.designed.gait);
    assert!(h.stats.spectral_radius < 1.0, "{}", h.stats.spectral_radius);
    // The full-order orbit is the zero-dynamics one to the grid error, which the fixed point
    // z* = δ²Ψ/(1 − δ²Φ) amplifies by 1/(1 − λ) ≈ 13 at λ = 0.92 (measured 2.5 %).
    assert!(
        (h.gait.step_period() - g.step_period).abs() < 0.05 * g.step_period,
        "{} vs {}",
        h.gait.step_period(),
        g.step_period
    );
    // The speed falls short of the adults' (the settings' 10 % is a scale, not a bound;
    // measured 1.14 against 1.30 m/s: docs/foot.md).
    let target = SubjectTargets::for_subject(Subject::Average).speed;
    assert!(
        (designed.speed / target - 1.0).abs() < 0.15,
        "{}",
        designed.speed
    );
    // The stance foot rolls heel → flat → toe: it leaves the mid arc for the forefoot in the
    // last tenth of its stance (heel-off at 40–50 % of the cycle) and ends on the toe.
    let heel_off = g
        .samples
        .iter()
        .find(|s| model.arcs(&s.q).0 == Arc::Toe)
        .map(|s| 50.0 * s.t / g.step_period)
        .expect("a heel-off");
    assert!((40.0..50.0).contains(&heel_off), "heel-off at {heel_off} %");
    assert_eq!(model.arcs(&g.q_minus).0, Arc::Toe);
    assert_eq!(model.arcs(&g.q_plus).0, Arc::Heel);
}

#[test]
fn a_touchdown_forced_at_the_end_is_the_periodic_impact() {
    let model = heel_toe_model();
    let g = &heel_toe().designed.gait;
    let actuators = Actuators::human6();
    let forced =
        ForcedTouchdowns::new(model, &actuators, &g.shape, &g.q_minus, g.z_star).expect("a map");
    let periodic = forced.at(1.0).expect("the periodic touchdown");
    let t_plus = model.kinetic_energy(&g.q_plus, &g.dq_plus);
    assert!(
        (periodic.kinetic_energy / t_plus - 1.0).abs() < 1e-3,
        "{} vs {t_plus}",
        periodic.kinetic_energy
    );
    assert!(periodic.s_plus.abs() < 1e-6, "{}", periodic.s_plus);
    assert!(
        (periodic.z_plus / g.z_star - 1.0).abs() < 1e-3,
        "{} vs {}",
        periodic.z_plus,
        g.z_star
    );
    assert!(periodic.margin > 0.0 && periodic.margin < 1.0);
    assert!(forced.at(1.2).is_none());
}

/// T⁺ after a touchdown forced at 0.95, relative to the periodic one.
fn early_start<M: Model<6, 8>>(model: &M, designed: &DesignedGait) -> f64 {
    let g = &designed.gait;
    let actuators = Actuators::human6();
    let forced =
        ForcedTouchdowns::new(model, &actuators, &g.shape, &g.q_minus, g.z_star).expect("a map");
    let at = |s: f64| forced.at(s).expect("a state").kinetic_energy;
    at(0.95) / at(1.0)
}

#[test]
fn early_touchdowns_start_the_round_foot_faster_and_the_heel_toe_foot_slower() {
    let (model, designed) = round();
    let round_ratio = early_start(model, designed);
    let heel_toe_ratio = early_start(heel_toe_model(), &heel_toe().designed);
    // The gait's own report gives the same figure.
    assert_eq!(
        heel_toe().stats.early_touchdown_energy_ratio,
        Some(heel_toe_ratio)
    );
    // Measured (docs/foot.md): round 1.012, heel-to-toe 0.883 for the average subject.
    assert!(round_ratio > 1.0, "round foot {round_ratio}");
    assert!(heel_toe_ratio < 0.97, "heel-to-toe foot {heel_toe_ratio}");
}
