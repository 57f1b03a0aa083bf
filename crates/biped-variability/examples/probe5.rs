//! Scratch: F_n at the start of a step after a touchdown shifted along the mean motion's extension.
use biped_control::controller::Actuators;
use biped_control::fixture::GaitFixture;
use biped_control::gait::{GaitShape, surface_point};
use biped_control::phase::PhaseVariable;
use biped_model::{Model, Subject};
use nalgebra::SVector;
use std::path::Path;
fn main() {
    let gaits = std::env::var("GAITS").unwrap_or("fixtures/gaits".into());
    for subject in [Subject::Slow, Subject::Average, Subject::Fast] {
        let f = GaitFixture::load(Path::new(&gaits), subject).unwrap();
        let human = f.model();
        let c = f.controller(&human);
        let shape = GaitShape {
            motion: f.motion(),
            variable: PhaseVariable::HipProgression,
            theta_plus: f.theta_plus,
            theta_minus: f.theta_minus,
        };
        let qm = SVector::<f64, 6>::from_column_slice(&f.q_minus);
        let dqm = SVector::<f64, 6>::from_column_slice(&f.dq_minus);
        let ph = f.phase();
        let ds_minus = ph.scale() * (ph.variable.kinematics(&human, &qm, &dqm).gradient * dqm)[0];
        let w = human.total_mass() * 9.81;
        print!("{subject:?}:");
        for delta in [-0.02, -0.01, 0.0, 0.01, 0.02] {
            let sp = surface_point(&human, &Actuators::human6(), &shape, 1.0 + delta, &qm).unwrap();
            let dq = sp.dq_ds * ds_minus;
            let imp = biped_hybrid::impact(&human, &sp.q, &dq).unwrap();
            let st = c.evaluate_at(&imp.q_plus, &imp.dq_plus).unwrap();
            let fr = human.ground_reaction(&imp.q_plus, &imp.dq_plus, &st.qdd) / w;
            print!("  d {delta:+.2}: s+ {:.4} Fn {:.3}", st.s, fr.y);
        }
        println!();
    }
}
