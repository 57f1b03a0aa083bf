//! Fig. 2: hip, knee and ankle angles over the gait cycle (biomechanics convention), mean ± SD,
//! version-3 simulation against adults (paper Fig. 2; docs/human-likeness.md): one adult's mean
//! ± stride-to-stride SD (Dorschky et al. 2019, P01), so that the widths of the bands compare,
//! and Winter's normal-cadence mean as a second line.
//!
//! The SVG is written directly (a few dozen elements) so that no font or rendering library is
//! needed; the data beside it (`fig2.json`) is what it shows.

use crate::LabError;
use crate::cycles::stride_cycles;
use biped_control::human::gait::Gait;
use biped_control::human::walk::{StepRecord, StepTrajectory};
use biped_measures::{CYCLE_SAMPLES, WARM_UP_STEPS, cycle_variability};
use biped_model::{Model, Subject};
use biped_variability::walk::{WalkSettings, WalkSpec, study_stream, walk};
use biped_variability::{Preset, Version};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Points over the gait cycle (0, 1, …, 100 %), as the measures.
pub const CYCLE_POINTS: usize = CYCLE_SAMPLES;

/// One joint's curves.
#[derive(Clone, Debug, Serialize)]
pub struct JointCurves {
    /// Joint name.
    pub joint: &'static str,
    /// Simulation mean \[deg\] at 0, 1, …, 100 %.
    pub sim_mean: Vec<f64>,
    /// Simulation stride-to-stride SD \[deg\].
    pub sim_sd: Vec<f64>,
    /// Adult mean (Dorschky P01) \[deg\].
    pub adult_mean: Vec<f64>,
    /// Adult stride-to-stride SD (Dorschky P01) \[deg\].
    pub adult_sd: Vec<f64>,
    /// Winter's normal-cadence mean \[deg\].
    pub winter_mean: Vec<f64>,
}

/// The data of Fig. 2.
#[derive(Clone, Debug, Serialize)]
pub struct Fig2 {
    /// Subject simulated.
    pub subject: Subject,
    /// Strides averaged (each walk's strides after its warm-up).
    pub strides: usize,
    /// Hip, knee, ankle.
    pub joints: Vec<JointCurves>,
}

/// The walks Fig. 2 is computed from: a study's version-3 walks of one subject.
#[derive(Clone, Debug)]
pub struct Fig2Walks {
    /// The subject.
    pub subject: Subject,
    /// The simulations (each walk's stream is `study_stream(subject, sim)`, as in the study).
    pub sims: Vec<u64>,
    /// Steps per walk.
    pub steps: usize,
    /// The study's seed.
    pub seed: u64,
    /// How the walks are simulated (contact checks, …), as in the study.
    pub settings: WalkSettings,
    /// The preset whose average gait and version-3 model the walks use, as in the study.
    pub preset: Preset,
}

/// What Fig. 2 reads of one walk: its hip, knee and ankle angles over each stride after the
/// 10-step warm-up of the human-likeness measures \[deg\]. A study's walk keeps this when it
/// records (the study writes Fig. 2), instead of its trajectories, so nothing is walked twice.
pub type WalkCycles = [Vec<[f64; CYCLE_POINTS]>; 3];

/// The stride cycles of a walk of `gait` from its completed `steps` and their `trajectories`.
pub fn walk_cycles(
    gait: &Gait,
    steps: &[StepRecord],
    trajectories: &[StepTrajectory],
) -> WalkCycles {
    let human = gait.model();
    let body_weight = human.total_mass() * human.gravity_field().norm();
    stride_cycles(steps, trajectories, WARM_UP_STEPS, body_weight).angles
}

/// Compute Fig. 2 from `walks` (the same seed and streams as the study, so the same walks):
/// every walk's strides after the 10-step warm-up of the human-likeness measures. Every walk
/// is simulated; [`fig2_with`] takes those a study has already walked.
pub fn fig2(walks: &Fig2Walks) -> Result<Fig2, LabError> {
    fig2_with(walks, &BTreeMap::new())
}

/// [`fig2`], with the cycles of the simulations in `walked` (keyed by simulation number) taken
/// from the study's own walks and only the others simulated (a resumed study's earlier walks).
pub fn fig2_with(walks: &Fig2Walks, walked: &BTreeMap<u64, &WalkCycles>) -> Result<Fig2, LabError> {
    let subject = walks.subject;
    let f = walks.preset.gait(subject)?;
    let model = walks.preset.model(Version::V3)?;
    let mut angles: WalkCycles = Default::default();
    for &sim in &walks.sims {
        let simulated;
        let cycles = match walked.get(&sim) {
            Some(c) => *c,
            None => {
                let w = walk(
                    &WalkSpec::new(&f, Some(&model), walks.steps)
                        .stream(walks.seed, study_stream(subject, sim))
                        .settings(walks.settings)
                        .recorded(),
                );
                simulated = walk_cycles(&f, &w.record.steps, &w.trajectories);
                &simulated
            }
        };
        for j in 0..3 {
            angles[j].extend_from_slice(&cycles[j]);
        }
    }
    let (dorschky, winter) = (crate::adult::dorschky_p01(), crate::adult::winter());
    let mut joints = Vec::new();
    for (j, name) in ["hip", "knee", "ankle"].into_iter().enumerate() {
        let (sim_mean, sim_sd) = match cycle_variability(&angles[j]) {
            Ok(v) => (v.mean, v.sd),
            // Fewer than two strides: no band to draw.
            Err(_) => (vec![f64::NAN; CYCLE_POINTS], vec![f64::NAN; CYCLE_POINTS]),
        };
        let (d, w) = match j {
            0 => (&dorschky.hip, &winter.hip),
            1 => (&dorschky.knee, &winter.knee),
            _ => (&dorschky.ankle, &winter.ankle),
        };
        joints.push(JointCurves {
            joint: name,
            sim_mean,
            sim_sd,
            adult_mean: d.on_cycle(false).to_vec(),
            adult_sd: d.on_cycle(true).to_vec(),
            winter_mean: w.on_cycle(false).to_vec(),
        });
    }
    Ok(Fig2 {
        subject,
        strides: angles[0].len(),
        joints,
    })
}

/// Fig. 2 as an SVG document: three panels, mean lines with ± SD bands.
pub fn fig2_svg(fig: &Fig2) -> String {
    let (pw, ph) = (360.0, 260.0); // panel size
    let (ml, mr, mt, mb) = (55.0, 15.0, 35.0, 45.0); // margins
    let width = 3.0 * (pw + ml + mr);
    let height = ph + mt + mb + 58.0; // two legend rows
    let sim_colour = "#1f77b4";
    let human_colour = "#d62728";
    let winter_colour = "#555555";
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let titles = ["Hip flexion", "Knee flexion", "Ankle dorsiflexion"];
    for (k, jc) in fig.joints.iter().enumerate() {
        let x0 = k as f64 * (pw + ml + mr) + ml;
        let y0 = mt;
        let all = jc
            .sim_mean
            .iter()
            .zip(&jc.sim_sd)
            .chain(jc.adult_mean.iter().zip(&jc.adult_sd))
            .chain(jc.winter_mean.iter().map(|m| (m, &0.0)))
            .flat_map(|(m, d)| [m - d, m + d])
            .filter(|v| v.is_finite());
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let step = nice_step((hi - lo).max(1.0) / 5.0);
        let (lo, hi) = ((lo / step).floor() * step, (hi / step).ceil() * step);
        let px = |pct: f64| x0 + pct / 100.0 * pw;
        let py = |v: f64| y0 + ph - (v - lo) / (hi - lo) * ph;
        // Grid and ticks; the frame comes after the grid so the grid cannot hide it.
        let mut v = lo;
        while v <= hi + 1e-9 {
            let y = py(v);
            let _ = writeln!(
                s,
                r##"<line x1="{x0}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{v:.0}</text>"##,
                x0 + pw,
                x0 - 5.0,
                y + 4.0
            );
            v += step;
        }
        let _ = writeln!(
            s,
            r#"<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        for pct in (0..=100).step_by(20) {
            let x = px(pct as f64);
            let _ = writeln!(
                s,
                r#"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{pct}</text>"#,
                y0 + ph,
                y0 + ph + 5.0,
                y0 + ph + 18.0
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="14">{}</text>"#,
            x0 + pw / 2.0,
            y0 - 12.0,
            titles[k]
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">gait cycle [%]</text>"#,
            x0 + pw / 2.0,
            y0 + ph + 35.0
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">angle [deg]</text>"#,
            x0 - 38.0,
            y0 + ph / 2.0,
            x0 - 38.0,
            y0 + ph / 2.0
        );
        let zero = vec![0.0; CYCLE_POINTS];
        for (mean, sd, colour) in [
            (&jc.adult_mean, &jc.adult_sd, human_colour),
            (&jc.winter_mean, &zero, winter_colour),
            (&jc.sim_mean, &jc.sim_sd, sim_colour),
        ] {
            let pts = |sign: f64| -> Vec<String> {
                (0..CYCLE_POINTS)
                    .map(|i| {
                        format!(
                            "{:.1},{:.1}",
                            px(100.0 * i as f64 / (CYCLE_POINTS - 1) as f64),
                            py(mean[i] + sign * sd[i])
                        )
                    })
                    .collect()
            };
            let mut band = pts(1.0);
            band.extend(pts(-1.0).into_iter().rev());
            if sd.iter().all(|v| *v == 0.0) {
                // A mean without a band (Winter's line).
                band.clear();
            }
            let _ = writeln!(
                s,
                r#"<polygon points="{}" fill="{colour}" fill-opacity="0.2" stroke="none"/>"#,
                band.join(" ")
            );
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#,
                pts(0.0).join(" ")
            );
        }
    }
    // Legend.
    let ly = height - 32.0;
    let _ = writeln!(
        s,
        r#"<rect x="{ml}" y="{:.1}" width="24" height="10" fill="{sim_colour}" fill-opacity="0.4"/><text x="{:.1}" y="{ly:.1}">simulation, version 3, {} subject ({} strides): mean ± SD</text>"#,
        ly - 9.0,
        ml + 30.0,
        fig.subject.name(),
        fig.strides
    );
    let _ = writeln!(
        s,
        r#"<rect x="{:.1}" y="{:.1}" width="24" height="10" fill="{human_colour}" fill-opacity="0.4"/><text x="{:.1}" y="{ly:.1}">adult (Dorschky et al. 2019, P01, 1.29 m/s): mean ± stride-to-stride SD</text>"#,
        ml + 440.0,
        ly - 9.0,
        ml + 470.0
    );
    let _ = writeln!(
        s,
        r#"<line x1="{ml}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{winter_colour}" stroke-width="2"/><text x="{:.1}" y="{:.1}">adults (Winter 1991, normal cadence): mean</text>"#,
        ly + 14.0,
        ml + 24.0,
        ly + 14.0,
        ml + 30.0,
        ly + 18.0
    );
    s.push_str("</svg>\n");
    s
}

/// A round tick spacing near `raw` (1, 2 or 5 × 10ᵏ).
fn nice_step(raw: f64) -> f64 {
    let e = 10f64.powf(raw.log10().floor());
    let m = raw / e;
    let nice = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * e
}

/// Rasterise an SVG document to PNG bytes at `scale` (text with the system's fonts; where none
/// are installed, the labels are simply missing from the PNG — the SVG stays complete).
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, LabError> {
    let mut options = resvg::usvg::Options::default();
    let db = options.fontdb_mut();
    db.load_system_fonts();
    // fontdb's generic `sans-serif` is Arial; use a sans-serif face that is installed.
    for family in ["DejaVu Sans", "Liberation Sans", "Noto Sans", "FreeSans"] {
        let query = resvg::usvg::fontdb::Query {
            families: &[resvg::usvg::fontdb::Family::Name(family)],
            ..Default::default()
        };
        if db.query(&query).is_some() {
            db.set_sans_serif_family(family);
            break;
        }
    }
    let tree = resvg::usvg::Tree::from_str(svg, &options)
        .map_err(|e| LabError::Usage(format!("figure SVG does not parse: {e}")))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or_else(|| LabError::Usage("figure too large".into()))?;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| LabError::Usage("figure has no area".into()))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| LabError::Usage(format!("PNG encoding: {e}")))
}
