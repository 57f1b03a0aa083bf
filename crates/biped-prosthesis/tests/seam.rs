//! The seam's properties: the leg's role through the steps, continuous sensors across impacts,
//! sampled walks converging on the continuous one, saturation, and the torques' signs
//! (docs/prosthesis.md, "How the loop is shown correct").

use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_prosthesis::{
    Bundled, Device, DeviceController, DeviceLimits, Execution, LegRole, Observation, Torque,
    flipped, walk,
};
use biped_variability::WalkSpec;
use std::cell::RefCell;

/// A controller that records what it sees and applies a fixed torque, plus the intact
/// controller's own when `intact`.
#[derive(Clone)]
struct Recorder<'a> {
    seen: &'a RefCell<Vec<Observation>>,
    torque: Torque,
    intact: bool,
}

impl DeviceController for Recorder<'_> {
    type State = ();
    fn name(&self) -> &str {
        "recorder"
    }
    fn start(&self, _first: &Observation) {}
    fn update(&self, _state: &mut (), obs: &Observation) {
        self.seen.borrow_mut().push(*obs);
    }
    fn torque(&self, _state: &(), obs: &Observation) -> Torque {
        let base = match (self.intact, obs.oracle) {
            (true, Some(o)) => o.intact_torque,
            _ => Torque::default(),
        };
        Torque {
            knee: base.knee + self.torque.knee,
            ankle: base.ankle + self.torque.ankle,
        }
    }
    fn is_stateless(&self) -> bool {
        false
    }
    fn needs_oracle(&self) -> bool {
        self.intact
    }
}

fn oracle_walk(execution: Execution, steps: usize) -> Vec<f64> {
    let gait = Gait::bundled(Subject::Average).unwrap();
    let oracle = Bundled::load("oracle").unwrap();
    let device = Device {
        controller: &oracle,
        execution,
        limits: DeviceLimits::NONE,
        first_role: LegRole::Stance,
        measure_ground_reaction: false,
    };
    let w = walk(&WalkSpec::new(&gait, None, steps), &device).unwrap();
    w.walk.record.steps.iter().map(|s| s.duration).collect()
}

/// The role after k steps is the first role flipped k times, in the records and in what the
/// controller sees; the knee angle it sees is continuous across every impact (the same leg's,
/// never the other's).
#[test]
fn the_role_flips_at_every_step_and_the_sensors_stay_on_their_leg() {
    let gait = Gait::bundled(Subject::Average).unwrap();
    let seen = RefCell::new(Vec::new());
    let recorder = Recorder {
        seen: &seen,
        torque: Torque::default(),
        intact: true,
    };
    let mut oracle_like = Device::new(&recorder);
    oracle_like.limits = DeviceLimits::NONE;
    for first in [LegRole::Stance, LegRole::Swing] {
        seen.borrow_mut().clear();
        oracle_like.first_role = first;
        let w = walk(&WalkSpec::new(&gait, None, 6), &oracle_like).unwrap();
        let mut role = first;
        for (k, s) in w.device_steps.iter().enumerate() {
            assert_eq!(
                s.prosthesis_role,
                biped_prosthesis::role_name(role),
                "step {k}"
            );
            role = flipped(role);
        }
        let seen = seen.borrow();
        for obs in seen.iter() {
            let mut expected = first;
            for _ in 0..obs.step {
                expected = flipped(expected);
            }
            assert_eq!(obs.role, expected, "step {}", obs.step);
        }
        // 200 Hz: consecutive samples 5 ms apart; the knee moves at most a few rad/s.
        for pair in seen.windows(2) {
            let jump = (pair[1].knee.angle - pair[0].knee.angle).abs();
            assert!(
                jump < 0.1,
                "knee jumped {jump} rad between t = {} and {} (steps {} and {})",
                pair[0].t,
                pair[1].t,
                pair[0].step,
                pair[1].step
            );
            assert!((pair[1].t - pair[0].t - 0.005).abs() < 1e-9);
        }
        assert_eq!(w.device_steps.len(), 6, "{:?}", w.walk.record.outcome);
        assert!(seen.iter().any(|o| o.step == 5));
    }
}

/// A sampled oracle's walk approaches the continuous one as the rate rises, about as 1/rate
/// (zero-order hold: measured 2.4e-3, 7.9e-4, 2.1e-4 s at 1, 3 and 10 kHz over five steps).
#[test]
fn sampled_walks_converge_to_the_continuous_walk() {
    let steps = 5;
    let exact = oracle_walk(Execution::Continuous, steps);
    let error = |rate_hz: f64| {
        let d = oracle_walk(
            Execution::Sampled {
                rate_hz,
                latency: 0,
            },
            steps,
        );
        assert_eq!(d.len(), steps, "{rate_hz} Hz");
        d.iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2, e3) = (error(1000.0), error(3000.0), error(10000.0));
    assert!(e3 < 1e-3, "10 kHz: {e3:e}");
    // O(1/rate): each tripling of the rate divides the error by about three.
    for (a, b) in [(e1, e2), (e2, e3)] {
        let ratio = a / b;
        assert!(ratio > 2.0 && ratio < 5.0, "{e1:e} {e2:e} {e3:e}");
    }
}

/// No applied torque exceeds the peak: the intact torques plus 40 N·m on both joints, within
/// limits of 60 N·m, are clipped, and the time clipped is counted.
#[test]
fn no_applied_torque_exceeds_the_peak() {
    let gait = Gait::bundled(Subject::Average).unwrap();
    let seen = RefCell::new(Vec::new());
    let strong = Recorder {
        seen: &seen,
        torque: Torque {
            knee: 40.0,
            ankle: -40.0,
        },
        intact: true,
    };
    let mut device = Device::new(&strong);
    device.limits.peak_torque = [60.0; 2];
    // The walk falls in its first step; that step's record is kept.
    let w = walk(&WalkSpec::new(&gait, None, 3), &device).unwrap();
    assert!(!w.device_steps.is_empty(), "{:?}", w.walk.record.outcome);
    let mut saturated = 0.0;
    for s in &w.device_steps {
        assert!(s.device_peak_torque_nm[0] <= 60.0 && s.device_peak_torque_nm[1] <= 60.0);
        saturated += s.time_saturated_s;
    }
    assert!(saturated > 0.0);
    // What the controller commanded went past the peak somewhere.
    let commanded_past = seen.borrow().iter().any(|o| {
        o.oracle
            .map(|x| (x.intact_torque.knee + 40.0).abs() > 60.0)
            .unwrap_or(false)
    });
    assert!(commanded_past);
}

/// A knee-flexion torque flexes the knee, a dorsiflexion torque dorsiflexes the ankle: the
/// same walk's first 30 ms with 5 N·m more at one joint, in either role.
#[test]
fn a_flexion_torque_flexes_and_a_dorsiflexion_torque_dorsiflexes() {
    let gait = Gait::bundled(Subject::Average).unwrap();
    for role in [LegRole::Stance, LegRole::Swing] {
        let angles = |torque: Torque| {
            let seen = RefCell::new(Vec::new());
            let c = Recorder {
                seen: &seen,
                torque,
                intact: true,
            };
            let mut d = Device::new(&c);
            d.first_role = role;
            d.limits = DeviceLimits::NONE;
            // Without the contact checks: a torque at the stance ankle can make the foot slip,
            // and the test is about the joints' signs.
            let mut spec = WalkSpec::new(&gait, None, 1);
            spec.settings.contact_checks = false;
            let _ = walk(&spec, &d).unwrap();
            let seen = seen.borrow();
            let o = seen.iter().find(|o| o.t >= 0.03).copied().unwrap();
            (o.knee.angle, o.ankle.angle)
        };
        let (k0, a0) = angles(Torque::default());
        let (k1, _) = angles(Torque {
            knee: 5.0,
            ankle: 0.0,
        });
        let (_, a1) = angles(Torque {
            knee: 0.0,
            ankle: 5.0,
        });
        assert!(k1 > k0, "{role:?}: knee {k1} against {k0}");
        assert!(a1 > a0, "{role:?}: ankle {a1} against {a0}");
    }
}

/// The oracle, reading the load or not as `load` says.
#[derive(Clone)]
struct LoadReader<'a> {
    seen: &'a RefCell<Vec<Observation>>,
    load: bool,
}

impl DeviceController for LoadReader<'_> {
    type State = ();
    fn name(&self) -> &str {
        "load-reader"
    }
    fn start(&self, _first: &Observation) {}
    fn update(&self, _state: &mut (), obs: &Observation) {
        self.seen.borrow_mut().push(*obs);
    }
    fn torque(&self, _state: &(), obs: &Observation) -> Torque {
        obs.oracle.map(|o| o.intact_torque).unwrap_or_default()
    }
    fn is_stateless(&self) -> bool {
        false
    }
    fn needs_load(&self) -> bool {
        self.load
    }
    fn needs_oracle(&self) -> bool {
        true
    }
}

/// A controller that does not read the load sees none (and saves its evaluation of the
/// dynamics at every sample); one that does sees the stance leg loaded and the swing leg not;
/// the walk is the same either way, bit for bit (the load is read, never applied). The centre
/// of pressure is seen in stance only, the ankle moving over it.
#[test]
fn the_load_is_measured_only_for_a_controller_that_reads_it_and_changes_nothing() {
    let gait = Gait::bundled(Subject::Average).unwrap();
    let spec = WalkSpec::new(&gait, None, 6);
    let mut walks = Vec::new();
    for load in [true, false] {
        let seen = RefCell::new(Vec::new());
        let c = LoadReader { seen: &seen, load };
        let w = walk(&spec, &Device::new(&c)).unwrap();
        for o in seen.borrow().iter() {
            match (load, o.role, o.load) {
                (false, _, None) => {}
                (true, LegRole::Stance, Some(f)) => assert!(f > 0.1 * o.body_weight, "{f}"),
                (true, LegRole::Swing, Some(f)) => assert_eq!(f, 0.0),
                other => panic!("{other:?}"),
            }
        }
        // The centre of pressure: under the stance foot only, the ankle passing over it.
        let seen = seen.borrow();
        for step in 0..6 {
            let cop: Vec<Option<f64>> = seen
                .iter()
                .filter(|o| o.step == step)
                .map(|o| o.cop)
                .collect();
            let role = seen.iter().find(|o| o.step == step).map(|o| o.role);
            match role {
                Some(LegRole::Stance) => {
                    let c: Vec<f64> = cop.iter().map(|c| c.expect("in stance")).collect();
                    // The round foot's arc is centred almost at the ankle: the point under
                    // it stays within a centimetre of the ankle (docs/foot.md's wheel).
                    assert!(c.iter().all(|v| v.abs() < 0.02), "{c:?}");
                    assert!(c[0] > c[c.len() - 1], "the ankle passes over the contact");
                }
                _ => assert!(cop.iter().all(Option::is_none)),
            }
        }
        drop(seen);
        walks.push(
            w.walk
                .record
                .steps
                .iter()
                .map(|s| s.duration.to_bits())
                .collect::<Vec<_>>(),
        );
    }
    assert_eq!(walks[0].len(), 6);
    assert_eq!(walks[0], walks[1]);
}
