//! The model descriptions: bodies and points as symbolic functions of the coordinates.
//!
//! All positions are in the ground frame (x along the ground toward the walking direction, y up
//! from it); a slope enters only through the rotated gravity vector (see [`crate::mechanics`]).

mod compass;
mod geom;
mod human6;
mod human6_arcs;
mod roundfoot;
mod threelink;

use crate::spec::ModelSpec;

/// All models, in the order they are generated.
pub(crate) fn all() -> Vec<ModelSpec> {
    vec![
        compass::spec(),
        roundfoot::spec(),
        threelink::spec(),
        human6::spec(),
        human6_arcs::spec(),
    ]
}
