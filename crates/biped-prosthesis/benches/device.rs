//! A walk with a device against the intact walk, per step (issue 34: at most 3× sampled at
//! 200 Hz; figures and where the cost is: docs/benchmarks.md, "A device in the loop").

use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_prosthesis::{Bundled, Device, DeviceLimits, Execution, LegRole, walk};
use biped_variability::WalkSpec;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

const STEPS: usize = 10;

fn benches(c: &mut Criterion) {
    let gait = Gait::bundled(Subject::Average).expect("gait fixture");
    let spec = WalkSpec::new(&gait, None, STEPS);
    let oracle = Bundled::load("oracle").expect("bundled");
    let device = |execution| Device {
        controller: &oracle,
        execution,
        limits: DeviceLimits::NONE,
        first_role: LegRole::Stance,
        measure_ground_reaction: false,
    };
    let mut group = c.benchmark_group("device");
    group.sample_size(10);
    group.bench_function("intact_periodic_10_steps", |b| {
        b.iter(|| biped_variability::walk(black_box(&spec)))
    });
    let sampled = device(Execution::Sampled {
        rate_hz: 200.0,
        latency: 0,
    });
    group.bench_function("oracle_sampled_200hz_periodic_10_steps", |b| {
        b.iter(|| walk(black_box(&spec), &sampled).unwrap())
    });
    let continuous = device(Execution::Continuous);
    group.bench_function("oracle_continuous_periodic_10_steps", |b| {
        b.iter(|| walk(black_box(&spec), &continuous).unwrap())
    });
    group.finish();
}

criterion_group!(device_benches, benches);
criterion_main!(device_benches);
