//! proptest strategies for the invariance properties' cases on the human model: subject
//! parameters inside their validated ranges, free Bézier coefficients near a shipped gait, phase
//! rates, and states near an orbit.

use biped_control::human::gait::{Gait, HumanShape};
use biped_control::hzd::controller::Actuators;
use biped_control::hzd::zero_dynamics::{GaitError, solve_touchdown};
use biped_model::{Human6, Human6Params, ParamError, Range};
use nalgebra::SVector;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Relative spread of every subject parameter around the subject's value: ±5 % keeps the
/// shipped gaits' neighbourhood walking (a restricted fixed point in most cases) while every
/// term of the dynamics changes.
pub const PARAM_SPREAD: f64 = 0.05;
/// The slope's span \[rad\] (the subjects walk on level ground; ±1° moves the gravity terms).
pub const SLOPE_SPAN: f64 = 0.0175;
/// Spread of the free Bézier coefficients α₂…α₅ around the shipped gait's \[rad\].
pub const COEFFICIENT_SPREAD: f64 = 0.01;
/// Admissible pre-impact phase rates ṡ⁻ \[1/s\]: any forward rate (the shipped gaits' are
/// 1.7–2.0/s); the impact is linear in it.
pub const DS_MINUS_RANGE: (f64, f64) = (0.05, 5.0);

/// A proptest runner drawing `cases` cases from the fixed `seed` (ChaCha), with no regression
/// files: the same cases on every machine and every run, as CI needs.
pub fn seeded_runner(cases: u32, seed: [u8; 32]) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &seed))
}

/// A human model's parameters drawn around `base`'s: each field scaled by 1 ± [`PARAM_SPREAD`]
/// (so inside its validated range: scaling keeps the sign), the slope in ±[`SLOPE_SPAN`].
pub fn human_params(base: Human6Params) -> impl Strategy<Value = Human6Params> {
    let n = Human6Params::SPECS.len();
    proptest::collection::vec(-1.0..1.0f64, n).prop_map(move |u| {
        let mut v = base.to_array();
        for ((x, spec), u) in v.iter_mut().zip(&Human6Params::SPECS).zip(&u) {
            *x = match spec.range {
                Range::Slope => u * SLOPE_SPAN,
                _ => *x * (1.0 + u * PARAM_SPREAD),
            };
        }
        Human6Params::from_array(v)
    })
}

/// The human model of `params`, validated.
pub fn human_model(params: Human6Params) -> Result<Human6, ParamError> {
    Human6::new(params)
}

/// One drawn single-support case: a parameter set, the change of α₂…α₅ (output by output)
/// from the shipped gait, and ṡ⁻.
#[derive(Clone, Copy, Debug)]
pub struct SingleSupportDraw {
    /// The subject's parameters.
    pub params: Human6Params,
    /// Added to α₂…α₅ (rows k = 2…5, outputs in order) \[rad\].
    pub d_alpha: [[f64; 5]; 4],
    /// ṡ⁻ \[1/s\].
    pub ds_minus: f64,
}

/// Cases around `gait` (its subject's parameters, its coefficients).
pub fn single_support_draw(gait: &Gait) -> impl Strategy<Value = SingleSupportDraw> {
    let s = COEFFICIENT_SPREAD;
    (
        human_params(
            *gait
                .model()
                .as_round()
                .expect("the shipped gaits stand on the round foot")
                .params(),
        ),
        proptest::array::uniform4(proptest::array::uniform5(-s..s)),
        DS_MINUS_RANGE.0..DS_MINUS_RANGE.1,
    )
        .prop_map(|(params, d_alpha, ds_minus)| SingleSupportDraw {
            params,
            d_alpha,
            ds_minus,
        })
}

/// A completion: a shape with α₂…α₅ and θ⁻ set gives the completed shape (α₀, α₁, θ⁺).
/// [`biped_control::hzd::zero_dynamics::complete`] is the shipped one; a test may pass its own.
pub type Completion = fn(
    &Human6,
    &Actuators<6, 5, 5>,
    &HumanShape,
    &SVector<f64, 6>,
) -> Result<HumanShape, GaitError>;

/// The shipped completion as a [`Completion`].
pub fn shipped_completion(
    model: &Human6,
    actuators: &Actuators<6, 5, 5>,
    shape: &HumanShape,
    guess: &SVector<f64, 6>,
) -> Result<HumanShape, GaitError> {
    biped_control::hzd::zero_dynamics::complete(model, actuators, shape, guess).map(|c| c.0)
}

/// The draw's shape on `model`: the gait's α₂…α₅ plus the draw's, θ⁻ = θ(q⁻) of the
/// touchdown they give ([`solve_touchdown`]), completed by `completion`.
pub fn drawn_shape(
    gait: &Gait,
    model: &Human6,
    draw: &SingleSupportDraw,
    completion: Completion,
) -> Result<HumanShape, GaitError> {
    let actuators = Actuators::human6();
    let mut shape = gait.shape();
    let mut alpha = *shape.motion.coefficients();
    for (k, row) in draw.d_alpha.iter().enumerate() {
        alpha[k + 2] += SVector::<f64, 5>::from(*row);
    }
    shape.motion = biped_control::hzd::bezier::Bezier::from_coefficients(alpha);
    let q_minus = solve_touchdown(model, &actuators, &alpha[5], &gait.q_minus())
        .ok_or(GaitError::Configuration { s: 1.0 })?;
    shape.theta_minus = shape.variable.theta(model, &q_minus);
    completion(model, &actuators, &shape, &q_minus)
}

/// States (q, q̇) around `(q, dq)`: each coordinate within ±`q_span` rad, each rate within
/// ±`rate_span` rad/s.
pub fn state_near(
    q: SVector<f64, 6>,
    dq: SVector<f64, 6>,
    q_span: f64,
    rate_span: f64,
) -> impl Strategy<Value = (SVector<f64, 6>, SVector<f64, 6>)> {
    (
        proptest::array::uniform6(-q_span..q_span),
        proptest::array::uniform6(-rate_span..rate_span),
    )
        .prop_map(move |(a, b)| (q + SVector::from(a), dq + SVector::from(b)))
}
