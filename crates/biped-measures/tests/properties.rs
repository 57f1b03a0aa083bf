//! Invariances the measures must have.

use biped_measures::{dfa, summary};
use proptest::prelude::*;

fn series() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-10.0f64..10.0, 153..700)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// α does not depend on the unit or the origin of the series: the profile removes the
    /// mean, and F(n) scales with the series.
    #[test]
    fn dfa_alpha_is_invariant_to_offset_and_scale(
        x in series(),
        c in -1.0e3f64..1.0e3,
        k in 1.0e-3f64..1.0e3,
    ) {
        let a = dfa(&x).unwrap();
        let shifted: Vec<f64> = x.iter().map(|v| v + c).collect();
        let scaled: Vec<f64> = x.iter().map(|v| v * k).collect();
        let b = dfa(&shifted).unwrap();
        let s = dfa(&scaled).unwrap();
        prop_assert!((a.alpha - b.alpha).abs() < 1e-8, "{} vs {}", a.alpha, b.alpha);
        prop_assert!((a.alpha - s.alpha).abs() < 1e-10, "{} vs {}", a.alpha, s.alpha);
        prop_assert_eq!(&a.box_sizes, &s.box_sizes);
        for (f, g) in a.fluctuations.iter().zip(&s.fluctuations) {
            prop_assert!((g / f - k).abs() < 1e-10 * k);
        }
    }

    /// CV is a relative measure: scaling the series leaves it unchanged.
    #[test]
    fn cv_is_invariant_to_scale(
        x in prop::collection::vec(0.5f64..1.5, 2..300),
        k in 1.0e-3f64..1.0e3,
    ) {
        let a = summary("x", &x).unwrap();
        let scaled: Vec<f64> = x.iter().map(|v| v * k).collect();
        let b = summary("x", &scaled).unwrap();
        prop_assert!((a.cv_percent - b.cv_percent).abs() <= 1e-10 * a.cv_percent.max(1e-300));
        prop_assert!((b.mean / a.mean - k).abs() < 1e-12 * k);
    }

    /// No panic on arbitrary input, including NaN and infinities.
    #[test]
    fn never_panics(x in prop::collection::vec(prop::num::f64::ANY, 0..400)) {
        let _ = dfa(&x);
        let _ = summary("x", &x);
        let _ = biped_measures::lag1_autocorrelation("x", &x);
        let _ = biped_measures::gait_measures(&x, &x, &x, 3);
    }
}

#[test]
fn never_panics_on_arbitrary_text() {
    for text in [
        "\u{0}",
        ",,,",
        "1,2,3\n4,5",
        "é,1\n",
        "1e400",
        "-0",
        "\r\r\n",
        " , ",
    ] {
        for col in [None, Some(0), Some(1), Some(5)] {
            let _ = biped_measures::parse_stride_intervals(text, col);
        }
    }
}
