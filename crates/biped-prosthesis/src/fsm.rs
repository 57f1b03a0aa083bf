//! The Open-Source Leg's four-state impedance machine (`osl-fsm`, docs/prosthesis.md): early
//! stance → late stance → early swing → late swing → early stance, each state an impedance
//! at both joints, the transitions on the shank's load (in body weights), the ankle and the
//! knee.

use crate::controller::DeviceController;
use crate::error::LoadError;
use crate::impedance::Impedance;
use crate::observation::{LegRole, Observation, Torque};
use serde::Deserialize;

/// The machine's states, in the order of a stride.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FsmMode {
    /// Heel strike to mid-stance.
    EarlyStance,
    /// Mid-stance to toe-off.
    LateStance,
    /// Toe-off to peak knee flexion.
    EarlySwing,
    /// Knee extension to heel strike.
    LateSwing,
}

impl FsmMode {
    /// The state's name in records.
    pub fn name(self) -> &'static str {
        match self {
            FsmMode::EarlyStance => "early_stance",
            FsmMode::LateStance => "late_stance",
            FsmMode::EarlySwing => "early_swing",
            FsmMode::LateSwing => "late_swing",
        }
    }
}

/// Both joints' impedance in one state.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct StateImpedance {
    /// The knee's.
    pub knee: Impedance,
    /// The ankle's.
    pub ankle: Impedance,
}

/// The transitions' thresholds.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Transitions {
    /// Early → late stance: load above this \[BW\] ...
    pub late_stance_load_bw: f64,
    /// ... and ankle dorsiflexion above this \[deg\].
    pub late_stance_ankle_deg: f64,
    /// Late stance → early swing: load below this \[BW\].
    pub early_swing_load_bw: f64,
    /// Early → late swing: knee flexion above this \[deg\] ...
    pub late_swing_knee_deg: f64,
    /// ... and knee flexion velocity below this \[deg/s\].
    pub late_swing_knee_velocity_deg_s: f64,
    /// Late swing → early stance: load above this \[BW\], ...
    pub early_stance_load_bw: f64,
    /// ... or knee flexion below this \[deg\].
    pub early_stance_knee_deg: f64,
}

/// The four-state impedance machine.
#[derive(Clone, Debug, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct OslFsm {
    /// Its name in records (`osl-fsm` unless the file names a variant, e.g. `osl-fsm-tuned`).
    #[serde(default = "published_name")]
    pub name: String,
    /// Least time in a state before it may be left \[s\].
    pub min_time_in_state_s: f64,
    /// Early stance.
    pub early_stance: StateImpedance,
    /// Late stance.
    pub late_stance: StateImpedance,
    /// Early swing.
    pub early_swing: StateImpedance,
    /// Late swing.
    pub late_swing: StateImpedance,
    /// The thresholds.
    pub transitions: Transitions,
}

fn published_name() -> String {
    "osl-fsm".to_string()
}

/// The machine's state: its mode and when it was entered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FsmState {
    /// The current mode.
    pub mode: FsmMode,
    /// Time it was entered \[s since the walk began\].
    pub since: f64,
}

impl OslFsm {
    /// The parameters checked against their ranges (the error names the field).
    pub(crate) fn check(&self) -> Result<(), LoadError> {
        for (name, s) in [
            ("early_stance", &self.early_stance),
            ("late_stance", &self.late_stance),
            ("early_swing", &self.early_swing),
            ("late_swing", &self.late_swing),
        ] {
            s.knee.check(&format!("{name}.knee"))?;
            s.ankle.check(&format!("{name}.ankle"))?;
        }
        let t = &self.transitions;
        let fields = [
            ("min_time_in_state_s", self.min_time_in_state_s, 0.0, 2.0),
            (
                "transitions.late_stance_load_bw",
                t.late_stance_load_bw,
                0.0,
                3.0,
            ),
            (
                "transitions.late_stance_ankle_deg",
                t.late_stance_ankle_deg,
                -60.0,
                60.0,
            ),
            (
                "transitions.early_swing_load_bw",
                t.early_swing_load_bw,
                0.0,
                3.0,
            ),
            (
                "transitions.late_swing_knee_deg",
                t.late_swing_knee_deg,
                0.0,
                150.0,
            ),
            (
                "transitions.late_swing_knee_velocity_deg_s",
                t.late_swing_knee_velocity_deg_s,
                -1000.0,
                1000.0,
            ),
            (
                "transitions.early_stance_load_bw",
                t.early_stance_load_bw,
                0.0,
                3.0,
            ),
            (
                "transitions.early_stance_knee_deg",
                t.early_stance_knee_deg,
                0.0,
                150.0,
            ),
        ];
        for (field, value, lo, hi) in fields {
            if !(value >= lo && value <= hi) {
                return Err(LoadError::OutOfRange {
                    field: field.to_string(),
                    value,
                    lo,
                    hi,
                });
            }
        }
        Ok(())
    }

    /// The impedances of `mode`, to set (the fit).
    pub fn impedance_mut(&mut self, mode: FsmMode) -> &mut StateImpedance {
        match mode {
            FsmMode::EarlyStance => &mut self.early_stance,
            FsmMode::LateStance => &mut self.late_stance,
            FsmMode::EarlySwing => &mut self.early_swing,
            FsmMode::LateSwing => &mut self.late_swing,
        }
    }

    fn impedance(&self, mode: FsmMode) -> &StateImpedance {
        match mode {
            FsmMode::EarlyStance => &self.early_stance,
            FsmMode::LateStance => &self.late_stance,
            FsmMode::EarlySwing => &self.early_swing,
            FsmMode::LateSwing => &self.late_swing,
        }
    }

    /// The mode the machine leaves `mode` for at `obs`, if its condition holds.
    fn next(&self, mode: FsmMode, obs: &Observation) -> Option<FsmMode> {
        let t = &self.transitions;
        let load = obs.load.unwrap_or(0.0) / obs.body_weight;
        let knee = obs.knee.angle.to_degrees();
        match mode {
            FsmMode::EarlyStance => (load > t.late_stance_load_bw
                && obs.ankle.angle.to_degrees() > t.late_stance_ankle_deg)
                .then_some(FsmMode::LateStance),
            FsmMode::LateStance => (load < t.early_swing_load_bw).then_some(FsmMode::EarlySwing),
            FsmMode::EarlySwing => (knee > t.late_swing_knee_deg
                && obs.knee.velocity.to_degrees() < t.late_swing_knee_velocity_deg_s)
                .then_some(FsmMode::LateSwing),
            FsmMode::LateSwing => (load > t.early_stance_load_bw || knee < t.early_stance_knee_deg)
                .then_some(FsmMode::EarlyStance),
        }
    }
}

impl DeviceController for OslFsm {
    type State = FsmState;
    fn name(&self) -> &str {
        &self.name
    }
    /// Early stance on a leg that starts in stance, early swing on one that starts in swing.
    fn start(&self, first: &Observation) -> FsmState {
        FsmState {
            mode: match first.role {
                LegRole::Stance => FsmMode::EarlyStance,
                LegRole::Swing => FsmMode::EarlySwing,
            },
            since: first.t,
        }
    }
    fn update(&self, state: &mut FsmState, obs: &Observation) {
        if obs.t - state.since < self.min_time_in_state_s {
            return;
        }
        if let Some(next) = self.next(state.mode, obs) {
            *state = FsmState {
                mode: next,
                since: obs.t,
            };
        }
    }
    fn torque(&self, state: &FsmState, obs: &Observation) -> Torque {
        let z = self.impedance(state.mode);
        Torque {
            knee: z.knee.torque(obs.knee.angle, obs.knee.velocity),
            ankle: z.ankle.torque(obs.ankle.angle, obs.ankle.velocity),
        }
    }
    fn mode(&self, state: &FsmState) -> Option<&'static str> {
        Some(state.mode.name())
    }
    fn is_stateless(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observation::Joint;

    fn obs(
        t: f64,
        load_bw: f64,
        knee_deg: f64,
        knee_rate_deg_s: f64,
        ankle_deg: f64,
    ) -> Observation {
        let bw = 700.0;
        Observation {
            t,
            t_in_step: t,
            step: 0,
            role: LegRole::Stance,
            knee: Joint {
                angle: knee_deg.to_radians(),
                velocity: knee_rate_deg_s.to_radians(),
            },
            ankle: Joint {
                angle: ankle_deg.to_radians(),
                velocity: 0.0,
            },
            thigh: Joint::default(),
            load: Some(load_bw * bw),
            grf: Some([0.0, load_bw * bw]),
            cop: Some(0.0),
            body_weight: bw,
            body_mass: bw / 9.81,
            oracle: None,
        }
    }

    /// The bundled file's machine (its `controller` key is the bundle's, not the machine's).
    fn published() -> OslFsm {
        let text = include_str!("../data/prosthesis/osl-fsm.toml")
            .replace("controller = \"osl-fsm\"\n", "");
        let f: OslFsm = toml::from_str(&text).unwrap();
        f.check().unwrap();
        f
    }

    /// A scripted stride walks the four states once, in order, each on its published
    /// condition, and a condition not met keeps the state.
    #[test]
    fn a_stride_visits_the_four_states_in_order() {
        let f = published();
        let mut s = f.start(&obs(0.0, 1.0, 5.0, 0.0, 0.0));
        assert_eq!(s.mode, FsmMode::EarlyStance);
        let script = [
            // Loaded but the ankle not yet past 6°: stays.
            (0.1, 1.0, 5.0, 0.0, 3.0, FsmMode::EarlyStance),
            (0.2, 1.0, 5.0, 0.0, 8.0, FsmMode::LateStance),
            (0.3, 0.5, 5.0, 0.0, 10.0, FsmMode::LateStance),
            (0.4, 0.1, 20.0, 200.0, -10.0, FsmMode::EarlySwing),
            // Past 50° but still flexing faster than 3°/s: stays.
            (0.5, 0.0, 60.0, 50.0, 10.0, FsmMode::EarlySwing),
            (0.6, 0.0, 62.0, 1.0, 10.0, FsmMode::LateSwing),
            (0.7, 0.0, 40.0, -300.0, 10.0, FsmMode::LateSwing),
            (0.8, 0.0, 25.0, -300.0, 10.0, FsmMode::EarlyStance),
        ];
        for (t, load, knee, rate, ankle, expected) in script {
            f.update(&mut s, &obs(t, load, knee, rate, ankle));
            assert_eq!(s.mode, expected, "t = {t}");
        }
        // Each state's impedance: early stance pulls the knee toward 5°.
        let tau = f.torque(&s, &obs(0.9, 1.0, 20.0, 0.0, 0.0));
        assert!(tau.knee < 0.0);
    }

    /// A minimum time in state holds the mode until it has passed.
    #[test]
    fn the_minimum_time_in_state_holds_the_mode() {
        let mut f = published();
        f.min_time_in_state_s = 0.2;
        let mut s = f.start(&obs(0.0, 1.0, 5.0, 0.0, 0.0));
        f.update(&mut s, &obs(0.1, 1.0, 5.0, 0.0, 8.0));
        assert_eq!(s.mode, FsmMode::EarlyStance);
        f.update(&mut s, &obs(0.25, 1.0, 5.0, 0.0, 8.0));
        assert_eq!(s.mode, FsmMode::LateStance);
    }
}
