//! The six-link human model (docs/model.md).

use super::geom::{axmy, axpy, e_ccw, p};
use crate::mechanics::{Body, Chain, Point};
use crate::spec::{Guard, ModelGlue, ModelSpec, Param, Range};
use crate::sym::{Arena, Id};

pub(super) const HUMAN6_PARAMS: &[Param] = &[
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

/// One foot's arc in the chain: its radius and the model ankle's offset from the arc's centre
/// (distance and direction relative to the foot axis e(φ)).
#[derive(Clone, Copy)]
pub(super) struct FootArc {
    pub radius: Id,
    pub ankle_offset: Id,
    pub ankle_offset_angle: Id,
}

/// Where the foot's centre of mass is.
#[derive(Clone, Copy)]
pub(super) enum FootCom {
    /// At `d` from the model ankle along −e(φ) (human6).
    AlongAxis(Id),
    /// At `forward` along the foot's forward axis (cos φ, sin φ) and `below` along −e(φ) from
    /// the ankle (human6_arcs).
    InFootFrame { forward: Id, below: Id },
}

/// The six-link chain's segments (masses, lengths, centres of mass, inertias) in the order of
/// the parameter tables: m_hat, m_thigh, m_shank, m_foot, l_thigh, l_shank, c_thigh, c_shank,
/// i_thigh, i_shank, i_foot.
pub(super) const SEGMENT_PARAMS: [&str; 11] = [
    "m_hat", "m_thigh", "m_shank", "m_foot", "l_thigh", "l_shank", "c_thigh", "c_shank", "i_thigh",
    "i_shank", "i_foot",
];

/// The feet of the six-link chain: the stance foot's arc (its centre is the base), the swing
/// foot's arc (its lowest point and rolling contact), the foot's centre of mass.
pub(super) struct Feet {
    pub stance: FootArc,
    pub swing: FootArc,
    pub com: FootCom,
}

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
    let segments: [Id; 11] = v[..11].try_into().expect("eleven segment parameters");
    let arc = FootArc {
        radius: v[11],
        ankle_offset: v[12],
        ankle_offset_angle: v[13],
    };
    let feet = Feet {
        stance: arc,
        swing: arc,
        com: FootCom::AlongAxis(v[14]),
    };
    six_link(a, q, base, segments, &feet)
}

/// The six-link chain from the stance foot's arc up to the hip and down to the swing foot's
/// (docs/model.md): shared by human6 (one arc for both feet) and human6_arcs (an arc each).
pub(super) fn six_link(
    a: &mut Arena,
    q: &[Id],
    base: Option<[Id; 2]>,
    segments: [Id; 11],
    feet: &Feet,
) -> Chain {
    let [m_hat, m_t, m_s, m_f, l_t, l_s, c_t, c_s, i_t, i_s, i_f] = segments;
    let (r, x_f, beta) = (
        feet.stance.radius,
        feet.stance.ankle_offset,
        feet.stance.ankle_offset_angle,
    );
    let (r_sw, x_f_sw, beta_sw) = (
        feet.swing.radius,
        feet.swing.ankle_offset,
        feet.swing.ankle_offset_angle,
    );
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
    let off_sw = a.add(phi_sw, beta_sw);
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
    let c_sw = axmy(a, a_sw, x_f_sw, e_off_sw);
    let (foot_st, foot_sw) = match feet.com {
        FootCom::AlongAxis(d_f) => (axmy(a, a_st, d_f, e_phi_st), axmy(a, a_sw, d_f, e_phi_sw)),
        FootCom::InFootFrame { forward, below } => {
            let mut com = |ankle: [Id; 2], phi: Id, e_phi: [Id; 2]| {
                let forward_axis = [a.cos(phi), a.sin(phi)];
                let ahead = axpy(a, ankle, forward, forward_axis);
                axmy(a, ahead, below, e_phi)
            };
            (com(a_st, phi_st, e_phi_st), com(a_sw, phi_sw, e_phi_sw))
        }
    };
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
    let sw_bottom = [c_sw[0], a.sub(c_sw[1], r_sw)];
    let rphi = a.mul(r_sw, phi_sw);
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

/// The human6 model's description.
pub(super) fn spec() -> ModelSpec {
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
            relabel: human6_relabel(),
        },
    }
}

/// The six-link chain's relabelling (docs/hybrid.md): q1⁺ = q1 + q2, q2⁺ = −q2, q3 ↔ q4,
/// q5 ↔ q6.
pub(super) fn human6_relabel() -> &'static [i8] {
    &[
        1, 1, 0, 0, 0, 0, //
        0, -1, 0, 0, 0, 0, //
        0, 0, 0, 1, 0, 0, //
        0, 0, 1, 0, 0, 0, //
        0, 0, 0, 0, 0, 1, //
        0, 0, 0, 0, 1, 0,
    ]
}
