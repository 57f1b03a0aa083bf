//! Seeded random states and parameter sets.

use super::*;

/// SplitMix64: a tiny, fixed, dependency-free generator, so the states never change.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn new(stream: u64) -> Self {
        Rng(SEED ^ stream.wrapping_mul(0x9e37_79b9_7f4a_7c15))
    }
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    pub(crate) fn array<const M: usize>(&mut self, bound: f64) -> [f64; M] {
        std::array::from_fn(|_| self.uniform(-bound, bound))
    }
    /// `v` scaled by a random factor in [0.6, 1.4): keeps the magnitudes physical while making
    /// every parameter distinct, so swapped parameters cannot cancel out.
    pub(crate) fn around(&mut self, v: f64) -> f64 {
        v * self.uniform(0.6, 1.4)
    }
}

/// One test state: single-support (q, q̇), plus a floating-base position, extended velocity and
/// reference point for the angular momentum.
#[derive(Clone, Copy)]
pub(crate) struct RandomState<const N: usize, const NE: usize> {
    pub(crate) q: [f64; N],
    pub(crate) dq: [f64; N],
    pub(crate) base: [f64; 2],
    pub(crate) dqe: [f64; NE],
    pub(crate) about: [f64; 2],
}

impl<const N: usize, const NE: usize> RandomState<N, NE> {
    pub(crate) fn draw(rng: &mut Rng) -> Self {
        RandomState {
            q: rng.array(ANGLE_BOUND),
            dq: rng.array(RATE_BOUND),
            base: rng.array(1.0),
            dqe: rng.array(RATE_BOUND),
            about: rng.array(1.0),
        }
    }
}

/// A random parameter set around `defaults`, drawn field by field in the order of the model
/// description's `SPECS` (so a new parameter is drawn without touching this file): a slope
/// uniformly in ±0.2 rad; a parameter with a typical span uniformly in it (an angle with a random
/// sign), since a zero default would hide every term it enters; any other its default scaled by
/// [0.6, 1.4).
fn random_params<const K: usize>(
    rng: &mut Rng,
    specs: &[ParamSpec; K],
    defaults: [f64; K],
) -> [f64; K] {
    let mut out = defaults;
    for (value, spec) in out.iter_mut().zip(specs) {
        *value = match (spec.range, spec.typical) {
            (Range::Slope, _) => rng.uniform(-0.2, 0.2),
            (range, Some((lo, hi))) => {
                let sign = if range == Range::Angle && rng.uniform(0.0, 1.0) < 0.5 {
                    -1.0
                } else {
                    1.0
                };
                sign * rng.uniform(lo, hi)
            }
            (_, None) => rng.around(*value),
        };
    }
    out
}

pub(crate) fn random_compass(rng: &mut Rng) -> CompassParams {
    let d = Compass::DEFAULT.to_array();
    CompassParams::from_array(random_params(rng, &CompassParams::SPECS, d))
}

pub(crate) fn random_roundfoot(rng: &mut Rng) -> RoundfootParams {
    let d = RoundFoot::DEFAULT.to_array();
    RoundfootParams::from_array(random_params(rng, &RoundfootParams::SPECS, d))
}

pub(crate) fn random_threelink(rng: &mut Rng) -> ThreelinkParams {
    let d = ThreeLink::DEFAULT.to_array();
    ThreelinkParams::from_array(random_params(rng, &ThreelinkParams::SPECS, d))
}

/// Around the average subject; the parameters whose defaults are zero (slope, ankle offset
/// angle, foot COM offset) are drawn from their typical spans.
pub(crate) fn random_human6(rng: &mut Rng) -> Human6Params {
    let d = Human6::for_subject(Subject::Average).params().to_array();
    Human6Params::from_array(random_params(rng, &Human6Params::SPECS, d))
}
