//! Property tests on single support's hybrid invariance (docs/hybrid.md, "Property tests on
//! hybrid invariance"): random subject parameters inside their validated ranges and random free
//! Bézier coefficients α₂…α₅ near the shipped gaits, completed by `complete`; the properties
//! are `biped_testkit::invariance`'s. Seeded, 256 cases a property, no regression files.

use biped_control::human::design::confirm_options;
use biped_control::human::gait::{Gait, HumanShape};
use biped_control::hzd::controller::Actuators;
use biped_control::hzd::zero_dynamics::{GaitError, complete};
use biped_model::{Human6, Subject};
use biped_testkit::gaits::gait;
use biped_testkit::invariance::strategies::{
    Completion, SingleSupportDraw, drawn_shape, human_model, seeded_runner, shipped_completion,
    single_support_draw,
};
use biped_testkit::invariance::{
    Checked, InvarianceViolation, SurfaceCase, impact_lands_on_the_surface,
    restricted_fixed_point_is_the_full_orders,
};
use nalgebra::SVector;
use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestError, TestRunner};
use std::cell::Cell;

/// Cases per property (the minimum).
const CASES: u32 = 256;
/// The runs' seed: fixed, so CI draws the same cases.
const SEED: [u8; 32] = [37; 32];
/// Share of the drawn gaits that must have a restricted fixed point for the fixed-point
/// property to count (measured: all of them; a property that applies to few cases tests little).
const MIN_APPLICABLE: f64 = 0.9;

fn runner() -> TestRunner {
    seeded_runner(CASES, SEED)
}

/// A subject and a case around its shipped gait.
fn cases() -> impl Strategy<Value = (&'static Gait, SingleSupportDraw)> {
    (0..Subject::ALL.len()).prop_flat_map(|i| {
        let g = gait(Subject::ALL[i]);
        single_support_draw(g).prop_map(move |d| (g, d))
    })
}

fn fail(v: InvarianceViolation) -> TestCaseError {
    TestCaseError::fail(v.to_string())
}

/// The case's model and completed shape, or the reason none could be built (a failure: near
/// the shipped gaits every completion must succeed).
fn built(
    g: &Gait,
    d: &SingleSupportDraw,
    completion: Completion,
) -> Result<(Human6, HumanShape), TestCaseError> {
    let model = human_model(d.params).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let shape = drawn_shape(g, &model, d, completion)
        .map_err(|e| TestCaseError::fail(format!("completion: {e} ({d:?})")))?;
    Ok((model, shape))
}

/// Run `property` on every case with `completion`; the largest error measured and how many
/// cases it applied to (the error is proptest's, with the shrunk case, boxed: it is large).
fn run_property(
    completion: Completion,
    property: impl Fn(&SurfaceCase<'_, Human6, 6, 5, 6>) -> Result<Checked, InvarianceViolation>,
) -> Result<(f64, u32), Box<TestError<(&'static Gait, SingleSupportDraw)>>> {
    let worst = Cell::new(0.0_f64);
    let applied = Cell::new(0_u32);
    let actuators = Actuators::human6();
    runner()
        .run(&cases(), |(g, d)| {
            let (model, shape) = built(g, &d, completion)?;
            let case = SurfaceCase {
                model: &model,
                actuators: &actuators,
                shape,
                guess: g.q_minus(),
                ds_minus: d.ds_minus,
            };
            if let Some(e) = property(&case).map_err(fail)?.error() {
                worst.set(worst.get().max(e));
                applied.set(applied.get() + 1);
            }
            Ok(())
        })
        .map_err(Box::new)?;
    Ok((worst.get(), applied.get()))
}

#[test]
fn the_impact_of_the_surfaces_pre_impact_state_lands_on_the_surface() {
    let (worst, applied) = run_property(shipped_completion, impact_lands_on_the_surface)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(applied, CASES, "the property applies to every case");
    eprintln!("impact lands on the surface: worst error {worst:e} over {applied} cases");
}

#[test]
fn the_restricted_fixed_point_is_the_full_orders() {
    let opts = confirm_options().step;
    let (worst, applied) = run_property(shipped_completion, |case| {
        restricted_fixed_point_is_the_full_orders::<_, 6, 8, 5, 6, 12>(case, &opts)
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        f64::from(applied) >= MIN_APPLICABLE * f64::from(CASES),
        "a restricted fixed point in only {applied} of {CASES} cases"
    );
    eprintln!("restricted fixed point: worst |P(x*) - x*| {worst:e} over {applied} cases");
}

/// A deliberately broken completion, a test-only copy: α₁ = α₀ + H0 q̇⁺/(n ṡ⁺) with the
/// pre-impact ṡ⁻ in place of ṡ⁺ (δ taken as 1).
fn completion_with_the_wrong_phase_rate(
    model: &Human6,
    actuators: &Actuators<6, 5, 5>,
    shape: &HumanShape,
    guess: &SVector<f64, 6>,
) -> Result<HumanShape, GaitError> {
    let (mut completed, _, _, _, dq_plus, _delta) = complete(model, actuators, shape, guess)?;
    let n = 5.0;
    let mut alpha = *completed.motion.coefficients();
    alpha[1] = alpha[0] + actuators.h0 * dq_plus / n;
    completed.motion = biped_control::hzd::bezier::Bezier::from_coefficients(alpha);
    Ok(completed)
}

/// The suite can fail: with α₁ from the wrong ṡ⁺ the impact property fails, proptest shrinks
/// the case, and the message names the error, the tolerance and the `biped impact` line that
/// reproduces the pre-impact state.
#[test]
fn a_broken_invariance_condition_fails_with_a_shrunk_pasteable_case() {
    match run_property(
        completion_with_the_wrong_phase_rate,
        impact_lands_on_the_surface,
    )
    .map_err(|e| *e)
    {
        Err(TestError::Fail(reason, (g, d))) => {
            let message = reason.message();
            assert!(
                message.contains("max |dy/dt| after the impact")
                    && message.contains("exceeds the tolerance 1e-9"),
                "{message}"
            );
            assert!(
                message.contains("reproduce: biped impact --model human6 --params <(echo '{")
                    && message.contains("reproduce: biped eom --model human6"),
                "{message}"
            );
            // Shrunk: proptest moved every drawn number towards its simplest value (the low
            // end of the subject index and of ṡ⁻, zero coefficient changes) while it failed.
            assert_eq!(g.subject(), Subject::Slow, "shrunk to the first subject");
            assert!(
                d.d_alpha.iter().flatten().all(|x| *x == 0.0),
                "the coefficient changes shrink to zero: {:?}",
                d.d_alpha
            );
            eprintln!("shrunk failure:\n{message}");
        }
        other => panic!("the broken completion must fail the property, got {other:?}"),
    }
}
