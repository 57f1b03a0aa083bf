//! A streaming long-memory noise source (docs/variability.md, "Persistence"): an approximation
//! of unit-variance fractional Gaussian noise (fGn) of Hurst exponent H, one value per step,
//! as a sum of independent AR(1) processes with time constants τᵢ = 2ⁱ steps plus white noise.
//!
//! fGn's autocovariance γ(k) = ½(|k+1|^{2H} − 2|k|^{2H} + |k−1|^{2H}) decays as
//! H(2H−1)k^{2H−2}. A mixture Σ wᵢ e^{−k/τᵢ} over geometrically spaced τᵢ (ratio r) with
//! wᵢ = C τᵢ^{2H−2} decays as C Γ(2−2H) k^{2H−2} / ln r, so C = H(2H−1) ln r / Γ(2−2H) matches
//! the power law; white noise takes the rest of the unit variance (it exists: Σ wᵢ < 1 for every
//! H in range, tested). Each component starts from its stationary distribution, so the process
//! is stationary from its first value: no warm-up, no precomputation, any length. The
//! components' time constants (1 … 2²³ steps) reach far beyond the longest walk (10⁴ steps);
//! the slower ones the power law would add are folded into the slowest.

use rand::Rng;
use rand_chacha::ChaCha20Rng;
use rand_distr::StandardNormal;

/// Number of AR(1) components.
pub const COMPONENTS: usize = 24;
/// Ratio of consecutive time constants (τᵢ = r^i steps, i = 0 … [`COMPONENTS`] − 1).
pub const TIME_CONSTANT_RATIO: f64 = 2.0;
/// Smallest Hurst exponent (0.5: white noise, no memory).
pub const MIN_HURST: f64 = 0.5;
/// Largest Hurst exponent: above it the truncated mixture's long lags fall far short of fGn's.
pub const MAX_HURST: f64 = 0.95;

/// The mixture's coefficients for one Hurst exponent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LongMemoryWeights {
    /// Hurst exponent H.
    pub hurst: f64,
    /// Each component's AR(1) coefficient φᵢ = e^{−1/τᵢ}.
    pub phi: [f64; COMPONENTS],
    /// Each component's variance wᵢ.
    pub weight: [f64; COMPONENTS],
    /// The white noise's variance, 1 − Σ wᵢ.
    pub white: f64,
}

impl LongMemoryWeights {
    /// The mixture for Hurst exponent `hurst` in [`MIN_HURST`] … [`MAX_HURST`] (the variability
    /// model validates the range; outside it this clamps).
    pub fn new(hurst: f64) -> Self {
        let h = hurst.clamp(MIN_HURST, MAX_HURST);
        let c = h * (2.0 * h - 1.0) * TIME_CONSTANT_RATIO.ln() / gamma(2.0 - 2.0 * h);
        let mut phi = [0.0; COMPONENTS];
        let mut weight = [0.0; COMPONENTS];
        for i in 0..COMPONENTS {
            let tau = TIME_CONSTANT_RATIO.powi(i as i32);
            phi[i] = (-1.0 / tau).exp();
            weight[i] = c * tau.powf(2.0 * h - 2.0);
        }
        // The components beyond the last (τ > 2²³ steps) are all but constant over any walk:
        // their geometric sum of weights is folded into the last, so the long lags keep the
        // power law's full weight instead of losing the tail (14 % of γ(300) at H = 0.9).
        weight[COMPONENTS - 1] /= 1.0 - TIME_CONSTANT_RATIO.powf(2.0 * h - 2.0);
        let white = 1.0 - weight.iter().sum::<f64>();
        LongMemoryWeights {
            hurst: h,
            phi,
            weight,
            white,
        }
    }

    /// The process's exact autocovariance at `lag` steps (1 at lag 0).
    pub fn autocovariance(&self, lag: u64) -> f64 {
        let own: f64 = self
            .phi
            .iter()
            .zip(&self.weight)
            .map(|(p, w)| w * p.powf(lag as f64))
            .sum();
        own + if lag == 0 { self.white } else { 0.0 }
    }
}

/// The autocovariance of unit-variance fGn of Hurst exponent `hurst` at `lag` (the oracle).
pub fn fgn_autocovariance(hurst: f64, lag: u64) -> f64 {
    let k = lag as f64;
    let p = 2.0 * hurst;
    0.5 * ((k + 1.0).powf(p) - 2.0 * k.powf(p) + (k - 1.0).abs().powf(p))
}

/// The process itself: one value per call, from its own random stream.
#[derive(Clone, Debug)]
pub struct LongMemory {
    weights: LongMemoryWeights,
    /// Per component: √(wᵢ(1 − φᵢ²)), the gain of its innovation.
    innovation: [f64; COMPONENTS],
    white: f64,
    /// Each component's state, of variance wᵢ.
    state: [f64; COMPONENTS],
    rng: ChaCha20Rng,
}

impl LongMemory {
    /// The process of Hurst exponent `hurst` on `rng`, started from its stationary
    /// distribution.
    pub fn new(hurst: f64, mut rng: ChaCha20Rng) -> Self {
        let weights = LongMemoryWeights::new(hurst);
        let mut innovation = [0.0; COMPONENTS];
        let mut state = [0.0; COMPONENTS];
        for i in 0..COMPONENTS {
            innovation[i] = (weights.weight[i] * (1.0 - weights.phi[i] * weights.phi[i])).sqrt();
            state[i] = weights.weight[i].sqrt() * rng.sample::<f64, _>(StandardNormal);
        }
        LongMemory {
            weights,
            innovation,
            white: weights.white.max(0.0).sqrt(),
            state,
            rng,
        }
    }

    /// Its mixture.
    pub fn weights(&self) -> &LongMemoryWeights {
        &self.weights
    }

    /// The next value (mean 0, variance 1). The first value is the stationary start itself.
    pub fn next_value(&mut self) -> f64 {
        let mut x = self.white * self.rng.sample::<f64, _>(StandardNormal);
        for i in 0..COMPONENTS {
            x += self.state[i];
            self.state[i] = self.weights.phi[i] * self.state[i]
                + self.innovation[i] * self.rng.sample::<f64, _>(StandardNormal);
        }
        x
    }
}

/// Γ(x) for x > 0 (Lanczos, g = 7, nine coefficients; relative error below 1e-13).
pub fn gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        return std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}
