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

pub(crate) fn random_slope(rng: &mut Rng) -> f64 {
    rng.uniform(-0.2, 0.2)
}

pub(crate) fn random_compass(rng: &mut Rng) -> CompassParams {
    let d = Compass::DEFAULT;
    CompassParams {
        m_hip: rng.around(d.m_hip),
        m_leg: rng.around(d.m_leg),
        a: rng.around(d.a),
        b: rng.around(d.b),
        g: rng.around(d.g),
        slope: random_slope(rng),
    }
}

pub(crate) fn random_roundfoot(rng: &mut Rng) -> RoundfootParams {
    let d = RoundFoot::DEFAULT;
    RoundfootParams {
        m_hip: rng.around(d.m_hip),
        m_leg: rng.around(d.m_leg),
        c: rng.around(d.c),
        inertia: rng.around(d.inertia),
        l: rng.around(d.l),
        radius: rng.around(d.radius),
        g: rng.around(d.g),
        slope: random_slope(rng),
    }
}

pub(crate) fn random_threelink(rng: &mut Rng) -> ThreelinkParams {
    let d = ThreeLink::DEFAULT;
    ThreelinkParams {
        r: rng.around(d.r),
        m_leg: rng.around(d.m_leg),
        m_hip: rng.around(d.m_hip),
        m_torso: rng.around(d.m_torso),
        l_torso: rng.around(d.l_torso),
        g: rng.around(d.g),
        slope: random_slope(rng),
    }
}

/// Around the average subject, with the parameters whose defaults are zero (slope, ankle offset
/// angle, foot COM offset) made clearly non-zero: a zero default would hide any term they enter.
pub(crate) fn random_human6(rng: &mut Rng) -> Human6Params {
    let d = *Human6::for_subject(Subject::Average).params();
    let sign = if rng.uniform(0.0, 1.0) < 0.5 {
        -1.0
    } else {
        1.0
    };
    Human6Params {
        m_hat: rng.around(d.m_hat),
        m_thigh: rng.around(d.m_thigh),
        m_shank: rng.around(d.m_shank),
        m_foot: rng.around(d.m_foot),
        l_thigh: rng.around(d.l_thigh),
        l_shank: rng.around(d.l_shank),
        c_thigh: rng.around(d.c_thigh),
        c_shank: rng.around(d.c_shank),
        i_thigh: rng.around(d.i_thigh),
        i_shank: rng.around(d.i_shank),
        i_foot: rng.around(d.i_foot),
        radius: rng.around(d.radius),
        ankle_offset: rng.uniform(0.005, 0.05),
        ankle_offset_angle: sign * rng.uniform(0.1, 1.5),
        foot_com_offset: rng.uniform(0.01, 0.08),
        g: rng.around(d.g),
        slope: random_slope(rng),
    }
}
