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
        eprintln!("H = {h}: α {alphas:?}");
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
        prop_assert!((0.0..1.0).contains(&c0));
        prop_assert!(c1 <= c0);
    }
}

mod in_the_generator {
    use biped_control::hzd::motion::{CommandedMotion, MeanMotion};
    use biped_model::Subject;
    use biped_testkit::gaits::gait;
    use biped_variability::generator::{Generator, Offset, StepMotion};
    use biped_variability::model::Persistence;
    use biped_variability::walk::{WalkSpec, start_difference, walk};
    use biped_variability::{VariabilityModel, Version};

    fn persistent(version: Version, hurst: f64, hip: f64) -> VariabilityModel {
        let mut m = VariabilityModel::bundled(version).unwrap();
        m.persistence = Some(Persistence {
            hurst,
            offset: [hip, 0.0, 0.0, 0.0, 0.0],
            speed_correction: [0.0; 5],
        });
        m
    }

    #[test]
    fn the_ramp_starts_flat_ends_flat_and_its_derivatives_are_exact() {
        let o = Offset {
            value: [0.01, 0.0, 0.0, 0.0, 0.0],
            s_plus: -0.02,
            s_end: 0.5,
        };
        assert_eq!(o.ramp_on(-0.02, -0.02), (0.0, 0.0, 0.0));
        let (r, dr, ddr) = o.ramp_on(0.5 - 1e-9, 0.5 - 1e-9);
        assert!((r - 1.0).abs() < 1e-12 && dr.abs() < 1e-8 && ddr.abs() < 1e-5);
        assert_eq!(o.ramp_on(0.7, 0.7), (1.0, 0.0, 0.0));
        let h = 1e-6;
        for s in [0.0, 0.1, 0.23, 0.4] {
            let (r, dr, ddr) = o.ramp_on(s, s);
            let (rp, drp, _) = o.ramp_on(s + h, s + h);
            let (rm, drm, _) = o.ramp_on(s - h, s - h);
            assert!((dr - (rp - rm) / (2.0 * h)).abs() < 1e-6, "slope at {s}");
            assert!(
                (ddr - (drp - drm) / (2.0 * h)).abs() < 1e-4,
                "curvature at {s}"
            );
            assert!((0.0..=1.0).contains(&r));
        }
        // Too short a span, or no finite phase: no offset at all.
        let late = Offset {
            s_plus: 0.4999,
            ..o
        };
        assert_eq!(late.ramp_on(0.6, 0.6), (0.0, 0.0, 0.0));
        let nan = Offset {
            s_plus: f64::NAN,
            ..o
        };
        assert_eq!(nan.ramp_on(0.2, 0.2), (0.0, 0.0, 0.0));
    }

    #[test]
    fn persistence_leaves_the_draws_and_the_start_of_every_step_unchanged() {
        let f = gait(Subject::Average);
        let (q, dq) = f.fixed_point();
        let mean = MeanMotion::new(f.motion());
        let diff = start_difference(f.model(), f, &mean, &q, &dq);
        let plain = VariabilityModel::bundled(Version::V3).unwrap();
        let with = persistent(Version::V3, 0.9, 0.01);
        let (mut a, mut b) = (
            Generator::new(&plain, f.step_period(), 3, 7),
            Generator::new(&with, f.step_period(), 3, 7),
        );
        for _ in 0..50 {
            let (da, db) = (a.draw(&diff), b.draw(&diff));
            // The same Fourier terms and corrections: the source has numbers of its own.
            assert_eq!((da.fourier, da.correction), (db.fourier, db.correction));
            assert_eq!(da.offset, Offset::NONE);
            assert!(db.offset.value[0] != 0.0 && db.offset.value[1..] == [0.0; 4]);
            let (ma, mb) = (
                StepMotion::new(mean, da, f.step_period()),
                StepMotion::new(mean, db, f.step_period()),
            );
            // At s⁺ the commanded value, slope and curvature are the same; after s_c the hip
            // is moved by its offset exactly.
            let (ha, dha, ddha) = ma.eval(diff.s_plus);
            let (hb, dhb, ddhb) = mb.eval(diff.s_plus);
            assert_eq!((ha, dha, ddha), (hb, dhb, ddhb));
            let (ha, _, _) = ma.eval(0.8);
            let (hb, _, _) = mb.eval(0.8);
            assert!((hb[0] - ha[0] - db.offset.value[0]).abs() < 1e-15);
            assert_eq!(ha.rows(1, 4), hb.rows(1, 4));
            assert!(mb.breakpoints().contains(&plain.s_c));
        }
    }

    #[test]
    fn the_speed_correction_is_relative_to_the_first_steps_phase_rate() {
        let f = gait(Subject::Average);
        let (q, dq) = f.fixed_point();
        let mean = MeanMotion::new(f.motion());
        let diff = start_difference(f.model(), f, &mean, &q, &dq);
        let mut m = persistent(Version::V3, 0.7, 0.0);
        m.persistence.as_mut().unwrap().speed_correction = [-0.3, 0.0, 0.0, 0.0, 0.2];
        m.validate().unwrap();
        let mut g = Generator::new(&m, f.step_period(), 1, 2);
        // The first step sets the reference: no excess, no offset (the source's weight is 0).
        assert_eq!(g.draw(&diff).offset.value, [0.0; 5]);
        // A step 2 % faster: −0.3 × 0.02 at the hip, 0.2 × 0.02 at the swing ankle.
        let fast = biped_variability::generator::StartDifference {
            phase_rate: diff.phase_rate * 1.02,
            ..diff
        };
        let o = g.draw(&fast).offset.value;
        assert!((o[0] + 0.3 * 0.02).abs() < 1e-15 && (o[4] - 0.2 * 0.02).abs() < 1e-15);
        assert_eq!(o[1..4], [0.0; 3]);
        // A double support's continuous draw takes no offset and no source value.
        let d = g.draw_on(&fast, 0.1, 0.5, true);
        assert_eq!(d.offset, Offset::NONE);
    }

    #[test]
    fn a_persistent_walk_replays_bit_for_bit_and_its_offsets_are_the_source() {
        let f = gait(Subject::Average);
        let m = persistent(Version::V3, 0.9, 0.004);
        let spec = WalkSpec::new(f, Some(&m), 60).stream(2, 5);
        let (a, b) = (walk(&spec), walk(&spec));
        assert_eq!(a.record.steps.len(), 60, "{:?}", a.record.outcome);
        assert_eq!(format!("{:?}", a.record), format!("{:?}", b.record));
        assert_eq!(a.draws, b.draws);
        // The offsets are 0.004 × the source's values on the walk's stream, step by step.
        use biped_variability::generator::PERSISTENCE_WORD_POS;
        use biped_variability::persistence::LongMemory;
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha20Rng::seed_from_u64(2);
        rng.set_stream(5);
        rng.set_word_pos(PERSISTENCE_WORD_POS);
        let mut source = LongMemory::new(0.9, rng);
        for d in &a.draws {
            assert_eq!(d.offset.value[0], 0.004 * source.next_value());
        }
        // And the walk differs from the walk without them.
        let plain = VariabilityModel::bundled(Version::V3).unwrap();
        let c = walk(&WalkSpec::new(f, Some(&plain), 60).stream(2, 5));
        assert_ne!(c.record.steps[30].duration, a.record.steps[30].duration);
    }

    #[test]
    fn bad_persistence_is_refused_naming_the_field_and_the_range() {
        let text = include_str!("../data/variability/version3.toml");
        for (extra, field, range) in [
            (
                "hurst = 1.2\noffset = [0.0, 0.0, 0.0, 0.0, 0.0]",
                "persistence.hurst",
                "0.5 <= hurst <= 0.95",
            ),
            (
                "hurst = 0.8\noffset = [0.0, -0.06, 0.0, 0.0, 0.0]",
                "persistence.offset (stance_knee)",
                "-0.05 <= offset <= 0.05 rad",
            ),
            (
                "hurst = 0.8\noffset = [0.0, 0.0, 0.0, 0.0, 0.0]\nspeed_correction = [0.0, 0.0, 0.0, 0.0, 1.5]",
                "persistence.speed_correction (swing_ankle)",
                "-1 <= speed_correction <= 1 rad",
            ),
            (
                "hurst = 0.8\noffset = [0.3, 0.0, 0.0, 0.0, 0.0]",
                "persistence.offset (hip)",
                "-0.05 <= offset <= 0.05 rad",
            ),
        ] {
            let t = format!("{text}\n[persistence]\n{extra}\n");
            let e = VariabilityModel::from_toml(&t, "x")
                .unwrap_err()
                .to_string();
            assert!(e.contains(field) && e.contains(range), "{e}");
        }
        let t = format!(
            "{text}\n[persistence]\nhurst = 0.8\noffset = [0.01, 0.0, 0.0, 0.0, 0.0]\nspeed = 1\n"
        );
        let e = VariabilityModel::from_toml(&t, "x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("speed"), "{e}");
        // Written only when on, and read back as written.
        let on = persistent(Version::V3, 0.8, 0.01);
        let back = VariabilityModel::from_toml(&toml::to_string(&on).unwrap(), "x").unwrap();
        assert_eq!(back, on);
        let off = VariabilityModel::bundled(Version::V3).unwrap();
        assert!(!toml::to_string(&off).unwrap().contains("persistence"));
    }
}
