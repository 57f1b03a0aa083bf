//! `biped dfa FILE`: a lab's own stride-interval recording analysed exactly as the model's
//! strides are (docs/human-likeness.md): N, mean, SD, CV and DFA α.

use crate::LabError;
use biped_measures::{Dfa, Summary, dfa, parse_stride_intervals, summary};
use serde::Serialize;
use std::path::Path;

/// What `biped dfa` reports.
#[derive(Clone, Debug, Serialize)]
pub struct DfaReport {
    /// The file read.
    pub file: String,
    /// Stride intervals: N, mean \[s\], SD \[s\], CV \[%\].
    pub intervals: Summary,
    /// Lag-1 autocorrelation.
    pub lag1: f64,
    /// DFA: α with its box sizes and fluctuations.
    pub dfa: Dfa,
}

/// Read and analyse `path` (stride interval in the last column, or the 1-based `column`).
pub fn run(path: &Path, column: Option<usize>) -> Result<DfaReport, LabError> {
    let text = std::fs::read_to_string(path).map_err(|e| LabError::Read {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    let x = parse_stride_intervals(&text, column)?;
    Ok(DfaReport {
        file: path.display().to_string(),
        intervals: summary("stride intervals", &x)?,
        lag1: biped_measures::lag1_autocorrelation("stride intervals", &x)?,
        dfa: dfa(&x)?,
    })
}
