//! The paired study of a study with a device (docs/prosthesis.md): per subject and version,
//! the same streams' walks intact and with the device, from the study's own records.

use super::{StudySpec, WalkLine, Z_95, wilson_interval};
use crate::error::LabError;
use biped_model::Subject;
use biped_prosthesis::{Bundled, DeviceController};
use biped_variability::Version;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One cell of the paired study: the same streams with and without the device.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PairedCell {
    /// Subject.
    pub subject: Subject,
    /// Version.
    pub version: Version,
    /// Walks (pairs).
    pub sims: usize,
    /// Intact walks completed, with the Wilson 95 % interval of the rate.
    pub intact_completed: usize,
    /// Its interval.
    pub intact_completed_95: (f64, f64),
    /// Walks with the device completed.
    pub device_completed: usize,
    /// Its interval.
    pub device_completed_95: (f64, f64),
    /// Both completed.
    pub both: usize,
    /// Only the intact walk completed.
    pub only_intact: usize,
    /// Only the walk with the device completed.
    pub only_device: usize,
    /// Neither.
    pub neither: usize,
    /// Exact two-sided McNemar p of the discordant pairs.
    pub mcnemar_p: f64,
    /// How the walks with the device ended, by failure kind (counts).
    pub device_failures: std::collections::BTreeMap<String, usize>,
}

/// `biped table1 --prosthesis`'s `prosthesis.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PairedStudy {
    /// The controller.
    pub controller: String,
    /// The sample rate \[Hz\] (`None`: continuous).
    pub rate_hz: Option<f64>,
    /// Latency \[samples\].
    pub latency: usize,
    /// The ratings.
    pub limits: String,
    /// Seed.
    pub seed: u64,
    /// Steps a walk must complete.
    pub steps: usize,
    /// One per subject × version.
    pub cells: Vec<PairedCell>,
}

/// A paired cell from its pairs (intact completed, with the device completed, the device's
/// failure).
fn cell(subject: Subject, version: Version, pairs: &[(bool, bool, Option<String>)]) -> PairedCell {
    let count =
        |f: fn(&(bool, bool, Option<String>)) -> bool| pairs.iter().filter(|p| f(p)).count();
    let both = count(|p| p.0 && p.1);
    let only_intact = count(|p| p.0 && !p.1);
    let only_device = count(|p| !p.0 && p.1);
    let neither = count(|p| !p.0 && !p.1);
    let mut failures = std::collections::BTreeMap::new();
    for k in pairs.iter().filter_map(|p| p.2.clone()) {
        *failures.entry(k).or_insert(0) += 1;
    }
    let sims = pairs.len();
    let intact_completed = both + only_intact;
    let device_completed = both + only_device;
    PairedCell {
        subject,
        version,
        sims,
        intact_completed,
        intact_completed_95: wilson_interval(intact_completed, sims, Z_95),
        device_completed,
        device_completed_95: wilson_interval(device_completed, sims, Z_95),
        both,
        only_intact,
        only_device,
        neither,
        mcnemar_p: mcnemar_exact(only_intact, only_device),
        device_failures: failures,
    }
}

/// The paired study of a study with a device, from its walks' records (each holds the intact
/// walk's outcome and the device's on the same stream): `None` for a study without a device.
pub fn paired_from_lines(spec: &StudySpec, lines: &[WalkLine]) -> Option<PairedStudy> {
    let device = spec.prosthesis.as_ref()?;
    let controller = Bundled::load(&device.controller)
        .map(|c| c.name().to_string())
        .unwrap_or_else(|_| device.controller.clone());
    let mut cells = Vec::new();
    for &subject in &spec.subjects {
        for &version in &spec.versions {
            let pairs: Vec<(bool, bool, Option<String>)> = lines
                .iter()
                .filter(|l| l.subject == subject && l.version == version)
                .map(|l| {
                    let d = l.device.as_ref();
                    (
                        l.completed,
                        d.is_some_and(|d| d.completed),
                        d.and_then(|d| d.failure.clone())
                            .or_else(|| d.is_none().then(|| "not walked".to_string())),
                    )
                })
                .collect();
            cells.push(cell(subject, version, &pairs));
        }
    }
    Some(PairedStudy {
        controller,
        rate_hz: device.rate_hz,
        latency: device.latency,
        limits: device.limits.clone(),
        seed: spec.seed,
        steps: spec.steps,
        cells,
    })
}

/// The exact two-sided McNemar p for discordant counts `b` and `c`: twice the binomial(b + c,
/// ½) tail at min(b, c), at most 1 (1 with no discordant pairs).
pub fn mcnemar_exact(b: usize, c: usize) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    let k = b.min(c);
    // Σ_{i ≤ k} C(n, i) / 2ⁿ, in logs so that large n stay finite.
    let ln_half_n = -(n as f64) * std::f64::consts::LN_2;
    let mut ln_c = 0.0; // ln C(n, 0)
    let mut tail = 0.0;
    for i in 0..=k {
        if i > 0 {
            ln_c += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        tail += (ln_c + ln_half_n).exp();
    }
    (2.0 * tail).min(1.0)
}

/// The paired study a study folder holds (`prosthesis.json`), if it has one.
pub fn read_paired(dir: &Path) -> Result<Option<PairedStudy>, LabError> {
    let path = dir.join("prosthesis.json");
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).map_err(|e| LabError::Read {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| LabError::Read {
            path: path.display().to_string(),
            reason: e.to_string(),
        })
}

/// The section of `report.md`: the paired table, per subject and version.
pub fn report_section(p: &PairedStudy) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let rate = p
        .rate_hz
        .map_or("continuous".to_string(), |r| format!("{r} Hz"));
    let _ = writeln!(
        s,
        "\n## With the prosthesis `{}` ({rate}, latency {}, limits {})\n",
        p.controller, p.latency, p.limits
    );
    let _ = writeln!(
        s,
        "The same random streams with and without the device on one leg (docs/prosthesis.md): \
         walks completing {} steps, the paired table and the exact McNemar p of the discordant \
         pairs.\n",
        p.steps
    );
    s.push_str("| subject | version | intact | with device | both | only intact | only device | neither | McNemar p | device falls |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for c in &p.cells {
        let falls = c
            .device_failures
            .iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            s,
            "| {} | {} | {}/{} | {}/{} | {} | {} | {} | {} | {:.4} | {} |",
            c.subject.name(),
            c.version,
            c.intact_completed,
            c.sims,
            c.device_completed,
            c.sims,
            c.both,
            c.only_intact,
            c.only_device,
            c.neither,
            c.mcnemar_p,
            falls
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mcnemar_exact_matches_the_binomial_tail() {
        assert_eq!(mcnemar_exact(0, 0), 1.0);
        // b = 0, c = 5: 2 · (1/32) = 0.0625.
        assert!((mcnemar_exact(0, 5) - 0.0625).abs() < 1e-15);
        assert!((mcnemar_exact(5, 0) - 0.0625).abs() < 1e-15);
        // b = 1, c = 9: 2 · (1 + 10) / 1024.
        assert!((mcnemar_exact(1, 9) - 22.0 / 1024.0).abs() < 1e-15);
        assert_eq!(mcnemar_exact(3, 3), 1.0);
        // Large counts stay finite and symmetric.
        let p = mcnemar_exact(400, 600);
        assert!(p > 0.0 && p < 1e-9 && p == mcnemar_exact(600, 400));
    }
}
