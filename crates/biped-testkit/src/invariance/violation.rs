//! What a failed invariance property reports: the measured error against its tolerance, the
//! case, and command lines of the `biped` program that reproduce the state it failed at.

use biped_model::{Compass, Human6, HumanModel, Model, RoundFoot, ThreeLink};
use nalgebra::SVector;
use std::fmt;

/// A model the `biped` program can build from a parameter file (`--model NAME --params FILE`).
pub trait CliModel {
    /// The program's `--model` name.
    fn cli_name(&self) -> &'static str;
    /// The model's parameter struct as the JSON `--params` reads (every field).
    fn params_json(&self) -> String;
}

macro_rules! cli_model {
    ($(($t:ty, $n:literal, $ne:literal)),*) => {$(
        impl CliModel for $t {
            fn cli_name(&self) -> &'static str {
                <$t as Model<$n, $ne>>::NAME
            }
            fn params_json(&self) -> String {
                // A parameter struct of plain numbers always serialises.
                serde_json::to_string(self.params()).unwrap_or_default()
            }
        }
    )*};
}
cli_model!(
    (Human6, 6, 8),
    (Compass, 2, 4),
    (RoundFoot, 2, 4),
    (ThreeLink, 3, 5)
);

/// The human model is the program's `human6` on the round foot; the heel-to-toe foot has no
/// parameter file yet, so its reproduction names the round foot's and says so in the JSON.
impl CliModel for HumanModel {
    fn cli_name(&self) -> &'static str {
        <Human6 as Model<6, 8>>::NAME
    }
    fn params_json(&self) -> String {
        match self {
            HumanModel::Round(m) => m.params_json(),
            HumanModel::HeelToe(_) => "\"the heel-to-toe foot has no --params file\"".into(),
        }
    }
}

/// The numbers of `v`, comma-separated, each in the shortest form that reads back to the same
/// `f64` (so a pasted command is the case to the bit).
pub fn csv<const N: usize>(v: &SVector<f64, N>) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// `biped <command> --model … --params <(echo '…') --q … --dq … --json`: one bash line (the
/// parameters through process substitution, so nothing has to be saved first).
fn command<M: CliModel, const N: usize>(
    name: &str,
    model: &M,
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
    extra: &str,
) -> String {
    format!(
        "biped {name} --model {} --params <(echo '{}') --q {} --dq {}{extra} --json",
        model.cli_name(),
        model.params_json(),
        csv(q),
        csv(dq),
    )
}

/// The `biped impact` line for the pre-impact state (q⁻, q̇⁻): it prints q⁺, q̇⁺.
pub fn impact_command<M: CliModel, const N: usize>(
    model: &M,
    q_minus: &SVector<f64, N>,
    dq_minus: &SVector<f64, N>,
) -> String {
    command("impact", model, q_minus, dq_minus, "")
}

/// The `biped eom` line for the state (q, q̇): D, C, G and the passive q̈ there.
pub fn eom_command<M: CliModel, const N: usize>(
    model: &M,
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
) -> String {
    command("eom", model, q, dq, "")
}

/// The `biped eom --double-support` line for the state (q, q̇) with both feet down.
pub fn eom_double_support_command<M: CliModel, const N: usize>(
    model: &M,
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
) -> String {
    command("eom", model, q, dq, " --double-support")
}

/// A hybrid-invariance property that does not hold for a case.
#[derive(Clone, Debug, PartialEq)]
pub enum InvarianceViolation {
    /// A measured error exceeds its tolerance.
    Exceeded {
        /// The property.
        property: &'static str,
        /// What was measured (which output, rate or state).
        quantity: String,
        /// The measured error.
        error: f64,
        /// Its tolerance.
        tolerance: f64,
        /// The case, in words and numbers (the coefficients, the draw).
        case: String,
        /// `biped` command lines that reproduce the states the error was measured at.
        reproduce: Vec<String>,
    },
    /// The case could not be evaluated where the property says it must be (a configuration
    /// that does not solve, a singular impact, a step that fails).
    Unevaluable {
        /// The property.
        property: &'static str,
        /// Why.
        reason: String,
        /// The case.
        case: String,
        /// `biped` command lines for the states reached.
        reproduce: Vec<String>,
    },
}

impl fmt::Display for InvarianceViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (case, reproduce) = match self {
            InvarianceViolation::Exceeded {
                property,
                quantity,
                error,
                tolerance,
                case,
                reproduce,
            } => {
                write!(
                    f,
                    "{property}: {quantity} = {error:e} exceeds the tolerance {tolerance:e}"
                )?;
                (case, reproduce)
            }
            InvarianceViolation::Unevaluable {
                property,
                reason,
                case,
                reproduce,
            } => {
                write!(f, "{property}: the case cannot be evaluated: {reason}")?;
                (case, reproduce)
            }
        };
        write!(f, "\n  case: {case}")?;
        for line in reproduce {
            write!(f, "\n  reproduce: {line}")?;
        }
        Ok(())
    }
}

impl std::error::Error for InvarianceViolation {}

/// What a property measured when it held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Checked {
    /// It held: the largest error measured and its tolerance.
    Held {
        /// Largest error.
        error: f64,
        /// Tolerance.
        tolerance: f64,
    },
    /// The property does not apply to the case (no restricted fixed point exists, say).
    NotApplicable(&'static str),
}

impl Checked {
    /// The error measured, if the property applied.
    pub fn error(self) -> Option<f64> {
        match self {
            Checked::Held { error, .. } => Some(error),
            Checked::NotApplicable(_) => None,
        }
    }
}

/// `Ok(Held)` when `error ≤ tolerance` (NaN fails), else the violation built by `violation`.
pub(crate) fn within(
    error: f64,
    tolerance: f64,
    violation: impl FnOnce(f64, f64) -> InvarianceViolation,
) -> Result<Checked, InvarianceViolation> {
    if error <= tolerance {
        Ok(Checked::Held { error, tolerance })
    } else {
        Err(violation(error, tolerance))
    }
}
