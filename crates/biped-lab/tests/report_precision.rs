//! `report.md` prints its numbers at a precision that fits them: no float in it, the study's
//! own sections or the comparisons appended to it, has more than six significant digits (the
//! walks' failure reasons, written at full precision into `walks.jsonl`, are rounded there).

use biped_lab::Figures;
use biped_lab::progress::Silent;
use biped_lab::study::{
    StudyOptions, StudySpec, compare_double_support, compare_presets, run_study,
};
use biped_model::Subject;
use biped_variability::Version;

/// Most significant digits a number of the report may have.
const MAX_DIGITS: usize = 6;

/// Every decimal number of `text` with a fraction or an exponent, with its significant digits
/// (leading zeros not counted, trailing ones counted). Tokens glued to letters (`P01`, `v2`)
/// and dotted versions (`0.24.4`) are not numbers.
fn floats(text: &str) -> Vec<(String, usize)> {
    let b = text.as_bytes();
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let glued = i > 0 && (b[i - 1].is_ascii_alphanumeric() || matches!(b[i - 1], b'_' | b'.'));
        if !b[i].is_ascii_digit() || glued {
            i += 1;
            continue;
        }
        let start = i;
        let mut end = digits(i);
        let mut real = false;
        if end + 1 < b.len() && b[end] == b'.' && b[end + 1].is_ascii_digit() {
            end = digits(end + 1);
            real = true;
        }
        let mantissa_end = end;
        if end + 1 < b.len() && matches!(b[end], b'e' | b'E') {
            let k = if matches!(b[end + 1], b'+' | b'-') {
                end + 2
            } else {
                end + 1
            };
            if k < b.len() && b[k].is_ascii_digit() {
                end = digits(k);
                real = true;
            }
        }
        let dotted = end + 1 < b.len() && b[end] == b'.' && b[end + 1].is_ascii_digit();
        if real && !dotted {
            let n = text[start..mantissa_end]
                .trim_start_matches(['0', '.'])
                .bytes()
                .filter(u8::is_ascii_digit)
                .count();
            out.push((text[start..end].to_string(), n));
        }
        i = end.max(i + 1);
    }
    out
}

#[test]
fn the_scanner_counts_significant_digits() {
    assert_eq!(
        floats("t = 0.07148855299071735, 0.717, 1.5e-3, 100 steps, P01 2.0 %, v0.24.4"),
        vec![
            ("0.07148855299071735".to_string(), 16),
            ("0.717".to_string(), 3),
            ("1.5e-3".to_string(), 2),
            ("2.0".to_string(), 2),
        ]
    );
}

#[test]
fn no_number_of_the_report_has_more_than_six_significant_digits() {
    let dir = std::env::temp_dir().join(format!("biped-report-precision-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // Version 1 falls within the 20 steps (its failures carry full-precision numbers), version
    // 3 brings the human-likeness sections.
    let spec = StudySpec {
        versions: vec![Version::V1, Version::V3],
        subjects: vec![Subject::Average, Subject::Fast],
        sims: 2,
        steps: 20,
        ..StudySpec::paper(2016)
    };
    let options = StudyOptions {
        threads: 0,
        shard: None,
        resume: false,
        force: false,
        figures: Figures::SVG,
    };
    run_study(&spec, &dir, &options, &Silent).expect("the study runs");
    let mut report = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(report.contains("## How the walks fell"), "{report}");
    assert!(
        !report.contains("No walk fell."),
        "the study has falls to report: {report}"
    );
    report += &compare_presets(&spec, 0).expect("the presets compare");
    report += &compare_double_support(&spec, 0).expect("the models compare");
    let long: Vec<String> = floats(&report)
        .into_iter()
        .filter(|(_, n)| *n > MAX_DIGITS)
        .map(|(x, n)| format!("{x} ({n} digits)"))
        .collect();
    assert!(
        long.is_empty(),
        "numbers of report.md with more than {MAX_DIGITS} significant digits: {long:?}"
    );
}
