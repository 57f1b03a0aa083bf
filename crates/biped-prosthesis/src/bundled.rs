//! Every bundled controller by name or parameter file (`fixtures/prosthesis/`), checked.

use crate::controller::DeviceController;
use crate::controllers::{OracleController, PassiveController, ZeroController};
use crate::error::LoadError;
use crate::fsm::{FsmState, OslFsm};
use crate::impedance::Impedance;
use crate::observation::{Observation, Torque};
use crate::phase::{PhaseState, ThighPhase};
use serde::Deserialize;
use std::path::Path;

/// Any bundled controller, chosen by name or parameter file.
#[derive(Clone, Debug, PartialEq)]
pub enum Bundled {
    /// [`OracleController`].
    Oracle(OracleController),
    /// [`ZeroController`].
    Zero(ZeroController),
    /// [`PassiveController`].
    Passive(PassiveController),
    /// [`OslFsm`].
    OslFsm(Box<OslFsm>),
    /// [`ThighPhase`].
    ThighPhase(Box<ThighPhase>),
}

/// A bundled controller's state: none, or the state machine's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BundledState {
    /// A stateless controller's.
    Stateless,
    /// [`OslFsm`]'s.
    Fsm(FsmState),
    /// [`ThighPhase`]'s.
    Phase(PhaseState),
}

/// The names `--prosthesis` takes besides a file.
pub const BUNDLED_NAMES: [&str; 6] = [
    "oracle",
    "zero",
    "passive",
    "osl-fsm",
    "osl-fsm-tuned",
    "thigh-phase",
];

/// A controller file: its kind, then the kind's parameters.
#[derive(Deserialize)]
#[serde(tag = "controller", deny_unknown_fields)]
enum ControllerFile {
    #[serde(rename = "oracle")]
    Oracle {},
    #[serde(rename = "zero")]
    Zero {},
    #[serde(rename = "passive")]
    Passive { knee: Impedance, ankle: Impedance },
    #[serde(rename = "osl-fsm")]
    OslFsm(Box<OslFsm>),
    #[serde(rename = "thigh-phase")]
    ThighPhase(Box<ThighPhase>),
}

const PASSIVE_TOML: &str = include_str!("../data/prosthesis/passive.toml");
const OSL_FSM_TOML: &str = include_str!("../data/prosthesis/osl-fsm.toml");
const OSL_FSM_TUNED_TOML: &str = include_str!("../data/prosthesis/osl-fsm-tuned.toml");
const THIGH_PHASE_TOML: &str = include_str!("../data/prosthesis/thigh-phase.toml");

impl Bundled {
    /// The bundled controller `name`, or the controller file at `name`.
    pub fn load(name: &str) -> Result<Bundled, LoadError> {
        match name {
            "oracle" => return Ok(Bundled::Oracle(OracleController)),
            "zero" => return Ok(Bundled::Zero(ZeroController)),
            "passive" => return Self::parse(PASSIVE_TOML, "fixtures/prosthesis/passive.toml"),
            "osl-fsm" => return Self::parse(OSL_FSM_TOML, "fixtures/prosthesis/osl-fsm.toml"),
            "osl-fsm-tuned" => {
                return Self::parse(OSL_FSM_TUNED_TOML, "fixtures/prosthesis/osl-fsm-tuned.toml");
            }
            "thigh-phase" => {
                return Self::parse(THIGH_PHASE_TOML, "fixtures/prosthesis/thigh-phase.toml");
            }
            _ => {}
        }
        let text = std::fs::read_to_string(Path::new(name))
            .map_err(|e| LoadError::Unknown(name.to_string(), e.to_string()))?;
        Self::parse(&text, name)
    }

    /// A controller from a file's text (`file` names it in errors).
    pub fn parse(text: &str, file: &str) -> Result<Bundled, LoadError> {
        let parsed: ControllerFile = toml::from_str(text).map_err(|e| LoadError::Parse {
            file: file.to_string(),
            message: e.message().to_string(),
        })?;
        Ok(match parsed {
            ControllerFile::Oracle {} => Bundled::Oracle(OracleController),
            ControllerFile::Zero {} => Bundled::Zero(ZeroController),
            ControllerFile::Passive { knee, ankle } => {
                knee.check("knee")?;
                ankle.check("ankle")?;
                Bundled::Passive(PassiveController { knee, ankle })
            }
            ControllerFile::OslFsm(f) => {
                f.check()?;
                Bundled::OslFsm(f)
            }
            ControllerFile::ThighPhase(c) => {
                c.check()?;
                Bundled::ThighPhase(c)
            }
        })
    }
}

impl DeviceController for Bundled {
    type State = BundledState;
    fn name(&self) -> &str {
        match self {
            Bundled::Oracle(c) => c.name(),
            Bundled::Zero(c) => c.name(),
            Bundled::Passive(c) => c.name(),
            Bundled::OslFsm(c) => c.name(),
            Bundled::ThighPhase(c) => c.name(),
        }
    }
    fn start(&self, first: &Observation) -> BundledState {
        match self {
            Bundled::OslFsm(c) => BundledState::Fsm(c.start(first)),
            Bundled::ThighPhase(c) => BundledState::Phase(c.start(first)),
            _ => BundledState::Stateless,
        }
    }
    fn update(&self, state: &mut BundledState, obs: &Observation) {
        match (self, state) {
            (Bundled::OslFsm(c), BundledState::Fsm(s)) => c.update(s, obs),
            (Bundled::ThighPhase(c), BundledState::Phase(s)) => c.update(s, obs),
            _ => {}
        }
    }
    fn torque(&self, state: &BundledState, obs: &Observation) -> Torque {
        match (self, state) {
            (Bundled::Oracle(c), _) => c.torque(&(), obs),
            (Bundled::Zero(c), _) => c.torque(&(), obs),
            (Bundled::Passive(c), _) => c.torque(&(), obs),
            (Bundled::OslFsm(c), BundledState::Fsm(s)) => c.torque(s, obs),
            (Bundled::ThighPhase(c), BundledState::Phase(s)) => c.torque(s, obs),
            // A controller without its own state: not a torque (the loop reports it).
            (Bundled::OslFsm(_) | Bundled::ThighPhase(_), _) => Torque {
                knee: f64::NAN,
                ankle: f64::NAN,
            },
        }
    }
    fn mode(&self, state: &BundledState) -> Option<&'static str> {
        match (self, state) {
            (Bundled::OslFsm(c), BundledState::Fsm(s)) => c.mode(s),
            _ => None,
        }
    }
    fn is_stateless(&self) -> bool {
        !matches!(self, Bundled::OslFsm(_) | Bundled::ThighPhase(_))
    }
    fn needs_load(&self) -> bool {
        match self {
            Bundled::Oracle(c) => c.needs_load(),
            Bundled::Zero(c) => c.needs_load(),
            Bundled::Passive(c) => c.needs_load(),
            Bundled::OslFsm(c) => c.needs_load(),
            Bundled::ThighPhase(c) => c.needs_load(),
        }
    }
    fn needs_oracle(&self) -> bool {
        matches!(self, Bundled::Oracle(_))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_names_load() {
        for n in BUNDLED_NAMES {
            assert_eq!(Bundled::load(n).unwrap().name(), n);
        }
        let Bundled::Passive(p) = Bundled::load("passive").unwrap() else {
            panic!("passive")
        };
        assert_eq!(p.knee.stiffness_nm_per_rad, 99.372);
        assert_eq!(p.ankle.equilibrium_deg, -2.0);
    }

    #[test]
    fn bad_files_are_refused_naming_the_field() {
        let unknown = "controller = \"passive\"\n[knee]\nstiffness_nm_per_rad = 1.0\ndamping_nm_s_per_rad = 0.0\nequilibrium_deg = 0.0\nspeed = 3\n[ankle]\nstiffness_nm_per_rad = 1.0\ndamping_nm_s_per_rad = 0.0\nequilibrium_deg = 0.0\n";
        let e = Bundled::parse(unknown, "f.toml").unwrap_err().to_string();
        assert!(e.contains("speed"), "{e}");
        let missing = "controller = \"passive\"\n[knee]\nstiffness_nm_per_rad = 1.0\nequilibrium_deg = 0.0\n[ankle]\nstiffness_nm_per_rad = 1.0\ndamping_nm_s_per_rad = 0.0\nequilibrium_deg = 0.0\n";
        let e = Bundled::parse(missing, "f.toml").unwrap_err().to_string();
        assert!(e.contains("damping_nm_s_per_rad"), "{e}");
        let range = "controller = \"passive\"\n[knee]\nstiffness_nm_per_rad = -1.0\ndamping_nm_s_per_rad = 0.0\nequilibrium_deg = 0.0\n[ankle]\nstiffness_nm_per_rad = 1.0\ndamping_nm_s_per_rad = 0.0\nequilibrium_deg = 0.0\n";
        let e = Bundled::parse(range, "f.toml").unwrap_err().to_string();
        assert!(
            e.contains("knee.stiffness_nm_per_rad") && e.contains("0 to 10000"),
            "{e}"
        );
        let kind = "controller = \"fsm9\"\n";
        let e = Bundled::parse(kind, "f.toml").unwrap_err().to_string();
        assert!(e.contains("fsm9"), "{e}");
        let e = Bundled::load("/nonexistent/x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("oracle, zero, passive, osl-fsm"), "{e}");
    }

    #[test]
    fn a_spring_pulls_toward_its_equilibrium_and_a_damper_resists_motion() {
        let z = Impedance {
            stiffness_nm_per_rad: 100.0,
            damping_nm_s_per_rad: 2.0,
            equilibrium_deg: 10.0,
        };
        assert!(z.torque(0.0, 0.0) > 0.0);
        assert!(z.torque(1.0, 0.0) < 0.0);
        assert!((z.torque(10f64.to_radians(), 1.0) + 2.0).abs() < 1e-12);
    }

    /// A file with a threshold out of range is refused naming it.
    #[test]
    fn out_of_range_thresholds_are_refused() {
        let text = include_str!("../data/prosthesis/osl-fsm.toml")
            .replace("late_stance_load_bw = 0.25", "late_stance_load_bw = 9.0");
        let e = Bundled::parse(&text, "f.toml").unwrap_err().to_string();
        assert!(
            e.contains("transitions.late_stance_load_bw") && e.contains("0 to 3"),
            "{e}"
        );
    }
}
