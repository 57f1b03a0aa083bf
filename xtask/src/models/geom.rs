//! Plane-vector helpers shared by the model descriptions (a leaf: it uses no model).

use crate::mechanics::Body;
use crate::sym::{Arena, Id};

pub(super) fn p(a: &mut Arena, name: &str) -> Id {
    a.sym(&format!("p.{name}"))
}

fn add2(a: &mut Arena, u: [Id; 2], v: [Id; 2]) -> [Id; 2] {
    [a.add(u[0], v[0]), a.add(u[1], v[1])]
}

/// `u + k·v` with a symbolic scalar `k`.
pub(super) fn axpy(a: &mut Arena, u: [Id; 2], k: Id, v: [Id; 2]) -> [Id; 2] {
    let kx = a.mul(k, v[0]);
    let ky = a.mul(k, v[1]);
    add2(a, u, [kx, ky])
}

/// `u − k·v`.
pub(super) fn axmy(a: &mut Arena, u: [Id; 2], k: Id, v: [Id; 2]) -> [Id; 2] {
    let nk = a.neg(k);
    axpy(a, u, nk, v)
}

/// Counter-clockwise unit vector of docs/model.md: e(θ) = (−sin θ, cos θ).
pub(super) fn e_ccw(a: &mut Arena, angle: Id) -> [Id; 2] {
    let s = a.sin(angle);
    [a.neg(s), a.cos(angle)]
}

/// Clockwise-from-vertical unit vector in the ground frame, for an angle θ measured from the
/// *world* vertical on a slope γ: u = (sin(θ − γ), cos(θ − γ)).
pub(super) fn u_cw(a: &mut Arena, theta: Id, slope: Id) -> [Id; 2] {
    let rel = a.sub(theta, slope);
    [a.sin(rel), a.cos(rel)]
}

pub(super) fn point_mass(a: &mut Arena, mass: Id, at: [Id; 2]) -> Body {
    let zero = a.zero();
    Body {
        mass,
        inertia: zero,
        com: at,
        angle: zero,
    }
}
