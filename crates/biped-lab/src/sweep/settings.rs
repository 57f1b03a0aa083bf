//! The settings a sweep may vary (docs/calibration.md): each a named, documented number with
//! its allowed range and where it acts (the gait design or the variability model).
//!
//! Variability settings act on all three versions' models alike, so a sweep point changes the
//! model, not the difference between the versions, unless the setting says otherwise.

use biped_control::human::design_settings::DesignSettings;
use biped_variability::walk::WalkSettings;
use biped_variability::{VariabilityModel, Version};

/// Where a setting acts.
#[derive(Clone, Copy)]
pub enum Target {
    /// A gait-design setting: points that differ in it need new gaits.
    Design(fn(&mut DesignSettings, f64)),
    /// A variability setting, applied to the model of each version (the [`Version`]).
    Variability(fn(Version, &mut VariabilityModel, f64)),
    /// A setting of how walks are simulated and judged (every walk of the point).
    Walk(fn(&mut WalkSettings, f64)),
    /// Which double support the point's walks have, and its two-domain gaits' settings.
    DoubleSupport(fn(&mut DoubleSupportChoice, f64)),
}

/// How a point models double support (docs/double-support.md): instantaneous (the default:
/// the single-support gaits) or finite (the two-domain gaits, bundled unless their design
/// settings are set), with the two-domain gaits' hip-velocity gain.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DoubleSupportChoice {
    /// A finite double support.
    pub finite: bool,
    /// The hip-velocity gain k_v \[1/s\] that replaces the gaits' own (10).
    pub speed_gain: Option<f64>,
    /// Each double support's fraction of the stride the two-domain gaits are designed for
    /// (default 0.12: the bundled gaits).
    pub fraction: Option<f64>,
    /// The leading foot's smallest normal force in the two-domain design \[BW\] (default
    /// 0.5).
    pub min_leading_force: Option<f64>,
    /// The swing foot's smallest descent into touchdown in the two-domain design \[m per unit
    /// s\] (default 0.6).
    pub min_touchdown_descent: Option<f64>,
    /// The smallest mid-stance stance force in the two-domain design \[BW\] (default 0.63).
    pub min_valley: Option<f64>,
    /// The magnitudes recalibrated on the two-domain gaits (the kinematic procedure on their
    /// single support) instead of the shipped ones, calibrated on the single-support gaits.
    pub recalibrate: bool,
}

impl DoubleSupportChoice {
    /// The two-domain design's settings, or `None` when they are the bundled gaits' (no axis
    /// of the design is set).
    pub fn design(
        &self,
    ) -> Option<biped_control::human::design::two_domain::DoubleSupportSettings> {
        if self.fraction.is_none()
            && self.min_leading_force.is_none()
            && self.min_touchdown_descent.is_none()
            && self.min_valley.is_none()
        {
            return None;
        }
        let mut d = biped_control::human::design::two_domain::DoubleSupportSettings::default();
        if let Some(v) = self.fraction {
            d.fraction = v;
        }
        if let Some(v) = self.min_leading_force {
            d.min_leading_force = v;
        }
        if let Some(v) = self.min_touchdown_descent {
            d.min_touchdown_descent = v;
        }
        if let Some(v) = self.min_valley {
            d.min_valley = v;
        }
        Some(d)
    }
}

/// One setting a sweep can vary.
#[derive(Clone, Copy)]
pub struct Setting {
    /// Dotted name (`design.…`, `variability.…`).
    pub name: &'static str,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// What it is.
    pub doc: &'static str,
    /// Where it acts.
    pub target: Target,
}

impl Setting {
    /// Whether it acts on the gait design.
    pub fn is_design(&self) -> bool {
        matches!(self.target, Target::Design(_))
    }

    /// Whether it acts on how walks are simulated and judged.
    pub fn is_walk(&self) -> bool {
        matches!(self.target, Target::Walk(_))
    }
}

fn scale_joints(m: &mut VariabilityModel, joints: &[usize], f: f64) {
    let all = m.joints_mut();
    for &j in joints {
        all[j].magnitude_scale *= f;
    }
}

fn set_lambda_p(m: &mut VariabilityModel, joints: &[usize], v: f64) {
    let all = m.joints_mut();
    for &j in joints {
        all[j].lambda_p = v;
    }
}

fn set_lambda_v(m: &mut VariabilityModel, joints: &[usize], v: f64) {
    let all = m.joints_mut();
    for &j in joints {
        all[j].lambda_v = v;
    }
}

/// Joints in output order: hip 0, stance knee 1, swing knee 2, stance ankle 3, swing ankle 4.
const ALL: [usize; 5] = [0, 1, 2, 3, 4];
/// The stance ankle, which version 3 treats apart.
const STANCE_ANKLE: usize = 3;

/// Version 3's stance-ankle magnitude scale over version 2's in the bundled models (the paper's
/// 12× reduction: 1/12).
fn bundled_v3_ankle_ratio() -> f64 {
    let scale = |v| {
        VariabilityModel::bundled(v)
            .expect("bundled models load")
            .joints()[STANCE_ANKLE]
            .magnitude_scale
    };
    scale(Version::V3) / scale(Version::V2)
}

/// Every setting a sweep may name.
pub const SETTINGS: &[Setting] = &[
    Setting {
        name: "model.double_support",
        min: 0.0,
        max: 1.0,
        doc: "1: walk the two-domain gaits with a finite, over-actuated double support (docs/double-support.md); 0: the instantaneous double support of the single-support gaits (default)",
        target: Target::DoubleSupport(|c, v| c.finite = v >= 0.5),
    },
    Setting {
        name: "double_support.speed_gain",
        min: 0.0,
        max: 100.0,
        doc: "hip-velocity gain k_v of the double support's speed output, 1/s (default 10): a speed error decays as exp(-k_v t); with model.double_support = 1",
        target: Target::DoubleSupport(|c, v| c.speed_gain = Some(v)),
    },
    Setting {
        name: "double_support.fraction",
        min: 0.05,
        max: 0.15,
        doc: "each double support's fraction of the stride in the two-domain design (default 0.12, the adults' 0.11-0.13): a new design per subject; with model.double_support = 1",
        target: Target::DoubleSupport(|c, v| c.fraction = Some(v)),
    },
    Setting {
        name: "double_support.min_leading_force",
        min: 0.0,
        max: 0.9,
        doc: "the leading foot's smallest normal force through double support in the two-domain design, body weights (default 0.5, docs/double-support.md): a new design per subject; with model.double_support = 1",
        target: Target::DoubleSupport(|c, v| c.min_leading_force = Some(v)),
    },
    Setting {
        name: "double_support.min_touchdown_descent",
        min: 0.0,
        max: 2.0,
        doc: "the swing foot's smallest descent into touchdown in the two-domain design, metres per unit of single support's phase (default 0.6): a new design per subject; with model.double_support = 1",
        target: Target::DoubleSupport(|c, v| c.min_touchdown_descent = Some(v)),
    },
    Setting {
        name: "double_support.min_valley",
        min: 0.0,
        max: 1.0,
        doc: "the stance foot's smallest normal force in mid-stance (the valley between the two humps) in the two-domain design, body weights (default 0.63; adults 0.72-0.79): a new design per subject; with model.double_support = 1",
        target: Target::DoubleSupport(|c, v| c.min_valley = Some(v)),
    },
    Setting {
        name: "double_support.recalibrate",
        min: 0.0,
        max: 1.0,
        doc: "1: the magnitudes recalibrated on the two-domain gaits by the kinematic procedure (on their single support, docs/variability.md); 0: the shipped ones, calibrated on the single-support gaits (default); with model.double_support = 1",
        target: Target::DoubleSupport(|c, v| c.recalibrate = v >= 0.5),
    },
    Setting {
        name: "design.max_restricted_eigenvalue",
        min: 0.3,
        max: 0.99,
        doc: "largest admissible eigenvalue of the restricted Poincaré map (default 0.9): how fast a speed disturbance decays per step",
        target: Target::Design(|d, v| d.max_eigenvalue = v),
    },
    Setting {
        name: "design.late_touchdown_shift",
        min: 0.0,
        max: 0.1,
        doc: "phase shift of the late-touchdown robustness constraint (default 0.02; 0 switches it off)",
        target: Target::Design(|d, v| d.late_touchdown_shift = v),
    },
    Setting {
        name: "design.late_touchdown_min_normal",
        min: 0.0,
        max: 1.5,
        doc: "minimum normal force after that late touchdown, body weights (default 0.8)",
        target: Target::Design(|d, v| d.late_touchdown_min_normal = v),
    },
    Setting {
        name: "design.min_normal_fraction",
        min: 0.0,
        max: 0.9,
        doc: "minimum normal ground force along the periodic step, body weights (default 0.1)",
        target: Target::Design(|d, v| d.min_normal_fraction = v),
    },
    Setting {
        name: "design.fit_scale_deg",
        min: 0.5,
        max: 30.0,
        doc: "joint-angle error that counts as one unit of fit residual, degrees (default 5): smaller fits the reference curves harder",
        target: Target::Design(|d, v| d.fit_scale = v.to_radians()),
    },
    Setting {
        name: "design.ankle_fit_weight",
        min: 0.0,
        max: 1.0,
        doc: "weight of the ankle outputs' fit (default 0.2)",
        target: Target::Design(|d, v| d.ankle_fit_weight = v),
    },
    Setting {
        name: "design.torque_scale",
        min: 5.0,
        max: 1000.0,
        doc: "torque that counts as one unit of the torque² term, N·m (default 40)",
        target: Target::Design(|d, v| d.torque_scale = v),
    },
    Setting {
        name: "design.adult_reference",
        min: 0.0,
        max: 2.0,
        doc: "reference curves the gaits are fitted to, rounded to the nearest of: 0 the children's classes of Schwartz et al. 2008, 1 Winter's normal-cadence adult means, 2 Dorschky et al.'s adult P01 (default)",
        target: Target::Design(|d, v| {
            use biped_control::human::design_settings::ReferenceCurves;
            d.reference = match v.round() as u8 {
                0 => ReferenceCurves::Schwartz,
                1 => ReferenceCurves::Winter,
                _ => ReferenceCurves::DorschkyP01,
            }
        }),
    },
    Setting {
        name: "design.max_normal_fraction",
        min: 1.0,
        max: 10.0,
        doc: "bound on the normal ground force along the periodic step, body weights (default: none; adults peak near 1.1-1.3)",
        target: Target::Design(|d, v| d.max_normal_fraction = Some(v)),
    },
    Setting {
        name: "design.max_energy_margin",
        min: 0.02,
        max: 1.0,
        doc: "bound on the periodic step's energy margin on its zero dynamics, the fraction of its starting kinetic energy left over the barrier (default: none; the adult gaits keep 0.57-0.69)",
        target: Target::Design(|d, v| d.max_energy_margin = Some(v)),
    },
    Setting {
        name: "design.min_push_off_work",
        min: 0.0,
        max: 2.0,
        doc: "smallest stance-ankle positive work over the last fifth of the periodic step, J per kg of body mass (default: none): the paper's stated push-off mechanism",
        target: Target::Design(|d, v| d.min_push_off_work = Some(v)),
    },
    Setting {
        name: "variability.magnitude_scale",
        min: 0.0,
        max: 4.0,
        doc: "common multiplier of every joint's magnitude scale, all versions (default 1)",
        target: Target::Variability(|_, m, v| scale_joints(m, &ALL, v)),
    },
    Setting {
        name: "variability.hip_scale",
        min: 0.0,
        max: 4.0,
        doc: "multiplier of the hip's magnitude scale, all versions (default 1)",
        target: Target::Variability(|_, m, v| scale_joints(m, &[0], v)),
    },
    Setting {
        name: "variability.knee_scale",
        min: 0.0,
        max: 4.0,
        doc: "multiplier of both knees' magnitude scales, all versions (default 1)",
        target: Target::Variability(|_, m, v| scale_joints(m, &[1, 2], v)),
    },
    Setting {
        name: "variability.ankle_scale",
        min: 0.0,
        max: 4.0,
        doc: "multiplier of both ankles' magnitude scales, all versions (default 1)",
        target: Target::Variability(|_, m, v| scale_joints(m, &[3, 4], v)),
    },
    Setting {
        name: "variability.frequency_scale",
        min: 0.25,
        max: 4.0,
        doc: "multiplier of the four frequency distributions (means and SDs), all versions (default 1)",
        target: Target::Variability(|_, m, v| {
            for f in &mut m.frequencies {
                f.mean *= v;
                f.sd *= v;
            }
        }),
    },
    Setting {
        name: "variability.lambda_p",
        min: 0.0,
        max: 1.0,
        doc: "λ_P of every joint of versions 2 and 3 except version 3's stance ankle (default 0.5)",
        target: Target::Variability(|version, m, v| match version {
            Version::V2 => set_lambda_p(m, &ALL, v),
            Version::V3 => set_lambda_p(m, &[0, 1, 2, 4], v),
            _ => {}
        }),
    },
    Setting {
        name: "variability.lambda_v",
        min: 0.0,
        max: 1.0,
        doc: "λ_V of every joint of versions 2 and 3 except version 3's stance ankle (default 0.9)",
        target: Target::Variability(|version, m, v| match version {
            Version::V2 => set_lambda_v(m, &ALL, v),
            Version::V3 => set_lambda_v(m, &[0, 1, 2, 4], v),
            _ => {}
        }),
    },
    Setting {
        name: "variability.v3_stance_ankle_scale",
        min: 0.0,
        max: 1.0,
        doc: "version 3's stance-ankle magnitude scale relative to version 2's (default 1/12, the paper's 12× reduction)",
        target: Target::Variability(|version, m, v| {
            if version == Version::V3 {
                // Relative to the bundled ratio, so the other axes' multipliers still compose.
                m.joints_mut()[STANCE_ANKLE].magnitude_scale *= v / bundled_v3_ankle_ratio();
            }
        }),
    },
    Setting {
        name: "variability.s_c",
        min: 0.1,
        max: 0.9,
        doc: "phase where the correction polynomial joins the mean motion, versions 2 and 3 (default 0.5)",
        target: Target::Variability(|_, m, v| m.s_c = v),
    },
    Setting {
        name: "variability.clock",
        min: 0.0,
        max: 1.0,
        doc: "what the Fourier variability terms run on, rounded: 0 the phase rescaled to seconds (default), 1 the time since the step began (single-support walks only)",
        target: Target::Variability(|_, m, v| {
            m.clock = if v >= 0.5 {
                biped_variability::model::Clock::Time
            } else {
                biped_variability::model::Clock::Phase
            }
        }),
    },
    Setting {
        name: "walk.contact_checks",
        min: 0.0,
        max: 1.0,
        doc: "whether stance-foot lift-off, slipping and invalid impacts are falls, rounded: 1 yes (default), 0 no (the paper does not say that it checked contact forces)",
        target: Target::Walk(|w, v| w.contact_checks = v >= 0.5),
    },
    Setting {
        name: "walk.step_duration_multiple",
        min: 1.2,
        max: 20.0,
        doc: "a step longer than this multiple of the periodic step period T* is a (forward) fall (default 5)",
        target: Target::Walk(|w, v| w.step_duration_multiple = v),
    },
];

/// The setting called `name`.
pub fn find(name: &str) -> Option<&'static Setting> {
    SETTINGS.iter().find(|s| s.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each two-domain design axis reaches the design's settings (and only a design axis asks
    /// for a new design).
    #[test]
    fn the_double_support_design_axes_reach_the_design() {
        use biped_control::human::design::two_domain::DoubleSupportSettings;
        let bundled = DoubleSupportSettings::default();
        let cases: [(&str, f64, fn(&DoubleSupportSettings) -> f64); 4] = [
            ("double_support.fraction", 0.1, |d| d.fraction),
            ("double_support.min_leading_force", 0.3, |d| {
                d.min_leading_force
            }),
            ("double_support.min_touchdown_descent", 0.2, |d| {
                d.min_touchdown_descent
            }),
            ("double_support.min_valley", 0.7, |d| d.min_valley),
        ];
        for (name, value, read) in cases {
            let Target::DoubleSupport(apply) = find(name).unwrap().target else {
                panic!("{name} acts on the double support");
            };
            let mut choice = DoubleSupportChoice::default();
            assert!(choice.design().is_none());
            apply(&mut choice, value);
            let d = choice.design().expect("a design axis asks for a design");
            assert_eq!(read(&d), value, "{name}");
            assert_ne!(
                read(&bundled),
                value,
                "{name}: the test value is not the default"
            );
        }
        let Target::DoubleSupport(gain) = find("double_support.speed_gain").unwrap().target else {
            panic!("the speed gain acts on the double support");
        };
        let mut choice = DoubleSupportChoice::default();
        gain(&mut choice, 5.0);
        assert!(choice.design().is_none(), "the gain is not a design axis");
    }

    #[test]
    fn names_are_unique_and_ranges_sane() {
        for (i, a) in SETTINGS.iter().enumerate() {
            assert!(a.min < a.max, "{}", a.name);
            assert!(
                a.name.starts_with("design.") == a.is_design()
                    && a.name.starts_with("walk.") == a.is_walk(),
                "{}: the prefix says where it acts",
                a.name
            );
            for b in &SETTINGS[i + 1..] {
                assert_ne!(a.name, b.name);
            }
        }
    }

    #[test]
    fn neutral_values_leave_the_bundled_models_unchanged() {
        for version in Version::VARIABILITY {
            let bundled = VariabilityModel::bundled(version).unwrap();
            for (name, neutral) in [
                ("variability.magnitude_scale", 1.0),
                ("variability.hip_scale", 1.0),
                ("variability.frequency_scale", 1.0),
                (
                    "variability.v3_stance_ankle_scale",
                    bundled_v3_ankle_ratio(),
                ),
                ("variability.s_c", bundled.s_c),
            ] {
                let mut m = bundled.clone();
                let Target::Variability(apply) = find(name).unwrap().target else {
                    panic!("{name} acts on the variability");
                };
                apply(version, &mut m, neutral);
                let (a, b) = (m.joints(), bundled.joints());
                for j in 0..5 {
                    assert!(
                        (a[j].magnitude_scale - b[j].magnitude_scale).abs()
                            <= 1e-12 * b[j].magnitude_scale.abs(),
                        "{name} v{version} joint {j}"
                    );
                }
                assert_eq!(m.frequencies, bundled.frequencies, "{name}");
            }
        }
        for (name, neutral) in [
            (
                "design.max_restricted_eigenvalue",
                DesignSettings::default().max_eigenvalue,
            ),
            ("design.adult_reference", 2.0),
        ] {
            let mut d = DesignSettings::default();
            let Target::Design(apply) = find(name).unwrap().target else {
                panic!("{name} acts on the design")
            };
            apply(&mut d, neutral);
            assert_eq!(d, DesignSettings::default(), "{name}");
        }
    }
}
