//! Property tests on the variability's hybrid invariance and the two-domain cycle's resets
//! (docs/hybrid.md, "Property tests on hybrid invariance"): random draws of versions 2 and 3
//! from random post-impact states near the shipped orbits, and random heel-strike and lift-off
//! states near the two-domain orbits; the properties are `biped_testkit::invariance`'s. Seeded,
//! 256 cases a property, no regression files.

use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
use biped_control::human::gait::Gait;
use biped_control::human::two_domain::TwoDomainGait;
use biped_hybrid::StepOptions;
use biped_model::Subject;
use biped_testkit::gaits::gait;
use biped_testkit::invariance::strategies::{seeded_runner, state_near};
use biped_testkit::invariance::{
    Checked, InvarianceViolation, TwoDomainCase, VariabilityCase,
    double_support_starts_on_the_heel_strike, every_step_starts_on_the_state,
    single_support_continues_at_lift_off, start_error_within_the_blend,
    zero_length_double_support_is_the_classical_impact,
};
use biped_variability::{VariabilityModel, Version};
use nalgebra::SVector;
use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use std::cell::Cell;
use std::sync::OnceLock;

/// Cases per property (the minimum).
const CASES: u32 = 256;
/// The runs' seed: fixed, so CI draws the same cases.
const SEED: [u8; 32] = [38; 32];
/// Steps drawn one after another on a walk's stream in each variability case.
const STEPS: usize = 3;
/// Post-impact states around the orbit: ±0.03 rad and ±0.3 rad/s per coordinate, the spread of
/// the variability walks' starts (docs/variability.md: Δ_V up to 1.5 rad per unit s).
const START_SPREAD: (f64, f64) = (0.03, 0.3);
/// Heel-strike and lift-off states around the two-domain orbit: ±0.01 rad, ±0.1 rad/s (a
/// heel strike further off lifts the trailing foot and the property no longer applies).
const TWO_DOMAIN_SPREAD: (f64, f64) = (0.01, 0.1);
/// Share of the cases a property must apply to (a heel strike that keeps both feet down).
const MIN_APPLICABLE: f64 = 0.9;
/// With a weight below 1 the start must be off the state by more than rounding in most cases,
/// or the blend's bound is not tested: a case counts when its largest |y| or |ẏ| is above this.
const VISIBLE_START_ERROR: f64 = 1e-6;

fn runner() -> TestRunner {
    seeded_runner(CASES, SEED)
}

fn fail(v: InvarianceViolation) -> TestCaseError {
    TestCaseError::fail(v.to_string())
}

/// The bundled model of `version` with each joint's invariance weight `w` (its random and
/// relationship parts scaled to 1 − w in their shipped ratio) and no clamping.
fn with_invariance_weight(version: Version, w: f64) -> VariabilityModel {
    let mut m = VariabilityModel::bundled(version).expect("bundled model");
    for j in m.joints_mut() {
        for b in [&mut j.blend_a, &mut j.blend_b] {
            let rest = b.random + b.relationship;
            let scale = if rest > 0.0 { (1.0 - w) / rest } else { 0.0 };
            (b.random, b.relationship, b.invariance) =
                (b.random * scale, b.relationship * scale, w);
        }
        // Unclamped: the range clamp is a deliberate departure from invariance (tested by
        // `version3_stance_ankle_stays_in_its_reduced_range`).
        j.range_sd = 1e9;
    }
    m
}

/// A subject, a stream and `STEPS` post-impact states near its orbit.
fn starts() -> impl Strategy<Value = (&'static Gait, u64, Vec<(SVector<f64, 6>, SVector<f64, 6>)>)>
{
    (0..Subject::ALL.len()).prop_flat_map(|i| {
        let g = gait(Subject::ALL[i]);
        let (q, dq) = g.fixed_point();
        let near = state_near(q, dq, START_SPREAD.0, START_SPREAD.1);
        (
            Just(g),
            any::<u64>(),
            proptest::collection::vec(near, STEPS),
        )
    })
}

#[test]
fn at_invariance_weight_one_every_step_starts_on_the_post_impact_state() {
    for version in [Version::V2, Version::V3] {
        let m = with_invariance_weight(version, 1.0);
        assert!(m.correction, "{version}: the correction is on");
        let worst = Cell::new(0.0_f64);
        runner()
            .run(&starts(), |(g, seed, starts)| {
                let case = VariabilityCase {
                    gait: g,
                    variability: &m,
                    seed,
                    starts,
                };
                let checked = every_step_starts_on_the_state(&case).map_err(fail)?;
                worst.set(worst.get().max(checked.error().unwrap_or(f64::NAN)));
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{version}: {e}"));
        eprintln!(
            "version {version}, weight 1: worst start error {:e}",
            worst.get()
        );
    }
}

#[test]
fn below_weight_one_the_start_error_is_what_the_blend_leaves() {
    for version in [Version::V2, Version::V3] {
        let (worst, visible) = (Cell::new(f64::NEG_INFINITY), Cell::new(0_u32));
        runner()
            .run(&(starts(), 0.0..0.95f64), |((g, seed, starts), w)| {
                let m = with_invariance_weight(version, w);
                let case = VariabilityCase {
                    gait: g,
                    variability: &m,
                    seed,
                    starts,
                };
                let checked = start_error_within_the_blend(&case).map_err(fail)?;
                worst.set(worst.get().max(checked.error().unwrap_or(f64::NAN)));
                // The bound is tested only where the start is visibly off the state.
                let off = matches!(
                    every_step_starts_on_the_state(&case),
                    Err(InvarianceViolation::Exceeded { error, .. }) if error > VISIBLE_START_ERROR
                );
                visible.set(visible.get() + u32::from(off));
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{version}: {e}"));
        assert!(
            f64::from(visible.get()) >= MIN_APPLICABLE * f64::from(CASES),
            "{version}: only {} of {CASES} starts off the state",
            visible.get()
        );
        eprintln!(
            "version {version}, weight < 1: worst excess over the blend's bound {:e} ({} starts off the state by > {VISIBLE_START_ERROR:e})",
            worst.get(),
            visible.get()
        );
    }
}

/// The bundled two-domain gaits and their periodic heel strike (q⁻, q̇⁻) and lift-off state.
fn two_domain(subject: Subject) -> &'static (TwoDomainGait, [SVector<f64, 6>; 4]) {
    static GAITS: [OnceLock<(TwoDomainGait, [SVector<f64, 6>; 4])>; 3] =
        [const { OnceLock::new() }; 3];
    let i = Subject::ALL.iter().position(|&s| s == subject).unwrap();
    GAITS[i].get_or_init(|| {
        let g = TwoDomainGaitFixture::bundled(subject)
            .and_then(|f| f.gait())
            .expect("bundled two-domain gait");
        let walk = g.walk(1, &StepOptions::default());
        let step = walk.steps.first().expect("the periodic step");
        let (q_lo, dq_lo) = step.lift_off.expect("the periodic step lifts off");
        let states = [step.q_minus, step.dq_minus, q_lo, dq_lo];
        (g, states)
    })
}

type TwoDomainDraw = (
    &'static TwoDomainGait,
    u64,
    (SVector<f64, 6>, SVector<f64, 6>),
    (SVector<f64, 6>, SVector<f64, 6>),
);

fn heel_strikes() -> impl Strategy<Value = TwoDomainDraw> {
    (0..Subject::ALL.len()).prop_flat_map(|i| {
        let (g, [qm, dqm, ql, dql]) = two_domain(Subject::ALL[i]);
        let (a, b) = TWO_DOMAIN_SPREAD;
        (
            Just(g),
            any::<u64>(),
            state_near(*qm, *dqm, a, b),
            state_near(*ql, *dql, a, b),
        )
    })
}

/// Run a two-domain property with variability `m`: the largest error and how often it applied.
fn run_two_domain(
    m: &VariabilityModel,
    property: fn(&TwoDomainCase<'_>) -> Result<Checked, InvarianceViolation>,
) -> (f64, u32) {
    let (worst, applied) = (Cell::new(0.0_f64), Cell::new(0_u32));
    runner()
        .run(&heel_strikes(), |(g, seed, pre_impact, lift_off)| {
            let case = TwoDomainCase {
                gait: g,
                variability: m,
                seed,
                pre_impact,
                lift_off,
            };
            if let Some(e) = property(&case).map_err(fail)?.error() {
                worst.set(worst.get().max(e));
                applied.set(applied.get() + 1);
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    (worst.get(), applied.get())
}

#[test]
fn the_double_supports_curves_start_on_the_post_impact_state() {
    for version in [Version::V2, Version::V3] {
        let m = VariabilityModel::bundled(version).unwrap();
        let (worst, applied) = run_two_domain(&m, double_support_starts_on_the_heel_strike);
        assert!(
            f64::from(applied) >= MIN_APPLICABLE * f64::from(CASES),
            "{version}: both feet stayed down in only {applied} of {CASES} heel strikes"
        );
        eprintln!(
            "version {version}, double support's start: worst {worst:e} over {applied} cases"
        );
    }
}

#[test]
fn at_lift_off_the_identity_reset_and_single_supports_curves_continue_the_state() {
    for version in [Version::V2, Version::V3] {
        let m = with_invariance_weight(version, 1.0);
        let (worst, applied) = run_two_domain(&m, single_support_continues_at_lift_off);
        assert_eq!(applied, CASES, "{version}");
        eprintln!("version {version}, lift-off: worst {worst:e} over {applied} cases");
    }
}

#[test]
fn a_zero_length_double_support_takes_the_classical_reset() {
    let m = VariabilityModel::bundled(Version::V2).unwrap();
    let (worst, applied) = run_two_domain(&m, zero_length_double_support_is_the_classical_impact);
    assert_eq!(applied, CASES);
    eprintln!("zero-length double support: worst {worst:e} over {applied} cases");
}
