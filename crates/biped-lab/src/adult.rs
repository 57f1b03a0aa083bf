//! Adult human reference data (docs/human-likeness.md): the curves of one adult's strides
//! (Dorschky et al. 2019, participant P01: mean and stride-to-stride SD), Winter's
//! normal-cadence ensemble means, and the reference ranges of the human-likeness measures
//! (`fixtures/adult_reference.toml`). All are embedded at compile time from `fixtures/`, where
//! each folder keeps its source note and licence.

use biped_control::human::reference::{DORSCHKY_P01_CSV, MeanSdTable, WINTER_CSV};
use biped_measures::CYCLE_SAMPLES;
use serde::Deserialize;
use std::sync::OnceLock;

/// One curve over the gait cycle (heel strike at 0 %), as the source gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct AdultCurve {
    /// Gait cycle \[%\] of each sample (ascending, below 100).
    pub percent: Vec<f64>,
    /// Mean.
    pub mean: Vec<f64>,
    /// Stride-to-stride (Dorschky) or between-subject (Winter) SD.
    pub sd: Vec<f64>,
}

impl AdultCurve {
    /// The curve at 0, 1, …, 100 % by linear interpolation, periodic over the cycle (100 % is
    /// the next heel strike, 0 %). `sd` picks the SD instead of the mean.
    pub fn on_cycle(&self, sd: bool) -> [f64; CYCLE_SAMPLES] {
        let y = if sd { &self.sd } else { &self.mean };
        let n = self.percent.len();
        let mut out = [0.0; CYCLE_SAMPLES];
        for (i, o) in out.iter_mut().enumerate() {
            let p = i as f64 * 100.0 / (CYCLE_SAMPLES - 1) as f64;
            let k = self.percent.partition_point(|&x| x <= p).max(1) - 1;
            let (p0, y0) = (self.percent[k], y[k]);
            let (p1, y1) = if k + 1 < n {
                (self.percent[k + 1], y[k + 1])
            } else {
                (100.0 + self.percent[0], y[0])
            };
            *o = y0 + (y1 - y0) * (p - p0) / (p1 - p0);
        }
        out
    }
}

/// One adult source's sagittal curves.
#[derive(Clone, Debug, PartialEq)]
pub struct AdultGait {
    /// Short name (as in Table III and the figures).
    pub name: &'static str,
    /// Hip flexion \[deg\].
    pub hip: AdultCurve,
    /// Knee flexion \[deg\].
    pub knee: AdultCurve,
    /// Ankle dorsiflexion \[deg\].
    pub ankle: AdultCurve,
    /// Vertical ground reaction of the same leg \[body weights\].
    pub grf_vertical: AdultCurve,
}

/// Read a source table (`gait_cycle_pct` first, then `<var>_mean`, `<var>_sd`).
fn parse(name: &'static str, text: &str) -> AdultGait {
    let table = MeanSdTable::parse(text);
    let curve = |var: &str| AdultCurve {
        percent: table.column("gait_cycle_pct"),
        mean: table.column(&format!("{var}_mean")),
        sd: table.column(&format!("{var}_sd")),
    };
    AdultGait {
        name,
        hip: curve("hip_flexion_deg"),
        knee: curve("knee_flexion_deg"),
        ankle: curve("ankle_dorsiflexion_deg"),
        grf_vertical: curve("grf_vertical_bw"),
    }
}

/// Dorschky et al. (2019), participant P01 (1.73 m, 73 kg, 1.29 m/s): mean and
/// stride-to-stride SD at 0–99 % (`fixtures/dorschky2019-p01-walking/`, Apache-2.0).
pub fn dorschky_p01() -> &'static AdultGait {
    static DATA: OnceLock<AdultGait> = OnceLock::new();
    DATA.get_or_init(|| parse("Dorschky P01", DORSCHKY_P01_CSV))
}

/// Winter (1991), normal cadence (1.325 m/s): ensemble means and between-subject SDs at
/// 0, 2, …, 98 % (`fixtures/winter-normal-gait/`; see its rights caveat).
pub fn winter() -> &'static AdultGait {
    static DATA: OnceLock<AdultGait> = OnceLock::new();
    DATA.get_or_init(|| parse("Winter", WINTER_CSV))
}

/// The reference of one human-likeness measure.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasureReference {
    /// Measure name (as in `biped human-likeness --json`).
    pub name: String,
    /// Lower end of the adult range (absent: no adult reference in the fixtures).
    pub low: Option<f64>,
    /// Upper end.
    pub high: Option<f64>,
    /// How the range was made: `span` (the range the adult sources span), `band` (one
    /// adult's value times 1/f … f), `published` (a published population range), `none`.
    pub rule: String,
    /// The values and their sources.
    pub source: String,
}

/// One adult source's temporal data (Table III).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdultTemporal {
    /// Source name.
    pub name: String,
    /// Mean speed \[m/s\] (absent where the source has none).
    pub speed: Option<f64>,
    /// Its stride-to-stride SD.
    pub speed_sd: Option<f64>,
    /// Mean stride period \[s\].
    pub stride_period: f64,
    /// Its stride-to-stride SD.
    pub stride_period_sd: Option<f64>,
    /// Citation and where the numbers come from.
    pub source: String,
}

/// `fixtures/adult_reference.toml`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdultReference {
    /// The factor of the `band` rule.
    pub band_factor: f64,
    /// References of the measures.
    pub measure: Vec<MeasureReference>,
    /// Temporal data of the adult sources.
    pub adult: Vec<AdultTemporal>,
}

impl AdultReference {
    /// The bundled reference.
    pub fn bundled() -> &'static AdultReference {
        static DATA: OnceLock<AdultReference> = OnceLock::new();
        DATA.get_or_init(|| {
            toml::from_str(include_str!("../data/adult_reference.toml"))
                .expect("fixtures/adult_reference.toml parses")
        })
    }

    /// The reference of measure `name` (every measure has an entry; a test checks it).
    pub fn measure(&self, name: &str) -> Option<&MeasureReference> {
        self.measure.iter().find(|m| m.name == name)
    }
}
