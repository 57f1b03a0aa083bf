//! The passive compass gait with point feet.

use super::geom::{axmy, axpy, p, point_mass, u_cw};
use crate::mechanics::{Chain, Point};
use crate::spec::{Guard, ModelGlue, ModelSpec, Param, Range};
use crate::sym::{Arena, Id};

const COMPASS_PARAMS: &[Param] = &[
    Param {
        name: "m_hip",
        range: Range::NonNegative,
        doc: "Hip point mass m_h [kg].",
        default: Some(10.0),
        typical: None,
    },
    Param {
        name: "m_leg",
        range: Range::Positive,
        doc: "Point mass of each leg, m [kg].",
        default: Some(5.0),
        typical: None,
    },
    Param {
        name: "a",
        range: Range::Positive,
        doc: "Distance from the foot to a leg's mass [m].",
        default: Some(0.5),
        typical: None,
    },
    Param {
        name: "b",
        range: Range::Positive,
        doc: "Distance from the hip to a leg's mass [m]; leg length l = a + b.",
        default: Some(0.5),
        typical: None,
    },
    Param {
        name: "g",
        range: Range::Positive,
        doc: "Gravitational acceleration [m/s²].",
        default: Some(9.81),
        typical: None,
    },
    Param {
        name: "slope",
        range: Range::Slope,
        doc: "Ground slope γ [rad], positive descending toward +x.",
        default: Some(0.0525),
        typical: None,
    },
];

fn compass(a: &mut Arena, q: &[Id], base: Option<[Id; 2]>) -> Chain {
    let (m_hip, m, la, lb, slope) = (
        p(a, "m_hip"),
        p(a, "m_leg"),
        p(a, "a"),
        p(a, "b"),
        p(a, "slope"),
    );
    let l = a.add(la, lb);
    let toe = base.unwrap_or([a.zero(), a.zero()]);
    let u_st = u_cw(a, q[0], slope);
    let u_sw = u_cw(a, q[1], slope);
    let hip = axpy(a, toe, l, u_st);
    let st_mass = axpy(a, toe, la, u_st);
    let sw_mass = axmy(a, hip, lb, u_sw);
    let sw_foot = axmy(a, hip, l, u_sw);
    let bodies = vec![
        point_mass(a, m, st_mass),
        point_mass(a, m, sw_mass),
        point_mass(a, m_hip, hip),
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
        ],
        swing_contact: sw_foot,
    }
}

/// The compass model's description.
pub(super) fn spec() -> ModelSpec {
    ModelSpec {
        name: "compass",
        title: "Passive compass gait with point feet (Goswami et al. 1998); absolute leg angles from the world vertical, clockwise positive.",
        coords: &[
            ("theta_st", "stance leg angle from the world vertical [rad]"),
            ("theta_sw", "swing leg angle from the world vertical [rad]"),
        ],
        params: COMPASS_PARAMS,
        build: compass,
        model: ModelGlue {
            type_name: "Compass",
            doc: "The passive compass gait (point feet, two point-mass legs, hip mass).",
            base_point: "stance_foot",
            swing_point: "swing_foot",
            foot_radius: None,
            guard: Guard::LegSymmetry,
            relabel: &[0, 1, 1, 0],
        },
    }
}
