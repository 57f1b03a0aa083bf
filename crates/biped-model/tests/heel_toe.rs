//! The heel-to-toe foot (docs/foot.md, "Tests"):
//!
//! * **regression**: today's round foot described as a heel-to-toe foot (one circle cut into
//!   three arcs) gives every model function of [`Human6`] to 1e-12;
//! * **junctions**: on either side of an arc junction of either foot, positions, the mass
//!   matrix, gravity, energies and the contact Jacobians agree (the arcs are tangent), and the
//!   stance foot's material point at its contact is at rest on both descriptions;
//! * **passive flow** across both stance junctions (RK4 stopped at each junction) conserves
//!   energy to 1e-9 relative with the contact point at rest;
//! * **Jacobians** of every arc against Richardson-extrapolated central differences of the
//!   positions to 1e-9.
//!
//! Random states come from a fixed-seed proptest runner, so every run is the same.

use biped_model::{Arc, HeelToe, Human6, Model, Subject};
use nalgebra::{SMatrix, SVector, Vector2};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

type Q = SVector<f64, 6>;

fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[36; 32]))
}

fn q_strategy(bound: f64) -> impl Strategy<Value = Q> {
    proptest::collection::vec(-bound..bound, 6).prop_map(|v| Q::from_column_slice(&v))
}

/// `|a − b| ≤ tol·(1 + |b|)` entrywise, with a message.
fn close<const R: usize, const C: usize>(
    what: &str,
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    tol: f64,
) -> Result<(), TestCaseError> {
    let err = (a - b).amax();
    prop_assert!(
        err <= tol * (1.0 + b.amax()),
        "{what}: differ by {err:e}\n{a}\n{b}"
    );
    Ok(())
}

fn scalar(what: &str, a: f64, b: f64, tol: f64) -> Result<(), TestCaseError> {
    close(
        what,
        &SMatrix::<f64, 1, 1>::new(a),
        &SMatrix::<f64, 1, 1>::new(b),
        tol,
    )
}

/// Every function of the [`Model`] interface at (q, q̇), of two models, to `tol`.
fn same_model<A: Model<6, 8>, B: Model<6, 8>>(
    a: &A,
    b: &B,
    q: &Q,
    dq: &Q,
    tol: f64,
) -> Result<(), TestCaseError> {
    let (da, ha) = a.dynamics(q, dq);
    let (db, hb) = b.dynamics(q, dq);
    close("D", &da, &db, tol)?;
    close("C q̇ + G", &ha, &hb, tol)?;
    close("G", &a.gravity(q), &b.gravity(q), tol)?;
    let (pa, ja, jda) = a.hip_kinematics(q, dq);
    let (pb, jb, jdb) = b.hip_kinematics(q, dq);
    close("hip", &pa, &pb, tol)?;
    close("hip J", &ja, &jb, tol)?;
    close("hip J̇q̇", &jda, &jdb, tol)?;
    close("stance base", &a.stance_base(q), &b.stance_base(q), tol)?;
    close(
        "stance base J",
        &a.stance_base_jacobian(q),
        &b.stance_base_jacobian(q),
        tol,
    )?;
    close(
        "swing bottom",
        &a.swing_foot_bottom(q),
        &b.swing_foot_bottom(q),
        tol,
    )?;
    close(
        "swing bottom J",
        &a.swing_foot_bottom_jacobian(q),
        &b.swing_foot_bottom_jacobian(q),
        tol,
    )?;
    let (ra, rja, rjda) = a.swing_rolling_kinematics(q, dq);
    let (rb, rjb, rjdb) = b.swing_rolling_kinematics(q, dq);
    close("ρ", &ra, &rb, tol)?;
    close("ρ J", &rja, &rjb, tol)?;
    close("ρ J̇q̇", &rjda, &rjdb, tol)?;
    close("mass moment", &a.mass_moment(q), &b.mass_moment(q), tol)?;
    close(
        "D_e",
        &a.extended_mass_matrix(q),
        &b.extended_mass_matrix(q),
        tol,
    )?;
    close(
        "E",
        &a.swing_contact_jacobian(q),
        &b.swing_contact_jacobian(q),
        tol,
    )?;
    scalar("guard", a.touchdown_guard(q), b.touchdown_guard(q), tol)?;
    scalar("T", a.kinetic_energy(q, dq), b.kinetic_energy(q, dq), tol)?;
    scalar("V", a.potential_energy(q), b.potential_energy(q), tol)?;
    let qdd = a.forward_dynamics(q, dq, &Q::zeros()).unwrap();
    close(
        "ground reaction",
        &a.ground_reaction(q, dq, &qdd),
        &b.ground_reaction(q, dq, &qdd),
        tol,
    )?;
    Ok(())
}

#[test]
fn one_circle_cut_into_three_repeats_the_round_foot() {
    for subject in Subject::ALL {
        let round = Human6::for_subject(subject);
        let cut = HeelToe::round_equivalent(&round, 0.05, -0.08).unwrap();
        runner(256)
            .run(&(q_strategy(0.8), q_strategy(3.0)), |(q, dq)| {
                same_model(&cut, &round, &q, &dq, 1e-12)
            })
            .unwrap();
    }
}

/// q with the stance foot's pitch set to `stance` (through q5) and the swing foot's to
/// `swing` (through q6).
fn with_pitches(q: &Q, stance: f64, swing: f64) -> Q {
    let mut q = *q;
    q[4] += stance - HeelToe::stance_pitch(&q);
    q[5] += swing - HeelToe::swing_pitch(&q);
    q
}

/// The stance foot's ankle and the velocity of its material point at the contact point, from
/// the ankle's motion (central differences along q + t·q̇) and the foot's rotation rate.
fn stance_contact_velocity(model: &HeelToe, q: &Q, dq: &Q) -> Vector2<f64> {
    const H: f64 = 1e-6;
    let ankle = |q: &Q| model.skeleton(q)[1];
    let v_ankle = (ankle(&(q + dq * H)) - ankle(&(q - dq * H))) / (2.0 * H);
    let omega = dq[0] + dq[2] + dq[4];
    let r = model.stance_contact(q) - ankle(q);
    v_ankle + omega * Vector2::new(-r.y, r.x)
}

#[test]
fn junctions_join_the_arcs_without_a_jump() {
    let model = HeelToe::default();
    let sole = *model.sole();
    let mid_pitch = 0.5 * (sole.heel_junction() + sole.toe_junction());
    runner(128)
        .run(&(q_strategy(0.6), q_strategy(3.0)), |(q, dq)| {
            // Stance junctions, the swing foot flat.
            for (junction, a, b) in [
                (sole.heel_junction(), Arc::Heel, Arc::Mid),
                (sole.toe_junction(), Arc::Mid, Arc::Toe),
            ] {
                let q = with_pitches(&q, junction, mid_pitch);
                let (pa, pb) = (model.piece(a, Arc::Mid), model.piece(b, Arc::Mid));
                let (oa, ob) = (sole.roll_offset(a), sole.roll_offset(b));
                let shift = |v: Vector2<f64>, o: f64| Vector2::new(v.x + o, v.y);
                close("hip", &shift(pa.hip(&q), oa), &shift(pb.hip(&q), ob), 1e-12)?;
                close("D", &pa.mass_matrix(&q), &pb.mass_matrix(&q), 1e-12)?;
                close("G", &pa.gravity(&q), &pb.gravity(&q), 1e-12)?;
                close("hip J", &pa.hip_jacobian(&q), &pb.hip_jacobian(&q), 1e-12)?;
                close(
                    "mass moment J",
                    &pa.mass_moment_jacobian(&q),
                    &pb.mass_moment_jacobian(&q),
                    1e-12,
                )?;
                // The contact point is one point of the ground under both arcs.
                let contact = |p: &biped_model::Human6Arcs, o: f64| shift(p.stance_base(&q), o).x;
                scalar("contact x", contact(pa, oa), contact(pb, ob), 1e-12)?;
                // The foot's material point there is at rest, on either side (far enough
                // that the differences do not straddle the junction, where the path's
                // curvature jumps).
                for side in [-1e-4, 1e-4] {
                    let qs = with_pitches(&q, junction + side, mid_pitch);
                    let v = stance_contact_velocity(&model, &qs, &dq);
                    prop_assert!(v.norm() <= 1e-7 * (1.0 + dq.amax()), "slip {v}");
                }
            }
            // Swing junctions, the stance foot flat.
            for (junction, a, b) in [
                (sole.heel_junction(), Arc::Heel, Arc::Mid),
                (sole.toe_junction(), Arc::Mid, Arc::Toe),
            ] {
                let q = with_pitches(&q, mid_pitch, junction);
                let (pa, pb) = (model.piece(Arc::Mid, a), model.piece(Arc::Mid, b));
                close(
                    "swing bottom",
                    &pa.swing_foot_bottom(&q),
                    &pb.swing_foot_bottom(&q),
                    1e-12,
                )?;
                close(
                    "swing rolling J",
                    &pa.swing_rolling_jacobian(&q),
                    &pb.swing_rolling_jacobian(&q),
                    1e-12,
                )?;
                close(
                    "E",
                    &pa.swing_contact_jacobian(&q),
                    &pb.swing_contact_jacobian(&q),
                    1e-12,
                )?;
                // ρ as the heel-to-toe model gives it is continuous through the junction.
                let below = with_pitches(&q, mid_pitch, junction - 1e-10);
                let above = with_pitches(&q, mid_pitch, junction + 1e-10);
                close(
                    "ρ",
                    &model.swing_rolling_constraint(&below),
                    &model.swing_rolling_constraint(&above),
                    1e-8,
                )?;
            }
            Ok(())
        })
        .unwrap();
}

/// Stiffness of the conservative joint springs that hold the body nearly rigid while its
/// stance foot rolls \[N·m/rad\].
const SPRING: f64 = 300.0;

/// The joint springs' torques (q2…q6 toward `rest`) and their energy.
fn springs(q: &Q, rest: &Q) -> (Q, f64) {
    let mut torque = Q::zeros();
    let mut energy = 0.0;
    for i in 1..6 {
        torque[i] = -SPRING * (q[i] - rest[i]);
        energy += 0.5 * SPRING * (q[i] - rest[i]).powi(2);
    }
    (torque, energy)
}

/// One RK4 step of the flow under the joint springs alone (a conservative system), on one
/// piece of the model throughout (a domain's flow: smooth, continued past its junction).
fn rk4(model: &biped_model::Human6Arcs, rest: &Q, x: &(Q, Q), h: f64) -> (Q, Q) {
    let f = |q: &Q, dq: &Q| -> (Q, Q) {
        (
            *dq,
            model
                .forward_dynamics(q, dq, &springs(q, rest).0)
                .expect("D positive definite"),
        )
    };
    let (q, dq) = x;
    let k1 = f(q, dq);
    let k2 = f(&(q + k1.0 * (h / 2.0)), &(dq + k1.1 * (h / 2.0)));
    let k3 = f(&(q + k2.0 * (h / 2.0)), &(dq + k2.1 * (h / 2.0)));
    let k4 = f(&(q + k3.0 * h), &(dq + k3.1 * h));
    (
        q + (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (h / 6.0),
        dq + (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (h / 6.0),
    )
}

#[test]
fn passive_flow_across_the_junctions_conserves_energy() {
    let model = HeelToe::default();
    let sole = *model.sole();
    // Leaning forward, held nearly rigid by conservative joint springs, the stance foot on its
    // heel just before the flat part and rolling forward: it rolls over the flat part onto
    // the forefoot.
    let q0 = with_pitches(
        &Q::from([-0.15, 0.2, 0.0, 0.0, 0.0, 0.0]),
        sole.heel_junction() + 0.02,
        0.0,
    );
    let dq0 = Q::from([-4.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let total = |x: &(Q, Q)| model.energy(&x.0, &x.1) + springs(&x.0, &q0).1;
    let mut x = (q0, dq0);
    let e0 = total(&x);
    let h = 1e-4;
    let mut crossings = Vec::new();
    let mut t = 0.0;
    while t < 0.15 {
        // The stance arc is the domain's mode: the flow stays on its piece until the pitch
        // reaches the junction (located by bisection on the step length), where the identity
        // reset hands the state to the next arc's piece.
        let arc = model.arcs(&x.0).0;
        let piece = model.piece(arc, Arc::Mid);
        let crossed = |y: &(Q, Q)| sole.arc_at(HeelToe::stance_pitch(&y.0)) != arc;
        let mut next = rk4(piece, &q0, &x, h);
        let mut step = h;
        if crossed(&next) {
            let next_arc = sole.arc_at(HeelToe::stance_pitch(&next.0));
            let junction = if arc == Arc::Heel || next_arc == Arc::Heel {
                sole.heel_junction()
            } else {
                sole.toe_junction()
            };
            let (mut lo, mut hi) = (0.0, h);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if crossed(&rk4(piece, &q0, &x, mid)) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            step = hi;
            next = rk4(piece, &q0, &x, step);
            let pitch = HeelToe::stance_pitch(&next.0);
            assert!((pitch - junction).abs() < 1e-12, "{pitch} vs {junction}");
            crossings.push((t + step, model.arcs(&next.0).0));
        }
        x = next;
        t += step;
        let pitch = HeelToe::stance_pitch(&x.0);
        let near = [sole.heel_junction(), sole.toe_junction()]
            .iter()
            .any(|j| (pitch - j).abs() < 1e-4);
        if !near {
            let v = stance_contact_velocity(&model, &x.0, &x.1);
            assert!(v.norm() < 1e-7, "slip {v} at t = {t}");
        }
    }
    let drift = (total(&x) - e0).abs() / e0.abs();
    assert_eq!(
        crossings.iter().map(|c| c.1).collect::<Vec<_>>(),
        vec![Arc::Mid, Arc::Toe],
        "{crossings:?}"
    );
    eprintln!("energy drift {drift:e} over {crossings:?}");
    assert!(drift < 1e-9, "energy drift {drift:e}");
}

/// Richardson-extrapolated central difference of `f` along direction `v` at `q`.
fn derivative(f: &dyn Fn(&Q) -> Vector2<f64>, q: &Q, v: &Q) -> Vector2<f64> {
    let d = |h: f64| (f(&(q + v * h)) - f(&(q - v * h))) / (2.0 * h);
    let h = 1e-3;
    (d(h / 2.0) * 4.0 - d(h)) / 3.0
}

#[test]
fn every_arcs_jacobians_agree_with_differences_of_its_positions() {
    let model = HeelToe::default();
    let sole = *model.sole();
    let pitch_of = |arc: Arc| match arc {
        Arc::Heel => sole.heel_junction() + 0.3,
        Arc::Mid => 0.5 * (sole.heel_junction() + sole.toe_junction()),
        Arc::Toe => sole.toe_junction() - 0.6,
    };
    runner(64)
        .run(&(q_strategy(0.6), q_strategy(2.0)), |(q, dq)| {
            for stance in Arc::ALL {
                for swing in Arc::ALL {
                    let q = with_pitches(&q, pitch_of(stance), pitch_of(swing));
                    prop_assert_eq!(model.arcs(&q), (stance, swing));
                    let hip = |q: &Q| model.hip(q);
                    let bottom = |q: &Q| model.swing_foot_bottom(q);
                    let base = |q: &Q| model.stance_base(q);
                    let rho = |q: &Q| model.swing_rolling_constraint(q);
                    let moment = |q: &Q| model.mass_moment(q);
                    close(
                        "hip J",
                        &(model.hip_jacobian(&q) * dq),
                        &derivative(&hip, &q, &dq),
                        1e-9,
                    )?;
                    close(
                        "swing bottom J",
                        &(model.swing_foot_bottom_jacobian(&q) * dq),
                        &derivative(&bottom, &q, &dq),
                        1e-9,
                    )?;
                    close(
                        "stance base J",
                        &(model.stance_base_jacobian(&q) * dq),
                        &derivative(&base, &q, &dq),
                        1e-9,
                    )?;
                    close(
                        "ρ J",
                        &(model.swing_rolling_jacobian(&q) * dq),
                        &derivative(&rho, &q, &dq),
                        1e-9,
                    )?;
                    close(
                        "mass moment J",
                        &(model.mass_moment_jacobian(&q) * dq),
                        &derivative(&moment, &q, &dq),
                        1e-9,
                    )?;
                    // J̇q̇: the derivative of J(q + t q̇) q̇ at t = 0.
                    let jq = |p: &Q| model.swing_rolling_jacobian(p) * dq;
                    close(
                        "ρ J̇q̇",
                        &model.swing_rolling_jdot_qdot(&q, &dq),
                        &derivative(&jq, &q, &dq),
                        1e-9,
                    )?;
                    let hq = |p: &Q| model.hip_jacobian(p) * dq;
                    close(
                        "hip J̇q̇",
                        &model.hip_jdot_qdot(&q, &dq),
                        &derivative(&hq, &q, &dq),
                        1e-9,
                    )?;
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn the_reference_foot_stands_flat_at_ankle_height() {
    for subject in Subject::ALL {
        let model = HeelToe::for_subject(subject);
        let design = biped_model::SoleDesign::for_height(subject.height());
        // Shank vertical, the foot at its flat pitch.
        let q = Q::from([0.0, 0.0, 0.0, 0.0, design.flat_pitch, design.flat_pitch]);
        let ankle = model.skeleton(&q)[1];
        assert!((ankle.y - design.ankle_height).abs() < 1e-14, "{ankle}");
        // The knee at Winter's knee height: shank plus ankle height.
        let knee = model.skeleton(&q)[2];
        assert!((knee.y - 0.285 * subject.height()).abs() < 1e-12, "{knee}");
        assert_eq!(model.arcs(&q), (Arc::Mid, Arc::Mid));
        assert!((model.total_mass() - subject.mass()).abs() < 1e-12);
    }
}
