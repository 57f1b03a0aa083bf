//! A subject's single-support gait on the heel-to-toe foot, designed and confirmed where it is
//! used (no gait file yet), with what the foot does over its stance (docs/foot.md, "Gaits on
//! the new foot"): the fits against the reference, where the stance foot is on each arc, the
//! stance ankle's extremes and positive work, the eigenvalues.

use super::{
    DesignedGait, GaitDesignError, Problem, ankle_positive_work, confirmed_gait,
    heel_toe_design_settings, targets as targets_at,
};
use crate::human::design_settings::DesignSettings;
use crate::human::gait::Gait;
use crate::human::targets::SubjectTargets;
use crate::hzd::controller::Actuators;
use crate::hzd::zero_dynamics::ForcedTouchdowns;
use biped_model::{Arc, HeelToe, HumanModel, Model, Subject};
use serde::Serialize;

/// What the heel-to-toe gait of a subject does, as `biped gait show --foot heel-toe` reports it.
/// Percentages are of the gait cycle: one step is the stance half of a stride (the double
/// support is instantaneous, so toe-off is at 50 %).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeelToeStats {
    /// RMS hip and knee angle error against the reference \[deg\].
    pub fit_rms_deg: f64,
    /// RMS ankle angle error (both ankles) against the reference \[deg\].
    pub ankle_fit_rms_deg: f64,
    /// First instant the stance foot is on its mid arc \[% of the cycle\] (`None`: never).
    pub flat_from_percent: Option<f64>,
    /// First instant it is on its forefoot \[% of the cycle\] (`None`: never).
    pub heel_off_percent: Option<f64>,
    /// Toe-off \[% of the cycle\].
    pub toe_off_percent: f64,
    /// The stance ankle's deepest plantarflexion over stance \[deg\] and when \[%\].
    pub ankle_peak_plantarflexion_deg: f64,
    /// When \[% of the cycle\].
    pub ankle_peak_plantarflexion_percent: f64,
    /// The stance ankle's peak dorsiflexion over stance \[deg\].
    pub ankle_peak_dorsiflexion_deg: f64,
    /// When \[% of the cycle\].
    pub ankle_peak_dorsiflexion_percent: f64,
    /// The stance ankle's positive work over its stance, per kg of body mass \[J/kg\] (one
    /// leg's per stride).
    pub ankle_positive_work_j_per_kg: f64,
    /// The restricted (zero-dynamics) eigenvalue.
    pub restricted_eigenvalue: f64,
    /// The full-order fixed point's largest eigenvalue magnitude.
    pub spectral_radius: f64,
    /// Speed at the full-order fixed point \[m/s\].
    pub speed: f64,
    /// Stride period at the full-order fixed point \[s\].
    pub stride_period: f64,
    /// Target speed \[m/s\].
    pub target_speed: f64,
    /// Target stride period \[s\].
    pub target_stride_period: f64,
    /// Kinetic energy at the start of the next step after a touchdown forced at s⁻ = 0.95,
    /// relative to the periodic one (`hzd::zero_dynamics::forced_touchdown`; below 1: an early
    /// touchdown costs the next step energy, the paper's mechanism of backward falls).
    pub early_touchdown_energy_ratio: Option<f64>,
}

/// A subject's heel-to-toe gait: designed, confirmed, measured.
#[derive(Clone, Debug)]
pub struct HeelToeGait {
    /// The gait as walks take it (its model a `HumanModel::HeelToe`).
    pub gait: Gait,
    /// The design on the zero dynamics.
    pub designed: DesignedGait,
    /// What it does.
    pub stats: HeelToeStats,
}

/// Design and confirm `subject`'s single-support gait on the heel-to-toe foot with
/// [`heel_toe_design_settings`] (5 s on one core).
pub fn heel_toe_gait(subject: Subject) -> Result<HeelToeGait, GaitDesignError> {
    heel_toe_gait_on(
        subject,
        HeelToe::for_subject(subject),
        &heel_toe_design_settings(),
    )
}

/// [`heel_toe_gait`] on the heel-to-toe model `model` (another sole, another body) with the
/// design settings `settings`.
pub fn heel_toe_gait_on(
    subject: Subject,
    model: HeelToe,
    settings: &DesignSettings,
) -> Result<HeelToeGait, GaitDesignError> {
    let targets = SubjectTargets::for_subject(subject);
    let reference = settings.reference.set();
    let designed = Problem::new(&model, targets, reference, *settings)
        .solve()
        .map_err(|source| GaitDesignError::Design {
            subject: subject.name(),
            source,
        })?;
    let (gait, eigenvalues) = confirmed_gait(subject, HumanModel::from(model.clone()), &designed)?;
    let g = &designed.gait;
    let (mut ankle, mut count) = (0.0, 0.0);
    let (mut flat_from, mut heel_off) = (None, None);
    let (mut plantar, mut plantar_at) = (f64::INFINITY, 0.0);
    let (mut dorsi, mut dorsi_at) = (f64::NEG_INFINITY, 0.0);
    for smp in &g.samples {
        let p = smp.t / g.step_period;
        let tg = targets_at(reference, targets.speed_class, p);
        let q = smp.q;
        ankle += (q[4] - tg[4]).powi(2) + (q[5] - tg[5]).powi(2);
        count += 1.0;
        let pct = 50.0 * p;
        match model.arcs(&q).0 {
            Arc::Mid if flat_from.is_none() => flat_from = Some(pct),
            Arc::Toe if heel_off.is_none() => heel_off = Some(pct),
            _ => {}
        }
        let a = q[4].to_degrees();
        if a < plantar {
            (plantar, plantar_at) = (a, pct);
        }
        if a > dorsi {
            (dorsi, dorsi_at) = (a, pct);
        }
    }
    let actuators = Actuators::human6();
    let early = ForcedTouchdowns::new(&model, &actuators, &g.shape, &g.q_minus, g.z_star)
        .ok()
        .and_then(|forced| {
            let (early, periodic) = (forced.at(0.95)?, forced.at(1.0)?);
            Some(early.kinetic_energy / periodic.kinetic_energy)
        });
    let spectral_radius = eigenvalues.first().map_or(f64::NAN, |e| e.modulus());
    let stats = HeelToeStats {
        fit_rms_deg: designed.fit_rms.to_degrees(),
        ankle_fit_rms_deg: (ankle / (2.0 * count)).sqrt().to_degrees(),
        flat_from_percent: flat_from,
        heel_off_percent: heel_off,
        toe_off_percent: 50.0,
        ankle_peak_plantarflexion_deg: plantar,
        ankle_peak_plantarflexion_percent: plantar_at,
        ankle_peak_dorsiflexion_deg: dorsi,
        ankle_peak_dorsiflexion_percent: dorsi_at,
        ankle_positive_work_j_per_kg: ankle_positive_work(&g.samples, 0.0) / model.total_mass(),
        restricted_eigenvalue: g.eigenvalue,
        spectral_radius,
        speed: gait.speed(),
        stride_period: 2.0 * gait.step_period(),
        target_speed: targets.speed,
        target_stride_period: targets.stride_period,
        early_touchdown_energy_ratio: early,
    };
    Ok(HeelToeGait {
        gait,
        designed,
        stats,
    })
}
