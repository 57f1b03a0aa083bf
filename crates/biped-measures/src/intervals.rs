//! Reading a lab's stride-interval file: plain CSV, one stride per line.

use crate::error::MeasureError;

/// Stride intervals from CSV text with no header: one stride per line, one or more
/// comma-separated columns (whitespace around values allowed, `\r\n` line ends and a leading
/// byte-order mark accepted, blank lines skipped).
///
/// The interval is taken from the last column, or from the 1-based `column`. Every line must
/// have as many columns as the first one, and every interval must be a finite number > 0.
/// Errors give the 1-based line number; a file with no data lines is `Empty`.
pub fn parse_stride_intervals(text: &str, column: Option<usize>) -> Result<Vec<f64>, MeasureError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = Vec::new();
    let mut columns = 0;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let raw = raw.trim();
        if raw.is_empty() {
            continue;
        }
        let found = raw.split(',').count();
        if columns == 0 {
            columns = found;
            if let Some(c) = column
                && !(1..=columns).contains(&c)
            {
                return Err(MeasureError::BadColumn { column: c, columns });
            }
        } else if found != columns {
            return Err(MeasureError::Parse {
                line,
                message: format!("{found} columns, expected {columns} as on the first line"),
            });
        }
        let c = column.unwrap_or(columns);
        let field = raw.split(',').nth(c - 1).unwrap_or("").trim();
        let v: f64 = field.parse().map_err(|_| MeasureError::Parse {
            line,
            message: format!("column {c}: `{field}` is not a number"),
        })?;
        if !v.is_finite() || !(v > 0.0) {
            return Err(MeasureError::Parse {
                line,
                message: format!("column {c}: interval {v} must be finite and > 0"),
            });
        }
        out.push(v);
    }
    if out.is_empty() {
        return Err(MeasureError::Empty {
            what: "stride-interval file",
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_last_or_chosen_column() {
        let text = "\u{feff}1, 1.25\r\n\r\n2,1.5\r\n  3 ,0.75  \n";
        assert_eq!(
            parse_stride_intervals(text, None).unwrap(),
            vec![1.25, 1.5, 0.75]
        );
        assert_eq!(
            parse_stride_intervals(text, Some(1)).unwrap(),
            vec![1.0, 2.0, 3.0]
        );
        assert_eq!(
            parse_stride_intervals("1.1\n1.2", None).unwrap(),
            vec![1.1, 1.2]
        );
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse_stride_intervals("1,1.2\n\n3,abc\n", None).unwrap_err();
        assert_eq!(
            e,
            MeasureError::Parse {
                line: 3,
                message: "column 2: `abc` is not a number".into()
            }
        );
        assert!(e.to_string().starts_with("line 3:"), "{e}");
        let e = parse_stride_intervals("1,1.2\n2,-0.5\n", None).unwrap_err();
        assert!(matches!(e, MeasureError::Parse { line: 2, .. }), "{e}");
        assert!(e.to_string().contains("> 0"), "{e}");
        for bad in ["1,0\n", "1,NaN\n", "1,inf\n", "1,\n"] {
            assert!(
                matches!(
                    parse_stride_intervals(bad, None),
                    Err(MeasureError::Parse { line: 1, .. })
                ),
                "{bad:?}"
            );
        }
        assert!(matches!(
            parse_stride_intervals("1,1.2\n2\n", None),
            Err(MeasureError::Parse { line: 2, .. })
        ));
        assert_eq!(
            parse_stride_intervals("1,1.2\n", Some(3)),
            Err(MeasureError::BadColumn {
                column: 3,
                columns: 2
            })
        );
        assert_eq!(
            parse_stride_intervals("1,1.2\n", Some(0)),
            Err(MeasureError::BadColumn {
                column: 0,
                columns: 2
            })
        );
        for empty in ["", "\n \r\n", "\u{feff}"] {
            assert_eq!(
                parse_stride_intervals(empty, None),
                Err(MeasureError::Empty {
                    what: "stride-interval file"
                })
            );
        }
    }
}
