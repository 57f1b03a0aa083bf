//! The two real human stride-interval series in `fixtures/nonan-stride-intervals/` against the
//! summary computed from them (`summary_computed.csv`).
//!
//! N, mean, SD, CV and duration reproduce to the printed digits. DFA α reproduces to the
//! printed digits (0.943, 0.957) only with the box sizes the fixture was computed with, which
//! differ from [`dfa_box_sizes`] in two ways found by searching the variants (floor/round/ceil,
//! N/9 or ⌊N/9⌋, 16–20 sizes, log or linear spacing, forward/backward/both/overlapping boxes,
//! pooled or averaged F; only this one fits both series to 0.0001):
//! 1. the largest box is ⌊N/9⌋ (65, 72) instead of N/9 (65.44, 72.44);
//! 2. the floor is taken without a tolerance, and 10^(log₁₀ 65) = 64.99999999999999 in
//!    floating point, so S206's largest box became 64, not 65.
//!
//! The layout (forward and backward boxes, pooled F, linear detrending, OLS on ln–ln) is the
//! same. The crate keeps the exact-arithmetic definition (N/9, guarded floor): (2) is a
//! rounding accident that depends on the `pow` of the platform, and with (1) alone S206 gives
//! 0.9402, not 0.943. With the crate's own sizes the two series give α = 0.9311 and 0.9491,
//! pinned below against an independent (Python, explicit-loop) implementation.

use biped_measures::{dfa, dfa_box_sizes, dfa_with_box_sizes, parse_stride_intervals, summary};

const DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../fixtures/nonan-stride-intervals/"
);

fn read(name: &str) -> String {
    std::fs::read_to_string(format!("{DIR}{name}")).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Asserts that `got` rounds to `printed` (a value printed with its number of decimals).
fn matches_printed(what: &str, got: f64, printed: &str) {
    let want: f64 = printed.parse().unwrap();
    let decimals = printed.split('.').nth(1).map_or(0, str::len) as i32;
    let half = 0.5 * 10f64.powi(-decimals);
    assert!(
        (got - want).abs() <= half + 1e-12,
        "{what}: computed {got}, printed {printed} (±{half})"
    );
}

/// One row of `summary_computed.csv`, by column name.
struct Row {
    file: String,
    n: String,
    duration_min: String,
    mean: String,
    sd: String,
    cv: String,
    alpha: String,
}

fn rows() -> Vec<Row> {
    let table = read("summary_computed.csv");
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let get = |name: &str| f[col(name)].to_string();
            Row {
                file: get("file"),
                n: get("n_strides"),
                duration_min: get("duration_min"),
                mean: get("mean_stride_s"),
                sd: get("sd_stride_s"),
                cv: get("cv_percent"),
                alpha: get("dfa_alpha_nmin16_nmaxN9_linear"),
            }
        })
        .collect()
}

fn intervals(file: &str) -> Vec<f64> {
    let x = parse_stride_intervals(&read(file), None).unwrap();
    assert_eq!(x, parse_stride_intervals(&read(file), Some(2)).unwrap());
    x
}

#[test]
fn summary_statistics_reproduce() {
    let rows = rows();
    assert_eq!(rows.len(), 2);
    for r in &rows {
        let x = intervals(&r.file);
        let s = summary("stride intervals", &x).unwrap();
        assert_eq!(s.n.to_string(), r.n, "{}: N", r.file);
        matches_printed(&r.file, s.mean, &r.mean);
        matches_printed(&r.file, s.sd, &r.sd);
        matches_printed(&r.file, s.cv_percent, &r.cv);
        matches_printed(&r.file, x.iter().sum::<f64>() / 60.0, &r.duration_min);
    }
}

#[test]
fn alpha_reproduces_with_the_fixtures_box_sizes() {
    // ⌊10^(log₁₀16 + k·(log₁₀⌊N/9⌋ − log₁₀16)/17)⌋ with no tolerance, as the fixture was made.
    let fixture_sizes = |n: usize| -> Vec<usize> {
        match n {
            589 => vec![
                16, 17, 18, 20, 22, 24, 26, 28, 30, 33, 36, 39, 43, 46, 50, 55, 59, 64,
            ],
            652 => vec![
                16, 17, 19, 20, 22, 24, 27, 29, 32, 35, 38, 42, 46, 50, 55, 60, 65, 72,
            ],
            _ => unreachable!(),
        }
    };
    for r in rows() {
        let x = intervals(&r.file);
        let d = dfa_with_box_sizes(&x, &fixture_sizes(x.len())).unwrap();
        println!(
            "{}: alpha with the fixture's box sizes = {:.5}",
            r.file, d.alpha
        );
        matches_printed(&r.file, d.alpha, &r.alpha);
    }
}

#[test]
fn alpha_with_the_crates_box_sizes() {
    // Independent Python implementation (explicit loops, same definition):
    // S206 0.9311151968771759, S208 0.9491166538593847. Forward boxes only would give
    // 0.9997 and 0.9848; no cumulative sum (x as its own profile) gives α near 0.
    for (file, want) in [
        ("s206_selfpaced.csv", 0.931_115_196_877_175_9),
        ("s208_selfpaced.csv", 0.949_116_653_859_384_7),
    ] {
        let x = intervals(file);
        let d = dfa(&x).unwrap();
        assert_eq!(d.box_sizes, dfa_box_sizes(x.len()));
        println!("{file}: alpha = {:.5}", d.alpha);
        assert!(
            (d.alpha - want).abs() < 1e-9,
            "{file}: {} vs {want}",
            d.alpha
        );
        // The healthy-adult range (Hausdorff et al. 1997: 0.87 ± 0.15).
        assert!((0.72..=1.02).contains(&d.alpha));
    }
}
