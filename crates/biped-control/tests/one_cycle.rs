//! One walking cycle for every gait (docs/architecture.md, "The cycle"): a two-domain cycle
//! whose double support has zero length, the classical impact taken at every heel strike, walks
//! the single-support gait exactly as single support alone does.

use biped_hybrid::{
    OneDomain, PassiveDoubleSupport, SingleSupport, TwoDomainCycle, Walker, WalkingDomain,
    WalkingStep,
};
use biped_model::Subject;
use biped_testkit::gaits::gait;
use nalgebra::SVector;

/// Largest difference of two steps' durations, advances and end states.
fn difference(a: &WalkingStep<6, 8>, b: &WalkingStep<6, 8>) -> f64 {
    let state = |s: &WalkingStep<6, 8>| {
        let (q, dq) = s.next_state();
        SVector::<f64, 24>::from_fn(|i, _| match i {
            0..6 => q[i],
            6..12 => dq[i - 6],
            12..18 => s.q_minus[i - 12],
            _ => s.dq_minus[i - 18],
        })
    };
    let scalars = [
        (a.duration() - b.duration()).abs(),
        (a.advance - b.advance).abs(),
        (a.touchdown.length - b.touchdown.length).abs(),
        (a.touchdown.contact_travel - b.touchdown.contact_travel).abs(),
    ];
    scalars
        .into_iter()
        .fold((state(a) - state(b)).amax(), f64::max)
}

#[test]
fn a_zero_length_double_support_reproduces_the_single_support_walk() {
    for subject in Subject::ALL {
        let g = gait(subject);
        let model = g.model();
        let opts = biped_control::human::walk::walk_options(g);
        let (q0, dq0) = g.fixed_point();
        // Off the orbit, so that the steps differ from one another and from the fixed point.
        let dq_start = dq0 * 1.03;
        let single = OneDomain(SingleSupport::new(model, g.controller(), opts));
        let mut alone = Walker::<_, _, 6, 8, 12>::new(
            model,
            single,
            q0,
            dq_start,
            WalkingDomain::SingleSupport,
            opts,
        );
        // The double support's closed loop is never used: no heel strike keeps both feet down.
        let two = TwoDomainCycle::new(
            model,
            PassiveDoubleSupport(model),
            g.controller(),
            opts,
            2.0,
        )
        .with_trailing_pull_tolerance(f64::NEG_INFINITY);
        let mut cycle = Walker::<_, _, 6, 8, 12>::new(
            model,
            two,
            q0,
            dq_start,
            WalkingDomain::SingleSupport,
            opts,
        );
        for k in 0..12 {
            let a = alone.step().expect("single support walks");
            let b = cycle
                .step()
                .expect("the zero-length two-domain cycle walks");
            assert_eq!(b.double_support_duration, 0.0, "{subject:?} step {k}");
            assert_eq!(
                b.double_support_stats.rhs_evals, 0,
                "no double support, no work in it"
            );
            assert!(b.lift_off.is_none() && b.touchdown.double_support.is_none());
            assert_eq!(b.next_domain(), WalkingDomain::SingleSupport);
            assert_eq!(cycle.start_domain(), WalkingDomain::SingleSupport);
            let d = difference(&a, &b);
            assert!(
                d <= 1e-9,
                "{subject:?} step {k}: the cycles differ by {d:e}"
            );
        }
    }
}

/// The tolerance is what decides: at its default the same heel strikes keep both feet down
/// (the trailing pull is inside it), so the next cycle starts in double support.
#[test]
fn at_the_default_tolerance_the_heel_strike_keeps_both_feet_down() {
    let g = gait(Subject::Average);
    let model = g.model();
    let opts = biped_control::human::walk::walk_options(g);
    let (q0, dq0) = g.fixed_point();
    let two = TwoDomainCycle::new(
        model,
        PassiveDoubleSupport(model),
        g.controller(),
        opts,
        2.0,
    );
    let mut walker =
        Walker::<_, _, 6, 8, 12>::new(model, two, q0, dq0, WalkingDomain::SingleSupport, opts);
    let step = walker
        .step()
        .expect("single support walks to its heel strike");
    assert!(step.touchdown.double_support.is_some());
    assert_eq!(walker.start_domain(), WalkingDomain::DoubleSupport);
}

/// A two-domain step says how its work splits between its domains: the double support's part
/// is its segment's, the single support's the rest, and both did work.
#[test]
fn a_two_domain_step_reports_its_double_supports_share_of_the_work() {
    let two =
        biped_control::human::fixture::two_domain::TwoDomainGaitFixture::bundled(Subject::Average)
            .and_then(|f| f.gait())
            .expect("the bundled two-domain gait");
    let opts = biped_control::human::walk::walk_options(gait(Subject::Average));
    let mut cycle = two.cycle(opts);
    let step = biped_hybrid::walking_step::<_, _, 6, 8, 12>(
        &two.model,
        &mut cycle,
        WalkingDomain::DoubleSupport,
        &two.q_plus,
        &two.dq_plus,
        &opts,
        None,
    )
    .expect("the periodic two-domain step");
    let (all, ds) = (step.stats, step.double_support_stats);
    assert!(step.double_support_duration > 0.0);
    assert!(ds.accepted > 0 && ds.rhs_evals > 0, "{ds:?}");
    assert!(
        ds.accepted < all.accepted && ds.rhs_evals < all.rhs_evals && ds.rejected <= all.rejected,
        "{ds:?} of {all:?}"
    );
}
