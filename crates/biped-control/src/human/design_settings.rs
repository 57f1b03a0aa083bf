//! The weights and constraint limits of the gait design ([`crate::human::design`]), which a gait
//! file ([`crate::human::fixture`]) records: shared by both, so it depends on neither. The
//! two-domain design adds the double support's own ([`DoubleSupportSettings`]).

use crate::human::reference::ReferenceSet;
use crate::hzd::double_support::DoubleSupportGains;

/// Weights and constraint limits of the design problem. Every number is a documented choice.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DesignSettings {
    /// Joint-angle error that counts as one unit of fit residual \[rad\] (5°).
    pub fit_scale: f64,
    /// Relative speed error that counts as one unit (0.4 %: the issue allows 2 %).
    pub speed_tolerance: f64,
    /// Relative stride-period error that counts as one unit (0.6 %: the issue allows 3 %).
    pub period_tolerance: f64,
    /// Torque that counts as one unit of the torque² term \[N·m\] (40: keeps end-of-step ankle and
    /// knee torques near human magnitudes, ~140 N·m peak, at a 0.05° cost in fit).
    pub torque_scale: f64,
    /// Weight of the ankle outputs' fit (the model ankle is not physiological: weak).
    pub ankle_fit_weight: f64,
    /// Minimum swing-foot clearance over s ∈ [0.15, 0.85] \[m\].
    pub clearance: f64,
    /// Friction coefficient μ of the constraints (single support and impact).
    pub friction: f64,
    /// Design margin: friction use at most this fraction of μ.
    pub friction_margin: f64,
    /// Minimum normal ground force as a fraction of body weight.
    pub min_normal_fraction: f64,
    /// Largest admissible eigenvalue of the restricted Poincaré map: how much of a speed
    /// disturbance survives a step. 0.75, chosen by the calibration objective on adult data
    /// (docs/calibration.md, sweep 6; it was 0.9 before the calibration).
    pub max_eigenvalue: f64,
    /// Robustness to a late touchdown (reconstruction, docs/variability.md): the step is also
    /// ended at s⁻ = 1 + this shift, on the mean motion's extension, and the next step's initial
    /// ground reaction must meet `late_touchdown_min_normal` and the friction margin. 0.02
    /// covers the late touchdowns of version-3 walks (s⁻ − 1 up to about 0.02).
    pub late_touchdown_shift: f64,
    /// Minimum normal force at the start of the step after that late touchdown, as a fraction
    /// of body weight. 0.8 from the sweep in docs/variability.md: the smallest value whose
    /// version-3 walks complete as often as any larger one (the periodic start of designs
    /// without this constraint has 0.54–0.71).
    pub late_touchdown_min_normal: f64,
    /// Which reference curves the gait is fitted to: by default the adult P01 of Dorschky et
    /// al. (2019), chosen by the calibration objective (docs/calibration.md, sweep 6). A gait file
    /// without this field was fitted to the children's classes (its serde default).
    #[serde(default)]
    pub reference: ReferenceCurves,
    /// Largest normal ground force along the periodic step, as a fraction of body weight, or
    /// none (no bound). Adults' single-stance vertical reaction peaks near 1.1–1.3 body weights
    /// (docs/calibration.md); the model has no double support, so its end-of-stance reaction
    /// carries what a human's second leg would.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_normal_fraction: Option<f64>,
    /// Largest energy margin of the periodic step on its zero dynamics, or none (no bound;
    /// docs/control.md, "Energy margin"): the fraction of the step's starting kinetic energy
    /// left at the top of its potential barrier. A hypothesis of the paper's reconstruction
    /// (docs/calibration.md): the paper's version 2 fell backwards, which a gait with a large
    /// margin cannot do; the shipped adult gaits keep 0.57–0.69.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_energy_margin: Option<f64>,
    /// Smallest push-off: the stance ankle's positive work over the last fifth of the periodic
    /// step (s ≥ [`PUSH_OFF_FROM`](crate::human::design::PUSH_OFF_FROM)), per kilogram of body mass \[J/kg\], or none (no bound). The
    /// paper's stated mechanism for version 2's backward falls (docs/calibration.md): "the stance
    /// ankle generates a significant percentage of its work at the end of the step, so if a step
    /// ends too soon, the following step begins with much less kinetic energy than usual".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_push_off_work: Option<f64>,
    /// Weight of the stance foot's pitch φ_st = q1 + q3 + q5 against the reference's hip
    /// flexion − knee flexion + dorsiflexion, relative to a joint angle's, or none (not
    /// fitted). For the heel-to-toe foot (docs/foot.md), whose sole is flat where the adults'
    /// pitch is: it asks for the foot flat in mid-stance and the heel-off when theirs comes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub foot_pitch_weight: Option<f64>,
    /// Phase by which the swing foot must have risen to the clearance, rising at least
    /// linearly from lift-off (s = 0) to it, or none (the clearance counts from s = 0.15 only).
    /// For the heel-to-toe foot, whose trailing toe leaves the ground at the step's start and
    /// under variability came back down behind the stance foot (docs/foot.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub early_clearance_until: Option<f64>,
    /// Levenberg–Marquardt iterations at most.
    pub max_iterations: usize,
    /// Number of fit samples along the step.
    pub samples: usize,
}

impl Default for DesignSettings {
    fn default() -> Self {
        DesignSettings {
            fit_scale: 5f64.to_radians(),
            speed_tolerance: 0.004,
            period_tolerance: 0.006,
            torque_scale: 40.0,
            ankle_fit_weight: 0.2,
            clearance: 0.01,
            friction: 0.8,
            friction_margin: 0.75,
            min_normal_fraction: 0.1,
            max_eigenvalue: 0.75,
            late_touchdown_shift: 0.02,
            late_touchdown_min_normal: 0.8,
            reference: ReferenceCurves::DorschkyP01,
            max_normal_fraction: None,
            max_energy_margin: None,
            min_push_off_work: None,
            foot_pitch_weight: None,
            early_clearance_until: None,
            max_iterations: 150,
            samples: 21,
        }
    }
}

/// The reference curves a gait design fits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceCurves {
    /// Schwartz et al. (2008), the speed class of each subject (children; the gaits shipped
    /// before the calibration, and what a gait file without `reference` was fitted to).
    #[default]
    Schwartz,
    /// Winter (1991) normal-cadence adult means for every subject
    /// ([`ReferenceSet::winter`]).
    Winter,
    /// Dorschky et al. (2019) participant P01's mean curves for every subject
    /// ([`ReferenceSet::dorschky_p01`]).
    DorschkyP01,
}

impl ReferenceCurves {
    /// The curves.
    pub fn set(self) -> &'static ReferenceSet {
        match self {
            ReferenceCurves::Schwartz => ReferenceSet::bundled(),
            ReferenceCurves::Winter => ReferenceSet::winter(),
            ReferenceCurves::DorschkyP01 => ReferenceSet::dorschky_p01(),
        }
    }
}

/// Settings of the double support's part of the design (docs/double-support.md).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DoubleSupportSettings {
    /// Each double support's target fraction of the stride (adults 0.11–0.13; 0.12).
    pub fraction: f64,
    /// Fraction error per unit (0.001).
    pub fraction_tolerance: f64,
    /// Vertical ground-reaction error per unit, against P01's per-leg curve \[BW\] (1.0).
    pub grf_scale: f64,
    /// Largest per-leg vertical force \[BW\] (1.2, under the 1.25).
    pub max_leg_force: f64,
    /// Largest total vertical force \[BW\] (1.45, under the 1.5).
    pub max_total_force: f64,
    /// Smallest stance force in mid-stance, the valley between the humps \[BW\] (0.63, so that
    /// the fast subject's valley, 0.607, is above the 0.6 at the leading-force floor 0.5
    /// BW; adults 0.72–0.79; files without the field: 0.62, as they were designed).
    #[serde(default = "default_min_valley")]
    pub min_valley: f64,
    /// The trailing normal force at the nominal lift-off per unit, as a fraction of body
    /// weight (0.0005: about 0.4 N, so that lift-off is at σ = 1 to 1e-5 s).
    pub lift_off_scale: f64,
    /// The released foot's smallest upward acceleration at lift-off \[m/s²\] (0.5).
    pub min_lift_off_acceleration: f64,
    /// The double support's gains (the hip-velocity gain k_v is the hypothesis test's knob).
    pub gains: DoubleSupportGains,
    /// The swing foot's smallest descent into touchdown, in metres per unit of single
    /// support's phase: it stays above the line `min_touchdown_descent · (1 − s)` from s = 0.85
    /// on (or the clearance's line, if steeper). A grazing approach (0.05 m per unit s without
    /// it) turns a 1 mm lift of the swing foot by the variability into a touchdown 2 % of the
    /// step late, and the walks fell by late touchdowns (docs/double-support.md, "Variability").
    /// 0 (the files designed before it): the clearance's line alone.
    #[serde(default)]
    pub min_touchdown_descent: f64,
    /// The leading foot's smallest normal force in double support, as a fraction of body
    /// weight (the single-support design's `min_normal_fraction` if smaller): the margin by
    /// which a perturbed heel strike does not unload it (docs/double-support.md,
    /// "Variability"). 0 (the files designed before it): `min_normal_fraction` alone.
    #[serde(default)]
    pub min_leading_force: f64,
}

/// The valley floor of files designed before [`DEFAULT_MIN_VALLEY`] (their field's default).
fn default_min_valley() -> f64 {
    0.62
}

/// The two-domain gaits' valley floor \[BW\] ([`DoubleSupportSettings::min_valley`]): the
/// smallest floor on a 0.01 BW grid at which every subject's valley meets issue 23's 0.6 (at
/// 0.62 the leading-force floor 0.5 BW left the fast subject's at 0.597; 0.63 gives 0.607 and
/// moves the other two designs by 0.01° of fit). The adult
/// objective over the two-domain walks chooses the same point on these gaits
/// (docs/sweeps/double-support-lift-off.toml, point 19; docs/double-support.md).
pub const DEFAULT_MIN_VALLEY: f64 = 0.63;

/// The two-domain gaits' touchdown descent \[m per unit s\]
/// ([`DoubleSupportSettings::min_touchdown_descent`]), chosen by the robustness grid of
/// docs/double-support.md ("Variability"; the single-support gaits descend 0.5 m per unit s
/// into touchdown).
pub const DEFAULT_MIN_TOUCHDOWN_DESCENT: f64 = 0.6;
/// The two-domain gaits' leading-force margin in double support \[BW\]
/// ([`DoubleSupportSettings::min_leading_force`]): chosen by the adult objective over the
/// two-domain walks (docs/sweeps/double-support-lift-off.toml, point 19, with the hip's and
/// knees' magnitudes 1.3× and 1.15×; docs/double-support.md, "The adult point"). The robustness
/// grid had chosen 0.45, before single support's entry kept the stance force continuous at
/// lift-off. Adults carry 0.25 BW on the leading foot 2 % of the cycle after heel strike,
/// 0.47 BW at 4 %.
pub const DEFAULT_MIN_LEADING_FORCE: f64 = 0.5;

impl Default for DoubleSupportSettings {
    fn default() -> Self {
        DoubleSupportSettings {
            fraction: 0.12,
            fraction_tolerance: 0.001,
            grf_scale: 1.0,
            max_leg_force: 1.2,
            max_total_force: 1.45,
            min_valley: DEFAULT_MIN_VALLEY,
            lift_off_scale: 0.0005,
            min_lift_off_acceleration: 0.5,
            gains: DoubleSupportGains::default(),
            min_touchdown_descent: DEFAULT_MIN_TOUCHDOWN_DESCENT,
            min_leading_force: DEFAULT_MIN_LEADING_FORCE,
        }
    }
}
