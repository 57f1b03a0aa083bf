//! What a downstream crate can do with `biped-model` alone (and nalgebra): integrate the
//! unactuated human model as it collapses from an upright stance, with a hand-written RK4,
//! and watch the total energy stay constant. Run: `cargo run --release -p biped-model --example passive_fall`.

use biped_model::{Human6, Model, Subject};
use nalgebra::SVector;

type State = (SVector<f64, 6>, SVector<f64, 6>);

/// (q̇, q̈) of the unactuated model.
fn rate(model: &Human6, (q, dq): &State) -> State {
    let qdd = model
        .forward_dynamics(q, dq, &SVector::zeros())
        .expect("D(q) is positive definite");
    (*dq, qdd)
}

fn rk4(model: &Human6, x: &State, h: f64) -> State {
    let add = |a: &State, k: &State, s: f64| (a.0 + k.0 * s, a.1 + k.1 * s);
    let k1 = rate(model, x);
    let k2 = rate(model, &add(x, &k1, h / 2.0));
    let k3 = rate(model, &add(x, &k2, h / 2.0));
    let k4 = rate(model, &add(x, &k3, h));
    (
        x.0 + (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (h / 6.0),
        x.1 + (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (h / 6.0),
    )
}

fn main() {
    let model = Human6::for_subject(Subject::Average);
    // Stance thigh slightly forward, legs a little apart, knees slightly bent, at rest.
    let mut x: State = (
        SVector::from([0.05, -0.2, -0.05, -0.1, 0.0, 0.0]),
        SVector::zeros(),
    );
    let e0 = model.energy(&x.0, &x.1);
    let h = 1e-4;
    println!("   t [s]   hip height [m]   kinetic [J]   energy drift [J]");
    for step in 0..=4000 {
        if step % 500 == 0 {
            let (q, dq) = &x;
            println!(
                "{:8.3} {:16.4} {:13.4} {:18.2e}",
                step as f64 * h,
                model.hip(q).y,
                model.kinetic_energy(q, dq),
                model.energy(q, dq) - e0
            );
        }
        x = rk4(&model, &x, h);
    }
}
