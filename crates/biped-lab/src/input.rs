//! Parsing of command-line inputs into checked values, and the finiteness check every report
//! passes before it is returned.

use crate::LabError;
use nalgebra::SVector;

/// Parse `a,b,c` into finite numbers.
pub fn parse_list(field: &'static str, text: &str) -> Result<Vec<f64>, LabError> {
    text.split(',')
        .enumerate()
        .map(|(index, t)| {
            let t = t.trim();
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| LabError::BadNumber {
                    field,
                    index,
                    text: t.to_string(),
                })
        })
        .collect()
}

/// A list of exactly `N` finite numbers for model `model`.
pub fn vector<const N: usize>(
    field: &'static str,
    model: &'static str,
    values: &[f64],
) -> Result<SVector<f64, N>, LabError> {
    if values.len() != N {
        return Err(LabError::WrongLength {
            field,
            model,
            expected: N,
            got: values.len(),
        });
    }
    Ok(SVector::<f64, N>::from_column_slice(values))
}

/// Every entry of output `name` is finite; otherwise [`LabError::NotFinite`] naming the first
/// entry that is not (`name[i]` when there are several entries, `name` for a single value).
pub fn check_finite(name: &str, values: &[f64]) -> Result<(), LabError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(LabError::NotFinite {
            output: if values.len() == 1 {
                name.to_string()
            } else {
                format!("{name}[{i}]")
            },
            value: values[i],
        }),
    }
}

/// [`check_finite`] for a matrix given row by row (`name[i][j]`).
pub fn check_finite_rows(name: &str, rows: &[Vec<f64>]) -> Result<(), LabError> {
    for (i, row) in rows.iter().enumerate() {
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(LabError::NotFinite {
                output: format!("{name}[{i}][{j}]"),
                value: row[j],
            });
        }
    }
    Ok(())
}

/// Read a JSON parameter file into the model's parameter struct (unknown fields rejected).
/// A value of the wrong type (`null`, a string, …) is reported with its field name.
pub fn read_params<P: serde::de::DeserializeOwned>(path: &std::path::Path) -> Result<P, LabError> {
    let err = |reason: String| LabError::ParamsFile {
        path: path.display().to_string(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
    serde_json::from_str(&text)
        .map_err(|e| err(not_a_number(&text).unwrap_or_else(|| e.to_string())))
}

/// Every model's parameters are numbers: the first top-level field of `text` that is not one,
/// in words (`None` when the text is not a JSON object or all its fields are numbers).
fn not_a_number(text: &str) -> Option<String> {
    let value: serde_json::Value = serde_json::from_str(text).ok()?;
    let (field, v) = value.as_object()?.iter().find(|(_, v)| !v.is_number())?;
    Some(format!(
        "field `{field}` is {}: expected a finite number",
        json_kind(v)
    ))
}

/// What a JSON value is, in words.
pub(crate) fn json_kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_finite_names_the_first_bad_entry() {
        assert!(check_finite("x", &[1.0, -2.0]).is_ok());
        let e = check_finite("dq_plus", &[1.0, f64::NAN]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "`dq_plus[1]` is not finite (NaN): the input is too large for f64 arithmetic \
             (use smaller magnitudes)"
        );
        let e = check_finite("kinetic_energy", &[f64::INFINITY]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("`kinetic_energy` is not finite (inf)")
        );
        let rows = vec![vec![1.0, 2.0], vec![3.0, f64::NEG_INFINITY]];
        let e = check_finite_rows("mass_matrix", &rows).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("`mass_matrix[1][1]` is not finite (-inf)")
        );
    }

    #[test]
    fn a_parameter_of_the_wrong_type_is_named() {
        assert_eq!(
            not_a_number(r#"{"a": 1.0, "m_hip": null}"#).as_deref(),
            Some("field `m_hip` is null: expected a finite number")
        );
        assert_eq!(not_a_number(r#"{"a": 1.0}"#), None);
        assert_eq!(not_a_number("[1]"), None);
    }
}
