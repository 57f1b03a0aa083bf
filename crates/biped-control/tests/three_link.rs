//! The three-link walker of Westervelt et al. (2007) under the generic controller: commanded
//! motion, actuators, the switching surface, the transient and the period-one orbit.

use biped_control::hzd::motion::CommandedMotion;
use biped_control::hzd::three_link::{
    ALPHA, COEFFICIENTS, DEFAULT_STEPS, EPSILON, OMEGA1_MINUS, SwitchingAngleThreeLink, THETA1_D,
    ThreeLinkError, ThreeLinkMotion, ThreeLinkResult, actuators, controller, initial_pre_impact,
    phase, run, run_from, step_options, zero_dynamics_state,
};
use biped_hybrid::closed_loop::Flow;
use biped_hybrid::impact;
use biped_hybrid::integrator::{Direction, EventSpec, FnEvent, Integrator};
use biped_hybrid::{join, split, step};
use biped_model::{Model, ThreeLink};
use nalgebra::{SMatrix, SVector};

/// The orbit, computed once for all tests of this binary (the workspace's canonical one).
fn orbit() -> &'static ThreeLinkResult {
    biped_testkit::gaits::three_link_orbit()
}

/// The book's outputs written out from their definition (Westervelt et al. 2007,
/// `dynamics_three_link.m`, `H`), independently of the crate.
fn book_y(q: &SVector<f64, 3>) -> SVector<f64, 2> {
    let a = COEFFICIENTS;
    let (t1, t2, t3) = (q[0], q[1], q[2]);
    let d = THETA1_D;
    SVector::<f64, 2>::new(
        t3 - a[0] - a[1] * t1 - a[2] * t1.powi(2) - a[3] * t1.powi(3),
        t2 + t1 - (a[4] + a[5] * t1 + a[6] * t1.powi(2) + a[7] * t1.powi(3)) * (t1 - d) * (t1 + d),
    )
}

// ---------------------------------------------------------------------------------------------
// The pieces

#[test]
fn motion_derivatives_match_finite_differences() {
    let m = ThreeLinkMotion::default();
    let h = 1e-5;
    for i in 0..=24 {
        // Beyond [0, 1] too: the transient may pass θ1d slightly before the impact is found.
        let s = -0.1 + 1.2 * i as f64 / 24.0;
        let (_, d1, d2) = m.eval(s);
        let (hp, dp, _) = m.eval(s + h);
        let (hm, dm, _) = m.eval(s - h);
        let fd1 = (hp - hm) / (2.0 * h);
        let fd2 = (dp - dm) / (2.0 * h);
        for k in 0..2 {
            assert!(
                (fd1[k] - d1[k]).abs() < 1e-7 * (1.0 + d1[k].abs()),
                "dh{k}/ds at s = {s}: {} vs fd {}",
                d1[k],
                fd1[k]
            );
            assert!(
                (fd2[k] - d2[k]).abs() < 1e-6 * (1.0 + d2[k].abs()),
                "d²h{k}/ds² at s = {s}: {} vs fd {}",
                d2[k],
                fd2[k]
            );
        }
        // The second derivative of h itself, by a second difference (checks the chain rule's
        // (θ⁻ − θ⁺)² independently of the first derivative).
        let (h0, _, _) = m.eval(s);
        let fd2h = (hp - 2.0 * h0 + hm) / (h * h);
        for k in 0..2 {
            assert!((fd2h[k] - d2[k]).abs() < 1e-4 * (1.0 + d2[k].abs()));
        }
    }
}

#[test]
fn controller_outputs_are_the_books_outputs() {
    let walker = SwitchingAngleThreeLink::default();
    let ctrl = controller(&walker, &walker.model);
    for i in 0..50 {
        let f = i as f64;
        let q = SVector::<f64, 3>::new(
            -0.5 + 0.02 * f,
            0.4 * (0.7 * f).sin(),
            0.5 + 0.3 * (1.3 * f).cos(),
        );
        let dq = SVector::<f64, 3>::new(1.0 + 0.1 * (0.3 * f).sin(), -2.0, 0.5 * (0.9 * f).cos());
        let (s, ds, y, dy) = ctrl.output_state(&q, &dq);
        assert!((s - (q[0] + THETA1_D) / (2.0 * THETA1_D)).abs() < 1e-14);
        assert!((ds - dq[0] / (2.0 * THETA1_D)).abs() < 1e-14);
        assert!(
            (y - book_y(&q)).amax() < 1e-13,
            "y {y} vs book {}",
            book_y(&q)
        );
        // ẏ = ∂y/∂q q̇, by central differences of the book's y.
        let eps = 1e-6;
        let mut fd = SVector::<f64, 2>::zeros();
        for j in 0..3 {
            let mut qp = q;
            let mut qm = q;
            qp[j] += eps;
            qm[j] -= eps;
            fd += (book_y(&qp) - book_y(&qm)) / (2.0 * eps) * dq[j];
        }
        assert!((dy - fd).amax() < 1e-7, "ẏ {dy} vs fd {fd}");
    }
}

#[test]
fn annihilator_cancels_the_inputs() {
    let model = ThreeLink::default();
    let act = actuators(&model);
    assert_eq!(act.b, model.input_matrix());
    let product = act.annihilator * act.b;
    assert_eq!(
        product,
        SMatrix::<f64, 1, 2>::zeros(),
        "annihilator·B = {product}"
    );
    assert!(act.annihilator.norm() > 0.0);
    // B has full column rank: two independent torques.
    assert!(act.b.svd(false, false).singular_values.min() > 0.5);
    // And the phase runs forward: θ1 from θ⁺ = −θ1d to θ⁻ = θ1d.
    let p = phase(THETA1_D);
    assert!(p.theta_minus > p.theta_plus);
    assert_eq!(p.scale(), 1.0 / (2.0 * THETA1_D));
}

#[test]
fn initial_condition_is_on_the_zero_dynamics() {
    let (q, dq) = initial_pre_impact();
    assert_eq!(q[0], THETA1_D);
    assert!((q[1] + THETA1_D).abs() < 1e-15);
    assert_eq!(dq[0], OMEGA1_MINUS);
    let walker = SwitchingAngleThreeLink::default();
    let ctrl = controller(&walker, &walker.model);
    let (s, _, y, dy) = ctrl.output_state(&q, &dq);
    assert!((s - 1.0).abs() < 1e-15);
    assert!(y.amax() < 1e-15 && dy.amax() < 1e-13, "y {y}, ẏ {dy}");
    // θ̇2⁻ as in the book's `sigma_three_link`, written out independently.
    let a = COEFFICIENTS;
    let (t, d, w) = (THETA1_D, THETA1_D, OMEGA1_MINUS);
    let dth2 = -(1.0 - 3.0 * a[5] * t * t + a[5] * d * d - 4.0 * a[6] * t.powi(3)
        + 2.0 * a[6] * t * d * d
        - 5.0 * a[7] * t.powi(4)
        + 3.0 * a[7] * t * t * d * d
        - 2.0 * a[4] * t)
        * w;
    let dth3 = (a[1] + 2.0 * a[2] * t + 3.0 * a[3] * t * t) * w;
    assert!((dq[1] - dth2).abs() < 1e-13, "{} vs book {dth2}", dq[1]);
    assert!((dq[2] - dth3).abs() < 1e-13, "{} vs book {dth3}", dq[2]);
    // The guard of the wrapped model is the book's event: positive after impact, zero here.
    assert_eq!(walker.touchdown_guard(&q), 0.0);
    let plus = impact(&walker, &q, &dq).unwrap();
    assert!(walker.touchdown_guard(&plus.q_plus) > 0.0);
}

/// Why the example wraps the model: with the book's coefficients the leg-symmetry guard of
/// [`ThreeLink`] is negative whenever it is armed, so its falling crossing is the jump where the
/// legs pass each other, not θ1 = θ1d.
#[test]
fn the_models_own_guard_would_end_the_step_at_the_scuff() {
    let model = ThreeLink::default();
    let motion = ThreeLinkMotion::default();
    let mut crossed = false;
    for i in 1..100 {
        let th = -THETA1_D + 2.0 * THETA1_D * i as f64 / 100.0;
        let (q, _) = zero_dynamics_state(&motion, th, 1.0);
        let g = model.touchdown_guard(&q);
        // Armed (swing leg ahead) ⇒ negative: never reaches zero from above before θ1d.
        if q[1] < q[0] {
            crossed = true;
            assert!(g < 0.0, "guard {g} at θ1 = {th}");
            assert!(model.swing_foot_bottom(&q).y < 0.0);
        } else {
            assert_eq!(g, 1.0);
        }
    }
    assert!(crossed);
    // And simulating with it ends the step where the legs coincide (a zero-length step).
    let (q0, dq0) = initial_pre_impact();
    let plus = impact(&model, &q0, &dq0).unwrap();
    let mut ctrl = controller(&model, &model);
    let mut opts = step_options();
    opts.check_impact = false;
    opts.check_ground_reaction = false;
    match step::<_, _, 3, 5, 6>(&model, &mut ctrl, &plus.q_plus, &plus.dq_plus, &opts) {
        Ok(s) => {
            assert!(s.q_minus[0] < 0.5 * THETA1_D, "θ1⁻ = {}", s.q_minus[0]);
            assert!((s.q_minus[0] - s.q_minus[1]).abs() < 1e-9);
            assert!(s.length.abs() < 1e-9, "length {}", s.length);
        }
        Err(e) => println!("plain guard: step failed ({e})"),
    }
}

// ---------------------------------------------------------------------------------------------
// The orbit

#[test]
fn transient_converges_and_orbit_is_stable() {
    let r = orbit();
    assert_eq!(r.transient.len(), DEFAULT_STEPS);
    let changes: Vec<f64> = r.transient.iter().map(|t| t.post_impact_change).collect();
    println!("post-impact changes: {changes:?}");
    println!(
        "durations: {:?}",
        r.transient.iter().map(|t| t.duration).collect::<Vec<_>>()
    );
    // Successive post-impact states approach a fixed point: the changes shrink geometrically.
    for w in changes.windows(2).skip(1) {
        assert!(w[1] < w[0], "changes {changes:?}");
    }
    assert!(*changes.last().unwrap() < 1e-6);
    assert!(changes.last().unwrap() / changes[1] < 1e-3);
    println!("eigenvalues: {:?}", r.eigenvalues);
    assert_eq!(r.eigenvalues.len(), 6);
    assert!(r.eigenvalues.iter().all(|e| e.modulus() < 1.0));
    assert!(r.spectral_radius() < 1.0 && r.spectral_radius() > 0.0);
    // The dominant multiplier is what the transient shows: the ratio of successive changes.
    let n = changes.len();
    let ratio = changes[n - 2] / changes[n - 3];
    println!(
        "transient contraction {ratio}, spectral radius {}",
        r.spectral_radius()
    );
    assert!(
        (ratio - r.spectral_radius()).abs() < 1e-3,
        "transient ratio {ratio} vs λ {}",
        r.spectral_radius()
    );
    // Finite-time convergence makes the full-order map effectively rank one: the other five
    // multipliers are finite-difference noise.
    assert!(r.eigenvalues[1].modulus() < 1e-4, "{:?}", r.eigenvalues);
}

#[test]
fn orbit_is_periodic_with_the_books_switching_angle() {
    let r = orbit();
    println!(
        "pre-impact q = {:?}, dq = {:?}\npost-impact q = {:?}, dq = {:?}",
        r.pre_impact.q, r.pre_impact.dq, r.post_impact.q, r.post_impact.dq
    );
    println!(
        "period {} s, length {} m, speed {} m/s, impulse {:?}, Newton iterations {}, residual {:e}",
        r.step_period, r.step_length, r.speed, r.impact_impulse, r.newton_iterations, r.residual
    );
    assert!(r.residual < 1e-8);
    // Re-simulate one step from the reported fixed point, independently of the search.
    let walker = SwitchingAngleThreeLink::default();
    let mut ctrl = controller(&walker, &walker.model);
    let x = join::<3, 6>(&r.post_impact.q_vector(), &r.post_impact.dq_vector());
    let s = step::<_, _, 3, 5, 6>(
        &walker,
        &mut ctrl,
        &r.post_impact.q_vector(),
        &r.post_impact.dq_vector(),
        &step_options(),
    )
    .unwrap();
    let next = join::<3, 6>(&s.impact.q_plus, &s.impact.dq_plus);
    assert!(
        (next - x).amax() < 1e-8,
        "‖P(x) − x‖ = {:e}",
        (next - x).amax()
    );
    assert!((s.duration - r.step_period).abs() < 1e-8);
    // Impact at θ1 = θ1d with the legs symmetric (y2 = 0 there): θ2⁻ = −θ1d.
    assert!((r.pre_impact.q[0] - THETA1_D).abs() < 1e-9);
    assert!((r.pre_impact.q[1] + THETA1_D).abs() < 1e-8);
    assert!((r.step_length - 2.0 * THETA1_D.sin()).abs() < 1e-8);
    // Period and speed.
    assert!(r.step_period.is_finite() && r.step_period > 0.0);
    assert!(r.speed.is_finite() && r.speed > 0.0);
    assert!((r.speed - r.step_length / r.step_period).abs() < 1e-12);
    // The library's physical checks held (μ = 0.8): the impulse is in the friction cone.
    assert!(step_options().check_impact && step_options().check_ground_reaction);
    assert!(r.impact_impulse[1] > 0.0);
    assert!((r.impact_impulse[0] / r.impact_impulse[1]).abs() < 0.8);
}

#[test]
fn outputs_vanish_before_impact_on_the_orbit() {
    let r = orbit();
    let walker = SwitchingAngleThreeLink::default();
    let ctrl = controller(&walker, &walker.model);
    let (s, ds, y, dy) = ctrl.output_state(&r.pre_impact.q_vector(), &r.pre_impact.dq_vector());
    println!("pre-impact: s = {s}, ṡ = {ds}, y = {y:?}, ẏ = {dy:?}");
    assert!((s - 1.0).abs() < 1e-9);
    assert!(ds > 0.0);
    assert!(y.amax() < 1e-8 && dy.amax() < 1e-7, "y {y}, ẏ {dy}");
    // After impact the outputs are off the surface (the impact is not hybrid invariant for y1);
    // it is the finite-time feedback that brings them back within the step.
    let (_, _, y_plus, _) =
        ctrl.output_state(&r.post_impact.q_vector(), &r.post_impact.dq_vector());
    println!("post-impact y = {y_plus:?}");
    assert!(y_plus[0].abs() > 1e-2);
}

/// Along one step of the orbit, watched through the integrator's observer: y leaves its
/// post-impact value, reaches zero in finite time and then stays there to integrator tolerance.
#[test]
fn outputs_stay_on_the_constraint_surface_after_settling() {
    let r = orbit();
    let walker = SwitchingAngleThreeLink::default();
    let ctrl = controller(&walker, &walker.model);
    let probe = ctrl.clone();
    let mut flow = Flow(ctrl);
    let mut guard = FnEvent::new(
        EventSpec::terminal(Direction::Falling).armed_when_positive(),
        |_t: f64, x: &SVector<f64, 6>| THETA1_D - x[0],
    );
    let opts = step_options();
    let x0 = join::<3, 6>(&r.post_impact.q_vector(), &r.post_impact.dq_vector());
    // (t, |y|∞, |ẏ|∞, cond L_gL_f y) at the end and the interior of every accepted step.
    let mut samples: Vec<(f64, f64, f64, f64)> = Vec::new();
    let sol = Integrator::new(opts.integrator)
        .unwrap()
        .integrate(
            &mut flow,
            &mut guard,
            0.0,
            x0,
            opts.max_duration,
            &mut |d| {
                for k in 1..=4 {
                    let t = d.t_start() + d.h() * k as f64 / 4.0;
                    let (q, dq) = split::<3, 6>(&d.eval(t));
                    let (_, _, y, dy) = probe.output_state(&q, &dq);
                    samples.push((t, y.amax(), dy.amax(), probe.decoupling_condition(&q, &dq)));
                }
            },
        )
        .unwrap();
    let t_end = sol.event.expect("impact").t;
    assert!((t_end - r.step_period).abs() < 1e-8);
    // Post-impact the outputs are well off the surface…
    let (t0, y0, ..) = samples[0];
    assert!(t0 < 1e-2 && y0 > 1e-2, "|y| = {y0} at t = {t0}");
    // …and over the last 15 % of the step they are zero to integrator tolerance.
    let late: Vec<_> = samples.iter().filter(|s| s.0 > 0.85 * t_end).collect();
    let worst_y = late.iter().map(|s| s.1).fold(0.0, f64::max);
    let worst_dy = late.iter().map(|s| s.2).fold(0.0, f64::max);
    // Reported: when |y| last exceeded 1e-9 (the finite-time settling, up to tolerance).
    let settle = samples
        .iter()
        .filter(|s| s.1 > 1e-9)
        .map(|s| s.0)
        .fold(0.0, f64::max);
    println!(
        "|y| last above 1e-9 at t = {settle:.4} s of {t_end:.4} s (ε = {EPSILON}, α = {ALPHA}); \
         over the last 15 %: max|y| = {worst_y:e}, max|ẏ| = {worst_dy:e} ({} samples)",
        late.len()
    );
    assert!(late.len() > 10);
    assert!(settle < 0.85 * t_end);
    assert!(worst_y < 1e-9, "max |y| late in the step {worst_y:e}");
    assert!(worst_dy < 1e-8, "max |ẏ| late in the step {worst_dy:e}");
    // The decoupling matrix stays well conditioned along the step.
    let worst_cond = samples.iter().map(|s| s.3).fold(0.0, f64::max);
    println!("largest condition number of L_gL_f y along the step: {worst_cond:.3}");
    assert!(worst_cond < 1e3);
}

#[test]
fn result_serialises_with_the_documented_fields() {
    let r = orbit();
    let v: serde_json::Value = serde_json::to_value(r).unwrap();
    for key in ["pre_impact", "step_period", "speed", "eigenvalues"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["pre_impact"]["q"].as_array().unwrap().len(), 3);
    assert_eq!(v["pre_impact"]["dq"].as_array().unwrap().len(), 3);
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), 6);
    assert!(v["eigenvalues"][0]["re"].is_f64());
    assert_eq!(v["step_period"].as_f64(), Some(r.step_period));
}

#[test]
fn zero_steps_is_an_error() {
    assert!(matches!(run(0), Err(ThreeLinkError::NoSteps)));
}

/// The orbit attracts from farther away than the book's initial condition (which starts within
/// 1e-4 of it): θ̇1⁻ = 1.45 and 2.0 reach the same fixed point. (From θ̇1⁻ ≤ 1.4 the walker
/// lacks the energy to vault over the stance leg and falls back during the first step.)
#[test]
fn orbit_attracts_perturbed_initial_conditions() {
    let r = orbit();
    for omega in [1.45, 2.0] {
        let other = run_from(omega, DEFAULT_STEPS).unwrap();
        let first = other.transient[0].post_impact_change;
        let last = other.transient.last().unwrap().post_impact_change;
        let d = (other.post_impact.q_vector() - r.post_impact.q_vector())
            .amax()
            .max((other.post_impact.dq_vector() - r.post_impact.dq_vector()).amax());
        println!("θ̇1⁻ = {omega}: first change {first:e}, last {last:e}, distance to orbit {d:e}");
        assert!(first > 1e-2, "not a real perturbation: {first}");
        assert!(last < 1e-4 * first);
        assert!(d < 1e-8, "converged to a different orbit ({d})");
    }
}
