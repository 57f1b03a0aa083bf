//! An independent numerical oracle for the generated equations of motion.
//!
//! `biped_model::generated` is emitted by a symbolic derivation in the xtask. This file checks it
//! against a second derivation that shares nothing with the first except the parameter structs:
//!
//! * each model's bodies (centre-of-mass positions and orientations), its hip, swing-foot and
//!   stance-base points are written by hand from the models' verbal definitions (docs/model.md and
//!   the model notes below), NOT from `xtask/src/models.rs`, as plain Rust generic over a scalar;
//! * every derivative comes from forward-mode hyper-dual numbers, which give exact first and mixed
//!   second derivatives (no step size, no truncation error), so the oracle is accurate to
//!   rounding and a tight tolerance is meaningful;
//! * D, C, G, the energies, the point Jacobians, J̇q̇, D_e, E and the angular momentum are then
//!   assembled from the positions alone with the textbook formulas.
//!
//! Agreement to 1e-10 of each quantity's scale at a few thousand seeded random states, for the
//! default and for random parameter sets, is strong evidence that both paths describe the same
//! mechanics. The `oracle_*` self-tests at the end show that the comparison is tight enough to
//! catch a 1e-7 relative parameter error, and that the oracle itself reproduces closed forms.
//!
//! Run with `-- --nocapture` to see, per model and quantity, the largest discrepancy found.

use biped_model::{Compass, Human6, Model, RoundFoot, Subject, ThreeLink};
use biped_model::{CompassParams, Human6Params, RoundfootParams, ThreelinkParams};
use nalgebra::{SMatrix, SVector, Vector2};
use std::collections::BTreeMap;
use std::ops::{Add, Mul, Neg, Sub};

/// Agreement required, relative to the scale (largest entry + 1) of the compared quantity.
const TOL: f64 = 1e-10;
/// Random states per parameter set.
const STATES: usize = 200;
/// Random parameter sets per model, on top of the default ones.
const RANDOM_PARAM_SETS: usize = 8;
/// Bounds of the random states: angles [rad], angular velocities [rad/s].
const ANGLE_BOUND: f64 = 1.2;
const RATE_BOUND: f64 = 3.0;
/// Fixed seed: every run sees the same states, so a failure is reproducible.
const SEED: u64 = 0x0b1_ed00_ac1e;

// ---- hyper-dual numbers -------------------------------------------------------------------------

/// `re + e1·ε1 + e2·ε2 + e12·ε1ε2` with ε1² = ε2² = 0. Seeding ε1 along one input direction and
/// ε2 along another yields, for any smooth f built from these operations, the value, both
/// directional derivatives and the mixed second derivative exactly (to rounding).
#[derive(Clone, Copy, Debug, PartialEq)]
struct HyperDual {
    re: f64,
    e1: f64,
    e2: f64,
    e12: f64,
}

impl Add for HyperDual {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        HyperDual {
            re: self.re + o.re,
            e1: self.e1 + o.e1,
            e2: self.e2 + o.e2,
            e12: self.e12 + o.e12,
        }
    }
}

impl Sub for HyperDual {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl Neg for HyperDual {
    type Output = Self;
    fn neg(self) -> Self {
        HyperDual {
            re: -self.re,
            e1: -self.e1,
            e2: -self.e2,
            e12: -self.e12,
        }
    }
}

impl Mul for HyperDual {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        HyperDual {
            re: self.re * o.re,
            e1: self.re * o.e1 + self.e1 * o.re,
            e2: self.re * o.e2 + self.e2 * o.re,
            e12: self.re * o.e12 + self.e1 * o.e2 + self.e2 * o.e1 + self.e12 * o.re,
        }
    }
}

impl Mul<f64> for HyperDual {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        HyperDual {
            re: self.re * k,
            e1: self.e1 * k,
            e2: self.e2 * k,
            e12: self.e12 * k,
        }
    }
}

impl HyperDual {
    /// f(x) for f with value f0, slope f1 and curvature f2 at x.re: the chain rule to second
    /// order, f(x)_12 = f′·x_12 + f″·x_1·x_2.
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        HyperDual {
            re: f0,
            e1: f1 * self.e1,
            e2: f1 * self.e2,
            e12: f1 * self.e12 + f2 * self.e1 * self.e2,
        }
    }
}

/// The arithmetic the kinematics needs; implemented by `f64` (plain values) and [`HyperDual`].
trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Neg<Output = Self>
{
    fn cst(v: f64) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
}

impl Scalar for f64 {
    fn cst(v: f64) -> Self {
        v
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
}

impl Scalar for HyperDual {
    fn cst(v: f64) -> Self {
        HyperDual {
            re: v,
            e1: 0.0,
            e2: 0.0,
            e12: 0.0,
        }
    }
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c, -s)
    }
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s, -c)
    }
}

/// A planar vector over any scalar.
#[derive(Clone, Copy, Debug)]
struct V2<S> {
    x: S,
    y: S,
}

impl<S: Scalar> Add for V2<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        V2 {
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
}

impl<S: Scalar> Sub for V2<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        V2 {
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
}

impl<S: Scalar> Mul<f64> for V2<S> {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        V2 {
            x: self.x * k,
            y: self.y * k,
        }
    }
}

fn v2<S: Scalar>(x: f64, y: f64) -> V2<S> {
    V2 {
        x: S::cst(x),
        y: S::cst(y),
    }
}

// ---- the models, written from their definitions ---------------------------------------------------

/// One rigid body: mass, moment of inertia about its centre of mass, the centre of mass and the
/// counter-clockwise orientation of the body (only its rate matters, through I·ω²).
struct Body<S> {
    mass: f64,
    inertia: f64,
    com: V2<S>,
    angle: S,
}

/// Everything the generated code exposes, as functions of the coordinates, in the ground frame.
struct Chain<S> {
    /// The stance foot's base point (toe, or arc centre for round feet).
    base: V2<S>,
    hip: V2<S>,
    /// The swing foot's lowest point (its y is the height above the ground).
    swing_bottom: V2<S>,
    /// The swing foot's contact constraint function whose Jacobian is E (tangential, normal).
    swing_contact: V2<S>,
    bodies: Vec<Body<S>>,
}

/// A model's kinematics. `chain` builds every body from a given stance base point, so the same
/// code serves single support (base fixed by the stance contact, [`Pinned`]) and the impact
/// map's floating base ([`Floating`]).
trait Walker<const N: usize> {
    /// (g, slope γ): gravity is g·(sin γ, −cos γ) in the ground frame.
    fn gravity(&self) -> (f64, f64);
    /// Where the stance contact puts the base point in single support.
    fn stance_base<S: Scalar>(&self, q: &[S; N]) -> V2<S>;
    fn chain<S: Scalar>(&self, q: &[S; N], base: V2<S>) -> Chain<S>;
}

/// Leg direction of the walkers with world-vertical, clockwise-positive angles, in the ground
/// frame: the ground is tilted by γ, so the leg makes θ − γ with the ground's normal.
fn leg_dir<S: Scalar>(theta: S, slope: f64) -> V2<S> {
    let psi = theta - S::cst(slope);
    V2 {
        x: psi.sin(),
        y: psi.cos(),
    }
}

/// Counter-clockwise orientation of a leg at clockwise angle θ (offset irrelevant: only ω enters).
fn leg_angle<S: Scalar>(theta: S) -> S {
    -theta
}

fn point_mass<S: Scalar>(mass: f64, com: V2<S>) -> Body<S> {
    Body {
        mass,
        inertia: 0.0,
        com,
        angle: S::cst(0.0),
    }
}

/// Compass gait: toe at the origin; point masses on the legs and at the hip.
impl Walker<2> for CompassParams {
    fn gravity(&self) -> (f64, f64) {
        (self.g, self.slope)
    }
    fn stance_base<S: Scalar>(&self, _q: &[S; 2]) -> V2<S> {
        v2(0.0, 0.0)
    }
    fn chain<S: Scalar>(&self, q: &[S; 2], base: V2<S>) -> Chain<S> {
        let l = self.a + self.b;
        let u_st = leg_dir(q[0], self.slope);
        let u_sw = leg_dir(q[1], self.slope);
        let hip = base + u_st * l;
        let swing_foot = hip - u_sw * l;
        Chain {
            base,
            hip,
            swing_bottom: swing_foot,
            swing_contact: swing_foot,
            bodies: vec![
                point_mass(self.m_leg, base + u_st * self.a),
                point_mass(self.m_hip, hip),
                point_mass(self.m_leg, hip - u_sw * self.b),
            ],
        }
    }
}

/// Round-foot walker: the stance arc rolls, so its centre sits at height r and advances r·ψ.
impl Walker<2> for RoundfootParams {
    fn gravity(&self) -> (f64, f64) {
        (self.g, self.slope)
    }
    fn stance_base<S: Scalar>(&self, q: &[S; 2]) -> V2<S> {
        let psi = q[0] - S::cst(self.slope);
        V2 {
            x: psi * self.radius,
            y: S::cst(self.radius),
        }
    }
    fn chain<S: Scalar>(&self, q: &[S; 2], base: V2<S>) -> Chain<S> {
        let u_st = leg_dir(q[0], self.slope);
        let u_sw = leg_dir(q[1], self.slope);
        let hip = base + u_st * self.l;
        let swing_center = hip - u_sw * self.l;
        let psi_sw = q[1] - S::cst(self.slope);
        let leg = |theta: S, dir: V2<S>| Body {
            mass: self.m_leg,
            inertia: self.inertia,
            com: hip - dir * self.c,
            angle: leg_angle(theta),
        };
        Chain {
            base,
            hip,
            swing_bottom: swing_center - v2(0.0, self.radius),
            // The new stance foot must roll: its centre moves by −r·dψ along the ground.
            swing_contact: V2 {
                x: swing_center.x - psi_sw * self.radius,
                y: swing_center.y,
            },
            bodies: vec![
                leg(q[0], u_st),
                point_mass(self.m_hip, hip),
                leg(q[1], u_sw),
            ],
        }
    }
}

/// Three-link walker: point-foot legs with mid-leg masses, a hip mass and a torso mass.
impl Walker<3> for ThreelinkParams {
    fn gravity(&self) -> (f64, f64) {
        (self.g, self.slope)
    }
    fn stance_base<S: Scalar>(&self, _q: &[S; 3]) -> V2<S> {
        v2(0.0, 0.0)
    }
    fn chain<S: Scalar>(&self, q: &[S; 3], base: V2<S>) -> Chain<S> {
        let u1 = leg_dir(q[0], self.slope);
        let u2 = leg_dir(q[1], self.slope);
        let u3 = leg_dir(q[2], self.slope);
        let hip = base + u1 * self.r;
        let swing_foot = hip - u2 * self.r;
        Chain {
            base,
            hip,
            swing_bottom: swing_foot,
            swing_contact: swing_foot,
            bodies: vec![
                point_mass(self.m_leg, base + u1 * (0.5 * self.r)),
                point_mass(self.m_hip, hip),
                point_mass(self.m_leg, hip - u2 * (0.5 * self.r)),
                point_mass(self.m_torso, hip + u3 * self.l_torso),
            ],
        }
    }
}

/// Counter-clockwise unit vector of docs/model.md, e(a) = (−sin a, cos a).
fn e<S: Scalar>(a: S) -> V2<S> {
    V2 {
        x: -a.sin(),
        y: a.cos(),
    }
}

/// Absolute angle of the stance foot, φ_st = q1 + q3 + q5.
fn phi_st<S: Scalar>(q: &[S; 6]) -> S {
    q[0] + q[2] + q[4]
}

/// Six-link human model, docs/model.md: the point chain from the stance foot's centre of curvature.
impl Walker<6> for Human6Params {
    fn gravity(&self) -> (f64, f64) {
        (self.g, self.slope)
    }
    fn stance_base<S: Scalar>(&self, q: &[S; 6]) -> V2<S> {
        // Rolling without slip, with x0 = 0.
        V2 {
            x: phi_st(q) * (-self.radius),
            y: S::cst(self.radius),
        }
    }
    fn chain<S: Scalar>(&self, q: &[S; 6], base: V2<S>) -> Chain<S> {
        let beta = S::cst(self.ankle_offset_angle);
        let thigh_st = q[0];
        let shank_st = q[0] + q[2];
        let foot_st = phi_st(q);
        let thigh_sw = q[0] + q[1];
        let shank_sw = q[0] + q[1] + q[3];
        let foot_sw = shank_sw + q[5];

        let c_st = base;
        let a_st = c_st + e(foot_st + beta) * self.ankle_offset;
        let k_st = a_st + e(shank_st) * self.l_shank;
        let hip = k_st + e(thigh_st) * self.l_thigh;
        let k_sw = hip - e(thigh_sw) * self.l_thigh;
        let a_sw = k_sw - e(shank_sw) * self.l_shank;
        let c_sw = a_sw - e(foot_sw + beta) * self.ankle_offset;

        let body = |mass, inertia, com, angle| Body {
            mass,
            inertia,
            com,
            angle,
        };
        Chain {
            base,
            hip,
            swing_bottom: c_sw - v2(0.0, self.radius),
            // The new stance foot rolls: x(C) + R·φ stays constant while it rolls.
            swing_contact: V2 {
                x: c_sw.x + foot_sw * self.radius,
                y: c_sw.y,
            },
            bodies: vec![
                body(
                    self.m_foot,
                    self.i_foot,
                    a_st - e(foot_st) * self.foot_com_offset,
                    foot_st,
                ),
                body(
                    self.m_shank,
                    self.i_shank,
                    k_st - e(shank_st) * self.c_shank,
                    shank_st,
                ),
                body(
                    self.m_thigh,
                    self.i_thigh,
                    hip - e(thigh_st) * self.c_thigh,
                    thigh_st,
                ),
                body(
                    self.m_thigh,
                    self.i_thigh,
                    hip - e(thigh_sw) * self.c_thigh,
                    thigh_sw,
                ),
                body(
                    self.m_shank,
                    self.i_shank,
                    k_sw - e(shank_sw) * self.c_shank,
                    shank_sw,
                ),
                body(
                    self.m_foot,
                    self.i_foot,
                    a_sw - e(foot_sw) * self.foot_com_offset,
                    foot_sw,
                ),
                point_mass(self.m_hat, hip),
            ],
        }
    }
}

// ---- quantities from positions alone --------------------------------------------------------------

/// V = −Σ mᵢ g·pᵢ with g = g·(sin γ, −cos γ).
fn potential<S: Scalar>(c: &Chain<S>, (g, slope): (f64, f64)) -> S {
    let (gx, gy) = (g * slope.sin(), -g * slope.cos());
    c.bodies.iter().fold(S::cst(0.0), |v, b| {
        v - (b.com.x * gx + b.com.y * gy) * b.mass
    })
}

/// Σ mᵢ pᵢ.
fn mass_moment<S: Scalar>(c: &Chain<S>) -> V2<S> {
    c.bodies
        .iter()
        .fold(v2(0.0, 0.0), |m, b| m + b.com * b.mass)
}

/// A function of `M` variables producing a [`Chain`]; the coordinates it is differentiated over.
trait Kinematics<const M: usize> {
    fn eval<S: Scalar>(&self, x: &[S; M]) -> Chain<S>;
}

/// Single support: the base point follows from q through the stance contact.
struct Pinned<'a, W>(&'a W);

impl<W: Walker<N>, const N: usize> Kinematics<N> for Pinned<'_, W> {
    fn eval<S: Scalar>(&self, q: &[S; N]) -> Chain<S> {
        self.0.chain(q, self.0.stance_base(q))
    }
}

/// The impact map's coordinates q_e = (q, x_b, y_b): the base point is free.
struct Floating<'a, W, const N: usize>(&'a W);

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
fn seed<const M: usize>(x: &[f64; M], d1: &[f64; M], d2: &[f64; M]) -> [HyperDual; M] {
    std::array::from_fn(|i| HyperDual {
        re: x[i],
        e1: d1[i],
        e2: d2[i],
        e12: 0.0,
    })
}

fn unit<const M: usize>(i: usize) -> [f64; M] {
    std::array::from_fn(|k| if k == i { 1.0 } else { 0.0 })
}

/// The kinematics evaluated at every pair of coordinate seeds (a, b): from entry (a, b), e1 is
/// ∂/∂x_a, e2 is ∂/∂x_b and e12 is ∂²/∂x_a∂x_b of whatever is read out.
struct Tape<const M: usize> {
    evals: Vec<Chain<HyperDual>>,
}

impl<const M: usize> Tape<M> {
    fn new(kin: &impl Kinematics<M>, x: &[f64; M]) -> Self {
        let evals = (0..M * M)
            .map(|ab| kin.eval(&seed(x, &unit(ab / M), &unit(ab % M))))
            .collect();
        Tape { evals }
    }
    fn at(&self, a: usize, b: usize) -> &Chain<HyperDual> {
        &self.evals[a * M + b]
    }
    fn grad(&self, f: impl Fn(&Chain<HyperDual>) -> HyperDual) -> [f64; M] {
        std::array::from_fn(|a| f(self.at(a, a)).e1)
    }
    fn hess(&self, f: impl Fn(&Chain<HyperDual>) -> HyperDual) -> [[f64; M]; M] {
        std::array::from_fn(|a| std::array::from_fn(|b| f(self.at(a, b)).e12))
    }
    fn point_jacobian(&self, f: impl Fn(&Chain<HyperDual>) -> V2<HyperDual>) -> [[f64; M]; 2] {
        [self.grad(|c| f(c).x), self.grad(|c| f(c).y)]
    }

    /// Each body coordinate that carries kinetic energy, with its weight: (m, ∇x, ∇²x),
    /// (m, ∇y, ∇²y), (I, ∇θ, ∇²θ). T = ½ Σ w (∇s·ẋ)².
    fn weighted_coordinates(&self) -> Vec<(f64, [f64; M], [[f64; M]; M])> {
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
    fn mass_matrix(&self) -> [[f64; M]; M] {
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
    fn coriolis_matrix(&self, dq: &[f64; M]) -> [[f64; M]; M] {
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
fn kinetic_energy<const M: usize>(kin: &impl Kinematics<M>, x: &[f64; M], dx: &[f64; M]) -> f64 {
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
fn jdot_xdot<const M: usize>(
    kin: &impl Kinematics<M>,
    x: &[f64; M],
    dx: &[f64; M],
    f: impl Fn(&Chain<HyperDual>) -> V2<HyperDual>,
) -> [f64; 2] {
    let p = f(&kin.eval(&seed(x, dx, dx)));
    [p.x.e12, p.y.e12]
}

/// Angular momentum about `about`, counter-clockwise: Σ mᵢ (pᵢ − a) × vᵢ + Iᵢ ωᵢ.
fn angular_momentum<const M: usize>(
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

// ---- comparison -----------------------------------------------------------------------------------

fn mat<const R: usize, const C: usize>(a: [[f64; C]; R]) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|r, c| a[r][c])
}

fn point(p: V2<f64>) -> Vector2<f64> {
    Vector2::new(p.x, p.y)
}

/// Largest discrepancy seen for one quantity.
#[derive(Clone, Copy, Default)]
struct Worst {
    /// max |generated − oracle|
    abs: f64,
    /// max |generated − oracle| / (1 + scale)
    rel: f64,
}

/// Compares generated against oracle values, keeps the worst discrepancy per quantity, and
/// collects every failure of the current state.
struct Checker {
    model: &'static str,
    worst: BTreeMap<&'static str, Worst>,
    failures: Vec<String>,
    states: usize,
}

impl Checker {
    fn new(model: &'static str) -> Self {
        Checker {
            model,
            worst: BTreeMap::new(),
            failures: Vec::new(),
            states: 0,
        }
    }

    /// Pass iff max|a − b| ≤ TOL·(1 + max|oracle|).
    fn compare<const R: usize, const C: usize>(
        &mut self,
        what: &'static str,
        generated: &SMatrix<f64, R, C>,
        oracle: &SMatrix<f64, R, C>,
    ) {
        let scale = oracle.amax();
        let err = (generated - oracle).amax();
        let rel = err / (1.0 + scale);
        let w = self.worst.entry(what).or_default();
        w.abs = w.abs.max(err);
        w.rel = w.rel.max(rel);
        // Phrased as "within tolerance" so that a NaN fails too.
        let within = err <= TOL * (1.0 + scale);
        if !within {
            self.failures.push(format!(
                "{what}: max |generated - oracle| = {err:e} > {TOL:e}·(1 + {scale:e})\n  generated:{generated}  oracle:{oracle}"
            ));
        }
    }

    fn compare_scalar(&mut self, what: &'static str, generated: f64, oracle: f64) {
        self.compare(
            what,
            &SMatrix::<f64, 1, 1>::new(generated),
            &SMatrix::<f64, 1, 1>::new(oracle),
        );
    }

    /// Every generated quantity against the oracle at one state; `Err` lists all mismatches.
    fn check_state<W: Walker<N>, M: Model<N, NE>, const N: usize, const NE: usize>(
        &mut self,
        walker: &W,
        model: &M,
        state: &RandomState<N, NE>,
    ) -> Result<(), String> {
        self.states += 1;
        let RandomState {
            q,
            dq,
            base,
            dqe,
            about,
        } = *state;
        let (qv, dqv) = (SVector::<f64, N>::from(q), SVector::<f64, N>::from(dq));
        let pinned = Pinned(walker);
        let tape = Tape::new(&pinned, &q);
        let plain: Chain<f64> = pinned.eval(&q);

        // Equations of motion.
        let d = mat(tape.mass_matrix());
        let c = mat(tape.coriolis_matrix(&dq));
        let g = SVector::<f64, N>::from(tape.grad(|c| potential(c, walker.gravity())));
        self.compare("D (mass_matrix)", &model.mass_matrix(&qv), &d);
        self.compare("C (coriolis_matrix)", &model.coriolis_matrix(&qv, &dqv), &c);
        self.compare("G (gravity)", &model.gravity(&qv), &g);
        let (d_fast, bias) = model.dynamics(&qv, &dqv);
        self.compare("D (dynamics)", &d_fast, &d);
        self.compare("C dq + G (dynamics)", &bias, &(c * dqv + g));

        // Energies and mass.
        self.compare_scalar(
            "kinetic_energy",
            model.kinetic_energy(&qv, &dqv),
            kinetic_energy(&pinned, &q, &dq),
        );
        self.compare_scalar(
            "potential_energy",
            model.potential_energy(&qv),
            potential(&plain, walker.gravity()),
        );
        let total: f64 = plain.bodies.iter().map(|b| b.mass).sum();
        self.compare_scalar("total_mass", model.total_mass(), total);

        // Points, their Jacobians and J̇q̇.
        self.compare("hip", &model.hip(&qv), &point(plain.hip));
        self.compare(
            "hip_jacobian",
            &model.hip_jacobian(&qv),
            &mat(tape.point_jacobian(|c| c.hip)),
        );
        self.compare(
            "hip_jdot_qdot",
            &model.hip_jdot_qdot(&qv, &dqv),
            &Vector2::from(jdot_xdot(&pinned, &q, &dq, |c| c.hip)),
        );
        self.compare("stance_base", &model.stance_base(&qv), &point(plain.base));
        self.compare(
            "stance_base_jacobian",
            &model.stance_base_jacobian(&qv),
            &mat(tape.point_jacobian(|c| c.base)),
        );
        self.compare(
            "swing_foot_bottom",
            &model.swing_foot_bottom(&qv),
            &point(plain.swing_bottom),
        );
        self.compare(
            "swing_foot_bottom_jacobian",
            &model.swing_foot_bottom_jacobian(&qv),
            &mat(tape.point_jacobian(|c| c.swing_bottom)),
        );
        self.compare(
            "mass_moment",
            &model.mass_moment(&qv),
            &point(mass_moment(&plain)),
        );
        self.compare(
            "mass_moment_jacobian",
            &model.mass_moment_jacobian(&qv),
            &mat(tape.point_jacobian(mass_moment)),
        );
        self.compare(
            "mass_moment_jdot_qdot",
            &model.mass_moment_jdot_qdot(&qv, &dqv),
            &Vector2::from(jdot_xdot(&pinned, &q, &dq, mass_moment)),
        );

        // The impact map's floating-base quantities. D_e must not depend on the base position,
        // so the oracle evaluates it at an arbitrary one.
        let floating = Floating::<W, N>(walker);
        let qe: [f64; NE] = std::array::from_fn(|i| if i < N { q[i] } else { base[i - N] });
        let tape_e = Tape::<NE>::new(&floating, &qe);
        self.compare(
            "D_e (extended_mass_matrix)",
            &model.extended_mass_matrix(&qv),
            &mat(tape_e.mass_matrix()),
        );
        self.compare(
            "E (swing_contact_jacobian)",
            &model.swing_contact_jacobian(&qv),
            &mat(tape_e.point_jacobian(|c| c.swing_contact)),
        );
        self.compare_scalar(
            "extended_angular_momentum",
            model.extended_angular_momentum(
                &qv,
                &Vector2::from(base),
                &SVector::<f64, NE>::from(dqe),
                &Vector2::from(about),
            ),
            angular_momentum(&floating, &qe, &dqe, about),
        );

        if self.failures.is_empty() {
            Ok(())
        } else {
            let all = std::mem::take(&mut self.failures).join("\n");
            Err(format!(
                "{}: mismatch at q = {q:?}, dq = {dq:?}, base = {base:?}, dqe = {dqe:?}, about = {about:?}\n{all}",
                self.model
            ))
        }
    }

    /// `STATES` random states of one parameter set; panics with both values on a mismatch.
    fn run<W: Walker<N> + std::fmt::Debug, M: Model<N, NE>, const N: usize, const NE: usize>(
        &mut self,
        label: &str,
        walker: &W,
        model: &M,
        rng: &mut Rng,
    ) {
        for _ in 0..STATES {
            let state = RandomState::draw(rng);
            if let Err(msg) = self.check_state(walker, model, &state) {
                panic!("[{label}] {msg}\nparameters: {walker:?}");
            }
        }
    }

    fn report(&self) {
        println!(
            "{}: {} states; largest discrepancy per quantity:",
            self.model, self.states
        );
        for (what, w) in &self.worst {
            println!("  {what:<30} abs {:9.2e}   rel {:9.2e}", w.abs, w.rel);
        }
    }
}

// ---- random states and parameters -----------------------------------------------------------------

/// SplitMix64: a tiny, fixed, dependency-free generator, so the states never change.
struct Rng(u64);

impl Rng {
    fn new(stream: u64) -> Self {
        Rng(SEED ^ stream.wrapping_mul(0x9e37_79b9_7f4a_7c15))
    }
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    fn array<const M: usize>(&mut self, bound: f64) -> [f64; M] {
        std::array::from_fn(|_| self.uniform(-bound, bound))
    }
    /// `v` scaled by a random factor in [0.6, 1.4): keeps the magnitudes physical while making
    /// every parameter distinct, so swapped parameters cannot cancel out.
    fn around(&mut self, v: f64) -> f64 {
        v * self.uniform(0.6, 1.4)
    }
}

/// One test state: single-support (q, q̇), plus a floating-base position, extended velocity and
/// reference point for the angular momentum.
#[derive(Clone, Copy)]
struct RandomState<const N: usize, const NE: usize> {
    q: [f64; N],
    dq: [f64; N],
    base: [f64; 2],
    dqe: [f64; NE],
    about: [f64; 2],
}

impl<const N: usize, const NE: usize> RandomState<N, NE> {
    fn draw(rng: &mut Rng) -> Self {
        RandomState {
            q: rng.array(ANGLE_BOUND),
            dq: rng.array(RATE_BOUND),
            base: rng.array(1.0),
            dqe: rng.array(RATE_BOUND),
            about: rng.array(1.0),
        }
    }
}

fn random_slope(rng: &mut Rng) -> f64 {
    rng.uniform(-0.2, 0.2)
}

fn random_compass(rng: &mut Rng) -> CompassParams {
    let d = Compass::DEFAULT;
    CompassParams {
        m_hip: rng.around(d.m_hip),
        m_leg: rng.around(d.m_leg),
        a: rng.around(d.a),
        b: rng.around(d.b),
        g: rng.around(d.g),
        slope: random_slope(rng),
    }
}

fn random_roundfoot(rng: &mut Rng) -> RoundfootParams {
    let d = RoundFoot::DEFAULT;
    RoundfootParams {
        m_hip: rng.around(d.m_hip),
        m_leg: rng.around(d.m_leg),
        c: rng.around(d.c),
        inertia: rng.around(d.inertia),
        l: rng.around(d.l),
        radius: rng.around(d.radius),
        g: rng.around(d.g),
        slope: random_slope(rng),
    }
}

fn random_threelink(rng: &mut Rng) -> ThreelinkParams {
    let d = ThreeLink::DEFAULT;
    ThreelinkParams {
        r: rng.around(d.r),
        m_leg: rng.around(d.m_leg),
        m_hip: rng.around(d.m_hip),
        m_torso: rng.around(d.m_torso),
        l_torso: rng.around(d.l_torso),
        g: rng.around(d.g),
        slope: random_slope(rng),
    }
}

/// Around the average subject, with the parameters whose defaults are zero (slope, ankle offset
/// angle, foot COM offset) made clearly non-zero: a zero default would hide any term they enter.
fn random_human6(rng: &mut Rng) -> Human6Params {
    let d = *Human6::for_subject(Subject::Average).params();
    let sign = if rng.uniform(0.0, 1.0) < 0.5 {
        -1.0
    } else {
        1.0
    };
    Human6Params {
        m_hat: rng.around(d.m_hat),
        m_thigh: rng.around(d.m_thigh),
        m_shank: rng.around(d.m_shank),
        m_foot: rng.around(d.m_foot),
        l_thigh: rng.around(d.l_thigh),
        l_shank: rng.around(d.l_shank),
        c_thigh: rng.around(d.c_thigh),
        c_shank: rng.around(d.c_shank),
        i_thigh: rng.around(d.i_thigh),
        i_shank: rng.around(d.i_shank),
        i_foot: rng.around(d.i_foot),
        radius: rng.around(d.radius),
        ankle_offset: rng.uniform(0.005, 0.05),
        ankle_offset_angle: sign * rng.uniform(0.1, 1.5),
        foot_com_offset: rng.uniform(0.01, 0.08),
        g: rng.around(d.g),
        slope: random_slope(rng),
    }
}

// ---- the oracle tests -----------------------------------------------------------------------------

#[test]
fn compass_matches_oracle() {
    let mut rng = Rng::new(1);
    let mut ck = Checker::new("compass");
    let model = Compass::default();
    ck.run("default", model.params(), &model, &mut rng);
    for k in 0..RANDOM_PARAM_SETS {
        let model = Compass::new(random_compass(&mut rng)).unwrap();
        ck.run(&format!("random set {k}"), model.params(), &model, &mut rng);
    }
    ck.report();
}

#[test]
fn roundfoot_matches_oracle() {
    let mut rng = Rng::new(2);
    let mut ck = Checker::new("roundfoot");
    let model = RoundFoot::default();
    ck.run("default", model.params(), &model, &mut rng);
    for k in 0..RANDOM_PARAM_SETS {
        let model = RoundFoot::new(random_roundfoot(&mut rng)).unwrap();
        ck.run(&format!("random set {k}"), model.params(), &model, &mut rng);
    }
    ck.report();
}

#[test]
fn threelink_matches_oracle() {
    let mut rng = Rng::new(3);
    let mut ck = Checker::new("threelink");
    let model = ThreeLink::default();
    ck.run("default", model.params(), &model, &mut rng);
    for k in 0..RANDOM_PARAM_SETS {
        let model = ThreeLink::new(random_threelink(&mut rng)).unwrap();
        ck.run(&format!("random set {k}"), model.params(), &model, &mut rng);
    }
    ck.report();
}

#[test]
fn human6_matches_oracle() {
    let mut rng = Rng::new(4);
    let mut ck = Checker::new("human6");
    for subject in Subject::ALL {
        let model = Human6::for_subject(subject);
        ck.run(subject.name(), model.params(), &model, &mut rng);
    }
    for k in 0..RANDOM_PARAM_SETS {
        let model = Human6::new(random_human6(&mut rng)).unwrap();
        ck.run(&format!("random set {k}"), model.params(), &model, &mut rng);
    }
    ck.report();
}

// ---- self-tests of the oracle ---------------------------------------------------------------------

/// The hyper-dual rules reproduce hand-derived first and mixed second derivatives of
/// f(x, y) = sin(x·y)·cos(x) − 3x.
#[test]
fn oracle_hyperdual_derivatives_are_exact() {
    let f = |x: HyperDual, y: HyperDual| (x * y).sin() * x.cos() - x * 3.0;
    for &(x, y) in &[(0.3, -1.1), (1.2, 0.7), (-0.8, 2.5)] {
        let hd = f(
            HyperDual {
                re: x,
                e1: 1.0,
                e2: 0.0,
                e12: 0.0,
            },
            HyperDual {
                re: y,
                e1: 0.0,
                e2: 1.0,
                e12: 0.0,
            },
        );
        let xx = f(
            HyperDual {
                re: x,
                e1: 1.0,
                e2: 1.0,
                e12: 0.0,
            },
            HyperDual::cst(y),
        );
        let (s, c, sx, cx) = ((x * y).sin(), (x * y).cos(), x.sin(), x.cos());
        let fx = y * c * cx - s * sx - 3.0;
        let fy = x * c * cx;
        let fxy = c * cx - x * y * s * cx - x * c * sx;
        let fxx = -y * y * s * cx - 2.0 * y * c * sx - s * cx;
        for (name, got, want) in [
            ("f", hd.re, s * cx - 3.0 * x),
            ("df/dx", hd.e1, fx),
            ("df/dy", hd.e2, fy),
            ("d2f/dxdy", hd.e12, fxy),
            ("d2f/dx2", xx.e12, fxx),
        ] {
            assert!(
                (got - want).abs() <= 1e-14 * (1.0 + want.abs()),
                "{name} at ({x}, {y}): hyper-dual {got}, closed form {want}"
            );
        }
    }
}

/// The oracle's compass D and G equal the textbook closed form (Goswami et al. 1998):
/// D = [[m a² + (m_h + m) l², −m l b cos(θ_st − θ_sw)], [·, m b²]],
/// G = −g [(m_h l + m a + m l) sin θ_st, −m b sin θ_sw] (world angles: slope-independent).
#[test]
fn oracle_compass_matches_closed_form() {
    let mut rng = Rng::new(5);
    for _ in 0..50 {
        let p = random_compass(&mut rng);
        let q: [f64; 2] = rng.array(ANGLE_BOUND);
        let tape = Tape::new(&Pinned(&p), &q);
        let d = tape.mass_matrix();
        let g = tape.grad(|c| potential(c, p.gravity()));
        let (m, mh, a, b, l) = (p.m_leg, p.m_hip, p.a, p.b, p.a + p.b);
        let d12 = -m * l * b * (q[0] - q[1]).cos();
        let want_d = [[m * a * a + (mh + m) * l * l, d12], [d12, m * b * b]];
        let want_g = [
            -p.g * (mh * l + m * a + m * l) * q[0].sin(),
            p.g * m * b * q[1].sin(),
        ];
        for r in 0..2 {
            assert!(
                (g[r] - want_g[r]).abs() <= 1e-12 * (1.0 + want_g[r].abs()),
                "G[{r}]: oracle {g:?}, closed form {want_g:?}"
            );
            for c in 0..2 {
                assert!(
                    (d[r][c] - want_d[r][c]).abs() <= 1e-12 * (1.0 + want_d[r][c].abs()),
                    "D: oracle {d:?}, closed form {want_d:?}"
                );
            }
        }
    }
}

/// The comparison is sharp: an oracle whose parameters differ from the model's by a relative
/// 1e-7 (or a zero-default parameter set to 1e-6) is rejected, and for the expected quantity.
#[test]
fn oracle_detects_small_parameter_errors() {
    fn rejects<W: Walker<N>, M: Model<N, NE>, const N: usize, const NE: usize>(
        wrong: &W,
        model: &M,
        expected: &str,
    ) {
        let mut rng = Rng::new(6);
        let mut ck = Checker::new("perturbed");
        let msg = (0..20)
            .find_map(|_| {
                ck.check_state(wrong, model, &RandomState::draw(&mut rng))
                    .err()
            })
            .expect("a perturbed oracle must be rejected");
        assert!(
            msg.contains(expected),
            "expected a mismatch in `{expected}`, got:\n{msg}"
        );
    }
    let eps = 1e-7;

    let model = Compass::default();
    let p = *model.params();
    rejects(
        &CompassParams {
            m_leg: p.m_leg * (1.0 + eps),
            ..p
        },
        &model,
        "D (mass_matrix)",
    );
    // With world-vertical angles the compass's G does not depend on γ; the ground-frame points do.
    rejects(
        &CompassParams {
            slope: p.slope * (1.0 + eps),
            ..p
        },
        &model,
        "hip",
    );

    let model = RoundFoot::default();
    let p = *model.params();
    rejects(
        &RoundfootParams {
            inertia: p.inertia * (1.0 + eps),
            ..p
        },
        &model,
        "D (mass_matrix)",
    );
    rejects(
        &RoundfootParams {
            radius: p.radius * (1.0 + eps),
            ..p
        },
        &model,
        "E (swing_contact_jacobian)",
    );

    let model = ThreeLink::default();
    let p = *model.params();
    rejects(
        &ThreelinkParams {
            l_torso: p.l_torso * (1.0 + eps),
            ..p
        },
        &model,
        "C (coriolis_matrix)",
    );

    let model = Human6::default();
    let p = *model.params();
    rejects(
        &Human6Params {
            foot_com_offset: 1e-6,
            ..p
        },
        &model,
        "D (mass_matrix)",
    );
    rejects(
        &Human6Params {
            ankle_offset_angle: 1e-6,
            ..p
        },
        &model,
        "swing_foot_bottom",
    );
    rejects(
        &Human6Params { slope: 1e-6, ..p },
        &model,
        "potential_energy",
    );
    rejects(
        &Human6Params {
            m_foot: p.m_foot * (1.0 + eps),
            ..p
        },
        &model,
        "D_e (extended_mass_matrix)",
    );
}
