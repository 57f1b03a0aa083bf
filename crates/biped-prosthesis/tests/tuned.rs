//! The fitted and tuned controllers (docs/prosthesis.md, "Tuned controllers"): the fits
//! reproduce the intact walk's torques on its own orbit, the tuned state machine walks its four
//! states once per stride in order on the intact walk's sensors, and the bundled files load.

use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_prosthesis::{
    Bundled, BundledState, DeviceController, FsmMode, LegRole, TraceSample, fit_thigh_phase,
    intact_trace,
};
use biped_variability::WalkSpec;

fn trace(subject: Subject, steps: usize) -> Vec<TraceSample> {
    let gait = Gait::bundled(subject).unwrap();
    intact_trace(&WalkSpec::new(&gait, None, steps), 200.0).unwrap()
}

/// Replays `c` over the trace's observations (open loop): its state and torques, sample by
/// sample.
fn replay<K: DeviceController>(c: &K, trace: &[TraceSample]) -> Vec<(K::State, [f64; 2])> {
    let mut state = c.start(&trace[0].obs);
    trace
        .iter()
        .map(|s| {
            c.update(&mut state, &s.obs);
            let t = c.torque(&state, &s.obs);
            (state.clone(), [t.knee, t.ankle])
        })
        .collect()
}

/// On the intact orbit the fitted thigh-phase controller applies the intact torques: its phase
/// repeats stride after stride and its series follow the torques, within a few N·m (RMS) after
/// the first stride, whatever its gains (its reference is the orbit's own).
#[test]
fn the_fitted_thigh_phase_reproduces_the_intact_torques_on_the_orbit() {
    let t = trace(Subject::Average, 8);
    let c = fit_thigh_phase(&t, 16, [200.0, 2.0], [200.0, 2.0]);
    let out = replay(&c, &t);
    let stride = 2.0 * t.iter().filter(|s| s.obs.step == 0).count() as f64 / 200.0;
    let (mut sq, mut n, mut peak_knee) = ([0.0; 2], 0.0, 0.0f64);
    for (s, (_, tau)) in t.iter().zip(&out) {
        if s.obs.t < stride {
            continue;
        }
        let e = [tau[0] - s.torque.knee, tau[1] - s.torque.ankle];
        sq[0] += e[0] * e[0];
        sq[1] += e[1] * e[1];
        n += 1.0;
        peak_knee = peak_knee.max(s.torque.knee.abs());
    }
    let rms = [(sq[0] / n).sqrt(), (sq[1] / n).sqrt()];
    eprintln!("RMS torque error on the orbit: {rms:?} N·m");
    assert!(
        peak_knee > 100.0,
        "the intact knee torque peaks above 100 N·m"
    );
    assert!(rms[0] < 4.0 && rms[1] < 4.0, "RMS error {rms:?} N·m");
}

/// The bundled `osl-fsm-tuned` on the intact walk's sensors (open loop, every subject) visits
/// early stance, late stance, early swing and late swing once per stride, in order.
#[test]
fn the_tuned_state_machine_visits_its_four_states_once_per_stride_in_order() {
    let c = Bundled::load("osl-fsm-tuned").unwrap();
    assert_eq!(c.name(), "osl-fsm-tuned");
    let order = [
        FsmMode::EarlyStance,
        FsmMode::LateStance,
        FsmMode::EarlySwing,
        FsmMode::LateSwing,
    ];
    for subject in Subject::ALL {
        let t = trace(subject, 8);
        let mut visited: Vec<FsmMode> = Vec::new();
        for (state, _) in replay(&c, &t) {
            let BundledState::Fsm(s) = state else {
                panic!("a state machine's state")
            };
            if visited.last() != Some(&s.mode) {
                visited.push(s.mode);
            }
        }
        // Eight steps from a heel strike of the prosthetic leg: four strides, each visiting the
        // four states once in order (the fifth stride's early stance may begin before the trace
        // ends: the knee's threshold is met late in the swing).
        assert!(
            visited.len() == 16 || visited.len() == 17,
            "{subject:?}: {visited:?}"
        );
        let expected: Vec<FsmMode> = order.iter().copied().cycle().take(visited.len()).collect();
        assert_eq!(visited, expected, "{subject:?}");
    }
}

/// The tuned files load, and the phase controller keeps its own state.
#[test]
fn the_tuned_files_load() {
    let c = Bundled::load("thigh-phase").unwrap();
    assert_eq!(c.name(), "thigh-phase");
    let t = trace(Subject::Average, 2);
    assert_eq!(t[0].obs.role, LegRole::Stance);
    assert!(matches!(c.start(&t[0].obs), BundledState::Phase(_)));
    assert!(!c.is_stateless());
}
