//! Closed-loop benchmarks of the human model (issue 4): right-hand side (target ≤ 1.5 µs),
//! one periodic step (≤ 0.5 ms) and a 100-step periodic walk (≤ 50 ms), one core; and a step
//! of the two-domain gait, double support then single support (issue 23: at most 2× the
//! single-support step, measured in the same run). Figures: docs/benchmarks.md.

use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
use biped_control::human::gait::Gait;
use biped_control::human::walk::walk_options;
use biped_hybrid::closed_loop::{DynamicsAt, Flow};
use biped_hybrid::integrator::OdeSystem;
use biped_hybrid::walking_step;
use biped_hybrid::{OneDomain, SingleSupport, Walker, WalkingDomain, join, step};
use biped_model::Subject;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let f = Gait::bundled(Subject::Average).expect("gait fixture");
    let model = f.model();
    let (q, dq) = f.fixed_point();
    let controller = f.controller();
    let mut flow = Flow(controller.clone());
    let x = join::<6, 12>(&q, &dq);
    c.bench_function("human6/closed_loop_rhs", |b| {
        b.iter(|| flow.rhs(0.0, black_box(&x)).unwrap())
    });
    // Its parts: the open-loop dynamics with the Cholesky factor, and the feedback law.
    c.bench_function("human6/dynamics_and_cholesky", |b| {
        b.iter(|| DynamicsAt::new(model, black_box(&q), black_box(&dq)).unwrap())
    });
    let dynamics = DynamicsAt::new(model, &q, &dq).unwrap();
    c.bench_function("human6/feedback_law", |b| {
        b.iter(|| {
            controller
                .evaluate(black_box(&q), black_box(&dq), &dynamics)
                .unwrap()
        })
    });
    let opts = walk_options(&f);
    let mut ctrl = controller.clone();
    c.bench_function("human6/periodic_step", |b| {
        b.iter(|| {
            step::<_, _, 6, 8, 12>(model, &mut ctrl, black_box(&q), black_box(&dq), &opts).unwrap()
        })
    });
    let s = step::<_, _, 6, 8, 12>(model, &mut ctrl, &q, &dq, &opts).unwrap();
    eprintln!(
        "periodic step: {} rhs evaluations, {} accepted and {} rejected steps",
        s.rhs_evals, s.stats.accepted, s.stats.rejected
    );
    let two = TwoDomainGaitFixture::bundled(Subject::Average)
        .and_then(|f| f.gait())
        .expect("two-domain gait fixture");
    let mut cycle = two.cycle(opts);
    let w = walking_step::<_, _, 6, 8, 12>(
        &two.model,
        &mut cycle,
        WalkingDomain::DoubleSupport,
        &two.q_plus,
        &two.dq_plus,
        &opts,
        None,
    )
    .unwrap();
    let ds = w.double_support_stats;
    eprintln!(
        "two-domain periodic step: {} rhs evaluations, {} accepted and {} rejected steps; \
         double support {} / {} / {}, single support {} / {} / {}",
        w.stats.rhs_evals,
        w.stats.accepted,
        w.stats.rejected,
        ds.rhs_evals,
        ds.accepted,
        ds.rejected,
        w.stats.rhs_evals - ds.rhs_evals,
        w.stats.accepted - ds.accepted,
        w.stats.rejected - ds.rejected,
    );
    c.bench_function("human6/two_domain_periodic_step", |b| {
        b.iter(|| {
            walking_step::<_, _, 6, 8, 12>(
                &two.model,
                &mut cycle,
                WalkingDomain::DoubleSupport,
                black_box(&two.q_plus),
                black_box(&two.dq_plus),
                &opts,
                None,
            )
            .unwrap()
        })
    });
    let ds = two.double_controller();
    // The flow's q̈ (the outputs' equations), and with the torques and both feet's forces.
    c.bench_function("human6/double_support_rhs", |b| {
        b.iter(|| {
            ds.acceleration::<6, 8>(black_box(&two.q_plus), black_box(&two.dq_plus))
                .unwrap()
        })
    });
    c.bench_function("human6/double_support_torques_and_forces", |b| {
        b.iter(|| {
            ds.evaluate::<6, 8, 5>(black_box(&two.q_plus), black_box(&two.dq_plus))
                .unwrap()
        })
    });
    let mut group = c.benchmark_group("human6");
    group.sample_size(10);
    group.bench_function("periodic_walk_100_steps", |b| {
        b.iter(|| {
            // 100 steps on the one walker (the walk loop's records are the variability
            // crate's; this is the stepping alone).
            let opts = walk_options(&f);
            let (q0, dq0) = f.fixed_point();
            let cycle = OneDomain(SingleSupport::new(f.model(), f.controller(), opts));
            let mut walker = Walker::<_, _, 6, 8, 12>::new(
                f.model(),
                cycle,
                black_box(q0),
                dq0,
                WalkingDomain::SingleSupport,
                opts,
            );
            for _ in 0..100 {
                walker.step().unwrap();
            }
        })
    });
    group.finish();
}

criterion_group!(control, benches);
criterion_main!(control);
