//! One reference curve, and the adult mean/SD tables of `fixtures/`.

use super::{PCT_STEP, SAMPLES};

/// One reference curve: mean and SD (degrees, biomechanics convention) at 0, 2, …, 100 % of
/// the gait cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    mean_deg: [f64; SAMPLES],
    sd_deg: [f64; SAMPLES],
}

impl Curve {
    /// Curve from its samples at 0, 2, …, 100 %.
    pub fn from_samples(mean_deg: [f64; SAMPLES], sd_deg: [f64; SAMPLES]) -> Self {
        Self { mean_deg, sd_deg }
    }

    /// Gait-cycle percentage of sample `i` (2 i).
    pub fn pct(i: usize) -> f64 {
        PCT_STEP * i as f64
    }

    /// Tabulated means \[deg\].
    pub fn mean_deg(&self) -> &[f64; SAMPLES] {
        &self.mean_deg
    }

    /// Tabulated standard deviations \[deg\].
    pub fn sd_deg(&self) -> &[f64; SAMPLES] {
        &self.sd_deg
    }

    /// (mean, SD) in degrees at `pct` per cent of the gait cycle, by periodic linear
    /// interpolation.
    ///
    /// `pct` is wrapped modulo 100 (so −10 ≡ 90 and 100 ≡ 0). The cycle is closed with the
    /// 0 % sample: on [98, 100) we interpolate between the 98 % and the 0 % samples. The
    /// tabulated 100 % sample (heel strike of the next stride, which the averaged data does not
    /// close exactly, see [`Curve::closure_error_deg`]) is kept in [`Curve::mean_deg`] but not
    /// used, so the interpolant is continuous and periodic and hits every tabulated value at
    /// 0, 2, …, 98 % exactly. Periodicity makes the targets of consecutive steps agree across
    /// the relabelling at impact. Linear interpolation keeps extrema at the samples (no
    /// overshoot) and the landmarks of the README where they are tabulated.
    pub fn at(&self, pct: f64) -> (f64, f64) {
        let x = pct.rem_euclid(100.0) / PCT_STEP;
        // The last interval is i = SAMPLES − 2 (98 %). rem_euclid of a tiny negative number
        // rounds up to exactly 100; the clamp then gives t = 1 there, i.e. the 0 % sample, as
        // it should. NaN casts to 0 and stays NaN below.
        let i = (x.floor() as usize).min(SAMPLES - 2);
        let t = x - i as f64;
        let j = if i + 1 == SAMPLES - 1 { 0 } else { i + 1 };
        let lerp = |a: &[f64; SAMPLES]| (1.0 - t) * a[i] + t * a[j];
        (lerp(&self.mean_deg), lerp(&self.sd_deg))
    }

    /// Mean \[deg\] at `pct`, as [`Curve::at`].
    pub fn mean_at(&self, pct: f64) -> f64 {
        self.at(pct).0
    }

    /// How far the averaged data fail to close the cycle: (mean, SD) at 100 % minus at 0 %
    /// \[deg\]. Under 1° for all curves of the bundled set.
    pub fn closure_error_deg(&self) -> (f64, f64) {
        (
            self.mean_deg[SAMPLES - 1] - self.mean_deg[0],
            self.sd_deg[SAMPLES - 1] - self.sd_deg[0],
        )
    }
}

/// Winter's (1991) normal-cadence adult means and between-subject SDs, as converted in
/// `fixtures/winter-normal-gait/` (read by [`ReferenceSet::winter`](super::ReferenceSet::winter) and by the harness's adult
/// reference).
pub const WINTER_CSV: &str =
    include_str!("../../../data/winter-normal-gait/winter_normal_mean_sd.csv");

/// Dorschky et al. (2019), participant P01: mean and stride-to-stride SD at 0, 1, …, 99 % of the
/// cycle, as converted in `fixtures/dorschky2019-p01-walking/` (read by
/// [`ReferenceSet::dorschky_p01`](super::ReferenceSet::dorschky_p01) and by the harness's adult reference).
pub const DORSCHKY_P01_CSV: &str =
    include_str!("../../../data/dorschky2019-p01-walking/p01_normwalking_mean_sd.csv");

/// A table of the adult fixtures' form: a header row (`gait_cycle_pct`, then `<var>_mean`,
/// `<var>_sd`, …) and one row of numbers per sample of the gait cycle. The one reader of those
/// files, for the design's reference and the human-likeness measures alike.
#[derive(Debug, Clone, PartialEq)]
pub struct MeanSdTable {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl MeanSdTable {
    /// Parse a bundled table.
    ///
    /// # Panics
    /// If the text is not such a table: only bundled fixtures are read this way, and their tests
    /// parse them.
    pub fn parse(text: &str) -> Self {
        let mut lines = text.lines();
        let header = lines
            .next()
            .expect("a header row")
            .split(',')
            .map(|h| h.trim().to_string())
            .collect();
        let rows = lines
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                l.split(',')
                    .map(|v| v.trim().parse().expect("fixture numbers parse"))
                    .collect()
            })
            .collect();
        MeanSdTable { header, rows }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether it has no samples.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The column `key`, one value per sample.
    ///
    /// # Panics
    /// If there is no such column (a bundled fixture's layout is fixed).
    pub fn column(&self, key: &str) -> Vec<f64> {
        let c = self
            .header
            .iter()
            .position(|h| h == key)
            .unwrap_or_else(|| panic!("fixture column {key}"));
        self.rows.iter().map(|r| r[c]).collect()
    }
}
