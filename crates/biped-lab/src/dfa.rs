//! `biped dfa FILE`: a lab's own stride-interval recording, or one stride series of a walk's
//! JSON (`biped walk --json`), analysed exactly as the model's strides are
//! (docs/human-likeness.md): N, mean, SD, CV, lag-1 autocorrelation and DFA α.

use crate::LabError;
use biped_measures::{
    Dfa, Summary, WARM_UP_STEPS, dfa, parse_stride_intervals, stride_speeds, strides, summary,
};
use serde::Serialize;
use std::path::Path;
use std::str::FromStr;

/// Which stride series of a walk's JSON `biped dfa` reads (`--series`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StrideSeries {
    /// Stride time \[s\]: the sum of a stride's two step durations.
    StrideTime,
    /// Stride length \[m\]: the sum of its two step lengths.
    StrideLength,
    /// Stride speed \[m/s\]: its progression over its time (`biped_measures::stride_speeds`).
    StrideSpeed,
}

impl StrideSeries {
    /// The three, in the order they are documented.
    pub const ALL: [StrideSeries; 3] = [
        StrideSeries::StrideTime,
        StrideSeries::StrideLength,
        StrideSeries::StrideSpeed,
    ];

    /// Its unit.
    pub fn unit(&self) -> &'static str {
        match self {
            StrideSeries::StrideTime => "s",
            StrideSeries::StrideLength => "m",
            StrideSeries::StrideSpeed => "m/s",
        }
    }

    /// Its name on the command line and in reports.
    pub fn name(&self) -> &'static str {
        match self {
            StrideSeries::StrideTime => "stride-time",
            StrideSeries::StrideLength => "stride-length",
            StrideSeries::StrideSpeed => "stride-speed",
        }
    }
}

impl FromStr for StrideSeries {
    type Err = LabError;
    fn from_str(s: &str) -> Result<Self, LabError> {
        Self::ALL
            .into_iter()
            .find(|x| x.name() == s)
            .ok_or_else(|| {
                LabError::Usage(format!(
                    "`series` = {s:?}: allowed stride-time, stride-length, stride-speed"
                ))
            })
    }
}

/// What `biped dfa` reports.
#[derive(Clone, Debug, Serialize)]
pub struct DfaReport {
    /// The file read.
    pub file: String,
    /// The series of a walk's JSON that was analysed (left out for a CSV recording).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub series: Option<StrideSeries>,
    /// The series: N, mean, SD, CV \[%\] (stride intervals in s for a recording).
    pub intervals: Summary,
    /// Lag-1 autocorrelation.
    pub lag1: f64,
    /// DFA: α with its box sizes and fluctuations.
    pub dfa: Dfa,
}

/// Read and analyse `path`: a walk's JSON (text starting with `{`), whose `series` (default
/// stride time) is made of its steps after the warm-up of [`WARM_UP_STEPS`]; or a CSV
/// recording with the stride interval in the last column, or the 1-based `column` (a
/// recording has stride times only: another `series` is refused).
pub fn run(
    path: &Path,
    column: Option<usize>,
    series: Option<StrideSeries>,
) -> Result<DfaReport, LabError> {
    let text = std::fs::read_to_string(path).map_err(|e| LabError::Read {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    let file = path.display().to_string();
    let (x, series) = if text.trim_start().starts_with('{') {
        if column.is_some() {
            return Err(LabError::Usage(format!(
                "`column`: {file} is a walk's JSON, whose series is chosen with `series`"
            )));
        }
        let series = series.unwrap_or(StrideSeries::StrideTime);
        (walk_series(&text, &file, series)?, Some(series))
    } else {
        if series.is_some_and(|s| s != StrideSeries::StrideTime) {
            return Err(LabError::Usage(format!(
                "`series`: {file} is a stride-interval recording; allowed stride-time only"
            )));
        }
        (parse_stride_intervals(&text, column)?, None)
    };
    let what = series.map_or("stride intervals", |s| s.name());
    Ok(DfaReport {
        file,
        series,
        intervals: summary(what, &x)?,
        lag1: biped_measures::lag1_autocorrelation(what, &x)?,
        dfa: dfa(&x)?,
    })
}

/// The stride series of a walk's JSON: its `steps`' `duration`, `length` and `speed`.
fn walk_series(text: &str, file: &str, series: StrideSeries) -> Result<Vec<f64>, LabError> {
    let bad = |reason: String| LabError::Read {
        path: file.to_string(),
        reason,
    };
    let v: serde_json::Value =
        serde_json::from_str(text).map_err(|e| bad(format!("not a walk's JSON: {e}")))?;
    let steps = v["steps"]
        .as_array()
        .ok_or_else(|| bad("no `steps` array (a walk's JSON, `biped walk --json`)".into()))?;
    let field = |name: &str| -> Result<Vec<f64>, LabError> {
        steps
            .iter()
            .enumerate()
            .map(|(i, s)| {
                s[name]
                    .as_f64()
                    .ok_or_else(|| bad(format!("`steps[{i}].{name}`: a number is needed")))
            })
            .collect()
    };
    let durations = field("duration")?;
    Ok(match series {
        StrideSeries::StrideTime => strides(&durations, WARM_UP_STEPS),
        StrideSeries::StrideLength => strides(&field("length")?, WARM_UP_STEPS),
        StrideSeries::StrideSpeed => stride_speeds(&durations, &field("speed")?, WARM_UP_STEPS),
    })
}
