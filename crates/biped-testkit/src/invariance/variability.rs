//! The variability's hybrid invariance (docs/variability.md, "Generator"): each step's commanded
//! motion h_cM + h_cV + h_cC starts on the post-impact state as far as the blend says.

use super::violation::{Checked, InvarianceViolation, eom_command, within};
use biped_control::human::gait::Gait;
use biped_control::hzd::controller::Controller;
use biped_control::hzd::motion::MeanMotion;
use biped_model::Human6;
use biped_variability::VariabilityModel;
use biped_variability::generator::{Generator, StepDraw, StepMotion};
use biped_variability::model::Clock;
use biped_variability::walk::start_difference;
use nalgebra::SVector;

/// Outputs at the start of a step whose first harmonics take the invariant value \[rad\]: the
/// correction polynomial's 5×5 solve and the harmonics' sums round at 1e-16–1e-13; 1e-9 is the
/// issue's bound.
pub const START_TOLERANCE: f64 = 1e-9;
/// The outputs' rates there \[rad/s\]: the same sums times ṡ⁺ (≤ 3/s), rounding only.
pub const START_RATE_TOLERANCE: f64 = 1e-9;

/// A sequence of steps of one walk's draws: the gait, its variability model, the walk's
/// random stream and each step's post-impact state (the draws follow each other on the one
/// stream, as in a walk).
#[derive(Clone, Debug)]
pub struct VariabilityCase<'a> {
    /// The gait.
    pub gait: &'a Gait,
    /// The variability model (its Fourier terms on the phase clock).
    pub variability: &'a VariabilityModel,
    /// The stream's seed (walk index 0).
    pub seed: u64,
    /// Each step's post-impact state.
    pub starts: Vec<(SVector<f64, 6>, SVector<f64, 6>)>,
}

/// The start of one step: its draw, y and ẏ at the state, ṡ⁺.
struct Start {
    draw: StepDraw,
    y: SVector<f64, 5>,
    dy: SVector<f64, 5>,
    ds: f64,
}

impl VariabilityCase<'_> {
    fn describe(&self, step: usize) -> String {
        format!(
            "{} subject, variability version {}, seed {}, step {step} of {}",
            self.gait.subject(),
            self.variability.version,
            self.seed,
            self.starts.len()
        )
    }

    fn reproduce(&self, step: usize) -> Vec<String> {
        let (q, dq) = &self.starts[step];
        vec![eom_command(self.round_model(), q, dq)]
    }

    /// The case's model: the shipped gaits stand on the round foot.
    fn round_model(&self) -> &Human6 {
        self.gait
            .model()
            .as_round()
            .expect("the shipped gaits stand on the round foot")
    }

    /// Every step's draw from the stream of `model` and where its motion starts.
    fn starts(&self, model: &VariabilityModel) -> Vec<Start> {
        let g = self.gait;
        let human: &Human6 = self.round_model();
        let mean = MeanMotion::new(g.motion());
        let mut generator = Generator::new(model, g.step_period(), self.seed, 0);
        let c = g.controller();
        self.starts
            .iter()
            .map(|(q, dq)| {
                let diff = start_difference(human, g, &mean, q, dq);
                let draw = generator.draw(&diff);
                let motion = StepMotion::new(mean, draw, g.step_period());
                let controller = Controller::new(human, motion, c.phase, c.actuators, c.feedback);
                let (_, ds, y, dy) = controller.output_state(q, dq);
                Start { draw, y, dy, ds }
            })
            .collect()
    }

    fn on_the_phase_clock(&self, property: &'static str) -> Result<(), InvarianceViolation> {
        if self.variability.clock == Clock::Phase {
            return Ok(());
        }
        Err(InvarianceViolation::Unevaluable {
            property,
            reason: "the variability's Fourier terms run on the time clock (the property is \
                     stated on the phase clock)"
                .into(),
            case: self.describe(0),
            reproduce: Vec::new(),
        })
    }
}

/// Property (invariance weight 1 on every joint's a and b, coefficients unclamped): every
/// step's commanded motion starts on its post-impact state, outputs within
/// [`START_TOLERANCE`] and rates within [`START_RATE_TOLERANCE`].
pub fn every_step_starts_on_the_state(
    case: &VariabilityCase<'_>,
) -> Result<Checked, InvarianceViolation> {
    const PROPERTY: &str = "every step's commanded motion starts on the post-impact state";
    let mut worst: f64 = 0.0;
    for (k, start) in case.starts(case.variability).iter().enumerate() {
        let exceeded = |quantity: &'static str| {
            move |error, tolerance| InvarianceViolation::Exceeded {
                property: PROPERTY,
                quantity: quantity.into(),
                error,
                tolerance,
                case: case.describe(k),
                reproduce: case.reproduce(k),
            }
        };
        within(
            start.y.amax(),
            START_TOLERANCE,
            exceeded("max |y| at the step's start"),
        )?;
        within(
            start.dy.amax(),
            START_RATE_TOLERANCE,
            exceeded("max |dy/dt| at the step's start"),
        )?;
        worst = worst.max(start.y.amax()).max(start.dy.amax());
    }
    Ok(Checked::Held {
        error: worst,
        tolerance: START_TOLERANCE.max(START_RATE_TOLERANCE),
    })
}

/// The same model drawing its random parts alone, unclamped (its stream is the model's: a
/// draw takes the same random numbers whatever the blend).
fn random_parts_only(model: &VariabilityModel) -> VariabilityModel {
    let mut m = model.clone();
    for j in m.joints_mut() {
        for b in [&mut j.blend_a, &mut j.blend_b] {
            (b.random, b.relationship, b.invariance) = (1.0, 0.0, 0.0);
        }
        j.range_sd = f64::MAX.sqrt();
    }
    m
}

/// Property (any blend, coefficients unclamped, phase clock): the start error is what the
/// blend leaves. A first harmonic is `c₁ = w·c* + (1 − w)·m`, c* the value that starts the
/// curve on the state and m a mean of the random part r and the relationship's value ρ, so
/// `|c₁ − c*| ≤ (1 − w)·max(|r − c*|, |ρ − c*|)`. Here c* is measured from the state
/// (c* = c₁ + y(s⁺) for a, c₁ + ẏ/(ṡ⁺ωT*) for b), r is replayed from the walk's stream, and ρ
/// is the model's relationship of the drawn hip coefficient (stance and swing knee) or of the
/// joint's own random part (stance ankle). Per joint and coefficient, within
/// [`START_TOLERANCE`] of the bound.
pub fn start_error_within_the_blend(
    case: &VariabilityCase<'_>,
) -> Result<Checked, InvarianceViolation> {
    const PROPERTY: &str = "the start error is what the blend leaves";
    case.on_the_phase_clock(PROPERTY)?;
    let m = case.variability;
    let rel = m.relationships;
    let randoms = case.starts(&random_parts_only(m));
    let t_star = case.gait.step_period();
    let mut worst: f64 = 0.0;
    for (k, (start, random)) in case.starts(m).iter().zip(&randoms).enumerate() {
        for (j, jv) in m.joints().iter().enumerate() {
            let f = start.draw.fourier[j];
            let wt = f.omega * t_star;
            for position in [true, false] {
                let (c1, r, w, invariant) = if position {
                    let c1 = f.a[0];
                    (
                        c1,
                        random.draw.fourier[j].a[0],
                        jv.blend_a.invariance,
                        c1 + start.y[j],
                    )
                } else {
                    let c1 = f.b[0];
                    let slope = start.dy[j] / start.ds;
                    (
                        c1,
                        random.draw.fourier[j].b[0],
                        jv.blend_b.invariance,
                        c1 + slope / wt,
                    )
                };
                let hip = if position {
                    start.draw.fourier[0].a[0]
                } else {
                    start.draw.fourier[0].b[0]
                };
                let relation = match j {
                    1 => rel.stance_knee_from_hip.slope * hip + rel.stance_knee_from_hip.intercept,
                    2 => rel.swing_knee_from_hip.slope * hip + rel.swing_knee_from_hip.intercept,
                    3 => r,
                    _ => 0.0,
                };
                let has_relation = if position {
                    jv.blend_a.relationship
                } else {
                    jv.blend_b.relationship
                } > 0.0;
                let spread = if has_relation {
                    (r - invariant).abs().max((relation - invariant).abs())
                } else {
                    (r - invariant).abs()
                };
                let bound = (1.0 - w) * spread;
                let excess = (c1 - invariant).abs() - bound;
                let quantity = format!(
                    "|c1 - c*| - (1 - w) max(|r - c*|, |rel - c*|) of joint {j}'s {} \
                     (w = {w}, bound {bound:e})",
                    if position { "a1" } else { "b1" },
                );
                within(excess.max(0.0), START_TOLERANCE, |error, tolerance| {
                    InvarianceViolation::Exceeded {
                        property: PROPERTY,
                        quantity,
                        error,
                        tolerance,
                        case: case.describe(k),
                        reproduce: case.reproduce(k),
                    }
                })?;
                worst = worst.max(excess);
            }
        }
    }
    Ok(Checked::Held {
        error: worst,
        tolerance: START_TOLERANCE,
    })
}
