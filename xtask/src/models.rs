//! The four model descriptions: bodies and points as symbolic functions of the coordinates.
//!
//! All positions are in the ground frame (x along the ground toward the walking direction, y up
//! from it); a slope enters only through the rotated gravity vector (see [`crate::mechanics`]).

use crate::mechanics::{Body, Chain, Point};
use crate::spec::{Guard, ModelGlue, ModelSpec, Param, Range};
use crate::sym::{Arena, Id, Q};

fn p(a: &mut Arena, name: &str) -> Id {
    a.sym(&format!("p.{name}"))
}

fn add2(a: &mut Arena, u: [Id; 2], v: [Id; 2]) -> [Id; 2] {
    [a.add(u[0], v[0]), a.add(u[1], v[1])]
}

/// `u + k·v` with a symbolic scalar `k`.
fn axpy(a: &mut Arena, u: [Id; 2], k: Id, v: [Id; 2]) -> [Id; 2] {
    let kx = a.mul(k, v[0]);
    let ky = a.mul(k, v[1]);
    add2(a, u, [kx, ky])
}

/// `u − k·v`.
fn axmy(a: &mut Arena, u: [Id; 2], k: Id, v: [Id; 2]) -> [Id; 2] {
    let nk = a.neg(k);
    axpy(a, u, nk, v)
}

/// Counter-clockwise unit vector of docs/model.md: e(θ) = (−sin θ, cos θ).
fn e_ccw(a: &mut Arena, angle: Id) -> [Id; 2] {
    let s = a.sin(angle);
    [a.neg(s), a.cos(angle)]
}

/// Clockwise-from-vertical unit vector in the ground frame, for an angle θ measured from the
/// *world* vertical on a slope γ: u = (sin(θ − γ), cos(θ − γ)).
fn u_cw(a: &mut Arena, theta: Id, slope: Id) -> [Id; 2] {
    let rel = a.sub(theta, slope);
    [a.sin(rel), a.cos(rel)]
}

fn point_mass(a: &mut Arena, mass: Id, at: [Id; 2]) -> Body {
    let zero = a.zero();
    Body {
        mass,
        inertia: zero,
        com: at,
        angle: zero,
    }
}

// ---- compass gait -------------------------------------------------------------------------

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

// ---- round-foot passive walker --------------------------------------------------------------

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

// ---- three-link walker with torso (Westervelt et al. 2007) ---------------------------------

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

// ---- six-link human model (docs/model.md) ---------------------------------------------------

const HUMAN6_PARAMS: &[Param] = &[
    Param {
        name: "m_hat",
        range: Range::NonNegative,
        doc: "Head-arms-trunk point mass at the hip [kg].",
        default: None,
        typical: None,
    },
    Param {
        name: "m_thigh",
        range: Range::Positive,
        doc: "Mass of one thigh [kg].",
        default: None,
        typical: None,
    },
    Param {
        name: "m_shank",
        range: Range::Positive,
        doc: "Mass of one shank [kg].",
        default: None,
        typical: None,
    },
    Param {
        name: "m_foot",
        range: Range::NonNegative,
        doc: "Mass of one foot [kg].",
        default: None,
        typical: None,
    },
    Param {
        name: "l_thigh",
        range: Range::Positive,
        doc: "Thigh length L_t, hip to knee [m].",
        default: None,
        typical: None,
    },
    Param {
        name: "l_shank",
        range: Range::Positive,
        doc: "Model shank length L_s, knee to the model ankle point [m].",
        default: None,
        typical: None,
    },
    Param {
        name: "c_thigh",
        range: Range::NonNegative,
        doc: "Distance from the hip to the thigh's centre of mass [m].",
        default: None,
        typical: None,
    },
    Param {
        name: "c_shank",
        range: Range::NonNegative,
        doc: "Distance from the knee to the shank's centre of mass [m].",
        default: None,
        typical: None,
    },
    Param {
        name: "i_thigh",
        range: Range::NonNegative,
        doc: "Thigh moment of inertia about its centre of mass [kg·m²].",
        default: None,
        typical: None,
    },
    Param {
        name: "i_shank",
        range: Range::NonNegative,
        doc: "Shank moment of inertia about its centre of mass [kg·m²].",
        default: None,
        typical: None,
    },
    Param {
        name: "i_foot",
        range: Range::NonNegative,
        doc: "Foot moment of inertia about its centre of mass [kg·m²].",
        default: None,
        typical: None,
    },
    Param {
        name: "radius",
        range: Range::NonNegative,
        doc: "Radius R of the circular foot [m].",
        default: None,
        typical: None,
    },
    Param {
        name: "ankle_offset",
        range: Range::NonNegative,
        doc: "Distance x_f from the foot's centre of curvature to the model ankle [m].",
        default: None,
        typical: Some((0.005, 0.05)),
    },
    Param {
        name: "ankle_offset_angle",
        range: Range::Angle,
        doc: "Direction of the ankle offset relative to the foot axis e(φ) [rad].",
        default: None,
        typical: Some((0.1, 1.5)),
    },
    Param {
        name: "foot_com_offset",
        range: Range::NonNegative,
        doc: "Distance from the model ankle to the foot's centre of mass along −e(φ) (toward the sole) [m].",
        default: None,
        typical: Some((0.01, 0.08)),
    },
    Param {
        name: "g",
        range: Range::Positive,
        doc: "Gravitational acceleration [m/s²].",
        default: None,
        typical: None,
    },
    Param {
        name: "slope",
        range: Range::Slope,
        doc: "Ground slope γ [rad], positive descending toward +x.",
        default: None,
        typical: None,
    },
];

fn human6(a: &mut Arena, q: &[Id], base: Option<[Id; 2]>) -> Chain {
    let names = [
        "m_hat",
        "m_thigh",
        "m_shank",
        "m_foot",
        "l_thigh",
        "l_shank",
        "c_thigh",
        "c_shank",
        "i_thigh",
        "i_shank",
        "i_foot",
        "radius",
        "ankle_offset",
        "ankle_offset_angle",
        "foot_com_offset",
    ];
    let v: Vec<Id> = names.iter().map(|n| p(a, n)).collect();
    let [
        m_hat,
        m_t,
        m_s,
        m_f,
        l_t,
        l_s,
        c_t,
        c_s,
        i_t,
        i_s,
        i_f,
        r,
        x_f,
        beta,
        d_f,
    ] = v.try_into().expect("fifteen parameters");
    let zero = a.zero();
    // Absolute angles (docs/model.md).
    let th_st = q[0];
    let sh_st = a.add(q[0], q[2]);
    let phi_st = a.add(sh_st, q[4]);
    let th_sw = a.add(q[0], q[1]);
    let sh_sw = a.add(th_sw, q[3]);
    let phi_sw = a.add(sh_sw, q[5]);
    // Rolling without slip: x(C_st) = −R·φ_st, y(C_st) = R.
    let c_st = base.unwrap_or_else(|| {
        let rp = a.mul(r, phi_st);
        [a.neg(rp), r]
    });
    let off_st = a.add(phi_st, beta);
    let off_sw = a.add(phi_sw, beta);
    let e_off_st = e_ccw(a, off_st);
    let e_off_sw = e_ccw(a, off_sw);
    let e_phi_st = e_ccw(a, phi_st);
    let e_phi_sw = e_ccw(a, phi_sw);
    let e_sh_st = e_ccw(a, sh_st);
    let e_sh_sw = e_ccw(a, sh_sw);
    let e_th_st = e_ccw(a, th_st);
    let e_th_sw = e_ccw(a, th_sw);
    let a_st = axpy(a, c_st, x_f, e_off_st);
    let k_st = axpy(a, a_st, l_s, e_sh_st);
    let hip = axpy(a, k_st, l_t, e_th_st);
    let k_sw = axmy(a, hip, l_t, e_th_sw);
    let a_sw = axmy(a, k_sw, l_s, e_sh_sw);
    let c_sw = axmy(a, a_sw, x_f, e_off_sw);
    let foot_st = axmy(a, a_st, d_f, e_phi_st);
    let foot_sw = axmy(a, a_sw, d_f, e_phi_sw);
    let shank_st = axmy(a, k_st, c_s, e_sh_st);
    let shank_sw = axmy(a, k_sw, c_s, e_sh_sw);
    let thigh_st = axmy(a, hip, c_t, e_th_st);
    let thigh_sw = axmy(a, hip, c_t, e_th_sw);
    let bodies = vec![
        Body {
            mass: m_f,
            inertia: i_f,
            com: foot_st,
            angle: phi_st,
        },
        Body {
            mass: m_s,
            inertia: i_s,
            com: shank_st,
            angle: sh_st,
        },
        Body {
            mass: m_t,
            inertia: i_t,
            com: thigh_st,
            angle: th_st,
        },
        Body {
            mass: m_t,
            inertia: i_t,
            com: thigh_sw,
            angle: th_sw,
        },
        Body {
            mass: m_s,
            inertia: i_s,
            com: shank_sw,
            angle: sh_sw,
        },
        Body {
            mass: m_f,
            inertia: i_f,
            com: foot_sw,
            angle: phi_sw,
        },
        Body {
            mass: m_hat,
            inertia: zero,
            com: hip,
            angle: zero,
        },
    ];
    let sw_bottom = [c_sw[0], a.sub(c_sw[1], r)];
    let rphi = a.mul(r, phi_sw);
    Chain {
        bodies,
        points: vec![
            Point {
                name: "hip",
                doc: "Hip H [m].",
                position: hip,
                kinematics: true,
            },
            Point {
                name: "stance_center",
                doc: "Centre of curvature C_st of the stance foot [m].",
                position: c_st,
                kinematics: true,
            },
            Point {
                name: "swing_center",
                doc: "Centre of curvature C_sw of the swing foot [m].",
                position: c_sw,
                kinematics: true,
            },
            Point {
                name: "swing_foot_bottom",
                doc: "Lowest point of the swing foot's arc, C_sw − (0, R) [m].",
                position: sw_bottom,
                kinematics: true,
            },
            Point {
                name: "stance_ankle",
                doc: "Stance model ankle A_st [m].",
                position: a_st,
                kinematics: false,
            },
            Point {
                name: "stance_knee",
                doc: "Stance knee K_st [m].",
                position: k_st,
                kinematics: false,
            },
            Point {
                name: "swing_knee",
                doc: "Swing knee K_sw [m].",
                position: k_sw,
                kinematics: false,
            },
            Point {
                name: "swing_ankle",
                doc: "Swing model ankle A_sw [m].",
                position: a_sw,
                kinematics: false,
            },
        ],
        // Rolling of the new stance foot: x(C_sw) + R·φ_sw and y(C_sw) stay fixed.
        swing_contact: [a.add(c_sw[0], rphi), c_sw[1]],
    }
}

/// All models, in the order they are generated.
pub(crate) fn all() -> Vec<ModelSpec> {
    vec![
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
        },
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
        },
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
        },
        ModelSpec {
            name: "human6",
            title: "Six-link human model with rolling circular feet and a hip point mass (Martin & Gregg 2016; docs/model.md).",
            coords: &[
                (
                    "q1",
                    "stance thigh from the vertical, counter-clockwise positive (unactuated) [rad]",
                ),
                ("q2", "hip: swing thigh relative to stance thigh [rad]"),
                (
                    "q3",
                    "stance knee: stance shank relative to stance thigh [rad]",
                ),
                ("q4", "swing knee [rad]"),
                (
                    "q5",
                    "stance ankle: stance foot relative to stance shank [rad]",
                ),
                ("q6", "swing ankle [rad]"),
            ],
            params: HUMAN6_PARAMS,
            build: human6,
            model: ModelGlue {
                type_name: "Human6",
                doc: "The six-link human model of Martin & Gregg (2016) with rolling circular feet (docs/model.md).",
                base_point: "stance_center",
                swing_point: "swing_foot_bottom",
                foot_radius: Some("radius"),
                guard: Guard::SwingFootHeight,
                // docs/hybrid.md: q1⁺ = q1 + q2, q2⁺ = −q2, q3 ↔ q4, q5 ↔ q6.
                relabel: &[
                    1, 1, 0, 0, 0, 0, //
                    0, -1, 0, 0, 0, 0, //
                    0, 0, 0, 1, 0, 0, //
                    0, 0, 1, 0, 0, 0, //
                    0, 0, 0, 0, 0, 1, //
                    0, 0, 0, 0, 1, 0,
                ],
            },
        },
    ]
}
