//! A 100-step version-3 walk of the average subject (issue 6 target: ≤ 60 ms on one core).
//! Walk 76 of the default study (seed 2016) is one that completes all 100 steps. Also one cell
//! of the default study and the walk through the reference path (docs/benchmarks.md).

use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_variability::walk::{WalkSettings, WalkSpec, study_stream, walk};
use biped_variability::{VariabilityModel, Version};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let f = Gait::bundled(Subject::Average).expect("gait fixture");
    let m = VariabilityModel::bundled(Version::V3).expect("variability model");
    let w = walk(&WalkSpec::new(&f, Some(&m), 100).stream(2016, 76));
    assert_eq!(w.record.steps.len(), 100, "walk 76 completes");
    let mut g = c.benchmark_group("variability");
    g.sample_size(10);
    g.bench_function("version3_walk_100_steps", |b| {
        b.iter(|| walk(&WalkSpec::new(&f, Some(&m), 100).stream(black_box(2016), 76)))
    });
    // One cell of the default study (`biped table1`): version 3, average subject, its 10
    // simulations of 100 steps (seed 2016), as the study runs them on one thread.
    let settings = WalkSettings::default();
    g.bench_function("study_cell_v3_average_10x100", |b| {
        b.iter(|| {
            (0..10)
                .map(|sim| {
                    walk(
                        &WalkSpec::new(&f, Some(&m), 100)
                            .stream(black_box(2016), study_stream(Subject::Average, sim))
                            .settings(settings),
                    )
                    .record
                    .steps
                    .len()
                })
                .sum::<usize>()
        })
    });
    // The same walk through the reference path (Cholesky of D, D⁻¹B, decoupling solve).
    let reference = WalkSettings {
        reference_path: true,
        ..WalkSettings::default()
    };
    g.bench_function("version3_walk_100_steps_reference_path", |b| {
        b.iter(|| {
            walk(
                &WalkSpec::new(&f, Some(&m), 100)
                    .stream(black_box(2016), 76)
                    .settings(reference),
            )
        })
    });
    g.finish();
}

criterion_group!(walks, bench);
criterion_main!(walks);
