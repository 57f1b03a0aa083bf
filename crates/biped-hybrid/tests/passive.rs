//! Passive walkers whose behaviour is known: the compass gait and the round-foot walker.

use biped_hybrid::periodic::{PeriodicOptions, PeriodicOrbit, find_periodic_orbit, poincare_map};
use biped_hybrid::{Passive, StepFailure, StepOptions, join, step, step_observed};
use biped_model::{Compass, Model, RoundFoot};
use biped_testkit::walkers::{
    compass_guess, compass_orbit, energy_imbalance, roundfoot_guess, roundfoot_orbit,
};
use nalgebra::{SVector, Vector2};

/// Energy balance of a period-one passive gait: what the impact dissipates, gravity supplies
/// over one step's progression along the slope.
fn assert_energy_balance<M: Model<2, 4>>(model: &M, orbit: &PeriodicOrbit<2, 4, 4>, slope: f64) {
    let imbalance = energy_imbalance(model, orbit, slope);
    assert!(
        imbalance.abs() < 1e-9,
        "impact loss {} vs M g L sin γ: imbalance {imbalance}",
        orbit.step.impact.energy_loss
    );
}

#[test]
fn compass_gait_fixed_point_matches_the_literature() {
    let model = Compass::default();
    let orbit = compass_orbit(&model);
    assert!(orbit.residual < 1e-10);
    // Goswami et al. (1998), 3° slope: θ_st⁺ ≈ −0.2188, θ_sw⁺ ≈ 0.3238, θ̇ ≈ (1.0929, 0.3761)
    // in this crate's clockwise convention; step period ≈ 0.7345 s.
    let expect = [-0.21877, 0.32377, 1.09287, 0.37613];
    let got = [orbit.q[0], orbit.q[1], orbit.dq[0], orbit.dq[1]];
    for (g, e) in got.iter().zip(expect) {
        assert!((g - e).abs() < 2e-5, "fixed point {got:?} vs {expect:?}");
    }
    assert!((orbit.step_period() - 0.73446).abs() < 1e-4);
    assert!(orbit.is_stable(), "eigenvalues {:?}", orbit.eigenvalues);
    assert_energy_balance(&model, &orbit, model.params().slope);
    // One eigenvalue is the collapsed direction across the section.
    assert!(orbit.eigenvalues.last().unwrap().modulus() < 1e-5);
}

#[test]
fn perturbed_compass_gait_converges_at_the_predicted_rate() {
    let model = Compass::default();
    let orbit = compass_orbit(&model);
    let star = join::<2, 4>(&orbit.q, &orbit.dq);
    let rho = orbit.spectral_radius();
    let mut x = star + SVector::<f64, 4>::new(0.0, 0.0, 2e-3, -1e-3);
    let opts = PeriodicOptions::default().step;
    let e0 = (x - star).norm();
    let steps = 12;
    for _ in 0..steps {
        x = poincare_map::<_, _, 2, 4, 4>(&model, &mut Passive(&model), &x, &opts)
            .unwrap()
            .0;
    }
    let ek = (x - star).norm();
    // ‖e_k‖ ≈ c ρ^k: the observed per-step rate matches the spectral radius.
    let rate = (ek / e0).powf(1.0 / steps as f64);
    assert!(ek < e0 * 1e-2, "did not converge: {e0} -> {ek}");
    assert!(
        (rate - rho).abs() < 0.1,
        "observed rate {rate}, spectral radius {rho}"
    );
}

#[test]
fn roundfoot_gait_balances_energy_and_is_stable() {
    let model = RoundFoot::default();
    let slope = model.params().slope;
    let (q, dq) = roundfoot_guess(slope);
    let orbit = find_periodic_orbit::<_, _, 2, 4, 4>(
        &model,
        &mut Passive(&model),
        &q,
        &dq,
        &PeriodicOptions::default(),
    )
    .expect("round-foot walker has a gait");
    assert_energy_balance(&model, &orbit, slope);
    assert!(orbit.is_stable(), "{:?}", orbit.eigenvalues);
    // The arc rolls: the contact point travels r·Δψ during the step.
    let travel = model.params().radius * (orbit.step.q_minus[0] - orbit.q[0]);
    assert!((orbit.step.contact_travel - travel).abs() < 1e-12);
}

/// The round-foot walker with r = 0 and point-mass legs *is* the compass gait.
#[test]
fn roundfoot_with_zero_radius_agrees_with_the_point_foot_model() {
    let c = Compass::DEFAULT;
    let point = Compass::new(c).unwrap();
    let mk = |radius: f64| {
        RoundFoot::new(biped_model::RoundfootParams {
            m_hip: c.m_hip,
            m_leg: c.m_leg,
            c: c.b,
            inertia: 0.0,
            l: c.a + c.b,
            radius,
            g: c.g,
            slope: c.slope,
        })
        .unwrap()
    };
    let round = mk(0.0);
    let q = Vector2::new(0.1, -0.3);
    let dq = Vector2::new(1.2, -0.7);
    assert!((round.mass_matrix(&q) - point.mass_matrix(&q)).amax() < 1e-12);
    assert!((round.coriolis_matrix(&q, &dq) - point.coriolis_matrix(&q, &dq)).amax() < 1e-12);
    assert!((round.gravity(&q) - point.gravity(&q)).amax() < 1e-12);
    let a = biped_hybrid::impact(&round, &q, &dq).unwrap();
    let b = biped_hybrid::impact(&point, &q, &dq).unwrap();
    assert!((a.dq_plus - b.dq_plus).amax() < 1e-12 && (a.impulse - b.impulse).amax() < 1e-10);
    let orbit_point = compass_orbit(&point);
    let (gq, gdq) = compass_guess(c.slope);
    let orbit_round = find_periodic_orbit::<_, _, 2, 4, 4>(
        &round,
        &mut Passive(&round),
        &gq,
        &gdq,
        &PeriodicOptions::default(),
    )
    .unwrap();
    assert!((orbit_round.q - orbit_point.q).amax() < 1e-9);
    assert!((orbit_round.dq - orbit_point.dq).amax() < 1e-9);
    // And a small radius moves the gait by a small amount (continuity in r).
    let small = mk(1e-4);
    let orbit_small = find_periodic_orbit::<_, _, 2, 4, 4>(
        &small,
        &mut Passive(&small),
        &gq,
        &gdq,
        &PeriodicOptions::default(),
    )
    .unwrap();
    assert!((orbit_small.dq - orbit_point.dq).amax() < 1e-2);
    assert!((orbit_small.dq - orbit_point.dq).amax() > 0.0);
}

#[test]
fn failures_are_typed_outcomes() {
    let model = Compass::default();
    let slope = model.params().slope;
    let opts = StepOptions::default();
    // Pushed backwards: the hip moves back (with friction enough not to slip first).
    let q = Vector2::new(slope - 0.2, slope + 0.2);
    let mut grippy = opts;
    grippy.friction = 10.0;
    let r = step::<_, _, 2, 4, 4>(
        &model,
        &mut Passive(&model),
        &q,
        &Vector2::new(-1.0, 0.0),
        &grippy,
    );
    assert!(matches!(r, Err(StepFailure::FellBackwards { .. })), "{r:?}");
    // Not a number.
    let r = step::<_, _, 2, 4, 4>(
        &model,
        &mut Passive(&model),
        &Vector2::new(f64::NAN, 0.0),
        &SVector::zeros(),
        &opts,
    );
    assert!(r.is_err());
    // A step-duration limit.
    let mut short = opts;
    short.max_duration = 0.05;
    let (gq, gdq) = compass_guess(slope);
    let r = step::<_, _, 2, 4, 4>(&model, &mut Passive(&model), &gq, &gdq, &short);
    assert!(matches!(r, Err(StepFailure::TooLong { .. })), "{r:?}");
    // A hip-height limit above the standing hip.
    let mut high = opts;
    high.min_hip_height = 0.99;
    let r = step::<_, _, 2, 4, 4>(&model, &mut Passive(&model), &gq, &gdq, &high);
    assert!(matches!(r, Err(StepFailure::HipTooLow { .. })), "{r:?}");
    // Low friction: the stance foot slips.
    let mut icy = opts;
    icy.friction = 0.01;
    let r = step::<_, _, 2, 4, 4>(&model, &mut Passive(&model), &gq, &gdq, &icy);
    assert!(matches!(r, Err(StepFailure::StanceSlip { .. })), "{r:?}");
    // Invalid options are reported, not a panic.
    let mut bad = opts;
    bad.integrator.rtol = -1.0;
    let r = step::<_, _, 2, 4, 4>(&model, &mut Passive(&model), &gq, &gdq, &bad);
    assert!(matches!(r, Err(StepFailure::Options(_))), "{r:?}");
}

/// A step without an observer passes integration steps on the cubic interpolant while the
/// events stay clear of zero (docs/benchmarks.md); with one, every step is sampled on DOP853's
/// dense output. The passive walkers take the same steps both ways, to the bit (and fail the
/// same way), and the unobserved step saves evaluations.
#[test]
fn unobserved_steps_equal_observed_ones() {
    fn check<M: Model<2, 4>>(model: &M, q: SVector<f64, 2>, dq: SVector<f64, 2>) -> usize {
        let opts = StepOptions::default();
        let (mut q, mut dq) = (q, dq);
        for completed in 0..10 {
            let plain = step::<_, _, 2, 4, 4>(model, &mut Passive(model), &q, &dq, &opts);
            let mut samples = 0;
            let observed = step_observed::<_, _, 2, 4, 4>(
                model,
                &mut Passive(model),
                &q,
                &dq,
                &opts,
                &mut |_| samples += 1,
            );
            let (plain, observed) = match (plain, observed) {
                (Ok(p), Ok(o)) => (p, o),
                (p, o) => {
                    assert_eq!(p.err(), o.err(), "the same failure");
                    return completed;
                }
            };
            assert_eq!(plain.duration, observed.duration);
            assert_eq!(plain.q_minus, observed.q_minus);
            assert_eq!(plain.dq_minus, observed.dq_minus);
            assert_eq!(plain.impact, observed.impact);
            assert_eq!(plain.stats.accepted, observed.stats.accepted);
            assert_eq!(samples, observed.stats.accepted);
            assert!(
                plain.rhs_evals < observed.rhs_evals,
                "{} vs {}",
                plain.rhs_evals,
                observed.rhs_evals
            );
            (q, dq) = (plain.impact.q_plus, plain.impact.dq_plus);
        }
        10
    }
    // Off the orbits, so the steps differ from each other.
    let compass = Compass::default();
    let orbit = compass_orbit(&compass);
    let kick = SVector::<f64, 2>::new(2e-3, -1e-3);
    assert_eq!(check(&compass, orbit.q, orbit.dq + kick), 10);
    let roundfoot = RoundFoot::default();
    let orbit = roundfoot_orbit(&roundfoot);
    assert_eq!(check(&roundfoot, orbit.q, orbit.dq + kick), 10);
    // A start that fails.
    let (q, dq) = roundfoot_guess(roundfoot.params().slope);
    check(&roundfoot, q, dq * 3.0);
}
