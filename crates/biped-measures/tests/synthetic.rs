//! DFA on series with known scaling: white noise (α = 0.5), its running sum (α = 1.5), and
//! exact fractional Gaussian noise (α ≈ H), all seeded.

use biped_measures::dfa;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn white(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| StandardNormal.sample(&mut rng)).collect()
}

fn cumsum(x: &[f64]) -> Vec<f64> {
    let mut s = 0.0;
    x.iter()
        .map(|v| {
            s += v;
            s
        })
        .collect()
}

/// Exact fractional Gaussian noise of Hurst exponent `h` by Hosking's method: each value is
/// drawn from its Gaussian conditional on all earlier ones, with the conditional mean and
/// variance from the Durbin–Levinson recursion on the fGn autocovariance
/// γ(k) = ½(|k+1|^{2H} − 2|k|^{2H} + |k−1|^{2H}). O(n²).
fn fgn_hosking(n: usize, h: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let p = 2.0 * h;
    let gamma: Vec<f64> = (0..n)
        .map(|k| {
            let k = k as f64;
            0.5 * ((k + 1.0).powf(p) - 2.0 * k.powf(p) + (k - 1.0).abs().powf(p))
        })
        .collect();
    let mut x = vec![0.0; n];
    // φ_{t,j}, j = 1..=t, of the current and the previous order.
    let mut phi = vec![0.0; n];
    let mut prev = vec![0.0; n];
    let mut v = gamma[0];
    let mut z = || -> f64 { StandardNormal.sample(&mut rng) };
    x[0] = v.sqrt() * z();
    for t in 1..n {
        let acc: f64 = gamma[t] - (1..t).map(|j| prev[j] * gamma[t - j]).sum::<f64>();
        let ptt = acc / v;
        for j in 1..t {
            phi[j] = prev[j] - ptt * prev[t - j];
        }
        phi[t] = ptt;
        v *= 1.0 - ptt * ptt;
        let mean: f64 = (1..=t).map(|j| phi[j] * x[t - j]).sum();
        x[t] = mean + v.sqrt() * z();
        std::mem::swap(&mut phi, &mut prev);
    }
    x
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

// Observed over seeds 0..20 with N = 4096 (box sizes 16..455) (the fGn test below uses seeds
// 100..108: means 0.310, 0.752, 0.903):
//   white noise   α 0.447 … 0.527, mean 0.492 (SD 0.022)
//   running sum   α 1.387 … 1.558, mean 1.468 (SD 0.04; DFA-1 reads a random walk a little low)
//   fGn H = 0.75  α 0.678 … 0.793, mean 0.736
//   fGn H = 0.90  α 0.815 … 0.953, mean 0.880
//   fGn H = 0.30  α 0.266 … 0.326, mean 0.300
// Hence: each white-noise seed within 0.5 ± 0.07 (worst seen 0.053 off); the running sum and
// fGn on the mean over seeds (the per-seed spread, up to 0.11 for the walk, is the estimator's,
// not the implementation's), within ± 0.07 and ± 0.06 (worst seen mean offset ≈ 0.03).
//
// Checked by hand against broken variants of `dfa` (then reverted):
//   * profile = x instead of its cumulative sum: white noise gives α ≈ 0.0 → white_noise fails
//     (and every other test here);
//   * forward boxes only: these tests still pass (the layout matters little for long series),
//     but `human_series::alpha_with_the_crates_box_sizes` fails (S206 0.9997 vs 0.9311);
//   * largest box ⌊N/9⌋ instead of N/9: `dfa::tests::box_sizes_of_the_fixtures` and the
//     human-series pin fail;
//   * floor without its tolerance: `dfa::tests::box_sizes_end_exactly_at_16_and_n_over_9`
//     fails (N = 585 ends at 64); nothing else does, the fixtures' N are not affected.

const N: usize = 4096;
const SEEDS: std::ops::Range<u64> = 0..12;

#[test]
fn white_noise_has_alpha_one_half() {
    let alphas: Vec<f64> = SEEDS.map(|s| dfa(&white(N, s)).unwrap().alpha).collect();
    println!("white noise: {alphas:.3?}, mean {:.4}", mean(&alphas));
    for (s, a) in SEEDS.zip(&alphas) {
        assert!((a - 0.5).abs() < 0.07, "seed {s}: alpha {a}");
    }
    assert!((mean(&alphas) - 0.5).abs() < 0.03, "mean {}", mean(&alphas));
}

#[test]
fn random_walk_has_alpha_three_halves() {
    let alphas: Vec<f64> = SEEDS
        .map(|s| dfa(&cumsum(&white(N, s))).unwrap().alpha)
        .collect();
    println!("running sum: {alphas:.3?}, mean {:.4}", mean(&alphas));
    for (s, a) in SEEDS.zip(&alphas) {
        assert!((a - 1.5).abs() < 0.15, "seed {s}: alpha {a}");
    }
    assert!((mean(&alphas) - 1.5).abs() < 0.07, "mean {}", mean(&alphas));
}

#[test]
fn fractional_gaussian_noise_has_alpha_h() {
    for h in [0.3, 0.75, 0.9] {
        let alphas: Vec<f64> = (0..8)
            .map(|s| dfa(&fgn_hosking(N, h, 100 + s)).unwrap().alpha)
            .collect();
        println!("fGn H = {h}: {alphas:.3?}, mean {:.4}", mean(&alphas));
        assert!(
            (mean(&alphas) - h).abs() < 0.06,
            "H = {h}: mean {}",
            mean(&alphas)
        );
        for a in &alphas {
            assert!((a - h).abs() < 0.15, "H = {h}: alpha {a}");
        }
    }
}

#[test]
fn hosking_generator_has_the_fgn_covariance() {
    // Check the generator itself: lag-1 sample autocorrelation of fGn is 2^{2H−1} − 1
    // (0.4142 for H = 0.75), and the variance is 1.
    let x: Vec<f64> = (0..4).flat_map(|s| fgn_hosking(N, 0.75, s)).collect();
    let m = mean(&x);
    let var = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64;
    let r1 = biped_measures::lag1_autocorrelation("fgn", &x).unwrap();
    assert!((var - 1.0).abs() < 0.1, "variance {var}");
    assert!((r1 - (2f64.powf(0.5) - 1.0)).abs() < 0.03, "r1 {r1}");
}
