//! A 100-step version-3 walk of the average subject (issue 6 target: ≤ 60 ms on one core).
//! Walk 76 of the default study (seed 2016) is one that completes all 100 steps.

use biped_control::fixture::GaitFixture;
use biped_model::Subject;
use biped_variability::VariabilityModel;
use biped_variability::walk::walk_version;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let f = GaitFixture::bundled(Subject::Average).expect("gait fixture");
    let m = VariabilityModel::bundled(3).expect("variability model");
    let w = walk_version(&f, &m, 100, 2016, 76);
    assert_eq!(w.record.steps.len(), 100, "walk 76 completes");
    let mut g = c.benchmark_group("variability");
    g.sample_size(10);
    g.bench_function("version3_walk_100_steps", |b| {
        b.iter(|| walk_version(&f, &m, 100, black_box(2016), 76))
    });
    g.finish();
}

criterion_group!(walk, bench);
criterion_main!(walk);
