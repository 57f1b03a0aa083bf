//! The reference set: four sagittal curves of five speed classes, the bundled children's
//! set and the adult sets, and the step targets built from them.

use super::convention::{
    HipMeasure, JointAngles, LegRole, StepTargets, TargetOptions, biomechanics_to_model_with,
    cycle_pct,
};
use super::curve::{Curve, DORSCHKY_P01_CSV, MeanSdTable, WINTER_CSV};
use super::names::{Joint, ReferenceError, SpeedClass};
use super::{BUNDLED_CSV, CSV_HEADER, PCT_STEP, SAMPLES};

use std::path::Path;
use std::sync::OnceLock;

/// The four sagittal curves of the five speed classes.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceSet {
    curves: [[Curve; 4]; 5],
}

impl ReferenceSet {
    /// Read and parse a CSV file with the columns of [`CSV_HEADER`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ReferenceError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ReferenceError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::parse(&text)
    }

    /// The set shipped with the crate ([`BUNDLED_CSV`]), parsed once.
    ///
    /// # Panics
    /// Only if the embedded file is malformed, which the crate's tests rule out.
    pub fn bundled() -> &'static ReferenceSet {
        static SET: OnceLock<ReferenceSet> = OnceLock::new();
        SET.get_or_init(|| {
            Self::parse(BUNDLED_CSV).unwrap_or_else(|e| panic!("bundled reference data: {e}"))
        })
    }

    /// The design reference with adult curves (docs/calibration.md): hip, knee and ankle of
    /// every speed class replaced by Winter's (1991) normal-cadence adult means and
    /// between-subject SDs (`fixtures/winter-normal-gait/`, 0–98 % in 2 % steps; 100 % closes the
    /// cycle on 0 %), the pelvis kept from the bundled set (Winter gives none). Winter's data are
    /// of one speed (1.325 m/s): every subject is designed to the same curves, only its speed and
    /// stride targets differ.
    ///
    /// # Panics
    /// Only if the embedded file is malformed, which the crate's tests rule out.
    pub fn winter() -> &'static ReferenceSet {
        static SET: OnceLock<ReferenceSet> = OnceLock::new();
        SET.get_or_init(|| Self::with_adult_curves(&MeanSdTable::parse(WINTER_CSV), 1, "Winter"))
    }

    /// The design reference with the curves of one adult, Dorschky et al.'s (2019) participant
    /// P01 at 1.29 m/s (`fixtures/dorschky2019-p01-walking/`, 0–99 % in 1 % steps, of which the
    /// even ones are used; 100 % closes the cycle on 0 %): as [`ReferenceSet::winter`], with one
    /// person's mean instead of an ensemble's. Its SDs are stride-to-stride, not between-subject.
    ///
    /// # Panics
    /// Only if the embedded file is malformed, which the crate's tests rule out.
    pub fn dorschky_p01() -> &'static ReferenceSet {
        static SET: OnceLock<ReferenceSet> = OnceLock::new();
        SET.get_or_init(|| {
            Self::with_adult_curves(&MeanSdTable::parse(DORSCHKY_P01_CSV), 2, "Dorschky P01")
        })
    }

    /// The bundled set with hip, knee and ankle of every class replaced by an adult table's
    /// means and SDs, taking every `stride`-th row of a table that covers 0 % to just below
    /// 100 % in steps of 2/`stride` %.
    fn with_adult_curves(table: &MeanSdTable, stride: usize, name: &str) -> ReferenceSet {
        assert_eq!(
            table.len(),
            (SAMPLES - 1) * stride,
            "{name}: 0 % to below 100 % in steps of {} %",
            2.0 / stride as f64
        );
        let pct = table.column("gait_cycle_pct");
        for i in 0..SAMPLES - 1 {
            assert_eq!(pct[i * stride], Curve::pct(i), "{name}: sample {i}");
        }
        let column = |key: &str| {
            let all = table.column(key);
            let mut out = [0.0; SAMPLES];
            for i in 0..SAMPLES - 1 {
                out[i] = all[i * stride];
            }
            out[SAMPLES - 1] = out[0];
            out
        };
        let mut set = ReferenceSet::bundled().clone();
        for (joint, var) in [
            (Joint::Hip, "hip_flexion_deg"),
            (Joint::Knee, "knee_flexion_deg"),
            (Joint::Ankle, "ankle_dorsiflexion_deg"),
        ] {
            let curve =
                Curve::from_samples(column(&format!("{var}_mean")), column(&format!("{var}_sd")));
            for class in 0..5 {
                set.curves[class][joint.index()] = curve.clone();
            }
        }
        set
    }

    /// Parse CSV text: header [`CSV_HEADER`], then one line per sample
    /// (`speed_class,variable,gait_cycle_pct,mean_deg,sd_deg`) in any order. Blank lines are
    /// skipped; every class × variable needs all 51 samples, each exactly once.
    pub fn parse(text: &str) -> Result<Self, ReferenceError> {
        const NAN: [f64; SAMPLES] = [f64::NAN; SAMPLES];
        let mut mean = [[NAN; 4]; 5];
        let mut sd = [[NAN; 4]; 5];
        let mut seen = [[[0usize; SAMPLES]; 4]; 5];
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
        match lines.next() {
            Some((_, h)) if h.trim_start_matches('\u{feff}') == CSV_HEADER => {}
            Some((line, h)) => {
                return Err(ReferenceError::BadHeader {
                    line,
                    found: h.to_owned(),
                });
            }
            None => {
                return Err(ReferenceError::BadHeader {
                    line: 1,
                    found: String::new(),
                });
            }
        }
        for (line, l) in lines {
            if l.is_empty() {
                continue;
            }
            let fields: Vec<&str> = l.split(',').map(str::trim).collect();
            if fields.len() != 5 {
                return Err(ReferenceError::FieldCount {
                    line,
                    found: fields.len(),
                });
            }
            let class: SpeedClass =
                fields[0]
                    .parse()
                    .map_err(|_| ReferenceError::UnknownClass {
                        line,
                        name: fields[0].to_owned(),
                    })?;
            let joint = Joint::ALL
                .into_iter()
                .find(|j| j.variable() == fields[1])
                .ok_or_else(|| ReferenceError::UnknownVariable {
                    line,
                    name: fields[1].to_owned(),
                })?;
            let number = |k: usize, field: &'static str| -> Result<f64, ReferenceError> {
                fields[k]
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| ReferenceError::MalformedNumber {
                        line,
                        field,
                        text: fields[k].to_owned(),
                    })
            };
            let pct = number(2, "gait_cycle_pct")?;
            let m = number(3, "mean_deg")?;
            let s = number(4, "sd_deg")?;
            let idx = pct / PCT_STEP;
            if !(0.0..=(SAMPLES - 1) as f64).contains(&idx) || idx.fract() != 0.0 {
                return Err(ReferenceError::BadPercent { line, pct });
            }
            if s < 0.0 {
                return Err(ReferenceError::NegativeSd { line, sd: s });
            }
            let (c, j, i) = (class.index(), joint.index(), idx as usize);
            if seen[c][j][i] != 0 {
                return Err(ReferenceError::Duplicate {
                    line,
                    first: seen[c][j][i],
                    class,
                    joint,
                    pct,
                });
            }
            seen[c][j][i] = line;
            mean[c][j][i] = m;
            sd[c][j][i] = s;
        }
        for class in SpeedClass::ALL {
            for joint in Joint::ALL {
                let s = &seen[class.index()][joint.index()];
                let missing = s.iter().filter(|&&l| l == 0).count();
                if let Some(first) = s.iter().position(|&l| l == 0) {
                    return Err(ReferenceError::MissingCurve {
                        class,
                        joint,
                        missing,
                        first_missing_pct: Curve::pct(first),
                    });
                }
            }
        }
        let curves = std::array::from_fn(|c| {
            std::array::from_fn(|j| Curve::from_samples(mean[c][j], sd[c][j]))
        });
        Ok(Self { curves })
    }

    /// The curve of `joint` for `class`.
    pub fn curve(&self, class: SpeedClass, joint: Joint) -> &Curve {
        &self.curves[class.index()][joint.index()]
    }

    /// Mean targets at step phase `p` of the step that starts with the impact of the leg whose
    /// cycle begins at 0 %, in radians and model signs (docs/control.md, default
    /// [`TargetOptions`]): the stance leg at 50 p %, the swing leg (the other leg, assumed
    /// symmetric) at 50 + 50 p % of the same curves. `p` is not clamped; percentages wrap, so
    /// the targets at p = 1 are those at p = 0 with the legs exchanged, as the relabelling at
    /// impact requires.
    pub fn step_targets(&self, class: SpeedClass, p: f64) -> StepTargets {
        self.step_targets_with(class, p, &TargetOptions::default())
    }

    /// [`ReferenceSet::step_targets`] with explicit options.
    pub fn step_targets_with(
        &self,
        class: SpeedClass,
        p: f64,
        options: &TargetOptions,
    ) -> StepTargets {
        let leg = |role: LegRole| {
            let pct = cycle_pct(role, p);
            let mut hip = self.curve(class, Joint::Hip).mean_at(pct);
            if options.hip == HipMeasure::ThighFromVertical {
                hip -= self.curve(class, Joint::Pelvis).mean_at(pct);
            }
            JointAngles {
                hip_deg: hip,
                knee_deg: self.curve(class, Joint::Knee).mean_at(pct),
                ankle_deg: self.curve(class, Joint::Ankle).mean_at(pct),
            }
        };
        let q =
            biomechanics_to_model_with(&leg(LegRole::Stance), &leg(LegRole::Swing), &options.ankle);
        StepTargets {
            stance_hip: q[0],
            swing_hip: q[0] + q[1],
            stance_knee: q[2],
            swing_knee: q[3],
            stance_ankle: q[4],
            swing_ankle: q[5],
        }
    }

    /// Between-subject SDs of the targets of [`ReferenceSet::step_targets`], in radians (all
    /// non-negative; e.g. weights 1/SD² for a fit). The SD of q2 = swing hip − stance hip is not
    /// available (it needs the covariance of the two legs), so `to_q` is meaningless for these.
    /// The hip SDs are those of the hip curve alone (the pelvis SD of
    /// [`HipMeasure::ThighFromVertical`] is not combined in).
    pub fn step_target_sds(&self, class: SpeedClass, p: f64) -> StepTargets {
        let sd = |joint: Joint, role: LegRole| {
            self.curve(class, joint)
                .at(cycle_pct(role, p))
                .1
                .to_radians()
        };
        StepTargets {
            stance_hip: sd(Joint::Hip, LegRole::Stance),
            swing_hip: sd(Joint::Hip, LegRole::Swing),
            stance_knee: sd(Joint::Knee, LegRole::Stance),
            swing_knee: sd(Joint::Knee, LegRole::Swing),
            stance_ankle: sd(Joint::Ankle, LegRole::Stance),
            swing_ankle: sd(Joint::Ankle, LegRole::Swing),
        }
    }
}
