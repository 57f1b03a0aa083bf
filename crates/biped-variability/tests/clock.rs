//! Variability defined in time (docs/variability.md, "Clock"): a time-clock draw starts on the
//! state, its closed loop still linearises the outputs, it coincides with the phase clock at the
//! nominal phase rate, and files and two-domain walks treat the clock as documented.

use biped_control::human::gait::Gait;
use biped_control::hzd::controller::{AccelerationPath, Controller, Feedback};
use biped_control::hzd::motion::{CommandedMotion, MeanMotion};
use biped_hybrid::ClosedLoop;
use biped_model::{HumanModel, Subject};
use biped_testkit::gaits::gait;
use biped_variability::generator::{Generator, StartDifference, StepMotion};
use biped_variability::model::Clock;
use biped_variability::two_domain::check_clock;
use biped_variability::walk::start_difference;
use biped_variability::{VariabilityModel, Version};
use nalgebra::SVector;

/// A perturbed post-impact state of `f`, `k` choosing the perturbation.
fn perturbed(f: &Gait, k: usize) -> (SVector<f64, 6>, SVector<f64, 6>) {
    let (q, dq) = f.fixed_point();
    let a = k as f64;
    (
        q + SVector::<f64, 6>::from_fn(|i, _| 0.02 * (a + 1.3 * i as f64).sin()),
        dq + SVector::<f64, 6>::from_fn(|i, _| 0.2 * (0.7 * a + i as f64).cos()),
    )
}

fn on_clock(version: Version, clock: Clock) -> VariabilityModel {
    let mut m = VariabilityModel::bundled(version).unwrap();
    m.clock = clock;
    m
}

/// All blend weight on hybrid invariance, no clamping.
fn invariance_only(mut m: VariabilityModel) -> VariabilityModel {
    for j in m.joints_mut() {
        for b in [&mut j.blend_a, &mut j.blend_b] {
            (b.random, b.relationship, b.invariance) = (0.0, 0.0, 1.0);
        }
        j.range_sd = 1e9;
    }
    m
}

/// The controller of step `draw_seed`'s draw from (q, q̇) under `m`.
fn step_controller<'g>(
    f: &'g Gait,
    m: &VariabilityModel,
    q: &SVector<f64, 6>,
    dq: &SVector<f64, 6>,
    draw_seed: u64,
) -> Controller<'g, HumanModel, StepMotion, 6, 8, 5, 5> {
    let mean = MeanMotion::new(f.motion());
    let diff = start_difference(f.model(), f, &mean, q, dq);
    let draw = Generator::new(m, f.step_period(), draw_seed, 0).draw(&diff);
    let c = f.controller();
    let motion = StepMotion::new(mean, draw, f.step_period()).on_clock(m.clock);
    Controller::new(f.model(), motion, c.phase, c.actuators, c.feedback)
}

#[test]
fn a_time_clock_draw_starts_on_the_state() {
    let f = gait(Subject::Average);
    for version in [Version::V1, Version::V2] {
        let m = invariance_only(on_clock(version, Clock::Time));
        for k in 0..20 {
            let (q, dq) = perturbed(f, k);
            let c = step_controller(f, &m, &q, &dq, k as u64);
            let (_, _, y, dy) = c.output_state_at(0.0, &q, &dq);
            assert!(
                y.amax() < 1e-9 && dy.amax() < 1e-9,
                "v{version}, state {k}: y {} ẏ {}",
                y.amax(),
                dy.amax()
            );
            // Later in the step the same state is off the commanded curve: the terms run on t.
            let (_, _, y_later, _) = c.output_state_at(0.3, &q, &dq);
            assert!(y_later.amax() > 1e-6, "v{version}, state {k}");
        }
    }
}

/// With time terms the closed loop still gives ÿ = v: differentiate ẏ along the flow in
/// (t, q, q̇) by central differences, on each of the controller's acceleration paths.
#[test]
fn the_time_clock_closed_loop_linearises_the_outputs() {
    let f = gait(Subject::Fast);
    let m = on_clock(Version::V2, Clock::Time);
    let Feedback::Pd { epsilon } = f.controller().feedback else {
        panic!("PD feedback")
    };
    for k in 0..6 {
        let (q, dq) = perturbed(f, k);
        let c = step_controller(f, &m, &q, &dq, 11 + k as u64);
        let t = 0.05 + 0.08 * k as f64;
        let qdd = c.acceleration_at(t, &q, &dq).unwrap();
        for path in [AccelerationPath::JointSolve, AccelerationPath::Reference] {
            let other = c.acceleration_by_at(path, t, &q, &dq).unwrap();
            assert!(
                (other - qdd).amax() < 1e-9 * (1.0 + qdd.amax()),
                "{path:?}, state {k}: {other} vs {qdd}"
            );
        }
        // The time terms matter: at another time the same state accelerates differently.
        let elsewhere = c.acceleration_at(t + 0.1, &q, &dq).unwrap();
        assert!((elsewhere - qdd).amax() > 1e-3, "state {k}");
        let h = 1e-6;
        let dy_at = |t: f64, q: SVector<f64, 6>, dq: SVector<f64, 6>| c.output_state_at(t, &q, &dq);
        let (_, _, y, dy) = dy_at(t, q, dq);
        let ddy = (dy_at(t + h, q + dq * h, dq + qdd * h).3
            - dy_at(t - h, q - dq * h, dq - qdd * h).3)
            / (2.0 * h);
        let v = -y / (epsilon * epsilon) - dy * (2.0 / epsilon);
        assert!(
            (ddy - v).amax() < 1e-4 * (1.0 + v.amax()),
            "state {k}: ÿ {ddy} vs v {v}"
        );
        // And ẏ is the derivative of y along the same flow.
        let dy_fd = (dy_at(t + h, q + dq * h, dq).2 - dy_at(t - h, q - dq * h, dq).2) / (2.0 * h);
        assert!((dy_fd - dy).amax() < 1e-6 * (1.0 + dy.amax()), "state {k}");
    }
}

/// At the nominal phase rate ṡ⁺ = 1/T* the clocks draw the same coefficients, and the time
/// terms at t = (s − s⁺)T* are the phase terms (the kinematic calibration relies on it).
#[test]
fn the_clocks_agree_at_the_nominal_phase_rate() {
    let f = gait(Subject::Slow);
    let t_star = f.step_period();
    let mean = MeanMotion::new(f.motion());
    for version in Version::VARIABILITY {
        for k in 0..10 {
            let (q, dq) = perturbed(f, k);
            let diff = StartDifference {
                phase_rate: 1.0 / t_star,
                ..start_difference(f.model(), f, &mean, &q, &dq)
            };
            let by_phase =
                Generator::new(&on_clock(version, Clock::Phase), t_star, 5, k as u64).draw(&diff);
            let by_time =
                Generator::new(&on_clock(version, Clock::Time), t_star, 5, k as u64).draw(&diff);
            for j in 0..5 {
                let (a, b) = (by_phase.fourier[j], by_time.fourier[j]);
                assert_eq!(a.omega, b.omega);
                for i in 0..2 {
                    assert!((a.a[i] - b.a[i]).abs() < 1e-14, "v{version} joint {j}");
                    assert!((a.b[i] - b.b[i]).abs() < 1e-12, "v{version} joint {j}");
                }
            }
            let in_phase = StepMotion::new(mean, by_phase, t_star);
            let in_time = StepMotion::new(mean, by_phase, t_star).on_clock(Clock::Time);
            for i in 0..=10 {
                let s = diff.s_plus + 0.1 * i as f64;
                let (h, dh, ddh) = in_phase.eval(s);
                let (hm, dhm, ddhm) = in_time.eval(s);
                let (d, dd, ddd) = in_time.time_terms((s - diff.s_plus) * t_star).unwrap();
                assert!((hm + d - h).amax() < 1e-13);
                assert!((dhm + dd * t_star - dh).amax() < 1e-11);
                assert!((ddhm + ddd * (t_star * t_star) - ddh).amax() < 1e-9);
            }
            assert!(in_phase.time_terms(0.1).is_none());
        }
    }
}

#[test]
fn the_clock_is_read_from_files_and_written_only_when_time() {
    let bundled = VariabilityModel::bundled(Version::V3).unwrap();
    assert_eq!(bundled.clock, Clock::Phase);
    let text = toml::to_string(&bundled).unwrap();
    assert!(!text.contains("clock"), "a phase model writes as before");
    let timed = VariabilityModel::from_toml(&format!("clock = \"time\"\n{text}"), "t").unwrap();
    assert_eq!(timed.clock, Clock::Time);
    assert!(
        toml::to_string(&timed)
            .unwrap()
            .contains("clock = \"time\"")
    );
    let err = VariabilityModel::from_toml(&format!("clock = \"tick\"\n{text}"), "t")
        .unwrap_err()
        .to_string();
    assert!(err.contains("phase") && err.contains("time"), "{err}");
}

#[test]
fn two_domain_walks_refuse_the_time_clock() {
    assert!(check_clock(&on_clock(Version::V3, Clock::Phase)).is_ok());
    let err = check_clock(&on_clock(Version::V3, Clock::Time))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("`clock`") && err.contains("double support"),
        "{err}"
    );
}
