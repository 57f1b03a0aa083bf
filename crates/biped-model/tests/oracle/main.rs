//! An independent numerical oracle for the generated equations of motion.
//!
//! The generated equations (emitted by a symbolic derivation in the xtask) are checked here
//! against a second derivation that shares nothing with the first except the parameter structs:
//!
//! * each model's bodies (centre-of-mass positions and orientations), its hip, swing-foot and
//!   stance-base points are written by hand from the models' verbal definitions (docs/model.md and
//!   the model notes below), NOT from `xtask/src/models/`, as plain Rust generic over a scalar;
//! * every derivative comes from forward-mode hyper-dual numbers, which give exact first and mixed
//!   second derivatives (no step size, no truncation error), so the oracle is accurate to
//!   rounding and a tight tolerance is meaningful;
//! * D, C, G, the energies, the point Jacobians, J̇q̇, D_e, E and the angular momentum are then
//!   assembled from the positions alone with the textbook formulas;
//! * the second foot's rolling contact: its point, the rolling constraint's Jacobian J and J̇q̇
//!   from the hand-written constraint function, and J q̇ against the velocity of the foot's
//!   material point at the contact, from the foot's rigid-body motion (centre and orientation).
//!
//! Agreement to 1e-10 of each quantity's scale at a few thousand seeded random states, for the
//! default and for random parameter sets, is strong evidence that both paths describe the same
//! mechanics. The `oracle_*` self-tests at the end show that the comparison is tight enough to
//! catch a 1e-7 relative parameter error, and that the oracle itself reproduces closed forms.
//!
//! Run with `-- --nocapture` to see, per model and quantity, the largest discrepancy found.

use biped_model::{Compass, Human6, Model, RoundFoot, Subject, ThreeLink};
use biped_model::{
    CompassParams, Human6Params, ParamSpec, Range, RoundfootParams, ThreelinkParams,
};
use nalgebra::{SMatrix, SVector, Vector2};
use std::collections::BTreeMap;
use std::ops::{Add, Mul, Neg, Sub};

/// Agreement required, relative to the scale (largest entry + 1) of the compared quantity.
pub(crate) const TOL: f64 = 1e-10;
/// Random states per parameter set.
pub(crate) const STATES: usize = 200;
/// Random parameter sets per model, on top of the default ones.
pub(crate) const RANDOM_PARAM_SETS: usize = 8;
/// Bounds of the random states: angles [rad], angular velocities [rad/s].
pub(crate) const ANGLE_BOUND: f64 = 1.2;
pub(crate) const RATE_BOUND: f64 = 3.0;
/// Fixed seed: every run sees the same states, so a failure is reproducible.
pub(crate) const SEED: u64 = 0x0b1_ed00_ac1e;

mod assemble;
mod compare;
mod dual;
mod random;
mod walkers;

use assemble::*;
use compare::*;
use dual::*;
use random::*;
use walkers::*;

// ---- the oracle tests -----------------------------------------------------------------------------

#[test]
fn compass_matches_oracle() {
    let mut rng = Rng::new(1);
    let mut ck = Checker::new("compass");
    let model = Compass::default();
    ck.run("default", model.params(), &model, &mut rng);
    for k in 0..RANDOM_PARAM_SETS {
        let model = Compass::new(random_compass(&mut rng)).unwrap();
        ck.run(&format!("random set {k}"), model.params(), &model, &mut rng);
    }
    ck.report();
}

#[test]
fn roundfoot_matches_oracle() {
    let mut rng = Rng::new(2);
    let mut ck = Checker::new("roundfoot");
    let model = RoundFoot::default();
    ck.run("default", model.params(), &model, &mut rng);
    for k in 0..RANDOM_PARAM_SETS {
        let model = RoundFoot::new(random_roundfoot(&mut rng)).unwrap();
        ck.run(&format!("random set {k}"), model.params(), &model, &mut rng);
    }
    ck.report();
}

#[test]
fn threelink_matches_oracle() {
    let mut rng = Rng::new(3);
    let mut ck = Checker::new("threelink");
    let model = ThreeLink::default();
    ck.run("default", model.params(), &model, &mut rng);
    for k in 0..RANDOM_PARAM_SETS {
        let model = ThreeLink::new(random_threelink(&mut rng)).unwrap();
        ck.run(&format!("random set {k}"), model.params(), &model, &mut rng);
    }
    ck.report();
}

#[test]
fn human6_matches_oracle() {
    let mut rng = Rng::new(4);
    let mut ck = Checker::new("human6");
    for subject in Subject::ALL {
        let model = Human6::for_subject(subject);
        ck.run(subject.name(), model.params(), &model, &mut rng);
    }
    for k in 0..RANDOM_PARAM_SETS {
        let model = Human6::new(random_human6(&mut rng)).unwrap();
        ck.run(&format!("random set {k}"), model.params(), &model, &mut rng);
    }
    ck.report();
}

// ---- self-tests of the oracle ---------------------------------------------------------------------

/// The hyper-dual rules reproduce hand-derived first and mixed second derivatives of
/// f(x, y) = sin(x·y)·cos(x) − 3x.
#[test]
fn oracle_hyperdual_derivatives_are_exact() {
    let f = |x: HyperDual, y: HyperDual| (x * y).sin() * x.cos() - x * 3.0;
    for &(x, y) in &[(0.3, -1.1), (1.2, 0.7), (-0.8, 2.5)] {
        let hd = f(
            HyperDual {
                re: x,
                e1: 1.0,
                e2: 0.0,
                e12: 0.0,
            },
            HyperDual {
                re: y,
                e1: 0.0,
                e2: 1.0,
                e12: 0.0,
            },
        );
        let xx = f(
            HyperDual {
                re: x,
                e1: 1.0,
                e2: 1.0,
                e12: 0.0,
            },
            HyperDual::cst(y),
        );
        let (s, c, sx, cx) = ((x * y).sin(), (x * y).cos(), x.sin(), x.cos());
        let fx = y * c * cx - s * sx - 3.0;
        let fy = x * c * cx;
        let fxy = c * cx - x * y * s * cx - x * c * sx;
        let fxx = -y * y * s * cx - 2.0 * y * c * sx - s * cx;
        for (name, got, want) in [
            ("f", hd.re, s * cx - 3.0 * x),
            ("df/dx", hd.e1, fx),
            ("df/dy", hd.e2, fy),
            ("d2f/dxdy", hd.e12, fxy),
            ("d2f/dx2", xx.e12, fxx),
        ] {
            assert!(
                (got - want).abs() <= 1e-14 * (1.0 + want.abs()),
                "{name} at ({x}, {y}): hyper-dual {got}, closed form {want}"
            );
        }
    }
}

/// The oracle's compass D and G equal the textbook closed form (Goswami et al. 1998):
/// D = [[m a² + (m_h + m) l², −m l b cos(θ_st − θ_sw)], [·, m b²]],
/// G = −g [(m_h l + m a + m l) sin θ_st, −m b sin θ_sw] (world angles: slope-independent).
#[test]
fn oracle_compass_matches_closed_form() {
    let mut rng = Rng::new(5);
    for _ in 0..50 {
        let p = random_compass(&mut rng);
        let q: [f64; 2] = rng.array(ANGLE_BOUND);
        let tape = Tape::new(&Pinned(&p), &q);
        let d = tape.mass_matrix();
        let g = tape.grad(|c| potential(c, p.gravity()));
        let (m, mh, a, b, l) = (p.m_leg, p.m_hip, p.a, p.b, p.a + p.b);
        let d12 = -m * l * b * (q[0] - q[1]).cos();
        let want_d = [[m * a * a + (mh + m) * l * l, d12], [d12, m * b * b]];
        let want_g = [
            -p.g * (mh * l + m * a + m * l) * q[0].sin(),
            p.g * m * b * q[1].sin(),
        ];
        for r in 0..2 {
            assert!(
                (g[r] - want_g[r]).abs() <= 1e-12 * (1.0 + want_g[r].abs()),
                "G[{r}]: oracle {g:?}, closed form {want_g:?}"
            );
            for c in 0..2 {
                assert!(
                    (d[r][c] - want_d[r][c]).abs() <= 1e-12 * (1.0 + want_d[r][c].abs()),
                    "D: oracle {d:?}, closed form {want_d:?}"
                );
            }
        }
    }
}

/// The comparison is sharp: an oracle whose parameters differ from the model's by a relative
/// 1e-7 (or a zero-default parameter set to 1e-6) is rejected, and for the expected quantity.
#[test]
fn oracle_detects_small_parameter_errors() {
    fn rejects<W: Walker<N>, M: Model<N, NE>, const N: usize, const NE: usize>(
        wrong: &W,
        model: &M,
        expected: &str,
    ) {
        let mut rng = Rng::new(6);
        let mut ck = Checker::new("perturbed");
        let msg = (0..20)
            .find_map(|_| {
                ck.check_state(wrong, model, &RandomState::draw(&mut rng))
                    .err()
            })
            .expect("a perturbed oracle must be rejected");
        assert!(
            msg.contains(expected),
            "expected a mismatch in `{expected}`, got:\n{msg}"
        );
    }
    let eps = 1e-7;

    let model = Compass::default();
    let p = *model.params();
    rejects(
        &CompassParams {
            m_leg: p.m_leg * (1.0 + eps),
            ..p
        },
        &model,
        "D (mass_matrix)",
    );
    // With world-vertical angles the compass's G does not depend on γ; the ground-frame points do.
    rejects(
        &CompassParams {
            slope: p.slope * (1.0 + eps),
            ..p
        },
        &model,
        "hip",
    );

    let model = RoundFoot::default();
    let p = *model.params();
    rejects(
        &RoundfootParams {
            inertia: p.inertia * (1.0 + eps),
            ..p
        },
        &model,
        "D (mass_matrix)",
    );
    rejects(
        &RoundfootParams {
            radius: p.radius * (1.0 + eps),
            ..p
        },
        &model,
        "E (swing_contact_jacobian)",
    );

    let model = ThreeLink::default();
    let p = *model.params();
    rejects(
        &ThreelinkParams {
            l_torso: p.l_torso * (1.0 + eps),
            ..p
        },
        &model,
        "C (coriolis_matrix)",
    );

    let model = Human6::default();
    let p = *model.params();
    rejects(
        &Human6Params {
            foot_com_offset: 1e-6,
            ..p
        },
        &model,
        "D (mass_matrix)",
    );
    rejects(
        &Human6Params {
            ankle_offset_angle: 1e-6,
            ..p
        },
        &model,
        "swing_foot_bottom",
    );
    rejects(
        &Human6Params { slope: 1e-6, ..p },
        &model,
        "potential_energy",
    );
    // The foot radius enters the swing foot's rolling constraint (R·φ_sw) beyond its geometry.
    rejects(
        &Human6Params {
            radius: p.radius * (1.0 + eps),
            ..p
        },
        &model,
        "swing_rolling J dq (material)",
    );
    rejects(
        &Human6Params {
            m_foot: p.m_foot * (1.0 + eps),
            ..p
        },
        &model,
        "D_e (extended_mass_matrix)",
    );
}
