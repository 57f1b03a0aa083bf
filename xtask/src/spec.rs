//! The shape of a model description: its parameters with their ranges, defaults and docs, and
//! how the generated type plugs into `biped_model::Model` (the descriptions are in
//! [`crate::models`]).

use crate::mechanics::Chain;
use crate::sym::{Arena, Id};

/// A documented field of a generated parameter struct, with its allowed range: the single
/// source of the parameter (the struct, its validation and the docs are generated from it).
#[derive(Clone, Copy)]
pub(crate) struct Param {
    pub name: &'static str,
    pub range: Range,
    pub doc: &'static str,
    /// The value of the model's `DEFAULT` parameter set (`None` where the defaults come from
    /// elsewhere: the human model's from anthropometry).
    pub default: Option<f64>,
    /// A span of physically typical values, for tests that draw random parameter sets where
    /// scaling the default would not do (a zero default hides every term the parameter enters).
    pub typical: Option<(f64, f64)>,
}

/// The allowed range of a parameter (`biped_model`'s `Range`, by name).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Range {
    /// `> 0`.
    Positive,
    /// `>= 0`.
    NonNegative,
    /// `|slope| < π/4`.
    Slope,
    /// `|angle| <= π`.
    Angle,
}

impl Range {
    /// The range as a Markdown table cell (bars escaped).
    pub(crate) fn markdown(self) -> &'static str {
        match self {
            Range::Positive => "> 0",
            Range::NonNegative => "≥ 0",
            Range::Slope => "\\|γ\\| < π/4 rad",
            Range::Angle => "\\|angle\\| ≤ π rad",
        }
    }
}

/// What the generator needs to know about one model.
pub(crate) struct ModelSpec {
    /// Module and file name.
    pub name: &'static str,
    pub title: &'static str,
    /// (short name, meaning) of each generalised coordinate.
    pub coords: &'static [(&'static str, &'static str)],
    pub params: &'static [Param],
    /// Build the chain. `base` is `None` for the equations of motion (stance contact follows
    /// from q: pinned or rolling) and `Some((x_b, y_b))` for the extended model, where the
    /// stance foot's reference point (toe or centre of curvature) is free.
    pub build: fn(&mut Arena, &[Id], Option<[Id; 2]>) -> Chain,
    /// How the model plugs into `biped_model::Model`.
    pub model: ModelGlue,
}

/// What the generated `impl Model` needs beyond the mechanics: the type's name and doc, which
/// generated points are the stance base and the swing contact, the touchdown guard and the
/// relabelling of coordinates at impact.
pub(crate) struct ModelGlue {
    /// The model type (`Compass`, …), generated with its constructor and `impl Model`.
    pub type_name: &'static str,
    pub doc: &'static str,
    /// Generated point that is the stance foot's reference (contact or centre of curvature).
    pub base_point: &'static str,
    /// Generated point that touches the ground at touchdown.
    pub swing_point: &'static str,
    /// Parameter holding the foot radius (`None`: point feet).
    pub foot_radius: Option<&'static str>,
    pub guard: Guard,
    /// The relabelling matrix S (q⁺ = S q⁻), row-major.
    pub relabel: &'static [i8],
}

/// The touchdown guard (`Model::touchdown_guard`), by kind; the functions are hand-written in
/// biped-model.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Guard {
    /// Knee-less walkers: the legs symmetric about the ground normal, swing leg ahead
    /// (`leg_symmetry_guard(q[0], q[1], slope)`).
    LegSymmetry,
    /// The swing foot's lowest point's height above the ground.
    SwingFootHeight,
}
