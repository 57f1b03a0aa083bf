//! Lagrangian mechanics of planar chains of rigid bodies, derived symbolically.
//!
//! A model is described by its bodies (mass, inertia about the centre of mass, centre-of-mass
//! position and orientation as functions of the coordinates) in a frame aligned with the ground
//! (x along the ground in the walking direction, y up from it). Gravity is the rotated vector
//! g·(sin γ, −cos γ) for a slope γ that descends toward +x. From that description this module
//! derives, exactly:
//!
//! * the mass matrix `D = Σ mᵢ Jᵢᵀ Jᵢ + Iᵢ ωᵢᵀ ωᵢ` (Jᵢ the centre-of-mass Jacobian, ωᵢ the
//!   angular-velocity row);
//! * the Coriolis matrix from the Christoffel symbols of the first kind,
//!   `C_kj = Σᵢ ½ (∂D_kj/∂qᵢ + ∂D_ki/∂qⱼ − ∂D_ij/∂q_k) q̇ᵢ`, so that `Ḋ − 2C` is skew;
//! * `G = ∂V/∂q` with `V = −Σ mᵢ g·pᵢ`;
//! * kinetic and potential energy;
//! * positions, Jacobians and `J̇q̇ = Σᵢⱼ ∂²p/∂qᵢ∂qⱼ q̇ᵢ q̇ⱼ` of named points;
//! * the extended (floating-base) mass matrix `D_e` and the Jacobian `E` of the swing contact,
//!   for the impact map (docs/hybrid.md);
//! * the same swing contact function over q in single support (the point `swing_rolling`): its
//!   Jacobian J maps q̇ to the velocity of the swing foot's material point at the contact, for
//!   a second foot rolling on the ground (docs/model.md, "The second foot's rolling contact").

use crate::sym::{Arena, Id, Q};

/// A rigid body of the chain.
pub(crate) struct Body {
    pub mass: Id,
    /// Moment of inertia about the centre of mass.
    pub inertia: Id,
    pub com: [Id; 2],
    /// Orientation in the plane, counter-clockwise positive (only its rate matters).
    pub angle: Id,
}

/// A named point whose position (and optionally kinematics) is emitted.
pub(crate) struct Point {
    pub name: &'static str,
    pub doc: &'static str,
    pub position: [Id; 2],
    /// Also emit the Jacobian and J̇q̇.
    pub kinematics: bool,
}

/// The chain of a model for one choice of base: the stance contact either follows from the
/// coordinates (rolling or pinned: the equations of motion) or is free (the extended model).
pub(crate) struct Chain {
    pub bodies: Vec<Body>,
    pub points: Vec<Point>,
    /// The swing foot's contact function; its Jacobian is the impact constraint `E`. Over q
    /// (the chain with the stance base following from q) it is also the rolling constraint of
    /// the second foot: (x(C) + R·φ, y(C)) with C the foot's centre of curvature and φ its
    /// counter-clockwise absolute angle (the point foot itself for point feet), constant while
    /// the foot rolls without slip.
    pub swing_contact: [Id; 2],
}

/// The derived quantities of one model.
pub(crate) struct Derived {
    pub n: usize,
    pub mass_matrix: Vec<Vec<Id>>,
    pub coriolis: Vec<Vec<Id>>,
    pub coriolis_times_dq: Vec<Id>,
    pub gravity: Vec<Id>,
    pub kinetic: Id,
    pub potential: Id,
    pub total_mass: Id,
    pub points: Vec<DerivedPoint>,
    pub extended_mass_matrix: Vec<Vec<Id>>,
    pub swing_contact_jacobian: Vec<Vec<Id>>,
    pub extended_angular_momentum: Id,
}

pub(crate) struct DerivedPoint {
    pub name: &'static str,
    pub doc: &'static str,
    pub position: [Id; 2],
    pub jacobian: Option<Vec<[Id; 2]>>,
    pub jdot_qdot: Option<[Id; 2]>,
}

/// Gravity in the ground frame for slope γ: g·(sin γ, −cos γ).
pub(crate) fn gravity_vector(a: &mut Arena, g: Id, slope: Id) -> [Id; 2] {
    let s = a.sin(slope);
    let c = a.cos(slope);
    let gx = a.mul(g, s);
    let gc = a.mul(g, c);
    let gy = a.neg(gc);
    [gx, gy]
}

fn jacobian_row(a: &mut Arena, e: Id, coords: &[Id]) -> Vec<Id> {
    coords.iter().map(|&q| a.diff(e, q)).collect()
}

fn mass_matrix_of(a: &mut Arena, bodies: &[Body], coords: &[Id]) -> Vec<Vec<Id>> {
    let n = coords.len();
    let mut d = vec![vec![a.zero(); n]; n];
    for b in bodies {
        let jx = jacobian_row(a, b.com[0], coords);
        let jy = jacobian_row(a, b.com[1], coords);
        let jw = jacobian_row(a, b.angle, coords);
        for i in 0..n {
            for j in i..n {
                let xx = a.mul(jx[i], jx[j]);
                let yy = a.mul(jy[i], jy[j]);
                let ww = a.mul(jw[i], jw[j]);
                let trans = a.add(xx, yy);
                let mt = a.mul(b.mass, trans);
                let it = a.mul(b.inertia, ww);
                let entry = a.sum(&[d[i][j], mt, it]);
                d[i][j] = entry;
                d[j][i] = entry;
            }
        }
    }
    d
}

/// Position and, when `p.kinematics`, the Jacobian ∂p/∂q and J̇q̇ = Σᵢⱼ ∂²p/∂qᵢ∂qⱼ q̇ᵢ q̇ⱼ of a point.
fn derive_point(a: &mut Arena, p: &Point, coords: &[Id], vels: &[Id]) -> DerivedPoint {
    let n = coords.len();
    let (jac, jdq) = if p.kinematics {
        let jac: Vec<[Id; 2]> = coords
            .iter()
            .map(|&q| [a.diff(p.position[0], q), a.diff(p.position[1], q)])
            .collect();
        let mut jdq = [a.zero(), a.zero()];
        for (axis, slot) in jdq.iter_mut().enumerate() {
            let mut parts = Vec::new();
            for i in 0..n {
                for j in 0..n {
                    let h = a.diff(jac[j][axis], coords[i]);
                    let hi = a.mul(h, vels[i]);
                    parts.push(a.mul(hi, vels[j]));
                }
            }
            *slot = a.sum(&parts);
        }
        (Some(jac), Some(jdq))
    } else {
        (None, None)
    };
    DerivedPoint {
        name: p.name,
        doc: p.doc,
        position: p.position,
        jacobian: jac,
        jdot_qdot: jdq,
    }
}

/// Derive everything from the constrained chain (`chain`) and the extended chain (`ext`).
///
/// `coords`/`vels` are the symbols q, q̇; `ext_coords`/`ext_vels` those of q_e = (q, x_b, y_b);
/// `about` the symbols of the point for the angular momentum.
pub(crate) fn derive(
    a: &mut Arena,
    chain: &Chain,
    ext: &Chain,
    coords: &[Id],
    vels: &[Id],
    ext_coords: &[Id],
    ext_vels: &[Id],
    gravity: [Id; 2],
    about: [Id; 2],
) -> Derived {
    let n = coords.len();
    let d = mass_matrix_of(a, &chain.bodies, coords);

    // Christoffel symbols of the first kind: C_kj = Σᵢ ½(∂D_kj/∂qᵢ + ∂D_ki/∂qⱼ − ∂D_ij/∂q_k) q̇ᵢ.
    let mut dd = vec![vec![vec![a.zero(); n]; n]; n]; // dd[i][j][k] = ∂D_ij/∂q_k
    for i in 0..n {
        for j in i..n {
            for k in 0..n {
                let v = a.diff(d[i][j], coords[k]);
                dd[i][j][k] = v;
                dd[j][i][k] = v;
            }
        }
    }
    let mut c = vec![vec![a.zero(); n]; n];
    for k in 0..n {
        for j in 0..n {
            let mut parts = Vec::with_capacity(n);
            for i in 0..n {
                let s1 = a.add(dd[k][j][i], dd[k][i][j]);
                let gamma = a.sub(s1, dd[i][j][k]);
                let half = a.scale(Q::HALF, gamma);
                parts.push(a.mul(half, vels[i]));
            }
            c[k][j] = a.sum(&parts);
        }
    }
    let cdq: Vec<Id> = (0..n)
        .map(|k| {
            let parts: Vec<Id> = (0..n).map(|j| a.mul(c[k][j], vels[j])).collect();
            a.sum(&parts)
        })
        .collect();

    // Energies.
    let mut t_parts = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let dij = a.mul(d[i][j], vels[i]);
            t_parts.push(a.mul(dij, vels[j]));
        }
    }
    let t2 = a.sum(&t_parts);
    let kinetic = a.scale(Q::HALF, t2);
    let mut v_parts = Vec::new();
    let mut masses = Vec::new();
    for b in &chain.bodies {
        let gx = a.mul(gravity[0], b.com[0]);
        let gy = a.mul(gravity[1], b.com[1]);
        let gp = a.add(gx, gy);
        let w = a.mul(b.mass, gp);
        v_parts.push(a.neg(w));
        masses.push(b.mass);
    }
    let potential = a.sum(&v_parts);
    let total_mass = a.sum(&masses);
    let gvec: Vec<Id> = coords.iter().map(|&q| a.diff(potential, q)).collect();

    // Points, plus the first mass moment Σ mᵢ pᵢ (its second derivative is the ground force).
    let mut points: Vec<DerivedPoint> = Vec::new();
    let moment = {
        let xs: Vec<Id> = chain.bodies.iter().map(|b| b.com[0]).collect();
        let ys: Vec<Id> = chain.bodies.iter().map(|b| b.com[1]).collect();
        let mut mx = Vec::new();
        let mut my = Vec::new();
        for (i, b) in chain.bodies.iter().enumerate() {
            mx.push(a.mul(b.mass, xs[i]));
            my.push(a.mul(b.mass, ys[i]));
        }
        [a.sum(&mx), a.sum(&my)]
    };
    let moment_point = Point {
        name: "mass_moment",
        doc: "First mass moment Σ mᵢ pᵢ (total mass × centre of mass) [kg·m]",
        position: moment,
        kinematics: true,
    };
    for p in chain.points.iter().chain(std::iter::once(&moment_point)) {
        points.push(derive_point(a, p, coords, vels));
    }

    // Extended model for the impact map.
    let de = mass_matrix_of(a, &ext.bodies, ext_coords);
    let e: Vec<Vec<Id>> = ext
        .swing_contact
        .iter()
        .map(|&cf| jacobian_row(a, cf, ext_coords))
        .collect();
    // Angular momentum about `about`: Σ mᵢ (rᵢ − o) × vᵢ + Iᵢ ωᵢ.
    let mut h_parts = Vec::new();
    for b in &ext.bodies {
        let vx_row = jacobian_row(a, b.com[0], ext_coords);
        let vy_row = jacobian_row(a, b.com[1], ext_coords);
        let w_row = jacobian_row(a, b.angle, ext_coords);
        let dot = |a: &mut Arena, row: &[Id]| {
            let parts: Vec<Id> = row
                .iter()
                .zip(ext_vels)
                .map(|(&r, &v)| a.mul(r, v))
                .collect();
            a.sum(&parts)
        };
        let vx = dot(a, &vx_row);
        let vy = dot(a, &vy_row);
        let w = dot(a, &w_row);
        let rx = a.sub(b.com[0], about[0]);
        let ry = a.sub(b.com[1], about[1]);
        let rxvy = a.mul(rx, vy);
        let ryvx = a.mul(ry, vx);
        let cross = a.sub(rxvy, ryvx);
        let lin = a.mul(b.mass, cross);
        let rot = a.mul(b.inertia, w);
        h_parts.push(a.add(lin, rot));
    }
    let extended_angular_momentum = a.sum(&h_parts);

    // The swing foot's rolling constraint in single support, derived last so that the nodes of
    // everything above (and the text emitted from them) are those they were without it.
    let rolling = Point {
        name: "swing_rolling",
        doc: "Rolling constraint of the swing foot, (x(C) + R·φ, y(C)) with C its centre of curvature and φ its counter-clockwise absolute angle (the foot point itself for point feet): constant while the foot rolls on the ground without slip. Its Jacobian J maps q̇ to the velocity of the foot's material point at the contact, C − (0, R) (tangential, normal) [m].",
        position: chain.swing_contact,
        kinematics: true,
    };
    points.push(derive_point(a, &rolling, coords, vels));

    Derived {
        n,
        mass_matrix: d,
        coriolis: c,
        coriolis_times_dq: cdq,
        gravity: gvec,
        kinetic,
        potential,
        total_mass,
        points,
        extended_mass_matrix: de,
        swing_contact_jacobian: e,
        extended_angular_momentum,
    }
}
