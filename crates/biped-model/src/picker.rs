//! Choosing a model at run time: the models are distinct types (their sizes are type
//! parameters), so a program that takes the model's name as input picks the concrete type once
//! and runs generic code on it.
//!
//! ```
//! use biped_model::{AnyModel, Model, ModelName, ModelTask};
//!
//! struct Dof;
//! impl ModelTask for Dof {
//!     type Output = usize;
//!     fn run<M: Model<N, NE>, const N: usize, const NE: usize>(self, _model: &M) -> usize {
//!         N
//!     }
//! }
//! let name: ModelName = "threelink".parse().unwrap();
//! assert_eq!(AnyModel::default_of(name, None).run(Dof), 3);
//! ```

use crate::{Compass, Human6, Model, RoundFoot, Subject, ThreeLink};

/// The four models by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelName {
    /// Six-link human model with rolling feet ([`Human6`]).
    Human6,
    /// Passive compass gait ([`Compass`]).
    Compass,
    /// Passive round-foot walker ([`RoundFoot`]).
    Roundfoot,
    /// Three-link walker with torso ([`ThreeLink`]).
    Threelink,
}

impl ModelName {
    /// Every model, in this order.
    pub const ALL: [ModelName; 4] = [
        ModelName::Human6,
        ModelName::Compass,
        ModelName::Roundfoot,
        ModelName::Threelink,
    ];

    /// The name used on command lines and in files ([`Model::NAME`]).
    pub fn as_str(self) -> &'static str {
        match self {
            ModelName::Human6 => Human6::NAME,
            ModelName::Compass => Compass::NAME,
            ModelName::Roundfoot => RoundFoot::NAME,
            ModelName::Threelink => ThreeLink::NAME,
        }
    }
}

impl std::fmt::Display for ModelName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A model name that is not one of [`ModelName::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown model `{0}`: allowed human6, compass, roundfoot, threelink")]
pub struct UnknownModel(pub String);

impl std::str::FromStr for ModelName {
    type Err = UnknownModel;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ModelName::ALL
            .into_iter()
            .find(|m| m.as_str() == s)
            .ok_or_else(|| UnknownModel(s.to_string()))
    }
}

/// Generic work on a model, whatever its type ([`AnyModel::run`]).
pub trait ModelTask {
    /// What the task produces.
    type Output;
    /// Run on `model`.
    fn run<M: Model<N, NE>, const N: usize, const NE: usize>(self, model: &M) -> Self::Output;
}

/// One of the four models, chosen at run time.
// Built once per run and used in place: boxing the large human model would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum AnyModel {
    /// [`Human6`].
    Human6(Human6),
    /// [`Compass`].
    Compass(Compass),
    /// [`RoundFoot`].
    RoundFoot(RoundFoot),
    /// [`ThreeLink`].
    ThreeLink(ThreeLink),
}

impl AnyModel {
    /// Model `name` with its default parameters; `subject` chooses the human model's subject
    /// (the average one by default) and is ignored by the others.
    pub fn default_of(name: ModelName, subject: Option<Subject>) -> AnyModel {
        match name {
            ModelName::Human6 => {
                AnyModel::Human6(Human6::for_subject(subject.unwrap_or(Subject::Average)))
            }
            ModelName::Compass => AnyModel::Compass(Compass::default()),
            ModelName::Roundfoot => AnyModel::RoundFoot(RoundFoot::default()),
            ModelName::Threelink => AnyModel::ThreeLink(ThreeLink::default()),
        }
    }

    /// Its name.
    pub fn name(&self) -> ModelName {
        match self {
            AnyModel::Human6(_) => ModelName::Human6,
            AnyModel::Compass(_) => ModelName::Compass,
            AnyModel::RoundFoot(_) => ModelName::Roundfoot,
            AnyModel::ThreeLink(_) => ModelName::Threelink,
        }
    }

    /// Run `task` on the concrete model.
    pub fn run<T: ModelTask>(&self, task: T) -> T::Output {
        match self {
            AnyModel::Human6(m) => task.run(m),
            AnyModel::Compass(m) => task.run(m),
            AnyModel::RoundFoot(m) => task.run(m),
            AnyModel::ThreeLink(m) => task.run(m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for name in ModelName::ALL {
            assert_eq!(name.as_str().parse::<ModelName>(), Ok(name));
            assert_eq!(AnyModel::default_of(name, None).name(), name);
        }
        let e = "biped".parse::<ModelName>().unwrap_err();
        assert!(e.to_string().contains("`biped`") && e.to_string().contains("human6"));
    }

    #[test]
    fn the_subject_chooses_the_human_model() {
        let fast = AnyModel::default_of(ModelName::Human6, Some(Subject::Fast));
        assert_eq!(fast, AnyModel::Human6(Human6::for_subject(Subject::Fast)));
        assert_eq!(
            AnyModel::default_of(ModelName::Human6, None),
            AnyModel::Human6(Human6::default())
        );
    }
}
