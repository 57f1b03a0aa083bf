//! Walking benchmarks (issue 3): passive compass steps at rtol 1e-10 (target ≥ 20 000 steps/s
//! on one core) and the human model's zero-torque single-support flow.
//! Figures: docs/benchmarks.md.

use biped_hybrid::closed_loop::{Flow, Passive};
use biped_hybrid::integrator::{Integrator, IntegratorOptions, NoEvents};
use biped_hybrid::{StepOptions, join, step};
use biped_model::{Compass, Human6, Subject};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use std::hint::black_box;

fn compass_steps(c: &mut Criterion) {
    let model = Compass::default();
    let orbit = biped_testkit::walkers::compass_orbit(&model);
    let mut opts = StepOptions::default();
    opts.integrator.rtol = 1e-10;
    opts.integrator.atol = 1e-10;
    c.bench_function("compass/passive_step_rtol1e-10", |b| {
        b.iter(|| {
            step::<_, _, 2, 4, 4>(
                &model,
                &mut Passive(&model),
                black_box(&orbit.q),
                black_box(&orbit.dq),
                &opts,
            )
            .unwrap()
        })
    });
    // Without the ground-reaction checks (lift-off, slip): guard, hip height and backwards only.
    let mut light = opts;
    light.check_ground_reaction = false;
    c.bench_function("compass/passive_step_rtol1e-10_no_grf", |b| {
        b.iter(|| {
            step::<_, _, 2, 4, 4>(
                &model,
                &mut Passive(&model),
                black_box(&orbit.q),
                black_box(&orbit.dq),
                &light,
            )
            .unwrap()
        })
    });
    let s =
        step::<_, _, 2, 4, 4>(&model, &mut Passive(&model), &orbit.q, &orbit.dq, &opts).unwrap();
    eprintln!("compass step: {} rhs evaluations", s.rhs_evals);
}

fn human6_flow(c: &mut Criterion) {
    let model = Human6::for_subject(Subject::Average);
    // Mid-stance-like state; zero torque: the passive chain starts to fold, which is fine for
    // timing the flow over a typical step duration.
    let q = SVector::<f64, 6>::from([0.05, -0.3, -0.05, -0.5, 0.0, 0.2]);
    let dq = SVector::<f64, 6>::from([-1.2, 2.0, 0.0, 0.5, 0.0, 0.0]);
    let x0 = join::<6, 12>(&q, &dq);
    let opts = IntegratorOptions {
        rtol: 1e-8,
        atol: 1e-10,
        ..IntegratorOptions::default()
    };
    let integrator = Integrator::new(opts).unwrap();
    let duration = 0.3;
    c.bench_function("human6/zero_torque_flow_0.3s_rtol1e-8", |b| {
        b.iter(|| {
            let mut flow = Flow(Passive(&model));
            integrator
                .integrate(
                    &mut flow,
                    &mut NoEvents,
                    0.0,
                    black_box(x0),
                    duration,
                    &mut |_| {},
                )
                .unwrap()
        })
    });
    let mut flow = Flow(Passive(&model));
    let sol = integrator
        .integrate(&mut flow, &mut NoEvents, 0.0, x0, duration, &mut |_| {})
        .unwrap();
    eprintln!(
        "human6 flow over {duration} s: {} rhs evaluations, {} steps",
        sol.stats.rhs_evals, sol.stats.accepted
    );
}

criterion_group!(walking, compass_steps, human6_flow);
criterion_main!(walking);
