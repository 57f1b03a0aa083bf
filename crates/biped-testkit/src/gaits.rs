//! The controlled reference walkers and their known fixed points: the three subjects' designed
//! gaits of the human model (`fixtures/gaits/`) and the three-link walker's period-one orbit
//! (Westervelt et al. 2007), each built once per test binary.

use biped_control::human::fixture::GaitFixture;
use biped_control::human::gait::Gait;
use biped_control::hzd::three_link::{self, ThreeLinkResult};
use biped_model::Subject;
use std::sync::OnceLock;

fn index(subject: Subject) -> usize {
    Subject::ALL
        .iter()
        .position(|&s| s == subject)
        .expect("Subject::ALL lists every subject")
}

/// The committed gait file of `subject`, as read (settings, targets and fit included).
///
/// # Panics
/// If the bundled file does not read (`cargo xtask design-gaits` writes them; tests rely on them).
pub fn fixture(subject: Subject) -> &'static GaitFixture {
    static FIXTURES: [OnceLock<GaitFixture>; Subject::ALL.len()] =
        [const { OnceLock::new() }; Subject::ALL.len()];
    FIXTURES[index(subject)].get_or_init(|| {
        GaitFixture::bundled(subject).expect("committed gait fixture (cargo xtask design-gaits)")
    })
}

/// The typed periodic gait of `subject`: its fixed point (q⁺, q̇⁺), motion, phase and model.
///
/// # Panics
/// As [`fixture`].
pub fn gait(subject: Subject) -> &'static Gait {
    static GAITS: [OnceLock<Gait>; Subject::ALL.len()] =
        [const { OnceLock::new() }; Subject::ALL.len()];
    GAITS[index(subject)].get_or_init(|| {
        fixture(subject)
            .gait()
            .expect("the committed gait fixture is a valid gait")
    })
}

/// The three-link walker's period-one orbit after the book's transient
/// ([`three_link::DEFAULT_STEPS`] steps).
///
/// # Panics
/// If the example does not walk (it does; tests rely on it).
pub fn three_link_orbit() -> &'static ThreeLinkResult {
    static ORBIT: OnceLock<ThreeLinkResult> = OnceLock::new();
    ORBIT.get_or_init(|| {
        three_link::run(three_link::DEFAULT_STEPS).expect("the book's example walks")
    })
}
