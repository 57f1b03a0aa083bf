//! The six-link human model with each foot on one arc of its own (docs/foot.md): the same
//! chain as human6, with the stance foot's arc, the swing foot's arc and the foot's centre of
//! mass as separate parameters. The heel-to-toe foot (`biped_model::HeelToe`) is a sole of
//! three tangent arcs; in each configuration it is this model with the arcs in contact (stance)
//! and lowest (swing).

use super::geom::p;
use super::human6::{
    Feet, FootArc, FootCom, HUMAN6_PARAMS, SEGMENT_PARAMS, human6_relabel, six_link,
};
use crate::mechanics::Chain;
use crate::spec::{Guard, ModelGlue, ModelSpec, Param, Range};
use crate::sym::{Arena, Id};

const fn param(name: &'static str, range: Range, doc: &'static str) -> Param {
    Param {
        name,
        range,
        doc,
        default: None,
        typical: None,
    }
}

/// The feet's parameters after the eleven segment parameters.
const FEET: [Param; 10] = [
    param(
        "stance_radius",
        Range::Positive,
        "Radius of the stance foot's arc in contact [m].",
    ),
    Param {
        typical: Some((0.005, 0.3)),
        ..param(
            "stance_ankle_offset",
            Range::NonNegative,
            "Distance from the centre of the stance foot's arc to the model ankle [m].",
        )
    },
    Param {
        typical: Some((-1.5, 1.5)),
        ..param(
            "stance_ankle_offset_angle",
            Range::Angle,
            "Direction of that offset relative to the foot axis e(φ) [rad].",
        )
    },
    param(
        "swing_radius",
        Range::Positive,
        "Radius of the swing foot's lowest arc [m].",
    ),
    Param {
        typical: Some((0.005, 0.3)),
        ..param(
            "swing_ankle_offset",
            Range::NonNegative,
            "Distance from the centre of the swing foot's arc to the model ankle [m].",
        )
    },
    Param {
        typical: Some((-1.5, 1.5)),
        ..param(
            "swing_ankle_offset_angle",
            Range::Angle,
            "Direction of that offset relative to the foot axis e(φ) [rad].",
        )
    },
    Param {
        typical: Some((0.01, 0.08)),
        ..param(
            "foot_com_forward",
            Range::NonNegative,
            "Distance of the foot's centre of mass ahead of the model ankle along the foot's forward axis (cos φ, sin φ) [m].",
        )
    },
    Param {
        typical: Some((0.01, 0.05)),
        ..param(
            "foot_com_below",
            Range::NonNegative,
            "Distance of the foot's centre of mass below the model ankle along −e(φ) [m].",
        )
    },
    param("g", Range::Positive, "Gravitational acceleration [m/s²]."),
    param(
        "slope",
        Range::Slope,
        "Ground slope γ [rad], positive descending toward +x.",
    ),
];

/// human6's eleven segment parameters, then [`FEET`].
const ARCS_PARAMS: [Param; 21] = {
    let mut out = [FEET[0]; 21];
    let mut i = 0;
    while i < 11 {
        out[i] = HUMAN6_PARAMS[i];
        i += 1;
    }
    while i < 21 {
        out[i] = FEET[i - 11];
        i += 1;
    }
    out
};

fn human6_arcs(a: &mut Arena, q: &[Id], base: Option<[Id; 2]>) -> Chain {
    let segments = SEGMENT_PARAMS.map(|n| p(a, n));
    let v = FEET[..8].iter().map(|f| p(a, f.name)).collect::<Vec<_>>();
    let feet = Feet {
        stance: FootArc {
            radius: v[0],
            ankle_offset: v[1],
            ankle_offset_angle: v[2],
        },
        swing: FootArc {
            radius: v[3],
            ankle_offset: v[4],
            ankle_offset_angle: v[5],
        },
        com: FootCom::InFootFrame {
            forward: v[6],
            below: v[7],
        },
    };
    six_link(a, q, base, segments, &feet)
}

/// The human6_arcs model's description.
pub(super) fn spec() -> ModelSpec {
    let human6 = super::human6::spec();
    ModelSpec {
        name: "human6_arcs",
        title: "Six-link human model with each foot on one arc of its own: the stance foot's contact arc, the swing foot's lowest arc (the heel-to-toe foot's pieces; docs/foot.md).",
        coords: human6.coords,
        params: &ARCS_PARAMS,
        build: human6_arcs,
        model: ModelGlue {
            type_name: "Human6Arcs",
            doc: "The six-link human model with an arc of its own under each foot (docs/foot.md): one configuration's piece of the heel-to-toe foot ([`crate::HeelToe`]).",
            base_point: "stance_center",
            swing_point: "swing_foot_bottom",
            foot_radius: Some("stance_radius"),
            guard: Guard::SwingFootHeight,
            relabel: human6_relabel(),
        },
    }
}
