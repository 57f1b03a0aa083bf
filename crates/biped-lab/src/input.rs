//! Parsing of command-line inputs into checked values.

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

/// Read a JSON parameter file into the model's parameter struct (unknown fields rejected).
pub fn read_params<P: serde::de::DeserializeOwned>(path: &std::path::Path) -> Result<P, LabError> {
    let err = |reason: String| LabError::ParamsFile {
        path: path.display().to_string(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| err(e.to_string()))
}
