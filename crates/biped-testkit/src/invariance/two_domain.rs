//! The two-domain cycle's resets (docs/double-support.md): the heel strike with both feet down
//! starts double support on its curves, lift-off's identity reset hands the state to single
//! support, whose curves continue it, and a zero-length double support is the classical impact.

use super::violation::{
    Checked, InvarianceViolation, eom_double_support_command, impact_command, within,
};
use biped_control::human::two_domain::TwoDomainGait;
use biped_control::hzd::controller::{Actuators, Controller};
use biped_control::hzd::motion::MeanMotion;
use biped_hybrid::{Domain, StepOptions, WalkingReset, join, split};
use biped_variability::VariabilityModel;
use biped_variability::generator::{Generator, StepDraw, StepMotion};
use biped_variability::two_domain::{
    DoubleSupportTerms, DrawingDoubleSupport, DrawingSingleSupport, LiftOffMatch, LiftOffMotion,
    designed_lift_off_gap,
};
use nalgebra::SVector;
use std::cell::{Cell, RefCell};

/// The double support's joint outputs just after the heel strike \[rad\], and single support's
/// outputs just after lift-off: their draws' first harmonics take the invariant value, so
/// rounding only; the bound.
pub const CURVE_START_TOLERANCE: f64 = 1e-9;
/// Their rates \[rad/s\].
pub const CURVE_RATE_TOLERANCE: f64 = 1e-9;
/// Lift-off's reset is the identity: the state it hands on, to the bit (any difference is a
/// reset that is not the identity).
pub const LIFT_OFF_TOLERANCE: f64 = 0.0;
/// A zero-length double support's heel strike against `biped_hybrid::impact` \[state units\]:
/// the same computation, so equal to the bit; any difference is another reset.
pub const CLASSICAL_RESET_TOLERANCE: f64 = 0.0;

type State = (SVector<f64, 6>, SVector<f64, 6>);

/// A heel strike of a two-domain walk: the gait, the variability model its draws take, the
/// walk's stream, the pre-impact state (q⁻, q̇⁻) and, for lift-off, the state at which the
/// trailing foot lifts.
#[derive(Clone, Copy, Debug)]
pub struct TwoDomainCase<'a> {
    /// The gait.
    pub gait: &'a TwoDomainGait,
    /// The variability model (phase clock).
    pub variability: &'a VariabilityModel,
    /// The stream's seed (walk index 0).
    pub seed: u64,
    /// The state just before the heel strike.
    pub pre_impact: State,
    /// The state at lift-off.
    pub lift_off: State,
}

fn witness<const D: usize>(
    domain: &dyn Domain<
        D,
        Label = biped_hybrid::WalkingDomain,
        Failure = biped_hybrid::StepFailure,
        Reset = WalkingReset<6, 8>,
    >,
    name: &str,
) -> Option<usize> {
    domain.witnesses().iter().position(|w| w.name == name)
}

impl TwoDomainCase<'_> {
    fn describe(&self) -> String {
        format!(
            "{} subject's two-domain gait, variability version {}, seed {}",
            self.gait.subject, self.variability.version, self.seed
        )
    }

    fn unevaluable(&self, property: &'static str, reason: String) -> InvarianceViolation {
        InvarianceViolation::Unevaluable {
            property,
            reason,
            case: self.describe(),
            reproduce: vec![impact_command(
                &self.gait.model,
                &self.pre_impact.0,
                &self.pre_impact.1,
            )],
        }
    }

    /// The cycle's heel strike at the pre-impact state: the post-impact state and whether both
    /// feet stayed down.
    fn heel_strike(
        &self,
        property: &'static str,
        tolerance: Option<f64>,
    ) -> Result<(State, bool), InvarianceViolation> {
        let mut cycle = self.gait.cycle(StepOptions::default());
        if let Some(t) = tolerance {
            cycle = cycle.with_trailing_pull_tolerance(t);
        }
        let single = cycle.single_support();
        let touchdown = witness::<12>(single, "touchdown")
            .ok_or_else(|| self.unevaluable(property, "no touchdown witness".into()))?;
        let x = join::<6, 12>(&self.pre_impact.0, &self.pre_impact.1);
        match Domain::<12>::reset(single, touchdown, 0.0, &x, &x) {
            Ok((x_plus, WalkingReset::Touchdown(td))) => {
                Ok((split::<6, 12>(&x_plus), td.double_support.is_some()))
            }
            Ok((_, other)) => Err(self.unevaluable(property, format!("reset yields {other:?}"))),
            Err(f) => Err(self.unevaluable(property, format!("heel strike: {f}"))),
        }
    }
}

/// Property: after a heel strike that keeps both feet down, the double support's draw makes
/// its joint curves start on the post-impact state (outputs within [`CURVE_START_TOLERANCE`],
/// rates within [`CURVE_RATE_TOLERANCE`]). `NotApplicable` where the heel strike lifts the
/// trailing foot.
pub fn double_support_starts_on_the_heel_strike(
    case: &TwoDomainCase<'_>,
) -> Result<Checked, InvarianceViolation> {
    const PROPERTY: &str = "double support's curves start on the post-impact state";
    let ((q, dq), kept) = case.heel_strike(PROPERTY, None)?;
    if !kept {
        return Ok(Checked::NotApplicable(
            "the heel strike lifted the trailing foot",
        ));
    }
    let g = case.gait;
    let generator = RefCell::new(Generator::new(case.variability, 1.0, case.seed, 0));
    let mut drawing = DrawingDoubleSupport::new(
        g.double_controller()
            .with_terms(DoubleSupportTerms::none(g.double_support_duration)),
        &generator,
    );
    biped_hybrid::ClosedLoop::enter(&mut drawing, &q, &dq);
    let (_, y, dy) = drawing.controller.outputs::<6, 8>(&q, &dq);
    let exceeded = |quantity: &'static str| {
        move |error, tolerance| InvarianceViolation::Exceeded {
            property: PROPERTY,
            quantity: quantity.into(),
            error,
            tolerance,
            case: case.describe(),
            reproduce: vec![
                impact_command(&g.model, &case.pre_impact.0, &case.pre_impact.1),
                eom_double_support_command(&g.model, &q, &dq),
            ],
        }
    };
    within(
        y.amax(),
        CURVE_START_TOLERANCE,
        exceeded("max |y| of the joint outputs"),
    )?;
    within(
        dy.amax(),
        CURVE_RATE_TOLERANCE,
        exceeded("max |dy/dt| of the joint outputs"),
    )?;
    Ok(Checked::Held {
        error: y.amax().max(dy.amax()),
        tolerance: CURVE_START_TOLERANCE.max(CURVE_RATE_TOLERANCE),
    })
}

/// Property (single support's invariance weight 1, coefficients unclamped): lift-off's reset
/// hands on the state unchanged ([`LIFT_OFF_TOLERANCE`]), and single support's draw there,
/// after the double support drawn at the heel strike (its terms handed over for the force
/// match), makes its curves continue the state: outputs and rates within
/// [`CURVE_START_TOLERANCE`], [`CURVE_RATE_TOLERANCE`].
pub fn single_support_continues_at_lift_off(
    case: &TwoDomainCase<'_>,
) -> Result<Checked, InvarianceViolation> {
    const PROPERTY: &str = "single support's curves continue the lift-off state";
    let g = case.gait;
    let ((q_hs, dq_hs), _) = case.heel_strike(PROPERTY, None)?;
    let opts = StepOptions::default();
    let cycle = g.cycle(opts);
    let double = cycle.double_support();
    let lift = witness::<12>(double, "trailing foot lift-off")
        .ok_or_else(|| case.unevaluable(PROPERTY, "no lift-off witness".into()))?;
    let x = join::<6, 12>(&case.lift_off.0, &case.lift_off.1);
    let (x_after, yielded) = Domain::<12>::reset(double, lift, 0.0, &x, &x)
        .map_err(|f| case.unevaluable(PROPERTY, format!("lift-off: {f}")))?;
    let reproduce = vec![eom_double_support_command(
        &g.model,
        &case.lift_off.0,
        &case.lift_off.1,
    )];
    if yielded != WalkingReset::LiftOff {
        return Err(case.unevaluable(PROPERTY, format!("lift-off yields {yielded:?}")));
    }
    let jump = (x_after - x).amax();
    within(jump, LIFT_OFF_TOLERANCE, |error, tolerance| {
        InvarianceViolation::Exceeded {
            property: PROPERTY,
            quantity: "max |x+ - x-| of lift-off's reset".into(),
            error,
            tolerance,
            case: case.describe(),
            reproduce: reproduce.clone(),
        }
    })?;
    let (q, dq) = split::<6, 12>(&x_after);
    let t_single = g.step_period - g.double_support_duration;
    let generator = RefCell::new(Generator::new(case.variability, t_single, case.seed, 0));
    let handoff = Cell::new(None);
    let no_terms = DoubleSupportTerms::none(g.double_support_duration);
    let mut ds = DrawingDoubleSupport::new(g.double_controller().with_terms(no_terms), &generator)
        .handing_off_to(&handoff);
    biped_hybrid::ClosedLoop::enter(&mut ds, &q_hs, &dq_hs);
    let phase = g.single.phase();
    let mut ss = DrawingSingleSupport::new(
        Controller::new(
            &g.model,
            LiftOffMotion {
                step: StepMotion::new(MeanMotion::new(g.single.motion), StepDraw::NONE, t_single),
                matching: LiftOffMatch::NONE,
            },
            phase,
            Actuators::human6(),
            Default::default(),
        ),
        &generator,
    )
    .after_double_support(
        g.double_controller().with_terms(no_terms),
        &handoff,
        designed_lift_off_gap(g, &opts),
    );
    biped_hybrid::ClosedLoop::enter(&mut ss, &q, &dq);
    let (_, _, y, dy) = ss.controller.output_state(&q, &dq);
    let exceeded = |quantity: &'static str| {
        let reproduce = reproduce.clone();
        move |error, tolerance| InvarianceViolation::Exceeded {
            property: PROPERTY,
            quantity: quantity.into(),
            error,
            tolerance,
            case: case.describe(),
            reproduce,
        }
    };
    within(
        y.amax(),
        CURVE_START_TOLERANCE,
        exceeded("max |y| after lift-off"),
    )?;
    within(
        dy.amax(),
        CURVE_RATE_TOLERANCE,
        exceeded("max |dy/dt| after lift-off"),
    )?;
    Ok(Checked::Held {
        error: y.amax().max(dy.amax()),
        tolerance: CURVE_START_TOLERANCE.max(CURVE_RATE_TOLERANCE),
    })
}

/// Property: with every double support of zero length (the trailing-pull tolerance at −∞), the
/// cycle's heel strike is the classical impact ([`biped_hybrid::impact`]) to the bit
/// ([`CLASSICAL_RESET_TOLERANCE`]) and single support follows.
pub fn zero_length_double_support_is_the_classical_impact(
    case: &TwoDomainCase<'_>,
) -> Result<Checked, InvarianceViolation> {
    const PROPERTY: &str = "a zero-length double support takes the classical reset";
    let ((q, dq), kept) = case.heel_strike(PROPERTY, Some(f64::NEG_INFINITY))?;
    let (qm, dqm) = case.pre_impact;
    let classical = biped_hybrid::impact(&case.gait.model, &qm, &dqm)
        .map_err(|e| case.unevaluable(PROPERTY, format!("classical impact: {e}")))?;
    if kept {
        return Err(case.unevaluable(PROPERTY, "both feet stayed down".into()));
    }
    let error = (q - classical.q_plus)
        .amax()
        .max((dq - classical.dq_plus).amax());
    within(error, CLASSICAL_RESET_TOLERANCE, |error, tolerance| {
        InvarianceViolation::Exceeded {
            property: PROPERTY,
            quantity: "max |x+ - impact(x-)|".into(),
            error,
            tolerance,
            case: case.describe(),
            reproduce: vec![impact_command(&case.gait.model, &qm, &dqm)],
        }
    })
}
