//! The round-foot passive walker.

use super::geom::{axmy, axpy, p, u_cw};
use crate::mechanics::{Body, Chain, Point};
use crate::spec::{Guard, ModelGlue, ModelSpec, Param, Range};
use crate::sym::{Arena, Id};

const ROUNDFOOT_PARAMS: &[Param] = &[
    Param {
        name: "m_hip",
        range: Range::NonNegative,
        doc: "Hip point mass M [kg].",
        default: Some(1.0),
        typical: None,
    },
    Param {
        name: "m_leg",
        range: Range::Positive,
        doc: "Mass of each leg, m [kg].",
        default: Some(0.5),
        typical: None,
    },
    Param {
        name: "c",
        range: Range::NonNegative,
        doc: "Distance from the hip to a leg's centre of mass, on the leg line [m].",
        default: Some(0.5),
        typical: None,
    },
    Param {
        name: "inertia",
        range: Range::NonNegative,
        doc: "Moment of inertia of a leg about its centre of mass [kg·m²].",
        default: Some(0.02),
        typical: None,
    },
    Param {
        name: "l",
        range: Range::Positive,
        doc: "Distance from the hip to the centre of the foot's arc [m].",
        default: Some(1.0),
        typical: None,
    },
    Param {
        name: "radius",
        range: Range::NonNegative,
        doc: "Radius r of the circular foot [m].",
        default: Some(0.2),
        typical: None,
    },
    Param {
        name: "g",
        range: Range::Positive,
        doc: "Gravitational acceleration [m/s²].",
        default: Some(1.0),
        typical: None,
    },
    Param {
        name: "slope",
        range: Range::Slope,
        doc: "Ground slope γ [rad], positive descending toward +x.",
        default: Some(0.01),
        typical: None,
    },
];

fn roundfoot(a: &mut Arena, q: &[Id], base: Option<[Id; 2]>) -> Chain {
    let (m_hip, m, c, inertia, l, r, slope) = (
        p(a, "m_hip"),
        p(a, "m_leg"),
        p(a, "c"),
        p(a, "inertia"),
        p(a, "l"),
        p(a, "radius"),
        p(a, "slope"),
    );
    let psi_st = a.sub(q[0], slope);
    let psi_sw = a.sub(q[1], slope);
    // Rolling without slip: the arc centre advances r per radian of forward leg rotation.
    let centre = base.unwrap_or_else(|| [a.mul(r, psi_st), r]);
    let u_st = u_cw(a, q[0], slope);
    let u_sw = u_cw(a, q[1], slope);
    let hip = axpy(a, centre, l, u_st);
    let st_com = axmy(a, hip, c, u_st);
    let sw_com = axmy(a, hip, c, u_sw);
    let sw_centre = axmy(a, hip, l, u_sw);
    let zero = a.zero();
    let sw_bottom = [sw_centre[0], a.sub(sw_centre[1], r)];
    let st_angle = a.neg(psi_st);
    let sw_angle = a.neg(psi_sw);
    let bodies = vec![
        Body {
            mass: m,
            inertia,
            com: st_com,
            angle: st_angle,
        },
        Body {
            mass: m,
            inertia,
            com: sw_com,
            angle: sw_angle,
        },
        Body {
            mass: m_hip,
            inertia: zero,
            com: hip,
            angle: zero,
        },
    ];
    let rps = a.mul(r, psi_sw);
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
                name: "stance_center",
                doc: "Centre of the stance foot's arc [m].",
                position: centre,
                kinematics: true,
            },
            Point {
                name: "swing_center",
                doc: "Centre of the swing foot's arc [m].",
                position: sw_centre,
                kinematics: true,
            },
            Point {
                name: "swing_foot_bottom",
                doc: "Lowest point of the swing foot's arc [m].",
                position: sw_bottom,
                kinematics: true,
            },
        ],
        // Rolling of the new stance foot: x_C − r·ψ and y_C stay fixed.
        swing_contact: [a.sub(sw_centre[0], rps), sw_centre[1]],
    }
}

/// The roundfoot model's description.
pub(super) fn spec() -> ModelSpec {
    ModelSpec {
        name: "roundfoot",
        title: "Passive walker with circular feet rolling without slip; absolute leg angles from the world vertical, clockwise positive.",
        coords: &[
            ("theta_st", "stance leg angle from the world vertical [rad]"),
            ("theta_sw", "swing leg angle from the world vertical [rad]"),
        ],
        params: ROUNDFOOT_PARAMS,
        build: roundfoot,
        model: ModelGlue {
            type_name: "RoundFoot",
            doc: "A passive walker with circular feet rolling without slip.",
            base_point: "stance_center",
            swing_point: "swing_foot_bottom",
            foot_radius: Some("radius"),
            guard: Guard::LegSymmetry,
            relabel: &[0, 1, 1, 0],
        },
    }
}
