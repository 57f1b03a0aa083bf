//! The long-memory source against its oracles (docs/variability.md, "Persistence"): the
//! mixture's autocovariance against the exact fGn formula, the generated samples against the
//! mixture's own autocovariance, and DFA α of 10⁴ values against the Hurst exponent.

use biped_measures::{dfa, lag1_autocorrelation};
use biped_variability::persistence::{
    LongMemory, LongMemoryWeights, MAX_HURST, MIN_HURST, fgn_autocovariance, gamma,
};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;

fn series(hurst: f64, seed: u64, n: usize) -> Vec<f64> {
    let mut p = LongMemory::new(hurst, ChaCha20Rng::seed_from_u64(seed));
    (0..n).map(|_| p.next_value()).collect()
}

#[test]
fn gamma_matches_known_values() {
    let pi = std::f64::consts::PI;
    for (x, g) in [
        (1.0, 1.0),
        (2.0, 1.0),
        (5.0, 24.0),
        (0.5, pi.sqrt()),
        (1.5, pi.sqrt() / 2.0),
        (0.1, 9.513_507_698_668_732),
    ] {
        assert!(
            (gamma(x) / g - 1.0).abs() < 1e-12,
            "Γ({x}) = {} ≠ {g}",
            gamma(x)
        );
    }
}

#[test]
fn the_mixture_has_unit_variance_and_a_white_part_for_every_hurst_exponent() {
    for k in 0..=45 {
        let h = MIN_HURST + k as f64 * 0.01;
        let w = LongMemoryWeights::new(h);
        assert!(
            w.white > 0.0 && w.white <= 1.0,
            "H = {h}: white {}",
            w.white
        );
        assert!((w.autocovariance(0) - 1.0).abs() < 1e-12);
    }
    // H = 0.5 is white noise.
    let w = LongMemoryWeights::new(0.5);
    assert!(w.weight.iter().all(|x| *x == 0.0) && w.white == 1.0);
    assert_eq!(LongMemoryWeights::new(MAX_HURST).hurst, MAX_HURST);
}

#[test]
fn the_mixture_follows_the_exact_fgn_autocovariance() {
    // Over the lags DFA looks at in a 600-stride walk and a 10⁴-step series (16 … 1111), the
    // mixture's autocovariance is within 12 % of fGn's (the ripple of a geometric sum of
    // exponentials and the white part's missing short-lag correlation), and at lag 1 within 0.1.
    for h in [0.6, 0.75, 0.85, 0.9, 0.95] {
        let w = LongMemoryWeights::new(h);
        for lag in [16u64, 30, 60, 100, 300, 1000] {
            let (m, e) = (w.autocovariance(lag), fgn_autocovariance(h, lag));
            assert!(
                (m / e - 1.0).abs() < 0.12,
                "H = {h}, lag {lag}: {m} against {e}"
            );
        }
        let (m, e) = (w.autocovariance(1), fgn_autocovariance(h, 1));
        assert!((m - e).abs() < 0.1, "H = {h}, lag 1: {m} against {e}");
    }
}

#[test]
fn samples_have_the_mixtures_autocovariance() {
    // 2·10⁵ samples of H = 0.75: the sample autocovariance at lags 0, 1, 10 within 0.03 of the
    // mixture's exact values (the sampling SD at this length is about 0.01).
    let h = 0.75;
    let x = series(h, 11, 200_000);
    let w = LongMemoryWeights::new(h);
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    for lag in [0usize, 1, 10] {
        let c = x
            .iter()
            .zip(&x[lag..])
            .map(|(a, b)| (a - mean) * (b - mean))
            .sum::<f64>()
            / n;
        let e = w.autocovariance(lag as u64);
        assert!((c - e).abs() < 0.03, "lag {lag}: sample {c}, exact {e}");
    }
}

#[test]
fn dfa_alpha_of_ten_thousand_values_matches_the_hurst_exponent() {
    // The criterion: generated alone, 10⁴ steps, α within 0.05 of H; for one stream
    // each, and for the mean over five streams within 0.03.
    for h in [0.5, 0.6, 0.75, 0.9] {
        let alphas: Vec<f64> = (0..5)
            .map(|seed| dfa(&series(h, 100 + seed, 10_000)).unwrap().alpha)
            .collect();
        for a in &alphas {
            assert!((a - h).abs() < 0.05, "H = {h}: α {alphas:?}");
        }
        let mean = alphas.iter().sum::<f64>() / 5.0;
        assert!((mean - h).abs() < 0.03, "H = {h}: mean α {mean}");
    }
}

#[test]
fn a_stream_replays_bit_for_bit_and_streams_differ() {
    let a = series(0.9, 5, 1000);
    assert_eq!(a, series(0.9, 5, 1000));
    assert_ne!(a, series(0.9, 6, 1000));
    // Persistent: lag-1 clearly positive (fGn 0.9: 0.74).
    assert!(lag1_autocorrelation("x", &a).unwrap() > 0.4);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn the_autocovariance_is_positive_decreasing_and_below_one(h in 0.5f64..0.95, lag in 1u64..100_000) {
        let w = LongMemoryWeights::new(h);
        let (c0, c1) = (w.autocovariance(lag), w.autocovariance(lag + 1));
        prop_assert!(c0 >= 0.0 && c0 < 1.0);
        prop_assert!(c1 <= c0);
    }
}
