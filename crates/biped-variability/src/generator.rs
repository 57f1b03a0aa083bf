//! The per-step generator (paper Sec. III-B, C; docs/variability.md): at every impact, from the
//! post-impact state, draw ω, then b (velocity hybrid invariance, eq. 10), then a (position
//! hybrid invariance, eq. 11) with the blend, build the correction polynomial (eqs. 12–15), and
//! compose h_c = h_cM + h_cV + h_cC.

use crate::model::{Clock, JointVariability, VariabilityModel};
use crate::persistence::LongMemory;
use biped_control::hzd::linalg;
use biped_control::hzd::motion::{CommandedMotion, MeanMotion};
use nalgebra::{SMatrix, SVector};
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, Normal as NormalDist};
use serde::Serialize;

/// Smallest frequency a draw may take \[rad/s\] (a normal draw can be ≤ 0).
pub const MIN_FREQUENCY: f64 = 0.5;
/// Shortest correction interval s_c − s⁺ for which a correction polynomial is built.
pub const MIN_CORRECTION_SPAN: f64 = 1e-3;

/// The correction polynomial of one joint: Σ cᵢ (s − s⁺)ⁱ on s ≤ s_c, zero after (eqs. 12–15).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Correction {
    /// Coefficients c₀…c₄ in powers of (s − s⁺).
    pub c: [f64; 5],
    /// s⁺.
    pub s_plus: f64,
    /// s_c.
    pub s_c: f64,
}

impl Correction {
    /// No correction.
    pub const ZERO: Correction = Correction {
        c: [0.0; 5],
        s_plus: 0.0,
        s_c: 0.0,
    };

    /// Solve the square 5×5 system: c(s⁺) = p, c′(s⁺) = v, c(s_c) = c′(s_c) = c″(s_c) = 0.
    pub fn solve(p: f64, v: f64, s_plus: f64, s_c: f64) -> Correction {
        let d = s_c - s_plus;
        // A span that is not finite (a NaN or infinite phase: a state that has already failed
        // numerically) gets no correction, as a too-short one does, never a panic below.
        if !(d >= MIN_CORRECTION_SPAN && d.is_finite()) {
            return Correction::ZERO;
        }
        let mut m = SMatrix::<f64, 5, 5>::zeros();
        m[(0, 0)] = 1.0;
        m[(1, 1)] = 1.0;
        for i in 0..5 {
            let fi = i as f64;
            m[(2, i)] = d.powi(i as i32);
            if i >= 1 {
                m[(3, i)] = fi * d.powi(i as i32 - 1);
            }
            if i >= 2 {
                m[(4, i)] = fi * (fi - 1.0) * d.powi(i as i32 - 2);
            }
        }
        let rhs = SVector::<f64, 5>::new(p, v, 0.0, 0.0, 0.0);
        let c = linalg::solve_vector(&m, &rhs, 1e-14)
            // det = 2 d⁶ ≠ 0, and with d ≥ MIN_CORRECTION_SPAN every pivot is far above the
            // solve's relative tolerance.
            .expect("the correction system is regular for a finite s_c − s⁺ ≥ MIN_CORRECTION_SPAN");
        Correction {
            c: [c[0], c[1], c[2], c[3], c[4]],
            s_plus,
            s_c,
        }
    }

    /// Where a set of corrections ends (the latest s_c of those drawn; `None`: none drawn):
    /// the commanded motion has a kink there (each correction is C² at its s_c).
    pub fn end_of(corrections: &[Correction]) -> Option<f64> {
        corrections
            .iter()
            .filter(|c| **c != Correction::ZERO)
            .map(|c| c.s_c)
            .reduce(f64::max)
    }

    /// (value, d/ds, d²/ds²) at s.
    pub fn eval(&self, s: f64) -> (f64, f64, f64) {
        self.eval_on(s, s)
    }

    /// On the piece that holds `at` (the polynomial before s_c, zero after), continued to s
    /// (docs/benchmarks.md).
    pub fn eval_on(&self, s: f64, at: f64) -> (f64, f64, f64) {
        if at >= self.s_c {
            return (0.0, 0.0, 0.0);
        }
        let x = s - self.s_plus;
        let c = &self.c;
        let v = c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * c[4])));
        let d = c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * 4.0 * c[4]));
        let dd = 2.0 * c[2] + x * (6.0 * c[3] + x * 12.0 * c[4]);
        (v, d, dd)
    }
}

/// The variability term of one joint: Σₖ aₖ cos(kωτ) + bₖ sin(kωτ), τ = (s − s⁺)T* (eq. 9).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Fourier {
    /// ω \[rad/s\].
    pub omega: f64,
    /// a₁, a₂ (a₂ = 0 for first-order joints) \[rad\].
    pub a: [f64; 2],
    /// b₁, b₂ \[rad\].
    pub b: [f64; 2],
    /// Order K.
    pub order: usize,
}

impl Fourier {
    /// No variability (a term before its first draw).
    pub const ZERO: Fourier = Fourier {
        omega: 1.0,
        a: [0.0; 2],
        b: [0.0; 2],
        order: 1,
    };

    /// (value, d/dt, d²/dt²) at time t since the step began ([`Clock::Time`]: τ = t).
    pub fn eval_in_time(&self, t: f64) -> (f64, f64, f64) {
        self.eval(t, 0.0, 1.0)
    }

    /// (value, d/ds, d²/ds²) at s for step start s⁺ and periodic step duration T*.
    pub fn eval(&self, s: f64, s_plus: f64, t_star: f64) -> (f64, f64, f64) {
        let tau = (s - s_plus) * t_star;
        // One sin_cos per joint, the second harmonic from the first by angle addition, written
        // out rather than looped (docs/benchmarks.md: the loop was a fifth of the terms' cost).
        let (sn1, cs1) = biped_model::sin_cos(self.omega * tau);
        let wt = self.omega * t_star;
        let value = self.a[0] * cs1 + self.b[0] * sn1;
        let mut v = 0.0 + value;
        let mut d = 0.0 + wt * (-self.a[0] * sn1 + self.b[0] * cs1);
        let mut dd = 0.0 - wt * wt * value;
        if self.order >= 2 {
            let (sn, cs) = (sn1 * cs1 + cs1 * sn1, cs1 * cs1 - sn1 * sn1);
            let wt = 2.0 * self.omega * t_star;
            let value = self.a[1] * cs + self.b[1] * sn;
            v += value;
            d += wt * (-self.a[1] * sn + self.b[1] * cs);
            dd -= wt * wt * value;
        }
        (v, d, dd)
    }

    /// Largest |coefficient|.
    pub fn max_magnitude(&self) -> f64 {
        self.a
            .iter()
            .chain(&self.b)
            .fold(0.0_f64, |m, c| m.max(c.abs()))
    }
}

/// The persistent offsets of one step (docs/variability.md, "Persistence"): oⱼ·r(s), r the
/// quintic smoothstep from 0 at s⁺ to 1 at `s_end` (value, slope and curvature zero at s⁺, so
/// the step starts where it would without it, and C² at `s_end`), 1 after.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Offset {
    /// oⱼ per joint, in output order \[rad\].
    pub value: [f64; 5],
    /// s⁺.
    pub s_plus: f64,
    /// Where the ramp reaches the full offset.
    pub s_end: f64,
}

impl Offset {
    /// No offset (a model without persistence).
    pub const NONE: Offset = Offset {
        value: [0.0; 5],
        s_plus: 0.0,
        s_end: 0.0,
    };

    /// Whether this is [`Offset::NONE`] (then it is left out of records).
    pub fn is_none(&self) -> bool {
        *self == Offset::NONE
    }

    /// Where the ramp ends (`None`: no offset): h″ is only C² there, a breakpoint.
    pub fn end(&self) -> Option<f64> {
        (!self.is_none()).then_some(self.s_end)
    }

    /// The ramp's (value, d/ds, d²/ds²) at s on the piece that holds `at`.
    pub fn ramp_on(&self, s: f64, at: f64) -> (f64, f64, f64) {
        let span = self.s_end - self.s_plus;
        // A step that starts within MIN_CORRECTION_SPAN of s_end, or on a phase that is not
        // finite, gets no offset (as it gets no correction), never a jump at its start.
        if !(span >= MIN_CORRECTION_SPAN && span.is_finite()) {
            return (0.0, 0.0, 0.0);
        }
        if at >= self.s_end {
            return (1.0, 0.0, 0.0);
        }
        let u = (s - self.s_plus) / span;
        // 10u³ − 15u⁴ + 6u⁵ and its derivatives.
        let r = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
        let dr = 30.0 * u * u * (1.0 + u * (-2.0 + u)) / span;
        let ddr = 60.0 * u * (1.0 + u * (-3.0 + 2.0 * u)) / (span * span);
        (r, dr, ddr)
    }
}

/// What was drawn for one step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepDraw {
    /// s⁺ of the step.
    pub s_plus: f64,
    /// The variability terms, joints in output order.
    pub fourier: [Fourier; 5],
    /// The correction polynomials.
    pub correction: [Correction; 5],
    /// The persistent offsets ([`Offset::NONE`] without persistence, and then not written).
    #[serde(skip_serializing_if = "Offset::is_none")]
    pub offset: Offset,
}

impl StepDraw {
    /// No terms at all (a motion before its first draw).
    pub const NONE: StepDraw = StepDraw {
        s_plus: 0.0,
        fourier: [Fourier::ZERO; 5],
        correction: [Correction::ZERO; 5],
        offset: Offset::NONE,
    };

    /// Largest |magnitude coefficient| over the joints.
    pub fn max_magnitude(&self) -> f64 {
        self.fourier
            .iter()
            .map(Fourier::max_magnitude)
            .fold(0.0, f64::max)
    }
}

/// The commanded motion of one step: h_cM + h_cV + h_cC (paper eq. 7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepMotion {
    /// h_cM.
    pub mean: MeanMotion<5, 6>,
    /// This step's terms.
    pub draw: StepDraw,
    /// T* \[s\].
    pub t_star: f64,
    /// The piece every term is evaluated on while a step integrates between breakpoints
    /// ([`CommandedMotion::set_segment`]); `None`: piece by piece at s.
    pub segment: Option<f64>,
    /// What the Fourier terms run on: with [`Clock::Time`] they are the motion's time terms
    /// ([`CommandedMotion::time_terms`]) and `eval` leaves them out.
    pub clock: Clock,
}

impl StepMotion {
    /// The motion of a step with `draw`.
    pub fn new(mean: MeanMotion<5, 6>, draw: StepDraw, t_star: f64) -> Self {
        StepMotion {
            mean,
            draw,
            t_star,
            segment: None,
            clock: Clock::Phase,
        }
    }

    /// This motion with its Fourier terms on `clock`.
    pub fn on_clock(mut self, clock: Clock) -> Self {
        self.clock = clock;
        self
    }
}

impl CommandedMotion<5> for StepMotion {
    fn set_segment(&mut self, at: Option<f64>) {
        self.segment = at;
    }

    /// The correction's end s_c (h″ has a kink there: c is C² by eqs. 12–15), the ends s = 0
    /// and s = 1 of the Bézier polynomial and the end of the mean motion's blend (h is C³
    /// there; docs/variability.md).
    fn breakpoints(&self) -> [f64; biped_control::hzd::motion::BREAKPOINTS] {
        let s_c = Correction::end_of(&self.draw.correction)
            .into_iter()
            .chain(self.draw.offset.end())
            .reduce(f64::max)
            .unwrap_or(f64::INFINITY);
        [s_c, 0.0, 1.0, 1.0 + self.mean.blend]
    }

    fn eval(&self, s: f64) -> (SVector<f64, 5>, SVector<f64, 5>, SVector<f64, 5>) {
        let at = self.segment.unwrap_or(s);
        let (mut h, mut dh, mut ddh) = self.mean.eval_on(s, at);
        let in_phase = self.clock == Clock::Phase;
        if !self.draw.offset.is_none() {
            let (r, dr, ddr) = self.draw.offset.ramp_on(s, at);
            for (j, o) in self.draw.offset.value.iter().enumerate() {
                h[j] += o * r;
                dh[j] += o * dr;
                ddh[j] += o * ddr;
            }
        }
        for j in 0..5 {
            let (cv, cd, cdd) = self.draw.correction[j].eval_on(s, at);
            h[j] += cv;
            dh[j] += cd;
            ddh[j] += cdd;
            if in_phase {
                let (v, d, dd) = self.draw.fourier[j].eval(s, self.draw.s_plus, self.t_star);
                h[j] += v;
                dh[j] += d;
                ddh[j] += dd;
            }
        }
        (h, dh, ddh)
    }

    const HAS_TIME_TERMS: bool = true;

    fn time_terms(&self, t: f64) -> Option<biped_control::hzd::motion::Jet<5>> {
        if self.clock == Clock::Phase {
            return None;
        }
        let (mut v, mut d, mut dd) = (SVector::zeros(), SVector::zeros(), SVector::zeros());
        for j in 0..5 {
            (v[j], d[j], dd[j]) = self.draw.fourier[j].eval_in_time(t);
        }
        Some((v, d, dd))
    }
}

/// The start-of-step differences the terms must absorb, per joint (docs/variability.md):
/// Δ_P = H0 q⁺ − h_cM(s⁺), Δ_V = H0 q̇⁺/ṡ⁺ − h_cM′(s⁺).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartDifference {
    /// s⁺.
    pub s_plus: f64,
    /// Δ_P.
    pub position: SVector<f64, 5>,
    /// Δ_V (per unit s).
    pub velocity: SVector<f64, 5>,
    /// ṡ⁺ \[1/s\]: a [`Clock::Time`] draw meets velocity invariance per second, Δ_V ṡ⁺.
    pub phase_rate: f64,
}

fn blend(w: &crate::model::Blend, random: f64, relationship: f64, invariance: f64) -> f64 {
    w.random * random + w.relationship * relationship + w.invariance * invariance
}

/// Where in a walk's ChaCha stream the persistent source's numbers start \[32-bit words\]: 2⁶⁴
/// words in, beyond any walk's draws (a few hundred words a step), so the draws of a model
/// without persistence are the same numbers as before, and with it they are unchanged too.
pub const PERSISTENCE_WORD_POS: u128 = 1 << 64;

/// Draws of one walk: a ChaCha stream from (seed, walk index), so any walk replays alone and
/// results do not depend on threads.
pub struct Generator<'m> {
    model: &'m VariabilityModel,
    t_star: f64,
    rng: ChaCha20Rng,
    /// The persistent offsets' source, on the same stream from [`PERSISTENCE_WORD_POS`]; `None`
    /// without persistence.
    persistent: Option<LongMemory>,
    /// The speed regulation's reference phase rate ṡ⁺₀: the first step's (a walk starts on its
    /// periodic orbit); `None` before the first draw.
    reference_rate: Option<f64>,
}

impl<'m> Generator<'m> {
    /// The generator of walk `walk_index` of a study with `seed`.
    pub fn new(model: &'m VariabilityModel, t_star: f64, seed: u64, walk_index: u64) -> Self {
        use rand::SeedableRng;
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        rng.set_stream(walk_index);
        let persistent = model.persistence.map(|p| {
            let mut own = rng.clone();
            own.set_word_pos(PERSISTENCE_WORD_POS);
            LongMemory::new(p.hurst, own)
        });
        Generator {
            model,
            t_star,
            rng,
            persistent,
            reference_rate: None,
        }
    }

    fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        if sd == 0.0 {
            return mean;
        }
        NormalDist::new(mean, sd)
            .expect("validated sd")
            .sample(&mut self.rng)
    }

    fn random_magnitude(&mut self, j: &JointVariability, extra_scale: f64) -> f64 {
        let m = self.model.magnitudes[j.magnitude];
        self.normal(m.mean, m.sd) * j.magnitude_scale * extra_scale
    }

    fn clamp(&self, j: &JointVariability, x: f64) -> f64 {
        let limit = j.range_limit(&self.model.magnitudes);
        x.clamp(-limit, limit)
    }

    /// The variability model it draws from.
    pub fn model(&self) -> &'m VariabilityModel {
        self.model
    }

    /// Draw the terms of the step that starts with difference `diff`.
    pub fn draw(&mut self, diff: &StartDifference) -> StepDraw {
        self.draw_on(diff, self.t_star, self.model.s_c, false)
    }

    /// [`Self::draw`] for a domain of nominal duration `t_star` whose correction ends at phase
    /// `s_c`; `continuous`: every first harmonic is the value that satisfies hybrid invariance
    /// (its blend's random and relationship parts left out, and not clamped to the range), so
    /// that the commanded function starts on the state (a double support:
    /// docs/double-support.md, "Variability").
    pub fn draw_on(
        &mut self,
        diff: &StartDifference,
        t_star: f64,
        s_c: f64,
        continuous: bool,
    ) -> StepDraw {
        let model = self.model;
        let joints = model.joints();
        let rel = model.relationships;
        let mut fourier = [Fourier::ZERO; 5];
        let mut correction = [Correction::ZERO; 5];
        // 1. Frequencies.
        for (j, jv) in joints.iter().enumerate() {
            let f = model.frequencies[jv.frequency];
            fourier[j].omega = self.normal(f.mean, f.sd).max(MIN_FREQUENCY);
            fourier[j].order = jv.order;
        }
        // Targets the variability covers: (1 − λ) of the difference where there is a correction.
        let mut target_p = [0.0; 5];
        let mut target_v = [0.0; 5];
        for (j, jv) in joints.iter().enumerate() {
            let (lp, lv) = if model.correction {
                (jv.lambda_p, jv.lambda_v)
            } else {
                (0.0, 0.0)
            };
            if model.correction {
                correction[j] = Correction::solve(
                    lp * diff.position[j],
                    lv * diff.velocity[j],
                    diff.s_plus,
                    s_c,
                );
            }
            target_p[j] = (1.0 - lp) * diff.position[j];
            target_v[j] = (1.0 - lv) * diff.velocity[j];
        }
        // 2. b (velocity, eq. 10), then 3. a (position, eq. 11), joints in order so the hip's
        // coefficients feed the knees' relationships.
        for pass in 0..2 {
            let velocity = pass == 0;
            let mut hip = [0.0; 2];
            for (j, jv) in joints.iter().enumerate() {
                let w = if velocity { &jv.blend_b } else { &jv.blend_a };
                let omega = fourier[j].omega;
                let extra = if j == 2 {
                    let c = rel.swing_knee_magnitude_from_frequency;
                    (c[0] + c[1] * omega + c[2] * omega * omega).abs()
                } else {
                    1.0
                };
                let r1 = self.random_magnitude(jv, extra);
                let r2 = if jv.order == 2 {
                    self.random_magnitude(jv, extra)
                } else {
                    0.0
                };
                let relation = |k: usize, first_random: f64| match j {
                    1 => {
                        rel.stance_knee_from_hip.slope * hip[k] + rel.stance_knee_from_hip.intercept
                    }
                    2 => rel.swing_knee_from_hip.slope * hip[k] + rel.swing_knee_from_hip.intercept,
                    3 if k == 1 => {
                        let l = rel.stance_ankle_second_from_first;
                        l.slope * first_random + l.intercept
                    }
                    3 => first_random,
                    _ => 0.0,
                };
                // Second harmonic first: random and relationship only (pure invariance puts
                // everything in the first harmonic).
                let c2 = if jv.order == 2 {
                    self.clamp(jv, blend(w, r2, relation(1, r1), 0.0))
                } else {
                    0.0
                };
                // First harmonic: the value that satisfies invariance given the second. In
                // phase the slope is per unit s (dτ/ds = T*), in time per second, where the
                // state's slope is Δ_V ṡ⁺.
                let (wt, target) = match model.clock {
                    Clock::Phase => (omega * t_star, target_v[j]),
                    Clock::Time => (omega, target_v[j] * diff.phase_rate),
                };
                let invariant = if velocity {
                    (target - 2.0 * wt * c2) / wt
                } else {
                    target_p[j] - c2
                };
                // Continuous: not clamped either, so that the curve starts on the state however
                // far it is (its amplitude is that of the state's difference).
                let c1 = if continuous {
                    invariant
                } else {
                    self.clamp(jv, blend(w, r1, relation(0, r1), invariant))
                };
                if velocity {
                    fourier[j].b = [c1, c2];
                } else {
                    fourier[j].a = [c1, c2];
                }
                if j == 0 {
                    hip = [c1, c2];
                }
            }
        }
        // 4. The persistent offsets: one value of the source per step, so a double support's
        // continuous draw (the same step's first domain) takes none.
        let offset = match (&mut self.persistent, model.persistence) {
            (Some(source), Some(p)) if !continuous => {
                let x = source.next_value();
                let reference = *self.reference_rate.get_or_insert(diff.phase_rate);
                let excess = diff.phase_rate / reference - 1.0;
                let mut value = [0.0; 5];
                for (j, v) in value.iter_mut().enumerate() {
                    *v = p.offset[j] * x + p.speed_correction[j] * excess;
                }
                Offset {
                    value,
                    s_plus: diff.s_plus,
                    s_end: s_c,
                }
            }
            _ => Offset::NONE,
        };
        StepDraw {
            s_plus: diff.s_plus,
            fourier,
            correction,
            offset,
        }
    }
}
