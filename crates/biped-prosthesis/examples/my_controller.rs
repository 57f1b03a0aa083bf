//! Writing a device controller in Rust and screening it against the intact walker
//! (docs/prosthesis.md, "A controller in Rust"): `cargo run --release -p biped-prosthesis
//! --example my_controller [SIMS]`.
//!
//! The controller is the intact human's own torques (the oracle's) plus a knee stiffness that
//! pulls the prosthetic knee a little toward straight: a "stiffer knee" variant. The program
//! walks version 3 of the average subject on SIMS study streams, each once intact and once with
//! the device sampled at 200 Hz, and prints the paired completions.

use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_prosthesis::{Device, DeviceController, Observation, Torque, walk};
use biped_variability::walk::study_stream;
use biped_variability::{VariabilityModel, Version, WalkSpec};

/// The intact torques plus −k·(knee flexion) at the knee.
#[derive(Clone)]
struct StifferKnee {
    /// Added knee stiffness \[N·m/rad\].
    k: f64,
}

impl DeviceController for StifferKnee {
    type State = ();
    fn name(&self) -> &str {
        "stiffer-knee"
    }
    fn start(&self, _first: &Observation) {}
    fn torque(&self, _state: &(), obs: &Observation) -> Torque {
        // The oracle field is filled because `needs_oracle` says so (not available on hardware).
        let intact = obs.oracle.map(|o| o.intact_torque).unwrap_or_default();
        Torque {
            knee: intact.knee - self.k * obs.knee.angle,
            ankle: intact.ankle,
        }
    }
    fn is_stateless(&self) -> bool {
        true
    }
    fn needs_oracle(&self) -> bool {
        true
    }
}

fn main() {
    let sims: u64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("SIMS: a whole number"))
        .unwrap_or(10);
    let gait = Gait::bundled(Subject::Average).expect("bundled gait");
    let v3 = VariabilityModel::bundled(Version::V3).expect("bundled model");
    for k in [0.0, 20.0, 80.0] {
        let controller = StifferKnee { k };
        let device = Device::new(&controller);
        let (mut both, mut only_intact, mut only_device, mut neither) = (0, 0, 0, 0);
        for sim in 0..sims {
            let spec =
                WalkSpec::new(&gait, Some(&v3), 100).stream(1, study_stream(Subject::Average, sim));
            let intact = biped_variability::walk(&spec).record.steps.len() == 100;
            let with = walk(&spec, &device)
                .map(|w| w.walk.record.steps.len() == 100)
                .unwrap_or(false);
            match (intact, with) {
                (true, true) => both += 1,
                (true, false) => only_intact += 1,
                (false, true) => only_device += 1,
                (false, false) => neither += 1,
            }
        }
        println!(
            "k = {k:5.1} N·m/rad: both {both}, only intact {only_intact}, only with the device {only_device}, neither {neither} (of {sims})"
        );
    }
}
