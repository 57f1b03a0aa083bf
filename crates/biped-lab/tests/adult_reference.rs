//! `fixtures/adult_reference.toml` against the adult data it was taken from: every number that
//! comes from data in `fixtures/` is recomputed here with the same measures the model is judged
//! by, so the reference cannot drift from its sources.

use biped_lab::adult::{AdultReference, dorschky_p01, winter};
use biped_lab::human_likeness::MEASURES;
use biped_measures::{
    TOE_OFF_THRESHOLD_BW, dfa, lag1_autocorrelation, parse_stride_intervals, rms_difference,
    stance_of_cycle, stance_reaction, summary,
};

fn range(name: &str) -> (f64, f64, String) {
    let m = AdultReference::bundled()
        .measure(name)
        .unwrap_or_else(|| panic!("{name} has an entry"));
    (m.low.expect("low"), m.high.expect("high"), m.rule.clone())
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: fixture {a}, data {b}");
}

fn series(name: &str) -> Vec<f64> {
    let path = format!(
        "{}/../../fixtures/nonan-stride-intervals/{name}_selfpaced.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    parse_stride_intervals(&std::fs::read_to_string(path).unwrap(), None).unwrap()
}

#[test]
fn every_measure_has_exactly_one_reference_entry() {
    let r = AdultReference::bundled();
    for (name, _) in MEASURES {
        assert_eq!(
            r.measure.iter().filter(|m| m.name == name).count(),
            1,
            "{name}"
        );
    }
    assert_eq!(
        r.measure.len(),
        MEASURES.len(),
        "no entry without a measure"
    );
    for m in &r.measure {
        assert!(
            ["span", "band", "published", "none"].contains(&m.rule.as_str()),
            "{}: rule {}",
            m.name,
            m.rule
        );
        assert_eq!(m.low.is_some(), m.rule != "none", "{}", m.name);
        if let (Some(lo), Some(hi)) = (m.low, m.high) {
            assert!(lo <= hi, "{}", m.name);
        }
    }
}

#[test]
fn band_ranges_are_the_dorschky_value_times_the_band_factor() {
    let f = AdultReference::bundled().band_factor;
    let d = dorschky_p01();
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let max = |x: &[f64]| x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    for (name, v) in [
        ("hip_sd_deg", mean(&d.hip.sd)),
        ("knee_sd_deg", mean(&d.knee.sd)),
        ("ankle_sd_deg", mean(&d.ankle.sd)),
        ("hip_sd_max_deg", max(&d.hip.sd)),
        ("knee_sd_max_deg", max(&d.knee.sd)),
        ("ankle_sd_max_deg", max(&d.ankle.sd)),
        ("speed_cv_percent", 100.0 * 0.026 / 1.292),
    ] {
        let (lo, hi, rule) = range(name);
        assert_eq!(rule, "band", "{name}");
        close(lo, v / f, 2e-3, name);
        close(hi, v * f, 2e-3, name);
    }
}

#[test]
fn stride_ranges_span_the_adult_series() {
    let (s206, s208) = (series("s206"), series("s208"));
    let (a, b) = (
        summary("s206", &s206).unwrap(),
        summary("s208", &s208).unwrap(),
    );
    let (lo, hi, _) = range("stride_time_cv_percent");
    close(lo, 0.99, 1e-9, "Dorschky stride CV (0.012 / 1.2135)");
    close(100.0 * 0.0120 / 1.2135, 0.99, 0.005, "Dorschky stride CV");
    close(hi, a.cv_percent, 0.005, "S206 CV");
    assert!(lo < b.cv_percent && b.cv_percent < hi);
    let (lo, hi, _) = range("stride_time_lag1");
    close(
        lo,
        lag1_autocorrelation("s208", &s208).unwrap(),
        1e-4,
        "S208 lag-1",
    );
    close(
        hi,
        lag1_autocorrelation("s206", &s206).unwrap(),
        1e-4,
        "S206 lag-1",
    );
    let (lo, hi, _) = range("stride_time_mean_s");
    close(lo, b.mean, 1e-4, "S208 mean");
    close(hi, a.mean, 1e-4, "S206 mean");
    // Both series fall inside the published DFA range used as the reference.
    let (lo, hi, rule) = range("stride_time_dfa_alpha");
    assert_eq!(rule, "published");
    for x in [&s206, &s208] {
        let alpha = dfa(x).unwrap().alpha;
        assert!(lo < alpha && alpha < hi, "{alpha}");
    }
    // Table III's adult rows.
    let adults = &AdultReference::bundled().adult;
    let row = |n: &str| adults.iter().find(|a| a.name == n).unwrap();
    close(row("S206").stride_period, a.mean, 1e-4, "S206 row");
    close(
        row("S206").stride_period_sd.unwrap(),
        a.sd,
        1e-4,
        "S206 row SD",
    );
    close(row("S208").stride_period, b.mean, 1e-4, "S208 row");
    close(
        row("S208").stride_period_sd.unwrap(),
        b.sd,
        1e-4,
        "S208 row SD",
    );
}

#[test]
fn ground_reaction_ranges_span_the_two_adult_curves() {
    let stance = |g: &biped_lab::adult::AdultGait| {
        stance_of_cycle(
            &g.grf_vertical.percent,
            &g.grf_vertical.mean,
            TOE_OFF_THRESHOLD_BW,
        )
        .unwrap()
    };
    let (d, w) = (stance(dorschky_p01()), stance(winter()));
    let (rd, rw) = (
        stance_reaction(&d, None).unwrap(),
        stance_reaction(&w, None).unwrap(),
    );
    let (lo, hi, _) = range("grf_peak_bw");
    close(lo, rw.peak_bw.min(rd.peak_bw), 1e-4, "peak low");
    close(hi, rw.peak_bw.max(rd.peak_bw), 1e-4, "peak high");
    let (lo, hi, _) = range("grf_midstance_min_bw");
    close(
        lo,
        rw.midstance_min_bw.min(rd.midstance_min_bw),
        1e-4,
        "min low",
    );
    close(
        hi,
        rw.midstance_min_bw.max(rd.midstance_min_bw),
        1e-4,
        "min high",
    );
    let (lo, hi, _) = range("grf_rms_difference_bw");
    close(lo, 0.0, 0.0, "rms low");
    close(hi, rms_difference(&d, &w).unwrap(), 1e-4, "rms high");
}

#[test]
fn adult_curves_on_the_cycle_interpolate_the_samples() {
    let d = dorschky_p01();
    let c = d.hip.on_cycle(false);
    // Dorschky's samples are at whole percents: the cycle points 0..99 are the samples, and 100 %
    // closes the cycle on 0 %.
    for i in 0..100 {
        assert!((c[i] - d.hip.mean[i]).abs() < 1e-12);
    }
    assert!((c[100] - d.hip.mean[0]).abs() < 1e-12);
    let w = winter();
    let k = w.knee.on_cycle(false);
    assert!((k[2] - w.knee.mean[1]).abs() < 1e-12, "Winter's 2 % sample");
    assert!((k[1] - 0.5 * (w.knee.mean[0] + w.knee.mean[1])).abs() < 1e-12);
}
