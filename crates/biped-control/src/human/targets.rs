//! The subjects' design targets (docs/model.md, reconstruction): target speed and stride
//! period of each subject and the healthy-adult stride-time CV range, from
//! `fixtures/human_reference.toml`. The design fits them and Table III reports them, so they
//! live apart from the optimiser.

use crate::human::reference::SpeedClass;
use biped_model::Subject;

/// `fixtures/human_reference.toml`: the subjects' target speed and stride period (docs/model.md,
/// reconstruction) and the healthy-adult stride-time CV range, with their sources. The one place
/// these numbers live: the design targets and Table III's human reference both read it.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HumanReference {
    /// Stride-time coefficient of variation of healthy adults, \[low, high\].
    pub stride_time_cv: (f64, f64),
    /// The subjects.
    pub subjects: Vec<HumanSubject>,
}

/// One subject of the human reference.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HumanSubject {
    /// `slow`, `average` or `fast`.
    pub name: String,
    /// Speed \[m/s\].
    pub speed: f64,
    /// Stride period \[s\].
    pub stride_period: f64,
}

impl HumanReference {
    /// The bundled `fixtures/human_reference.toml`, parsed once. It is compiled in and checked
    /// by the tests (parses, every subject once), so it cannot fail at run time.
    pub fn bundled() -> &'static HumanReference {
        static REFERENCE: std::sync::OnceLock<HumanReference> = std::sync::OnceLock::new();
        REFERENCE.get_or_init(|| {
            toml::from_str(include_str!("../../data/human_reference.toml"))
                .expect("fixtures/human_reference.toml parses (tested)")
        })
    }

    /// The reference of `subject`.
    pub fn subject(&self, subject: Subject) -> &HumanSubject {
        self.subjects
            .iter()
            .find(|s| s.name == subject.name())
            .expect("fixtures/human_reference.toml has every subject (tested)")
    }
}

/// Targets of one subject (docs/model.md, reconstruction; values in [`HumanReference`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SubjectTargets {
    /// Target walking speed \[m/s\].
    pub speed: f64,
    /// Target stride period (two steps) \[s\].
    pub stride_period: f64,
    /// Speed class of the human reference curves.
    #[serde(skip)]
    pub speed_class: SpeedClass,
}

impl SubjectTargets {
    /// The subject's targets from [`HumanReference::bundled`], with the speed class of its
    /// reference curves.
    pub fn for_subject(subject: Subject) -> Self {
        let h = HumanReference::bundled().subject(subject);
        SubjectTargets {
            speed: h.speed,
            stride_period: h.stride_period,
            speed_class: match subject {
                Subject::Slow => SpeedClass::Slow,
                Subject::Average => SpeedClass::Free,
                Subject::Fast => SpeedClass::Fast,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bundled reference parses, names every subject once, and holds docs/model.md's table.
    #[test]
    fn the_human_reference_holds_the_subjects_of_the_method() {
        let h = HumanReference::bundled();
        assert_eq!(h.subjects.len(), Subject::ALL.len());
        let method = [
            (Subject::Slow, 1.10, 1.16),
            (Subject::Average, 1.30, 1.08),
            (Subject::Fast, 1.50, 1.02),
        ];
        for (subject, speed, stride) in method {
            let r = h.subject(subject);
            assert_eq!((r.speed, r.stride_period), (speed, stride), "{subject:?}");
            let t = SubjectTargets::for_subject(subject);
            assert_eq!((t.speed, t.stride_period), (speed, stride));
        }
        assert!(0.0 < h.stride_time_cv.0 && h.stride_time_cv.0 < h.stride_time_cv.1);
    }
}
