//! The rigid impact and relabelling map (docs/hybrid.md; paper eqs. 2–3).
//!
//! At touchdown the swing foot's contact becomes a constraint `E(q) q̇_e = 0` over the extended
//! coordinates `q_e = (q, x_b, y_b)`. Velocities jump by an impulse `F`:
//!
//! ```text
//! [ D_e  −Eᵀ ] [ q̇_e⁺ ]   [ D_e q̇_e⁻ ]
//! [ E     0  ] [  F   ] = [    0     ]
//! ```
//!
//! solved here by the Schur complement (`D_e` by Cholesky, then the 2×2 system
//! `E D_e⁻¹ Eᵀ F = −E q̇_e⁻`), so everything stays fixed-size. Then the legs swap roles:
//! `q⁺ = S q⁻`, `q̇⁺ = S q̇_e⁺[..N]`.

use biped_model::Model;
use nalgebra::{SVector, Vector2};

/// Why an impact could not be computed or is not physical.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ImpactError {
    /// `D_e` or `E D_e⁻¹ Eᵀ` is not numerically invertible (a degenerate configuration).
    #[error("impact system is singular at this configuration")]
    Singular,
    /// A state entry is NaN or infinite.
    #[error("pre-impact state is not finite")]
    NotFinite,
}

/// The outcome of one impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact<const N: usize, const NE: usize> {
    /// Post-impact coordinates, relabelled.
    pub q_plus: SVector<f64, N>,
    /// Post-impact velocities, relabelled.
    pub dq_plus: SVector<f64, N>,
    /// Extended velocity just after impact, *before* relabelling.
    pub dqe_plus: SVector<f64, NE>,
    /// Extended velocity just before impact.
    pub dqe_minus: SVector<f64, NE>,
    /// Impulse on the new stance foot: (tangential, normal) \[N·s\].
    pub impulse: Vector2<f64>,
    /// Kinetic energy lost, ½(q̇_e⁻ − q̇_e⁺)ᵀ D_e (q̇_e⁻ − q̇_e⁺) \[J\].
    pub energy_loss: f64,
}

impl<const N: usize, const NE: usize> Impact<N, NE> {
    /// Vertical velocity of the old stance foot's base point just after impact: positive when
    /// it lifts off, as it must.
    pub fn old_stance_liftoff_velocity(&self) -> f64 {
        self.dqe_plus[NE - 1]
    }

    /// Whether the impact is physical: `F_normal > 0`, `|F_t / F_n| ≤ μ`, and the old stance
    /// foot leaves the ground.
    pub fn validity(&self, friction: f64) -> Result<(), InvalidImpact> {
        let (ft, fn_) = (self.impulse.x, self.impulse.y);
        if fn_ <= 0.0 {
            return Err(InvalidImpact::NonPositiveNormal { normal: fn_ });
        }
        if (ft / fn_).abs() > friction {
            return Err(InvalidImpact::Slip {
                ratio: ft / fn_,
                friction,
            });
        }
        let v = self.old_stance_liftoff_velocity();
        if v < 0.0 {
            return Err(InvalidImpact::NoLiftOff {
                vertical_velocity: v,
            });
        }
        Ok(())
    }
}

/// A computed impact that is not physical.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum InvalidImpact {
    /// The ground would have to pull.
    #[error("impact normal impulse {normal} <= 0")]
    NonPositiveNormal {
        /// Normal impulse.
        normal: f64,
    },
    /// The foot would slip.
    #[error("impact friction ratio |{ratio}| exceeds mu = {friction}")]
    Slip {
        /// Tangential / normal impulse.
        ratio: f64,
        /// Friction coefficient.
        friction: f64,
    },
    /// The old stance foot would be pushed into the ground.
    #[error("old stance foot does not lift off (vertical velocity {vertical_velocity})")]
    NoLiftOff {
        /// Vertical velocity of the old stance foot after impact.
        vertical_velocity: f64,
    },
    /// With both feet kept down, the ground would have to pull the trailing foot.
    #[error("trailing foot's normal impulse {normal} < 0")]
    TrailingPulled {
        /// Its normal impulse.
        normal: f64,
    },
    /// With both feet kept down, the trailing foot would slip.
    #[error(
        "trailing foot's impulse ({tangential}, {normal}) outside the friction cone mu = {friction}"
    )]
    TrailingSlip {
        /// Its tangential impulse.
        tangential: f64,
        /// Its normal impulse.
        normal: f64,
        /// Friction coefficient.
        friction: f64,
    },
}

/// Apply the impact map to the pre-impact state `(q⁻, q̇⁻)` (docs/hybrid.md).
pub fn impact<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    q_minus: &SVector<f64, N>,
    dq_minus: &SVector<f64, N>,
) -> Result<Impact<N, NE>, ImpactError> {
    if !q_minus.iter().chain(dq_minus.iter()).all(|v| v.is_finite()) {
        return Err(ImpactError::NotFinite);
    }
    let dqe_minus = model.extended_velocity(q_minus, dq_minus);
    let (dqe_plus, impulse) = project_velocity(model, q_minus, &dqe_minus)?;
    let de = model.extended_mass_matrix(q_minus);
    let jump = dqe_minus - dqe_plus;
    let energy_loss = 0.5 * (jump.transpose() * de * jump)[(0, 0)];
    let s = model.relabel_matrix();
    let dq_pre_relabel = SVector::<f64, N>::from_fn(|i, _| dqe_plus[i]);
    Ok(Impact {
        q_plus: s * q_minus,
        dq_plus: s * dq_pre_relabel,
        dqe_plus,
        dqe_minus,
        impulse,
        energy_loss,
    })
}

/// The velocity part of the impact on extended velocities: `q̇_e⁺ = q̇_e⁻ + D_e⁻¹Eᵀ F` with
/// `E q̇_e⁺ = 0`. Returns `(q̇_e⁺, F)`. A projection: applying it twice changes nothing.
pub fn project_velocity<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    q: &SVector<f64, N>,
    dqe_minus: &SVector<f64, NE>,
) -> Result<(SVector<f64, NE>, Vector2<f64>), ImpactError> {
    let de = model.extended_mass_matrix(q);
    let e = model.swing_contact_jacobian(q);
    let chol = de.cholesky().ok_or(ImpactError::Singular)?;
    let de_inv_et = chol.solve(&e.transpose()); // NE × 2
    // E D_e⁻¹ Eᵀ is symmetric positive definite when E has full rank.
    let schur = e * de_inv_et;
    let impulse = schur
        .cholesky()
        .ok_or(ImpactError::Singular)?
        .solve(&(-(e * dqe_minus)));
    Ok((dqe_minus + de_inv_et * impulse, impulse))
}

/// A heel strike with both feet on the ground afterwards (docs/hybrid.md, "Double support"):
/// the leading foot's contact becomes a rolling constraint and the trailing foot keeps its own,
/// so both receive an impulse and neither moves after the impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoFootImpact<const N: usize> {
    /// Post-impact coordinates, relabelled (the leading foot is the new stance foot).
    pub q_plus: SVector<f64, N>,
    /// Post-impact velocities, relabelled: both feet's contact points at rest.
    pub dq_plus: SVector<f64, N>,
    /// Impulse on the leading foot (tangential, normal) \[N·s\].
    pub leading_impulse: Vector2<f64>,
    /// Impulse on the trailing foot (tangential, normal) \[N·s\]: the momentum's jump less the
    /// leading foot's impulse.
    pub trailing_impulse: Vector2<f64>,
    /// Kinetic energy lost, ½(q̇⁻ − q̇⁺)ᵀ D (q̇⁻ − q̇⁺) \[J\] (Carnot: plastic constraints).
    pub energy_loss: f64,
}

impl<const N: usize> TwoFootImpact<N> {
    /// As an [`Impact`] over the extended coordinates (the old stance foot's base point moving
    /// with its rolling, so its lift-off velocity is zero), for records shared with the
    /// classical impact. `(q⁻, q̇⁻)` is the pre-impact state it was computed from.
    pub fn as_impact<M: Model<N, NE>, const NE: usize>(
        &self,
        model: &M,
        q_minus: &SVector<f64, N>,
        dq_minus: &SVector<f64, N>,
    ) -> Impact<N, NE> {
        let s = model.relabel_matrix();
        let dq_after = s * self.dq_plus;
        Impact {
            q_plus: self.q_plus,
            dq_plus: self.dq_plus,
            dqe_plus: model.extended_velocity(q_minus, &dq_after),
            dqe_minus: model.extended_velocity(q_minus, dq_minus),
            impulse: self.leading_impulse,
            energy_loss: self.energy_loss,
        }
    }

    /// Whether both feet can stay down: the leading normal impulse positive, the trailing one
    /// at least `−pull_tolerance` ([`trailing_pull_tolerance`]), and each inside its friction
    /// cone `|P_t| ≤ μ P_n` (the trailing one's widened by μ · `pull_tolerance`).
    pub fn validity(&self, friction: f64, pull_tolerance: f64) -> Result<(), InvalidImpact> {
        let (lead, trail) = (self.leading_impulse, self.trailing_impulse);
        if lead.y <= 0.0 {
            return Err(InvalidImpact::NonPositiveNormal { normal: lead.y });
        }
        if lead.x.abs() > friction * lead.y {
            return Err(InvalidImpact::Slip {
                ratio: lead.x / lead.y,
                friction,
            });
        }
        if trail.y < -pull_tolerance {
            return Err(InvalidImpact::TrailingPulled { normal: trail.y });
        }
        if trail.x.abs() > friction * (trail.y.max(0.0) + pull_tolerance) {
            return Err(InvalidImpact::TrailingSlip {
                tangential: trail.x,
                normal: trail.y,
                friction,
            });
        }
        Ok(())
    }
}

/// How long the trailing foot's load takes to absorb a pull at heel strike \[s\]: a rigid
/// heel strike with both feet kept down generically pulls the trailing foot a little (its
/// normal impulse is a few per cent of the leading one's, negative; docs/hybrid.md, "Double
/// support"), while that foot carries most of the body's weight. A pull smaller than the body
/// weight times this time is absorbed by that load within it (a real heel strike is spread
/// over the 10–20 ms of the heel pad's compression, the adults' heel-strike transient), so the
/// foot stays down; a larger pull lifts it (the classical impact). 10 ms, the short end: at
/// 1 ms a touchdown had to graze the ground (its descent 0.05 m per unit s), and a 1 mm lift
/// of the swing foot by the variability delayed it by 2 % of the step
/// (docs/double-support.md, "Variability").
pub const TRAILING_PULL_TIME: f64 = 1e-2;

/// The largest pull on the trailing foot at heel strike that leaves it down \[N·s\]:
/// body weight × [`TRAILING_PULL_TIME`].
pub fn trailing_pull_tolerance<M: Model<N, NE>, const N: usize, const NE: usize>(model: &M) -> f64 {
    model.total_mass() * model.gravity_field().norm() * TRAILING_PULL_TIME
}

/// The heel-strike impact with both feet constrained, in the reduced coordinates: the trailing
/// (stance) foot's rolling is built into q, so only the leading foot's constraint `J q̇⁺ = 0`
/// is added (`J` the [`Model::swing_rolling_jacobian`] at q⁻): `D (q̇⁺ − q̇⁻) = Jᵀ P` gives
/// `(J D⁻¹ Jᵀ) P = −J q̇⁻`, a 2×2 system. The trailing impulse follows from the momentum's jump,
/// `J_m (q̇⁺ − q̇⁻) − P`. Then the legs are relabelled as in [`impact`].
pub fn two_foot_impact<M: Model<N, NE>, const N: usize, const NE: usize>(
    model: &M,
    q_minus: &SVector<f64, N>,
    dq_minus: &SVector<f64, N>,
) -> Result<TwoFootImpact<N>, ImpactError> {
    if !q_minus.iter().chain(dq_minus.iter()).all(|v| v.is_finite()) {
        return Err(ImpactError::NotFinite);
    }
    let d = model.mass_matrix(q_minus);
    let chol = crate::spd::SpdFactor::new(&d).ok_or(ImpactError::Singular)?;
    let j = model.swing_rolling_jacobian(q_minus);
    let d_inv_jt = chol.solve_matrix(&j.transpose());
    let leading_impulse = (j * d_inv_jt)
        .cholesky()
        .ok_or(ImpactError::Singular)?
        .solve(&(-(j * dq_minus)));
    let dq_after = dq_minus + d_inv_jt * leading_impulse;
    let jump = dq_after - dq_minus;
    let momentum_jump = model.mass_moment_jacobian(q_minus) * jump;
    let energy_loss = 0.5 * (jump.transpose() * d * jump)[(0, 0)];
    let s = model.relabel_matrix();
    Ok(TwoFootImpact {
        q_plus: s * q_minus,
        dq_plus: s * dq_after,
        leading_impulse,
        trailing_impulse: momentum_jump - leading_impulse,
        energy_loss,
    })
}
