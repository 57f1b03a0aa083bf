//! Right-hand-side evaluations per step of a version-3 walk (docs/benchmarks.md, "Where a
//! step's time goes"): the walk of `biped_variability::walk::walk` stepped by hand to read
//! each step's count.
//!
//! `cargo run --release -p biped-variability --example step_cost`

use biped_control::human::gait::Gait;
use biped_control::human::walk::walk_options;
use biped_control::hzd::controller::{Actuators, Controller, Feedback};
use biped_control::hzd::motion::MeanMotion;
use biped_hybrid::closed_loop::ClosedLoop;
use biped_hybrid::{split, step, step_observed};
use biped_model::Subject;
use biped_variability::generator::{Generator, StepMotion};
use biped_variability::walk::start_difference;
use biped_variability::{VariabilityModel, Version};
use std::time::Instant;

fn main() {
    let f = Gait::bundled(Subject::Average).expect("fixture");
    let m = VariabilityModel::bundled(Version::V3).expect("model");
    let human = f.model().clone();
    let mean = MeanMotion::new(f.motion());
    let mut generator = Generator::new(&m, f.step_period(), 2016, 76);
    let (mut q, mut dq) = f.fixed_point();
    let mut controller = Controller::new(
        &human,
        StepMotion::new(
            mean,
            generator.draw(&start_difference(&human, &f, &mean, &q, &dq)),
            f.step_period(),
        ),
        f.phase(),
        Actuators::human6(),
        Feedback::default(),
    );
    let opts = walk_options(&f);
    let (mut rhs, mut n, mut acc_steps, mut rej, mut ev) = (0usize, 0usize, 0usize, 0usize, 0usize);
    let phase = f.phase();
    let t0 = Instant::now();
    for i in 0..100 {
        if i > 0 {
            controller.motion.draw = generator.draw(&start_difference(&human, &f, &mean, &q, &dq));
        }
        let mut trace = Vec::new();
        // Step 10 is observed to print its integration steps; the others, as in a study's
        // walks, have no observer (the same steps, fewer evaluations: docs/benchmarks.md).
        let s = if i == 10 {
            step_observed::<_, _, 6, 8, 12>(&human, &mut controller, &q, &dq, &opts, &mut |d| {
                let (qs, _) = split::<6, 12>(d.x_start());
                trace.push((phase.s_of_theta(phase.variable.theta(&human, &qs)), d.h()));
            })
        } else {
            step::<_, _, 6, 8, 12>(&human, &mut controller, &q, &dq, &opts)
        }
        .expect("step");
        if i == 10 {
            let s_c = m.s_c;
            println!("step 10 (s_c = {s_c}): accepted steps (s at start, h):");
            for (sv, h) in &trace {
                println!("  s {sv:.4}  h {h:.5}");
            }
            println!("  stats {:?}", s.stats);
        }
        rhs += s.rhs_evals;
        acc_steps += s.stats.accepted;
        rej += s.stats.rejected;
        ev += s.stats.event_evals;
        n += 1;
        q = s.impact.q_plus;
        dq = s.impact.dq_plus;
    }
    let per_step = t0.elapsed().as_secs_f64() / n as f64;
    // One closed-loop right-hand side, timed alone at the walk's last state.
    let reps = 200_000;
    let t1 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        acc += controller
            .acceleration(std::hint::black_box(&q), &dq)
            .expect("rhs")[0];
    }
    let per_rhs = t1.elapsed().as_secs_f64() / reps as f64;
    println!(
        "per step: accepted {:.1}, rejected {:.1}, event evaluations {:.1}",
        acc_steps as f64 / n as f64,
        rej as f64 / n as f64,
        ev as f64 / n as f64
    );
    println!(
        "steps {n}, rhs per step {:.0}, time per step {:.1} µs, one rhs {:.3} µs, rhs share {:.0} % ({acc:.1e})",
        rhs as f64 / n as f64,
        per_step * 1e6,
        per_rhs * 1e6,
        100.0 * per_rhs * rhs as f64 / n as f64 / per_step
    );
}
