//! Open-loop forward dynamics of every model: D, C q̇ + G and the Cholesky solve.
//!
//! Target (issue 2): human6 at most 1 µs per evaluation on one core. Figures: docs/benchmarks.md.

use biped_model::{Compass, Human6, Model, RoundFoot, Subject, ThreeLink};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use std::hint::black_box;

fn bench_model<M: Model<N, NE>, const N: usize, const NE: usize>(
    c: &mut Criterion,
    model: &M,
    q: SVector<f64, N>,
    dq: SVector<f64, N>,
) {
    let zero = SVector::<f64, N>::zeros();
    c.bench_function(&format!("{}/forward_dynamics", M::NAME), |b| {
        b.iter(|| model.forward_dynamics(black_box(&q), black_box(&dq), black_box(&zero)))
    });
    c.bench_function(&format!("{}/dynamics", M::NAME), |b| {
        b.iter(|| model.dynamics(black_box(&q), black_box(&dq)))
    });
}

fn benches(c: &mut Criterion) {
    let human = Human6::for_subject(Subject::Average);
    bench_model(
        c,
        &human,
        SVector::from([0.2, -0.4, -0.1, -0.3, 0.05, 0.1]),
        SVector::from([-1.0, 2.0, 0.3, 0.5, -0.2, 0.1]),
    );
    bench_model(
        c,
        &Compass::default(),
        SVector::from([0.2, -0.1]),
        SVector::from([-1.0, 0.5]),
    );
    bench_model(
        c,
        &RoundFoot::default(),
        SVector::from([0.2, -0.1]),
        SVector::from([-1.0, 0.5]),
    );
    bench_model(
        c,
        &ThreeLink::default(),
        SVector::from([0.2, -0.1, 0.1]),
        SVector::from([-1.0, 0.5, 0.2]),
    );
}

criterion_group!(dynamics, benches);
criterion_main!(dynamics);
