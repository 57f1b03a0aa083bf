//! The recorded quantities `biped human-likeness` rests on: the ground reaction, the joint
//! angles and the stride cycles (the command itself is tested in `tests/cli/human_likeness.rs`).

use biped_lab::strides::{joint_angles, stride_cycles};
use biped_measures::{CYCLE_SAMPLES, WARM_UP_STEPS};
use biped_model::{Model, Subject};
use biped_testkit::gaits::gait;
use biped_variability::walk::{WalkSpec, walk};
use nalgebra::SVector;

/// The ground reaction recorded along a step is the rate of change of the walker's linear
/// momentum plus its weight (Newton's second law for the whole body): integrated over the
/// step it must equal the momentum change minus the impulse of gravity. The reaction comes
/// from the controller's accelerations, the momentum from the integrated states, so the two
/// are independent.
#[test]
fn recorded_ground_reaction_integrates_to_the_momentum_change() {
    let f = gait(Subject::Average);
    let model = f.model().clone();
    let w = walk(&WalkSpec::new(f, None, 2).recorded());
    let (w, traj) = (w.record, w.trajectories);
    assert_eq!(traj.len(), 2);
    let tr = &traj[0];
    let n = tr.t.len();
    assert!(n > 20, "{n} samples");
    assert_eq!(tr.dq.len(), n);
    assert_eq!(tr.ground_reaction.len(), n);
    assert_eq!(tr.swing_height.len(), n);
    let mut impulse = nalgebra::Vector2::zeros();
    for k in 1..n {
        let dt = tr.t[k] - tr.t[k - 1];
        impulse += (tr.ground_reaction[k] + tr.ground_reaction[k - 1]) * (0.5 * dt);
    }
    let momentum = |k: usize| model.mass_moment_jacobian(&tr.q[k]) * tr.dq[k];
    let weight = -model.gravity_field() * model.total_mass();
    let expected = momentum(n - 1) - momentum(0) + weight * w.steps[0].duration;
    let scale = weight.norm() * w.steps[0].duration;
    assert!(
        (impulse - expected).norm() < 2e-3 * scale,
        "impulse {impulse:?} against momentum change {expected:?}"
    );
    // The stance foot carries the walker: the mean vertical reaction over a periodic step is
    // near the body weight (not equal: the impact turns the centre of mass from falling to
    // rising, so its vertical momentum at the step's end differs from its start).
    let mean_bw = impulse.y / scale;
    assert!((0.85..1.15).contains(&mean_bw), "{mean_bw}");
    // The swing foot starts and ends on the ground and is above it in mid-swing.
    assert!(tr.swing_height[0].abs() < 1e-6 && tr.swing_height[n - 1].abs() < 1e-6);
    assert!(tr.swing_height[n / 2] > 0.005, "{}", tr.swing_height[n / 2]);
}

#[test]
fn joint_angles_follow_the_biomechanics_convention() {
    // Stance thigh 0.3 rad forward, knees flexed by 0.2 and 0.5 rad, ankles 0.1 and −0.05.
    let q = SVector::<f64, 6>::from_column_slice(&[0.3, -0.6, -0.2, -0.5, 0.1, -0.05]);
    let st = joint_angles(&q, true);
    let sw = joint_angles(&q, false);
    let deg = f64::to_degrees;
    assert!((st[0] - deg(0.3)).abs() < 1e-12 && (st[1] - deg(0.2)).abs() < 1e-12);
    assert!((st[2] - deg(0.1)).abs() < 1e-12);
    assert!((sw[0] - deg(-0.3)).abs() < 1e-12 && (sw[1] - deg(0.5)).abs() < 1e-12);
    assert!((sw[2] - deg(-0.05)).abs() < 1e-12);
}

#[test]
fn periodic_strides_repeat_and_close_the_cycle() {
    let f = gait(Subject::Average);
    let model = f.model().clone();
    let bw = model.total_mass() * model.gravity_field().norm();
    let w = walk(&WalkSpec::new(f, None, WARM_UP_STEPS + 6).recorded());
    let (w, traj) = (w.record, w.trajectories);
    let c = stride_cycles(&w.steps, &traj, WARM_UP_STEPS, bw);
    assert_eq!(c.len(), 3);
    assert_eq!(c.clearance.len(), 6);
    for j in 0..3 {
        let (a, b) = (&c.angles[j][0], &c.angles[j][2]);
        let diff = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(diff < 1e-3, "joint {j}: strides differ by {diff} deg");
        // 100 % of one stride is 0 % of the next (the periodic gait closes its cycle).
        let close = (c.angles[j][0][CYCLE_SAMPLES - 1] - c.angles[j][1][0]).abs();
        assert!(
            close < 1e-3,
            "joint {j}: cycle does not close by {close} deg"
        );
    }
    // Mid-stance the stance foot carries roughly the body weight.
    let mid = c.stance_grf[0][50];
    assert!(mid > 0.3 && mid < 1.7, "{mid}");
}
