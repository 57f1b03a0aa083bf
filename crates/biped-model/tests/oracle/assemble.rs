//! D, C, G, the energies, Jacobians, J̇q̇, D_e, E, the angular momentum and the swing foot's
//! material velocity at its contact, from positions alone.

use super::*;

/// V = −Σ mᵢ g·pᵢ with g = g·(sin γ, −cos γ).
pub(crate) fn potential<S: Scalar>(c: &Chain<S>, (g, slope): (f64, f64)) -> S {
    let (gx, gy) = (g * slope.sin(), -g * slope.cos());
    c.bodies.iter().fold(S::cst(0.0), |v, b| {
        v - (b.com.x * gx + b.com.y * gy) * b.mass
    })
}

/// Σ mᵢ pᵢ.
pub(crate) fn mass_moment<S: Scalar>(c: &Chain<S>) -> V2<S> {
    c.bodies
        .iter()
        .fold(v2(0.0, 0.0), |m, b| m + b.com * b.mass)
}

/// A function of `M` variables producing a [`Chain`]; the coordinates it is differentiated over.
pub(crate) trait Kinematics<const M: usize> {
    fn eval<S: Scalar>(&self, x: &[S; M]) -> Chain<S>;
}

/// Single support: the base point follows from q through the stance contact.
pub(crate) struct Pinned<'a, W>(pub(crate) &'a W);

impl<W: Walker<N>, const N: usize> Kinematics<N> for Pinned<'_, W> {
    fn eval<S: Scalar>(&self, q: &[S; N]) -> Chain<S> {
        self.0.chain(q, self.0.stance_base(q))
    }
}

/// The impact map's coordinates q_e = (q, x_b, y_b): the base point is free.
pub(crate) struct Floating<'a, W, const N: usize>(pub(crate) &'a W);

impl<W: Walker<N>, const N: usize, const NE: usize> Kinematics<NE> for Floating<'_, W, N> {
    fn eval<S: Scalar>(&self, qe: &[S; NE]) -> Chain<S> {
        assert_eq!(NE, N + 2, "extended coordinates are (q, x_b, y_b)");
        let q: [S; N] = std::array::from_fn(|i| qe[i]);
        self.0.chain(
            &q,
            V2 {
                x: qe[N],
                y: qe[N + 1],
            },
        )
    }
}

/// Hyper-dual inputs at `x`, with ε1 along `d1` and ε2 along `d2`.
pub(crate) fn seed<const M: usize>(x: &[f64; M], d1: &[f64; M], d2: &[f64; M]) -> [HyperDual; M] {
    std::array::from_fn(|i| HyperDual {
        re: x[i],
        e1: d1[i],
        e2: d2[i],
        e12: 0.0,
    })
}

pub(crate) fn unit<const M: usize>(i: usize) -> [f64; M] {
    std::array::from_fn(|k| if k == i { 1.0 } else { 0.0 })
}

/// The kinematics evaluated at every pair of coordinate seeds (a, b): from entry (a, b), e1 is
/// ∂/∂x_a, e2 is ∂/∂x_b and e12 is ∂²/∂x_a∂x_b of whatever is read out.
pub(crate) struct Tape<const M: usize> {
    pub(crate) evals: Vec<Chain<HyperDual>>,
}

impl<const M: usize> Tape<M> {
    pub(crate) fn new(kin: &impl Kinematics<M>, x: &[f64; M]) -> Self {
        let evals = (0..M * M)
            .map(|ab| kin.eval(&seed(x, &unit(ab / M), &unit(ab % M))))
            .collect();
        Tape { evals }
    }
    pub(crate) fn at(&self, a: usize, b: usize) -> &Chain<HyperDual> {
        &self.evals[a * M + b]
    }
    pub(crate) fn grad(&self, f: impl Fn(&Chain<HyperDual>) -> HyperDual) -> [f64; M] {
        std::array::from_fn(|a| f(self.at(a, a)).e1)
    }
    pub(crate) fn hess(&self, f: impl Fn(&Chain<HyperDual>) -> HyperDual) -> [[f64; M]; M] {
        std::array::from_fn(|a| std::array::from_fn(|b| f(self.at(a, b)).e12))
    }
    pub(crate) fn point_jacobian(
        &self,
        f: impl Fn(&Chain<HyperDual>) -> V2<HyperDual>,
    ) -> [[f64; M]; 2] {
        [self.grad(|c| f(c).x), self.grad(|c| f(c).y)]
    }

    /// Each body coordinate that carries kinetic energy, with its weight: (m, ∇x, ∇²x),
    /// (m, ∇y, ∇²y), (I, ∇θ, ∇²θ). T = ½ Σ w (∇s·ẋ)².
    pub(crate) fn weighted_coordinates(&self) -> Vec<(f64, [f64; M], [[f64; M]; M])> {
        let mut out = Vec::new();
        for (i, b) in self.at(0, 0).bodies.iter().enumerate() {
            let x = |c: &Chain<HyperDual>| c.bodies[i].com.x;
            let y = |c: &Chain<HyperDual>| c.bodies[i].com.y;
            let th = |c: &Chain<HyperDual>| c.bodies[i].angle;
            out.push((b.mass, self.grad(x), self.hess(x)));
            out.push((b.mass, self.grad(y), self.hess(y)));
            out.push((b.inertia, self.grad(th), self.hess(th)));
        }
        out
    }

    /// D = Σ mᵢ JᵢᵀJᵢ + Iᵢ ωᵢᵀωᵢ.
    pub(crate) fn mass_matrix(&self) -> [[f64; M]; M] {
        let mut d = [[0.0; M]; M];
        for (w, j, _) in self.weighted_coordinates() {
            for r in 0..M {
                for c in 0..M {
                    d[r][c] += w * j[r] * j[c];
                }
            }
        }
        d
    }

    /// C from the Christoffel symbols of D, with ∂D/∂q from the second derivatives of positions:
    /// ∂D_kj/∂q_i = Σ w (∂²s/∂q_i∂q_k ∂s/∂q_j + ∂s/∂q_k ∂²s/∂q_i∂q_j).
    pub(crate) fn coriolis_matrix(&self, dq: &[f64; M]) -> [[f64; M]; M] {
        // dd[i][k][j] = ∂D_kj/∂q_i
        let mut dd = vec![[[0.0; M]; M]; M];
        for (w, j, h) in self.weighted_coordinates() {
            for i in 0..M {
                for k in 0..M {
                    for l in 0..M {
                        dd[i][k][l] += w * (h[i][k] * j[l] + j[k] * h[i][l]);
                    }
                }
            }
        }
        let mut c = [[0.0; M]; M];
        for k in 0..M {
            for j in 0..M {
                for i in 0..M {
                    c[k][j] += 0.5 * (dd[i][k][j] + dd[j][k][i] - dd[k][i][j]) * dq[i];
                }
            }
        }
        c
    }
}

/// ½ Σ (m |v|² + I ω²) with the velocities as directional derivatives along ẋ: independent of
/// the assembly of D.
pub(crate) fn kinetic_energy<const M: usize>(
    kin: &impl Kinematics<M>,
    x: &[f64; M],
    dx: &[f64; M],
) -> f64 {
    let c = kin.eval(&seed(x, dx, &[0.0; M]));
    c.bodies
        .iter()
        .map(|b| {
            0.5 * (b.mass * (b.com.x.e1.powi(2) + b.com.y.e1.powi(2))
                + b.inertia * b.angle.e1.powi(2))
        })
        .sum()
}

/// J̇ẋ of a point: the second directional derivative along ẋ, ẋᵀ(∇²p)ẋ.
pub(crate) fn jdot_xdot<const M: usize>(
    kin: &impl Kinematics<M>,
    x: &[f64; M],
    dx: &[f64; M],
    f: impl Fn(&Chain<HyperDual>) -> V2<HyperDual>,
) -> [f64; 2] {
    let p = f(&kin.eval(&seed(x, dx, dx)));
    [p.x.e12, p.y.e12]
}

/// Angular momentum about `about`, counter-clockwise: Σ mᵢ (pᵢ − a) × vᵢ + Iᵢ ωᵢ.
pub(crate) fn angular_momentum<const M: usize>(
    kin: &impl Kinematics<M>,
    x: &[f64; M],
    dx: &[f64; M],
    about: [f64; 2],
) -> f64 {
    let c = kin.eval(&seed(x, dx, &[0.0; M]));
    c.bodies
        .iter()
        .map(|b| {
            let (rx, ry) = (b.com.x.re - about[0], b.com.y.re - about[1]);
            b.mass * (rx * b.com.y.e1 - ry * b.com.x.e1) + b.inertia * b.angle.e1
        })
        .sum()
}

/// Velocity, along ẋ, of the swing foot's material point that is at its contact point (the
/// lowest point of its circle) at `x`, from the rigid-body motion of the foot: the point is
/// `C + rot(θ − θ₀)·(0, −R)`, carried by the foot's centre C and turned with its orientation θ
/// (θ₀ its value at `x`). Nothing here uses the rolling constraint's `x(C) + R·φ`.
pub(crate) fn swing_contact_material_velocity<const M: usize>(
    kin: &impl Kinematics<M>,
    x: &[f64; M],
    dx: &[f64; M],
) -> [f64; 2] {
    let c = kin.eval(&seed(x, dx, &[0.0; M]));
    let turn = c.swing_foot_angle - HyperDual::cst(c.swing_foot_angle.re);
    let r = c.swing_radius;
    let offset = V2 {
        x: turn.sin() * r,
        y: -turn.cos() * r,
    };
    let material = c.swing_center + offset;
    [material.x.e1, material.y.e1]
}
