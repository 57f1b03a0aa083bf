//! Benchmarks of the integrator with both methods (Dormand–Prince 5(4), `dopri5/…`, and
//! Dormand–Prince 8(5,3), `dop853/…`): a smooth problem without events, and a 4-D walking model
//! with one (armed, terminal) guard, as in the hybrid simulation; at rtol = atol = 1e-10 and at
//! the default tolerances (rtol 1e-8, atol 1e-10).

use std::hint::black_box;

use biped_hybrid::integrator::{
    Direction, EventSpec, FnEvent, FnSystem, Integrator, IntegratorOptions, Method, NoEvents,
    no_observer,
};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector4};

// The simplest walker (Garcia et al. 1998) and its start are the workspace's canonical test
// problem (crates/biped-testkit).
use biped_testkit::ode::{simplest_walker, simplest_walker_start as walker_start};

fn bench_method(c: &mut Criterion, method: Method, prefix: &str) {
    let tight = Integrator::new(IntegratorOptions {
        method,
        rtol: 1e-10,
        atol: 1e-10,
        ..IntegratorOptions::default()
    })
    .unwrap();
    let default_tol = Integrator::new(IntegratorOptions {
        method,
        ..IntegratorOptions::default()
    })
    .unwrap();

    let oscillator = FnSystem(|_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0]));
    for (integrator, name) in [
        (tight, "oscillator_t10_rtol1e-10"),
        (default_tol, "oscillator_t10_default_tol"),
    ] {
        let sol = integrator
            .integrate(
                &mut { oscillator },
                &mut NoEvents,
                0.0,
                Vector2::new(1.0, 0.0),
                10.0,
                &mut no_observer,
            )
            .unwrap();
        let err = (sol.x - Vector2::new(10f64.cos(), -10f64.sin())).amax();
        eprintln!("{prefix}/{name}: error {err:.2e}; {:?}", sol.stats);
        c.bench_function(&format!("{prefix}/{name}"), |b| {
            b.iter(|| {
                let mut sys = oscillator;
                integrator
                    .integrate(
                        &mut sys,
                        &mut NoEvents,
                        0.0,
                        black_box(Vector2::new(1.0, 0.0)),
                        black_box(10.0),
                        &mut no_observer,
                    )
                    .unwrap()
            })
        });
    }

    // Heelstrike (Garcia et al.): φ − 2θ rises through zero with the stance leg past vertical.
    // It is zero at the start of the step and positive after lift-off (so: armed when positive),
    // and falls through zero at mid-stance where this point-foot model's swing foot scuffs (a
    // falling crossing, ignored by the direction filter).
    let heelstrike = FnEvent::new(
        EventSpec::terminal(Direction::Rising).armed_when_positive(),
        |_t: f64, s: &Vector4<f64>| s[1] - 2.0 * s[0],
    );
    for (integrator, name) in [
        (tight, "simplest_walker_step_with_event"),
        (default_tol, "simplest_walker_step_with_event_default_tol"),
    ] {
        let sol = integrator
            .integrate(
                &mut FnSystem(simplest_walker),
                &mut { heelstrike },
                0.0,
                walker_start(),
                20.0,
                &mut no_observer,
            )
            .unwrap();
        let hit = sol.event.expect("the walker must reach heelstrike");
        assert!(hit.x[0] < -0.1, "fired before heelstrike: {hit:?}");
        eprintln!(
            "{prefix}/{name}: heelstrike at t = {:.10}, θ = {:.10}; {:?}",
            hit.t, hit.x[0], sol.stats
        );
        c.bench_function(&format!("{prefix}/{name}"), |b| {
            b.iter(|| {
                let mut ev = heelstrike;
                integrator
                    .integrate(
                        &mut FnSystem(simplest_walker),
                        &mut ev,
                        0.0,
                        black_box(walker_start()),
                        black_box(20.0),
                        &mut no_observer,
                    )
                    .unwrap()
            })
        });
    }
}

fn benches(c: &mut Criterion) {
    bench_method(c, Method::DormandPrince54, "dopri5");
    bench_method(c, Method::DormandPrince853, "dop853");
}

criterion_group!(integrator, benches);
criterion_main!(integrator);
