//! A walk's strides on the gait cycle (docs/human-likeness.md): joint angles at 0, 1, …, 100 %
//! from one leg's touchdown, that leg's vertical ground reaction over its stance, and the swing
//! foot's clearance.
//!
//! Stride k is the pair of steps (first + 2k, first + 2k + 1): the leg that lands at the first
//! step's start is in stance in the first step and swings in the second (the model has no double
//! support, so stance is the first step). The cycle is normalised in time, as in gait labs: point
//! p lies at p/100 of the stride's duration.

use biped_control::human::walk::{StepRecord, StepTrajectory};
use biped_measures::CYCLE_SAMPLES;
use nalgebra::SVector;

/// Hip flexion, knee flexion and ankle dorsiflexion \[deg\] of the leg in stance (`stance`) or
/// in swing (biomechanics convention, docs/control.md: the model has no trunk, so the thigh's
/// angle from vertical stands for hip flexion).
pub fn joint_angles(q: &SVector<f64, 6>, stance: bool) -> [f64; 3] {
    let [hip, knee, ankle] = if stance {
        [q[0], -q[2], q[4]]
    } else {
        [q[0] + q[1], -q[3], q[5]]
    };
    [hip.to_degrees(), knee.to_degrees(), ankle.to_degrees()]
}

/// Part of a step (fractions of its duration) in which the swing foot's clearance is taken: the
/// foot starts and ends a step on the ground, so its minimum over the whole step is zero.
pub const CLEARANCE_WINDOW: (f64, f64) = (0.25, 0.75);

/// The strides of a walk on the gait cycle.
#[derive(Clone, Debug, Default)]
pub struct StrideCycles {
    /// Hip, knee, ankle angles of each stride \[deg\].
    pub angles: [Vec<[f64; CYCLE_SAMPLES]>; 3],
    /// Vertical ground reaction over each stride's stance, 0–100 % of stance \[body weights\].
    pub stance_grf: Vec<[f64; CYCLE_SAMPLES]>,
    /// Smallest swing-foot height within [`CLEARANCE_WINDOW`] of each step of the strides \[m\].
    pub clearance: Vec<f64>,
}

impl StrideCycles {
    /// Number of strides.
    pub fn len(&self) -> usize {
        self.stance_grf.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.stance_grf.is_empty()
    }
}

/// The strides that start at step `first`, from the steps and their trajectories (same order,
/// one trajectory per completed step); `body_weight` \[N\] scales the ground reaction.
pub fn stride_cycles(
    steps: &[StepRecord],
    trajectories: &[StepTrajectory],
    first: usize,
    body_weight: f64,
) -> StrideCycles {
    let n = steps.len().min(trajectories.len());
    let mut out = StrideCycles::default();
    let last = CYCLE_SAMPLES - 1;
    let mut k = first;
    while k + 1 < n {
        let (d0, d1) = (steps[k].duration, steps[k + 1].duration);
        let (stance, swing) = (&trajectories[k], &trajectories[k + 1]);
        let stride = d0 + d1;
        let mut c = [[0.0; CYCLE_SAMPLES]; 3];
        let mut grf = [0.0; CYCLE_SAMPLES];
        for i in 0..CYCLE_SAMPLES {
            let t = stride * i as f64 / last as f64;
            let a = if t <= d0 {
                joint_angles(&stance.at(t), true)
            } else {
                joint_angles(&swing.at(t - d0), false)
            };
            for j in 0..3 {
                c[j][i] = a[j];
            }
            // The leg's stance: its step, and with a finite double support the next step's
            // double support, where it is the trailing leg.
            let ds = swing.double_support_duration;
            let ts = (d0 + ds) * i as f64 / last as f64;
            let force = if ds > 0.0 && ts > d0 {
                swing.other_reaction_at(ts - d0)
            } else {
                stance.ground_reaction_at(ts)
            };
            grf[i] = force.y / body_weight;
        }
        for j in 0..3 {
            out.angles[j].push(c[j]);
        }
        out.stance_grf.push(grf);
        for (tr, d) in [(stance, d0), (swing, d1)] {
            let (a, b) = (CLEARANCE_WINDOW.0 * d, CLEARANCE_WINDOW.1 * d);
            let lowest =
                tr.t.iter()
                    .zip(&tr.swing_height)
                    .filter(|(t, _)| (a..=b).contains(*t))
                    .map(|(_, h)| *h)
                    .fold(f64::INFINITY, f64::min);
            if lowest.is_finite() {
                out.clearance.push(lowest);
            }
        }
        k += 2;
    }
    out
}
