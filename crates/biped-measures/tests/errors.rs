//! Bad input is an error that names the input and the allowed range, never a panic.

use biped_measures::*;

#[test]
fn empty_input() {
    assert_eq!(
        summary("stride times", &[]),
        Err(MeasureError::TooShort {
            what: "stride times",
            len: 0,
            min: 2
        })
    );
    assert!(matches!(
        dfa(&[]),
        Err(MeasureError::TooShort { len: 0, .. })
    ));
    assert!(matches!(
        lag1_autocorrelation("x", &[]),
        Err(MeasureError::TooShort { .. })
    ));
    assert!(matches!(
        cycle_variability(&[]),
        Err(MeasureError::TooShort { .. })
    ));
    assert!(matches!(
        rms_difference(&[], &[]),
        Err(MeasureError::Empty { .. })
    ));
    assert!(matches!(
        gait_measures(&[], &[], &[], 0),
        Err(MeasureError::TooShort { .. })
    ));
    assert!(matches!(
        stance_of_cycle(&[], &[], 0.02),
        Err(MeasureError::TooShort { .. })
    ));
    let e = parse_stride_intervals("", None).unwrap_err();
    assert_eq!(
        e,
        MeasureError::Empty {
            what: "stride-interval file"
        }
    );
    assert!(e.to_string().contains("empty"), "{e}");
}

#[test]
fn nan_anywhere_is_reported_with_its_index() {
    let mut x: Vec<f64> = (0..300)
        .map(|i| 1.0 + 0.01 * ((i * 7 % 13) as f64))
        .collect();
    x[123] = f64::NAN;
    let e = dfa(&x).unwrap_err();
    assert_eq!(
        e,
        MeasureError::NonFinite {
            what: "dfa series",
            index: 123
        }
    );
    assert!(e.to_string().contains("index 123"), "{e}");
    x[123] = f64::NEG_INFINITY;
    assert!(matches!(
        summary("x", &x),
        Err(MeasureError::NonFinite { index: 123, .. })
    ));
    assert!(matches!(
        lag1_autocorrelation("x", &x),
        Err(MeasureError::NonFinite { index: 123, .. })
    ));
    let mut strides = [[0.0; CYCLE_SAMPLES]; 2];
    strides[1][100] = f64::NAN;
    assert!(matches!(
        cycle_variability(&strides),
        Err(MeasureError::NonFinite { index: 201, .. })
    ));
    assert!(matches!(
        stance_reaction(&strides[1], None),
        Err(MeasureError::NonFinite {
            what: "stance",
            index: 100
        })
    ));
    assert!(matches!(
        stance_of_cycle(&[0.0, 50.0, 100.0], &[1.0, 0.0, 0.0], f64::NAN),
        Err(MeasureError::NonFinite {
            what: "threshold_bw",
            ..
        })
    ));
}

#[test]
fn too_short_says_the_minimum() {
    let x = vec![1.0; dfa_min_len() - 1];
    let e = dfa(&x).unwrap_err();
    assert_eq!(
        e.to_string(),
        "`dfa series`: 152 values, at least 153 needed"
    );
    let e = gait_measures(&[0.5; 15], &[0.7; 15], &[1.2; 15], WARM_UP_STEPS).unwrap_err();
    assert_eq!(
        e.to_string(),
        "`strides after warm-up`: 2 values, at least 3 needed"
    );
}

#[test]
fn bad_csv_line_is_named() {
    let text = "1,1.20\n2,1.21\n3,1.2x\n";
    let e = parse_stride_intervals(text, None).unwrap_err();
    assert_eq!(e.to_string(), "line 3: column 2: `1.2x` is not a number");
    // Blank lines still count in the numbering.
    let e = parse_stride_intervals("1,1.2\n\n\n4;1.3\n", None).unwrap_err();
    assert!(e.to_string().starts_with("line 4:"), "{e}");
}

#[test]
fn bad_column() {
    let e = parse_stride_intervals("1,1.2\n2,1.3\n", Some(3)).unwrap_err();
    assert_eq!(
        e,
        MeasureError::BadColumn {
            column: 3,
            columns: 2
        }
    );
    assert_eq!(
        e.to_string(),
        "column 3 requested, the file has 2 (allowed 1..=2)"
    );
}

#[test]
fn non_positive_interval() {
    for bad in ["0", "-1.1", "0.0"] {
        let e = parse_stride_intervals(&format!("1,1.2\n2,{bad}\n"), None).unwrap_err();
        assert!(matches!(e, MeasureError::Parse { line: 2, .. }), "{e}");
        assert!(e.to_string().contains("must be finite and > 0"), "{e}");
    }
    let mut d = vec![0.55; 20];
    d[13] = -0.5;
    let e = gait_measures(&d, &d, &d, 0).unwrap_err();
    assert_eq!(
        e,
        MeasureError::NotPositive {
            what: "step durations",
            index: 13
        }
    );
    assert!(e.to_string().contains("must be > 0"), "{e}");
}

#[test]
fn degenerate_but_finite_input() {
    assert_eq!(
        dfa(&[7.0; 500]),
        Err(MeasureError::ZeroVariance { what: "dfa series" })
    );
    let huge: Vec<f64> = (0..500)
        .map(|i| if i % 2 == 0 { f64::MAX } else { -f64::MAX })
        .collect();
    assert!(dfa(&huge).is_err());
    assert!(summary("x", &huge).is_err());
    assert!(lag1_autocorrelation("x", &huge).is_err());
}
