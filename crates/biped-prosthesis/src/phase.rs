//! The thigh phase-variable controller (`thigh-phase`, docs/prosthesis.md): a phase computed
//! from the prosthetic thigh's angle and its integral, after Quintero, Villarreal & Gregg
//! (2018), and an impedance at each joint about a reference angle and a feedforward torque
//! given as functions of that phase.
//!
//! The thigh swings about once per stride, θ ≈ θ_mid + A cos ωt, so its angle and its integral
//! Φ = ∫(θ − θ_mid) dt, scaled by their half ranges, trace a circle: the polar angle of
//! ((θ − θ_mid)/A, Φ/(A/ω)) advances once per stride whatever the stride's time. Φ is reset at
//! the prosthetic foot's heel strike (its role becoming stance, as a load cell tells), where the
//! phase is 0. The phase is kept monotone within a stride and below 1.

use crate::controller::DeviceController;
use crate::error::LoadError;
use crate::observation::{LegRole, Observation, Torque};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The most harmonics a reference curve takes.
pub const MAX_HARMONICS: usize = 24;

/// A periodic curve over the stride's phase p ∈ \[0, 1\):
/// f(p) = a0 + Σₖ (cosₖ cos 2πkp + sinₖ sin 2πkp), k = 1, 2, ….
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Fourier {
    /// The mean.
    pub a0: f64,
    /// Cosine coefficients of harmonics 1, 2, ….
    pub cos: Vec<f64>,
    /// Sine coefficients of harmonics 1, 2, … (as many as `cos`).
    pub sin: Vec<f64>,
}

impl Fourier {
    /// The curve and its derivative in p at `p`.
    pub fn value_and_slope(&self, p: f64) -> (f64, f64) {
        let (mut f, mut df) = (self.a0, 0.0);
        for (k, (c, s)) in self.cos.iter().zip(&self.sin).enumerate() {
            let w = TAU * (k + 1) as f64;
            let (sn, cs) = (w * p).sin_cos();
            f += c * cs + s * sn;
            df += w * (s * cs - c * sn);
        }
        (f, df)
    }

    /// The basis at `p`: 1, cos 2πp, sin 2πp, cos 4πp, … (2 `harmonics` + 1 values), the
    /// columns of a least-squares fit.
    pub fn basis(p: f64, harmonics: usize) -> Vec<f64> {
        let mut row = Vec::with_capacity(2 * harmonics + 1);
        row.push(1.0);
        for k in 1..=harmonics {
            let (sn, cs) = (TAU * k as f64 * p).sin_cos();
            row.push(cs);
            row.push(sn);
        }
        row
    }

    /// The curve whose coefficients are `x` in [`Self::basis`]'s order.
    pub fn from_coefficients(x: &[f64]) -> Fourier {
        let harmonics = (x.len() - 1) / 2;
        Fourier {
            a0: x[0],
            cos: (0..harmonics).map(|k| x[1 + 2 * k]).collect(),
            sin: (0..harmonics).map(|k| x[2 + 2 * k]).collect(),
        }
    }

    fn check(&self, field: &str) -> Result<(), LoadError> {
        if self.cos.len() != self.sin.len() || self.cos.len() > MAX_HARMONICS {
            return Err(LoadError::OutOfRange {
                field: format!("{field}.cos"),
                value: self.cos.len() as f64,
                lo: 0.0,
                hi: MAX_HARMONICS as f64,
            });
        }
        for (i, v) in std::iter::once(&self.a0)
            .chain(&self.cos)
            .chain(&self.sin)
            .enumerate()
        {
            if !v.is_finite() || v.abs() > 1.0e3 {
                return Err(LoadError::OutOfRange {
                    field: format!("{field}[{i}]"),
                    value: *v,
                    lo: -1.0e3,
                    hi: 1.0e3,
                });
            }
        }
        Ok(())
    }
}

/// A curve over a part of the stride, u ∈ \[0, 1\] from the part's start to its end:
/// f(u) = Σₖ cₖ cos πku, k = 0, 1, … (a cosine series: smooth, and free of the ringing a periodic
/// series has where a part's ends differ).
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Cosine {
    /// c₀, c₁, ….
    pub coefficients: Vec<f64>,
}

impl Cosine {
    /// The curve at `u`.
    pub fn value(&self, u: f64) -> f64 {
        self.coefficients
            .iter()
            .enumerate()
            .map(|(k, c)| c * (std::f64::consts::PI * k as f64 * u).cos())
            .sum()
    }

    /// The basis at `u`: cos 0, cos πu, cos 2πu, … (`terms` values).
    pub fn basis(u: f64, terms: usize) -> Vec<f64> {
        (0..terms)
            .map(|k| (std::f64::consts::PI * k as f64 * u).cos())
            .collect()
    }

    fn check(&self, field: &str) -> Result<(), LoadError> {
        if self.coefficients.len() > 2 * MAX_HARMONICS + 1 {
            return Err(LoadError::OutOfRange {
                field: format!("{field}.coefficients"),
                value: self.coefficients.len() as f64,
                lo: 0.0,
                hi: (2 * MAX_HARMONICS + 1) as f64,
            });
        }
        for (i, v) in self.coefficients.iter().enumerate() {
            if !v.is_finite() || v.abs() > 1.0e3 {
                return Err(LoadError::OutOfRange {
                    field: format!("{field}.coefficients[{i}]"),
                    value: *v,
                    lo: -1.0e3,
                    hi: 1.0e3,
                });
            }
        }
        Ok(())
    }
}

/// The phase estimator's nominal stride: where the thigh's circle is centred and how large it
/// is, before the first stride has been measured.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseEstimator {
    /// The thigh angle's mid-range θ_mid \[deg\].
    pub thigh_mid_deg: f64,
    /// The thigh angle's half range A \[deg\].
    pub thigh_half_range_deg: f64,
    /// The integral's half range A/ω \[deg·s\].
    pub integral_half_range_deg_s: f64,
    /// The polar angle's turns from one heel strike to the next (above 1: the thigh peaks
    /// before the heel strike), which the phase is divided by so that it reaches 1 there.
    pub turns_per_stride: f64,
    /// The thigh's angle at toe-off \[deg\]: in stance the phase is the thigh's progress from
    /// its angle at the heel strike to this one (the thigh angle as phase variable).
    pub thigh_at_toe_off_deg: f64,
    /// The phase at toe-off (the stance fraction of the stride).
    pub stance_fraction: f64,
    /// The circle's own phase (its turns over `turns_per_stride`) at toe-off.
    pub circle_at_toe_off: f64,
    /// Whether each completed stride's measured ranges replace these (Quintero et al.'s
    /// per-stride update), so that one controller fits slow and fast strides.
    pub adapt: bool,
}

/// One joint's reference and impedance about it: τ = m τ_ff(p) + K (θ_ref(p) − θ) + B (θ̇_ref − θ̇),
/// θ̇_ref = θ_ref'(p) ṗ with ṗ = 1 / the last stride's time. The feedforward has one curve per
/// role: the torque jumps at both impacts (the leg's heel strike and the other's), which one
/// periodic curve could not follow.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseJoint {
    /// K \[N·m/rad\].
    pub stiffness_nm_per_rad: f64,
    /// B \[N·m·s/rad\].
    pub damping_nm_s_per_rad: f64,
    /// θ_ref(p) \[deg\] (knee flexion +, ankle dorsiflexion +).
    pub angle_deg: Fourier,
    /// τ_ff in stance, over u = p / (the stance fraction) \[N·m per kg of body mass\].
    pub stance_torque_nm_per_kg: Cosine,
    /// τ_ff in swing, over u = (p − stance fraction) / (1 − stance fraction) \[N·m/kg\].
    pub swing_torque_nm_per_kg: Cosine,
}

impl PhaseJoint {
    #[allow(clippy::too_many_arguments)]
    fn torque(
        &self,
        role: LegRole,
        p: f64,
        stance_fraction: f64,
        p_rate: f64,
        angle: f64,
        velocity: f64,
        mass: f64,
    ) -> f64 {
        let (a, da) = self.angle_deg.value_and_slope(p);
        let (part, u) = part_of_stride(role, p, stance_fraction);
        let feedforward = match part {
            LegRole::Stance => &self.stance_torque_nm_per_kg,
            LegRole::Swing => &self.swing_torque_nm_per_kg,
        };
        let tau = feedforward.value(u);
        mass * tau
            + self.stiffness_nm_per_rad * (a.to_radians() - angle)
            + self.damping_nm_s_per_rad * (da.to_radians() * p_rate - velocity)
    }

    fn check(&self, joint: &str) -> Result<(), LoadError> {
        for (name, value, lo, hi) in [
            (
                "stiffness_nm_per_rad",
                self.stiffness_nm_per_rad,
                0.0,
                1.0e4,
            ),
            (
                "damping_nm_s_per_rad",
                self.damping_nm_s_per_rad,
                0.0,
                1.0e3,
            ),
        ] {
            if !(value >= lo && value <= hi) {
                return Err(LoadError::OutOfRange {
                    field: format!("{joint}.{name}"),
                    value,
                    lo,
                    hi,
                });
            }
        }
        self.angle_deg.check(&format!("{joint}.angle_deg"))?;
        self.stance_torque_nm_per_kg
            .check(&format!("{joint}.stance_torque_nm_per_kg"))?;
        self.swing_torque_nm_per_kg
            .check(&format!("{joint}.swing_torque_nm_per_kg"))
    }
}

/// The part of the stride a role is in, and the position u ∈ \[0, 1\] within it, at phase `p`.
pub fn part_of_stride(role: LegRole, p: f64, stance_fraction: f64) -> (LegRole, f64) {
    let f = stance_fraction;
    match role {
        LegRole::Stance => (role, (p / f).clamp(0.0, 1.0)),
        LegRole::Swing => (role, ((p - f) / (1.0 - f)).clamp(0.0, 1.0)),
    }
}

/// The thigh phase-variable controller.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ThighPhase {
    /// The nominal stride time \[s\], ṗ before the first stride has been measured.
    pub stride_time_s: f64,
    /// The phase estimator.
    pub phase: PhaseEstimator,
    /// The knee's reference and impedance.
    pub knee: PhaseJoint,
    /// The ankle's.
    pub ankle: PhaseJoint,
}

/// The controller's state: the thigh's integral, the phase, and the stride's measured ranges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseState {
    /// The phase p ∈ \[0, 1\].
    pub p: f64,
    /// The stance fraction in use (the phase at toe-off).
    pub stance_fraction: f64,
    /// The unwrapped polar angle of the thigh's circle \[rad\].
    angle: f64,
    /// Φ = ∫(θ − θ_mid) dt \[rad·s\].
    integral: f64,
    /// The last sample's time and thigh angle.
    last: Option<(f64, f64)>,
    /// The role at the last sample (a change to stance is the heel strike).
    role: LegRole,
    /// The circle's centre and half ranges in use \[rad, rad, rad·s\].
    mid: f64,
    half: f64,
    integral_half: f64,
    /// The turns per stride in use.
    turns: f64,
    /// The thigh at this stride's heel strike, at toe-off (in use) \[rad\], the stance
    /// fraction in use, and the circle's phase at this stride's toe-off.
    thigh_at_strike: f64,
    thigh_at_toe_off: f64,
    circle_at_toe_off: Option<f64>,
    /// The circle's phase at toe-off in use (the last stride's).
    circle_stance: f64,
    /// The stride time in use \[s\], and when this stride began.
    stride_time: f64,
    stride_start: Option<f64>,
    /// This stride's extremes of θ and Φ.
    thigh_range: (f64, f64),
    integral_range: (f64, f64),
}

impl PhaseState {
    /// The estimator's stride as now measured (its centre and half ranges) and the stride time
    /// in use.
    pub fn estimator(&self) -> (PhaseEstimator, f64) {
        (
            PhaseEstimator {
                thigh_mid_deg: self.mid.to_degrees(),
                thigh_half_range_deg: self.half.to_degrees(),
                integral_half_range_deg_s: self.integral_half.to_degrees(),
                turns_per_stride: self.turns,
                thigh_at_toe_off_deg: self.thigh_at_toe_off.to_degrees(),
                stance_fraction: self.stance_fraction,
                circle_at_toe_off: self.circle_stance,
                adapt: true,
            },
            self.stride_time,
        )
    }
}

impl ThighPhase {
    /// The parameters checked against their ranges (the error names the field).
    pub(crate) fn check(&self) -> Result<(), LoadError> {
        let p = &self.phase;
        for (field, value, lo, hi) in [
            ("stride_time_s", self.stride_time_s, 0.2, 5.0),
            ("phase.thigh_mid_deg", p.thigh_mid_deg, -60.0, 60.0),
            (
                "phase.thigh_half_range_deg",
                p.thigh_half_range_deg,
                1.0,
                90.0,
            ),
            (
                "phase.integral_half_range_deg_s",
                p.integral_half_range_deg_s,
                0.01,
                100.0,
            ),
            ("phase.turns_per_stride", p.turns_per_stride, 0.5, 2.0),
            (
                "phase.thigh_at_toe_off_deg",
                p.thigh_at_toe_off_deg,
                -60.0,
                60.0,
            ),
            ("phase.stance_fraction", p.stance_fraction, 0.2, 0.9),
            ("phase.circle_at_toe_off", p.circle_at_toe_off, 0.2, 0.9),
        ] {
            if !(value >= lo && value <= hi) {
                return Err(LoadError::OutOfRange {
                    field: field.to_string(),
                    value,
                    lo,
                    hi,
                });
            }
        }
        self.knee.check("knee")?;
        self.ankle.check("ankle")
    }

    /// The phase estimator's state at the start of a stride (a heel strike at `t`).
    fn fresh(&self, t: f64) -> PhaseState {
        let p = &self.phase;
        PhaseState {
            p: 0.0,
            angle: 0.0,
            integral: 0.0,
            last: None,
            role: LegRole::Stance,
            mid: p.thigh_mid_deg.to_radians(),
            half: p.thigh_half_range_deg.to_radians(),
            integral_half: p.integral_half_range_deg_s.to_radians(),
            turns: p.turns_per_stride,
            thigh_at_strike: f64::NAN,
            thigh_at_toe_off: p.thigh_at_toe_off_deg.to_radians(),
            stance_fraction: p.stance_fraction,
            circle_at_toe_off: None,
            circle_stance: p.circle_at_toe_off,
            stride_time: self.stride_time_s,
            stride_start: Some(t),
            thigh_range: (f64::INFINITY, f64::NEG_INFINITY),
            integral_range: (f64::INFINITY, f64::NEG_INFINITY),
        }
    }

    /// Advance the phase estimator `s` to a sample at time `t` with thigh angle `thigh` in
    /// `role` (the same estimator the fit of the references runs over the intact walk).
    pub fn advance(&self, s: &mut PhaseState, t: f64, thigh: f64, role: LegRole) {
        if role == LegRole::Stance && s.role == LegRole::Swing {
            // The prosthetic heel strike: a new stride. Its measured ranges and time replace
            // the nominal ones where they are usable.
            if self.phase.adapt {
                let (lo, hi) = s.thigh_range;
                let (ilo, ihi) = s.integral_range;
                if hi - lo > 1.0f64.to_radians() && ihi - ilo > 1.0e-4 {
                    s.mid = 0.5 * (hi + lo);
                    s.half = 0.5 * (hi - lo);
                    s.integral_half = 0.5 * (ihi - ilo);
                }
                if let Some(start) = s.stride_start
                    && t - start > 0.2
                {
                    s.stride_time = t - start;
                    if s.angle > 0.5 * TAU {
                        s.turns = s.angle / TAU;
                    }
                }
            }
            s.thigh_at_strike = thigh;
            s.circle_at_toe_off = None;
            s.p = 0.0;
            s.angle = 0.0;
            s.integral = 0.0;
            s.stride_start = Some(t);
            s.thigh_range = (f64::INFINITY, f64::NEG_INFINITY);
            s.integral_range = (f64::INFINITY, f64::NEG_INFINITY);
        } else if let Some((t0, th0)) = s.last {
            // Trapezoidal integral of the centred angle.
            s.integral += 0.5 * ((th0 - s.mid) + (thigh - s.mid)) * (t - t0);
        }
        let toe_off = role == LegRole::Swing && s.role == LegRole::Stance;
        if toe_off && self.phase.adapt && s.thigh_at_strike.is_finite() {
            if let Some(start) = s.stride_start {
                let f = (t - start) / s.stride_time;
                if f > 0.2 && f < 0.9 {
                    s.stance_fraction = f;
                }
            }
            s.thigh_at_toe_off = thigh;
        }
        s.role = role;
        s.last = Some((t, thigh));
        s.thigh_range = (s.thigh_range.0.min(thigh), s.thigh_range.1.max(thigh));
        s.integral_range = (
            s.integral_range.0.min(s.integral),
            s.integral_range.1.max(s.integral),
        );
        // The polar angle, unwrapped from the last one, and the monotone phase.
        let polar = (s.integral / s.integral_half).atan2((thigh - s.mid) / s.half);
        let mut turn = polar - s.angle.rem_euclid(TAU);
        if turn > std::f64::consts::PI {
            turn -= TAU;
        } else if turn < -std::f64::consts::PI {
            turn += TAU;
        }
        s.angle += turn;
        let circle = (s.angle / (TAU * s.turns)).clamp(0.0, 1.0);
        let f = s.stance_fraction;
        let phase = match role {
            // Stance: the circle's phase (time-like where the thigh is still, just after the
            // heel strike), or the thigh's progress from the heel strike's angle to toe-off's
            // where that is further on (the thigh angle as phase variable).
            LegRole::Stance => {
                let span = s.thigh_at_strike - s.thigh_at_toe_off;
                let thigh_phase =
                    if s.thigh_at_strike.is_finite() && span.abs() > 1.0f64.to_radians() {
                        f * ((s.thigh_at_strike - thigh) / span).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                (circle * f / s.circle_stance).min(f).max(thigh_phase)
            }
            // Swing: the circle's phase from where it was at toe-off, rescaled to end at 1.
            LegRole::Swing => {
                let c0 = *s.circle_at_toe_off.get_or_insert(circle.min(0.95));
                if toe_off && self.phase.adapt && c0 > 0.2 && c0 < 0.9 {
                    s.circle_stance = c0;
                }
                f + (1.0 - f) * ((circle - c0) / (1.0 - c0)).clamp(0.0, 1.0)
            }
        };
        s.p = s.p.max(phase).clamp(0.0, 1.0);
    }
}

impl DeviceController for ThighPhase {
    type State = PhaseState;
    fn name(&self) -> &str {
        "thigh-phase"
    }
    /// A leg that starts in stance starts its stride at the heel strike; one that starts in
    /// swing at the nominal phase of toe-off is not known, so it starts its phase at the next
    /// heel strike (p = 0.6 held until then).
    fn start(&self, first: &Observation) -> PhaseState {
        let mut s = self.fresh(first.t);
        s.thigh_at_strike = first.thigh.angle;
        s.last = Some((first.t, first.thigh.angle));
        if first.role == LegRole::Swing {
            s.thigh_at_strike = f64::NAN;
            s.role = LegRole::Swing;
            s.p = 0.6;
            s.angle = 0.6 * TAU * s.turns;
            s.stride_start = None;
        }
        s
    }
    fn update(&self, state: &mut PhaseState, obs: &Observation) {
        self.advance(state, obs.t, obs.thigh.angle, obs.role);
    }
    fn torque(&self, state: &PhaseState, obs: &Observation) -> Torque {
        let mass = obs.body_mass;
        let rate = 1.0 / state.stride_time;
        let (p, f, role) = (state.p, state.stance_fraction, obs.role);
        Torque {
            knee: self
                .knee
                .torque(role, p, f, rate, obs.knee.angle, obs.knee.velocity, mass),
            ankle: self
                .ankle
                .torque(role, p, f, rate, obs.ankle.angle, obs.ankle.velocity, mass),
        }
    }
    fn is_stateless(&self) -> bool {
        false
    }
    /// The heel strike is read from the role (a load cell's event), not from the load.
    fn needs_load(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Fourier curve's slope is its value's derivative (central differences).
    #[test]
    fn the_slope_is_the_derivative() {
        let f = Fourier {
            a0: 1.0,
            cos: vec![0.5, -0.2],
            sin: vec![0.3, 0.1],
        };
        for p in [0.0, 0.13, 0.5, 0.91] {
            let h = 1e-6;
            let fd = (f.value_and_slope(p + h).0 - f.value_and_slope(p - h).0) / (2.0 * h);
            assert!((fd - f.value_and_slope(p).1).abs() < 1e-7);
        }
    }

    /// On a sinusoidal thigh whose heel strike comes at its peak and toe-off at 60 % of the
    /// stride, once the estimator has adapted: the phase is 0 at each heel strike, rises
    /// monotonically, is the stance fraction at toe-off, ends the stride near 1, and the
    /// measured stride time and stance fraction are the thigh's, whatever the period.
    #[test]
    fn a_sinusoidal_thigh_gives_a_monotone_phase_from_heel_strike_to_heel_strike() {
        for period in [0.9, 1.1, 1.4] {
            let c = ThighPhase {
                stride_time_s: 1.1,
                phase: PhaseEstimator {
                    thigh_mid_deg: 5.0,
                    thigh_half_range_deg: 20.0,
                    integral_half_range_deg_s: 20.0 * 1.1 / TAU,
                    turns_per_stride: 1.0,
                    thigh_at_toe_off_deg: (5.0 + 20.0 * (TAU * 0.6).cos()),
                    stance_fraction: 0.6,
                    circle_at_toe_off: 0.6,
                    adapt: true,
                },
                knee: zero_joint(),
                ankle: zero_joint(),
            };
            let dt = 1e-3;
            let samples = (4.0 * period / dt) as usize;
            let thigh_at = |t: f64| (5.0 + 20.0 * (TAU * t / period).cos()).to_radians();
            let role_at = |t: f64| {
                if (t / period).fract() < 0.6 {
                    LegRole::Stance
                } else {
                    LegRole::Swing
                }
            };
            let first = Observation {
                t: 0.0,
                t_in_step: 0.0,
                step: 0,
                role: LegRole::Stance,
                knee: Default::default(),
                ankle: Default::default(),
                thigh: crate::observation::Joint {
                    angle: thigh_at(0.0),
                    velocity: 0.0,
                },
                load: None,
                grf: None,
                cop: None,
                body_weight: 700.0,
                body_mass: 70.0,
                oracle: None,
            };
            let mut s = c.start(&first);
            let (mut last_p, mut last_role) = (0.0, LegRole::Stance);
            for i in 1..samples {
                let t = i as f64 * dt;
                let (cycle, within) = ((t / period).floor(), (t / period).fract());
                let role = role_at(t);
                c.advance(&mut s, t, thigh_at(t), role);
                let strike = role == LegRole::Stance && last_role == LegRole::Swing;
                last_role = role;
                if cycle < 2.0 {
                    last_p = s.p;
                    continue;
                }
                if strike {
                    assert!(
                        last_p > 0.97,
                        "period {period}: {last_p} before the heel strike"
                    );
                    assert!(s.p < 0.01, "period {period}: {} at the heel strike", s.p);
                } else {
                    assert!(s.p >= last_p, "monotone");
                }
                if (within - 0.6).abs() < 0.5 * dt / period {
                    assert!(
                        (s.p - 0.6).abs() < 0.02,
                        "period {period}: {} at toe-off",
                        s.p
                    );
                }
                last_p = s.p;
            }
            assert!(
                (s.stride_time - period).abs() < 2.0 * dt,
                "{}",
                s.stride_time
            );
            assert!(
                (s.stance_fraction - 0.6).abs() < 0.01,
                "{}",
                s.stance_fraction
            );
        }
    }

    fn zero_joint() -> PhaseJoint {
        PhaseJoint {
            stiffness_nm_per_rad: 0.0,
            damping_nm_s_per_rad: 0.0,
            angle_deg: Fourier::default(),
            stance_torque_nm_per_kg: Cosine::default(),
            swing_torque_nm_per_kg: Cosine::default(),
        }
    }
}
