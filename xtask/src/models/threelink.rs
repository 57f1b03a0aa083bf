//! The three-link walker with torso (Westervelt et al. 2007).

use super::geom::{axmy, axpy, p, point_mass, u_cw};
use crate::mechanics::{Chain, Point};
use crate::spec::{Guard, ModelGlue, ModelSpec, Param, Range};
use crate::sym::{Arena, Id, Q};

const THREELINK_PARAMS: &[Param] = &[
    Param {
        name: "r",
        range: Range::Positive,
        doc: "Leg length r [m].",
        default: Some(1.0),
        typical: None,
    },
    Param {
        name: "m_leg",
        range: Range::Positive,
        doc: "Point mass of each leg at mid-leg, m [kg].",
        default: Some(5.0),
        typical: None,
    },
    Param {
        name: "m_hip",
        range: Range::NonNegative,
        doc: "Hip point mass M_H [kg].",
        default: Some(15.0),
        typical: None,
    },
    Param {
        name: "m_torso",
        range: Range::NonNegative,
        doc: "Torso point mass M_T [kg].",
        default: Some(10.0),
        typical: None,
    },
    Param {
        name: "l_torso",
        range: Range::NonNegative,
        doc: "Distance from the hip to the torso mass, L [m].",
        default: Some(0.5),
        typical: None,
    },
    Param {
        name: "g",
        range: Range::Positive,
        doc: "Gravitational acceleration [m/s²].",
        default: Some(9.8),
        typical: None,
    },
    Param {
        name: "slope",
        range: Range::Slope,
        doc: "Ground slope γ [rad], positive descending toward +x.",
        default: Some(0.0),
        typical: None,
    },
];

fn threelink(a: &mut Arena, q: &[Id], base: Option<[Id; 2]>) -> Chain {
    let (r, m, m_hip, m_torso, l_torso, slope) = (
        p(a, "r"),
        p(a, "m_leg"),
        p(a, "m_hip"),
        p(a, "m_torso"),
        p(a, "l_torso"),
        p(a, "slope"),
    );
    let toe = base.unwrap_or([a.zero(), a.zero()]);
    let u1 = u_cw(a, q[0], slope);
    let u2 = u_cw(a, q[1], slope);
    let u3 = u_cw(a, q[2], slope);
    let half_r = a.scale(Q::HALF, r);
    let hip = axpy(a, toe, r, u1);
    let st_mass = axpy(a, toe, half_r, u1);
    let sw_mass = axmy(a, hip, half_r, u2);
    let torso = axpy(a, hip, l_torso, u3);
    let sw_foot = axmy(a, hip, r, u2);
    let bodies = vec![
        point_mass(a, m, st_mass),
        point_mass(a, m, sw_mass),
        point_mass(a, m_hip, hip),
        point_mass(a, m_torso, torso),
    ];
    Chain {
        bodies,
        points: vec![
            Point {
                name: "hip",
                doc: "Hip [m].",
                position: hip,
                kinematics: true,
            },
            Point {
                name: "stance_foot",
                doc: "Stance foot (point contact) [m].",
                position: toe,
                kinematics: true,
            },
            Point {
                name: "swing_foot",
                doc: "Swing foot (point contact) [m].",
                position: sw_foot,
                kinematics: true,
            },
            Point {
                name: "torso",
                doc: "Torso mass [m].",
                position: torso,
                kinematics: false,
            },
        ],
        swing_contact: sw_foot,
    }
}

/// The threelink model's description.
pub(super) fn spec() -> ModelSpec {
    ModelSpec {
        name: "threelink",
        title: "Three-link walker with torso (Westervelt et al. 2007, §3.5); absolute angles from the world vertical, clockwise positive.",
        coords: &[
            ("theta1", "stance leg [rad]"),
            ("theta2", "swing leg [rad]"),
            ("theta3", "torso [rad]"),
        ],
        params: THREELINK_PARAMS,
        build: threelink,
        model: ModelGlue {
            type_name: "ThreeLink",
            doc: "The three-link walker with torso of Westervelt et al. (2007).",
            base_point: "stance_foot",
            swing_point: "swing_foot",
            foot_radius: None,
            guard: Guard::LegSymmetry,
            relabel: &[0, 1, 0, 1, 0, 0, 0, 0, 1],
        },
    }
}
